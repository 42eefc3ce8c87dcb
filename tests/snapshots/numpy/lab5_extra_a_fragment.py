"""fragment program 'main' from shaders_cg/lab5/extra_a_fragment.cg, emitted by cgpy's NumPy backend.

One lane per fragment: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = rt.smear(rt.const(dt.float, 2.0), (3,))  # float3
_k1 = rt.smear(rt.const(dt.float, 1.0), (3,))  # float3
_k2 = rt.const(dt.float, 1.0)


def fn_main(ctx, g, texCoord, light, eye, normalMap, kd, ks, shininess, color):
    """Cg: void main(float2 texCoord, float3 light, float3 eye, sampler2D normalMap, float kd, float ks, float shininess, out float4 color)"""
    # line 13: float3 N = normalize(tex2D(normalMap, texCoord).xyz * 2.0 - 1.0);
    N = cg.normalize(ctx, ((cg.tex2D(ctx, normalMap, texCoord)[:, 0:3] * _k0) - _k1))
    del normalMap, texCoord
    # line 14: float3 L = normalize(light);
    L = cg.normalize(ctx, light)
    del light
    # line 15: float3 E = normalize(eye);
    E = cg.normalize(ctx, eye)
    del eye
    # line 16: float3 H = normalize(L + E);
    H = cg.normalize(ctx, (L + E))
    del E
    # line 18: float diffuse = saturate(dot(N, L));
    diffuse = cg.saturate(ctx, cg.dot(ctx, N, L))
    del L
    # line 19: float specular = pow(saturate(dot(N, H)), shininess);
    specular = cg.pow(ctx, cg.saturate(ctx, cg.dot(ctx, N, H)), shininess)
    del N, H, shininess
    # line 20: float I = kd * diffuse + ks * specular;
    I = ((kd * diffuse) + (ks * specular))
    del diffuse, specular, kd, ks
    # line 21: color = float4(I.xxx, 1.0);
    color = rt.cons(dt.float, (4,), (rt.smear(I, (3,)), _k2))
    return (None, color)

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
