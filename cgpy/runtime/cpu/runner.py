"""The CPU runner: a vertex/fragment pair run by the NumPy backend inside the CPU pipeline.

It mirrors the GPU runner (``cgpy.runtime.gpu.gl``) so that callers can switch backends: the same
inputs — the mesh's attributes routed to generic attribute locations by NVIDIA's aliasing
(``host.renderer.parse_routing``), OpenGL's current values for attributes the mesh lacks, the
uniforms ``cgpy.runtime.host.params.bind_parameters`` decided, every sampler's image as a
``cgpy.backends.numpy.texture.Texture`` with the scene's filter and REPEAT wrap, the clear colour,
depth test LESS, no culling, no blending — and the same results: ``render`` gives (h, w, 4)
uint8 RGBA, bottom row first.  ``render_result`` adds what conformance and ``--check`` need:
the covered pixels, the depth buffer, the raw float colour and, in check mode, the
``NonFiniteReport``.

``CPURunner`` is the twin of ``gl.GLRunner`` (programs, ``set_mesh``, ``render``,
``render_result``, ``release``); ``CPUSceneRenderer`` is the scene renderer
(``cgpy.runtime.host.renderer.SceneRenderer``) over it.  As on the
GPU, only 2D textures are bound: a sampler of another kind reads (0, 0, 0, 1), as GL's
unbound texture targets do.

Precision (``precision=``): the NumPy backend's ``float32`` (the GPU's), ``float64``,
``float16`` or ``half``; the pipeline's own fixed-function arithmetic stays as measured on
llvmpipe.  ``check=True`` runs the programs in the backend's check mode.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from cgpy.backends.numpy.backend import load
from cgpy.backends.numpy.texture import Texture
from cgpy.core.diagnostics import CgError, Diagnostic, error
from cgpy.ir.binding import attribute_location, varying_name
from cgpy.ir.nodes import InterfaceVar
from cgpy.ir.types import ArrayType, MatrixType, SamplerKind, SamplerType
from cgpy.runtime.assets.meshes import Mesh
from cgpy.runtime.assets.textures import BOUND_KINDS, load_for_sampler
from cgpy.runtime.cpu import pipeline as cpu
from cgpy.runtime.cpu.memory import frame_problem
from cgpy.runtime.host.effect import EffectPass, EffectPlan
from cgpy.runtime.host.effect_renderer import EffectRenderer
from cgpy.runtime.host.params import Bindings, HostProgram, TextureSpec, missing_varyings
from cgpy.runtime.host.primitives import primitive_indices
from cgpy.runtime.host.render_state import PolygonMode, RenderState
from cgpy.runtime.host.renderer import (
    RenderResult,
    SceneRenderer,
    missing_attribute,
    parse_routing,
)
from cgpy.runtime.nonfinite import NonFiniteReport, Recorder

__all__ = ["CPURunner", "CPUSceneRenderer", "RenderResult", "clamp_vertex_colors"]


def _sampler_texture_ok(var_type: Any) -> bool:
    if isinstance(var_type, ArrayType):
        var_type = var_type.element
    return isinstance(var_type, SamplerType) and var_type.kind in BOUND_KINDS


def make_texture(
    spec: TextureSpec, kind: SamplerKind, name: str, model: str = "llvmpipe"
) -> Texture:
    """The NumPy backend's texture for ``spec`` bound to a sampler of ``kind``: the files as
    ``cgpy.runtime.assets.textures`` reads them, filtered and wrapped as the GPU runner sets
    them (cube maps and RECT textures clamp; RECT has no mipmaps), as ``model``'s driver
    filters them."""
    data = load_for_sampler(spec.paths, kind, name)
    filt: Any = spec.filter
    wrap: Any = "clamp" if spec.wrap == "clamp" else "repeat"
    if data.kind == "CUBE":
        return Texture.cube(list(data.texels[:, 0]), filter=filt, model=model)
    if data.kind == "RECT" and filt == "mipmap":
        filt = "linear"
    level0 = data.texels[0]  # (depth, height, width, 4)
    image = {"1D": level0[0, 0], "3D": level0}.get(data.kind, level0[0])
    return Texture.from_image(image, kind=data.kind, filter=filt, wrap=wrap,  # type: ignore[arg-type]
                              top_first=False, model=model)  # fmt: skip


class CPURunner:
    """One vertex/fragment pair on the NumPy backend, a mesh, and a CPU framebuffer."""

    backend = "numpy"

    def __init__(
        self,
        vertex: HostProgram,
        fragment: HostProgram,
        size: tuple[int, int],
        *,
        precision: str = "float32",
        check: bool = False,
        max_lanes: int = 1 << 16,
        gpu_model: str = "llvmpipe",
        state: RenderState | None = None,
        flip_y: bool = False,
    ) -> None:
        """``flip_y``: the vertex program's position turned over in y after it, as Mesa draws
        into a window (RetroArch's last pass; the GLSL backend's ``window_flipped``)."""
        self.state = state if state is not None else RenderState()
        self.flip_y = flip_y
        if self.state.polygon_mode is not PolygonMode.FILL:
            raise error(
                "E3720",
                f"polygon mode {self.state.polygon_mode.name}: the NumPy backend draws filled "
                "polygons only",
                None,
                "draw it with the GPU backend (--backend gpu)",
            )
        too_large = frame_problem(int(size[0]), int(size[1]))
        if too_large is not None:
            raise too_large
        if vertex.tess_control is not None or vertex.tess_eval is not None:
            tess = vertex.tess_control or vertex.tess_eval
            assert tess is not None
            span = tess.compiled.ir.entry.span if tess.compiled is not None else None
            raise error(
                "E2106",
                f"the NumPy backend runs no tessellation programs ({tess.label}); draw them "
                "with --backend gpu",
                span,
            )
        self.geometry = vertex.geometry
        unmatched = missing_varyings(self.geometry or vertex, fragment)
        if self.geometry is not None:
            unmatched += missing_varyings(vertex, self.geometry)
        if unmatched:
            raise CgError([d for e in unmatched for d in e.diagnostics])
        self.vertex = vertex
        self.fragment = fragment
        self.size = (int(size[0]), int(size[1]))
        self.precision = precision
        self.check = check
        self.max_lanes = max_lanes
        #: whose free choices (filtering, λ, mipmaps, colour write) the pictures copy
        self.gpu_model = gpu_model
        self.programs = tuple(
            load(
                _ir(p),
                precision,
                check=check,
                sources=getattr(p.compiled, "sources", None),
            )
            for p in (vertex, fragment, *((self.geometry,) if self.geometry else ()))
        )
        self.fragment_inputs = sorted(
            {v.binding for v in fragment.inputs() if v.binding is not None}
        )
        self.warnings: list[Diagnostic] = []
        self.framebuffer: cpu.Framebuffer | None = None
        self.last_report: NonFiniteReport | None = None
        self._attributes: dict[str, np.ndarray] = {}
        self._indices: np.ndarray | None = None
        self._textures: dict[tuple[TextureSpec, SamplerKind], Texture] = {}
        #: the geometry program's uniforms and textures for the draw in progress
        self._geometry_inputs: tuple[dict[str, Any], dict[str, Any]] = ({}, {})

    # ------------------------------------------------------------------ mesh

    def set_mesh(self, mesh: Mesh, routing: Mapping[int, str] | None = None) -> list[Diagnostic]:
        """Take ``mesh``'s attributes as the vertex program's inputs; ``routing`` maps attribute
        locations to mesh attribute names (``host.renderer.parse_routing``).  Returns warnings for
        attributes the mesh cannot supply, worded as the GPU runner words them."""
        route = dict(routing) if routing is not None else parse_routing({})
        n = mesh.vertex_count
        attributes: dict[str, np.ndarray] = {}
        warnings: list[Diagnostic] = []
        for location, name in self._input_locations():
            source = route.get(location)
            data = mesh.attribute(source) if source else None
            if data is not None:
                attributes[f"ATTR{location}"] = np.asarray(data, dtype=np.float32)
                continue
            value, warning = missing_attribute(location, name, self.vertex.label, mesh.name, source)
            attributes[f"ATTR{location}"] = np.broadcast_to(np.asarray(value, np.float32), (n, 4))
            warnings.append(warning)
        self._attributes = attributes
        self._indices = np.asarray(mesh.indices, dtype=np.int64).reshape(-1, 3)
        self._vertex_count = n
        self.warnings.extend(warnings)
        return warnings

    def _input_locations(self) -> list[tuple[int, str]]:
        """(attribute location, GLSL name) of every vertex input; a matrix takes one location
        per row."""
        out: dict[int, str] = {}
        for v in self.vertex.inputs():
            loc = attribute_location(v.binding) if v.binding else None
            if loc is None:
                continue
            rows = v.type.rows if isinstance(v.type, MatrixType) else 1
            for r in range(rows):
                out.setdefault(loc + r, self._input_name(v))
        return sorted(out.items())

    def _input_name(self, v: InterfaceVar) -> str:
        """The input as warnings name it: its GLSL attribute where the GPU has written the
        program, else the contract's name for its semantic (the CPU runs no GLSL backend)."""
        if self.vertex.reflection is not None:
            return self.vertex.glsl_name(v)
        return varying_name(v.binding) if v.binding else v.cg_name

    # ------------------------------------------------------------------ parameters

    def _texture(self, spec: TextureSpec, kind: SamplerKind, name: str) -> Texture:
        key = (spec, kind)
        tex = self._textures.get(key)
        if tex is None:
            tex = self._textures[key] = make_texture(spec, kind, name, self.gpu_model)
        return tex

    def inputs(self, bindings: Bindings) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
        """Per program (vertex, fragment): uniforms by Cg name, and textures by sampler name."""
        uniforms: list[dict[str, Any]] = [{} for _ in self.programs]
        textures: list[dict[str, Any]] = [{} for _ in self.programs]
        for b in bindings.uniforms:
            uniforms[b.program][b.var.cg_name] = b.value
        for s in bindings.samplers:
            if s.image is not None:
                textures[s.program][s.var.cg_name] = s.image
                continue
            if not _sampler_texture_ok(s.var.type):
                textures[s.program][s.var.cg_name] = None
                continue
            specs = s.elements if s.elements is not None else [s.texture]
            made = [self._texture(t, s.kind, s.var.cg_name) if t else None for t in specs]
            textures[s.program][s.var.cg_name] = made if s.elements is not None else made[0]
        return uniforms, textures

    # ------------------------------------------------------------------ drawing

    def rasterize(
        self,
        vertex_stage: Callable[[dict[str, np.ndarray]], dict[str, np.ndarray]],
        fragment_stage: Callable[[cpu.FragmentBatch], dict[str, np.ndarray]],
        clear: Sequence[float],
        target: cpu.Framebuffer | None = None,
    ) -> cpu.Framebuffer:
        """The mesh through GL's pipeline with the given stages, under the runner's render
        state, into ``target`` (a pass after another) or a fresh framebuffer cleared to
        ``clear`` (``draw`` runs the programs; ``cgpy debug`` passes stages that trace)."""
        if self._indices is None:
            raise RuntimeError("set_mesh() first")
        fb = target if target is not None else self.new_framebuffer(clear)
        attributes, indices = self._attributes, self._indices
        if self.geometry is not None:
            # the vertex stage, then the geometry program on the primitives it names; what it
            # emits is drawn as a mesh whose vertex stage passes its vertices on
            attributes, indices = self.geometry_stage(vertex_stage(dict(attributes)))
            vertex_stage = _emitted
        fb.draw(
            attributes,
            indices,
            vertex_stage,
            fragment_stage,
            float_dtype=self.programs[1].float_dtype,
            fragment_inputs=self.fragment_inputs,
            max_lanes=self.max_lanes,
            state=self.state,
        )
        return fb

    def new_framebuffer(self, clear: Sequence[float]) -> cpu.Framebuffer:
        """A framebuffer of the runner's size cleared to ``clear`` (RGB, or RGBA; alpha 1 unless
        given, as the GL runner clears; depth 1, stencil 0)."""
        w, h = self.size
        r, g, b = (float(c) for c in clear[:3])
        a = float(clear[3]) if len(clear) > 3 else 1.0
        return cpu.Framebuffer(w, h, clear_color=(r, g, b, a), gpu_model=self.gpu_model)

    def geometry_stage(
        self, outputs: dict[str, np.ndarray]
    ) -> tuple[dict[str, np.ndarray], np.ndarray]:
        """The geometry program over the mesh's primitives (``host.primitives``), fed the
        vertex stage's ``outputs``; the emitted vertices and their triangles."""
        assert self._indices is not None and self.geometry is not None
        gp = self.programs[2]
        prims = gp.program.primitives
        assert prims is not None
        if prims.output != "TRIANGLE_OUT":
            raise error(
                "E2106",
                f"geometry program {self.geometry.label} emits {prims.output} primitives; "
                "the NumPy backend rasterises triangles only (use --backend gpu)",
                gp.program.entry.span,
            )
        order = primitive_indices(self._indices, prims.input)
        inputs = {b: np.asarray(v)[order] for b, v in outputs.items()}
        out = gp.run_geometry(
            inputs, self._geometry_inputs[0], textures=self._geometry_inputs[1],
            count=len(order),
        )  # fmt: skip
        return clamp_vertex_colors(dict(out.vertices)), out.primitives

    def draw(
        self,
        bindings: Bindings,
        clear: Sequence[float] = (0.0, 0.0, 0.3),
        target: cpu.Framebuffer | None = None,
    ) -> cpu.Framebuffer:
        """Draw the mesh once into ``target`` or a fresh framebuffer (kept as
        ``self.framebuffer``)."""
        if self._indices is None:
            raise RuntimeError("set_mesh() first")
        us, ts = self.inputs(bindings)
        (vu, fu), (vt, ft) = us[:2], ts[:2]
        self._geometry_inputs = (us[2], ts[2]) if self.geometry is not None else ({}, {})
        vp, fp = self.programs[:2]
        w, h = self.size
        recorder = (
            Recorder(w, h, vp, fp, _sources(self.vertex), _sources(self.fragment))
            if self.check
            else None
        )
        count = self._vertex_count

        def vertex_stage(attrs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
            out = vp.run_vertex(attrs, vu, textures=vt, count=count)
            if recorder is not None:
                recorder.vertex(out)
            if self.flip_y and self.geometry is None and "POSITION" in out:
                position = np.array(out["POSITION"], copy=True)
                position[:, 1] = -position[:, 1]
                out = {**out, "POSITION": position}
            return clamp_vertex_colors(out)

        def fragment_stage(batch: cpu.FragmentBatch) -> dict[str, np.ndarray]:
            out = fp.run_fragment(
                batch.inputs, fu, helper=batch.helper, textures=ft, count=len(batch)
            )
            if recorder is not None:
                recorder.fragment(batch, out)
            return out

        fb = self.rasterize(vertex_stage, fragment_stage, clear, target)
        self.framebuffer = fb
        self.last_report = recorder.finish(fb) if recorder is not None else None
        return fb

    def render(self, bindings: Bindings, clear: Sequence[float] = (0.0, 0.0, 0.3)) -> np.ndarray:
        """Draw the mesh once; (h, w, 4) uint8 RGBA, bottom row first."""
        return self.draw(bindings, clear).color8.copy()

    def render_result(
        self, bindings: Bindings, clear: Sequence[float] = (0.0, 0.0, 0.3)
    ) -> RenderResult:
        t0 = time.perf_counter()
        fb = self.draw(bindings, clear)
        seconds = time.perf_counter() - t0
        return RenderResult(
            image=fb.color8.copy(),
            coverage=fb.written.copy(),
            depth=fb.depth,
            backend=self.backend,
            seconds=seconds,
            color=fb.color.copy(),
            nonfinite=self.last_report,
        )

    def release(self) -> None:
        self._textures = {}
        self.framebuffer = None


class CPUSceneRenderer(SceneRenderer):
    """A scene made ready on the CPU once (programs loaded, mesh routed); frames on demand,
    at the NumPy backend's ``precision``, in check mode when asked."""

    backend = "numpy"

    def __init__(
        self,
        scene: Any,
        vertex: HostProgram,
        fragment: HostProgram,
        *,
        mesh: Mesh | None = None,
        precision: str = "float32",
        check: bool = False,
        gpu_model: str = "llvmpipe",
        state: RenderState | None = None,
    ) -> None:
        self.precision = precision
        self.check = check
        self.gpu_model = gpu_model
        super().__init__(scene, vertex, fragment, mesh=mesh, state=state)

    def make_runner(self, vertex: HostProgram, fragment: HostProgram, size: Sequence[int]) -> Any:
        return CPURunner(vertex, fragment, (size[0], size[1]), precision=self.precision,
                         check=self.check, gpu_model=self.gpu_model,
                         state=self.state)  # fmt: skip

    def render(self, frame: Any) -> np.ndarray:
        """One frame: (h, w, 4) uint8 RGBA, bottom row first (in check mode its report is
        kept, as ``render_result`` keeps it)."""
        return self.render_result(frame).image


def _emitted(attrs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The vertex stage of a geometry program's output: its vertices as they are."""
    return attrs


#: vertex outputs clamped to [0, 1] before interpolation (see ``clamp_vertex_colors``)
CLAMPED_VERTEX_OUTPUTS = ("COLOR0", "COLOR1", "BCOL0", "BCOL1")


def clamp_vertex_colors(outputs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """GL's CLAMP_VERTEX_COLOR, as the GLSL backend writes it (``glsl_interface``: the ARB
    profiles clamp ``result.color``, and cgc's glslv writes ``gl_FrontColor``, which the
    compatibility pipeline clamps).  NaN becomes 0, as llvmpipe's ``clamp(x, 0.0, 1.0)``
    (the intrinsics table's ``saturate``) makes it."""
    for key in CLAMPED_VERTEX_OUTPUTS:
        if key in outputs:
            v = outputs[key]
            outputs[key] = np.fmin(np.fmax(v, v.dtype.type(0)), v.dtype.type(1))
    return outputs


def _ir(program: HostProgram) -> Any:
    compiled = program.compiled
    if compiled is None or getattr(compiled, "ir", None) is None:
        raise ValueError(f"{program.label}: the NumPy backend needs the compiled program's IR")
    if compiled.ir.stage is not program.stage:
        raise ValueError(f"{program.label}: stage mismatch")
    return compiled.ir


def _sources(program: HostProgram) -> Any:
    return getattr(program.compiled, "sources", None)


class CPUEffectRenderer(EffectRenderer):
    """A technique's passes on the CPU: one ``CPURunner`` per pass, all drawing into the
    framebuffer the first pass makes."""

    backend = "numpy"

    def __init__(
        self,
        scene: Any,
        plan: EffectPlan,
        *,
        mesh: Mesh | None = None,
        precision: str = "float32",
        check: bool = False,
        gpu_model: str = "llvmpipe",
    ) -> None:
        self.precision = precision
        self.check = check
        self.gpu_model = gpu_model
        super().__init__(scene, plan, mesh=mesh)

    def make_runner(self, p: EffectPass) -> CPURunner:
        w, h = self.scene.size
        return CPURunner(p.vertex, p.fragment, (w, h), precision=self.precision,
                         check=self.check, gpu_model=self.gpu_model, state=p.state)  # fmt: skip

    def render_result(self, frame: Any) -> RenderResult:
        t0 = time.perf_counter()
        fb: cpu.Framebuffer | None = None
        reports = []
        for k, runner in enumerate(self.runners):
            fb = runner.draw(self.pass_bindings(k, frame), self.scene.clear, target=fb)
            if runner.last_report is not None:
                reports.append(runner.last_report)
        assert fb is not None
        from cgpy.core.dataclass import replace
        from cgpy.runtime.nonfinite import merge

        report = merge(reports)
        if report is not None:
            report = replace(report, frames=1)  # the passes of one frame
            self.reports.append(report)
        return RenderResult(image=fb.color8.copy(), coverage=fb.written.copy(), depth=fb.depth,
                            backend=self.backend, seconds=time.perf_counter() - t0,
                            color=fb.color.copy(), nonfinite=report)  # fmt: skip
