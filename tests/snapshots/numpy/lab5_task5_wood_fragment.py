"""fragment program 'main' from shaders_cg/lab5/task5_wood_fragment.cg, emitted by cgpy's NumPy backend.

One lane per fragment: scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;
L is the lane count, or 1 for values that are the same on every lane.
"""

# constants
_k0 = {'color': rt.zeros(dt.float, (4,))}  # zero FragmentOutput
_k1 = rt.const(dt.float, 1.0)


def fn_main(ctx, g, IN, decal, lightDir, ks, shininess):
    """Cg: FragmentOutput main(FragmentInput IN, sampler2D decal, float3 lightDir, float ks, float shininess)"""
    # line 21: float3 N = normalize(IN.normal);
    N = cg.normalize(ctx, IN['normal'])
    # line 22: float3 E = normalize(IN.eye);
    E = cg.normalize(ctx, IN['eye'])
    # line 23: float3 H = normalize(lightDir + E);
    H = cg.normalize(ctx, (lightDir + E))
    del E
    # line 25: float3 kd = tex2D(decal, IN.texCoord).rgb;
    kd = cg.tex2D(ctx, decal, IN['texCoord'])[:, 0:3]
    del IN, decal
    # line 26: float diffuse = saturate(dot(N, lightDir));
    diffuse = cg.saturate(ctx, cg.dot(ctx, N, lightDir))
    del lightDir
    # line 27: float specular = pow(saturate(dot(N, H)), shininess);
    specular = cg.pow(ctx, cg.saturate(ctx, cg.dot(ctx, N, H)), shininess)
    del N, H, shininess
    # line 29: FragmentOutput OUT;
    OUT = _k0
    # line 30: OUT.color.rgb = kd * diffuse + ks * specular;
    OUT = rt.set_member(OUT, 'color', rt.set_swz(OUT['color'], (0, 1, 2), ((kd * rt.smear(diffuse, (3,))) + rt.smear((ks * specular), (3,))), None), None)
    del kd, diffuse, specular, ks
    # line 31: OUT.color.a = 1.0;
    OUT = rt.set_member(OUT, 'color', rt.set_swz(OUT['color'], (3,), _k1, None), None)
    # line 32: return OUT;
    return OUT

def init_globals(ctx, g):
    """Initialise the non-uniform globals (uniforms are set by the caller)."""
    return None
