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
