"""``pow(x, c)`` for the constants cgc rewrites (``cgpy/sema/pow_lowering.py``): which ones,
and that a negative base then has cgc's value on both backends."""

from __future__ import annotations

import numpy as np
import pytest
from cgdiff_fragment import GlFragmentRunner, wpos_lanes

import cgpy
from cgpy.backends.numpy import backend as numpy_backend

PROGRAM = """\
float4 main(float4 wpos : WPOS, uniform float4 x) : COLOR {{
    static const float k = {c};
    return pow(x, {e});
}}
"""
X = np.array([-2.0, -0.5, 0.25, 3.0])


def glsl_of(c: str, e: str = "k") -> str:
    return cgpy.compile(PROGRAM.format(c=c, e=e), stage="fragment").glsl


@pytest.mark.parametrize("c", ["0.0", "1.0", "2.0", "3.0", "-1.0", "0.5", "-0.5"])
def test_cgcs_constants_are_rewritten(c):
    assert "pow(" not in glsl_of(c)


@pytest.mark.parametrize(
    "c, e", [("4.0", "k"), ("-2.0", "k"), ("1.5", "k"), ("2.0", "float4(2, 3, 2, 2)"),
             ("2.0", "x.x")],
)  # fmt: skip
def test_other_exponents_keep_pow(c, e):
    """4, -2, 1.5, a vector of mixed values and a non-constant exponent stay pow, as in cgc."""
    assert "pow(" in glsl_of(c, e)


def test_a_base_with_side_effects_is_not_evaluated_twice():
    src = """float4 main(float4 a : TEXCOORD0) : COLOR {
    float4 b = a;
    return pow(b += 1, 2.0) + b;
}"""
    assert "pow(" in cgpy.compile(src, stage="fragment").glsl


EXPECTED = {
    "2.0": X * X, "3.0": X * X * X, "-1.0": 1 / X, "0.0": np.ones(4), "1.0": X,
}  # fmt: skip


@pytest.mark.parametrize("c", sorted(EXPECTED))
def test_a_negative_base_has_cgcs_value_on_the_numpy_backend(c):
    compiled = cgpy.compile(PROGRAM.format(c=c, e="k"), stage="fragment")
    out = numpy_backend.load(compiled.ir).run_fragment(
        {"WPOS": wpos_lanes(2, 2)}, {"x": X.astype(np.float32)}
    )
    got = np.asarray(out["COLOR0"], np.float64).reshape(-1, 4)[0]
    np.testing.assert_allclose(got, EXPECTED[c], rtol=1e-6)


@pytest.mark.gl
@pytest.mark.parametrize("c", sorted(EXPECTED))
def test_a_negative_base_has_cgcs_value_on_the_gpu(gl_context, c):
    runner = GlFragmentRunner(gl_context, (2, 2))
    compiled = cgpy.compile(PROGRAM.format(c=c, e="k"), stage="fragment")
    got = runner.run(compiled, {"x": X})[0]
    np.testing.assert_allclose(got, EXPECTED[c], rtol=1e-6)
