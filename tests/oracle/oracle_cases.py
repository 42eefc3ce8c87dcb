"""What the oracle tests (and ``report.py``) share: the scenes, cgpy's renders, the verdict.

Scenes: every lab scene in ``examples/lab5`` and the Cg Tutorial's program pairs from the
toolkit (``TUTORIAL``, with the inputs each needs).  ``cgpy_results`` draws a scene with
cgpy's GPU and NumPy backends; ``verdict`` compares an oracle's frame with one of them by
issue 5's rule (coverage mismatches at most 0.1% of the covered pixels, at least 99% of the
pixels both covered within 2 levels) and writes the three images to ``out/oracle/``.
"""

from __future__ import annotations

import functools
import json
import re
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from cgpy.runtime.assets.images import write_png
from cgpy.runtime.host.params import TextureSpec, compile_programs
from cgpy.runtime.host.scene import Scene, load_scene
from cgpy.tools.compare import Metrics, compare, diff_image

ROOT = Path(__file__).resolve().parents[2]
LAB_SCENES = sorted((ROOT / "examples" / "lab5").glob("*.toml"))
OUT = ROOT / "out" / "oracle"
TOOLKIT = Path("/usr/share/doc/nvidia-cg-doc/examples/OpenGL")
MANIFEST = ROOT / "tests" / "corpus" / "toolkit_manifest.json"
WOOD = str(ROOT / "examples" / "textures" / "wood.png")
MAX_COVERAGE_SHARE = 0.001
MIN_WITHIN_2 = 0.99


def lab_scene(path: Path, size: int | None = None) -> Scene:
    """A lab scene at its own size (512² but for the spinning teapot's 256²) or ``size``."""
    scene = load_scene(path)
    return scene if size is None else scene.with_overrides(size=(size, size))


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
LIGHT = {"eyePosition": (0.0, 0.0, 4.0), "globalAmbient": (0.1, 0.1, 0.1), **MATERIAL}


@dataclass
class Pair:
    """A vertex/fragment pair from the toolkit's ``basic/<folder>`` and its inputs."""

    name: str
    folder: str
    vertex: str
    fragment: str
    fragment_entry: str | None = None
    mesh: str = "teapot"
    uniforms: dict[str, tuple[float, ...]] = field(default_factory=dict)
    state: dict[str, str] = field(default_factory=dict)
    textures: dict[str, str] = field(default_factory=dict)
    attributes: dict[str, str] = field(default_factory=dict)
    #: why cgc's GLSL means something else here (the translation oracle must then differ)
    cgc_glsl_differs: str | None = None
    wrap: str = "repeat"


