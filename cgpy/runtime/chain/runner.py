"""Running a RetroArch chain on either backend, frame by frame, the way RetroArch's Cg driver
(``gfx/drivers_shader/shader_gl_cg.c``) and GL driver (``gfx/drivers/gl.c``) do.

What each pass's programs receive (``gl_cg_set_program_attributes``, ``gl_cg_set_params``):

- ``IN.video_size``, ``IN.texture_size``: the image the pass reads and its texture;
  ``IN.output_size``: the pass's own output; ``IN.frame_count`` (modulo ``frame_count_modN``),
  ``IN.frame_direction`` (1: cgpy never rewinds); in both programs;
- ``modelViewProj`` (or ``IN.mvp_matrix``): ortho(0, 1, 0, 1, -1, 1), turned by the rotation
  in the pass to the screen;
- the input texture on ``IN.texture`` and on every sampler no other name binds (``decal :
  TEXUNIT0``: the driver binds the input on unit 0, where an unset sampler reads);
- ``ORIG.*`` (and ``PASSPREVn`` of pass n): the frame; ``FEEDBACK.*``: the previous frame's
  output of pass ``feedback_pass`` (an FBO pass: the driver swaps that pass's FBO with a
  feedback FBO after each frame, ``gl2_renderchain_bind_prev_texture``; cleared before the
  first), else the frame (``feedback_info = gl->tex_info`` in ``gl2_frame``);
  ``PREV``, ``PREV1`` .. ``PREV6``: the
  frames before it (``texture``, ``video_size``, ``texture_size``); before the first frames
  they are the first frame's texture with its texture's size, as the driver initialises them;
- ``PASSn.*``, ``PASSPREVk.*`` and each pass's alias: the output of pass n (1-based);
- the LUT samplers by name; every ``#pragma parameter`` uniform its current value (the
  ``#pragma`` default, then the preset, then ``--param``);
- the vertex attributes by semantic: POSITION the quad, TEXCOORD0 its texture coordinates,
  COLOR white, TEXCOORD1 the LUT coordinates (0, 0) .. (1, 1); and by name, for inputs
  declared without a semantic, ``ORIG.tex_coord``, ``PREVn.tex_coord``, ``PASSn.tex_coord``
  (and ``PASSPREVn`` and aliases), ``IN.tex_coord`` .. (``cgpy.runtime.chain.attributes``).

Uniforms nothing here sets keep their default, silently, as the Cg runtime leaves them.  The
geometry is ``cgpy.runtime.chain.plan``'s; the textures and targets ``surfaces``'.
"""

from __future__ import annotations

import functools
import itertools
import re
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import numpy as np

from cgpy.core.dataclass import dataclass, field
from cgpy.core.diagnostics import CgError, Diagnostic, Severity, error
from cgpy.ir.types import ArrayType, SamplerType
from cgpy.runtime.assets.meshes import Mesh
from cgpy.runtime.chain.attributes import (
    PREV_NAMES,
    ROUTING,
    NamedInputs,
    named_inputs,
    quad,
    reads_window_y,
)
from cgpy.runtime.chain.plan import (
    MVP,
    PassPlan,
    Sampling,
    history_depth,
    plan_chain,
    rotated_mvp,
    tex_coords,
)
from cgpy.runtime.chain.programs import PassPrograms, chain_defines, compile_pass
from cgpy.runtime.chain.spec import ChainSpec, LutSpec
from cgpy.runtime.chain.surfaces import CpuSurfaces, GpuSurfaces, Target
from cgpy.runtime.host.params import (
    Bindings,
    BoundSampler,
    BoundUniform,
    HostProgram,
    default_value,
    pragma_default,
)

__all__ = [
    "PREV_NAMES",
    "ROUTING",
    "ChainRunner",
    "TexInfo",
    "driver_number",
    "named_feeds",
    "quad_mesh",
]


