"""Mutated CgFX effects get a verdict, never an internal error: every mutant of the toolkit's
effects and of tests/cgfx/cases/ (the fuzzer's mutations: bytes, tokens, lines, swaps) either
reads, with its techniques judged and each pass's programs chosen, or raises ``CgError``.

``CGPY_EFFECT_FUZZ_INPUTS`` sets how many (default 150; the slow test runs 1,500 more).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

import cgpy.api
from cgpy.core.diagnostics import CgError

from .corpus import Seed
from .mutate import mutant

HERE = Path(__file__).resolve().parents[1]
TOOLKIT = Path("/usr/share/doc/nvidia-cg-doc/examples")
SEEDS = [
    Seed(p, "main", p.parent)
    for p in sorted(TOOLKIT.rglob("*.cgfx")) + sorted((HERE / "cgfx" / "cases").glob("*.cgfx"))
]
INPUTS = int(os.environ.get("CGPY_EFFECT_FUZZ_INPUTS", "150"))


def _judge(data: bytes) -> str:
    text = data.decode("utf-8", "replace")
    try:
        compiled = cgpy.api.compile_effect(text, name="mutant.cgfx")
    except CgError:
        return "diagnostic"
    for t in compiled.effect.techniques:
        for p in t.passes:
            for stage in ("vertex", "fragment"):
                try:
                    compiled.choose_program(t, t.passes.index(p), stage)
                except CgError:
                    pass
    return "ok"


def _campaign(seed: int, count: int) -> dict[str, int]:
    verdicts = {"ok": 0, "diagnostic": 0}
    for index in range(count):
        m = mutant(SEEDS, seed, index)
        try:
            verdicts[_judge(m.data)] += 1
        except Exception as e:  # noqa: BLE001 - an internal error is what this test looks for
            where = f"mutant ({seed}, {index}) [{m.how}]"
            raise AssertionError(f"{where}: {type(e).__name__}: {e}") from e
    return verdicts


def test_mutated_effects_get_a_verdict():
    verdicts = _campaign(20261216, INPUTS)
    assert verdicts["ok"] > 0 and verdicts["diagnostic"] > 0, verdicts


@pytest.mark.slow
def test_many_mutated_effects_get_a_verdict():
    _campaign(1216, 1500)
