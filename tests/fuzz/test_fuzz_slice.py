"""The CI slice: a fixed seed's mutants of the toolkit examples and shaders_cg/ (common-shaders
too where it is present), every one judged under the pool's caps.

``CGPY_FUZZ_INPUTS`` sets the slice's size (default 1,500); ``CGPY_FUZZ_TABLE=path`` writes the
verdict table there.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from . import campaign, corpus
from .pool import Pool

SEED = 20261216
INPUTS = int(os.environ.get("CGPY_FUZZ_INPUTS", "1500"))
#: the parts of cgpy this branch answers for: front end, file reading and the harness itself
FRONT_END = (
    "cgpy/frontend/",
    "cgpy/api.py",
    "cgpy/core/",
    "harness",
    "worker died",
    "HANG",
    "MEMORY",
)


@pytest.fixture(scope="module")
def report() -> campaign.Report:
    seeds = corpus.seeds("toolkit") + corpus.seeds("repo")
    if not seeds:
        pytest.skip("no seed programs: the Cg Toolkit examples are installed by .ci/install")
    pool = Pool(workers=2, time_cap=20.0, memory_cap=3 << 30)
    report = campaign.mutants(seeds, SEED, 0, INPUTS, pool, glsl=True)
    if os.environ.get("CGPY_FUZZ_TABLE"):  # for CI's artefacts and docs/reliability.md
        Path(os.environ["CGPY_FUZZ_TABLE"]).write_text(report.table() + "\n")
    return report


def test_every_mutant_gets_a_verdict(report: campaign.Report) -> None:
    assert report.inputs == INPUTS
    assert report.verdicts["ok"] > 0 and report.verdicts["diagnostic"] > 0


def test_no_front_end_failure(report: campaign.Report) -> None:
    mine = {s: f for s, f in report.failures.items() if any(k in s for k in FRONT_END)}
    assert not mine, report.table()


def test_no_failure_at_all(report: campaign.Report) -> None:
    assert not report.failures, report.table()
