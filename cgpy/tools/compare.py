"""Image comparison for conformance: coverage, per-channel differences in 8-bit levels, PSNR.

``compare(a, b, coverage_a, coverage_b)`` takes two RGBA uint8 images (row 0 at the top) and,
optionally, the pixels each renderer covered (for instance where its depth buffer is < 1).
Colour statistics are taken over pixels both renderers covered (or all pixels without masks);
coverage mismatches are counted separately, against the pixels either renderer covered.
"""

from __future__ import annotations

import math

import numpy as np

from cgpy.core.dataclass import dataclass


@dataclass(frozen=True)
class Metrics:
    pixels: int  # pixels compared for colour
    covered: int  # pixels covered by either renderer
    coverage_mismatches: int  # covered by one renderer and not the other
    max_delta: int  # largest |a - b| over RGB, in 8-bit levels
    share_over_1: float  # share of compared pixels with some channel off by more than 1 level
    within_1: float  # 1 - share_over_1
    within_2: float  # share with every channel within 2 levels
    psnr: float  # over RGB of the compared pixels, dB (inf when identical)
    histogram: dict[str, list[int]]  # per channel: counts of |Δ| = 0, 1, 2, 3, 4-7, 8-15, 16+
    #: counts of compared pixels by their worst channel's |Δ|, one entry per level 0..255
    worst: tuple[int, ...] = ()

    @property
    def coverage_mismatch_share(self) -> float:
        return self.coverage_mismatches / self.covered if self.covered else 0.0

    def share_over(self, levels: int) -> float:
        """Share of compared pixels with some channel off by more than ``levels``."""
        if not self.pixels:
            return 0.0
        if not self.worst:
            if levels == 1:
                return self.share_over_1
            raise ValueError("these metrics carry no per-level counts")
        return sum(self.worst[levels + 1 :]) / self.pixels

    def passes(
        self,
        max_coverage_share: float = 0.001,
        min_within_1: float = 0.999,
        *,
        levels: int = 1,
        max_delta: int | None = None,
    ) -> bool:
        """Coverage mismatches at most ``max_coverage_share`` of the covered pixels, and at
        least ``min_within_1`` of the compared pixels within ``levels`` on every channel (and
        none beyond ``max_delta`` when given)."""
        within = 1.0 - self.share_over(levels)
        ok = self.coverage_mismatch_share <= max_coverage_share and within >= min_within_1
        return ok and (max_delta is None or self.max_delta <= max_delta)

    def summary(self) -> str:
        return (
            f"coverage mismatches {self.coverage_mismatches}/{self.covered} "
            f"({100 * self.coverage_mismatch_share:.3f}%), max |Δ| {self.max_delta}, "
            f"pixels over 1 level {100 * self.share_over_1:.3f}%, PSNR {self.psnr:.1f} dB"
        )


_BINS = [(0, 0), (1, 1), (2, 2), (3, 3), (4, 7), (8, 15), (16, 255)]
BIN_LABELS = ["0", "1", "2", "3", "4-7", "8-15", "16+"]


def compare(
    a: np.ndarray,
    b: np.ndarray,
    coverage_a: np.ndarray | None = None,
    coverage_b: np.ndarray | None = None,
) -> Metrics:
    if a.shape != b.shape:
        raise ValueError(f"images differ in size: {a.shape} and {b.shape}")
    h, w = a.shape[:2]
    if coverage_a is None or coverage_b is None:
        both = np.ones((h, w), bool)
        either = both
    else:
        both = coverage_a & coverage_b
        either = coverage_a | coverage_b
    mismatches = int(np.count_nonzero(either & ~both))
    delta = np.abs(a[..., :3].astype(np.int16) - b[..., :3].astype(np.int16))[both]
    n = int(delta.shape[0])
    worst = delta.max(axis=1) if n else np.zeros(0, np.int16)
    hist = {}
    for ch, name in enumerate("rgb"):
        d = delta[:, ch] if n else np.zeros(0, np.int16)
        hist[name] = [int(np.count_nonzero((d >= lo) & (d <= hi))) for lo, hi in _BINS]
    mse = float(np.mean(delta.astype(np.float64) ** 2)) if n else 0.0
    psnr = math.inf if mse == 0 else 10 * math.log10(255.0**2 / mse)
    over1 = float(np.count_nonzero(worst > 1)) / n if n else 0.0
    within2 = float(np.count_nonzero(worst <= 2)) / n if n else 1.0
    by_level = np.bincount(worst.astype(np.int64), minlength=256) if n else np.zeros(256, int)
    return Metrics(
        pixels=n,
        covered=int(np.count_nonzero(either)),
        coverage_mismatches=mismatches,
        max_delta=int(worst.max()) if n else 0,
        share_over_1=over1,
        within_1=1.0 - over1,
        within_2=within2,
        psnr=psnr,
        histogram=hist,
        worst=tuple(int(c) for c in by_level),
    )


def diff_image(
    a: np.ndarray,
    b: np.ndarray,
    coverage_a: np.ndarray | None = None,
    coverage_b: np.ndarray | None = None,
    scale: float = 16.0,
) -> np.ndarray:
    """A heat map of the per-pixel worst |Δ| (black 0 → red → yellow → white at 255/scale
    levels); coverage mismatches are drawn in cyan."""
    delta = np.abs(a[..., :3].astype(np.int16) - b[..., :3].astype(np.int16)).max(axis=2)
    t = np.clip(delta.astype(np.float32) * scale / 255.0, 0.0, 1.0)
    heat = np.stack(
        [np.clip(3 * t, 0, 1), np.clip(3 * t - 1, 0, 1), np.clip(3 * t - 2, 0, 1)], axis=-1
    )
    out = (heat * 255 + 0.5).astype(np.uint8)
    if coverage_a is not None and coverage_b is not None:
        out[coverage_a ^ coverage_b] = (0, 255, 255)
    return np.concatenate([out, np.full(out.shape[:2] + (1,), 255, np.uint8)], axis=-1)
