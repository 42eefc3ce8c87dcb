#version 120

struct VertexOutput
{
    vec4 position;
    vec2 texCoord;
    vec3 light;
};

uniform mat4 modelViewProj;
uniform mat4 modelViewIT;
uniform vec3 lightDir;

attribute vec4 cg_POSITION;
attribute vec4 cg_NORMAL;
attribute vec4 cg_in_TEXCOORD0;
attribute vec4 cg_in_TEXCOORD1;
attribute vec4 cg_TEXCOORD2;

varying vec4 cg_TEXCOORD0;
varying vec4 cg_TEXCOORD1;

VertexOutput cg_main(vec4 position, vec3 normal, vec2 texCoord, vec3 tangent, vec3 bitangent)
{
    VertexOutput OUT = VertexOutput(vec4(0.0), vec2(0.0), vec3(0.0));
    OUT.position = position * modelViewProj;
    OUT.texCoord = texCoord;
    vec3 Te = normalize((((vec4(tangent, 0.0)) * modelViewIT).xyz));
    vec3 Be = normalize((((vec4(bitangent, 0.0)) * modelViewIT).xyz));
    vec3 Ne = normalize((((vec4(normal, 0.0)) * modelViewIT).xyz));
    OUT.light = vec3(dot(lightDir, Te), dot(lightDir, Be), dot(lightDir, Ne));
    return OUT;
}

void main()
{
    vec4 cg_arg_0 = vec4(0.0);
    vec3 cg_arg_1 = vec3(0.0);
    vec2 cg_arg_2 = vec2(0.0);
    vec3 cg_arg_3 = vec3(0.0);
    vec3 cg_arg_4 = vec3(0.0);
    cg_arg_0 = cg_POSITION;
    cg_arg_1 = cg_NORMAL.xyz;
    cg_arg_2 = cg_in_TEXCOORD0.xy;
    cg_arg_3 = cg_in_TEXCOORD1.xyz;
    cg_arg_4 = cg_TEXCOORD2.xyz;
    VertexOutput cg_ret = cg_main(cg_arg_0, cg_arg_1, cg_arg_2, cg_arg_3, cg_arg_4);
    gl_Position = cg_ret.position;
    cg_TEXCOORD0 = vec4(cg_ret.texCoord, 0.0, 1.0);
    cg_TEXCOORD1 = vec4(cg_ret.light, 1.0);
}
