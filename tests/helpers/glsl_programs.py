"""Hand-written GLSL programs that follow the team's GLSL naming contract, with the interfaces
the Cg front end would give them, so the GPU runner can be tested without the compiler.

Vertex inputs are named ``cg_in_<BINDING>`` here: a vertex program that reads TEXCOORD0 and
writes TEXCOORD0 cannot call both ``cg_TEXCOORD0``.  The runner finds attributes by location,
so the names do not matter to it.  The GLSL names come to the runner as a ``Reflection``, as
the GLSL backend gives them.

Each ``HostProgram`` says in a comment the Cg program it stands for.
"""

from __future__ import annotations

from cgpy.backends.glsl.reflection import Reflection, Slot
from cgpy.ir.binding import attribute_location, canonical, varying_name
from cgpy.ir.nodes import Direction, InterfaceVar, Stage, Variability
from cgpy.ir.types import (
    ArrayType,
    MatrixType,
    SamplerKind,
    SamplerType,
    ScalarKind,
    ScalarType,
    Type,
    VectorType,
)
from cgpy.runtime.host.params import HostProgram

F = ScalarKind.FLOAT
FLOAT = ScalarType(F)
FLOAT2, FLOAT3, FLOAT4 = VectorType(F, 2), VectorType(F, 3), VectorType(F, 4)
FLOAT4X4 = MatrixType(F, 4, 4)
SAMPLER2D = SamplerType(SamplerKind.S2D)


#: the GLSL name and location each hand-made leaf has in its program's text
_SLOTS: dict[InterfaceVar, Slot] = {}


def _leaf(var: InterfaceVar, glsl: str, location: int | None = None) -> InterfaceVar:
    _SLOTS[var] = Slot(glsl, location)
    return var


def _program(label: str, stage: Stage, parameters: list[InterfaceVar], glsl: str) -> HostProgram:
    reflection = Reflection("glsl", {v: _SLOTS[v] for v in parameters})
    return HostProgram(label, stage, parameters, glsl=glsl, reflection=reflection)


def uniform(name: str, t: Type, semantic: str | None = None, default=None) -> InterfaceVar:
    glsl = name.replace("[", "_").replace("]", "").replace(".", "_")
    return _leaf(InterfaceVar(name, t, Direction.IN, Variability.UNIFORM, semantic, None, None,
                              default=default), glsl)  # fmt: skip


def vin(name: str, t: Type, semantic: str) -> InterfaceVar:
    b = canonical(semantic)
    return _leaf(InterfaceVar(name, t, Direction.IN, Variability.VARYING, semantic, b, None),
                 f"cg_in_{b}", attribute_location(b))  # fmt: skip


def fin(name: str, t: Type, semantic: str) -> InterfaceVar:
    b = canonical(semantic)
    return _leaf(InterfaceVar(name, t, Direction.IN, Variability.VARYING, semantic, b, None),
                 varying_name(b))  # fmt: skip


def out(name: str, t: Type, semantic: str) -> InterfaceVar:
    b = canonical(semantic)
    glsl = "gl_Position" if b == "POSITION" else varying_name(b)
    return _leaf(InterfaceVar(name, t, Direction.OUT, Variability.VARYING, semantic, b, None),
                 glsl)  # fmt: skip


def lambert_vertex(mvp_semantic: str | None = None) -> HostProgram:
    """OUT.position = mul(modelViewProj, position);
    OUT.normal = mul(modelViewIT, float4(normal, 0)).xyz  -> TEXCOORD0"""
    return _program(
        "lambert_vertex.cg",
        Stage.VERTEX,
        [
            vin("position", FLOAT4, "POSITION"),
            vin("normal", FLOAT3, "NORMAL"),
            uniform("modelViewProj", FLOAT4X4, mvp_semantic),
            uniform("modelViewIT", FLOAT4X4),
            out("OUT.position", FLOAT4, "POSITION"),
            out("OUT.normal", FLOAT3, "TEXCOORD0"),
        ],
        glsl="""#version 330 core
layout(location = 0) in vec4 cg_in_POSITION;
layout(location = 2) in vec4 cg_in_NORMAL;
uniform mat4 modelViewProj;
uniform mat4 modelViewIT;
out vec4 cg_TEXCOORD0;
void main() {
    gl_Position = (cg_in_POSITION * modelViewProj);
    cg_TEXCOORD0 = vec4((vec4(cg_in_NORMAL.xyz, 0.0) * modelViewIT).xyz, 1.0);
}
""",
    )


