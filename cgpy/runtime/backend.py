"""Choosing the backend that draws a scene, and opening its renderer.

``gpu`` is the GLSL backend on OpenGL (``cgpy.runtime.gpu.gl``), ``numpy`` the NumPy backend in the
CPU pipeline (``cgpy.runtime.cpu.runner``); both give the same pixels (``cgpy conform``
measures how nearly).  ``auto``, the default, takes the GPU where an OpenGL context can be
made and the NumPy backend otherwise.  The NumPy backend alone runs at another precision than
the GPU's float32 and records NaN/Inf sources (check mode), so under ``auto`` those options
choose it; with ``gpu`` they contradict each other (``RenderOptions.conflict``).

``open_renderer(options, scene, vertex, fragment)`` is what ``cgpy run`` calls: the options
are a ``cgpy.runtime.options.RenderOptions``, quality preset included; what it has to say
(which backend ``auto`` chose, and why) goes to ``tell`` as ``Worded`` messages, for the
caller to word and print.  ``choose``, ``open_scene`` and ``open_config`` are the steps.
Every renderer (``cgpy.runtime.host.renderer.SceneRenderer``, or ``refine.Supersampled`` over
one) offers ``frames()``, ``bindings(frame)``, ``render(frame)`` (bottom row first),
``render_result(frame)`` (a ``RenderResult`` with coverage and depth), ``warnings``,
``reports`` (check mode) and ``release()``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from cgpy.core.dataclass import dataclass
from cgpy.core.diagnostics import CgError
from cgpy.runtime.options import BACKENDS, GPU_PRECISION, RenderOptions, Worded

if TYPE_CHECKING:  # the command line imports this module: keep it light
    from cgpy.runtime.assets.meshes import Mesh
    from cgpy.runtime.host.effect import EffectPlan
    from cgpy.runtime.host.params import HostProgram
    from cgpy.runtime.host.renderer import SceneBackend
    from cgpy.runtime.host.scene import Scene


@dataclass
class Choice:
    """The backend to use, why, and (for the GPU) the context already made."""

    name: str  # "gpu" or "numpy"
    why: str  # a Worded message where it names options
    ctx: Any = None

    def describe(self) -> Worded:
        return Worded("backend {choice} ({why})", choice=self.name, why=self.why)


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
            return Choice("numpy", Worded("{check} needs the NumPy backend"))
        if precision not in (None, GPU_PRECISION):
            return Choice(
                "numpy", Worded("{precision} {value} needs the NumPy backend", value=precision)
            )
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


def open_scene(
    scene: Scene,
    vertex: HostProgram | None,
    fragment: HostProgram | None,
    choice: Choice,
    *,
    precision: str | None = None,
    check: bool = False,
    mesh: Mesh | None = None,
    gpu_model: str | None = None,
    effect: EffectPlan | None = None,
) -> SceneBackend:
    """The renderer ``choice`` names, ready to draw ``scene``'s frames; ``gpu_model``: the
    NumPy backend's driver model (``cgpy.backends.numpy.driver_models``; None: llvmpipe's).
    With ``effect`` it draws the technique's passes (``vertex`` and ``fragment`` unused)."""
    model = gpu_model if gpu_model not in (None, "auto") else "llvmpipe"
    if effect is not None:
        return _open_effect(scene, effect, choice, precision, check, mesh, model)
    assert vertex is not None and fragment is not None
    if choice.name == "gpu":
        from cgpy.runtime.gpu.gl import GPUSceneRenderer

        return GPUSceneRenderer(scene, vertex, fragment, ctx=choice.ctx, mesh=mesh)
    from cgpy.runtime.cpu.runner import CPUSceneRenderer

    return CPUSceneRenderer(
        scene,
        vertex,
        fragment,
        mesh=mesh,
        precision=precision or GPU_PRECISION,
        check=check,
        gpu_model=model,
    )


