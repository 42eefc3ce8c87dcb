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
agree, tree for tree and position for position, over the corpus.  The lexer's tokens are lists
(``Lexed``: terminals, texts, end offsets), which ``Parser.reduce_with`` (the direct parse of
``frontend/direct.py``) reads as they are; ``Token``s are made where a tree or an error needs one.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Collection

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Any

#: the format of the tables this runtime reads; ``tables.FORMAT`` writes the same number
#: (3: with each rule's symbols, ``expansions``)
FORMAT = 3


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


_new_str = str.__new__


class Lexed:
    """A text's tokens as parallel lists: each one's terminal (``types``), text (``values``) and
    end offset (``ends``; it starts its text's length before that).  A ``Token`` is made only
    where one is asked for (``token``): the direct parse reads the lists and makes syntax nodes
    of the few tokens a rule keeps, and most tokens are punctuation that no rule keeps (a
    ``Token`` a token, a ``str`` with three attributes in its ``__dict__``, was half the
    lexer's time).  ``end`` is the ``$END`` token where ``Parser.ready`` added one."""

    __slots__ = ("types", "values", "ends", "end")

    def __init__(self, types: list[str], values: list[str], ends: list[int]) -> None:
        self.types = types
        self.values = values
        self.ends = ends
        self.end: Token | None = None

    def token(self, i: int) -> Token:
        """The ``i``th token as a ``Token`` (a new one each time)."""
        end = self.end
        if end is not None and i == len(self.types) - 1:
            return end
        value = self.values[i]
        tok = _new_str(Token, value)  # (``Token``'s own ``__new__`` is a call more)
        tok.type = self.types[i]
        tok.end_pos = stop = self.ends[i]
        tok.start_pos = stop - len(value)
        return tok

    def tokens(self) -> list[Token]:
        """All of them as ``Token``s (the tree path's, ``Parser.parse``)."""
        out: list[Token] = []
        append = out.append
        for type_, value, stop in zip(self.types, self.values, self.ends, strict=True):
            tok = _new_str(Token, value)
            tok.type = type_
            tok.end_pos = stop
            tok.start_pos = stop - len(value)
            append(tok)
        if self.end is not None:
            out[-1] = self.end
        return out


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


