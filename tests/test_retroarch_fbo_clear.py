"""The texels of an FBO a pass's quad does not cover: the GL driver clears every FBO to
transparent black before the pass draws (``FBO_CLEAR_COLOR``), so a later pass reads alpha 0
there.  The gameboy console-border presets draw their screen into the middle of a viewport-sized
FBO and blend by that alpha later; the NumPy backend cleared to opaque black and drew the
backgrounds black (38 % of the pixels of ``gb-dmg-alt-2x`` matched the judge).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cgpy.oracle.cg_chain import CgChainOracle, unavailable_reason
from cgpy.runtime.chain.spec import ChainSpec, PassSpec

PROBES = Path(__file__).resolve().parent / "oracle" / "retroarch"


def _chain() -> ChainSpec:
    return ChainSpec((
        PassSpec(str(PROBES / "shrunk_quad.cg"), "source", "source", 1, 1),
        PassSpec(str(PROBES / "show_alpha.cg")),
    ))  # fmt: skip


def _frame() -> np.ndarray:
    frame = np.zeros((16, 16, 4), np.uint8)
    frame[...] = (200, 0, 0, 255)
    return frame


@pytest.mark.parametrize("backend", ["gpu", "numpy"])
def test_what_the_quad_leaves_uncovered_is_transparent_black(backend: str, request) -> None:
    from cgpy.cli.conform_chain import run_cgpy_chain

    if backend == "gpu":
        request.getfixturevalue("gl_context")
    got = run_cgpy_chain(_chain(), [_frame()], backend, (16, 16), (16, 16))[-1]
    # the middle half: the frame, opaque; around it the clear colour, alpha 0
    assert got[8, 8, :3].tolist() == [200, 255, 255]
    assert got[1, 1, :3].tolist() == [0, 0, 0]
    assert got[14, 2, :3].tolist() == [0, 0, 0]


@pytest.mark.skipif(unavailable_reason() is not None,
                    reason=f"Cg runtime oracle: {unavailable_reason()}")  # fmt: skip
def test_the_uncovered_texels_match_the_judge(gl_context) -> None:  # noqa: ANN001
    from cgpy.cli.conform_chain import run_cgpy_chain

    judge = CgChainOracle(_chain()).render([_frame()], texture_size=(16, 16),
                                           output_size=(16, 16)).frames[-1]  # fmt: skip
    assert judge[1, 1, :3].tolist() == [0, 0, 0] and judge[8, 8, 0] == 200
    for backend in ("gpu", "numpy"):
        got = run_cgpy_chain(_chain(), [_frame()], backend, (16, 16), (16, 16))[-1]
        assert np.array_equal(got[..., :3], judge[..., :3]), backend
