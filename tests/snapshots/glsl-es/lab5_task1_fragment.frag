#version 300 es
precision highp float;
precision highp int;
precision highp sampler3D;
precision highp sampler2DShadow;
precision highp samplerCubeShadow;
precision highp sampler2DArray;

layout(location = 0) out vec4 cg_COLOR0;

vec4 cg_main()
{
    return vec4(1.0, 1.0, 1.0, 1.0);
}

void main()
{
    vec4 cg_ret = cg_main();
    cg_COLOR0 = cg_ret;
}
