"""Which members of an entry's struct parameter are varyings and which uniforms, as cgc says.

A varying struct parameter (no ``uniform`` on the parameter) keeps its unqualified members
varying: a member without a semantic takes a free slot (ATTRn in a vertex program, TEXCOORDn in
a fragment program).  Its samplers and the members declared ``uniform`` are uniforms.  This is
how libretro shaders read per-vertex coordinates by name (``orig ORIG`` with ``float2
tex_coord; uniform float2 texture_size; uniform sampler2D texture;``).  A ``uniform`` parameter
makes every member uniform.  The expectations are cgc 3.1's ``#var`` lines (arbvp1 and arbfp1),
written down here and, where cgc is installed, asked of it again.
"""

from __future__ import annotations

import re

import pytest

import cgpy
from cgpy.ir.nodes import Direction, Variability
from tests.cgc_oracle import find_cgc, run_cgc_text

STRUCTS = """
struct orig { float2 tex_coord; uniform float2 texture_size; uniform sampler2D texture; };
struct plain { float2 tex_coord; float2 texture_size; sampler2D texture; };
struct noSamp { float2 tex_coord; uniform float2 video_size; float4 extra : TEXCOORD3; };
struct inner { uniform float k; float2 c; };
struct outer { inner i; float2 d; };
struct input { float2 video_size; float2 tex_coord; float2 lut_tex_coord; };
"""

VERTEX = STRUCTS + """
void main_vertex(float4 position : POSITION, uniform float4x4 modelViewProj,
   orig ORIG, plain P, noSamp N, outer O, uniform input IN, uniform orig U,
   out float4 oPos : POSITION, out float4 t0 : TEXCOORD0, out float4 t1 : TEXCOORD1,
   out float4 t2 : TEXCOORD2, out float4 t3 : TEXCOORD3)
{
   oPos = mul(modelViewProj, position);
   t0 = float4(ORIG.tex_coord * ORIG.texture_size, P.tex_coord * P.texture_size);
   t1 = float4(N.tex_coord * N.video_size, N.extra.xy);
   t2 = float4(O.i.c * O.i.k, O.d);
   t3 = float4(IN.video_size + IN.tex_coord + IN.lut_tex_coord, U.tex_coord);
}
"""

#: cgc -profile arbvp1 -entry main_vertex: (the leaf, its resource) for every input it uses;
#: "c" marks a uniform (a c[n] register)
VERTEX_CGC = {
    "position": "POSITION",
    "modelViewProj": "c",
    "ORIG.tex_coord": "ATTR1",
    "ORIG.texture_size": "c",
    "P.tex_coord": "ATTR2",
    "P.texture_size": "ATTR3",  # an unqualified member beside a sampler stays varying
    "N.tex_coord": "ATTR4",
    "N.video_size": "c",
    "N.extra": "TEXCOORD3",
    "O.i.k": "c",  # a uniform member of a nested struct
    "O.i.c": "ATTR5",
    "O.d": "ATTR6",
    "IN.video_size": "c",  # 'uniform input IN': every member uniform, tex_coord too
    "IN.tex_coord": "c",
    "IN.lut_tex_coord": "c",
    "U.tex_coord": "c",
}

FRAGMENT = STRUCTS + """
float4 main_fragment(float2 tc : TEXCOORD0, orig ORIG, plain P) : COLOR
{
   return tex2D(ORIG.texture, ORIG.tex_coord * ORIG.texture_size)
        + tex2D(P.texture, P.tex_coord + tc);
}
"""

#: cgc -profile arbfp1 -entry main_fragment ("t" marks a sampler on a texture unit)
FRAGMENT_CGC = {
    "tc": "TEXCOORD0",
    "ORIG.tex_coord": "TEXCOORD1",
    "ORIG.texture_size": "c",
    "ORIG.texture": "t",
    "P.tex_coord": "TEXCOORD2",
    "P.texture": "t",
}

#: an inout struct: its uniform member is a uniform input and no output (arbvp1 reads s.k from
#: c[1] and writes only s.p and s.c)
INOUT = """
struct S { float4 p : POSITION; uniform float2 k; float2 c; };
void main(inout S s) { s.c += s.k; s.k = s.c; s.p = s.p * 2; }
"""


