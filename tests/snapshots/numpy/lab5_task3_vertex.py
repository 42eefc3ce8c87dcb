"""vertex program 'main' from shaders_cg/lab5/task3_vertex.cg, emitted by cgpy's NumPy backend.

One lane per vertex: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""


def fn_main(ctx, g, position, normal, oPosition, oNormal, oEye):
    """Cg: void main(float4 position, float3 normal, out float4 oPosition, out float3 oNormal, out float3 oEye)"""
    # line 14: oPosition = mul(modelViewProj, position);
    oPosition = cg.mul(ctx, g.modelViewProj, position)
    # line 15: oNormal = mul((float3x3)modelViewIT, normal);
    oNormal = cg.mul(ctx, g.modelViewIT[:, :3, :3], normal)
    del normal
    # line 16: float3 P = mul(modelView, position).xyz;
    P = cg.mul(ctx, g.modelView, position)[:, 0:3]
    del position
    # line 17: oEye = -P / length(P);
    oEye = ((-P) / rt.smear(cg.length(ctx, P), (3,)))
    return (None, oPosition, oNormal, oEye)

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
