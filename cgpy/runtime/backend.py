"""Choosing the backend that draws a scene: ``--backend auto|gpu|numpy``.

``gpu`` is the GLSL backend on OpenGL (``cgpy.runtime.gpu.gl``), ``numpy`` the NumPy backend in the
CPU pipeline (``cgpy.runtime.cpu.runner``); both give the same pixels (``cgpy conform``
measures how nearly).  ``auto``, the default, takes the GPU where an OpenGL context can be
made and the NumPy backend otherwise, and says on stderr which one it used and why.  The NumPy
backend alone runs at another ``--precision`` than the GPU's float32 and records NaN/Inf
sources (``--check``), so under ``auto`` those options choose it; with ``--backend gpu`` they
are usage errors.

``open_renderer(args, scene, vertex, fragment)`` and ``report_check(renderer, output)`` are
what ``cgpy run`` calls; ``choose`` and ``open_scene`` are the same steps for Python callers.
Both renderers offer ``frames()``, ``bindings(frame)``, ``render(frame)`` (bottom row first),
``render_result(frame)`` (a ``cpu_runner.RenderResult`` with coverage and depth),
``warnings``, ``reports`` (check mode) and ``release()``.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import IO, TYPE_CHECKING, Any, Protocol

from cgpy.core.diagnostics import CgError

if TYPE_CHECKING:  # the command line imports this module: keep it light
    import numpy as np

    from cgpy.core.diagnostics import Diagnostic
    from cgpy.runtime.assets.meshes import Mesh
    from cgpy.runtime.cpu.runner import RenderResult
    from cgpy.runtime.host.animation import Frame
    from cgpy.runtime.host.params import Bindings, HostProgram
    from cgpy.runtime.host.scene import Scene
    from cgpy.runtime.nonfinite import NonFiniteReport

BACKENDS = ("auto", "gpu", "numpy")
PRECISION_CHOICES = ("float32", "float64", "float16", "half")
GPU_PRECISION = "float32"


class SceneBackend(Protocol):
    backend: str
    warnings: list[Diagnostic]
    reports: list[NonFiniteReport]

    def frames(self) -> Iterator[Frame]: ...
    def bindings(self, frame: Frame) -> Bindings: ...
    def render(self, frame: Frame) -> np.ndarray: ...
    def render_result(self, frame: Frame) -> RenderResult: ...
    def release(self) -> None: ...


@dataclass
class Choice:
    """The backend to use, why, and (for the GPU) the context already made."""

    name: str  # "gpu" or "numpy"
    why: str
    ctx: Any = None

    def describe(self) -> str:
        return f"backend {self.name} ({self.why})"


def add_backend_options(p: argparse.ArgumentParser) -> None:
    """``--backend``, ``--precision`` and ``--check`` (``cgpy run``)."""
    g = p.add_argument_group("backend")
    g.add_argument(
        "--backend",
        choices=BACKENDS,
        default="auto",
        help="gpu: GLSL on OpenGL; numpy: the NumPy backend on the CPU, the same pixels on any "
        "machine; auto (default): the GPU where an OpenGL context can be made, else NumPy",
    )
    g.add_argument(
        "--precision",
        choices=PRECISION_CHOICES,
        default=None,
        help="NumPy backend arithmetic: float32 (default, as the GPU), float64, float16 "
        "(everything in half), half (Cg's half/fixed in float16, float in float32)",
    )
    g.add_argument(
        "--check",
        action="store_true",
        help="NumPy backend: count the NaN/Inf fragments, print the Cg lines that produced "
        "them first, and write a mask image beside the output (NAME.nonfinite.png)",
    )


def usage_problem(args: argparse.Namespace) -> str | None:
    """Why the backend options contradict each other, or None."""
    backend = getattr(args, "backend", "auto") or "auto"
    precision = getattr(args, "precision", None)
    if backend == "gpu" and precision not in (None, GPU_PRECISION):
        return f"--precision {precision} needs --backend numpy (the GPU computes in float32)"
    if backend == "gpu" and getattr(args, "check", False):
        return "--check needs --backend numpy (the GPU cannot say where a NaN came from)"
    return None


def choose(
    requested: str = "auto",
    *,
    precision: str | None = None,
    check: bool = False,
    create_context: Any = None,
) -> Choice:
    """Decide the backend.  ``gpu`` without an OpenGL context raises the context's CgError."""
    if create_context is None:
        from cgpy.runtime.gpu.gl import create_context
    if requested not in BACKENDS:
        raise ValueError(f"unknown backend {requested!r} ({', '.join(BACKENDS)})")
    if requested == "numpy":
        return Choice("numpy", "as asked")
    if requested == "auto":
        if check:
            return Choice("numpy", "--check needs the NumPy backend")
        if precision not in (None, GPU_PRECISION):
            return Choice("numpy", f"--precision {precision} needs the NumPy backend")
        try:
            ctx = create_context()
        except CgError as e:
            return Choice("numpy", f"no OpenGL context: {e.diagnostics[0].message}")
        return Choice("gpu", f"OpenGL: {renderer_name(ctx)}", ctx)
    ctx = create_context()
    return Choice("gpu", f"OpenGL: {renderer_name(ctx)}", ctx)


