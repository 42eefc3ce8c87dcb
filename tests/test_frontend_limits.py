"""The front end's limits and its hard inputs: each limit a located error with its own code,
nesting bounded by ``MAX_NESTING`` rather than by Python's stack, files read as cgc reads them."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

import cgpy
from cgpy.core.diagnostics import CgError
from cgpy.frontend.limits import MAX_INCLUDE_DEPTH, MAX_NESTING, MAX_TOKENS
from tests.fuzz.pathological import FRAG, blocks, calls, else_ifs, sums

MAIN = "float4 main() : COLOR { return float4(1, 1, 1, 1); }\n"


def codes(source: str | Path, **kw) -> list[str]:
    try:
        cgpy.compile(source, **kw)
    except CgError as e:
        return [d.code for d in e.diagnostics if d.is_error]
    return []


def error(source: str | Path, **kw):
    with pytest.raises(CgError) as err:
        cgpy.compile(source, **kw)
    return [d for d in err.value.diagnostics if d.is_error][0]


# -- nesting: the tree builder is iterative; the checker and the GLSL backend get a deep stack


#: levels around the nested part: function, block, statement or declaration, ...
FRAME = {blocks: 2, calls: 4, else_ifs: 6, sums: 4}


@pytest.mark.parametrize("build", [blocks, calls, else_ifs], ids=lambda b: b.__name__)
def test_nesting_at_the_limit_compiles_to_glsl(build) -> None:
    program = cgpy.compile(build(MAX_NESTING - FRAME[build]), name="deep.cg")
    assert "void main()" in program.glsl
    assert sys.getrecursionlimit() < 10_000  # put back after the deep passes


@pytest.mark.parametrize("build", [blocks, calls, else_ifs, sums], ids=lambda b: b.__name__)
def test_nesting_just_past_the_limit_is_e0020(build) -> None:
    assert codes(build(MAX_NESTING - FRAME[build]), name="deep.cg") == []
    d = error(build(MAX_NESTING - FRAME[build] + 1), name="deep.cg")
    assert d.code == "E0020" and d.span.file == "deep.cg" and d.span.line >= 2


def test_nesting_far_past_the_limit_is_e0020_not_a_recursion_error() -> None:
    assert codes(blocks(20_000), name="deep.cg") == ["E0020"]


def test_deep_parentheses_add_no_nesting() -> None:
    src = FRAG + "float x = " + "(" * 5000 + "a" + ")" * 5000 + ";\nreturn float4(x, x, x, x); }\n"
    assert codes(src) == []


# -- the preprocessor


@pytest.mark.parametrize("directive", ["define", "undef", "ifdef", "ifndef", "if"])
def test_a_directive_cut_short_at_the_end_is_located(directive: str) -> None:
    d = error(MAIN + f"#{directive}", name="cut.cg")
    assert d.code == "E0001" and d.span.file == "cut.cg" and d.span.line == 2


def test_an_elif_cut_short_at_the_end_is_only_unmatched() -> None:
    # cgc: "warning C7102: unmatched #elif" and no error (the #elif is never evaluated)
    (d,) = cgpy.compile(MAIN + "#elif", name="cut.cg").diagnostics
    assert d.code == "W0006" and d.span.file == "cut.cg" and d.span.line == 2


def test_a_lone_pragma_at_the_end_is_a_warning() -> None:
    program = cgpy.compile(MAIN + "#pragma", name="p.cg")
    assert [d.code for d in program.diagnostics] == ["W0004"]


def test_a_nul_in_an_include_name_cannot_be_opened(tmp_path: Path) -> None:
    main = tmp_path / "main.cg"
    main.write_bytes(b'\n#include "a\x00b.h"\n' + MAIN.encode())
    # not found, so ignored with a warning, as cgc ignores it
    (d,) = cgpy.compile(main).diagnostics
    assert d.code == "W0002" and d.span.line == 2 and "\\x00" in d.message


def test_a_self_include_is_e0003_at_the_directive(tmp_path: Path) -> None:
    main = tmp_path / "self.cg"
    main.write_text('#include "self.cg"\n#include "self.cg"\n' + MAIN)
    d = error(main)
    assert d.code == "E0003" and d.span.line == 1 and str(MAX_INCLUDE_DEPTH) in d.message


def test_an_include_cycle_is_e0003(tmp_path: Path) -> None:
    (tmp_path / "a.cg").write_text('#include "b.cgh"\n' + MAIN)
    (tmp_path / "b.cgh").write_text('\n#include "a.cg"\n')
    d = error(tmp_path / "a.cg")
    assert d.code == "E0003" and d.span.file.endswith(("a.cg", "b.cgh"))


def test_a_guarded_include_cycle_is_fine(tmp_path: Path) -> None:
    (tmp_path / "a.cg").write_text('#ifndef A\n#define A\n#include "b.cgh"\n' + MAIN + "#endif\n")
    (tmp_path / "b.cgh").write_text('#ifndef B\n#define B\n#include "a.cg"\nfloat q;\n#endif\n')
    assert codes(tmp_path / "a.cg") == []


def test_a_latin1_include_is_read_byte_for_byte(tmp_path: Path) -> None:
    (tmp_path / "l.cgh").write_bytes(b"// r\xe9glages\nfloat q = 1; float \xe9 = 2;\n")
    (tmp_path / "m.cg").write_text('#include "l.cgh"\n' + MAIN)
    d = error(tmp_path / "m.cg")  # as cgc: the byte is a character no token starts with
    assert d.code == "E0010" and d.span.file.endswith("l.cgh") and d.span.line == 2
    assert d.span.col == len("float q = 1; float ") + 1


def test_a_byte_order_mark_is_skipped(tmp_path: Path) -> None:
    (tmp_path / "b.cgh").write_bytes(b"\xef\xbb\xbffloat q = 1;\n")
    (tmp_path / "m.cg").write_bytes(b'\xef\xbb\xbf#include "b.cgh"\n' + MAIN.encode())
    assert codes(tmp_path / "m.cg") == []
    assert codes("\ufeff" + MAIN) == []


@pytest.mark.parametrize("end", ["\r\n", "\r"])
def test_crlf_and_cr_line_ends(end: str) -> None:
    src = ("#define X 1\nfloat y = X;\n" + MAIN + "float z = w;\n").replace("\n", end)
    d = error(src, name="e.cg")
    assert d.code == "E1001" and d.span.line == 4 and d.span.col == 11


def test_a_macro_expansion_past_the_token_limit_is_e0006() -> None:
    n = MAX_TOKENS.bit_length() + 1
    lines = ["#define M0 ;"] + [f"#define M{i} M{i - 1} M{i - 1}" for i in range(1, n + 1)]
    src = "\n".join(lines) + f"\nM{n}\n" + MAIN
    d = error(src, name="m.cg")
    assert d.code == "E0006" and d.span.line == n + 2


def test_expansion_positions_are_linear() -> None:
    """2^12 expanded tokens on one line (the column search used to rescan the line per token)."""
    lines = ["#define M0 ;"] + [f"#define M{i} M{i - 1} M{i - 1}" for i in range(1, 13)]
    assert codes("\n".join(lines) + "\nfloat a; M12\n" + MAIN) == []


def test_a_huge_decimal_literal_is_not_a_python_error() -> None:
    # Python refuses int() of more than 4,300 digits; the literal is simply too large
    src = "static const int k = " + "9" * 10_000 + ";\n" + MAIN
    assert all(c[0] == "E" for c in codes(src))


# -- files


def test_dev_zero_is_read_with_a_cap(tmp_path: Path) -> None:
    link = tmp_path / "zero.cg"
    link.symlink_to("/dev/zero")
    d = error(link)
    assert d.code == "E0005" and "too large" in d.message


def test_a_folder_is_not_a_file(tmp_path: Path) -> None:
    (tmp_path / "dir.cg").mkdir()
    d = error(tmp_path / "dir.cg")
    assert d.code == "E3002" and "folder" in d.message


def test_an_invalid_utf8_main_file_is_latin1(tmp_path: Path) -> None:
    path = tmp_path / "m.cg"
    path.write_bytes(b"// caf\xe9\n" + MAIN.encode())
    assert codes(path) == []
