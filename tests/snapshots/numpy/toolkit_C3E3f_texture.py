"""fragment program 'C3E3f_texture' from basic/05_texture_sampling/C3E3f_texture.cg, emitted by cgpy's NumPy backend.

One lane per fragment: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = {'color': rt.zeros(dt.float, (4,))}  # zero C3E3f_Output


def fn_C3E3f_texture(ctx, g, texCoord, decal):
    """Cg: C3E3f_Output C3E3f_texture(float2 texCoord, sampler2D decal)"""
    # line 11: C3E3f_Output OUT;
    OUT = _k0
    # line 12: OUT.color = tex2D(decal,texCoord);
    OUT = rt.set_member(OUT, 'color', cg.tex2D(ctx, decal, texCoord), None)
    del decal, texCoord
    # line 13: return OUT;
    return OUT

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
