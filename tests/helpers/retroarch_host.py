"""A small RetroArch-like host on moderngl, for comparing a converted chain with its Cg.

One chain runner (``draw_chain``) binds each pass through a ``Binder``: ``CgBinder`` binds the
names RetroArch's Cg driver looks up (``gfx/drivers_shader/shader_gl_cg.c``: ``IN.video_size``,
``modelViewProj``, ``ORIG.texture``, ``PASS1.texture``, POSITION/TEXCOORD0/COLOR inputs...)
on the program cgpy's own GLSL target writes, reading where each leaf went from cgpy's
reflection; ``RetroArchGlslBinder`` binds a converted ``.glsl`` file as RetroArch's GLSL driver
does (``shader_glsl.c``: ``MVPMatrix`` with transpose GL_FALSE, ``InputSize``, ``FrameCount``
as an int, ``Texture`` on unit 0, ``OrigTexture``, ``Pass1Texture``, ``PassPrev<n>Texture``,
``VertexCoord``/``TexCoord``/``Color`` attributes).  Everything else (the quad, the FBO sizes,
filtering, the frame) is the same for both, so two images that match say the names match.

The frame is uploaded into the bottom-left corner of a power-of-two texture (IN.texture_size),
passes draw the quad (0,0)-(1,1) with texcoords (0,0)-(video/texture) through
ortho(0, 1, 0, 1, -1, 1), each pass into an FBO of its scaled size (source, viewport or
absolute; no scale: the source size, the last pass the viewport).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

#: RetroArch's default ortho projection (math matrix, row by row)
ORTHO = np.array([[2, 0, 0, -1], [0, 2, 0, -1], [0, 0, -1, 0], [0, 0, 0, 1]], dtype="f4")


def next_pow2(n: int) -> int:
    p = 1
    while p < n:
        p *= 2
    return p


@dataclass
class Frame:
    """A texture a pass can read, with the sizes RetroArch reports for it."""

    texture: Any
    video: tuple[int, int]
    size: tuple[int, int]

    @property
    def coords(self) -> np.ndarray:
        x = self.video[0] / self.size[0]
        y = self.video[1] / self.size[1]
        return np.array([0, 0, x, 0, 0, y, x, y], dtype="f4")


@dataclass
class PassState:
    """What a pass is drawn with (both binders read this)."""

    index: int
    source: Frame
    original: Frame
    passes: list[Frame]
    output: tuple[int, int]
    frame_count: int
    parameters: dict[str, float]
    aliases: tuple[str, ...] = ()
    #: LUT textures by their preset names
    luts: dict[str, Any] = field(default_factory=dict)


class Binder:
    """Binds one pass's program; ``uniform``/``texture``/``attribute`` return whether the
    program has the name."""

    program: Any

    def bind(self, state: PassState, vbo: Callable[[np.ndarray], Any]) -> list[tuple]:
        raise NotImplementedError


def _set(prog: Any, name: str, value: Any) -> bool:
    try:
        member = prog[name]
    except KeyError:
        return False
    if isinstance(value, bytes):
        member.write(value)
    else:
        member.value = value
    return True


@dataclass
class CgBinder(Binder):
    """A pass compiled by cgpy (its own ``glsl`` target), bound by Cg names."""

    ctx: Any
    vertex: Any  # cgpy.CompiledProgram
    fragment: Any
    program: Any = None
    _units: dict[str, int] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.program = self.ctx.program(
            vertex_shader=self.vertex.glsl, fragment_shader=self.fragment.glsl
        )

    def _names(self) -> dict[str, list[tuple[str, Any]]]:
        out: dict[str, list[tuple[str, Any]]] = {}
        for compiled in (self.vertex, self.fragment):
            refl = compiled.reflection
            for leaf in compiled.parameters:
                slot = refl.slot(leaf)
                if slot is not None:
                    out.setdefault(leaf.cg_name, []).append((slot.glsl_name, leaf))
        return out

    def bind(self, state: PassState, vbo: Callable[[np.ndarray], Any]) -> list[tuple]:
        prog = self.program
        names = self._names()
        unit = [1]

        def uniform(cg: str, value: Any) -> None:
            for glsl, _ in names.get(cg, []):
                _set(prog, glsl, value)

        def texture(cg: str, frame: Frame) -> None:
            for glsl, _ in names.get(cg, []):
                if glsl in prog:
                    frame.texture.use(unit[0])
                    prog[glsl].value = unit[0]
                    unit[0] += 1

        def frame_uniforms(prefix: str, frame: Frame) -> None:
            uniform(f"{prefix}.video_size", frame.video)
            uniform(f"{prefix}.texture_size", frame.size)
            texture(f"{prefix}.texture", frame)

        uniform("IN.video_size", state.source.video)
        uniform("IN.texture_size", state.source.size)
        uniform("IN.output_size", state.output)
        uniform("IN.frame_count", float(state.frame_count))
        uniform("IN.frame_direction", 1.0)
        # cgpy's storage: a float4x4 is a mat4 whose columns are Cg's rows
        uniform("modelViewProj", ORTHO.tobytes())
        for name, value in state.parameters.items():
            uniform(name, value)
        frames = _frames(state)
        for prefix, frame in frames.items():
            frame_uniforms(prefix, frame)
        for name, tex in state.luts.items():
            texture(name, Frame(tex, (1, 1), (1, 1)))
        # the input on unit 0: the sampler on TEXUNIT0, else the first sampler left
        claimed = {f"{p}.texture" for p in frames} | set(state.luts)
        samplers = [
            (leaf, glsl)
            for cg, found in names.items()
            for glsl, leaf in found
            if str(leaf.type).startswith("sampler") and cg not in claimed
        ]
        main = next((g for leaf, g in samplers if leaf.semantic == "TEXUNIT0"), None)
        if main is None and samplers:
            main = samplers[0][1]
        state.source.texture.use(0)
        if main is not None and main in prog:
            prog[main].value = 0
        # attributes by semantic, then the frames' tex_coord by name
        quad = np.array([0, 0, 1, 0, 0, 1, 1, 1], dtype="f4")
        white = np.ones(16, dtype="f4")
        attrs: list[tuple] = []
        for compiled in (self.vertex,):
            for leaf in compiled.ir.inputs():
                slot = compiled.reflection.slot(leaf)
                if slot is None or slot.glsl_name not in prog:
                    continue
                data = None
                if leaf.semantic in ("POSITION",):
                    data, n = quad, 2
                elif leaf.semantic in ("TEXCOORD", "TEXCOORD0"):
                    data, n = state.source.coords, 2
                elif leaf.semantic in ("COLOR", "COLOR0"):
                    data, n = white, 4
                elif leaf.semantic == "TEXCOORD1":
                    data, n = np.array([0, 0, 1, 0, 0, 1, 1, 1], dtype="f4"), 2
                else:
                    prefix, _, member = leaf.cg_name.rpartition(".")
                    if member == "tex_coord" and prefix in frames:
                        data, n = frames[prefix].coords, 2
                if data is not None:
                    attrs.append((vbo(data), f"{n}f", slot.glsl_name))
        return attrs


def _frames(state: PassState) -> dict[str, Frame]:
    """The frames RetroArch's drivers bind for a pass, by their Cg struct names."""
    i = state.index + 1  # RetroArch's program index
    out = {"ORIG": state.original}
    # a still image: every history frame is the same frame
    out["PREV"] = state.original
    for n in range(1, 7):
        out[f"PREV{n}"] = state.original
    if i > 1:
        out[f"PASSPREV{i}"] = state.original
    for j, frame in enumerate(state.passes):
        out[f"PASS{j + 1}"] = frame
        out[f"PASSPREV{i - (j + 1)}"] = frame
        if j < len(state.aliases) and state.aliases[j]:
            out[state.aliases[j]] = frame
    return out


