"""Macro definitions and their expansion, by C99's rules.

A macro's replacement is rescanned together with the text after it (so a function-like macro
at its end takes its arguments from there), each token carries the names of the macros it
came out of (its hide set: a macro is not expanded again inside its own expansion, the
"painted blue" rule), arguments are expanded before they are substituted except next to ``#``
or ``##``, ``#`` makes a string of an argument as written (blanks collapsed), ``##`` pastes
two tokens (an empty argument is a placemarker), and a function-like macro name that is not
followed by ``(`` is an ordinary name.  cgc has no variadic macros (``...`` in a parameter
list is its C0105), so neither has this.
"""

from __future__ import annotations

from operator import itemgetter

from cgpy.frontend.cpp.lex import ID, NL, NO_HIDE, NUM, PLACEMARKER, PUNCT, STR, WS, Token, tokens
from cgpy.frontend.limits import MAX_MACRO_NESTING

#: the kind of a ``##`` of a replacement list (one that comes from an argument is not an operator)
PASTE = 8

# the steps of a function-like macro's replacement
_LITERAL, _EXPANDED, _RAW, _STRING = range(4)


class MacroError(Exception):
    """A use of a macro the preprocessor cannot expand (its message says why)."""


class TooMany(Exception):
    """An expansion past a limit: the token limit (``frontend/limits.MAX_TOKENS``, E0006) or
    the nesting of macro arguments (``MAX_MACRO_NESTING``, E0061)."""

    def __init__(self, message: str, nesting: bool = False):
        super().__init__(message)
        self.nesting = nesting


class Macro:
    """One ``#define``: ``params`` is None for an object-like macro.

    A definition read by ``lazy`` keeps its replacement as text (``source``) until its first
    use (``ready``): most of a libretro program's definitions (the compat headers' dozens) are
    never used.  Only a replacement that cannot be an error is kept so.
    """

    __slots__ = ("name", "params", "body", "plan", "paste", "special", "source", "named")

    def __init__(self, name: str, params: list[str] | None, body: list[Token], special: str = ""):
        self.name = name
        self.params = params
        self.special = special  # "__LINE__" / "__FILE__": made by the preprocessor
        #: the replacement's text, where it is not yet read: (text, start, base of ``at``)
        self.source: tuple[str, int, int] | None = None
        self._read(body)

    @classmethod
    def lazy(cls, name: str, params: list[str] | None, text: str, start: int, base: int) -> Macro:
        """The macro whose replacement is ``text[start:]`` (its tokens' ``at`` from ``base``),
        read at its first use; the caller has made sure that reading it is no error (a
        function-like macro's replacement without ``#``)."""
        m = cls.__new__(cls)
        m.name = name
        m.params = params
        m.special = ""
        m.source = (text, start, base)
        return m

    def ready(self) -> None:
        """Read a lazy replacement (``lazy``)."""
        if self.source is not None:
            text, start, base = self.source
            self.source = None
            self._read(_body(tokens(text, base, start)))

    def _read(self, body: list[Token]) -> None:
        self.paste = PASTE in map(itemgetter(0), body)
        self.body = body
        #: an object-like replacement's tokens with the hide set of a use outside any other
        #: expansion (its name alone), made at that first use (``Expander._replace``)
        self.named: list[Token] | None = None
        #: (step, parameter index, literal token) for a function-like macro's replacement
        self.plan: list[tuple[int, int, Token | None]] = []
        if self.params is not None:
            self._prepare(self.params, body)

    def _prepare(self, params: list[str], body: list[Token]) -> None:
        index = {p: i for i, p in enumerate(params)}
        plan = self.plan
        n = len(body)
        i = 0
        while i < n:
            t = body[i]
            if t[0] == PUNCT and t[1] == "#":
                j = i + 1
                while j < n and body[j][0] == WS:
                    j += 1
                if j < n and body[j][0] == ID and body[j][1] in index:
                    plan.append((_STRING, index[body[j][1]], None))
                    i = j + 1
                    continue
                raise MacroError(f"'#' in #define {self.name} is not followed by a parameter")
            if t[0] == ID and t[1] in index:
                pasted = (i > 0 and body[i - 1][0] == PASTE) or (
                    i + 1 < n and body[i + 1][0] == PASTE
                )
                plan.append((_RAW if pasted else _EXPANDED, index[t[1]], None))
            else:
                plan.append((_LITERAL, -1, t))
            i += 1


