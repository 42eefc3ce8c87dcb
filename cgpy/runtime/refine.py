"""Drawing a scene refined: the teapot's subdivisions, and k² samples per pixel.

``cgpy.runtime.backend.open_config`` opens a renderer for a scene drawn with the teapot at
``subdivisions`` per patch (``teapot_mesh``) and ``spp`` = k² samples per pixel
(``samples_factor``).  With k > 1 the inner renderer draws at k× the size in each direction
and ``Supersampled`` box-filters every picture down: the mean of each k×k block of 8-bit
samples in linear float, rounded once (``supersample``).  The camera's
aspect ratio, and so every projected position, is the same at both sizes, so the k² samples of
an output pixel sit at the centres of a regular k×k grid inside it.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

import numpy as np

from cgpy.runtime.assets.meshes import load_mesh

if TYPE_CHECKING:
    from cgpy.runtime.assets.images import Pixels
    from cgpy.runtime.assets.meshes import Mesh
    from cgpy.runtime.host.animation import Frame
    from cgpy.runtime.host.params import Bindings
    from cgpy.runtime.host.renderer import RenderResult, SceneBackend
    from cgpy.runtime.host.scene import Scene


def supersample(image: np.ndarray, k: int) -> np.ndarray:
    """(k·h, k·w, C) uint8 → (h, w, C) uint8: the mean of each k×k block, rounded once."""
    if k == 1:
        return image
    kh, kw, c = image.shape
    if kh % k or kw % k:
        raise ValueError(f"a {kw}x{kh} image does not split into {k}x{k} blocks")
    blocks = image.reshape(kh // k, k, kw // k, k, c).astype(np.float32)
    return np.rint(blocks.mean(axis=(1, 3))).astype(np.uint8)


def samples_factor(spp: int) -> int:
    """k for k² samples per pixel; ValueError unless spp is a square."""
    k = math.isqrt(spp)
    if spp < 1 or k * k != spp:
        raise ValueError(f"samples per pixel must be a square (1, 4, 16, ...), not {spp}")
    return k


class Supersampled:
    """A renderer drawing at k× the size whose pictures come back box-filtered to the size.
    ``inner`` is the renderer at the large size; its ``runner`` (the GPU's ``GLRunner`` or
    the CPU's ``CPURunner``) and check reports (at the large size) are passed through."""

    def __init__(self, inner: SceneBackend, k: int, scene: Scene) -> None:
        self.inner = inner
        self.k = k
        self.scene = scene  # at the output size
        self.backend = inner.backend
        self.warnings = inner.warnings
        self.reports = inner.reports

    @property
    def runner(self) -> Any:
        return getattr(self.inner, "runner", None)

    @property
    def large_scene(self) -> Scene:
        return getattr(self.inner, "scene", self.scene)

    def frames(self) -> Iterator[Frame]:
        return self.inner.frames()

    def bindings(self, frame: Frame) -> Bindings:
        return self.inner.bindings(frame)

    def render_pixels(self, frame: Frame) -> Pixels:
        """One frame as ``Pixels``, box-filtered as ``render``'s."""
        from cgpy.runtime.assets.images import Pixels

        return Pixels.from_array(self.render(frame))

    def render(self, frame: Frame) -> np.ndarray:
        return supersample(self.inner.render(frame), self.k)

    def render_result(self, frame: Frame) -> RenderResult:
        """The inner result filtered down: colour averaged, a pixel covered where any of its
        samples is, depth the nearest sample's."""
        from cgpy.core.dataclass import replace

        r = self.inner.render_result(frame)
        k = self.k
        if k == 1:
            return r
        h, w = r.coverage.shape[0] // k, r.coverage.shape[1] // k
        coverage = np.asarray(r.coverage.reshape(h, k, w, k).any(axis=(1, 3)))
        depth = r.depth.reshape(h, k, w, k).min(axis=(1, 3))
        color = None
        if r.color is not None:
            color = r.color.reshape(h, k, w, k, -1).mean(axis=(1, 3), dtype=np.float64)
            color = color.astype(np.float32)
        return replace(r, image=supersample(r.image, k), coverage=coverage, depth=depth,
                       color=color)  # fmt: skip

    def release(self) -> None:
        self.inner.release()


def teapot_mesh(scene: Scene, subdivisions: int | None) -> Mesh | None:
    """The scene's mesh at ``subdivisions`` per patch when it is the teapot; None otherwise
    (the renderer then loads the scene's own mesh)."""

    if subdivisions is None or scene.mesh != "teapot":
        return None
    return load_mesh("teapot", subdivisions=subdivisions)
