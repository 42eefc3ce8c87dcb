#version 450

struct VertexOutput
{
    vec4 position;
    vec2 texCoord;
    vec3 normal;
    vec3 eye;
};

layout(std140, set = 0, binding = 0) uniform cg_Uniforms
{
    mat4 modelViewProj;
    mat4 modelView;
    mat4 modelViewIT;
};

layout(location = 0) in vec4 cg_POSITION;
layout(location = 2) in vec4 cg_NORMAL;
layout(location = 8) in vec4 cg_in_TEXCOORD0;

layout(location = 0) out vec4 cg_TEXCOORD0;
layout(location = 1) out vec4 cg_TEXCOORD1;
layout(location = 2) out vec4 cg_TEXCOORD2;

VertexOutput cg_main(vec4 position, vec3 normal, vec2 texCoord)
{
    VertexOutput OUT = VertexOutput(vec4(0.0), vec2(0.0), vec3(0.0), vec3(0.0));
    OUT.position = position * modelViewProj;
    OUT.texCoord = texCoord;
    OUT.normal = ((vec4(normal, 0.0)) * modelViewIT).xyz;
    vec4 P = position * modelView;
    OUT.eye = (-P.xyz) / vec3(length(P.xyz));
    return OUT;
}

void main()
{
    vec4 cg_arg_0 = vec4(0.0);
    vec3 cg_arg_1 = vec3(0.0);
    vec2 cg_arg_2 = vec2(0.0);
    cg_arg_0 = cg_POSITION;
    cg_arg_1 = cg_NORMAL.xyz;
    cg_arg_2 = cg_in_TEXCOORD0.xy;
    VertexOutput cg_ret = cg_main(cg_arg_0, cg_arg_1, cg_arg_2);
    gl_Position = cg_ret.position;
    cg_TEXCOORD0 = vec4(cg_ret.texCoord, 0.0, 1.0);
    cg_TEXCOORD1 = vec4(cg_ret.normal, 1.0);
    cg_TEXCOORD2 = vec4(cg_ret.eye, 1.0);
}
