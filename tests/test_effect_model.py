"""The CgFX effect model (cgpy/ir/effect.py) as cgpy.api.compile_effect builds it.

Expected values are facts of the language and of OpenGL, not cgpy's output: GL_SRC_ALPHA is
0x0302 (770), GL_ONE_MINUS_SRC_ALPHA 0x0303 (771), GL_LEQUAL 0x0203 (515); a compile statement's
arguments bind the entry's uniform parameters in order.
"""

from __future__ import annotations

import pytest

import cgpy.api
from cgpy.core.diagnostics import CgError
from cgpy.ir.effect import EffectStage

EFFECT = """
float4x4 WorldViewProj : WorldViewProjection < string UIWidget = "None"; >;
float Gain < string UIName = "Gain"; float UIMin = 0.0; float UIMax = 2.5; > = 0.5;
string Description = "a test " "effect";
texture DiffuseTex < string ResourceName = "default_color.dds"; string ResourceType = "2D"; >;
sampler2D DiffuseSampler = sampler_state {
    Texture = <DiffuseTex>;
    MinFilter = LinearMipMapLinear;
    WrapS = Repeat;
};

float4 vs(float4 p : POSITION, uniform float4x4 mvp) : POSITION { return mul(mvp, p); }
float4 fs(float2 uv : TEXCOORD0, uniform sampler2D s, uniform float g) : COLOR
{
    return tex2D(s, uv) * g;
}

technique Main < string Script = "Pass=p0;"; > {
    pass p0 {
        VertexProgram = compile arbvp1 vs(WorldViewProj);
        FragmentProgram = compile glslf fs(DiffuseSampler, Gain);
        BlendEnable = true;
        BlendFunc = int2(SrcAlpha, OneMinusSrcAlpha);
        DepthFunc = LEqual;
        LightEnable[3] = false;
        PointSize = (Gain * 2);
    }
}
technique Nv40 {
    pass { FragmentProgram = compile fp40 fs(DiffuseSampler, 1.0); }
}
"""


@pytest.fixture(scope="module")
def compiled() -> cgpy.api.CompiledEffect:
    return cgpy.api.compile_effect(EFFECT, name="test.cgfx")


def test_parameters_keep_semantics_annotations_and_defaults(compiled):
    fx = compiled.effect
    gain = fx.parameter("Gain")
    assert gain.default == 0.5
    assert gain.annotation("uiname").value == "Gain"
    assert (gain.annotation("UIMin").value, gain.annotation("UIMax").value) == (0.0, 2.5)
    assert fx.parameter("WorldViewProj").semantic == "WorldViewProjection"
    assert fx.parameter("Description").default == "a test effect"
    tex = fx.parameter("DiffuseTex")
    assert tex.type == "texture"
    assert tex.annotation("ResourceName").value == "default_color.dds"
    sampler = fx.parameter("DiffuseSampler").sampler_state
    assert sampler.texture == "DiffuseTex"
    assert sampler.state("minfilter").value.enumerants == ("LinearMipMapLinear",)


def test_passes_states_and_programs(compiled):
    main = compiled.effect.technique("Main")
    assert main.annotations[0].name == "Script"
    p = main.find_pass("p0")
    assert p is main.find_pass(0)
    vertex = p.program(EffectStage.VERTEX)
    assert (vertex.profile, vertex.entry, [a.text for a in vertex.args]) == (
        "arbvp1",
        "vs",
        ["WorldViewProj"],
    )
    assert vertex.args[0].binds == "mvp"
    fragment = p.program("fragment")
    assert [a.binds for a in fragment.args] == ["s", "g"]
    states = {s.canonical: s for s in p.render_states}
    assert states["BlendFunc"].value.value == (770, 771)
    assert states["DepthFunc"].value.value == 515
    assert states["BlendEnable"].value.value is True
    assert states["LightEnable"].index == 3
    assert states["PointSize"].value.value is None
    assert states["PointSize"].value.parameters == ("Gain",)
    assert set(compiled.pass_programs(p)) == {EffectStage.VERTEX, EffectStage.FRAGMENT}
    assert "gl_Position" in compiled.pass_programs(p)[EffectStage.VERTEX].glsl


def test_techniques_validate_as_on_a_mesa_host(compiled):
    assert compiled.effect.technique("Main").valid
    nv40 = compiled.effect.technique("Nv40")
    assert not nv40.valid
    assert "fp40" in nv40.problems[0]
    assert compiled.effect.first_valid_technique().name == "Main"


@pytest.mark.parametrize(
    ("state", "code", "column"),
    [
        ("FooState = true;", "E1200", 24),
        ("BlendColor = float3(1, 1, 1);", "E1201", 37),
        ("LightEnable[8] = true;", "E1202", 36),
        ("LightEnable = true;", "E1203", 24),
        ("DepthFunc = Sometimes;", "E1204", 36),
        ('DepthMask = "yes";', "E1201", 36),
    ],
)
def test_bad_states_are_located_errors(state: str, code: str, column: int):
    source = f"float4 main() : COLOR {{ return 1; }}\ntechnique T {{ pass P {{ {state} }} }}\n"
    with pytest.raises(CgError) as e:
        cgpy.api.compile_effect(source, name="bad.cgfx")
    first = e.value.diagnostics[0]
    assert (first.code, first.span.line, first.span.col) == (code, 2, column)


def test_programs_of_an_effect_compile_alone():
    program = cgpy.compile(EFFECT, entry="fs", stage="fragment", name="test.cgfx")
    assert [p.cg_name for p in program.parameters if p.variability.value == "uniform"] == [
        "s",
        "g",
    ]


def test_arb_profiles_cannot_unroll_a_loop_bounded_by_a_uniform():
    # the Cg runtime (tests/cgfx/effect_probe.c): C5013 for both arbfp1 techniques, even with a
    # constant argument; glslf has loops
    source = """
float Count = 3;
float4 f(uniform float n) : COLOR { float4 s = 0; for (int i = 0; i < n; i++) s += 0.1; return s; }
float4 g() : COLOR { float4 s = 0; for (int i = 0; i < 4; i++) s += 0.1; return s; }
technique Constant { pass { FragmentProgram = compile arbfp1 f(4); } }
technique Uniform { pass { FragmentProgram = compile arbfp1 f(Count); } }
technique Glsl { pass { FragmentProgram = compile glslf f(Count); } }
technique Fixed { pass { FragmentProgram = compile arbfp1 g(); } }
"""
    effect = cgpy.api.compile_effect(source, name="loop.cgfx").effect
    verdicts = {t.name: t.valid for t in effect.techniques}
    assert verdicts == {"Constant": False, "Uniform": False, "Glsl": True, "Fixed": True}
    assert "line 3" in effect.technique("Uniform").problems[0]