def parse_define(toks: list[Token]) -> Macro:
    """The macro a ``#define``'s tokens (after the directive's name) define; MacroError where
    they are not a definition cgc takes."""
    if not toks or toks[0][0] != ID:
        raise MacroError("#define needs a macro name")
    name = toks[0][1]
    rest = toks[1:]
    params: list[str] | None = None
    if rest and rest[0][0] == PUNCT and rest[0][1] == "(":  # no blank before it: function-like
        params = []
        inside: list[Token] = []
        for k, t in enumerate(rest[1:], 1):
            if t[0] == PUNCT and t[1] == ")":
                rest = rest[k + 1 :]
                break
            if t[0] != WS:
                inside.append(t)
        else:
            raise MacroError(f"malformed parameter list in #define {name}")
        if inside:
            names, commas = inside[0::2], inside[1::2]
            if (
                len(inside) % 2 == 0
                or any(t[0] != ID for t in names)
                or any(t[1] != "," for t in commas)
            ):
                raise MacroError(f"malformed parameter list in #define {name}")
            params = [t[1] for t in names]
            if len(set(params)) != len(params):
                raise MacroError(f"a parameter named twice in #define {name}")
    body = _body(rest)
    return Macro(name, params, body)


def _body(toks: list[Token]) -> list[Token]:
    """A replacement list: blanks at the ends dropped, runs of blanks one, none around ``##``,
    a ``##`` at either end dropped (pcpp's reading; C makes both an error)."""
    out: list[Token] = []
    for t in toks:
        kind = t[0]
        if kind == WS or kind == NL:
            if out and out[-1][0] != WS and out[-1][0] != PASTE:
                out.append((WS, " ", t[2], NO_HIDE))
            continue
        if kind == PUNCT and t[1] == "##":
            if out and out[-1][0] == WS:
                out.pop()
            t = (PASTE, "##", t[2], NO_HIDE)
        out.append(t)
    while out and out[-1][0] in (WS, PASTE):
        out.pop()
    while out and out[0][0] == PASTE:
        out.pop(0)
        while out and out[0][0] == WS:
            out.pop(0)
    return out


class Source:
    """Where an expansion takes more tokens from after its own: the text after the macro's
    use (``TextSource``), or nothing (an argument, an ``#if`` line)."""

    def next(self) -> Token | None:
        return None

    def lparen(self) -> bool:
        """Whether the next token that is not a blank is ``(``; if so it is taken."""
        return False

    def mark(self) -> int:
        """Where it is, for ``keep``."""
        return 0

    def keep(self, mark: int) -> None:
        """What was read since ``mark`` is to be written as it is, unexpanded."""