@dataclass
class TexInfo:
    """What the driver knows of one texture a pass may read (``struct video_tex_info``)."""

    texture: Any
    video_size: tuple[int, int]
    texture_size: tuple[int, int]

    @property
    def coord(self) -> tuple[float, float]:
        """The far corner of its texture coordinates (``info->coord``): the image's share of
        its texture, as ``set_texture_coords`` gives every texture the driver draws."""
        return tex_coords(self.video_size, self.texture_size)


@dataclass
class _Pass:
    plan: PassPlan
    programs: PassPrograms
    runner: Any
    target: Target | None
    names: set[str] = field(default_factory=set)
    #: the vertex inputs fed by name, and what their quad was last given
    inputs: NamedInputs | None = None
    #: the last pass drawn as Mesa draws into a window: its position turned over in y after
    #: the vertex program (the runner's ``flip_y``), the picture read back turned over
    window: bool = False
    fed: tuple[dict[str, tuple[float, float]], dict[str, tuple[float, ...]]] | None = None


def quad_mesh(plan: PassPlan) -> Mesh:
    """The quad a pass draws (its texture coordinates, the last pass's flip, the LUT
    coordinates, white COLOR) as a mesh for the runners, without the inputs fed by name."""
    return quad(plan, {}, {})


def _is_sampler(var: Any) -> bool:
    t = var.type
    while isinstance(t, ArrayType):
        t = t.element
    return isinstance(t, SamplerType)


