"""The preprocessor's driver: directives, conditionals, includes, macro uses in the text.

Each file is read in one pass: a regular expression finds the next directive, comment, string
or line splice (a run of ``//`` comment lines at once), and the text between directives is
copied to the output as it is (comments become a blank), with one origin entry per line; only
where a name of a defined macro occurs is the text read as tokens, from that name to the end
of its expansion, whose tokens all map to the macro's use.  The common directives
(``#define``, ``#ifdef``, ``#if defined(X)``, ``#endif``, ``#include "x"``, ``#pragma`` ...) are
read by a pattern each, the others (and every form that may be an error) as tokens; a
definition's replacement is read at its first use.  Conditionals follow cgc: in a skipped group
only the nesting of conditional directives counts (a malformed ``#define`` there is no error),
and where no block comment or splice lies before the next conditional directive the group's
text is passed over to it in one search.  ``#include "x"`` searches the
folders of the including files (innermost first) then the ``-I`` folders; ``#include <x>`` the
``-I`` folders only (the working folder when there are none).  A file that ``#pragma once``
names is read once.
"""

from __future__ import annotations

import bisect
import os
import re
from collections.abc import Collection
from operator import itemgetter

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import SourceFile, SourceRegistry, Span
from cgpy.frontend.cpp.expr import ExprError, evaluate
from cgpy.frontend.cpp.files import (
    COMMENT_LINES,
    CONDITIONAL_AHEAD,
    FIRST_DIRECTIVE,
    SPECIAL,
    STRING,
    STRUCT,
    File,
    TextSource,
    absolute,
    directive_line,
    found_name,
)
from cgpy.frontend.cpp.lex import (
    ID,
    NL,
    NO_HIDE,
    NUM,
    STR,
    WS,
    Token,
    tokens,
)
from cgpy.frontend.cpp.macros import Expander, Macro, MacroError, TooMany, parse_define
from cgpy.frontend.cpp.output import Output
from cgpy.frontend.limits import MAX_INCLUDE_DEPTH, MAX_INCLUDES, MAX_SOURCE_BYTES, MAX_TOKENS
from cgpy.frontend.pragmas import PragmaParameter, read_pragma
from cgpy.frontend.reading import SourceTooLarge, read_source, unix_newlines

#: a name that can be a macro's; searched from the start of a text, a name is never found
#: inside another, and one after digits is one (``u`` of ``1u``: see ``lex.TOKEN``)
_NAME = re.compile(r"[A-Za-z_]\w*")
#: the same in a text of ASCII only, where it is a third faster (no Unicode classes)
_ASCII_NAME = re.compile(r"[A-Za-z_]\w*", re.ASCII)
#: a directive's name, where it is a name (what a skipped group reads of its directives)
_DIRECTIVE_NAME = re.compile(r"[ \t\f\v]*([A-Za-z_]\w*)")
#: the directives a skipped group reads
_CONDITIONALS = frozenset(("if", "ifdef", "ifndef", "elif", "else", "endif"))
#: the directives ``_quick`` reads in their common forms (``#include`` and ``#pragma``: their own)
_QUICK = frozenset(("define", "undef", "ifdef", "ifndef", "if", "elif", "else", "endif"))
_BLANK = r"[ \t\f\v]"
_ID = r"[A-Za-z_]\w*"
#: a name after a directive's name (``#ifdef``, ``#ifndef``, ``#undef``)
_NAME_AFTER = re.compile(rf"{_BLANK}*({_ID})")
#: a ``#define``'s name and its parameter list (the text inside the parentheses), where the
#: list is well formed
_DEFINE = re.compile(
    rf"{_BLANK}*({_ID})(?:\(((?:{_BLANK}*{_ID}{_BLANK}*(?:,{_BLANK}*{_ID}{_BLANK}*)*)|{_BLANK}*)\))?"
)
#: an ``#if`` or ``#elif`` of one ``defined`` (``!`` before it or not) and nothing more
_IF_DEFINED = re.compile(
    rf"{_BLANK}*(!?){_BLANK}*defined(?!\w){_BLANK}*"
    rf"(?:\({_BLANK}*({_ID}){_BLANK}*\)|({_ID})){_BLANK}*\Z"
)
#: whether a skipped group's text is passed over to its next conditional directive where it
#: can (``_file``; tests/test_cpp_quick.py switches it off)
SKIP_AHEAD = True
#: when ``_text`` looks for each macro's name with ``str.find`` instead of listing the text's
#: names first (``findall``): when macros x (length + ``_FIND_CALL``) < ``_FINDALL_PER_FIND`` x
#: length (measured: a ``findall`` of names costs ~18 ns a character, a ``find`` of one name
#: ~0.15 ns a character and ~0.1 us a call)
_FIND_CALL = 700
_FINDALL_PER_FIND = 110
#: ``#include "name"`` and nothing more (a name without ``\\``: its token's text is the name)
_INCLUDE_QUOTED = re.compile(rf'{_BLANK}*"([^"\\\n]*)"{_BLANK}*\Z')
#: one output token, for the program's token limit
_OUT_TOKEN = re.compile(r"[A-Za-z_]\w*|[0-9][\w.]*|\"(?:[^\"\\\n]|\\.)*\"|\S")


