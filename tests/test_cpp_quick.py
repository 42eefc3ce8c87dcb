"""The preprocessor's short cuts (``cgpy/frontend/cpp``) against its general reading: the common
directives read without tokens (``scan.Preprocessor._quick`` and ``_quick_pragma``), a
``#define``'s replacement kept as text until its first use (``macros.Macro.lazy``), the uses of
macros found with ``str.find`` (``scan._uses``, and of each name where a text is long for the
number of macros), the lines of a skipped group passed over unread, and a skipped group's text
passed over to its next directive where no ``/*`` or ``\\`` lies before it.  Each program is
preprocessed twice, once with the short cuts switched off (every directive tokenised, every
definition read at once, the uses found by a pattern of the names as before after the text's
names are listed, every comment and literal of a skipped group found), and the two must
agree in everything: the text, the origin map, the ``#pragma parameter`` list and the
diagnostics as the user reads them (file:line:col, caret)."""

from __future__ import annotations

import random
import re
from collections.abc import Collection, Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest

import cgpy.frontend.cpp.macros as macros
import cgpy.frontend.cpp.scan as scan
from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import SourceRegistry
from cgpy.frontend.cpp.files import File
from cgpy.frontend.cpp.output import Output
from cgpy.frontend.preprocess import preprocess


def _uses_by_pattern(
    text: str, a: int, b: int, names: Collection[str]
) -> list[tuple[int, int, str]]:
    """The uses as the preprocessor found them before ``_uses``: one pattern of the names."""
    alternatives = "|".join(sorted(names, key=len, reverse=True))
    pattern = re.compile(rf"(?<![A-Za-z_])(?:{alternatives})(?!\w)")
    return [(m.start(), m.end(), m.group()) for m in pattern.finditer(text, a, b)]


@contextmanager
def general_reading() -> Iterator[None]:
    """The short cuts off: ``_quick``, ``_quick_pragma`` and ``_quick_include`` decline every
    directive (so no definition is lazy), every directive's line looks special (so it is read
    part by part, and a skipped one is read), a skipped group's comments and literals are each
    found, a run of comment lines is one entry a comment, a text's names are listed before its
    uses are looked for, the uses are found by a pattern, every token of a replacement is
    rescanned and every argument expanded."""
    pp = scan.Preprocessor
    saved = (pp._quick, pp._quick_pragma, pp._quick_include, scan._uses, scan.SPECIAL,
             scan._FINDALL_PER_FIND, scan.SKIP_AHEAD, scan.COMMENT_LINES,
             macros._written_at_once, macros.Expander._expanded)  # fmt: skip
    pp._quick = lambda *args: None  # type: ignore[method-assign]
    pp._quick_pragma = lambda *args: False  # type: ignore[method-assign]
    pp._quick_include = lambda *args: False  # type: ignore[method-assign]
    scan._uses = _uses_by_pattern
    scan.SPECIAL = re.compile("")
    scan._FINDALL_PER_FIND = 0
    scan.SKIP_AHEAD = False
    scan.COMMENT_LINES = re.compile(r"//[^\n]*")
    macros._written_at_once = lambda rep, macros, written: rep
    macros.Expander._expanded = macros.Expander.expand  # type: ignore[method-assign, assignment]
    try:
        yield
    finally:
        (pp._quick, pp._quick_pragma, pp._quick_include,
         scan._uses, scan.SPECIAL, scan._FINDALL_PER_FIND, scan.SKIP_AHEAD, scan.COMMENT_LINES,
         macros._written_at_once,
         macros.Expander._expanded) = saved  # type: ignore[method-assign]  # fmt: skip


def _seen(text: str, name: str, include_dirs: list[str] | None) -> tuple[object, ...]:
    diags = DiagnosticBag()
    sources = SourceRegistry()
    out = preprocess(text, name, diags, sources, {"PARAMETER_UNIFORM": "1"}, include_dirs)
    return (out.text, out._offsets, out._origins, repr(out.parameters), diags.render(sources))


def agree(text: str, name: str = "t.cg", include_dirs: list[str] | None = None) -> tuple:
    quick = _seen(text, name, include_dirs)
    with general_reading():
        general = _seen(text, name, include_dirs)
    assert quick == general, text
    return quick


def test_the_switch_reaches_the_general_reading() -> None:
    """The comparison means something only if switching changes the path taken."""
    calls: list[str] = []
    saved = scan.tokens
    scan.tokens = lambda text, *a: calls.append(text) or saved(text, *a)  # type: ignore[misc]
    try:
        src = "#define A 1\n#if 0\n#define B 2\n#endif\nA\n"
        _seen(src, "t.cg", None)
        quick = len(calls)
        with general_reading():
            _seen(src, "t.cg", None)
    finally:
        scan.tokens = saved  # type: ignore[misc]
    assert quick == 2  # the -D define, ``#if 0`` (no quick form)
    assert len(calls) - quick == 4  # and ``#define A 1``, ``#endif``


