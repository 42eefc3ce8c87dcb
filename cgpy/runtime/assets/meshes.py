"""Meshes to draw: GLUT's teapot, the lab's square, a sphere, a torus, and Wavefront OBJ files.

A ``Mesh`` is indexed triangles with per-vertex attributes under fixed names (``position``,
``normal``, ``texcoord``, ``tangent``, ``bitangent``, ``color``); which Cg semantic each one
feeds is the runner's business (NVIDIA's attribute aliasing, ``--attribute`` re-routing).

Tangent frames follow one rule everywhere: ``tangent`` is the unit direction of increasing s
(texture coordinate 0) made orthogonal to the normal, and ``bitangent`` is ±N×T, the sign chosen
so that it points the way t increases.  On the lab's square that is T = (1,0,0), B = (0,1,0).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

from cgpy.core.dataclass import dataclass, field
from cgpy.core.diagnostics import error

if TYPE_CHECKING:
    import numpy as np

MESH_ATTRIBUTES = ("position", "normal", "texcoord", "tangent", "bitangent", "color")
BUILTIN_MESHES = ("teapot", "quad", "sphere", "torus")
TEAPOT_SUBDIVISIONS = (4, 8, 16, 32)


@dataclass
class Mesh:
    """Indexed triangles; every attribute array has one row per vertex (float32)."""

    name: str
    positions: np.ndarray  # (N, 3)
    #: (M, 3) uint32; counter-clockwise seen from outside, except the teapot's, which are
    #: clockwise like freeglut's (what a program reading FACE sees on the lab's teapot)
    indices: np.ndarray
    normals: np.ndarray | None = None  # (N, 3)
    texcoords: np.ndarray | None = None  # (N, 2)
    tangents: np.ndarray | None = None  # (N, 3)
    bitangents: np.ndarray | None = None  # (N, 3)
    colors: np.ndarray | None = None  # (N, 4)
    notes: list[str] = field(default_factory=list)

    @property
    def vertex_count(self) -> int:
        return int(self.positions.shape[0])

    @property
    def triangle_count(self) -> int:
        return int(self.indices.shape[0])

    def attribute(self, name: str) -> np.ndarray | None:
        """The array of one of ``MESH_ATTRIBUTES`` (None when the mesh has none)."""
        return {
            "position": self.positions,
            "normal": self.normals,
            "texcoord": self.texcoords,
            "tangent": self.tangents,
            "bitangent": self.bitangents,
            "color": self.colors,
        }[name]

    def attribute_bytes(self, name: str) -> tuple[bytes, int] | None:
        """One of ``MESH_ATTRIBUTES`` as packed float32 bytes and its components per vertex
        (None when the mesh has none): what the GPU runner uploads."""
        data = self.attribute(name)
        if data is None:
            return None
        import numpy as np  # the arrays are NumPy's: it is loaded already

        data = np.ascontiguousarray(data, dtype=np.float32)
        return data.tobytes(), int(data.shape[1])

    def index_bytes(self) -> bytes:
        """The triangles' indices as packed uint32 bytes."""
        import numpy as np

        return np.ascontiguousarray(self.indices, dtype=np.uint32).tobytes()

    def pack(self) -> PackedMesh:
        """The mesh as bytes (``PackedMesh``)."""
        attributes = {}
        for name in MESH_ATTRIBUTES:
            packed = self.attribute_bytes(name)
            if packed is not None:
                attributes[name] = packed
        return PackedMesh(
            self.name, self.vertex_count, self.triangle_count, attributes, self.index_bytes(),
            list(self.notes),
        )  # fmt: skip


