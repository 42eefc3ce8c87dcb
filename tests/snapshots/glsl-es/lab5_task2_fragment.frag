#version 300 es
precision highp float;
precision highp int;
precision highp sampler3D;
precision highp sampler2DShadow;
precision highp samplerCubeShadow;
precision highp sampler2DArray;

uniform vec3 lightDir;

in vec4 cg_TEXCOORD0;

layout(location = 0) out vec4 cg_COLOR0;

void cg_main(vec3 normal, inout vec4 color)
{
    vec3 N = normalize(normal);
    float intensity = clamp(dot(N, lightDir), 0.0, 1.0);
    color = vec4(intensity, intensity, intensity, 1.0);
}

void main()
{
    vec3 cg_arg_0 = vec3(0.0);
    vec4 cg_arg_2 = vec4(0.0);
    cg_arg_0 = cg_TEXCOORD0.xyz;
    cg_main(cg_arg_0, cg_arg_2);
    cg_COLOR0 = cg_arg_2;
}