CASES = [
    # definitions the quick reading takes, and those it leaves to the general one
    "#define A 1\n#define F(a, b) a + b\n#define G() 2\n#define H( ) 3\nA F(1, 2) G() H()\n",
    "#define F( a ,b ) a*b\nF(2,3)\n#define E\nE E\n",
    "#define F(a, a) a\nF(1, 2)\n",  # a parameter named twice
    "#define F(a b) a\n#define G(a,) a\n#define H(1) 1\n#define K( x\nF G H K\n",
    '#define defined 1\n#define\n#define 1x\n#define "s" 2\n',
    "#define F(x) #y\n#define G(x) #x\n#define H(x, y) x ## y\nG(a b) H(c, d) F(1)\n",
    "#define O # x ## y #\nO\n#define P a ## ## b\nP\n",
    "#define A(x) x\n#define B (1)\nA (2) B A\n(3)\n",
    "#define A 1\n#define A 2\nA\n#undef A\nA\n#define A(x) [x]\nA(3) A\n",
    "#define X /* a comment */ 1 // and another\nX\n#define Y 2 \\\n + 3\nY\n",
    '#define S "a /* b" \'c\'\nS\n#define T(s) #s\nT("q\\"")\n',
    "#  define   SPACED\t\t1\nSPACED\n#\tdefine TAB 2\nTAB\n",
    "#define CAT(a, b) a ## b\n#define XY 7\nCAT(X, Y) CAT(, Y) CAT(X, )\n",
    "#define f(x) x+f\nf(f)(1)\n#define M(x) x\n#define N M(\nN 1)\n",
    "#define R R + 1\nR\n#define L __LINE__\nL\n#define __LINE__ 5\n__LINE__\n",
    # conditionals
    "#ifdef A\na\n#else\nb\n#endif\n#define A\n#ifdef A\nc\n#endif\n#ifndef A\nd\n#endif\n",
    "#if defined(A)\n1\n#elif defined B\n2\n#elif !defined(C)\n3\n#else\n4\n#endif\n",
    "#define B\n#if defined(A)\n1\n#elif defined B\n2\n#elif !defined(C)\n3\n#endif\n",
    "#if !defined A\nx\n#endif\n#if ! defined ( A )\ny\n#endif\n#if defined A && 1\nz\n#endif\n",
    "#if defined(A) || defined(B)\n1\n#endif\n#if definedA\n2\n#endif\n#if defined\n3\n#endif\n",
    "#if defined(defined)\n1\n#endif\n#if defined()\n2\n#endif\n",
    "#ifdef\nx\n#endif\n#ifndef 1\ny\n#endif\n#ifdef A B\nz\n#endif\n",
    "#else\n#endif\n#elif 1\n#endif junk\n#else junk\n",
    "#if 1\na\n#else junk\nb\n#endif junk\n",
    "#if 0\n#if defined(A)\n#elif 1\n#else\n#endif\n#define X 1\n#error no\n#elif 1\nX\n#endif\n",
    "#if 0\n# /* c */ endif\nhidden\n#endif\nshown\n",
    "#if 0\n#\\\nendif\nhidden\n#endif\nshown\n",
    "#if 0\n#define A /* a comment\nacross lines */ 2\n#endif\nafter\n",
    '#if 0\n#error "unterminated\n#endif\nafter\n',
    "#if 0\n#endifx\n#else\nelse\n#endif\n",
    '#if 0\n#include "nowhere.h"\n#pragma parameter P "p" 0.0 0.0 1.0 0.1\n#endif\n',
    "#undef\n#undef 1\n#undef A B\n#define A 1\n#undef  A\nA\n",
    "#if 1\n#ifdef A\n#endif\n",  # unmatched: W0006
    # the uses of macros in the text
    "#define f 2\n1.0f 1f 0x1f x1f f1 f_ _f f\n",
    "#define B 1\n#define AB 2\nAB B A B BB xB 1B _B\n",
    "#define Y 1\n#define X1Y 2\nX1Y 1Y Y\n",
    "#define A 1\nA\u00e9 \u00e9A A A\u00b2 \u00b2A\n",
    "#define a 1\naaa a aa a a\n",
    "#define A 1\n// A\n/* A */ \"A\" 'A' A\n",
    "#define F(x) x\nF(1\n#define G 2\nG)\n",
    "#define F(x) x\nF\n",
    "#define F(x) x\nF(1, 2) F(\n",
    '#define A 1\n#pragma parameter A "A" 0.5 0.0 1.0 0.1\nA\n',
    # pragmas (read from the line as written, of the words only their quotes)
    '#pragma parameter P "a \\"q\\" b" 0.0 0.0 1.0 0.1\n#pragma parameter Q "1/2" 0 0 1 1\n',
    '#pragma parameter R "unclosed 0 0 1\n#pragma foo "a" "b\n#pragma\n#  pragma  x\n',
    '#pragma parameter S "s" 0.5 /* c " */ 0.0 1.0 0.1\n#pragma x /\\\n* " */\n',
    '#pra\\\ngma parameter T "t" 0 0 1 1\n#pragma once\n#pragma  once x\n#pragma onc\n',
    '#pragma parameter U "u" -0.5 -1.0 1.0 0.05 // c\n#pragma parameter\n',
    "#define A B\n#define B A\nA B\n",
    # more uses: digits that are not ASCII, a text long enough for one ``find`` a name, many
    # macros for a short text (each name of the text listed first)
    "#define A 1\n\u0661A 1\u0661A A\u0661 \u00e9\u0661A _1A\n",
    "#define AB 1\n#define B 2\n" + "xAB AB1 1AB AB B_ /* AB */ 'B' B\n" * 40,
    "".join(f"#define M{k} {k}\n" for k in range(60)) + "M1 M12 xM3 M4y 2M5\n",
    # a skipped group passed over to its next directive, and where it cannot be
    '#if 0\n// don\'t\n"//" x\n// /*\n#endif\nshown\n#if 0\n/*\n#endif\n*/\n#endif\nafter\n',
    "#if 0\n'a \\\n#endif' x\n#endif\nshown\n#if 0\nx \\\n#endif\n#endif\nafter\n",
    '#if 0\n"/*" x\n#else\n// c */\nelse\n#endif\n#ifdef Q\n#ifdef R // \'\n#else\n#endif\n',
    "#if 0\n  // c\n\t# else // c\nshown\n#endif\n#if 0\n#if 1\n// a\n#endif\n#endif\nz\n",
    "#if 0\n// c\n// d",
    "#if 0\nx /* y */\n// z\n#elif 1 // w\n/* a\n#else */ b\n#else\nc\n#endif\n",
    '#if 0\n#define A "x" // c\n#//endif\n#"endif"\n#  endif"\n#endif\nshown\n',
    '#if 0\n#endifx\n#ifdefA\n# \f\vifndef B\n#elif\n#endif\n#else\n#include "x"\n#endif\nin\n',
    "#ifdef Q\n#if 1\n#error x\n#else\n#endif\n#elif 0\n#elif 1\ny\n#endif\n#ifndef Q\nq\n#endif\n",
    "#if 0\n#define L \\\n#endif\n#endif\nz\n#if 0\n#pragma x /*\n#endif */\n#endif\nw\n",
    # runs of ``//`` comment lines (one opaque entry each run)
    "int a; // x\n  // y\n\t//\n//z\n \t // w\nint b;\n  // q\n#define A 1\n// r\n  // s",
    "#define A 1\nA // c A\n // d\nA\n\n// e\n  \n// f\n\f// g\n  //h\nA//i\n//j\n",
    "#define F(x, y) x y\nF(1, // a\n  // b\n 2) F(1, // a\n // b\n 2, 3) F // c\n // d\n(4, 5)\n",
    '// a \\\n  // b\nx // c /* d\n// e */ f\n/* g */ // h\n  // i "\n j\n',
    "#define A(x) x\nA(//\n//\n)+A\n//\n//\n#if 0\n// x\n  // y\n#endif\n//\n",
    # replacements written at once up to a macro's name, arguments without one not expanded
    "#define F(x) (x)\n#define G(x) F(x) + x\n#define H G\nG(1) H(2) G(F(3)) F(G)(4) H\n(5)\n",
    "#define f(a) a*g\n#define g(a) f(a)\nf(2)(9) g(g)(1)\n#define O x-\nO-1 O O-\n",
    "#define D(x) defined(x)\n#if D(A) || D(D)\nyes\n#endif\n"
    "#define E(x) x defined\n#if E(1) D\n#endif\n",
    "#define A 1\n#define D(x) defined(x)\n#if D(A)\nyes\n#endif\n"
    "#define Z D(A)\n#if Z\nz\n#endif\n",
    "#define B 1\n#define E(x) B x\n#define F E(defined)\n#if F B\nyes\n#endif\n",
    "#define B 1\n#define E(x) B && x(B)\n#define F E(defined)\n#if F\nyes\n#else\nno\n#endif\n",
    "#define N(x) x\n" + "N(" * 199 + "1" + ")" * 199 + "\n",  # MAX_MACRO_NESTING: not over
    "#define N(x) x\n" + "N(" * 200 + "1" + ")" * 200 + "\n",  # over: E0061
    "#define N(x) x\n" + "N(" * 201 + "1" + ")" * 201 + "\n",
    "#define L(x) x __LINE__\nL(a)\nL(\n__LINE__)\n#define P(a, b) a ## b\nP(L, (1)) P(x, y)\n",
]


