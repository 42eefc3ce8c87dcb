#version 120

struct FragmentInput
{
    vec2 texCoord;
    vec3 normal;
    vec3 eye;
};

struct FragmentOutput
{
    vec4 color;
};

uniform sampler2D decal;
uniform vec3 lightDir;
uniform float ks;
uniform float shininess;

varying vec4 cg_TEXCOORD0;
varying vec4 cg_TEXCOORD1;
varying vec4 cg_TEXCOORD2;

FragmentOutput cg_main(FragmentInput IN)
{
    vec3 N = normalize(IN.normal);
    vec3 E = normalize(IN.eye);
    vec3 H = normalize(((lightDir + E)));
    vec3 kd = texture2D(decal, IN.texCoord).xyz;
    float diffuse = clamp(dot(N, lightDir), 0.0, 1.0);
    float specular = pow(clamp(dot(N, H), 0.0, 1.0), shininess);
    FragmentOutput OUT = FragmentOutput(vec4(0.0));
    OUT.color.xyz = (kd * vec3(diffuse)) + vec3((ks * specular));
    OUT.color.w = 1.0;
    return OUT;
}

void main()
{
    FragmentInput cg_arg_0 = FragmentInput(vec2(0.0), vec3(0.0), vec3(0.0));
    cg_arg_0.texCoord = cg_TEXCOORD0.xy;
    cg_arg_0.normal = cg_TEXCOORD1.xyz;
    cg_arg_0.eye = cg_TEXCOORD2.xyz;
    FragmentOutput cg_ret = cg_main(cg_arg_0);
    gl_FragColor = cg_ret.color;
}
