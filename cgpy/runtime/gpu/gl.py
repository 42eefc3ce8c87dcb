"""The GPU runner: a vertex/fragment pair of cgpy's GLSL drawn with moderngl, offscreen.

It plays the part of the lab's C host after the Cg runtime has done its work: one linked
program, the mesh's attributes routed to generic attribute locations by NVIDIA's aliasing
(``cgpy.ir.binding``), the uniforms ``cgpy.runtime.host.params`` decided, textures on their units, a
framebuffer the size of the image with a depth buffer (test LESS), no culling, no blending, the
viewport the whole image.  ``render`` returns (h, w, 4) uint8 RGBA, bottom row first.

GLSL that fails to compile or link is cgpy's own output, so the error says it is a cgpy bug and
points at the Cg line the failing GLSL line came from where the GLSL says so (``#line``).
"""

from __future__ import annotations

import math
import os
import re
import sys
import time
from array import array
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

from cgpy.backends.glsl.targets import feeding_geometry, get_target, window_flipped
from cgpy.core.dataclass import dataclass
from cgpy.core.diagnostics import CgError, Diagnostic, Severity, error
from cgpy.core.source import Span
from cgpy.ir.types import SamplerKind, ScalarKind
from cgpy.runtime.assets.images import Pixels
from cgpy.runtime.assets.mesh_cache import load_packed_mesh
from cgpy.runtime.assets.meshes import Mesh
from cgpy.runtime.gpu import glstate
from cgpy.runtime.gpu.texture1d import Texture1D, clamp_cube_map
from cgpy.runtime.host.effect_renderer import EffectRenderer
from cgpy.runtime.host.params import (
    Bindings,
    BoundUniform,
    HostProgram,
    TextureSpec,
    base_kind,
    missing_varyings,
)
from cgpy.runtime.host.primitives import MODES, patch_indices, primitive_indices, stages_problem
from cgpy.runtime.host.render_state import RenderState
from cgpy.runtime.host.renderer import (
    RenderResult,
    SceneRenderer,
    missing_attribute,
    parse_routing,
)

if TYPE_CHECKING:  # a scene's run needs no effect module (~4 ms CPU to import), nor NumPy
    import numpy as np

    from cgpy.runtime.host.effect import EffectPass, EffectPlan

INSTALL_HINT = (
    "cgpy draws offscreen through EGL: install Mesa's EGL and OpenGL drivers "
    "(Debian/Ubuntu: apt install libegl1 libegl-mesa0 libgl1-mesa-dri; they run on the CPU "
    "with llvmpipe when there is no GPU) or your GPU vendor's driver"
)


_shared_context: Any = None
TEXTURE_CUBE_MAP_SEAMLESS = 0x884F


def create_context() -> Any:
    """The process's headless OpenGL 3.3+ core context (EGL), made once and shared, or a
    CgError saying why there is none.  One context per process: releasing one of several
    standalone contexts leaves none current, and the others then fail."""
    global _shared_context
    if _shared_context is None:
        _shared_context = _new_context()
    return _shared_context


#: EGL's and GL's libraries by their Linux sonames (libglvnd's, Mesa's and NVIDIA's all use
#: these), tried first: without them glcontext finds both with ``ctypes.util.find_library``,
#: which runs ``ldconfig -p`` in a subprocess for each (~5 ms CPU, ~20 ms wall on the 2-core VM)
_SONAMES = {"libegl": "libEGL.so.1", "libgl": "libGL.so.1"}


