"""cgpy's own preprocessor (``cgpy/frontend/cpp``): C99's macro rules where cgc follows them,
cgc's own reading where it does not, and the cases where pcpp (the preprocessor before it)
was wrong.  Each expected output was printed by ``cgc -E`` (Cg Toolkit 3.1) first; the
equivalence with pcpp over the corpus is tests/test_cpp_equivalence.py's."""

from __future__ import annotations

from pathlib import Path

import pytest

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import SourceRegistry
from cgpy.frontend.preprocess import preprocess


def run(text: str, name: str = "t.cg", **kw):
    diags = DiagnosticBag()
    out = preprocess(text, name, diags, SourceRegistry(), **kw)
    return out, diags


def words(text: str, **kw) -> list[str]:
    out, diags = run(text, **kw)
    assert not diags.items, diags.items
    return out.text.split()


@pytest.mark.parametrize(
    ("source", "expected"),
    [
        # a macro's replacement is rescanned with the text after it
        ("#define f(x) x+f\nf(f)(1)\n", "f+f(1)"),
        ("#define M(x) x\n#define N M(\nN 1)\n", "1"),
        ("#define G(x) x\nG\n(2)\n", "2"),
        # the painted-blue rule: no macro expands inside its own expansion
        ("#define A B\n#define B A\nA B\n", "A B"),
        ("#define X X+1\nX\n", "X+1"),
        # arguments are expanded first, nested calls too
        ("#define ID(x) x\n#define TWO ID(ID(2))\nTWO\n", "2"),
        ("#define C(a,b) a b\nC((1,2),3)\n", "(1,2) 3"),
        # a function-like name not followed by ( is a name
        ("#define LP (\n#define F(x) <x>\nF LP 1)\n", "F ( 1)"),
        # empty arguments
        ("#define E(x) [x]\nE() E( )\n", "[] []"),
        # # and ##
        ('#define S(x) #x\nS( a  +  "b\\n" )\n', '"a + \\"b\\\\n\\""'),
        ("#define P(a,b) a##b\nP(1,2) P(,x) P(x,)\n", "12 x x"),
        ("#define A(x) x ## __LINE__\nA(v)\n", "v__LINE__"),
        # pcpp gave 11: it pasted after expanding the argument
        ("#define F(x) x\n#define G(x, y) x ## 1\nG(F(1), B)\n", "1 1"),
        # __LINE__ and __FILE__, after #line too
        ("\n__LINE__ __FILE__\n", '2 "t.cg"'),
        ('#line 10 "foo.cg"\nint a = __LINE__ __FILE__;\n', 'int a = 10 "foo.cg";'),
        # a number is digits and a fraction: the letters after it are a name
        ("#define f 2\nfloat x = 1.0f + 1e5 + f;\n", "float x = 1.0 2 + 1e5 + 2;"),
        # no trigraphs, and none of pcpp's own macros
        ("a ??= b __DATE__ __TIME__ __PCPP__\n", "a ??= b __DATE__ __TIME__ __PCPP__"),
        # defined, also where a macro expands to it
        ("#define X defined(Y)\n#define Y\n#if X\nyes\n#endif\n", "yes"),
        ("#if defined A || !defined(B) && 2 * 3 == 6 && (-1) < 0 && 7 / 2 == 3\nyes\n#endif\n",
         "yes"),
        ("#if 0x10 == 16 && 010 == 8 && 1u == 1 && (-7) % 3 == -1 && 1 << 4 == 16\nyes\n#endif\n",
         "yes"),
        ("#if 0 && 1 / 0\nno\n#else\nyes\n#endif\n", "yes"),
        # a skipped group: only its conditionals count
        ("#if 0\n#define F(,)\n#ifdef\n#foo\n#endif\n#if 1/0\n#endif\n#include <nothere.h>\n"
         "don't\n#endif\nx\n", "x"),
        ("#ifdef A\na\n#elif defined B\nb\n#elif 1\nc\n#else\nd\n#endif\n", "c"),
        # a comment or splice in a directive
        ("#define K /* one\n two */ 3 \\\n + 4\nK\n", "3 + 4"),
        ("#define K 1 // note\nK\n", "1"),
    ],
)  # fmt: skip
def test_what_cgc_prints(source: str, expected: str) -> None:
    out, diags = run(source)
    assert not diags.items, diags.items
    assert " ".join(out.text.split()) == expected


@pytest.mark.parametrize(
    ("source", "line"),
    [
        ("#ifdef\nint b;\n#endif\n", 1),  # cgc C0105, and the group is kept
        ("\n#undef\n", 2),
        ("#define 3 x\n", 1),
        ("#if\n#endif\n", 1),
        ("#if 1.5\n#endif\n", 1),
        ("#if 'a' == 97\n#endif\n", 1),
        ("#if FOO(1)\n#endif\n", 1),
        ("#if 1 / 0\n#endif\n", 1),  # cgc: an internal error C9999
        ("#if defined\n#endif\n", 1),
        ("#if (1\n#endif\n", 1),
        ("#if 2 > 1 ? 1 : 0\n#endif\n", 1),  # cgc's #if has no ?:
        ("#define G(x) x\n\nG(1, 2)\n", 3),  # C0107 too many arguments
        ("#define G(x) x\nG(1\nint a;\n", 2),  # C0106 end of file in the arguments
        ("#define V(...) __VA_ARGS__\n", 1),  # cgc has no variadic macros
        ("#define S(x) #y\n", 1),
        ("int a;\n#include", 2),  # cgc: C0105 Syntax error in #include
    ],
)
def test_what_cgc_rejects_is_a_located_e0001(source: str, line: int) -> None:
    _, diags = run(source)
    (d,) = [d for d in diags.items if d.is_error]
    assert d.code == "E0001" and d.span.file == "t.cg" and (d.span.line, d.span.col) == (line, 1)


