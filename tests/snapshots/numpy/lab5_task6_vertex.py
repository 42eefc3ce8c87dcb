"""vertex program 'main' from shaders_cg/lab5/task6_vertex.cg, emitted by cgpy's NumPy backend.

One lane per vertex: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = rt.const(dt.float, 0.0)


def fn_main(ctx, g, position, normal, texCoord, tangent, bitangent, oPosition, oTexCoord, oLight, modelViewProj, modelViewIT, lightDir):
    """Cg: void main(float4 position, float3 normal, float2 texCoord, float3 tangent, float3 bitangent, out float4 oPosition, out float2 oTexCoord, out float3 oLight, float4x4 modelViewProj, float4x4 modelViewIT, float3 lightDir)"""
    # line 18: oPosition = mul(modelViewProj, position);
    oPosition = cg.mul(ctx, modelViewProj, position)
    del modelViewProj, position
    # line 19: oTexCoord = texCoord;
    oTexCoord = texCoord
    del texCoord
    # line 21: float3 Te = normalize(mul(modelViewIT, float4(tangent, 0.0)).xyz);
    Te = cg.normalize(ctx, cg.mul(ctx, modelViewIT, rt.cons(dt.float, (4,), (tangent, _k0)))[:, 0:3])
    del tangent
    # line 22: float3 Be = normalize(mul(modelViewIT, float4(bitangent, 0.0)).xyz);
    Be = cg.normalize(ctx, cg.mul(ctx, modelViewIT, rt.cons(dt.float, (4,), (bitangent, _k0)))[:, 0:3])
    del bitangent
    # line 23: float3 Ne = normalize(mul(modelViewIT, float4(normal, 0.0)).xyz);
    Ne = cg.normalize(ctx, cg.mul(ctx, modelViewIT, rt.cons(dt.float, (4,), (normal, _k0)))[:, 0:3])
    del modelViewIT, normal
    # line 25: oLight = float3(dot(lightDir, Te), dot(lightDir, Be), dot(lightDir, Ne));
    oLight = rt.cons(dt.float, (3,), (cg.dot(ctx, lightDir, Te), cg.dot(ctx, lightDir, Be), cg.dot(ctx, lightDir, Ne)))
    return (None, oPosition, oTexCoord, oLight)

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