def _cgpy(source: str, entry: str, stage: str) -> dict[str, str]:
    prog = cgpy.compile(source, entry=entry, stage=stage)
    out: dict[str, str] = {}
    for v in prog.ir.interface:
        if v.direction is not Direction.IN:
            continue
        if v.variability is Variability.UNIFORM:
            out[v.cg_name] = "t" if "sampler" in str(v.type) else "c"
        elif v.binding is not None:
            out[v.cg_name] = v.binding
    return out


_VAR = re.compile(r"^#var \S+ (?P<name>\S+) : (?P<src>[^:]*): (?P<res>[^:]*): \S+ : (?P<used>\d)")


def _cgc(source: str, entry: str, profile: str) -> dict[str, str]:
    result = run_cgc_text(source, profile, entry)
    assert result.accepted, result.stderr
    out: dict[str, str] = {}
    for line in result.code.splitlines():
        m = _VAR.match(line)
        if m is None or m["used"] != "1" or m["src"].startswith("$vout"):
            continue
        res = m["res"].strip()
        if res.startswith("c["):
            out[m["name"]] = "c"
        elif res.startswith("texunit"):
            out[m["name"]] = "t"
        else:
            # $vin.ATTR1 / $vin.TEXCOORD1 / $vin.POSITION: the varying's semantic; arbfp1 spells
            # a fragment input TEX1
            src = m["src"].strip().removeprefix("$vin.")
            out[m["name"]] = re.sub(r"^TEX(\d)$", r"TEXCOORD\1", src)
    return out


def _used(found: dict[str, str], expected: dict[str, str]) -> dict[str, str]:
    return {k: v for k, v in found.items() if k in expected}


def test_vertex_members_as_cgc_classifies_them() -> None:
    assert _used(_cgpy(VERTEX, "main_vertex", "vertex"), VERTEX_CGC) == VERTEX_CGC


def test_fragment_members_as_cgc_classifies_them() -> None:
    assert _used(_cgpy(FRAGMENT, "main_fragment", "fragment"), FRAGMENT_CGC) == FRAGMENT_CGC


def test_an_inout_structs_uniform_member_is_an_input_only() -> None:
    prog = cgpy.compile(INOUT, entry="main", stage="vertex")
    leaves = {(v.cg_name, v.direction, v.variability) for v in prog.ir.interface}
    assert ("s.k", Direction.IN, Variability.UNIFORM) in leaves
    assert not any(name == "s.k" and d is Direction.OUT for name, d, _ in leaves)
    assert ("s.c", Direction.IN, Variability.VARYING) in leaves


def test_a_struct_of_samplers_and_uniform_members_is_a_uniform_parameter() -> None:
    # every leaf uniform: the parameter is a uniform one, as before (the GLSL backend declares
    # no varying for it)
    src = """
    struct t { uniform float2 size; sampler2D texture; };
    float4 main(float2 uv : TEXCOORD0, t T) : COLOR { return tex2D(T.texture, uv * T.size); }
    """
    prog = cgpy.compile(src, entry="main", stage="fragment")
    assert prog.ir.entry.params[1].uniform
    assert "uniform vec2 T_size;" in prog.glsl


@pytest.mark.skipif(find_cgc() is None, reason="cgc (NVIDIA Cg Toolkit) is not installed")
@pytest.mark.parametrize(
    "source, entry, profile, expected",
    [(VERTEX, "main_vertex", "arbvp1", VERTEX_CGC), (FRAGMENT, "main_fragment", "arbfp1",
                                                      FRAGMENT_CGC)],
    ids=["arbvp1", "arbfp1"],
)  # fmt: skip
def test_the_expectations_are_cgcs(source: str, entry: str, profile: str,
                                   expected: dict[str, str]) -> None:  # fmt: skip
    assert _cgc(source, entry, profile) == expected


def test_a_struct_parameter_with_a_semantic_and_a_sampler_stays_uniform() -> None:
    # hqx's 'in orig ORIG : TEXCOORD2': cgc spreads the semantic over the varying members
    # (TEX2, TEX3, ...), which cgpy does not do; the parameter stays uniform, as it was, so
    # the program compiles and its sampler is bound
    src = """
    struct orig { float2 video_size; float2 texture_size; sampler2D texture; };
    float4 main(in orig ORIG : TEXCOORD2, float2 uv : TEXCOORD0) : COLOR
    { return tex2D(ORIG.texture, uv); }
    """
    prog = cgpy.compile(src, entry="main", stage="fragment")
    assert prog.ir.entry.params[0].uniform
