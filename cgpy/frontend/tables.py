"""The parse tables of ``cg.lark``: built once by Lark, cached on disk, checked when loaded.

``load(grammar_text)`` returns the data ``cgpy.frontend.lalr.Parser`` runs.  The cache file is
named after the SHA-256 of the grammar text and ``FORMAT`` (the shape of the data), and holds
that key again with a SHA-256 of its payload: a file for another grammar, from an older cgpy,
cut short or damaged, is noticed, never trusted, and built again.  It lives in
``$CGPY_CACHE_DIR``, else ``$XDG_CACHE_HOME/cgpy``, else ``~/.cache/cgpy``; where none of
them can be written (a read-only home, a sandbox) the tables are built in memory for the
process and nothing is written.  Building imports Lark; loading a good cache does not.
"""

from __future__ import annotations

import marshal
import os
import sys

from cgpy.core.cache import cache_dir as cache_dir
from cgpy.core.cache import folder as cache_folder
from cgpy.core.cache import sha256
from cgpy.core.diagnostics import CgError
from cgpy.core.files import write_atomically
from cgpy.frontend.lalr import FORMAT

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from pathlib import Path
    from typing import Any

MAGIC = b"cgpy-lalr\n"


def grammar_key(grammar_text: str) -> str:
    """What a cache must have been built from: the grammar's hash and the tables' format."""
    digest = sha256(grammar_text.encode()).hexdigest()
    return f"{digest}-f{FORMAT}"


def _file(grammar_text: str, folder: str | os.PathLike[str] | None = None) -> str | None:
    """``cache_file`` as a string (no ``pathlib`` on the compile path)."""
    where = os.fspath(folder) if folder is not None else cache_folder()
    if where is None:
        return None
    # the format in the name too: cgpy versions that read other formats keep their own files
    # (sharing one, each would rebuild it whenever the other had written it)
    return os.path.join(where, f"cg-lalr-{grammar_key(grammar_text)[:16]}-f{FORMAT}.bin")


def cache_file(grammar_text: str, folder: Path | None = None) -> Path | None:
    """The cache file for ``grammar_text`` in ``folder`` (default: cgpy's cache folder)."""
    found = _file(grammar_text, folder)
    if found is None:
        return None
    from pathlib import Path

    return Path(found)


def encode(key: str, data: dict[str, Any]) -> bytes:
    payload = marshal.dumps(data)
    header = f"{key}\n{sha256(payload).hexdigest()}\n".encode()
    return MAGIC + header + payload


def decode(key: str, blob: bytes) -> dict[str, Any] | None:
    """The tables in ``blob`` if it is a whole, undamaged cache for ``key``; else None."""
    if not blob.startswith(MAGIC):
        return None
    lines = blob[len(MAGIC) :].split(b"\n", 2)
    if len(lines) != 3 or lines[0].decode(errors="replace") != key:
        return None
    payload = lines[2]
    if sha256(payload).hexdigest().encode() != lines[1]:
        return None
    try:
        data = marshal.loads(payload)
    except (ValueError, EOFError, TypeError):
        return None
    if not isinstance(data, dict) or data.get("format") != FORMAT or data.get("key") != key:
        return None
    return data


def load(grammar_text: str, folder: Path | None = None) -> dict[str, Any]:
    """The tables for ``grammar_text``: from the cache when it is good, else built (and cached
    where the cache folder can be written)."""
    key = grammar_key(grammar_text)
    path = _file(grammar_text, folder)
    if path is not None:
        try:
            with open(path, "rb") as f:
                data = decode(key, f.read())
        except OSError:
            data = None
        if data is not None:
            return data
    data = build(grammar_text)
    data["key"] = key
    if path is not None:
        try:
            write_atomically(path, encode(key, data))
        except (OSError, CgError):  # E3004: the folder cannot be made or written
            pass  # this process keeps the tables in memory
    return data


