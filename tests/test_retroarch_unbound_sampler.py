"""A sampler RetroArch's Cg driver sets by no name reads the texture unit cgc gave it: unit 0
holds the pass's input (the driver binds it there), the other units nothing, (0, 0, 0, 1).

cgc's assembly profiles give the units written ``: TEXUNITn`` first and the other samplers the
free ones in the order the program looks them up (``#var sampler2D PASSPREV3.texture : :
texunit 1`` beside ``decal : TEXUNIT0``; ``second`` before ``first`` where ``second`` is read
first), so the sampler that lands on unit 0, if no name binds it, reads the input.  libretro's
crt-easymode-halation/threshold.cg, run alone, subtracts ``PASSPREV3`` (a pass it does not have
there) from its input: NVIDIA's Cg runtime draws the input, not black.  crt-lottes-multipass.cg
copies ``PASSPREV1..8`` into globals and looks ``PASSPREV8`` up first: that one reads the
input.  A sampler the program never reads takes no unit."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers.single_pass import draw_single_pass

from cgpy.oracle.cg_chain import unavailable_reason
from cgpy.runtime.chain.spec import ChainSpec

BACKENDS = [pytest.param("gpu", marks=pytest.mark.gl), "numpy"]

VERTEX = """
struct tex_info { float2 video_size; float2 texture_size; sampler2D texture; };
void main_vertex(float4 position : POSITION, float2 tex : TEXCOORD0,
                 uniform float4x4 modelViewProj,
                 out float4 oPos : POSITION, out float2 oTex : TEXCOORD0)
{
    oPos = mul(modelViewProj, position);
    oTex = tex;
}
"""
#: PASSPREV3 does not exist in a one-pass chain: its sampler is on unit 1, which holds nothing
THRESHOLD = VERTEX + """
uniform sampler2D decal : TEXUNIT0;
float4 main_fragment(float2 tex : TEXCOORD0, uniform tex_info PASSPREV3) : COLOR
{
    return float4(saturate(tex2D(decal, tex).rgb - tex2D(PASSPREV3.texture, tex).rgb), 1);
}
"""
#: two samplers no name binds, neither with a unit: the first reads the input
TWO = VERTEX + """
float4 main_fragment(float2 tex : TEXCOORD0, uniform sampler2D first,
                     uniform sampler2D second) : COLOR
{
    return float4(tex2D(first, tex).rg, tex2D(second, tex).ba);
}
"""


def _run(tmp_path: Path, text: str, backend: str) -> tuple[np.ndarray, np.ndarray]:
    return draw_single_pass(tmp_path, text, backend, seed=5)


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_sampler_on_another_unit_reads_nothing(tmp_path: Path, backend: str) -> None:
    out, frame = _run(tmp_path, THRESHOLD, backend)
    assert np.array_equal(out[..., :3], frame[..., :3])


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_first_unbound_sampler_reads_the_input(tmp_path: Path, backend: str) -> None:
    out, frame = _run(tmp_path, TWO, backend)
    assert np.array_equal(out[..., :2], frame[..., :2])
    assert (out[..., 2] == 0).all() and (out[..., 3] == 255).all()


#: crt-lottes-multipass's horz passes: ``s0 : TEXUNIT0`` is never read; the sampler read
#: (through a global) is the first one that is, so cgc puts it on unit 0
#: (``#var sampler2D PASSPREV.texture : : texunit 0``) and it reads the input
UNREAD_UNIT0 = VERTEX + """
sampler2D s_global;
float4 main_fragment(float2 tex : TEXCOORD0, uniform sampler2D s0 : TEXUNIT0,
                     uniform tex_info PASSPREV) : COLOR
{
    s_global = PASSPREV.texture;
    return float4(tex2D(s_global, tex).rgb, 1);
}
"""


@pytest.mark.parametrize("backend", BACKENDS)
def test_an_unread_texunit0_sampler_takes_no_unit(tmp_path: Path, backend: str) -> None:
    out, frame = _run(tmp_path, UNREAD_UNIT0, backend)
    assert np.array_equal(out[..., :3], frame[..., :3])


#: cgc gives the units in the order the program looks the samplers up, not the order they are
#: declared: ``second`` is looked up first, so it is on unit 0 (``#var sampler2D second : :
#: texunit 0``) and reads the input; ``first`` is on unit 1, which holds nothing
LOOKED_UP_FIRST = VERTEX + """
float4 main_fragment(float2 tex : TEXCOORD0, uniform sampler2D first,
                     uniform sampler2D second) : COLOR
{
    float2 s = tex2D(second, tex).rg;
    return float4(tex2D(first, tex).rg, s);
}
"""
#: a lookup's operands come before it, and a function's lookups at its call: ``inner`` (the
#: coordinate of the outer lookup, read in a function given it as a parameter) is on unit 0
NESTED = VERTEX + """
float2 coord(sampler2D s, float2 t) { return t + tex2D(s, t).rg; }
float4 main_fragment(float2 tex : TEXCOORD0, uniform sampler2D outer,
                     uniform sampler2D inner) : COLOR
{
    return float4(tex2D(outer, coord(inner, tex)).rg, tex2D(inner, tex).rg);
}
"""
#: crt-lottes-multipass.cg: the samplers go into globals in one order and are looked up in
#: another; the first looked up (``PASSPREV3.texture`` through ``g3``) is on unit 0
GLOBALS = VERTEX + """
sampler2D g2;
sampler2D g3;
float4 main_fragment(float2 tex : TEXCOORD0, uniform sampler2D s0 : TEXUNIT0,
                     uniform tex_info PASSPREV2, uniform tex_info PASSPREV3) : COLOR
{
    g2 = PASSPREV2.texture;
    g3 = PASSPREV3.texture;
    float2 a = tex2D(g3, tex).rg;
    return float4(a, tex2D(g2, tex).rg);
}
"""


#: each program, and the channels of its output that hold what the sampler on unit 0 read
#: (the input's red and green); the other two read a unit that holds nothing
ORDERED = {"looked-up-first": (LOOKED_UP_FIRST, "ba"), "nested": (NESTED, "ba"),
           "globals": (GLOBALS, "rg")}  # fmt: skip


@pytest.mark.parametrize("case", sorted(ORDERED))
@pytest.mark.parametrize("backend", BACKENDS)
def test_units_go_in_the_order_of_the_lookups(tmp_path: Path, backend: str, case: str) -> None:
    text, channels = ORDERED[case]
    out, frame = _run(tmp_path, text, backend)
    read, empty = (out[..., :2], out[..., 2:]) if channels == "rg" else (out[..., 2:],
                                                                          out[..., :2])
    assert np.array_equal(read, frame[..., :2])
    assert (empty == 0).all()


@pytest.mark.skipif(unavailable_reason() is not None,
                    reason=f"needs the Cg runtime ({unavailable_reason()})")  # fmt: skip
@pytest.mark.parametrize("case", sorted(ORDERED))
def test_the_cg_runtime_reads_the_units_so(tmp_path: Path, case: str) -> None:
    from cgpy.oracle.cg_chain import CgChainOracle

    text, _ = ORDERED[case]
    out, frame = _run(tmp_path, text, "numpy")
    judge = CgChainOracle(ChainSpec.single(str(tmp_path / "p.cg"))).render(
        [frame[::-1]], texture_size=(256, 256), output_size=(16, 12)).frames[-1]  # fmt: skip
    assert np.array_equal(judge[::-1][..., :3], out[..., :3])
