"""GLSL dialects the backend writes: a ``Target`` says everything that differs between them.

The writer asks its target, never a version number: the ``#version`` line and the statements
after it (precision), how inputs and outputs are declared (``in``/``out`` with or without
``layout(location)``, or ``attribute``/``varying`` and ``gl_FragColor``/``gl_FragData``), where
uniforms live (plain ``uniform``s, or one block with a set and binding), the sampler kinds it has
and how texture lookups are spelled, which intrinsics the Cg table spells differently for it
(``spellings``: the table's entry is replaced, not its output text), which GLSL functions it
lacks (a call that needs one is an E2901 error at the call), and its reserved words.

Four targets ship (``cgpy compile --target NAME``):

``glsl``         GLSL 330 core, for moderngl; the default (its output is the reference).
``glsl-es``      GLSL ES 3.00 (WebGL2): precision statements, no uniform initialisers, no
                 locations on varyings, no 1D textures, no ``gl_ClipDistance``.
``glsl-compat``  GLSL 1.20: ``attribute``/``varying``, ``gl_FragColor``/``gl_FragData``,
                 ``texture2D``/``shadow2D``-style lookups, what RetroArch's GL (and, with a
                 ``#version 100`` line, GLES 2) drivers load; functions 1.20 lacks (``trunc``,
                 ``sinh``, ``isnan``) are emulated where a formula exists and rejected otherwise.
``glsl-vulkan``  Vulkan GLSL 450 (``glslangValidator -V``): a location on every input and
                 output, non-opaque uniforms in one ``std140`` block at set 0, binding 0, each
                 sampler a combined image sampler at set 0, binding 1, 2, ...

Two more are ``cgpy convert``'s (``RETROARCH_TARGETS``), for RetroArch's drivers: their
``names`` (``hostnames.HostNames``, RetroArch's in ``libretro``) put each uniform and vertex
input where the host binds it, under the host's name:

``glsl-retroarch``  GLSL 1.30 that is also GLSL ES 3.00 (RetroArch's GLES driver rewrites the
                    version line), MVPMatrix, InputSize, FrameCount, Texture, VertexCoord...
``slang``           Vulkan GLSL 450 with the slang semantics (MVP, SourceSize, Source, ...) in
                    one UBO and one push-constant block (``hostblocks``).

A new target is a ``Target(...)`` (usually ``dataclasses.replace`` of one of these) added to
``TARGETS``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from cgpy.backends.glsl.hostnames import HostNames
from cgpy.backends.glsl.libretro import RetroArchNames
from cgpy.backends.glsl.names import RESERVED
from cgpy.core import dataclass as dc
from cgpy.core.dataclass import dataclass, field
from cgpy.ir.nodes import Stage
from cgpy.ir.types import SamplerKind
from cgpy.stdlib import glsl_spelling as G
from cgpy.stdlib.patterns import Overload

#: every sampler kind the IR has
ALL_SAMPLERS = frozenset(SamplerKind)


@dataclass(frozen=True)
class Target:
    """One GLSL dialect (see the module docstring)."""

    name: str
    #: what the target is, for messages (``GLSL ES 3.00``)
    title: str
    #: the first line of every shader
    version: str
    #: lines after the version line (precision statements, extensions)
    preamble: tuple[str, ...] = ()
    #: ``attribute``/``varying`` and ``gl_FragColor``/``gl_FragData`` instead of ``in``/``out``
    legacy_io: bool = False
    #: ``layout(location = n)`` on vertex inputs / on varyings / on fragment outputs
    attribute_locations: bool = True
    varying_locations: bool = False
    output_locations: bool = True
    #: whether a uniform may have an initialiser (its Cg default)
    uniform_initializers: bool = True
    #: non-opaque uniforms go into one block of this name (set 0, binding 0); None: plain
    uniform_block: str | None = None
    #: samplers get ``layout(set = 0, binding = n)``, n from 1 (or 0 without a uniform block)
    sampler_bindings: bool = False
    #: whether ``gl_ClipDistance`` exists (Cg's CLPn outputs)
    clip_distance: bool = True
    #: ``%``, ``~``, ``&``, ``|``, ``^``, ``<<``, ``>>`` on integers (GLSL 1.30 and later)
    integer_ops: bool = True
    #: ``mix(x, y, bvecN)`` selects per component (GLSL 1.30 and later)
    bool_mix: bool = True
    #: sampler kinds the target has
    samplers: frozenset[SamplerKind] = ALL_SAMPLERS
    #: how texture lookups are spelled
    textures: G.TextureCalls = G.MODERN_TEXTURES
    #: Cg intrinsic name → the spelling used instead of the table's
    spellings: Mapping[str, G.Spelling] = field(default_factory=dict)
    #: GLSL functions the target lacks in every stage, and in one stage only
    missing: frozenset[str] = frozenset()
    missing_in: Mapping[Stage, frozenset[str]] = field(default_factory=dict)
    #: GLSL function → the ``#extension`` a stage needs for it (enabled where it is called)
    extensions: Mapping[Stage, Mapping[str, str]] = field(default_factory=dict)
    #: identifiers a Cg name may not keep (``names.Namer`` renames them ``cg_<name>``)
    reserved: frozenset[str] = RESERVED
    #: stages past vertex and fragment the dialect has (geometry: GLSL 1.50 and later;
    #: tessellation: 4.00 and later), with the version line each needs where it differs
    stages: frozenset[Stage] = frozenset({Stage.VERTEX, Stage.FRAGMENT})
    stage_versions: Mapping[Stage, str] = field(default_factory=dict)
    #: a vertex program written for a geometry program to read (``feeding_geometry``): its
    #: varyings are named ``cg_gs_<SEMANTIC>``, the geometry program's inputs
    feeds_geometry: bool = False
    #: a vertex program whose clip-space y is turned over after it (``window_flipped``), as
    #: Mesa draws into a window, whose rows are stored top first: main ends with
    #: ``gl_Position.y = -gl_Position.y``
    flip_y: bool = False
    #: the names a host binds uniforms and attributes by (``hostnames``); None: the contract's
    names: HostNames | None = field(default=None, compare=False)
    #: where host-named uniforms live: plain ``uniform``s, or (slang) a ``UBO`` and a ``Push``
    #: constant block and samplers at bindings, which a file of two stages declares once
    host_blocks: bool = False

    def version_for(self, stage: Stage) -> str:
        return self.stage_versions.get(stage, self.version)

    def lacks(self, function: str, stage: Stage) -> bool:
        """Whether GLSL function ``function`` does not exist in ``stage`` of this target."""
        return function in self.missing or function in self.missing_in.get(stage, frozenset())

    def extension(self, function: str, stage: Stage) -> str | None:
        """The extension calling ``function`` in ``stage`` needs, or None."""
        return self.extensions.get(stage, {}).get(function)

    def spelling(self, intrinsic: str) -> G.Spelling | None:
        """The target's own spelling of a Cg intrinsic, or None for the table's."""
        return self.spellings.get(intrinsic)


#: where each varying lives where a target gives varyings locations (both stages agree)
VARYING_LOCATIONS: dict[str, int] = {
    **{f"TEXCOORD{i}": i for i in range(8)},
    "COLOR0": 8,
    "COLOR1": 9,
    "BCOL0": 10,
    "BCOL1": 11,
    "FOGCOORD": 12,
    # gp5's generic attributes between the vertex, tessellation and geometry stages
    **{f"ATTR{i}": 13 + i for i in range(16)},
}


def varying_location(binding: str) -> int | None:
    return VARYING_LOCATIONS.get(binding)


# ----------------------------------------------------------------------------- GLSL 330 core

_ALL_STAGES = frozenset(Stage)
#: tessellation shaders need GLSL 4.00 (a core 3.3 context has none)
_TESS_400 = {Stage.TESS_CONTROL: "#version 400 core", Stage.TESS_EVAL: "#version 400 core"}

GLSL = Target(
    "glsl", "GLSL 330 core", "#version 330 core", stages=_ALL_STAGES, stage_versions=_TESS_400
)

# ----------------------------------------------------------------------------- GLSL ES 3.00

#: ES 3.00 has no default precision for floats in fragment shaders, nor for these samplers
_ES_PRECISION = (
    "precision highp float;",
    "precision highp int;",
    "precision highp sampler3D;",
    "precision highp sampler2DShadow;",
    "precision highp samplerCubeShadow;",
    "precision highp sampler2DArray;",
)

_ES_RESERVED = frozenset({"packed", "superp", "input", "output", "samplerExternalOES"})

GLSL_ES = Target(
    "glsl-es",
    "GLSL ES 3.00",
    "#version 300 es",
    preamble=_ES_PRECISION,
    varying_locations=False,
    uniform_initializers=False,
    clip_distance=False,
    samplers=ALL_SAMPLERS - {SamplerKind.S1D, SamplerKind.ARRAY1D, SamplerKind.BUF},
    reserved=RESERVED | _ES_RESERVED,
)

# ----------------------------------------------------------------------------- GLSL 1.20

_LEGACY_DIM = {
    SamplerKind.S1D: "1D",
    SamplerKind.S2D: "2D",
    SamplerKind.RECT: "2D",
    SamplerKind.S3D: "3D",
    SamplerKind.CUBE: "Cube",
}


class LegacyTextureCalls(G.TextureCalls):
    """GLSL 1.20's lookups: ``texture2D``, ``texture2DProj``, ``texture2DLod``, ``shadow2D``
    (a vec4).  Functions 1.20 lacks keep their 1.30 names, which the target lists as missing."""

    _NAMES = {"texture": "", "textureProj": "Proj", "textureLod": "Lod"}

    def call(self, fn: str, kind: SamplerKind, shadow: bool, args: str) -> str:
        suffix = self._NAMES.get(fn)
        dim = _LEGACY_DIM.get(kind)
        if suffix is None or dim is None or (shadow and kind is SamplerKind.CUBE):
            return f"{fn}({args})"
        base = "shadow" if shadow else "texture"
        return f"{base}{dim}{suffix}({args})"

    def shadow_value(self, call: str) -> str:
        return f"{call}.r"


_LEGACY_TEXTURES = LegacyTextureCalls()


def _texture_spellings(calls: G.TextureCalls) -> dict[str, G.Spelling]:
    out: dict[str, G.Spelling] = {}
    for kind, variants in {
        "1D": ("plain", "proj", "lod", "bias", "cmplod", "cmpbias", "fetch", "size"),
        "2D": ("plain", "proj", "lod", "bias", "cmplod", "cmpbias", "fetch", "size"),
        "3D": ("plain", "proj", "lod", "bias", "fetch", "size"),
        "CUBE": ("plain", "proj", "lod", "bias", "size"),
        "RECT": ("plain", "proj", "lod", "bias", "fetch", "size"),
    }.items():
        for variant in variants:
            name = f"tex{kind}" + ("" if variant == "plain" else variant)
            out[name] = G.Expr(name, G.texture_template(variant, calls), G.texel_offset)
    return out


def _by_shape(scalar: str, vector: str) -> Callable[[Overload], str]:
    """An expression for scalars and another for vectors (``{n}``: the GLSL vector type)."""

    def template(ov: Overload) -> str:
        t = ov.params[0]
        if G.size_of(t) == 1:
            return scalar
        return vector.replace("{n}", G.glsl_type(t)).replace("{b}", f"bvec{G.size_of(t)}")

    return template


_LEGACY_SPELLINGS: dict[str, G.Spelling] = {
    **_texture_spellings(_LEGACY_TEXTURES),
    # the table's vector form selects with mix(x, y, bvec), which GLSL 1.20 lacks
    "fmod": G.Func("fmod", G.fmod_lines, componentwise=True),
    # toward zero, from floor; sinh/cosh/tanh from exp (GLSL 1.30 has them)
    "trunc": G.Expr("trunc", "(sign({0}) * floor(abs({0})))"),
    "ldexp": G.Expr("ldexp", "({0} * exp2(sign({1}) * floor(abs({1}))))"),
    "modf": G.Func("modf", lambda ov: ["a1 = sign(a0) * floor(abs(a0));", "return a0 - a1;"]),
    "sinh": G.Expr("sinh", "((exp({0}) - exp(-({0}))) * 0.5)"),
    "cosh": G.Expr("cosh", "((exp({0}) + exp(-({0}))) * 0.5)"),
    "tanh": G.Expr("tanh", "(1.0 - 2.0 / (exp(2.0 * {0}) + 1.0))"),
    "isnan": G.Expr("isnan", _by_shape("({0} != {0})", "notEqual({0}, {0})")),
    "isinf": G.Expr(
        "isinf",
        _by_shape(
            f"(abs({{0}}) > {G.FLOAT_MAX})",
            f"greaterThan(abs({{0}}), {{n}}({G.FLOAT_MAX}))",
        ),
    ),
}

#: GLSL 1.30+ functions (and the 1.30 names of lookups) that GLSL 1.20 does not have
_MISSING_120 = frozenset(
    """
    trunc round roundEven isnan isinf sinh cosh tanh asinh acosh atanh modf fma frexp ldexp
    floatBitsToInt floatBitsToUint intBitsToFloat uintBitsToFloat inverse determinant
    texture textureProj textureLod textureSize texelFetch texelFetchOffset textureOffset
    textureProjOffset textureLodOffset textureGrad textureGradOffset textureProjLod
    textureProjGrad packHalf2x16 unpackHalf2x16
    """.split()
)

#: GLSL 1.20 has explicit-level lookups in vertex shaders only (glslang wants
#: GL_ARB_shader_texture_lod enabled for them there; drivers take the line either way)
_VERTEX_ONLY_120 = frozenset(
    f"{base}{dim}Lod" for base in ("texture", "shadow") for dim in ("1D", "2D", "3D", "Cube")
) | frozenset({"texture1DProjLod", "texture2DProjLod", "texture3DProjLod"})

GLSL_COMPAT = Target(
    "glsl-compat",
    "GLSL 1.20",
    "#version 120",
    legacy_io=True,
    attribute_locations=False,
    output_locations=False,
    clip_distance=False,
    samplers=ALL_SAMPLERS - {SamplerKind.ARRAY1D, SamplerKind.ARRAY2D, SamplerKind.BUF},
    textures=_LEGACY_TEXTURES,
    spellings=_LEGACY_SPELLINGS,
    missing=_MISSING_120,
    missing_in={Stage.FRAGMENT: _VERTEX_ONLY_120},
    extensions={Stage.VERTEX: dict.fromkeys(_VERTEX_ONLY_120, "GL_ARB_shader_texture_lod")},
    integer_ops=False,
    bool_mix=False,
    reserved=RESERVED | frozenset({"packed"}),
)

# ----------------------------------------------------------------------------- Vulkan GLSL

_VULKAN_RESERVED = frozenset(
    """
    sampler samplerShadow subpassInput isubpassInput usubpassInput subpassInputMS
    isubpassInputMS usubpassInputMS texture1D texture2D texture3D textureCube texture2DRect
    texture1DArray texture2DArray textureBuffer texture2DMS texture2DMSArray textureCubeArray
    itexture1D itexture2D itexture3D itextureCube utexture1D utexture2D utexture3D
    utextureCube subpassLoad gl_VertexIndex gl_InstanceIndex
    """.split()
)

GLSL_VULKAN = Target(
    "glsl-vulkan",
    "Vulkan GLSL 450",
    "#version 450",
    varying_locations=True,
    uniform_initializers=False,
    uniform_block="cg_Uniforms",
    sampler_bindings=True,
    reserved=RESERVED | _VULKAN_RESERVED,
    stages=_ALL_STAGES,
)

TARGETS: dict[str, Target] = {t.name: t for t in (GLSL, GLSL_ES, GLSL_COMPAT, GLSL_VULKAN)}

# ----------------------------------------------------------------------------- RetroArch

#: GLSL 3.30+ (and 1.40/1.50) functions that GLSL 1.30 lacks
_MISSING_130 = frozenset(
    """
    floatBitsToInt floatBitsToUint intBitsToFloat uintBitsToFloat inverse determinant fma
    frexp ldexp packHalf2x16 unpackHalf2x16 textureGather textureGatherOffset
    textureQueryLod textureQueryLevels
    """.split()
)

#: RetroArch's GL driver keeps a shader's ``#version 130``; its GLES driver rewrites it to
#: ``#version 300 es`` (shader_glsl.c, gl_glsl_compile_shader), where the precision
#: statements under GL_ES apply.  GLSL 1.30 has no layout qualifiers and ES no uniform
#: initialisers, 1D textures or gl_ClipDistance, so the text is both.
GLSL_RETROARCH = Target(
    "glsl-retroarch",
    "RetroArch GLSL (1.30, ES 3.00)",
    "#version 130",
    preamble=("#ifdef GL_ES", *_ES_PRECISION, "#endif"),
    attribute_locations=False,
    output_locations=False,
    uniform_initializers=False,
    clip_distance=False,
    samplers=ALL_SAMPLERS - {SamplerKind.S1D, SamplerKind.ARRAY1D},
    spellings={"ldexp": _LEGACY_SPELLINGS["ldexp"]},
    missing=_MISSING_130,
    reserved=RESERVED | _ES_RESERVED,
    names=RetroArchNames("glsl"),
)

#: RetroArch's slang drivers (Vulkan, D3D, Metal, GL core) compile ``#version 450`` to SPIR-V;
#: uniforms are members of one UBO (set 0, binding 0) and one push-constant block, textures
#: combined image samplers at set 0, bindings from 1
SLANG = dc.replace(
    GLSL_VULKAN,
    name="slang",
    title="RetroArch slang (Vulkan GLSL 450)",
    names=RetroArchNames("slang"),
    host_blocks=True,
)

#: the targets of ``cgpy convert`` (not of ``cgpy compile``: they only make sense with the
#: names of RetroArch's drivers, a pass at a time)
RETROARCH_TARGETS: dict[str, Target] = {t.name: t for t in (GLSL_RETROARCH, SLANG)}

DEFAULT = GLSL


def feeding_geometry(target: Target) -> Target:
    """``target`` for a vertex program whose outputs a geometry program reads (its varyings
    named as the geometry program's inputs; the fragment program meets the geometry
    program's outputs, which have the usual names)."""
    if target.feeds_geometry:
        return target
    from cgpy.core.dataclass import replace

    return replace(
        target, name=f"{target.name}+gs", title=f"{target.title}, before a geometry stage",
        feeds_geometry=True,
    )


def window_flipped(target: Target) -> Target:
    """``target`` for a vertex program whose picture is drawn as Mesa draws into a window
    (RetroArch's last pass): its position turned over in y after the program, so that what
    the program computes from ``POSITION`` is what it computes there."""
    if target.flip_y:
        return target
    from cgpy.core.dataclass import replace

    return replace(
        target, name=f"{target.name}+flip-y", title=f"{target.title}, y turned over",
        flip_y=True,
    )


def get_target(target: str | Target | None) -> Target:
    """A target by name (``glsl``, ``glsl-es``, ...), or the default for None."""
    if target is None:
        return DEFAULT
    if isinstance(target, Target):
        return target
    try:
        return TARGETS[target]
    except KeyError:
        raise ValueError(f"unknown GLSL target {target!r} (one of {', '.join(TARGETS)})") from None
