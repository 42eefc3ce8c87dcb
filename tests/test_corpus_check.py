"""The corpus check (``benchmarks/corpus_check.py``) as tests: cgpy against cgc on real Cg.

A slice runs in the default run (a few toolkit programs and, where common-shaders is fetched,
a fixed sample of libretro's); the whole sweep (every toolkit and libretro vertex/fragment
program, with the render smoke test) is ``-m slow``.  Each program must give cgc's verdict,
valid GLSL where it is accepted, the first error on cgc's line where both reject, and never
an internal error or a time-out; the disagreements still open are listed, with their reasons,
in ``corpus_check.KNOWN`` (and docs/compatibility.md), and each of them must still disagree.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))

import corpus_check as cc  # noqa: E402
from cgc_oracle import find_cgc  # noqa: E402

HAVE_CGC = find_cgc() is not None
needs_cgc = pytest.mark.skipif(not HAVE_CGC, reason="cgc (NVIDIA Cg Toolkit) is not installed")

#: the default run's slice of libretro: one program of each kind of construct the sweep found
#: (struct casts, flat initialisers, GLSL names, struct constructors, switch-free classics,
#: sampler copies)
LIBRETRO_SLICE = (
    "xbr/shaders/xbr-lv1-noblend.cg",
    "xbr/shaders/xbr-lv3-multipass/xbr-lv3-pass1.cg",
    "motionblur/shaders/motionblur-simple.cg",
    "crt/shaders/crt-easymode-halation/crt-easymode-halation.cg",
    "crt/shaders/zfast_crt.cg",
    "crt/shaders/glow/resolve.cg",
    "nedi/shaders/nedi-pass0.cg",
    "misc/image-adjustment.cg",
    "crt/shaders/crt-hyllian-glow/resolve2.cg",
    "mudlord/shaders/blur.cg",
    "dithering/shaders/mdapt/passes/mdapt-pass3.cg",
    # samplers copied (sema/samplers.py): into a global, into a struct passed on, untyped
    "crt/shaders/crt-lottes-multipass/horz3.cg",
    "handheld/shaders/lcd-shader/lcd-pass-3.cg",
    "mudlord/shaders/waterpaint-mudlord.cg",
    # a struct returned with a semantic on the function too
    "crt/shaders/phosphorlut-v3/phosphorlut-pass1.cg",
)
TOOLKIT_SLICE = tuple(f"OpenGL/basic/0{i}_" for i in range(1, 10))


def _slice() -> list[cc.Program]:
    toolkit = [p for p in cc.toolkit_programs() if p.rel.startswith(TOOLKIT_SLICE)]
    libretro = [p for p in cc.libretro_programs() if p.rel in LIBRETRO_SLICE]
    return toolkit + libretro


def _check(rows: list[cc.Row]) -> None:
    problems = {}
    for row in rows:
        problem = row.problem()
        known = cc.KNOWN.get(row.program.id)
        if known is not None:
            assert problem is not None, f"{row.program.id} now agrees with cgc: drop it from KNOWN"
            continue
        if problem is not None:
            problems[row.program.id] = problem
    assert problems == {}


@needs_cgc
@pytest.mark.cgc
def test_a_slice_of_the_corpus_agrees_with_cgc(tmp_path: Path) -> None:
    programs = _slice()
    if not programs:
        pytest.skip("neither the toolkit examples nor common-shaders are here")
    assert len(programs) >= 10
    report = cc.sweep(programs, cc.CgcCache(tmp_path / "cgc.json"), workers=1, render=False)
    assert report.rows and all(r.cgpy.verdict != "internal" for r in report.rows)
    _check(report.rows)


@needs_cgc
@pytest.mark.cgc
def test_the_libretro_slice_is_here_or_says_why() -> None:
    found = {p.rel for p in cc.libretro_programs()}
    if not found:
        pytest.skip(f"common-shaders is not fetched ({cc.common_shaders_root()}; "
                    "benchmarks/get_corpus.sh)")  # fmt: skip
    assert set(LIBRETRO_SLICE) <= found


def test_known_disagreements_give_their_reason() -> None:
    for program, reason in cc.KNOWN.items():
        assert program.startswith(("toolkit/", "libretro/")) and ":" in program
        assert len(reason) > 20, program


@pytest.mark.slow
@needs_cgc
@pytest.mark.cgc
def test_the_whole_corpus_agrees_with_cgc(request: pytest.FixtureRequest) -> None:
    if "slow" not in (request.config.getoption("markexpr") or ""):
        pytest.skip("the whole sweep (about 30 minutes on 2 cores) runs under -m slow")
    programs = cc.toolkit_programs() + cc.libretro_programs()
    if not cc.libretro_programs():
        pytest.skip("common-shaders is not fetched (benchmarks/get_corpus.sh)")
    report = cc.sweep(programs, cc.CgcCache(cc.DEFAULT_CACHE), workers=2, render=True)
    assert not [r.program.id for r in report.rows if r.cgpy.verdict in ("internal", "timeout")]
    _check(report.rows)
