"""A file as the preprocessor reads it, and the text after a macro's use as its expansion
reads it: names, a forward line counter, the patterns that find a file's structure."""

from __future__ import annotations

import os
import re

from cgpy.frontend.cpp.lex import BY_GROUP, NO_HIDE, TOKEN, Token
from cgpy.frontend.cpp.macros import Source

#: what ends the plain text between two places of interest: a directive (``#`` first on its
#: line, the newline before it included), a comment, a string or character literal, a line
#: splice
STRUCT = re.compile(r"\n[ \t]*#|/\*|//|\"|'|\\\n")
#: a ``//`` comment, and those of the lines after it that hold only blanks before a ``//``
#: comment (crt-royale's headers are a third comments, most in such runs of lines)
COMMENT_LINES = re.compile(r"//[^\n]*(?:\n[ \t]*//[^\n]*)*")
#: a directive on a text's first line (``STRUCT`` finds one after a newline: a pattern whose
#: every branch starts with a character is searched for by the engine's fast scan, where
#: ``^[ \t]*#`` with ``re.M`` is tried at every place, a fifth of a large include tree's time)
FIRST_DIRECTIVE = re.compile(r"[ \t]*#")
#: a conditional directive's line as ``STRUCT`` finds a directive and ``scan``'s skipped group
#: reads its name (``[ \t\f\v]*`` and a whole name): a skipped group's next place of interest,
#: where no ``/*`` and no ``\\`` lies before it.  Those are what can hide a line's ``#`` from
#: ``STRUCT``, make one where the line has none, or make a name of two lines' text (a block
#: comment; a splice, also one inside a literal, the only way a literal reaches past its line);
#: without them ``//`` comments and literals end on their own line, a literal's ``//`` or a
#: comment's quote changes nothing before the ``#``, and the other directives' lines are passed
#: over whatever they hold (a ``//`` or a quote right after the ``#`` makes no name)
CONDITIONAL_AHEAD = re.compile(
    r"\n[ \t]*#[ \t\f\v]*(?:if|ifdef|ifndef|elif|else|endif)(?!\w)"
)
STRING = re.compile(r"\"(?:[^\"\\\n]|\\[\s\S])*\"|'(?:[^'\\\n]|\\[\s\S])*'")
#: the parts of a directive's line: plain text, comments, literals, splices
_DIRPART = re.compile(
    r"[^\n/\"'\\]+|/\*[\s\S]*?(?:\*/|\Z)|//[^\n]*|\"(?:[^\"\\\n]|\\[\s\S])*\""
    r"|'(?:[^'\\\n]|\\[\s\S])*'|\\\n|[/\"'\\]"
)
#: what makes a directive's line more than its text: a comment, a splice (a literal is
#: copied as it is: only a ``/`` or a ``\\`` inside one makes it count, for the comment it
#: hides or the splice it holds)
SPECIAL = re.compile(r"[/\\]")
#: blanks (comments and splices included) before a function-like macro's ``(``
_BLANKS = re.compile(r"(?:[ \t\f\v\n]+|/\*[\s\S]*?(?:\*/|\Z)|//[^\n]*|\\\n)*")



def found_name(name: str, cwd: str | None = None) -> str:
    """A file's name as found (``__FILE__``, and an include's name in origins): its absolute
    path, relative to the working folder where it lies under it (pcpp's naming, kept);
    ``cwd``: the working folder, where the caller has read it (``absolute``)."""
    if not name:
        return ""
    full = absolute(name, cwd)
    here = absolute("", cwd) + os.sep
    return full[len(here) :] if full.startswith(here) else full


def absolute(path: str, cwd: str | None = None) -> str:
    """``os.path.abspath(path)``; on POSIX with ``cwd`` the working folder as the caller read
    it with ``os.getcwd()`` (abspath's own reading, one system call each, was a few percent of
    a libretro program's preprocessing: an include takes ~4)."""
    if cwd is None or os.name != "posix":
        return os.path.abspath(path)
    return os.path.normpath(path if path.startswith("/") else os.path.join(cwd, path))


class File:
    """One file being read: its text, names and a forward line counter."""

    __slots__ = ("text", "ascii", "shown", "raw", "base", "folder", "_pos", "_line")

    def __init__(self, text: str, shown: str, raw: str, base: int, folder: str):
        self.text = text
        self.ascii = text.isascii()  # (most are: names are then found by an ASCII pattern)
        self.shown = shown  # the name origins and diagnostics use
        self.raw = raw  # the name as found (``__FILE__``)
        self.base = base  # added to offsets for tokens' ``at``
        self.folder = folder
        self._pos = 0
        self._line = 1

    def line(self, pos: int) -> int:
        if pos >= self._pos:
            self._line += self.text.count("\n", self._pos, pos)
        else:
            self._line -= self.text.count("\n", pos, self._pos)
        self._pos = pos
        return self._line

    def col(self, pos: int) -> int:
        return pos - self.text.rfind("\n", 0, pos)


class TextSource(Source):
    """The tokens after a macro's use, read from the file as the expansion asks for them."""

    __slots__ = ("text", "pos", "end", "base", "kept")

    def __init__(self, text: str, pos: int, end: int, base: int):
        self.text = text
        self.pos = pos
        self.end = end
        self.base = base
        self.kept: tuple[int, int] | None = None  # a stretch to copy as it is (``keep``)

    def next(self) -> Token | None:
        m = TOKEN.match(self.text, self.pos, self.end)
        if m is None:
            return None
        self.pos = m.end()
        return (BY_GROUP[m.lastindex], m.group(), self.base + m.start(), NO_HIDE)  # type: ignore[index]

    def mark(self) -> int:
        return self.pos

    def keep(self, mark: int) -> None:
        self.kept = (mark, self.pos)

    def lparen(self) -> bool:
        p = _BLANKS.match(self.text, self.pos, self.end).end()  # type: ignore[union-attr]
        if p < self.end and self.text[p] == "(":
            self.pos = p + 1
            return True
        return False


def directive_line(text: str, p: int) -> tuple[int, str, int]:
    """Where the directive whose name starts at ``p`` ends (after its newline), its text
    there (comments a blank, line splices removed), and where a comment that the file ends
    inside starts (-1: none).  Asked of a line with a ``/`` or a backslash (``SPECIAL``):
    the scanner takes any other line as it is, which is what this gives for it."""
    n = len(text)
    open_at = -1
    parts: list[str] = []
    match = _DIRPART.match
    while p < n and text[p] != "\n":
        m = match(text, p)
        g = m.group()  # type: ignore[union-attr]
        c = g[0]
        if c == "/" and len(g) > 1:
            parts.append(" ")
            if g[1] == "*" and not g.endswith("*/"):
                open_at = p
        elif c == "\\" and g == "\\\n":
            pass
        else:
            parts.append(g)
        p = m.end()  # type: ignore[union-attr]
    return min(p + 1, n), "".join(parts), open_at
