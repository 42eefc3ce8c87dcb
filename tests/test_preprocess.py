"""The preprocessor: pcpp's expansion, and positions mapped back through includes and macros."""

from __future__ import annotations

from pathlib import Path

import pytest

import cgpy
from cgpy.core.diagnostics import CgError, DiagnosticBag
from cgpy.core.source import SourceRegistry
from cgpy.frontend.preprocess import preprocess


def run(text: str, name: str = "t.cg", **kw):
    diags = DiagnosticBag()
    out = preprocess(text, name, diags, SourceRegistry(), **kw)
    return out, diags


def test_object_and_function_macros_expand():
    out, diags = run("#define N 3\n#define SQ(x) ((x)*(x))\nfloat a = SQ(N) + N;\n")
    assert "((3)*(3)) + 3" in out.text
    assert not diags.items


@pytest.mark.parametrize(
    "define",
    ["#define F(,)", "#define F(,){", "#define F(a,)", "#define F(,a)", "#define F(a b)",
     "#define F(a", "#define F(...) 1", "#define F(a, ...) a"],
)  # fmt: skip
def test_a_malformed_macro_parameter_list_is_a_located_error(define: str):
    """cgc: C0105 "Syntax error in #define" for each (it has no variadic macros either); pcpp
    indexed the empty parameter of ``F(,)`` unchecked (an IndexError, found by the fuzzer)."""
    _, diags = run("float a;\n" + define + "\nfloat b;\n")
    errors = [d for d in diags.items if d.code == "E0001"]
    assert errors and errors[0].span.line == 2, diags.items
    assert "parameter list" in errors[0].message


def test_well_formed_macro_parameter_lists_are_kept():
    out, diags = run("#define F(a, b) a+b\n#define G() 2\n#define K (x)\nF(1,2) G() K\n")
    assert not diags.items
    assert out.text.split() == ["1+2", "2", "(x)"]


def test_conditionals_and_defined():
    src = "#define A\n#if defined(A) && !defined(B)\nyes\n#elif 1\nno1\n#else\nno2\n#endif\n"
    src += "#ifndef B\nalso\n#endif\n#undef A\n#ifdef A\nnever\n#endif\n"
    out, _ = run(src)
    words = out.text.split()
    assert words == ["yes", "also"]


def test_command_line_defines():
    out, _ = run("#if LEVEL > 2\nhigh\n#else\nlow\n#endif\nV\n", defines={"LEVEL": "3", "V": "7"})
    assert out.text.split() == ["high", "7"]


def test_positions_map_to_the_original_columns():
    src = "#define K 3\n\nfloat   x =   K   + y;\n"
    out, _ = run(src)
    assert out.span_at(out.text.index("y")).line == 3
    assert out.span_at(out.text.index("y")).col == src.splitlines()[2].index("y") + 1
    # a macro's expansion maps to where the macro was used
    assert out.span_at(out.text.index("3")).col == src.splitlines()[2].index("K") + 1


def test_include_relative_to_the_including_file(tmp_path: Path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "inc.cgh").write_text("float helper() { return 1; }\nint z = q;\n")
    main = tmp_path / "main.cg"
    main.write_text('#include "sub/inc.cgh"\nfloat4 main() : COLOR { return helper(); }\n')
    with pytest.raises(CgError) as err:
        cgpy.compile(main)
    (diag,) = [d for d in err.value.diagnostics if d.code == "E1001"]
    assert diag.span.file.endswith("inc.cgh") and diag.span.line == 2 and diag.span.col == 9


def test_include_dirs_from_the_command_line(tmp_path: Path):
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "colors.cgh").write_text("#define RED float4(1, 0, 0, 1)\n")
    main = tmp_path / "main.cg"
    main.write_text('#include "colors.cgh"\nfloat4 main() : COLOR { return RED; }\n')
    program = cgpy.compile(main, include_dirs=[str(tmp_path / "lib")])
    assert program.stage.value == "fragment"


def test_missing_include_is_a_warning_at_the_directive():
    # cgc skips an #include it cannot open without a word; cgpy warns where it is
    out, diags = run('\n#include "nowhere.h"\n')
    (d,) = diags.items
    assert d.code == "W0002" and not d.is_error
    assert d.span.line == 2 and "nowhere.h" in d.message


def test_pragmas_are_dropped_with_a_warning():
    out, diags = run("#pragma profileoption foo\nfloat x;\n")
    assert "pragma" not in out.text and "float x" in out.text
    assert [d.code for d in diags.items] == ["W0004"]


@pytest.mark.parametrize("blank", [" ", "\t  ", " // note   "])
def test_columns_after_lines_with_trailing_whitespace(blank):
    """pcpp lexes lines right-stripped: a line's trailing blanks must not shift the columns of
    the lines after it (they did by one per blank: carets and CgFX argument texts were off)."""
    source = f"float x;{blank}\n{blank}\nfloat4 main(uniform float Q) : COLOR {{ return Q; }}\n"
    program = cgpy.compile(source, stage="fragment")
    q = next(v for v in program.parameters if v.cg_name == "Q")
    assert (q.span.line, q.span.col) == (3, 13)
    with pytest.raises(CgError) as e:
        cgpy.compile(f"float x;{blank}\n{blank}\nfloat4 main() : COLOR {{ return nope; }}\n")
    d = e.value.diagnostics[0]
    assert (d.span.line, d.span.col) == (3, 32)
