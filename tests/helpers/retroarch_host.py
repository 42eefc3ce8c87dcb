"""A RetroArch-like host on moderngl for converted shaders, to compare with ``cgpy run``.

It draws a chain exactly as cgpy's chain runner (``cgpy.runtime.chain``) lays it out, the
geometry of RetroArch's GL driver (``plan_chain``: texture and FBO sizes, the quad, the flipped
last pass, filters and wraps, float and sRGB framebuffers, the stock pass after a scaled last
pass) and the same textures (``GpuSurfaces``), but each pass is a converted file bound by the
names its driver binds:

- ``.glsl`` (``GlslBinder``) as ``gfx/drivers_shader/shader_glsl.c`` does: the source split per
  stage as ``gl_glsl_compile_shader`` splits it, ``MVPMatrix`` uploaded with transpose
  GL_FALSE (RetroArch's matrices are column-major), ``InputSize``/``TextureSize``/
  ``OutputSize``, ``FrameCount``/``FrameDirection`` as ints, ``Texture`` on unit 0, ``Orig*``,
  ``Prev*``, ``Pass<n>*``, ``PassPrev<n>*``, ``<alias>*``, LUTs by name, the parameters by
  name, attributes ``VertexCoord``, ``TexCoord``, ``Color``, ``LUTTexCoord`` and each frame's
  ``*TexCoord``;
- ``.slang`` (``SlangBinder``) by the slang spec's semantics: ``MVP``, ``SourceSize``,
  ``OriginalSize``, ``OutputSize`` (w, h, 1/w, 1/h), ``FrameCount``, ``FrameDirection``,
  ``Source``, ``Original``, ``OriginalHistory<n>``, ``PassOutput<n>``, aliases, LUTs,
  ``Position`` and ``TexCoord``.  GL cannot take Vulkan GLSL as it is, so the stages are made
  GL 4.5 the way SPIRV-Cross does it for RetroArch's GL core driver: the (anonymous) UBO and
  push-constant blocks become plain uniforms of the same names, ``set = 0`` goes.  Slang
  textures are exactly their size: compare slang only where the chain's textures are (a
  power-of-two frame uploaded into a texture of its own size, power-of-two scales).

The chain runner's values (``_values`` there) are the reference: what shader_gl_cg.c sets for
each Cg name; the binders set the same numbers under their driver's names.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cgpy.runtime.chain.plan import (
    FBO_VERTICES,
    MVP,
    SCREEN_VERTICES,
    PassPlan,
    plan_chain,
    tex_coords,
)
from cgpy.runtime.chain.spec import ChainSpec

#: ortho(0, 1, 0, 1, -1, 1) as RetroArch keeps it: column-major data
MVP_COLUMN_MAJOR = np.array(MVP, dtype="f4").reshape(4, 4).T.copy().tobytes()
PREV_NAMES = ("PREV", "PREV1", "PREV2", "PREV3", "PREV4", "PREV5", "PREV6")


@dataclass
class Frame:
    """A texture a pass may read, with the sizes the driver reports for it."""

    texture: Any
    video: tuple[int, int]
    size: tuple[int, int]

    def coords(self) -> np.ndarray:
        x, y = tex_coords(self.video, self.size)
        return np.array([0, 0, x, 0, 0, y, x, y], dtype="f4")


@dataclass
class PassState:
    """What one pass is drawn with."""

    plan: PassPlan
    number: int  # RetroArch's program index: PASS1 is the output of number 1
    source: Frame
    original: Frame
    prev: list[Frame]
    outputs: list[Frame]
    aliases: tuple[str, ...]
    frame_count: int
    parameters: dict[str, float]
    luts: dict[str, Any]


def frames_by_cg_name(state: PassState) -> dict[str, Frame]:
    """The frames the Cg driver binds for a pass, by struct name, later names first (as the
    chain runner orders them: a handle the driver finds first is set last)."""
    out: dict[str, Frame] = {}
    for k in range(len(state.prev) - 1, -1, -1):
        out[PREV_NAMES[k]] = state.prev[k]
    for j in range(len(state.outputs) - 1, -1, -1):
        if j < len(state.aliases) and state.aliases[j]:
            out[state.aliases[j]] = state.outputs[j]
        out[f"PASSPREV{state.number - (j + 1)}"] = state.outputs[j]
        out[f"PASS{j + 1}"] = state.outputs[j]
    if state.number > 1:
        out[f"PASSPREV{state.number}"] = state.original
    out["ORIG"] = state.original
    return out


def _set(prog: Any, name: str, value: Any) -> bool:
    if name not in prog:
        return False
    if isinstance(value, bytes):
        prog[name].write(value)
    else:
        prog[name].value = value
    return True


def _quad(plan: PassPlan) -> np.ndarray:
    vertices = SCREEN_VERTICES if plan.to_screen else FBO_VERTICES
    return np.array([c for v in vertices for c in v], dtype="f4")


_LUT_COORDS = np.array([0, 0, 1, 0, 0, 1, 1, 1], dtype="f4")


class Binder:
    """One pass's program and how its driver binds it."""

    program: Any

    def bind(self, state: PassState, vbo: Callable[[np.ndarray], Any]) -> list[tuple]:
        raise NotImplementedError


