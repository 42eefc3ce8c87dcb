"""``cgpy bench``: the quick grid on the task-4 scene writes the documented CSV, the chart and
the report; the reference scores zero; errors fall as the mesh and the samples rise; the
Pareto front is what the CSV's own numbers say.  Plus the pieces: supersampling, scoring, the
grid's shape and the quality presets."""

from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path

import numpy as np
import pytest

from cgpy.runtime import quality as presets
from cgpy.runtime.refine import supersample
from cgpy.tools.bench import quality
from cgpy.tools.bench.grid import REFERENCE_SPP, REFERENCE_SUBDIVISIONS, Config, build_grid
from cgpy.tools.bench.measure import Measurement, Score, mark_pareto, score
from cgpy.tools.bench.report import CSV_COLUMNS

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "examples" / "lab5" / "task4_cook_torrance.toml"


@pytest.fixture(scope="module")
def quick(tmp_path_factory) -> tuple[Path, list[dict[str, str]], str]:
    from cgpy.cli.main import main

    out = tmp_path_factory.mktemp("bench")
    assert main(["bench", str(SCENE), "--quick", "-o", str(out), "--images"]) == 0
    with open(out / "results.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    header = (out / "results.csv").read_text().splitlines()[0]
    return out, rows, header


def numpy_rows(rows, **want) -> list[dict[str, str]]:
    out = []
    for r in rows:
        if r["backend"] != "numpy" or r["precision"] != "float32":
            continue
        if all(r[k] == str(v) for k, v in want.items()):
            out.append(r)
    return out


def test_files_exist(quick):
    out, rows, header = quick
    assert (out / "speed_accuracy.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (out / "report.md").read_text().startswith("# cgpy bench: task4_cook_torrance.toml")
    assert header.split(",") == list(CSV_COLUMNS)
    assert len(rows) >= 15  # the NumPy backend's axes and corners alone are 19


def test_columns_are_documented():
    doc = (ROOT / "docs" / "speed_accuracy.md").read_text()
    for column in CSV_COLUMNS:
        assert f"`{column}`" in doc, column


def test_reference_has_zero_error(quick):
    _, rows, _ = quick
    refs = [r for r in rows if r["axis"] == "reference"]
    assert refs and all(r["label"] == r["reference"] for r in refs)
    for r in refs:
        assert (r["backend"], r["precision"], r["spp"]) == ("numpy", "float64", "16")
        assert r["subdivisions"] == str(REFERENCE_SUBDIVISIONS)
        assert float(r["rmse"]) == 0.0 and r["max_abs"] == "0" and r["psnr_db"] == "inf"
    assert {(r["width"], r["height"]) for r in refs} == {
        (r["width"], r["height"]) for r in rows
    }  # one reference per size in the grid


def test_errors_fall_as_refinement_rises(quick):
    _, rows, _ = quick
    size = {"width": 48, "height": 48}

    def rmse(**k) -> float:
        (r,) = numpy_rows(rows, **size, **k)
        return float(r["rmse"])

    # the mesh with the samples converged, the samples on the finest mesh: strictly falling
    mesh16 = [rmse(subdivisions=s, spp=16) for s in (4, 8, 16, 32)]
    assert all(a > b for a, b in zip(mesh16, mesh16[1:], strict=False)), mesh16
    spp32 = [rmse(subdivisions=32, spp=n) for n in (1, 4, 16)]
    assert all(a > b for a, b in zip(spp32, spp32[1:], strict=False)), spp32
    spp8 = [rmse(subdivisions=8, spp=n) for n in (1, 4, 16)]
    assert all(a > b for a, b in zip(spp8, spp8[1:], strict=False)), spp8
    # at one sample the silhouette's aliasing dominates, but GLUT's coarsest mesh is worst
    assert rmse(subdivisions=4, spp=1) > rmse(subdivisions=32, spp=1)


def test_pareto_front_is_non_empty_and_consistent(quick):
    _, rows, _ = quick
    same = [r for r in rows if (r["width"], r["height"]) == ("48", "48")]
    front = {r["label"] for r in same if r["pareto"] == "1"}
    assert front
    pts = {r["label"]: (float(r["time_s"]), float(r["rmse"])) for r in same}
    for label, (t, e) in pts.items():
        dominated = any(t2 <= t and e2 <= e and (t2, e2) != (t, e) for t2, e2 in pts.values())
        assert (label in front) == (not dominated), label
    assert all(r["pareto"] == "0" for r in rows if r not in same)


def test_rmse_recomputed_from_the_pictures(quick):
    from cgpy.runtime.assets.images import load_texture

    out, rows, _ = quick
    for r in numpy_rows(rows, subdivisions=8, spp=1, width=48):
        img = load_texture(out / "images" / (r["label"].replace(" ", "_") + ".png"))
        ref = load_texture(out / "images" / (r["reference"].replace(" ", "_") + ".png"))
        d = img[..., :3].astype(float) - ref[..., :3]
        assert float(r["rmse"]) == pytest.approx(math.sqrt(np.mean(d**2)), rel=1e-5)
        assert int(r["max_abs"]) == int(np.abs(d).max())


def test_quality_table_in_report(quick):
    out, _, _ = quick
    text = (out / "report.md").read_text()
    assert "## Quality presets" in text and "## Pareto front" in text


# ----------------------------------------------------------------------------- pieces


def test_supersample_is_the_block_mean_rounded_once():
    rng = np.random.default_rng(1)
    img = rng.integers(0, 256, (8, 12, 4), dtype=np.uint8)
    out = supersample(img, 2)
    assert out.shape == (4, 6, 4)
    for y in range(4):
        for x in range(6):
            block = img[2 * y : 2 * y + 2, 2 * x : 2 * x + 2].astype(float)
            assert (out[y, x] == np.rint(block.mean(axis=(0, 1)))).all()
    assert supersample(img, 1) is img
    with pytest.raises(ValueError):
        supersample(img, 5)


def test_score_in_levels():
    a = np.zeros((2, 2, 4), np.uint8)
    b = a.copy()
    b[0, 0, :3] = (3, 0, 0)
    b[1, 1, 1] = 1
    s = score(b, a)
    assert s.max_abs == 3
    assert s.rmse == pytest.approx(math.sqrt((9 + 1) / 12))
    assert s.within_1 == pytest.approx(0.75)
    assert s.psnr == pytest.approx(10 * math.log10(255**2 / (10 / 12)))
    assert score(a, a) == Score.exact()


def test_grid_varies_one_axis_at_a_time():
    grid = build_grid((64, 64), ("gpu", "numpy"))
    keys = [c.key for c in grid]
    assert len(keys) == len(set(keys))
    assert grid[0].axis == "reference"
    full = 2 * 3 * 4 * 3 * 3  # backends... the cross product is far larger
    assert len(grid) < full / 3
    assert all(c.precision == "float32" for c in grid if c.backend == "gpu")
    refs = {c.size for c in grid if c.axis == "reference"}
    assert refs == {c.size for c in grid}
    for c in grid:
        if c.axis in ("mesh", "spp", "size", "precision"):
            base = (c.backend, "float32", 8, (64, 64), 1)
            differ = [i for i, (a, b) in enumerate(zip(c.key, base, strict=True)) if a != b]
            assert len(differ) == 1, c.label
    gpu_only = build_grid((64, 64), ("gpu",))
    assert {c.backend for c in gpu_only if c.axis != "reference"} == {"gpu"}
    no_teapot = build_grid((64, 64), ("numpy",), teapot=False)
    assert all(c.subdivisions is None for c in no_teapot)


def test_config_rejects_bad_samples_and_gpu_precision():
    with pytest.raises(ValueError):
        Config("numpy", "float32", 8, (8, 8), 3)
    with pytest.raises(ValueError):
        Config("gpu", "float64", 8, (8, 8), 1)
    assert Config("numpy", "float32", 8, (8, 8), 16).render_size == (32, 32)


def _m(label_spp: int, sub: int, t: float, rmse: float, within: float, backend="numpy"):
    c = Config(backend, "float32", sub, (8, 8), label_spp, "corner")
    m = Measurement(c, 0, np.zeros((8, 8, 4), np.uint8), [t])
    m.score = Score(rmse, 0, 0.0, within)
    return m


def test_quality_pick_takes_the_cheapest_passing():
    ms = [_m(1, 8, 0.01, 3.0, 0.95), _m(1, 16, 0.02, 1.5, 0.98), _m(16, 32, 0.5, 0.01, 1.0),
          _m(4, 32, 0.2, 0.7, 0.9995), _m(1, 4, 0.001, 1.9, 0.5, backend="gpu")]  # fmt: skip
    picks = quality.pick(ms, "numpy")
    assert picks["draft"] is ms[1] and picks["default"] is ms[3]
    assert picks["reference"] is None
    mark_pareto(ms, (8, 8))
    assert [m.pareto for m in ms] == [False, True, True, True, True]  # gpu m4 beats m8


def test_presets_are_scene_overrides():
    assert set(presets.QUALITY_OVERRIDES) == {"draft", "default", "reference"}
    ref = presets.QUALITY_OVERRIDES["reference"]
    assert ref == {"subdivisions": REFERENCE_SUBDIVISIONS, "spp": REFERENCE_SPP,
                   "precision": "float64"}  # fmt: skip
    for o in presets.QUALITY_OVERRIDES.values():
        assert o["subdivisions"] in (4, 8, 16, 32) and math.isqrt(o["spp"]) ** 2 == o["spp"]


def test_open_renderer_draws_the_quality_preset(capsys):
    from cgpy.cli.options import add_backend_options, add_quality_option, render_options
    from cgpy.runtime.backend import open_renderer
    from cgpy.runtime.host.params import compile_programs
    from cgpy.runtime.host.scene import load_scene

    scene = load_scene(SCENE).with_overrides(size=(16, 16))
    v, f, _ = compile_programs(scene.vertex, scene.fragment)
    p = argparse.ArgumentParser()
    add_quality_option(p)
    add_backend_options(p)
    args = p.parse_args(["--quality", "reference", "--backend", "numpy"])
    r = open_renderer(render_options(args), scene, v, f)
    try:
        img = r.render(next(iter(r.frames())))
        assert img.shape == (16, 16, 4)
        assert r.inner.runner.precision == "float64" and r.inner.runner.size == (64, 64)
        assert r.inner.mesh.triangle_count == 61504  # 32 subdivisions
    finally:
        r.release()
    plain = open_renderer(render_options(p.parse_args(["--backend", "numpy"])), scene, v, f)
    try:
        assert plain.mesh.triangle_count == 3136 and plain.runner.size == (16, 16)
    finally:
        plain.release()


def test_missing_matplotlib_still_writes_the_csv(tmp_path, monkeypatch, capsys):
    from cgpy.cli.main import main
    from cgpy.tools.bench import chart

    def no_matplotlib():
        raise chart.ChartUnavailable("the chart needs matplotlib (test)")

    monkeypatch.setattr(chart, "_pyplot", no_matplotlib)
    code = main(["bench", str(SCENE), "--backends", "numpy", "--size", "16x16", "--repeats",
                 "1", "--no-stability", "-o", str(tmp_path)])  # fmt: skip
    assert code == 0
    assert (tmp_path / "results.csv").exists() and not (tmp_path / "speed_accuracy.png").exists()
    assert "speed_accuracy.png not written" in capsys.readouterr().err


def test_usage_errors(tmp_path, capsys):
    from cgpy.cli.main import main

    assert main(["bench", str(ROOT / "shaders_cg/lab5/task4_fragment.cg")]) == 2
    assert main(["bench", str(SCENE), "--gpu-only", "--backends", "numpy"]) == 2
    with pytest.raises(SystemExit) as e:
        main(["bench", str(SCENE), "--backends", "cuda"])
    assert e.value.code == 2


def test_run_quality_presets_from_the_command_line(tmp_path: Path) -> None:
    """`cgpy run --quality` applies the presets: reference moves to NumPy float64 and says so."""
    import subprocess
    import sys

    scene = ROOT / "examples" / "lab5" / "task4_cook_torrance.toml"
    out = tmp_path / "ref.png"
    done = subprocess.run(
        [sys.executable, "-m", "cgpy.cli.main", "run", str(scene), "--quality", "reference",
         "--size", "32x32", "-o", str(out)],
        capture_output=True, text=True,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert out.is_file() and "backend numpy" in done.stderr and "float64" in done.stderr
    bad = subprocess.run(
        [sys.executable, "-m", "cgpy.cli.main", "run", str(scene), "--quality", "best", "-o",
         str(tmp_path / "x.png")],
        capture_output=True, text=True,
    )  # fmt: skip
    assert bad.returncode == 2 and not (tmp_path / "x.png").exists()