def _new_context() -> Any:
    try:
        import moderngl
    except ImportError as e:
        raise error(
            "E3010",
            f"no OpenGL: the moderngl package is missing ({e})",
            None,
            "pip install moderngl",
        ) from None
    backend = os.environ.get("CGPY_GL_BACKEND", "egl")
    reasons = []
    if backend == "egl" and sys.platform.startswith("linux"):
        try:
            # moderngl's stub types each **settings value as a dict; these are strings
            return moderngl.create_standalone_context(require=330, backend=backend, **_SONAMES)  # type: ignore[arg-type]
        except Exception:  # not these names: glcontext's own search below says why
            pass
    try:
        # moderngl's stub types each **settings value as a dict; backend is a string
        return moderngl.create_standalone_context(require=330, backend=backend)  # type: ignore[arg-type]
    except Exception as e:  # moderngl/glcontext raise plain Exceptions
        reasons.append(f"{backend}: {str(e).strip().splitlines()[0] if str(e).strip() else e}")
    if os.environ.get("DISPLAY"):
        try:
            return moderngl.create_standalone_context(require=330)
        except Exception as e:
            reasons.append(f"x11: {str(e).strip().splitlines()[0] if str(e).strip() else e}")
    raise error(
        "E3010",
        "cannot create an OpenGL 3.3 context (" + "; ".join(reasons) + ")",
        None,
        INSTALL_HINT,
    )


#: one message of a GLSL compiler's log: (source string, line, severity, text) from each driver
#: measured (issue 14): Mesa ``0:7(12): error: `x' undeclared``, NVIDIA ``0(7) : error C1503:
#: undefined variable "x"``, and the ``ERROR: 0:7: ...`` form of AMD's and Intel's Windows
#: drivers (and glslang) for good measure
_LOG_FORMATS = (
    re.compile(r"^(?P<src>\d+):(?P<line>\d+)\(\d+\): (?P<sev>error|warning): (?P<msg>.*)$"),
    re.compile(
        r"^(?P<src>\d+)\((?P<line>\d+)\) : (?P<sev>error|warning) (?P<code>C\d+): (?P<msg>.*)$"
    ),
    re.compile(r"^(?P<sev>ERROR|WARNING): (?P<src>\d+):(?P<line>\d+): (?P<msg>.*)$"),
)


def parse_log_line(raw: str) -> tuple[int, str, str] | None:
    """(line, "error"/"warning", message) of one compiler log line in any known driver's
    format; NVIDIA's message keeps its code (``C1503: ...``).  None for other lines."""
    for fmt in _LOG_FORMATS:
        m = fmt.match(raw.strip())
        if m:
            code = m.groupdict().get("code")
            msg = f"{code}: {m.group('msg')}" if code else m.group("msg")
            return int(m.group("line")), m.group("sev").lower(), msg
    return None
_LINE_DIRECTIVE = re.compile(r"^\s*#\s*line\s+(\d+)(?:\s+(\d+))?")


def _logical_lines(glsl: str) -> tuple[list[int], bool]:
    """The line number the GLSL compiler reports for each physical line (``#line N`` makes the
    next line N), and whether there was any ``#line`` at all (then numbers are Cg lines)."""
    numbers = []
    current = 1
    seen = False
    for text in glsl.splitlines():
        numbers.append(current)
        m = _LINE_DIRECTIVE.match(text)
        if m:
            current = int(m.group(1))
            seen = True
        else:
            current += 1
    return numbers, seen


def _glsl_failure(program: HostProgram | None, log: str, what: str) -> CgError:
    """A CgError for GLSL that the driver rejected: a cgpy bug, with the driver's messages and
    the lines (Cg lines where the GLSL carries ``#line``), whichever driver's log format."""

    diags = []
    head = (
        f"internal error: the GLSL cgpy generated for {program.label if program else 'the pair'} "
        f"does not {what}; this is a bug in cgpy, please report it with the .cg files"
    )
    notes: list[str] = []
    span = None
    glsl_lines = program.glsl.splitlines() if program else []
    logical, mapped = _logical_lines(program.glsl) if program else ([], False)
    for raw in log.splitlines():
        parsed = parse_log_line(raw)
        if parsed is None:
            if raw.strip() and not set(raw.strip()) <= {"="}:
                notes.append(raw.strip())
            continue
        line, severity, message = parsed
        physical = [k for k, n in enumerate(logical) if n == line]
        where = f"Cg line {line}" if mapped else f"GLSL line {line}"
        notes.append(f"{where}: {severity}: {message}")
        if physical:
            notes.append(f"    GLSL: {glsl_lines[physical[0]].strip()}")
        if span is None and program is not None and mapped:
            span = Span(program.label, line, 1)
    diags.append(Diagnostic(Severity.ERROR, "E3040", head, span, tuple(notes)))
    return CgError(diags)