# ------------------------------- texts the old fast path (frontend/plain) took, against pcpp
# (it is gone: cgpy's own preprocessor is faster on them; these compare that with pcpp, the tests'
# reference, token for token: tests/helpers/cpp_equivalence.py)

_SOUP = list("abcxyz019_ \t\n+-*/%<>=!&|^~?()[]{}.,;:") + [
    "/*",
    "*/",
    "//",
    "0x1F",
    "0xg",
    "12uL",
    "1.5e3",
    "\n\n",
    "   \n",
    "float",
    " \t\n",
    "==",
    "// it's \u00e9 #x \\\n",
    '/* "q" # \\ */',
    "'",
    "#",
    "\\",
]


def _both_paths(text: str, name: str, monkeypatch: pytest.MonkeyPatch):
    """(cgpy, pcpp) views: the lexer's tokens, their origins, parameters and diagnostics."""
    from helpers.cpp_equivalence import run_both

    return run_both(text, name)


def _plain_texts() -> list[tuple[str, str]]:
    import random

    root = Path(__file__).resolve().parent.parent
    texts = [(str(p), p.read_text()) for p in sorted((root / "shaders_cg").rglob("*.cg"))]
    toolkit = Path("/usr/share/doc/nvidia-cg-doc/examples")
    texts += [(str(p), p.read_text(errors="replace")) for p in sorted(toolkit.rglob("*.cg"))]
    rng = random.Random(5)
    for i in range(400):
        soup = "".join(rng.choice(_SOUP) for _ in range(rng.randint(0, 80)))
        texts.append((f"soup{i}.cg", soup))
    return texts


def test_the_fast_path_gives_pcpps_tokens(monkeypatch: pytest.MonkeyPatch):
    from helpers.cpp_equivalence import quirks

    texts = _plain_texts()
    assert len([n for n, _ in texts if n.endswith(".cg") and "soup" not in n]) >= 18
    for name, text in texts:
        if quirks(text):
            continue  # where pcpp read otherwise than cgc: test_what_pcpp_read_otherwise
        fast, slow = _both_paths(text, name, monkeypatch)
        assert fast == slow, name


def test_what_the_fast_path_leaves_to_pcpp(monkeypatch: pytest.MonkeyPatch):
    # what the old fast path sent to pcpp: the same tokens from both
    for text in (
        "float4 main() : COLOR { return 1; } // it's 'quoted' # \\ caf\u00e9\n",
        '/* "a" #define X */ float x;',
        "#define A\n",
        "a \\\nb",
        'string s = "x";',
        "char c = 'x';",
        "__LINE__",
        "a @ b",
        "caf\u00e9",
        "a\rb",
    ):
        fast, slow = _both_paths(text, "t.cg", monkeypatch)
        assert fast == slow, text


def test_what_pcpp_read_otherwise(monkeypatch: pytest.MonkeyPatch):
    """pcpp replaced trigraphs and took a form feed for a line end; cgc does neither
    (docs/compatibility.md, "The preprocessor")."""
    out, diags = run("a ??= b\n// ??/\nc\n")
    assert out.text.split() == ["a", "??=", "b", "c"] and not diags.items
    out, _ = run("a\x0cb\nc")
    assert out.span_at(out.text.index("c")).line == 2
    assert out.span_at(out.text.index("b")).line == 1
    out, _ = run("#define A 1 \\  \n + 2\nA\n")  # cgc: the #define ends at its line
    assert out.text.split() == ["+", "2", "1", "\\"]


def test_the_fast_path_keeps_the_token_limit(monkeypatch: pytest.MonkeyPatch):
    from helpers import pcpp_preprocess as reference

    import cgpy.frontend.cpp.scan as scan

    monkeypatch.setattr(scan, "MAX_TOKENS", 5)
    monkeypatch.setattr(reference, "MAX_TOKENS", 5)
    fast, slow = _both_paths("a b c d e f g h\n", "t.cg", monkeypatch)
    assert fast["diagnostics"] == slow["diagnostics"]
    assert [d[0] for d in fast["diagnostics"]] == ["E0006"]


@pytest.mark.parametrize(
    "name", ["", "t.cg", "<input>", "sub/../t.cg", "./t.cg", "/abs/t.cg", "../up.cg", "a b.cg"]
)
def test_the_fast_path_names_files_as_pcpp(name: str, monkeypatch: pytest.MonkeyPatch):
    text = "float4 main() : COLOR {\n  /* a\n b */ return 1; // c\n}  \n\tfloat x;"
    fast, slow = _both_paths(text, name, monkeypatch)
    assert fast == slow and fast["origins"], name