PASSTHRU = "../02_vertex_and_fragment_program/C2E2f_passthru.cg"
TUTORIAL = [
    Pair("02_green", "02_vertex_and_fragment_program", "C2E1v_green.cg", "C2E2f_passthru.cg",
         mesh="quad"),
    Pair("03_anycolor", "03_uniform_parameter", "C3E1v_anycolor.cg", "C2E2f_passthru.cg",
         mesh="quad", uniforms={"constantColor": (0.2, 0.6, 0.9)}),
    Pair("04_varying", "04_varying_parameter", "C3E2v_varying.cg", "C2E2f_passthru.cg",
         mesh="quad", attributes={"COLOR0": "texcoord"}),
    Pair("05_texture", "05_texture_sampling", "C3E2v_varying.cg", "C3E3f_texture.cg",
         mesh="quad", textures={"decal": WOOD}),
    Pair("06_twist", "06_vertex_twisting", "C3E4v_twist.cg", "C2E2f_passthru.cg",
         mesh="sphere", uniforms={"twisting": (2.9,)}, attributes={"COLOR0": "normal"}),
    Pair("07_two_textures", "07_two_texture_accesses", "C3E5v_twoTextures.cg",
         "C3E6f_twoTextures.cg", mesh="quad", textures={"decal": WOOD},
         uniforms={"leftSeparation": (-0.07, 0.0), "rightSeparation": (0.07, 0.02)}),
    Pair("09_vertex_lighting", "09_vertex_lighting", "C5E1v_basicLight.cg", PASSTHRU,
         uniforms=LIGHTING, state=MVP),
    Pair("10_fragment_lighting", "10_fragment_lighting", "C5E2v_fragmentLighting.cg",
         "C5E3f_basicLight.cg", uniforms=LIGHTING, state=MVP),
    Pair("11_two_lights", "11_two_lights_with_structs", "C5E4v_twoLights.cg", PASSTHRU,
         state=MVP,
         uniforms={**LIGHT, "lights[0].position": (3.0, 4.0, 5.0),
                   "lights[0].color": (0.9, 0.8, 0.6), "lights[1].position": (-4.0, -1.0, 3.0),
                   "lights[1].color": (0.2, 0.3, 0.8)}),
    Pair("12_attenuation", "12_light_attenuation", "C5E2v_fragmentLighting.cg",
         "C5E7_attenuateLighting.cg", state=MVP,
         uniforms={**LIGHT, "lights[0].position": (2.0, 2.0, 3.0),
                   "lights[0].color": (1.0, 0.9, 0.8), "lights[0].kC": (0.5,),
                   "lights[0].kL": (0.1,), "lights[0].kQ": (0.02,)}),
    Pair("13_spotlight", "13_spotlight", "C5E2v_fragmentLighting.cg",
         "C5E10_spotAttenLighting.cg", state=MVP,
         uniforms={**LIGHT, "lights[0].position": (0.0, 0.0, 3.0),
                   "lights[0].color": (1.0, 1.0, 0.9), "lights[0].kC": (1.0,),
                   "lights[0].kL": (0.0,), "lights[0].kQ": (0.01,),
                   "lights[0].direction": (0.0, 0.0, -1.0), "lights[0].cosInnerCone": (0.98,),
                   "lights[0].cosOuterCone": (0.9,)}),
    Pair("14_bulge", "14_bulge", "C6E1v_bulge.cg", PASSTHRU, mesh="sphere", state=MVP,
         uniforms={"time": (1.3,), "frequency": (3.0,), "scaleFactor": (0.2,),
                   "Kd": (0.7, 0.3, 0.2), "shininess": (30.0,), "eyePosition": (0.0, 0.0, 4.0),
                   "lightPosition": (3.0, 4.0, 5.0), "lightColor": (0.95, 0.95, 0.95)}),
    Pair("15_particle", "15_particle_system", "C6E2v_particle.cg", "C6E2v_particle.cg",
         fragment_entry="texcoord2color", mesh="sphere", state=MVP,
         uniforms={"globalTime": (0.6,), "acceleration": (0.0, -1.0, 0.0, 0.0)},
         attributes={"TEXCOORD1": "tangent"}),
    Pair("16_keyframe", "16_keyframe_interpolation", "C6E3v_keyFrame.cg", "colorinterp.cg",
         state=MVP, uniforms={"keyFrameBlend": (0.3,)},
         attributes={"TEXCOORD1": "normal", "COLOR0": "tangent"}),
    Pair("16_lit_keyframe", "16_keyframe_interpolation", "C6E4v_litKeyFrame.cg",
         "texmodulate.cg", state=MVP, textures={"decal": WOOD},
         uniforms={"keyFrameBlend": (0.4,), "scaleFactor": (2.0, 1.0),
                   "light.eyePosition": (0.0, 0.0, 4.0), "light.lightPosition": (3.0, 4.0, 5.0),
                   "light.lightColor": (0.8, 0.7, 0.6, 1.0), "light.specularExponent": (20.0,),
                   "light.ambient": (0.1,)},
         attributes={"TEXCOORD1": "tangent", "TEXCOORD2": "bitangent"}),
    Pair("25_fog", "25_uniform_fog", "C9E2v_fog.cg", "C9E1f_fog.cg", textures={"decal": WOOD},
         state={**MVP, "modelView": "MODELVIEW"},
         uniforms={"fogDensity": (0.35,), "fogColor": (0.5, 0.5, 0.6)},
         attributes={"COLOR0": "normal"}),
    Pair("27_projective", "27_projective_texturing", "C9E5v_projTex.cg", "C9E6f_projTex.cg",
         state=MVP, textures={"projectiveMap": WOOD},
         uniforms={"Kd": (1.0,), "lightPosition": (3.0, 4.0, 5.0),
                   "textureMatrix": (0.5, 0.0, 0.2, 0.5, 0.0, 0.5, 0.1, 0.5,
                                     0.0, 0.0, 0.5, 0.5, 0.0, 0.0, 0.3, 1.0)},
         cgc_glsl_differs="cgc's glslf compiles tex2Dproj(sampler2D, float4) to a shadow "
         "compare (sampler2DShadow, textureProj); arbfp1, the Cg runtime and the Tutorial "
         "(and cgpy) fetch the texture's colour at xy/w"),
]  # fmt: skip
IDENTITY = (1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0)
ENVIRONMENT = {"eyePositionW": (0.0, 0.0, 4.0), "modelToWorld": IDENTITY}
#: cube maps and 1D ramps: the examples load .dds files or compute them; ours are made
#: (``texture_assets.tutorial_textures``) and named with an '@'
TUTORIAL += [
    Pair("18_reflection", "18_cube_map_reflection", "C7E1v_reflection.cg",
         "C7E2f_reflection.cg", state=MVP,
         textures={"decalMap": WOOD, "environmentMap": "@environment"},
         uniforms={**ENVIRONMENT, "reflectivity": (0.6,)}),
    Pair("19_refraction", "19_cube_map_refraction", "C7E3v_refraction.cg",
         "C7E4f_refraction.cg", state=MVP,
         textures={"decalMap": WOOD, "environmentMap": "@environment"},
         uniforms={**ENVIRONMENT, "etaRatio": (1.0 / 1.5,), "transmittance": (0.7,)}),
    Pair("20_dispersion", "20_chromatic_dispersion", "C7E5v_dispersion.cg",
         "C7E6f_dispersion.cg", state=MVP,
         textures={f"environmentMap{k}": "@environment" for k in range(4)},
         uniforms={**ENVIRONMENT, "fresnelBias": (0.1,), "fresnelScale": (1.0,),
                   "fresnelPower": (2.0,), "etaRatio": (0.65, 0.67, 0.69)}),
    Pair("26_toon", "26_toon_shading", "C9E3v_toonShading.cg", "C9E4f_toonShading.cg",
         state=MVP, wrap="clamp",
         textures={k: "@" + k for k in ("diffuseRamp", "specularRamp", "edgeRamp")},
         uniforms={"lightPosition": (3.0, 4.0, 5.0), "eyePosition": (0.0, 0.0, 4.0),
                   "shininess": (8.9,), "Kd": (0.8, 0.6, 0.2, 1.0), "Ks": (0.3, 0.3, 4.0, 0.0)}),
]  # fmt: skip
#: the Tutorial's pairs neither oracle comparison can use, and why
TUTORIAL_LEFT_OUT = {
    "01, 08": "a vertex program alone, drawn with fixed-function fragments",
    "21-24": "a samplerCUBE normalisation map with a normal map, which the examples compute; "
    "not made here yet",
}


