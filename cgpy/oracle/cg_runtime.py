"""The runtime oracle: NVIDIA's Cg runtime draws a scene, as the lab's C host did.

``cg_host.c`` (shipped beside this module) is built once with gcc against libCg, libCgGL,
freeglut and GLU; it loads the ``.cg`` files with ``cgCreateProgramFromFile`` in the ARB
profiles ``arbvp1``/``arbfp1`` (which Mesa runs), sets parameters with
``cgGLSetStateMatrixParameter``, ``cgSetParameterValuefr`` and ``cgGLSetTextureParameter``,
draws ``glutSolidTeapot(1.0)``, the task-6 square or any other mesh as a stream of triangles,
under Xvfb (``xvfb-run``), and reads the colour and depth buffers back.

``host_arguments(scene, frame, workdir)`` is the host's command line for one frame of a cgpy
``Scene``; ``run_host(arguments)`` runs it; ``CgRuntimeOracle(scene).render_result(frame)``
gives what ``cgpy conform`` compares.  ``unavailable_reason()`` says what is missing.
"""

from __future__ import annotations

import hashlib
import math
import os
import shutil
import subprocess
import tempfile
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from cgpy.core.diagnostics import CgError, error
from cgpy.ir.types import ArrayType, SamplerKind, SamplerType
from cgpy.runtime.assets.images import load_texture
from cgpy.runtime.assets.meshes import load_mesh
from cgpy.runtime.assets.textures import load_for_sampler
from cgpy.runtime.host.renderer import RenderResult, parse_routing
from cgpy.runtime.host.state import parse_state_binding

SOURCE = Path(__file__).resolve().parent / "cg_host.c"
#: the host's sources: the scene host and its chain mode (RetroArch presets, cg_chain.c)
SOURCES = (SOURCE, SOURCE.with_name("cg_chain.c"))
LIBS = ["-lCgGL", "-lCg", "-lglut", "-lGLU", "-lGL", "-lm"]
HEADERS = {
    Path("/usr/include/Cg/cgGL.h"): "the Cg Toolkit (Debian non-free: nvidia-cg-dev)",
    Path("/usr/include/GL/glut.h"): "freeglut's headers (Debian: freeglut3-dev)",
    Path("/usr/include/GL/glu.h"): "GLU's headers (Debian: libglu1-mesa-dev)",
}
XVFB_SCREEN = "-screen 0 2048x2048x24"
#: the mesh attributes the host's built-in square can send
QUAD_SOURCES = ("normal", "texcoord", "tangent", "bitangent")

INSTALL = (
    "the Cg runtime oracle needs gcc, NVIDIA's Cg Toolkit (libCg, libCgGL and headers), "
    "freeglut, GLU and Xvfb; Debian/Ubuntu with non-free enabled: "
    "apt install gcc nvidia-cg-dev freeglut3-dev libglu1-mesa-dev xvfb"
)


def unavailable_reason() -> str | None:
    """None when the oracle can run here, else what is missing."""
    if shutil.which("gcc") is None:
        return "gcc is not installed"
    for header, what in HEADERS.items():
        if not header.is_file():
            return f"{header} is missing: install {what}"
    if shutil.which("xvfb-run") is None and not os.environ.get("DISPLAY"):
        return "xvfb-run is not installed (Debian: xvfb) and there is no X display"
    return None


def require() -> None:
    """Raise CgError E3501 saying what to install when the oracle cannot run."""
    reason = unavailable_reason()
    if reason:
        raise error("E3501", f"the cg-runtime oracle cannot run: {reason}", None, INSTALL)


