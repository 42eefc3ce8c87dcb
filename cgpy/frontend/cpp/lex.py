"""The preprocessor's tokens: one regular expression, tokens as plain tuples.

A token is ``(kind, value, at, hide)``: ``at`` is a number unique to where the token was read
(a file's or a definition's base plus the offset), so that two tokens that were next to each
other in the source can be told from two that only end up next to each other (``-`` from one
macro and ``-1`` from another must not become ``--1``); ``-1`` for a token made by ``#`` or
``##``.  ``hide`` is the set of macro names the token came out of (C99's hide set).
"""

from __future__ import annotations

import re
from itertools import accumulate

# token kinds
ID, NUM, STR, PUNCT, WS, NL, OTHER, PLACEMARKER = range(8)

Token = tuple[int, str, int, frozenset[str]]
NO_HIDE: frozenset[str] = frozenset()

#: the preprocessing tokens as cgc reads them: a number is digits with an optional fraction
#: and nothing more (cgc's ``-E`` turns ``1.0f`` into ``1.02`` where ``f`` is a macro for 2,
#: ``0x1F`` into ``06`` where ``x1F`` is one: a letter after the digits starts a name, C's
#: pp-numbers are not cgc's), strings and character literals whole; a block comment or a line
#: splice is a blank
TOKEN = re.compile(
    r"(?P<ws>[ \t\f\v]+|/\*[\s\S]*?(?:\*/|\Z)|//[^\n]*|\\\n)"
    r"|(?P<nl>\n)"
    r"|(?P<id>[A-Za-z_]\w*)"
    r"|(?P<num>[0-9]+(?:\.[0-9]*)?|\.[0-9]+)"
    r"|(?P<str>\"(?:[^\"\\\n]|\\[\s\S])*\"|'(?:[^'\\\n]|\\[\s\S])*')"
    r"|(?P<punct>##|<<=|>>=|\.\.\.|->|\+\+|--|<<|>>|&&|\|\||\^\^|[-+*/%&|^<>=!]=|[-+*/%&|^~!<>=?:;,.()\[\]{}#])"
    r"|(?P<other>[\s\S])"
)

_KINDS = {"ws": WS, "nl": NL, "id": ID, "num": NUM, "str": STR, "punct": PUNCT, "other": OTHER}
#: the kinds by group number (``lastindex``: the groups above are TOKEN's only groups)
BY_GROUP = [-1] * (TOKEN.groups + 1)
for _name, _number in TOKEN.groupindex.items():
    BY_GROUP[_number] = _KINDS[_name]
assert TOKEN.groups == len(_KINDS)

#: characters that glue into one token when two tokens meet without a blank (the classes
#: pcpp's output used: a word or number, an operator)
WORD_CHARS = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.")
OP_CHARS = frozenset("+-*/%<>=!&|^~#")


#: ``TOKEN`` without its groups: ``findall`` then gives the tokens' texts alone, a quarter of
#: the cost of a match object each (the tokens tile the text: every branch takes at least one
#: character, and ``other`` any)
_TEXTS = re.compile(re.sub(r"\(\?P<\w+>", "(?:", TOKEN.pattern))
assert _TEXTS.groups == 0
#: a token's kind by its first character, where that alone tells it (-1: it does not)
_BY_FIRST: dict[str, int] = {c: ID for c in "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ_"}
_BY_FIRST.update({c: NUM for c in "0123456789"})
_BY_FIRST.update({c: WS for c in " \t\f\v"})
_BY_FIRST.update({c: PUNCT for c in "-+*%&|^~!<>=?:;,()[]{}#"})
_BY_FIRST.update({"\n": NL, "/": -1, ".": -1, "\\": -1, '"': -1, "'": -1})


def _kind(value: str) -> int:
    """The kind of a token whose first character does not tell it (``_BY_FIRST``)."""
    c = value[0]
    if c == "/":
        return WS if value[1:2] in ("/", "*") else PUNCT  # a comment, or ``/``, ``/=``
    if c == ".":
        return NUM if value[1:2].isdigit() else PUNCT  # ``.5``, or ``.``, ``...``
    if c == "\\":
        return WS if value == "\\\n" else OTHER  # a splice, or a lone backslash
    return STR if len(value) > 1 else OTHER  # a literal, or a quote without its end


def tokens(text: str, base: int, start: int = 0, end: int | None = None) -> list[Token]:
    """The tokens of ``text[start:end]``, blanks included (a run of blanks or a comment one
    ``WS`` token; a newline ``NL``): ``TOKEN``'s, each kind told by its text."""
    values = _TEXTS.findall(text, start, len(text) if end is None else end)
    kinds = _BY_FIRST
    ats = accumulate(map(len, values), initial=base + start)  # (one more: the end)
    return [
        (k if (k := kinds.get(v[0], OTHER)) >= 0 else _kind(v), v, at, NO_HIDE)
        for v, at in zip(values, ats, strict=False)
    ]


def clash(a: str, b: str) -> bool:
    """Whether text ending in ``a`` and text starting with ``b`` would lex as one token."""
    return (a in WORD_CHARS and b in WORD_CHARS) or (a in OP_CHARS and b in OP_CHARS)
