"""vertex program 'main' from shaders_cg/lab5/task2_vertex.cg, emitted by cgpy's NumPy backend.

One lane per vertex: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = {'position': rt.zeros(dt.float, (4,)), 'normal': rt.zeros(dt.float, (3,))}  # zero VertexOutput
_k1 = rt.const(dt.float, 0.0)


def fn_main(ctx, g, position, normal, modelViewProj, modelViewIT):
    """Cg: VertexOutput main(float4 position, float3 normal, float4x4 modelViewProj, float4x4 modelViewIT)"""
    # line 15: VertexOutput OUT;
    OUT = _k0
    # line 16: OUT.position = mul(modelViewProj, position);
    OUT = rt.set_member(OUT, 'position', cg.mul(ctx, modelViewProj, position), None)
    del modelViewProj, position
    # line 17: OUT.normal = mul(modelViewIT, float4(normal, 0.0)).xyz;
    OUT = rt.set_member(OUT, 'normal', cg.mul(ctx, modelViewIT, rt.cons(dt.float, (4,), (normal, _k1)))[:, 0:3], None)
    del modelViewIT, normal
    # line 18: return OUT;
    return OUT

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
