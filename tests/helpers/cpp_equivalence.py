"""cgpy's preprocessor (``cgpy/frontend/cpp``) against pcpp (``pcpp_preprocess``): what the
lexer sees of each output, compared token by token.

``differences`` runs both on one text and returns what differs: the lexer's tokens (type and
text), each token's origin (file, line, column and end), the ``#pragma parameter`` list and the
diagnostics (code and position).  File names are compared as absolute paths (pcpp named a
diagnostic's file as it found it, relative to the working folder).  Known differences where cgc
sides with cgpy (docs/compatibility.md lists them) are told apart by ``KNOWN``: the test asserts
that every difference is one of them, and that each case is what cgc does.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

from helpers import pcpp_preprocess as reference

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import SourceRegistry
from cgpy.frontend import parser as P
from cgpy.frontend import preprocess as ours


def _lexed(text: str) -> list[tuple[str, str, int, int]] | tuple[str, int]:
    parser = P._parser()
    P._type_names.clear()
    P._type_names.update(P.find_type_names(P._COMMENTLESS_STRINGS.sub('""', text)))
    try:
        return [(t.type, str(t), t.start_pos, t.end_pos) for t in parser.tokens(text)]
    except Exception as e:  # a lexical error: where it is
        return ("LexError", getattr(e, "pos_in_stream", -1))


_NUMBER_STARTS = set("0123456789.")

#: what pcpp read otherwise than cgc, each with the pattern of the texts it shows in; cgc's
#: reading is the one cgpy follows (docs/compatibility.md, "The preprocessor"), and
#: tests/test_cpp.py has a case of each
PCPP_QUIRKS: dict[str, Callable[[str], object]] = {
    # pcpp replaced trigraphs (comments included); cgc has none
    "trigraph": re.compile(r"\?\?[=/'()!<>-]").search,
    # pcpp split lines where str.splitlines does (a form feed, a vertical tab, ...); for cgc
    # they are blanks
    "line end": re.compile("[\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029]").search,
    # pcpp stripped each line's trailing blanks before it lexed, so a backslash followed by
    # blanks spliced the lines; for cgc the backslash is a character of its own
    "backslash, blanks, line end": re.compile(r"\\[ \t]+(?:\n|\Z)").search,
    # a directive over several lines (a comment across a line end, a splice): pcpp placed its
    # diagnostics at the line of the token they were about, cgpy at the directive's #
    "directive over lines": re.compile(
        r"(?m)^[ \t]*#(?:[^\n]*\\\n|(?:[^\n/]|/(?!\*))*/\*(?:(?!\*/)[^\n])*\n)"
    ).search,
    # pcpp pasted with ## only in function-like macros; cgc (and C) in object-like ones too
    "## in an object-like macro": re.compile(
        r"(?m)^[ \t]*#[ \t]*define[ \t]+\w+(?![\w(])[^\n]*##"
    ).search,
    # an #ifdef or #ifndef with no name: both report it (E0001), pcpp then dropped the
    # directive (its #endif unmatched, W0006); cgc keeps the group, as cgpy does
    "#ifdef with no name": re.compile(r"(?m)^[ \t]*#[ \t]*ifn?def[ \t]*(?:/[/*].*)?$").search,
    # pcpp read a /* that is never closed as the characters / and *; cgc: C0121, E0060 here
    "open comment": lambda text: "/*" in text and text.find("*/", text.rfind("/*") + 2) < 0,
}


def quirks(text: str) -> list[str]:
    """The pcpp quirks ``text`` may show (where the two may differ for a known reason)."""
    return [name for name, found in PCPP_QUIRKS.items() if found(text)]


def _file(name: str) -> str:
    return os.path.abspath(name) if name and not name.startswith("<") else name


def _view(pre: Any, diags: DiagnosticBag) -> dict[str, Any]:
    toks = _lexed(pre.text)
    seen: dict[str, Any] = {"diagnostics": sorted(
        (d.code, _file(d.span.file), d.span.line, d.span.col) if d.span else (d.code,)
        for d in diags.items
    )}
    seen["unclosed"] = [
        (d.code, _file(d.span.file), d.span.line, d.span.col)
        for d in diags.items
        if d.span and "ends inside the arguments" in d.message
    ]
    seen["parameters"] = [
        (p.name, p.label, p.default, p.minimum, p.maximum, p.step,
         _file(p.span.file) if p.span else None, p.span.line if p.span else None)
        for p in pre.parameters
    ]  # fmt: skip
    if isinstance(toks, tuple):  # a lexical error: where it is in the source
        s = pre.span_at(toks[1])
        seen["tokens"] = (toks[0], _file(s.file), s.line, s.col)
        seen["origins"] = []
        return seen
    seen["tokens"] = [(kind, value) for kind, value, _, _ in toks]
    origins = []
    for _, value, a, b in toks:
        s = pre.span_at(a, b)
        # pcpp lexed a number as pieces ("1.5" as 1 . 5, each mapped to a macro's use): the
        # end of a number from an expansion was the end of its last piece there
        end = None if value[:1] in _NUMBER_STARTS else s.end_col
        origins.append((_file(s.file), s.line, s.col, s.end_line, end))
    seen["origins"] = origins
    return seen


class PcppFailed(Exception):
    """pcpp itself failed on the text (there is nothing to compare with)."""


class _Lines:
    """The source lines of the main text and of the files it includes (read when asked)."""

    def __init__(self, text: str, name: str):
        self.texts = {_file(name): text}

    def line(self, file: str, number: int) -> str:
        if file not in self.texts:
            try:
                self.texts[file] = Path(file).read_text(errors="replace")
            except OSError:
                self.texts[file] = ""
        lines = self.texts[file].split("\n")
        return lines[number - 1] if 0 < number <= len(lines) else ""


_NAME = re.compile(r"[A-Za-z_]\w*")
_INDENTED_IF = re.compile(r"[ \t]+#[ \t]*if")


def _pcpp_mapped_to_an_earlier_use(ours: tuple, pcpp: tuple, lines: _Lines) -> bool:
    """pcpp mapped a macro's expansion to the first blank after the last token that was not
    from an expansion: the second of two uses with nothing else between them (``K K``,
    ``F(a) G(b)``) mapped to the first, a use after a comment to the comment, a use on the line
    where an earlier use's arguments end to the line's start.  cgpy maps each to its own use:
    where ours is at a name and pcpp's earlier on the same line, ours is the right one."""
    if ours[:2] != pcpp[:2] or pcpp[2] >= ours[2]:
        return False
    return bool(_NAME.match(lines.line(ours[0], ours[1]), ours[2] - 1))


