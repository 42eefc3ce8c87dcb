#version 120

uniform sampler2D normalMap;
uniform float kd;
uniform float ks;
uniform float shininess;

varying vec4 cg_TEXCOORD0;
varying vec4 cg_TEXCOORD1;
varying vec4 cg_TEXCOORD2;

void cg_main(vec2 texCoord, vec3 light, vec3 eye, inout vec4 color)
{
    vec3 N = normalize((((texture2D(normalMap, texCoord).xyz * vec3(2.0)) - vec3(1.0))));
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
    gl_FragColor = cg_arg_7;
}
