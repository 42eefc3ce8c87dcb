"""fragment program 'main' from shaders_cg/lab5/task3_fragment.cg, emitted by cgpy's NumPy backend.

One lane per fragment: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = rt.const(dt.float, 0.0)
_k1 = rt.const(dt.float, 1.0)


def fn_main(ctx, g, IN, lightDir, kd, ks, shininess):
    """Cg: float4 main(FragmentInput IN, float3 lightDir, float kd, float ks, float shininess)"""
    # line 16: float3 N = normalize(IN.normal);
    N = cg.normalize(ctx, IN['normal'])
    # line 17: float3 E = normalize(IN.eye);
    E = cg.normalize(ctx, IN['eye'])
    del IN
    # line 18: float3 L = lightDir;
    L = lightDir
    del lightDir
    # line 19: float3 H = normalize(L + E);
    H = cg.normalize(ctx, (L + E))
    del E
    # line 21: float diffuse = saturate(dot(N, L));
    diffuse = cg.saturate(ctx, cg.dot(ctx, N, L))
    del L
    # line 22: float specular = pow(max(dot(N, H), 0.0), shininess);
    specular = cg.pow(ctx, cg.max(ctx, cg.dot(ctx, N, H), _k0), shininess)
    del N, H, shininess
    # line 23: float I = kd * diffuse + ks * specular;
    I = ((kd * diffuse) + (ks * specular))
    del diffuse, specular, kd, ks
    # line 24: return float4(I, I, I, 1.0);
    return rt.cons(dt.float, (4,), (I, I, I, _k1))

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
