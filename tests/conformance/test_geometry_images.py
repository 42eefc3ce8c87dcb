"""The NumPy backend against the GPU on geometry programs: the toolkit's, drawn on the teapot.

Both runners assemble the same primitives from the mesh (``runtime.host.primitives``), run the
geometry program, and rasterise what it emits; the pictures must agree pixel for pixel but
for a few pixels of depth ties (shadow-volume quads projected to infinity meet at w = 0).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cgpy.runtime.host.params import compile_programs
from cgpy.runtime.host.scene import Scene

ADV = Path("/usr/share/doc/nvidia-cg-doc/examples/OpenGL/advanced")

CASES = {
    # name: (file, vertex, fragment, geometry, uniforms, state, most differing pixels)
    "shrinky": ("gs_shrinky/gs_shrinky.cg", "vertex_passthru", "fragment_passthru",
                "triangle_shrinky", {"shrinkFactor": (0.3,)}, {}, 0),
    "passthru": ("gs_simple/gs_simple.cg", "vertex_passthru", "fragment_passthru",
                 "geometry_passthru", {}, {}, 0),
    "shadow_volume": ("gs_md2render/gs_md2shadowvol.cg", "md2shadowvol_vertex",
                      "md2shadowvol_fragment", "md2shadowvol_geometry",
                      {"lightPosition": (2.0, 3.0, 4.0), "keyFrameBlend": (0.0,)},
                      {"modelViewProj": "MODELVIEW_PROJECTION"}, 40),
}  # fmt: skip


def _render(name: str, backend: str, size: int, ctx) -> np.ndarray:
    from cgpy.runtime.backend import Choice, open_scene

    path, v, f, g, uniforms, state, _ = CASES[name]
    p = str(ADV / path)
    scene = Scene(vertex=p, fragment=p, size=(size, size), uniforms=uniforms, state=state)
    vertex, fragment, _w = compile_programs(p, p, v, f, geometry_path=p, geometry_entry=g)
    choice = Choice(backend, "test", ctx if backend == "gpu" else None)
    renderer = open_scene(scene, vertex, fragment, choice)
    try:
        return renderer.render(next(iter(renderer.frames())))
    finally:
        renderer.release()


def _case(name: str, size: int, ctx) -> None:
    if not ADV.is_dir():
        pytest.skip("the Cg Toolkit's examples are not installed (Debian: nvidia-cg-toolkit)")
    gpu = _render(name, "gpu", size, ctx).astype(int)
    cpu = _render(name, "numpy", size, ctx).astype(int)
    assert (gpu != cpu).any(axis=2).sum() <= CASES[name][-1]
    # the geometry program drew something: not only the clear colour
    assert (cpu[..., :3] != cpu[0, 0, :3]).any(axis=2).sum() > size * size // 20


def test_shrinky_matches_the_gpu(gl_context) -> None:
    _case("shrinky", 96, gl_context)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(CASES))
def test_toolkit_geometry_programs_match_the_gpu(name: str, gl_context) -> None:
    _case(name, 256, gl_context)
