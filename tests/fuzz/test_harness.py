"""The harness's own parts: reproducible mutants, the pool's caps, the shrinker."""

from __future__ import annotations

import time

import pytest

from . import corpus, mutate
from .pool import Pool
from .shrink import shrink
from .verdict import HANG, INTERNAL, MEMORY, OK, Verdict


def _seeds() -> list[corpus.Seed]:
    seeds = corpus.seeds("repo")
    assert seeds, "shaders_cg/ holds seed programs"
    return seeds


def test_a_seed_and_an_index_identify_a_mutant() -> None:
    seeds = _seeds()
    a = [mutate.mutant(seeds, 7, i) for i in range(50)]
    b = [mutate.mutant(seeds, 7, i) for i in range(50)]
    assert a == b
    assert len({m.data for m in a}) > 40  # and they differ from each other
    assert {m.how.split()[0] for m in a} >= {"byte", "token", "line", "truncate"}


def _sleep(seconds: float) -> Verdict:
    time.sleep(seconds)
    return Verdict(OK)


def _allocate(n: int) -> Verdict:
    _ = bytearray(n)
    return Verdict(OK)


def _die() -> Verdict:
    import os

    os._exit(3)


def _fails() -> Verdict:
    raise ValueError("harness bug")


def test_the_pool_caps_time_and_memory_and_survives_crashes() -> None:
    pool = Pool(workers=2, time_cap=1.0, memory_cap=1 << 30)
    jobs = [
        (_sleep, (0.0,)),
        (_sleep, (30.0,)),
        (_allocate, (4 << 30,)),
        (_die, ()),
        (_fails, ()),
        (_sleep, (0.0,)),
    ]
    got = dict(pool.map(jobs))
    assert [got[i].verdict for i in range(6)] == [OK, HANG, MEMORY, INTERNAL, INTERNAL, OK]
    assert "worker died" in got[3].detail


@pytest.mark.parametrize("needle", [b"BUG", b"B U G"])
def test_the_shrinker_keeps_what_fails(needle: bytes) -> None:
    data = b"\n".join([b"float a;", b"float b = 1 + 2;", needle + b" here", b"more; text"] * 5)
    small = shrink(data, lambda d: needle in d)
    assert needle in small and len(small) <= len(needle) + 1