class ChainRunner:
    """A chain made ready on one backend: every pass compiled, its runner and FBO made.

    ``render(frames)`` draws one output per frame (the frames (h, w, 4) uint8, bottom row first
    as ``assets.images.load_texture`` gives them); each output is the viewport, bottom row
    first."""

    def __init__(
        self,
        chain: ChainSpec,
        frame_size: tuple[int, int],
        viewport: tuple[int, int],
        *,
        backend: str = "gpu",
        texture_size: tuple[int, int] | None = None,
        parameters: Mapping[str, float] | None = None,
        video_smooth: bool = False,
        include_dirs: list[str] | None = None,
        precision: str = "float32",
        gpu_model: str = "llvmpipe",
        rotation: int = 0,
        arithmetic: str = "arbfp1",
    ) -> None:
        self.chain = chain
        #: whose division and square root the passes compute (``cgpy.sema.arithmetic``)
        self.arithmetic = arithmetic
        #: the last pass's modelViewProj: RetroArch's rotation in quarter turns (plan.rotated_mvp)
        self.screen_mvp = rotated_mvp(rotation)
        self.frame_size = frame_size
        self.viewport = viewport
        self.plans = plan_chain(chain, frame_size, viewport, texture_size, video_smooth)
        self.texture_size = self.plans[0].input_texture
        self.warnings: list[Diagnostic] = []
        self.surfaces: Any = (
            GpuSurfaces()
            if backend == "gpu"
            else CpuSurfaces(precision=precision, gpu_model=gpu_model)
        )
        defines = chain_defines(chain)
        compiled: list[PassPrograms] = []
        for plan in self.plans:
            programs = compile_pass(plan.spec, defines, include_dirs, plan.number - 1,
                                    arithmetic)  # fmt: skip
            compiled.append(programs)
            self.warnings.extend(programs.warnings)
        self.parameters = self._parameters(compiled, parameters or {})
        self.passes: list[_Pass] = []
        aliases = [p.alias for p in chain.passes]
        try:
            for k, (plan, programs) in enumerate(zip(self.plans, compiled, strict=True)):
                reader = (self.plans[k + 1].input_sampling if k + 1 < len(self.plans)
                          else plan.input_sampling)  # fmt: skip
                target = None if plan.to_screen else self.surfaces.target(plan, reader)
                window = plan.to_screen and not reads_window_y(programs.fragment)
                runner = self.surfaces.runner(programs.vertex, programs.fragment,
                                              plan.output_size, flip_y=window)  # fmt: skip
                inputs = named_inputs(programs.vertex, self._number(plan), aliases)
                names = {v.cg_name for p in (programs.vertex, programs.fragment)
                         for v in p.uniforms()}  # fmt: skip
                self.passes.append(_Pass(plan, programs, runner, target, names, inputs,
                                         window=window))  # fmt: skip
            self.luts = {lut.name: self._lut(lut) for lut in chain.luts}
        except BaseException:
            self.release()
            raise
        self.feedback_target = self._feedback_target(chain)
        #: what a sampler on a texture unit nothing was bound to reads
        self.unbound = self.surfaces.texture(
            np.array([[[0, 0, 0, 255]]], np.uint8), Sampling(False, "clamp_to_edge", False)
        )
        used = set().union(*(p.names for p in self.passes))
        self.history = history_depth(used)
        self.slots: list[Any] = [None] * (self.history + 1)
        self.frame_index = 0
        self.prev: list[TexInfo] = []

    # ------------------------------------------------------------------ setup

    def _parameters(self, compiled: list[PassPrograms], given: Mapping[str, float]) -> dict:
        return chain_parameters(self.chain, compiled, given, self.warnings)

    def _feedback_target(self, chain: ChainSpec) -> Target | None:
        """The feedback FBO of ``feedback_pass`` (gl2_renderchain_init, gl2_create_fbo_textures:
        the pass's size, format and sampling), cleared; None without one.  A pass that draws no
        FBO gets none, and FEEDBACK stays the frame, as the driver warns (W3820)."""
        k = chain.feedback_pass
        if k < 0:
            return None
        if k < len(chain.passes) and self.passes[k].target is not None:
            model = self.passes[k].target
            assert model is not None
            feedback = self.surfaces.target(self.passes[k].plan, model.sampling)
            self.surfaces.blank(feedback)
            return feedback
        fbos = sum(p.target is not None and p.plan.index is not None for p in self.passes)
        self.warnings.append(Diagnostic(
            Severity.WARNING, "W3820",
            f"feedback_pass = {k}, but the chain has {fbos} FBO pass(es) (0 to {fbos - 1}): "
            "RetroArch makes no feedback FBO, and FEEDBACK reads the frame",
            None if chain.source is None or chain.feedback_line is None
            else _span(chain.source, chain.feedback_line),
        ))  # fmt: skip
        return None

    def _lut(self, lut: LutSpec) -> Any:
        return self.surfaces.texture(lut_image(lut), lut_sampling(lut))

    # ------------------------------------------------------------------ frames

    def _upload(self, frame: np.ndarray) -> TexInfo:
        """The frame into its history slot's texture (the frame's top row at t = 0)."""
        h, w = frame.shape[:2]
        if (w, h) != self.frame_size:
            raise error(
                "E3611",
                f"frame {self.frame_index} is {w}x{h}; the first was "
                f"{self.frame_size[0]}x{self.frame_size[1]}",
            )
        slot = self.frame_index % len(self.slots)
        self.slots[slot] = self.surfaces.frame_texture(frame, self.texture_size,
                                                       self.plans[0].input_sampling,
                                                       self.slots[slot])  # fmt: skip
        return TexInfo(self.slots[slot], self.frame_size, self.texture_size)

    def render_frame(self, frame: np.ndarray, frame_count: int) -> np.ndarray:
        """One frame through the chain; the viewport, bottom row first."""
        orig = self._upload(frame)
        if not self.prev:
            # gl2_init_textures_data: every PREV is texture 0 with the texture's full size;
            # the first frame goes into texture 1 (gl2_frame turns the ring first), so
            # texture 0 is never written before the ring comes round: zero, transparent black
            tw, th = self.texture_size
            empty = self.surfaces.texture(np.zeros((th, tw, 4), np.uint8),
                                          self.plans[0].input_sampling)  # fmt: skip
            self.prev = [TexInfo(empty, self.texture_size, self.texture_size)
                         for _ in PREV_NAMES]  # fmt: skip
        outputs: list[TexInfo] = []
        source = orig
        feedback = orig
        if self.feedback_target is not None:
            fb = self.feedback_target
            feedback = TexInfo(fb.texture, self.passes[self.chain.feedback_pass].plan.output_size,
                               fb.size)  # fmt: skip
        for p in self.passes:
            values, textures = pass_values(p.plan, self.chain, source, orig, outputs, self.prev,
                                           self.luts, self.parameters, frame_count,
                                           feedback=feedback)  # fmt: skip
            if p.plan.to_screen:  # gl2_set_viewport(..., allow_rotate = true)
                values["modelViewProj"] = values["IN.mvp_matrix"] = self.screen_mvp
            self._feed(p, orig, outputs, values, feedback)
            bindings = bind_pass(p.programs, values, textures, source.texture, self.unbound)
            self.surfaces.draw(p.runner, bindings, p.target)
            if p.target is not None:
                source = TexInfo(p.target.texture, p.plan.output_size, p.target.size)
                outputs.append(source)
        last = self.passes[-1]
        image = self.surfaces.screen(last.runner)
        if last.window:  # drawn as the window's rows are stored: top row first
            image = np.ascontiguousarray(image[::-1])
        # gl_renderchain_bind_prev_texture: this frame becomes PREV, and the feedback pass's
        # FBO changes places with the feedback FBO (what it drew is FEEDBACK next frame)
        self.prev = [orig, *self.prev[:-1]]
        if self.feedback_target is not None:
            drawn = self.passes[self.chain.feedback_pass].target
            assert drawn is not None
            fb = self.feedback_target
            fb.texture, drawn.texture = drawn.texture, fb.texture
            fb.framebuffer, drawn.framebuffer = drawn.framebuffer, fb.framebuffer
        self.frame_index += 1
        return image

    def render(self, frames: Sequence[np.ndarray], frame_count: int = 0) -> Iterator[np.ndarray]:
        for k, frame in enumerate(frames):
            yield self.render_frame(frame, frame_count + k)

    # ------------------------------------------------------------------ attributes

    def _number(self, plan: PassPlan) -> int:
        return driver_number(plan, self.chain)

    def _feed(self, p: _Pass, orig: TexInfo, outputs: list[TexInfo],
              values: Mapping[str, tuple[float, ...]], feedback: TexInfo) -> None:  # fmt: skip
        """Give pass ``p``'s quad what its by-name inputs read now: texture coordinates (the
        history's change over the first frames) and the values the driver sets by name; a new
        quad only where they changed."""
        assert p.inputs is not None
        coords, constants = named_feeds(p.inputs, orig, self.prev, outputs, values, feedback)
        key = (coords, constants)
        if key != p.fed:
            p.runner.set_mesh(quad(p.plan, coords, constants), p.inputs.routing)
            p.runner.warnings.clear()  # inputs the quad has no data for read GL's defaults
            p.fed = key

    def release(self) -> None:
        for p in getattr(self, "passes", []):
            p.runner.release()
        self.surfaces.release()