_GLSL_FRAME = {"ORIG": "Orig", "PREV": "Prev"}


def _glsl_prefix(cg: str) -> str:
    if cg in _GLSL_FRAME:
        return _GLSL_FRAME[cg]
    if cg.startswith("PREV"):
        return "Prev" + cg[4:]
    if cg.startswith("PASSPREV"):
        return "PassPrev" + cg[8:]
    if cg.startswith("PASS"):
        return "Pass" + cg[4:]
    return cg  # an alias


@dataclass
class RetroArchGlslBinder(Binder):
    """A converted ``.glsl`` file, compiled and bound as RetroArch's GLSL driver does."""

    ctx: Any
    text: str
    aliases: tuple[str, ...] = ()
    luts: dict[str, Any] = field(default_factory=dict)
    program: Any = None

    def __post_init__(self) -> None:
        from cgpy.formats.retroarch.stages import glsl_stage

        self.program = self.ctx.program(
            vertex_shader=glsl_stage(self.text, "vertex", aliases=self.aliases),
            fragment_shader=glsl_stage(self.text, "fragment", aliases=self.aliases),
        )

    def bind(self, state: PassState, vbo: Callable[[np.ndarray], Any]) -> list[tuple]:
        prog = self.program
        _set(prog, "InputSize", state.source.video)
        _set(prog, "TextureSize", state.source.size)
        _set(prog, "OutputSize", state.output)
        _set(prog, "FrameCount", state.frame_count)
        _set(prog, "FrameDirection", 1)
        # glUniformMatrix4fv(..., GL_FALSE, data): RetroArch's data is column-major
        _set(prog, "MVPMatrix", ORTHO.T.copy().tobytes())
        for name, value in state.parameters.items():
            _set(prog, name, value)
        state.source.texture.use(0)
        if "Texture" in prog:
            prog["Texture"].value = 0
        unit = 1
        attrs: list[tuple] = []
        for cg, frame in _frames(state).items():
            prefix = _glsl_prefix(cg)
            _set(prog, prefix + "InputSize", frame.video)
            _set(prog, prefix + "TextureSize", frame.size)
            if prefix + "Texture" in prog:
                frame.texture.use(unit)
                prog[prefix + "Texture"].value = unit
                unit += 1
            if prefix + "TexCoord" in prog:
                attrs.append((vbo(frame.coords), "2f", prefix + "TexCoord"))
        for name, tex in state.luts.items():
            if name in prog:
                tex.use(unit)
                prog[name].value = unit
                unit += 1
        quad = np.array([0, 0, 1, 0, 0, 1, 1, 1], dtype="f4")
        for name, data, fmt in (
            ("VertexCoord", quad, "2f"),
            ("TexCoord", state.source.coords, "2f"),
            ("Color", np.ones(16, dtype="f4"), "4f"),
            ("LUTTexCoord", quad, "2f"),
        ):
            if name in prog:
                attrs.append((vbo(data), fmt, name))
        return attrs


