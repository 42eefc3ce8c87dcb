"""vertex program 'main' from shaders_cg/lab5/task4_vertex.cg, emitted by cgpy's NumPy backend.

One lane per vertex: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = {'position': rt.zeros(dt.float, (4,)), 'normal': rt.zeros(dt.float, (3,)), 'eye': rt.zeros(dt.float, (3,))}  # zero VertexOutput
_k1 = rt.const(dt.float, 0.0)


def fn_main(ctx, g, IN, modelViewProj, modelView, modelViewIT):
    """Cg: VertexOutput main(VertexInput IN, float4x4 modelViewProj, float4x4 modelView, float4x4 modelViewIT)"""
    # line 20: VertexOutput OUT;
    OUT = _k0
    # line 21: OUT.position = mul(modelViewProj, IN.position);
    OUT = rt.set_member(OUT, 'position', cg.mul(ctx, modelViewProj, IN['position']), None)
    del modelViewProj
    # line 22: OUT.normal = normalize(mul(modelViewIT, float4(IN.normal, 0.0)).xyz);
    OUT = rt.set_member(OUT, 'normal', cg.normalize(ctx, cg.mul(ctx, modelViewIT, rt.cons(dt.float, (4,), (IN['normal'], _k1)))[:, 0:3]), None)
    del modelViewIT
    # line 23: float3 P = mul(modelView, IN.position).xyz;
    P = cg.mul(ctx, modelView, IN['position'])[:, 0:3]
    del IN, modelView
    # line 24: OUT.eye = -normalize(P);
    OUT = rt.set_member(OUT, 'eye', (-cg.normalize(ctx, P)), None)
    del P
    # line 25: return OUT;
    return OUT

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
