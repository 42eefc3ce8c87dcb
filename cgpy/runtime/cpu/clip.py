"""Clipping of triangles against GL's view volume, the way Mesa's draw module (llvmpipe) does it.

llvmpipe clips every triangle that leaves the view volume against all six planes
(-w ≤ x, y, z ≤ w) before rasterization; with a depth buffer bound it uses no guard band.
Measured: rasterizing the clipped polygons, snapped as llvmpipe snaps, reproduces its coverage
exactly (tests/test_cpu_pipeline.py), while a guard band that only scissors x and y gives a few
pixels of difference along the screen border, where the clipper's new vertices move the edges by
a fraction of a sub-pixel.

The algorithm is Sutherland–Hodgman in the draw module's order: planes in the order below, each
polygon walked from its first vertex, a new vertex interpolated from the *outside* vertex towards
the inside one (so a shared edge is cut at the same point from both sides), and the result fanned
as (v[i-1], v[i], v[0]).  Every quantity a vertex carries (clip position and varyings) is
interpolated linearly in clip space, which is what makes the varyings perspective-correct.
"""

from __future__ import annotations

import numpy as np

from cgpy.core.dataclass import dataclass

#: (a, b, c, d): a point is inside when a·x + b·y + c·z + d·w ≥ 0.  Mesa's plane order.
PLANES = np.array(
    [
        [-1.0, 0.0, 0.0, 1.0],  # x ≤ w
        [1.0, 0.0, 0.0, 1.0],  # x ≥ -w
        [0.0, -1.0, 0.0, 1.0],  # y ≤ w
        [0.0, 1.0, 0.0, 1.0],  # y ≥ -w
        [0.0, 0.0, 1.0, 1.0],  # z ≥ -w (near)
        [0.0, 0.0, -1.0, 1.0],  # z ≤ w (far)
    ]
)

#: a triangle clipped by k planes has at most 3 + k vertices
MAX_POLYGON = 3 + len(PLANES)


@dataclass(frozen=True)
class ClippedTriangles:
    """Triangles after clipping: ``vertices[k, j]`` is vertex j of triangle k (clip position in
    components 0..3, then whatever else the caller packed), ``source[k]`` the input triangle it
    came from.  Triangles come in input order, so GL's submission order is kept."""

    vertices: np.ndarray
    source: np.ndarray


def outcodes(position: np.ndarray) -> np.ndarray:
    """Bit p set where a clip-space position (N, 4) lies outside plane p."""
    dist = position @ PLANES.T
    return (np.signbit(dist).astype(np.uint8) << np.arange(len(PLANES), dtype=np.uint8)).sum(
        axis=-1, dtype=np.uint8
    )


def clip_triangles(vertices: np.ndarray) -> ClippedTriangles:
    """Clip triangles (T, 3, D), clip position first, against the view volume.

    Triangles wholly inside pass unchanged; those wholly outside one plane vanish, and so do
    those with a NaN in a position, or whose clipping creates one from an infinity (llvmpipe
    draws nothing for them, measured); the rest
    are clipped and fanned.  The result keeps the input order (sub-triangles replace their
    source).
    """
    vertices = np.asarray(vertices, dtype=np.float64)
    count = vertices.shape[0]
    finite = ~np.isnan(vertices[..., :4]).any(axis=(1, 2))
    with np.errstate(invalid="ignore"):
        codes = outcodes(vertices[..., :4].reshape(-1, 4)).reshape(count, 3)
    union = codes[:, 0] | codes[:, 1] | codes[:, 2]
    common = codes[:, 0] & codes[:, 1] & codes[:, 2]
    inside = (union == 0) & finite
    partial = (union != 0) & (common == 0) & finite

    kept = np.nonzero(inside)[0]
    parts = [(vertices[kept], kept, np.zeros(len(kept), dtype=np.int64))]
    crossing = np.nonzero(partial)[0]
    if len(crossing):
        with np.errstate(invalid="ignore", over="ignore"):
            fans, source, sub = _clip_and_fan(vertices[crossing], union[crossing])
        parts.append((fans, crossing[source], sub))

    tris = np.concatenate([p[0] for p in parts])
    src = np.concatenate([p[1] for p in parts])
    sub = np.concatenate([p[2] for p in parts])
    # an infinite coordinate makes the clipper's new vertices NaN: llvmpipe then draws nothing
    ok = ~np.isnan(tris[..., :4]).any(axis=(1, 2))
    tris, src, sub = tris[ok], src[ok], sub[ok]
    order = np.lexsort((sub, src))
    return ClippedTriangles(vertices=tris[order], source=src[order])


def _clip_and_fan(
    vertices: np.ndarray, masks: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Clip polygons against the planes in their masks; fan them into triangles."""
    k, _, d = vertices.shape
    poly = np.zeros((k, MAX_POLYGON, d))
    poly[:, :3] = vertices
    n = np.full(k, 3, dtype=np.int64)
    for p, plane in enumerate(PLANES):
        rows = np.nonzero((masks >> p) & 1)[0]
        if len(rows):
            poly[rows], n[rows] = _clip_polygons(poly[rows], n[rows], plane)

    fan_count = np.maximum(n - 2, 0)
    source = np.repeat(np.arange(k), fan_count)
    first = np.cumsum(fan_count) - fan_count
    i = np.arange(len(source)) - np.repeat(first, fan_count) + 2
    tris = np.stack([poly[source, i - 1], poly[source, i], poly[source, 0]], axis=1)
    return tris, source, i - 2


def _clip_polygons(
    poly: np.ndarray, n: np.ndarray, plane: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """One Sutherland–Hodgman pass over polygons (K, M, D) with vertex counts n, vectorised."""
    k, m, d = poly.shape
    slots = np.arange(m)
    valid = slots[None, :] < n[:, None]
    dist = poly[..., :4] @ plane
    nxt = np.where(slots[None, :] + 1 < n[:, None], slots[None, :] + 1, 0)
    cur = poly
    after = np.take_along_axis(poly, nxt[..., None], axis=1)
    d_cur = dist
    d_after = np.take_along_axis(dist, nxt, axis=1)

    keep_cur = valid & ~np.signbit(d_cur)
    crosses = valid & (np.signbit(d_cur) != np.signbit(d_after))
    # interpolate from the outside end towards the inside end, as the draw module does
    out_is_after = np.signbit(d_after)
    d_out = np.where(out_is_after, d_after, d_cur)
    d_in = np.where(out_is_after, d_cur, d_after)
    denom = np.where(crosses, d_out - d_in, 1.0)
    t = np.where(crosses, d_out / denom, 0.0)[..., None]
    v_out = np.where(out_is_after[..., None], after, cur)
    v_in = np.where(out_is_after[..., None], cur, after)
    new = v_out + t * (v_in - v_out)

    candidates = np.stack([cur, new], axis=2).reshape(k, 2 * m, d)
    keep = np.stack([keep_cur, crosses], axis=2).reshape(k, 2 * m)
    order = np.argsort(~keep, axis=1, kind="stable")[:, :m]
    out = np.take_along_axis(candidates, order[..., None], axis=1)
    return out, np.minimum(keep.sum(axis=1), m)
