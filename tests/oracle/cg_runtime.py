"""The real Cg runtime as an oracle: build ``cg_runtime_host.c`` and render scenes with it.

``render_scene(path)`` reads a cgpy scene file (the team's TOML schema) on its own, without
cgpy's scene code, so a misreading there shows up as a difference, and has NVIDIA's libCg and
libCgGL render it through the ARB profiles on Mesa under Xvfb, with GLUT's own teapot.
``OracleUnavailable`` says what is missing (gcc, the Cg Toolkit, freeglut, xvfb-run).
"""

from __future__ import annotations

import hashlib
import math
import shutil
import subprocess
import tempfile
import tomllib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image

HERE = Path(__file__).resolve().parent
SOURCE = HERE / "cg_runtime_host.c"
LIBS = ["-lCgGL", "-lCg", "-lglut", "-lGLU", "-lGL", "-lm"]
HEADERS = [Path("/usr/include/Cg/cgGL.h"), Path("/usr/include/GL/glut.h")]
DEFAULT_CLEAR = (0.0, 0.0, 0.3)
DEFAULT_CAMERA = {"eye": (0.0, 0.0, 4.0), "fov": 45.0, "near": 1.0, "far": 100.0}
XVFB_SCREEN = "-screen 0 2048x2048x24"


class OracleUnavailable(RuntimeError):
    """The Cg runtime oracle cannot run here; the message says why."""


class OracleFailed(RuntimeError):
    """The host ran and failed (a Cg compile error, a GL error): stderr is the message."""


def unavailable_reason() -> str | None:
    """None when the oracle can run, else what is missing."""
    if shutil.which("gcc") is None:
        return "gcc is not installed"
    for header in HEADERS:
        if not header.is_file():
            return f"{header} is missing (Cg Toolkit / freeglut development files)"
    if shutil.which("xvfb-run") is None:
        return "xvfb-run is not installed (package xvfb)"
    return None


def host_binary() -> Path:
    """The compiled host, built once per version of its source into the temp directory."""
    reason = unavailable_reason()
    if reason:
        raise OracleUnavailable(reason)
    digest = hashlib.sha256(SOURCE.read_bytes()).hexdigest()[:16]
    binary = Path(tempfile.gettempdir()) / f"cgpy-oracle-{digest}" / "cg_runtime_host"
    if binary.is_file():
        return binary
    binary.parent.mkdir(parents=True, exist_ok=True)
    tmp = binary.with_suffix(".tmp")
    proc = subprocess.run(
        ["gcc", "-O1", "-Wall", "-o", str(tmp), str(SOURCE), *LIBS],
        capture_output=True,
        text=True,
    )
    if proc.returncode != 0:
        raise OracleUnavailable(f"building the Cg runtime host failed:\n{proc.stderr}")
    tmp.replace(binary)
    return binary


def _vector(value: Any) -> list[float]:
    if isinstance(value, bool):
        return [1.0 if value else 0.0]
    if isinstance(value, int | float):
        return [float(value)]
    flat: list[float] = []
    for item in value:
        flat.extend(_vector(item))
    return flat


def _orbit(v: list[float], degrees: float) -> list[float]:
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return [c * v[0] - s * v[1], s * v[0] + c * v[1], *v[2:]]


def _ppm(image: Path, directory: Path) -> Path:
    out = directory / (hashlib.sha256(str(image).encode()).hexdigest()[:12] + ".ppm")
    Image.open(image).convert("RGB").save(out)
    return out


def scene_arguments(
    scene_path: str | Path, frame: int = 0, workdir: Path | None = None
) -> list[str]:
    """The host's command line for one frame of a scene (textures converted into workdir)."""
    scene_path = Path(scene_path).resolve()
    base = scene_path.parent
    data = tomllib.loads(scene_path.read_text())
    workdir = workdir or Path(tempfile.mkdtemp(prefix="cg-oracle-"))
    cam = {**DEFAULT_CAMERA, **data.get("camera", {})}
    anim = data.get("animation", {})
    rotate_y = float(cam.get("rotate_y", 0.0)) + float(anim.get("spin", 0.0)) * frame
    size = data.get("size", [512, 512])
    args = [
        "-vp", str(base / data["vertex"]), data.get("vertex_entry", "main"),
        "-fp", str(base / data["fragment"]), data.get("fragment_entry", "main"),
        "-size", str(size[0]), str(size[1]),
        "-clear", *(repr(float(c)) for c in data.get("clear", DEFAULT_CLEAR)[:3]),
        "-camera", repr(float(cam["fov"])), repr(float(cam["near"])), repr(float(cam["far"])),
        *(repr(float(e)) for e in cam["eye"]),
        repr(rotate_y), repr(float(cam.get("rotate_x", 0.0))),
        "-mesh", data.get("mesh", "teapot"),
    ]  # fmt: skip
    for name, spec in data.get("state", {}).items():
        matrix, _, xform = spec.partition(":")
        args += ["-state", name, matrix, xform or "IDENTITY"]
    normalize = set(data.get("normalize", []))
    for name, value in data.get("uniforms", {}).items():
        v = _vector(value)
        if anim.get("orbit_light") == name:
            v = _orbit(v, 360.0 * frame / int(anim.get("frames", 1)))
        if name in normalize:
            length = math.sqrt(sum(x * x for x in v))
            v = [x / length for x in v] if length > 0 else v
        args += ["-uniform", name, str(len(v)), *(repr(x) for x in v)]
    for name, spec in data.get("textures", {}).items():
        image, filt = (
            (spec, "linear")
            if isinstance(spec, str)
            else (spec["image"], spec.get("filter", "linear"))
        )
        args += ["-texture", name, str(_ppm(base / image, workdir)), filt]
    for semantic, source in data.get("attributes", {}).items():
        args += ["-attribute", semantic, source]
    return args


def run_host(arguments: Sequence[str], timeout: float = 120.0) -> np.ndarray:
    """Run the host with ``arguments`` (no ``-o``); the image as (H, W, 3) uint8, top row first."""
    binary = host_binary()
    with tempfile.TemporaryDirectory(prefix="cg-oracle-out-") as tmp:
        out = Path(tmp) / "frame.ppm"
        proc = subprocess.run(
            ["xvfb-run", "-a", "-s", XVFB_SCREEN, str(binary), *arguments, "-o", str(out)],
            capture_output=True,
            text=True,
            timeout=timeout,
        )
        if proc.returncode != 0 or not out.is_file():
            raise OracleFailed(proc.stderr.strip() or f"host exited with {proc.returncode}")
        return np.asarray(Image.open(out).convert("RGB"))


def render_scene(scene_path: str | Path, frame: int = 0) -> np.ndarray:
    """One frame of a scene, rendered by the real Cg runtime."""
    with tempfile.TemporaryDirectory(prefix="cg-oracle-tex-") as tmp:
        return run_host(scene_arguments(scene_path, frame, Path(tmp)))