def host_binary() -> Path:
    """The compiled host, built once per version of its source into the temp directory."""
    require()
    digest = hashlib.sha256(
        b"".join(f.read_bytes() for f in (*SOURCES, SOURCE.with_name("cg_gl_io.h")))
    ).hexdigest()[:16]
    binary = Path(tempfile.gettempdir()) / f"cgpy-cg-host-{digest}" / "cg_host"
    if binary.is_file():
        return binary
    binary.parent.mkdir(parents=True, exist_ok=True)
    tmp = binary.with_name(f"cg_host.{os.getpid()}.tmp")
    proc = subprocess.run(
        ["gcc", "-O1", "-Wall", "-o", str(tmp), *map(str, SOURCES), *LIBS],
        capture_output=True,
        text=True,
    )
    if proc.returncode != 0:
        raise error(
            "E3501",
            "building the Cg runtime host (cg_host.c, cg_chain.c) failed",
            None,
            *proc.stderr.strip().splitlines()[:20],
            INSTALL,
        )
    tmp.replace(binary)
    return binary


# ----------------------------------------------------------------------------- the command line


def write_pam(path: Path, rgba_bottom_up: np.ndarray) -> None:
    """A texture as cgpy loaded it ((h, w, 4), bottom row first) as a PAM file (top row first)."""
    h, w = rgba_bottom_up.shape[:2]
    header = f"P7\nWIDTH {w}\nHEIGHT {h}\nDEPTH 4\nMAXVAL 255\nTUPLTYPE RGB_ALPHA\nENDHDR\n"
    path.write_bytes(header.encode() + np.ascontiguousarray(rgba_bottom_up[::-1]).tobytes())


def _floats(values: Sequence[float]) -> list[str]:
    return [repr(float(v)) for v in values]


def _uniform_values(scene: Any, frame: Any) -> dict[str, list[float]]:
    values = {name: [float(x) for x in v] for name, v in frame.uniforms.items()}
    for name in scene.normalize:
        v = values.get(name)
        if v is not None:
            length = math.sqrt(sum(x * x for x in v))
            if length == 0.0:
                raise error("E3023", f"normalize {name}: the vector is zero")
            values[name] = [x / length for x in v]
    return values


def host_semantics(location: int) -> list[str]:
    """Where the host sends what cgpy puts at generic attribute ``location``.  cgpy aliases
    conventional and generic attributes as NVIDIA's drivers do (NORMAL is attribute 2,
    TEXCOORD6 and TANGENT are both 14); Mesa's ARB_vertex_program keeps them apart, so the host
    sends the value to both (``vertex.normal`` and ``vertex.attrib[2]``)."""
    conventional = {2: "NORMAL", 3: "COLOR0", 4: "COLOR1"}
    conventional.update({8 + i: f"TEXCOORD{i}" for i in range(8)})
    out = [conventional[location]] if location in conventional else []
    return out + [f"ATTR{location}"]


def uses_glut_teapot(scene: Any) -> bool:
    """glutSolidTeapot sends positions, normals and texture coordinates 0 only; a scene that
    routes other attributes gets cgpy's copy of the teapot as a triangle stream instead."""
    return scene.mesh == "teapot" and not scene.attributes


def _mesh_arguments(scene: Any, workdir: Path, mesh: Any = None) -> list[str]:
    routing = parse_routing(scene.attributes)  # generic attribute location -> mesh attribute
    if scene.mesh == "teapot" and uses_glut_teapot(scene):
        return ["-mesh", "teapot"]
    if scene.mesh == "quad":
        args = ["-mesh", "quad"]
        for loc, attr in sorted(routing.items()):
            if loc != 0 and attr in QUAD_SOURCES:
                for sem in host_semantics(loc):
                    args += ["-attribute", sem, attr]
        return args

    mesh = mesh if mesh is not None else load_mesh(scene.mesh)
    slots: list[tuple[str, np.ndarray]] = []
    for loc, attr in sorted(routing.items()):
        data = mesh.attribute(attr)
        if loc != 0 and data is not None:
            slots += [(sem, np.asarray(data, np.float32)[:, :4]) for sem in host_semantics(loc)]
    position = mesh.attribute(routing.get(0, "position"))
    slots.append(("POSITION", np.asarray(position, np.float32)[:, :4]))
    order = np.asarray(mesh.indices, np.int64).ravel()
    stream = np.concatenate([data[order] for _, data in slots], axis=1).astype(np.float32)
    path = workdir / "mesh.f32"
    path.write_bytes(np.ascontiguousarray(stream).tobytes())
    return ["-stream", str(path), str(len(order)), *(f"{s}:{d.shape[1]}" for s, d in slots)]