@functools.cache
def made_textures() -> dict[str, Path]:
    """The '@' textures, made once per test run in a temporary folder."""
    from texture_assets import tutorial_textures

    return tutorial_textures(Path(tempfile.mkdtemp(prefix="cgpy-tutorial-textures-")))


def _entries() -> dict[tuple[str, str], list[str]]:
    data = json.loads(MANIFEST.read_text())
    out: dict[tuple[str, str], list[str]] = {}
    for p in data["programs"]:
        out.setdefault((p["file"], p["stage"]), []).append(p["entry"])
    return out


def _entry(folder: str, name: str, stage: str, wanted: str | None) -> str:
    rel = re.sub(r"basic/[^/]+/\.\./", "basic/", str(Path("basic", folder, name)))
    found = _entries().get((rel, stage), [])
    if wanted is not None:
        assert wanted in found, f"{rel}: no {stage} entry {wanted} in the manifest"
        return wanted
    assert len(found) == 1, f"{rel}: {stage} entries {found} in the manifest"
    return found[0]


def tutorial_scene(pair: Pair, size: int = 128) -> Scene:
    folder = TOOLKIT / "basic" / pair.folder
    return Scene(
        vertex=str((folder / pair.vertex).resolve()),
        fragment=str((folder / pair.fragment).resolve()),
        vertex_entry=_entry(pair.folder, pair.vertex, "vertex", None),
        fragment_entry=_entry(pair.folder, pair.fragment, "fragment", pair.fragment_entry),
        mesh=pair.mesh,
        size=(size, size),
        uniforms=dict(pair.uniforms),
        state=dict(pair.state),
        textures={
            k: TextureSpec(str(made_textures()[v]) if v.startswith("@") else v, "linear", pair.wrap)
            for k, v in pair.textures.items()
        },  # fmt: skip
        attributes=dict(pair.attributes),
    )


