"""Entry points: stage inference, the stage rules, and the flattened interface (reflection)."""

from __future__ import annotations

import pytest

import cgpy
from cgpy.core.diagnostics import CgError
from cgpy.ir.nodes import Direction, Stage, Variability


def errors(src: str, **kw) -> list:
    with pytest.raises(CgError) as e:
        cgpy.compile(src, name="t.cg", **kw)
    return [d for d in e.value.diagnostics if d.is_error]


LIGHTS = """
struct Light { float3 position; float3 color; };
struct VOut { float4 pos : POSITION; float4 col : COLOR; float2 uv : TEXCOORD3; };
uniform float3 ambient = {0.1, 0.2, 0.3};
static float unused_static = 2;
uniform float4 unused_uniform;
VOut main(float4 position : POSITION, float3 normal : NORMAL,
          uniform float4x4 mvp : state.matrix.mvp, uniform Light lights[2],
          uniform float shininess = 32)
{
    VOut o;
    o.pos = position;
    o.col = float4(lights[1].color * normal + ambient * shininess, 1);
    o.uv = position.xy;
    return o;
}
"""


def test_interface_flattens_structs_arrays_and_the_return_value():
    p = cgpy.compile(LIGHTS)
    assert p.stage is Stage.VERTEX
    rows = {(v.cg_name, v.direction, v.variability, v.binding) for v in p.ir.interface}
    assert rows == {
        ("position", Direction.IN, Variability.VARYING, "POSITION"),
        ("normal", Direction.IN, Variability.VARYING, "NORMAL"),
        ("mvp", Direction.IN, Variability.UNIFORM, "state.matrix.mvp"),
        ("lights[0].position", Direction.IN, Variability.UNIFORM, None),
        ("lights[0].color", Direction.IN, Variability.UNIFORM, None),
        ("lights[1].position", Direction.IN, Variability.UNIFORM, None),
        ("lights[1].color", Direction.IN, Variability.UNIFORM, None),
        ("shininess", Direction.IN, Variability.UNIFORM, None),
        ("return.pos", Direction.OUT, Variability.VARYING, "POSITION"),
        ("return.col", Direction.OUT, Variability.VARYING, "COLOR0"),
        ("return.uv", Direction.OUT, Variability.VARYING, "TEXCOORD3"),
        ("ambient", Direction.IN, Variability.UNIFORM, None),
    }
    defaults = {v.cg_name: v.default for v in p.ir.interface if v.default}
    assert defaults == {"ambient": (0.1, 0.2, 0.3), "shininess": (32.0,)}


def test_stage_is_inferred_from_outputs_and_inputs():
    assert cgpy.compile("float4 main() : COLOR { return 1; }").stage is Stage.FRAGMENT
    src = "void main(float4 w : WPOS, out float d : DEPTH) { d = w.z; }"
    assert cgpy.compile(src).stage is Stage.FRAGMENT
    (e,) = errors("void main(float2 t : TEXCOORD0, out float4 c : TEXCOORD1) { c = t.xyxy; }")
    assert e.code == "E2005" and "--stage" in e.notes[0]
    given = "void main(float2 t : TEXCOORD0, out float4 c : COLOR) { c = t.xyxy; }"
    assert cgpy.compile(given, stage="fragment").stage is Stage.FRAGMENT


# glslv and glslf accept these (arbvp1 rejects the first): a warning, no longer an error
def test_vertex_program_should_write_position():
    src = "void main(float4 p : POSITION, out float4 c : COLOR) { c = p; }"
    assert [d.code for d in cgpy.compile(src, stage="vertex").diagnostics] == ["W2006"]


def test_fragment_program_should_write_color_or_depth():
    src = "void main(float4 t : TEXCOORD0) { }"
    assert [d.code for d in cgpy.compile(src, stage="fragment").diagnostics] == ["W2007"]


def test_invalid_semantic_for_the_stage():
    (e,) = errors("float4 main(float3 n : NORMAL) : COLOR { return n.xyzz; }")
    assert e.code == "E2010" and "NORMAL" in e.message and e.span.line == 1


