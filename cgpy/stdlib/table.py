"""The Cg standard library: one table, one entry per function, each backend's spelling side by side.

Each ``Intrinsic`` gives the function's signatures (patterns expanded to concrete overloads for
the checker), its GLSL 330 spelling, its NumPy implementation and the tolerance the conformance
tests allow it.  A backend never special-cases a stdlib function anywhere else.

API
---
``overloads(name)``            every concrete ``Overload`` (``()`` for a name outside the stdlib),
                               each bound to its entry (``Overload.entry``; see ``records``)
``lookup(name)``               the ``Intrinsic`` or None;  ``INTRINSICS`` the table itself
``find_overload(name, params)`` the ``Overload`` with these parameter types (for tests and tools:
                               sema records the overload it chose in ``IntrinsicCall.overload``,
                               and backends read the entry from that record, never by name)
``glsl_call(ov, args)``        GLSL expression text for a call, ``args`` the argument texts
                               (out arguments as l-value texts)
``glsl_helper_definitions(ov, args)`` ``{key: GLSL function text}`` the call needs, dependencies
                               first; a program emits each key once, before its own functions
``glsl_sampler_type(kind, shadow)`` a sampler uniform's GLSL type; ``Overload.shadow`` marks
                               calls that need the ``*Shadow`` type
``allowed_error(name, args, ref)`` / ``within_tolerance(name, got, ref, args)`` the tolerances
NumPy: ``ov.entry.numpy(ctx, *args)``; out parameters come back as a tuple
``(result, out1, ...)`` (``result`` None for void functions); an entry marked ``discards``
(``clip``) calls ``ctx.discard_lanes``; texture calls are listed in ``cgpy.stdlib.numpy_impl``.

Signature patterns: see ``cgpy.stdlib.patterns`` (``F``: floating scalar or vector,
``T``: the kind variable, ``Trxc``: matrices with dimension variables, ``[VAR=a|b]``
constraints, ``#shadow`` tags).  The overload sets follow the Cg Reference Manual's synopses,
checked against cgc 3.1 (``tests/test_intrinsics.py`` compares both), except where cgc
disagrees with the manual; then cgc wins:

* ``frexp``'s exponent is ``out int`` (manual: ``out float``; cgc rejects a float exponent).
* ``normalize`` returns the vector type (the manual's synopsis says ``float``).
* ``refract`` also takes ``float``, ``float2`` and ``float4`` (manual: only the ``*3`` forms).
* texel offsets may be ``int`` or ``intN`` (N = the sampler's dimension) in every offset form.

Semantics pinned on cgc's output (glslf/arbfp1 profiles) and on llvmpipe:

* ``fmod(x, y)`` is cgc's ``c = frac(|x/y|)·|y|; x < 0 ? -c : c``: truncating, the sign of x
  (``fmod(-3.5, 2) = -1.5``; GLSL's ``mod`` floors and is not used).  It rounds where
  x − y·trunc(x/y) would not: ``fmod(5, 3)`` is 1.9999998, as compiled Cg gives it.
* ``round`` is ``floor(x + 0.5)`` (cgc in arbfp1/fp40/glslf; only gp4+ profiles round half to
  even; llvmpipe's GLSL ``round`` rounds half to even, so it is not used).
* ``ldexp(x, n)`` is ``x·exp2(trunc(n))`` (cgc converts ``n`` to int first).
* ``clamp(x, a, b)`` is Cg's ``max(a, min(b, x))`` (GLSL's ``clamp`` is undefined for a > b);
  ``saturate`` is GLSL ``clamp(x, 0, 1)`` (NaN → 0 on llvmpipe).  ``min``/``max`` drop a NaN
  operand on llvmpipe (either order), and so does NumPy (``fmin``/``fmax``).
* ``step(a, x)`` is ``float(x >= a)``: 0 for NaN, as cgc expands it (GLSL specifies ``step`` as
  ``x < edge ? 0 : 1``, 1 for NaN, though llvmpipe returns 0).
* ``smoothstep(a, b, x)`` is the manual's formula in a helper (GLSL's is undefined for a ≥ b).
* ``log10`` is ``log2(x)·0.30103`` (GLSL has none; cgc does the same); ``lerp`` is ``mix``.
* ``lit`` is cgc's ``(1, max(0,N·L), N·L > 0 ? pow(max(0,N·H), m) : 0, 1)``; with llvmpipe's
  ``pow(0, 0) = 0`` the specular term at N·H ≤ 0, m = 0 is 0.
* ``noise`` is 0: cgc 3.1 folds every ``noise()`` call to 0 in glslv, glslf, arbvp1 and
  arbfp1, so it is supported only in that sense.
* ``normalize(0)`` is NaN (0 · inversesqrt(0) = 0 · inf), on llvmpipe and in NumPy.  For a
  scalar, llvmpipe's GLSL ``normalize`` is ``sign(x)`` (0 at 0), so the scalar form is spelled
  ``x * inversesqrt(x * x)``, cgc's expansion.
* ``clip(x)`` discards when any component is negative (a helper with ``discard``: GLSL allows
  ``discard`` in any fragment-shader function; glslangValidator accepts it).
* ``mul`` follows the storage contract: ``mul(M, v)`` → ``(v * M)``, ``mul(v, M)`` →
  ``(M * v)``, ``mul(A, B)`` → ``(B * A)``; matrices with a dimension of 1 (GLSL arrays) go
  through helpers.  ``transpose``/``determinant``/``inverse`` keep their meaning on the
  stored transpose.
* Texture lookups: ``tex*proj`` divides the coordinates (and the shadow reference) by the last
  component, also for ``texCUBEproj`` (GLSL has no projective cube lookup).  Shadow forms (one
  more coordinate than the sampler's dimension; ``tex1Dproj`` two more; ``*cmpbias``/
  ``*cmplod``) compare against the next-to-last (proj) or last coordinate and return
  (r, r, r, 1).  ``texRECT*`` keeps unnormalised coordinates; GLSL samples a ``sampler2D`` at
  ``c / textureSize(s, 0)``.  Bias forms are fragment-only (GLSL allows bias only there).
  ``tex*size`` returns (width, height, depth) with unused components 0.
  ``tex2Dproj(sampler2D, float4)`` and ``texRECTproj(samplerRECT, float4)`` are projective
  colour lookups (x/w, y/w; z ignored), as arbfp1's TXP gives on a colour texture and as The
  Cg Tutorial's projective texturing uses them; cgc's glslf spells them ``shadow2DProj``,
  which is undefined on the colour textures cgpy binds.  Shadow compares use the plain form
  with one more coordinate (``tex2D(s, float3)``).

Tolerances
----------
``tolerance = (ulps, abs)``: two backends' results r, r' agree when
``|r - r'| <= ulps · ulp32(max(|r|, scale)) + abs``, where ``ulp32`` is float32's spacing and
``scale`` is 0 unless the entry has an ``error_scale`` (the magnitude its float32 rounding
errors are relative to).  Reasoning per family (measured on llvmpipe, LLVM 15, 20 000 samples):

* exact (0, 0): abs, sign, floor, ceil, trunc, round, min, max, clamp, saturate, step, all,
  any, is*, modf, frexp, ldexp, faceforward, transpose, noise, bit casts: no rounding, or the
  same single IEEE operation on both sides.
* one rounding (1, 0): degrees, radians, frac (scale 1: the result lies in [0, 1)), cross
  (scale |a_y b_z| + |a_z b_y|: two products and a difference, bit-exact on llvmpipe), ddx/ddy.
* division-based: fmod (2, 0) with scale |x| (the quotient's rounding times |y|); smoothstep
  (4, 2^-21): t has one division, the cubic's slope is at most 1.5.
* sums of products (2, 0) with scale Σ|a_i·b_i| (dot, mul per output, lerp with
  |a| + |w|(|a| + |b|)): n roundings of magnitude ≤ Σ|terms|; reflect (3, 0), refract (4, 0)
  (plus k = 1 − eta²(1 − (n·i)²)'s rounding amplified by sqrt's slope 1/(2√k)),
  distance (2, 0) with scale length(|a| + |b|), determinant (4, 0) with the product of the
  rows' L1 norms, inverse (8, 0) with that over |det| times max|A⁻¹| (a condition bound).
* square roots: sqrt, length (2, 0); rsqrt (2, 0) (llvmpipe: 1.45 ulp max); normalize (4, 0).
* transcendental: sin/cos (4, 2^-22) for |x| ≤ 100 (llvmpipe 1.3 ulp, 7e-8 absolute); tan
  (4, 2^-22) (2.5 ulp); exp2 (4, 2^-126) (3.0 ulp); exp, sinh, cosh, tanh are exp2(x·log2 e)
  on GPUs, so the product's rounding is amplified: scale |r|(1 + |x·log2 e|) (llvmpipe: 16.8 ulp at
  |x| = 20, 30 ulp at 40); log, log2, log10 (4, 2e-6) (near 1 the error is absolute: llvmpipe
  1.0e-6 for log2); pow is exp2(y·log2 x): scale |r|(1 + |y·log2 x| + 2|y|) (the second term
  is the product's rounding, the third log2's absolute error near 1); lit like pow.  The
  exp2-based ones (exp, exp2, cosh, pow, lit) allow 2^-126 absolutely: GPUs flush results
  below the smallest normal float to 0 (llvmpipe does in pow), NumPy keeps denormals.
* llvmpipe's inverse trigonometry is a short polynomial: asin (4, 5e-4) (3.9e-4 measured),
  acos (4, 5e-4) (1.6e-4), atan and atan2 (4, 4e-6) (3.0e-6).
* textures (0, 2/255): filtering of 8-bit texels with fixed-point weights; the sampler's
  own conformance tests are where texture exactness is decided.

Not covered (listed in ``SKIPPED`` too): geometry/tessellation-only and buffer functions
(texBUFsize, texRBUF, texRBUFsize; texBUF is here), array and multisample samplers (tex1DARRAY*,
tex2DARRAY*, texCUBEARRAY*, tex2DMS*, tex2DMSARRAY*: cgpy's IR has no such sampler types),
the integer-sampler (isampler/usampler) forms of every texture function and every ``uint``
overload (no unsigned types in the IR), the gp5-only integer bit functions (bitCount,
bitfieldExtract, bitfieldInsert, bitfieldReverse, findLSB, findMSB: Fermi-class profiles only,
no GLSL 330 twin, and the manual's reference bitfieldExtract shifts by b − 1, contradicting
NV_gpu_program5), and pack_*/unpack_* (NV fp30+ only; GLSL 330 lacks the half packing).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

from cgpy.core.dataclass import replace
from cgpy.core.lazy import numpy as np
from cgpy.ir.nodes import Stage
from cgpy.ir.types import Type
from cgpy.stdlib import glsl_spelling as G
from cgpy.stdlib import numpy_impl as N
from cgpy.stdlib.glsl_spelling import Expr, Func, Mul, Spelling, glsl_sampler_type
from cgpy.stdlib.patterns import expand
from cgpy.stdlib.records import (
    BOTH,
    FRAGMENT,
    TESSELLATION,
    ErrorScale,
    GlslSpelling,
    Intrinsic,
    Overload,
)

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Any

__all__ = [
    "INTRINSICS",
    "SKIPPED",
    "GlslSpelling",
    "Intrinsic",
    "Overload",
    "allowed_error",
    "find_overload",
    "glsl_call",
    "glsl_helper_definitions",
    "glsl_sampler_type",
    "lookup",
    "overloads",
    "within_tolerance",
]

INTRINSICS: dict[str, Intrinsic] = {}

EXACT = (0.0, 0.0)
TEXTURE_TOL = (0.0, 2.0 / 255.0)


def _add(
    name: str,
    signatures: str | tuple[str, ...],
    glsl: str | Spelling,
    numpy: Callable[..., Any],
    doc: str,
    *,
    tol: tuple[float, float] = (4.0, 0.0),
    scale: ErrorScale | None = None,
    stages: frozenset[Stage] = BOTH,
    discards: bool = False,
) -> None:
    sigs = (signatures,) if isinstance(signatures, str) else signatures
    if isinstance(glsl, Spelling):
        spell: GlslSpelling = glsl.spell
        helpers = glsl.helpers
    else:
        spell, helpers = glsl, None
    if name in INTRINSICS:
        raise ValueError(f"intrinsic {name} defined twice")
    INTRINSICS[name] = Intrinsic(
        name, sigs, spell, numpy, helpers, stages, tol, doc, scale, discards
    )


def _e(name: str, template: str | Callable[[Overload], str]) -> Expr:
    return Expr(name, template)


U = N.unary
F1 = "F(F)"
F2 = "F(F, F)"
F3 = "F(F, F, F)"

# ----------------------------------------------------------------------------- the table
# name, signatures, GLSL, NumPy, doc, tolerance

_add("abs", F1, "abs({0})", U("abs"), "absolute value", tol=EXACT)
_add("acos", F1, "acos({0})", U("arccos"), "arccosine in [0, π]", tol=(4, 5e-4))
_add("asin", F1, "asin({0})", U("arcsin"), "arcsine in [-π/2, π/2]", tol=(4, 5e-4))
_add("atan", F1, "atan({0})", U("arctan"), "arctangent in [-π/2, π/2]", tol=(4, 4e-6))
_add("atan2", F2, "atan({0}, {1})", N.atan2, "atan2(y, x): angle of (x, y)", tol=(4, 4e-6))
_add("ceil", F1, "ceil({0})", U("ceil"), "smallest integer not less than x", tol=EXACT)
_add("floor", F1, "floor({0})", U("floor"), "largest integer not greater than x", tol=EXACT)
_add("trunc", F1, "trunc({0})", U("trunc"), "integer part, toward zero", tol=EXACT)
_add("round", F1, "floor({0} + 0.5)", N.round_, "nearest integer, halves up", tol=EXACT)
_add("frac", F1, "fract({0})", N.frac, "x - floor(x)", tol=(1, 0), scale=N.scale_one)
_add(
    "clamp",
    ("F(F, F, F)", "Tn(Tn, T, T)"),
    "max(min({0}, {2}), {1})",
    N.clamp,
    "x clamped to [a, b] as max(a, min(b, x))",
    tol=EXACT,
)
_add("saturate", F1, "clamp({0}, 0.0, 1.0)", N.saturate, "x clamped to [0, 1]", tol=EXACT)
_add("max", F2, "max({0}, {1})", N.max_, "component-wise maximum", tol=EXACT)
_add("min", F2, "min({0}, {1})", N.min_, "component-wise minimum", tol=EXACT)
_add("sign", F1, "sign({0})", N.sign, "-1, 0 or 1 (0 for NaN)", tol=EXACT)
_add("step", F2, _e("step", G.step_template), N.step, "step(a, x): x >= a ? 1 : 0", tol=EXACT)
_add(
    "smoothstep",
    F3,
    Func("smoothstep", G.smoothstep_lines),
    N.smoothstep,
    "Hermite 0..1 of x between a and b",
    tol=(4, 2.0**-21),
)
_add(
    "lerp",
    ("F(F, F, F)", "Tn(Tn, Tn, T)"),
    "mix({0}, {1}, {2})",
    N.lerp,
    "a + w*(b - a)",
    tol=(2, 0),
    scale=N.scale_lerp,
)
# gp5's fused multiply-add (gp5 profiles only: cgc's glslv/glslf/glslg reject it, so cgpy
# takes it in tessellation programs alone); GLSL 330 has no fma(), and a product and a sum are
# what every target can write (a driver may still fuse them)
_add("fma", "F(F, F, F) [F=float|float2|float3|float4]",
     "({0} * {1} + {2})", N.fma, "a*b + c (gp5 profiles)", tol=(2, 0), scale=N.scale_fma,
     stages=TESSELLATION)  # fmt: skip
_add("fmod", F2, Func("fmod", G.fmod_lines), N.fmod, "remainder with the sign of x",
     tol=(2, 0), scale=N.scale_first)  # fmt: skip
_add("mod", "F(F, F) [T=float]", "mod({0}, {1})", N.mod, "x - y*floor(x/y) (GLSL's mod)",
     tol=(2, 0), scale=N.scale_first)  # fmt: skip
_add("ldexp", F2, "({0} * exp2(trunc({1})))", N.ldexp, "x * 2^trunc(n)", tol=EXACT)
_add("modf", "F(F, out F)", "modf({0}, {1})", N.modf, "fraction, integer part out", tol=EXACT)
_add(
    "frexp",
    "F(F, out I)",
    Func("frexp", G.frexp_lines, componentwise=True),
    N.frexp,
    "mantissa in [0.5, 1), exponent out",
    tol=EXACT,
)
_add("degrees", F1, "degrees({0})", N.degrees, "radians to degrees", tol=(1, 0))
_add("radians", F1, "radians({0})", N.radians, "degrees to radians", tol=(1, 0))

_TRIG = (4, 2.0**-22)
#: exp2-based functions: GPUs flush results below float32's smallest normal to 0
_EXP = (4, 2.0**-126)
_add("sin", F1, "sin({0})", U("sin"), "sine", tol=_TRIG)
_add("cos", F1, "cos({0})", U("cos"), "cosine", tol=_TRIG)
_add("tan", F1, "tan({0})", U("tan"), "tangent", tol=_TRIG)
_add(
    "sincos",
    "void(F, out F, out F)",
    Func("sincos", G.sincos_lines),
    N.sincos,
    "sine and cosine into out parameters",
    tol=_TRIG,
)
_add("sinh", F1, "sinh({0})", U("sinh"), "hyperbolic sine", tol=_TRIG, scale=N.scale_exp)
_add("cosh", F1, "cosh({0})", U("cosh"), "hyperbolic cosine", tol=_EXP, scale=N.scale_exp)
_add("tanh", F1, "tanh({0})", U("tanh"), "hyperbolic tangent", tol=_TRIG, scale=N.scale_exp)
_add("exp", F1, "exp({0})", U("exp"), "e^x", tol=_EXP, scale=N.scale_exp)
_add("exp2", F1, "exp2({0})", U("exp2"), "2^x", tol=_EXP)
_LOG = (4, 2e-6)
_add("log", F1, "log({0})", U("log"), "natural logarithm", tol=_LOG)
_add("log2", F1, "log2({0})", U("log2"), "base-2 logarithm", tol=_LOG)
_add("log10", F1, "(log2({0}) * 0.30102999566398120)", N.log10, "base-10 logarithm", tol=_LOG)
_add("pow", F2, "pow({0}, {1})", N.pow_, "x^y (exp2(y*log2 x) on GPUs)", tol=_EXP,
     scale=N.scale_pow)  # fmt: skip
_add("sqrt", F1, "sqrt({0})", U("sqrt"), "square root", tol=(2, 0))
_add("rsqrt", F1, "inversesqrt({0})", N.rsqrt, "1/sqrt(x)", tol=(2, 0))

_add("isfinite", "B(F)", _e("isfinite", G.isfinite_template), N.isfinite,
     "neither infinite nor NaN", tol=EXACT)  # fmt: skip
_add("isinf", "B(F)", "isinf({0})", N.isinf, "±infinity", tol=EXACT)
_add("isnan", "B(F)", "isnan({0})", N.isnan, "not a number", tol=EXACT)
_add("all", "bool(B)", _e("all", G.bool_reduce("all")), N.all_, "every component true",
     tol=EXACT)  # fmt: skip
_add("any", "bool(B)", _e("any", G.bool_reduce("any")), N.any_, "some component true",
     tol=EXACT)  # fmt: skip

_add("dot", "T(F, F)", "dot({0}, {1})", N.dot, "dot product", tol=(2, 0), scale=N.scale_dot)
_add("cross", "T3(T3, T3)", "cross({0}, {1})", N.cross, "cross product", tol=(1, 0),
     scale=N.scale_cross)  # fmt: skip
_add("length", "T(F)", "length({0})", N.length, "Euclidean length", tol=(2, 0))
_add("distance", "T(F, F)", "distance({0}, {1})", N.distance, "Euclidean distance",
     tol=(2, 0), scale=N.scale_distance)  # fmt: skip
_add("normalize", F1, _e("normalize", G.normalize_template), N.normalize,
     "v / length(v) (NaN for 0)", tol=(4, 0))  # fmt: skip
_add(
    "reflect",
    "F(F, F) [F=float|float2|float3|float4]",
    "reflect({0}, {1})",
    N.reflect,
    "i - 2 dot(n, i) n",
    tol=(3, 0),
    scale=N.scale_reflect,
)
_add(
    "refract",
    ("F(F, F, T) [F=float|float2|float3|float4]", "T3(T3, T3, T) [T=half|fixed]"),
    "refract({0}, {1}, {2})",
    N.refract,
    "refraction of i at n with index ratio eta (0 on total reflection)",
    scale=N.scale_refract,
)
_add("faceforward", F3, "faceforward({0}, {1}, {2})", N.faceforward,
     "dot(ng, i) < 0 ? n : -n", tol=EXACT)  # fmt: skip
_add(
    "lit",
    "T4(T, T, T)",
    Func("lit", G.lit_lines),
    N.lit,
    "(1, diffuse, specular, 1) lighting coefficients",
    tol=_EXP,
    scale=N.scale_lit,
)

_add(
    "mul",
    ("Tr(Trxc, Tc)", "Tc(Tr, Trxc)", "floatrxc(floatrxn, floatnxc)"),
    Mul(),
    N.mul,
    "matrix×column vector, row vector×matrix, matrix×matrix",
    tol=(2, 0),
    scale=N.scale_mul,
)
_add("transpose", "floatcxr(floatrxc)", _e("transpose", G.transpose_template), N.transpose,
     "transposed matrix", tol=EXACT)  # fmt: skip
_add("determinant", "float(floatnxn)", _e("determinant", G.determinant_template),
     N.determinant, "determinant of a square matrix", scale=N.scale_determinant)  # fmt: skip
_add("inverse", "floatnxn(floatnxn) [n=2|3|4]", "inverse({0})", N.inverse,
     "inverse matrix (inf/NaN when singular)", tol=(8, 0), scale=N.scale_inverse)  # fmt: skip

_add("noise", "float(F)", Func("noise", G.noise_lines), N.noise,
     "Perlin noise: always 0, as cgc 3.1 compiles it for GL profiles", tol=EXACT)  # fmt: skip
_add("floatToRawIntBits", "I(F) [T=float]", "floatBitsToInt({0})", N.float_to_raw_int_bits,
     "the float32 bits as int", tol=EXACT)  # fmt: skip
_add("floatToIntBits", "I(F) [T=float]", Func("floatToIntBits", G.float_to_int_bits_lines,
     componentwise=True), N.float_to_int_bits, "the float32 bits, NaN as 0x7fc00000",
     tol=EXACT)  # fmt: skip
_add("intBitsToFloat", "F(I) [T=float]", "intBitsToFloat({0})", N.int_bits_to_float,
     "an int's bits as float32", tol=EXACT)  # fmt: skip

_add("ddx", F1, "dFdx({0})", N.ddx, "window-space x derivative (fine, per quad row)",
     tol=(1, 0), scale=N.scale_first, stages=FRAGMENT)  # fmt: skip
_add("ddy", F1, "dFdy({0})", N.ddy, "window-space y derivative (fine, per quad column)",
     tol=(1, 0), scale=N.scale_first, stages=FRAGMENT)  # fmt: skip
_add("fwidth", F1, "fwidth({0})", N.fwidth, "abs(ddx(x)) + abs(ddy(x))", tol=(2, 0),
     scale=N.scale_first, stages=FRAGMENT)  # fmt: skip
_add("clip", "void(F) [T=float]", Func("clip", G.clip_lines), N.clip,
     "discard the fragment if any component is negative", tol=EXACT,
     stages=FRAGMENT, discards=True)  # fmt: skip

# ----------------------------------------------------------------------------- textures
# Sampler kind → coordinate count D.  Texel offsets: int, or intD where D > 1 (not for CUBE).

_SAMPLERS = {"1D": 1, "2D": 2, "3D": 3, "CUBE": 3, "RECT": 2}


def _f(n: int) -> str:
    return "float" if n == 1 else f"float{n}"


def _offsets(d: int) -> tuple[str, ...]:
    return ("int",) if d == 1 else ("int", f"int{d}")


def _texture_signatures(kind: str, variant: str) -> tuple[str, ...]:
    d = _SAMPLERS[kind]
    s = f"sampler{kind}"
    offsets = () if kind == "CUBE" else _offsets(d)
    sigs: list[str] = []

    def add(params: list[str], shadow: bool = False) -> None:
        tag = " #shadow" if shadow else ""
        for extra in ((), *((o,) for o in offsets)):
            sigs.append(f"float4({', '.join([s, *params, *extra])}){tag}")

    has_shadow = kind != "3D"
    if variant == "plain":
        add([_f(d)])
        if has_shadow:
            add([_f(d + 1)], shadow=True)
        add([_f(d), _f(d), _f(d)])
        if has_shadow:
            add([_f(d + 1), _f(d), _f(d)], shadow=True)
    elif variant == "proj":
        add([_f(d + 1)])
        if kind == "1D":
            add([_f(d + 2)], shadow=True)
        elif kind in ("2D", "RECT"):
            # a projective colour lookup that ignores z, as arbfp1's TXP on a colour texture
            # and as The Cg Tutorial's projective texturing uses it (not cgc glslf's shadow2DProj)
            add([_f(d + 2)])
    elif variant in ("lod", "bias"):
        add(["float4"])
    elif variant in ("cmplod", "cmpbias"):
        add(["float4"], shadow=True)
    elif variant == "fetch":
        add(["int4"])
    elif variant == "size":
        sigs.append(f"int3({s}, int)")
    return tuple(sigs)


_VARIANT_DOC = {
    "plain": "lookup (an extra coordinate: shadow compare; dx, dy: explicit derivatives)",
    "proj": "projective lookup: coordinates divided by the last component",
    "lod": "lookup at the level of detail s.w",
    "bias": "lookup with the level-of-detail bias s.w",
    "cmplod": "shadow compare against s[D] at the level of detail s.w",
    "cmpbias": "shadow compare against s[D] with the level-of-detail bias s.w",
    "fetch": "unfiltered texel s.xyz (integer) at level s.w",
    "size": "(width, height, depth) of a level (unused components 0)",
}

_TEXTURES = {
    "1D": ("plain", "proj", "lod", "bias", "cmplod", "cmpbias", "fetch", "size"),
    "2D": ("plain", "proj", "lod", "bias", "cmplod", "cmpbias", "fetch", "size"),
    "3D": ("plain", "proj", "lod", "bias", "fetch", "size"),
    "CUBE": ("plain", "proj", "lod", "bias", "size"),
    "RECT": ("plain", "proj", "lod", "bias", "fetch", "size"),
}

for _kind, _variants in _TEXTURES.items():
    for _variant in _variants:
        _name = f"tex{_kind}" + ("" if _variant == "plain" else _variant)
        if _variant == "fetch":
            _impl = N.texture_fetch(_kind)
        elif _variant == "size":
            _impl = N.texture_size(_kind)
        else:
            _impl = N.texture(_kind, _variant)
        _add(
            _name,
            _texture_signatures(_kind, _variant),
            Expr(_name, G.texture_template(_variant), G.texel_offset),
            _impl,
            f"{_kind} texture: {_VARIANT_DOC[_variant]}",
            tol=EXACT if _variant == "size" else TEXTURE_TOL,
            stages=FRAGMENT if _variant.endswith("bias") else BOTH,
        )

for _kind, _coords in (("1DARRAY", "float2"), ("2DARRAY", "float3")):
    _add(
        f"tex{_kind}",
        f"float4(sampler{_kind}, {_coords})",
        "texture({0}, {1})",
        N.texture_array,
        f"{_kind[:2]} array texture: the last coordinate picks the layer (rounded)",
        tol=TEXTURE_TOL,
    )

_add(
    "texBUF",
    "float4(samplerBUF, int)",
    "texelFetch({0}, {1})",
    N.texture_buffer,
    "buffer texture: the texel at an integer index (GLSL samplerBuffer, texelFetch)",
    tol=EXACT,
)

#: functions of which only some of the manual's overloads are supported, and why
PARTIAL: dict[str, str] = {
    "tex1DARRAY": "only the plain lookup (no offsets, derivatives or shadow compare)",
    "tex2DARRAY": "only the plain lookup (no offsets, derivatives or shadow compare)",
}

SKIPPED: dict[str, str] = {
    **{
        n: "buffer texture size and the RECT-buffer lookups (cgc's own glslf fails on "
        "texBUFsize: C5201)"
        for n in ("texBUFsize", "texRBUF", "texRBUFsize")
    },
    **{
        f"tex{k}{v}": "array or multisample sampler (no such sampler type in the IR)"
        for k in ("1DARRAY", "2DARRAY")
        for v in ("bias", "lod", "proj", "fetch", "size")
    },
    "tex1DARRAYcmpbias": "array sampler",
    "tex1DARRAYcmplod": "array sampler",
    **{f"texCUBEARRAY{v}": "array sampler" for v in ("", "bias", "lod", "size")},
    **{n: "multisample sampler" for n in ("tex2DMSfetch", "tex2DMSsize")},
    **{n: "multisample array sampler" for n in ("tex2DMSARRAYfetch", "tex2DMSARRAYsize")},
    **{
        n: "gp5-only integer bit function (no GLSL 330 twin, no uint in the IR)"
        for n in (
            "bitCount",
            "bitfieldExtract",
            "bitfieldInsert",
            "bitfieldReverse",
            "findLSB",
            "findMSB",
        )
    },
    **{
        f"{p}_{s}": "NV fp30+ packing (GLSL 330 has no half packing)"
        for p in ("pack", "unpack")
        for s in ("2half", "2ushort", "4byte", "4ubyte")
    },
}


# ----------------------------------------------------------------------------- GLSL's names

#: GLSL spellings of Cg functions that cgc 3.1 takes in Cg programs (asked of cgc: each compiles
#: in glslv/glslf and means the Cg function; ``atan(y, x)`` is ``atan2``).  They share the Cg
#: function's entry: the IR names the Cg function.
GLSL_ALIASES: dict[str, tuple[str, ...]] = {
    "fract": ("frac",),
    "mix": ("lerp",),
    "inversesqrt": ("rsqrt",),
    "dFdx": ("ddx",),
    "dFdy": ("ddy",),
    "atan": ("atan", "atan2"),
}

# ----------------------------------------------------------------------------- API


def lookup(name: str) -> Intrinsic | None:
    return INTRINSICS.get(name)


@cache
def overloads(name: str) -> tuple[Overload, ...]:
    """Every concrete overload of ``name``, bound to its entry (empty for no stdlib function);
    a GLSL alias (``GLSL_ALIASES``) has the overloads of the Cg functions it stands for."""
    if name in GLSL_ALIASES:
        return tuple(ov for target in GLSL_ALIASES[name] for ov in _own_overloads(target))
    return _own_overloads(name)


@cache
def _own_overloads(name: str) -> tuple[Overload, ...]:
    info = INTRINSICS.get(name)
    if info is None:
        return ()
    return tuple(replace(ov, intrinsic=info) for ov in expand(name, info.signatures))


@cache
def _by_params(name: str) -> dict[tuple[Type, ...], Overload]:
    return {ov.params: ov for ov in overloads(name)}


def find_overload(name: str, params: tuple[Type, ...]) -> Overload:
    """The overload of ``name`` with exactly these parameter types (an ``IntrinsicCall``'s)."""
    ov = _by_params(name).get(tuple(params))
    if ov is None:
        raise KeyError(f"{name}({', '.join(map(str, params))}) is no overload of the stdlib")
    return ov


def glsl_call(ov: Overload, args: list[str]) -> str:
    """The GLSL expression for a call of ``ov`` with argument texts ``args``."""
    spell = ov.entry.glsl
    return spell.format(*args) if isinstance(spell, str) else spell(args, ov)


def glsl_helper_definitions(ov: Overload, args: list[str]) -> dict[str, str]:
    """The GLSL functions a call's spelling needs, keyed (emit each key once per program).

    ``args`` are the same argument texts as ``glsl_call`` gets (a texel offset, which GLSL
    wants constant, is written into its helper).
    """
    helpers = ov.entry.glsl_helpers
    return helpers(ov, args) if helpers else {}


def _spacing32(x: np.ndarray) -> np.ndarray:
    return np.spacing(np.abs(np.asarray(x, np.float32))).astype(np.float64)


def allowed_error(name: str, args: tuple[np.ndarray, ...], ref: np.ndarray) -> np.ndarray:
    """Per component, the difference the conformance tests allow from the reference ``ref``."""
    info = INTRINSICS[name]
    ulps, absolute = info.tolerance
    mag = np.abs(np.asarray(ref, np.float64))
    if info.error_scale is not None:
        with np.errstate(all="ignore"):
            scale = np.asarray(info.error_scale(args, np.asarray(ref)), np.float64)
        mag = np.fmax(mag, np.broadcast_to(scale, mag.shape))
    return ulps * _spacing32(np.minimum(mag, np.finfo(np.float32).max)) + absolute


def within_tolerance(
    name: str, got: np.ndarray, ref: np.ndarray, args: tuple[np.ndarray, ...]
) -> np.ndarray:
    """Whether ``got`` agrees with ``ref``: equal non-finite values, or within ``allowed_error``."""
    with np.errstate(all="ignore"):  # widening a signalling NaN raises "invalid"
        got = np.asarray(got, np.float64)
        ref64 = np.asarray(ref, np.float64)
        same = (got == ref64) | (np.isnan(got) & np.isnan(ref64))
        close = np.abs(got - ref64) <= allowed_error(name, args, ref)
    return same | (close & np.isfinite(got) & np.isfinite(ref64))
