"""fragment program 'main' from shaders_cg/lab5/task1_fragment.cg, emitted by cgpy's NumPy backend.

One lane per fragment: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = rt.cons(dt.float, (4,), (rt.const(dt.float, 1.0), rt.const(dt.float, 1.0), rt.const(dt.float, 1.0), rt.const(dt.float, 1.0)))  # float4


def fn_main(ctx, g):
    """Cg: float4 main()"""
    # line 5: return float4(1.0, 1.0, 1.0, 1.0);
    return _k0

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