_BLOCK = re.compile(r"layout\([^)]*\) uniform (?:UBO|Push)\n\{\n(.*?)\n\};", re.DOTALL)


def slang_for_gl(stage_text: str) -> str:
    """A slang stage as GL 4.5 takes it, standing in for SPIRV-Cross in RetroArch's GL core
    driver: the UBO and push-constant members become plain uniforms (the blocks are
    anonymous, so the code reads them by the same names) and ``set = 0`` goes."""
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
    """A converted ``.slang`` file, split as RetroArch's slang preprocessor splits it and bound
    by the slang spec's semantics (textures exactly their size: TexCoord is (0,0)-(1,1))."""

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
        prog = self.program
        _set(prog, "MVP", ORTHO.T.copy().tobytes())
        _set(prog, "SourceSize", _size4(state.source.size))
        _set(prog, "OriginalSize", _size4(state.original.size))
        _set(prog, "OutputSize", _size4(state.output))
        _set(prog, "FrameCount", state.frame_count)
        _set(prog, "FrameDirection", 1)
        for name, value in state.parameters.items():
            _set(prog, name, value)
        textures: dict[str, Frame] = {"Source": state.source, "Original": state.original}
        for n in range(1, 8):
            textures[f"OriginalHistory{n}"] = state.original  # a still image
        for j, frame in enumerate(state.passes):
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
        quad = np.array([0, 0, 1, 0, 0, 1, 1, 1], dtype="f4")
        return [(vbo(quad), "2f", name) for name in ("Position", "TexCoord") if name in prog]


