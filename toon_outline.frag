#version 330 core

uniform vec3 light;
uniform float bands;
uniform sampler2D wood;

in vec4 cg_TEXCOORD0;
in vec4 cg_TEXCOORD1;

layout(location = 0) out vec4 cg_COLOR0;

vec4 bodyF(vec2 uv, vec3 normal)
{
    float d = clamp(dot(normalize(normal), normalize(light)), 0.0, 1.0);
    float toon = (floor((d * bands)) + 1.0) / (bands + 1.0);
    return vec4(texture(wood, uv).xyz * vec3(toon), float(1));
}

void main()
{
    vec2 cg_arg_0 = vec2(0.0);
    vec3 cg_arg_1 = vec3(0.0);
    cg_arg_0 = cg_TEXCOORD0.xy;
    cg_arg_1 = cg_TEXCOORD1.xyz;
    vec4 cg_ret = bodyF(cg_arg_0, cg_arg_1);
    cg_COLOR0 = cg_ret;
}
