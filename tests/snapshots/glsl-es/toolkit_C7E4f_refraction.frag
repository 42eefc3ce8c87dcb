#version 300 es
precision highp float;
precision highp int;
precision highp sampler3D;
precision highp sampler2DShadow;
precision highp samplerCubeShadow;
precision highp sampler2DArray;

uniform float transmittance;
uniform sampler2D decalMap;
uniform samplerCube environmentMap;

in vec4 cg_TEXCOORD0;
in vec4 cg_TEXCOORD1;

layout(location = 0) out vec4 cg_COLOR0;

void C7E4f_refraction(vec2 texCoord, vec3 T, inout vec4 color)
{
    vec4 decalColor = texture(decalMap, texCoord);
    vec4 refractedColor = texture(environmentMap, T);
    color = mix(decalColor, refractedColor, transmittance);
}

void main()
{
    vec2 cg_arg_0 = vec2(0.0);
    vec3 cg_arg_1 = vec3(0.0);
    vec4 cg_arg_2 = vec4(0.0);
    cg_arg_0 = cg_TEXCOORD0.xy;
    cg_arg_1 = cg_TEXCOORD1.xyz;
    C7E4f_refraction(cg_arg_0, cg_arg_1, cg_arg_2);
    cg_COLOR0 = cg_arg_2;
}