@pytest.mark.parametrize("source", CASES)
def test_the_short_cuts_agree_with_the_general_reading(source: str) -> None:
    agree(source)


def test_lazy_definitions_are_read_where_used() -> None:
    out, _, _, _, diags = agree("#define A B C\n#define B 1\nA\n#define C 2\nA\n")
    assert out.split() == ["1", "C", "1", "2"] and not diags


def test_an_include_that_names_a_folder_is_looked_for_further(tmp_path: Path) -> None:
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "x.h").mkdir()  # a folder where the first search finds the name
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "x.h").write_text("#define FROM_B 1\nint b = FROM_B;\n")
    text, _, origins, _, diags = agree(
        '#include "x.h"\n#include "a"\n', str(tmp_path / "a" / "m.cg"), [str(tmp_path / "b")]
    )
    assert text.split() == ["int", "b", "=", "1;"]
    assert origins[0][0].endswith("x.h")
    assert "W0002" in diags and "'a'" in diags  # the folder ``a`` itself is no file


def test_includes_read_without_tokens_agree_with_the_general_reading(tmp_path: Path) -> None:
    (tmp_path / "x.h").write_text("#pragma once\nint x; // x\n")
    (tmp_path / "y.h").write_text('#define Y 1\n#include "x.h"\nint y = Y;\n')
    (tmp_path / "it's.h").write_text("int q;\n")
    forms = ['#include "y.h"', '#include"x.h"', '#include "y.h" // c', '#include "y.h" junk',
             "#include <x.h>", '#include "missing.h"', '#include "a\\b.h"', '#include "x.h',
             "#define H \"y.h\"\n#include H", '#  include\t"it\'s.h"\t', "#include",
             '#include "y.h" /* c */', '#if 0\n#include "nowhere.h"\n#endif',
             '#include ""', '#include "a\\"b.h"', '#include "z.h"']  # fmt: skip
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "z.h").write_text("int beside;\n")
    (tmp_path / "z.h").write_text("int in_dir;\n")
    for form in forms:
        agree(form + "\nint after;\n", str(tmp_path / "m.cg"), [str(tmp_path)])
        agree(form + "\nint after;\n", str(tmp_path / "sub" / "m.cg"), [str(tmp_path)])
    assert "beside" in agree('#include "z.h"\n', str(tmp_path / "sub" / "m.cg"), [str(tmp_path)])[0]
    text, _, origins, _, diags = agree('#include "y.h"\n#include "y.h"\n', str(tmp_path / "m.cg"))
    assert text.split() == ["int", "x;", "int", "y", "=", "1;", "int", "y", "=", "1;"]
    assert not diags


