"""The NumPy backend against the GPU on geometry programs: the toolkit's, drawn on the teapot.

Both runners assemble the same primitives from the mesh (``runtime.host.primitives``), run the
geometry program, and rasterise what it emits; the pictures must agree pixel for pixel but
for a few pixels of depth ties (shadow-volume quads projected to infinity meet at w = 0).
Besides the toolkit's programs, programs of cgpy's own take every input primitive: LINE (a
wireframe of quads), POINT (a sprite per vertex, coloured by PRIMITIVEID) and TRIANGLE with
``restartStrip``.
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


#: programs of cgpy's own: every input primitive, strips restarted, PRIMITIVEID
OWN = """
void vmain(float4 p : POSITION, float3 n : NORMAL, uniform float4x4 mvp,
           out float4 o : POSITION, out float4 c : COLOR) { o = mul(mvp, p); c = float4(n, 1); }

float4 fmain(float4 c : COLOR) : COLOR { return abs(c); }

// each edge of the mesh as a thin quad: a wireframe
LINE TRIANGLE_OUT void wire(AttribArray<float4> p : POSITION, AttribArray<float4> c : COLOR,
                            uniform float width)
{
  float2 d = normalize(p[1].xy / p[1].w - p[0].xy / p[0].w);
  float4 side = float4(-d.y, d.x, 0, 0) * width;
  emitVertex(p[0] - side * p[0].w : POSITION, c[0] : COLOR);
  emitVertex(p[0] + side * p[0].w : POSITION, c[0] : COLOR);
  emitVertex(p[1] - side * p[1].w : POSITION, c[1] : COLOR);
  emitVertex(p[1] + side * p[1].w : POSITION, c[1] : COLOR);
}

// a square at each vertex, coloured by the primitive's number
POINT TRIANGLE_OUT void sprites(AttribArray<float4> p : POSITION, float id : PRIMITIVEID,
                                uniform float size)
{
  float4 colour = float4(frac(id * 0.618), frac(id * 0.377), 0.4, 1);  // 0.5 would be an 8-bit tie
  for (int k = 0; k < 4; k++) {
    float2 corner = float2(k % 2, k / 2) * 2 - 1;
    emitVertex(p[0] + float4(corner * size * p[0].w, 0, 0) : POSITION, colour : COLOR);
  }
}

// each triangle as three separate slivers (restartStrip between them)
TRIANGLE void slivers(AttribArray<float4> p : POSITION, AttribArray<float4> c : COLOR)
{
  float4 m = (p[0] + p[1] + p[2]) / 3;
  for (int i = 0; i < 3; i++) {
    emitVertex(m : POSITION, c[i] : COLOR);
    emitVertex(lerp(p[i], m, 0.2) : POSITION, c[i] : COLOR);
    emitVertex(lerp(p[(i + 1) % 3], m, 0.2) : POSITION, c[(i + 1) % 3] : COLOR);
    restartStrip();
  }
}
"""

#: name: (uniforms, most differing pixels at 256x256: measured 0, 0 and 3 on llvmpipe)
OWN_CASES = {
    "wire": ({"width": (0.004,)}, 0),
    "sprites": ({"size": (0.01,)}, 0),
    "slivers": ({}, 8),
}


def _render(name: str, backend: str, size: int, ctx, tmp: Path | None = None) -> np.ndarray:
    from cgpy.runtime.backend import Choice, open_scene

    if name in OWN_CASES:
        assert tmp is not None
        own = tmp / "own.cg"
        own.write_text(OWN)
        p, v, f, g = str(own), "vmain", "fmain", name
        uniforms, state = OWN_CASES[name][0], {"mvp": "MODELVIEW_PROJECTION"}
    else:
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


def _case(name: str, size: int, ctx, tmp: Path | None = None) -> None:
    if name not in OWN_CASES and not ADV.is_dir():
        pytest.skip("the Cg Toolkit's examples are not installed (Debian: nvidia-cg-toolkit)")
    gpu = _render(name, "gpu", size, ctx, tmp).astype(int)
    cpu = _render(name, "numpy", size, ctx, tmp).astype(int)
    most = OWN_CASES[name][1] if name in OWN_CASES else CASES[name][-1]
    assert (gpu != cpu).any(axis=2).sum() <= most
    # the geometry program drew something: not only the clear colour
    assert (cpu[..., :3] != cpu[0, 0, :3]).any(axis=2).sum() > size * size // 20


def test_shrinky_matches_the_gpu(gl_context) -> None:
    _case("shrinky", 96, gl_context)


def test_every_input_primitive_matches_the_gpu(gl_context, tmp_path: Path) -> None:
    _case("slivers", 64, gl_context, tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(CASES))
def test_toolkit_geometry_programs_match_the_gpu(name: str, gl_context) -> None:
    _case(name, 256, gl_context)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(OWN_CASES))
def test_lines_points_and_restarts_match_the_gpu(name: str, gl_context, tmp_path: Path) -> None:
    _case(name, 256, gl_context, tmp_path)
