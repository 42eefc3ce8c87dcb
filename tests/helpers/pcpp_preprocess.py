"""The preprocessor cgpy had before its own (``cgpy/frontend/cpp``): pcpp, with a map from every
output character back to the source.  Kept for the tests only, as the reference that
``tests/test_cpp_equivalence.py`` compares the new one with (pcpp is a test dependency now).
Its fast path for texts without directives (``frontend/plain.py``) is gone with it.

pcpp does the work (``#define`` object- and function-like, ``#undef``, ``#if``/``#elif``/
``#ifdef``/``#ifndef``, ``defined``, ``#include`` relative to the including file and ``-I`` dirs,
``#line``).  This module rebuilds the output text from pcpp's tokens and records, for each token,
the original file, line and column; a token produced by a macro expansion maps to the place
where the macro was used.  ``#pragma`` lines are dropped with a warning (cgc's profile pragmas
have no meaning for cgpy).

Limits (``frontend/limits.py``): an include nested deeper than ``MAX_INCLUDE_DEPTH`` (a file that
includes itself, an include cycle) or more than ``MAX_INCLUDES`` includes is E0003, a file over
``MAX_SOURCE_BYTES`` E0005, more than ``MAX_TOKENS`` tokens after macro expansion E0006; each stops
the preprocessor at once.  pcpp fails on some malformed directives (``#define`` cut short at the
end of the file, ``#pragma`` alone); they are completed here so that pcpp reports them.
"""

from __future__ import annotations

import bisect
import copy
import functools
import io
import os
from collections.abc import Iterable
from typing import Any

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import SourceFile, SourceRegistry, Span
from cgpy.frontend.limits import MAX_INCLUDE_DEPTH, MAX_INCLUDES, MAX_SOURCE_BYTES, MAX_TOKENS
from cgpy.frontend.pragmas import PragmaParameter, read_pragma
from cgpy.frontend.preprocess import PreprocessedText, _apply_line_directives
from cgpy.frontend.reading import SourceTooLarge, read_source, strip_bom, unix_newlines

_WORD = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.")
_OPS = set("+-*/%<>=!&|^~")





def _shown(name: str) -> str:
    """A file name as written, with unprintable characters (a NUL) escaped."""
    return name if name.isprintable() else name.encode("unicode_escape").decode("ascii")


class _Stop(Exception):
    """A limit was reached (its diagnostic is in the bag): preprocessing ends here."""


#: directives whose arguments pcpp indexes without checking that there are any
#: the starts of pcpp's messages about an unmatched conditional directive
_UNMATCHED = ("Misplaced #", "Unterminated #")


def _unmatched_name(msg: str) -> str:
    """The directive an unmatched-conditional message of pcpp names (``if`` for "#if 1")."""
    word = msg.split("#", 1)[1].split()[0] if "#" in msg else "if"
    return word if word in ("if", "ifdef", "ifndef", "elif", "else", "endif") else "if"


def _bad_macro_parameters(toks: list[Any]) -> bool:
    """Whether a ``#define``'s tokens give a function-like macro whose parameter list is not
    names between commas: an empty one (``F(,)``, ``F(a,)``), an unclosed one, or ``...``
    (cgc has no variadic macros: C0105 for all of them)."""
    if len(toks) < 2 or toks[0].type != "CPP_ID" or toks[1].value != "(":
        return False  # an object-like macro (a blank before ``(`` makes it one)
    inside: list[Any] = []
    for t in toks[2:]:
        if t.value == ")":
            break
        if not (t.type == "CPP_WS" or t.value.isspace()):
            inside.append(t)
    else:
        return True  # no closing parenthesis
    if not inside:
        return False  # F()
    names, commas = inside[0::2], inside[1::2]
    return (
        len(inside) % 2 == 0
        or any(t.type != "CPP_ID" for t in names)
        or any(t.value != "," for t in commas)
    )


def _defined_without_name(toks: list[Any]) -> bool:
    """Whether an #if expression has a ``defined`` with no macro name after it."""
    words = [t.value for t in toks if t.type != "CPP_WS"]
    for i, word in enumerate(words):
        if word != "defined":
            continue
        rest = words[i + 1 : i + 3]
        if not rest or (rest[0] == "(" and (len(rest) < 2 or not _is_name(rest[1]))):
            return True
        if rest[0] != "(" and not _is_name(rest[0]):
            return True
    return False


def _is_name(word: str) -> bool:
    return word.isidentifier()


