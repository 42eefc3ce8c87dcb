"""A semantic written on a function that returns a struct: cgc ignores it and binds each member
by its own semantic (or a free slot), as recorded from ``cgc -profile glslf`` (which output
each member reaches: ``gl_FragColor``, ``gl_FragData[1]``, ``gl_FragDepth``).  libretro's
phosphorlut-pass1 writes ``output main_fragment(...) : COLOR`` of ``struct output { float4
color : COLOR; }``."""

from __future__ import annotations

import re

import pytest

import cgpy
from tests.cgc_oracle import find_cgc, run_cgc_text

MAIN = "main(float2 uv : TEXCOORD0) : COLOR { O o; o.c = uv.xyxy;"
#: (id, source, each member's output as cgc writes it (member, GLSL output))
CASES = [
    ("member-COLOR", "struct O { float4 c : COLOR; };\nO " + MAIN + " return o; }",
     {"c": "gl_FragColor"}),
    ("member-without", "struct O { float4 c; };\nO " + MAIN + " return o; }",
     {"c": "gl_FragColor"}),
    ("member-DEPTH", "struct O { float4 c : COLOR; float d : DEPTH; };\nO " + MAIN
     + " o.d = 0.5; return o; }", {"c": "gl_FragColor", "d": "gl_FragDepth"}),
    ("member-COLOR1", "struct O { float4 c : COLOR1; };\nO " + MAIN + " return o; }",
     {"c": "gl_FragData[1]"}),
]  # fmt: skip
#: cgc's outputs as cgpy's GLSL 330 names them
CGPY_NAME = {"gl_FragColor": "cg_COLOR0", "gl_FragData[1]": "cg_COLOR1",
             "gl_FragDepth": "gl_FragDepth"}  # fmt: skip


@pytest.mark.parametrize("case", CASES, ids=lambda c: c[0])
def test_each_member_binds_by_its_own_semantic(case: tuple[str, str, dict[str, str]]) -> None:
    _, source, members = case
    glsl = cgpy.compile(source, stage="fragment").glsl
    for member, out in members.items():
        assert re.search(rf"{re.escape(CGPY_NAME[out])} = cg_ret\.{member};", glsl), glsl


@pytest.mark.cgc
@pytest.mark.parametrize("case", CASES, ids=lambda c: c[0])
def test_recorded_outputs_are_cgcs(case: tuple[str, str, dict[str, str]]) -> None:
    if find_cgc() is None:
        pytest.skip("cgc (NVIDIA Cg Toolkit) is not installed")
    _, source, members = case
    result = run_cgc_text(source, "glslf")
    assert result.accepted, result.summary()
    for out in members.values():
        assert re.search(rf"{re.escape(out)} = ", result.code), result.code
