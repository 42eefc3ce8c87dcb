"""The LALR runtime (cgpy/frontend/lalr.py) against Lark, and its table cache (tables.py).

The runtime must build Lark's trees exactly: same rule names, children, tokens and positions;
and reject what Lark rejects at the same token with the same expected terminals.  The cache must
never be trusted when it is for another grammar, damaged or cut short, and must not be needed
where it cannot be written.
"""

from __future__ import annotations

import copy
import os
from pathlib import Path
from typing import Any

import pytest

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import SourceRegistry
from cgpy.frontend import lalr, tables
from cgpy.frontend import parser as P
from cgpy.frontend.preprocess import preprocess

ROOT = Path(__file__).resolve().parent.parent
TOOLKIT = Path("/usr/share/doc/nvidia-cg-doc/examples/OpenGL")
GRAMMAR = P.grammar_path().read_text()


@pytest.fixture(scope="module")
def data() -> dict[str, Any]:
    return tables.build(GRAMMAR)


@pytest.fixture(scope="module")
def lark_parser() -> Any:
    """Lark's own parser of the grammar, with the options cgpy's tables are built with."""
    from lark import Lark

    def retype(tok: Any) -> Any:
        if tok.value in P._type_names:
            tok.type = "TYPE_NAME"
        return tok

    return Lark(
        GRAMMAR,
        parser="lalr",
        lexer="basic",
        propagate_positions=True,
        lexer_callbacks={"NAME": retype},
        cache=True,
    )


def _names(text: str) -> None:
    P._type_names.clear()
    P._type_names.update(P.find_type_names(P._COMMENTLESS_STRINGS.sub('""', text)))


def _ours(data: dict[str, Any]) -> lalr.Parser:
    return lalr.Parser(data, lambda v: "TYPE_NAME" if v in P._type_names else None)


def _same(a: Any, b: Any, where: str = "") -> None:
    from lark import Token, Tree

    if isinstance(a, Token):
        assert type(b) is lalr.Token, where
        assert (a.type, str(a), a.start_pos, a.end_pos) == (b.type, str(b), b.start_pos, b.end_pos)
    elif isinstance(a, Tree):
        assert type(b) is lalr.Tree and a.data == b.data, (where, a.data, b)
        assert a.meta.empty == b.meta.empty, where
        if not a.meta.empty:
            assert (a.meta.start_pos, a.meta.end_pos) == (b.meta.start_pos, b.meta.end_pos), where
        assert len(a.children) == len(b.children), (where, a.data)
        for i, (x, y) in enumerate(zip(a.children, b.children, strict=True)):
            _same(x, y, f"{where}/{a.data}[{i}]")
    else:
        assert a is None and b is None, where


def _preprocessed(path: Path) -> str | None:
    diags = DiagnosticBag()
    pre = preprocess(path.read_text(errors="replace"), str(path), diags, SourceRegistry())
    return None if diags.has_errors else pre.text


def _check(data: dict[str, Any], text: str, lark_parser: Any) -> None:
    from lark.exceptions import UnexpectedCharacters, UnexpectedToken

    _names(text)
    try:
        theirs = lark_parser.parse(text)
    except UnexpectedToken as e:
        with pytest.raises(lalr.ParseError) as mine:
            _ours(data).parse(text)
        assert mine.value.token.start_pos == e.token.start_pos
        assert mine.value.token.type == e.token.type and mine.value.expected == e.expected
        return
    except UnexpectedCharacters as e:
        with pytest.raises(lalr.LexError) as lex:
            _ours(data).parse(text)
        assert lex.value.pos_in_stream == e.pos_in_stream
        return
    _same(theirs, _ours(data).parse(text))


LAB = sorted((ROOT / "shaders_cg").rglob("*.cg"))
SLICE = sorted(TOOLKIT.rglob("*.cg"))[::6] if TOOLKIT.is_dir() else []


@pytest.mark.parametrize("path", LAB + SLICE, ids=lambda p: p.name)
def test_same_trees_as_lark(data: dict[str, Any], path: Path, lark_parser: Any):
    text = _preprocessed(path)
    if text is None:
        pytest.skip("does not preprocess")
    _check(data, text, lark_parser)


