#version 330 core

struct FragmentInput
{
    vec3 normal;
    vec3 eye;
};

uniform vec3 lightDir;
uniform float kd;
uniform float ks;
uniform float shininess;

in vec4 cg_TEXCOORD0;
in vec4 cg_TEXCOORD1;

layout(location = 0) out vec4 cg_COLOR0;

vec4 cg_main(FragmentInput IN)
{
    vec3 N = normalize(IN.normal);
    vec3 E = normalize(IN.eye);
    vec3 L = lightDir;
    vec3 H = normalize(((L + E)));
    float diffuse = clamp(dot(N, L), 0.0, 1.0);
    float specular = pow(max(dot(N, H), 0.0), shininess);
    float I = (kd * diffuse) + (ks * specular);
    return vec4(I, I, I, 1.0);
}

void main()
{
    FragmentInput cg_arg_0 = FragmentInput(vec3(0.0), vec3(0.0));
    cg_arg_0.normal = cg_TEXCOORD0.xyz;
    cg_arg_0.eye = cg_TEXCOORD1.xyz;
    vec4 cg_ret = cg_main(cg_arg_0);
    cg_COLOR0 = cg_ret;
}
