"""``cgpy debug`` and the NumPy backend's tracing mode: traces agree with both renderers, show a
planted bug on its line and point a NaN at the line that made it."""

from __future__ import annotations

import functools
import json
import math
from pathlib import Path

import numpy as np
import pytest

from cgpy.cli.main import main as cli_main
from cgpy.runtime.cpu.pipeline import to_unorm8
from cgpy.runtime.cpu.runner import CPUSceneRenderer
from cgpy.runtime.host.params import compile_programs
from cgpy.runtime.host.scene import Scene, load_scene
from cgpy.tools.debug.driver import trace_pixels
from cgpy.tools.debug.report import to_json, to_text
from project_paths import ROOT

LAB_SCENES = sorted((ROOT / "examples" / "lab5").glob("*.toml"))
LAB = ROOT / "shaders_cg" / "lab5"


def _programs(scene: Scene):
    vertex, fragment, _ = compile_programs(
        scene.vertex, scene.fragment, scene.vertex_entry, scene.fragment_entry
    )
    return vertex, fragment


def _pixel(scene: Scene) -> tuple[int, int]:
    """A pixel the object covers: the centre, nudged for the scenes that leave it empty."""
    w, h = scene.size
    return w // 2 + 3, h // 2 - 5


@functools.cache
def _lab(path: Path):
    scene = load_scene(path)
    vertex, fragment = _programs(scene)
    x, y = _pixel(scene)
    [trace] = trace_pixels(scene, vertex, fragment, [(x, y)], gpu=False)
    renderer = CPUSceneRenderer(scene, vertex, fragment)
    try:
        full = renderer.render(next(iter(renderer.frames())))[::-1]  # top row first
    finally:
        renderer.release()
    return scene, vertex, fragment, trace, full


def _final_color(data: dict) -> list[float]:
    """The colour the fragment trace's last return of main gives (COLOR0)."""
    ret = [s for s in data["fragment"]["steps"] if s["kind"] == "return" and s["function"] == "main"]
    values = list(ret[-1]["writes"].values())
    values += [x for v in values if isinstance(v, dict) for x in v.values()]  # a struct
    colors = [v for v in values if isinstance(v, list) and len(v) == 4]
    return colors[0]


@pytest.mark.parametrize("path", LAB_SCENES, ids=lambda p: p.stem)
def test_lab_trace_matches_the_cpu_frame(path: Path) -> None:
    scene, _, _, trace, full = _lab(path)
    x, y = trace.pixel
    data = json.loads(json.dumps(to_json(trace)))
    assert data["fragment"] is not None, f"{path.stem}: pixel {x},{y} is background"
    rgba = to_unorm8(np.asarray(_final_color(data), np.float32))
    assert list(rgba) == list(full[y, x]) == data["color"]
    assert len(data["vertex"]) == 3 and all(v["steps"] for v in data["vertex"])
    assert data["primitive"]["depth_test"]["covered"] >= 1
    bary = data["primitive"]["perspective"]
    assert math.isclose(sum(bary), 1.0, rel_tol=1e-9) and min(bary) >= -1e-6


@pytest.mark.parametrize("path", LAB_SCENES, ids=lambda p: p.stem)
def test_lab_trace_matches_the_gpu(path: Path, gl_context) -> None:
    from cgpy.tools.debug.driver import gpu_pixels

    scene, vertex, fragment, trace, _ = _lab(path)
    [gpu] = gpu_pixels(scene, vertex, fragment, [trace.pixel])
    assert gpu is not None
    assert trace.color == gpu


# ----------------------------------------------------------------------------- planted bugs


def _trace_pair(tmp_path: Path, vertex: str | Path, fragment_text: str, pixel=(256, 250)):
    frag = tmp_path / "fragment.cg"
    frag.write_text(fragment_text)
    scene = load_scene(ROOT / "examples" / "lab5" / "task4_cook_torrance.toml")
    scene = scene.with_overrides(vertex=str(vertex), fragment=str(frag))
    v, f = _programs(scene)
    [trace] = trace_pixels(scene, v, f, [pixel], gpu=False)
    return to_json(trace)


def _step(data: dict, line: int) -> dict:
    [s] = [s for s in data["fragment"]["steps"] if s["line"] == line and s["kind"] == "step"]
    return s


def test_a_missing_normalize_shows_on_its_line(tmp_path: Path) -> None:
    good = (LAB / "task4_fragment.cg").read_text()
    line = good.splitlines().index("    float3 H = normalize(L + E);") + 1
    bad = good.replace("float3 H = normalize(L + E);", "float3 H = L + E;")
    fixed = _trace_pair(tmp_path, LAB / "task4_vertex.cg", good)
    planted = _trace_pair(tmp_path, LAB / "task4_vertex.cg", bad)
    h_good = np.asarray(_step(fixed, line)["writes"]["H"])
    h_bad = np.asarray(_step(planted, line)["writes"]["H"])
    assert _step(planted, line)["source"] == "float3 H = L + E;"
    assert _step(planted, line)["types"] == {"H": "float3"}
    assert abs(np.linalg.norm(h_good) - 1) < 1e-5
    assert np.linalg.norm(h_bad) > 1.2  # the half vector left unnormalised, on its line
    # the lines before it agree: the bug starts here
    for s_good, s_bad in zip(fixed["fragment"]["steps"], planted["fragment"]["steps"]):
        if s_good["line"] == line:
            break
        assert s_good["writes"] == s_bad["writes"]
    assert planted["color_float"] != fixed["color_float"]


def test_a_nan_points_at_its_line(tmp_path: Path) -> None:
    text = """float4 main(float3 normal : TEXCOORD0, uniform float kd, uniform float3 lightDir,
            uniform float ks, uniform float m, uniform float n) : COLOR
{
    float3 N = normalize(normal);
    float s = -abs(N.z) - 1.0;
    float r = sqrt(s);
    float c = saturate(r + kd);
    return float4(c, c, c, 1.0);
}
"""
    data = _trace_pair(tmp_path, LAB / "task4_vertex.cg", text)
    nf = data["fragment"]["nonfinite"]
    assert nf["line"] == 6 and nf["variable"] == "r" and nf["value"] == "NaN"
    assert nf["source"] == "float r = sqrt(s);"
    assert nf["operands"]["s"] < -1.0
    assert data["color"][:3] == [0, 0, 0]  # saturate(NaN) is 0 on llvmpipe


def test_stability_scene_nan_trace(tmp_path: Path) -> None:
    scene = load_scene(ROOT / "examples" / "stability" / "pow_zero.toml")
    v, f = _programs(scene)
    [trace] = trace_pixels(scene, v, f, [(117, 83)], gpu=False)
    nf = to_json(trace)["fragment"]["nonfinite"]
    assert nf["line"] == 16 and nf["variable"] == "I"
    assert nf["operands"]["shininess"] == 0.0
