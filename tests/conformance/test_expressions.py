"""Expression-level differential tests: generated Cg expressions on llvmpipe and in NumPy.

Each hypothesis example is one vertex program with up to eight output expressions over
per-lane attributes and uniforms of every scalar, vector and matrix type; 128 lanes run in
one transform-feedback draw and in one NumPy call.  Both results must lie within the bound of
the reference evaluation (``cgdiff_eval``; bounds from float32 rounding, see
``docs/tolerances.md``), which also bounds their difference.  The pinned cases of
``regressions.py`` (constructs that must always be covered, and cases that once failed) run
first.
"""

from __future__ import annotations

from collections import Counter

import pytest
from cgdiff_ast import features
from cgdiff_gen import BINARY_FLOAT, TERNARY_FLOAT, UNARY_FLOAT, expression_cases
from cgdiff_run import SESSION, Stats, check_case, failure_report, hypothesis_settings
from hypothesis import given
from regressions import EXPRESSION_CASES, FOUND

#: examples per run in CI (each ~4.6 expressions × 128 lanes)
EXAMPLES = 700

#: intrinsics one CI run must reach (generated and pinned cases together)
EXPECTED_CALLS = (
    {n for n in UNARY_FLOAT if n not in ("noise_free", "neighbour")}
    | set(BINARY_FLOAT)
    | set(TERNARY_FLOAT)
    | {"noise", "dot", "length", "distance", "determinant", "cross", "lit", "normalize"}
    | {"reflect", "refract", "faceforward", "mul", "transpose", "inverse", "all", "any"}
    | {"floatToRawIntBits", "floatToIntBits", "intBitsToFloat", "clamp"}
    | {"isnan", "isinf", "isfinite"}
)

#: constructs one CI run must reach
EXPECTED_FEATURES = {
    "swizzle:scalar", "swizzle:rgba", "swizzle:xyzw", "matrix-swizzle:0-based",
    "matrix-swizzle:1-based", "select:vector", "select:scalar", "cast:matrix-block",
    "index:lane", "index:const", "ctor", "type:half3", "type:float2x3", "type:float4x2",
    "type:float1", "type:bool3", "type:int2", "op:<:vector:bool", "op:%:scalar:int",
    "op:/:vector:float", "op:&&:vector:bool", "op:*:vector:int",
}  # fmt: skip


def _check(case, gl, stats: Stats) -> None:  # noqa: ANN001
    result = check_case(case, gl)
    stats.add(result.stats)
    assert not result.failures, failure_report(case, result)


@pytest.mark.gl
@pytest.mark.parametrize("index", range(len(EXPRESSION_CASES + FOUND)))
def test_pinned_expression_case(gl_runner, index: int) -> None:
    case = (EXPRESSION_CASES + FOUND)[index]
    _check(case, gl_runner, SESSION.setdefault("pinned expressions", Stats()))


@pytest.mark.gl
def test_generated_expressions(gl_runner) -> None:
    stats = SESSION.setdefault("generated expressions", Stats())

    @hypothesis_settings(EXAMPLES)
    @given(case=expression_cases())
    def run(case) -> None:  # noqa: ANN001
        _check(case, gl_runner, stats)

    run()
    # the pinned cases (which run everywhere the generated ones run) count for coverage too
    pinned = Counter(f for case in EXPRESSION_CASES + FOUND for f in features(case))
    seen = pinned + stats.features
    calls = {k.removeprefix("call:") for k in seen if k.startswith("call:")}
    assert EXPECTED_CALLS <= calls, f"never generated: {sorted(EXPECTED_CALLS - calls)}"
    missing = EXPECTED_FEATURES - set(seen)
    assert not missing, f"never generated: {sorted(missing)}"
    # the bounds must leave most of what runs comparable, or the test says little
    assert stats.compared_share > 0.9, stats.summary()


def test_generated_expressions_numpy_only() -> None:
    """The NumPy backend against the reference, without a GL context (runs everywhere)."""
    stats = SESSION.setdefault("generated expressions, NumPy only", Stats())

    @hypothesis_settings(120)
    @given(case=expression_cases())
    def run(case) -> None:  # noqa: ANN001
        _check(case, None, stats)

    run()
    assert stats.compared_share > 0.9, stats.summary()
