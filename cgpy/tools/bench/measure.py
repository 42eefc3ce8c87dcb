"""Drawing one configuration, timing it, and scoring its picture against the reference.

Time per frame is measured in process and warm: the renderer is made ready (programs compiled,
mesh uploaded), one frame is drawn and thrown away (first-use costs: shader compilation,
NumPy program loading, caches), then ``repeats`` frames are drawn and the **median** wall time
is kept.  A frame is what ``cgpy run`` does for one frame: bind the parameters, draw, read the
picture back as 8-bit RGBA and, with k² samples per pixel, box-filter it down (``supersample``).
On the GPU, GL timer queries also give the GPU's own time for the draw (``gpu_time``).

Errors are in 8-bit levels over the R, G and B channels of every pixel: RMSE, the largest
|Δ|, the PSNR (dB; inf for identical pictures) and the share of pixels whose every channel is
within 1 level (``within_1``).  Supersampling averages the 8-bit samples in linear float and
rounds once (``rint``), for every backend alike (the GPU reads back 8 bits only).
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from cgpy.core.dataclass import dataclass, field
from cgpy.runtime.assets.meshes import Mesh, load_mesh
from cgpy.runtime.backend import Choice, open_config, renderer_name
from cgpy.runtime.gpu.gl import GPUSceneRenderer
from cgpy.runtime.host.params import HostProgram
from cgpy.runtime.host.scene import Scene
from cgpy.runtime.host.state import GLState
from cgpy.tools.bench.grid import Config


@dataclass(frozen=True)
class Score:
    """How far a picture is from the reference, in 8-bit levels over RGB."""

    rmse: float
    max_abs: int
    psnr: float  # dB, inf when identical
    within_1: float  # share of pixels with every channel within 1 level

    @classmethod
    def exact(cls) -> Score:
        return cls(0.0, 0, math.inf, 1.0)


def score(image: np.ndarray, reference: np.ndarray) -> Score:
    """Compare two (h, w, 4) uint8 pictures of the same size over R, G, B."""
    if image.shape != reference.shape:
        raise ValueError(f"pictures differ in size: {image.shape} and {reference.shape}")
    delta = np.abs(image[..., :3].astype(np.int16) - reference[..., :3].astype(np.int16))
    mse = float(np.mean(delta.astype(np.float64) ** 2))
    worst = delta.max(axis=-1)
    psnr = math.inf if mse == 0.0 else 10.0 * math.log10(255.0**2 / mse)
    within = float(np.count_nonzero(worst <= 1)) / worst.size
    return Score(math.sqrt(mse), int(worst.max()), psnr, within)


@dataclass
class Measurement:
    """One configuration drawn and timed (and scored, once its reference is known)."""

    config: Config
    triangles: int
    image: np.ndarray  # (h, w, 4) uint8, bottom row first, at config.size
    times: list[float]  # wall seconds per warm frame
    gpu_times: list[float] = field(default_factory=list)  # GL timer seconds per draw
    first: float = 0.0  # the discarded first frame's wall seconds
    covered: int = 0  # pixels of the (supersampled) drawing covered by the mesh
    unstable: int = 0  # pixels that differed between two draws of the same frame (expect 0)
    score: Score | None = None
    reference: str = ""  # the label of the reference it was scored against
    pareto: bool = False

    @property
    def time_s(self) -> float:
        return statistics.median(self.times)

    @property
    def time_min_s(self) -> float:
        return min(self.times)

    @property
    def gpu_time_s(self) -> float | None:
        return statistics.median(self.gpu_times) if self.gpu_times else None


class Bench:
    """The scene's programs compiled once; renderers for any configuration on demand."""

    def __init__(
        self,
        scene: Scene,
        vertex: HostProgram,
        fragment: HostProgram,
        *,
        gpu: Any = None,
    ) -> None:
        self.scene = scene
        self.vertex = vertex
        self.fragment = fragment
        self.gpu = gpu  # a cgpy.runtime.backend.Choice for the GPU, when there is one
        self._meshes: dict[int | None, Mesh] = {}

    @property
    def teapot(self) -> bool:
        return self.scene.mesh == "teapot"

    def mesh(self, subdivisions: int | None) -> Mesh:
        if subdivisions not in self._meshes:
            if subdivisions is None:
                self._meshes[None] = load_mesh(self.scene.mesh)
            else:
                self._meshes[subdivisions] = load_mesh(self.scene.mesh, subdivisions=subdivisions)
        return self._meshes[subdivisions]

    def open(self, config: Config, *, check: bool = False) -> Any:
        """A renderer (``cgpy.runtime.host.renderer.SceneBackend``) for ``config``; its
        pictures come back at ``config.size``, box-filtered from the render size."""

        if config.backend == "gpu":
            if self.gpu is None:
                raise RuntimeError("no GPU backend in this bench")
            choice = self.gpu
        else:
            choice = Choice("numpy", "bench")
        scene = self.scene.with_overrides(size=config.size, frames=1)
        return open_config(scene, self.vertex, self.fragment, choice, spp=config.spp,
                           precision=config.precision, check=check,
                           mesh=self.mesh(config.subdivisions))  # fmt: skip

    def measure(
        self, config: Config, repeats: int = 5, *, budget_s: float = 30.0, min_repeats: int = 2
    ) -> Measurement:
        """Draw ``config`` once to warm up, then ``repeats`` timed frames (fewer, but at least
        ``min_repeats``, when they would take longer than ``budget_s``)."""
        renderer = self.open(config)
        try:
            frame = next(iter(renderer.frames()))
            t0 = time.perf_counter()
            image = renderer.render(frame)
            first = time.perf_counter() - t0
            covered = _covered(image, self.scene.clear)
            n = repeats
            if first * repeats > budget_s:
                n = max(min_repeats, min(repeats, int(budget_s / max(first, 1e-9))))
            times = []
            for _ in range(n):
                t0 = time.perf_counter()
                again = renderer.render(frame)
                times.append(time.perf_counter() - t0)
            unstable = int(np.count_nonzero(np.any(again != image, axis=-1)))
            gpu_times = gpu_draw_times(renderer, frame, n) if config.backend == "gpu" else []
            return Measurement(config, self.mesh(config.subdivisions).triangle_count, image,
                               times, gpu_times, first, covered, unstable=unstable)  # fmt: skip
        finally:
            renderer.release()


