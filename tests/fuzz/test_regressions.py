"""Replays every shrunk reproducer in regressions/: each must now compile or be a located
diagnostic (and the hand-made ones' json names the exact code; a GLSL backend's reproducer,
the verdict of every GLSL target)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from .verdict import judge

HERE = Path(__file__).resolve().parent / "regressions"
CASES = sorted(HERE.glob("*.cg"))


@pytest.mark.parametrize("path", CASES, ids=[p.stem for p in CASES])
def test_regression(path: Path) -> None:
    meta = json.loads(path.with_suffix(".json").read_text())
    include_dirs = []
    if meta.get("needs_seed_folder"):
        folder = Path(meta["needs_seed_folder"])
        if not folder.is_dir():
            pytest.skip(f"needs its seed's folder {folder} (common-shaders is not here)")
        include_dirs.append(str(folder))
    # "glsl": the reproducer failed in the GLSL backend (or its output was invalid GLSL); it
    # names the verdicts the GLSL targets may give now
    v = judge(str(path), meta["entry"], include_dirs, glsl=bool(meta.get("glsl")))
    assert v.verdict in meta["expect"], f"{meta['was']} -> {v.verdict} {v.detail}"
    if meta.get("glsl"):
        assert v.glsl and set(v.glsl.values()) <= set(meta["glsl"]), v.glsl
    if meta.get("code"):
        assert meta["code"] in v.codes
