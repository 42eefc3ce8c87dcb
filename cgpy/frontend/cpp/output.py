"""The preprocessed text as it is written, with its offset -> origin map: text copied from a
file (one origin entry per line), and the tokens of expansions (one each, mapped to the use)."""

from __future__ import annotations

import bisect

from cgpy.frontend.cpp.files import File
from cgpy.frontend.cpp.lex import NL, OP_CHARS, WORD_CHARS, WS, Token, clash


class Output:
    """The preprocessed text and its offset -> origin map, as it is written."""

    __slots__ = ("parts", "offsets", "origins", "pos", "last", "after_expansion", "at_end",
                 "space", "count")

    def __init__(self) -> None:
        self.parts: list[str] = []
        self.offsets: list[int] = []
        self.origins: list[tuple[str, int, int]] = []
        self.pos = 0
        self.last = "\n"  # the last character written
        self.after_expansion = False  # whether it ended an expansion's token
        self.at_end = -2  # where that token ended in its source (``at`` + length)
        self.space = False  # a blank of an expansion is due before its next token
        self.count = 0  # tokens written by expansions

    def verbatim(
        self, f: File, a: int, b: int, opaque: list[tuple[int, int, str | None]]
    ) -> None:
        """Copy ``f.text[a:b]``, its comments and splices as blanks (a ``//`` comment as
        nothing; ``opaque``: the text's, as ``scan.Preprocessor._file`` lists them)."""
        if a >= b:
            return
        k = bisect.bisect_left(opaque, (a,))
        if k > 0 and opaque[k - 1][1] > a:
            k -= 1
        while k < len(opaque) and opaque[k][0] < b:
            s, e, repl = opaque[k]
            k += 1
            if repl is None:
                continue  # a literal: copied as it is
            if s > a:
                self.piece(f, a, s)
            if repl == "\n":
                self._between_comments(f, s, e, a, b)
            elif repl:
                self.blank()
            a = max(a, e)
        if a < b:
            self.piece(f, a, b)

    def _between_comments(self, f: File, s: int, e: int, a: int, b: int) -> None:
        """The text between the ``//`` comments of ``f.text[s:e]`` (lines of blanks and a
        comment: ``files.COMMENT_LINES``) that lies in ``[a, b)``: each line's newline and
        blanks, as ``piece`` would copy each (one loop, for crt-royale's runs of comment
        lines)."""
        text = f.text
        j = text.find("\n", s, e)
        if a > s or e > b:  # (not met: a use or a directive never starts inside a run)
            while j >= 0:
                k = text.find("//", j)
                if max(j, a) < min(k, b):
                    self.piece(f, max(j, a), min(k, b))
                j = text.find("\n", k, e)
            return
        parts, offsets, origins, shown = self.parts, self.offsets, self.origins, f.shown
        pos = self.pos
        line = f.line(j)
        k = j
        while j >= 0:
            k = text.find("//", j)
            offsets.append(pos)
            origins.append((shown, line, j - text.rfind("\n", 0, j)))
            line += 1
            if k > j + 1:  # blanks before the comment: the line starts there
                offsets.append(pos + 1)
                origins.append((shown, line, 1))
            parts.append(text[j:k])
            pos += k - j
            j = text.find("\n", k, e)
        self.pos = pos
        self.last = text[k - 1]
        self.after_expansion = False

    def blank(self) -> None:
        out = self
        if out.last not in " \n":
            out.parts.append(" ")
            out.pos += 1
            out.last = " "
            out.after_expansion = False

    def piece(self, f: File, a: int, b: int) -> None:
        out = self
        text = f.text
        piece = text[a:b]
        if out.after_expansion and clash(out.last, piece[0]):
            out.parts.append(" ")
            out.pos += 1
        pos = out.pos
        line = f.line(a)
        offsets, origins, shown = out.offsets, out.origins, f.shown
        offsets.append(pos)
        origins.append((shown, line, a - text.rfind("\n", 0, a)))
        j = piece.find("\n")
        last = len(piece) - 1
        while j >= 0:
            line += 1
            if j < last and piece[j + 1] != "\n":
                offsets.append(pos + j + 1)
                origins.append((shown, line, 1))
            j = piece.find("\n", j + 1)
        out.parts.append(piece)
        out.pos = pos + len(piece)
        out.last = piece[-1]
        out.after_expansion = False

    def tokens(self, toks: list[Token], site: tuple[str, int, int]) -> None:
        """Write the tokens of an expansion, each mapped to ``site`` (the macro's use): a blank
        as one space before the next token, and a space where two tokens would otherwise lex
        as one (``clash``, inlined)."""
        parts, offsets = self.parts, self.offsets
        pos, last, space = self.pos, self.last, self.space
        after, at_end = self.after_expansion, self.at_end
        words, ops = WORD_CHARS, OP_CHARS
        first_entry = len(offsets)
        for kind, value, at, _ in toks:
            if kind == WS or kind == NL:
                space = True
                continue
            if not value:
                continue
            if space:
                space = False
                if last not in " \n":
                    parts.append(" ")
                    pos += 1
                    last = " "
            else:
                first = value[0]
                if ((last in words and first in words) or (last in ops and first in ops)) and not (
                    after and at >= 0 and at == at_end
                ):
                    parts.append(" ")
                    pos += 1
            offsets.append(pos)
            parts.append(value)
            pos += len(value)
            last = value[-1]
            after = True
            at_end = at + len(value) if at >= 0 else -2
        written = len(offsets) - first_entry
        self.origins.extend([site] * written)  # (every token maps to the use)
        self.count += written
        self.pos, self.last, self.space = pos, last, space
        self.after_expansion, self.at_end = after, at_end