def _glsl_prefix(cg: str) -> str:
    if cg == "ORIG":
        return "Orig"
    if cg.startswith("PASSPREV"):
        return "PassPrev" + cg[8:]
    if cg.startswith("PASS"):
        return "Pass" + cg[4:]
    if cg.startswith("PREV"):
        return "Prev" + cg[4:]
    return cg  # an alias


@dataclass
class GlslBinder(Binder):
    """A converted ``.glsl`` file, compiled and bound as RetroArch's GLSL driver does."""

    ctx: Any
    text: str
    aliases: tuple[str, ...] = ()
    program: Any = None

    def __post_init__(self) -> None:
        from cgpy.formats.retroarch.stages import glsl_stage

        self.program = self.ctx.program(
            vertex_shader=glsl_stage(self.text, "vertex", aliases=self.aliases),
            fragment_shader=glsl_stage(self.text, "fragment", aliases=self.aliases),
        )

    def bind(self, state: PassState, vbo: Callable[[np.ndarray], Any]) -> list[tuple]:
        prog, plan = self.program, state.plan
        _set(prog, "InputSize", plan.input_size)
        _set(prog, "TextureSize", plan.input_texture)
        _set(prog, "OutputSize", plan.output_size)
        _set(prog, "FrameCount", state.frame_count)
        _set(prog, "FrameDirection", 1)
        _set(prog, "MVPMatrix", MVP_COLUMN_MAJOR)
        for name, value in state.parameters.items():
            _set(prog, name, value)
        state.source.texture.use(0)
        _set(prog, "Texture", 0)
        unit = 1
        attrs: list[tuple] = []
        for name, tex in state.luts.items():
            if name in prog:
                tex.use(unit)
                prog[name].value = unit
                unit += 1
        done: set[str] = set()
        for cg, frame in frames_by_cg_name(state).items():
            prefix = _glsl_prefix(cg)
            if prefix in done:
                continue
            done.add(prefix)
            _set(prog, prefix + "InputSize", frame.video)
            _set(prog, prefix + "TextureSize", frame.size)
            if prefix + "Texture" in prog:
                frame.texture.use(unit)
                prog[prefix + "Texture"].value = unit
                unit += 1
            if prefix + "TexCoord" in prog:
                attrs.append((vbo(frame.coords()), "2f", prefix + "TexCoord"))
        for name, data, fmt in (
            ("VertexCoord", _quad(plan), "2f"),
            ("TexCoord", state.source.coords(), "2f"),
            ("Color", np.ones(16, dtype="f4"), "4f"),
            ("LUTTexCoord", _LUT_COORDS, "2f"),
        ):
            if name in prog:
                attrs.append((vbo(data), fmt, name))
        return attrs


_BLOCK = re.compile(r"layout\([^)]*\) uniform (?:UBO|Push)\n\{\n(.*?)\n\};", re.DOTALL)


def slang_for_gl(stage_text: str) -> str:
    """A slang stage as GL 4.5 takes it (see the module docstring)."""
    text = _BLOCK.sub(
        lambda m: "\n".join(
            "uniform " + line.strip() for line in m.group(1).splitlines() if line.strip()
        ),
        stage_text,
    )
    return text.replace("set = 0, ", "")


def _size4(size: tuple[int, int]) -> tuple[float, float, float, float]:
    return (float(size[0]), float(size[1]), 1.0 / size[0], 1.0 / size[1])


@dataclass
class SlangBinder(Binder):
    """A converted ``.slang`` file, split as RetroArch's slang preprocessor splits it, bound by
    the slang semantics."""

    ctx: Any
    text: str
    program: Any = None

    def __post_init__(self) -> None:
        from cgpy.formats.retroarch.stages import slang_stages

        stages = slang_stages(self.text)
        self.program = self.ctx.program(
            vertex_shader=slang_for_gl(stages["vertex"]),
            fragment_shader=slang_for_gl(stages["fragment"]),
        )

    def bind(self, state: PassState, vbo: Callable[[np.ndarray], Any]) -> list[tuple]:
        prog, plan = self.program, state.plan
        _set(prog, "MVP", MVP_COLUMN_MAJOR)
        _set(prog, "SourceSize", _size4(plan.input_texture))
        _set(prog, "OriginalSize", _size4(state.original.size))
        _set(prog, "OutputSize", _size4(plan.output_size))
        _set(prog, "FrameCount", state.frame_count)
        _set(prog, "FrameDirection", 1)
        for name, value in state.parameters.items():
            _set(prog, name, value)
        textures: dict[str, Frame] = {"Source": state.source, "Original": state.original}
        for n, frame in enumerate(state.prev, start=1):
            textures[f"OriginalHistory{n}"] = frame
        for j, frame in enumerate(state.outputs):
            textures[f"PassOutput{j}"] = frame
            if j < len(state.aliases) and state.aliases[j]:
                textures[state.aliases[j]] = frame
        unit = 0
        for name, frame in textures.items():
            _set(prog, f"{name}Size", _size4(frame.size))
            if name in prog:
                frame.texture.use(unit)
                prog[name].value = unit
                unit += 1
        for name, tex in state.luts.items():
            if name in prog:
                tex.use(unit)
                prog[name].value = unit
                unit += 1
        attrs = [(vbo(_quad(plan)), "2f", "Position")] if "Position" in prog else []
        if "TexCoord" in prog:
            attrs.append((vbo(state.source.coords()), "2f", "TexCoord"))
        return attrs


