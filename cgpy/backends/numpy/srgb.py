"""sRGB framebuffers and textures as a driver converts them: linear → sRGB on write, sRGB → linear
on read, for the NumPy backend's driver models (``cgpy.backends.numpy.driver_models``).

The GL spec's curve (``exact``) is what an exact implementation gives.  llvmpipe computes
neither direction exactly (Mesa 22.3, ``gallivm/lp_bld_format_srgb.c``); the formulas below
reproduce it bit for bit on every value measured (``benchmarks/srgb_probe.py``: all 256 decodes,
4.2 million encodes, llvmpipe LLVM 15.0.6 256 bits, Mesa 22.3.6, on an Intel Xeon):

* **decode** (sampling a ``GL_SRGB8_ALPHA8`` texture): the 8-bit value v as a float, v / (12.6
  · 255) up to v = 15, above it a cubic in v, ``0.3012·(v/255)³ + 0.6935·(v/255)² +
  0.0030·(v/255) + 0.0023``, evaluated in float32 as ``fma(fma(c3, v², c1), v, fma(c2, v², c0))``
  with the coefficients scaled by powers of 1/255: up to 0.0012 off the curve.  Each texel is
  decoded first and then filtered in float (bilinear sampling of the decoded texels in float
  arithmetic is within 6e-8 of llvmpipe's);
* **encode** (writing with ``GL_FRAMEBUFFER_SRGB``): x clamped to [0, 1] (NaN → 0); x·12.92·255
  up to x = 0.0031308, above it ``a·x^0.375 + fma(b, x^0.5, c)`` with a = 0.675·1.0622·255,
  b = 0.325·1.0622·255, c = −0.062·255, where x^0.5 = x·rsqrt(x) and x^0.375 =
  rsqrt(rsqrt(x·x^0.5)) are taken with the CPU's approximate ``rsqrtps``; rounded to nearest
  even.  It puts 7 % of the values one level off the spec's curve.

``rsqrtps`` is the CPU's, not Mesa's: on the Intel Xeon measured it is 1/√ of the midpoint of
the input's interval of 10 mantissa bits (the exponent's parity kept), rounded to 12 bits, for
every one of the 2 × 2^23 mantissas.  Other CPUs (AMD's) have other tables, and their llvmpipe
encodes a few values differently.

Alpha is never converted: it is stored and read as unorm8.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

_F32 = np.float32
_F64 = np.float64

#: the width, in mantissa bits, of the intervals rsqrtps looks up, and of its results
_RSQRT_IN_BITS = 10
_RSQRT_OUT_BITS = 12


def _fma(a: ArrayLike, b: ArrayLike, c: ArrayLike) -> np.ndarray:
    """float32 a·b + c rounded once (the product of two float32 is exact in float64)."""
    product = np.asarray(a, _F64) * np.asarray(b, _F64)
    result: np.ndarray = (product + np.asarray(c, _F64)).astype(_F32)
    return result


def rsqrt_approx(x: np.ndarray) -> np.ndarray:
    """x86 ``rsqrtps`` as the Intel Xeon measured computes it, for positive normal float32 x."""
    x = np.asarray(x, dtype=_F32)
    bits = x.view(np.uint32).astype(np.int64)
    exponent = (bits >> 23) - 127
    k = exponent // 2  # x = m · 4^k with m in [1, 4)
    odd = exponent - 2 * k
    keep = ((1 << _RSQRT_IN_BITS) - 1) << (23 - _RSQRT_IN_BITS)
    lower = (1.0 + (bits & keep) / float(1 << 23)) * 2.0**odd
    middle = lower + 2.0**odd * 2.0 ** -(_RSQRT_IN_BITS + 1)
    frac, e = np.frexp(1.0 / np.sqrt(middle))
    scale = float(1 << (_RSQRT_OUT_BITS + 1))
    result: np.ndarray = (np.ldexp(np.rint(frac * scale) / scale, e) * 2.0 ** (-k)).astype(_F32)
    return result


def llvmpipe_encode(c: np.ndarray) -> np.ndarray:
    """Linear colour components → the 8-bit values llvmpipe writes into an sRGB8 framebuffer."""
    x = np.clip(np.nan_to_num(np.asarray(c, dtype=_F32), nan=0.0, posinf=1.0, neginf=0.0),
                _F32(0), _F32(1)).astype(_F32)  # fmt: skip
    a = _F32(float(_F32(0.675)) * 1.0622 * 255.0)
    b = _F32(float(_F32(0.325)) * 1.0622 * 255.0)
    c0 = _F32(-0.0620) * _F32(255.0)
    linear = x <= _F32(0.0031308)
    safe = np.where(linear, _F32(1), x)  # the curve's branch is not taken there
    x05 = (safe * rsqrt_approx(safe)).astype(_F32)
    x0375 = rsqrt_approx(rsqrt_approx((x05 * safe).astype(_F32)))
    curve = ((a * x0375).astype(_F32) + _fma(b, x05, c0)).astype(_F32)
    y = np.where(linear, (x * (_F32(12.92) * _F32(255.0))).astype(_F32), curve)
    return np.rint(y).astype(np.uint8)


def _llvmpipe_decode_table() -> np.ndarray:
    v = np.arange(256, dtype=_F32)
    c0 = _F32(0.0023)
    c1 = _F32(_F32(0.0030) / _F32(255.0))
    c2 = _F32(_F32(0.6935) / _F32(_F32(255.0) * _F32(255.0)))
    c3 = _F32(_F32(0.3012) / _F32(_F32(_F32(255.0) * _F32(255.0)) * _F32(255.0)))
    v2 = (v * v).astype(_F32)
    cubic = _fma(_fma(c3, v2, c1), v, _fma(c2, v2, c0))
    low = (v * _F32(1.0 / (12.6 * 255.0))).astype(_F32)
    result: np.ndarray = np.where(v <= _F32(15.0), low, cubic).astype(_F32)
    return result


#: llvmpipe's sRGB → linear of the 8-bit values 0..255
LLVMPIPE_DECODE: np.ndarray = _llvmpipe_decode_table()


def exact_encode(c: np.ndarray) -> np.ndarray:
    """Linear → sRGB in [0, 1] (the GL spec's formula, in float64), not rounded."""
    c = np.clip(np.nan_to_num(np.asarray(c, dtype=np.float64)), 0.0, 1.0)
    result: np.ndarray = np.where(c < 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)
    return result


def exact_decode(c: np.ndarray) -> np.ndarray:
    """sRGB [0, 1] → linear (the GL spec's formula, in float64)."""
    c = np.asarray(c, dtype=np.float64)
    result: np.ndarray = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    return result


def encode8(c: np.ndarray, rule: str = "llvmpipe") -> np.ndarray:
    """Linear colour components → the 8-bit values an sRGB8 framebuffer stores (uint8), by a
    driver model's ``srgb`` rule ("llvmpipe" or "exact")."""
    if rule == "llvmpipe":
        return llvmpipe_encode(c)
    return np.rint(exact_encode(c) * 255.0).astype(np.uint8)


def decode8(v: np.ndarray, rule: str = "llvmpipe") -> np.ndarray:
    """8-bit sRGB values → the linear float32 a lookup reads (before filtering)."""
    v = np.asarray(v, dtype=np.uint8)
    if rule == "llvmpipe":
        result: np.ndarray = LLVMPIPE_DECODE[v]
        return result
    return exact_decode(v / 255.0).astype(_F32)
