"""The 2×2 fragment quad: lane layout and the derivatives llvmpipe computes over it.

Lane ``4q + k`` of a fragment batch sits at window position (x + (k & 1), y + (k >> 1)) with x
and y even and y up (GL): k = 0 bottom-left, 1 bottom-right, 2 top-left, 3 top-right.  This is
llvmpipe's own quad (its "top" row is memory row y, which for a moderngl framebuffer is GL's
bottom row), so derivatives come out with GL's signs.

Measured on Mesa 22.3 llvmpipe, with ``f = x·y²`` in a fragment shader:

* ``dFdx`` (Cg ``ddx``) is **fine**: each row of the quad gets its own difference,
  lanes 0,1 → v1 − v0 and lanes 2,3 → v3 − v2;
* ``dFdy`` (Cg ``ddy``) likewise per column: lanes 0,2 → v2 − v0 and lanes 1,3 → v3 − v1;
* implicit texture LOD is **per quad**, from lane 0: ∂/∂x = v1 − v0 and ∂/∂y = v2 − v0 for all
  four lanes (``lp_build_packed_ddx_ddy_twocoord``), see ``cgpy.backends.numpy.texture``.
"""

from __future__ import annotations

import numpy as np

LANES = 4
#: (dx, dy) of lane k inside its quad
OFFSETS = np.array([[0, 0], [1, 0], [0, 1], [1, 1]])


def _quads(v: np.ndarray) -> np.ndarray:
    if v.shape[0] % LANES:
        raise ValueError(f"lane count {v.shape[0]} is not a multiple of {LANES}")
    return v.reshape(v.shape[0] // LANES, LANES, *v.shape[1:])


def ddx(v: np.ndarray) -> np.ndarray:
    """Per-row horizontal difference over each quad; a uniform (one lane) has derivative 0."""
    v = np.asarray(v)
    if v.shape[0] == 1:
        return np.zeros_like(v)
    q = _quads(v)
    bottom = q[:, 1] - q[:, 0]
    top = q[:, 3] - q[:, 2]
    return np.stack([bottom, bottom, top, top], axis=1).reshape(v.shape)


def ddy(v: np.ndarray) -> np.ndarray:
    """Per-column vertical difference over each quad; a uniform has derivative 0."""
    v = np.asarray(v)
    if v.shape[0] == 1:
        return np.zeros_like(v)
    q = _quads(v)
    left = q[:, 2] - q[:, 0]
    right = q[:, 3] - q[:, 1]
    return np.stack([left, right, left, right], axis=1).reshape(v.shape)


def coarse_derivatives(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(∂v/∂x, ∂v/∂y) from each quad's lane 0, broadcast to its four lanes (texture LOD)."""
    v = np.asarray(v)
    if v.shape[0] == 1:
        return np.zeros_like(v), np.zeros_like(v)
    q = _quads(v)
    dx = np.repeat(q[:, 1] - q[:, 0], LANES, axis=0)
    dy = np.repeat(q[:, 2] - q[:, 0], LANES, axis=0)
    return dx.reshape(v.shape), dy.reshape(v.shape)


def per_quad(v: np.ndarray) -> np.ndarray:
    """Lane 0's value of each quad, broadcast to the quad (llvmpipe's per-quad LOD decisions)."""
    v = np.asarray(v)
    if v.shape[0] == 1:
        return v
    return np.repeat(_quads(v)[:, 0], LANES, axis=0).reshape(v.shape)
