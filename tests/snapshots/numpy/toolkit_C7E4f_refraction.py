"""fragment program 'C7E4f_refraction' from basic/19_cube_map_refraction/C7E4f_refraction.cg, emitted by cgpy's NumPy backend.

One lane per fragment: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""


def fn_C7E4f_refraction(ctx, g, texCoord, T, color, transmittance, decalMap, environmentMap):
    """Cg: void C7E4f_refraction(float2 texCoord, float3 T, out float4 color, float transmittance, sampler2D decalMap, samplerCUBE environmentMap)"""
    # line 14: float4 decalColor = tex2D(decalMap, texCoord);
    decalColor = cg.tex2D(ctx, decalMap, texCoord)
    del decalMap, texCoord
    # line 17: float4 refractedColor = texCUBE(environmentMap, T);
    refractedColor = cg.texCUBE(ctx, environmentMap, T)
    del environmentMap, T
    # line 20: color = lerp(decalColor, refractedColor, transmittance);
    color = cg.lerp(ctx, decalColor, refractedColor, transmittance)
    return (None, color)

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
