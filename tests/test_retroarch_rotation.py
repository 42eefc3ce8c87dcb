"""RetroArch's rotation (``cgpy run ... --rotation N``): the GL driver gives the pass to the screen
``modelViewProj`` = rotate_z(90° x N) · ortho (``gl2_set_projection(gl, &default_ortho,
true)``); the FBO passes keep the plain ortho (``mvp_no_rot``).  The picture turns N quarter
turns counter-clockwise, filling the viewport."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from helpers.chain_sources import COPY

from cgpy.formats.retroarch.preset import load_preset
from cgpy.runtime.chain.plan import MVP, rotated_mvp
from cgpy.runtime.chain.runner import ChainRunner
from cgpy.runtime.chain.spec import ChainSpec

BACKENDS = [pytest.param("gpu", marks=pytest.mark.gl), "numpy"]



def _frame() -> np.ndarray:
    rng = np.random.default_rng(11)
    img = rng.integers(0, 256, (12, 16, 4), dtype=np.uint8)
    img[..., 3] = 255
    return img


def _run(spec: ChainSpec, frame: np.ndarray, viewport: tuple[int, int], backend: str,
         rotation: int) -> np.ndarray:  # fmt: skip
    runner = ChainRunner(spec, (16, 12), viewport, backend=backend, rotation=rotation)
    try:
        (out,) = runner.render([frame])
    finally:
        runner.release()
    return out


def test_the_rotated_matrix_is_retroarchs() -> None:
    assert rotated_mvp(0) == MVP and rotated_mvp(4) == MVP
    m = np.asarray(rotated_mvp(1)).reshape(4, 4)
    # rotate_z(90°) · ortho: x' = -y, y' = x (cosf(pi/2) is -4.4e-8, not 0)
    np.testing.assert_allclose(m[:2], [[0, -2, 0, 1], [2, 0, 0, -1]], atol=1e-6)
    assert m[0, 0] != 0.0


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("rotation", [1, 2, 3])
def test_the_picture_turns_counter_clockwise(tmp_path: Path, backend: str, rotation: int) -> None:
    (tmp_path / "copy.cg").write_text(COPY)
    frame = _frame()
    size = (12, 16) if rotation % 2 else (16, 12)
    out = _run(ChainSpec.single(str(tmp_path / "copy.cg")), frame, size, backend, rotation)
    upright = frame[::-1]  # the runner's frames and pictures are bottom row first
    assert np.array_equal(out[::-1], np.rot90(upright, rotation))


@pytest.mark.parametrize("backend", BACKENDS)
def test_only_the_pass_to_the_screen_turns(tmp_path: Path, backend: str) -> None:
    (tmp_path / "copy.cg").write_text(COPY)
    (tmp_path / "p.cgp").write_text("shaders = 2\nshader0 = copy.cg\nscale_type0 = source\n"
                                    "shader1 = copy.cg\n")  # fmt: skip
    frame = _frame()
    out = _run(load_preset(tmp_path / "p.cgp"), frame, (12, 16), backend, 1)
    # the FBO pass copies the frame unturned; turned twice it would be upside down
    assert np.array_equal(out[::-1], np.rot90(frame[::-1], 1))


def test_cgpy_run_turns_the_default_viewport(tmp_path: Path) -> None:
    from PIL import Image

    (tmp_path / "copy.cg").write_text(COPY)
    Image.fromarray(_frame()[::-1], "RGBA").save(tmp_path / "f.png")
    r = subprocess.run([sys.executable, "-m", "cgpy.cli.main", "run", str(tmp_path / "copy.cg"),
                        "--input", str(tmp_path / "f.png"), "--rotation", "1", "--backend",
                        "numpy", "-o", str(tmp_path / "out.png")],
                       capture_output=True, text=True, timeout=300)  # fmt: skip
    assert r.returncode == 0, r.stderr
    with Image.open(tmp_path / "out.png") as im:
        assert im.size == (12, 16)
        picture = np.asarray(im.convert("RGBA"))
    assert np.array_equal(picture, np.rot90(_frame()[::-1], 1))


def test_letterbox_is_gl2_set_viewports() -> None:
    from cgpy.runtime.chain.plan import letterbox

    # 4:3 in a 64x32 window: delta = (0.667 - 1)/2 + 0.5 = 1/3: x = roundf(64 / 6) = 11,
    # w = roundf(2 * 64 / 3) = 43
    assert letterbox((64, 32), 4 / 3) == (11, 0, 43, 32)
    # 4:3 in a 40x60 window: the height shrinks, y from the bottom
    assert letterbox((40, 60), 4 / 3) == (0, 15, 40, 30)
    assert letterbox((64, 48), 4 / 3) == (0, 0, 64, 48)


def test_cgpy_run_keeps_an_aspect_ratio(tmp_path: Path) -> None:
    from PIL import Image

    (tmp_path / "copy.cg").write_text(COPY)
    Image.fromarray(_frame()[::-1], "RGBA").save(tmp_path / "f.png")
    r = subprocess.run([sys.executable, "-m", "cgpy.cli.main", "run", str(tmp_path / "copy.cg"),
                        "--input", str(tmp_path / "f.png"), "--aspect", "4:3", "--output-size",
                        "64x32", "--backend", "numpy", "-o", str(tmp_path / "out.png")],
                       capture_output=True, text=True, timeout=300)  # fmt: skip
    assert r.returncode == 0, r.stderr
    with Image.open(tmp_path / "out.png") as im:
        assert im.size == (64, 32)
        picture = np.asarray(im.convert("RGB"))
    assert (picture[:, :11] == 0).all() and (picture[:, 54:] == 0).all()
    # the picture fills the 43x32 box: its corners are the frame's (nearest, upright)
    upright = _frame()[::-1]
    assert np.array_equal(picture[0, 11], upright[0, 0, :3])
    assert np.array_equal(picture[-1, 53], upright[-1, -1, :3])
