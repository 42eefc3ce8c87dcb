"""Issue 5's translation oracle: NVIDIA's own GLSL (cgc -profile glslv/glslf -po version=150).

cgc's translation of each pair is drawn with moderngl from the same inputs as cgpy's GPU
runner, bound by cgc's names (``cgpy.oracle.cgc_glsl``), and compared with cgpy's GPU and NumPy
images: coverage mismatches at most 0.1% of the covered pixels, at least 99% of the pixels
within 2 levels.  Before that, the oracle itself is checked: its reading of cgc's header, its
fix-ups, and pictures whose colours are computed here from the shaders' maths.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import oracle_cases as cases
import pytest

from cgpy.core.diagnostics import CgError
from cgpy.oracle import cgc_glsl, open_oracle, render_with_oracle
from cgpy.oracle.cgc_glsl import CgcProgram, fix_up, parse_header, translate
from cgpy.runtime.host.scene import Scene
from cgpy.runtime.host.state import Camera

ROOT = Path(__file__).resolve().parents[2]
LAB = ROOT / "shaders_cg" / "lab5"

needs_cgc = pytest.mark.skipif(
    cgc_glsl.unavailable_reason() is not None,
    reason=f"cgc-glsl oracle: {cgc_glsl.unavailable_reason()}",
)

HEADER = """\
//var float4x4 modelViewProj :  : _modelViewProj1[0], 4 : 2 : 1
//var float3x3 rot[1] :  : _rot[3], 3 : -1 : 1
//var float3 lights[0].color :  : _lights1[0]._color2 : 7 : 1
//var float4x4 mvp : state.matrix.mvp : _mvp[0], 4 : -1 : 1
//var float3 normal : $vin.NORMAL : NORMAL : 1 : 0
//default kd = 0.5
//default m[1] = 3 4
"""


def test_header_lines_are_split_into_their_fields() -> None:
    variables, defaults = parse_header(HEADER)
    by_name = {v.name: v for v in variables}
    assert by_name["modelViewProj"].glsl == ("_modelViewProj1[0]", 4)
    assert by_name["modelViewProj"].leaf_count() == 16 and by_name["modelViewProj"].is_uniform
    assert by_name["rot[1]"].glsl == ("_rot[3]", 3) and by_name["rot[1]"].leaf_count() == 9
    assert by_name["lights[0].color"].glsl == ("_lights1[0]._color2", None)
    assert by_name["mvp"].binding == "state.matrix.mvp"
    assert not by_name["normal"].is_uniform and not by_name["normal"].referenced
    assert defaults == {"kd": (0.5,), "m[1]": (3.0, 4.0)}


@needs_cgc
@pytest.mark.parametrize("path", sorted(LAB.glob("*.cg")), ids=lambda p: p.stem)
def test_every_lab_uniform_is_found_in_cgc_glsl(path: Path) -> None:
    import re

    stage = "vertex" if "vertex" in path.stem else "fragment"
    program = translate(path, "main", stage)
    text = re.sub(r"//[^\n]*", "", path.read_text())
    declared = set(re.findall(r"uniform\s+\w+\s+(\w+)", text))
    declared |= set(re.findall(r"\bsampler2D\s+(\w+)", text))
    listed = {v.name for v in program.uniforms()}
    assert declared <= listed, f"cgc lists {listed}, the source declares {declared}"
    for var in program.uniforms():
        base = re.sub(r"\[\d+\]$", "", var.glsl[0])
        assert re.search(rf"uniform \w+ {re.escape(base)}\b", program.glsl), var


def _program(stage: str, glsl: str) -> CgcProgram:
    return CgcProgram("p.cg", "main", stage, glsl, [], {})


def test_fix_ups_change_only_what_they_name() -> None:
    vertex = _program("vertex", (
        "#version 150\nin vec4 cg_Vertex;\nout vec4 cg_TexCoord0;\nout vec4 cg_FrontColor;\n"
        "out vec4 cg_TexCoord1;\nvoid main()\n{\n    cg_TexCoord0.xyz = cg_Vertex.xyz;\n"
        "    cg_TexCoord1 = cg_Vertex;\n    cg_FrontColor = 2.0*cg_Vertex;\n"
        "    gl_Position = cg_Vertex;\n    return;\n} // main end\n"
    ))  # fmt: skip
    fragment = _program("fragment", (
        "#version 150\nin vec4 cg_TexCoord0;\nout vec4 cg_FragColor;\nvoid main()\n{\n"
        "    cg_FragColor = cg_TexCoord0*float(gl_FrontFacing);\n}\n"
    ))  # fmt: skip
    fix_up(vertex, fragment)
    assert "(gl_FrontFacing ? 1.0 : -1.0)" in fragment.glsl
    assert "float(gl_FrontFacing)" not in fragment.glsl
    assert [n.split(":")[0] for n in fragment.notes] == ["face"]
    notes = [n.split(" ")[0] for n in vertex.notes]
    assert notes == ["varying-init", "color-clamp"]
    assert "cg_TexCoord0 = vec4(0.0, 0.0, 0.0, 1.0);" in vertex.glsl
    assert "cg_TexCoord1 = vec4(0.0" not in vertex.glsl  # written whole: left alone
    assert vertex.glsl.index("cg_TexCoord0 = vec4") < vertex.glsl.index("cg_oracle_main();")
    assert "cg_FrontColor = clamp(cg_FrontColor, 0.0, 1.0);" in vertex.glsl
    assert vertex.glsl.index("cg_oracle_main();") < vertex.glsl.index("clamp(cg_FrontColor")


def test_a_missing_cgc_says_what_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("CGC", "/nonexistent/cgc")
    with pytest.raises(CgError) as e:
        translate(LAB / "task1_vertex.cg")
    text = e.value.render()
    assert "E3501" in text and "nvidia-cg-toolkit" in text


@needs_cgc
def test_a_program_cgc_rejects_is_an_error_with_its_message(tmp_path: Path) -> None:
    bad = tmp_path / "bad.cg"
    bad.write_text("float4 main() : COLOR { return undefined_name; }\n")
    with pytest.raises(CgError, match="undefined_name") as e:
        translate(bad, "main", "fragment")
    assert "E3502" in e.value.render()


# --- pictures computed here -------------------------------------------------------------------


def _interior(result: object, margin: int = 3) -> np.ndarray:
    """Covered pixels at least ``margin`` pixels from any uncovered one."""
    cov = result.coverage  # type: ignore[attr-defined]
    inner = cov.copy()
    for dy in range(-margin, margin + 1):
        for dx in range(-margin, margin + 1):
            inner &= np.roll(np.roll(cov, dy, 0), dx, 1)
    return inner


@needs_cgc
@pytest.mark.gl
@pytest.mark.parametrize("light", [(0.0, 0.0, 1.0), (3.0, 0.0, 4.0), (-1.0, 2.0, 2.0)])
def test_lambert_on_the_square_is_n_dot_l(light: tuple[float, ...], gl_context: object) -> None:
    scene = Scene(vertex=str(LAB / "task2_vertex.cg"), fragment=str(LAB / "task2_fragment.cg"),
                  mesh="quad", size=(96, 96), normalize=("lightDir",),
                  uniforms={"lightDir": light}, camera=Camera(eye=(0.0, 0.0, 2.0)),
                  state={"modelViewProj": "MODELVIEW_PROJECTION",
                         "modelViewIT": "MODELVIEW:INVERSE_TRANSPOSE"})  # fmt: skip
    result = render_with_oracle("cgc-glsl", scene, ctx=gl_context)
    inner = _interior(result)
    assert inner.sum() > 0.2 * inner.size
    want = round(255 * max(0.0, light[2] / float(np.linalg.norm(light))))
    assert np.abs(result.image[inner][:, :3].astype(int) - want).max() <= 1


UNIFORMS_FRAGMENT = """\
uniform float kd = 0.5;
uniform float3 colors[3];
uniform float3x3 rot[2];
struct Light { float3 color; float gain; };
uniform Light lights[2];
float4 main(float2 uv : TEXCOORD0) : COLOR
{
    float3 c = mul(rot[1], float3(0.25, 0.5, 0.75)) * kd + colors[2];
    return float4(c * lights[1].gain + lights[1].color * 0.0, 1.0);
}
"""


@needs_cgc
@pytest.mark.gl
def test_arrays_matrices_structs_and_defaults_are_bound(tmp_path: Path, gl_context: object):
    (tmp_path / "f.cg").write_text(UNIFORMS_FRAGMENT)
    rot1 = np.array([[0.2, 0.0, 0.4], [0.0, 0.6, 0.0], [0.8, 0.0, 0.2]])
    colors = np.array([[9.0, 9.0, 9.0], [9.0, 9.0, 9.0], [0.1, 0.05, 0.0]])
    scene = Scene(vertex=str(LAB / "task5_texcoord_vertex.cg"), fragment=str(tmp_path / "f.cg"),
                  mesh="quad", size=(64, 64), camera=Camera(eye=(0.0, 0.0, 2.0)),
                  state={"modelViewProj": "MODELVIEW_PROJECTION"},
                  uniforms={"colors": tuple(colors.ravel()),
                            "rot[1]": tuple(rot1.ravel()),
                            "lights[1].gain": (0.9,)})  # fmt: skip
    result = render_with_oracle("cgc-glsl", scene, ctx=gl_context)
    # kd keeps its default 0.5; rot[0] and lights[1].color stay 0
    want = (rot1 @ np.array([0.25, 0.5, 0.75]) * 0.5 + colors[2]) * 0.9
    inner = _interior(result)
    got = result.image[inner][:, :3].astype(int)
    assert np.abs(got - np.rint(255 * want)).max() <= 1
    ours = cases.cgpy_results(scene, gl_context, ("gpu",))["gpu"]
    assert cases.passes(cases.metrics(result, ours))


FACE_FRAGMENT = "float4 main(float face : FACE) : COLOR { return float4(face * 0.5 + 0.5); }\n"


@needs_cgc
@pytest.mark.gl
@pytest.mark.parametrize(("turn", "want"), [(0.0, 255), (180.0, 0)])
def test_face_is_plus_or_minus_one(tmp_path: Path, gl_context: object, turn: float, want: int):
    (tmp_path / "f.cg").write_text(FACE_FRAGMENT)
    scene = Scene(vertex=str(LAB / "task1_vertex.cg"), fragment=str(tmp_path / "f.cg"),
                  mesh="quad", size=(48, 48), camera=Camera(eye=(0.0, 0.0, 2.0), rotate_y=turn),
                  state={"modelViewProj": "MODELVIEW_PROJECTION"})  # fmt: skip
    oracle = open_oracle("cgc-glsl", scene, ctx=gl_context)
    result = oracle.render_result(cases.first_frame(scene))
    oracle.release()
    assert any(n.startswith(f"{tmp_path / 'f.cg'}: patched face") for n in oracle.notes)
    inner = _interior(result)
    assert inner.sum() > 100 and (result.image[inner][:, :3] == want).all()


@needs_cgc
@pytest.mark.gl
def test_an_unknown_uniform_is_an_error(gl_context: object) -> None:
    scene = cases.lab_scene(cases.ROOT / "examples" / "lab5" / "task2_lambert.toml", 32)
    scene = scene.with_overrides(uniforms={"lightDri": (1.0, 0.0, 0.0)})
    with pytest.raises(CgError, match="lightDri") as e:
        render_with_oracle("cgc-glsl", scene, ctx=gl_context)
    assert "E3020" in e.value.render() and "lightDir" in e.value.render()


# --- cgpy against NVIDIA's translation ---------------------------------------------------------


def _check(name: str, scene: Scene, gl_context: object, differs: str | None = None) -> None:
    ours = cases.cgpy_results(scene, gl_context)
    oracle = open_oracle("cgc-glsl", scene, ctx=gl_context, mesh=ours["mesh"])
    try:
        result = oracle.render_result(cases.first_frame(scene))
        glsl = oracle.vertex.glsl + oracle.fragment.glsl  # type: ignore[attr-defined]
    finally:
        oracle.release()
    assert 0.01 < cases.covered_share(result) < 1.0, "the object should fill part of the view"
    verdicts = {}
    for backend in ("gpu", "numpy"):
        m = cases.metrics(result, ours[backend])
        diff = cases.save(name, "cgc-glsl", result, ours[backend], backend)
        verdicts[backend] = (cases.passes(m), f"{backend}: {cases.describe(m)} (see {diff})")
    if differs:
        # a known disagreement: it must still be there, for the reason given
        assert "sampler2DShadow" in glsl, differs
        assert not any(ok for ok, _ in verdicts.values()), f"{name} now agrees: {verdicts}"
        return
    failures = [text for ok, text in verdicts.values() if not ok]
    assert not failures, f"{name} differs from cgc's GLSL: " + "; ".join(failures)


@needs_cgc
@pytest.mark.gl
@pytest.mark.parametrize("path", cases.LAB_SCENES, ids=lambda p: p.stem)
def test_cgpy_matches_cgc_glsl_on_lab_scenes(path: Path, gl_context: object) -> None:
    _check(path.stem, cases.lab_scene(path), gl_context)


@needs_cgc
@pytest.mark.gl
@pytest.mark.parametrize("pair", cases.TUTORIAL, ids=lambda p: p.name)
def test_cgpy_matches_cgc_glsl_on_the_tutorial(pair: cases.Pair, gl_context: object) -> None:
    if not cases.TOOLKIT.is_dir():
        pytest.skip(f"the Cg Toolkit examples are not installed ({cases.TOOLKIT})")
    _check(f"tutorial_{pair.name}", cases.tutorial_scene(pair), gl_context, pair.cgc_glsl_differs)


@needs_cgc
@pytest.mark.gl
def test_cgpy_conform_with_the_translation_oracle(tmp_path: Path, capsys: pytest.CaptureFixture):
    from cgpy.cli.main import main

    scene = ROOT / "examples" / "lab5" / "extra_b_normal_map_detail.toml"
    rc = main(["conform", str(scene), "--oracle", "cgc-glsl", "--size", "128x128",
               "-o", str(tmp_path)])  # fmt: skip
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "cgc-glsl" in out and "within tolerance" in out and "patched" in out
    for kind in ("gpu", "cgc-glsl", "diff"):
        assert (tmp_path / f"extra_b_normal_map_detail.{kind}.png").is_file()


@needs_cgc
@pytest.mark.gl
@pytest.mark.parametrize(
    ("fragment", "textures", "code"),
    [
        ("uniform P { float3 tint; } p : BUFFER[0];\n"
         "float4 main(float4 c : TEXCOORD0) : COLOR { return float4(p.tint, 1); }\n", {}, "E3504"),
        ("sampler2D maps[2];\n"
         "float4 main(float4 c : TEXCOORD0) : COLOR { return tex2D(maps[1], c.xy); }\n",
         {"maps": cases.WOOD}, "E3025"),
    ],
    ids=["uniform-block", "sampler-array"],
)  # fmt: skip
def test_what_the_oracle_cannot_bind_is_an_error(
    tmp_path: Path, gl_context: object, fragment: str, textures: dict[str, str], code: str
) -> None:
    from cgpy.runtime.host.params import TextureSpec

    (tmp_path / "f.cg").write_text(fragment)
    scene = Scene(vertex=str(LAB / "task5_texcoord_vertex.cg"), fragment=str(tmp_path / "f.cg"),
                  mesh="quad", size=(16, 16), state={"modelViewProj": "MODELVIEW_PROJECTION"},
                  textures={k: TextureSpec(v) for k, v in textures.items()})  # fmt: skip
    with pytest.raises(CgError) as e:
        render_with_oracle("cgc-glsl", scene, ctx=gl_context)
    assert code in e.value.render()


#: libretro's way: a vertex program returns a struct whose members have no semantic
STRUCT_VARYINGS = """\
struct out_vertex { float4 position : POSITION; float2 uv : TEXCOORD0; float2 k; float w; };
out_vertex main_vertex(float4 position : POSITION, float2 uv : TEXCOORD0,
                       uniform float4x4 modelViewProj)
{
    out_vertex OUT;
    OUT.position = mul(modelViewProj, position);
    OUT.uv = uv;
    OUT.k = float2(0.25, 0.75);
    OUT.w = 0.5;
    return OUT;
}
float4 main_fragment(in out_vertex VOUT) : COLOR { return float4(VOUT.k, VOUT.w, 1.0); }
"""


@needs_cgc
@pytest.mark.gl
def test_struct_members_without_a_semantic_reach_the_fragment(tmp_path: Path,
                                                             gl_context: object) -> None:
    (tmp_path / "p.cg").write_text(STRUCT_VARYINGS)
    path = str(tmp_path / "p.cg")
    scene = Scene(vertex=path, fragment=path, vertex_entry="main_vertex",
                  fragment_entry="main_fragment", mesh="quad", size=(32, 32),
                  camera=Camera(eye=(0.0, 0.0, 2.0)),
                  state={"modelViewProj": "MODELVIEW_PROJECTION"})  # fmt: skip
    images = {}
    for fix in (False, True):
        oracle = cgc_glsl.CgcGlslOracle(scene, ctx=gl_context, fix_ups=fix)
        result = oracle.render_result(cases.first_frame(scene))
        images[fix] = result.image[_interior(result)][:, :3].astype(int)
        notes = oracle.notes
        oracle.release()
    assert images[True].size > 0
    assert (images[False] == 0).all()  # cgc's GLSL as written: the fragment stage reads zeros
    assert (np.abs(images[True] - [64, 191, 128]).max(axis=1) <= 1).all()
    assert any("patched struct-varyings (cg_oracle_v_k, cg_oracle_v_w)" in n for n in notes)