class Expander:
    """Expands macros of ``macros`` (a name -> Macro table the preprocessor keeps)."""

    def __init__(self, macros: dict[str, Macro], limit: int):
        self.macros = macros
        self.limit = limit
        self.produced = 0  # tokens made by replacements since the last reset (the limit)
        self.line = 1  # the line of the use being expanded: __LINE__
        self.file = ""  # the file of the use: __FILE__
        self.depth = 0
        self.errors: list[str] = []
        self.in_if = False  # expanding an #if line: the name after ``defined`` stays
        self._protect = False

    # -- the rescanning loop

    def run(self, pending: list[Token], src: Source, written: list[Token]) -> None:
        """Expand ``pending`` (a stack: the next token last) onto ``written`` until it is
        empty; ``src`` gives what a function-like macro's arguments need beyond it."""
        macros = self.macros
        in_if = self.in_if  # (set for a whole ``#if`` line's expansion)
        out = written.append
        while pending:
            tok = pending.pop()
            if tok[0] == ID:
                if in_if:
                    if tok[1] == "defined":
                        self._protect = True
                        out(tok)
                        continue
                    if self._protect:
                        self._protect = False
                        out(tok)
                        continue
                m = macros.get(tok[1])
                if m is not None and tok[1] not in tok[3]:
                    if m.special:
                        out(self._special(m, tok))
                        continue
                    if m.params is None:
                        rep = self._replace(m, None, tok[3])
                        if not in_if:
                            rep = _written_at_once(rep, macros, written)
                        pending.extend(reversed(rep))
                        continue
                    mark = None if pending else src.mark()
                    if self._lparen(pending, src):
                        got = self._arguments(m, pending, src)
                        if got is None or got[0] is None:
                            # an error was recorded; the name stays, and what it read is
                            # kept as it was (from the text, where it came from there)
                            out(tok)
                            if mark is not None:
                                src.keep(mark)
                            elif got is not None:
                                for t in got[2]:
                                    out(t)
                            continue
                        args, rparen_hide, raw = got
                        hide = tok[3] & rparen_hide if tok[3] and rparen_hide else NO_HIDE
                        rep = self._replace(m, args, hide)
                        if not in_if:
                            rep = _written_at_once(rep, macros, written)
                        pending.extend(reversed(rep))
                        continue
            out(tok)

    def expand(self, toks: list[Token]) -> list[Token]:
        """``toks`` fully expanded on their own (an argument, an ``#if`` line)."""
        self.depth += 1
        if self.depth > MAX_MACRO_NESTING:
            self.depth = 0
            raise TooMany(
                f"macro uses nested more than {MAX_MACRO_NESTING} deep in arguments", True
            )
        result: list[Token] = []
        self.run(list(reversed(toks)), _NOTHING, result)
        self.depth -= 1
        return result

    def _expanded(self, arg: list[Token]) -> list[Token]:
        """``expand`` of a macro's argument; the argument itself where no token of it names a
        macro (most: ``expand`` would write each token as it is), outside an ``#if`` line
        (whose ``defined`` is state that ``expand`` carries on) and short of the nesting
        limit (which ``expand`` would report)."""
        if not self.in_if and self.depth < MAX_MACRO_NESTING:
            macros = self.macros
            for t in arg:
                if t[0] == ID and t[1] in macros:
                    break
            else:
                return arg
        return self.expand(arg)

    def _special(self, m: Macro, tok: Token) -> Token:
        if m.special == "__LINE__":
            return (NUM, str(self.line), tok[2], tok[3])
        return (STR, '"' + self.file + '"', tok[2], tok[3])

    @staticmethod
    def _lparen(pending: list[Token], src: Source) -> bool:
        k = len(pending) - 1
        while k >= 0 and (pending[k][0] == WS or pending[k][0] == NL):
            k -= 1
        if k >= 0:
            t = pending[k]
            if t[0] == PUNCT and t[1] == "(":
                del pending[k:]
                return True
            return False
        if src.lparen():
            pending.clear()
            return True
        return False

    def _arguments(
        self, m: Macro, pending: list[Token], src: Source
    ) -> tuple[list[list[Token]] | None, frozenset[str], list[Token]] | None:
        """The arguments after ``(`` up to its ``)``: (arguments, the hide set of ``)``, the
        tokens read); arguments None where their number is wrong (an error is recorded)."""
        args: list[list[Token]] = []
        current: list[Token] = []
        raw: list[Token] = [(PUNCT, "(", -1, NO_HIDE)]
        depth = 1
        while True:
            t = pending.pop() if pending else src.next()
            if t is None:
                self.errors.append(f"the file ends inside the arguments of macro {m.name}")
                return None
            raw.append(t)
            if t[0] == PUNCT:
                v = t[1]
                if v == "(":
                    depth += 1
                elif v == ")":
                    depth -= 1
                    if depth == 0:
                        args.append(_strip(current))
                        break
                elif v == "," and depth == 1:
                    args.append(_strip(current))
                    current = []
                    continue
            current.append(t)
        params = m.params or []
        if len(params) == 0 and args == [[]]:
            args = []
        if len(args) != len(params):
            self.errors.append(
                f"macro {m.name} takes {len(params)} argument{'s' * (len(params) != 1)}, "
                f"given {len(args)}"
            )
            return None, NO_HIDE, raw
        return args, t[3], raw

    def _replace(
        self, m: Macro, args: list[list[Token]] | None, hide: frozenset[str]
    ) -> list[Token]:
        """The replacement of one use, its tokens' hide sets grown by ``hide`` and the name."""
        if m.source is not None:
            m.ready()
        if args is None:
            result = m.body
            if not hide and not m.paste:  # (a use in the text: most are)
                named = m.named
                if named is None:
                    grown = frozenset((m.name,))
                    named = m.named = [(k, v, at, grown) for k, v, at, _ in result]
                self.produced += len(named)
                if self.produced > self.limit:
                    raise TooMany(f"a macro expands to more than {self.limit} tokens")
                return named
        else:
            result = []
            expanded: dict[int, list[Token]] = {}
            for step, i, literal in m.plan:
                if literal is not None:
                    result.append(literal)
                elif step == _EXPANDED:
                    got = expanded.get(i)
                    if got is None:
                        got = expanded[i] = self._expanded(args[i])
                    result.extend(got)
                elif step == _RAW:
                    arg = args[i]
                    result.extend(arg if arg else _PLACEMARKERS)
                else:
                    result.append(_stringify(args[i]))
        if m.paste:
            result = _paste(result)
        self.produced += len(result)
        if self.produced > self.limit:
            raise TooMany(f"a macro expands to more than {self.limit} tokens")
        grown = hide | {m.name}
        # the tokens of an argument's expansion mostly share a hide set: each union made once
        unions: dict[frozenset[str], frozenset[str]] = {}
        return [
            (k, v, at, (unions.get(h) or unions.setdefault(h, h | grown)) if h else grown)
            for k, v, at, h in result
        ]


