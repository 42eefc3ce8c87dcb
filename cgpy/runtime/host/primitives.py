"""How a triangle mesh feeds a geometry program (the primitives it is drawn as) and
tessellation programs (``patch_indices``: patches of N consecutive indices).

The lab's meshes are indexed triangles.  A geometry program names the primitive it takes, and
both runners assemble the same ones from the mesh's triangles (GL's vertex order for each):

``POINT``         every index of the triangle list, in order (GL_POINTS)
``LINE``          each triangle's three edges a-b, b-c, c-a (GL_LINES)
``LINE_ADJ``      each edge with the triangle's third vertex on both sides: c, a, b, c
``TRIANGLE``      the triangles as they are (GL_TRIANGLES)
``TRIANGLE_ADJ``  each triangle with, across each edge, the far vertex of the triangle that
                  shares that edge (the triangle's own opposite vertex where none does):
                  v0, adj01, v1, adj12, v2, adj20 (GL_TRIANGLES_ADJACENCY)
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from cgpy.core.diagnostics import error

if TYPE_CHECKING:
    import numpy as np

#: input primitive → (moderngl mode name, vertices per primitive)
MODES: dict[str, tuple[str, int]] = {
    "POINT": ("POINTS", 1),
    "LINE": ("LINES", 2),
    "LINE_ADJ": ("LINES_ADJACENCY", 4),
    "TRIANGLE": ("TRIANGLES", 3),
    "TRIANGLE_ADJ": ("TRIANGLES_ADJACENCY", 6),
}


def primitive_indices(indices: np.ndarray, primitive: str) -> np.ndarray:
    """(n_primitives, vertices) int64 indices into the mesh's vertices for ``primitive``."""
    import numpy as np

    tris = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
    if primitive == "POINT":
        return tris.reshape(-1, 1)
    if primitive == "LINE":
        return np.stack([a, b, b, c, c, a], axis=1).reshape(-1, 2)
    if primitive == "LINE_ADJ":
        return np.stack([c, a, b, c, a, b, c, a, b, c, a, b], axis=1).reshape(-1, 4)
    if primitive == "TRIANGLE":
        return tris
    if primitive == "TRIANGLE_ADJ":
        return _adjacency(tris)
    raise ValueError(f"unknown primitive {primitive!r}")


def patch_indices(indices: np.ndarray, size: int) -> np.ndarray:
    """Patches of ``size`` control points: consecutive indices of the triangle list (PATCH_3
    patches are the mesh's triangles), the incomplete last patch dropped."""
    import numpy as np

    flat = np.asarray(indices, dtype=np.int64).reshape(-1)
    return flat[: len(flat) - len(flat) % size].reshape(-1, size)


def stages_problem(vertex: Any) -> None:
    """The stages a vertex program is followed by must make a pipeline the runners draw:
    tessellation needs both programs, and a geometry program does not follow them here."""
    tc, te, g = vertex.tess_control, vertex.tess_eval, vertex.geometry
    if (tc is None) != (te is None):
        raise error(
            "E2107",
            "tessellation needs a control and an evaluation program (--tess-control and "
            "--tess-eval)",
        )
    if tc is not None and g is not None:
        raise error(
            "E2108",
            "cgpy's runners draw a geometry program or tessellation programs, not both",
        )


def _adjacency(tris: np.ndarray) -> np.ndarray:
    import numpy as np

    far: dict[tuple[int, int], int] = {}
    for t in tris.tolist():
        for k in range(3):
            u, v, w = t[k], t[(k + 1) % 3], t[(k + 2) % 3]
            far[(u, v)] = w  # the triangle on the other side walks the edge as (v, u)
    out = np.empty((len(tris), 6), dtype=np.int64)
    for i, t in enumerate(tris.tolist()):
        for k in range(3):
            u, v, w = t[k], t[(k + 1) % 3], t[(k + 2) % 3]
            out[i, 2 * k] = u
            out[i, 2 * k + 1] = far.get((v, u), w)
    return out