_NEEDS_ARGS = ("define", "undef", "ifdef", "ifndef", "if", "elif", "pragma")


class _Hooks:
    """What pcpp's hooks report into: one compile's diagnostics, sources and ``#line`` table."""

    def __init__(
        self,
        diags: DiagnosticBag,
        sources: SourceRegistry,
        line_directives: dict[str, list[tuple[int, int, str]]],
        file_texts: dict[str, str],
    ):
        self.diags = diags
        self.sources = sources
        self.line_directives = line_directives
        self.file_texts = file_texts


def _Preprocessor(
    diags: DiagnosticBag,
    sources: SourceRegistry,
    line_directives: dict[str, list[tuple[int, int, str]]],
    file_texts: dict[str, str],
) -> Any:  # an instance of a pcpp.Preprocessor subclass (pcpp has no type information)
    """pcpp's Preprocessor with its errors turned into diagnostics.  The subclass and pcpp's
    lexer are made once per process (building the lexer's master pattern cost ~1 ms a compile);
    each compile gets a clone of the lexer and its own hooks."""
    cls, lexer = _impl()
    return cls(_Hooks(diags, sources, line_directives, file_texts), lexer.clone())


@functools.cache
def _impl() -> tuple[type, Any]:
    from pcpp import Action, OutputDirective, Preprocessor  # lazy: pcpp imports ply
    from pcpp.parser import default_lexer

    class Impl(Preprocessor):
        includes = 0
        directive = None  # the directive being handled: where errors without a line are

        def __init__(self, hooks: _Hooks, lexer: Any):
            self.hooks = hooks
            super().__init__(lexer)

        def on_error(self, file, line, msg):
            diags = self.hooks.diags
            if (not file or not line) and self.directive is not None:
                file, line = self.directive.source, self.directive.lineno
            span = Span(str(file or "<input>"), max(1, int(line or 1)), 1)
            if msg.startswith(_UNMATCHED):
                # cgc only warns (C7102) about an unmatched #if, #elif, #else or #endif
                diags.warning("W0006", f"unmatched #{_unmatched_name(msg)}", span)
                return
            diags.error("E0001", f"preprocessor: {msg}", span)
            self.return_code += 1

        def on_directive_handle(self, directive, toks, ifpassthru, precedingtoks):
            diags = self.hooks.diags
            self.directive = directive
            name = directive.value
            if name in _NEEDS_ARGS and len(toks) < 4:
                # pcpp reads args[0] (#define, #pragma) up to args[3] (#if !defined X)
                # unchecked; blank padding makes it report a missing name or expression.
                pad = copy.copy(directive)
                pad.type, pad.value = "CPP_WS", " "
                if name in ("define", "undef", "ifdef", "ifndef", "pragma") and not toks:
                    if name == "pragma":
                        pad.type, pad.value = "CPP_ID", "_"
                    else:
                        self.on_error(
                            directive.source, directive.lineno, f"#{name} needs a macro name"
                        )
                        raise OutputDirective(Action.IgnoreAndRemove)
                toks.extend(copy.copy(pad) for _ in range(4 - len(toks)))
            if name == "define" and _bad_macro_parameters(toks):
                # pcpp indexes an empty parameter (``#define F(,)``) unchecked; cgc: C0105
                self.on_error(
                    directive.source,
                    directive.lineno,
                    f"malformed parameter list in #define {toks[0].value}",
                )
                raise OutputDirective(Action.IgnoreAndRemove)
            if name in ("if", "elif") and _defined_without_name(toks):
                # pcpp takes a bare `defined` as false; cgc rejects it (C0105)
                message = f"'defined' in #{name} needs a macro name"
                self.on_error(directive.source, directive.lineno, message)
            if name == "include":
                where = Span(str(directive.source), int(directive.lineno), 1)
                if self.include_depth >= MAX_INCLUDE_DEPTH:
                    diags.error(
                        "E0003",
                        f"#include nested more than {MAX_INCLUDE_DEPTH} files deep",
                        where,
                        "does a file include itself, or two files each other?",
                    )
                    raise _Stop
                self.includes += 1
                if self.includes > MAX_INCLUDES:
                    diags.error("E0003", f"more than {MAX_INCLUDES} #include directives", where)
                    raise _Stop
            return True

        def on_include_not_found(self, is_malformed, is_system_include, curdir, includepath):
            diags = self.hooks.diags
            line = self.directive.lineno if self.directive is not None else 1
            source = self.directive.source if self.directive is not None else None
            where = Span(str(source or "<input>"), int(line), 1)
            if includepath.startswith('"') and (len(includepath) < 2 or includepath[-1] != '"'):
                diags.error("E0008", "the line ends inside the #include's string", where)
                raise OutputDirective(Action.IgnoreAndRemove)
            # cgc skips an #include it cannot open without a word; cgpy follows its verdict
            # but says so, since the names it would have declared are then missing
            diags.warning(
                "W0002",
                f"cannot open include file '{_shown(includepath)}': ignored",
                Span(str(source or "<input>"), int(line), 1),
                "searched the -I folders (an #include <...> does not look beside the file)"
                if is_system_include
                else "searched the including file's folder and the -I folders",
            )
            raise OutputDirective(Action.IgnoreAndRemove)

        def on_unknown_macro_in_defined_expr(self, tok):
            return False

        def on_unknown_macro_in_expr(self, ident):
            return 0

        def on_directive_unknown(self, directive, toks, ifpassthru, precedingtoks):
            diags = self.hooks.diags
            if directive.value == "pragma":
                return None
            if directive.value == "line":
                words = [t.value for t in toks if t.type != "CPP_WS"]
                if words and words[0].isascii() and words[0].isdigit():
                    name = words[1].strip('"') if len(words) > 1 else None
                    source = str(directive.source)
                    entries = self.hooks.line_directives.setdefault(source, [])
                    entry = (int(directive.lineno), int(words[0]), name or "")
                    bisect.insort(entries, entry)
                    raise OutputDirective(Action.IgnoreAndRemove)
                # cgc drops a #line it cannot read without a word
                raise OutputDirective(Action.IgnoreAndRemove)
            where = Span(str(directive.source), int(directive.lineno), 1)
            if directive.value in ("error", "warning"):
                text = "".join(t.value for t in toks).strip()
                if directive.value == "error":  # cgc: error C0000 with the text
                    diags.error("E0007", f"#error {text}".rstrip(), where)
                    self.return_code += 1
                else:  # cgc: warning C0000 with the text
                    diags.warning("W0005", f"#warning {text}".rstrip(), where)
                raise OutputDirective(Action.IgnoreAndRemove)
            diags.error(  # cgc C0104
                "E0004", f"unknown preprocessor directive '#{directive.value}'", where
            )
            self.return_code += 1
            raise OutputDirective(Action.IgnoreAndRemove)

        expansion_site: Span | None = None  # where the line being expanded is

        def expand_macros(self, tokens, expanding_from=None):
            # pcpp expands a whole line before it yields a token: the cap must be here
            # (it recurses through this method, so each partial expansion is checked)
            outermost = self.expansion_site is None
            if outermost:
                first = next((t for t in tokens if t.type != "CPP_WS"), None)
                line = int(first.lineno or 1) if first is not None else 1
                self.expansion_site = Span(str(getattr(first, "source", "<input>")), line, 1)
            try:
                out = super().expand_macros(tokens, expanding_from or [])
                if len(out) > MAX_TOKENS:
                    self.hooks.diags.error(
                        "E0006",
                        f"a macro expands to more than {MAX_TOKENS} tokens",
                        self.expansion_site,
                    )
                    raise _Stop
            finally:
                if outermost:
                    self.expansion_site = None
            return out

        def on_file_open(self, is_system_include, includepath):
            # pcpp probes every folder with this; an OSError means "not here"
            if "\0" in includepath:
                raise OSError("a NUL byte in the file name")
            if os.path.isdir(includepath):
                raise IsADirectoryError(includepath)
            try:
                text = read_source(includepath)
            except SourceTooLarge:
                line = self.directive.lineno if self.directive is not None else 1
                source = self.directive.source if self.directive is not None else None
                self.hooks.diags.error(
                    "E0005",
                    f"include file '{includepath}' is too large (more than "
                    f"{MAX_SOURCE_BYTES} bytes)",
                    Span(str(source or "<input>"), int(line), 1),
                )
                raise _Stop from None
            text = unix_newlines(text)
            self.hooks.sources.add(SourceFile(includepath, text))
            self.hooks.file_texts[includepath] = text
            return io.StringIO(text)

    return Impl, default_lexer()


