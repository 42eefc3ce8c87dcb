"""vertex program 'main' from shaders_cg/lab5/extra_a_vertex.cg, emitted by cgpy's NumPy backend.

One lane per vertex: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = {'position': rt.zeros(dt.float, (4,)), 'texCoord': rt.zeros(dt.float, (2,)), 'light': rt.zeros(dt.float, (3,)), 'eye': rt.zeros(dt.float, (3,))}  # zero VertexOutput


def fn_main(ctx, g, IN, modelViewProj, modelView, modelViewIT, lightDir):
    """Cg: VertexOutput main(VertexInput IN, float4x4 modelViewProj, float4x4 modelView, float4x4 modelViewIT, float3 lightDir)"""
    # line 26: VertexOutput OUT;
    OUT = _k0
    # line 27: OUT.position = mul(modelViewProj, IN.position);
    OUT = rt.set_member(OUT, 'position', cg.mul(ctx, modelViewProj, IN['position']), None)
    del modelViewProj
    # line 28: OUT.texCoord = IN.texCoord;
    OUT = rt.set_member(OUT, 'texCoord', IN['texCoord'], None)
    # line 30: float3x3 normalMatrix = (float3x3)modelViewIT;
    normalMatrix = modelViewIT[:, :3, :3]
    del modelViewIT
    # line 31: float3 Te = normalize(mul(normalMatrix, IN.tangent));
    Te = cg.normalize(ctx, cg.mul(ctx, normalMatrix, IN['tangent']))
    # line 32: float3 Be = normalize(mul(normalMatrix, IN.bitangent));
    Be = cg.normalize(ctx, cg.mul(ctx, normalMatrix, IN['bitangent']))
    # line 33: float3 Ne = normalize(mul(normalMatrix, IN.normal));
    Ne = cg.normalize(ctx, cg.mul(ctx, normalMatrix, IN['normal']))
    del normalMatrix
    # line 35: float3 E = -normalize(mul(modelView, IN.position).xyz);
    E = (-cg.normalize(ctx, cg.mul(ctx, modelView, IN['position'])[:, 0:3]))
    del IN, modelView
    # line 37: OUT.light = float3(dot(lightDir, Te), dot(lightDir, Be), dot(lightDir, Ne));
    OUT = rt.set_member(OUT, 'light', rt.cons(dt.float, (3,), (cg.dot(ctx, lightDir, Te), cg.dot(ctx, lightDir, Be), cg.dot(ctx, lightDir, Ne))), None)
    del lightDir
    # line 38: OUT.eye = float3(dot(E, Te), dot(E, Be), dot(E, Ne));
    OUT = rt.set_member(OUT, 'eye', rt.cons(dt.float, (3,), (cg.dot(ctx, E, Te), cg.dot(ctx, E, Be), cg.dot(ctx, E, Ne))), None)
    del Te, Be, Ne, E
    # line 39: return OUT;
    return OUT

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
