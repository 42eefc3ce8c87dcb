"""Triangle rasterization with llvmpipe's exact coverage rules, vectorised over triangles and rows.

What llvmpipe does (Mesa ``lp_setup_tri.c`` / ``lp_rast_tri.c``; every rule below was checked by
rendering random triangles, including vertices on pixel centres and on sub-pixel ties, and
comparing coverage pixel for pixel — identical):

* **Snapping.**  Window coordinates are shifted so pixel centres fall on integers
  (``x - 0.5``, in float32), scaled by 2⁸ (8 bits of sub-pixel precision, ``FIXED_ORDER``) and
  rounded to the nearest integer, ties to even (SSE ``cvtps2dq``).
* **Orientation.**  The fixed-point area ``(x0-x1)(y2-y0) - (x2-x0)(y0-y1)`` decides; a negative
  triangle has v0 and v1 swapped; a zero one is dropped.
* **Edge functions.**  For edge i → i+1: ``dcdx = y_i - y_{i+1}``, ``dcdy = x_i - x_{i+1}``,
  ``c = dcdx·x_i - dcdy·y_i``, and a pixel (X, Y) (in 1/256 units, centre-relative) is inside
  when ``c - dcdx·X + dcdy·Y > 0`` for all three edges.
* **Fill rule.**  ``c`` gets +1 (so a centre exactly on the edge is inside) for edges with
  ``dcdx < 0`` ("left" edges) and for horizontal edges with ``dcdy > 0``.  With moderngl's
  framebuffers (``Y_0_BOTTOM``, ``bottom_edge_rule = 0``) memory row 0 is GL's bottom row, so
  the rule that is "top-left" in llvmpipe's memory order is **bottom-left in GL window
  coordinates**: a centre on a shared edge belongs to exactly one of the two triangles.
* **Bounding box.**  ``[min X >> 8, (max X - 1) >> 8]`` and the same for Y, intersected with the
  framebuffer.

Coverage is computed per (triangle, row): each edge turns into an integer bound on the pixel
column, so a row's covered run comes out of three floor divisions, and the fragments are the
runs unrolled.  The integer arithmetic is exactly llvmpipe's, so there is no tolerance anywhere.
"""

from __future__ import annotations

import numpy as np

from cgpy.core.dataclass import dataclass

SUBPIXEL_BITS = 8
SUBPIXEL_ONE = 1 << SUBPIXEL_BITS


@dataclass(frozen=True)
class Setup:
    """Per-triangle raster setup.  ``perm[t]`` is the vertex order the edges use (llvmpipe's
    swap of v0 and v1 for negative triangles); ``front[t]`` is GL's facing (counter-clockwise
    in window coordinates is front).  Only triangles with ``live[t]`` produce fragments."""

    x: np.ndarray
    y: np.ndarray
    perm: np.ndarray
    front: np.ndarray
    live: np.ndarray
    dcdx: np.ndarray
    dcdy: np.ndarray
    c: np.ndarray
    x0: np.ndarray
    x1: np.ndarray
    y0: np.ndarray
    y1: np.ndarray


@dataclass(frozen=True)
class Fragments:
    """Covered pixels in rasterization order: by triangle, then row, then column.  ``values``
    (F, P) holds the screen-space planes handed to ``rasterize`` at the pixel centres."""

    triangle: np.ndarray
    x: np.ndarray
    y: np.ndarray
    values: np.ndarray

    def __len__(self) -> int:
        return len(self.triangle)


def snap(window: np.ndarray) -> np.ndarray:
    """Window coordinates → llvmpipe's fixed point (pixel centres at multiples of 256)."""
    w = np.asarray(window, dtype=np.float32)
    return np.rint((w - np.float32(0.5)) * np.float32(SUBPIXEL_ONE)).astype(np.int64)


