"""Geometry programs: the syntax cgc takes, their GLSL geometry shaders, the NumPy backend's
primitive-per-lane run and its strip assembly, and the primitives both runners draw."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import cgpy
from cgpy.backends.numpy.geometry import assemble
from cgpy.core.diagnostics import CgError
from cgpy.ir import nodes as ir
from cgpy.ir.walk import walk as ir_walk
from cgpy.runtime.host.primitives import primitive_indices

EXAMPLES = Path("/usr/share/doc/nvidia-cg-doc/examples")
#: the toolkit's geometry programs: (file, entry, input primitive, output, cgc's VERTICES_OUT)
TOOLKIT = [
    ("OpenGL/advanced/gs_simple/gs_simple.cg", "geometry_passthru", "TRIANGLE", "TRIANGLE_OUT", 3),
    ("OpenGL/advanced/gs_shrinky/gs_shrinky.cg", "triangle_shrinky", "TRIANGLE", "TRIANGLE_OUT",
     3),
    ("OpenGL/advanced/gs_md2render/gs_md2bump.cg", "md2bump_geometry", "TRIANGLE",
     "TRIANGLE_OUT", 3),
    ("OpenGL/advanced/gs_md2render/gs_md2shadowvol.cg", "md2shadowvol_geometry", "TRIANGLE_ADJ",
     "TRIANGLE_OUT", 8),
    ("OpenGL/advanced/gs_md2render/gs_md2shadowvol.cg", "md2shadowvol_geometry_silhouette",
     "TRIANGLE_ADJ", "LINE_OUT", 6),
]  # fmt: skip

needs_toolkit = pytest.mark.skipif(not EXAMPLES.is_dir(), reason="the Cg Toolkit's examples "
                                   "are not installed (Debian: nvidia-cg-toolkit)")  # fmt: skip

SHRINK = """
float2 average(AttribArray<float2> a)
{
  float2 sum = 0;
  for (int i = 0; i < a.length; i++) sum += a[i];
  return sum / a.length;
}
TRIANGLE void g(AttribArray<float2> position : POSITION, AttribArray<float4> color : COLOR,
                uniform float k)
{
  float2 m = average(position);
  for (int i = 0; i < position.length; i++)
    emitVertex(lerp(position[i], m, k) : POSITION, color[i]);
}
"""


def _errors(text: str, stage: str | None = "geometry", entry: str = "g") -> list[str]:
    with pytest.raises(CgError) as info:
        cgpy.compile(text, entry=entry, stage=stage)
    return [d.code for d in info.value.diagnostics]


# ----------------------------------------------------------------------------- the language


def test_a_geometry_program_compiles_with_its_primitives() -> None:
    p = cgpy.compile(SHRINK, entry="g")
    assert p.stage is ir.Stage.GEOMETRY  # from the TRIANGLE tag, no --stage needed
    assert p.ir.primitives == ir.Primitives(input="TRIANGLE", output="TRIANGLE_OUT", vertices=3,
                                            max_vertices=3)  # fmt: skip
    ins = {v.cg_name: (v.binding, v.per_vertex) for v in p.ir.inputs()}
    assert ins == {"position": ("POSITION", 3), "color": ("COLOR0", 3)}
    outs = {v.binding: str(v.type) for v in p.ir.outputs()}
    assert outs == {"POSITION": "float2", "COLOR0": "float4"}


def test_emit_semantics_come_from_the_variable_named() -> None:
    text = """
    LINE void g(AttribArray<float4> p : POSITION, AttribArray<float3> n : TEXCOORD0)
    {
      float4 c : COLOR = float4(1, 0, 0, 1);
      emitVertex(p[0], c, n[1] : TEXCOORD1);
      restartStrip();
      emitVertex(p[1] : POSITION, n[0] : TEXCOORD5);
    }"""
    p = cgpy.compile(text, entry="g")
    emits = [n for n in p.ir.entry.body.body if isinstance(n, ir.EmitVertex)]
    assert [e.bindings for e in emits] == [
        ("POSITION", "COLOR0", "TEXCOORD1"),
        ("POSITION", "TEXCOORD5"),
    ]
    assert p.ir.primitives is not None and p.ir.primitives.output == "LINE_OUT"


def test_emit_counts_follow_gp4gp() -> None:
    unbounded = "TRIANGLE void g(AttribArray<float4> p : POSITION, uniform int n)\n" \
        "{ for (int i = 0; i < n; i++) emitVertex(p[0]); }"  # fmt: skip
    bounded = "TRIANGLE void g(AttribArray<float4> p : POSITION)\n" \
        "{ for (int i = 0; i < 10; i++) { emitVertex(p[0]); emitVertex(p[1]); } }"  # fmt: skip
    # cgc says VERTICES_OUT 256 and 20; GL's 1,024 output components bound the first to 256
    assert cgpy.compile(unbounded, entry="g").ir.primitives.max_vertices == 256
    assert cgpy.compile(bounded, entry="g").ir.primitives.max_vertices == 20


@pytest.mark.parametrize(
    ("text", "code"),
    [
        ("void g(AttribArray<float4> p : POSITION) { emitVertex(p[0]); }", "E2100"),
        ("TRIANGLE void g(AttribArray<float4> p : POSITION) { float4 c = p[1];"
         " emitVertex(p[0], c); }", "E1101"),
        ("TRIANGLE void g(AttribArray<float4> p : POSITION) { emitVertex(p[0] : WPOS); }",
         "E1102"),
        ("TRIANGLE POINT void g(AttribArray<float4> p : POSITION) { emitVertex(p[0]); }",
         "E2103"),
    ],
)  # fmt: skip
def test_geometry_errors(text: str, code: str) -> None:
    assert code in _errors(text)


def test_emit_vertex_outside_a_geometry_program_is_located() -> None:
    text = "float4 g(float4 p : POSITION) : POSITION { emitVertex(p : POSITION); return p; }"
    with pytest.raises(CgError) as info:
        cgpy.compile(text, entry="g")
    d = info.value.diagnostics[0]
    assert d.code == "E2101" and d.span is not None and (d.span.line, d.span.col) == (1, 44)


def test_geometry_words_stay_names_elsewhere() -> None:
    # cgc takes TRIANGLE, POINT and AttribArray as ordinary names outside those places
    text = "float4 main(float4 p : POSITION) : POSITION\n" \
        "{ float TRIANGLE = 2; float AttribArray = 3; return p * TRIANGLE * AttribArray; }"
    assert cgpy.compile(text).stage is ir.Stage.VERTEX


def test_an_unknown_tag_warns() -> None:
    text = "FOO TRIANGLE void g(AttribArray<float4> p : POSITION) { emitVertex(p[0]); }"
    assert [d.code for d in cgpy.compile(text, entry="g").diagnostics] == ["W2100"]


def test_arrays_have_a_length() -> None:
    text = "float4 main(float4 p : POSITION, uniform float4 a[3]) : POSITION\n" \
        "{ return p * a.length; }"  # fmt: skip
    body = cgpy.compile(text).ir.entry.body
    consts = [n.value for n in ir_walk(body) if isinstance(n, ir.Constant)]
    assert consts == [3]


# ----------------------------------------------------------------------------- GLSL


def test_glsl_geometry_shader_layout_and_emission() -> None:
    text = cgpy.compile(SHRINK, entry="g").glsl
    assert "layout(triangles) in;" in text
    assert "layout(triangle_strip, max_vertices = 3) out;" in text
    assert "in vec4 cg_gs_COLOR0[];" in text and "out vec4 cg_COLOR0;" in text
    assert re.search(r"gl_Position = .*;\n\s*cg_COLOR0 = clamp\(.*\);\n\s*EmitVertex\(\);", text)
    assert "cg_arg_0[2] = gl_in[2].gl_Position.xy;" in text


def test_targets_without_geometry_shaders_refuse_them() -> None:
    p = cgpy.compile(SHRINK, entry="g")
    for target in ("glsl-es", "glsl-compat"):
        with pytest.raises(CgError) as info:
            p.glsl_output(target)
        assert info.value.diagnostics[0].code == "E2901"


@needs_toolkit
@pytest.mark.parametrize(("path", "entry", "prim_in", "prim_out", "vertices"), TOOLKIT)
def test_toolkit_geometry_programs(
    path: str, entry: str, prim_in: str, prim_out: str, vertices: int, tmp_path: Path
) -> None:
    p = cgpy.compile(EXAMPLES / path, entry=entry)
    prims = p.ir.primitives
    assert (prims.input, prims.output, prims.max_vertices) == (prim_in, prim_out, vertices)
    validator = shutil.which("glslangValidator")
    if validator is None:
        pytest.skip("glslangValidator is not installed (CI installs glslang-tools)")
    shader = tmp_path / "g.geom"
    shader.write_text(p.glsl)
    result = subprocess.run([validator, str(shader)], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout


@needs_toolkit
@pytest.mark.slow
def test_every_program_of_the_toolkits_geometry_files_compiles() -> None:
    """Files that hold vertex, geometry and fragment programs compile every entry."""
    files = sorted({EXAMPLES / f for f, *_ in TOOLKIT})
    entry = re.compile(r"^(?:[A-Z_]+\s+)*(?:void|float4)\s*\n?\s*(\w+)\s*\(", re.M)
    for f in files:
        names = entry.findall(f.read_text())
        assert names, f
        for name in names:
            if name in ("average", "makeFacesVector", "expand"):
                continue
            program = cgpy.compile(f, entry=name)
            assert program.glsl


# ----------------------------------------------------------------------------- assembly


def _emit(mask, **values):
    return (mask, {k: np.asarray(v, np.float32) for k, v in values.items()})


def test_strips_wind_as_gl_and_restart() -> None:
    pos = np.arange(2 * 4, dtype=np.float32).reshape(2, 4)
    records = [_emit(None, POSITION=pos + 10 * k) for k in range(4)]  # a 4-vertex strip
    records.insert(3, (np.array([False, True]), None))  # lane 1 restarts before its 4th
    out = assemble(records, 2, "TRIANGLE_OUT", 256, np.dtype(np.float32))
    # vertices are numbered in emission order: lane 0 takes 0, 2, 4, 6 and lane 1 1, 3, 5, 7
    assert out.primitives.tolist() == [[0, 2, 4], [4, 2, 6], [1, 3, 5]]
    assert out.source.tolist() == [0, 0, 1]
    assert out.vertices["POSITION"].shape == (8, 4)


def test_vertices_past_the_limit_are_dropped() -> None:
    pos = np.zeros((1, 4), np.float32)
    records = [_emit(None, POSITION=pos) for _ in range(5)]
    out = assemble(records, 1, "TRIANGLE_OUT", 4, np.dtype(np.float32))
    assert len(out.vertices["POSITION"]) == 4 and len(out.primitives) == 2


def test_lines_and_masks() -> None:
    pos = np.zeros((3, 4), np.float32)
    records = [_emit(np.array([True, False, True]), POSITION=pos) for _ in range(3)]
    out = assemble(records, 3, "LINE_OUT", 256, np.dtype(np.float32))
    assert out.primitives.shape == (4, 2) and out.source.tolist() == [0, 0, 2, 2]


def test_the_numpy_backend_runs_a_geometry_program() -> None:
    from cgpy.backends.numpy.backend import load

    prog = load(cgpy.compile(SHRINK, entry="g").ir)
    tri = np.array([[[0, 0, 0, 1], [1, 0, 0, 1], [0, 1, 0, 1]]], np.float32)
    color = np.ones((1, 3, 4), np.float32)
    out = prog.run_geometry({"POSITION": tri, "COLOR0": color}, {"k": 0.5})
    got = out.vertices["POSITION"][:, :2]
    centre = np.array([1 / 3, 1 / 3])
    want = tri[0, :, :2] + 0.5 * (centre - tri[0, :, :2])
    np.testing.assert_allclose(got, want, rtol=1e-6)
    assert out.primitives.tolist() == [[0, 1, 2]]


# ----------------------------------------------------------------------------- primitives


def test_triangle_adjacency_finds_the_far_vertex() -> None:
    # two triangles sharing the edge 1-2: (0,1,2) and (2,1,3); across an edge no other
    # triangle has, the triangle's own third vertex stands in
    adj = primitive_indices(np.array([0, 1, 2, 2, 1, 3]), "TRIANGLE_ADJ")
    assert adj.tolist() == [[0, 2, 1, 3, 2, 1], [2, 0, 1, 2, 3, 1]]


def test_lines_are_the_triangle_edges() -> None:
    assert primitive_indices(np.array([0, 1, 2]), "LINE").tolist() == [[0, 1], [1, 2], [2, 0]]


@pytest.mark.parametrize(
    "body",
    [
        "for (int i = 0; i < 3; emitVertex(p[i++])) { }",
        "float x = 1; x = (emitVertex(p[0]), x);",
        "emitVertex(p[0], restartStrip());",
        "float y = 1 + emitVertex(p[0]);",
    ],
)
def test_emission_is_a_statement(body: str) -> None:
    text = f"TRIANGLE void g(AttribArray<float4> p : POSITION) {{ {body} }}"
    assert _errors(text) == ["E1104"]


def test_a_program_that_emits_nothing_draws_nothing() -> None:
    from cgpy.backends.numpy.backend import load

    prog = load(cgpy.compile("TRIANGLE void g(AttribArray<float4> p : POSITION) { }",
                             entry="g").ir)  # fmt: skip
    out = prog.run_geometry({"POSITION": np.zeros((2, 3, 4), np.float32)})
    assert out.primitives.shape == (0, 3) and out.vertices["POSITION"].shape == (0, 4)


# ----------------------------------------------------------------------------- the command line


def _write(tmp_path: Path) -> dict[str, str]:
    files = {
        "v.cg": "void main(float4 p : POSITION, float3 n : NORMAL, uniform float4x4 mvp,\n"
        "  out float4 o : POSITION, out float4 c : COLOR) { o = mul(mvp, p); c = float4(n, 1); }",
        "f.cg": "float4 main(float4 c : COLOR) : COLOR { return abs(c); }",
        "g.cg": SHRINK.replace("float2", "float4"),
    }
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    return {k: str(tmp_path / k) for k in files}


def test_cgpy_run_draws_a_geometry_program_on_the_numpy_backend(tmp_path: Path) -> None:
    from PIL import Image

    from cgpy.cli.main import main

    f = _write(tmp_path)
    out = tmp_path / "out.png"
    common = [f["v.cg"], f["f.cg"], "--state", "mvp=MODELVIEW_PROJECTION", "--size", "48x48",
              "--backend", "numpy"]  # fmt: skip
    assert main(["run", *common, "--geometry", f["g.cg"], "--geometry-entry", "g",
                 "--uniform", "k=0.5", "-o", str(out)]) == 0  # fmt: skip
    shrunk = np.asarray(Image.open(out))
    assert main(["run", *common, "-o", str(tmp_path / "plain.png")]) == 0
    plain = np.asarray(Image.open(tmp_path / "plain.png"))
    background = (shrunk[..., :3] == shrunk[0, 0, :3]).all(axis=2)
    # every triangle shrunk to half its size about its centre: gaps open between them
    assert background.sum() > (plain[..., :3] == plain[0, 0, :3]).all(axis=2).sum() + 48


def test_tess_options_go_together(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from cgpy.cli.main import main

    f = _write(tmp_path)
    assert main(["run", f["v.cg"], f["f.cg"], "--tess-control", f["g.cg"], "-o",
                 str(tmp_path / "x.png")]) == 2  # fmt: skip
    assert "--tess-control and --tess-eval go together" in capsys.readouterr().err


def test_a_vertex_entry_beside_geometry_functions_of_other_primitives() -> None:
    # each geometry function's AttribArrays have its own primitive's size, whichever entry
    # is compiled (p[2] of a TRIANGLE function is no error in a file whose first is a LINE)
    text = """
    LINE void a(AttribArray<float4> p : POSITION) { emitVertex(p[1]); }
    TRIANGLE void b(AttribArray<float4> p : POSITION) { emitVertex(p[2] : POSITION); }
    float4 v(float4 p : POSITION) : POSITION { return p; }
    """
    assert cgpy.compile(text, entry="v").diagnostics == []
    assert cgpy.compile(text, entry="b").ir.primitives.vertices == 3
