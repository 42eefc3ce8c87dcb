"""The last pass of a RetroArch chain is drawn as Mesa draws it into a window, and the NumPy
backend interpolates varyings in llvmpipe's float32 order (``cgpy.runtime.chain.plan``'s
``WINDOW_VERTICES``, ``cgpy.runtime.cpu.raster.llvmpipe_coefficients`` / ``interpolate``).

Found by the judge (NVIDIA's Cg runtime on Mesa under Xvfb, ``docs/retroarch.md``): a 512-texel
wide image drawn by nearest sampling to 192 pixels puts every third pixel centre exactly on a
texel edge (``(x + 0.5) * 512 / 192`` is a whole number for x = 1, 4, 7, ...).  Which texel it
takes is decided by the last bits of the interpolated texture coordinate, and those depend on
the vertex llvmpipe's triangle setup starts from, which a window's flipped rows change.  The
probe prints the sign of that rounding error: measured with the Cg runtime, the coordinate is a
hair low on the left half of the picture (-2^-25 in u) and exact on the right half; cgpy drew
it exact everywhere before (and so took the other texel on 1/3 of the columns of the ntsc and
sgb presets' stock passes).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.formats.retroarch.preset import load_preset
from cgpy.runtime.chain.runner import ChainRunner

BACKENDS = [pytest.param("gpu", marks=pytest.mark.gl), "numpy"]

VERTEX = """
void main_vertex(float4 position : POSITION, float2 tex : TEXCOORD0,
                 uniform float4x4 modelViewProj,
                 out float4 oPos : POSITION, out float2 oTex : TEXCOORD0)
{
    oPos = mul(modelViewProj, position);
    oTex = tex;
}
"""
COPY = VERTEX + """
float4 main_fragment(float2 tex : TEXCOORD0, uniform sampler2D s : TEXUNIT0) : COLOR
{
    return tex2D(s, tex);
}
"""
#: red: 0.5 + 4096 x (the texel coordinate's distance from the nearest texel edge), so 128 is
#: exact, less is low; green likewise for t
PROBE = VERTEX + """
float4 main_fragment(float2 tex : TEXCOORD0%s) : COLOR
{
    float t = tex.x * 512.0;
    float s = tex.y * 256.0;
    return float4((t - floor(t + 0.5)) * 4096.0 + 0.5, (s - floor(s + 0.5)) * 4096.0 + 0.5,
                  0.0, 1.0);
}
"""
PRESET = """shaders = 2
shader0 = copy.cg
scale_type0 = absolute
scale_x0 = 512
scale_y0 = 48
shader1 = probe.cg
"""


def _preset(folder: Path, extra_input: str = "") -> Path:
    (folder / "copy.cg").write_text(COPY)
    (folder / "probe.cg").write_text(PROBE % extra_input)
    (folder / "p.cgp").write_text(PRESET)
    return folder / "p.cgp"


def _draw(preset: Path, backend: str) -> np.ndarray:
    """The probe's picture, top row first (as cgpy run writes it)."""
    chain = load_preset(preset, DiagnosticBag())
    frame = np.full((48, 64, 4), 255, np.uint8)
    runner = ChainRunner(chain, (64, 48), (192, 144), backend=backend, texture_size=(256, 256))
    try:
        (image,) = list(runner.render([frame]))
    finally:
        runner.release()
    return np.asarray(image)[::-1].astype(int)


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_window_decides_ties_as_the_judge_measured(tmp_path: Path, backend: str) -> None:
    red = _draw(_preset(tmp_path), backend)[..., 0]
    ties = np.arange(1, 192, 3)
    left, right = ties[ties < 96], ties[ties >= 96]
    # every row alike: the error depends on x only
    assert (red == red[:1]).all()
    assert (red[:, left] < 128).all() and (red[:, left] >= 100).all()
    assert (red[:, right] == 128).all()


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_pass_that_reads_wpos_is_drawn_upright(tmp_path: Path, backend: str) -> None:
    """A window's WPOS and ddy point up: a runner drawing the window's row order would give
    such a program downward ones, so that pass keeps the upright drawing (exact coordinates
    here, the picture cgpy drew before)."""
    red = _draw(_preset(tmp_path, ", float4 wpos : WPOS"), backend)[..., 0]
    assert (red[:, 1::3] == 128).all()


@pytest.mark.gl
def test_numpy_interpolates_as_llvmpipe_in_every_vertex_order(tmp_path: Path) -> None:
    """The quad's two triangles in each order llvmpipe can start them from: the NumPy
    backend's varyings round as the GPU's, bit for bit (the probe prints 12 bits of the error
    of both coordinates)."""
    import cgpy.runtime.chain.attributes as attributes

    preset = _preset(tmp_path)
    original = attributes.quad
    orders = ([[0, 1, 2], [2, 1, 3]], [[1, 2, 0], [1, 3, 2]], [[2, 0, 1], [3, 2, 1]],
              [[0, 2, 1], [2, 3, 1]])  # fmt: skip
    try:
        for order in orders:
            def reordered(*args, order=order, **kwargs):  # noqa: ANN002, ANN003, ANN202
                mesh = original(*args, **kwargs)
                mesh.indices = np.array(order, dtype=np.uint32)
                return mesh

            attributes.quad = reordered
            import cgpy.runtime.chain.runner as runner_module

            runner_module.quad = reordered
            gpu, cpu = _draw(preset, "gpu"), _draw(preset, "numpy")
            assert np.array_equal(gpu, cpu), f"order {order}"
    finally:
        attributes.quad = original
        import cgpy.runtime.chain.runner as runner_module

        runner_module.quad = original


def test_the_judge_draws_the_probe_so(tmp_path: Path) -> None:
    """NVIDIA's Cg runtime, driven as RetroArch drives it, draws the probe as the two backends
    do (skipped where the oracle host cannot run)."""
    from cgpy.oracle.cg_chain import CgChainOracle, unavailable_reason

    if unavailable_reason() is not None:
        pytest.skip(f"Cg runtime oracle: {unavailable_reason()}")
    preset = _preset(tmp_path)
    chain = load_preset(preset, DiagnosticBag())
    frame = np.full((48, 64, 4), 255, np.uint8)
    run = CgChainOracle(chain).render([frame], texture_size=(256, 256), output_size=(192, 144))
    judge = run.frames[-1].astype(int)
    assert np.array_equal(judge[..., :3], _draw(preset, "numpy")[..., :3])
