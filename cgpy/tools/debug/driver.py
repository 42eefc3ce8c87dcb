"""The tracing driver of ``cgpy debug``: one pixel followed through the CPU pipeline.

``trace_pixels(scene, vertex, fragment, pixels)`` draws the frame with the CPU pipeline
(``cgpy.runtime.cpu.pipeline``) as ``cgpy run --backend numpy`` does, except that the fragment
stage shades only the 2×2 quads holding the asked pixels, with the NumPy backend's tracing mode
(``cgpy.backends.numpy.trace``) following the pixel's lane: the depth test and the discard
peeling pick the same winner as in a full draw (the pipeline resolves visibility before it
shades), so the traced colour is the colour the frame gets, at the cost of one quad.  The
vertex program runs untraced over the mesh (the rasteriser needs every position), then traced
for the three vertices of the winning triangle.  A fragment program that writes ``DEPTH`` is
shaded everywhere (its depths decide the winner).

The result per pixel is a ``PixelTrace``; ``report`` turns it into text and JSON.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from cgpy.backends.numpy.backend import load
from cgpy.backends.numpy.program import NumpyProgram
from cgpy.backends.numpy.trace import NonFinite, Tracer
from cgpy.core.dataclass import dataclass, field
from cgpy.ir import nodes as ir
from cgpy.ir.binding import attribute_location
from cgpy.runtime.cpu import pipeline as cpu
from cgpy.runtime.cpu.runner import CPUSceneRenderer, clamp_vertex_colors
from cgpy.runtime.host.params import HostProgram


@dataclass
class StageTrace:
    """One program run for one lane: its events and its first non-finite value."""

    label: str  # the program's file
    events: list[Any]
    nonfinite: NonFinite | None
    outputs: dict[str, np.ndarray] = field(default_factory=dict)


@dataclass
class Fragment:
    """One shading of the pixel (a candidate of the depth race, or a later draw)."""

    primitive: int
    inputs: dict[str, np.ndarray]  # what the fragment program receives, by binding
    quad: list[tuple[int, int]]  # the quad's pixels (top-left origin)
    trace: StageTrace
    color: np.ndarray  # float RGBA the program returned
    discarded: bool


@dataclass
class PixelTrace:
    """Everything ``cgpy debug`` says about one pixel."""

    pixel: tuple[int, int]  # (x, y) from the top-left
    size: tuple[int, int]
    color: list[int]  # the RGBA8 the frame holds
    color_float: list[float]  # the float colour before the framebuffer's clamp
    covered: int  # fragments that covered the pixel (all triangles)
    fragment: Fragment | None  # the winner (None: background)
    shaded: list[Fragment]  # every shading of the pixel, in order (discarded ones too)
    vertices: list[int] = field(default_factory=list)
    attributes: list[dict[str, list[float]]] = field(default_factory=list)
    vertex: list[StageTrace] = field(default_factory=list)
    window: list[list[float]] = field(default_factory=list)  # window x, y, z, 1/w per vertex
    barycentric: list[float] = field(default_factory=list)  # screen space
    perspective: list[float] = field(default_factory=list)  # perspective-correct
    gpu_color: list[int] | None = None
    image: np.ndarray | None = None  # the whole CPU frame (top row first), when asked


def _ir(p: HostProgram) -> ir.Program:
    compiled = p.compiled
    assert compiled is not None and compiled.ir is not None
    program: ir.Program = compiled.ir
    return program


def _traced(p: HostProgram, precision: str) -> NumpyProgram:
    return load(_ir(p), precision, sources=getattr(p.compiled, "sources", None), trace=True)


def _writes_depth(p: HostProgram) -> bool:
    return any((iv.binding or "") == "DEPTH" for iv in _ir(p).outputs())


def trace_pixels(
    scene: Any,
    vertex: HostProgram,
    fragment: HostProgram,
    pixels: Sequence[tuple[int, int]],
    *,
    frame: int = 0,
    precision: str = "float32",
    gpu: bool = True,
    renderer: CPUSceneRenderer | None = None,
    image: bool = False,
    gpu_model: str = "auto",
) -> list[PixelTrace]:
    """Trace ``pixels`` ((x, y) from the top-left) of frame ``frame`` of ``scene``; with
    ``image``, also draw the whole frame (``PixelTrace.image``, for pictures).  ``gpu_model``
    is the NumPy backend's driver model; ``auto``: that of the GPU the trace is compared with
    (``gpu``), else llvmpipe's."""
    own = renderer is None
    if gpu_model == "auto":
        gpu_model = _gpu_model() if gpu else "llvmpipe"
    r = renderer or CPUSceneRenderer(scene, vertex, fragment, precision=precision,
                                     gpu_model=gpu_model)  # fmt: skip
    try:
        frames = list(r.frames())
        if not 0 <= frame < len(frames):
            raise ValueError(f"--frame {frame}: the scene has {len(frames)} frame(s)")
        bindings = r.bindings(frames[frame])
        traces = _draw(r, vertex, fragment, bindings, pixels, precision)
        if image:
            full = np.ascontiguousarray(r.render(frames[frame])[::-1])  # top row first
            for t in traces:
                t.image = full
    finally:
        if own:
            r.release()
    if gpu:
        colors = gpu_pixels(scene, vertex, fragment, pixels, frame)
        for t, c in zip(traces, colors, strict=True):
            t.gpu_color = c
    return traces


