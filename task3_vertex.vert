#version 330 core

uniform mat4 modelViewProj;
uniform mat4 modelView;
uniform mat4 modelViewIT;

layout(location = 0) in vec4 cg_POSITION;
layout(location = 2) in vec4 cg_NORMAL;

out vec4 cg_TEXCOORD0;
out vec4 cg_TEXCOORD1;

void cg_main(vec4 position, vec3 normal, inout vec4 oPosition, inout vec3 oNormal, inout vec3 oEye)
{
    oPosition = position * modelViewProj;
    oNormal = normal * (mat3(modelViewIT));
    vec3 P = (position * modelView).xyz;
    oEye = (-P) / vec3(length(P));
}

void main()
{
    vec4 cg_arg_0 = vec4(0.0);
    vec3 cg_arg_1 = vec3(0.0);
    vec4 cg_arg_2 = vec4(0.0);
    vec3 cg_arg_3 = vec3(0.0);
    vec3 cg_arg_4 = vec3(0.0);
    cg_arg_0 = cg_POSITION;
    cg_arg_1 = cg_NORMAL.xyz;
    cg_main(cg_arg_0, cg_arg_1, cg_arg_2, cg_arg_3, cg_arg_4);
    gl_Position = cg_arg_2;
    cg_TEXCOORD0 = vec4(cg_arg_3, 1.0);
    cg_TEXCOORD1 = vec4(cg_arg_4, 1.0);
}
