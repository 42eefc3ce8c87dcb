#version 300 es
precision highp float;
precision highp int;
precision highp sampler3D;
precision highp sampler2DShadow;
precision highp samplerCubeShadow;
precision highp sampler2DArray;

struct VertexOutput
{
    vec4 position;
    vec3 normal;
};

uniform mat4 modelViewProj;
uniform mat4 modelViewIT;

layout(location = 0) in vec4 cg_POSITION;
layout(location = 2) in vec4 cg_NORMAL;

out vec4 cg_TEXCOORD0;

VertexOutput cg_main(vec4 position, vec3 normal)
{
    VertexOutput OUT = VertexOutput(vec4(0.0), vec3(0.0));
    OUT.position = position * modelViewProj;
    OUT.normal = ((vec4(normal, 0.0)) * modelViewIT).xyz;
    return OUT;
}

void main()
{
    vec4 cg_arg_0 = vec4(0.0);
    vec3 cg_arg_1 = vec3(0.0);
    cg_arg_0 = cg_POSITION;
    cg_arg_1 = cg_NORMAL.xyz;
    VertexOutput cg_ret = cg_main(cg_arg_0, cg_arg_1);
    gl_Position = cg_ret.position;
    cg_TEXCOORD0 = vec4(cg_ret.normal, 1.0);
}
