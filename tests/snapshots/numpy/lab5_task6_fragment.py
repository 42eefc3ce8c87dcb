"""fragment program 'main' from shaders_cg/lab5/task6_fragment.cg, emitted by cgpy's NumPy backend.

One lane per fragment: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = rt.smear(rt.const(dt.float, 2.0), (3,))  # float3
_k1 = rt.smear(rt.const(dt.float, 1.0), (3,))  # float3
_k2 = rt.const(dt.float, 1.0)


def fn_main(ctx, g, texCoord, light, normalMap):
    """Cg: float4 main(float2 texCoord, float3 light, sampler2D normalMap)"""
    # line 8: float3 N = normalize(2.0 * tex2D(normalMap, texCoord).rgb - 1.0);
    N = cg.normalize(ctx, ((_k0 * cg.tex2D(ctx, normalMap, texCoord)[:, 0:3]) - _k1))
    del normalMap, texCoord
    # line 9: float3 L = normalize(light);
    L = cg.normalize(ctx, light)
    del light
    # line 10: float intensity = saturate(dot(N, L));
    intensity = cg.saturate(ctx, cg.dot(ctx, N, L))
    del N, L
    # line 11: return float4(intensity, intensity, intensity, 1.0);
    return rt.cons(dt.float, (4,), (intensity, intensity, intensity, _k2))

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