class Stop(Exception):
    """A limit was reached (its diagnostic is in the bag): preprocessing ends here."""


class Preprocessor:
    """One compile's preprocessing: ``run`` the main text, then read ``out``."""

    def __init__(
        self,
        diags: DiagnosticBag,
        sources: SourceRegistry,
        defines: dict[str, str] | None,
        include_dirs: list[str] | None,
    ):
        self.diags = diags
        self.sources = sources
        self.include_dirs = list(include_dirs or [])
        self.macros: dict[str, Macro] = {
            "__LINE__": Macro("__LINE__", None, [], "__LINE__"),
            "__FILE__": Macro("__FILE__", None, [], "__FILE__"),
        }
        self.expander = Expander(self.macros, MAX_TOKENS)
        self.out = Output()
        self.parameters: list[PragmaParameter] = []
        self.line_directives: dict[str, list[tuple[int, int, str]]] = {}
        self.folders: list[str] = []  # of the files being read, innermost first
        self.depth = 0
        self.includes = 0
        self.once: set[str] = set()
        self.next_base = 0
        self.main = ""
        try:
            self.cwd: str | None = os.getcwd()  # (read once: ``files.absolute``)
        except OSError:  # (a folder removed: each use then fails as ``os.path.abspath`` does)
            self.cwd = None
        for key, value in (defines or {}).items():
            self._define_text(f"{key} {value}")

    # -- the whole

    def run(self, text: str, name: str) -> None:
        self.main = name
        self.sources.add(SourceFile(name, text))
        try:
            self._file(text, name, found_name(name, self.cwd), os.path.dirname(name))
        except Stop:
            pass
        self._token_limit()

    def _base(self, length: int) -> int:
        base = self.next_base
        self.next_base += length + 2
        return base

    def _file(self, text: str, shown: str, raw: str, folder: str, path: str = "") -> None:
        f = File(text, shown, raw, self._base(len(text)), folder)
        self.folders.insert(0, folder)
        self.depth += 1
        conds: list[list] = []  # [outer enabled, a branch taken, directive, line]
        enabled = True
        # the text's comments, splices and literals: (start, end, what is written for it: None
        # for a literal, written as it is; "\n" for ``//`` comments on lines that follow)
        opaque: list[tuple[int, int, str | None]] = []
        n = len(text)
        pos = chunk = 0
        search = STRUCT.search
        comments = COMMENT_LINES.match
        ahead, directive_at = CONDITIONAL_AHEAD.search, STRUCT.match
        skip_ahead = SKIP_AHEAD
        dm = None  # a skipped group's next conditional directive (at ``dpos``), and the
        dpos = cpos = spos = -1  # next ``/*`` and ``\\`` (see below)
        m = FIRST_DIRECTIVE.match(text)
        while True:
            if m is None:
                # a directive's match starts at the newline before it: one just before ``pos``
                # (after a directive, after a splice) is searched from there
                at = pos - 1 if pos and text[pos - 1] == "\n" else pos
                if not enabled and skip_ahead:
                    # a skipped group: where no block comment and no splice (the only ways a
                    # line's ``#`` is hidden or made: ``files.CONDITIONAL_AHEAD``) lies before
                    # the next conditional directive, that line is the next place of interest,
                    # whatever ``//`` comments, literals and other directives (which a skipped
                    # group passes over) lie before it.  Each search's answer holds until
                    # ``at`` passes it (the text is searched once, not once a line)
                    if dpos < at:
                        dm = ahead(text, at)
                        dpos = n if dm is None else dm.start()
                        if dm is not None:
                            dm = directive_at(text, dpos)
                    if cpos < at:
                        cpos = text.find("/*", at)
                        if cpos < 0:
                            cpos = n
                    if spos < at:
                        spos = text.find("\\", at)
                        if spos < 0:
                            spos = n
                    m = dm if cpos >= dpos and spos >= dpos else search(text, at)
                else:
                    m = search(text, at)
                if m is None:
                    break
            s, me, g = m.start(), m.end(), m.group()
            m = None
            c = g[-1]
            if c == "#" and g[0] == "\n":
                s += 1
            if c == "#":
                if enabled and chunk < s:
                    self._text(f, chunk, s, opaque)
                opaque = []
                e = text.find("\n", me)
                if e < 0:
                    e = n
                if SPECIAL.search(text, me, e) is None:
                    # (most lines) no comment or splice: the line is its text
                    # (``directive_line``), and its name is read here
                    named = _DIRECTIVE_NAME.match(text, me, e)
                    if named is None:
                        name, name_end = "", 0
                    else:
                        name, name_end = named.group(1), named.end() - me
                    if not enabled and name not in _CONDITIONALS:
                        # in a skipped group, a line that is plainly not a conditional
                        # directive is passed over (a third of libretro's directives)
                        pos = chunk = min(e + 1, n)
                        continue
                    body, end = text[me:e], min(e + 1, n)
                else:
                    name, name_end = None, 0
                    end, body, open_at = directive_line(text, me)
                    if open_at >= 0:
                        self._open_comment(f, open_at)
                line = f.line(s)
                enabled = self._directive(
                    f, body, line, s, me - 1, conds, enabled, path, name, name_end
                )
                pos = chunk = end
            elif g == "/*":
                e = text.find("*/", me)
                if e < 0:
                    self._open_comment(f, s)
                pos = n if e < 0 else e + 2
                opaque.append((s, pos, " "))
            elif g == "//":
                # the comment, and those that fill the lines after it (one entry: see
                # ``Output.verbatim``)
                pos = comments(text, s).end()  # type: ignore[union-attr]
                opaque.append((s, pos, "\n" if text.find("\n", s, pos) >= 0 else ""))
            elif c == "\n":  # a line splice
                pos = s + 2
                opaque.append((s, pos, " "))
            else:
                lit = STRING.match(text, s)
                pos = lit.end() if lit is not None else s + 1
                opaque.append((s, pos, None))
        if enabled and chunk < n:
            self._text(f, chunk, n, opaque)
        for entry in conds:
            self.diags.warning("W0006", f"unmatched #{entry[2]}", Span(shown, entry[3], 1))
        self.depth -= 1
        del self.folders[0]

    def _open_comment(self, f: File, at: int) -> None:
        where = Span(f.shown, f.line(at), f.col(at))
        self.diags.error("E0060", "the file ends inside this comment", where)  # cgc: C0121

    # -- text between directives

    def _text(self, f: File, a: int, b: int, opaque: list[tuple[int, int, str | None]]) -> None:
        text = f.text
        cur = a
        k = 0
        nop = len(opaque)
        macros = self.macros
        if len(macros) * (b - a + _FIND_CALL) < _FINDALL_PER_FIND * (b - a):
            # few macros for the text's length: one ``str.find`` of each name is cheaper than
            # listing the text's names (``_uses`` over names the text lacks finds nothing
            # that ``_text`` keeps: see ``_uses``)
            used: Collection[str] = macros.keys()
        else:
            used = macros.keys() & set((_ASCII_NAME if f.ascii else _NAME).findall(text, a, b))
        if not used:
            self.out.verbatim(f, a, b, opaque)
            return
        for s, e, name in _uses(text, a, b, used):
            if s < cur:
                continue
            if s > 0 and (text[s - 1].isalnum() or text[s - 1] == "_"):
                # after digits (``1.0f``) a name starts (lex.TOKEN); inside a name it does not
                k0 = s - 1
                while k0 > a and (text[k0 - 1].isalnum() or text[k0 - 1] == "_"):
                    k0 -= 1
                if not text[k0:s].isdigit():
                    continue
            while k < nop and opaque[k][1] <= s:
                k += 1
            if k < nop and opaque[k][0] <= s:
                continue  # in a comment or a literal
            self.out.verbatim(f, cur, s, opaque)
            cur = self._invoke(f, name, s, e, b, opaque)
        self.out.verbatim(f, cur, b, opaque)

    def _invoke(
        self, f: File, name: str, s: int, e: int, b: int, opaque: list[tuple[int, int, str | None]]
    ) -> int:
        """Expand the macro used at ``s`` (its name ends at ``e``); the text after the use."""
        site = (f.shown, f.line(s), s - f.text.rfind("\n", 0, s))
        src = TextSource(f.text, e, b, f.base)
        out = self.out
        expander = self.expander
        expander.line, expander.file = self._logical(f, site[1])
        expander.produced = 0
        expander.errors = []
        written: list[Token] = []
        try:
            expander.run([(ID, name, f.base + s, NO_HIDE)], src, written)
        except TooMany as e_:
            self._too_many(e_, Span(f.shown, site[1], 1))
            raise Stop from None
        finally:
            out.tokens(written, site)
        out.space = False
        for message in expander.errors:
            self.diags.error("E0001", message, Span(f.shown, site[1], 1))
        if src.kept is not None:  # a use with the wrong arguments: they stay as written
            self.out.verbatim(f, src.kept[0], src.kept[1], opaque)
        return src.pos

    def _too_many(self, e: TooMany, where: Span) -> None:
        if e.nesting:
            self.diags.error("E0061", str(e), where)
        else:
            self.diags.error("E0006", str(e), where)

    def _logical(self, f: File, line: int) -> tuple[int, str]:
        """``__LINE__`` and ``__FILE__`` at ``line`` of ``f``, after its ``#line`` directives
        (as cgc: ``#line 10 "x.cg"`` makes the next line's ``__FILE__`` "x.cg")."""
        entries = self.line_directives.get(f.shown)
        if entries:
            k = bisect.bisect_left(entries, (line,)) - 1
            if k >= 0:
                at, number, name = entries[k]
                return number + (line - at - 1), name or f.raw
        return line, f.raw

    # -- directives

    def _directive(
        self,
        f: File,
        body: str,
        line: int,
        start: int,
        hash_at: int,
        conds: list[list],
        enabled: bool,
        path: str,
        name: str | None = None,
        at: int = 0,
    ) -> bool:
        """Handle one directive; whether the text after it is kept.  ``name`` and ``at``
        (where in ``body`` the name ends) where the caller has read them, else None."""
        if name is None:
            named = _DIRECTIVE_NAME.match(body)
            name, at = (named.group(1), named.end()) if named is not None else ("", 0)
        if not enabled:
            # in a skipped group only the conditional directives count, and of them only
            # their name: the line is not read as tokens (a third of a libretro compile's
            # directives are skipped, most in the include-guarded second reads of a header)
            if name in ("if", "ifdef", "ifndef"):
                conds.append([False, True, name, line])
                return False
            if name not in _CONDITIONALS:
                return False
        if name in _QUICK:
            # the common forms, read without tokens (as the general reading below would)
            kept = self._quick(name, body, at, line, conds)
            if kept is not None:
                return kept
        elif name == "include":
            if self._quick_include(f, body, at, line):
                return True
        elif name == "pragma":
            if self._quick_pragma(f, body, at, line, hash_at, path):
                return True
        toks = tokens(body, self._base(len(body)))
        i = 0
        while i < len(toks) and toks[i][0] == WS:
            i += 1
        if i == len(toks):
            return enabled  # the null directive
        name = toks[i][1]
        args = toks[i + 1 :]
        while args and args[0][0] == WS:
            args = args[1:]
        while args and args[-1][0] == WS:
            args = args[:-1]
        where = Span(f.shown, line, 1)
        diags = self.diags
        if name in ("if", "ifdef", "ifndef"):
            if not enabled:
                conds.append([False, True, name, line])
                return False
            if name == "if":
                value = self._condition(f, args, line, where)
            elif not args or args[0][0] != ID:
                diags.error("E0001", f"#{name} needs a macro name", where)
                value = True  # as cgc: the group is kept
            else:
                value = (args[0][1] in self.macros) == (name == "ifdef")
            conds.append([True, value, name, line])
            return value
        if name == "elif":
            if not conds:
                diags.warning("W0006", "unmatched #elif", where)
                return enabled
            top = conds[-1]
            if not top[0] or top[1]:
                return False
            value = self._condition(f, args, line, where)
            top[1] = value
            return value
        if name == "else":
            if not conds:
                diags.warning("W0006", "unmatched #else", where)
                return enabled
            top = conds[-1]
            value = top[0] and not top[1]
            top[1] = True
            return value
        if name == "endif":
            if not conds:
                diags.warning("W0006", "unmatched #endif", where)
                return enabled
            return conds.pop()[0]
        if not enabled:
            return False
        if name == "define":
            try:
                m = parse_define(args)
            except MacroError as e:
                diags.error("E0001", str(e), where)
            else:
                if m.name == "defined":
                    diags.error("E0001", "'defined' cannot be a macro's name", where)
                else:
                    self.macros[m.name] = m
        elif name == "undef":
            if not args or args[0][0] != ID:
                diags.error("E0001", "#undef needs a macro name", where)
            else:
                self.macros.pop(args[0][1], None)
        elif name == "include":
            self._include(f, args, where)
        elif name == "line":
            if args and args[0][0] == NUM and args[0][1].isascii() and args[0][1].isdigit():
                words = [t[1] for t in args if t[0] != WS]
                file = words[1].strip('"') if len(words) > 1 else ""
                bisect.insort(
                    self.line_directives.setdefault(f.shown, []), (line, int(args[0][1]), file)
                )
            # cgc drops a #line it cannot read without a word
        elif name == "error":
            diags.error("E0007", f"#error {_text_of(args)}".rstrip(), where)
        elif name == "warning":
            diags.warning("W0005", f"#warning {_text_of(args)}".rstrip(), where)
        elif name == "pragma":
            self._pragma(f, toks[i:], line, hash_at, path)
        else:
            diags.error("E0004", f"unknown preprocessor directive '#{name}'", where)
        return True

    def _quick(self, name: str, body: str, at: int, line: int, conds: list[list]) -> bool | None:
        """An enabled directive of a common form, without its tokens: whether the text after
        it is kept; None where it is not of such a form (nor an error: those take the general
        reading)."""
        if name == "define":
            m = _DEFINE.match(body, at)
            if m is None:
                return None
            macro, params, end = m.group(1), m.group(2), m.end()
            if params is None:
                if body.startswith("(", end):
                    return None  # a parameter list the pattern does not read: perhaps an error
                names = None
            else:
                blanks = " \t\f\v"
                names = [p.strip(blanks) for p in params.split(",")] if params.strip(blanks) else []
                if len(set(names)) != len(names) or "#" in body[end:]:
                    return None  # an error, or ``#`` to check: read now
            if macro == "defined":
                return None
            self.macros[macro] = Macro.lazy(macro, names, body, end, self._base(len(body)))
            return True
        if name == "endif" or name == "else":
            if not conds:
                return None  # the warning
            if name == "endif":
                return conds.pop()[0]
            top = conds[-1]
            value = top[0] and not top[1]
            top[1] = True
            return value
        if name == "ifdef" or name == "ifndef":
            m = _NAME_AFTER.match(body, at)
            if m is None:
                return None
            value = (m.group(1) in self.macros) == (name == "ifdef")
            conds.append([True, value, name, line])
            return value
        if name == "undef":
            m = _NAME_AFTER.match(body, at)
            if m is None:
                return None
            self.macros.pop(m.group(1), None)
            return True
        # ``#if`` and ``#elif`` of one ``defined`` (their most common forms)
        group: list | None = None  # the #elif's group
        if name == "elif":
            if not conds:
                return None  # the warning
            group = conds[-1]
            if not group[0] or group[1]:
                return False
        m = _IF_DEFINED.match(body, at)
        if m is None:
            return None
        value = ((m.group(2) or m.group(3)) in self.macros) != bool(m.group(1))
        if group is None:
            conds.append([True, value, name, line])
        else:
            group[1] = value
        return value

    def _quick_include(self, f: File, body: str, at: int, line: int) -> bool:
        """``#include "name"`` without the line's tokens; False where the line is not so."""
        quoted = _INCLUDE_QUOTED.match(body, at)
        if quoted is None:
            return False
        self._include(f, [], Span(f.shown, line, 1), quoted.group(1))
        return True

    def _condition(self, f: File, args: list[Token], line: int, where: Span) -> bool:
        diags = self.diags
        try:
            toks = self._defined(args)
            expander = self.expander
            expander.line, expander.file, expander.produced = line, f.raw, 0
            expander.errors = []
            expander.line, expander.file = self._logical(f, line)
            expander.in_if = True
            try:
                toks = expander.expand(toks)
            except TooMany as e:
                self._too_many(e, where)
                raise Stop from None
            finally:
                expander.in_if = False
            for message in expander.errors:
                diags.error("E0001", message, where)
            return evaluate(self._defined(toks)) != 0
        except ExprError as e:
            diags.error("E0001", str(e), where)
            return False

    def _defined(self, toks: list[Token]) -> list[Token]:
        """``defined X`` and ``defined(X)`` as 1 or 0."""
        if "defined" not in map(itemgetter(1), toks):  # (as a name: no other token is so)
            return toks
        out: list[Token] = []
        i = 0
        n = len(toks)
        while i < n:
            t = toks[i]
            i += 1
            if not (t[0] == ID and t[1] == "defined"):
                out.append(t)
                continue
            while i < n and toks[i][0] == WS:
                i += 1
            paren = i < n and toks[i][1] == "("
            if paren:
                i += 1
                while i < n and toks[i][0] == WS:
                    i += 1
            if i >= n or toks[i][0] != ID:
                raise ExprError("'defined' needs a macro name")
            value = toks[i][1] in self.macros
            i += 1
            if paren:
                while i < n and toks[i][0] == WS:
                    i += 1
                if i >= n or toks[i][1] != ")":
                    raise ExprError("')' is missing after 'defined ('")
                i += 1
            out.append((NUM, "1" if value else "0", -1, NO_HIDE))
        return out

    def _define_text(self, text: str) -> None:
        """A ``-D`` define: ``NAME VALUE`` as a ``#define`` line."""
        try:
            m = parse_define(tokens(text, self._base(len(text))))
        except MacroError as e:
            where = Span("<command line>", 1, 1)
            self.diags.error("E0001", f"-D{text.split(' ', 1)[0]}: {e}", where)
        else:
            self.macros[m.name] = m

    def _pragma(self, f: File, toks: list[Token], line: int, hash_at: int, path: str) -> None:
        words = [t[1] for t in toks if t[0] != WS and t[0] != NL]
        self._pragma_words(f, " ".join(words), words[1:2] == ["once"], line, hash_at, path)

    def _quick_pragma(
        self, f: File, body: str, at: int, line: int, hash_at: int, path: str
    ) -> bool:
        """``_pragma`` without the line's tokens, where the line as written names ``pragma``
        (``read_pragma`` then reads the written line, and of the words only their quotes,
        which are the body's where it has no ``/``: its comments were made blanks, but a
        splice can make one of ``/`` and ``*``); False where it cannot."""
        if "/" in body:
            return False
        written = self._written(f, hash_at)
        if "pragma" not in written:
            return False
        second = _NAME_AFTER.match(body, at)
        once = second is not None and second.group(1) == "once"
        self._pragma_words(f, body, once, line, hash_at, path, written)
        return True

    @staticmethod
    def _written(f: File, hash_at: int) -> str:
        """The line of the ``#`` at ``hash_at`` as the file has it."""
        start = f.text.rfind("\n", 0, hash_at) + 1
        end = f.text.find("\n", hash_at)
        return f.text[start : end if end >= 0 else len(f.text)].strip()

    def _pragma_words(
        self,
        f: File,
        text: str,
        once: bool,
        line: int,
        hash_at: int,
        path: str,
        written: str | None = None,
    ) -> None:
        """``#pragma once``, or the pragma read (``read_pragma``) from its line as written
        (``_written``, where the caller has not read it already)."""
        if once:
            self.once.add(path or absolute(f.shown, self.cwd))
            return
        span = Span(f.shown, line, f.col(hash_at))
        if written is None:
            written = self._written(f, hash_at)
        written = written or f"#{text}"
        read_pragma(written, text, span, self.diags, self.parameters)

    # -- includes

    def _include(
        self, f: File, args: list[Token], where: Span, quoted: str | None = None
    ) -> None:
        """``#include`` of ``args`` (its tokens), or of the name ``quoted`` (``#include "x"``,
        read without tokens)."""
        diags = self.diags
        if self.depth >= MAX_INCLUDE_DEPTH:
            diags.error(
                "E0003",
                f"#include nested more than {MAX_INCLUDE_DEPTH} files deep",
                where,
                "does a file include itself, or two files each other?",
            )
            raise Stop
        self.includes += 1
        if self.includes > MAX_INCLUDES:
            diags.error("E0003", f"more than {MAX_INCLUDES} #include directives", where)
            raise Stop
        if quoted is not None:
            self._search(quoted, False, self.folders + self.include_dirs, where)
            return
        if args and args[0][1] != "<" and args[0][0] != STR:
            expander = self.expander
            expander.line, expander.file, expander.produced = where.line, f.raw, 0
            expander.errors = []
            try:
                args = [t for t in expander.expand(args) if t[0] != WS]
            except TooMany as e:
                self._too_many(e, where)
                raise Stop from None
        if not args:
            diags.error("E0001", "#include needs a file name", where)
            return
        system = args[0][1] == "<"
        if system:
            close = next((k for k, t in enumerate(args) if t[1] == ">"), None)
            if close is None:
                diags.error("E0001", "#include <...> has no closing '>'", where)
                return
            filename = "".join(t[1] for t in args[1:close])
            folders = self.include_dirs or [""]
        elif args[0][0] == STR and args[0][1][0] == '"':
            filename = args[0][1][1:-1]
            folders = self.folders + self.include_dirs
        else:
            first = args[0][1]
            if first.startswith('"'):
                diags.error("E0008", "the line ends inside the #include's string", where)
            else:
                self._not_found(first, False, where)
            return
        self._search(filename, system, folders, where)

    def _search(self, filename: str, system: bool, folders: list[str], where: Span) -> None:
        """Read the first of ``folders``' ``filename`` that opens (a warning where none does)."""
        diags = self.diags
        cwd = self.cwd
        for folder in folders:
            full = absolute(os.path.join(folder, filename), cwd)
            if full in self.once:
                return
            if "\0" in full:
                continue  # (a folder is skipped by ``read_source``'s IsADirectoryError)
            try:
                text = read_source(full)
            except SourceTooLarge:
                diags.error(
                    "E0005",
                    f"include file '{full}' is too large (more than {MAX_SOURCE_BYTES} bytes)",
                    where,
                )
                raise Stop from None
            except (OSError, ValueError):
                continue
            text = unix_newlines(text)
            raw = found_name(full, cwd)
            shown = self.main if absolute(self.main, cwd) == full else raw
            self.sources.add(SourceFile(shown, text))
            self._file(text, shown, raw, os.path.dirname(full), full)
            return
        self._not_found(filename, system, where)

    def _not_found(self, filename: str, system: bool, where: Span) -> None:
        shown = filename if filename.isprintable() else filename.encode(
            "unicode_escape").decode("ascii")
        # cgc skips an #include it cannot open without a word; cgpy follows its verdict
        # but says so, since the names it would have declared are then missing
        self.diags.warning(
            "W0002",
            f"cannot open include file '{shown}': ignored",
            where,
            "searched the -I folders (an #include <...> does not look beside the file)"
            if system
            else "searched the including file's folder and the -I folders",
        )

    # -- the limit on the whole output

    def _token_limit(self) -> None:
        out = self.out
        total = out.pos
        if total <= MAX_TOKENS:
            return  # fewer characters than the limit: fewer tokens too
        text = "".join(out.parts)
        out.parts = [text]
        count = 0
        for m in _OUT_TOKEN.finditer(text):
            count += 1
            if count > MAX_TOKENS:
                cut = m.start()
                k = bisect.bisect_right(out.offsets, cut) - 1
                file, line, _ = out.origins[max(k, 0)] if out.origins else (self.main, 1, 1)
                self.diags.error(
                    "E0006",
                    f"the program is more than {MAX_TOKENS} tokens long after macro expansion",
                    Span(file, line, 1),
                )
                out.parts = [text[:cut]]
                out.pos = cut
                del out.offsets[k + 1 :]
                del out.origins[k + 1 :]
                return


def _uses(text: str, a: int, b: int, names: Collection[str]) -> list[tuple[int, int, str]]:
    """Where any of ``names`` occurs in ``text[a:b]`` not followed by a word character, in
    order: (start, end, name).  ``_text`` then drops those inside a name (after digits a name
    starts); an occurrence of one name inside another's is always dropped so (the other starts
    with a letter).  What ``_text`` keeps of a name's occurrences is where the name is one of
    the text's names (``_NAME.findall``), so ``names`` may hold names the text lacks.  Found
    with ``str.find``, not a pattern of the names: a pattern takes 0.1-0.3 ms to compile, and
    most programs' text uses a set of names of its own."""
    found: list[tuple[int, int, str]] = []
    find = text.find
    for name in names:
        k = len(name)
        s = find(name, a, b)
        while s >= 0:
            e = s + k
            if e < b and (text[e].isalnum() or text[e] == "_"):
                s = find(name, s + 1, b)
                continue
            found.append((s, e, name))
            s = find(name, e, b)
    if len(names) > 1:
        found.sort()
    return found


def _text_of(args: list[Token]) -> str:
    return "".join(t[1] for t in args).strip()
