"""What the judge computes for a vertex program's branches, and that cgpy's
``arithmetic="arbfp1"`` (``cgpy/sema/flatten.py``) computes the same on both backends.

NVIDIA's Cg runtime, as RetroArch drives it on Mesa, compiles a pass's vertex program in
arbvp1, which has no branches: cgc computes both arms and picks with ``MAD``, and Mesa's NIR
folds most of those picks back into exact selects, but not those after an early ``return``.
The probes (``retroarch/probe_flatten*.cg``) write four vertex-program values each into a float
framebuffer; ``tests/test_flatten.py`` checks the same values without the judge."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cgpy.oracle.cg_chain import CgChainOracle, unavailable_reason
from tests.test_flatten import PROBES, cgpy_values, expected

pytestmark = pytest.mark.skipif(
    unavailable_reason() is not None, reason=f"Cg runtime oracle: {unavailable_reason()}"
)


def judge_values(probe: Path) -> np.ndarray:
    """The four values the judge's vertex program computes, read back at one pixel."""
    from tests.test_flatten import FRAME, TEXTURE, chain, frame

    run = CgChainOracle(chain(probe)).render([frame()], texture_size=TEXTURE,
                                             output_size=FRAME, dump=True)  # fmt: skip
    data = np.asarray(run.passes[0][0], np.float32)
    assert _same(data, data[:1, :1])  # one value each, the same at every pixel
    return data[FRAME[1] // 2, FRAME[0] // 2]


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(((a == b) | (np.isnan(a) & np.isnan(b))).all())


@pytest.mark.parametrize("probe", PROBES, ids=lambda p: p.stem)
def test_the_judge_computes_what_the_probe_says(probe: Path) -> None:
    got = judge_values(probe)
    assert _same(got, expected(probe, "arbfp1")), got


@pytest.mark.parametrize("backend", ["gpu", "numpy"])
@pytest.mark.parametrize("probe", PROBES, ids=lambda p: p.stem)
def test_cgpy_computes_what_the_judge_computes(probe: Path, backend: str) -> None:
    want = judge_values(probe)
    assert _same(cgpy_values(probe, backend, "arbfp1"), want)
    # and without the lowering, it does not
    assert not _same(cgpy_values(probe, backend, "glsl"), want)
