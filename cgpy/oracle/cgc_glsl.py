"""The translation oracle: NVIDIA's own GLSL for a Cg program pair, drawn like cgpy's GLSL.

``cgc -profile glslv|glslf -po version=150 -entry E`` translates each program to GLSL 1.50.
Its header comments say how the Cg interface came out (``//var TYPE NAME : BINDING : RESOURCE
: INDEX : REFERENCED`` and ``//default NAME = v ...``): uniforms keep an underscored name with a
number (``lightDir`` → ``_lightDir1``), matrices become arrays of row vectors
(``float4x4 M`` → ``uniform vec4 _M1[4]``, listed as ``_M1[0], 4``), struct members are
``_lights1[0]._color2``; vertex inputs are ``cg_Vertex`` (POSITION), ``COLOR`` (COLOR0),
``SPECULAR`` (COLOR1) and otherwise the semantic (``NORMAL``, ``TEXCOORD1``, ``TANGENT``,
``ATTR7``); varyings are ``cg_TexCoordN``, ``cg_FrontColor``, ``cg_FrontSecondaryColor``, ...
as ``vec4``; the colour output is ``cg_FragColor``.

``translate(path, entry, stage)`` runs cgc and parses that; ``fix_up(vertex, fragment)`` makes
the few changes the pair needs to mean in a core profile what it means in Cg (each one is
recorded in ``notes``: see ``FIXUPS``); ``CgcGlslOracle(scene).render_result(frame)`` draws a
frame with moderngl from the same inputs cgpy's GPU runner uses (mesh, attribute routing,
uniform values, textures, framebuffer), bound by cgc's names.
"""

from __future__ import annotations

import math
import os
import re
import shutil
import subprocess
import tempfile
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from cgpy.core.dataclass import dataclass, field
from cgpy.core.diagnostics import error
from cgpy.ir.binding import attribute_location, canonical
from cgpy.ir.types import SamplerKind
from cgpy.runtime.assets.meshes import load_mesh
from cgpy.runtime.gpu.gl import (
    TEXTURE_CUBE_MAP_SEAMLESS,
    create_context,
    read_depth,
    upload_texture,
)
from cgpy.runtime.host.renderer import (
    CURRENT_VALUES,
    DEFAULT_ATTRIBUTE,
    RenderResult,
    parse_routing,
)
from cgpy.runtime.host.state import (
    GLState,
    parse_state_binding,
    parse_state_semantic,
    state_matrix,
    state_semantic_value,
)

PROFILES = {"vertex": "glslv", "fragment": "glslf"}
INSTALL = (
    "the cgc-glsl oracle needs NVIDIA's Cg compiler cgc (Cg Toolkit 3.1; Debian/Ubuntu with "
    "non-free enabled: apt install nvidia-cg-toolkit) and an OpenGL 3.3 context (EGL)"
)
#: every change ``fix_up`` may make, and why
FIXUPS = {
    "face": "cgc's glslf turns FACE into float(gl_FrontFacing), 1 or 0; Cg's FACE (and "
    "cgpy's) is +1 front, -1 back: replaced by (gl_FrontFacing ? 1.0 : -1.0)",
    "varying-init": "cgc writes only the components a program assigns (cg_TexCoord0.xyz = ...); "
    "GLSL leaves the rest undefined, so each such varying starts as vec4(0, 0, 0, 1) (the "
    "value cgpy gives unwritten components)",
    "reserved-names": "cgc keeps a struct's Cg name in its GLSL (libretro's struct input and "
    "output), where GLSL 1.50 reserves the word: such a struct is renamed cg_oracle_NAME",
    "struct-varyings": "cgc's GLSL drops a varying struct member that has no semantic (libretro's "
    "out_vertex members): the vertex stage writes it into a global struct and the fragment "
    "stage reads another, never written, so it reads zeros; each such member the two stages "
    "share (by its Cg name) is passed as a varying of its own, cg_oracle_v_NAME, copied out of "
    "the vertex stage's struct after its main and into the fragment stage's before its main",
    "color-clamp": "Cg's OpenGL profiles clamp vertex colours to [0, 1] before interpolation "
    "(arbvp1's result.color, GL_CLAMP_VERTEX_COLOR; cgc's older GLSL wrote gl_FrontColor, "
    "which the compatibility pipeline clamps), but GLSL 1.50's cg_FrontColor is a plain "
    "varying: the colour varyings are clamped at the end of main",
}