def _draw(
    r: CPUSceneRenderer,
    vertex: HostProgram,
    fragment: HostProgram,
    bindings: Any,
    pixels: Sequence[tuple[int, int]],
    precision: str,
) -> list[PixelTrace]:
    runner = r.runner
    w, h = runner.size
    for x, y in pixels:
        if not (0 <= x < w and 0 <= y < h):
            raise ValueError(f"--pixel {x},{y} is outside the {w}x{h} image")
    (vu, fu), (vt, ft) = runner.inputs(bindings)
    vp, fp = runner.programs
    tfp = _traced(fragment, precision)
    every = _writes_depth(fragment)
    targets = {(x, h - 1 - y): k for k, (x, y) in enumerate(pixels)}  # GL rows: y up
    shaded: list[list[Fragment]] = [[] for _ in pixels]
    count = runner._vertex_count

    def vertex_stage(attrs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return clamp_vertex_colors(vp.run_vertex(attrs, vu, textures=vt, count=count))

    def fragment_stage(batch: cpu.FragmentBatch) -> dict[str, np.ndarray]:
        n = len(batch)
        if every:
            out = dict(fp.run_fragment(batch.inputs, fu, helper=batch.helper, textures=ft, count=n))
        else:
            out = {"COLOR0": np.zeros((n, 4), np.float32), "discard": np.zeros(n, bool)}
        hits = [
            (lane, targets[(int(batch.x[lane]), int(batch.y[lane]))])
            for lane in range(n)
            if not batch.helper[lane] and (int(batch.x[lane]), int(batch.y[lane])) in targets
        ]
        for lane, k in hits:
            q = (lane // 4) * 4
            quad = slice(q, q + 4)
            tracer = Tracer(tfp.trace_sites, [lane - q])
            inputs = {name: v[quad] for name, v in batch.inputs.items()}
            res = tfp.run_fragment(
                inputs, fu, helper=batch.helper[quad], textures=ft, count=4, tracer=tracer
            )
            color = np.asarray(res["COLOR0"])[lane - q]
            gone = bool(np.asarray(res["discard"])[lane - q])
            if not every:
                out["COLOR0"][quad] = res["COLOR0"]
                out["discard"][quad] = res["discard"]
            shaded[k].append(
                Fragment(
                    primitive=int(batch.primitive[lane]),
                    inputs={name: np.asarray(v[lane]).copy() for name, v in batch.inputs.items()},
                    quad=[(int(batch.x[i]), h - 1 - int(batch.y[i])) for i in range(q, q + 4)],
                    trace=StageTrace(
                        fragment.label,
                        tracer.events[0],
                        tracer.nonfinite[0],
                        {k: np.asarray(v)[lane - q].copy() for k, v in res.items()},
                    ),
                    color=color.copy(),
                    discarded=gone,
                )
            )
        return out

    fb = runner.rasterize(vertex_stage, fragment_stage, r.scene.clear)
    image = fb.image()
    out: list[PixelTrace] = []
    for k, (x, y) in enumerate(pixels):
        gy = h - 1 - y
        kept = [f for f in shaded[k] if not f.discarded]
        winner = kept[-1] if kept and fb.written[gy, x] else None
        t = PixelTrace(
            pixel=(x, y),
            size=(w, h),
            color=[int(c) for c in image[y, x]],
            color_float=[float(c) for c in fb.color[gy, x]],
            covered=int(fb.coverage[gy, x]),
            fragment=winner,
            shaded=shaded[k],
        )
        if winner is not None:
            _vertices(t, runner, vertex, vu, vt, precision, winner.primitive, (x + 0.5, gy + 0.5))
        out.append(t)
    return out


def _vertices(
    t: PixelTrace,
    runner: Any,
    vertex: HostProgram,
    vu: dict[str, Any],
    vt: dict[str, Any],
    precision: str,
    triangle: int,
    centre: tuple[float, float],
) -> None:
    """The winning triangle's vertices: attributes, traced vertex program, barycentrics."""
    ids = [int(i) for i in runner._indices[triangle]]
    t.vertices = ids
    attrs = {k: np.asarray(v)[ids] for k, v in runner._attributes.items()}
    names: dict[str, str] = {}
    for v in vertex.inputs():
        loc = attribute_location(v.binding) if v.binding else None
        if loc is not None:
            names[f"ATTR{loc}"] = v.binding or v.cg_name
    t.attributes = [
        {names.get(k, k): [float(c) for c in a[j]] for k, a in attrs.items()} for j in range(3)
    ]
    tvp = _traced(vertex, precision)
    tracer = Tracer(tvp.trace_sites, [0, 1, 2])
    outs = clamp_vertex_colors(tvp.run_vertex(attrs, vu, textures=vt, count=3, tracer=tracer))
    t.vertex = [
        StageTrace(
            vertex.label,
            tracer.events[j],
            tracer.nonfinite[j],
            {k: np.asarray(v)[j].copy() for k, v in outs.items()},
        )
        for j in range(3)
    ]
    w, h = t.size
    pos = np.asarray(outs["POSITION"], np.float64)
    with np.errstate(all="ignore"):
        ndc = pos[:, :3] / pos[:, 3:4]
        xw = (ndc[:, 0] + 1) * w / 2
        yw = (ndc[:, 1] + 1) * h / 2
        zw = (ndc[:, 2] + 1) / 2
        t.window = [
            [float(xw[j]), float(yw[j]), float(zw[j]), float(1 / pos[j, 3])] for j in range(3)
        ]
        px, py = centre
        (x0, x1, x2), (y0, y1, y2) = xw, yw
        area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
        b1 = ((px - x0) * (y2 - y0) - (x2 - x0) * (py - y0)) / area
        b2 = ((x1 - x0) * (py - y0) - (px - x0) * (y1 - y0)) / area
        lam = np.array([1 - b1 - b2, b1, b2])
        persp = lam / pos[:, 3]
        persp = persp / persp.sum()
    t.barycentric = [float(v) for v in lam]
    t.perspective = [float(v) for v in persp]


def _gpu_model() -> str:
    """The driver model of the GL renderer ``gpu_pixels`` draws with (llvmpipe's without GL)."""
    from cgpy.backends.numpy.driver_models import model_for_renderer
    from cgpy.core.diagnostics import CgError

    try:
        from cgpy.runtime.backend import renderer_name
        from cgpy.runtime.gpu.gl import create_context

        return model_for_renderer(renderer_name(create_context()))
    except (CgError, ImportError, OSError):
        return "llvmpipe"


def gpu_pixels(
    scene: Any,
    vertex: HostProgram,
    fragment: HostProgram,
    pixels: Sequence[tuple[int, int]],
    frame: int = 0,
) -> list[list[int] | None]:
    """The same pixels drawn by the GLSL backend on OpenGL; None each where there is no GL."""
    from cgpy.core.diagnostics import CgError

    try:
        from cgpy.runtime.gpu.gl import GPUSceneRenderer, create_context

        ctx = create_context()
        gr = GPUSceneRenderer(scene, vertex, fragment, ctx=ctx)
    except (CgError, ImportError, OSError):
        return [None for _ in pixels]
    try:
        frames = list(gr.frames())
        image = np.asarray(gr.render(frames[frame]))[::-1]  # bottom row first → top first
    finally:
        gr.release()
    return [[int(c) for c in image[y, x]] for x, y in pixels]
