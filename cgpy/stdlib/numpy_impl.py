"""NumPy implementations of the Cg standard library over lane arrays (see ``cgpy.stdlib.table``).

Every function is ``fn(ctx, *args)``: ``ctx`` is the NumPy backend's ``LaneContext``; arguments
carry a leading lane axis (scalar ``(L,)``, ``floatK`` ``(L, K)``, ``floatRxC`` ``(L, R, C)``,
``L`` may be 1 for uniforms).  Results keep the floating dtype of the inputs (NumPy 2 treats
Python float constants as weak, so ``x * 0.5`` stays float32 or float16).  Functions with out
parameters return ``(result, out1, ...)``, ``result`` None for ``void``.

The formulas are the ones the GLSL spellings evaluate on Mesa llvmpipe, so that the two
backends agree to the last bit where the hardware's arithmetic allows it:

* ``dot`` sums the products from the last component down, ``((p3 + p2) + p1) + p0`` (bit-exact
  with llvmpipe on 20 000 random float4/float3 pairs); ``lerp`` is ``a + w*(b - a)`` (bit-exact
  with llvmpipe's ``mix``; also cgc's own expansion); ``cross`` is the plain two-product form.
* ``min``/``max``/``clamp``/``saturate`` drop a NaN operand (``np.fmin``/``np.fmax``), as
  llvmpipe and NVIDIA's MIN/MAX do; ``sign(NaN)`` is 0 (cgc's ``(x > 0) - (x < 0)``, and
  llvmpipe's ``sign``).
* ``pow`` follows llvmpipe: ``pow(0, y) = 0`` and ``pow(NaN, y) = 0`` for every ``y``,
  ``pow(x < 0, y) = NaN``, ``pow(1, ±inf) = pow(inf, 0) = NaN``; elsewhere the correctly rounded
  power (the GPU's ``exp2(y * log2(x))`` is less exact; the tolerance says by how much).
* ``atan2(±0, ±0)`` is ``±3π/4`` and NaN operands give 0 or π/2, as llvmpipe's
  ``atan(y, x)`` answers (see ``atan2``).
* scalar ``normalize(x)`` is ``x * rsqrt(x*x)`` (NaN at 0, as cgc expands it); vector
  ``normalize(0)`` is NaN (0 * inf), on llvmpipe as here.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

from cgpy.core.lazy import numpy as np

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Any

if TYPE_CHECKING:
    Array = Any  # numpy.ndarray; numpy is imported on first use so `cgpy compile` needs none
else:
    Array = object  # (no typing at run time)

NAN_BITS = 0x7FC00000


def _quiet(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Floating-point warnings (0/0, log of 0, overflow) are results here, not errors."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        with np.errstate(all="ignore"):
            return fn(*args, **kwargs)

    return wrapper


def _bc(*args: Any) -> list[Array]:
    """Scalar ``(L,)`` operands get a component axis when a vector ``(L, K)`` is among them."""
    arrays = [np.asarray(a) for a in args]
    if any(a.ndim == 2 for a in arrays):
        arrays = [a[:, None] if a.ndim == 1 else a for a in arrays]
    return arrays


def _dt(*args: Array) -> np.dtype:
    return np.result_type(*[a.dtype for a in args if a.dtype.kind == "f"] or [np.float32])


def _c(x: Array, value: float) -> Any:
    """A constant in ``x``'s dtype."""
    return x.dtype.type(value)


def _sum_last(p: Array) -> Array:
    """Sum over the last axis from the last element down (llvmpipe's order for ``dot``)."""
    s = p[..., -1]
    for k in range(p.shape[-1] - 2, -1, -1):
        s = s + p[..., k]
    return s


def _dot(a: Array, b: Array) -> Array:
    if a.ndim == 1 and b.ndim == 1:
        return a * b
    a, b = _bc(a, b)
    return _sum_last(a * b)


# ----------------------------------------------------------------------------- elementwise