def _written_at_once(
    rep: list[Token], macros: dict[str, Macro], written: list[Token]
) -> list[Token]:
    """The tokens of a replacement up to its first macro's name, written (the rescanning loop
    would take each from ``pending`` and write it as it is: none of them is expanded, and none
    looks at what follows it); the rest, to rescan."""
    i = 0
    for t in rep:
        if t[0] == ID and t[1] in macros:
            break
        i += 1
    if i == len(rep):
        written.extend(rep)
        return []
    if i:
        written.extend(rep[:i])
        return rep[i:]
    return rep


_NOTHING = Source()
_PLACEMARKERS: list[Token] = [(PLACEMARKER, "", -1, NO_HIDE)]


def _strip(toks: list[Token]) -> list[Token]:
    a, b = 0, len(toks)
    while a < b and (toks[a][0] == WS or toks[a][0] == NL):
        a += 1
    while b > a and (toks[b - 1][0] == WS or toks[b - 1][0] == NL):
        b -= 1
    return toks[a:b]


def _stringify(arg: list[Token]) -> Token:
    parts: list[str] = []
    for t in arg:
        if t[0] == WS or t[0] == NL:
            if parts and parts[-1] != " ":
                parts.append(" ")
        elif t[0] == STR:
            parts.append(t[1].replace("\\", "\\\\").replace('"', '\\"'))
        elif t[0] != PLACEMARKER:
            parts.append(t[1])
    return (STR, '"' + "".join(parts).strip() + '"', -1, NO_HIDE)


#: where the tokens of a paste that is not one token are read: far above any file's offsets, so
#: that their ``at`` only ever meets each other's
_PASTE_BASE = [1 << 60]


def _paste(toks: list[Token]) -> list[Token]:
    out: list[Token] = []
    n = len(toks)
    i = 0
    while i < n:
        t = toks[i]
        i += 1
        while i < n and toks[i][0] == PASTE:
            right = toks[i + 1] if i + 1 < n else _PLACEMARKERS[0]
            i += 2
            if right[0] == PLACEMARKER:
                continue
            if t[0] == PLACEMARKER:
                t = right
                continue
            value = t[1] + right[1]
            base = _PASTE_BASE[0]
            _PASTE_BASE[0] += len(value) + 2
            lexed = tokens(value, base)
            if len(lexed) == 1:
                t = (lexed[0][0], value, -1, NO_HIDE)
            else:  # not one token (C leaves it undefined): its tokens, as pcpp made them
                out.extend(lexed[:-1])
                t = lexed[-1]
        if t[0] != PLACEMARKER:
            out.append(t)
    return out
