"""The quality presets ``draft``, ``default`` and ``reference``: how refined a picture to draw.

A preset is a render setting: the teapot's subdivisions per patch, samples per pixel and the
NumPy backend's precision (``Preset.overrides``).  The values come from ``cgpy bench`` on lab
5's task-4 scene (Cook–Torrance on GLUT's teapot, 512², see ``docs/speed_accuracy.md``), each
the cheapest configuration that passes its rule (the rules themselves, applied to a bench's
measurements, are ``cgpy.tools.bench.quality``):

* ``reference``: the converged picture every error is measured against — float64, 32
  subdivisions, 16 samples per pixel.
* ``default``: within 1 level of the reference on every channel on at least 99.9% of the
  pixels: 32 subdivisions and 16 samples; float32 is enough (its pictures are within 1 level
  of float64's everywhere), so the GPU's own arithmetic reaches it.
* ``draft``: RMSE at most 2 levels: 16 subdivisions, 1 sample, float32 — half the error of
  GLUT's 8 subdivisions for 1.6× its time.

float16 is never chosen: on a CPU it is slower than float32 (NumPy has no native half
arithmetic) and it overflows (NaN in Beckmann's D where m²(N·H)⁴ underflows).  Without a
preset ``cgpy run`` draws what the lab's host drew: GLUT's teapot (8 subdivisions), one
sample, float32.  Other meshes ignore ``subdivisions``.
"""

from __future__ import annotations

from typing import Any

from cgpy.core.dataclass import dataclass

QUALITIES = ("draft", "default", "reference")


@dataclass(frozen=True)
class Preset:
    name: str
    subdivisions: int
    spp: int
    precision: str  # the NumPy backend's; the GPU computes in float32 whatever this says
    rule: str

    def overrides(self) -> dict[str, Any]:
        return {"subdivisions": self.subdivisions, "spp": self.spp, "precision": self.precision}


#: the rules' thresholds (``cgpy.tools.bench.quality`` applies them)
DRAFT_MAX_RMSE = 2.0
DEFAULT_MIN_WITHIN_1 = 0.999

PRESETS: dict[str, Preset] = {
    "draft": Preset("draft", 16, 1, "float32", f"RMSE <= {DRAFT_MAX_RMSE:g} levels"),
    "default": Preset(
        "default",
        32,
        16,
        "float32",
        f"within 1 level on >= {100 * DEFAULT_MIN_WITHIN_1:g}% of pixels",
    ),
    "reference": Preset("reference", 32, 16, "float64", "the converged reference"),
}
#: the presets as scene overrides: ``{"draft": {"subdivisions": 16, "spp": 1, ...}, ...}``
QUALITY_OVERRIDES: dict[str, dict[str, Any]] = {k: p.overrides() for k, p in PRESETS.items()}
