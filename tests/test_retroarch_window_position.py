"""The last pass's vertex program reads the quad RetroArch feeds it, though the runners draw
that pass as Mesa draws into a window (its rows stored top first).

RetroArch's GL driver gives the last pass ``vertexes_flipped`` ({0,1, 1,1, 0,0, 1,0}) and Mesa
turns a window's y over *after* the vertex program.  The runners drew that pass by feeding the
unflipped quad instead (``WINDOW_VERTICES``), which rasterises the same but hands a program
that reads ``POSITION`` other values: libretro's misc/cocktail-table.cg, which makes its
texture coordinates from ``position.xy``, drew its two copies mirrored (56 % of the pixels
against NVIDIA's Cg runtime, issue 12).  Now the vertex program gets RetroArch's quad and the
runners turn its position over in y after it (the GLSL target's ``flip_y``, the CPU runner's).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import cgpy
from cgpy.backends.glsl.targets import DEFAULT, window_flipped
from cgpy.oracle.cg_chain import unavailable_reason
from cgpy.runtime.chain.runner import ChainRunner
from cgpy.runtime.chain.spec import ChainSpec

BACKENDS = [pytest.param("gpu", marks=pytest.mark.gl), "numpy"]

#: the texture coordinates from POSITION: the quad's corner (0, 1) first, as RetroArch has it
FROM_POSITION = """
void main_vertex(float4 position : POSITION, float2 tex : TEXCOORD0,
                 uniform float4x4 modelViewProj,
                 out float4 oPos : POSITION, out float2 oTex : TEXCOORD0)
{
    oPos = mul(modelViewProj, position);
    oTex = position.xy;
}
float4 main_fragment(float2 tex : TEXCOORD0, uniform sampler2D decal : TEXUNIT0) : COLOR
{
    return tex2D(decal, tex);
}
"""


def _frame() -> np.ndarray:
    rng = np.random.default_rng(11)
    frame = rng.integers(0, 256, (12, 16, 4), dtype=np.uint8)
    frame[..., 3] = 255
    return frame


def _run(tmp_path: Path, backend: str) -> np.ndarray:
    """The picture, bottom row first (as ``ChainRunner.render`` gives it), of the frame given
    bottom row first, in a texture of its own size (so POSITION spans the image)."""
    (tmp_path / "p.cg").write_text(FROM_POSITION)
    runner = ChainRunner(ChainSpec.single(str(tmp_path / "p.cg")), (16, 12), (16, 12),
                         backend=backend, texture_size=(16, 12))  # fmt: skip
    try:
        (out,) = runner.render([_frame()])
    finally:
        runner.release()
    return out


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_vertex_program_reading_position_sees_retroarchs_quad(
    tmp_path: Path, backend: str
) -> None:
    # the quad's y runs opposite to its texture coordinates: the picture comes out turned over
    out = _run(tmp_path, backend)
    assert np.array_equal(out[..., :3], _frame()[::-1, :, :3])


def test_the_flipped_target_turns_the_position_over_last() -> None:
    prog = cgpy.compile(FROM_POSITION, entry="main_vertex", stage="vertex", name="p.cg")
    text = prog.glsl_output(window_flipped(DEFAULT)).text
    body = text[text.index("void main()"):].splitlines()
    assert body[-2].strip() == "gl_Position.y = -gl_Position.y;"
    assert "gl_Position.y = -" not in prog.glsl


@pytest.mark.skipif(unavailable_reason() is not None,
                    reason=f"needs the Cg runtime ({unavailable_reason()})")  # fmt: skip
def test_the_cg_runtime_draws_it_so(tmp_path: Path) -> None:
    from cgpy.oracle.cg_chain import CgChainOracle

    out = _run(tmp_path, "numpy")
    (tmp_path / "p.cg").write_text(FROM_POSITION)
    judge = CgChainOracle(ChainSpec.single(str(tmp_path / "p.cg"))).render(
        [_frame()[::-1]], texture_size=(16, 12), output_size=(16, 12)).frames[-1]  # fmt: skip
    assert np.array_equal(judge[::-1][..., :3], out[..., :3])
