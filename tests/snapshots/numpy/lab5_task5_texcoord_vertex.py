"""vertex program 'main' from shaders_cg/lab5/task5_texcoord_vertex.cg, emitted by cgpy's NumPy backend.

One lane per vertex: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""


def fn_main(ctx, g, position, texCoord, oPosition, oTexCoord, modelViewProj):
    """Cg: void main(float4 position, float4 texCoord, out float4 oPosition, out float4 oTexCoord, float4x4 modelViewProj)"""
    # line 9: oPosition = mul(modelViewProj, position);
    oPosition = cg.mul(ctx, modelViewProj, position)
    del modelViewProj, position
    # line 10: oTexCoord = texCoord;
    oTexCoord = texCoord
    return (None, oPosition, oTexCoord)

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
