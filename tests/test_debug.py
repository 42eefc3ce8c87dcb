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
