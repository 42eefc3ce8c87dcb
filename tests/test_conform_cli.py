"""``cgpy conform``: the report, the files it writes, its exit status and its usage errors.

The numbers it prints are checked against the two images it wrote, measured here; the failing
case is made by running the NumPy side in float16, which moves the teapot's silhouette and its
highlight by more than a level.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
LAB = ROOT / "examples" / "lab5"
STABILITY = ROOT / "examples" / "stability"


def cgpy(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    return subprocess.run([sys.executable, "-m", "cgpy.cli.main", *args], cwd=cwd,
                          capture_output=True, text=True, env=env)  # fmt: skip


def _png(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB")).astype(int)


@pytest.mark.gl
def test_conform_within_tolerance_writes_both_images_and_the_diff(gl_context, tmp_path):
    done = cgpy("conform", str(LAB / "task3_phong.toml"), "--size", "128x128", "-o", "cmp",
                cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    assert "within tolerance" in done.stdout
    gpu = _png(tmp_path / "cmp" / "task3_phong.gpu.png")
    numpy_ = _png(tmp_path / "cmp" / "task3_phong.numpy.png")
    diff = _png(tmp_path / "cmp" / "task3_phong.diff.png")
    delta = np.abs(gpu - numpy_).max(axis=2)
    # the printed max |Δ| is the largest difference between the two images it wrote
    printed = int(re.search(r"max \|Δ\| (\d+)", done.stdout).group(1))
    assert printed == delta.max()
    # the heat map is black exactly where the images agree (no coverage mismatch here)
    assert "0 mismatches" in done.stdout
    assert np.array_equal((diff == 0).all(axis=2), delta == 0)
    # the histogram's R row adds up to the pixels compared
    row = re.search(r"^\s+R\s+([\d ]+)$", done.stdout, re.M).group(1).split()
    compared = int(re.search(r"of (\d+) \(", done.stdout).group(1))
    assert sum(map(int, row)) == compared > 0


@pytest.mark.gl
def test_conform_over_tolerance_exits_1(gl_context, tmp_path):
    done = cgpy("conform", str(LAB / "task4_cook_torrance.toml"), "--size", "128x128",
                "--precision", "float16", "-o", ".", cwd=tmp_path)  # fmt: skip
    assert done.returncode == 1, done.stdout + done.stderr
    assert "OVER TOLERANCE" in done.stdout and "numpy: float16" in done.stdout
    over = float(re.search(r"pixels over 1 level: \d+ of \d+ \(([\d.]+)%\)", done.stdout)[1])
    assert over > 0.1
    assert (tmp_path / "task4_cook_torrance.diff.png").is_file()


@pytest.mark.gl
def test_conform_tolerance_options_decide(gl_context, tmp_path):
    args = ["conform", str(LAB / "task4_cook_torrance.toml"), "--size", "96x96",
            "--precision", "float16", "-o", "."]  # fmt: skip
    loose = cgpy(*args, "--tolerance", "255", "--max-coverage", "100", cwd=tmp_path)
    assert loose.returncode == 0, loose.stdout + loose.stderr
    capped = cgpy(*args, "--tolerance", "255", "--max-coverage", "100", "--max-delta", "0",
                  cwd=tmp_path)  # fmt: skip
    assert capped.returncode == 1 and "max |Δ| <= 0" in capped.stdout


@pytest.mark.gl
def test_conform_a_vertex_fragment_pair_with_run_options(gl_context, tmp_path):
    shaders = ROOT / "shaders_cg" / "lab5"
    done = cgpy("conform", str(shaders / "task5_wood_vertex.cg"),
                str(shaders / "task5_wood_fragment.cg"), "--mesh", "quad", "--size", "64x64",
                "--state", "modelViewProj=MODELVIEW_PROJECTION",
                "--texture", f"decal={ROOT / 'examples' / 'textures' / 'wood.png'}",
                "--filter", "mipmap", "-o", "pair", cwd=tmp_path)  # fmt: skip
    assert done.returncode in (0, 1), done.stderr
    if done.returncode == 1:
        assert "OVER TOLERANCE" in done.stdout, done.stderr
    assert (tmp_path / "pair" / "task5_wood_fragment.numpy.png").is_file()


@pytest.mark.gl
def test_conform_every_frame_of_an_animation(gl_context, tmp_path):
    import gpu_drivers

    over = max(0.1, 100 * gpu_drivers.for_context(gl_context).over_one_level)  # percent
    done = cgpy("conform", str(LAB / "task2_lambert_spin.toml"), "--size", "48x48",
                "--frames", "2", "-o", "anim", "--max-over", f"{over:g}",
                cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    assert "frame 0: ok" in done.stdout and "frame 1: ok" in done.stdout
    for k in range(2):
        assert (tmp_path / "anim" / f"task2_lambert_spin_{k:03d}.gpu.png").is_file()


@pytest.mark.gl
def test_conform_check_reports_the_numpy_sides_nans(gl_context, tmp_path):
    scene = STABILITY / "normalize_zero.toml"
    fragment = ROOT / "shaders_cg" / "stability" / "normalize_zero_fragment.cg"
    line = next(
        i for i, t in enumerate(fragment.read_text().splitlines(), 1) if "normalize(lightDir)" in t
    )
    done = cgpy("conform", str(scene), "--size", "64x64", "--check", "-o", ".", cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    covered = int(re.search(r"coverage: gpu (\d+)", done.stdout).group(1))
    # saturate() turns the NaN of normalize(0) into 0: no colour is NaN, every fragment made one
    assert f"check: 0 of {covered} visible fragments are NaN or infinite" in done.stdout
    assert f"{covered} more fragments computed a NaN or Inf" in done.stdout
    assert f"{covered} fragments first at {fragment}:{line}" in done.stdout


def test_share_over_counts_pixels_by_their_worst_channel():
    from cgpy.tools.compare import compare

    a = np.zeros((2, 5, 4), np.uint8)
    b = a.copy()
    b[0, 0, 0], b[0, 1, 1], b[0, 2, 2], b[1, 0, 0], b[1, 0, 2] = 1, 2, 3, 5, 9
    m = compare(a, b)
    # worst channel per pixel: 1, 2, 3, 9 and six zeros
    assert [m.share_over(k) for k in (0, 1, 2, 3, 8, 9)] == [0.4, 0.3, 0.2, 0.1, 0.1, 0.0]
    assert m.share_over(1) == m.share_over_1
    assert m.passes(min_within_1=0.8, levels=2) and not m.passes(min_within_1=0.8, levels=1)
    assert not m.passes(1.0, 0.0, max_delta=8) and m.passes(1.0, 0.0, max_delta=9)


@pytest.mark.parametrize(
    "args, message",
    [
        (["--backend", "gpu"], "conform draws with both backends"),
        (["a.cg", "b.cg", "c.cg"], "give either SCENE.toml or VERTEX.cg FRAGMENT.cg"),
        (["--tolerance", "300"], "8-bit levels are 0..255"),
    ],
)
def test_conform_usage_errors_exit_2(tmp_path, args, message):
    base = [] if any(a.endswith(".cg") for a in args) else [str(LAB / "task2_lambert.toml")]
    done = cgpy("conform", *base, *args, cwd=tmp_path)
    assert done.returncode == 2 and message in done.stderr
    assert "Traceback" not in done.stderr
