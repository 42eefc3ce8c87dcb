"""Cg's C preprocessor, through pcpp, with a map from every output character back to the source.

pcpp does the work (``#define`` object- and function-like, ``#undef``, ``#if``/``#elif``/
``#ifdef``/``#ifndef``, ``defined``, ``#include`` relative to the including file and ``-I`` dirs,
``#line``).  This module rebuilds the output text from pcpp's tokens and records, for each token,
the original file, line and column; a token produced by a macro expansion maps to the place
where the macro was used.  ``#pragma`` lines are dropped with a warning (cgc's profile pragmas
have no meaning for cgpy).
"""

from __future__ import annotations

import bisect
import io
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import SourceFile, SourceRegistry, Span

_WORD = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.")
_OPS = set("+-*/%<>=!&|^~")


@dataclass
class PreprocessedText:
    """The preprocessed text and the way back from its offsets to source positions."""

    text: str
    main_file: str
    _offsets: list[int] = field(default_factory=list)
    _origins: list[tuple[str, int, int]] = field(default_factory=list)

    def span_at(self, offset: int, end_offset: int | None = None) -> Span:
        file, line, col = self._origin(offset)
        if end_offset is not None and end_offset > offset:
            efile, eline, ecol = self._origin(end_offset - 1)
            if efile == file and eline >= line:
                return Span(file, line, col, eline, ecol + 1)
        return Span(file, line, col)

    def _origin(self, offset: int) -> tuple[str, int, int]:
        if not self._offsets:
            return (self.main_file, 1, 1)
        i = bisect.bisect_right(self._offsets, offset) - 1
        if i < 0:
            return self._origins[0]
        file, line, col = self._origins[i]
        return (file, line, col + (offset - self._offsets[i]))


class _Preprocessor:
    """pcpp's Preprocessor with its errors turned into diagnostics."""

    def __new__(
        cls,
        diags: DiagnosticBag,
        sources: SourceRegistry,
        line_directives: dict[str, list[tuple[int, int, str]]],
    ) -> Any:  # an instance of a pcpp.Preprocessor subclass (pcpp has no type information)
        from pcpp import Action, OutputDirective, Preprocessor  # lazy: pcpp imports ply

        class Impl(Preprocessor):
            def on_error(self, file, line, msg):
                diags.error("E0001", f"preprocessor: {msg}", Span(str(file), int(line), 1))
                self.return_code += 1

            def on_include_not_found(
                self, is_malformed, is_system_include, curdir, includepath
            ):
                line = self.lastdirective.lineno if self.lastdirective else 1
                source = self.lastdirective.source if self.lastdirective else None
                diags.error(
                    "E0002",
                    f"cannot open include file '{includepath}'",
                    Span(str(source or "<input>"), int(line), 1),
                    "searched the including file's folder and the -I folders",
                )
                raise OutputDirective(Action.IgnoreAndRemove)

            def on_unknown_macro_in_defined_expr(self, tok):
                return False

            def on_unknown_macro_in_expr(self, ident):
                return 0

            def on_directive_unknown(self, directive, toks, ifpassthru, precedingtoks):
                if directive.value == "pragma":
                    return None
                if directive.value == "line":
                    words = [t.value for t in toks if t.type != "CPP_WS"]
                    if words and words[0].isdigit():
                        name = words[1].strip('"') if len(words) > 1 else None
                        source = str(directive.source)
                        entries = line_directives.setdefault(source, [])
                        entries.append((int(directive.lineno), int(words[0]), name or ""))
                        raise OutputDirective(Action.IgnoreAndRemove)
                diags.warning(
                    "W0003",
                    f"unknown preprocessor directive '#{directive.value}' ignored",
                    Span(str(directive.source), int(directive.lineno), 1),
                )
                raise OutputDirective(Action.IgnoreAndRemove)

            def on_file_open(self, is_system_include, includepath):
                handle = super().on_file_open(is_system_include, includepath)
                try:
                    sources.add(SourceFile(includepath, Path(includepath).read_text()))
                except OSError:
                    pass
                return handle

        return Impl()