def _split_log(log: str) -> dict[str, str]:
    """moderngl's message is 'GLSL Compiler failed\\n\\nvertex_shader\\n===...\\n<log>'."""
    parts: dict[str, str] = {}
    current = None
    for line in log.splitlines():
        if line.strip() in (
            "vertex_shader", "fragment_shader", "geometry_shader", "tess_control_shader",
            "tess_evaluation_shader",
        ):  # fmt: skip
            current = line.strip()
            parts[current] = ""
        elif current is not None:
            parts[current] += line + "\n"
    return parts


def upload_texture(
    ctx: Any, spec: TextureSpec, kind: SamplerKind = SamplerKind.S2D, name: str = ""
) -> Any:
    """``spec``'s file(s) as a moderngl texture for a sampler of ``kind`` (named ``name`` in
    messages): RGBA8, filtered as ``spec.filter`` says (``linear``: bilinear, no mipmaps;
    ``nearest``; ``mipmap``: trilinear over built mipmaps), wrapped as ``spec.wrap`` says.
    1D textures are GL_TEXTURE_1D objects (``Texture1D``: moderngl makes none); RECT textures
    are 2D textures that the GLSL addresses with ``texCoord / textureSize`` (the GLSL backend
    writes it), clamped and never mipmapped; cube maps are clamped to each face's edge, not
    seamless (``GLRunner.draw``)."""
    from cgpy.runtime.assets.textures import load_for_sampler

    data = load_for_sampler(spec.paths, kind, name or "sampler")
    if data.kind == "1D":
        return Texture1D(data.texels.reshape(-1, 4), spec.filter, spec.wrap == "clamp")
    w, h, d = data.size
    if data.kind == "CUBE":
        tex = ctx.texture_cube((w, h), 4, data.texels.tobytes(), alignment=1)
        clamp_cube_map(tex)
    elif data.kind == "3D":
        tex = ctx.texture3d((w, h, d), 4, data.texels.tobytes(), alignment=1)
    else:
        tex = ctx.texture((w, h), 4, data.texels.tobytes(), alignment=1)
    clamp = data.kind in ("CUBE", "RECT") or spec.wrap == "clamp"
    mipmap = spec.filter == "mipmap" and data.kind != "RECT"
    filt = "linear" if spec.filter == "mipmap" and not mipmap else spec.filter
    _set_sampling(tex, filt, clamp)
    return tex


def _set_sampling(tex: Any, filt: str, clamp: bool) -> None:
    import moderngl

    tex.repeat_x = tex.repeat_y = not clamp
    if hasattr(tex, "repeat_z"):
        tex.repeat_z = not clamp
    if filt == "nearest":
        tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    elif filt == "mipmap":
        tex.build_mipmaps()
        tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
    else:
        tex.filter = (moderngl.LINEAR, moderngl.LINEAR)


#: GL wrap modes by RetroArch's names (gl_wrap_type_to_enum)
_GL_WRAP = {"clamp_to_border": 0x812D, "clamp_to_edge": 0x812F, "repeat": 0x2901,
            "mirrored_repeat": 0x8370}  # fmt: skip
_TEXTURE_2D, _WRAP_S, _WRAP_T = 0x0DE1, 0x2802, 0x2803


def set_wrap(tex: Any, mode: str) -> None:
    """Set a 2D moderngl texture's wrap mode to one of GL's four (moderngl itself sets only
    REPEAT and CLAMP_TO_EDGE); the border colour stays GL's default (0, 0, 0, 0).  The texture
    is left bound on unit 0."""
    from cgpy.runtime.gpu.texture1d import _library

    gl = _library()
    tex.use(location=0)
    gl.glTexParameteri(_TEXTURE_2D, _WRAP_S, _GL_WRAP[mode])
    gl.glTexParameteri(_TEXTURE_2D, _WRAP_T, _GL_WRAP[mode])


