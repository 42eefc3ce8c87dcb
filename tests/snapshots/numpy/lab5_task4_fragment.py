"""fragment program 'main' from shaders_cg/lab5/task4_fragment.cg, emitted by cgpy's NumPy backend.

One lane per fragment: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = rt.const(dt.float, 1.0)
_k1 = rt.const(dt.float, 5.0)
_k2 = rt.const(dt.float, 2.0)
_k3 = rt.const(dt.float, 0.0001)


def fn_beckmann(ctx, g, _m, NdotH, m):
    """Cg: float beckmann(float NdotH, float m)"""
    # line 19: float m2 = m * m;
    m2 = (m * m)
    del m
    # line 20: float NdotH2 = NdotH * NdotH;
    NdotH2 = (NdotH * NdotH)
    del NdotH
    # line 21: return exp(-(1.0 - NdotH2) / (m2 * NdotH2)) / (m2 * NdotH2 * NdotH2);
    ctx.mask = _m
    return (cg.exp(ctx, ((-(_k0 - NdotH2)) / (m2 * NdotH2))) / ((m2 * NdotH2) * NdotH2))

def fn_schlick(ctx, g, _m, NdotE, n):
    """Cg: float schlick(float NdotE, float n)"""
    # line 26: return n + (1.0 - n) * pow(1.0 - NdotE, 5.0);
    ctx.mask = _m
    return (n + ((_k0 - n) * cg.pow(ctx, (_k0 - NdotE), _k1)))

def fn_geometry(ctx, g, _m, NdotH, NdotE, NdotL, EdotH):
    """Cg: float geometry(float NdotH, float NdotE, float NdotL, float EdotH)"""
    # line 31: float g = 2.0 * NdotH / EdotH;
    v_g = ((_k2 * NdotH) / EdotH)
    del NdotH, EdotH
    # line 32: return min(g * NdotE, g * NdotL);
    ctx.mask = _m
    return cg.min(ctx, (v_g * NdotE), (v_g * NdotL))

def fn_main(ctx, g, normal, eye, lightDir, kd, ks, m, n, color):
    """Cg: void main(float3 normal, float3 eye, float3 lightDir, float kd, float ks, float m, float n, out float4 color)"""
    # line 44: float3 N = normalize(normal);
    N = cg.normalize(ctx, normal)
    del normal
    # line 45: float3 E = normalize(eye);
    E = cg.normalize(ctx, eye)
    del eye
    # line 46: float3 L = lightDir;
    L = lightDir
    del lightDir
    # line 47: float3 H = normalize(L + E);
    H = cg.normalize(ctx, (L + E))
    # line 49: float NdotL = saturate(dot(N, L));
    NdotL = cg.saturate(ctx, cg.dot(ctx, N, L))
    del L
    # line 50: float NdotE = clamp(dot(N, E), 1e-4, 1.0);
    NdotE = cg.clamp(ctx, cg.dot(ctx, N, E), _k3, _k0)
    # line 51: float NdotH = max(dot(N, H), 1e-4);
    NdotH = cg.max(ctx, cg.dot(ctx, N, H), _k3)
    del N
    # line 52: float EdotH = max(dot(E, H), 1e-4);
    EdotH = cg.max(ctx, cg.dot(ctx, E, H), _k3)
    del E, H
    # line 54: float D = beckmann(NdotH, m);
    D = fn_beckmann(ctx, g, None, NdotH, m)
    del m
    # line 55: float F = schlick(NdotE, n);
    F = fn_schlick(ctx, g, None, NdotE, n)
    del n
    # line 56: float G = geometry(NdotH, NdotE, NdotL, EdotH);
    G = fn_geometry(ctx, g, None, NdotH, NdotE, NdotL, EdotH)
    del NdotH, EdotH
    # line 57: float p = 1.0 / NdotE;
    p = (_k0 / NdotE)
    del NdotE
    # line 59: float I = kd * NdotL + ks * D * G * F * p;
    I = ((kd * NdotL) + ((((ks * D) * G) * F) * p))
    del NdotL, D, F, G, p, kd, ks
    # line 60: color = float4(I, I, I, 1.0);
    color = rt.cons(dt.float, (4,), (I, I, I, _k0))
    return (None, color)

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
