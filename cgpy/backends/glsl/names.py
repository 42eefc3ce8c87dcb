"""GLSL identifiers: which names GLSL reserves, and how Cg names are made safe and unique.

A Cg identifier that GLSL reserves (a keyword, a type, a built-in function or variable, a name
starting with ``gl_`` or containing ``__``) or that starts with the backend's own ``cg_`` prefix
is emitted as ``cg_<name>``.  The backend's own names (``cg_POSITION``, ``cg_ret``, helper
functions ``cg_smear_f3x3``) are ``cg_`` followed by a name that is neither reserved nor starts
with ``cg_``, so they can never equal a renamed user name.  ``Namer`` hands out names within one
scope and appends ``_<n>`` where two names would still meet.  ``RESERVED`` is GLSL 330's list;
a target (``targets.Target.reserved``) may add its own words, which its ``Namer`` avoids too.
"""

from __future__ import annotations

import re

_KEYWORDS = """
attribute const uniform varying buffer shared coherent volatile restrict readonly writeonly
atomic_uint layout centroid flat smooth noperspective patch sample invariant precise break
continue do for while switch case default if else subroutine in out inout int void bool true
false float double discard return lowp mediump highp precision struct uint
common partition active asm class union enum typedef template this resource goto inline
noinline public static extern external interface long short half fixed unsigned superp input
output filter sizeof cast namespace using main
""".split()

_TYPES = [
    *(f"{p}vec{n}" for p in ("", "b", "i", "u", "d", "h", "f") for n in (2, 3, 4)),
    *(f"{p}mat{r}" for p in ("", "d", "f", "h") for r in (2, 3, 4)),
    *(f"{p}mat{r}x{c}" for p in ("", "d", "f", "h") for r in (2, 3, 4) for c in (2, 3, 4)),
    *(
        f"{p}{s}"
        for p in ("", "i", "u")
        for s in (
            "sampler1D sampler2D sampler3D samplerCube sampler2DRect sampler1DArray "
            "sampler2DArray samplerBuffer sampler2DMS sampler2DMSArray samplerCubeArray "
            "sampler1DShadow sampler2DShadow sampler2DRectShadow sampler1DArrayShadow "
            "sampler2DArrayShadow samplerCubeShadow samplerCubeArrayShadow sampler3DRect "
            "image1D image2D image3D imageCube image2DRect image1DArray image2DArray "
            "imageBuffer image2DMS image2DMSArray imageCubeArray"
        ).split()
    ),
]

_BUILTIN_FUNCTIONS = """
radians degrees sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh pow exp log exp2
log2 sqrt inversesqrt abs sign floor trunc round roundEven ceil fract mod modf min max clamp mix
step smoothstep isnan isinf floatBitsToInt floatBitsToUint intBitsToFloat uintBitsToFloat fma
frexp ldexp packUnorm2x16 packSnorm2x16 packUnorm4x8 packSnorm4x8 unpackUnorm2x16
unpackSnorm2x16 unpackUnorm4x8 unpackSnorm4x8 packHalf2x16 unpackHalf2x16 packDouble2x32
unpackDouble2x32 length distance dot cross normalize ftransform faceforward reflect refract
matrixCompMult outerProduct transpose determinant inverse lessThan lessThanEqual greaterThan
greaterThanEqual equal notEqual any all not uaddCarry usubBorrow umulExtended imulExtended
bitfieldExtract bitfieldInsert bitfieldReverse bitCount findLSB findMSB textureSize
textureQueryLod textureQueryLevels textureSamples texture textureProj textureLod textureOffset
texelFetch texelFetchOffset textureProjOffset textureLodOffset textureProjLod
textureProjLodOffset textureGrad textureGradOffset textureProjGrad textureProjGradOffset
textureGather textureGatherOffset textureGatherOffsets texture1D texture1DProj texture1DLod
texture1DProjLod texture2D texture2DProj texture2DLod texture2DProjLod texture3D texture3DProj
texture3DLod texture3DProjLod textureCube textureCubeLod shadow1D shadow2D shadow1DProj
shadow2DProj shadow1DLod shadow2DLod shadow1DProjLod shadow2DProjLod texture2DRect
texture2DRectProj shadow2DRect shadow2DRectProj dFdx dFdy dFdxFine dFdyFine dFdxCoarse
dFdyCoarse fwidth fwidthFine fwidthCoarse interpolateAtCentroid interpolateAtSample
interpolateAtOffset noise1 noise2 noise3 noise4 EmitStreamVertex EndStreamPrimitive EmitVertex
EndPrimitive barrier memoryBarrier memoryBarrierAtomicCounter memoryBarrierBuffer
memoryBarrierShared memoryBarrierImage groupMemoryBarrier imageLoad imageStore imageAtomicAdd
imageAtomicMin imageAtomicMax imageAtomicAnd imageAtomicOr imageAtomicXor imageAtomicExchange
imageAtomicCompSwap imageSize imageSamples atomicCounterIncrement atomicCounterDecrement
atomicCounter atomicAdd atomicMin atomicMax atomicAnd atomicOr atomicXor atomicExchange
atomicCompSwap anyInvocation allInvocations allInvocationsEqual
""".split()