def sampler_kinds(
    scene: Any,
    defines: Mapping[str, str] | None = None,
    include_dirs: Sequence[str] | None = None,
) -> dict[str, SamplerKind]:
    """The kind of every sampler (or sampler array) of the scene's programs, by Cg name; {}
    where the scene binds no texture."""
    if not scene.textures:
        return {}
    from cgpy.runtime.host.params import compile_programs

    progs = compile_programs(str(scene.vertex), str(scene.fragment), scene.vertex_entry,
                             scene.fragment_entry, defines, include_dirs)[:2]  # fmt: skip
    out: dict[str, SamplerKind] = {}
    for prog in progs:
        for v in prog.uniforms():
            t = v.type
            while isinstance(t, ArrayType):
                t = t.element
            if isinstance(t, SamplerType):
                out.setdefault(v.cg_name, t.kind)
    return out


def host_arguments(
    scene: Any,
    frame: Any,
    workdir: Path,
    mesh: Any = None,
    defines: Mapping[str, str] | None = None,
    include_dirs: Sequence[str] | None = None,
    kinds: Mapping[str, SamplerKind] | None = None,
) -> list[str]:
    """The host's command line (less ``-o``/``-depth``) for one ``Frame`` of a ``Scene``;
    textures and the vertex stream are written into ``workdir``; ``defines`` and
    ``include_dirs`` become compiler options of ``cgCreateProgramFromFile``.  ``kinds`` gives
    each sampler's kind (None: from the scene's programs, ``sampler_kinds``); a texture that
    is not a repeating 2D one goes as ``-texture-of`` with its layers stacked."""

    cam = frame.camera
    w, h = scene.size
    args = [
        "-vp",
        str(scene.vertex),
        scene.vertex_entry,
        "-fp",
        str(scene.fragment),
        scene.fragment_entry,
        "-size",
        str(w),
        str(h),
        "-clear",
        *_floats(scene.clear[:3]),
        "-camera",
        *_floats((cam.fov, cam.near, cam.far, *cam.eye, cam.rotate_y, cam.rotate_x)),
        "-lookat",
        *_floats((*cam.center, *cam.up)),
    ]
    for name, value in (defines or {}).items():
        args += ["-cgarg", f"-D{name}={value}"]  # `-DX=`: X is nothing, not 1
    for d in include_dirs or ():
        args += ["-cgarg", f"-I{Path(d).resolve()}"]
    for name, spec in scene.state.items():
        try:
            matrix, xform = parse_state_binding(spec)
        except ValueError as e:
            raise error("E3022", f"state {name}={spec}: {e}") from None
        args += ["-state", name, matrix.value, xform.value]
    for name, v in _uniform_values(scene, frame).items():
        if not 1 <= len(v) <= 256:
            raise error("E3021", f"uniform {name}: the host takes 1 to 256 values")
        args += ["-uniform", name, str(len(v)), *_floats(v)]
    kinds = sampler_kinds(scene) if kinds is None else kinds
    for k, (name, spec) in enumerate(scene.textures.items()):
        pam = workdir / f"texture{k}.pam"
        kind = kinds.get(name.split("[")[0], SamplerKind.S2D)
        if kind is SamplerKind.S2D and spec.wrap == "repeat":
            write_pam(pam, load_texture(spec.paths[0]))
            args += ["-texture", name, str(pam), spec.filter]
            continue
        data = load_for_sampler(spec.paths, kind, name)
        faces, depth, h, w, _ = data.texels.shape
        # layer 0 first in GL order: write_pam turns it top-first, the host turns it back
        write_pam(pam, data.texels.reshape(faces * depth * h, w, 4))
        layers = str(faces * depth)
        args += ["-texture-of", name, data.kind, layers, spec.wrap, str(pam), spec.filter]
    return args + _mesh_arguments(scene, workdir, mesh)


