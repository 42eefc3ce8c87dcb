#version 300 es
precision highp float;
precision highp int;
precision highp sampler3D;
precision highp sampler2DShadow;
precision highp samplerCubeShadow;
precision highp sampler2DArray;

struct VertexInput
{
    vec4 position;
    vec3 normal;
    vec2 texCoord;
    vec3 tangent;
    vec3 bitangent;
};

struct VertexOutput
{
    vec4 position;
    vec2 texCoord;
    vec3 light;
    vec3 eye;
};

uniform mat4 modelViewProj;
uniform mat4 modelView;
uniform mat4 modelViewIT;
uniform vec3 lightDir;

layout(location = 0) in vec4 cg_POSITION;
layout(location = 2) in vec4 cg_NORMAL;
layout(location = 8) in vec4 cg_in_TEXCOORD0;
layout(location = 14) in vec4 cg_TANGENT;
layout(location = 15) in vec4 cg_BINORMAL;

out vec4 cg_TEXCOORD0;
out vec4 cg_TEXCOORD1;
out vec4 cg_TEXCOORD2;

VertexOutput cg_main(VertexInput IN)
{
    VertexOutput OUT = VertexOutput(vec4(0.0), vec2(0.0), vec3(0.0), vec3(0.0));
    OUT.position = IN.position * modelViewProj;
    OUT.texCoord = IN.texCoord;
    mat3 normalMatrix = mat3(modelViewIT);
    vec3 Te = normalize(((IN.tangent * normalMatrix)));
    vec3 Be = normalize(((IN.bitangent * normalMatrix)));
    vec3 Ne = normalize(((IN.normal * normalMatrix)));
    vec3 E = -normalize(((IN.position * modelView).xyz));
    OUT.light = vec3(dot(lightDir, Te), dot(lightDir, Be), dot(lightDir, Ne));
    OUT.eye = vec3(dot(E, Te), dot(E, Be), dot(E, Ne));
    return OUT;
}

void main()
{
    VertexInput cg_arg_0 = VertexInput(vec4(0.0), vec3(0.0), vec2(0.0), vec3(0.0), vec3(0.0));
    cg_arg_0.position = cg_POSITION;
    cg_arg_0.normal = cg_NORMAL.xyz;
    cg_arg_0.texCoord = cg_in_TEXCOORD0.xy;
    cg_arg_0.tangent = cg_TANGENT.xyz;
    cg_arg_0.bitangent = cg_BINORMAL.xyz;
    VertexOutput cg_ret = cg_main(cg_arg_0);
    gl_Position = cg_ret.position;
    cg_TEXCOORD0 = vec4(cg_ret.texCoord, 0.0, 1.0);
    cg_TEXCOORD1 = vec4(cg_ret.light, 1.0);
    cg_TEXCOORD2 = vec4(cg_ret.eye, 1.0);
}