def unary(ufunc: str) -> Callable[..., Array]:
    """The element-wise NumPy function named ``ufunc`` (looked up when first called)."""

    @_quiet
    def impl(ctx: Any, x: Array) -> Array:
        return getattr(np, ufunc)(np.asarray(x))

    impl.__name__ = ufunc
    return impl


@_quiet
def rsqrt(ctx: Any, x: Array) -> Array:
    return _c(x, 1.0) / np.sqrt(x)


@_quiet
def frac(ctx: Any, x: Array) -> Array:
    return x - np.floor(x)


@_quiet
def log10(ctx: Any, x: Array) -> Array:
    return np.log2(x) * _c(x, 0.30102999566398120)


@_quiet
def degrees(ctx: Any, x: Array) -> Array:
    return x * _c(x, 180.0 / math.pi)


@_quiet
def radians(ctx: Any, x: Array) -> Array:
    return x * _c(x, math.pi / 180.0)


def sign(ctx: Any, x: Array) -> Array:
    return (x > 0).astype(x.dtype) - (x < 0).astype(x.dtype)


@_quiet
def round_(ctx: Any, x: Array) -> Array:
    return np.floor(x + _c(x, 0.5))


@_quiet
def saturate(ctx: Any, x: Array) -> Array:
    return np.fmin(np.fmax(x, _c(x, 0.0)), _c(x, 1.0))


def max_(ctx: Any, a: Array, b: Array) -> Array:
    a, b = _bc(a, b)
    return np.fmax(a, b)


def min_(ctx: Any, a: Array, b: Array) -> Array:
    a, b = _bc(a, b)
    return np.fmin(a, b)


@_quiet
def clamp(ctx: Any, x: Array, a: Array, b: Array) -> Array:
    x, a, b = _bc(x, a, b)
    return np.fmax(a, np.fmin(b, x))


def step(ctx: Any, a: Array, x: Array) -> Array:
    a, x = _bc(a, x)
    return (x >= a).astype(_dt(a, x))


@_quiet
def smoothstep(ctx: Any, a: Array, b: Array, x: Array) -> Array:
    a, b, x = _bc(a, b, x)
    t = (x - a) / (b - a)
    t = np.fmin(np.fmax(t, _c(t, 0.0)), _c(t, 1.0))
    return t * t * (_c(t, 3.0) - _c(t, 2.0) * t)


@_quiet
def fma(ctx: Any, a: Array, b: Array, c: Array) -> Array:
    a, b, c = _bc(a, b, c)
    return a * b + c


@_quiet
def lerp(ctx: Any, a: Array, b: Array, w: Array) -> Array:
    a, b, w = _bc(a, b, w)
    return a + w * (b - a)


@_quiet
def fmod(ctx: Any, x: Array, y: Array) -> Array:
    """cgc's expansion: ``c = frac(|x/y|) * |y|``, negated where ``x < 0``."""
    x, y = _bc(x, y)
    q = np.abs(x / y)
    c = (q - np.floor(q)) * np.abs(y)
    return np.where(x < 0, -c, c)


@_quiet
def mod(ctx: Any, x: Array, y: Array) -> Array:
    """GLSL's ``mod`` (cgc takes it in Cg too): ``x - y * floor(x / y)``, the sign of y."""
    x, y = _bc(x, y)
    return x - y * np.floor(x / y)


@_quiet
def ldexp(ctx: Any, x: Array, n: Array) -> Array:
    """cgc converts the exponent to int first: ``x * exp2(trunc(n))``.  The power of two is
    built exactly (``np.exp2`` of float32 127 is 1 ULP high; GPUs give 2^127), with GPU
    exp2's inf from 2^128 on and NaN for a NaN exponent."""
    x, n = _bc(x, n)
    k = np.trunc(n)
    one = np.ones_like(k)
    p = np.ldexp(one, np.clip(np.nan_to_num(k), -1000, 1000).astype(np.int32))
    return x * np.where(np.isnan(k), _c(k, np.nan), p)


