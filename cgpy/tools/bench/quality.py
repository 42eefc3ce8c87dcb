"""The rules that pick the quality presets from a bench's measurements.

The presets themselves (``draft``, ``default``, ``reference``: subdivisions, samples per pixel,
precision) are render settings and live in ``cgpy.runtime.quality``; this module holds the
rule each one passes (``draft_rule``: RMSE at most 2 levels; ``default_rule``: within 1 level
of the reference on at least 99.9% of the pixels) and ``pick(measurements, backend)``, which
applies them to a bench's results, so ``cgpy bench`` reports what they choose for any scene
(see ``docs/speed_accuracy.md``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

from cgpy.runtime.quality import DEFAULT_MIN_WITHIN_1, DRAFT_MAX_RMSE, QUALITIES

if TYPE_CHECKING:
    from cgpy.tools.bench.measure import Measurement


def draft_rule(m: Measurement) -> bool:
    return m.score is not None and m.score.rmse <= DRAFT_MAX_RMSE


def default_rule(m: Measurement) -> bool:
    return m.score is not None and m.score.within_1 >= DEFAULT_MIN_WITHIN_1


RULES: dict[str, Callable[[Measurement], bool]] = {
    "draft": draft_rule,
    "default": default_rule,
    "reference": lambda m: m.config.axis == "reference",
}


def pick(
    measurements: Sequence[Measurement], backend: str, size: tuple[int, int] | None = None
) -> dict[str, Measurement | None]:
    """Per quality, the cheapest of ``backend``'s measurements at ``size`` (default: the first
    measurement's) that passes its rule; None where none passes.  The reference itself is
    only the ``reference`` quality's pick (whatever its backend)."""
    if size is None and measurements:
        size = measurements[0].config.size
    pool = [m for m in measurements if m.config.size == size and m.score is not None]
    out: dict[str, Measurement | None] = {}
    for name in QUALITIES:
        rule = RULES[name]
        cands = [
            m for m in pool if rule(m) and (name == "reference" or m.config.backend == backend)
        ]
        out[name] = min(cands, key=lambda m: m.time_s) if cands else None
    return out