def _covered(image: np.ndarray, clear: Sequence[float]) -> int:
    """Pixels not of the clear colour (the mesh's coverage, near enough for throughput)."""
    bg = np.rint(np.clip(np.asarray(clear[:3], np.float64), 0, 1) * 255).astype(np.int16)
    return int(np.count_nonzero(np.any(image[..., :3].astype(np.int16) != bg, axis=-1)))


def gpu_draw_times(renderer: Any, frame: Any, repeats: int) -> list[float]:
    """GL timer-query seconds of ``repeats`` draws (clear + mesh), each finished before the
    next; empty where the context has no timer queries."""
    runner = getattr(renderer, "runner", None)
    ctx = getattr(runner, "ctx", None)
    if runner is None or ctx is None or is_software(ctx):
        return []
    bindings = renderer.bindings(frame)
    try:
        query = ctx.query(time=True)
    except Exception:  # noqa: BLE001 - a driver without GL_ARB_timer_query
        return []
    out = []
    for _ in range(repeats):
        with query:
            runner.draw(bindings, renderer.scene.clear)
        ctx.finish()
        out.append(query.elapsed / 1e9)
    return out


def is_software(ctx: Any) -> bool:
    """Mesa's llvmpipe/softpipe: their timer queries do not time the deferred rasterisation
    (they report microseconds for frames that take milliseconds), so only wall time counts."""

    name = renderer_name(ctx).lower()
    return any(s in name for s in ("llvmpipe", "softpipe", "swrast"))


def run_grid(
    bench: Bench,
    configs: Sequence[Config],
    reference_of: Callable[[Config], Config],
    *,
    repeats: int = 5,
    budget_s: float = 30.0,
    on_done: Callable[[int, int, Measurement], None] | None = None,
    on_start: Callable[[str], None] | None = None,
) -> list[Measurement]:
    """Measure every configuration (references first, as ``build_grid`` orders them) and score
    each against its reference."""
    done: dict[tuple, Measurement] = {}
    out = []
    for i, config in enumerate(configs):
        if on_start is not None:
            on_start(config.label)
        m = bench.measure(config, repeats, budget_s=budget_s)
        ref_config = reference_of(config)
        ref = done.get(ref_config.key) if ref_config.key != config.key else m
        if ref is None:
            raise RuntimeError(f"{config.label}: its reference {ref_config.label} comes later")
        m.score = Score.exact() if ref is m else score(m.image, ref.image)
        m.reference = ref_config.label
        done[config.key] = m
        out.append(m)
        if on_done is not None:
            on_done(i + 1, len(configs), m)
    mark_pareto(out, configs[0].size if configs else None)
    return out


