"""A small LALR(1) runtime for Lark's tables: parsing without importing or building Lark.

Lark builds the parser from ``cg.lark`` (about a second, plus ~60 ms to import Lark and ~50 ms
to load its own cache).  ``cgpy.frontend.tables`` asks Lark once for what its LALR parser and
basic lexer are made of (the terminals' combined pattern, the keyword table, the parse table,
and for each rule how its tree is shaped) and keeps that as plain data; this module runs it.

The trees it builds have the shape and the positions of Lark's (``Tree.data``, ``.children``,
``.meta.start_pos/end_pos/empty``; ``Token`` is a ``str`` with ``.type``, ``.value``,
``.start_pos`` and ``.end_pos``), with ``maybe_placeholders``, ``?rule`` inlining, ``_rule``
splicing, filtered anonymous tokens and ``propagate_positions`` as Lark has them, so the tree
builder in ``cgpy.frontend.parser`` reads either.  ``tests/test_lalr.py`` checks that the two
agree, tree for tree and position for position, over the corpus.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Collection
from typing import Any

#: the format of the tables this runtime reads; ``tables.FORMAT`` writes the same number
FORMAT = 2


class Token(str):
    """A token: its text, its terminal's name (``type``) and its offsets in the parsed text."""

    type: str
    start_pos: int
    end_pos: int

    def __new__(cls, type_: str, value: str, start_pos: int, end_pos: int) -> Token:
        self = super().__new__(cls, value)
        self.type = type_
        self.start_pos = start_pos
        self.end_pos = end_pos
        return self

    @property
    def value(self) -> str:
        return str(self)

    def __repr__(self) -> str:
        return f"Token({self.type!r}, {str(self)!r})"


class Meta:
    """Where a tree's text starts and ends (``empty`` until a child with a position is seen);
    ``cstart``/``cend`` are its container's offsets, as Lark's ``container_start_pos``."""

    __slots__ = ("empty", "start_pos", "end_pos", "cstart", "cend")

    def __init__(self) -> None:
        self.empty = True
        self.start_pos: int | None = None
        self.end_pos: int | None = None
        self.cstart = 0
        self.cend = 0


class Tree:
    """A rule's node: its name (``data``), its children (trees, tokens, None placeholders)."""

    __slots__ = ("data", "children", "meta")

    def __init__(self, data: str, children: list[Any]) -> None:
        self.data = data
        self.children = children
        self.meta = Meta()

    def __repr__(self) -> str:
        return f"Tree({self.data!r}, {self.children!r})"


class UnexpectedInput(Exception):
    """A syntax error at offset ``pos_in_stream`` of the parsed text."""

    pos_in_stream: int


class LexError(UnexpectedInput):
    """No terminal matches at ``pos_in_stream``."""

    def __init__(self, text: str, pos: int) -> None:
        super().__init__(f"no terminal matches {text[pos : pos + 10]!r} at offset {pos}")
        self.pos_in_stream = pos


class ParseError(UnexpectedInput):
    """``token`` cannot follow what came before; ``expected`` names the terminals that could."""

    def __init__(self, token: Token, expected: set[str]) -> None:
        super().__init__(f"unexpected {token.type} {str(token)!r}")
        self.token = token
        self.expected = expected
        self.pos_in_stream = token.start_pos


#: a rule as the runtime uses it: (tree name, the rule's own name (the goto's symbol; the
#: tree's name is its alias where it has one), length of its expansion, children to keep as
#: (index, splice the child's children, placeholders before it), placeholders at the end,
#: whether a single kept child replaces the node)
Rule = tuple[str, str, int, tuple[tuple[int, bool, int], ...], int, bool]


