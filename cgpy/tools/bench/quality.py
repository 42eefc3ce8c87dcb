"""``--quality draft|default|reference``: how refined a picture to draw, chosen from measurements.

A preset is a mapping to overrides of the scene (``QUALITY_OVERRIDES``): the teapot's
subdivisions per patch, samples per pixel and the NumPy backend's precision.  The values come
from ``cgpy bench`` on lab 5's task-4 scene (Cook–Torrance on GLUT's teapot, 512², see
``docs/speed_accuracy.md``), each the cheapest configuration that passes its rule:

* ``reference``: the converged picture every error is measured against — float64, 32
  subdivisions, 16 samples per pixel.
* ``default``: within 1 level of the reference on every channel on at least 99.9% of the
  pixels (``default_rule``): 32 subdivisions and 16 samples; float32 is enough (its pictures
  are within 1 level of float64's everywhere), so the GPU's own arithmetic reaches it.
* ``draft``: RMSE at most 2 levels (``draft_rule``): 16 subdivisions, 1 sample, float32 —
  half the error of GLUT's 8 subdivisions for 1.6× its time.

float16 is never chosen: on a CPU it is slower than float32 (NumPy has no native half
arithmetic) and it overflows (NaN in Beckmann's D where m²(N·H)⁴ underflows).  Without
``--quality`` ``cgpy run`` draws what the lab's host drew: GLUT's teapot (8 subdivisions), one
sample, float32.  Other meshes ignore ``subdivisions``.

``pick(measurements, backend)`` applies the rules to a bench's results, so ``cgpy bench``
reports what they choose for any scene.  ``add_quality_option`` and ``open_quality_renderer``
are the two calls ``cgpy run`` needs (see ``docs/speed_accuracy.md``).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import IO, TYPE_CHECKING, Any

if TYPE_CHECKING:
    from cgpy.runtime.backend import SceneBackend
    from cgpy.runtime.host.params import HostProgram
    from cgpy.runtime.host.scene import Scene
    from cgpy.tools.bench.measure import Measurement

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


# ----------------------------------------------------------------------------- cgpy run


def add_quality_option(p: argparse.ArgumentParser) -> None:
    """``--quality draft|default|reference`` (for ``cgpy run``)."""
    p.add_argument(
        "--quality",
        choices=QUALITIES,
        default=None,
        help="refine the picture: draft (teapot 16 subdivisions), default (32 subdivisions, "
        "16 samples per pixel), reference (that in float64 on the NumPy backend); without it, "
        "GLUT's teapot and one sample, as the lab drew",
    )


def open_quality_renderer(
    args: argparse.Namespace,
    scene: Scene,
    vertex: HostProgram,
    fragment: HostProgram,
    *,
    prog: str = "cgpy run",
    stream: IO[str] | None = None,
) -> SceneBackend:
    """``backend.open_renderer`` with ``args.quality`` applied: the teapot's subdivisions, the
    samples per pixel and, on the NumPy backend, the preset's precision unless ``--precision``
    says otherwise.  Without ``--quality`` it is ``open_renderer`` itself."""
    from cgpy.runtime.backend import choose, open_renderer
    from cgpy.tools.bench.render import open_config

    name = getattr(args, "quality", None)
    if name is None:
        return open_renderer(args, scene, vertex, fragment, prog=prog, stream=stream)
    preset = PRESETS[name]
    requested = getattr(args, "backend", "auto") or "auto"
    precision = getattr(args, "precision", None)
    check = bool(getattr(args, "check", False))
    if precision is None and preset.precision != "float32" and requested != "gpu":
        precision = preset.precision  # under auto this chooses the NumPy backend
    choice = choose(requested, precision=precision, check=check)
    out = stream or sys.stderr
    if requested == "auto":
        print(f"{prog}: {choice.describe()}", file=out)
    if choice.name == "gpu" and preset.precision != "float32":
        print(f"{prog}: --quality {name}: the GPU computes in float32, not {preset.precision}",
              file=out)  # fmt: skip
    return open_config(scene, vertex, fragment, choice, subdivisions=preset.subdivisions,
                       spp=preset.spp, precision=precision, check=check)  # fmt: skip