def preprocess(
    text: str,
    name: str,
    diags: DiagnosticBag,
    sources: SourceRegistry,
    defines: dict[str, str] | None = None,
    include_dirs: list[str] | None = None,
) -> PreprocessedText:
    text = unix_newlines(strip_bom(text))
    line_directives: dict[str, list[tuple[int, int, str]]] = {}
    file_texts: dict[str, str] = {name: text, "\0main": name}
    pp = _Preprocessor(diags, sources, line_directives, file_texts)
    pp.line_directive = None
    for key, value in (defines or {}).items():
        pp.define(f"{key} {value}")
    # `#include "x"` searches the including file's folder (pcpp's curdir), then the -I
    # folders; `#include <x>` the -I folders only, as cgc and the Cg runtime search
    # (a <x> beside the file is not found: cgc then reports its names undefined)
    for d in include_dirs or []:
        pp.add_path(d)
    sources.add(SourceFile(name, text))
    pp.parse(text, name)
    tokens = _tokens(iter(pp.token, None), diags)


    parts: list[str] = []
    parameters: list[PragmaParameter] = []
    offsets: list[int] = []
    origins: list[tuple[str, int, int]] = []
    pos = 0
    prev = None  # the previous emitted non-whitespace token
    lines = _Lines(file_texts)
    starts_of: str | None = None
    starts: list[int] = []
    names = _Names(file_texts)
    plain_end: tuple[str, int, int] | None = None  # (source, line, end lexpos) of the last
    # token not from a macro expansion: an expansion's tokens map to the text after it
    i = 0
    n = len(tokens)
    at_line_start = True
    while i < n:
        tok = tokens[i]
        kind = tok.type
        value = tok.value
        if kind in _BLANKS:
            newlines = value.count("\n")
            ws = "\n" * newlines or " "
            parts.append(ws)
            pos += len(ws)
            prev = None
            if newlines:
                at_line_start = True
            i += 1
            continue
        if at_line_start and kind == "CPP_POUND":
            j = i + 1
            while j < n and tokens[j].type == "CPP_WS" and "\n" not in tokens[j].value:
                j += 1
            if j < n and tokens[j].value == "pragma":
                k = j
                words = []
                while k < n and not (tokens[k].type == "CPP_WS" and "\n" in tokens[k].value):
                    if tokens[k].type != "CPP_WS":
                        words.append(tokens[k].value)
                    k += 1
                text = " ".join(words)
                span = _token_span(tok, lines, names)
                # the line as written, for the message (the tokens lose its spacing: 4.0 1.0
                # came out as '4 . 0 1 . 0')
                written = (lines.line_text(span.file, span.line) or "").strip() or f"#{text}"
                read_pragma(written, text, span, diags, parameters)
                i = k
                continue
        at_line_start = False
        raw = str(tok.source)
        source = names(raw)
        line = int(tok.lineno)
        if getattr(tok, "expanded_from", None):
            origin = _expansion_origin(source, line, plain_end, lines)
        else:
            lexpos = int(tok.lexpos)
            if source is not starts_of:  # the line starts of the file the last token was in
                starts_of = source
                starts = lines.starts(source)
            origin = (source, line, lexpos - starts[bisect.bisect_right(starts, lexpos) - 1] + 1)
            plain_end = (raw, line, lexpos + len(value))
        if line_directives:
            origin = _apply_line_directives(origin, line_directives)
        if prev is not None and _needs_space(prev, tok):
            parts.append(" ")
            pos += 1
        offsets.append(pos)
        origins.append(origin)
        parts.append(value)
        pos += len(value)
        prev = tok
        i += 1
    result = PreprocessedText("".join(parts), name)
    result.parameters = parameters
    result._offsets = offsets
    result._origins = origins
    return result


