"""What the judge computes for the assembly profiles' arithmetic, and that cgpy's
``arithmetic="arbfp1"`` (``cgpy/sema/arithmetic.py``) computes the same, bit for bit.

NVIDIA's Cg runtime, as RetroArch drives it on Mesa, compiles a pass in arbfp1; llvmpipe runs
the ARB program.  A chain of two float-framebuffer passes: the first writes operands made from
the frame's bytes (``retroarch/probe_operands.cg``: the same float32 numbers on every
implementation, checked), the second applies the operations; the oracle's dump of both passes
gives the judge's operands and results, which are checked against float32 formulas here, and
cgpy's chain runner draws the same chain on both backends."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cgpy.oracle.cg_chain import CgChainOracle, unavailable_reason
from cgpy.runtime.chain.runner import ChainRunner
from cgpy.runtime.chain.spec import ChainSpec, PassSpec

OPERANDS = str(Path(__file__).resolve().parent / "retroarch" / "probe_operands.cg")
F = np.float32
FRAME = (64, 48)

pytestmark = pytest.mark.skipif(
    unavailable_reason() is not None, reason=f"Cg runtime oracle: {unavailable_reason()}"
)

PASS = """
void main_vertex(float4 position : POSITION, float2 tex : TEXCOORD0,
                 uniform float4x4 modelViewProj, out float4 oPosition : POSITION,
                 out float2 oTex : TEXCOORD0)
{{ oPosition = mul(modelViewProj, position); oTex = tex; }}

float4 main_fragment(float2 tex : TEXCOORD0, uniform sampler2D s0 : TEXUNIT0) : COLOR
{{
    float4 o = tex2D(s0, tex);
    float x = o.x, y = o.y, z = o.z, w = o.w;
    return float4({ops});
}}
"""


def _chain(tmp_path: Path, ops: str) -> ChainSpec:
    path = tmp_path / "ops.cg"
    path.write_text(PASS.format(ops=ops))
    fbo = {"float_framebuffer": True, "filter_linear": False}
    return ChainSpec((
        PassSpec(OPERANDS, "source", "source", 1, 1, **fbo),  # type: ignore[arg-type]
        PassSpec(str(path), "source", "source", 1, 1, **fbo),  # type: ignore[arg-type]
        PassSpec(OPERANDS),
    ))  # fmt: skip


def _frame() -> np.ndarray:
    return np.random.default_rng(3).integers(0, 256, (FRAME[1], FRAME[0], 4), dtype=np.uint8)


def judge(tmp_path: Path, ops: str) -> tuple[np.ndarray, np.ndarray]:
    """The judge's operands and results, (h, w, 4) float32 each, top row first."""
    run = CgChainOracle(_chain(tmp_path, ops)).render(
        [_frame()], texture_size=(64, 64), output_size=FRAME, dump=True
    )
    return run.passes[0][0], run.passes[0][1]


def cgpy_passes(tmp_path: Path, ops: str, backend: str, arithmetic: str) -> list[np.ndarray]:
    """What cgpy's chain runner drew into the two float FBOs, top row first."""
    runner = ChainRunner(_chain(tmp_path, ops), FRAME, FRAME, backend=backend,
                         texture_size=(64, 64), arithmetic=arithmetic)  # fmt: skip
    try:
        runner.render_frame(np.ascontiguousarray(_frame()[::-1]), 0)
        out = []
        for p in runner.passes[:2]:
            if backend == "gpu":
                tex = p.target.texture
                data = np.frombuffer(tex.read(), np.float32).reshape(tex.height, tex.width, 4)
            else:
                data = np.asarray(p.runner.framebuffer.color, np.float32)
            out.append(data[: FRAME[1], : FRAME[0]][::-1])
        return out
    finally:
        runner.release()


def same(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return (a == b) | (np.isnan(a) & np.isnan(b))


def test_the_judge_divides_by_a_reciprocal_and_roots_the_absolute_value(tmp_path: Path) -> None:
    """arbfp1's ``x / y`` is ``x * RCP(y)`` with RCP the float32 1/y, not folded back into a
    quotient; ``sqrt(z)`` (RCP(RSQ(z))) is exactly ``sqrt(|z|)`` (Mesa folds the pair),
    ``rsqrt(z)`` is ``1 / sqrt(|z|)``."""
    operands, r = judge(tmp_path, "x / y, sqrt(z), rsqrt(z), 0")
    x, y, z = operands[..., 0], operands[..., 1], operands[..., 2]
    one = F(1)
    assert np.count_nonzero(x / y != x * (one / y)) > 100  # the two can be told apart
    assert np.count_nonzero(z < 0) > 100
    assert same(r[..., 0], x * (one / y)).all()
    assert same(r[..., 1], np.sqrt(np.abs(z))).all()
    assert same(r[..., 2], one / np.sqrt(np.abs(z))).all()


def test_the_judge_does_not_fuse_multiply_and_add(tmp_path: Path) -> None:
    """MAD is a rounded product, then a rounded sum (as both backends compute ``a * b + c``)."""
    operands, r = judge(tmp_path, "x * y + z, lerp(x, y, w), 0, 0")
    x, y, z, w = (operands[..., k] for k in range(4))
    fused = (x.astype(np.float64) * y + z).astype(F)
    assert np.count_nonzero(fused != x * y + z) > 100
    assert same(r[..., 0], x * y + z).all()
    assert same(r[..., 1], x + w * (y - x)).all()


#: operations the NumPy backend computes exactly as llvmpipe does once lowered; the GPU backend
#: also gets the ones through llvmpipe's own transcendental functions (tan, exp)
EXACT = "x / y, sqrt(z), fmod(x, w), smoothstep(w, x, y)"
MORE = "mod(x, y), tan(x), exp(z), fmod(float2(x, z), float2(y, w)).y"


@pytest.mark.parametrize("backend, ops", [("gpu", EXACT), ("gpu", MORE), ("numpy", EXACT)])
def test_cgpy_computes_what_the_judge_computes(tmp_path: Path, backend: str, ops: str) -> None:
    operands, want = judge(tmp_path, ops)
    got_operands, got = cgpy_passes(tmp_path, ops, backend, "arbfp1")
    assert (got_operands == operands).all()  # the same numbers go in
    for k in range(4):
        assert same(got[..., k], want[..., k]).all(), f"{ops}: channel {k}"


@pytest.mark.parametrize("backend", ["gpu", "numpy"])
def test_without_the_lowering_cgpy_divides_otherwise(tmp_path: Path, backend: str) -> None:
    """The mutation: with cgc's GLSL arithmetic (``x / y``, NaN roots, the library's fmod) the
    comparison above fails on every one of these operations."""
    _, want = judge(tmp_path, EXACT)
    _, got = cgpy_passes(tmp_path, EXACT, backend, "glsl")
    for k in range(3):
        assert not same(got[..., k], want[..., k]).all(), f"{EXACT}: channel {k}"