class Parser:
    """An LALR(1) parser over tables from ``cgpy.frontend.tables``.

    ``retype(value)`` may rename a ``NAME`` token (returning the new terminal name or None):
    cgpy's lexer hack for user type names; ``refine(tokens)``, where given, may then rename
    tokens by their neighbours (a type name used as a variable's name).
    """

    def __init__(
        self,
        data: dict[str, Any],
        retype: Callable[[str], str | None],
        refine: Callable[[list[Token]], None] | None = None,
    ) -> None:
        if data.get("format") != FORMAT:
            raise ValueError("tables of another format")
        self._scanner = re.compile(data["pattern"], data["flags"])
        self._ignore: frozenset[str] = frozenset(data["ignore"])
        self._keywords: dict[str, dict[str, str]] = data["keywords"]
        self._terminals: Collection[str] = data["terminals"]
        # actions: state -> {symbol: n}; n >= 0 shifts to state n, n < 0 reduces rule -n - 1
        self._states: list[dict[str, int]] = data["states"]
        self._rules: list[Rule] = [
            (name, origin, size, tuple((i, bool(x), n) for i, x, n in keep), tail, bool(expand1))
            for name, origin, size, keep, tail, expand1 in data["rules"]
        ]
        # a unit rule that keeps its one child and inlines (`?rule: other`) changes nothing:
        # Lark's position propagation gives the child back its own offsets.  Most reductions
        # of an expression are such links of the precedence chain, so they skip _reduce.
        self._links: list[bool] = [
            size == 1 and keep == ((0, False, 0),) and not tail and expand1
            for _, _, size, keep, tail, expand1 in self._rules
        ]
        self._start: int = data["start"]
        self._end: int = data["end"]
        self._retype = retype
        self._refine = refine

    def tokens(self, text: str) -> list[Token]:
        """The tokens of ``text`` (ignored terminals dropped); raises ``LexError``."""
        match = self._scanner.match
        ignore = self._ignore
        keywords = self._keywords
        retype = self._retype
        out: list[Token] = []
        pos, end = 0, len(text)
        while pos < end:
            m = match(text, pos)
            if m is None:
                raise LexError(text, pos)
            type_ = m.lastgroup
            stop = m.end()
            assert type_ is not None
            if type_ not in ignore:
                value = m.group()
                kw = keywords.get(type_)
                if kw is not None:
                    type_ = kw.get(value, type_)
                if type_ == "NAME":
                    type_ = retype(value) or type_
                out.append(Token(type_, value, pos, stop))
            pos = stop
        return out

    def parse(self, text: str) -> Any:
        """The tree of ``text``; raises ``LexError`` or ``ParseError``."""
        tokens = self.tokens(text)
        if self._refine is not None:
            self._refine(tokens)
        at = (tokens[-1].start_pos, tokens[-1].end_pos) if tokens else (0, 0)
        tokens.append(Token("$END", "", *at))  # where the last token is, as Lark's
        states = self._states
        rules = self._rules
        links = self._links
        end_state = self._end
        state_stack = [self._start]
        value_stack: list[Any] = []
        for token in tokens:
            is_end = token.type == "$END"
            while True:
                row = states[state_stack[-1]]
                action = row.get(token.type)
                if action is None:
                    expected = {s for s in row if s.isupper()}
                    raise ParseError(token, expected)
                if action >= 0:
                    state_stack.append(action)
                    value_stack.append(token)
                    break
                rule = -action - 1
                name, origin, size, keep, tail, expand1 = rules[rule]
                if links[rule]:  # the value on the stack stays as it is
                    del state_stack[-1]
                else:
                    if size:
                        children = value_stack[-size:]
                        del state_stack[-size:]
                        del value_stack[-size:]
                    else:
                        children = []
                    value_stack.append(_reduce(name, children, keep, tail, expand1))
                state_stack.append(states[state_stack[-1]][origin])
                if is_end and state_stack[-1] == end_state:
                    return value_stack[-1]
        raise AssertionError("the parse table never accepted")  # pragma: no cover


def _reduce(
    name: str,
    children: list[Any],
    keep: tuple[tuple[int, bool, int], ...],
    tail: int,
    expand1: bool,
) -> Any:
    """One reduction: Lark's child filter, ``?rule`` inlining and position propagation."""
    kept: list[Any] = []
    for i, splice, nones in keep:
        if nones:
            kept += [None] * nones
        if splice:
            if kept:
                kept += children[i].children
            else:  # take the list over: a left-recursive `_list: _list "," x` stays linear
                kept = children[i].children
        else:
            kept.append(children[i])
    if tail:
        kept += [None] * tail
    res = kept[0] if expand1 and len(kept) == 1 else Tree(name, kept)
    if type(res) is Tree:
        meta = res.meta
        for c in children:  # the first child with a position, filtered tokens included
            if type(c) is Token:
                start = c.start_pos
                break
            if type(c) is Tree and not c.meta.empty:
                start = c.meta.cstart
                break
        else:
            return res
        for c in reversed(children):
            if type(c) is Token:
                stop = c.end_pos
                break
            if type(c) is Tree and not c.meta.empty:
                stop = c.meta.cend
                break
        if meta.start_pos is None:
            meta.start_pos = start
            meta.empty = False
        if meta.end_pos is None:
            meta.end_pos = stop
            meta.empty = False
        meta.cstart = start
        meta.cend = stop
    return res