#: pcpp's token types that the output keeps only as a blank or its newlines
_BLANKS = frozenset(("CPP_WS", "CPP_LINECONT", "CPP_COMMENT1", "CPP_COMMENT2"))


def pcpp_source_name(name: str) -> str:
    """The name pcpp gives its tokens' ``source`` for the main file ``name``: its absolute
    path, made relative to the working folder where it lies under it."""
    if not name:
        return ""
    absolute = os.path.abspath(name)
    here = os.path.abspath("") + os.sep
    return absolute[len(here) :] if absolute.startswith(here) else absolute


def is_plain(text: str, defines: dict[str, str] | None) -> bool:
    """Kept for the tests that switched the old fast path off: there is none now."""
    return False


def _tokens(stream: Iterable[Any], diags: DiagnosticBag) -> list[Any]:
    """The output tokens (pcpp's, or the fast path's), at most ``MAX_TOKENS`` that are not
    blanks."""
    out = []
    count = 0
    try:
        for tok in stream:
            out.append(tok)
            if tok.type != "CPP_WS":
                count += 1
                if count > MAX_TOKENS:
                    diags.error(
                        "E0006",
                        f"the program is more than {MAX_TOKENS} tokens long after macro expansion",
                        Span(str(tok.source), max(1, int(tok.lineno)), 1),
                    )
                    break
    except _Stop:
        pass
    return out