def driver_number(plan: PassPlan, chain: ChainSpec) -> int:
    """The pass's index in the driver's programs (prg[i]): the stock pass after the last."""
    return plan.number if plan.index is not None else len(chain.passes) + 1


Coords = dict[str, tuple[float, float]]
Constants = dict[str, tuple[float, ...]]


def named_feeds(inputs: NamedInputs, orig: TexInfo, prev: Sequence[TexInfo],
                outputs: Sequence[TexInfo], values: Mapping[str, tuple[float, ...]],
                feedback: TexInfo | None = None) -> tuple[Coords, Constants]:  # fmt: skip
    """What a pass's inputs fed by name read now (``attributes.quad``'s ``coords`` and
    ``constants``): each texture's far coordinate corner, and the values the driver sets by
    the inputs' names (``pass_values``).  ``feedback``: the feedback FBO's texture, where a
    ``feedback_pass`` gives one (else FEEDBACK is the frame)."""
    constants = {name: values[name] for name in inputs.constants
                 if name in values and 1 <= len(values[name]) <= 4}  # fmt: skip
    coords: dict[str, tuple[float, float]] = {}
    for name, source in inputs.sources.items():
        if source == "ORIG":
            info = orig
        elif source == "FEEDBACK":
            info = orig if feedback is None else feedback
        elif isinstance(source, tuple) and source[0] == "PREV":
            info = prev[source[1]]
        else:
            assert isinstance(source, tuple)
            info = outputs[source[1]]
        coords[name] = info.coord
    return coords, constants


