"""Program-level differential tests: generated Cg programs with control flow.

Locals of many types, assignments to whole variables, swizzles, vector components, matrix
rows and matrix swizzles (also compound), ``if``/``else`` on per-lane conditions, ``for``,
``while`` and ``do`` loops whose trip counts vary per lane, ``break``/``continue`` under
per-lane conditions, and ``modf``/``frexp``/``sincos`` with out arguments.  The reference
runs the same control flow per lane under masks (``cgdiff_eval``); a lane whose condition is
too close to call is left out.
"""

from __future__ import annotations

import pytest
from cgdiff_gen import program_cases
from cgdiff_run import SESSION, Stats, check_case, failure_report, hypothesis_settings
from hypothesis import given
from regressions import FOUND_PROGRAMS, PROGRAM_CASES

EXAMPLES = 300

EXPECTED_FEATURES = {
    "if", "for", "while", "do", "break", "continue", "callstmt", "call:modf", "call:frexp",
    "call:sincos", "matrix-swizzle:0-based", "decl",
}  # fmt: skip


def _check(case, gl, stats: Stats) -> None:  # noqa: ANN001
    result = check_case(case, gl)
    stats.add(result.stats)
    assert not result.failures, failure_report(case, result)


@pytest.mark.gl
@pytest.mark.parametrize("index", range(len(PROGRAM_CASES + FOUND_PROGRAMS)))
def test_pinned_program(gl_runner, index: int) -> None:
    case = (PROGRAM_CASES + FOUND_PROGRAMS)[index]
    _check(case, gl_runner, SESSION.setdefault("pinned programs", Stats()))


@pytest.mark.gl
def test_generated_programs(gl_runner) -> None:
    stats = SESSION.setdefault("generated programs", Stats())

    @hypothesis_settings(EXAMPLES)
    @given(case=program_cases())
    def run(case) -> None:  # noqa: ANN001
        _check(case, gl_runner, stats)

    run()
    missing = EXPECTED_FEATURES - set(stats.features)
    assert not missing, f"never generated: {sorted(missing)}"
    assert stats.compared_share > 0.9, stats.summary()
    # most lanes must take decidable branches, or the control flow goes untested (a close
    # call on uniforms alone poisons all 128 lanes of its program at once: ~4% in CI)
    assert stats.poisoned_lanes < 0.1 * stats.lanes, stats.summary()
