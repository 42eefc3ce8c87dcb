#version 330 core

uniform mat4 modelViewProj;

layout(location = 0) in vec4 cg_POSITION;
layout(location = 8) in vec4 cg_in_TEXCOORD0;

out vec4 cg_TEXCOORD0;

void cg_main(vec4 position, vec4 texCoord, inout vec4 oPosition, inout vec4 oTexCoord)
{
    oPosition = position * modelViewProj;
    oTexCoord = texCoord;
}

void main()
{
    vec4 cg_arg_0 = vec4(0.0);
    vec4 cg_arg_1 = vec4(0.0);
    vec4 cg_arg_2 = vec4(0.0);
    vec4 cg_arg_3 = vec4(0.0);
    cg_arg_0 = cg_POSITION;
    cg_arg_1 = cg_in_TEXCOORD0;
    cg_main(cg_arg_0, cg_arg_1, cg_arg_2, cg_arg_3);
    gl_Position = cg_arg_2;
    cg_TEXCOORD0 = cg_arg_3;
}