_VAR = re.compile(
    r"^//var (?P<type>\S+) (?P<name>\S+) : (?P<binding>.*?) : (?P<resource>.*?) : "
    r"(?P<index>-?\d+) : (?P<referenced>\d+)\s*$"
)
_DEFAULT = re.compile(r"^//default (?P<name>\S+) = (?P<values>.*?)\s*$")
_NUMERIC = re.compile(r"^(float|half|fixed|int|bool)([1-4])?(?:x([1-4]))?$")
_UNIFORM_BLOCK = re.compile(r"^uniform\s+(\w+)\s*\{", re.M)
_SAMPLER_KINDS = {f"sampler{k.value}": k for k in SamplerKind}
_INDEXED = re.compile(r"^(?P<base>.*)\[(?P<index>\d+)\]$")
_OUT_VEC4 = re.compile(r"^out vec4 (cg_\w+);\s*$", re.M)
_COLOR_VARYINGS = (
    "cg_FrontColor",
    "cg_FrontSecondaryColor",
    "cg_BackColor",
    "cg_BackSecondaryColor",
)
_INPUT_NAMES = {"cg_Vertex": "POSITION", "COLOR": "COLOR0", "SPECULAR": "COLOR1"}


@dataclass(frozen=True)
class CgcVar:
    """One ``//var`` line of cgc's header."""

    type: str  # Cg type: float4x4, float3, sampler2D
    name: str  # Cg name: lightDir, lights[0].color, IN.normal
    binding: str  # $vin.NORMAL, $vout.TEXCOORD0, a uniform's semantic, or ""
    resource: str  # GLSL: _modelViewProj1[0], 4 | _lightDir1 | NORMAL | TEXCOORD0
    referenced: bool

    @property
    def is_uniform(self) -> bool:
        return not self.binding.startswith("$v")

    @property
    def glsl(self) -> tuple[str, int | None]:
        """The GLSL name and, for matrices, the number of rows (``_M1[0]``, 4)."""
        name, _, rows = self.resource.partition(",")
        return name.strip(), int(rows) if rows.strip() else None

    def leaf_count(self) -> int | None:
        m = _NUMERIC.match(self.type)
        if not m:
            return None
        return int(m.group(2) or 1) * int(m.group(3) or 1)


@dataclass
class CgcProgram:
    """One stage as cgc translated it."""

    path: str
    entry: str
    stage: str  # "vertex" or "fragment"
    glsl: str
    vars: list[CgcVar]
    defaults: dict[str, tuple[float, ...]]
    notes: list[str] = field(default_factory=list)

    def uniforms(self) -> list[CgcVar]:
        return [v for v in self.vars if v.is_uniform]


def find_cgc() -> str | None:
    """``$CGC`` if set, else cgc on the PATH; None when the Cg Toolkit is not installed."""
    explicit = os.environ.get("CGC")
    if explicit:
        return explicit if Path(explicit).is_file() else None
    return shutil.which("cgc")


def unavailable_reason() -> str | None:
    if find_cgc() is None:
        return "cgc (NVIDIA Cg Toolkit) is not installed"
    return None


def require() -> str:
    exe = find_cgc()
    if exe is None:
        raise error("E3501", "the cgc-glsl oracle cannot run: cgc is not installed", None, INSTALL)
    return exe


def parse_header(glsl: str) -> tuple[list[CgcVar], dict[str, tuple[float, ...]]]:
    """cgc's ``//var`` and ``//default`` lines."""
    variables, defaults = [], {}
    for line in glsl.splitlines():
        m = _VAR.match(line)
        if m:
            variables.append(
                CgcVar(
                    m["type"],
                    m["name"],
                    m["binding"].strip(),
                    m["resource"].strip(),
                    m["referenced"] == "1",
                )
            )
            continue
        d = _DEFAULT.match(line)
        if d:
            defaults[d["name"]] = tuple(float(x) for x in d["values"].split())
    return variables, defaults