class PackedMesh:
    """A mesh as packed bytes: float32 attributes, uint32 triangle indices, which the GPU
    runner uploads as they are (``attribute_bytes``, ``index_bytes``), without NumPy; the
    teapot's are cached on disk (``cgpy.runtime.assets.mesh_cache``).  The arrays of a
    ``Mesh`` (``positions``, ``normals``, ..., ``attribute(name)``) are made on first use."""

    def __init__(
        self,
        name: str,
        vertex_count: int,
        triangle_count: int,
        attributes: dict[str, tuple[bytes, int]],
        indices: bytes,
        notes: list[str] | None = None,
    ) -> None:
        self.name = name
        self.vertex_count = vertex_count
        self.triangle_count = triangle_count
        self.attributes = attributes
        self.indices_data = indices
        self.notes = notes if notes is not None else []
        self._mesh: Mesh | None = None

    def attribute_bytes(self, name: str) -> tuple[bytes, int] | None:
        return self.attributes.get(name)

    def index_bytes(self) -> bytes:
        return self.indices_data

    def unpack(self) -> Mesh:
        """The same mesh with NumPy arrays (made once)."""
        if self._mesh is None:
            import numpy as np

            def array(name: str) -> np.ndarray | None:
                packed = self.attributes.get(name)
                if packed is None:
                    return None
                data, n = packed
                return np.frombuffer(data, np.float32).reshape(-1, n).copy()

            indices = np.frombuffer(self.indices_data, np.uint32).reshape(-1, 3).copy()
            positions = array("position")
            assert positions is not None  # every mesh has positions
            self._mesh = Mesh(
                self.name, positions, indices, array("normal"), array("texcoord"),
                array("tangent"), array("bitangent"), array("color"), self.notes,
            )  # fmt: skip
        return self._mesh

    def attribute(self, name: str) -> np.ndarray | None:
        return self.unpack().attribute(name)

    @property
    def positions(self) -> np.ndarray:
        return self.unpack().positions

    @property
    def indices(self) -> np.ndarray:
        return self.unpack().indices

    @property
    def normals(self) -> np.ndarray | None:
        return self.unpack().normals

    @property
    def texcoords(self) -> np.ndarray | None:
        return self.unpack().texcoords

    @property
    def tangents(self) -> np.ndarray | None:
        return self.unpack().tangents

    @property
    def bitangents(self) -> np.ndarray | None:
        return self.unpack().bitangents

    @property
    def colors(self) -> np.ndarray | None:
        return self.unpack().colors


def _f32(a: np.ndarray) -> np.ndarray:
    import numpy as np

    return np.ascontiguousarray(a, dtype=np.float32)


def _normalize_rows(v: np.ndarray) -> np.ndarray:
    import numpy as np

    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.divide(v, n, out=np.zeros_like(v), where=n > 0)


def _grid_indices(rows: int, cols: int, base: int = 0) -> np.ndarray:
    """Two triangles per grid cell as freeglut orders them: (a, a+cols, a+cols+1), (a, a+cols+1,
    a+1) with a = base + r·cols + c."""
    import numpy as np

    r, c = np.meshgrid(np.arange(rows - 1), np.arange(cols - 1), indexing="ij")
    a = (base + r * cols + c).ravel()
    tri = np.stack([a, a + cols, a + cols + 1, a, a + cols + 1, a + 1], axis=1)
    return tri.reshape(-1, 3).astype(np.uint32)