def setup(xw: np.ndarray, yw: np.ndarray, width: int, height: int) -> Setup:
    """Set up triangles given their window coordinates (T, 3) (GL's, y up).  Triangles with a
    non-finite window coordinate are not live."""
    finite = np.isfinite(xw).all(axis=1) & np.isfinite(yw).all(axis=1)
    with np.errstate(invalid="ignore"):
        x = np.where(finite[:, None], snap(xw), 0)
        y = np.where(finite[:, None], snap(yw), 0)
    area = (x[:, 0] - x[:, 1]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 0] - y[:, 1])
    perm = np.tile(np.arange(3), (len(x), 1))
    neg = area < 0
    perm[neg] = [1, 0, 2]
    x = np.take_along_axis(x, perm, axis=1)
    y = np.take_along_axis(y, perm, axis=1)

    xn, yn = np.roll(x, -1, axis=1), np.roll(y, -1, axis=1)
    dcdx = y - yn
    dcdy = x - xn
    c = dcdx * x - dcdy * y
    c += (dcdx < 0) | ((dcdx == 0) & (dcdy > 0))

    x0 = np.maximum(x.min(axis=1) >> SUBPIXEL_BITS, 0)
    x1 = np.minimum((x.max(axis=1) - 1) >> SUBPIXEL_BITS, width - 1)
    y0 = np.maximum(y.min(axis=1) >> SUBPIXEL_BITS, 0)
    y1 = np.minimum((y.max(axis=1) - 1) >> SUBPIXEL_BITS, height - 1)
    live = finite & (area != 0) & (x0 <= x1) & (y0 <= y1)
    return Setup(x, y, perm, neg, live, dcdx, dcdy, c, x0, x1, y0, y1)


def rasterize(s: Setup, planes: np.ndarray | None = None, *, max_rows: int = 1 << 20) -> Fragments:
    """Every covered pixel of every live triangle, in triangle order, with the planes
    (K, P, 3) — value = a·x + b·y + c per triangle — evaluated at each pixel centre."""
    if planes is None:
        planes = np.zeros((len(s.live), 0, 3))
    tris = np.nonzero(s.live)[0]
    rows_per_tri = s.y1[tris] - s.y0[tris] + 1
    parts: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
    start = 0
    cum = np.cumsum(rows_per_tri)
    while start < len(tris):
        base = cum[start - 1] if start else 0
        stop = max(int(np.searchsorted(cum, base + max_rows, side="right")), start + 1)
        parts.append(_rasterize_rows(s, planes, tris[start:stop], rows_per_tri[start:stop]))
        start = stop
    if not parts:
        empty = np.zeros(0, dtype=np.int64)
        return Fragments(empty, empty, empty, np.zeros((0, planes.shape[1])))
    return Fragments(*(np.concatenate(p) for p in zip(*parts, strict=True)))


