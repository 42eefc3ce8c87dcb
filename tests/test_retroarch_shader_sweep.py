"""Every single-pass shader of libretro/common-shaders that cgc accepts runs without error
(issue 12): ``tools/retroarch_shader_sweep.py`` as tests.

Each shader is drawn as ``cgpy run SHADER.cg --input FRAME.png`` draws it (a one-pass chain,
both backends, a 64x48 frame); it must end without a diagnostic or an internal error, with no
NaN the Cg runtime does not compute too, and not all black where the Cg runtime draws
something.  By default a slice runs (one shader of each kind the sweep found: plain, history,
FEEDBACK, generic samplers, a NaN that is the shader's own, GLSL names); ``-m slow`` runs every
shader.  The ones still failing are listed in ``KNOWN`` with the reason; a listed shader that
passes fails the test, to be taken off the list.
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


@needs_corpus
def test_the_slice_is_in_the_sweep() -> None:
    accepted, _ = sweep.shaders(CORPUS)
    missing = [s for s in SLICE if s not in accepted]
    assert not missing, f"cgc no longer accepts these, or they moved: {missing}"


@needs_corpus
def test_a_slice_of_common_shaders_runs() -> None:
    _check(sweep.sweep(CORPUS, list(SLICE)))


@needs_corpus
@pytest.mark.slow
def test_every_cgc_accepted_shader_runs() -> None:
    accepted, _ = sweep.shaders(CORPUS)
    assert len(accepted) > 550
    _check(sweep.sweep(CORPUS, accepted, workers=2))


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