@_quiet
def pow_(ctx: Any, x: Array, y: Array) -> Array:
    x, y = _bc(x, y)
    gpu = np.exp2(y * np.log2(x))  # the special values' structure (NaN, inf, 0)
    exact = np.power(x, y)
    regular = np.isfinite(x) & np.isfinite(y) & (x > 0)
    out = np.where(regular, exact, gpu)
    return np.where((x == 0) | np.isnan(x), _c(out, 0.0), out)


@_quiet
def atan2(ctx: Any, y: Array, x: Array) -> Array:
    """``np.arctan2`` with llvmpipe's answers where IEEE and GLSL leave it open: ±3π/4 for
    (±0, ±0); for a NaN x, 0 with y's sign (−0 when y < 0); for a NaN y, π/2 when x ≤ 0 else 0."""
    y, x = _bc(y, x)
    out = np.arctan2(y, x)
    out = np.where((y == 0) & (x == 0), np.copysign(_c(out, 0.75 * math.pi), y), out)
    out = np.where(np.isnan(x), np.where(y < 0, _c(out, -0.0), _c(out, 0.0)), out)
    return np.where(np.isnan(y), np.where(x <= 0, _c(out, 0.5 * math.pi), _c(out, 0.0)), out)


@_quiet
def modf(ctx: Any, x: Array) -> tuple[Array, Array]:
    i = np.trunc(x)
    return x - i, i


def _as_f32_bits(x: Array) -> Array:
    return np.ascontiguousarray(x, np.float32).view(np.int32)


def frexp(ctx: Any, x: Array) -> tuple[Array, Array]:
    """Mantissa in [0.5, 1) and exponent from the float32 bits; zero, denormals (flushed by
    GPUs), infinities and NaN come back unchanged with exponent 0."""
    bits = _as_f32_bits(x)
    field = (bits >> 23) & 0xFF
    special = (field == 0) | (field == 0xFF)
    mant = ((bits & np.int32(-0x7F800001)) | np.int32(0x3F000000)).view(np.float32)
    m = np.where(special, x, mant.astype(x.dtype))
    e = np.where(special, 0, field - 126).astype(np.int32)
    return m, e


def isnan(ctx: Any, x: Array) -> Array:
    return np.isnan(x)


def isinf(ctx: Any, x: Array) -> Array:
    return np.isinf(x)


def isfinite(ctx: Any, x: Array) -> Array:
    return np.isfinite(x)


def all_(ctx: Any, x: Array) -> Array:
    x = np.asarray(x, bool)
    return x if x.ndim == 1 else np.all(x, axis=-1)


def any_(ctx: Any, x: Array) -> Array:
    x = np.asarray(x, bool)
    return x if x.ndim == 1 else np.any(x, axis=-1)


def noise(ctx: Any, x: Array) -> Array:
    """cgc 3.1 folds every ``noise()`` to 0 in the GL profiles (glslv/glslf/arbvp1/arbfp1)."""
    return np.zeros(np.shape(x)[:1], _dt(np.asarray(x)))


def float_to_raw_int_bits(ctx: Any, x: Array) -> Array:
    return _as_f32_bits(x)


def float_to_int_bits(ctx: Any, x: Array) -> Array:
    return np.where(np.isnan(x), np.int32(NAN_BITS), _as_f32_bits(x))


def int_bits_to_float(ctx: Any, x: Array) -> Array:
    f = np.ascontiguousarray(x, np.int32).view(np.float32)
    return f.astype(ctx.float_dtype, copy=False)


# ----------------------------------------------------------------------------- geometry


@_quiet
def dot(ctx: Any, a: Array, b: Array) -> Array:
    return _dot(a, b)


@_quiet
def length(ctx: Any, v: Array) -> Array:
    return np.sqrt(_dot(v, v))


@_quiet
def distance(ctx: Any, a: Array, b: Array) -> Array:
    """sqrt(dot(d, d)) of d = a - b; for scalars |a - b| (llvmpipe's scalar distance never
    overflows, unlike its scalar ``length``, which is sqrt(x*x))."""
    d = a - b
    return np.abs(d) if d.ndim == 1 else np.sqrt(_dot(d, d))