def translate(
    path: str | os.PathLike[str],
    entry: str = "main",
    stage: str = "vertex",
    defines: Mapping[str, str] | None = None,
    include_dirs: Sequence[str] | None = None,
) -> CgcProgram:
    """``cgc -profile glslv|glslf -po version=150 -entry ENTRY``; CgError E3502 with cgc's
    messages when it rejects the program."""
    exe = require()
    src = Path(path).resolve()
    if not src.is_file():
        raise error("E3001", f"'{path}' not found")
    args = [exe, "-quiet", "-profile", PROFILES[stage], "-po", "version=150", "-entry", entry]
    for name, value in (defines or {}).items():
        args.append(f"-D{name}={value}")  # `-DX=` defines X as nothing, `-DX` as 1
    for d in include_dirs or ():
        args += ["-I", str(Path(d).resolve())]
    with tempfile.TemporaryDirectory(prefix="cgpy-cgc-") as tmp:
        out = Path(tmp) / "out.glsl"
        proc = subprocess.run(
            [*args, "-o", str(out), str(src)],
            capture_output=True,
            text=True,
            cwd=src.parent,
            timeout=60,
        )
        glsl = out.read_text(errors="replace") if out.is_file() else ""
    if proc.returncode != 0 or not glsl:
        messages = [ln for ln in (proc.stderr + proc.stdout).splitlines() if ln.strip()]
        raise error(
            "E3502",
            f"cgc -profile {PROFILES[stage]} rejects {path} (entry {entry})",
            None,
            *messages[:20],
        )
    variables, defaults = parse_header(glsl)
    return CgcProgram(str(path), entry, stage, glsl, variables, defaults)


# ----------------------------------------------------------------------------- fix-ups


def _wrap_main(glsl: str, before: Sequence[str], after: Sequence[str],
               declare: Sequence[str] = ()) -> str:  # fmt: skip
    """Rename cgc's ``main`` and call it from a new one between ``before`` and ``after``,
    with the lines of ``declare`` above it."""
    renamed, count = re.subn(r"\bvoid main\(\)", "void cg_oracle_main()", glsl)
    if count != 1:
        raise error("E3502", "cgc's GLSL has no single main()")
    body = "".join(f"    {s}\n" for s in (*before, "cg_oracle_main();", *after))
    head = "".join(f"{d}\n" for d in declare)
    return f"{renamed}\n{head}void main()\n{{\n{body}}}\n"


#: a varying struct member cgc keeps in a struct (``$vout._ret_0._one``): no semantic
_STRUCT_MEMBER = re.compile(r"^\$v(?:out|in)\.(_\w+(?:\[\d+\])?(?:\._\w+)+)$")
_FLOAT_TYPES = {f"{base}{n}": ("float" if n == "" else f"vec{n}")
                for base in ("float", "half", "fixed") for n in ("", "2", "3", "4")}  # fmt: skip


def _struct_members(program: CgcProgram) -> dict[str, tuple[str, str]]:
    """The program's varying struct members without a semantic: their Cg name below the
    struct (``one`` of ``main_vertex.one`` and of ``VOUT.one``) -> (GLSL type, the member's
    GLSL path).  Members of other types than float vectors are left out."""
    found = {}
    for var in program.vars:
        m = _STRUCT_MEMBER.match(var.binding)
        if m and "." in var.name and var.type in _FLOAT_TYPES:
            found[var.name.split(".", 1)[1]] = (_FLOAT_TYPES[var.type], m.group(1))
    return found


def _struct_varyings(vertex: CgcProgram, fragment: CgcProgram) -> tuple[list[str], ...]:
    """The declarations and copies (``FIXUPS['struct-varyings']``): (vertex declarations,
    vertex copies after main, fragment declarations, fragment copies before main)."""
    written = _struct_members(vertex)
    read = _struct_members(fragment)
    shared = [k for k in read if k in written and written[k][0] == read[k][0]]
    vdecl, vcopy, fdecl, fcopy = [], [], [], []
    for key in shared:
        glsl_type = read[key][0]
        name = "cg_oracle_v_" + re.sub(r"\W", "_", key)
        vdecl.append(f"out {glsl_type} {name};")
        vcopy.append(f"{name} = {written[key][1]};")
        fdecl.append(f"in {glsl_type} {name};")
        fcopy.append(f"{read[key][1]} = {name};")
    return vdecl, vcopy, fdecl, fcopy


#: words GLSL 1.50 reserves that a Cg program may name a struct with (cgc writes struct names
#: as they are; its variables and members all start with an underscore)
_GLSL_RESERVED = frozenset(
    "input output filter sizeof cast namespace using common partition active asm class union "
    "enum typedef template this packed goto inline noinline volatile public static extern "
    "external interface long short double half fixed unsigned superp patch sample subroutine "
    "precision".split()
)
_STRUCT_NAME = re.compile(r"\bstruct\s+([A-Za-z_]\w*)")