@dataclass
class ConvertedChain:
    """A converted chain made ready: the plan, the binders (one per draw, the stock pass's
    included), the LUT textures."""

    ctx: Any
    chain: ChainSpec
    binders: list[Binder]
    frame_size: tuple[int, int]
    viewport: tuple[int, int]
    texture_size: tuple[int, int] | None = None
    parameters: dict[str, float] = field(default_factory=dict)
    luts: dict[str, np.ndarray] = field(default_factory=dict)

    def render_frame(self, frame: np.ndarray, frame_count: int = 0) -> np.ndarray:
        """``frame`` (h, w, 4) uint8, bottom row first, through the chain; the viewport, bottom
        row first (what ``ChainRunner.render_frame`` returns)."""
        import moderngl

        from cgpy.runtime.chain.plan import CLEAR_COLOR, FBO_CLEAR_COLOR
        from cgpy.runtime.chain.surfaces import GpuSurfaces, embed

        ctx = self.ctx
        plans = plan_chain(self.chain, self.frame_size, self.viewport, self.texture_size)
        assert len(plans) == len(self.binders), "one binder per draw"
        surfaces = GpuSurfaces(ctx)
        buffers: list[Any] = []

        def vbo(data: np.ndarray) -> Any:
            b = ctx.buffer(np.ascontiguousarray(data, dtype="f4").tobytes())
            buffers.append(b)
            return b

        try:
            from cgpy.runtime.chain.plan import Sampling

            tex_size = plans[0].input_texture
            data = embed(np.ascontiguousarray(frame[::-1]), tex_size, (0, 0, 0, 0))
            orig = Frame(surfaces.texture(data, plans[0].input_sampling), self.frame_size,
                         tex_size)  # fmt: skip
            luts = {}
            for lut in self.chain.luts:
                pixels = self.luts[lut.name][::-1]  # top row first
                linear = True if lut.linear is None else lut.linear
                luts[lut.name] = surfaces.texture(
                    np.ascontiguousarray(pixels), Sampling(linear, lut.wrap_mode, lut.mipmap)
                )
            # gl2_init_textures_data: every PREV is texture 0, at the texture's size, which the
            # first frame does not reach (it goes into texture 1): zero
            empty = surfaces.texture(np.zeros((tex_size[1], tex_size[0], 4), np.uint8),
                                     plans[0].input_sampling)  # fmt: skip
            prev = [Frame(empty, tex_size, tex_size) for _ in PREV_NAMES]
            outputs: list[Frame] = []
            source = orig
            image = None
            for k, (plan, binder) in enumerate(zip(plans, self.binders, strict=True)):
                reader = plans[k + 1].input_sampling if k + 1 < len(plans) else plan.input_sampling
                mod = plan.spec.frame_count_mod if plan.spec is not None else 0
                number = plan.number if plan.index is not None else len(self.chain.passes) + 1
                state = PassState(
                    plan, number, source, orig, prev, outputs,
                    tuple(p.alias for p in self.chain.passes),
                    frame_count % mod if mod else frame_count, self.parameters, luts,
                )  # fmt: skip
                # the target first: making a texture binds it (set_wrap uses unit 0)
                if plan.to_screen:
                    color = ctx.texture(plan.output_size, 4)
                    fbo = ctx.framebuffer(color_attachments=[color])
                    size = plan.output_size
                else:
                    target = surfaces.target(plan, reader)
                    fbo, size = target.framebuffer, plan.output_size
                attrs = binder.bind(state, vbo)
                vao = ctx.vertex_array(binder.program, attrs)
                fbo.use()
                ctx.viewport = (0, 0, *size)
                ctx.disable(moderngl.CULL_FACE | moderngl.BLEND | moderngl.DEPTH_TEST)
                if not plan.to_screen:
                    ctx.enable_direct(0x8DB9)  # GL_FRAMEBUFFER_SRGB: encodes into sRGB FBOs
                fbo.clear(*(CLEAR_COLOR if plan.to_screen else FBO_CLEAR_COLOR), viewport=None)
                vao.render(moderngl.TRIANGLE_STRIP)
                ctx.disable_direct(0x8DB9)
                vao.release()
                if plan.to_screen:
                    w, h = size
                    raw = fbo.read(components=4, alignment=1)
                    image = np.frombuffer(raw, dtype=np.uint8).reshape(h, w, 4).copy()
                    fbo.release()
                    color.release()
                else:
                    if reader.mipmap and reader.linear:
                        target.texture.build_mipmaps()
                    source = Frame(target.texture, plan.output_size, target.size)
                    outputs.append(source)
            assert image is not None
            return image
        finally:
            for b in buffers:
                b.release()
            surfaces.release()