def preprocess(
    text: str,
    name: str,
    diags: DiagnosticBag,
    sources: SourceRegistry,
    defines: dict[str, str] | None = None,
    include_dirs: list[str] | None = None,
) -> PreprocessedText:
    line_directives: dict[str, list[tuple[int, int, str]]] = {}
    pp = _Preprocessor(diags, sources, line_directives)
    pp.line_directive = None
    for key, value in (defines or {}).items():
        pp.define(f"{key} {value}")
    base = os.path.dirname(name) if name and not name.startswith("<") else "."
    pp.add_path(base or ".")
    for d in include_dirs or []:
        pp.add_path(d)
    file_texts: dict[str, str] = {name: text, "\0main": name}
    sources.add(SourceFile(name, text))
    pp.parse(text, name)

    out = io.StringIO()
    offsets: list[int] = []
    origins: list[tuple[str, int, int]] = []
    pos = 0
    prev = None  # the previous emitted non-whitespace token
    tokens = list(_tokens(pp))
    i = 0
    at_line_start = True
    while i < len(tokens):
        tok = tokens[i]
        if tok.type in ("CPP_WS", "CPP_LINECONT", "CPP_COMMENT1", "CPP_COMMENT2"):
            ws = "\n" * tok.value.count("\n") or " "
            out.write(ws)
            pos += len(ws)
            prev = None
            if "\n" in tok.value:
                at_line_start = True
            i += 1
            continue
        if at_line_start and tok.type == "CPP_POUND":
            j = i + 1
            while j < len(tokens) and tokens[j].type == "CPP_WS" and "\n" not in tokens[j].value:
                j += 1
            if j < len(tokens) and tokens[j].value == "pragma":
                k = j
                words = []
                while k < len(tokens) and not (
                    tokens[k].type == "CPP_WS" and "\n" in tokens[k].value
                ):
                    if tokens[k].type != "CPP_WS":
                        words.append(tokens[k].value)
                    k += 1
                diags.warning(
                    "W0004",
                    f"'#{' '.join(words)}' ignored: cgpy has no use for pragmas",
                    _token_span(tok, file_texts),
                )
                i = k
                continue
        at_line_start = False
        origin = _apply_line_directives(_origin(tok, prev, tokens, i, file_texts), line_directives)
        if prev is not None and _needs_space(prev, tok):
            out.write(" ")
            pos += 1
        offsets.append(pos)
        origins.append(origin)
        out.write(tok.value)
        pos += len(tok.value)
        prev = tok
        i += 1
    result = PreprocessedText(out.getvalue(), name)
    result._offsets = offsets
    result._origins = origins
    return result


def _apply_line_directives(
    origin: tuple[str, int, int], directives: dict[str, list[tuple[int, int, str]]]
) -> tuple[str, int, int]:
    """``#line N "file"`` renames and renumbers the lines after it."""
    file, line, col = origin
    applies = [d for d in directives.get(file, []) if d[0] < line]
    if not applies:
        return origin
    at, number, name = applies[-1]
    return (name or file, number + (line - at - 1), col)


def _tokens(pp):
    while True:
        tok = pp.token()
        if tok is None:
            return
        yield tok


def _file_text(source: str, file_texts: dict[str, str]) -> str | None:
    if source not in file_texts:
        try:
            file_texts[source] = Path(source).read_text(errors="replace")
        except OSError:
            file_texts[source] = ""
    return file_texts[source]


def _column(source: str, lexpos: int, file_texts: dict[str, str]) -> int:
    text = _file_text(source, file_texts) or ""
    return lexpos - (text.rfind("\n", 0, lexpos) + 1) + 1


def _source_name(tok, file_texts: dict[str, str]) -> str:
    """pcpp names files relative to the working folder; the main file keeps the caller's name."""
    source = str(tok.source)
    main = file_texts.get("\0main")
    if main is not None and source != main and os.path.abspath(source) == os.path.abspath(main):
        return main
    return source


def _token_span(tok, file_texts: dict[str, str]) -> Span:
    source = _source_name(tok, file_texts)
    return Span(source, int(tok.lineno), _column(source, int(tok.lexpos), file_texts))


def _origin(tok, prev, tokens, i, file_texts) -> tuple[str, int, int]:
    source = _source_name(tok, file_texts)
    if not getattr(tok, "expanded_from", None):
        return (source, int(tok.lineno), _column(source, int(tok.lexpos), file_texts))
    # A macro expansion: point at the macro's use, the first non-blank after the previous
    # unexpanded token on this line (or the line's first non-blank).
    text = _file_text(source, file_texts) or ""
    line = int(tok.lineno)
    start = 0
    for _ in range(line - 1):
        start = text.find("\n", start) + 1
        if start == 0:
            return (source, line, 1)
    col0 = 0
    j = i - 1
    while j >= 0:
        t = tokens[j]
        if t.type != "CPP_WS" and not getattr(t, "expanded_from", None):
            if str(t.source) == source and int(t.lineno) == line:
                col0 = int(t.lexpos) + len(t.value) - start
            break
        j -= 1
    end = text.find("\n", start)
    line_text = text[start : end if end >= 0 else len(text)]
    col0 = min(max(col0, 0), len(line_text))
    while col0 < len(line_text) and line_text[col0] in " \t":
        col0 += 1
    return (source, line, col0 + 1)


def _needs_space(prev, tok) -> bool:
    if (
        str(prev.source) == str(tok.source)
        and int(prev.lexpos) + len(prev.value) == int(tok.lexpos)
        and bool(getattr(prev, "expanded_from", None)) == bool(getattr(tok, "expanded_from", None))
    ):
        return False
    a, b = prev.value[-1:], tok.value[:1]
    return (a in _WORD and b in _WORD) or (a in _OPS and b in _OPS)
