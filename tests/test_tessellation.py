"""Tessellation programs: the gp5tcp/gp5tep syntax, GLSL 400 control and evaluation shaders
that glslangValidator passes, a draw on the GPU runner, and the NumPy backend's refusal."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import cgpy
from cgpy.core.diagnostics import CgError
from cgpy.ir import nodes as ir

TESS = Path("/usr/share/doc/nvidia-cg-doc/examples/OpenGL/tessellation")
#: the toolkit's tessellation programs: (file, entry, stage, patch, domain)
TOOLKIT = [
    ("tess_simple/tess_simple.cg", "main", "tess-control", 4, ""),
    ("tess_simple/tess_simple.cg", "main", "tess-eval", 4, "quads"),
    ("tess_bezier/tess_bezier.cg", "main", "tess-control", 16, ""),
    ("tess_bezier/tess_bezier.cg", "main", "tess-eval", 16, "quads"),
    ("pn_triangles/pn_triangles_tcp.cg", "main", "tess-control", 3, ""),
    ("pn_triangles/pn_triangles_tep.cg", "main", "tess-eval", 3, "triangles"),
    ("phong_tess/phong_tess_tcp.cg", "main", "tess-control", 3, ""),
    ("phong_tess/phong_tess_tep.cg", "main", "tess-eval", 3, "triangles"),
    ("quad_tri_bezier/quad_tri_bezier.cg", "mainQuadTC", "tess-control", 16, ""),
    ("quad_tri_bezier/quad_tri_bezier.cg", "mainQuadTE", "tess-eval", 16, "quads"),
    ("quad_tri_bezier/quad_tri_bezier.cg", "mainTriTC", "tess-control", 10, ""),
    ("quad_tri_bezier/quad_tri_bezier.cg", "mainTriTE", "tess-eval", 10, "triangles"),
]

VERTEX = """
void main(float4 p : POSITION, float3 n : NORMAL, out float4 o : POSITION,
          out float3 on : TEXCOORD0)
{ o = p; on = n; }
"""
CONTROL = """
gp5tcp PATCH_3
void main(in int id : CONTROLPOINT_ID, in AttribArray<float4> p : POSITION,
          in AttribArray<float3> n : TEXCOORD0,
          out float4 op : POSITION, out float3 on : TEXCOORD0,
          out float outer[3] : EDGETESS, out float inner[2] : INNERTESS, uniform float level)
{
  op = p[id]; on = n[id];
  outer[0] = level; outer[1] = level; outer[2] = level; inner[0] = level; inner[1] = level;
}
"""
EVALUATION = """
gp5tep TRIANGLES PATCH_3 ORDER_CCW
void main(in float3 uvw : TESSCOORD, in AttribArray<float4> p : POSITION,
          in AttribArray<float3> n : TEXCOORD0, uniform float4x4 mvp,
          out float4 o : POSITION, out float4 c : COLOR)
{
  [precise] float4 q = uvw.x * p[0] + uvw.y * p[1] + uvw.z * p[2];
  float3 nn = normalize(uvw.x * n[0] + uvw.y * n[1] + uvw.z * n[2]);
  q.xyz += 0.05 * nn * sin(40 * q.y);
  o = mul(mvp, q);
  c = float4(uvw, 1);
}
"""
FRAGMENT = "float4 main(float4 c : COLOR) : COLOR { return c; }"


def test_control_program_glsl() -> None:
    p = cgpy.compile(CONTROL, stage="tess-control")
    assert p.ir.primitives is not None and p.ir.primitives.output_vertices == 3
    text = p.glsl
    assert text.startswith("#version 400 core\nlayout(vertices = 3) out;")
    assert "gl_TessLevelOuter[2] = " in text and "gl_TessLevelInner[1] = " in text
    assert "gl_out[gl_InvocationID].gl_Position = " in text
    assert "cg_tc_TEXCOORD0[gl_InvocationID] = " in text and "in vec4 cg_gs_TEXCOORD0[];" in text


def test_evaluation_program_glsl() -> None:
    p = cgpy.compile(EVALUATION, stage="tess-eval")
    text = p.glsl
    assert "layout(triangles, equal_spacing, ccw) in;" in text  # SPACE_EQUAL is the default
    assert "vec4(gl_TessCoord, 1.0)" in text and "in vec4 cg_tc_TEXCOORD0[];" in text
    assert "out vec4 cg_COLOR0;" in text  # what the fragment program reads


def test_one_file_defines_main_for_each_stage() -> None:
    both = CONTROL + EVALUATION
    assert cgpy.compile(both, stage="tess-control").stage is ir.Stage.TESS_CONTROL
    assert cgpy.compile(both, stage="tess-eval").ir.primitives.domain == "triangles"


def test_the_defaults_are_the_references() -> None:
    text = "gp5tep QUADS PATCH_4 void main(float2 uv : UV, AttribArray<float4> p : POSITION,\n" \
        "out float4 o : POSITION) { o = lerp(p[0], p[3], uv.x); }"  # fmt: skip
    prims = cgpy.compile(text).ir.primitives
    assert (prims.partitioning, prims.winding) == ("equal_spacing", "cw")


def test_precise_is_reserved() -> None:
    # cgc: `float precise = 1;` is a syntax error (precise is a reserved word)
    with pytest.raises(CgError) as info:
        cgpy.compile("float4 main() : COLOR { float precise = 1; return precise; }")
    assert info.value.diagnostics[0].code == "E0013"


def test_the_numpy_backend_refuses_tessellation() -> None:
    from cgpy.backends.numpy.backend import load

    with pytest.raises(CgError) as info:
        load(cgpy.compile(CONTROL, stage="tess-control").ir)
    d = info.value.diagnostics[0]
    assert d.code == "E2106" and d.span is not None and d.span.line == 3


@pytest.mark.skipif(not TESS.is_dir(), reason="the Cg Toolkit's examples are not installed")
@pytest.mark.parametrize(("path", "entry", "stage", "patch", "domain"), TOOLKIT)
def test_toolkit_tessellation_programs(
    path: str, entry: str, stage: str, patch: int, domain: str, tmp_path: Path
) -> None:
    p = cgpy.compile(TESS / path, entry=entry, stage=stage)
    assert (p.ir.primitives.vertices, p.ir.primitives.domain) == (patch, domain)
    validator = shutil.which("glslangValidator")
    if validator is None:
        pytest.skip("glslangValidator is not installed (CI installs glslang-tools)")
    shader = tmp_path / ("s.tesc" if stage == "tess-control" else "s.tese")
    shader.write_text(p.glsl)
    result = subprocess.run([validator, str(shader)], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout


def test_a_tessellated_teapot_draws_on_the_gpu(gl_context, tmp_path: Path) -> None:
    from cgpy.runtime.backend import Choice, open_scene
    from cgpy.runtime.host.params import compile_programs
    from cgpy.runtime.host.scene import Scene

    paths = {}
    for name, text in {"v": VERTEX, "tc": CONTROL, "te": EVALUATION, "f": FRAGMENT}.items():
        paths[name] = str(tmp_path / f"{name}.cg")
        Path(paths[name]).write_text(text)
    vertex, fragment, _ = compile_programs(
        paths["v"], paths["f"], tess_paths=(paths["tc"], paths["te"])
    )

    def draw(level: float) -> np.ndarray:
        scene = Scene(vertex=paths["v"], fragment=paths["f"], size=(96, 96),
                      uniforms={"level": (level,)}, state={"mvp": "MODELVIEW_PROJECTION"})
        renderer = open_scene(scene, vertex, fragment, Choice("gpu", "test", gl_context))
        try:
            return renderer.render(next(iter(renderer.frames())))
        finally:
            renderer.release()

    coarse, fine = draw(1.0), draw(6.0)
    drawn = (coarse[..., :3] != coarse[0, 0, :3]).any(axis=2)
    assert drawn.sum() > 96 * 96 // 10
    # the evaluation program displaces what the levels subdivide: at level 6 the ridges are
    # there, at level 1 only the patch corners move (and the colours, the tessellation
    # coordinates, span smaller triangles)
    changed = (fine != coarse).any(axis=2)
    assert changed.sum() > drawn.sum() // 4


def test_the_cpu_runner_refuses_tessellation(tmp_path: Path) -> None:
    from cgpy.runtime.cpu.runner import CPURunner
    from cgpy.runtime.host.params import compile_programs

    paths = {}
    for name, text in {"v": VERTEX, "tc": CONTROL, "te": EVALUATION, "f": FRAGMENT}.items():
        paths[name] = str(tmp_path / f"{name}.cg")
        Path(paths[name]).write_text(text)
    vertex, fragment, _ = compile_programs(
        paths["v"], paths["f"], tess_paths=(paths["tc"], paths["te"])
    )
    with pytest.raises(CgError) as info:
        CPURunner(vertex, fragment, (8, 8))
    assert info.value.diagnostics[0].code == "E2106"


#: cgc's profile for each stage
_PROFILES = {
    "vertex": "glslv",
    "fragment": "glslf",
    "geometry": "glslg",
    "tess-control": "gp5tcp",
    "tess-eval": "gp5tep",
}


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (NVIDIA Cg Toolkit) is not installed")
@pytest.mark.skipif(not TESS.is_dir(), reason="the Cg Toolkit's examples are not installed")
def test_every_entry_cgc_accepts_in_the_toolkits_geometry_and_tessellation_files() -> None:
    """Each (file, function, stage) of the toolkit's geometry and tessellation examples that
    cgc compiles, cgpy compiles, and writes GLSL for."""
    import re

    examples = TESS.parent.parent
    files = sorted(
        [*TESS.glob("*/*.cg"), *(examples / "OpenGL/advanced").glob("gs_*/*.cg"),
         *examples.glob("Direct3D1*/advanced/gs_*/*.cg")]
    )  # fmt: skip
    head = re.compile(r"^(?:\w+\s+)*?(?:void|float[34])\s*\n?\s*(\w+)\s*\(", re.M)
    checked, failures = 0, []
    for f in files:
        for name in sorted(set(head.findall(f.read_text()))):
            for stage, profile in _PROFILES.items():
                run = subprocess.run(
                    ["cgc", "-profile", profile, "-entry", name, str(f), "-o", "/dev/null"],
                    capture_output=True, text=True,
                )  # fmt: skip
                if run.returncode != 0:
                    continue
                checked += 1
                try:
                    assert cgpy.compile(f, entry=name, stage=stage).glsl
                except CgError as e:
                    failures.append(f"{f.name} {name} {stage}: {e.diagnostics[0].message}")
    assert checked >= 50
    assert not failures, "\n".join(failures)