def _span(file: str, line: int) -> Any:
    from cgpy.core.source import Span

    return Span(file, line, 1)


def pass_values(
    plan: PassPlan,
    chain: ChainSpec,
    source: TexInfo,
    orig: TexInfo,
    outputs: Sequence[TexInfo],
    prev: Sequence[TexInfo],
    luts: Mapping[str, Any],
    parameters: Mapping[str, float],
    frame_count: int,
    *,
    feedback: TexInfo | None = None,
) -> tuple[dict[str, tuple[float, ...]], dict[str, Any]]:
    """Every uniform value and sampler texture the driver sets for the pass of ``plan``, by Cg
    name.  Textures are whatever the caller's ``TexInfo.texture`` and ``luts`` hold (a backend's
    objects; the web page's names for them).  ``feedback`` is what FEEDBACK reads (the frame,
    ``orig``, when None)."""
    mod = plan.spec.frame_count_mod if plan.spec is not None else 0
    count = frame_count % mod if mod else frame_count
    values: dict[str, tuple[float, ...]] = {
        "IN.video_size": _floats(plan.input_size),
        "IN.texture_size": _floats(plan.input_texture),
        "IN.output_size": _floats(plan.output_size),
        "IN.frame_count": (float(count),),
        "IN.frame_direction": (1.0,),
        "modelViewProj": MVP,
        "IN.mvp_matrix": MVP,
    }
    textures: dict[str, Any] = {"IN.texture": source.texture}

    def info(prefix: str, t: TexInfo) -> None:
        values[f"{prefix}.video_size"] = _floats(t.video_size)
        values[f"{prefix}.texture_size"] = _floats(t.texture_size)
        textures[f"{prefix}.texture"] = t.texture

    number = driver_number(plan, chain)
    # later names win, as the driver looks each handle up only while it is unset: set the
    # ones it finds first last
    for k in range(len(prev) - 1, -1, -1):
        info(PREV_NAMES[k], prev[k])
    for j in range(len(outputs) - 1, -1, -1):
        alias = chain.passes[j].alias if j < len(chain.passes) else ""
        if alias:
            info(alias, outputs[j])
        info(f"PASSPREV{number - (j + 1)}", outputs[j])
        info(f"PASS{j + 1}", outputs[j])
    if number > 1:
        info(f"PASSPREV{number}", orig)
    info("ORIG", orig)
    # a handle of its own (cg_shader_data.prg[i].feedback), set after ORIG (gl_cg_set_params)
    info("FEEDBACK", orig if feedback is None else feedback)
    for name, tex in luts.items():
        textures[name] = tex
    for name, value in parameters.items():
        values.setdefault(name, _floats((value,)))
    return values, textures


def _floats(numbers: Sequence[float]) -> tuple[float, ...]:
    """``numbers`` as a tuple of floats; the same tuple object for the same numbers each frame
    (``bind_pass`` then knows the value unchanged at a glance)."""
    if type(numbers) is tuple:
        try:
            return _float_tuple(numbers)
        except TypeError:  # unhashable elements
            pass
    return tuple(map(float, numbers))


@functools.lru_cache(maxsize=1024)
def _float_tuple(numbers: tuple[float, ...]) -> tuple[float, ...]:
    return tuple(map(float, numbers))


