#version 300 es
precision highp float;
precision highp int;
precision highp sampler3D;
precision highp sampler2DShadow;
precision highp samplerCubeShadow;
precision highp sampler2DArray;

in vec4 cg_TEXCOORD0;

layout(location = 0) out vec4 cg_COLOR0;

vec4 cg_main(vec3 texCoord)
{
    return vec4(texCoord.x, texCoord.y, texCoord.z, 0.0);
}

void main()
{
    vec3 cg_arg_0 = vec3(0.0);
    cg_arg_0 = cg_TEXCOORD0.xyz;
    vec4 cg_ret = cg_main(cg_arg_0);
    cg_COLOR0 = cg_ret;
}
