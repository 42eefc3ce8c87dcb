"""fragment program 'main' from shaders_cg/lab5/task5_texcoord_fragment.cg, emitted by cgpy's NumPy backend.

One lane per fragment: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = rt.cast(rt.const(dt.float, 0.0), dt.half)  # half


def fn_main(ctx, g, texCoord):
    """Cg: half4 main(float3 texCoord)"""
    # line 6: return half4(texCoord.x, texCoord.y, texCoord.z, 0.0);
    return rt.cons(dt.half, (4,), (rt.cast(texCoord[:, 0], dt.half), rt.cast(texCoord[:, 1], dt.half), rt.cast(texCoord[:, 2], dt.half), _k0))

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
