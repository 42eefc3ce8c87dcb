"""The states the Cg runtime registers for OpenGL (``cgGLRegisterStates``), as data.

Each row: (kind, name, type, is_array, index_limit, enumerants).  ``kind`` is ``state`` (a pass
state) or ``sampler`` (a sampler_state state); ``type`` the CGtype name cgGetStateType gives;
``is_array``: a pass state the reference manual writes ``Name[i]`` (an index is required;
(sampler states are never arrays: their ``Name[i]`` pages are the D3D pass states));
``index_limit``: the first index the runtime (Cg 3.1, libCg) refuses, probed with
``cgCreateEffect`` (None: not probed or unbounded); ``enumerants``: cgGetStateEnumerant's
(name, value) pairs, the names matched case-insensitively.  Facts from NVIDIA's runtime:
tests/cgfx/effect_probe.c prints them again (``effect_probe -states`` under xvfb-run).
"""

from __future__ import annotations

from cgpy.core.dataclass import dataclass

# fmt: off
ROWS: tuple[tuple[str, str, str, bool, int | None, tuple[tuple[str, int], ...]], ...] = (
    ('state', 'AlphaBlendEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'AlphaFunc', 'float2', False, 2, (
        ('never', 512), ('less', 513), ('lequal', 515), ('equal', 514), ('greater', 516),
        ('notequal', 517), ('gequal', 518), ('always', 519),
    )),
    ('state', 'AlphaRef', 'float', False, 1, ()),
    ('state', 'BlendOp', 'int', False, 1, (
        ('funcadd', 32774), ('funcsubtract', 32778), ('funcreversesubtract', 32779),
        ('add', 32774), ('subtract', 32778), ('reversesubtract', 32779), ('min', 32775),
        ('max', 32776), ('logicop', 3057),
    )),
    ('state', 'BlendEquation', 'int', False, 1, (
        ('funcadd', 32774), ('funcsubtract', 32778), ('funcreversesubtract', 32779),
        ('add', 32774), ('subtract', 32778), ('reversesubtract', 32779), ('min', 32775),
        ('max', 32776), ('logicop', 3057),
    )),
    ('state', 'BlendFunc', 'int2', False, 2, (
        ('zero', 0), ('one', 1), ('destcolor', 774), ('oneminusdestcolor', 775),
        ('invdestcolor', 775), ('srcalpha', 770), ('oneminussrcalpha', 771), ('invsrcalpha', 771),
        ('dstalpha', 772), ('oneminusdstalpha', 773), ('invdestalpha', 773),
        ('srcalphasaturate', 776), ('srcalphasat', 776), ('srccolor', 768),
        ('oneminussrccolor', 769), ('invsrccolor', 769), ('constantcolor', 32769),
        ('blendfactor', 32769), ('oneminusconstantcolor', 32770), ('invblendfactor', 32770),
        ('constantalpha', 32771), ('oneminusconstantalpha', 32772),
    )),
    ('state', 'BlendFuncSeparate', 'int4', False, 4, (
        ('zero', 0), ('one', 1), ('destcolor', 774), ('oneminusdestcolor', 775),
        ('invdestcolor', 775), ('srcalpha', 770), ('oneminussrcalpha', 771), ('invsrcalpha', 771),
        ('dstalpha', 772), ('oneminusdstalpha', 773), ('invdestalpha', 773),
        ('srcalphasaturate', 776), ('srcalphasat', 776), ('srccolor', 768),
        ('oneminussrccolor', 769), ('invsrccolor', 769), ('constantcolor', 32769),
        ('blendfactor', 32769), ('oneminusconstantcolor', 32770), ('invblendfactor', 32770),
        ('constantalpha', 32771), ('oneminusconstantalpha', 32772),
    )),
    ('state', 'BlendEquationSeparate', 'int2', False, 2, (
        ('funcadd', 32774), ('funcsubtract', 32778), ('funcreversesubtract', 32779),
        ('add', 32774), ('subtract', 32778), ('reversesubtract', 32779), ('min', 32775),
        ('max', 32776), ('logicop', 3057),
    )),
    ('state', 'BlendColor', 'float4', False, 4, ()),
    ('state', 'ClearColor', 'float4', False, 4, ()),
    ('state', 'ClearStencil', 'int', False, 1, ()),
    ('state', 'ClearDepth', 'float', False, 1, ()),
    ('state', 'ClipPlane', 'float4', True, 6, ()),
    ('state', 'ClipPlaneEnable', 'bool', True, 6, (('true', 1), ('false', 0))),
    ('state', 'ColorWriteEnable', 'bool4', False, 4, (('true', 1), ('false', 0))),
    ('state', 'ColorMask', 'bool4', False, 4, ()),
    ('state', 'ColorVertex', 'bool', False, 1, ()),
    ('state', 'ColorMaterial', 'int2', False, 2, (
        ('emission', 5632), ('emissive', 5632), ('ambient', 4608), ('diffuse', 4609),
        ('specular', 4610), ('front', 1028), ('back', 1029), ('frontandback', 1032),
        ('ambientanddiffuse', 5634),
    )),
    ('state', 'ColorMatrix', 'float4x4', False, None, ()),
    ('state', 'ColorTransform', 'float4x4', True, 8, ()),
    ('state', 'CullFace', 'int', False, 1, (
        ('front', 1028), ('back', 1029), ('frontandback', 1032),
    )),
    ('state', 'CullMode', 'int', False, 1, (
        ('front', 1028), ('back', 1029), ('frontandback', 1032),
    )),
    ('state', 'DepthBounds', 'float2', False, 2, ()),
    ('state', 'DepthBias', 'float', False, 1, ()),
    ('state', 'DestBlend', 'int', False, 1, ()),
    ('state', 'DepthFunc', 'int', False, 1, (
        ('never', 512), ('less', 513), ('lequal', 515), ('lessequal', 515), ('equal', 514),
        ('greater', 516), ('notequal', 517), ('gequal', 518), ('greaterequal', 518),
        ('always', 519),
    )),
    ('state', 'ZFunc', 'int', False, 1, (
        ('never', 512), ('less', 513), ('lequal', 515), ('lessequal', 515), ('equal', 514),
        ('greater', 516), ('notequal', 517), ('gequal', 518), ('greaterequal', 518),
        ('always', 519),
    )),
    ('state', 'DepthMask', 'bool', False, 1, ()),
    ('state', 'ZWriteEnable', 'bool', False, 1, (
        ('true', 1), ('false', 0), ('eyeradial', 34139), ('eyeplane', 9474),
        ('eyeplaneabsolute', 34140),
    )),
    ('state', 'DepthRange', 'float2', False, 2, ()),
    ('state', 'FogDistanceMode', 'int', False, 1, ()),
    ('state', 'FogMode', 'int', False, 1, (('linear', 9729), ('exp', 2048), ('exp2', 2049))),
    ('state', 'FogTableMode', 'int', False, 1, (('linear', 9729), ('exp', 2048), ('exp2', 2049))),
    ('state', 'IndexedVertexBlendEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'FogDensity', 'float', False, 1, ()),
    ('state', 'FogStart', 'float', False, 1, ()),
    ('state', 'FogEnd', 'float', False, 1, ()),
    ('state', 'FogColor', 'float4', False, 4, ()),
    ('state', 'FragmentEnvParameter', 'float4', True, None, ()),
    ('state', 'FragmentLocalParameter', 'float4', True, None, ()),
    ('state', 'FogCoordSrc', 'int', False, 1, (('fragmentdepth', 33874), ('fogcoord', 33873))),
    ('state', 'FogVertexMode', 'int', False, 1, (('exp', 2048), ('exp2', 2049), ('linear', 9729))),
    ('state', 'FrontFace', 'int', False, 1, (('cw', 2304), ('ccw', 2305))),
    ('state', 'LightModelAmbient', 'float4', False, 4, ()),
    ('state', 'Ambient', 'float4', False, 4, ()),
    ('state', 'LightingEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'LightEnable', 'bool', True, 8, (('true', 1), ('false', 0))),
    ('state', 'LightAmbient', 'float4', True, 8, ()),
    ('state', 'LightConstantAttenuation', 'float', True, 8, ()),
    ('state', 'LightAttenuation0', 'float', True, 8, ()),
    ('state', 'LightDiffuse', 'float4', True, 8, ()),
    ('state', 'LightLinearAttenuation', 'float', True, 8, ()),
    ('state', 'LightAttenuation1', 'float', True, 8, ()),
    ('state', 'LightPosition', 'float4', True, 8, ()),
    ('state', 'LightQuadraticAttenuation', 'float', True, 8, ()),
    ('state', 'LightAttenuation2', 'float', True, 8, ()),
    ('state', 'LightSpecular', 'float4', True, 8, ()),
    ('state', 'LightSpotCutoff', 'float', True, 8, ()),
    ('state', 'LightFalloff', 'float', True, 8, ()),
    ('state', 'LightSpotDirection', 'float4', True, 8, ()),
    ('state', 'LightDirection', 'float4', True, 8, ()),
    ('state', 'LightSpotExponent', 'float', True, 8, ()),
    ('state', 'LightPhi', 'float', True, 8, ()),
    ('state', 'LightRange', 'float', True, 8, ()),
    ('state', 'LightTheta', 'float', True, 8, ()),
    ('state', 'LightType', 'int', True, 8, ()),
    ('state', 'LocalViewer', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'MultiSampleAntialias', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'MultiSampleMask', 'int', False, 1, ()),
    ('state', 'PatchSegments', 'float', False, 1, ()),
    ('state', 'PointScale_A', 'float', False, 1, ()),
    ('state', 'PointScale_B', 'float', False, 1, ()),
    ('state', 'PointScale_C', 'float', False, 1, ()),
    ('state', 'PointScaleEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'RangeFogEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'SpecularEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'TweenFactor', 'float', False, 1, ()),
    ('state', 'VertexBlend', 'int', False, 1, ()),
    ('state', 'AmbientMaterialSource', 'int', False, 1, ()),
    ('state', 'DiffuseMaterialSource', 'int', False, 1, ()),
    ('state', 'EmissiveMaterialSource', 'int', False, 1, ()),
    ('state', 'SpecularMaterialSource', 'int', False, 1, ()),
    ('state', 'Clipping', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'LightModelColorControl', 'int', False, 1, (
        ('singlecolor', 33273), ('separatespecular', 33274),
    )),
    ('state', 'LineStipple', 'int2', False, 2, ()),
    ('state', 'LineWidth', 'float', False, 1, ()),
    ('state', 'LogicOp', 'int', False, 1, (
        ('clear', 5376), ('and', 5377), ('andreverse', 5378), ('copy', 5379),
        ('andinverted', 5380), ('noop', 5381), ('xor', 5382), ('or', 5383), ('nor', 5384),
        ('equiv', 5385), ('invert', 5386), ('orreverse', 5387), ('copyinverted', 5388),
        ('nand', 5390), ('set', 5391), ('lowerleft', 36001), ('upperleft', 36002), ('zero', 0),
        ('s', 8192), ('r', 8194),
    )),
    ('state', 'MaterialAmbient', 'float4', False, 4, ()),
    ('state', 'MaterialDiffuse', 'float4', False, 4, ()),
    ('state', 'MaterialEmission', 'float4', False, 4, ()),
    ('state', 'MaterialEmissive', 'float4', False, 4, ()),
    ('state', 'MaterialShininess', 'float', False, 1, ()),
    ('state', 'MaterialPower', 'float', False, 1, ()),
    ('state', 'MaterialSpecular', 'float4', False, 4, ()),
    ('state', 'ModelViewMatrix', 'float4x4', False, None, ()),
    ('state', 'ModelViewTransform', 'float4x4', False, None, ()),
    ('state', 'ViewTransform', 'float4x4', False, None, ()),
    ('state', 'WorldTransform', 'float4x4', False, None, ()),
    ('state', 'PointDistanceAttenuation', 'float3', False, 3, ()),
    ('state', 'PointFadeThresholdSize', 'float', False, 1, ()),
    ('state', 'PointSize', 'float', False, 1, ()),
    ('state', 'PointSizeMin', 'float', False, 1, ()),
    ('state', 'PointSizeMax', 'float', False, 1, ()),
    ('state', 'PointSpriteCoordOrigin', 'int', False, 1, ()),
    ('state', 'PointSpriteCoordReplace', 'bool', True, 4, ()),
    ('state', 'PointSpriteRMode', 'int', False, 1, ()),
    ('state', 'PolygonMode', 'int2', False, 2, (
        ('front', 1028), ('back', 1029), ('frontandback', 1032), ('point', 6912), ('line', 6913),
        ('fill', 6914), ('solid', 6914), ('wireframe', 6913),
    )),
    ('state', 'FillMode', 'int2', False, 2, (
        ('solid', 6914), ('wireframe', 6913), ('point', 6912),
    )),
    ('state', 'LastPixel', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'PolygonOffset', 'float2', False, 2, ()),
    ('state', 'ProjectionMatrix', 'float4x4', False, None, ()),
    ('state', 'ProjectionTransform', 'float4x4', False, None, ()),
    ('state', 'Scissor', 'int4', False, 4, ()),
    ('state', 'ShadeModel', 'int', False, 1, (('flat', 7424), ('smooth', 7425))),
    ('state', 'ShadeMode', 'int', False, 1, (
        ('flat', 7424), ('smooth', 7425), ('gouraud', 7425), ('phong', 7425),
    )),
    ('state', 'SlopScaleDepthBias', 'float', False, 1, ()),
    ('state', 'SrcBlend', 'int', False, 1, ()),
    ('state', 'StencilFunc', 'int3', False, 3, (
        ('never', 512), ('less', 513), ('lequal', 515), ('lessequal', 515), ('equal', 514),
        ('greater', 516), ('notequal', 517), ('gequal', 518), ('greaterequal', 518),
        ('always', 519),
    )),
    ('state', 'StencilMask', 'int', False, 1, ()),
    ('state', 'StencilPass', 'int', False, 1, ()),
    ('state', 'StencilRef', 'int', False, 1, ()),
    ('state', 'StencilWriteMask', 'int', False, 1, ()),
    ('state', 'StencilZFail', 'int', False, 1, ()),
    ('state', 'TextureFactor', 'int', False, 1, ()),
    ('state', 'StencilOp', 'int3', False, 3, (
        ('keep', 7680), ('zero', 0), ('replace', 7681), ('incr', 7682), ('decr', 7683),
        ('invert', 5386), ('incrwrap', 34055), ('decrwrap', 34056), ('incrsat', 7682),
        ('decrsat', 7683),
    )),
    ('state', 'StencilFuncSeparate', 'int4', False, 4, (
        ('never', 512), ('less', 513), ('lequal', 515), ('equal', 514), ('greater', 516),
        ('notequal', 517), ('gequal', 518), ('always', 519), ('lessequal', 515),
        ('greaterequal', 518), ('front', 1028), ('back', 1029), ('frontandback', 1032),
    )),
    ('state', 'StencilMaskSeparate', 'int2', False, 2, (
        ('front', 1028), ('back', 1029), ('frontandback', 1032),
    )),
    ('state', 'StencilOpSeparate', 'int4', False, 4, (
        ('front', 1028), ('back', 1029), ('frontandback', 1032), ('keep', 7680), ('zero', 0),
        ('replace', 7681), ('incr', 7682), ('decr', 7683), ('invert', 5386), ('incrwrap', 34055),
        ('decrwrap', 34056), ('incrsat', 7682), ('decrsat', 7683),
    )),
    ('state', 'TexGenSMode', 'int', True, 4, (
        ('objectlinear', 9217), ('eyelinear', 9216), ('spheremap', 9218), ('reflectionmap', 34066),
        ('normalmap', 34065),
    )),
    ('state', 'TexGenSObjectPlane', 'float4', True, 4, ()),
    ('state', 'TexGenSEyePlane', 'float4', True, 4, ()),
    ('state', 'TexGenTMode', 'int', True, 4, (
        ('objectlinear', 9217), ('eyelinear', 9216), ('spheremap', 9218), ('reflectionmap', 34066),
        ('normalmap', 34065),
    )),
    ('state', 'TexGenTObjectPlane', 'float4', True, 4, ()),
    ('state', 'TexGenTEyePlane', 'float4', True, 4, ()),
    ('state', 'TexGenRMode', 'int', True, 4, (
        ('objectlinear', 9217), ('eyelinear', 9216), ('spheremap', 9218), ('reflectionmap', 34066),
        ('normalmap', 34065),
    )),
    ('state', 'TexGenRObjectPlane', 'float4', True, 4, ()),
    ('state', 'TexGenREyePlane', 'float4', True, 4, ()),
    ('state', 'TexGenQMode', 'int', True, 4, (
        ('objectlinear', 9217), ('eyelinear', 9216), ('spheremap', 9218), ('reflectionmap', 34066),
        ('normalmap', 34065),
    )),
    ('state', 'TexGenQObjectPlane', 'float4', True, 4, ()),
    ('state', 'TexGenQEyePlane', 'float4', True, 4, ()),
    ('state', 'TextureEnvColor', 'float4', True, 4, ()),
    ('state', 'TextureEnvMode', 'int', True, 4, (
        ('modulate', 8448), ('decal', 8449), ('blend', 3042), ('replace', 7681), ('add', 260),
    )),
    ('state', 'Texture1D', 'sampler1D', True, None, ()),
    ('state', 'Texture2D', 'sampler2D', True, None, ()),
    ('state', 'Texture3D', 'sampler3D', True, None, ()),
    ('state', 'TextureRectangle', 'samplerRECT', True, None, ()),
    ('state', 'TextureCubeMap', 'samplerCUBE', True, None, ()),
    ('state', 'Texture1DEnable', 'bool', True, 16, (('true', 1), ('false', 0))),
    ('state', 'Texture2DEnable', 'bool', True, 16, (('true', 1), ('false', 0))),
    ('state', 'Texture3DEnable', 'bool', True, 16, (('true', 1), ('false', 0))),
    ('state', 'TextureRectangleEnable', 'bool', True, 16, (('true', 1), ('false', 0))),
    ('state', 'TextureCubeMapEnable', 'bool', True, 16, (('true', 1), ('false', 0))),
    ('state', 'TextureTransform', 'float4x4', False, None, ()),
    ('state', 'TextureMatrix', 'float4x4', False, None, ()),
    ('state', 'VertexEnvParameter', 'float4', True, None, ()),
    ('state', 'VertexLocalParameter', 'float4', True, None, ()),
    ('state', 'AlphaTestEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'AutoNormalEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'BlendEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'ColorLogicOpEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'CullFaceEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'DepthBoundsEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'DepthClampEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'DepthTestEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'ZEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'DitherEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'FogEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'LightModelLocalViewerEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'LightModelTwoSideEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'LineSmoothEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'LineStippleEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'LogicOpEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'MultisampleEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'NormalizeEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'PointSmoothEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'PointSpriteEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'PolygonOffsetFillEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'PolygonOffsetLineEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'PolygonOffsetPointEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'PolygonSmoothEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'PolygonStippleEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'RescaleNormalEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'SampleAlphaToCoverageEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'SampleAlphaToOneEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'SampleCoverageEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'ScissorTestEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'StencilTestEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'StencilEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'StencilTestTwoSideEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'StencilFail', 'int', False, 1, ()),
    ('state', 'TexGenSEnable', 'bool', True, 4, (('true', 1), ('false', 0))),
    ('state', 'TexGenTEnable', 'bool', True, 4, (('true', 1), ('false', 0))),
    ('state', 'TexGenREnable', 'bool', True, 4, (('true', 1), ('false', 0))),
    ('state', 'TexGenQEnable', 'bool', True, 4, (('true', 1), ('false', 0))),
    ('state', 'Wrap0', 'int', False, 1, ()),
    ('state', 'Wrap1', 'int', False, 1, ()),
    ('state', 'Wrap2', 'int', False, 1, ()),
    ('state', 'Wrap3', 'int', False, 1, ()),
    ('state', 'Wrap4', 'int', False, 1, ()),
    ('state', 'Wrap5', 'int', False, 1, ()),
    ('state', 'Wrap6', 'int', False, 1, ()),
    ('state', 'Wrap7', 'int', False, 1, ()),
    ('state', 'Wrap8', 'int', False, 1, ()),
    ('state', 'Wrap9', 'int', False, 1, ()),
    ('state', 'Wrap10', 'int', False, 1, ()),
    ('state', 'Wrap11', 'int', False, 1, ()),
    ('state', 'Wrap12', 'int', False, 1, ()),
    ('state', 'Wrap13', 'int', False, 1, ()),
    ('state', 'Wrap14', 'int', False, 1, ()),
    ('state', 'Wrap15', 'int', False, 1, ()),
    ('state', 'AlphaOp', 'int', False, 8, ()),
    ('state', 'AlphaArg0', 'int', False, 8, ()),
    ('state', 'AlphaArg1', 'int', False, 8, ()),
    ('state', 'AlphaArg2', 'int', False, 8, ()),
    ('state', 'ColorArg0', 'int', False, 8, ()),
    ('state', 'ColorArg1', 'int', False, 8, ()),
    ('state', 'ColorArg2', 'int', False, 8, ()),
    ('state', 'ColorOp', 'int', False, 8, ()),
    ('state', 'BumpEnvLScale', 'float', False, 8, ()),
    ('state', 'BumpEnvLOffset', 'float', False, 8, ()),
    ('state', 'BumpEnvMat00', 'float', False, 8, ()),
    ('state', 'BumpEnvMat01', 'float', False, 8, ()),
    ('state', 'BumpEnvMat10', 'float', False, 8, ()),
    ('state', 'BumpEnvMat11', 'float', False, 8, ()),
    ('state', 'ResultArg', 'int', False, 8, ()),
    ('state', 'TexCoordIndex', 'int', False, 8, ()),
    ('state', 'TextureTransformFlags', 'int', False, 8, ()),
    ('state', 'VertexProgramPointSizeEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'VertexProgramTwoSideEnable', 'bool', False, 1, (('true', 1), ('false', 0))),
    ('state', 'TessellationControlProgram', 'program', False, None, (('null', 0),)),
    ('state', 'TessellationEvaluationProgram', 'program', False, None, (('null', 0),)),
    ('state', 'GeometryProgram', 'program', False, None, (('null', 0),)),
    ('state', 'VertexProgram', 'program', False, None, (('null', 0),)),
    ('state', 'FragmentProgram', 'program', False, None, (('null', 0),)),
    ('state', 'TessellationControlShader', 'program', False, None, (('null', 0),)),
    ('state', 'TessellationEvaluationShader', 'program', False, None, (('null', 0),)),
    ('state', 'GeometryShader', 'program', False, None, (('null', 0),)),
    ('state', 'VertexShader', 'program', False, None, (('null', 0),)),
    ('state', 'PixelShader', 'program', False, None, (('null', 0),)),
    ('sampler', 'Texture', 'texture', False, None, ()),
    ('sampler', 'AddressU', 'int', False, None, (
        ('repeat', 10497), ('wrap', 10497), ('clamp', 10496), ('clamptoedge', 33071),
        ('clamptoborder', 33069), ('border', 33069), ('mirroredrepeat', 33648), ('mirror', 33648),
        ('mirrorclamp', 34626), ('mirrorclamptoedge', 34627), ('mirrorclamptoborder', 35090),
        ('mirroronce', 34626),
    )),
    ('sampler', 'AddressV', 'int', False, None, (
        ('repeat', 10497), ('wrap', 10497), ('clamp', 10496), ('clamptoedge', 33071),
        ('clamptoborder', 33069), ('border', 33069), ('mirroredrepeat', 33648), ('mirror', 33648),
        ('mirrorclamp', 34626), ('mirrorclamptoedge', 34627), ('mirrorclamptoborder', 35090),
        ('mirroronce', 34626),
    )),
    ('sampler', 'AddressW', 'int', False, None, (
        ('repeat', 10497), ('wrap', 10497), ('clamp', 10496), ('clamptoedge', 33071),
        ('clamptoborder', 33069), ('border', 33069), ('mirroredrepeat', 33648), ('mirror', 33648),
        ('mirrorclamp', 34626), ('mirrorclamptoedge', 34627), ('mirrorclamptoborder', 35090),
        ('mirroronce', 34626),
    )),
    ('sampler', 'WrapS', 'int', False, None, (
        ('repeat', 10497), ('wrap', 10497), ('clamp', 10496), ('clamptoedge', 33071),
        ('clamptoborder', 33069), ('border', 33069), ('mirroredrepeat', 33648), ('mirror', 33648),
        ('mirrorclamp', 34626), ('mirrorclamptoedge', 34627), ('mirrorclamptoborder', 35090),
        ('mirroronce', 34626),
    )),
    ('sampler', 'WrapT', 'int', False, None, (
        ('repeat', 10497), ('wrap', 10497), ('clamp', 10496), ('clamptoedge', 33071),
        ('clamptoborder', 33069), ('border', 33069), ('mirroredrepeat', 33648), ('mirror', 33648),
        ('mirrorclamp', 34626), ('mirrorclamptoedge', 34627), ('mirrorclamptoborder', 35090),
        ('mirroronce', 34626),
    )),
    ('sampler', 'WrapR', 'int', False, None, (
        ('repeat', 10497), ('wrap', 10497), ('clamp', 10496), ('clamptoedge', 33071),
        ('clamptoborder', 33069), ('border', 33069), ('mirroredrepeat', 33648), ('mirror', 33648),
        ('mirrorclamp', 34626), ('mirrorclamptoedge', 34627), ('mirrorclamptoborder', 35090),
        ('mirroronce', 34626),
    )),
    ('sampler', 'MipFilter', 'int', False, None, (
        ('none', 0), ('point', 0), ('linear', 0), ('anisotropic', 0), ('pyramidalquad', 0),
        ('gaussianquad', 0),
    )),
    ('sampler', 'MipMapLodBias', 'float', False, None, ()),
    ('sampler', 'LODBias', 'float', False, None, ()),
    ('sampler', 'SRGBTexture', 'float', False, None, ()),
    ('sampler', 'MinFilter', 'int', False, None, (
        ('point', 9728), ('nearest', 9728), ('linear', 9729), ('linearmipmapnearest', 9985),
        ('nearestmipmapnearest', 9984), ('nearestmipmaplinear', 9986),
        ('linearmipmaplinear', 9987),
    )),
    ('sampler', 'MagFilter', 'int', False, None, (
        ('point', 9728), ('nearest', 9728), ('linear', 9729),
    )),
    ('sampler', 'BorderColor', 'float4', False, None, ()),
    ('sampler', 'MinMipLevel', 'float', False, None, ()),
    ('sampler', 'MaxMipLevel', 'float', False, None, ()),
    ('sampler', 'MaxAnisotropy', 'float', False, None, ()),
    ('sampler', 'DepthMode', 'int', False, None, (
        ('alpha', 6406), ('intensity', 32841), ('luminance', 6409),
    )),
    ('sampler', 'CompareMode', 'int', False, None, (('none', 0), ('comparertotexture', 34894))),
    ('sampler', 'CompareFunc', 'int', False, None, (
        ('never', 512), ('less', 513), ('lequal', 515), ('equal', 514), ('greater', 516),
        ('notequal', 517), ('gequal', 518), ('always', 519),
    )),
    ('sampler', 'GenerateMipmap', 'bool', False, None, (('true', 1), ('false', 0))),
)
# fmt: on


@dataclass(frozen=True)
class StateInfo:
    kind: str  # "state" (a pass state) or "sampler"
    name: str  # as the runtime registers it
    type: str  # "bool", "int2", "float4", "program", "texture", "sampler2D"
    is_array: bool
    index_limit: int | None
    enumerants: dict[str, int]  # lower-case name -> value

    @property
    def components(self) -> int:
        """How many numbers the state takes (a float4x4 16, a program or texture 1)."""
        t = self.type
        digits = [int(c) for c in t if c.isdigit()]
        if "x" in t and len(digits) == 2:
            return digits[0] * digits[1]
        return digits[0] if digits and t[0] in "bfi" else 1


def _index(kind: str) -> dict[str, StateInfo]:
    return {
        name.lower(): StateInfo(k, name, type_, arr, limit, {e.lower(): v for e, v in ens})
        for k, name, type_, arr, limit, ens in ROWS
        if k == kind
    }


#: pass states and sampler states by lower-case name (CgFX state names are case-insensitive)
PASS_STATES: dict[str, StateInfo] = _index("state")
SAMPLER_STATES: dict[str, StateInfo] = _index("sampler")

#: the stage each program state compiles for
PROGRAM_STATES: dict[str, str] = {
    "vertexprogram": "vertex",
    "vertexshader": "vertex",
    "fragmentprogram": "fragment",
    "pixelshader": "fragment",
    "geometryprogram": "geometry",
    "geometryshader": "geometry",
    "tessellationcontrolprogram": "tess_control",
    "tessellationcontrolshader": "tess_control",
    "tessellationevaluationprogram": "tess_eval",
    "tessellationevaluationshader": "tess_eval",
}