def texture_units(prog: HostProgram) -> dict[Any, int] | None:
    """The texture unit of each sampler the program reads, as cgc's assembly profiles (the Cg
    runtime's arbfp1 here, RetroArch's Cg driver everywhere) give them out: one written
    ``: TEXUNITn`` keeps n, the others take the lowest units still free in the order the
    program first looks them up (``HostProgram.sampler_order``); a sampler no lookup reads
    gets none, its ``TEXUNITn`` included.  None: no compiled IR to tell."""
    order = prog.sampler_order
    if order is None:
        return None
    units: dict[Any, int] = {}
    for v in order:
        m = re.fullmatch(r"TEXUNIT(\d+)", v.semantic or "")
        if m:
            units.setdefault(v, int(m.group(1)))
    taken = set(units.values())
    free = (u for u in itertools.count() if u not in taken)
    for v in order:
        if v not in units:
            units[v] = next(free)
    return units


def unit0_sampler(samplers: Sequence[Any], named: Mapping[str, Any], prog: HostProgram) -> Any:
    """Of a program's samplers, the one the driver's input on texture unit 0 reaches: the one
    cgc puts on unit 0 (``texture_units``: crt-lottes-multipass's ``s0 : TEXUNIT0`` is unread
    and takes no unit, its ``PASSPREV8.texture``, looked up first, is on unit 0), unless a name
    binds it: the driver binds the pass's input on unit 0 before it sets the named textures,
    so the named one wins.  Without IR to tell: among those no name binds and the program
    reads, the one declared ``: TEXUNIT0``, else the first."""
    units = texture_units(prog)
    if units is not None:
        on0 = next((v for v, u in units.items() if u == 0), None)
        return None if on0 is None or on0.cg_name in named else on0
    unset = [v for v in samplers if v.cg_name not in named]
    read = prog.read_roots
    if read is not None:
        unset = [v for v in unset if v.root is None or v.root in read] or unset
    return next((v for v in unset if v.semantic == "TEXUNIT0"), unset[0] if unset else None)


@dataclass
class _Uniform:
    """A numeric uniform of a pass's program: its size, and the value it has where the driver
    sets none (its ``#pragma parameter`` default, else its own) or one of the wrong size."""

    var: Any
    size: int
    unset: np.ndarray
    wrong: np.ndarray
    #: the last value given (shared by the pass's programs' uniforms of one name and size)
    last: _Given


@dataclass
class _Given:
    """The last value a uniform name was given and what it became: a frame that gives the same
    gets the same (read-only) array, which the GPU runner then need not write again, nor
    compare between the two programs."""

    given: tuple[float, ...] | None = None
    value: np.ndarray | None = None


def _frozen(value: Any) -> np.ndarray:
    value = np.array(value, dtype=np.float64)
    value.setflags(write=False)  # shared by every frame's bindings
    return value


def _layout(programs: PassPrograms) -> list[tuple[list[_Uniform], list[Any]]]:
    """Each program's numeric uniforms and samplers, as ``bind_pass`` needs them every frame:
    worked out once per pass."""
    if programs.layout is None:
        layout = []
        shared: dict[tuple[str, int], _Given] = {}
        arrays: dict[tuple[float, ...], np.ndarray] = {}  # equal defaults: one array

        def frozen(value: np.ndarray) -> np.ndarray:
            return arrays.setdefault(tuple(value.tolist()), _frozen(value))

        for prog in (programs.vertex, programs.fragment):
            numeric, samplers = [], []
            for var in prog.uniforms():
                if _is_sampler(var):
                    samplers.append(var)
                    continue
                own = default_value(var)
                found = pragma_default(prog, var)
                unset = found if found is not None else own
                last = shared.setdefault((var.cg_name, own.size), _Given())
                numeric.append(_Uniform(var, own.size, frozen(unset), frozen(own), last))
            layout.append((numeric, samplers))
        programs.layout = layout
    return programs.layout  # type: ignore[return-value]


