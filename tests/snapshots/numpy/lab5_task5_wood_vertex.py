"""vertex program 'main' from shaders_cg/lab5/task5_wood_vertex.cg, emitted by cgpy's NumPy backend.

One lane per vertex: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = {'position': rt.zeros(dt.float, (4,)), 'texCoord': rt.zeros(dt.float, (2,)), 'normal': rt.zeros(dt.float, (3,)), 'eye': rt.zeros(dt.float, (3,))}  # zero VertexOutput
_k1 = rt.const(dt.float, 0.0)


def fn_main(ctx, g, position, normal, texCoord, modelViewProj, modelView, modelViewIT):
    """Cg: VertexOutput main(float4 position, float3 normal, float2 texCoord, float4x4 modelViewProj, float4x4 modelView, float4x4 modelViewIT)"""
    # line 18: VertexOutput OUT;
    OUT = _k0
    # line 19: OUT.position = mul(modelViewProj, position);
    OUT = rt.set_member(OUT, 'position', cg.mul(ctx, modelViewProj, position), None)
    del modelViewProj
    # line 20: OUT.texCoord = texCoord;
    OUT = rt.set_member(OUT, 'texCoord', texCoord, None)
    del texCoord
    # line 21: OUT.normal = mul(modelViewIT, float4(normal, 0.0)).xyz;
    OUT = rt.set_member(OUT, 'normal', cg.mul(ctx, modelViewIT, rt.cons(dt.float, (4,), (normal, _k1)))[:, 0:3], None)
    del modelViewIT, normal
    # line 22: float4 P = mul(modelView, position);
    P = cg.mul(ctx, modelView, position)
    del position, modelView
    # line 23: OUT.eye = -P.xyz / length(P.xyz);
    OUT = rt.set_member(OUT, 'eye', ((-P[:, 0:3]) / rt.smear(cg.length(ctx, P[:, 0:3]), (3,))), None)
    del P
    # line 24: return OUT;
    return OUT

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
