#version 300 es
precision highp float;
precision highp int;
precision highp sampler3D;
precision highp sampler2DShadow;
precision highp samplerCubeShadow;
precision highp sampler2DArray;

uniform vec3 lightDir;
uniform float kd;
uniform float ks;
uniform float m;
uniform float n;

in vec4 cg_TEXCOORD0;
in vec4 cg_TEXCOORD1;

layout(location = 0) out vec4 cg_COLOR0;

float beckmann(float NdotH, float m_1)
{
    float m2 = m_1 * m_1;
    float NdotH2 = NdotH * NdotH;
    return exp(((-(1.0 - NdotH2)) / (m2 * NdotH2))) / ((m2 * NdotH2) * NdotH2);
}

float schlick(float NdotE, float n_1)
{
    return n_1 + ((1.0 - n_1) * pow((1.0 - NdotE), 5.0));
}

float geometry(float NdotH, float NdotE, float NdotL, float EdotH)
{
    float g = (2.0 * NdotH) / EdotH;
    return min((g * NdotE), (g * NdotL));
}

void cg_main(vec3 normal, vec3 eye, inout vec4 color)
{
    vec3 N = normalize(normal);
    vec3 E = normalize(eye);
    vec3 L = lightDir;
    vec3 H = normalize(((L + E)));
    float NdotL = clamp(dot(N, L), 0.0, 1.0);
    float NdotE = max(min(dot(N, E), 1.0), 0.0001);
    float NdotH = max(dot(N, H), 0.0001);
    float EdotH = max(dot(E, H), 0.0001);
    float D = beckmann(NdotH, m);
    float F = schlick(NdotE, n);
    float G = geometry(NdotH, NdotE, NdotL, EdotH);
    float p = 1.0 / NdotE;
    float I = (kd * NdotL) + ((((ks * D) * G) * F) * p);
    color = vec4(I, I, I, 1.0);
}

void main()
{
    vec3 cg_arg_0 = vec3(0.0);
    vec3 cg_arg_1 = vec3(0.0);
    vec4 cg_arg_7 = vec4(0.0);
    cg_arg_0 = cg_TEXCOORD0.xyz;
    cg_arg_1 = cg_TEXCOORD1.xyz;
    cg_main(cg_arg_0, cg_arg_1, cg_arg_7);
    cg_COLOR0 = cg_arg_7;
}