RESERVED: frozenset[str] = frozenset(_KEYWORDS) | frozenset(_TYPES) | frozenset(_BUILTIN_FUNCTIONS)

#: the longest identifier cgpy emits: glslang rejects names over 1024 characters ("name too
#: long"), and Namer.fresh may still append ``_<n>``
MAX_NAME = 1000

#: the prefix of every name the backend invents, and of every renamed user name
PREFIX = "cg_"

_UNDERSCORES = re.compile(r"__+")


def is_reserved(name: str, reserved: frozenset[str] = RESERVED) -> bool:
    """Whether a Cg identifier cannot be emitted unchanged (``reserved``: the target's words)."""
    return (
        name in reserved
        or name.startswith("gl_")
        or name.startswith(PREFIX)
        or "__" in name
        or not name
    )


def _squash(name: str) -> str:
    """Replace runs of underscores (GLSL reserves ``__``) by ``_u_``, ``_uu_``, ..."""
    return _UNDERSCORES.sub(lambda m: "_" + "u" * (len(m.group()) - 1) + "_", name)


def safe(name: str, reserved: frozenset[str] = RESERVED) -> str:
    """The GLSL spelling of a Cg identifier: unchanged, or ``cg_``-prefixed when reserved, or
    shortened (``cg_<head>_<hash>``) when longer than GLSL compilers take."""
    if not is_reserved(name, reserved):
        out = name
    else:
        out = _squash(PREFIX + name) if name else PREFIX + "anon"
    if len(out) > MAX_NAME:
        # a cg_ name, so no user name can be spelled the same; the hash keeps long names that
        # share their head apart (Namer.fresh makes any remaining clash unique); hashlib
        # (OpenSSL) is loaded here, the rare case, not by every compile
        import hashlib

        digest = hashlib.sha256(name.encode()).hexdigest()[:16]
        head = _squash(PREFIX + name)[: MAX_NAME - len(digest) - 1].rstrip("_")
        out = f"{head}_{digest}"
    return out


def is_internal_safe(name: str, reserved: frozenset[str] = RESERVED) -> bool:
    """Whether an invented name (``cg_xxx``) stays clear of every renamed user name."""
    rest = name[len(PREFIX) :]
    return name.startswith(PREFIX) and not is_reserved(rest, reserved) and "__" not in name


class Namer:
    """Hands out unique names in one scope (a parent scope's names are avoided too); Cg names
    in ``reserved`` (the target's reserved words, the parent's by default) are renamed."""

    def __init__(self, parent: Namer | None = None, reserved: frozenset[str] | None = None) -> None:
        self.parent = parent
        self.taken: set[str] = set()
        if reserved is None:
            reserved = parent.reserved if parent is not None else RESERVED
        self.reserved: frozenset[str] = reserved

    def is_taken(self, name: str) -> bool:
        return name in self.taken or (self.parent is not None and self.parent.is_taken(name))

    def reserve(self, name: str) -> str:
        """Claim a fixed name (a varying, a helper); claiming it twice is harmless."""
        self.taken.add(name)
        return name

    def fresh(self, wanted: str) -> str:
        """``wanted`` if free, else ``wanted_1``, ``wanted_2``, ... (``wanted`` already safe)."""
        name = wanted
        n = 0
        while self.is_taken(name):
            n += 1
            name = f"{wanted}_{n}"
        self.taken.add(name)
        return name

    def user(self, cg_name: str) -> str:
        """A unique GLSL name for a Cg identifier."""
        key = (cg_name, self.reserved)
        spelt = _SAFE.get(key)
        if spelt is None:
            spelt = safe(cg_name, self.reserved)
            if len(_SAFE) >= 4096:
                _SAFE.clear()
            _SAFE[key] = spelt
        return self.fresh(spelt)


#: ``safe``'s answers by (Cg name, reserved words): a program names every struct field, local
#: and parameter, mostly the same few names from program to program
_SAFE: dict[tuple[str, frozenset[str]], str] = {}
