"""The preprocessor's fast path: the tokens pcpp would give a text with nothing to preprocess.

Most programs (127 of the toolkit's 133 files, every lab program) have no directive at all.  For
such a text pcpp expands nothing: its output is the text's own tokens, block comments turned
into a blank and line comments into a newline.  Importing pcpp (with ply and its tables),
building its lexer and running its per-line machinery cost more than the rest of preprocessing,
so ``plain_tokens`` makes those tokens itself, where it can be sure that they are pcpp's:

* outside comments, the text has only names, integers, blanks, newlines and operator and
  punctuation characters: no ``#`` (no directive), no backslash (no line splice), no quote (no
  string or character literal, which count their lines their own way), no character pcpp's
  lexer has no rule for (``@``, a non-ASCII letter); inside comments anything goes, as in pcpp,
  whose comments swallow them;
* nowhere a ``??`` (pcpp replaces trigraphs before it lexes, comments included), a ``__`` (a
  built-in macro: ``__LINE__``, ``__FILE__``, ...), or a character that ``str.splitlines``
  takes for a line end besides the newline (pcpp splits its lines with it);
* no macro is defined from outside (``-D``).

Anything else goes through pcpp (``plain_tokens`` returns None where it meets such a character).
``plain_output`` is what ``preprocess`` makes of those tokens, made in the same pass.
Each token has what ``preprocess`` reads of pcpp's: its type (blanks are told apart, the rest
is ``CPP_TOKEN``), value, line number and ``lexpos``, which, as pcpp's, counts in the text with
each line's trailing blanks removed.  ``tests/test_preprocess.py`` compares the two paths
over the corpus and over generated operator soup.
"""

from __future__ import annotations

import os
import re

#: characters ``str.splitlines`` ends a line at, other than the newline
_OTHER_LINE_ENDS = re.compile("[\r\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029]")

#: pcpp's tokens over those characters, in the order its lexer tries them: blanks (a run of
#: spaces and tabs, or one newline), comments, integers (its floats never match first: "1.5" is
#: three tokens there too), names, then operators (the longest first; its "^=" never matches);
#: anything else is ``other``, which sends the text to pcpp
_TOKEN = re.compile(
    r"(?P<ws>[ \t]+|\n)"
    r"|(?P<block>/\*[\s\S]*?\*/)"
    r"|(?P<line>//[^\n]*)"
    r"|(?P<int>(?:0[xX][0-9a-fA-F]+|[0-9]+)(?:[uU][lL]|[lL][uU]|[uU]|[lL])?)"
    r"|(?P<name>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<op><<=|>>=|\|\||\+\+|--|->|&&|<<|>>|[-+*/%&|=!<>]=?|[\^~?()\[\]{}.,;:])"
    r"|(?P<other>[\s\S])"
)


class PlainToken:
    """One token, with the attributes of pcpp's that ``preprocess`` reads."""

    __slots__ = ("type", "value", "lineno", "lexpos", "source")

    def __init__(self, type_: str, value: str, lineno: int, lexpos: int, source: str):
        self.type = type_
        self.value = value
        self.lineno = lineno
        self.lexpos = lexpos
        self.source = source


def is_plain(text: str, defines: dict[str, str] | None) -> bool:
    """Whether ``plain_tokens`` may be asked for ``text`` (it may still answer None)."""
    return (
        not defines
        and "__" not in text
        and "??" not in text
        and _OTHER_LINE_ENDS.search(text) is None
    )


def pcpp_source_name(name: str) -> str:
    """The name pcpp gives its tokens' ``source`` for the main file ``name``: its absolute
    path, made relative to the working folder where it lies under it."""
    if not name:
        return ""
    absolute = os.path.abspath(name)
    rewritten = re.sub(re.escape(os.path.abspath("") + os.sep) + "(.*)", "\\1", absolute)
    if rewritten != absolute and os.sep != "/":  # pragma: no cover - not on POSIX
        rewritten = rewritten.replace(os.sep, "/")
    return rewritten


