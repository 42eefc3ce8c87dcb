"""``mipmap_inputN`` as RetroArch's GL driver has it: the frame and FBO textures are immutable
one-level storage (``gl_load_texture_image``: ``glTexStorage2D(target, 1, ...)`` wherever the
context has ARB_texture_storage), so the mipmap filter the pass asks for has one level to use and
``glGenerateMipmap`` nothing to fill: the input is sampled from level 0, bilinear or nearest as
``filter_linearN`` says.  cgpy's chain runner samples it so on both backends; the judge (NVIDIA's
Cg runtime driven as RetroArch drives it) draws the same.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cgpy.oracle.cg_chain import CgChainOracle, unavailable_reason
from cgpy.runtime.chain.plan import plan_chain
from cgpy.runtime.chain.spec import ChainSpec, PassSpec

HERE = Path(__file__).resolve().parent / "retroarch"


def _chain(mipmap: bool, linear: bool) -> ChainSpec:
    # pass 1 copies the frame into an FBO; pass 2 reads that FBO, minified 4x, to the viewport
    return ChainSpec((
        PassSpec(str(HERE / "passthrough.cg"), "source", "source", 1, 1),
        PassSpec(str(HERE / "passthrough.cg"), filter_linear=linear, mipmap_input=mipmap),
    ))  # fmt: skip


def _frame() -> np.ndarray:
    rng = np.random.default_rng(7)
    frame = rng.integers(0, 256, (32, 32, 4), dtype=np.uint8)
    frame[..., 3] = 255
    return frame


def test_the_plan_samples_a_mipmapped_input_from_level_0() -> None:
    for linear in (True, False):
        plans = plan_chain(_chain(True, linear), (32, 32), (8, 8), (32, 32))
        assert [(p.input_sampling.linear, p.input_sampling.mipmap) for p in plans] == [
            (False, False), (linear, False)]  # fmt: skip


@pytest.mark.skipif(unavailable_reason() is not None,
                    reason=f"Cg runtime oracle: {unavailable_reason()}")  # fmt: skip
@pytest.mark.parametrize("linear", [True, False])
def test_a_minified_mipmap_input_matches_the_judge(linear: bool, gl_context) -> None:  # noqa: ANN001
    from cgpy.cli.conform_chain import run_cgpy_chain

    frames = [_frame()]
    judge = CgChainOracle(_chain(True, linear)).render(frames, texture_size=(32, 32),
                                                       output_size=(8, 8)).frames[-1]  # fmt: skip
    # level 0 only: the judge draws what the same chain draws without mipmap_input
    plain = CgChainOracle(_chain(False, linear)).render(frames, texture_size=(32, 32),
                                                        output_size=(8, 8)).frames[-1]  # fmt: skip
    assert np.array_equal(judge, plain)
    for backend in ("gpu", "numpy"):
        got = run_cgpy_chain(_chain(True, linear), frames, backend, (32, 32), (8, 8))[-1]
        assert np.array_equal(got[..., :3], judge[..., :3]), backend


def _lut_chain(tmp_path: Path, linear: bool) -> ChainSpec:
    from PIL import Image

    from cgpy.runtime.chain.spec import LutSpec

    rng = np.random.default_rng(11)
    image = rng.integers(0, 256, (64, 64, 3), dtype=np.uint8)
    path = tmp_path / "table.png"
    Image.fromarray(image).save(path)
    return ChainSpec((PassSpec(str(HERE / "lut.cg")),),
                     luts=(LutSpec("table", str(path), linear, "repeat", True),))  # fmt: skip


@pytest.mark.skipif(unavailable_reason() is not None,
                    reason=f"Cg runtime oracle: {unavailable_reason()}")  # fmt: skip
@pytest.mark.parametrize("linear", [True, False])
def test_a_minified_mipmapped_lut_takes_one_level(tmp_path: Path, linear: bool,
                                                  gl_context) -> None:  # noqa: ANN001  # fmt: skip
    # gl_load_texture_data: a mipmapped LUT is GL_LINEAR_MIPMAP_NEAREST (NEAREST_MIPMAP_NEAREST
    # unless linear), not trilinear; drawn 64 -> 12 (λ ≈ 2.4: the level rounds to 2)
    from cgpy.cli.conform_chain import run_cgpy_chain

    chain = _lut_chain(tmp_path, linear)
    frames = [_frame()]
    judge = CgChainOracle(chain).render(frames, texture_size=(32, 32),
                                        output_size=(12, 12)).frames[-1]  # fmt: skip
    for backend in ("gpu", "numpy"):
        got = run_cgpy_chain(chain, frames, backend, (32, 32), (12, 12))[-1]
        assert np.array_equal(got[..., :3], judge[..., :3]), backend
