"""Cg's C preprocessor: the text the lexer reads, with a map from every output offset back to
the source.

The work is ``frontend/cpp``'s (``#define`` object- and function-like, ``#undef``, ``#if``/
``#elif``/``#ifdef``/``#ifndef``/``#else``/``#endif`` with ``defined``, ``#include`` relative to
the including file and ``-I`` dirs, ``#line``, ``#error``, ``#warning``, ``#pragma``); a token
produced by a macro expansion maps to the place where the macro was used.  ``#pragma
parameter`` lines are read (``frontend/pragmas.py``), other ``#pragma`` lines dropped with a
warning (cgc's profile pragmas have no meaning for cgpy).

Limits (``frontend/limits.py``): an include nested deeper than ``MAX_INCLUDE_DEPTH`` (a file that
includes itself, an include cycle) or more than ``MAX_INCLUDES`` includes is E0003, a file over
``MAX_SOURCE_BYTES`` E0005, more than ``MAX_TOKENS`` tokens after macro expansion E0006; each stops
the preprocessor at once.
"""

from __future__ import annotations

import bisect

from cgpy.core.dataclass import dataclass, field
from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import SourceRegistry, Span
from cgpy.frontend.cpp.scan import Preprocessor
from cgpy.frontend.pragmas import PragmaParameter
from cgpy.frontend.reading import strip_bom, unix_newlines


@dataclass
class PreprocessedText:
    """The preprocessed text and the way back from its offsets to source positions."""

    text: str
    main_file: str
    #: the ``#pragma parameter`` lines read, in order (``cgpy.frontend.pragmas``)
    parameters: list[PragmaParameter] = field(default_factory=list)
    _offsets: list[int] = field(default_factory=list)
    _origins: list[tuple[str, int, int]] = field(default_factory=list)

    def span_at(self, offset: int, end_offset: int | None = None) -> Span:
        offsets = self._offsets
        if not offsets:  # as ``_origin``
            file, line, col = self.main_file, 1, 1
            if end_offset is not None and end_offset > offset:
                return Span(file, line, col, line, col + 1)
            return Span(file, line, col)
        i = bisect.bisect_right(offsets, offset) - 1
        if i < 0:
            file, line, col = self._origins[0]
        else:
            file, line, col = self._origins[i]
            col += offset - offsets[i]
        if end_offset is not None and end_offset > offset:
            last = end_offset - 1
            # the end is most often in the same entry as the start, or the next few
            j = i if i >= 0 else 0
            n = len(offsets)
            if j + 1 < n and offsets[j + 1] <= last:
                j = bisect.bisect_right(offsets, last, j + 1) - 1
            if last < offsets[j]:  # before the first entry (i < 0)
                efile, eline, ecol = self._origins[0]
            else:
                efile, eline, ecol = self._origins[j]
                ecol += last - offsets[j]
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


def preprocess(
    text: str,
    name: str,
    diags: DiagnosticBag,
    sources: SourceRegistry,
    defines: dict[str, str] | None = None,
    include_dirs: list[str] | None = None,
) -> PreprocessedText:
    text = unix_newlines(strip_bom(text))
    pp = Preprocessor(diags, sources, defines, include_dirs)
    pp.run(text, name)
    origins = pp.out.origins
    if pp.line_directives:
        origins = [_apply_line_directives(o, pp.line_directives) for o in origins]
    result = PreprocessedText("".join(pp.out.parts), name)
    result.parameters = pp.parameters
    result._offsets = pp.out.offsets
    result._origins = origins
    return result


def _apply_line_directives(
    origin: tuple[str, int, int], directives: dict[str, list[tuple[int, int, str]]]
) -> tuple[str, int, int]:
    """``#line N "file"`` renames and renumbers the lines after it."""
    file, line, col = origin
    entries = directives.get(file)
    if not entries:
        return origin
    # entries are in file order: the last one before this line applies
    k = bisect.bisect_left(entries, (line,)) - 1
    if k < 0:
        return origin
    at, number, name = entries[k]
    return (name or file, number + (line - at - 1), col)
