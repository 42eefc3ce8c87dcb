"""A scene's first frame on both runners: the GPU, and the NumPy backend filtering as the GL
driver it is compared with (llvmpipe in CI), for the tests that compare the two."""

from __future__ import annotations

from typing import Any


def first_frames(gl_context: Any, scene: Any) -> tuple[Any, Any]:
    """The GPU's and the CPU's render result of ``scene``'s first frame."""
    from cgpy.backends.numpy.driver_models import model_for_renderer
    from cgpy.runtime.cpu.runner import CPUSceneRenderer
    from cgpy.runtime.gpu.gl import GPUSceneRenderer
    from cgpy.runtime.host.params import compile_programs

    v, f, _ = compile_programs(scene.vertex, scene.fragment)
    gpu = GPUSceneRenderer(scene, v, f, ctx=gl_context)
    model = model_for_renderer(str(gl_context.info["GL_RENDERER"]))
    cpu = CPUSceneRenderer(scene, v, f, mesh=gpu.mesh, gpu_model=model)
    try:
        frame = next(iter(gpu.frames()))
        return gpu.render_result(frame), cpu.render_result(frame)
    finally:
        cpu.release()
        gpu.release()