@dataclass
class PassSetup:
    """How a pass's output is sized and sampled."""

    scale_type: str | None = None  # source, viewport, absolute; None: no scale
    scale: float = 1.0
    filter_linear: bool | None = None
    float_framebuffer: bool = False


def _size(setup: PassSetup, source: tuple[int, int], viewport: tuple[int, int], last: bool):
    if setup.scale_type is None:
        return viewport if last else source
    if setup.scale_type == "viewport":
        return (round(viewport[0] * setup.scale), round(viewport[1] * setup.scale))
    if setup.scale_type == "absolute":
        return (int(setup.scale), int(setup.scale))
    return (round(source[0] * setup.scale), round(source[1] * setup.scale))


def draw_chain(
    ctx: Any,
    binders: list[Binder],
    setups: list[PassSetup],
    image: np.ndarray,
    viewport: tuple[int, int],
    frame_count: int = 7,
    parameters: dict[str, float] | None = None,
    aliases: tuple[str, ...] = (),
    luts: dict[str, np.ndarray] | None = None,
) -> np.ndarray:
    """Draw ``image`` (h × w × 4 uint8) through the passes; the last pass's pixels (rows from
    the bottom, as GL reads them), h × w × 4 uint8."""
    import moderngl

    h, w = image.shape[:2]
    tex_size = (next_pow2(w), next_pow2(h))
    src = ctx.texture(tex_size, 4)
    src.write(image.tobytes(), viewport=(0, 0, w, h))
    original = Frame(src, (w, h), tex_size)
    buffers: list[Any] = []

    def vbo(data: np.ndarray) -> Any:
        b = ctx.buffer(data.astype("f4").tobytes())
        buffers.append(b)
        return b

    lut_textures = {}
    for name, pixels in (luts or {}).items():
        lut = ctx.texture((pixels.shape[1], pixels.shape[0]), 4, pixels.tobytes())
        lut.filter = (moderngl.LINEAR, moderngl.LINEAR)
        lut.repeat_x = lut.repeat_y = False
        lut_textures[name] = lut
    source = original
    passes: list[Frame] = []
    result = None
    for i, (binder, setup) in enumerate(zip(binders, setups, strict=True)):
        last = i == len(binders) - 1
        out = _size(setup, source.video, viewport, last)
        linear = bool(setup.filter_linear)
        source.texture.filter = (
            (moderngl.LINEAR, moderngl.LINEAR) if linear else (moderngl.NEAREST, moderngl.NEAREST)
        )
        source.texture.repeat_x = source.texture.repeat_y = False
        dtype = "f4" if setup.float_framebuffer and not last else "f1"
        target = ctx.texture(out, 4, dtype=dtype)
        fbo = ctx.framebuffer(color_attachments=[target])
        state = PassState(
            i,
            source,
            original,
            list(passes),
            out,
            frame_count,
            parameters or {},
            aliases,
            lut_textures,
        )
        attrs = binder.bind(state, vbo)
        vao = ctx.vertex_array(binder.program, [(b, fmt, name) for b, fmt, name in attrs])
        fbo.use()
        ctx.viewport = (0, 0, *out)
        fbo.clear(0, 0, 0, 0)
        vao.render(moderngl.TRIANGLE_STRIP)
        if last:
            result = np.frombuffer(fbo.read(components=4), dtype="u1").reshape(out[1], out[0], 4)
        frame = Frame(target, out, out)
        passes.append(frame)
        source = frame
        vao.release()
        fbo.release()
    for b in buffers:
        b.release()
    for tex in [src, *lut_textures.values(), *(f.texture for f in passes)]:
        tex.release()
    assert result is not None
    return result.copy()