def read_depth(fbo: Any, size: tuple[int, int]) -> np.ndarray:
    """The framebuffer's depth attachment as (h, w) float64 window z, bottom row first."""
    import numpy as np

    w, h = size
    raw = fbo.read(attachment=-1, components=1, dtype="f4", alignment=1)
    return np.frombuffer(raw, dtype=np.float32).reshape(h, w).astype(np.float64)


@dataclass
class _Attribute:
    name: str
    location: int


@dataclass
class _Slot:
    """A uniform leaf's place in a linked program: its GLSL name, the moderngl uniform (None
    where the GLSL compiler dropped it), the type it is written as and how many values."""

    var: Any
    name: str
    uniform: Any
    integer: bool  # written as int32 (int and bool kinds), else float32
    want: int


class GLTarget:
    """An offscreen RGBA8 framebuffer with a 24-bit depth buffer, and an 8-bit stencil buffer
    beside it when ``stencil`` is asked for (then a DEPTH24_STENCIL8 renderbuffer)."""

    def __init__(self, ctx: Any, size: tuple[int, int], *, stencil: bool = False) -> None:
        self.ctx = ctx
        self.size = (int(size[0]), int(size[1]))
        w, h = self.size
        self.stencil = stencil
        self._color = ctx.renderbuffer((w, h), 4)
        self._depth = ctx.depth_renderbuffer((w, h))
        self.fbo = ctx.framebuffer(color_attachments=[self._color], depth_attachment=self._depth)
        self._depth_stencil = (
            glstate.attach_depth_stencil(self.fbo.glo, self.size) if stencil else 0
        )

    def clear(self, clear: Sequence[float]) -> None:
        """Colour ``clear`` (alpha 1), depth 1, stencil 0."""
        r, g, b = (float(c) for c in clear[:3])
        self.fbo.clear(r, g, b, 1.0, depth=1.0)
        if self.stencil:
            self.fbo.use()
            glstate.clear_stencil(0)

    def read_pixels(self) -> Pixels:
        """The colour attachment: RGBA8, bottom row first, as bytes."""
        w, h = self.size
        return Pixels(w, h, self.fbo.read(components=4, alignment=1))

    def read(self) -> np.ndarray:
        """The colour attachment as an (h, w, 4) uint8 array, bottom row first."""
        return self.read_pixels().to_array()

    def release(self) -> None:
        if self._depth_stencil:
            glstate.delete_renderbuffer(self._depth_stencil)
            self._depth_stencil = 0
        for obj in (self.fbo, self._color, self._depth):
            obj.release()


