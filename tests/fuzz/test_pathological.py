"""The hand-written pathological inputs, each judged in the pool (time and memory capped)."""

from __future__ import annotations

import pytest

from . import campaign, pathological
from .pool import Pool
from .verdict import BAD

CASES = pathological.cases()


def _check(cases: list[pathological.Case], time_cap: float, glsl: bool = False) -> list[str]:
    pool = Pool(workers=2, time_cap=time_cap, memory_cap=3 << 30)
    wrong = []
    for case, v in campaign.pathological(cases, pool, glsl=glsl):
        good = v.verdict not in BAD and (case.expect == "any" or v.verdict == case.expect)
        if case.code is not None and case.code not in v.codes:
            good = False
        if not good:
            wrong.append(
                f"{case.name}: expected {case.expect} {case.code or ''}, got "
                f"{v.verdict} {v.detail} {v.codes[:3]}"
            )
    return wrong


def test_front_end_cases() -> None:
    cases = [c for c in CASES if c.owner == "frontend" and not c.slow]
    assert len(cases) > 40
    assert not _check(cases, time_cap=60.0)


@pytest.mark.slow
def test_slow_front_end_cases() -> None:
    """A 1 MB file, a 2^18-token expansion, a 2^24-token one (stopped by the token limit)."""
    cases = [c for c in CASES if c.owner == "frontend" and c.slow]
    assert not _check(cases, time_cap=300.0)


def test_other_cases() -> None:
    """Sema and backends, each accepted one's GLSL written and validated (1,000 nested struct
    types took 79 s in the GLSL backend before its hashing was made linear)."""
    cases = [c for c in CASES if c.owner != "frontend"]
    assert not _check(cases, time_cap=60.0, glsl=True)


@pytest.mark.slow
def test_nesting_cases_through_the_glsl_backend() -> None:
    """The nesting limit's programs written as GLSL and validated (a 1,000-term sum, 1,000
    ternaries, else-ifs and blocks were quadratic in the GLSL backend)."""
    cases = [c for c in CASES if c.name.startswith("nesting ") and c.expect == "ok"]
    assert len(cases) == 5
    assert not _check(cases, time_cap=60.0, glsl=True)