def run_host(
    arguments: Sequence[str], size: tuple[int, int], timeout: float = 120.0
) -> tuple[np.ndarray, np.ndarray]:
    """Run the host; (image (h, w, 4) uint8 RGBA, depth (h, w) float64), bottom row first."""
    from PIL import Image

    binary = host_binary()
    w, h = size
    with tempfile.TemporaryDirectory(prefix="cgpy-cg-host-") as tmp:
        out, depth = Path(tmp) / "frame.ppm", Path(tmp) / "depth.f32"
        command = [str(binary), *arguments, "-o", str(out), "-depth", str(depth)]
        if shutil.which("xvfb-run"):
            command = ["xvfb-run", "-a", "-s", XVFB_SCREEN, *command]
        try:
            proc = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            raise error("E3502", f"the Cg runtime host took longer than {timeout:g} s") from None
        if proc.returncode != 0 or not out.is_file():
            raise _host_failure(proc.returncode, proc.stderr)
        with Image.open(out) as im:
            rgb = np.asarray(im.convert("RGB"))[::-1]
        z = np.fromfile(depth, dtype=np.float32)
    if rgb.shape[:2] != (h, w) or z.size != w * h:
        raise error("E3502", f"the Cg runtime host wrote a {rgb.shape[1]}x{rgb.shape[0]} image")
    image = np.concatenate([rgb, np.full((h, w, 1), 255, np.uint8)], axis=-1)
    return np.ascontiguousarray(image), z.reshape(h, w).astype(np.float64)


def _host_failure(returncode: int, stderr: str) -> CgError:
    lines = [ln for ln in stderr.strip().splitlines() if ln.strip()]
    head = lines[0] if lines else f"the Cg runtime host exited with status {returncode}"
    return error(
        "E3502", f"the Cg runtime (libCg, arbvp1/arbfp1) failed: {head}", None, *lines[1:30]
    )


class CgRuntimeOracle:
    """A scene drawn frame by frame by the real Cg runtime (one host run per frame)."""

    name = "cg-runtime"

    def __init__(
        self,
        scene: Any,
        *,
        mesh: Any = None,
        defines: Mapping[str, str] | None = None,
        include_dirs: Sequence[str] | None = None,
    ) -> None:
        require()
        host_binary()
        if scene.vertex is None or scene.fragment is None:
            raise error("E3504", "the cg-runtime oracle needs a vertex and a fragment program")
        self.scene = scene
        self.mesh = mesh
        self.defines, self.include_dirs = dict(defines or {}), list(include_dirs or ())
        self.kinds = sampler_kinds(scene, self.defines, self.include_dirs)
        self.notes: list[str] = [
            "NVIDIA Cg runtime 3.1 (libCg, libCgGL), profiles arbvp1/arbfp1, "
            + (
                "glutSolidTeapot(1.0)"
                if uses_glut_teapot(scene)
                else f"cgpy's {scene.mesh} mesh as triangles in immediate mode"
            )
        ]

    def render_result(self, frame: Any) -> Any:
        t0 = time.perf_counter()
        with tempfile.TemporaryDirectory(prefix="cgpy-cg-runtime-") as tmp:
            args = host_arguments(
                self.scene, frame, Path(tmp), self.mesh, self.defines, self.include_dirs,
                self.kinds,
            )
            image, depth = run_host(args, self.scene.size)
        return RenderResult(
            image=image,
            coverage=depth < 1.0,
            depth=depth,
            backend=self.name,
            seconds=time.perf_counter() - t0,
        )

    def release(self) -> None:
        pass
