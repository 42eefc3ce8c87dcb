"""Drawing one Cg source as a bare RetroArch shader (one pass, 16x12 frame to a 16x12 viewport)
on a backend, from a random opaque frame: what several RetroArch tests look at."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cgpy.runtime.chain.runner import ChainRunner
from cgpy.runtime.chain.spec import ChainSpec


def draw_single_pass(tmp_path: Path, text: str, backend: str,
                     seed: int) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """``text`` written to ``tmp_path/p.cg`` and drawn once; (the picture, the frame drawn)."""
    (tmp_path / "p.cg").write_text(text)
    rng = np.random.default_rng(seed)
    frame = rng.integers(0, 256, (12, 16, 4), dtype=np.uint8)
    frame[..., 3] = 255
    runner = ChainRunner(ChainSpec.single(str(tmp_path / "p.cg")), (16, 12), (16, 12),
                         backend=backend)  # fmt: skip
    try:
        (out,) = runner.render([frame])
    finally:
        runner.release()
    return out, frame
