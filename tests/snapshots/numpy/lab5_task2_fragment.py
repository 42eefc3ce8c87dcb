"""fragment program 'main' from shaders_cg/lab5/task2_fragment.cg, emitted by cgpy's NumPy backend.

One lane per fragment: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = rt.const(dt.float, 1.0)


def fn_main(ctx, g, normal, lightDir, color):
    """Cg: void main(float3 normal, float3 lightDir, out float4 color)"""
    # line 9: float3 N = normalize(normal);
    N = cg.normalize(ctx, normal)
    del normal
    # line 10: float intensity = saturate(dot(N, lightDir));
    intensity = cg.saturate(ctx, cg.dot(ctx, N, lightDir))
    del N, lightDir
    # line 11: color = float4(intensity, intensity, intensity, 1.0);
    color = rt.cons(dt.float, (4,), (intensity, intensity, intensity, _k0))
    return (None, color)

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