def _tangent_frame(
    normals: np.ndarray, ds: np.ndarray, dt: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """T = ds made orthogonal to N; B = ±N×T pointing along dt (see the module docstring)."""
    import numpy as np

    n = _normalize_rows(normals.astype(np.float64))
    t = ds - n * np.sum(ds * n, axis=1, keepdims=True)
    t = _normalize_rows(t)
    b = np.cross(n, t)
    sign = np.where(np.sum(b * dt, axis=1) < 0.0, -1.0, 1.0)
    return t, b * sign[:, None]


# ----------------------------------------------------------------------------- the teapot


def _bernstein(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The cubic Bernstein polynomials and their derivatives at x: two (len(x), 4) arrays."""
    import numpy as np

    y = 1.0 - x
    b0 = np.stack([y**3, 3 * x * y**2, 3 * x**2 * y, x**3], axis=1)
    b1 = np.stack([-3 * y**2, 3 * y**2 - 6 * x * y, 6 * x * y - 3 * x**2, 3 * x**2], axis=1)
    return b0, b1


def _quadrant_copies(v: np.ndarray) -> list[np.ndarray]:
    """freeglut's four copies of a patch: as is, then rotated 90°, 180°, 270° about y."""
    import numpy as np

    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    return [
        v,
        np.stack([z, y, -x], axis=-1),
        np.stack([-x, y, -z], axis=-1),
        np.stack([-z, y, x], axis=-1),
    ]


def _mirror_copy(v: np.ndarray) -> np.ndarray:
    """freeglut's second copy of a handle or spout patch: rows reversed, z negated."""

    out = v[::-1].copy()
    out[..., 2] = -out[..., 2]
    return out


def teapot(subdivisions: int = 8, size: float = 1.0) -> Mesh:
    """``glutSolidTeapot(size)`` as freeglut 3.x builds it.

    Each of the 32 patches is evaluated on a ``subdivisions``² grid (freeglut's
    GLUT_SOLID_N_SUBDIV is 8); normals are the cross product of the two partial derivatives
    (∂/∂v × ∂/∂u), with freeglut's fix for the collapsed first rows of the lid and the bottom;
    texture coordinates are (u, v) of the patch, the same on every patch.  The teapot stands
    upright (spout towards +x, lid towards +y), centred on the origin, 1.5·size tall.
    """
    import numpy as np

    from cgpy.runtime.assets import teapot_data  # not needed where the cache has the teapot

    n = subdivisions
    if n < 2:
        raise ValueError("a teapot needs at least 2 subdivisions per patch")
    cp_src = np.asarray(teapot_data.CONTROL_POINTS, dtype=np.float64)
    half = size / 2.0
    # Newell's frame is z up; freeglut's upright frame: x, z - offset, -y, scaled by size / 2
    upright = np.stack(
        [cp_src[:, 0] * half, (cp_src[:, 2] - teapot_data.Z_OFFSET) * half, -cp_src[:, 1] * half],
        axis=1,
    )
    x = np.arange(n, dtype=np.float64) / (n - 1)
    b0, b1 = _bernstein(x)
    uv = np.stack(np.meshgrid(x, x, indexing="ij"), axis=-1).reshape(-1, 2)

    positions: list[np.ndarray] = []
    normals: list[np.ndarray] = []
    du_all: list[np.ndarray] = []
    dv_all: list[np.ndarray] = []
    for p, patch in enumerate(teapot_data.PATCHES):
        cp = upright[list(patch)].reshape(4, 4, 3)  # [i (u), j (v), xyz]
        pos = np.einsum("ui,vj,ijk->uvk", b0, b0, cp)
        d_v = np.einsum("ui,vj,ijk->uvk", b0, b1, cp)  # freeglut's tan1
        d_u = np.einsum("ui,vj,ijk->uvk", b1, b0, cp)  # freeglut's tan2
        nrm = np.cross(d_v, d_u)
        length = np.linalg.norm(nrm, axis=-1, keepdims=True)
        with np.errstate(invalid="ignore", divide="ignore"):
            nrm = nrm / length
        if p == teapot_data.NORMAL_FIX_UP:
            nrm[0] = (0.0, 1.0, 0.0)
        elif p == teapot_data.NORMAL_FIX_DOWN:
            nrm[0] = (0.0, -1.0, 0.0)
        if p < teapot_data.ROTATED_PATCHES:
            copies = zip(
                _quadrant_copies(pos),
                _quadrant_copies(nrm),
                _quadrant_copies(d_u),
                _quadrant_copies(d_v),
                strict=True,
            )
        else:
            # the mirrored copy runs its rows backwards, so ∂/∂u flips sign there
            copies = zip(
                [pos, _mirror_copy(pos)],
                [nrm, _mirror_copy(nrm)],
                [d_u, -_mirror_copy(d_u)],
                [d_v, _mirror_copy(d_v)],
                strict=True,
            )
        for c_pos, c_nrm, c_du, c_dv in copies:
            positions.append(c_pos.reshape(-1, 3))
            normals.append(c_nrm.reshape(-1, 3))
            du_all.append(c_du.reshape(-1, 3))
            dv_all.append(c_dv.reshape(-1, 3))

    count = len(positions)
    pos_a = np.concatenate(positions)
    nrm_a = np.concatenate(normals)
    du_a = np.concatenate(du_all)
    dv_a = np.concatenate(dv_all)
    # where a patch row collapses to a point ∂/∂v vanishes; take the bitangent's sign from the
    # patch's middle vertex (a patch does not change orientation)
    per_patch = n * n
    mid = (n // 2) * n + n // 2
    dv_sign_ref = np.repeat(dv_a[mid::per_patch], per_patch, axis=0)
    degenerate = np.linalg.norm(dv_a, axis=1) < 1e-9 * max(size, 1e-30)
    dv_a = np.where(degenerate[:, None], dv_sign_ref, dv_a)
    tangents, bitangents = _tangent_frame(nrm_a, du_a, dv_a)
    indices = np.concatenate([_grid_indices(n, n, k * per_patch) for k in range(count)])
    return Mesh(
        name="teapot",
        positions=_f32(pos_a),
        indices=indices,
        normals=_f32(nrm_a),
        texcoords=_f32(np.tile(uv, (count, 1))),
        tangents=_f32(tangents),
        bitangents=_f32(bitangents),
    )


# ----------------------------------------------------------------------------- simple shapes


def quad() -> Mesh:
    """The lab's task-6 square, centred on the origin: corners (−½, −½, 0) … (½, ½, 0).

    The handout's square runs from (0,0,0) to (1,1,0); cgpy moves it by (−½, −½, 0) so the
    default camera looks at its middle.  Texture coordinates (0,0) … (1,1); N = (0,0,1),
    T = (1,0,0), B = (0,1,0) at every vertex, as the handout gives them.
    """
    import numpy as np

    corners = np.array([(0, 0), (1, 0), (1, 1), (0, 1)], dtype=np.float64)
    positions = np.column_stack([corners - 0.5, np.zeros(4)])
    return Mesh(
        name="quad",
        positions=_f32(positions),
        indices=np.array([(0, 1, 2), (0, 2, 3)], dtype=np.uint32),
        normals=_f32(np.tile((0.0, 0.0, 1.0), (4, 1))),
        texcoords=_f32(corners),
        tangents=_f32(np.tile((1.0, 0.0, 0.0), (4, 1))),
        bitangents=_f32(np.tile((0.0, 1.0, 0.0), (4, 1))),
    )


def sphere(radius: float = 1.0, slices: int = 64, stacks: int = 32) -> Mesh:
    """A UV sphere about the origin, poles on ±y.

    s runs once around (0 at +z, increasing towards +x), t from the south pole (0) to the north
    pole (1).  Normals, tangents (∂P/∂s) and bitangents are analytic, so they are exact at
    every vertex, the poles included.
    """
    import numpy as np

    s = np.arange(slices + 1, dtype=np.float64) / slices
    t = np.arange(stacks + 1, dtype=np.float64) / stacks
    tt, ss = np.meshgrid(t, s, indexing="ij")  # rows: stacks (t), columns: slices (s)
    phi = 2.0 * math.pi * ss
    theta = math.pi * (1.0 - tt)  # polar angle from +y
    n = np.stack([np.sin(theta) * np.sin(phi), np.cos(theta), np.sin(theta) * np.cos(phi)], -1)
    tangent = np.stack([np.cos(phi), np.zeros_like(phi), -np.sin(phi)], axis=-1)
    bitangent = np.cross(n, tangent)
    return Mesh(
        name="sphere",
        positions=_f32((radius * n).reshape(-1, 3)),
        indices=_grid_indices(stacks + 1, slices + 1)[:, [0, 2, 1]],
        normals=_f32(n.reshape(-1, 3)),
        texcoords=_f32(np.stack([ss, tt], axis=-1).reshape(-1, 2)),
        tangents=_f32(tangent.reshape(-1, 3)),
        bitangents=_f32(bitangent.reshape(-1, 3)),
    )


def torus(major: float = 0.7, minor: float = 0.3, rings: int = 64, sides: int = 32) -> Mesh:
    """A torus about the z axis (like ``glutSolidTorus``), the ring in the x-y plane.

    s runs around the ring (from +x towards +y), t around the tube (from the outside towards
    +z).  Normals, tangents and bitangents are analytic.
    """
    import numpy as np

    s = np.arange(rings + 1, dtype=np.float64) / rings
    t = np.arange(sides + 1, dtype=np.float64) / sides
    tt, ss = np.meshgrid(t, s, indexing="ij")
    a = 2.0 * math.pi * ss
    b = 2.0 * math.pi * tt
    radial = np.stack([np.cos(a), np.sin(a), np.zeros_like(a)], axis=-1)
    up = np.array([0.0, 0.0, 1.0])
    n = radial * np.cos(b)[..., None] + up * np.sin(b)[..., None]
    pos = radial * (major + minor * np.cos(b))[..., None] + up * (minor * np.sin(b))[..., None]
    tangent = np.stack([-np.sin(a), np.cos(a), np.zeros_like(a)], axis=-1)
    bitangent = np.cross(n, tangent)
    return Mesh(
        name="torus",
        positions=_f32(pos.reshape(-1, 3)),
        indices=_grid_indices(sides + 1, rings + 1)[:, [0, 2, 1]],
        normals=_f32(n.reshape(-1, 3)),
        texcoords=_f32(np.stack([ss, tt], axis=-1).reshape(-1, 2)),
        tangents=_f32(tangent.reshape(-1, 3)),
        bitangents=_f32(bitangent.reshape(-1, 3)),
    )


# ----------------------------------------------------------------------------- OBJ files


def vertex_normals(positions: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Smooth normals: the area-weighted sum of the face normals around each vertex."""
    import numpy as np

    p = positions.astype(np.float64)
    a, b, c = p[indices[:, 0]], p[indices[:, 1]], p[indices[:, 2]]
    face = np.cross(b - a, c - a)
    out = np.zeros_like(p)
    for k in range(3):
        np.add.at(out, indices[:, k], face)
    return _normalize_rows(out)


def uv_tangents(
    positions: np.ndarray, normals: np.ndarray, texcoords: np.ndarray, indices: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Per-vertex tangent frames from texture coordinates (the usual per-triangle ∂P/∂s,
    ∂P/∂t solve, accumulated at the vertices, then made orthonormal as the module says)."""
    import numpy as np

    p = positions.astype(np.float64)
    uv = texcoords.astype(np.float64)
    i0, i1, i2 = indices[:, 0], indices[:, 1], indices[:, 2]
    e1, e2 = p[i1] - p[i0], p[i2] - p[i0]
    d1, d2 = uv[i1] - uv[i0], uv[i2] - uv[i0]
    det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    r = np.divide(1.0, det, out=np.zeros_like(det), where=np.abs(det) > 1e-20)[:, None]
    ds = (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) * r
    dt = (e2 * d1[:, 0:1] - e1 * d2[:, 0:1]) * r
    acc_s = np.zeros_like(p)
    acc_t = np.zeros_like(p)
    for k in range(3):
        np.add.at(acc_s, indices[:, k], ds)
        np.add.at(acc_t, indices[:, k], dt)
    # vertices without usable texture coordinates get any tangent perpendicular to N
    n = _normalize_rows(normals.astype(np.float64))
    missing = np.linalg.norm(acc_s, axis=1) < 1e-20
    if np.any(missing):
        helper = np.where(np.abs(n[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
        acc_s[missing] = np.cross(helper, n)[missing]
        acc_t[missing] = np.cross(n, acc_s)[missing]
    return _tangent_frame(n, acc_s, acc_t)


def _obj_index(token: str, count: int, where: str) -> int:
    k = int(token)
    if k < 0:
        k += count
    else:
        k -= 1
    if not 0 <= k < count:
        raise ValueError(f"{where}: index {token} out of range (have {count})")
    return k


#: how many numbers a ``v`` line may have: x y z, x y z w (w is a curve weight, unused here) or
#: x y z r g b (the vertex-colour extension)
_V_COUNTS = (3, 4, 6)


def load_obj(path: str | Path) -> Mesh:
    """A Wavefront OBJ file: ``v`` (optionally with r g b), ``vt``, ``vn`` and ``f`` (polygons
    are fanned into triangles; negative indices count from the end).  Missing normals are
    computed smoothly; tangents always come from the texture coordinates."""
    import numpy as np

    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8", errors="replace")
    except OSError as e:
        raise error("E3001", f"cannot read mesh file '{path}': {e.strerror or e}") from None
    vs: list[list[float]] = []
    vts: list[list[float]] = []
    vns: list[list[float]] = []
    corner_of: dict[tuple[int, int, int], int] = {}
    corners: list[tuple[int, int, int]] = []
    tris: list[tuple[int, int, int]] = []
    try:
        for lineno, raw in enumerate(text.splitlines(), 1):
            line = raw.split("#", 1)[0].split()
            if not line:
                continue
            where = f"{path}:{lineno}"
            tag, args = line[0], line[1:]
            if tag == "v":
                if len(args) not in _V_COUNTS:
                    raise ValueError(
                        f"{where}: a vertex has x y z, x y z w or x y z r g b "
                        f"(3, 4 or 6 numbers); this one has {len(args)}"
                    )
                vs.append([float(a) for a in args])
            elif tag == "vt":
                if not 1 <= len(args) <= 3:
                    raise ValueError(
                        f"{where}: a texture coordinate has u [v [w]] (1 to 3 numbers); "
                        f"this one has {len(args)}"
                    )
                vts.append([float(a) for a in args[:2]] + [0.0] * (2 - len(args[:2])))
            elif tag == "vn":
                if len(args) != 3:
                    raise ValueError(
                        f"{where}: a normal has x y z (3 numbers); this one has {len(args)}"
                    )
                vns.append([float(a) for a in args])
            elif tag == "f":
                face: list[int] = []
                for a in args:
                    parts = (a.split("/") + ["", ""])[:3]
                    v = _obj_index(parts[0], len(vs), where)
                    vt = _obj_index(parts[1], len(vts), where) if parts[1] else -1
                    vn = _obj_index(parts[2], len(vns), where) if parts[2] else -1
                    key = (v, vt, vn)
                    if key not in corner_of:
                        corner_of[key] = len(corners)
                        corners.append(key)
                    face.append(corner_of[key])
                if len(face) < 3:
                    raise ValueError(f"{where}: a face needs at least 3 vertices")
                tris.extend((face[0], face[k], face[k + 1]) for k in range(1, len(face) - 1))
    except ValueError as e:
        raise error("E3002", f"malformed OBJ file: {e}") from None
    if not tris:
        raise error("E3002", f"malformed OBJ file: {path} has no faces")
    key_a = np.array(corners, dtype=np.int64)
    indices = np.array(tris, dtype=np.uint32)
    v_arr = np.array([v[:3] for v in vs], dtype=np.float64)
    positions = v_arr[key_a[:, 0]]
    mesh = Mesh(name=p.name, positions=_f32(positions), indices=indices)
    if all(len(v) >= 6 for v in vs):
        rgb = np.array([v[3:6] for v in vs], dtype=np.float64)[key_a[:, 0]]
        mesh.colors = _f32(np.column_stack([rgb, np.ones(len(rgb))]))
    if vns and np.all(key_a[:, 2] >= 0):
        mesh.normals = _f32(_normalize_rows(np.array(vns, dtype=np.float64)[key_a[:, 2]]))
    else:
        mesh.normals = _f32(vertex_normals(positions, indices))
        if vns:
            mesh.notes.append("some faces have no normals: computed smooth normals for all")
    if vts and np.all(key_a[:, 1] >= 0):
        mesh.texcoords = _f32(np.array(vts, dtype=np.float64)[key_a[:, 1]])
    elif vts:
        mesh.notes.append("some faces have no texture coordinates: none used")
    if mesh.texcoords is not None:
        t, b = uv_tangents(mesh.positions, mesh.normals, mesh.texcoords, indices)
        mesh.tangents, mesh.bitangents = _f32(t), _f32(b)
    return mesh


def load_mesh(spec: str, base_dir: str | Path | None = None, *, subdivisions: int = 8) -> Mesh:
    """A built-in mesh by name (``teapot``, ``quad``, ``sphere``, ``torus``) or an OBJ file
    (relative paths are taken from ``base_dir``)."""
    if spec == "teapot":
        return teapot(subdivisions)
    if spec == "quad":
        return quad()
    if spec == "sphere":
        return sphere()
    if spec == "torus":
        return torus()
    path = Path(spec)
    if base_dir is not None and not path.is_absolute():
        path = Path(base_dir) / path
    if path.suffix.lower() != ".obj":
        raise error(
            "E3006",
            f"unknown mesh '{spec}': expected one of {', '.join(BUILTIN_MESHES)} or a .obj file",
        )
    if not path.is_file():
        raise error("E3001", f"mesh file '{path}' not found")
    return load_obj(path)
