"""The effect oracle: NVIDIA's Cg runtime draws a CgFX technique, as the toolkit's demos do.

``cg_effect.c`` (beside this module) is built once with gcc against libCg, libCgGL, freeglut
and GLU, and run under Xvfb: ``cgCreateEffectFromFile``, ``cgGLRegisterStates``,
``cgValidateTechnique``, then per pass ``cgSetPassState``, the mesh, ``cgResetPassState``.
It binds the SAS matrices itself, by semantic with ``cgGLSetStateMatrixParameter`` (World and
View read with the modelview holding the object's turn or the camera alone), so they check
cgpy's table (``cgpy.runtime.host.sas``) rather than repeat it; the effect's defaults are the
runtime's own.  From cgpy it gets the camera, the image, the user's ``--uniform`` values for
effect parameters, ``Time`` and ``ViewportPixelSize``, and each sampler's texture.

Profiles: the host asks for the technique cgpy chose, by name, and the runtime validates it on
Mesa itself; a technique naming NVIDIA's vp40/fp40/gp4*/gp5* profiles is invalid on both
sides (Mesa has none of them), so the oracle maps no profile.  Which profile each name runs
on is decided once, by ``cgpy.sema.effect.resolve_profile``.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from cgpy.core.diagnostics import error
from cgpy.oracle.cg_runtime import XVFB_SCREEN, host_semantics, require, write_pam
from cgpy.runtime.assets.images import load_texture
from cgpy.runtime.assets.meshes import load_mesh
from cgpy.runtime.host.renderer import RenderResult, parse_routing
from cgpy.runtime.host.sas import sas_entry, sas_value
from cgpy.runtime.host.state import parse_state_binding

SOURCE = Path(__file__).resolve().parent / "cg_effect.c"
HEADER = SOURCE.with_name("cg_gl_io.h")  # shared with cg_host.c
LIBS = ["-lCgGL", "-lCg", "-lglut", "-lGLU", "-lGL", "-lm"]
#: SAS semantics whose values cgpy sends (the host binds the matrices itself)
SENT_SEMANTICS = ("Time", "ViewportPixelSize")


def host_binary() -> Path:
    """The compiled effect host, built once per version of its source."""
    require()
    # the header it includes is part of what the binary is built from
    digest = hashlib.sha256(SOURCE.read_bytes() + HEADER.read_bytes()).hexdigest()[:16]
    binary = Path(tempfile.gettempdir()) / f"cgpy-cg-effect-{digest}" / "cg_effect"
    if binary.is_file():
        return binary
    binary.parent.mkdir(parents=True, exist_ok=True)
    tmp = binary.with_name(f"cg_effect.{os.getpid()}.tmp")
    proc = subprocess.run(["gcc", "-O1", "-Wall", "-o", str(tmp), str(SOURCE), *LIBS],
                          capture_output=True, text=True)  # fmt: skip
    if proc.returncode != 0:
        raise error("E3501", "building the Cg effect host (cg_effect.c) failed", None,
                    *proc.stderr.strip().splitlines()[:20])  # fmt: skip
    tmp.replace(binary)
    return binary


def _floats(values: Any) -> list[str]:
    return [repr(float(v)) for v in values]


def _mesh_arguments(scene: Any, mesh: Any, workdir: Path) -> list[str]:
    """glutSolidTeapot where the scene draws the plain teapot, else a triangle stream."""
    if scene.mesh == "teapot" and not scene.attributes:
        return ["-mesh", "teapot"]
    mesh = mesh if mesh is not None else load_mesh(scene.mesh)
    routing = parse_routing(scene.attributes)
    slots: list[tuple[str, np.ndarray]] = []
    for loc, attr in sorted(routing.items()):
        data = mesh.attribute(attr)
        if loc != 0 and data is not None:
            slots += [(sem, np.asarray(data, np.float32)[:, :4]) for sem in host_semantics(loc)]
    slots.append(("POSITION", np.asarray(mesh.attribute(routing.get(0, "position")),
                                         np.float32)[:, :4]))  # fmt: skip
    order = np.asarray(mesh.indices, np.int64).ravel()
    stream = np.concatenate([d[order] for _, d in slots], axis=1).astype(np.float32)
    path = workdir / "mesh.f32"
    path.write_bytes(np.ascontiguousarray(stream).tobytes())
    return ["-stream", str(path), str(len(order)), *(f"{s}:{d.shape[1]}" for s, d in slots)]


class CgEffectOracle:
    """A technique drawn frame by frame by the real Cg runtime (one host run per frame)."""

    name = "cg-runtime"

    def __init__(
        self,
        scene: Any,
        plan: Any,
        *,
        mesh: Any = None,
        defines: dict[str, str] | None = None,
        include_dirs: list[str] | None = None,
    ) -> None:
        require()
        host_binary()
        self.scene, self.plan, self.mesh = scene, plan, mesh
        self.defines, self.include_dirs = dict(defines or {}), list(include_dirs or ())
        technique = plan.technique.name or "-"
        self.notes = [
            f"NVIDIA Cg runtime 3.1 (libCg, libCgGL, cgGLRegisterStates), technique "
            f"'{technique}', {len(plan.passes)} pass{'es' if len(plan.passes) != 1 else ''}"
        ]

    def arguments(self, frame: Any, workdir: Path) -> list[str]:
        """The host's command line (less ``-o``/``-depth``) for one frame."""
        scene, effect = self.scene, self.plan.effect
        cam = frame.camera
        w, h = scene.size
        args = ["-fx", str(self.plan.compiled.path), self.plan.technique.name or "-",
                "-size", str(w), str(h), "-clear", *_floats(scene.clear[:3]),
                "-camera", *_floats((cam.fov, cam.near, cam.far, *cam.eye, cam.rotate_y,
                                     cam.rotate_x)),
                "-lookat", *_floats((*cam.center, *cam.up))]  # fmt: skip
        for name, value in self.defines.items():
            args += ["-cgarg", f"-D{name}={value}"]  # `-DX=`: X is nothing, not 1
        for d in self.include_dirs:
            args += ["-cgarg", f"-I{Path(d).resolve()}"]
        for name, instances in self.plan.compiled.connections.items():
            listed = [instances] if isinstance(instances, str) else list(instances)
            args += ["-connect", name, str(len(listed)), *listed]
        values = self.plan.parameter_values(frame.uniforms, None)
        for prm in effect.parameters:
            if prm.name in scene.state:  # --state: the host's cgGLSetStateMatrixParameter
                which, xform = parse_state_binding(scene.state[prm.name])
                args += ["-statematrix", prm.name, which.value, xform.value]
                continue
            entry = sas_entry(prm.semantic)
            if entry is not None and entry.name in SENT_SEMANTICS:
                from cgpy.runtime.host.sas import SasFrame

                sas = SasFrame(cam, w, h, time=frame.index / scene.fps)
                args += ["-param", prm.name, *self._values(sas_value(entry, sas))]
            elif prm.name in frame.uniforms and prm.name in values:
                args += ["-param", prm.name, *self._values(values[prm.name])]
        for k, prm in enumerate(p for p in effect.parameters if p.sampler_state is not None
                                or p.type.startswith("sampler")):  # fmt: skip
            spec = self.plan.texture_for(prm.name, prm.name, scene)
            if spec is None:
                continue
            if not prm.type.lower().startswith("sampler2d"):
                raise error("E3504", f"the effect oracle binds 2D textures only, not "
                            f"'{prm.name}' ({prm.type})")  # fmt: skip
            pam = workdir / f"texture{k}.pam"
            write_pam(pam, load_texture(spec.paths[0]))
            args += ["-sampler", prm.name, str(pam), spec.filter, spec.wrap]
        return args + _mesh_arguments(scene, self.mesh, workdir)

    @staticmethod
    def _values(v: np.ndarray) -> list[str]:
        flat = np.asarray(v, dtype=np.float64).ravel()
        if not 1 <= flat.size <= 256:
            raise error("E3021", "the effect host takes 1 to 256 values a parameter")
        return [str(flat.size), *_floats(flat)]

    def render_result(self, frame: Any) -> RenderResult:
        from PIL import Image

        t0 = time.perf_counter()
        w, h = self.scene.size
        with tempfile.TemporaryDirectory(prefix="cgpy-cg-effect-") as tmp:
            work = Path(tmp)
            out, depth = work / "frame.ppm", work / "depth.f32"
            command = [str(host_binary()), *self.arguments(frame, work), "-o", str(out),
                       "-depth", str(depth)]  # fmt: skip
            if shutil.which("xvfb-run"):
                command = ["xvfb-run", "-a", "-s", XVFB_SCREEN, *command]
            try:
                proc = subprocess.run(command, capture_output=True, text=True, timeout=120)
            except subprocess.TimeoutExpired:
                raise error("E3502", "the Cg effect host took longer than 120 s") from None
            if proc.returncode != 0 or not out.is_file():
                lines = [ln for ln in proc.stderr.strip().splitlines() if ln.strip()]
                head = lines[0] if lines else f"the host exited with status {proc.returncode}"
                raise error("E3502", f"the Cg runtime failed on the effect: {head}", None,
                            *lines[1:30])  # fmt: skip
            with Image.open(out) as im:
                rgb = np.asarray(im.convert("RGB"))[::-1]
            z = np.fromfile(depth, dtype=np.float32).reshape(h, w).astype(np.float64)
        image = np.concatenate([rgb, np.full((h, w, 1), 255, np.uint8)], axis=-1)
        return RenderResult(image=np.ascontiguousarray(image), coverage=z < 1.0, depth=z,
                            backend=self.name, seconds=time.perf_counter() - t0)  # fmt: skip

    def release(self) -> None:
        pass