def lambert_fragment() -> HostProgram:
    """color = saturate(dot(normalize(normal), lightDir)) with normal : TEXCOORD0"""
    return _program(
        "lambert_fragment.cg",
        Stage.FRAGMENT,
        [
            fin("normal", FLOAT3, "TEXCOORD0"),
            uniform("lightDir", FLOAT3),
            out("color", FLOAT4, "COLOR"),
        ],
        glsl="""#version 330 core
in vec4 cg_TEXCOORD0;
uniform vec3 lightDir;
layout(location = 0) out vec4 cg_COLOR0;
void main() {
    float i = clamp(dot(normalize(cg_TEXCOORD0.xyz), lightDir), 0.0, 1.0);
    cg_COLOR0 = vec4(i, i, i, 1.0);
}
""",
    )


def passthrough_vertex(semantic: str = "TEXCOORD0", mvp_semantic: str | None = None):
    """oPosition = mul(modelViewProj, position); oValue = value (value : SEMANTIC) -> TEXCOORD0"""
    b = canonical(semantic)
    loc = attribute_location(b)
    return _program(
        f"passthrough_{b.lower()}_vertex.cg",
        Stage.VERTEX,
        [
            vin("position", FLOAT4, "POSITION"),
            vin("value", FLOAT4, semantic),
            uniform("modelViewProj", FLOAT4X4, mvp_semantic),
            out("oPosition", FLOAT4, "POSITION"),
            out("oValue", FLOAT4, "TEXCOORD0"),
        ],
        glsl=f"""#version 330 core
layout(location = 0) in vec4 cg_in_POSITION;
layout(location = {loc}) in vec4 cg_in_{b};
uniform mat4 modelViewProj;
out vec4 cg_TEXCOORD0;
void main() {{
    gl_Position = (cg_in_POSITION * modelViewProj);
    cg_TEXCOORD0 = cg_in_{b};
}}
""",
    )


def value_fragment(encode: bool = False) -> HostProgram:
    """color = value (or value * 0.5 + 0.5 to show signed vectors) with value : TEXCOORD0"""
    expr = "cg_TEXCOORD0 * 0.5 + 0.5" if encode else "cg_TEXCOORD0"
    return _program(
        "value_fragment.cg",
        Stage.FRAGMENT,
        [fin("value", FLOAT4, "TEXCOORD0"), out("color", FLOAT4, "COLOR")],
        glsl=f"""#version 330 core
in vec4 cg_TEXCOORD0;
layout(location = 0) out vec4 cg_COLOR0;
void main() {{ cg_COLOR0 = vec4(({expr}).xyz, 1.0); }}
""",
    )


def texture_fragment() -> HostProgram:
    """color = tex2D(decal, uv * tiling) with uv : TEXCOORD0"""
    return _program(
        "texture_fragment.cg",
        Stage.FRAGMENT,
        [
            fin("uv", FLOAT2, "TEXCOORD0"),
            uniform("decal", SAMPLER2D),
            uniform("tiling", FLOAT, default=(1.0,)),
            out("color", FLOAT4, "COLOR"),
        ],
        glsl="""#version 330 core
in vec4 cg_TEXCOORD0;
uniform sampler2D decal;
uniform float tiling;
layout(location = 0) out vec4 cg_COLOR0;
void main() { cg_COLOR0 = texture(decal, cg_TEXCOORD0.xy * tiling); }
""",
    )


def uniforms_fragment() -> HostProgram:
    """Uniform kinds: float2x3 M, int k, bool flag, float4 colors[3] ->
    color = float4(mul(M, v) / 10, k / 10 + (flag ? 0.5 : 0), 1) + colors[2] - colors[0]
    with v = float3(1, 2, 3)"""
    return _program(
        "uniforms_fragment.cg",
        Stage.FRAGMENT,
        [
            fin("value", FLOAT4, "TEXCOORD0"),
            uniform("M", MatrixType(F, 2, 3)),
            uniform("k", ScalarType(ScalarKind.INT)),
            uniform("flag", ScalarType(ScalarKind.BOOL)),
            uniform("colors", ArrayType(FLOAT4, 3)),
            out("color", FLOAT4, "COLOR"),
        ],
        glsl="""#version 330 core
in vec4 cg_TEXCOORD0;
uniform mat2x3 M;
uniform int k;
uniform bool flag;
uniform vec4 colors[3];
layout(location = 0) out vec4 cg_COLOR0;
void main() {
    vec2 mv = (vec3(1.0, 2.0, 3.0) * M) / 10.0;
    cg_COLOR0 = vec4(mv, float(k) / 10.0 + (flag ? 0.5 : 0.0), 1.0) + colors[2] - colors[0];
}
""",
    )