def bind_pass(
    programs: PassPrograms,
    values: Mapping[str, tuple[float, ...]],
    textures: Mapping[str, Any],
    source: Any,
    unbound: Any = None,
) -> Bindings:
    """The bindings of one pass's two programs: ``values`` and ``textures`` (``pass_values``)
    on the uniforms they name, the rest at their defaults, and ``source`` (the pass's input)
    on the sampler no name binds that reads texture unit 0 (``unit0_sampler``).  The other
    samplers no name binds read ``unbound`` (the texture of a unit nothing was bound to:
    (0, 0, 0, 1), as ``PASSPREV3`` in a one-pass chain reads with the Cg runtime), or
    ``source`` too when it is None."""  # fmt: skip
    out = Bindings()
    pair: tuple[HostProgram, HostProgram] = (programs.vertex, programs.fragment)
    for index, (prog, (numeric, samplers)) in enumerate(zip(pair, _layout(programs),
                                                            strict=True)):  # fmt: skip
        main = unit0_sampler(samplers, textures, prog)
        for u in numeric:
            given = values.get(u.var.cg_name)
            if given is None:
                value = u.unset
            elif u.last.value is not None and (given is u.last.given or (
                    type(given) is tuple and given == u.last.given)):  # fmt: skip
                value = u.last.value
            else:
                value = _frozen(given)
                if value.size != u.size:
                    value = u.wrong
                if type(given) is tuple:
                    u.last.given, u.last.value = given, value
            out.uniforms.append(BoundUniform(index, u.var, value, "chain"))
        for var in samplers:
            # a sampler the driver sets by no name reads its texture unit: unit 0 holds the
            # pass's input, the others nothing
            fallback = source if var is main or unbound is None else unbound
            tex = textures.get(var.cg_name, fallback)
            out.samplers.append(BoundSampler(index, var, None, image=tex))
    return out


def chain_parameters(
    chain: ChainSpec,
    compiled: Sequence[PassPrograms],
    given: Mapping[str, float],
    warnings: list[Diagnostic],
) -> dict[str, float]:
    """Each ``#pragma parameter``'s value: its default, the preset's, then ``given`` (E3613 for
    a name no pass declares); W3610 into ``warnings`` for a listed name no pass declares."""
    declared: dict[str, float] = {}
    for programs in compiled:
        for p in programs.pragma_parameters:
            declared.setdefault(p.name, p.default)
    values = dict(declared)
    for p in chain.parameters:
        if p.name in declared:
            values[p.name] = p.value
        elif p.listed:
            warnings.append(Diagnostic(
                Severity.WARNING, "W3610",
                f"the preset sets parameter '{p.name}', which no pass declares with "
                "#pragma parameter; it is not used",
                None if chain.source is None or p.line is None
                else _span(chain.source, p.line),
            ))  # fmt: skip
    for name, value in given.items():
        if name not in declared:
            known = ", ".join(sorted(declared)) or "none"
            raise error(
                "E3613",
                f"--param {name}: no pass declares a parameter of that name "
                f"with #pragma parameter (the chain has: {known})",
            )
        values[name] = float(value)
    return values


def lut_image(lut: LutSpec) -> np.ndarray:
    """A LUT's image as the driver uploads it: (h, w, 4) uint8, the file's top row first (row 0
    at t = 0); E3612 at the preset's line where it does not load."""
    from cgpy.runtime.assets.images import load_texture

    try:
        image = load_texture(lut.path)[::-1]
    except CgError as e:
        reason = e.diagnostics[0].message if e.diagnostics else str(e)
        raise CgError([Diagnostic(Severity.ERROR, "E3612",
                                  f"texture {lut.name} does not load: {reason}",
                                  lut.span())]) from None  # fmt: skip
    return np.ascontiguousarray(image)


def lut_sampling(lut: LutSpec) -> Sampling:
    """How a LUT is sampled: linear unless ``NAME_linear = false`` (gl_renderchain_add_lut)."""
    return Sampling(True if lut.linear is None else lut.linear, lut.wrap_mode, lut.mipmap)