@_quiet
def normalize(ctx: Any, v: Array) -> Array:
    inv = _c(v, 1.0) / np.sqrt(_dot(v, v))
    return v * (inv if v.ndim == 1 else inv[:, None])


@_quiet
def cross(ctx: Any, a: Array, b: Array) -> Array:
    a, b = np.broadcast_arrays(a, b)
    x = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    y = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    z = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return np.stack([x, y, z], axis=-1)


@_quiet
def reflect(ctx: Any, i: Array, n: Array) -> Array:
    d = _dot(n, i)
    if i.ndim == 2:
        d = d[:, None]
    return i - _c(d, 2.0) * d * n


@_quiet
def refract(ctx: Any, i: Array, n: Array, eta: Array) -> Array:
    """GLSL's refract: 0 where ``k = 1 - eta²(1 - (n·i)²) < 0``."""
    d = _dot(n, i)
    one = _c(d, 1.0)
    k = one - eta * eta * (one - d * d)
    if i.ndim == 2:
        d, k, eta = d[:, None], k[:, None], np.asarray(eta)[:, None]
    t = eta * i - (eta * d + np.sqrt(k)) * n
    return np.where(k < 0, _c(t, 0.0), t)


@_quiet
def faceforward(ctx: Any, n: Array, i: Array, ng: Array) -> Array:
    d = _dot(ng, i)
    if n.ndim == 2:
        d = d[:, None]
    return np.where(d < 0, n, -n)


@_quiet
def lit(ctx: Any, n_dot_l: Array, n_dot_h: Array, m: Array) -> Array:
    """(1, max(0, N·L), N·L > 0 ? pow(max(0, N·H), m) : 0, 1), cgc's expansion."""
    n_dot_l, n_dot_h, m = np.broadcast_arrays(n_dot_l, n_dot_h, m)
    zero = _c(n_dot_l, 0.0)
    spec = np.where(n_dot_l > 0, pow_(ctx, np.fmax(zero, n_dot_h), m), zero)
    one = np.ones_like(spec)
    return np.stack([one, np.fmax(zero, n_dot_l), spec, one], axis=-1)


# ----------------------------------------------------------------------------- matrices


@_quiet
def mul_mv(ctx: Any, m: Array, v: Array) -> Array:
    """``mul(M, v)``: ``v`` as a column, component i is ``dot(M[i], v)``."""
    v = v.reshape(v.shape[0], -1)
    return _sum_last(m * v[:, None, :])


@_quiet
def mul_vm(ctx: Any, v: Array, m: Array) -> Array:
    """``mul(v, M)``: ``v`` as a row, component j is the sum over rows of ``v[i] * M[i][j]``."""
    v = v.reshape(v.shape[0], -1)
    return _sum_last(np.swapaxes(m, -1, -2) * v[:, None, :])


@_quiet
def mul_mm(ctx: Any, a: Array, b: Array) -> Array:
    """``mul(A, B)``: row i of the result is ``mul(A[i], B)``."""
    bt = np.swapaxes(b, -1, -2)  # (L, C, N)
    return _sum_last(a[:, :, None, :] * bt[:, None, :, :])


def transpose(ctx: Any, m: Array) -> Array:
    return np.ascontiguousarray(np.swapaxes(m, -1, -2))


def _det(m: Array) -> Array:
    n = m.shape[-1]
    if n == 1:
        return m[:, 0, 0]
    if n == 2:
        return m[:, 0, 0] * m[:, 1, 1] - m[:, 0, 1] * m[:, 1, 0]
    # cofactor expansion along the first row
    total = None
    for j in range(n):
        minor = np.delete(np.delete(m, 0, axis=1), j, axis=2)
        term = m[:, 0, j] * _det(minor)
        if total is None:
            total = term
        else:
            total = total - term if j % 2 else total + term
    assert total is not None
    return total


