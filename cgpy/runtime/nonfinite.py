"""The ``--check`` report: which visible fragments came out NaN or infinite, and from which line.

``Recorder`` is fed by the CPU runner while it draws: for every shaded lane that reaches the
framebuffer it keeps the NumPy backend's check-mode ``nonfinite_site`` (the first operation
of that lane whose result was NaN or ±Inf), and for the vertex stage the vertices that had
one.  ``Recorder.finish(framebuffer)`` turns that into a ``NonFiniteReport``: the pixels whose
written colour is non-finite (taken from the framebuffer's raw float colour, so the mask is
exact), classified NaN / +Inf / −Inf, the Cg ``file:line`` of the operations that produced
them (most frequent first), and how many more fragments computed a NaN or Inf that never
reached their colour (a ``saturate`` or ``max`` swallowed it).

Where a non-finite colour has no fragment site, the value arrived non-finite (from the vertex
program or the rasteriser) and the report says so.  A fragment program writing ``DEPTH`` is
shaded for every covered fragment before the depth race, so there a pixel's site may belong to
a fragment that lost the race; the mask is exact either way.

The mask image (``mask_image``, written by ``cgpy run --check`` beside the output as
``NAME.nonfinite.png``) is black where nothing was drawn, dark grey where the colour was
finite, red for NaN, yellow for +Inf and blue for −Inf (a pixel with several kinds shows the
first of NaN, +Inf, −Inf).
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from cgpy.core.dataclass import dataclass, field
from cgpy.core.source import SourceRegistry, Span

FINITE, NAN, POS_INF, NEG_INF = 0, 1, 2, 3
KIND_NAMES = {NAN: "NaN", POS_INF: "+Inf", NEG_INF: "-Inf"}
MASK_COLOURS = {
    NAN: (255, 0, 0),
    POS_INF: (255, 255, 0),
    NEG_INF: (0, 96, 255),
}
COVERED_COLOUR = (64, 64, 64)
NO_SITE = "(no operation of the fragment program: the value arrived non-finite)"
_PATTERN = re.compile(r"%0?\d*d")
_PLURALS = {"fragment": "fragments", "vertex": "vertices"}


def classify(color: np.ndarray, written: np.ndarray) -> np.ndarray:
    """Per pixel: FINITE, NAN, POS_INF or NEG_INF of the written RGBA colour (0 elsewhere)."""
    kind = np.zeros(written.shape, np.uint8)
    neg = np.isneginf(color).any(axis=-1) & written
    pos = np.isposinf(color).any(axis=-1) & written
    nan = np.isnan(color).any(axis=-1) & written
    kind[neg] = NEG_INF
    kind[pos] = POS_INF
    kind[nan] = NAN
    return kind


def site_label(span: Span | None) -> str:
    return NO_SITE if span is None else f"{span.file}:{span.line}"


@dataclass
class SiteCount:
    """One source location and how many fragments (or vertices) it made non-finite."""

    where: str  # "file.cg:12", or NO_SITE
    count: int
    text: str | None = None  # the Cg line, when the file can be read


@dataclass
class NonFiniteReport:
    """What ``cgpy run --check`` prints and draws, for one frame or merged over several."""

    kind: np.ndarray  # (h, w) uint8: FINITE/NAN/POS_INF/NEG_INF, GL row order
    covered: np.ndarray  # (h, w) bool: pixels a fragment was written to
    sites: list[SiteCount] = field(default_factory=list)
    hidden: int = 0  # fragments that computed a NaN/Inf their colour did not keep
    hidden_sites: list[SiteCount] = field(default_factory=list)
    vertices: int = 0  # vertices whose program computed a NaN/Inf
    vertex_sites: list[SiteCount] = field(default_factory=list)
    frames: int = 1

    @property
    def count(self) -> int:
        """Visible fragments whose colour is NaN or infinite."""
        return int(np.count_nonzero(self.kind))

    def counts(self) -> dict[str, int]:
        return {name: int(np.count_nonzero(self.kind == k)) for k, name in KIND_NAMES.items()}

    def mask_image(self) -> np.ndarray:
        """(h, w, 4) uint8 RGBA, bottom row first (``cgpy.runtime.assets.images`` order)."""
        h, w = self.kind.shape
        out = np.zeros((h, w, 4), np.uint8)
        out[..., 3] = 255
        out[self.covered, :3] = COVERED_COLOUR
        for k, rgb in MASK_COLOURS.items():
            out[self.kind == k, :3] = rgb
        return out

    def merged(self, other: NonFiniteReport) -> NonFiniteReport:
        """Over two frames: the union of the masks (the first kind wins), counts added."""
        kind = np.where(self.kind != FINITE, self.kind, other.kind)
        return NonFiniteReport(
            kind=kind,
            covered=self.covered | other.covered,
            sites=_merge_sites(self.sites, other.sites),
            hidden=self.hidden + other.hidden,
            hidden_sites=_merge_sites(self.hidden_sites, other.hidden_sites),
            vertices=self.vertices + other.vertices,
            vertex_sites=_merge_sites(self.vertex_sites, other.vertex_sites),
            frames=self.frames + other.frames,
        )

    def summary(self, top: int = 5) -> str:
        """The text ``cgpy run --check`` prints."""
        covered = int(np.count_nonzero(self.covered))
        frames = f" over {self.frames} frames" if self.frames > 1 else ""
        kinds = ", ".join(f"{n} {name}" for name, n in self.counts().items() if n)
        lines = [
            f"check: {self.count} of {covered} visible fragments{frames} are NaN or infinite"
            + (f" ({kinds})" if kinds else "")
        ]
        lines += _site_lines(self.sites, top, "fragment")
        if self.hidden:
            lines.append(
                f"  {self.hidden} more fragments computed a NaN or Inf that did not reach "
                "their colour"
            )
            lines += _site_lines(self.hidden_sites, top, "fragment")
        if self.vertices:
            lines.append(f"  vertex stage: {self.vertices} vertices computed a NaN or Inf")
            lines += _site_lines(self.vertex_sites, top, "vertex")
        return "\n".join(lines)


def first_pixel(reports: Sequence[NonFiniteReport]) -> tuple[int, int, int] | None:
    """(frame, x, y) of the first NaN/Inf pixel, x and y from the top-left (``cgpy debug``'s
    ``--pixel``), in frame order then row by row; None where every pixel is finite."""
    for frame, report in enumerate(reports):
        hits = np.argwhere(report.kind[::-1] != 0)
        if len(hits):
            y, x = (int(v) for v in hits[0])
            return frame, x, y
    return None


def _site_lines(sites: Sequence[SiteCount], top: int, what: str) -> list[str]:
    out = []
    for s in sites[:top]:
        text = f"    {s.text.strip()}" if s.text and s.text.strip() else ""
        noun = what if s.count == 1 else _PLURALS[what]
        out.append(f"  {s.count:>8} {noun} first at {s.where}" + (f"\n{text}" if text else ""))
    if len(sites) > top:
        rest = sum(s.count for s in sites[top:])
        out.append(f"  {rest:>8} at {len(sites) - top} other location(s)")
    return out


def _merge_sites(a: Sequence[SiteCount], b: Sequence[SiteCount]) -> list[SiteCount]:
    counts: Counter[str] = Counter()
    texts: dict[str, str | None] = {}
    for s in (*a, *b):
        counts[s.where] += s.count
        texts.setdefault(s.where, s.text)
    return [SiteCount(w, n, texts[w]) for w, n in counts.most_common()]


def _count_sites(
    sites: np.ndarray, program: Any, sources: SourceRegistry | None
) -> list[SiteCount]:
    """Site indices of the NumPy backend (-1: none) → counts per ``file:line``."""
    counts: Counter[str] = Counter()
    texts: dict[str, str | None] = {}
    values, numbers = np.unique(sites, return_counts=True)
    for site, n in zip(values.tolist(), numbers.tolist(), strict=True):
        span = program.site_span(site)
        where = site_label(span)
        counts[where] += n
        if where not in texts:
            texts[where] = sources.line(span) if (span is not None and sources) else None
    return [SiteCount(w, n, texts[w]) for w, n in counts.most_common()]


class Recorder:
    """Collects check-mode sites while the CPU pipeline draws one frame."""

    def __init__(
        self,
        width: int,
        height: int,
        vertex_program: Any,
        fragment_program: Any,
        vertex_sources: SourceRegistry | None = None,
        fragment_sources: SourceRegistry | None = None,
    ) -> None:
        self.site = np.full((height, width), -1, np.int32)
        self.vertex_program = vertex_program
        self.fragment_program = fragment_program
        self.vertex_sources = vertex_sources
        self.fragment_sources = fragment_sources
        self.vertex_site: np.ndarray | None = None

    def vertex(self, outputs: dict[str, np.ndarray]) -> None:
        """Take the vertex stage's ``nonfinite_site`` out of its outputs."""
        sites = outputs.pop("nonfinite_site", None)
        if sites is not None:
            self.vertex_site = np.asarray(sites)

    def fragment(self, batch: Any, outputs: dict[str, np.ndarray]) -> None:
        """Keep the site of every lane that is no helper and did not discard."""
        sites = outputs.get("nonfinite_site")
        if sites is None:
            return
        live = ~np.asarray(batch.helper, bool)
        discard = outputs.get("discard")
        if discard is not None:
            live &= ~np.broadcast_to(np.asarray(discard, bool), live.shape)
        self.site[batch.y[live], batch.x[live]] = np.asarray(sites)[live]

    def finish(self, fb: Any) -> NonFiniteReport:
        kind = classify(fb.color, fb.written)
        bad = kind != FINITE
        sites = _count_sites(self.site[bad], self.fragment_program, self.fragment_sources)
        swallowed = fb.written & ~bad & (self.site >= 0)
        hidden_sites = _count_sites(self.site[swallowed], self.fragment_program,
                                    self.fragment_sources)  # fmt: skip
        vertices, vertex_sites = 0, []
        if self.vertex_site is not None:
            marked = self.vertex_site[self.vertex_site >= 0]
            vertices = int(marked.size)
            vertex_sites = _count_sites(marked, self.vertex_program, self.vertex_sources)
        return NonFiniteReport(
            kind=kind,
            covered=fb.written.copy(),
            sites=sites,
            hidden=int(np.count_nonzero(swallowed)),
            hidden_sites=hidden_sites,
            vertices=vertices,
            vertex_sites=vertex_sites,
        )


def merge(reports: Sequence[NonFiniteReport]) -> NonFiniteReport | None:
    if not reports:
        return None
    out = reports[0]
    for r in reports[1:]:
        out = out.merged(r)
    return out


def mask_path(output: str) -> str:
    """``teapot.png`` → ``teapot.nonfinite.png``; ``anim.gif`` → ``anim.nonfinite.png``;
    ``frame%03d.png`` → ``frame.nonfinite.png`` (one mask: the union over the frames)."""
    p = Path(output)
    stem = _PATTERN.sub("", p.stem).rstrip("_-. ") or "frames"
    return str(p.with_name(f"{stem}.nonfinite.png"))