def test_generated_directive_soups_agree_with_the_general_reading() -> None:
    rng = random.Random(15)
    names = ["A", "B", "F", "f", "x", "A1", "_A", "defined"]
    params = ["", "(a)", "(a, b)", "( a , b )", "()", "( )", "(a, a)", "(a b)", "(a,)", "(1)"]
    bodies = ["", "1", "a + b", "#a", "a ## b", "# a", "/* c */ 1", '"s"', "1.0f", "F(x)",
              "A B", "a // c", "x \\\n y", "__LINE__"]  # fmt: skip
    conditions = ["defined({n})", "!defined {n}", "defined {n} && 1", "0", "1", "{n}",
                  "defined ( {n} )", "! defined({n})", "defined", "{n} + 1"]  # fmt: skip
    texts = ["{n} {n}({n}) 1{n} x{n} {n}_y F({n}, 2)", "// {n}", "/* {n} */ {n}", '"{n}"',
             "{n}(", ")", "1.0{n}", "float4({n});"]  # fmt: skip
    for _ in range(300):
        lines = []
        for _ in range(rng.randint(1, 14)):
            n = rng.choice(names)
            r = rng.random()
            if r < 0.3:
                lines.append(f"#define {n}{rng.choice(params)} {rng.choice(bodies)}")
            elif r < 0.35:
                lines.append(f"#undef {n}")
            elif r < 0.45:
                lines.append(f"#{rng.choice(['ifdef', 'ifndef'])} {n}")
            elif r < 0.55:
                cond = rng.choice(conditions).format(n=n)
                lines.append(f"#{rng.choice(['if', 'elif'])} {cond}")
            elif r < 0.65:
                lines.append(rng.choice(["#else", "#endif", "# endif", "#endif // c"]))
            elif r < 0.7:
                lines.append(rng.choice(["#error e", "#", "#foo", "#  /* c */ define Q 1",
                                         f'#pragma parameter {n} "{n}" 0.5 0 1 0.1',
                                         "#pragma once", f"#pragma {n}"]))  # fmt: skip
            else:
                lines.append(rng.choice(texts).format(n=n))
        agree("\n".join(lines) + "\n")