def _open_effect(
    scene: Scene,
    effect: EffectPlan,
    choice: Choice,
    precision: str | None,
    check: bool,
    mesh: Mesh | None,
    model: str,
) -> SceneBackend:
    if choice.name == "gpu":
        from cgpy.runtime.gpu.gl import GPUEffectRenderer

        return GPUEffectRenderer(scene, effect, ctx=choice.ctx, mesh=mesh)
    from cgpy.runtime.cpu.runner import CPUEffectRenderer

    return CPUEffectRenderer(scene, effect, mesh=mesh, precision=precision or GPU_PRECISION,
                             check=check, gpu_model=model)  # fmt: skip


def open_config(
    scene: Scene,
    vertex: HostProgram | None,
    fragment: HostProgram | None,
    choice: Choice,
    *,
    subdivisions: int | None = None,
    spp: int = 1,
    precision: str | None = None,
    check: bool = False,
    mesh: Mesh | None = None,
    gpu_model: str | None = None,
    effect: EffectPlan | None = None,
) -> SceneBackend:
    """A renderer for ``scene`` on the backend ``choice`` names, at the given refinement:
    the teapot at ``subdivisions`` per patch, ``spp`` = k² samples per pixel (drawn at k× the
    size, box-filtered back: ``refine.Supersampled``).  ``mesh`` (already built) wins over
    ``subdivisions``."""
    from cgpy.runtime.refine import Supersampled, samples_factor, teapot_mesh

    k = samples_factor(spp)
    w, h = scene.size
    large = scene.with_overrides(size=(w * k, h * k)) if k > 1 else scene
    if mesh is None:
        mesh = teapot_mesh(scene, subdivisions)
    inner = open_scene(large, vertex, fragment, choice, precision=precision, check=check,
                       mesh=mesh, gpu_model=gpu_model, effect=effect)  # fmt: skip
    return Supersampled(inner, k, scene) if k > 1 else inner


def open_renderer(
    options: RenderOptions,
    scene: Scene,
    vertex: HostProgram | None,
    fragment: HostProgram | None,
    *,
    tell: Callable[[Worded], None] | None = None,
    create_context: Any = None,
    effect: EffectPlan | None = None,
) -> SceneBackend:
    """The renderer ``options`` ask for.  Under ``auto`` it tells which backend it chose and
    why.  A quality preset (``cgpy.runtime.quality``) sets the teapot's subdivisions, the
    samples per pixel and, on the NumPy backend, its precision unless ``options.precision``
    says otherwise (under ``auto`` a float64 preset so chooses the NumPy backend)."""
    from cgpy.runtime.quality import PRESETS

    say = tell or (lambda message: None)
    preset = PRESETS[options.quality] if options.quality is not None else None
    precision = options.precision
    if (
        preset is not None
        and precision is None
        and preset.precision != GPU_PRECISION
        and options.backend != "gpu"
    ):
        precision = preset.precision
    choice = choose(
        options.backend, precision=precision, check=options.check, create_context=create_context
    )
    if options.backend == "auto":
        say(choice.describe())
    model = options.gpu_model
    # the driver model shapes only the NumPy backend's arithmetic: where the GPU draws it is
    # unused, and its module imports NumPy
    if model == "auto" and choice.ctx is not None and choice.name != "gpu":
        from cgpy.backends.numpy.driver_models import model_for_renderer

        model = model_for_renderer(renderer_name(choice.ctx))
    if preset is None:
        return open_scene(scene, vertex, fragment, choice, precision=precision,
                          check=options.check, gpu_model=model,
                          effect=effect)  # fmt: skip
    if choice.name == "gpu" and preset.precision != GPU_PRECISION:
        say(Worded("{quality} {value}: the GPU computes in float32, not {wanted}",
                   value=preset.name, wanted=preset.precision))  # fmt: skip
    return open_config(scene, vertex, fragment, choice, subdivisions=preset.subdivisions,
                       spp=preset.spp, precision=precision, check=options.check,
                       gpu_model=model, effect=effect)  # fmt: skip