class GLRunner:
    """One linked vertex/fragment pair, a mesh, and an offscreen framebuffer."""

    def __init__(
        self,
        vertex: HostProgram,
        fragment: HostProgram,
        size: tuple[int, int],
        ctx: Any = None,
        *,
        state: RenderState | None = None,
        target: GLTarget | None = None,
        flip_y: bool = False,
    ) -> None:
        """``flip_y``: the vertex program's position turned over in y after it, as Mesa draws
        into a window (``targets.window_flipped``; RetroArch's last pass)."""
        import moderngl

        self.ctx = ctx if ctx is not None else create_context()
        self.state = state if state is not None else RenderState()
        #: the state is GL's as the runner resets it: nothing to set before the draw or to
        #: undo after it
        self._plain_state = self.state == RenderState()
        self.geometry = vertex.geometry
        self.tess = (vertex.tess_control, vertex.tess_eval)
        between = vertex.between()
        stages_problem(vertex)
        if between:
            # the vertex program's varyings named for the next program to read
            vertex.gpu(feeding_geometry(get_target(None)))  # type: ignore[arg-type]
            for p in between:
                p.gpu()
        elif flip_y:
            vertex.gpu(window_flipped(get_target(None)))  # type: ignore[arg-type]
        else:
            vertex.gpu()
        fragment.gpu()
        self.vertex = vertex
        self.fragment = fragment
        self.between = between
        prims = self.geometry.compiled.ir.primitives if self.geometry is not None else None
        self.primitive = prims.input if prims is not None else "TRIANGLE"
        self._mode = getattr(moderngl, MODES[self.primitive][0])
        tc = vertex.tess_control
        #: control points per patch where tessellation programs run (else 0)
        self.patch = tc.compiled.ir.primitives.vertices if tc is not None else 0
        self.size = (int(size[0]), int(size[1]))
        self._textures: dict[tuple[TextureSpec, SamplerKind], Any] = {}
        self._black: Any = None
        self._vao: Any = None
        self._buffers: list[Any] = []
        self.warnings: list[Diagnostic] = []
        #: each uniform leaf's place (``_uniform_slot``), the bytes each uniform was last given
        #: and the read-only array they came from, if any (``_write``): a frame writes only
        #: what changed
        self._slots: dict[tuple[int, int], _Slot] = {}
        self._written: dict[str, bytes] = {}
        self._sources: dict[str, Any] = {}
        chain = [vertex, *between, fragment]
        unmatched = [
            e for a, b in zip(chain, chain[1:], strict=False) for e in missing_varyings(a, b)
        ]
        if unmatched:
            raise CgError([d for e in unmatched for d in e.diagnostics])
        try:
            self.program = self.ctx.program(
                vertex_shader=vertex.glsl,
                fragment_shader=_with_state(fragment, self.state),
                geometry_shader=self.geometry.glsl if self.geometry is not None else None,
                tess_control_shader=self.tess[0].glsl if self.tess[0] is not None else None,
                tess_evaluation_shader=self.tess[1].glsl if self.tess[1] is not None else None,
            )
        except moderngl.Error as e:
            log = str(e)
            parts = _split_log(log)
            if "vertex_shader" in parts:
                raise _glsl_failure(vertex, parts["vertex_shader"], "compile") from None
            for key, prog in (
                ("geometry_shader", self.geometry),
                ("tess_control_shader", self.tess[0]),
                ("tess_evaluation_shader", self.tess[1]),
            ):
                if key in parts and prog is not None:
                    raise _glsl_failure(prog, parts[key], "compile") from None
            if "fragment_shader" in parts:
                raise _glsl_failure(fragment, parts["fragment_shader"], "compile") from None
            raise _glsl_failure(None, log, "link") from None
        # where the GLSL has no layout(location) (GLSL 1.20), the reflection says where each
        # attribute belongs; the driver's own numbering is only where moderngl binds it
        intended: dict[str, int] = {}
        if vertex.reflection is not None:
            for v in vertex.inputs():
                slot = vertex.reflection.slot(v)
                if slot is not None and slot.location is not None:
                    intended.setdefault(slot.glsl_name, slot.location)
        self.attributes = [
            _Attribute(name, intended.get(name, self.program[name].location))
            for name in self.program
            if isinstance(self.program[name], moderngl.Attribute)
        ]
        self._own_target = target is None
        self.target = (
            target
            if target is not None
            else GLTarget(self.ctx, self.size, stencil=self.state.stencil_test)
        )
        self.fbo = self.target.fbo

    # ------------------------------------------------------------------ mesh

    def set_mesh(self, mesh: Mesh, routing: Mapping[int, str] | None = None) -> list[Diagnostic]:
        """Upload ``mesh``; ``routing`` maps attribute locations to mesh attribute names
        (``parse_routing``).  Returns warnings for attributes the mesh cannot supply."""
        route = dict(routing) if routing is not None else parse_routing({})
        for b in self._buffers:
            b.release()
        self._buffers = []
        if self._vao is not None:
            self._vao.release()
        warnings: list[Diagnostic] = []
        content = []
        for attr in self.attributes:
            source = route.get(attr.location)
            packed = mesh.attribute_bytes(source) if source else None
            if packed is not None:
                data, components = packed
                buf = self.ctx.buffer(data)
                content.append((buf, f"{components}f", attr.name))
            else:
                value, warning = missing_attribute(
                    attr.location, attr.name, self.vertex.label, mesh.name, source
                )
                buf = self.ctx.buffer(array("f", value).tobytes())
                content.append((buf, "4f/i", attr.name))
                warnings.append(warning)
            self._buffers.append(buf)
        if self.patch or self.primitive != "TRIANGLE":
            import numpy as np

            order = (
                patch_indices(mesh.indices, self.patch)
                if self.patch
                else primitive_indices(mesh.indices, self.primitive)
            )
            indices = np.ascontiguousarray(order, dtype=np.uint32).tobytes()
        else:  # the mesh's triangles as they are
            indices = mesh.index_bytes()
        index = self.ctx.buffer(indices)
        self._buffers.append(index)
        self._vao = self.ctx.vertex_array(
            self.program, content, index_buffer=index, index_element_size=4
        )
        self._vertex_count = len(indices) // 4
        self.warnings.extend(warnings)
        return warnings

    # ------------------------------------------------------------------ parameters

    def _texture(self, spec: TextureSpec, kind: SamplerKind, name: str) -> Any:
        key = (spec, kind)
        tex = self._textures.get(key)
        if tex is None:
            tex = self._textures[key] = upload_texture(self.ctx, spec, kind, name)
        return tex

    def _black_texture(self) -> Any:
        if self._black is None:
            self._black = self.ctx.texture((1, 1), 4, bytes([0, 0, 0, 255]))
        return self._black

    def _uniform_slot(self, index: int, var: Any) -> _Slot:
        """Where a program's uniform leaf goes in the linked program, worked out once: the
        moderngl lookups (``name in program`` walks every member) are not made per frame."""
        key = (index, id(var))
        slot = self._slots.get(key)
        if slot is None or slot.var is not var:
            programs = (self.vertex, self.fragment, *self.between)
            name = programs[index].glsl_name(var)
            uni = self.program[name] if name in self.program else None
            integer = base_kind(var.type) in (ScalarKind.INT, ScalarKind.BOOL)
            want = uni.array_length * uni.dimension if uni is not None else 0
            slot = self._slots[key] = _Slot(var, name, uni, integer, want)
        return slot

    def _write(self, slot: _Slot, raw: bytes, source: Any = None) -> None:
        """Write a uniform's bytes unless the program holds them already (a uniform keeps its
        value in the program object, which only this runner writes); ``source``: the read-only
        array they were made from, which the same array next time need not be made into
        bytes again."""
        if self._written.get(slot.name) != raw:
            slot.uniform.write(raw)
            self._written[slot.name] = raw
        self._sources[slot.name] = source

    def apply(self, bindings: Bindings) -> None:
        """Write every bound uniform whose value changed and put every sampler's texture on a
        unit."""
        written: dict[str, tuple[BoundUniform, str]] = {}
        programs = (self.vertex, self.fragment, *self.between)
        for b in bindings.uniforms:
            slot = self._uniform_slot(b.program, b.var)
            name = slot.name
            if name in written:
                prev, prev_label = written[name]
                if prev.given is not None and prev.given is b.given:
                    continue
                if not _same_values(prev.values, b.values):
                    label = programs[b.program].label
                    raise error(
                        "E3031",
                        f"uniform '{b.var.cg_name}' has different values in {prev_label} and "
                        f"{label}; cgpy's GLSL links both stages into one program, where "
                        "same-named uniforms are one",
                    )
                continue
            written[name] = (b, programs[b.program].label)
            if slot.uniform is None:
                continue  # optimised away by the GLSL compiler
            given = b.given
            if given is not None and self._sources.get(name) is given:
                continue  # the same read-only array as the program's bytes were made from
            flags = getattr(given, "flags", None)  # an array's: read-only ones are kept
            frozen = flags is not None and not flags.writeable
            self._write(slot, _pack(b.values[: slot.want], slot.integer), given if frozen else None)
        # every texture is made before any is put on a unit: making one binds it (moderngl
        # binds a new texture to a unit of its own; a 1D texture binds unit 0's 1D target)
        placed: list[tuple[_Slot, list[Any]]] = []
        for s in bindings.samplers:
            slot = self._uniform_slot(s.program, s.var)
            if slot.uniform is None:
                continue
            specs = s.elements if s.elements is not None else [s.texture]
            made = [
                self._texture(spec, s.kind, s.var.cg_name) if spec else self._black_texture()
                for spec in specs
            ] if s.image is None else [s.image]
            placed.append((slot, made))
        unit = 0
        for slot, made in placed:
            units = list(range(unit, unit + len(made)))
            for u, tex in zip(units, made, strict=True):
                tex.use(location=u)
            unit += len(made)
            uni = slot.uniform
            self._write(slot, array("i", units[: max(1, uni.array_length)]).tobytes())

    # ------------------------------------------------------------------ drawing

    def render(self, bindings: Bindings, clear: Sequence[float] = (0.0, 0.0, 0.3)) -> np.ndarray:
        """Draw the mesh once; (h, w, 4) uint8 RGBA, bottom row first."""
        return self.render_pixels(bindings, clear).to_array()

    def render_pixels(
        self, bindings: Bindings, clear: Sequence[float] = (0.0, 0.0, 0.3)
    ) -> Pixels:
        """Draw the mesh once; the read-back as ``Pixels`` (no NumPy)."""
        self.draw(bindings, clear)
        return self.target.read_pixels()

    def render_result(
        self, bindings: Bindings, clear: Sequence[float] = (0.0, 0.0, 0.3)
    ) -> RenderResult:
        """Draw the mesh once and read back colour and depth.  Coverage is where the depth
        buffer (cleared to 1, test LESS) was written."""
        t0 = time.perf_counter()
        image = self.render(bindings, clear)
        depth = read_depth(self.fbo, self.size)
        return RenderResult(image=image, coverage=depth < 1.0, depth=depth, backend="gpu",
                            seconds=time.perf_counter() - t0)  # fmt: skip

    def draw(
        self,
        bindings: Bindings,
        clear: Sequence[float] = (0.0, 0.0, 0.3),
        target: tuple[Any, tuple[int, int]] | None = None,
        *,
        clear_first: bool = True,
    ) -> None:
        """Draw the mesh once under the runner's render state, without reading it back:
        into the runner's ``GLTarget``, or into ``target``, another framebuffer and the
        viewport (from its corner) to draw into (a RetroArch chain's pass: a texture larger
        than the image it holds), cleared whole to ``clear`` (RGB, or RGBA; alpha 1 unless
        given); ``clear_first=False`` draws over what earlier passes left."""

        if self._vao is None:
            raise RuntimeError("set_mesh() first")
        self.apply(bindings)
        fbo, (w, h) = target if target is not None else (self.fbo, self.size)
        # moderngl turns seamless cube-map filtering on; GL's default (and the Cg runtime's
        # context, and the NumPy backend) filter each face alone, clamped to its edge
        self.ctx.disable_direct(TEXTURE_CUBE_MAP_SEAMLESS)
        if clear_first:
            glstate.reset()  # a clear obeys the masks
            if target is None:
                self.target.clear(clear)
            else:
                r, g, b = (float(c) for c in clear[:3])
                a = float(clear[3]) if len(clear) > 3 else 1.0
                fbo.clear(r, g, b, a, depth=1.0, viewport=None)
        elif self._plain_state:
            glstate.reset()  # what other code left set; below, nothing changes it
        fbo.use()
        self.ctx.viewport = (0, 0, w, h)
        if self._plain_state:
            self._render()
            return
        glstate.apply(self.state)
        try:
            self._render()
        finally:
            glstate.reset()

    def _render(self) -> None:
        import moderngl

        if self.patch:
            self.ctx.patch_vertices = self.patch
            self._vao.render(moderngl.PATCHES, vertices=self._vertex_count)
        else:
            self._vao.render(self._mode, vertices=self._vertex_count)

    def release(self) -> None:
        for obj in [
            *self._buffers,
            *self._textures.values(),
            self._black,
            self._vao,
            self.program,
        ]:
            if obj is not None:
                obj.release()
        if self._own_target:
            self.target.release()
        self._buffers, self._textures = [], {}


