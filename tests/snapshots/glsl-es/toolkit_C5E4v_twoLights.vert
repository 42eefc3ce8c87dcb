#version 300 es
precision highp float;
precision highp int;
precision highp sampler3D;
precision highp sampler2DShadow;
precision highp samplerCubeShadow;
precision highp sampler2DArray;

struct Material
{
    vec3 Ke;
    vec3 Ka;
    vec3 Kd;
    vec3 Ks;
    float shininess;
};

struct Light
{
    vec3 position;
    vec3 color;
};

uniform mat4 modelViewProj;
uniform vec3 eyePosition;
uniform vec3 globalAmbient;
uniform vec3 lights_0_position;
uniform vec3 lights_0_color;
uniform vec3 lights_1_position;
uniform vec3 lights_1_color;
uniform vec3 material_Ke;
uniform vec3 material_Ka;
uniform vec3 material_Kd;
uniform vec3 material_Ks;
uniform float material_shininess;

layout(location = 0) in vec4 cg_POSITION;
layout(location = 2) in vec4 cg_NORMAL;

out vec4 cg_COLOR0;

Light lights[2];
Material material;

void C5E5_computeLighting(Light light, vec3 P, vec3 N, vec3 eyePosition_1, float shininess, out vec3 diffuseResult, out vec3 specularResult)
{
    vec3 L = normalize(((light.position - P)));
    float diffuseLight = max(dot(N, L), 0.0);
    diffuseResult = light.color * vec3(diffuseLight);
    vec3 V = normalize(((eyePosition_1 - P)));
    vec3 H = normalize(((L + V)));
    float specularLight = pow(max(dot(N, H), 0.0), shininess);
    if (diffuseLight <= 0.0)
    {
        specularLight = 0.0;
    }
    specularResult = light.color * vec3(specularLight);
}

void C5E4v_twoLights(vec4 position, vec3 normal, inout vec4 oPosition, inout vec4 color)
{
    oPosition = position * modelViewProj;
    vec3 emissive = material_Ke;
    vec3 ambient = material_Ka * globalAmbient;
    vec3 diffuseLight = vec3(0.0);
    vec3 specularLight = vec3(0.0);
    vec3 diffuseSum = vec3(0);
    vec3 specularSum = vec3(0);
    for (int i = 0; i < 2; i = i + 1)
    {
        C5E5_computeLighting(lights[i], position.xyz, normal, eyePosition, material_shininess, diffuseLight, specularLight);
        diffuseSum = diffuseSum + diffuseLight;
        specularSum = specularSum + specularLight;
    }
    vec3 diffuse = material_Kd * diffuseSum;
    vec3 specular = material_Ks * specularSum;
    color.xyz = ((emissive + ambient) + diffuse) + specular;
    color.w = 1.0;
}

void main()
{
    lights[0].position = lights_0_position;
    lights[0].color = lights_0_color;
    lights[1].position = lights_1_position;
    lights[1].color = lights_1_color;
    material.Ke = material_Ke;
    material.Ka = material_Ka;
    material.Kd = material_Kd;
    material.Ks = material_Ks;
    material.shininess = material_shininess;
    vec4 cg_arg_0 = vec4(0.0);
    vec3 cg_arg_1 = vec3(0.0);
    vec4 cg_arg_2 = vec4(0.0);
    vec4 cg_arg_3 = vec4(0.0);
    cg_arg_0 = cg_POSITION;
    cg_arg_1 = cg_NORMAL.xyz;
    C5E4v_twoLights(cg_arg_0, cg_arg_1, cg_arg_2, cg_arg_3);
    gl_Position = cg_arg_2;
    cg_COLOR0 = clamp(cg_arg_3, 0.0, 1.0);
}