# ----------------------------------------------------------------------------- cgpy and verdicts


def first_frame(scene: Scene) -> Any:
    from cgpy.runtime.host.animation import frames

    return next(iter(frames(scene.camera, scene.uniforms, scene.frames, scene.spin,
                            scene.orbit_light)))  # fmt: skip


def cgpy_results(scene: Scene, ctx: Any, backends: tuple[str, ...] = ("gpu", "numpy")) -> dict:
    """cgpy's first frame of ``scene`` by each backend (``RenderResult``s), and the mesh."""
    from cgpy.runtime.cpu.runner import CPUSceneRenderer
    from cgpy.runtime.gpu.gl import GPUSceneRenderer

    v, f, _ = compile_programs(scene.vertex, scene.fragment, scene.vertex_entry,
                               scene.fragment_entry)  # fmt: skip
    gpu = GPUSceneRenderer(scene, v, f, ctx=ctx)
    out: dict[str, Any] = {"mesh": gpu.mesh}
    try:
        frame = first_frame(scene)
        if "gpu" in backends:
            out["gpu"] = gpu.render_result(frame)
        if "numpy" in backends:
            from cgpy.backends.numpy.driver_models import model_for_renderer

            # filtered as the driver that draws the oracle's GLSL (llvmpipe in CI)
            model = model_for_renderer(str(gpu.runner.ctx.info["GL_RENDERER"]))
            cpu = CPUSceneRenderer(scene, v, f, mesh=gpu.mesh, gpu_model=model)
            try:
                out["numpy"] = cpu.render_result(frame)
            finally:
                cpu.release()
    finally:
        gpu.release()
    return out


def metrics(oracle: Any, ours: Any) -> Metrics:
    """Both RenderResults compared, top row first as ``compare`` wants them."""
    return compare(oracle.image[::-1], ours.image[::-1], oracle.coverage[::-1],
                   ours.coverage[::-1])  # fmt: skip


def passes(m: Metrics) -> bool:
    return m.coverage_mismatch_share <= MAX_COVERAGE_SHARE and m.within_2 >= MIN_WITHIN_2


def save(name: str, oracle_name: str, oracle: Any, ours: Any, backend: str) -> Path:
    """``out/oracle/NAME.ORACLE.png``, ``NAME.BACKEND.png`` and ``NAME.ORACLE-BACKEND.diff.png``."""
    OUT.mkdir(parents=True, exist_ok=True)
    write_png(OUT / f"{name}.{oracle_name}.png", oracle.image)
    write_png(OUT / f"{name}.{backend}.png", ours.image)
    diff = OUT / f"{name}.{oracle_name}-{backend}.diff.png"
    write_png(diff, diff_image(oracle.image, ours.image, oracle.coverage, ours.coverage))
    return diff


def describe(m: Metrics) -> str:
    return (f"coverage {m.coverage_mismatches}/{m.covered} "
            f"({100 * m.coverage_mismatch_share:.3f}%), {100 * m.within_2:.2f}% within 2, "
            f"max |Δ| {m.max_delta}")  # fmt: skip


def covered_share(result: Any) -> float:
    return float(np.count_nonzero(result.coverage)) / result.coverage.size
