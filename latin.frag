#version 330 core

layout(location = 0) out vec4 cg_COLOR0;

vec4 cg_main()
{
    return vec4(1);
}

void main()
{
    vec4 cg_ret = cg_main();
    cg_COLOR0 = cg_ret;
}
