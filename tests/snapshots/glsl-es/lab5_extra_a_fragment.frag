#version 300 es
precision highp float;
precision highp int;
precision highp sampler3D;
precision highp sampler2DShadow;
precision highp samplerCubeShadow;
precision highp sampler2DArray;

uniform sampler2D normalMap;
uniform float kd;
uniform float ks;
uniform float shininess;

in vec4 cg_TEXCOORD0;
in vec4 cg_TEXCOORD1;
in vec4 cg_TEXCOORD2;

layout(location = 0) out vec4 cg_COLOR0;

void cg_main(vec2 texCoord, vec3 light, vec3 eye, inout vec4 color)
{
    vec3 N = normalize((((texture(normalMap, texCoord).xyz * vec3(2.0)) - vec3(1.0))));
    vec3 L = normalize(light);
    vec3 E = normalize(eye);
    vec3 H = normalize(((L + E)));
    float diffuse = clamp(dot(N, L), 0.0, 1.0);
    float specular = pow(clamp(dot(N, H), 0.0, 1.0), shininess);
    float I = (kd * diffuse) + (ks * specular);
    color = vec4(vec3(I), 1.0);
}

void main()
{
    vec2 cg_arg_0 = vec2(0.0);
    vec3 cg_arg_1 = vec3(0.0);
    vec3 cg_arg_2 = vec3(0.0);
    vec4 cg_arg_7 = vec4(0.0);
    cg_arg_0 = cg_TEXCOORD0.xy;
    cg_arg_1 = cg_TEXCOORD1.xyz;
    cg_arg_2 = cg_TEXCOORD2.xyz;
    cg_main(cg_arg_0, cg_arg_1, cg_arg_2, cg_arg_7);
    cg_COLOR0 = cg_arg_7;
}
