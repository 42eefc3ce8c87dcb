#version 120

struct VertexInput
{
    vec4 position;
    vec3 normal;
};

struct VertexOutput
{
    vec4 position;
    vec3 normal;
    vec3 eye;
};

uniform mat4 modelViewProj;
uniform mat4 modelView;
uniform mat4 modelViewIT;

attribute vec4 cg_POSITION;
attribute vec4 cg_NORMAL;

varying vec4 cg_TEXCOORD0;
varying vec4 cg_TEXCOORD1;

VertexOutput cg_main(VertexInput IN)
{
    VertexOutput OUT = VertexOutput(vec4(0.0), vec3(0.0), vec3(0.0));
    OUT.position = IN.position * modelViewProj;
    OUT.normal = normalize((((vec4(IN.normal, 0.0)) * modelViewIT).xyz));
    vec3 P = (IN.position * modelView).xyz;
    OUT.eye = -normalize(P);
    return OUT;
}

void main()
{
    VertexInput cg_arg_0 = VertexInput(vec4(0.0), vec3(0.0));
    cg_arg_0.position = cg_POSITION;
    cg_arg_0.normal = cg_NORMAL.xyz;
    VertexOutput cg_ret = cg_main(cg_arg_0);
    gl_Position = cg_ret.position;
    cg_TEXCOORD0 = vec4(cg_ret.normal, 1.0);
    cg_TEXCOORD1 = vec4(cg_ret.eye, 1.0);
}
