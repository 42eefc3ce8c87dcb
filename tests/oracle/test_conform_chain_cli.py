"""``cgpy conform PRESET.cgp --input F.png [--oracle cg-runtime]``: usage errors, and a small
preset (tests/oracle/retroarch/two_pass.cgp) compared with the judge, the report checked
against the pictures it wrote."""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from cgpy.oracle.cg_chain import unavailable_reason

ROOT = Path(__file__).resolve().parents[2]
PRESET = ROOT / "tests" / "oracle" / "retroarch" / "two_pass.cgp"


def cgpy(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    return subprocess.run([sys.executable, "-m", "cgpy.cli.main", *args], cwd=cwd,
                          capture_output=True, text=True, env=env)  # fmt: skip


def frame(path: Path) -> Path:
    rng = np.random.default_rng(5)
    img = rng.integers(0, 256, (12, 16, 3), dtype=np.uint8)
    Image.fromarray(img).save(path)
    return path


def test_a_preset_needs_an_input(tmp_path: Path) -> None:
    done = cgpy("conform", str(PRESET), "--oracle", "cg-runtime", cwd=tmp_path)
    assert done.returncode == 2
    assert "--input" in done.stderr and "Traceback" not in done.stderr


def test_a_preset_is_judged_by_the_cg_runtime_only(tmp_path: Path) -> None:
    done = cgpy("conform", str(PRESET), "--input", str(frame(tmp_path / "f.png")),
                "--oracle", "cgc-glsl", cwd=tmp_path)  # fmt: skip
    assert done.returncode == 2
    assert "cg-runtime" in done.stderr and "Traceback" not in done.stderr


@pytest.mark.skipif(importlib.util.find_spec("cgpy.runtime.chain.runner") is None,
                    reason="cgpy's chain runner (cgpy.runtime.chain.runner) is not in this tree")
@pytest.mark.skipif(unavailable_reason() is not None,
                    reason=f"Cg runtime oracle: {unavailable_reason()}")  # fmt: skip
def test_conform_with_the_oracle_reports_what_it_wrote(tmp_path: Path) -> None:
    done = cgpy("conform", str(PRESET), "--input", str(frame(tmp_path / "f.png")), "--scale",
                "3", "--oracle", "cg-runtime", "-o", "out", cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    assert "within tolerance" in done.stdout
    oracle = np.asarray(Image.open(tmp_path / "out" / "two_pass.cg-runtime.png").convert("RGB"))
    assert oracle.shape == (36, 48, 3)
    for backend in ("gpu", "numpy"):
        mine = np.asarray(Image.open(tmp_path / "out" / f"two_pass.{backend}.png").convert("RGB"))
        worst = int(np.abs(mine.astype(int) - oracle.astype(int)).max())
        m = re.search(rf"{backend} vs cg-runtime: max \|Δ\| (\d+)", done.stdout)
        assert m is not None and int(m.group(1)) == worst