@_quiet
def determinant(ctx: Any, m: Array) -> Array:
    return _det(np.asarray(m))


@_quiet
def inverse(ctx: Any, m: Array) -> Array:
    """Adjugate over determinant (singular matrices give inf/NaN, as on a GPU)."""
    m = np.asarray(m)
    n = m.shape[-1]
    adj = np.empty_like(m)
    for i in range(n):
        for j in range(n):
            minor = np.delete(np.delete(m, j, axis=1), i, axis=2)
            c = _det(minor)
            adj[:, i, j] = -c if (i + j) % 2 else c
    return adj / _det(m)[:, None, None]


# ----------------------------------------------------------------------------- fragment-only


def ddx(ctx: Any, x: Array) -> Array:
    return ctx.ddx(x)


def ddy(ctx: Any, x: Array) -> Array:
    return ctx.ddy(x)


@_quiet
def fwidth(ctx: Any, x: Array) -> Array:
    return np.abs(ctx.ddx(x)) + np.abs(ctx.ddy(x))


def clip(ctx: Any, x: Array) -> None:
    x = np.asarray(x)
    neg = x < 0
    ctx.discard_lanes(neg if neg.ndim == 1 else np.any(neg, axis=-1))
    return None


@_quiet
def sincos(ctx: Any, a: Array) -> tuple[None, Array, Array]:
    return None, np.sin(a), np.cos(a)


# ----------------------------------------------------------------------------- textures
#
# ``ctx`` calls made here (the LaneContext contract):
#   ctx.sample(sampler, coords, lod=, bias=, dx=, dy=)  coords (L, D) floats, lod/bias (L,),
#       dx/dy (L, D); → (L, 4).  Only shadow forms pass ``compare=`` (the (L,) reference
#       value; the result's first component is the filtered comparison, 0..1) and only
#       texel-offset forms pass ``offset=`` ((L or 1, D) int32, in texels).
#   ctx.fetch(sampler, texel, lod, offset=None)  texel (L, D) int32, lod (L,) int32 → (L, 4)
#   ctx.texture_size(sampler, lod)  lod (L,) int32 → (L or 1, k) int32 as GLSL's textureSize:
#       k = 1 for 1D, 2 for 2D/RECT/CUBE (one face), 3 for 3D
# D is the sampler's coordinate count: 1D 1, 2D 2, RECT 2, 3D 3, CUBE 3 (a direction).

TEXTURE_DIMS = {"1D": 1, "2D": 2, "3D": 3, "CUBE": 3, "RECT": 2}


def _cols(c: Array) -> Array:
    c = np.asarray(c)
    return c[:, None] if c.ndim == 1 else c


def _offset(off: Array, d: int) -> Array:
    o = _cols(np.asarray(off, np.int32))
    return np.broadcast_to(o, (o.shape[0], d)) if o.shape[1] == 1 else o


def _shadow_result(out: Array) -> Array:
    """A depth comparison as Cg returns it: (r, r, r, 1) (GL's LUMINANCE depth mode)."""
    r = np.asarray(out)[:, 0]
    return np.stack([r, r, r, np.ones_like(r)], axis=-1)


def _rect_scale(ctx: Any, sampler: Any, dtype: np.dtype) -> Array:
    size = np.asarray(ctx.texture_size(sampler, np.zeros(1, np.int32)))
    return np.reshape(size, (-1, size.shape[-1]))[:, :2].astype(dtype)


