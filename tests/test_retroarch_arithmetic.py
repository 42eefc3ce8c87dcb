"""The RetroArch chain's arithmetic: ``cgpy run``, ``cgpy convert`` and the chain runner compute
divisions and square roots as RetroArch's Cg driver does on Mesa (arbfp1: ``x * RCP(y)``, the
root of ``|x|``; ``cgpy/sema/arithmetic.py``) unless ``--arithmetic`` says otherwise."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from cgpy.cli.main import main
from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import SourceRegistry
from cgpy.runtime.chain.spec import ChainSpec
from tests.test_retroarch_run import BACKENDS, _run, _shader

#: the square root of a number below zero: a colour in arbfp1 (RSQ of |x|), NaN in GLSL
ROOT = _shader("return float4(sqrt(tex.x - 2.0).xxx, 1.0);")
#: a division, to see in the converted text
DIVIDE = _shader("return tex2D(s, tex / IN.texture_size * IN.video_size);")


def _frame() -> np.ndarray:
    return np.full((4, 4, 4), 255, np.uint8)


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_chain_runner_takes_arbfp1s_root_by_default(tmp_path: Path, backend: str) -> None:
    (tmp_path / "root.cg").write_text(ROOT)
    spec = ChainSpec.single(str(tmp_path / "root.cg"))
    default = _run(spec, [_frame()], (4, 4), backend)[0]
    glsl = _run(spec, [_frame()], (4, 4), backend, arithmetic="glsl")[0]
    # sqrt(|tex.x - 2|) is about 1.4 to 1.9: white; NaN is written as 0
    assert (default[..., :3] == 255).all()
    assert (glsl[..., :3] == 0).all()


def test_cgpy_run_takes_arithmetic(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "root.cg").write_text(ROOT)
    Image.fromarray(np.full((4, 4, 3), 255, np.uint8), "RGB").save(tmp_path / "frame.png")
    common = ["run", "root.cg", "--input", "frame.png", "--backend", "numpy"]
    assert main([*common, "-o", "a.png"]) == 0
    assert main([*common, "-o", "g.png", "--arithmetic", "glsl"]) == 0
    assert (np.asarray(Image.open("a.png"))[..., :3] == 255).all()
    assert (np.asarray(Image.open("g.png"))[..., :3] == 0).all()


@pytest.mark.parametrize("arithmetic, written", [("arbfp1", True), ("glsl", False)])
def test_convert_writes_the_reciprocal(tmp_path: Path, arithmetic: str, written: bool) -> None:
    from cgpy.formats.retroarch.convert import convert

    (tmp_path / "div.cg").write_text(DIVIDE)
    out = convert(tmp_path / "div.cg", "glsl-retroarch", DiagnosticBag(), SourceRegistry(),
                  arithmetic)  # fmt: skip
    (text,) = out.texts.values()
    assert ("vec2(1.0) / " in text) is written