def test_an_open_indented_ifdef_is_a_warning_as_cgc() -> None:
    _, diags = run("int a;\n    #ifdef X\nint b;\n")
    assert [(d.code, d.span.line) for d in diags.items] == [("W0006", 2)]


def test_the_ifdef_without_a_name_keeps_its_group_as_cgc() -> None:
    out, _ = run("#ifdef\nint b;\n#endif\nint a;\n")
    assert out.text.split() == ["int", "b;", "int", "a;"]


def test_each_expansion_maps_to_its_own_use() -> None:
    """pcpp mapped the second of two expansions with nothing between them to the first."""
    src = "#define K 3\n#define F(x) x\nfloat a = K K F(1)   F(2);\n"
    out, _ = run(src)
    line = src.splitlines()[2]
    cols = [out.span_at(i).col for i, c in enumerate(out.text) if c in "3312"]
    assert cols == [line.index("K") + 1, line.rindex("K") + 1, line.index("F") + 1,
                    line.rindex("F") + 1]  # fmt: skip


def test_a_number_from_a_macro_spans_its_length_at_the_use() -> None:
    out, _ = run("#define H 0.5\nfloat h = H;\n")
    at = out.text.index("0.5")
    span = out.span_at(at, at + 3)
    assert (span.line, span.col, span.end_col) == (2, 11, 14)


def test_a_macro_whose_body_passes_its_name_to_another_expands_once() -> None:
    # pcpp recursed until Python's stack ran out; cgc -E prints <A>
    out, diags = run("#define F(x) <x>\n#define A F(A)\nA\n")
    assert not diags.items and out.text.split() == ["<A>"]


def test_expansions_do_not_glue_to_their_neighbours() -> None:
    out, _ = run("#define M -1\n#define P +\n#define J(a, b) a b\nx = -M; y = a P+b; J(-,-)z\n")
    assert out.text.split(";")[0].replace(" ", "") == "x=--1"
    assert "- -1" in out.text and "+ +" in out.text and "- -" in out.text


def test_xor_of_two_carets_from_one_definition_stays_one_operator() -> None:
    out, _ = run("#define X(a, b) a ^^ b\n#define Y(a, b) a^^b\nX(p, q) Y(r, s)\n")
    assert out.text.split() == ["p", "^^", "q", "r^^s"]


def test_include_once_and_guards(tmp_path: Path) -> None:
    (tmp_path / "once.h").write_text("#pragma once\nint once_;\n")
    (tmp_path / "guard.h").write_text("#ifndef G_H\n#define G_H\nint guard_;\n#endif\n")
    main = tmp_path / "m.cg"
    text = '#include "once.h"\n#include "guard.h"\n#include "once.h"\n#include "guard.h"\n'
    main.write_text(text)
    out, diags = run(text, str(main))
    assert not diags.items and out.text.split() == ["int", "once_;", "int", "guard_;"]


def test_include_searches_the_including_files_folders(tmp_path: Path) -> None:
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "b").mkdir()
    (tmp_path / "a" / "top.h").write_text('#include "b/mid.h"\n')
    (tmp_path / "a" / "b" / "mid.h").write_text('#include "side.h"\n')
    (tmp_path / "a" / "side.h").write_text("int side;\n")  # beside top.h, not mid.h
    main = tmp_path / "m.cg"
    out, diags = run('#include "a/top.h"\n', str(main))
    assert not diags.items and out.text.split() == ["int", "side;"]
    origin = out.span_at(out.text.index("side"))
    assert origin.file.endswith("side.h") and (origin.line, origin.col) == (1, 5)


def test_the_expansion_limit_stops_a_doubling_macro() -> None:
    import cgpy.frontend.cpp.scan as scan

    lines = ["#define M0 ;"] + [f"#define M{i} M{i - 1} M{i - 1}" for i in range(1, 12)]
    old = scan.MAX_TOKENS
    try:
        scan.MAX_TOKENS = 1000
        _, diags = run("\n".join(lines) + "\nM11\n")
    finally:
        scan.MAX_TOKENS = old
    (d,) = diags.items
    assert d.code == "E0006" and d.span.line == 13


def test_deeply_nested_arguments_are_an_error_not_a_crash() -> None:
    src = "#define F(x) x\n" + "F(" * 300 + "1" + ")" * 300 + "\n"
    _, diags = run(src)
    assert [d.code for d in diags.items] == ["E0061"]