def renderer_name(ctx: Any) -> str:
    try:
        return str(ctx.info["GL_RENDERER"])
    except Exception:  # noqa: BLE001 - a context without the query still draws
        return "unknown renderer"


class GPUSceneRenderer:
    """``gl.SceneRenderer`` with ``render_result`` (colour, coverage and depth read back).  The
    context is the process's shared one (``gl.create_context``) unless one is given; neither is
    released here."""

    backend = "gpu"

    def __init__(
        self,
        scene: Scene,
        vertex: HostProgram,
        fragment: HostProgram,
        *,
        ctx: Any = None,
        mesh: Mesh | None = None,
    ) -> None:
        from cgpy.runtime.gpu.gl import SceneRenderer

        self.inner = SceneRenderer(scene, vertex, fragment, ctx=ctx, mesh=mesh)
        self.scene = scene
        self.runner = self.inner.runner
        self.warnings = self.inner.warnings
        self.reports: list[NonFiniteReport] = []

    def frames(self) -> Iterator[Frame]:
        return self.inner.frames()

    def bindings(self, frame: Frame) -> Bindings:
        return self.inner.bindings(frame)

    def render(self, frame: Frame) -> np.ndarray:
        return self.inner.render(frame)

    def render_result(self, frame: Frame) -> RenderResult:
        return gpu_result(self.runner, self.bindings(frame), self.scene.clear)

    def release(self) -> None:
        self.inner.release()


def gpu_result(runner: Any, bindings: Bindings, clear: Sequence[float]) -> RenderResult:
    """Draw with a ``gl.GLRunner`` and read back colour and depth.  Coverage is where the
    depth buffer (cleared to 1, test LESS) was written."""
    import numpy as np

    from cgpy.runtime.cpu.runner import RenderResult

    t0 = time.perf_counter()
    image = runner.render(bindings, clear)
    w, h = runner.size
    raw = runner.fbo.read(attachment=-1, components=1, dtype="f4", alignment=1)
    depth = np.frombuffer(raw, dtype=np.float32).reshape(h, w).astype(np.float64)
    seconds = time.perf_counter() - t0
    return RenderResult(image=image, coverage=depth < 1.0, depth=depth, backend="gpu",
                        seconds=seconds)  # fmt: skip


def open_scene(
    scene: Scene,
    vertex: HostProgram,
    fragment: HostProgram,
    choice: Choice,
    *,
    precision: str | None = None,
    check: bool = False,
    mesh: Mesh | None = None,
) -> SceneBackend:
    """The renderer ``choice`` names, ready to draw ``scene``'s frames."""
    from cgpy.runtime.cpu.runner import CPUSceneRenderer

    if choice.name == "gpu":
        return GPUSceneRenderer(scene, vertex, fragment, ctx=choice.ctx, mesh=mesh)
    return CPUSceneRenderer(
        scene, vertex, fragment, mesh=mesh, precision=precision or GPU_PRECISION, check=check
    )


def open_renderer(
    args: argparse.Namespace,
    scene: Scene,
    vertex: HostProgram,
    fragment: HostProgram,
    *,
    prog: str = "cgpy run",
    stream: IO[str] | None = None,
) -> SceneBackend:
    """``cgpy run``'s renderer from its options; under ``auto`` says on stderr which it is."""
    requested = getattr(args, "backend", "auto") or "auto"
    precision = getattr(args, "precision", None)
    check = bool(getattr(args, "check", False))
    choice = choose(requested, precision=precision, check=check)
    if requested == "auto":
        print(f"{prog}: {choice.describe()}", file=stream or sys.stderr)
    return open_scene(scene, vertex, fragment, choice, precision=precision, check=check)


def report_check(
    renderer: SceneBackend, output: str, *, stream: IO[str] | None = None
) -> NonFiniteReport | None:
    """After ``cgpy run --check``: print the report and write the mask beside ``output``."""
    from cgpy.runtime.assets.images import write_png
    from cgpy.runtime.nonfinite import mask_path, merge

    report = merge(renderer.reports)
    if report is None:
        return None
    path = mask_path(output)
    write_png(path, report.mask_image())
    out = stream or sys.stdout
    print(report.summary(), file=out)
    print(f"wrote {path} (NaN red, +Inf yellow, -Inf blue, finite grey)", file=out)
    return report