def _rasterize_rows(
    s: Setup, planes: np.ndarray, tris: np.ndarray, nrows: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    row_tri = np.repeat(tris, nrows)
    first = np.cumsum(nrows) - nrows
    py = s.y0[row_tri] + (np.arange(len(row_tri)) - np.repeat(first, nrows))
    lo = s.x0[row_tri].copy()
    hi = s.x1[row_tri].copy()
    for i in range(3):
        a = s.dcdx[row_tri, i] * SUBPIXEL_ONE
        # value at column X: e - a·X, inside when > 0
        e = s.c[row_tri, i] + s.dcdy[row_tri, i] * SUBPIXEL_ONE * py
        pos = a > 0
        neg = a < 0
        safe = np.where(a == 0, 1, a)
        hi = np.where(pos, np.minimum(hi, np.floor_divide(e - 1, safe)), hi)
        lo = np.where(neg, np.maximum(lo, np.floor_divide(-e, -safe) + 1), lo)
        hi = np.where((a == 0) & (e <= 0), lo - 1, hi)
    length = np.maximum(hi - lo + 1, 0)
    total = int(length.sum())
    starts = np.cumsum(length) - length
    offset = np.arange(total) - np.repeat(starts, length)
    # planes: evaluated at each run's first centre, then stepped along the run
    pl = planes[row_tri]
    first_value = pl[..., 0] * (lo + 0.5)[:, None] + pl[..., 1] * (py + 0.5)[:, None] + pl[..., 2]
    values = (
        np.repeat(first_value, length, axis=0)
        + np.repeat(pl[..., 0], length, axis=0) * (offset[:, None])
    )
    return (
        np.repeat(row_tri, length),
        np.repeat(lo, length) + offset,
        np.repeat(py, length),
        values,
    )


def barycentric_planes(xw: np.ndarray, yw: np.ndarray) -> np.ndarray:
    """Screen-space barycentric planes (T, 3, 3): λ_i(x, y) = P[t,i,0]·x + P[t,i,1]·y + P[t,i,2],
    from the unsnapped window coordinates (as llvmpipe's attribute setup uses them)."""
    x = np.asarray(xw, dtype=np.float64)
    y = np.asarray(yw, dtype=np.float64)
    xn, yn = np.roll(x, -1, axis=1), np.roll(y, -1, axis=1)
    xp, yp = np.roll(x, 1, axis=1), np.roll(y, 1, axis=1)
    # λ_i is the edge function of the edge opposite vertex i, normalised
    a = yn - yp
    b = xp - xn
    c = xn * yp - xp * yn
    area = (a[:, 0] * x[:, 0] + b[:, 0] * y[:, 0] + c[:, 0])[:, None]
    area = np.where(area == 0, np.inf, area)
    return np.stack([a / area, b / area, c / area], axis=-1)


def llvmpipe_coefficients(xw: np.ndarray, yw: np.ndarray, values: np.ndarray) -> np.ndarray:
    """llvmpipe's attribute setup (``lp_state_setup.c``, ``init_args`` and ``calc_coef4``), in
    float32 as it runs: (T, 3, D) of (a0, dadx, dady) per triangle and value, for ``values``
    (T, 3, D) at the vertices in edge order (``Setup.perm`` applied) and the unsnapped window
    coordinates ``xw``, ``yw`` (T, 3).  ``a0`` is the value at pixel (0, 0)'s centre, so a
    fragment at pixel (X, Y) reads ``interpolate(coef, X, Y)``.

    The rounding follows llvmpipe's order of operations, which makes its interpolation depend
    on which vertex comes first: where an exact value falls on a texel edge (nearest sampling
    of a texture drawn at a non-integer scale), the side it lands on does.
    """
    f = np.float32
    x = np.asarray(xw, dtype=f)
    y = np.asarray(yw, dtype=f)
    a = np.asarray(values, dtype=f)
    x0c = (x[:, 0] - f(0.5))[:, None]
    y0c = (y[:, 0] - f(0.5))[:, None]
    dx01, dy01 = x[:, 0] - x[:, 1], y[:, 0] - y[:, 1]
    dx20, dy20 = x[:, 2] - x[:, 0], y[:, 2] - y[:, 0]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ooa = f(1) / (dx01 * dy20 - dy01 * dx20)
        dx20o, dy20o = (dx20 * ooa)[:, None], (dy20 * ooa)[:, None]
        dx01o, dy01o = (dx01 * ooa)[:, None], (dy01 * ooa)[:, None]
        da01 = a[:, 0] - a[:, 1]
        da20 = a[:, 2] - a[:, 0]
        dadx = da01 * dy20o - da20 * dy01o
        dady = da20 * dx01o - da01 * dx20o
        a0 = a[:, 0] - (dadx * x0c + dady * y0c)
    return np.stack([a0, dadx, dady], axis=1).astype(f)


def interpolate(coef: np.ndarray, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Values at pixels (``px``, ``py``) from ``llvmpipe_coefficients`` rows ``coef`` (N, 3, D):
    ``fmuladd(dady, y, fmuladd(dadx, x, a0))`` in float32, as llvmpipe's fragment shader
    interpolates (``lp_bld_interp.c``), the multiply-adds fused as x86's FMA does them.  A
    float32 product is exact in float64, so one float64 sum rounded to float32 is the fused
    operation (a double rounding that differs only on exact float32 midpoints)."""
    f64 = np.float64
    x = np.asarray(px, dtype=f64)[:, None]
    y = np.asarray(py, dtype=f64)[:, None]
    with np.errstate(invalid="ignore", over="ignore"):
        first = coef[:, 1] * x  # float32 times float64: float64, exact
        first += coef[:, 0]
        step = coef[:, 2] * y
        step += first.astype(np.float32)
        return step.astype(np.float32)
