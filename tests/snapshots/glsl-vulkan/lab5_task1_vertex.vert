#version 450

layout(std140, set = 0, binding = 0) uniform cg_Uniforms
{
    mat4 modelViewProj;
};

layout(location = 0) in vec4 cg_POSITION;

void cg_main(vec4 position, inout vec4 oPosition)
{
    oPosition = position * modelViewProj;
}

void main()
{
    vec4 cg_arg_0 = vec4(0.0);
    vec4 cg_arg_1 = vec4(0.0);
    cg_arg_0 = cg_POSITION;
    cg_main(cg_arg_0, cg_arg_1);
    gl_Position = cg_arg_1;
}
