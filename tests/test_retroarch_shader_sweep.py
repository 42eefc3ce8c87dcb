"""Every single-pass shader of libretro/common-shaders that cgc accepts runs without error, and
draws what NVIDIA's Cg runtime draws when RetroArch runs it as its last pass (issue 12):
``tools/retroarch_shader_sweep.py`` as tests.

Each shader is drawn as ``cgpy run SHADER.cg --input FRAME.png`` draws it (a one-pass chain,
both backends, a 64x48 frame); it must end without a diagnostic or an internal error, with no
NaN the Cg runtime does not compute too, and not all black where the Cg runtime draws
something.  Its pictures, at the shader's own viewport and at twice it, must match the Cg
runtime's as the preset sweep matches (99% of the pixels within 2 levels, both backends).  By
default a slice runs (one shader of each kind the sweep found: plain, history, FEEDBACK,
generic samplers, a NaN that is the shader's own, GLSL names, a known difference, an early
return flattened); ``-m slow`` runs every shader.  The ones still failing are listed in
``KNOWN`` with the reason, those whose pictures differ in the tool's ``PIXEL_DIFFERENCES``
with the cause; a listed shader that passes fails the test, to be taken off the list, and so
does an unlisted one that fails.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from helpers.tool_script import load_tool

from cgpy.oracle.cg_chain import unavailable_reason

CORPUS = Path.home() / ".cache" / "cgpy" / "common-shaders"


sweep = load_tool("retroarch_shader_sweep")

needs_corpus = pytest.mark.skipif(
    unavailable_reason() is not None or not (CORPUS / "stock.cg").is_file(),
    reason=f"needs cgc and the Cg runtime ({unavailable_reason() or 'present'}) and the "
    f"common-shaders export in {CORPUS}",
)

#: the shaders still failing, and why
KNOWN: dict[str, str] = {
    # pow(colour - blackLevel, gamma) of a negative colour with a uniform gamma: GLSL's pow is
    # undefined there (NaN on Mesa and NVIDIA alike), and the Cg runtime cannot judge it: its
    # arbfp1 has no loops for the shader's
    "crt/shaders/GTU-famicom/scaleY.cg": "a NaN of the shader's own (pow of a negative base); "
    "the Cg runtime on Mesa (arbfp1) rejects the shader's loop, so it is not judged",
}  # fmt: skip

#: the default run's slice
SLICE = (
    "stock.cg",
    "crt/shaders/crt-geom.cg",
    "crt/shaders/zfast_crt.cg",  # GLSL names
    "motionblur/shaders/motionblur-simple.cg",  # PREV history, struct constructors
    "motionblur/shaders/feedback.cg",  # FEEDBACK
    "mudlord/shaders/waterpaint-mudlord.cg",  # an untyped sampler parameter
    "misc/natural-vision.cg",  # pow of a negative colour: a NaN the Cg runtime computes too
    "blurs/blur3fast-vertical.cg",  # main_vertex in an included header
    "crt/shaders/crt-easymode-halation/threshold.cg",  # a sampler on texture unit 1
    "crt/shaders/crt-lottes-multipass/horz3.cg",  # a sampler through a global; s0 unread
    "windowed/shaders/lanczos12.cg",  # arbfp1's division: matched by the arithmetic lowering
    "misc/cocktail-table.cg",  # a known difference: a clipped quad (its POSITION as RetroArch's)
    # a vertex program's early return, flattened as arbvp1 does (its parameters 0: NaN)
    "crt/shaders/crt-royale/src/crt-royale-mask-resize-vertical.cg",
    "xbr/shaders/xbr-lv2-small-details.cg",  # a varying without a semantic, packed in TEX0.z
    "pal/shaders/pal-singlepass.cg",  # a hash of dot(xy.yy * k, c): the NumPy backend factors
    # texture units in the order of the lookups: PASSPREV8, looked up first, reads the input
    "crt/shaders/crt-lottes-multipass/crt-lottes-multipass.cg",
)


def _check(results: list) -> None:  # noqa: ANN001 - the script's Result rows
    problems = {}
    for r in results:
        known = KNOWN.get(r.shader)
        if known is not None:
            assert r.verdict != "ok", f"{r.shader} runs now: take it off KNOWN"
            continue
        if r.verdict != "ok":
            problems[r.shader] = f"{r.verdict}: {r.detail}"
    assert problems == {}


def _check_pixels(results: list) -> None:  # noqa: ANN001 - the script's Result rows
    """Every shader both backends drew and the Cg runtime drew matches it, but those listed in
    ``PIXEL_DIFFERENCES``, which must differ still."""
    problems = {}
    for r in results:
        figures = "; ".join(f"{k}: {v}" for k, v in (r.figures or {}).items())
        if r.shader in sweep.PIXEL_DIFFERENCES:
            if r.pixels != "differ":
                problems[r.shader] = (f"listed, but {r.pixels or 'not drawn'} now ({figures}): "
                                      "take it off PIXEL_DIFFERENCES")  # fmt: skip
        elif r.pixels == "differ":
            problems[r.shader] = figures
    assert not problems, "\n".join(f"{k}: {v}" for k, v in problems.items())


@pytest.fixture(scope="module")
def slice_rows() -> list:
    return sweep.sweep(CORPUS, list(SLICE), workers=2)


@pytest.fixture(scope="module")
def all_rows() -> list:
    accepted, _ = sweep.shaders(CORPUS)
    assert len(accepted) > 550
    return sweep.sweep(CORPUS, accepted, workers=2)


@needs_corpus
def test_the_slice_is_in_the_sweep() -> None:
    accepted, _ = sweep.shaders(CORPUS)
    missing = [s for s in SLICE if s not in accepted]
    assert not missing, f"cgc no longer accepts these, or they moved: {missing}"


@needs_corpus
def test_a_slice_of_common_shaders_runs(slice_rows: list) -> None:
    _check(slice_rows)


@needs_corpus
def test_a_slice_of_common_shaders_draws_what_the_cg_runtime_draws(slice_rows: list) -> None:
    # the slice holds shaders the judge draws, and a known difference
    assert sum(r.pixels == "match" for r in slice_rows) >= 6
    assert any(r.shader in sweep.PIXEL_DIFFERENCES for r in slice_rows)
    _check_pixels(slice_rows)


@needs_corpus
@pytest.mark.slow
def test_every_cgc_accepted_shader_runs(all_rows: list) -> None:
    _check(all_rows)


@needs_corpus
@pytest.mark.slow
def test_every_shader_the_cg_runtime_draws_matches(all_rows: list) -> None:
    _check_pixels(all_rows)


def test_the_known_differences_name_their_causes() -> None:
    assert set(sweep.PIXEL_DIFFERENCES.values()) <= set(sweep.CAUSES)


def test_the_pixel_check_fails_both_ways() -> None:
    row = sweep.Result
    listed = next(iter(sweep.PIXEL_DIFFERENCES))
    _check_pixels([row(listed, "ok", pixels="differ"), row("x.cg", "ok", pixels="match"),
                   row("y.cg", "ok", pixels="unjudged"), row("z.cg", "error", pixels="")])
    with pytest.raises(AssertionError, match="take it off"):
        _check_pixels([row(listed, "ok", pixels="match")])
    with pytest.raises(AssertionError, match="x.cg"):
        _check_pixels([row("x.cg", "ok", pixels="differ", figures={"gpu": "90.0% ≤2, max 9"})])


@pytest.mark.skipif(unavailable_reason() is not None, reason=f"needs the Cg runtime "
                    f"({unavailable_reason()})")  # fmt: skip
def test_the_sweep_tells_failures(tmp_path: Path) -> None:
    vertex = ("void main_vertex(float4 p : POSITION, float2 t : TEXCOORD0, uniform float4x4 "
              "modelViewProj, out float4 o : POSITION, out float2 ot : TEXCOORD0) "
              "{ o = mul(modelViewProj, p); ot = t; }\n")  # fmt: skip
    (tmp_path / "ok.cg").write_text(vertex + "float4 main_fragment(float2 t : TEXCOORD0, "
                                    "uniform sampler2D s : TEXUNIT0) : COLOR "
                                    "{ return tex2D(s, t); }\n")  # fmt: skip
    (tmp_path / "bad.cg").write_text(vertex + "float4 main_fragment() : COLOR "
                                     "{ return undeclared; }\n")  # fmt: skip
    (tmp_path / "black.cg").write_text(vertex + "float4 main_fragment() : COLOR "
                                       "{ return float4(0, 0, 0, 1); }\n")  # fmt: skip
    rows = {r.shader: r for r in sweep.sweep(tmp_path, ["ok.cg", "bad.cg", "black.cg"])}
    assert rows["ok.cg"].verdict == "ok"
    assert rows["bad.cg"].verdict == "error" and "E1001" in rows["bad.cg"].detail
    # black where the Cg runtime draws black too: not cgpy's fault
    assert rows["black.cg"].verdict == "ok"
    assert rows["black.cg"].backends == {"gpu": "black", "numpy": "black"}
    # the pictures against the Cg runtime's, at both viewports
    assert rows["ok.cg"].pixels == "match" and rows["black.cg"].pixels == "match"
    assert set(rows["ok.cg"].figures) == {"gpu", "numpy", "gpu 2x", "numpy 2x"}
    assert rows["bad.cg"].pixels == "" and not rows["bad.cg"].figures


def test_the_judge_summary_counts_each_viewport() -> None:
    row = sweep.Result
    same = {"gpu": "100.0% ≤2, max 0", "numpy": "100.0% ≤2, max 1"}
    rows = [
        row("a.cg", "ok", pixels="match", figures={**same, "gpu 2x": "99.5% ≤2, max 9",
                                                   "numpy 2x": "100.0% ≤2, max 0"}),
        row("b.cg", "ok", pixels="differ", figures={**same, "gpu 2x": "97.0% ≤2, max 30",
                                                    "numpy 2x": "100.0% ≤2, max 0"}),
        row("c.cg", "ok", pixels="unjudged", figures={"judge": "E3700: ddx"}),
        row("d.cg", "error", pixels=""),
    ]  # fmt: skip
    text = sweep.judge_summary(rows)
    assert "cgpy draws 3 on both backends" in text and "rejects 1" in text
    assert "| 64x48 | 2 | 2 | 2 |" in text
    assert "| 128x96 | 1 | 1 | 2 |" in text
    assert "At both viewports, on both backends: 1 of 2." in text
    assert "| `b.cg` | not traced | 100.0% ≤2, max 0 |" in text and "`a.cg`" not in text
    assert "| E3700: ddx | 1 |" in text