def test_a_run_of_comment_lines_is_copied_as_its_comments_one_by_one() -> None:
    """``Output.verbatim`` of every stretch of a text whose ``//`` comments are listed a run of
    lines an entry writes what it writes of the same stretch with one entry a comment (the
    general path where a stretch starts or ends inside a run included)."""
    text = "x // a\n  // b\n\t//\n//c\n y // d\n // e\n"
    runs: list[tuple[int, int, str | None]] = []
    ones: list[tuple[int, int, str | None]] = []
    for m in scan.COMMENT_LINES.finditer(text):
        runs.append((m.start(), m.end(), "\n" if "\n" in m.group() else ""))
    for m in re.finditer(r"//[^\n]*", text):
        ones.append((m.start(), m.end(), ""))
    assert len(runs) == 2 and len(ones) == 6
    for a in range(len(text)):
        for b in range(a + 1, len(text) + 1):
            seen = []
            for opaque in (runs, ones):
                out = Output()
                out.verbatim(File(text, "t.cg", "t.cg", 0, ""), a, b, opaque)
                seen.append(("".join(out.parts), out.offsets, out.origins, out.last, out.pos))
            assert seen[0] == seen[1], (a, b)


def _tokens_by_groups(text: str, base: int, start: int = 0) -> list[tuple[int, str, int, object]]:
    """``lex.tokens`` as ``TOKEN``'s groups tell the kinds (how the lexer read them before)."""
    from cgpy.frontend.cpp.lex import BY_GROUP, NO_HIDE, TOKEN

    return [
        (BY_GROUP[m.lastindex], m.group(), base + m.start(), NO_HIDE)  # type: ignore[index]
        for m in TOKEN.finditer(text, start)
    ]


def test_the_lexer_tells_each_kind_as_the_token_pattern_groups_do() -> None:
    """``lex.tokens`` (``findall`` of the texts, each kind told by its first characters)
    against ``TOKEN``'s groups, over generated texts of the characters that make the kinds
    ambiguous and over the libretro-like text of the cases above."""
    from cgpy.frontend.cpp.lex import tokens

    rng = random.Random(7)
    pieces = list("ab_1.9/*\\\n\"' \t\f\v#+-=<>x\u00e9\u0661\u00b2\r$@`") + [
        "//", "/*", "*/", "\\\n", "...", ".5", "0.", "'a'", '"s"', "##", "<<=", "->"]  # fmt: skip
    for _ in range(5000):
        text = "".join(rng.choice(pieces) for _ in range(rng.randint(0, 14)))
        start = rng.randint(0, len(text))
        assert tokens(text, 5, start) == _tokens_by_groups(text, 5, start), repr(text)
    for text in CASES:
        assert tokens(text, 0) == _tokens_by_groups(text, 0)


def test_a_directive_line_without_a_slash_or_backslash_is_its_text() -> None:
    """The scanner's short cut for a directive's line (no ``/``, no ``\\``: literals and all,
    the line is its text) against ``files.directive_line``'s reading of every line."""
    import cgpy.frontend.cpp.files as files

    rng = random.Random(3)
    pieces = list("ab \"'#/\\*\n\t") + ["//", "/*", "*/", "\\\n", '"x"', "'y'", '"/"', "'\\'"]
    for _ in range(20000):
        text = "".join(rng.choice(pieces) for _ in range(rng.randint(0, 12)))
        p = rng.randint(0, len(text))
        e = text.find("\n", p)
        e = len(text) if e < 0 else e
        if files.SPECIAL.search(text, p, e) is None:  # as ``Preprocessor._file`` reads it
            quick = (min(e + 1, len(text)), text[p:e], -1)
        else:
            quick = files.directive_line(text, p)
        general = files.directive_line(text, p)
        assert quick == general, (text, p)