def mark_pareto(measurements: Sequence[Measurement], size: tuple[int, int] | None) -> None:
    """Flag the configurations at ``size`` that no other one beats on both time and RMSE
    (pictures of other sizes answer another question and stay off the front)."""
    pool = [m for m in measurements if m.score is not None and m.config.size == size]
    for m in measurements:
        m.pareto = False
    for m in pool:
        assert m.score is not None
        m.pareto = not any(
            o is not m
            and o.score is not None
            and o.time_s <= m.time_s
            and o.score.rmse <= m.score.rmse
            and (o.time_s < m.time_s or o.score.rmse < m.score.rmse)
            for o in pool
        )


@dataclass(frozen=True)
class Throughput:
    """GPU fragment throughput at one size: the scene's mesh and a full-screen pass."""

    size: tuple[int, int]
    frames: int
    scene_gpu_s: float | None  # GL timer, median per draw
    scene_wall_s: float  # draw + finish, median
    covered: int  # pixels the mesh covers
    fullscreen_gpu_s: float | None
    fullscreen_wall_s: float

    def gpix(self, seconds: float | None, pixels: int) -> float | None:
        return None if not seconds else pixels / seconds / 1e9

    @property
    def pixels(self) -> int:
        return self.size[0] * self.size[1]


def fullscreen_mesh(scene: Scene) -> Mesh:
    """A square facing the camera through the scene's centre, wide enough to cover the whole
    view, its normal towards the eye (every fragment runs the whole shading)."""

    w, h = scene.size
    modelview = np.asarray(GLState.from_camera(scene.camera, w, h).modelview, np.float64)
    inv = np.linalg.inv(modelview)
    depth = max(-float((modelview @ np.array([0.0, 0.0, 0.0, 1.0]))[2]), 2.0 * scene.camera.near)
    half_h = depth * math.tan(math.radians(scene.camera.fov) / 2.0) * 1.25
    half_w = half_h * w / h
    corners = [(-half_w, -half_h), (half_w, -half_h), (half_w, half_h), (-half_w, half_h)]
    eye_points = np.array([[x, y, -depth, 1.0] for x, y in corners])
    positions = (eye_points @ inv.T)[:, :3]
    rot = inv[:3, :3]  # the modelview is rigid: normals turn as positions do

    def turned(v: tuple[float, float, float]) -> np.ndarray:
        d = rot @ np.asarray(v, np.float64)
        return np.tile((d / np.linalg.norm(d)).astype(np.float32), (4, 1))

    texcoords = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], np.float32)
    indices = np.array([[0, 1, 2], [0, 2, 3]], np.uint32)
    return Mesh("fullscreen", positions.astype(np.float32), indices, turned((0, 0, 1)),
                texcoords, turned((1, 0, 0)), turned((0, 1, 0)))  # fmt: skip


def gpu_throughput(
    bench: Bench, size: tuple[int, int] = (2048, 2048), frames: int = 20
) -> Throughput:
    """Time ``frames`` draws of the scene (GLUT's teapot) and of a full-screen pass of the same
    programs at ``size`` on the GPU: GL timer per draw and wall time with ``ctx.finish``."""

    if bench.gpu is None:
        raise RuntimeError("no GPU backend in this bench")
    scene = bench.scene.with_overrides(size=size, frames=1)
    results = []
    for mesh in (bench.mesh(8 if bench.teapot else None), fullscreen_mesh(scene)):
        r = GPUSceneRenderer(scene, bench.vertex, bench.fragment, ctx=bench.gpu.ctx, mesh=mesh)
        try:
            frame = next(iter(r.frames()))
            image = r.render(frame)
            b = r.bindings(frame)
            ctx = r.runner.ctx
            walls = []
            for _ in range(frames):
                t0 = time.perf_counter()
                r.runner.draw(b, scene.clear)
                ctx.finish()
                walls.append(time.perf_counter() - t0)
            timer = gpu_draw_times(r, frame, frames)
            results.append((statistics.median(timer) if timer else None,
                            statistics.median(walls), _covered(image, scene.clear)))  # fmt: skip
        finally:
            r.release()
    (sg, sw, cov), (fg, fw, _) = results
    return Throughput(size, frames, sg, sw, cov, fg, fw)
