"""One effect renderer for both runners: every pass of a technique drawn in order, per frame.

``EffectRenderer`` is the effect's ``SceneBackend`` (``cgpy.runtime.host.renderer``): one runner
per pass, each with the pass's programs and ``RenderState``, all drawing into one target the
first pass clears.  A subclass names how its runners are made and share that target
(``cgpy.runtime.gpu.gl.GPUEffectRenderer``: one ``GLTarget``;
``cgpy.runtime.cpu.runner.CPUEffectRenderer``: one ``Framebuffer``).
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

from cgpy.core.diagnostics import Diagnostic
from cgpy.runtime.assets.meshes import load_mesh
from cgpy.runtime.host.animation import scene_frames
from cgpy.runtime.host.renderer import parse_routing

if TYPE_CHECKING:
    import numpy as np

    from cgpy.runtime.assets.images import Pixels
    from cgpy.runtime.assets.meshes import Mesh
    from cgpy.runtime.host.animation import Frame
    from cgpy.runtime.host.effect import EffectPass, EffectPlan
    from cgpy.runtime.host.params import Bindings
    from cgpy.runtime.host.renderer import RenderResult
    from cgpy.runtime.host.scene import Scene
    from cgpy.runtime.nonfinite import NonFiniteReport


class EffectRenderer:
    """A technique's passes made ready once (programs loaded, mesh routed); frames on demand."""

    backend = ""

    def __init__(self, scene: Scene, plan: EffectPlan, *, mesh: Mesh | None = None) -> None:
        self.scene = scene
        self.plan = plan
        self.mesh = mesh if mesh is not None else load_mesh(scene.mesh)
        routing = parse_routing(scene.attributes)
        self.runners: list[Any] = []
        self.warnings: list[Diagnostic] = list(plan.warnings)
        self.reports: list[NonFiniteReport] = []
        try:
            for p in plan.passes:
                runner = self.make_runner(p)
                self.runners.append(runner)
                self._keep(runner.set_mesh(self.mesh, routing))
            first = next(iter(self.frames()))
            for k in range(len(plan.passes)):
                self._keep(self.pass_bindings(k, first).warnings)
        except BaseException:
            self.release()
            raise

    @property
    def runner(self) -> Any:
        """The first pass's runner (as a scene renderer has one)."""
        return self.runners[0] if self.runners else None

    def _keep(self, warnings: list[Diagnostic]) -> None:
        """Each warning once, though every pass may say it."""
        seen = {(w.code, str(w.message), w.span) for w in self.warnings}
        for w in warnings:
            key = (w.code, str(w.message), w.span)
            if key not in seen:
                seen.add(key)
                self.warnings.append(w)

    def make_runner(self, p: EffectPass) -> Any:
        raise NotImplementedError

    def frames(self) -> Iterator[Frame]:
        return scene_frames(self.scene)

    def pass_bindings(self, index: int, frame: Frame) -> Bindings:
        return self.plan.bindings(index, self.scene, frame, frame.uniforms)

    def bindings(self, frame: Frame) -> Bindings:
        """The first pass's parameters."""
        return self.pass_bindings(0, frame)

    def render(self, frame: Frame) -> np.ndarray:
        """One frame, every pass: (h, w, 4) uint8 RGBA, bottom row first."""
        return self.render_result(frame).image

    def render_pixels(self, frame: Frame) -> Pixels:
        """One frame as ``Pixels`` (bytes, bottom row first)."""
        from cgpy.runtime.assets.images import Pixels

        return Pixels.from_array(self.render(frame))

    def render_result(self, frame: Frame) -> RenderResult:
        raise NotImplementedError

    def release(self) -> None:
        for r in self.runners:
            r.release()
        self.runners = []