def _rename_reserved(program: CgcProgram) -> None:
    names = sorted({n for n in _STRUCT_NAME.findall(program.glsl) if n in _GLSL_RESERVED})
    for name in names:
        program.glsl = re.sub(rf"(?<![.\w]){name}\b", f"cg_oracle_{name}", program.glsl)
    if names:
        program.notes.append(f"reserved-names ({', '.join(names)}): " + FIXUPS["reserved-names"])


def fix_up(vertex: CgcProgram, fragment: CgcProgram) -> None:
    """Patch the pair in place (see ``FIXUPS``); each change is added to the program's notes."""
    _rename_reserved(vertex)
    _rename_reserved(fragment)
    if "float(gl_FrontFacing)" in fragment.glsl:
        fragment.glsl = fragment.glsl.replace(
            "float(gl_FrontFacing)", "(gl_FrontFacing ? 1.0 : -1.0)"
        )
        fragment.notes.append("face: " + FIXUPS["face"])
    outputs = _OUT_VEC4.findall(vertex.glsl)
    partial = [n for n in outputs if not re.search(rf"\b{n}\s*=[^=]", vertex.glsl)]
    colors = [n for n in outputs if n in _COLOR_VARYINGS]
    if partial:
        vertex.notes.append(f"varying-init ({', '.join(partial)}): " + FIXUPS["varying-init"])
    if colors:
        vertex.notes.append(f"color-clamp ({', '.join(colors)}): " + FIXUPS["color-clamp"])
    vdecl, vcopy, fdecl, fcopy = _struct_varyings(vertex, fragment)
    if vcopy:
        names = ", ".join(d.split()[-1].rstrip(";") for d in vdecl)
        note = f"struct-varyings ({names}): " + FIXUPS["struct-varyings"]
        vertex.notes.append(note)
        fragment.notes.append(note)
        fragment.glsl = _wrap_main(fragment.glsl, fcopy, [], fdecl)
    if partial or colors or vcopy:
        vertex.glsl = _wrap_main(
            vertex.glsl,
            [f"{n} = vec4(0.0, 0.0, 0.0, 1.0);" for n in partial],
            [*vcopy, *(f"{n} = clamp({n}, 0.0, 1.0);" for n in colors)],
            vdecl,
        )


# ----------------------------------------------------------------------------- uniform values


def _numbers(values: Any) -> np.ndarray:
    return np.asarray([float(x) for x in values], dtype=np.float64)


class _Values:
    """The value of every uniform leaf from the scene, by Cg name, as cgpy's runners decide it:
    a state binding, then a user value (whole or by array element), then a ``state.*``
    semantic, then the program's default, else zero."""

    def __init__(self, scene: Any, frame: Any, programs: Sequence[CgcProgram]) -> None:
        self.scene = scene
        self.uniforms = {k: _numbers(v) for k, v in frame.uniforms.items()}
        self.state = GLState.from_camera(frame.camera, *scene.size)
        names = [v.name for p in programs for v in p.uniforms()]
        for key, what in ((k, "uniform") for k in self.uniforms):
            self._known(key, names, what)
        for key in scene.state:
            self._known(key, names, "state")
        for key in scene.normalize:
            self._known(key, names, "normalize")
        samplers = {v.name for p in programs for v in p.uniforms() if v.type.startswith("sampler")}
        for key in scene.textures:
            self._known(key, names, "texture")
            if key not in samplers:
                raise error("E3025", f"texture {key}: sampler arrays are not supported (neither "
                            "by cgpy's runners nor by this oracle)")  # fmt: skip

    @staticmethod
    def _known(key: str, names: Sequence[str], what: str) -> None:
        if not any(n == key or n.startswith((key + "[", key + ".")) for n in names):
            raise error(
                "E3020",
                f"{what} {key}: cgc's programs have no parameter of that name; "
                f"they have: {', '.join(sorted(set(names))) or 'none'}",
            )

    def value(self, var: CgcVar, defaults: Mapping[str, tuple[float, ...]]) -> np.ndarray:
        n = var.leaf_count() or 0
        if var.name in self.scene.state:
            if var.type != "float4x4":
                raise error(
                    "E3022",
                    f"state {var.name}: cgGLSetStateMatrixParameter needs a "
                    f"float4x4, but it is {var.type}",
                )
            which, xform = parse_state_binding(self.scene.state[var.name])
            return self._normalized(var, state_matrix(self.state, which, xform).ravel())
        if var.name in self.uniforms:
            return self._normalized(var, self._count(var, self.uniforms[var.name], n))
        m = _INDEXED.match(var.name)
        if m and m["base"] in self.uniforms:
            whole, k = self.uniforms[m["base"]], int(m["index"])
            if whole.size % n == 0 and (k + 1) * n <= whole.size:
                return self._normalized(var, whole[k * n : (k + 1) * n])
        if var.binding.lower().startswith("state."):
            rows = state_semantic_value(self.state, parse_state_semantic(var.binding))
            return self._count(var, rows[:, : self._cols(var)].ravel()[:n], n)
        if var.name in defaults:
            return self._count(var, _numbers(defaults[var.name]), n)
        elements = [defaults.get(f"{var.name}[{r}]") for r in range(4)]
        if elements[0] is not None:
            return self._count(var, _numbers([x for r in elements if r for x in r]), n)
        return np.zeros(n)

    @staticmethod
    def _cols(var: CgcVar) -> int:
        m = _NUMERIC.match(var.type)
        return int(m.group(3) or m.group(2) or 1) if m else 4

    @staticmethod
    def _count(var: CgcVar, values: np.ndarray, n: int) -> np.ndarray:
        if values.size != n:
            raise error(
                "E3021",
                f"uniform {var.name}: {var.type} takes {n} value"
                f"{'s' if n != 1 else ''}, got {values.size}",
            )
        return values

    def _normalized(self, var: CgcVar, values: np.ndarray) -> np.ndarray:
        if var.name not in self.scene.normalize:
            return values
        length = math.sqrt(float(values @ values))
        if length == 0.0:
            raise error("E3023", f"normalize {var.name}: the vector is zero")
        return values / length


