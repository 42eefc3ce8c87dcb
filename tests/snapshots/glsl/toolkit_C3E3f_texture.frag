#version 330 core

struct C3E3f_Output
{
    vec4 color;
};

uniform sampler2D decal;

in vec4 cg_TEXCOORD0;

layout(location = 0) out vec4 cg_COLOR0;

C3E3f_Output C3E3f_texture(vec2 texCoord)
{
    C3E3f_Output OUT = C3E3f_Output(vec4(0.0));
    OUT.color = texture(decal, texCoord);
    return OUT;
}

void main()
{
    vec2 cg_arg_0 = vec2(0.0);
    cg_arg_0 = cg_TEXCOORD0.xy;
    C3E3f_Output cg_ret = C3E3f_texture(cg_arg_0);
    cg_COLOR0 = cg_ret.color;
}