def _same_values(a: tuple[Any, ...], b: tuple[Any, ...]) -> bool:
    """Equal value by value (NaN equal to nothing, as NumPy's ``array_equal`` has it)."""
    return len(a) == len(b) and all(x == y for x, y in zip(a, b, strict=True))


def _int32(v: Any) -> int:
    """``v`` as NumPy's cast to int32 gives it: an integer wraps; a float is truncated, and
    one that is not finite or lies outside int32's range is INT_MIN (what x86's conversion
    leaves)."""
    if isinstance(v, int):
        return ((v + (1 << 31)) & 0xFFFFFFFF) - (1 << 31)
    if not math.isfinite(v) or not -(2.0**31) <= v < 2.0**31:
        return -(1 << 31)
    return int(v)


def _pack(values: tuple[Any, ...], integer: bool) -> bytes:
    """A uniform's values as the program takes them: int32 (``_int32``) or float32 (rounded
    to nearest; beyond float32's range, infinite: C's conversion, as NumPy's)."""
    if integer:
        return array("i", [_int32(v) for v in values]).tobytes()
    return array("f", values).tobytes()


def _with_state(fragment: HostProgram, state: RenderState) -> str:
    """The fragment GLSL to link: the program's, with the alpha test where ``state`` asks."""
    if not state.alpha_test_active:
        return fragment.glsl
    color = [v for v in fragment.outputs() if v.binding in ("COLOR0", "COLOR")]
    if not color:
        return fragment.glsl  # nothing written to test; GL's alpha would be undefined
    return glstate.with_alpha_test(fragment.glsl, fragment.glsl_name(color[0]), state)