def plain_tokens(text: str, source: str) -> list[PlainToken] | None:
    """pcpp's output tokens for a text that ``is_plain``, or None where the text needs pcpp
    after all; ``source`` as ``pcpp_source_name``."""
    lexed = "\n".join(line.rstrip() for line in text.splitlines())
    out: list[PlainToken] = []
    lineno = 1
    open_line = False  # tokens since the last newline of the text (a line comment's is not one)
    for m in _TOKEN.finditer(lexed):
        kind = m.lastgroup
        value = m.group()
        open_line = True
        if kind == "ws":
            out.append(PlainToken("CPP_WS", value, lineno, m.start(), source))
            if value == "\n":
                lineno += 1
                open_line = False
        elif kind == "block":
            out.append(PlainToken("CPP_WS", " ", lineno, m.start(), source))
            lineno += value.count("\n")
        elif kind == "line":
            out.append(PlainToken("CPP_WS", "\n", lineno, m.start(), source))
        elif kind == "other":
            return None
        else:
            out.append(PlainToken("CPP_TOKEN", value, lineno, m.start(), source))
    if open_line:  # pcpp ends the last line with a newline where the text does not
        last = out[-1]
        out.append(PlainToken("CPP_WS", "\n", last.lineno, last.lexpos, source))
    return out


class PlainOutput:
    """What ``preprocess`` makes of ``plain_tokens``' tokens: the output text, each token's
    offset in it and origin (file, line, column), how many tokens pcpp would have given
    (blanks counted, for the token limit) and the line of the first that is not a blank."""

    __slots__ = ("text", "offsets", "origins", "count", "first_line")

    def __init__(
        self,
        text: str,
        offsets: list[int],
        origins: list[tuple[str, int, int]],
        count: int,
        first_line: int | None,
    ):
        self.text = text
        self.offsets = offsets
        self.origins = origins
        self.count = count
        self.first_line = first_line


def plain_output(text: str, shown: str) -> PlainOutput | None:
    """``plain_tokens(text, ...)`` run through ``preprocess``'s loop in one pass, without a
    token object each (a blank becomes one space or its newline, each token keeps its place;
    tokens are never apart without a blank between them, so no space is ever added); the
    origins name the file ``shown``.  None where ``plain_tokens`` gives None.
    ``tests/test_preprocess.py`` compares the result with pcpp's."""
    lexed = "\n".join(line.rstrip() for line in text.splitlines())
    parts: list[str] = []
    offsets: list[int] = []
    origins: list[tuple[str, int, int]] = []
    pos = 0
    lineno = 1
    line_start = 0  # where the line of ``lineno`` starts in ``lexed``: columns count from it
    count = 0
    first_line: int | None = None
    open_line = False  # as plain_tokens'
    for m in _TOKEN.finditer(lexed):
        kind = m.lastgroup
        count += 1
        open_line = True
        if kind == "ws":
            if m.group() == "\n":
                parts.append("\n")
                lineno += 1
                line_start = m.end()
                open_line = False
            else:
                parts.append(" ")
            pos += 1
        elif kind == "block":
            parts.append(" ")
            pos += 1
            value = m.group()
            newlines = value.count("\n")
            if newlines:
                lineno += newlines
                line_start = m.start() + value.rindex("\n") + 1
        elif kind == "line":
            parts.append("\n")
            pos += 1
        elif kind == "other":
            return None
        else:
            value = m.group()
            if first_line is None:
                first_line = lineno
            offsets.append(pos)
            origins.append((shown, lineno, m.start() - line_start + 1))
            parts.append(value)
            pos += len(value)
    if open_line:  # pcpp ends the last line with a newline where the text does not
        count += 1
        parts.append("\n")
    return PlainOutput("".join(parts), offsets, origins, count, first_line)
