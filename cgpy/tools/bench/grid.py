"""The configurations ``cgpy bench`` measures: one axis at a time around the default.

A ``Config`` is one way to draw the scene: backend (``gpu``: cgpy's GLSL on OpenGL, float32;
``numpy``: the NumPy backend on the CPU pipeline), the NumPy backend's arithmetic precision,
the teapot's subdivisions per patch (4, 8 = GLUT's, 16, 32), the output size, and samples per
pixel (``spp`` = k², drawn at k× the size in each direction and box-filtered down).

``build_grid`` does not take the full cross product.  Around each backend's default (float32,
8 subdivisions, 1 sample, the scene's size) it varies the mesh, the samples and the size, one
at a time; the NumPy backend also varies its precision.  A few refined corners repeat the mesh
axis at 16 samples and the samples axis on the finest mesh, so that each knob is also seen with
the other one converged (at one sample per pixel the silhouette's aliasing hides the mesh's
error), and give the quality presets candidates refined on two axes at once.  The converged
**reference** is the NumPy backend in float64 on the finest mesh with 16 samples per pixel,
at the same size as the configuration it scores.
"""

from __future__ import annotations

import math

from cgpy.core.dataclass import dataclass, replace

BACKENDS = ("gpu", "numpy")
PRECISIONS = ("float16", "float32", "float64")
SUBDIVISIONS = (4, 8, 16, 32)
SAMPLES = (1, 4, 16)
DEFAULT_PRECISION = "float32"
DEFAULT_SUBDIVISIONS = 8
DEFAULT_SPP = 1
#: the converged reference: NumPy float64, the finest mesh, 16 samples per pixel
REFERENCE_BACKEND, REFERENCE_PRECISION = "numpy", "float64"
REFERENCE_SUBDIVISIONS, REFERENCE_SPP = SUBDIVISIONS[-1], SAMPLES[-1]
#: (subdivisions, spp) refined on two axes at once, float32, for every backend: with the mesh
#: axis at 1 sample and the samples axis at 8 subdivisions they also give each axis once more
#: with the other one converged (mesh 4 → 32 at 16 samples, samples 1 → 16 on the finest mesh)
CORNERS = ((4, 16), (16, 16), (32, 16), (16, 4), (32, 4))
AXES = ("default", "mesh", "spp", "precision", "size", "corner", "reference")

_SHORT = {"float16": "f16", "float32": "f32", "float64": "f64", "half": "half"}


@dataclass(frozen=True)
class Config:
    """One way to draw the scene.  ``subdivisions`` is None when the mesh is no teapot."""

    backend: str
    precision: str
    subdivisions: int | None
    size: tuple[int, int]
    spp: int
    axis: str = "default"

    def __post_init__(self) -> None:
        k = math.isqrt(self.spp)
        if k * k != self.spp or k < 1:
            raise ValueError(f"samples per pixel must be a square (1, 4, 16, ...), not {self.spp}")
        if self.backend == "gpu" and self.precision != "float32":
            raise ValueError("the GPU computes in float32")

    @property
    def factor(self) -> int:
        """k: the image is drawn at k× the size in each direction."""
        return math.isqrt(self.spp)

    @property
    def render_size(self) -> tuple[int, int]:
        return (self.size[0] * self.factor, self.size[1] * self.factor)

    @property
    def key(self) -> tuple[str, str, int | None, tuple[int, int], int]:
        """What the picture depends on (the axis is only how the grid reached it)."""
        return (self.backend, self.precision, self.subdivisions, self.size, self.spp)

    @property
    def label(self) -> str:
        mesh = f" m{self.subdivisions}" if self.subdivisions is not None else ""
        w, h = self.size
        precision = _SHORT.get(self.precision, self.precision)
        return f"{self.backend} {precision}{mesh} {w}x{h} {self.spp}spp"


def reference_for(config: Config) -> Config:
    """The converged picture ``config`` is scored against: same size, everything refined."""
    sub = REFERENCE_SUBDIVISIONS if config.subdivisions is not None else None
    return Config(REFERENCE_BACKEND, REFERENCE_PRECISION, sub, config.size, REFERENCE_SPP,
                  "reference")  # fmt: skip


def gpu_reference_for(config: Config) -> Config:
    """The GPU's own most refined picture (``--reference gpu``: no NumPy render at all)."""
    sub = REFERENCE_SUBDIVISIONS if config.subdivisions is not None else None
    return Config("gpu", "float32", sub, config.size, REFERENCE_SPP, "reference")


def _half(size: tuple[int, int]) -> tuple[int, int]:
    return (max(8, size[0] // 2), max(8, size[1] // 2))


def _double(size: tuple[int, int]) -> tuple[int, int]:
    return (size[0] * 2, size[1] * 2)


def build_grid(
    size: tuple[int, int],
    backends: tuple[str, ...] = BACKENDS,
    *,
    teapot: bool = True,
    sizes: tuple[tuple[int, int], ...] | None = None,
    corners: bool = True,
    reference: str = "numpy",
) -> list[Config]:
    """Every configuration to measure, references first, each one once.

    ``size`` is the scene's; ``sizes`` the other sizes of the size axis (default: half and
    double).  ``teapot=False`` drops the mesh axis (only the teapot has a refinement knob).
    ``reference="gpu"`` scores against the GPU's most refined picture instead of NumPy float64.
    """
    unknown = [b for b in backends if b not in BACKENDS]
    if unknown:
        raise ValueError(f"unknown backend {unknown[0]!r} (one of {', '.join(BACKENDS)})")
    if sizes is None:
        sizes = (_half(size), _double(size))
    sub0 = DEFAULT_SUBDIVISIONS if teapot else None
    configs: list[Config] = []
    for backend in backends:
        base = Config(backend, DEFAULT_PRECISION, sub0, size, DEFAULT_SPP, "default")
        configs.append(base)
        if teapot:
            configs += [replace(base, subdivisions=s, axis="mesh") for s in SUBDIVISIONS
                        if s != DEFAULT_SUBDIVISIONS]  # fmt: skip
        configs += [replace(base, spp=n, axis="spp") for n in SAMPLES if n != DEFAULT_SPP]
        if backend == "numpy":
            configs += [replace(base, precision=p, axis="precision") for p in PRECISIONS
                        if p != DEFAULT_PRECISION]  # fmt: skip
        configs += [replace(base, size=s, axis="size") for s in sizes if s != size]
        if corners and teapot:
            configs += [replace(base, subdivisions=s, spp=n, axis="corner") for s, n in CORNERS]
            if backend == "numpy":
                finest = replace(base, subdivisions=REFERENCE_SUBDIVISIONS, spp=REFERENCE_SPP)
                configs.append(replace(finest, precision="float16", axis="corner"))
    pick = gpu_reference_for if reference == "gpu" else reference_for
    refs = list({pick(c).key: pick(c) for c in configs}.values())
    refs.sort(key=lambda c: (c.size != size, c.size))
    out: dict[tuple, Config] = {}
    for c in [*refs, *configs]:
        out.setdefault(c.key, c)
    return list(out.values())
