"""A geometry program on the NumPy backend: one lane per primitive, strips assembled after.

The program runs once over all primitives at once (lanes, as vertices are lanes of a vertex
program).  ``emitVertex`` records the execution mask and the values under it; ``restartStrip``
records the mask alone (``LaneContext.emit_vertex``/``restart_strip``, in program order).
``assemble`` then replays the records for every lane together: each lane keeps its own strip
(the last two vertices it emitted since its last restart) and count, so a vertex completes a
triangle of its lane's strip exactly where GL's strip assembly would.  Like gp4gp's
VERTICES_OUT and GLSL's ``max_vertices``, vertices past ``max_vertices`` are dropped.

Triangle strips wind as GL's do: triangle i of a strip is (i, i+1, i+2) for even i and
(i+1, i, i+2) for odd i.  The output is a list of vertices (one row per emitted vertex, each
attribute padded to vec4 with (0, 0, 0, 1), COLOR clamped as a vertex program's) and, per
output primitive, its vertex indices in emission order across primitives, which is the order
the GPU rasterises them in.
"""

from __future__ import annotations

import numpy as np

from cgpy.backends.numpy.runtime import Mask
from cgpy.core.dataclass import dataclass

#: vertices per output primitive
OUTPUT_VERTICES = {"POINT_OUT": 1, "LINE_OUT": 2, "TRIANGLE_OUT": 3}


@dataclass
class GeometryOutput:
    """What a geometry program emitted for a batch of primitives."""

    #: per emitted vertex (V rows): ``"POSITION"``, ``"COLOR0"``, ... → (V, 4)
    vertices: dict[str, np.ndarray]
    #: (P, k) indices into the vertices: the points, line segments or triangles, in order
    primitives: np.ndarray
    #: (P,) the input primitive (lane) each output primitive came from
    source: np.ndarray


def _lanes(mask: Mask, n: int) -> np.ndarray:
    if mask is None:
        return np.ones(n, bool)
    if mask is False:
        return np.zeros(n, bool)
    return np.broadcast_to(np.asarray(mask, bool), (n,))


def assemble(
    records: list[tuple[Mask, dict[str, np.ndarray] | None]],
    n: int,
    output: str,
    max_vertices: int,
    dtype: np.dtype,
) -> GeometryOutput:
    """Replay the emission ``records`` of ``n`` lanes into vertices and output primitives."""
    k = OUTPUT_VERTICES[output]
    # POSITION always: a vertex emitted without one has the unwritten (0, 0, 0, 1)
    keys = sorted({"POSITION"} | {b for _, v in records if v is not None for b in v})
    count = np.zeros(n, np.int64)  # vertices emitted so far per lane
    strip = np.zeros(n, np.int64)  # vertices in the lane's current strip
    prev1 = np.full(n, -1, np.int64)  # the lane's last two vertices (global indices)
    prev2 = np.full(n, -1, np.int64)
    chunks: dict[str, list[np.ndarray]] = {b: [] for b in keys}
    prims: list[np.ndarray] = []
    sources: list[np.ndarray] = []
    order: list[np.ndarray] = []  # per primitive: (lane, record) to sort by lane first
    total = 0
    for r, (mask, values) in enumerate(records):
        active = _lanes(mask, n)
        if values is None:  # restartStrip
            strip[active] = 0
            continue
        active = active & (count < max_vertices)
        lanes = np.nonzero(active)[0]
        if not len(lanes):
            continue
        ids = total + np.arange(len(lanes))
        total += len(lanes)
        for b in keys:
            v = values.get(b)
            if v is None:
                block = np.zeros((len(lanes), 4), dtype)
                block[:, 3] = 1
            else:
                block = np.broadcast_to(v, (n, 4))[lanes]
            chunks[b].append(np.asarray(block, dtype))
        pos = strip[lanes]
        if k == 1:
            done = np.ones(len(lanes), bool)
            prim = ids[:, None]
        elif k == 2:
            done = pos >= 1
            prim = np.stack([prev1[lanes], ids], axis=1)
        else:
            done = pos >= 2
            odd = (pos % 2) == 1
            a = np.where(odd, prev1[lanes], prev2[lanes])
            second = np.where(odd, prev2[lanes], prev1[lanes])
            prim = np.stack([a, second, ids], axis=1)
        prims.append(prim[done])
        sources.append(lanes[done])
        order.append(np.full(int(done.sum()), r))
        prev2[lanes] = prev1[lanes]
        prev1[lanes] = ids
        strip[lanes] += 1
        count[lanes] += 1
    vertices = {
        b: (np.concatenate(c) if c else np.zeros((0, 4), dtype)) for b, c in chunks.items()
    }
    if prims:
        p = np.concatenate(prims)
        src = np.concatenate(sources)
        rec = np.concatenate(order)
        # the GPU rasterises primitive 0's output, then primitive 1's, ...
        sort = np.lexsort((rec, src))
        p, src = p[sort], src[sort]
    else:
        p, src = np.zeros((0, k), np.int64), np.zeros(0, np.int64)
    return GeometryOutput(vertices, p, src)