class _Lines:
    """Line starts of every file, found once, so that a column costs a binary search.

    pcpp lexes each file with every line's trailing whitespace removed (``group_lines``), so
    a token's ``lexpos`` counts in that text: columns are found from its line starts
    (``starts``), the lines themselves from the file's own (``line_text``)."""

    def __init__(self, file_texts: dict[str, str]):
        self.file_texts = file_texts
        self._starts: dict[str, list[int]] = {}
        self._raw_starts: dict[str, list[int]] = {}

    def text(self, source: str) -> str:
        if source not in self.file_texts:
            try:
                self.file_texts[source] = read_source(source)
            except (OSError, ValueError):
                self.file_texts[source] = ""
        return self.file_texts[source]

    @staticmethod
    def _line_starts(text: str) -> list[int]:
        found = [0]
        at = text.find("\n")
        while at >= 0:
            found.append(at + 1)
            at = text.find("\n", at + 1)
        return found

    def starts(self, source: str) -> list[int]:
        """Line starts in the text pcpp lexes (lines right-stripped, as ``group_lines`` does)."""
        found = self._starts.get(source)
        if found is None:
            lexed = "\n".join(x.rstrip() for x in self.text(source).splitlines())
            found = self._starts[source] = self._line_starts(lexed)
        return found

    def column(self, source: str, lexpos: int) -> int:
        starts = self.starts(source)
        return lexpos - starts[bisect.bisect_right(starts, lexpos) - 1] + 1

    def line_text(self, source: str, line: int) -> str | None:
        starts = self._raw_starts.get(source)
        if starts is None:
            starts = self._raw_starts[source] = self._line_starts(self.text(source))
        if not 1 <= line <= len(starts):
            return None
        text = self.text(source)
        start = starts[line - 1]
        end = text.find("\n", start)
        return text[start : end if end >= 0 else len(text)]


class _Names:
    """pcpp names files relative to the working folder; the main file keeps the caller's name.
    Each name pcpp uses is looked at once (an ``os.path.abspath`` per token was a tenth of a
    compile)."""

    def __init__(self, file_texts: dict[str, str]):
        self.main = file_texts.get("\0main")
        self.known: dict[str, str] = {}

    def __call__(self, source: str) -> str:
        found = self.known.get(source)
        if found is None:
            main = self.main
            if main is not None and source != main and _same_file(source, main):
                found = main
            else:
                found = source
            self.known[source] = found
        return found


def _token_span(tok, lines: _Lines, names: _Names) -> Span:
    source = names(str(tok.source))
    return Span(source, int(tok.lineno), lines.column(source, int(tok.lexpos)))


def _expansion_origin(
    source: str, line: int, plain_end: tuple[str, int, int] | None, lines: _Lines
) -> tuple[str, int, int]:
    """A macro expansion points at the macro's use: the first non-blank after the previous
    unexpanded token on this line (or the line's first non-blank)."""
    line_text = lines.line_text(source, line)
    if line_text is None:
        return (source, line, 1)
    col0 = 0
    if plain_end is not None and plain_end[1] == line:
        plain_source = plain_end[0]
        if plain_source == source or _same_file(plain_source, source):
            col0 = plain_end[2] - lines.starts(source)[line - 1]
    col0 = min(max(col0, 0), len(line_text))
    while col0 < len(line_text) and line_text[col0] in " \t":
        col0 += 1
    return (source, line, col0 + 1)


def _same_file(a: str, b: str) -> bool:
    return os.path.abspath(a) == os.path.abspath(b)


def _needs_space(prev, tok) -> bool:
    a, b = prev.value[-1:], tok.value[:1]
    if not ((a in _WORD and b in _WORD) or (a in _OPS and b in _OPS)):
        return False  # nothing to keep apart (asked first: it is the cheap question)
    return not (
        str(prev.source) == str(tok.source)
        and int(prev.lexpos) + len(prev.value) == int(tok.lexpos)
        and bool(getattr(prev, "expanded_from", None)) == bool(getattr(tok, "expanded_from", None))
    )