@pytest.mark.slow
def test_same_trees_as_lark_over_the_toolkit(data: dict[str, Any], lark_parser: Any):
    if not TOOLKIT.is_dir():
        pytest.skip("the Cg Toolkit examples are not installed")
    for path in sorted(TOOLKIT.rglob("*.cg")):
        text = _preprocessed(path)
        if text is not None:
            _check(data, text, lark_parser)


@pytest.mark.parametrize(
    "text",
    [
        "float4 main() : COLOR { return 1 }",  # a ';' missing
        "float4 main() : COLOR { return float4(1, 2, 3, 4); ",  # end of file
        "float4 main() : COLOR { return @; }",  # no terminal
        "struct S { float a; }; S f(S s) { s.a = (1 ? 2 : 3); return s; }",
        "float x[] = { 1, 2, }; void main(out float4 c : COLOR) { c = x[0].xxxx; }",
    ],
)
def test_errors_and_edge_cases_agree(data: dict[str, Any], text: str, lark_parser: Any):
    _check(data, text, lark_parser)


# ----------------------------------------------------------------------------- the cache


@pytest.fixture
def counted(monkeypatch: pytest.MonkeyPatch, data: dict[str, Any]) -> list[str]:
    built: list[str] = []

    def build(text: str) -> dict[str, Any]:
        built.append(text)
        return copy.deepcopy(data)

    monkeypatch.setattr(tables, "build", build)
    return built


def test_cache_is_written_then_read(tmp_path: Path, counted: list[str]):
    first = tables.load(GRAMMAR, tmp_path)
    assert len(counted) == 1 and len(list(tmp_path.iterdir())) == 1
    again = tables.load(GRAMMAR, tmp_path)
    assert len(counted) == 1 and again == first


def test_another_grammar_is_rebuilt(tmp_path: Path, counted: list[str]):
    tables.load(GRAMMAR, tmp_path)
    changed = GRAMMAR + "\n// one more comment\n"
    tables.load(changed, tmp_path)
    assert counted == [GRAMMAR, changed]


def test_a_file_for_another_key_under_the_same_name_is_rebuilt(tmp_path: Path, counted):
    path = tables.cache_file(GRAMMAR, tmp_path)
    assert path is not None
    path.write_bytes(tables.encode("0" * 64 + "-f1", {"format": lalr.FORMAT, "key": "x"}))
    tables.load(GRAMMAR, tmp_path)
    assert len(counted) == 1
    assert tables.decode(tables.grammar_key(GRAMMAR), path.read_bytes()) is not None


@pytest.mark.parametrize("damage", ["flip", "truncate", "empty", "garbage"])
def test_a_damaged_cache_is_rebuilt(tmp_path: Path, counted: list[str], damage: str):
    tables.load(GRAMMAR, tmp_path)
    path = tables.cache_file(GRAMMAR, tmp_path)
    assert path is not None
    blob = bytearray(path.read_bytes())
    if damage == "flip":
        blob[len(blob) // 2] ^= 0x40
    elif damage == "truncate":
        del blob[len(blob) - 100 :]
    elif damage == "empty":
        blob.clear()
    else:
        blob[:] = os.urandom(len(blob))
    path.write_bytes(bytes(blob))
    assert tables.decode(tables.grammar_key(GRAMMAR), bytes(blob)) is None
    assert tables.load(GRAMMAR, tmp_path)["format"] == lalr.FORMAT
    assert len(counted) == 2
    assert tables.decode(tables.grammar_key(GRAMMAR), path.read_bytes()) is not None  # rewritten


def test_a_cache_folder_that_cannot_be_written(tmp_path: Path, counted: list[str]):
    blocked = tmp_path / "file-not-folder"
    blocked.write_text("")
    loaded = tables.load(GRAMMAR, blocked / "cgpy")  # mkdir fails: NotADirectoryError
    assert loaded["format"] == lalr.FORMAT and len(counted) == 1


def test_the_cache_folder_follows_the_environment(monkeypatch: pytest.MonkeyPatch):
    monkeypatch.setenv("CGPY_CACHE_DIR", "/x/y")
    assert tables.cache_dir() == Path("/x/y")
    monkeypatch.delenv("CGPY_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", "/c")
    assert tables.cache_dir() == Path("/c/cgpy")
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", "/h")
    assert tables.cache_dir() == Path("/h/.cache/cgpy")


def test_tables_of_another_format_are_refused(data: dict[str, Any]):
    with pytest.raises(ValueError):
        lalr.Parser({**data, "format": lalr.FORMAT + 1}, lambda v: None)
