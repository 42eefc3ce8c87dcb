"""Presets of libretro/common-shaders against the judge (issue 12, item 3).

``tools/retroarch_sweep.py`` draws each preset with NVIDIA's Cg runtime as RetroArch drives it
and with cgpy's chain runner on both backends.  By default a slice runs: one preset for each
kind of chain (single pass, LUT and stock pass, float framebuffers with absolute scales and
frame_count_mod, history, sRGB with viewport scales, aliases); ``-m slow`` runs the whole sweep.
A preset the Cg runtime rejects must be one of those it is known to reject (RetroArch on this
machine would reject it too); every preset it draws must match cgpy within 2 levels on 99% of
the pixels, except the known differences listed here with what causes them.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers.tool_script import load_tool

from cgpy.oracle.cg_chain import unavailable_reason

CORPUS = Path.home() / ".cache" / "cgpy" / "common-shaders"


sweep = load_tool("retroarch_sweep")

needs_corpus = pytest.mark.skipif(
    unavailable_reason() is not None or not (CORPUS / "stock.cg").is_file(),
    reason=f"needs the Cg runtime ({unavailable_reason() or 'present'}) and the common-shaders "
    f"export in {CORPUS}",
)

#: presets arbfp1 cannot hold (RetroArch's profile on Mesa): E3700 with cgc's complaint
REJECTED = {
    "blurs/quality-test-presets/test-blur10x10shared-mipmap-srgb.cgp": "ddx",
    "blurs/large-input-quality-test-presets/"
    "test-large-input-blur10x10shared-mipmap-gamma-encode-every-fbo.cgp": "ddx",
    "crt/gtuv50.cgp": "could not be unrolled",
}

#: presets where cgpy and the judge are known to differ today, and why (docs/retroarch.md,
#: "What the judge found"); a preset listed here that matches fails, to be taken off the list.
#: lanczos12, super-2xsai and pal-r57shell (on this 32x24 frame) were here until the chain
#: runner computed arbfp1's division, x * RCP(y), and fmod (cgpy/sema/arithmetic.py)
KNOWN_DIFFERENCES: dict[str, str] = {}

#: presets that match the judge only with arbfp1's arithmetic: guest(r)'s taps on a grid of
#: 0.999 / texture_size, placed with texCoord / ps, land an ulp to the other side of a texel
#: edge (or of the border) with cgc's GLSL arithmetic, x / y
DIVISION_PRESETS = ("windowed/lanczos12.cgp", "xsai/super-2xsai.cgp")

SLICE = (
    "nearest.cgp",
    "crt/crt-geom.cgp",
    "hqx/hq2x.cgp",
    "ntsc/ntsc-256px.cgp",
    "motionblur/motionblur-simple.cgp",
    "motionblur/braid-rewind.cgp",
    "crt/crt-hyllian-multipass.cgp",
    "pal/pal-r57shell.cgp",
    *DIVISION_PRESETS,
)


def _check(name: str) -> None:
    # small frames: 32x24, drawn to 96x72 (the docs' sweep uses 64x48)
    row = sweep.sweep_one(CORPUS, name, sweep.sprite_frames(size=(32, 24)))
    if name in REJECTED:
        assert row.verdict.startswith("E3700") and REJECTED[name] in row.verdict, row.verdict
        return
    assert row.verdict == "drawn", row.verdict
    if row.cgpy is None:
        return  # no chain runner in this tree: the judge alone is checked
    wrong = []
    for backend, figure in row.cgpy.items():
        if "≤2" not in figure or float(figure.split("%")[0]) < 99.0:
            wrong.append(f"{backend}: {figure}")
    if name in KNOWN_DIFFERENCES:
        if wrong:
            pytest.xfail(f"{KNOWN_DIFFERENCES[name]} ({'; '.join(wrong)})")
        pytest.fail(f"{name} now matches the judge: take it off KNOWN_DIFFERENCES")
    assert not wrong, f"{name} against the Cg runtime: {'; '.join(wrong)}"


@needs_corpus
@pytest.mark.parametrize("name", DIVISION_PRESETS)
def test_without_arbfp1s_division_the_division_presets_differ(name: str) -> None:
    """The mutation of test_slice for them: the same run with ``--arithmetic glsl`` (x / y,
    as cgc's GLSL profiles and cgpy before the lowering computed it) is off the judge."""
    from cgpy.cli.conform_chain import run_cgpy_chain
    from cgpy.oracle.cg_chain import CgChainOracle
    from cgpy.tools.compare import compare

    frames = sweep.sprite_frames(size=(32, 24))
    chain = sweep.load_chain(CORPUS / name)
    texture, viewport = sweep.retroarch_texture_size((32, 24)), (96, 72)
    judge = CgChainOracle(chain).render(frames, texture_size=texture,
                                        output_size=viewport).frames[-1]  # fmt: skip
    for backend in ("gpu", "numpy"):
        image = run_cgpy_chain(chain, frames, backend, texture, viewport, arithmetic="glsl")[-1]
        m = compare(image, judge)
        assert m.share_over(2) > 0.01 and m.max_delta > 2, f"{backend}: {m.max_delta}"


def test_the_slice_covers_every_kind_of_chain() -> None:
    if not (CORPUS / "stock.cg").is_file():
        pytest.skip(f"needs the common-shaders export in {CORPUS}")
    kinds: set[str] = set()
    for name in SLICE:
        chain = sweep.load_chain(CORPUS / name)
        kinds |= set(sweep.features(chain))
        if len(chain.passes) == 1 and not chain.passes[0].has_scale:
            kinds.add("single")
    assert {"single", "source", "viewport", "absolute", "stock", "lut", "history", "float",
            "srgb", "fcmod", "alias"} <= kinds  # fmt: skip


def test_the_sweep_has_forty_presets_of_every_kind() -> None:
    assert len(sweep.PRESETS) >= 40
    assert set(SLICE) <= set(sweep.PRESETS)


@needs_corpus
@pytest.mark.parametrize("name", SLICE)
def test_slice(name: str) -> None:
    _check(name)


@needs_corpus
@pytest.mark.slow
@pytest.mark.parametrize("name", [p for p in sweep.PRESETS if p not in SLICE])
def test_sweep(name: str) -> None:
    _check(name)


#: single passes whose colour matrix makes a component negative before a pow: NaN on every
#: backend and in the Cg runtime alike (the render smoke test's "NaN pairs",
#: benchmarks/corpus_check.py KNOWN), drawn as RetroArch's last pass
NAN_PASSES = (
    "handheld/shaders/color/gba-color.cg",
    "handheld/shaders/color/nds-color.cg",
    "handheld/shaders/color/palm-color.cg",
    "handheld/shaders/color/psp-color.cg",
    "misc/natural-vision.cg",
)


def _primaries() -> np.ndarray:
    """64x48, top row first: gradients, a checker, and blocks of pure red, green and blue
    (where those matrices send a component below zero)."""
    f = np.zeros((48, 64, 4), np.uint8)
    f[..., 3] = 255
    y, x = np.mgrid[0:48, 0:64]
    f[..., 0] = (x * 4).clip(0, 255)
    f[..., 1] = (y * 5).clip(0, 255)
    f[..., 2] = ((x // 8 + y // 8) % 2) * 255
    f[:8, :8, :3] = (255, 0, 0)
    f[8:16, :8, :3] = (0, 255, 0)
    f[16:24, :8, :3] = (0, 0, 255)
    return f


@needs_corpus
@pytest.mark.parametrize("name", NAN_PASSES)
def test_nan_passes_match_the_judge(name: str) -> None:
    from cgpy.cli.conform_chain import run_cgpy_chain
    from cgpy.oracle.cg_chain import CgChainOracle
    from cgpy.runtime.chain.spec import ChainSpec
    from cgpy.tools.compare import compare

    chain = ChainSpec.single(str(CORPUS / name))
    frames = [_primaries()]
    judge = CgChainOracle(chain).render(frames, texture_size=(256, 256),
                                        output_size=(192, 144)).frames[-1]  # fmt: skip
    # the pure blue block: a colour component the judge writes as 0 (its NaN)
    assert 0 in judge[48:72, :24, :3]
    for backend in ("gpu", "numpy"):
        image = run_cgpy_chain(chain, frames, backend, (256, 256), (192, 144))[-1]
        m = compare(image, judge)
        assert m.share_over(2) == 0 and m.max_delta <= 2, f"{backend}: max {m.max_delta}"


def test_the_wide_summary_lists_what_does_not_match() -> None:
    """``--names``'s summary: the counts, a row for each drawn preset cgpy misses (one backend is
    enough to miss), and the runtime's reasons for the others, counted."""
    good = {"gpu": "100.0% ≤2, max 0", "numpy": "99.5% ≤2, max 3"}
    rows = [
        sweep.Row("a.cgp", 1, [], "drawn", 0.1, cgpy=good),
        sweep.Row("b.cgp", 2, ["lut"], "drawn", 0.1,
                  cgpy={"gpu": "100.0% ≤2, max 1", "numpy": "86.2% ≤2, max 112"}),
        sweep.Row("c.cgp", 1, [], "E3700: ddx | not supported", 0.1),
        sweep.Row("d.cgp", 1, [], "E3700: ddx | not supported", 0.1),
    ]  # fmt: skip
    text = sweep.wide_table(rows, "listed in all.txt")
    assert text.startswith("4 presets (listed in all.txt); the Cg runtime draws 2. Of those, "
                           "cgpy matches it (99% of the pixels within 2 levels) on both backends "
                           "for 1.")  # fmt: skip
    assert "| `b.cgp` | 2 | lut | 100.0% ≤2, max 1 | 86.2% ≤2, max 112 |" in text
    assert "`a.cgp`" not in text
    assert "| E3700: ddx \\| not supported | 2 |" in text