def texture(kind: str, variant: str) -> Callable[..., Array]:
    """The implementation of one texture function (``tex2Dproj`` is ``("2D", "proj")``;
    ``plain`` covers the derivative forms)."""
    d = TEXTURE_DIMS[kind]
    rect = kind == "RECT"

    @_quiet
    def impl(ctx: Any, sampler: Any, c: Array, *rest: Array) -> Array:
        kw: dict[str, Array] = {}
        c = _cols(c)
        extra = list(rest)
        ref: Array | None = None
        if variant == "plain":
            if c.shape[1] == d + 1:
                c, ref = c[:, :d], c[:, d]
            if len(extra) >= 2:  # explicit derivatives
                kw["dx"], kw["dy"] = _cols(extra.pop(0)), _cols(extra.pop(0))
        elif variant == "proj":
            q = c[:, -1:]
            if c.shape[1] == d + 2 and kind == "1D":  # only tex1Dproj's float3 form compares
                ref = c[:, d] / q[:, 0]
            c = c[:, :d] / q
        elif variant in ("lod", "bias"):
            kw[variant] = c[:, 3]
            c = c[:, :d]
        elif variant in ("cmplod", "cmpbias"):
            kw[variant[3:]] = c[:, 3]
            c, ref = c[:, :d], c[:, d]
        if extra:
            kw["offset"] = _offset(extra.pop(0), d)
        if rect:
            scale = _rect_scale(ctx, sampler, c.dtype)
            c = c / scale
            for k in ("dx", "dy"):
                if k in kw:
                    kw[k] = kw[k] / scale
        if ref is not None:
            return _shadow_result(ctx.sample(sampler, c, compare=ref, **kw))
        return ctx.sample(sampler, c, **kw)

    impl.__name__ = f"tex{kind}{'' if variant == 'plain' else variant}"
    return impl


def texture_array(ctx: Any, sampler: Any, c: Array) -> Array:
    """Array textures run on the GPU backend only (the CPU pipeline has no array textures)."""
    from cgpy.core.diagnostics import error

    raise error("E3303", "texture arrays (tex1DARRAY/tex2DARRAY) are not supported by the NumPy "
                "backend yet; render with --backend gpu")  # fmt: skip


def texture_fetch(kind: str) -> Callable[..., Array]:
    d = TEXTURE_DIMS[kind]

    def impl(ctx: Any, sampler: Any, c: Array, *rest: Array) -> Array:
        c = np.asarray(c, np.int32)
        kw = {"offset": _offset(rest[0], d)} if rest else {}
        return ctx.fetch(sampler, c[:, :d], c[:, 3], **kw)

    impl.__name__ = f"tex{kind}fetch"
    return impl


def texture_buffer(ctx: Any, sampler: Any, i: Array) -> Array:
    """``texBUF``: the buffer's texel ``i``.  The runners bind no buffer texture; one without
    a buffer reads (0, 0, 0, 0) on llvmpipe (GL leaves it undefined), and so it does here."""
    i = np.asarray(i, np.int32).reshape(-1, 1)
    if sampler is None:
        return np.zeros((i.shape[0], 4), ctx.float_dtype)
    return ctx.fetch(sampler, i, np.zeros(i.shape[0], np.int32))


def texture_size(kind: str) -> Callable[..., Array]:
    def impl(ctx: Any, sampler: Any, lod: Array) -> Array:
        lod = np.atleast_1d(np.asarray(lod, np.int32))
        size = np.asarray(ctx.texture_size(sampler, lod), np.int32)
        size = np.reshape(size, (-1, size.shape[-1]))
        out = np.zeros((size.shape[0], 3), np.int32)
        out[:, : size.shape[1]] = size
        return out

    impl.__name__ = f"tex{kind}size"
    return impl


def mul(ctx: Any, a: Array, b: Array) -> Array:
    """``mul`` on lane arrays: a matrix is ``(L, R, C)``, a vector ``(L, K)``."""
    a, b = np.asarray(a), np.asarray(b)
    if a.ndim == 3 and b.ndim == 3:
        return mul_mm(ctx, a, b)
    if a.ndim == 3:
        return mul_mv(ctx, a, b)
    return mul_vm(ctx, a, b)


# ----------------------------------------------------------------------------- error scales
#
# ``scale(args, ref)``: the magnitude an operation's float32 rounding errors are relative to
# (``cgpy.stdlib.table.allowed_error`` uses the larger of it and ``|ref|``).

Args = tuple[Array, ...]


def _abs(x: Any) -> Array:
    return np.abs(np.asarray(x, np.float64))


