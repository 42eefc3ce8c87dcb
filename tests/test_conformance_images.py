"""Image-level conformance: every example scene and the Cg Tutorial's programs, drawn by the GPU
backend (GLSL on llvmpipe) and by the NumPy backend (the CPU pipeline), compared pixel by pixel.

Per scene, as issue 4 asks: coverage mismatches at most 0.1% of the pixels either backend
covered, and at least 99.9% of the pixels both covered within 1 level on every channel.  The two
renderers share only the front end and the scene's inputs, so each side checks the other.
Failures leave NAME.gpu.png, NAME.numpy.png and NAME.diff.png in ``out/conformance/`` (CI keeps
the folder).  Also measured here: what each backend writes for NaN and infinite colours.

The Cg Tutorial's programs (``nvidia-cg-doc``'s ``examples/OpenGL/basic``) get the default
camera, one of cgpy's meshes and plausible uniforms; entries come from the toolkit manifest.
Cube maps and 1D ramps (which the examples load from .dds files or compute) are made by
``texture_assets.tutorial_textures``.  Programs that need what the example got from
fixed-function OpenGL are listed with the reason they are skipped.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path

import gpu_drivers
import numpy as np
import pytest
from project_paths import TOOLKIT_EXAMPLES
from texture_assets import tutorial_textures

from cgpy.runtime.assets.images import write_png
from cgpy.runtime.cpu.runner import CPUSceneRenderer
from cgpy.runtime.gpu.gl import GPUSceneRenderer
from cgpy.runtime.host.params import TextureSpec, compile_programs
from cgpy.runtime.host.scene import Scene, load_scene
from cgpy.tools.compare import compare, diff_image

pytestmark = pytest.mark.gl

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "out" / "conformance"
EXAMPLES = sorted((ROOT / "examples" / "lab5").glob("*.toml")) + sorted(
    (ROOT / "examples" / "stability").glob("*.toml")
)
WOOD = str(ROOT / "examples" / "textures" / "wood.png")
NORMALS = str(ROOT / "examples" / "textures" / "normalmap.png")
MANIFEST = ROOT / "tests" / "corpus" / "toolkit_manifest.json"
MAX_COVERAGE_SHARE = 0.001
MIN_WITHIN_1 = 0.999


def _conform(gl_context, name: str, scene: Scene, frame_picks: tuple[int, ...] = (0,)) -> None:
    vertex, fragment, _ = compile_programs(
        scene.vertex, scene.fragment, scene.vertex_entry, scene.fragment_entry
    )
    gpu = GPUSceneRenderer(scene, vertex, fragment, ctx=gl_context)
    driver = gpu_drivers.for_context(gl_context)
    model = driver.name  # the NumPy model of the driver compared
    min_within = min(MIN_WITHIN_1, 1 - driver.over_one_level)
    cpu = CPUSceneRenderer(scene, vertex, fragment, mesh=gpu.mesh, gpu_model=model)
    try:
        all_frames = list(gpu.frames())
        for k in frame_picks:
            frame = all_frames[k]
            g = gpu.render_result(frame)
            c = cpu.render_result(frame)
            assert g.coverage.any(), f"{name}: the GPU drew nothing; the scene tests nothing"
            m = compare(g.image[::-1], c.image[::-1], g.coverage[::-1], c.coverage[::-1])
            if not m.passes(MAX_COVERAGE_SHARE, min_within):
                OUT.mkdir(parents=True, exist_ok=True)
                stem = f"{name}_{k:03d}"
                write_png(OUT / f"{stem}.gpu.png", g.image)
                write_png(OUT / f"{stem}.numpy.png", c.image)
                write_png(OUT / f"{stem}.diff.png", diff_image(g.image, c.image, g.coverage,
                                                               c.coverage))  # fmt: skip
                pytest.fail(f"{name} frame {k}: {m.summary()} (images in {OUT})")
    finally:
        cpu.release()
        gpu.release()


# ----------------------------------------------------------------------------- example scenes


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_example_scene_matches_across_backends(gl_context, path: Path):
    scene = load_scene(path).with_overrides(size=(256, 256))
    picks = (0,) if scene.frames == 1 else (0, scene.frames // 3)
    _conform(gl_context, f"{path.parent.name}_{path.stem}", scene, picks)


# ----------------------------------------------------------------------------- the Cg Tutorial

MVP = {"modelViewProj": "MODELVIEW_PROJECTION"}
LIGHTING = {
    "globalAmbient": (0.1, 0.1, 0.1),
    "lightColor": (0.95, 0.95, 0.95),
    "lightPosition": (3.0, 4.0, 5.0),
    "eyePosition": (0.0, 0.0, 4.0),
    "Ke": (0.0, 0.0, 0.0),
    "Ka": (0.2, 0.2, 0.2),
    "Kd": (0.7, 0.3, 0.2),
    "Ks": (0.8, 0.8, 0.8),
    "shininess": (30.0,),
}
MATERIAL = {
    "material.Ke": (0.05, 0.0, 0.0),
    "material.Ka": (0.2, 0.2, 0.2),
    "material.Kd": (0.6, 0.4, 0.2),
    "material.Ks": (0.8, 0.8, 0.8),
    "material.shininess": (25.0,),
}


@dataclass
class Pair:
    """One vertex/fragment pair from ``examples/OpenGL/basic/<folder>``."""

    folder: str
    vertex: str
    fragment: str
    fragment_entry: str | None = None  # when the file holds several entries
    mesh: str = "teapot"
    uniforms: dict[str, tuple[float, ...]] = field(default_factory=dict)
    state: dict[str, str] = field(default_factory=dict)
    textures: dict[str, str] = field(default_factory=dict)
    attributes: dict[str, str] = field(default_factory=dict)
    skip: str | None = None
    wrap: str = "repeat"
    #: a known difference, measured (a strict xfail: the test says when it goes away)
    xfail: str | None = None

    @property
    def name(self) -> str:
        return self.folder


IDENTITY = (1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0)
TUTORIAL = [
    Pair("01_vertex_program", "C2E1v_green.cg", "",
         skip="one vertex program drawn with fixed-function fragments: 02 pairs the same "
              "program with C2E2f_passthru"),
    Pair("02_vertex_and_fragment_program", "C2E1v_green.cg", "C2E2f_passthru.cg", mesh="quad"),
    Pair("03_uniform_parameter", "C3E1v_anycolor.cg", "C2E2f_passthru.cg", mesh="quad",
         uniforms={"constantColor": (0.2, 0.6, 0.9)}),
    Pair("04_varying_parameter", "C3E2v_varying.cg", "C2E2f_passthru.cg", mesh="quad",
         attributes={"COLOR0": "texcoord"}),
    Pair("05_texture_sampling", "C3E2v_varying.cg", "C3E3f_texture.cg", mesh="quad",
         textures={"decal": WOOD}),
    Pair("06_vertex_twisting", "C3E4v_twist.cg", "C2E2f_passthru.cg", mesh="sphere",
         uniforms={"twisting": (2.9,)}, attributes={"COLOR0": "normal"}),
    Pair("07_two_texture_accesses", "C3E5v_twoTextures.cg", "C3E6f_twoTextures.cg",
         mesh="quad", textures={"decal": WOOD},
         uniforms={"leftSeparation": (-0.07, 0.0), "rightSeparation": (0.07, 0.02)}),
    Pair("08_vertex_transform", "C4E1v_transform.cg", "",
         skip="writes only POSITION: the example coloured it with fixed-function OpenGL"),
    Pair("09_vertex_lighting", "C5E1v_basicLight.cg", "../02_vertex_and_fragment_program/"
         "C2E2f_passthru.cg", uniforms=LIGHTING, state=MVP),
    Pair("10_fragment_lighting", "C5E2v_fragmentLighting.cg", "C5E3f_basicLight.cg",
         uniforms=LIGHTING, state=MVP),
    Pair("11_two_lights_with_structs", "C5E4v_twoLights.cg",
         "../02_vertex_and_fragment_program/C2E2f_passthru.cg", state=MVP,
         uniforms={"eyePosition": (0.0, 0.0, 4.0), "globalAmbient": (0.1, 0.1, 0.1),
                   "lights[0].position": (3.0, 4.0, 5.0), "lights[0].color": (0.9, 0.8, 0.6),
                   "lights[1].position": (-4.0, -1.0, 3.0), "lights[1].color": (0.2, 0.3, 0.8),
                   **MATERIAL}),
    Pair("12_light_attenuation", "C5E2v_fragmentLighting.cg", "C5E7_attenuateLighting.cg",
         state=MVP,
         uniforms={"eyePosition": (0.0, 0.0, 4.0), "globalAmbient": (0.1, 0.1, 0.1),
                   "lights[0].position": (2.0, 2.0, 3.0), "lights[0].color": (1.0, 0.9, 0.8),
                   "lights[0].kC": (0.5,), "lights[0].kL": (0.1,), "lights[0].kQ": (0.02,),
                   **MATERIAL}),
    Pair("13_spotlight", "C5E2v_fragmentLighting.cg", "C5E10_spotAttenLighting.cg", state=MVP,
         uniforms={"eyePosition": (0.0, 0.0, 4.0), "globalAmbient": (0.1, 0.1, 0.1),
                   "lights[0].position": (0.0, 0.0, 3.0), "lights[0].color": (1.0, 1.0, 0.9),
                   "lights[0].kC": (1.0,), "lights[0].kL": (0.0,), "lights[0].kQ": (0.01,),
                   "lights[0].direction": (0.0, 0.0, -1.0),
                   "lights[0].cosInnerCone": (0.98,), "lights[0].cosOuterCone": (0.9,),
                   **MATERIAL}),
    Pair("14_bulge", "C6E1v_bulge.cg", "../02_vertex_and_fragment_program/C2E2f_passthru.cg",
         mesh="sphere", state=MVP,
         uniforms={"time": (1.3,), "frequency": (3.0,), "scaleFactor": (0.2,),
                   "Kd": (0.7, 0.3, 0.2), "shininess": (30.0,), "eyePosition": (0.0, 0.0, 4.0),
                   "lightPosition": (3.0, 4.0, 5.0), "lightColor": (0.95, 0.95, 0.95)}),
    Pair("15_particle_system", "C6E2v_particle.cg", "C6E2v_particle.cg",
         fragment_entry="texcoord2color", mesh="sphere", state=MVP,
         uniforms={"globalTime": (0.6,), "acceleration": (0.0, -1.0, 0.0, 0.0)},
         attributes={"TEXCOORD1": "tangent"}),
    Pair("16_keyframe_interpolation", "C6E3v_keyFrame.cg", "colorinterp.cg", state=MVP,
         uniforms={"keyFrameBlend": (0.3,)},
         attributes={"TEXCOORD1": "normal", "COLOR0": "tangent"}),
    Pair("16_keyframe_interpolation", "C6E4v_litKeyFrame.cg", "texmodulate.cg", state=MVP,
         textures={"decal": WOOD},
         uniforms={"keyFrameBlend": (0.4,), "scaleFactor": (2.0, 1.0),
                   "light.eyePosition": (0.0, 0.0, 4.0), "light.lightPosition": (3.0, 4.0, 5.0),
                   "light.lightColor": (0.8, 0.7, 0.6, 1.0), "light.specularExponent": (20.0,),
                   "light.ambient": (0.1,)},
         attributes={"TEXCOORD1": "tangent", "TEXCOORD2": "bitangent"}),
    Pair("18_cube_map_reflection", "C7E1v_reflection.cg", "C7E2f_reflection.cg", state=MVP,
         textures={"decalMap": WOOD, "environmentMap": "@environment"},
         uniforms={"eyePositionW": (0.0, 0.0, 4.0), "modelToWorld": IDENTITY,
                   "reflectivity": (0.6,)}),
    Pair("19_cube_map_refraction", "C7E3v_refraction.cg", "C7E4f_refraction.cg", state=MVP,
         textures={"decalMap": WOOD, "environmentMap": "@environment"},
         uniforms={"eyePositionW": (0.0, 0.0, 4.0), "modelToWorld": IDENTITY,
                   "etaRatio": (1.0 / 1.5,), "transmittance": (0.7,)}),
    Pair("20_chromatic_dispersion", "C7E5v_dispersion.cg", "C7E6f_dispersion.cg", state=MVP,
         textures={f"environmentMap{k}": "@environment" for k in range(4)},
         uniforms={"eyePositionW": (0.0, 0.0, 4.0), "modelToWorld": IDENTITY,
                   "fresnelBias": (0.1,), "fresnelScale": (1.0,), "fresnelPower": (2.0,),
                   "etaRatio": (0.65, 0.67, 0.69)}),
    Pair("21_bump_map_wall", "C8E1v_bumpWall.cg", "C8E2f_bumpSurf.cg", mesh="quad", state=MVP,
         textures={"normalMap": NORMALS, "normalizeCube": "@normalizeCube"},
         uniforms={"lightPosition": (0.4, 0.3, 0.8)}),
    # 21 and 22 differed in 3 of 1444 pixels (2-3 levels: one ulp of the interpolated light
    # vector through a linearly filtered normalisation cube map) until the NumPy backend
    # interpolated in llvmpipe's float32 order (cgpy.runtime.cpu.raster.interpolate)
    Pair("22_specular_bump_map", "C8E3v_specWall.cg", "C8E4f_specSurf.cg", mesh="quad",
         state=MVP,
         textures={"normalMap": NORMALS, "normalizeCube": "@normalizeCube",
                   "normalizeCube2": "@normalizeCube"},
         uniforms={"lightPosition": (0.4, 0.3, 0.8), "eyePosition": (0.0, 0.0, 4.0),
                   "ambient": (0.2,), "LMd": (0.8, 0.7, 0.6, 1.0), "LMs": (0.5, 0.5, 0.5, 1.0)}),
    Pair("23_bump_map_floor", "C8E5v_bumpAny.cg", "C8E2f_bumpSurf.cg",
         mesh="sphere", state=MVP, attributes={"TEXCOORD1": "tangent"},
         textures={"normalMap": NORMALS, "normalizeCube": "@normalizeCube"},
         uniforms={"lightPosition": (3.0, 4.0, 5.0), "eyePosition": (0.0, 0.0, 4.0)}),
    Pair("24_bump_map_torus", "C8E6v_torus.cg", "C8E4f_specSurf.cg",
         skip="positions are the torus's (u, v) parameters, which no cgpy mesh sends"),
    Pair("25_uniform_fog", "C9E2v_fog.cg", "C9E1f_fog.cg", textures={"decal": WOOD},
         state={**MVP, "modelView": "MODELVIEW"},
         uniforms={"fogDensity": (0.35,), "fogColor": (0.5, 0.5, 0.6)},
         attributes={"COLOR0": "normal"}),
    Pair("26_toon_shading", "C9E3v_toonShading.cg", "C9E4f_toonShading.cg", state=MVP,
         textures={k: "@" + k for k in ("diffuseRamp", "specularRamp", "edgeRamp")},
         wrap="clamp",
         uniforms={"lightPosition": (3.0, 4.0, 5.0), "eyePosition": (0.0, 0.0, 4.0),
                   "shininess": (8.9,), "Kd": (0.8, 0.6, 0.2, 1.0), "Ks": (0.3, 0.3, 4.0, 0.0)}),
    Pair("27_projective_texturing", "C9E5v_projTex.cg", "C9E6f_projTex.cg", state=MVP,
         textures={"projectiveMap": WOOD},
         uniforms={"Kd": (1.0,), "lightPosition": (3.0, 4.0, 5.0),
                   "textureMatrix": (0.5, 0.0, 0.2, 0.5, 0.0, 0.5, 0.1, 0.5,
                                     0.0, 0.0, 0.5, 0.5, 0.0, 0.0, 0.3, 1.0)}),
]  # fmt: skip


def _entries() -> dict[tuple[str, str], list[str]]:
    """(file under the toolkit's OpenGL folder, stage) → entry names, from the manifest."""
    data = json.loads(MANIFEST.read_text())
    out: dict[tuple[str, str], list[str]] = {}
    for p in data["programs"]:
        out.setdefault((p["file"], p["stage"]), []).append(p["entry"])
    return out


def _entry(entries, folder: str, name: str, stage: str, wanted: str | None) -> str:
    rel = str(Path("basic", folder, name))
    rel = re.sub(r"basic/[^/]+/\.\./", "basic/", rel)
    found = entries.get((rel, stage), [])
    if wanted is not None:
        assert wanted in found, f"{rel}: no {stage} entry {wanted} in the manifest"
        return wanted
    assert len(found) == 1, f"{rel}: {stage} entries {found} in the manifest"
    return found[0]


def _tutorial_params():
    out = []
    for pair in TUTORIAL:
        marks = [pytest.mark.skip(reason=pair.skip)] if pair.skip else []
        if pair.xfail:
            marks.append(pytest.mark.xfail(strict=True, reason=pair.xfail))
        ident = pair.name if pair.vertex != "C6E4v_litKeyFrame.cg" else pair.name + "_lit"
        out.append(pytest.param(pair, id=ident, marks=marks))
    return out


@pytest.fixture(scope="module")
def made_textures(tmp_path_factory) -> dict[str, Path]:
    return tutorial_textures(tmp_path_factory.mktemp("tutorial_textures"))


@pytest.mark.parametrize("pair", _tutorial_params())
def test_cg_tutorial_program_matches_across_backends(gl_context, made_textures, pair: Pair):
    if not TOOLKIT_EXAMPLES.is_dir():
        pytest.skip(f"the Cg Toolkit examples are not installed ({TOOLKIT_EXAMPLES}; "
                    "Debian: apt install nvidia-cg-doc)")  # fmt: skip
    entries = _entries()
    folder = TOOLKIT_EXAMPLES / "basic" / pair.folder
    scene = Scene(
        vertex=str((folder / pair.vertex).resolve()),
        fragment=str((folder / pair.fragment).resolve()),
        vertex_entry=_entry(entries, pair.folder, pair.vertex, "vertex", None),
        fragment_entry=_entry(
            entries, pair.folder, pair.fragment, "fragment", pair.fragment_entry
        ),  # fmt: skip
        mesh=pair.mesh,
        size=(128, 128),
        uniforms=dict(pair.uniforms),
        state=dict(pair.state),
        textures={k: TextureSpec(str(made_textures.get(v, v)), "linear", pair.wrap)
                  for k, v in pair.textures.items()},  # fmt: skip
        attributes=dict(pair.attributes),
    )
    ident = pair.name + ("_lit" if pair.vertex == "C6E4v_litKeyFrame.cg" else "")
    _conform(gl_context, f"tutorial_{ident}", scene)


# ----------------------------------------------------------------------------- NaN and Inf

PASS_VERTEX = "float4 main(float4 p : POSITION) : POSITION { return float4(p.xy * 2.0, 0, 1); }\n"
# one column per case; `zero` is a uniform so that no compiler can fold the NaNs away
PROBE_FRAGMENT = """\
float4 main(float4 wpos : WPOS, uniform float zero) : COLOR
{
    float nan = sqrt(zero - 1.0);
    float inf = 1.0 / zero;
    int k = (int)wpos.x;
    float4 c = float4(0.5, 0.5, 0.5, 0.5);
    if (k == 0) c = float4(nan, inf, -inf, nan);
    if (k == 1) c = float4(zero / zero, log(zero), -log(zero), inf * zero);
    if (k == 2) c = float4(saturate(nan), max(nan, 0.25), min(nan, 0.75), clamp(nan, 0.25, 0.75));
    if (k == 3) c = float4(normalize(float3(zero, zero, zero)), inf - inf);
    return c;
}
"""
# what llvmpipe writes for each column, and what the CPU pipeline must mirror: NaN -> 0,
# +Inf -> 255, -Inf -> 0; saturate(NaN) is 0; max/min(NaN, c) and clamp(NaN, a, b) give c / a|b
PROBE_EXPECTED = [
    (0, 255, 0, 0),
    (0, 0, 255, 0),
    (0, 64, 191, 191),
    (0, 0, 0, 0),
]


def test_nan_and_inf_colours_are_written_alike(gl_context, tmp_path):
    (tmp_path / "v.cg").write_text(PASS_VERTEX)
    (tmp_path / "f.cg").write_text(PROBE_FRAGMENT)
    scene = Scene(vertex=str(tmp_path / "v.cg"), fragment=str(tmp_path / "f.cg"), mesh="quad",
                  size=(4, 2), uniforms={"zero": (0.0,)})  # fmt: skip
    v, f, _ = compile_programs(scene.vertex, scene.fragment)
    gpu = GPUSceneRenderer(scene, v, f, ctx=gl_context)
    cpu = CPUSceneRenderer(scene, v, f, check=True)
    frame = next(iter(gpu.frames()))
    g, c = gpu.render_result(frame), cpu.render_result(frame)
    gpu.release()
    cpu.release()
    for k, expected in enumerate(PROBE_EXPECTED):
        assert tuple(g.image[0, k]) == expected, f"GPU column {k}"
        assert tuple(c.image[0, k]) == expected, f"NumPy column {k}"
    assert np.isnan(c.color[0, 0, 0]) and np.isposinf(c.color[0, 0, 1])
    report = c.nonfinite
    assert report is not None
    # columns 0, 1 and 3 keep a NaN colour; column 2 swallowed its NaNs
    assert report.count == 3 * 2 and report.kind[:, 2].tolist() == [0, 0]
    assert report.hidden == 2


NAN_VERTEX = """\
void main(float4 p : POSITION, uniform float zero,
          out float4 clip : POSITION, out float4 col : COLOR0, out float4 tc : TEXCOORD0)
{
    clip = float4(p.xy * 2.0, 0, 1);
    float nan = sqrt(zero - 1.0);
    col = float4(nan, 1.0 / zero, -1.0 / zero, 2.0);
    tc = col;
}
"""
COLOR_OR_TEXCOORD = """\
float4 main(float4 col : COLOR0, float4 tc : TEXCOORD0, float4 wpos : WPOS) : COLOR
{
    return wpos.x < 2.0 ? col : tc;
}
"""


def test_non_finite_vertex_colours_are_clamped_before_interpolation(gl_context, tmp_path):
    """A vertex COLOR is clamped to [0, 1] (CLAMP_VERTEX_COLOR; NaN -> 0) before it is
    interpolated; a TEXCOORD is not, and ±Inf interpolated across a triangle is NaN."""
    (tmp_path / "v.cg").write_text(NAN_VERTEX)
    (tmp_path / "f.cg").write_text(COLOR_OR_TEXCOORD)
    scene = Scene(vertex=str(tmp_path / "v.cg"), fragment=str(tmp_path / "f.cg"), mesh="quad",
                  size=(4, 2), uniforms={"zero": (0.0,)})  # fmt: skip
    v, f, _ = compile_programs(scene.vertex, scene.fragment)
    gpu = GPUSceneRenderer(scene, v, f, ctx=gl_context)
    cpu = CPUSceneRenderer(scene, v, f, check=True)
    frame = next(iter(gpu.frames()))
    g, c = gpu.render_result(frame), cpu.render_result(frame)
    gpu.release()
    cpu.release()
    for image in (g.image, c.image):
        assert image[:, :2].reshape(-1, 4).tolist() == [[0, 255, 0, 255]] * 4  # the COLOR
        assert image[:, 2:].reshape(-1, 4).tolist() == [[0, 0, 0, 255]] * 4  # the TEXCOORD
    report = c.nonfinite
    assert report.count == 4 and report.vertices == 4
    assert report.sites[0].where.startswith("(no operation")
    sqrt_line = next(i for i, t in enumerate(NAN_VERTEX.splitlines(), 1) if "sqrt" in t)
    assert report.vertex_sites[0].where == f"{tmp_path / 'v.cg'}:{sqrt_line}"