def build(grammar_text: str) -> dict[str, Any]:
    """Ask Lark for its LALR parser of ``grammar_text`` and keep what it is made of.

    Raises ``ValueError`` if Lark's parser has a part this runtime does not reproduce (the
    caller then parses with Lark itself)."""
    from lark import Lark, __version__
    from lark.lexer import CallChain, PatternStr, UnlessCallback
    from lark.parse_tree_builder import (
        ChildFilterLALR,
        ChildFilterLALR_NoPlaceholders,
        ExpandSingleChild,
        PropagatePositions,
    )
    from lark.parsers.lalr_analysis import Shift

    lark = Lark(
        grammar_text,
        parser="lalr",
        lexer="basic",
        propagate_positions=True,
        lexer_callbacks={"NAME": lambda t: t},
    )
    lexer = lark.parser.lexer
    scanner = lexer.scanner
    if len(scanner._mres) != 1:
        raise ValueError("the lexer needs more than one combined pattern")
    keywords: dict[str, dict[str, str]] = {}
    for name, cb in lexer.callback.items():
        if isinstance(cb, CallChain):
            if name != "NAME":
                raise ValueError(f"a user callback on {name}")
            cb = cb.callback1
        if not isinstance(cb, UnlessCallback):
            if name == "NAME":
                continue
            raise ValueError(f"an unknown lexer callback on {name}")
        words: dict[str, str] = {}
        for t in cb.scanner.terminals:
            if not isinstance(t.pattern, PatternStr) or t.pattern.flags:
                raise ValueError(f"a keyword {t.name} with flags")
            words[str(t.pattern.value)] = str(t.name)
        keywords[str(name)] = words
    table = lark.parser.parser.parser.parse_table
    callbacks = lark.parser.parser.parser.callbacks
    symbols: list[str] = []
    index: dict[str, int] = {}
    rule_index: dict[Any, int] = {}
    rules: list[tuple[str, str, int, list[tuple[int, int, int]], int, int]] = []
    expansions: list[list[str]] = []  # each rule's symbols, by name

    def sym(name: str) -> int:
        name = sys.intern(str(name))  # Lark's names are Tokens; marshal takes plain types
        if name not in index:
            index[name] = len(symbols)
            symbols.append(name)
        return index[name]

    def rule_of(rule: Any) -> int:
        if rule not in rule_index:
            rule_index[rule] = len(rules)
            rules.append(_shape(rule, callbacks[rule]))
            expansions.append([symbols[sym(s.name)] for s in rule.expansion])
        return rule_index[rule]

    def _shape(rule: Any, f: Any) -> tuple[str, str, int, list[tuple[int, int, int]], int, int]:
        if not isinstance(f, PropagatePositions) or f.node_filter is not None:
            raise ValueError(f"rule {rule} builds without positions")
        f = f.node_builder
        keep = [(i, 0, 0) for i in range(len(rule.expansion))]
        tail = 0
        if isinstance(f, ChildFilterLALR):
            keep = [(i, int(x), n) for i, x, n in f.to_include]
            tail = f.append_none
            f = f.node_builder
        elif isinstance(f, ChildFilterLALR_NoPlaceholders):
            keep = [(i, int(x), 0) for i, x in f.to_include]
            f = f.node_builder
        expand1 = 0
        if isinstance(f, ExpandSingleChild):
            expand1 = 1
            f = f.node_builder
        name = getattr(f, "args", (None,))[0]
        if not isinstance(name, str) or getattr(f, "keywords", None):
            raise ValueError(f"rule {rule} builds something other than a tree")
        return str(name), str(rule.origin.name), len(rule.expansion), keep, tail, expand1

    # rows keyed by the symbols' names, as the runtime reads them (one string object per name,
    # which marshal writes once and refers back to: loading needs no conversion)
    states: list[dict[str, int]] = []
    for state in range(len(table.states)):
        row: dict[str, int] = {}
        for symbol, (action, arg) in table.states[state].items():
            row[symbols[sym(symbol)]] = arg if action is Shift else -rule_of(arg) - 1
        states.append(row)
    if sorted(table.states) != list(range(len(table.states))):
        raise ValueError("parse states are not numbered 0..n-1")
    terminals = sorted({str(t.name) for t in lexer.terminals} | {"$END"})
    return {
        "format": FORMAT,
        "lark": __version__,
        "pattern": str(scanner._mres[0].pattern),
        "flags": int(scanner._mres[0].flags),
        "ignore": sorted(str(t) for t in lexer.ignore_types),
        "keywords": keywords,
        "terminals": terminals,
        "symbols": symbols,
        "states": states,
        "rules": rules,
        "expansions": expansions,
        "start": table.start_states["start"],
        "end": table.end_states["start"],
    }
