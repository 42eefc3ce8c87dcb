"""NVIDIA's Cg Toolkit as a judge of cgpy: two oracles that draw a scene the reference way.

``cg-runtime``
    The real Cg runtime (libCg + libCgGL, profiles arbvp1/arbfp1) on OpenGL with GLUT under
    Xvfb, as the lab's host ran it (``cgpy.oracle.cg_runtime``).
``cgc-glsl``
    NVIDIA's own translation: ``cgc -profile glslv/glslf -po version=150`` drawn with moderngl
    from the same inputs cgpy's GPU runner uses (``cgpy.oracle.cgc_glsl``).

``cg-runtime`` also judges RetroArch shader chains: ``cgpy.oracle.cg_chain.CgChainOracle``
draws a ``ChainSpec`` with the Cg runtime as RetroArch's Cg and GL drivers do (``cgpy conform
PRESET.cgp --input F.png --oracle cg-runtime``; docs/retroarch.md).

``open_oracle(name, scene)`` gives a renderer with ``render_result(frame)`` (a
``cgpy.runtime.host.renderer.RenderResult``: image, coverage, depth, bottom row first),
``notes`` and ``release()``; ``render_with_oracle(name, scene)`` draws one frame.  Both raise
``CgError`` E3501 saying what to install when the toolkit, gcc or Xvfb is missing.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Protocol

from cgpy.core.diagnostics import error

ORACLES = ("cg-runtime", "cgc-glsl")


class Oracle(Protocol):
    name: str
    notes: list[str]

    def render_result(self, frame: Any) -> Any: ...
    def release(self) -> None: ...


def unavailable_reason(name: str) -> str | None:
    """None when oracle ``name`` can run here, else what is missing."""
    if name == "cg-runtime":
        from cgpy.oracle.cg_runtime import unavailable_reason as why
    elif name == "cgc-glsl":
        from cgpy.oracle.cgc_glsl import unavailable_reason as why
    else:
        raise ValueError(f"unknown oracle {name!r} (one of {', '.join(ORACLES)})")
    return why()


def open_oracle(
    name: str,
    scene: Any,
    *,
    ctx: Any = None,
    mesh: Any = None,
    defines: Mapping[str, str] | None = None,
    include_dirs: Sequence[str] | None = None,
    effect: Any = None,
) -> Oracle:
    """The oracle ``name`` made ready to draw ``scene`` (a ``cgpy.runtime.host.scene.Scene``).
    ``ctx`` is the moderngl context for ``cgc-glsl`` (the shared one by default); ``mesh`` a loaded
    ``Mesh`` to reuse.  ``defines``/``include_dirs`` are the compiler's ``-D``/``-I``.  With
    ``effect`` (a ``cgpy.runtime.host.effect.EffectPlan``) the Cg runtime draws the technique
    through its effect API (``cgpy.oracle.cg_effect``)."""
    if effect is not None:
        if name != "cg-runtime":
            raise error("E3504", f"the {name} oracle draws a vertex/fragment pair, not an "
                        "effect: use --oracle cg-runtime")  # fmt: skip
        from cgpy.oracle.cg_effect import CgEffectOracle

        return CgEffectOracle(scene, effect, mesh=mesh, defines=dict(defines or {}),
                              include_dirs=list(include_dirs or ()))  # fmt: skip
    if name == "cg-runtime":
        from cgpy.oracle.cg_runtime import CgRuntimeOracle

        return CgRuntimeOracle(scene, mesh=mesh, defines=defines, include_dirs=include_dirs)
    if name == "cgc-glsl":
        from cgpy.oracle.cgc_glsl import CgcGlslOracle

        return CgcGlslOracle(scene, ctx=ctx, mesh=mesh, defines=defines, include_dirs=include_dirs)
    raise error("E3503", f"unknown oracle '{name}' (one of {', '.join(ORACLES)})")


def render_with_oracle(name: str, scene: Any, frame: Any = None, **options: Any) -> Any:
    """One frame of ``scene`` (its first by default) drawn by oracle ``name``: a
    ``RenderResult`` with ``image`` (h, w, 4) uint8, ``coverage`` and ``depth``, bottom row
    first."""
    from cgpy.runtime.host.animation import frames

    if frame is None:
        frame = next(
            iter(frames(scene.camera, scene.uniforms, scene.frames, scene.spin, scene.orbit_light))
        )
    oracle = open_oracle(name, scene, **options)
    try:
        return oracle.render_result(frame)
    finally:
        oracle.release()
