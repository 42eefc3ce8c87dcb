"""vertex program 'C5E4v_twoLights' from basic/11_two_lights_with_structs/C5E4v_twoLights.cg, emitted by cgpy's NumPy backend.

One lane per vertex: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = rt.const(dt.float, 0.0)
_k1 = rt.zeros(dt.float, (3,))  # zero float3
_k2 = rt.cast(rt.smear(rt.const(dt.int, 0), (3,)), dt.float)  # float3
_k3 = rt.const(dt.int, 0)
_k4 = rt.const(dt.int, 2)
_k5 = rt.const(dt.int, 1)
_k6 = rt.const(dt.float, 1.0)


def fn_C5E5_computeLighting(ctx, g, _m, light, P, N, eyePosition, shininess, diffuseResult, specularResult):
    """Cg: void C5E5_computeLighting(Light light, float3 P, float3 N, float3 eyePosition, float shininess, out float3 diffuseResult, out float3 specularResult)"""
    # line 30: float3 L = normalize(light.position - P);
    ctx.mask = _m
    L = cg.normalize(ctx, (light['position'] - P))
    # line 31: float diffuseLight = max(dot(N, L), 0);
    diffuseLight = cg.max(ctx, cg.dot(ctx, N, L), _k0)
    # line 32: diffuseResult = light.color * diffuseLight;
    diffuseResult = rt.merge(_m, (light['color'] * rt.smear(diffuseLight, (3,))), diffuseResult)
    # line 35: float3 V = normalize(eyePosition - P);
    V = cg.normalize(ctx, (eyePosition - P))
    del P, eyePosition
    # line 36: float3 H = normalize(L + V);
    H = cg.normalize(ctx, (L + V))
    del L, V
    # line 37: float specularLight = pow(max(dot(N, H), 0),
    specularLight = cg.pow(ctx, cg.max(ctx, cg.dot(ctx, N, H), _k0), shininess)
    del N, H, shininess
    # line 39: if (diffuseLight <= 0) specularLight = 0;
    _m1, _m2 = rt.split(_m, (diffuseLight <= _k0))
    if rt.live(_m1):
        specularLight = rt.merge(_m1, _k0, specularLight)
    del diffuseLight
    # line 40: specularResult = light.color * specularLight;
    specularResult = rt.merge(_m, (light['color'] * rt.smear(specularLight, (3,))), specularResult)
    return (None, diffuseResult, specularResult)

def fn_C5E4v_twoLights(ctx, g, position, normal, oPosition, color, modelViewProj, eyePosition, globalAmbient, lights, material):
    """Cg: void C5E4v_twoLights(float4 position, float3 normal, out float4 oPosition, out float4 color, float4x4 modelViewProj, float3 eyePosition, float3 globalAmbient, Light[2] lights, Material material)"""
    # line 56: oPosition = mul(modelViewProj, position);
    oPosition = cg.mul(ctx, modelViewProj, position)
    del modelViewProj
    # line 59: float3 emissive = material.Ke;
    emissive = material['Ke']
    # line 60: float3 ambient = material.Ka * globalAmbient;
    ambient = (material['Ka'] * globalAmbient)
    del globalAmbient
    # line 63: float3 diffuseLight;
    diffuseLight = _k1
    # line 64: float3 specularLight;
    specularLight = _k1
    # line 65: float3 diffuseSum  = 0;
    diffuseSum = _k2
    # line 66: float3 specularSum = 0;
    specularSum = _k2
    # line 67: for (int i = 0; i < 2; i++) {
    i = _k3
    _m1 = None
    for _it in range(LOOP_LIMIT):
        _m1 = rt.and_(_m1, (i < _k4))
        if not rt.live(_m1):
            break
        _m2 = _m1
        # line 68: C5E5_computeLighting(lights[i], position.xyz, normal,
        _t3 = fn_C5E5_computeLighting(ctx, g, _m2, rt.index(lights, i), position[:, 0:3], normal, eyePosition, material['shininess'], diffuseLight, specularLight)
        diffuseLight = rt.merge(_m2, _t3[1], diffuseLight)
        specularLight = rt.merge(_m2, _t3[2], specularLight)
        # line 71: diffuseSum += diffuseLight;
        diffuseSum = rt.merge(_m2, (diffuseSum + diffuseLight), diffuseSum)
        # line 72: specularSum += specularLight;
        specularSum = rt.merge(_m2, (specularSum + specularLight), specularSum)
        i = rt.merge(_m1, (i + _k5), i)
    else:
        rt.loop_limit('basic/11_two_lights_with_structs/C5E4v_twoLights.cg:67:3', LOOP_LIMIT)
    del position, diffuseLight, specularLight, i, lights, normal, eyePosition
    # line 76: float3 diffuse = material.Kd * diffuseSum;
    diffuse = (material['Kd'] * diffuseSum)
    del diffuseSum
    # line 77: float3 specular = material.Ks * specularSum;
    specular = (material['Ks'] * specularSum)
    del material, specularSum
    # line 79: color.xyz = emissive + ambient + diffuse + specular;
    color = rt.set_swz(color, (0, 1, 2), (((emissive + ambient) + diffuse) + specular), None)
    del emissive, ambient, diffuse, specular
    # line 80: color.w = 1;
    color = rt.set_swz(color, (3,), _k6, None)
    return (None, oPosition, color)

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