# ----------------------------------------------------------------------------- drawing


def input_semantic(glsl_name: str) -> str:
    """cgc's GLSL name of a vertex input → its canonical Cg semantic."""

    return _INPUT_NAMES.get(glsl_name, canonical(glsl_name))


class CgcGlslOracle:
    """A scene's programs translated by cgc and drawn with moderngl, frame by frame.
    ``fix_ups=False`` draws cgc's GLSL exactly as written (to see what a fix-up changes)."""

    name = "cgc-glsl"

    def __init__(
        self,
        scene: Any,
        *,
        ctx: Any = None,
        mesh: Any = None,
        defines: Mapping[str, str] | None = None,
        include_dirs: Sequence[str] | None = None,
        fix_ups: bool = True,
    ) -> None:
        import moderngl

        if scene.vertex is None or scene.fragment is None:
            raise error("E3504", "the cgc-glsl oracle needs a vertex and a fragment program")
        self.scene = scene
        self.vertex = translate(scene.vertex, scene.vertex_entry, "vertex", defines, include_dirs)
        self.fragment = translate(
            scene.fragment, scene.fragment_entry, "fragment", defines, include_dirs
        )
        if fix_ups:
            fix_up(self.vertex, self.fragment)
        self.notes = [
            f"{p.path}: patched {n}" for p in (self.vertex, self.fragment) for n in p.notes
        ]
        self.ctx = ctx if ctx is not None else create_context()
        try:
            self.program = self.ctx.program(
                vertex_shader=self.vertex.glsl, fragment_shader=self.fragment.glsl
            )
        except moderngl.Error as e:
            lines = [ln for ln in str(e).splitlines() if ln.strip()]
            raise error(
                "E3502", "cgc's GLSL does not compile or link on this OpenGL", None, *lines[:20]
            ) from None
        for prog in (self.vertex, self.fragment):
            block = _UNIFORM_BLOCK.search(prog.glsl)
            if block:
                raise error("E3504", f"{prog.path}: cgc's GLSL keeps uniform block "
                            f"'{block.group(1)}' as a GLSL interface block, which the cgc-glsl "
                            "oracle does not fill (it sets plain uniforms only)")  # fmt: skip
        self.mesh = mesh if mesh is not None else load_mesh(scene.mesh)
        self._objects: list[Any] = []
        self._textures: dict[tuple[Any, SamplerKind], Any] = {}
        self._vao = self._vertex_array()
        w, h = scene.size
        self._color = self.ctx.renderbuffer((w, h), 4)
        self._depth = self.ctx.depth_renderbuffer((w, h))
        self.fbo = self.ctx.framebuffer(
            color_attachments=[self._color], depth_attachment=self._depth
        )

    def _vertex_array(self) -> Any:
        import moderngl

        routing = parse_routing(self.scene.attributes)
        content = []
        for name in self.program:
            if not isinstance(self.program[name], moderngl.Attribute):
                continue
            semantic = input_semantic(name)
            location = attribute_location(semantic)
            if location is None:
                raise error("E3504", f"cgc's vertex input '{name}' has no attribute semantic")
            source = routing.get(location)
            data = self.mesh.attribute(source) if source else None
            if data is not None:
                data = np.ascontiguousarray(data, dtype=np.float32)
                buf = self.ctx.buffer(data.tobytes())
                content.append((buf, f"{data.shape[1]}f", name))
            else:
                value = CURRENT_VALUES.get(location, DEFAULT_ATTRIBUTE)
                buf = self.ctx.buffer(np.asarray(value, np.float32).tobytes())
                content.append((buf, "4f/i", name))
            self._objects.append(buf)
        index = self.ctx.buffer(np.ascontiguousarray(self.mesh.indices, np.uint32).tobytes())
        self._objects.append(index)
        self._count = int(self.mesh.indices.size)
        return self.ctx.vertex_array(
            self.program, content, index_buffer=index, index_element_size=4
        )

    def _texture(self, spec: Any, kind: SamplerKind, name: str) -> Any:
        key = (spec, kind)
        if key not in self._textures:
            self._textures[key] = upload_texture(self.ctx, spec, kind, name)
        return self._textures[key]

    def _slot(self, glsl: str) -> tuple[Any, int] | None:
        """The program's uniform holding ``glsl`` and the element it starts at."""
        if glsl in self.program:
            return self.program[glsl], 0
        m = _INDEXED.match(glsl)
        if m and m["base"] in self.program:
            return self.program[m["base"]], int(m["index"])
        return None

    def apply(self, frame: Any) -> None:
        """Every uniform and sampler of both programs, set by cgc's names."""
        values = _Values(self.scene, frame, (self.vertex, self.fragment))
        pending: dict[str, tuple[Any, np.ndarray]] = {}
        unit = 0
        for prog in (self.vertex, self.fragment):
            for var in prog.uniforms():
                slot = self._slot(var.glsl[0])
                if slot is None:
                    continue  # not referenced: gone from the GLSL
                uni, start = slot
                if var.type.startswith("sampler"):
                    spec = self.scene.textures.get(var.name)
                    skind = _SAMPLER_KINDS.get(var.type)
                    if spec is not None and skind is not None:
                        self._texture(spec, skind, var.name).use(location=unit)
                    data = np.array([unit], np.float64)  # one unit per sampler: no type clash
                    unit += 1
                else:
                    data = values.value(var, prog.defaults)
                if uni.name not in pending:
                    pending[uni.name] = (uni, np.zeros(uni.array_length * uni.dimension))
                buf = pending[uni.name][1]
                at = start * uni.dimension
                end = min(at + data.size, buf.size)  # the driver trims unused array tails
                buf[at:end] = data[: max(0, end - at)]
        for uni, buf in pending.values():
            kind = np.int32 if uni.fmt and uni.fmt[-1] in "iu" else np.float32
            uni.write(buf.astype(kind).tobytes())

    def render_result(self, frame: Any) -> Any:
        """One frame as a ``RenderResult`` (image, coverage, depth; bottom row first)."""
        import moderngl

        t0 = time.perf_counter()
        self.apply(frame)
        self.fbo.use()
        w, h = self.scene.size
        self.ctx.viewport = (0, 0, w, h)
        self.ctx.disable(moderngl.CULL_FACE | moderngl.BLEND)
        self.ctx.enable(moderngl.DEPTH_TEST)
        self.ctx.depth_func = "<"
        self.ctx.disable_direct(TEXTURE_CUBE_MAP_SEAMLESS)  # GL's default, as the GPU runner
        r, g, b = (float(c) for c in self.scene.clear[:3])
        self.fbo.clear(r, g, b, 1.0, depth=1.0)
        self._vao.render(moderngl.TRIANGLES, vertices=self._count)
        image = np.frombuffer(self.fbo.read(components=4, alignment=1), np.uint8)
        depth = read_depth(self.fbo, (w, h))
        return RenderResult(
            image=image.reshape(h, w, 4).copy(),
            coverage=depth < 1.0,
            depth=depth,
            backend=self.name,
            seconds=time.perf_counter() - t0,
        )

    def release(self) -> None:
        for obj in [
            *self._objects,
            *self._textures.values(),
            self._vao,
            self.fbo,
            self._color,
            self._depth,
            self.program,
        ]:
            obj.release()
        self._objects, self._textures = [], {}
