#version 120

vec4 cg_main()
{
    return vec4(1.0, 1.0, 1.0, 1.0);
}

void main()
{
    vec4 cg_ret = cg_main();
    gl_FragColor = cg_ret;
}