def test_varying_without_semantic_gets_a_free_slot_as_in_cgc():
    # changed on purpose (issue 10): cgc accepts it and binds n to TEX0 (arbfp1 '#var float3 n :
    # $vin.TEX0'); cgpy used to reject it with E2013
    prog = cgpy.compile("float4 main(float3 n) : COLOR { return n.xyzz; }", name="t.cg")
    (n,) = [v for v in prog.ir.interface if v.cg_name == "n"]
    assert n.binding == "TEXCOORD0" and n.semantic is None


def test_varying_without_semantic_and_no_slot_left():
    # cgc (glslf) accepts it and leaves it uninitialised; cgpy warns and reads (0, 0, 0, 1).
    # Changed on purpose (issue 12): every TEXCOORD is read here; where only t0 was, arbfp1
    # gives extra the register of an unread one ('#var float4 extra : $vin.TEX1'), and so
    # does cgpy now
    params = ", ".join(f"float4 t{i} : TEXCOORD{i}" for i in range(8))
    reads = " + ".join(f"t{i}" for i in range(8))
    src = f"float4 main({params}, float4 extra) : COLOR {{ return {reads} + extra; }}"
    prog = cgpy.compile(src, name="t.cg")
    (w,) = prog.diagnostics
    assert w.code == "W2013" and "'extra'" in w.message and "TEXCOORD" in w.message


def test_discard_only_in_fragment_programs():
    src = "void main(float4 p : POSITION, out float4 o : POSITION) { if (p.x > 0) discard; o = p; }"
    (e,) = errors(src)
    assert e.code == "E2008"


def test_entry_must_exist():
    (e,) = errors("float4 other() : COLOR { return 1; }", entry="main")
    assert e.code == "E2001" and "other" in e.notes[0]


def test_a_file_with_two_entries():
    src = """float4 vs(float4 p : POSITION) : POSITION { return p; }
    float4 fs(float4 c : COLOR) : COLOR { return c; }"""
    assert cgpy.compile(src, entry="vs").stage is Stage.VERTEX
    assert cgpy.compile(src, entry="fs").stage is Stage.FRAGMENT


def test_fragment_position_input_may_be_declared_but_not_read():
    ok = """struct V2F { float4 pos : POSITION; float4 c : COLOR0; };
    float4 main(V2F IN) : COLOR { return IN.c; }"""
    cgpy.compile(ok)
    (e,) = errors(ok.replace("return IN.c;", "return IN.pos;"))
    assert e.code == "E2014" and e.span.line == 2


def test_duplicate_output_semantics():
    src = (
        "void main(float4 p : POSITION, out float4 a : POSITION, out float4 b : POSITION)"
        " { a = b = p; }"
    )
    assert errors(src)[0].code == "E2011"


def test_only_reachable_functions_and_used_globals_are_kept():
    src = """uniform float4 used; uniform float4 notused; static float s = 2;
    float4 helper() { return used * s; } float4 dead() { return notused; }
    float4 main() : COLOR { return helper(); }"""
    p = cgpy.compile(src)
    assert [f.name for f in p.ir.functions] == ["helper", "main"]
    assert sorted(g.var.name for g in p.ir.globals) == ["s", "used"]


def test_uniform_blocks_and_the_buffer_semantic():
    src = """struct M { float4 diffuse; };
    uniform Lights { float4 color; float gain; } lights : BUFFER[2];
    uniform Loose { float4 tint; };
    float4 main() : COLOR { return lights.color * lights.gain * tint; }"""
    names = [v.cg_name for v in cgpy.compile(src).ir.uniforms()]
    assert names == ["lights.color", "lights.gain", "tint"]
    bad = "struct M { float4 d; };\nfloat4 main(uniform M m : BUFFER[0]) : COLOR { return m.d; }"
    (e,) = errors(bad)
    assert e.code == "E2015" and e.span.line == 2


def test_texture_arrays_compile_to_glsl_array_samplers():
    src = (
        "float4 main(float3 t : TEXCOORD0, uniform sampler2DARRAY a) : COLOR"
        " { return tex2DARRAY(a, t); }"
    )
    assert "uniform sampler2DArray a;" in cgpy.compile(src).glsl
