"""OpenGL's per-fragment operations after shading, as llvmpipe computes them on RGBA8.

* **Blending** (``blend``): llvmpipe blends an RGBA8 buffer in 8-bit fixed point, not in
  float: the source colour is first written as unorm8 (``to_unorm8``: clamp, ``rint(c·255)``),
  so are the constant colour and every factor, and each product ``x·f/255`` is rounded as
  ``(t + (t >> 8) + 128) >> 8`` with ``t = x·f`` (measured on Mesa 22.3 llvmpipe: this
  predicts 65536 of 65536 SRC_ALPHA/ONE_MINUS_SRC_ALPHA pixels, float blending then rounding
  71.7%; ``tests/test_render_states.py`` checks every factor and equation against the GPU).
  ADD and the subtractions saturate to [0, 255]; MIN and MAX take no factors.
* **Stencil** (``stencil_update``): 8-bit, GL's eight operations, the write mask merging.
* **Colour mask** (``masked``): channels whose mask is off keep the buffer's value.

The order GL runs them in (alpha test, stencil test, depth test, blending, colour mask) is
the pipeline's (``cgpy.runtime.cpu.pipeline``).
"""

from __future__ import annotations

import numpy as np

from cgpy.runtime.host.render_state import (
    BlendEquation,
    BlendFactor,
    RenderState,
    StencilOp,
)

STENCIL_MAX = 0xFF


def to_unorm8(c: np.ndarray) -> np.ndarray:
    """Float colour → unorm8 as int64 (NaN → 0, clamp, ``rint(c·255)`` in float32)."""
    scaled = np.asarray(c, dtype=np.float32) * np.float32(255)
    scaled = np.fmin(np.fmax(scaled, np.float32(0)), np.float32(255))
    return np.rint(scaled).astype(np.int64)


def mul8(x: np.ndarray, f: np.ndarray) -> np.ndarray:
    """``x·f/255`` of two unorm8 values, rounded as llvmpipe rounds it."""
    t = x * f
    return (t + (t >> 8) + 128) >> 8


def _factor(
    factor: BlendFactor, s: np.ndarray, d: np.ndarray, k: np.ndarray, alpha: bool
) -> np.ndarray:
    """One factor (N, 3) for the colour channels or (N, 1) for alpha, unorm8."""
    cols = slice(3, 4) if alpha else slice(0, 3)
    n = len(s)
    width = 1 if alpha else 3
    if factor is BlendFactor.ZERO:
        return np.zeros((n, width), dtype=np.int64)
    if factor is BlendFactor.ONE:
        return np.full((n, width), 255, dtype=np.int64)
    if factor is BlendFactor.SRC_ALPHA_SATURATE:
        if alpha:
            return np.full((n, 1), 255, dtype=np.int64)
        return np.repeat(np.minimum(s[:, 3:4], 255 - d[:, 3:4]), 3, axis=1)
    source = {
        BlendFactor.SRC_COLOR: (s, cols),
        BlendFactor.ONE_MINUS_SRC_COLOR: (s, cols),
        BlendFactor.DST_COLOR: (d, cols),
        BlendFactor.ONE_MINUS_DST_COLOR: (d, cols),
        BlendFactor.SRC_ALPHA: (s, slice(3, 4)),
        BlendFactor.ONE_MINUS_SRC_ALPHA: (s, slice(3, 4)),
        BlendFactor.DST_ALPHA: (d, slice(3, 4)),
        BlendFactor.ONE_MINUS_DST_ALPHA: (d, slice(3, 4)),
        BlendFactor.CONSTANT_COLOR: (k, cols),
        BlendFactor.ONE_MINUS_CONSTANT_COLOR: (k, cols),
        BlendFactor.CONSTANT_ALPHA: (k, slice(3, 4)),
        BlendFactor.ONE_MINUS_CONSTANT_ALPHA: (k, slice(3, 4)),
    }
    array, which = source[factor]
    value = np.broadcast_to(array[:, which], (n, width))
    if factor.name.startswith("ONE_MINUS"):
        value = 255 - value
    return np.asarray(value, dtype=np.int64)


def _combine(eq: BlendEquation, s: np.ndarray, d: np.ndarray, fs: np.ndarray,
             fd: np.ndarray) -> np.ndarray:  # fmt: skip
    if eq is BlendEquation.MIN:
        return np.minimum(s, d)
    if eq is BlendEquation.MAX:
        return np.maximum(s, d)
    a, b = mul8(s, fs), mul8(d, fd)
    if eq is BlendEquation.ADD:
        return np.minimum(a + b, 255)
    if eq is BlendEquation.SUBTRACT:
        return np.maximum(a - b, 0)
    return np.maximum(b - a, 0)


def blend(state: RenderState, source: np.ndarray, dest8: np.ndarray) -> np.ndarray:
    """The blended RGBA8 (N, 4) uint8 of float sources (N, 4) over the buffer's RGBA8."""
    s = to_unorm8(source)
    d = np.asarray(dest8, dtype=np.int64)
    k = np.broadcast_to(to_unorm8(np.asarray(state.blend_color, dtype=np.float32)), s.shape)
    out = np.empty_like(s)
    for cols, eq, src, dst, alpha in (
        (slice(0, 3), state.blend_equation_rgb, state.blend_src_rgb, state.blend_dst_rgb, False),
        (slice(3, 4), state.blend_equation_alpha, state.blend_src_alpha, state.blend_dst_alpha,
         True),
    ):  # fmt: skip
        fs, fd = _factor(src, s, d, k, alpha), _factor(dst, s, d, k, alpha)
        out[:, cols] = _combine(eq, s[:, cols], d[:, cols], fs, fd)
    return out.astype(np.uint8)


def masked(state: RenderState, new8: np.ndarray, old8: np.ndarray) -> np.ndarray:
    """``new8`` where the colour mask lets a channel through, ``old8`` elsewhere."""
    mask = np.asarray(state.color_mask, dtype=bool)
    return np.where(mask, new8, old8).astype(np.uint8)


def stencil_update(op: StencilOp, old: np.ndarray, ref: int, write_mask: int) -> np.ndarray:
    """The stencil values after ``op`` on ``old`` (int64, 0..255), through the write mask."""
    if op is StencilOp.KEEP:
        return old
    if op is StencilOp.ZERO:
        new = np.zeros_like(old)
    elif op is StencilOp.REPLACE:
        new = np.full_like(old, ref & STENCIL_MAX)
    elif op is StencilOp.INCR:
        new = np.minimum(old + 1, STENCIL_MAX)
    elif op is StencilOp.DECR:
        new = np.maximum(old - 1, 0)
    elif op is StencilOp.INVERT:
        new = ~old & STENCIL_MAX
    elif op is StencilOp.INCR_WRAP:
        new = (old + 1) & STENCIL_MAX
    else:
        new = (old - 1) & STENCIL_MAX
    wm = write_mask & STENCIL_MAX
    return (old & ~wm) | (new & wm)