class TooDeepError(Exception):
    """``Parser.reduce_with`` met a rule nested past its limit (at token ``lo``)."""

    def __init__(self, lo: int) -> None:
        super().__init__(f"nested too deep at token {lo}")
        self.lo = lo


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
    cgpy's lexer hack for user type names; ``refine(types, values)``, where given, may then
    rename tokens by their neighbours (a type name used as a variable's name) in the list of
    the tokens' terminals, reading their texts in the other.
    """

    def __init__(
        self,
        data: dict[str, Any],
        retype: Callable[[str], str | None],
        refine: Callable[[list[str], list[str]], None] | None = None,
    ) -> None:
        if data.get("format") != FORMAT:
            raise ValueError("tables of another format")
        self._pattern: str = data["pattern"]
        self._flags: int = data["flags"]
        self._combined: re.Pattern[str] | None = None  # made when first needed (``_scanner``)
        groups = _groups(self._pattern) or []
        self._fast = _fast_scanner(self._pattern, self._flags, data["ignore"])
        blanks = [b for n, b in groups if n in data["ignore"]]
        self._blank = re.compile(f"(?:{blanks[0]})" if len(blanks) == 1 else "(?!)", self._flags)
        # the whole-word terminals alone, in their order, for ``_word``: at a word's start no
        # other terminal can match (``_fast_scanner``'s condition), so they answer as the
        # combined pattern does, and this pattern costs a fraction of that one to compile
        wordy = [f"(?P<{n}>{b})" for n, b in groups if n in _wordy(groups)]
        self._words_pattern = re.compile("|".join(wordy), self._flags) if wordy else None
        #: each word's terminal (before the keyword table and ``retype``), as the combined
        #: pattern lexes it; filled as words are met (a grammar has a few hundred at most)
        self._words: dict[str, str] = {}
        self._ignore: frozenset[str] = frozenset(data["ignore"])
        self._keywords: dict[str, dict[str, str]] = data["keywords"]
        self._terminals: Collection[str] = data["terminals"]
        self._expansions: list[list[str]] = data["expansions"]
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
        # a rule that keeps every child as it is, with no placeholder, makes a tree of them
        self._plain: list[bool] = [
            keep == tuple((i, False, 0) for i in range(size))
            and not tail
            and not (expand1 and size == 1)
            for _, _, size, keep, tail, expand1 in self._rules
        ]
        #: (state under the top, top state, next terminal) -> the top state after the unit
        #: reductions (``_links``) that follow one another there: an expression's operand
        #: climbs the whole precedence chain one link at a time, the same way each time
        self._chains: dict[tuple[int, int, str], int] = {}
        #: a rule's own name -> state below -> next terminal -> the top state after the goto
        #: and the unit links that follow it there (``_goto``): every chain starts after a
        #: reduction, so ``reduce_with`` takes it in the reduction's own step (nested dicts: no
        #: tuple to make for a key)
        self._gotos: dict[str, dict[int, dict[str, int]]] = {}
        #: the actions and nesting steps ``reduce_with`` was last given, and its plan of them
        self._made: tuple[list[Any], list[int], list[tuple[Any, ...]]] | None = None
        #: each rule's length and its own name (``reduce_with`` reads them by rule number)
        self._sizes = [size for _, _, size, _, _, _ in self._rules]
        self._origins = [origin for _, origin, _, _, _, _ in self._rules]
        self._start: int = data["start"]
        self._end: int = data["end"]
        self._retype = retype
        self._refine = refine

    @property
    def rules(self) -> list[Rule]:
        """The grammar's rules, by number (a reduction's action names its rule's number)."""
        return self._rules

    @property
    def expansions(self) -> list[list[str]]:
        """Each rule's symbols, by name, by rule number."""
        return self._expansions

    @property
    def terminals(self) -> Collection[str]:
        """The terminals' names (``$END`` too)."""
        return self._terminals

    @property
    def _scanner(self) -> re.Pattern[str]:
        """Lark's combined pattern (compiled when first asked for: a text that lexes the fast
        way never needs it)."""
        if self._combined is None:
            self._combined = re.compile(self._pattern, self._flags)
        return self._combined

    def tokens(self, text: str) -> list[Token]:
        """The tokens of ``text`` (ignored terminals dropped); raises ``LexError``."""
        return self.lex(text).tokens()

    def lex(self, text: str) -> Lexed:
        """``tokens`` as lists; raises ``LexError``."""
        if self._fast is not None:
            found = self._fast_tokens(text)
            if found is not None:
                return found
        slow = self._slow_tokens(text)
        return Lexed([t.type for t in slow], [str(t) for t in slow], [t.end_pos for t in slow])

    def _chain(self, below: int, state: int, type_: str) -> int:
        """The top state once the unit reductions ahead of ``type_`` are done, from ``state``
        over ``below`` (a unit reduction replaces the top state by ``below``'s goto)."""
        states = self._states
        while True:
            action = states[state].get(type_)
            if action is None or action >= 0:
                return state
            rule = -action - 1
            if not self._links[rule]:
                return state
            state = states[below][self._rules[rule][1]]

    def _fast_tokens(self, text: str) -> Lexed | None:
        """``_slow_tokens``'s tokens through ``_fast``, or None where the text has something
        that pattern leaves to the combined one (a character no terminal starts with: a
        lexical error, which ``_slow_tokens`` reports)."""
        fast = self._fast
        assert fast is not None
        kinds = fast.kinds
        other = fast.other
        words = self._words
        keywords = self._keywords
        retype = self._retype
        # each word's terminal after the keyword table and ``retype``, for this text (``retype``
        # answers by the text's own type names), and each literal terminal's
        seen: dict[str, str] = dict(fast.literals)
        get = seen.get
        types: list[str] = []
        values: list[str] = []
        ends: list[int] = []
        add_type = types.append
        add_value = values.append
        add_end = ends.append
        for m in fast.pattern.finditer(text):
            group: int = m.lastindex  # type: ignore[assignment]  # (each alternative is a group)
            value = m[group]  # (a subscript: cheaper than the ``group`` method's call)
            type_ = kinds[group]
            if type_ is None:  # a word, a literal terminal, or a character none starts
                type_ = get(value)
                if type_ is None:
                    if group == other:
                        if m.end() == len(text) and self._blank.fullmatch(text, m.start()):
                            break  # blanks at the end
                        return None
                    found = words.get(value) or self._word(text, m.start(group), value)
                    if found is None:
                        return None
                    kw = keywords.get(found)
                    if kw is not None:
                        found = kw.get(value, found)
                    if found == "NAME":
                        found = retype(value) or found
                    seen[value] = type_ = found
            add_type(type_)
            add_value(value)
            add_end(m.end())
        return Lexed(types, values, ends)

    def _word(self, text: str, pos: int, word: str) -> str | None:
        """The terminal the combined pattern lexes ``word`` at ``pos`` as, remembered; None
        where it does not take the whole word as one token."""
        assert self._words_pattern is not None
        m = self._words_pattern.match(text, pos)
        if m is None or m.end() != pos + len(word) or m.lastgroup is None:
            return None
        self._words[word] = m.lastgroup
        return m.lastgroup

    def _slow_tokens(self, text: str) -> list[Token]:
        """The tokens as the combined pattern finds them, one match at each offset."""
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

    def prepared(self, text: str) -> list[Token]:
        """The tokens of ``text`` as the parse reads them: refined, with ``$END`` at the end."""
        return self.ready(text).tokens()

    def ready(self, text: str) -> Lexed:
        """``prepared`` as lists (``reduce_with`` reads them)."""
        lexed = self.lex(text)
        types = lexed.types
        if self._refine is not None:
            self._refine(types, lexed.values)
        ends = lexed.ends
        at = (ends[-1] - len(lexed.values[-1]), ends[-1]) if types else (0, 0)
        lexed.end = Token("$END", "", *at)  # where the last token is, as Lark's
        types.append("$END")
        lexed.values.append("")
        ends.append(at[1])
        return lexed

    def parse(self, text: str) -> Any:
        """The tree of ``text``; raises ``LexError`` or ``ParseError``."""
        tokens = self.prepared(text)
        states = self._states
        rules = self._rules
        links = self._links
        plain = self._plain
        end_state = self._end
        state = self._start
        state_stack = [state]
        value_stack: list[Any] = []
        push_state = state_stack.append
        push_value = value_stack.append
        for token in tokens:
            type_ = token.type
            while True:
                action = states[state].get(type_)
                if action is None:
                    row = states[state]
                    raise ParseError(token, {s for s in row if s.isupper()})
                if action >= 0:
                    push_state(action)
                    push_value(token)
                    state = action
                    break
                rule = -action - 1
                name, origin, size, keep, tail, expand1 = rules[rule]
                if links[rule]:  # the value on the stack stays as it is
                    state = self._after_link(state_stack, state, type_, origin)
                else:
                    if size:
                        children = value_stack[-size:]
                        del state_stack[-size:]
                        del value_stack[-size:]
                    else:
                        children = []
                    if plain[rule]:
                        push_value(_tree(name, children, children))
                    else:
                        push_value(_reduce(name, children, keep, tail, expand1))
                    state = states[state_stack[-1]][origin]
                    push_state(state)
                if state == end_state and type_ == "$END":
                    return value_stack[-1]
        raise AssertionError("the parse table never accepted")  # pragma: no cover

    def _after_link(self, state_stack: list[int], state: int, type_: str, origin: str) -> int:
        """The top state after a unit reduction (``_links``) ahead of ``type_``, and after the
        ones that follow it there, remembered by (state below, state, terminal); it replaces
        the top of ``state_stack``."""
        below = state_stack[-2]
        key = (below, state, type_)
        after = self._chains.get(key)
        if after is None:
            after = self._states[below][origin]
            if type_ != "$END":  # (the end is checked after each reduction)
                after = self._chain(below, after, type_)
                self._chains[key] = after
        state_stack[-1] = after
        return after

    def reduce_with(
        self,
        tokens: Lexed,
        actions: list[Callable[[Any, list[Any], int, int], Any]],
        deep: list[int],
        limit: int,
        context: Any = None,
    ) -> Any:
        """Parse ``tokens`` (from ``ready``) reducing each rule by its action instead of
        making a tree: ``actions[rule](context, children, lo, hi)`` gets the values of the rule's
        symbols (a token's is its index in ``tokens``) and the range of tokens they cover
        (``lo`` to ``hi``), and its result stands for the rule's symbol from then on.  A unit
        link (``_links``) keeps its one value, as ``parse`` does.  ``deep[rule]`` (0 or 1) is
        how much the rule adds to the nesting of what it reduces; past ``limit`` levels the
        parse stops with ``TooDeepError``.  Raises ``ParseError`` where ``parse`` does."""
        states = self._states
        end_state = self._end
        state = self._start
        state_stack = [state]
        value_stack: list[Any] = []
        # for each value on the stack, its nesting (in the bits from ``_HEIGHT`` up) and the
        # first token it covers (below them; a value that covers none: where the next one
        # starts): the largest mark of a rule's values has the largest nesting
        marks: list[int] = []
        push_state = state_stack.append
        push_value = value_stack.append
        push_mark = marks.append
        low = _HEIGHT - 1
        too_deep = (limit + 1) << _SHIFT
        plan = self._plan(actions, deep)
        for index, type_ in enumerate(tokens.types):
            while True:
                try:  # (a missing action is a syntax error; free where there is none)
                    action = states[state][type_]
                except KeyError:
                    row = states[state]
                    expected = {s for s in row if s.isupper()}
                    raise ParseError(tokens.token(index), expected) from None
                if action >= 0:
                    push_state(action)
                    push_value(index)
                    push_mark(index)
                    state = action
                    break
                link, size, origin, act, step, to = plan[-action]
                if link:  # the value on the stack stays as it is (as in ``parse``); only
                    # ahead of $END: ``_goto`` folds the chains of the other unit links
                    state = self._after_link(state_stack, state, type_, origin)
                elif size == 1:  # (half the other reductions) the top is replaced
                    mark = marks[-1] + step
                    if mark >= too_deep:
                        raise TooDeepError(mark & low)
                    marks[-1] = mark
                    value_stack[-1] = act(context, [value_stack[-1]], mark & low, index)
                    below = state_stack[-2]
                    try:
                        state = to[below][type_]
                    except KeyError:
                        state = self._goto(to, below, origin, type_)
                    state_stack[-1] = state
                elif size:  # the rule's values give way to one: its first's place is kept
                    children = value_stack[-size:]
                    first = marks[-size]
                    if size == 2:  # (a third of them) the larger of two marks without ``max``
                        second = marks[-1]
                        mark = (first if first >= second else second & ~low | first & low) + step
                    elif size == 3:  # (most of the rest: operators, members) the same
                        top = marks[-2]
                        third = marks[-1]
                        if third > top:
                            top = third
                        mark = (first if first >= top else top & ~low | first & low) + step
                    else:
                        mark = (max(marks[-size:]) & ~low | first & low) + step
                    if mark >= too_deep:
                        raise TooDeepError(mark & low)
                    keep = 1 - size
                    del state_stack[keep:]
                    del value_stack[keep:]
                    del marks[keep:]
                    marks[-1] = mark
                    value_stack[-1] = act(context, children, mark & low, index)
                    below = state_stack[-2]
                    try:
                        state = to[below][type_]
                    except KeyError:
                        state = self._goto(to, below, origin, type_)
                    state_stack[-1] = state
                else:  # an empty rule: a value that covers no token, placed at the next one
                    mark = index + step
                    if mark >= too_deep:
                        raise TooDeepError(index)
                    push_value(act(context, [], index, index))
                    push_mark(mark)
                    below = state_stack[-1]
                    try:
                        state = to[below][type_]
                    except KeyError:
                        state = self._goto(to, below, origin, type_)
                    push_state(state)
                if state == end_state and type_ == "$END":
                    return value_stack[-1]
        raise AssertionError("the parse table never accepted")  # pragma: no cover

    def _plan(self, actions: list[Any], deep: list[int]) -> list[tuple[Any, ...]]:
        """``reduce_with``'s rules by ``-action`` (a reduction's action is ``-rule - 1``):
        whether the rule is a unit link, its length, its own name, its action, the nesting it
        adds and its name's part of ``_gotos`` (one tuple, one look-up per reduction); made once
        for the last ``actions`` and ``deep`` given (making it for 451 rules, ~35 µs, was a
        third of a small file's loop)."""
        made = self._made
        if made is not None and made[0] is actions and made[1] is deep:
            return made[2]
        gotos = self._gotos
        to_of = [gotos.setdefault(origin, {}) for origin in self._origins]
        plan: list[tuple[Any, ...]] = [(False, 0, "", None, 0, {})]
        plan += zip(
            self._links, self._sizes, self._origins, actions, [d << _SHIFT for d in deep], to_of,
            strict=True,
        )  # fmt: skip
        self._made = (actions, deep, plan)
        return plan

    def _goto(self, to: dict[int, dict[str, int]], below: int, origin: str, type_: str) -> int:
        """The top state after a reduction to ``origin`` over ``below`` ahead of ``type_``: its
        goto, then the unit links that follow there (``_chain``), remembered in ``to`` (the
        origin's part of ``_gotos``) by state below and terminal.  Ahead of ``$END`` there is no
        chain: the end is checked after each reduction."""
        state = self._states[below][origin]
        if type_ != "$END":
            state = self._chain(below, state, type_)
        to.setdefault(below, {})[type_] = state
        return state


#: ``Parser.reduce_with``'s marks: the nesting from this bit up, the token's index below
_SHIFT = 40
_HEIGHT = 1 << _SHIFT


#: the terminals that match whole words only (each followed by ``(?![A-Za-z0-9_])``, or
#: ``NAME`` itself): ``_fast_scanner`` lexes a word whole and ``Parser._word`` asks them, in
#: their order, which of them it is
_WORD = "[A-Za-z_][A-Za-z0-9_]*"
_WORD_END = "(?![A-Za-z0-9_])"


def _groups(pattern: str) -> list[tuple[str, str]] | None:
    """The combined pattern's alternatives, ``(?P<NAME>body)|...``, as (name, body); None
    where the pattern is not of that shape."""
    if not pattern.startswith("(?P<") or not pattern.endswith(")"):
        return None
    out = []
    for part in pattern[4:-1].split(")|(?P<"):
        name, sep, body = part.partition(">")
        if not sep or not name.isidentifier():
            return None
        out.append((name, body))
    if "|".join(f"(?P<{n}>{b})" for n, b in out) != pattern or any("(?P<" in b for _, b in out):
        return None
    return out


def _wordy(groups: list[tuple[str, str]]) -> set[str]:
    """The whole-word terminals among ``groups``, and ``NAME``."""
    return {n for n, b in groups if n == "NAME" or b.endswith((_WORD_END, _WORD_END + ")"))}


class Scanner:
    """``_fast_scanner``'s lexer: its pattern, each group's terminal (None for a word, a
    literal terminal and the character no terminal starts), the literal terminals' names by
    their text, and the group of that character."""

    __slots__ = ("pattern", "kinds", "literals", "other")

    def __init__(
        self, pattern: re.Pattern[str], kinds: list[str | None], literals: dict[str, str]
    ) -> None:
        self.pattern = pattern
        self.kinds = kinds
        self.literals = literals
        self.other = pattern.groupindex["_X"]


def _fast_scanner(pattern: str, flags: int, ignore: Collection[str]) -> Scanner | None:
    """A lexer that lexes as ``pattern`` does, faster.  Lark's combined pattern tries the
    keyword-like terminals (``BUILTIN_TYPE``, ``QUALIFIER``, ... each a whole word) before
    ``NAME``, and each of some 45 operators in turn after them, each alternative a group, so
    most tokens cost dozens of failed branches.  This one takes a word whole (``_W``;
    ``Parser._word`` asks the whole-word terminals once per distinct word which one it is),
    the literal terminals (operators, punctuation) in one or two groups ordered as a trie
    (``_literal_group``: the longest literal there, which is the one Lark's order picks where
    a literal that extends another comes before it), the other terminals in their order with
    their inner groups made non-capturing, each after the blanks before it; a character none
    of them starts is ``_X`` (the text goes the slow way, unless it is the blanks at the end).
    The group that matched is ``lastindex``.

    The literals whose first character no other terminal can start with (``_can_start``)
    come before those terminals, the rest after them, where Lark has them.  It is the same
    lexer where no terminal but the whole-word ones and ``NAME`` can start with a letter or
    ``_``, and no terminal but the ignored one can start with a blank;
    ``tests/test_fast_lexer.py`` compares the two over the corpus and generated soups of
    terminals.  None where ``pattern`` is not of the shape Lark gives."""
    groups = _groups(pattern)
    if groups is None:
        return None
    wordy = _wordy(groups)
    blanks = [b for n, b in groups if n in ignore]
    if "NAME" not in wordy or len(blanks) != 1:
        return None
    rest = [(n, b) for n, b in groups if n not in wordy and n not in ignore]
    literal = {n: _literal(b, flags) for n, b in rest}
    others = [(n, b) for n, b in rest if literal[n] is None]
    first: list[tuple[str, str]] = []  # literals before the other terminals
    last: list[tuple[str, str]] = []  # and after them
    # the literals' first characters that one of the other terminals can start with
    parsed = [_parsed(body, flags) for _, body in others]
    firsts = {t[0] for t in literal.values() if t is not None}
    shared = {c for c in firsts if any(_starts_with(p, c, flags) for p in parsed)}
    for k, (n, _) in enumerate(rest):
        text = literal[n]
        if text is None:
            continue
        if text[0] not in shared:
            first.append((n, text))  # (the decision is its first character's)
        elif all(literal[m] is not None for m, _ in rest[k:]):
            last.append((n, text))  # where Lark has it: after every other terminal
        else:
            return None
    parts = [f"(?P<_W>{_WORD})"]
    if first:
        parts.append(f"(?P<_L>{_literal_group([t for _, t in first])})")
    parts += [f"(?P<{n}>{_uncaptured(b, flags)})" for n, b in others]
    if last:
        parts.append(f"(?P<_M>{_literal_group([t for _, t in last])})")
    parts.append(r"(?P<_X>[\s\S])")
    compiled = re.compile(f"(?:{blanks[0]})?(?:{'|'.join(parts)})", flags)
    kinds: list[str | None] = [None] * (compiled.groups + 1)
    for n, _ in others:
        kinds[compiled.groupindex[n]] = n
    literals = {t: n for n, t in first + last}
    if len(literals) != len(first) + len(last):  # two terminals of one text: Lark's first
        return None
    return Scanner(compiled, kinds, literals)


def _literal(body: str, flags: int) -> str | None:
    """The text a terminal's pattern matches where it matches that one text only (an
    operator, written as ``re.escape`` writes it); None otherwise."""
    text = re.sub(r"\\(.)", r"\1", body, flags=re.S)
    if not text or re.escape(text) != body:
        return None
    if flags & re.I and text.lower() != text.upper():
        return None
    return text


def _literal_group(texts: list[str]) -> str:
    """A pattern that matches the longest of ``texts`` (given in Lark's order) at a place,
    as a trie: one branch per first character, the one-character literals in a set.  That is
    the first of them in Lark's order wherever a literal that extends another comes before
    it; where one does not, the literals are tried in Lark's order instead."""
    for i, a in enumerate(texts):
        for b in texts[i + 1 :]:
            if b.startswith(a):  # a longer literal after a shorter one it extends
                return "|".join(re.escape(t) for t in texts)
    trie: dict[str, Any] = {}
    for t in texts:
        node = trie
        for ch in t:
            node = node.setdefault(ch, {})
        node[""] = {}

    def branches(node: dict[str, Any]) -> str:
        singles = [ch for ch in node if ch and list(node[ch]) == [""]]
        alts = [re.escape(ch) + after(node[ch]) for ch in node if ch and ch not in singles]
        if len(singles) == 1:
            alts.insert(0, re.escape(singles[0]))
        elif singles:
            alts.insert(0, "[" + "".join(_in_set(ch) for ch in singles) + "]")
        return "|".join(alts)

    def after(node: dict[str, Any]) -> str:
        if list(node) == [""]:
            return ""
        if len(node) == 1:  # one way on: no group
            (ch,) = node
            return re.escape(ch) + after(node[ch])
        return f"(?:{branches(node)})" + ("?" if "" in node else "")

    return branches(trie)


def _in_set(ch: str) -> str:
    return "\\" + ch if ch in "\\]^-[" else ch


def _uncaptured(body: str, flags: int) -> str:
    """``body`` with its groups made non-capturing (each costs the matcher its marks), where
    it has no back-reference; else ``body``."""
    if re.search(r"\\[1-9]|\(\?P=", body):
        return body
    out = []
    i, n = 0, len(body)
    in_set = False
    while i < n:
        c = body[i]
        if c == "\\":
            out.append(body[i : i + 2])
            i += 2
            continue
        if in_set:
            if c == "]":
                in_set = False
        elif c == "[":
            in_set = True
            out.append(c)
            i += 1
            if i < n and body[i] == "^":
                out.append("^")
                i += 1
            if i < n and body[i] == "]":  # a ']' first in a set is itself
                out.append("]")
                i += 1
            continue
        elif c == "(" and not body.startswith("(?", i):
            out.append("(?:")
            i += 1
            continue
        out.append(c)
        i += 1
    made = "".join(out)
    try:
        if re.compile(made, flags).groups:
            return body
    except re.error:
        return body
    return made


#: ``re``'s opcodes (its private module, loaded with ``re``; None where there is none)
_RE_CONSTANTS: Any = getattr(re, "_constants", None)


def _can_start(body: str, c: str, flags: int) -> bool:
    """Whether a match of ``body`` can start with ``c``: False only where the parsed pattern
    shows it cannot (``re``'s parser; True wherever it is not sure)."""
    return _starts_with(_parsed(body, flags), c, flags)


def _parsed(body: str, flags: int) -> list[Any] | None:
    """``body`` as ``re``'s parser reads it (its private module: None where that fails)."""
    if _RE_CONSTANTS is None:
        return None
    try:
        from re import _parser

        return list(_parser.parse(body, flags))
    except Exception:  # noqa: BLE001 - unknown: any character can start it
        return None


def _starts_with(items: list[Any] | None, c: str, flags: int) -> bool:
    """``_can_start`` of a parsed pattern (None: not known, so it can)."""
    if items is None:
        return True
    try:
        return _starts(items, c, flags)
    except Exception:  # noqa: BLE001 - unsure: it can
        return True


def _starts(items: list[Any], c: str, flags: int) -> bool:
    """``_can_start`` over a parsed sequence: whether its first item that must match a
    character can be ``c`` (items that may match nothing let the next one start it too)."""
    k: Any = _RE_CONSTANTS
    for op, av in items:
        if op is k.LITERAL:
            if chr(av) == c:
                return True
            if flags & re.I and chr(av).lower() == c.lower():
                return True
            return False
        if op is k.IN:
            if any(o is k.NEGATE for o, _ in av):
                return True
            for o, a in av:
                if o is k.LITERAL and (chr(a) == c or flags & re.I):
                    return True
                if o is k.RANGE and (a[0] <= ord(c) <= a[1] or flags & re.I):
                    return True
                if o is k.CATEGORY:
                    probe = {
                        k.CATEGORY_DIGIT: r"\d",
                        k.CATEGORY_SPACE: r"\s",
                        k.CATEGORY_WORD: r"\w",
                    }.get(a)
                    if probe is None or re.match(probe, c, flags):
                        return True
                elif o not in (k.LITERAL, k.RANGE, k.CATEGORY):
                    return True
            return False
        if op is k.BRANCH:
            subs = [list(sub) for sub in av[1]]
            if any(_starts(sub, c, flags) for sub in subs):
                return True
            if not all(_nonempty(sub) for sub in subs):
                continue
            return False
        if op is k.SUBPATTERN:
            sub = list(av[3])
            if _starts(sub, c, flags):
                return True
            if _nonempty(sub):
                return False
            continue
        if op in (k.MAX_REPEAT, k.MIN_REPEAT, k.POSSESSIVE_REPEAT):
            low, _, sub = av
            if _starts(list(sub), c, flags):
                return True
            if low >= 1 and _nonempty(list(sub)):
                return False
            continue
        return True  # anything else (anchors, look-arounds, ANY, ...): unsure
    return True  # it may match nothing: then what follows it starts


def _nonempty(items: list[Any]) -> bool:
    """Whether a parsed sequence surely matches at least one character."""
    k: Any = _RE_CONSTANTS
    for op, av in items:
        if op in (k.LITERAL, k.IN, k.NOT_LITERAL, k.ANY):
            return True
        if op is k.BRANCH and all(_nonempty(list(sub)) for sub in av[1]):
            return True
        if op is k.SUBPATTERN and _nonempty(list(av[3])):
            return True
        if op in (k.MAX_REPEAT, k.MIN_REPEAT, k.POSSESSIVE_REPEAT) and av[0] >= 1:
            if _nonempty(list(av[2])):
                return True
    return False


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
    if not (expand1 and len(kept) == 1):
        return _tree(name, kept, children)
    res = kept[0]
    if type(res) is Tree:  # an inlined tree keeps its offsets; its container's are these
        span = _extent(children)
        if span is not None:
            meta = res.meta
            if meta.start_pos is None:
                meta.start_pos = span[0]
                meta.empty = False
            if meta.end_pos is None:
                meta.end_pos = span[1]
                meta.empty = False
            meta.cstart, meta.cend = span
    return res


def _tree(name: str, kept: list[Any], children: list[Any]) -> Tree:
    """A new tree of ``kept``, placed where the first and the last of ``children`` (the
    reduced symbols, filtered tokens included) with a position are."""
    tree = Tree(name, kept)
    span = _extent(children)
    if span is None:
        return tree
    start, stop = span
    meta = tree.meta
    meta.empty = False
    meta.start_pos = meta.cstart = start
    meta.end_pos = meta.cend = stop
    return tree


def _extent(children: list[Any]) -> tuple[int, int] | None:
    """Where the first and the last of ``children`` with a position start and end."""
    for c in children:
        if type(c) is Token:
            start = c.start_pos
            break
        if type(c) is Tree and not c.meta.empty:
            start = c.meta.cstart
            break
    else:
        return None
    for c in reversed(children):
        if type(c) is Token:
            return start, c.end_pos
        if type(c) is Tree and not c.meta.empty:
            return start, c.meta.cend
    raise AssertionError("a child with a position has none")  # pragma: no cover
