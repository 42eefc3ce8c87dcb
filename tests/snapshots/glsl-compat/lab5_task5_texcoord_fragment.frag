#version 120

varying vec4 cg_TEXCOORD0;

vec4 cg_main(vec3 texCoord)
{
    return vec4(texCoord.x, texCoord.y, texCoord.z, 0.0);
}

void main()
{
    vec3 cg_arg_0 = vec3(0.0);
    cg_arg_0 = cg_TEXCOORD0.xyz;
    vec4 cg_ret = cg_main(cg_arg_0);
    gl_FragColor = cg_ret;
}