class GPUSceneRenderer(SceneRenderer):
    """A scene made ready on the GPU once (programs linked, mesh uploaded); frames on demand.
    The context is the process's shared one (``create_context``) unless one is given; neither
    is released here."""

    backend = "gpu"

    def __init__(
        self,
        scene: Any,
        vertex: HostProgram,
        fragment: HostProgram,
        *,
        ctx: Any = None,
        mesh: Mesh | None = None,
        state: RenderState | None = None,
    ) -> None:
        self.ctx = ctx
        super().__init__(scene, vertex, fragment, mesh=mesh, state=state)

    def make_runner(self, vertex: HostProgram, fragment: HostProgram, size: Sequence[int]) -> Any:
        return GLRunner(vertex, fragment, (size[0], size[1]), self.ctx, state=self.state)

    def load_mesh(self, spec: str) -> Mesh:
        return load_packed_mesh(spec)  # type: ignore[return-value]  # uploaded as bytes


class GPUEffectRenderer(EffectRenderer):
    """A technique's passes on the GPU: one ``GLRunner`` per pass, all drawing into one
    ``GLTarget`` (with a stencil buffer where a pass tests stencil)."""

    backend = "gpu"

    def __init__(
        self, scene: Any, plan: EffectPlan, *, ctx: Any = None, mesh: Mesh | None = None
    ) -> None:
        self.ctx = ctx if ctx is not None else create_context()
        stencil = any(p.state.stencil_test for p in plan.passes)
        self.target: GLTarget | None = GLTarget(self.ctx, scene.size, stencil=stencil)
        super().__init__(scene, plan, mesh=mesh)

    def make_runner(self, p: EffectPass) -> GLRunner:
        w, h = self.scene.size
        return GLRunner(p.vertex, p.fragment, (w, h), self.ctx, state=p.state,
                        target=self.target)  # fmt: skip

    def render_result(self, frame: Any) -> RenderResult:
        """Every pass in order, then colour and depth read back; coverage is where the depth
        buffer was written (as for one pass)."""
        assert self.target is not None
        t0 = time.perf_counter()
        for k, runner in enumerate(self.runners):
            runner.draw(self.pass_bindings(k, frame), self.scene.clear, clear_first=k == 0)
        image = self.target.read()
        depth = read_depth(self.target.fbo, self.target.size)
        return RenderResult(image=image, coverage=depth < 1.0, depth=depth, backend="gpu",
                            seconds=time.perf_counter() - t0)  # fmt: skip

    def release(self) -> None:
        super().release()
        if self.target is not None:
            self.target.release()
            self.target = None