def run_both(
    text: str,
    name: str,
    defines: dict[str, str] | None = None,
    include_dirs: list[str] | None = None,
) -> tuple[dict[str, Any], dict[str, Any]]:
    """(cgpy's, pcpp's) views of one text."""
    d1 = DiagnosticBag()
    mine = _view(ours.preprocess(text, name, d1, SourceRegistry(), defines, include_dirs), d1)
    d2 = DiagnosticBag()
    try:
        theirs = _view(
            reference.preprocess(text, name, d2, SourceRegistry(), defines, include_dirs), d2
        )
    except RecursionError as e:  # pcpp recursed once per token of some expansions
        raise PcppFailed(str(e)) from None
    return mine, theirs


def differences(
    text: str,
    name: str,
    defines: dict[str, str] | None = None,
    include_dirs: list[str] | None = None,
) -> dict[str, tuple[Any, Any]]:
    """What differs between the two views: {part: (cgpy's, pcpp's)} for each part that does
    (for tokens and origins, the first index where they part and a few items from there)."""
    mine, theirs = run_both(text, name, defines, include_dirs)
    out: dict[str, tuple[Any, Any]] = {}
    lines = _Lines(text, name)
    if len(mine["origins"]) == len(theirs["origins"]):
        theirs["origins"] = [
            a if a != b and _pcpp_mapped_to_an_earlier_use(a, b, lines) else b
            for a, b in zip(mine["origins"], theirs["origins"], strict=True)
        ]
    for k, d in enumerate(theirs["diagnostics"]):
        # an indented #if left open: the old path missed pcpp's "Unterminated    #if" message
        # (it looked for "Unterminated #") and made it an error; cgc warns (C7102): W0006
        warned = ("W0006", *d[1:])
        if d[0] == "E0001" and len(d) == 4 and warned in mine["diagnostics"]:
            if _INDENTED_IF.match(lines.line(d[1], d[2])):
                theirs["diagnostics"][k] = warned
    theirs["diagnostics"].sort()
    for unclosed in mine["unclosed"]:
        # pcpp gave up without a word where the text ends inside a macro's arguments; cgc
        # reports it (C0106), as cgpy does
        if mine["diagnostics"].count(unclosed) > theirs["diagnostics"].count(unclosed):
            mine["diagnostics"].remove(unclosed)
    for key in ("tokens", "origins", "parameters", "diagnostics"):
        a, b = mine[key], theirs[key]
        if a == b:
            continue
        if key in ("tokens", "origins") and isinstance(a, list) and isinstance(b, list):
            pairs = enumerate(zip(a, b, strict=False))
            i = next((k for k, (x, y) in pairs if x != y), min(len(a), len(b)))
            out[key] = ((i, a[i : i + 4], len(a)), (i, b[i : i + 4], len(b)))
        else:
            out[key] = (a, b)
    return out
