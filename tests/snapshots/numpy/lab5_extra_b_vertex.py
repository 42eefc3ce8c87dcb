"""vertex program 'main' from shaders_cg/lab5/extra_b_vertex.cg, emitted by cgpy's NumPy backend.

One lane per vertex: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = {'position': rt.zeros(dt.float, (4,)), 'texCoord': rt.zeros(dt.float, (2,)), 'light': rt.zeros(dt.float, (3,))}  # zero VertexOutput
_k1 = rt.const(dt.float, 0.0)


def fn_main(ctx, g, position, normal, texCoord, tangent, bitangent):
    """Cg: VertexOutput main(float4 position, float3 normal, float2 texCoord, float3 tangent, float3 bitangent)"""
    # line 20: VertexOutput OUT;
    OUT = _k0
    # line 21: OUT.position = mul(modelViewProj, position);
    OUT = rt.set_member(OUT, 'position', cg.mul(ctx, g.modelViewProj, position), None)
    del position
    # line 22: OUT.texCoord = texCoord;
    OUT = rt.set_member(OUT, 'texCoord', texCoord, None)
    del texCoord
    # line 24: float3 Te = normalize(mul(modelViewIT, float4(tangent, 0.0)).xyz);
    Te = cg.normalize(ctx, cg.mul(ctx, g.modelViewIT, rt.cons(dt.float, (4,), (tangent, _k1)))[:, 0:3])
    del tangent
    # line 25: float3 Be = normalize(mul(modelViewIT, float4(bitangent, 0.0)).xyz);
    Be = cg.normalize(ctx, cg.mul(ctx, g.modelViewIT, rt.cons(dt.float, (4,), (bitangent, _k1)))[:, 0:3])
    del bitangent
    # line 26: float3 Ne = normalize(mul(modelViewIT, float4(normal, 0.0)).xyz);
    Ne = cg.normalize(ctx, cg.mul(ctx, g.modelViewIT, rt.cons(dt.float, (4,), (normal, _k1)))[:, 0:3])
    del normal
    # line 27: OUT.light = float3(dot(lightDir, Te), dot(lightDir, Be), dot(lightDir, Ne));
    OUT = rt.set_member(OUT, 'light', rt.cons(dt.float, (3,), (cg.dot(ctx, g.lightDir, Te), cg.dot(ctx, g.lightDir, Be), cg.dot(ctx, g.lightDir, Ne))), None)
    del Te, Be, Ne
    # line 28: return OUT;
    return OUT

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