def scale_one(args: Args, ref: Array) -> Array:
    return np.ones(np.shape(ref))


def scale_first(args: Args, ref: Array) -> Array:
    return np.broadcast_to(_abs(args[0]), np.shape(ref))


def scale_fma(args: Args, ref: Array) -> Array:
    a, b, c = _bc(*[_abs(x) for x in args])
    return a * b + c


def scale_lerp(args: Args, ref: Array) -> Array:
    a, b, w = _bc(*[_abs(x) for x in args])
    return a + w * (a + b)


def scale_exp(args: Args, ref: Array) -> Array:
    return _abs(ref) * (1 + _abs(args[0]) * math.log2(math.e))


@_quiet
def scale_pow(args: Args, ref: Array) -> Array:
    x, y = _bc(*[np.asarray(a, np.float64) for a in args])
    t = np.abs(y * np.log2(np.abs(x))) + 2 * np.abs(y)
    return _abs(ref) * (1 + np.where(np.isfinite(t), t, 0))


def scale_dot(args: Args, ref: Array) -> Array:
    a, b = _bc(*[_abs(x) for x in args])
    p = a * b
    return p if p.ndim == 1 else p.sum(axis=-1)


def scale_cross(args: Args, ref: Array) -> Array:
    a, b = np.broadcast_arrays(_abs(args[0]), _abs(args[1]))
    return np.stack(
        [
            a[:, 1] * b[:, 2] + a[:, 2] * b[:, 1],
            a[:, 2] * b[:, 0] + a[:, 0] * b[:, 2],
            a[:, 0] * b[:, 1] + a[:, 1] * b[:, 0],
        ],
        axis=-1,
    )


def scale_distance(args: Args, ref: Array) -> Array:
    s = _abs(args[0]) + _abs(args[1])
    return s if s.ndim == 1 else np.sqrt((s * s).sum(axis=-1))


def _dot_abs(a: Array, b: Array) -> Array:
    d = scale_dot((a, b), np.zeros(1))
    return d if np.ndim(a) == 1 else d[:, None]


def scale_reflect(args: Args, ref: Array) -> Array:
    i, n = _abs(args[0]), _abs(args[1])
    return i + 2 * _dot_abs(i, n) * n


@_quiet
def scale_refract(args: Args, ref: Array) -> Array:
    """Products as usual, plus k = 1 - eta²(1 - (n·i)²): its rounding (≈ 1 + eta² in units
    of ulp(1)) reaches the result through sqrt(k), amplified by 1 / (2 sqrt(k))."""
    i, n, eta = _abs(args[0]), _abs(args[1]), _abs(args[2])
    d = np.asarray(_dot(np.asarray(args[1], np.float64), np.asarray(args[0], np.float64)))
    k = np.abs(1 - eta * eta * (1 - d * d))
    if i.ndim == 2:
        eta, k = eta[:, None], k[:, None]
    return eta * i + (eta * _dot_abs(i, n) + 1 + (1 + eta * eta) / np.sqrt(k)) * n


def scale_lit(args: Args, ref: Array) -> Array:
    n_dot_l, n_dot_h, m = (np.asarray(a, np.float64) for a in args)
    out = np.array(_abs(ref), copy=True)
    z = scale_pow((np.fmax(n_dot_h, 0), m), ref[:, 2])
    out[:, 2] = np.broadcast_to(z, out[:, 2].shape)
    return out


def scale_mul(args: Args, ref: Array) -> Array:
    return mul(None, _abs(args[0]), _abs(args[1]))


def scale_determinant(args: Args, ref: Array) -> Array:
    return np.prod(_abs(args[0]).sum(axis=-1), axis=-1)


@_quiet
def scale_inverse(args: Args, ref: Array) -> Array:
    m = np.asarray(args[0], np.float64)
    bound = scale_determinant(args, ref) / np.abs(_det(m))
    biggest = _abs(ref).max(axis=(-1, -2))
    return np.broadcast_to((bound * biggest)[:, None, None], np.shape(ref))
