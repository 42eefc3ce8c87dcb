"""fragment program 'main' from shaders_cg/lab5/extra_b_fragment.cg, emitted by cgpy's NumPy backend.

One lane per fragment: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = rt.smear(rt.const(dt.float, 2.0), (3,))  # float3
_k1 = rt.smear(rt.const(dt.float, 1.0), (3,))  # float3
_k2 = rt.const(dt.float, 1.0)


def fn_main(ctx, g, texCoord, light, normalMap, detailMap, detailScale):
    """Cg: float4 main(float2 texCoord, float3 light, sampler2D normalMap, sampler2D detailMap, float detailScale)"""
    # line 10: float3 N = normalize(2.0 * tex2D(normalMap, texCoord).rgb - 1.0);
    N = cg.normalize(ctx, ((_k0 * cg.tex2D(ctx, normalMap, texCoord)[:, 0:3]) - _k1))
    del normalMap
    # line 11: float3 L = normalize(light);
    L = cg.normalize(ctx, light)
    del light
    # line 12: float3 detail = tex2D(detailMap, texCoord * detailScale).rgb;
    detail = cg.tex2D(ctx, detailMap, (texCoord * rt.smear(detailScale, (2,))))[:, 0:3]
    del texCoord, detailMap, detailScale
    # line 13: float intensity = saturate(dot(N, L));
    intensity = cg.saturate(ctx, cg.dot(ctx, N, L))
    del N, L
    # line 14: return float4(detail * intensity, 1.0);
    return rt.cons(dt.float, (4,), ((detail * rt.smear(intensity, (3,))), _k2))

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
