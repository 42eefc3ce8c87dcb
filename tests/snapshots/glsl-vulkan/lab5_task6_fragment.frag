#version 450

layout(set = 0, binding = 1) uniform sampler2D normalMap;

layout(location = 0) in vec4 cg_TEXCOORD0;
layout(location = 1) in vec4 cg_TEXCOORD1;

layout(location = 0) out vec4 cg_COLOR0;

vec4 cg_main(vec2 texCoord, vec3 light)
{
    vec3 N = normalize((((vec3(2.0) * texture(normalMap, texCoord).xyz) - vec3(1.0))));
    vec3 L = normalize(light);
    float intensity = clamp(dot(N, L), 0.0, 1.0);
    return vec4(intensity, intensity, intensity, 1.0);
}

void main()
{
    vec2 cg_arg_0 = vec2(0.0);
    vec3 cg_arg_1 = vec3(0.0);
    cg_arg_0 = cg_TEXCOORD0.xy;
    cg_arg_1 = cg_TEXCOORD1.xyz;
    vec4 cg_ret = cg_main(cg_arg_0, cg_arg_1);
    cg_COLOR0 = cg_ret;
}
