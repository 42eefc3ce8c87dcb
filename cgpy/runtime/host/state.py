"""OpenGL's fixed-function matrix state and what the Cg runtime makes of it.

Matrices here are in mathematical order: ``M @ v`` transforms a column vector, ``M[i]`` is row
i.  The maths is ``cgpy.runtime.host.mat4``'s, on tuples (what ``cgpy run`` on the GPU uploads,
without NumPy); the functions below give it as NumPy (4, 4) float64 arrays, for the NumPy
backend and the tools.  (OpenGL stores the same matrix column by column; the Cg
runtime reads it back and hands the program the matrix such that ``mul(M, v)`` works, so a Cg
uniform's row i is row i here.)

* ``perspective``, ``look_at``, ``rotate``, ``translate``, ``scale``: the published formulas
  of ``gluPerspective``, ``gluLookAt``, ``glRotatef``, ``glTranslatef``, ``glScalef``.
* ``Camera`` and ``GLState``: the lab's ``main.c`` set-up (PROJECTION = gluPerspective,
  MODELVIEW = gluLookAt · glRotatef(rotate_y, 0,1,0) · glRotatef(rotate_x, 1,0,0)).
* ``state_matrix``: ``cgGLSetStateMatrixParameter(p, MATRIX, XFORM)``.
* ``state_semantic_value``: uniforms bound by ARB_vertex_program state names
  (``state.matrix.mvp``, ``state.matrix.modelview.invtrans``, ``state.matrix.projection.row[1]``).
"""

from __future__ import annotations

import math
import re
from enum import Enum
from typing import TYPE_CHECKING, Any

from cgpy.core.dataclass import dataclass, replace
from cgpy.runtime.host import mat4
from cgpy.runtime.host.mat4 import Mat4

if TYPE_CHECKING:
    import numpy as np

    Matrix = np.ndarray
else:
    Matrix = Any


def identity() -> Matrix:
    return mat4.to_array(mat4.IDENTITY)


def perspective(fovy: float, aspect: float, near: float, far: float) -> Matrix:
    """``gluPerspective(fovy, aspect, near, far)``; fovy in degrees."""
    return mat4.to_array(mat4.perspective(fovy, aspect, near, far))


def look_at(eye: tuple[float, ...], center: tuple[float, ...], up: tuple[float, ...]) -> Matrix:
    """``gluLookAt``: the camera at ``eye`` looking at ``center``, ``up`` roughly up."""
    return mat4.to_array(mat4.look_at(eye, center, up))


def rotate(angle: float, x: float, y: float, z: float) -> Matrix:
    """``glRotatef(angle, x, y, z)``: angle in degrees, counter-clockwise about the axis."""
    return mat4.to_array(mat4.rotate(angle, x, y, z))


def translate(x: float, y: float, z: float) -> Matrix:
    return mat4.to_array(mat4.translate(x, y, z))


def scale(x: float, y: float, z: float) -> Matrix:
    return mat4.to_array(mat4.scale(x, y, z))


@dataclass(frozen=True)
class Camera:
    """The lab's camera: where it stands, its lens, and how the object is turned."""

    eye: tuple[float, float, float] = (0.0, 0.0, 4.0)
    center: tuple[float, float, float] = (0.0, 0.0, 0.0)
    up: tuple[float, float, float] = (0.0, 1.0, 0.0)
    fov: float = 45.0
    near: float = 1.0
    far: float = 100.0
    rotate_y: float = 0.0
    rotate_x: float = 0.0

    def problems(self) -> list[tuple[str, str, str]]:
        """(key, value, reason) for each setting gluPerspective/gluLookAt cannot use: a field
        of view outside (0, 180) degrees, a near plane not in front of the camera, a far plane
        not beyond it, the eye on the centre, ``up`` along the view, a number not finite."""
        out: list[tuple[str, str, str]] = []
        numbers = {"fov": self.fov, "near": self.near, "far": self.far,
                   "rotate_y": self.rotate_y, "rotate_x": self.rotate_x}  # fmt: skip
        vectors = {"eye": self.eye, "center": self.center, "up": self.up}
        for key, value in numbers.items():
            if not math.isfinite(value):
                out.append((key, f"{value:g}", "not a finite number"))
        for key, vec in vectors.items():
            if not all(math.isfinite(v) for v in vec):
                out.append((key, _fmt(vec), "not finite"))
        if out:
            return out
        if not 0.0 < self.fov < 180.0:
            out.append((
                "fov", f"{self.fov:g}",
                "the field of view must be between 0 and 180 degrees (both excluded)",
            ))  # fmt: skip
        if self.near <= 0.0:
            out.append((
                "near", f"{self.near:g}",
                "the near plane must be in front of the camera (greater than 0)",
            ))  # fmt: skip
        if self.far <= self.near:
            out.append((
                "far", f"{self.far:g}",
                f"the far plane must be farther than the near plane ({self.near:g})",
            ))  # fmt: skip
        view = mat4.sub(self.center, self.eye)
        if not any(view):
            out.append(("eye", _fmt(self.eye), "the eye is on the centre: it looks nowhere"))
        elif not any(mat4.cross(view, self.up)):
            out.append(("up", _fmt(self.up), "up points along the view direction"))
        return out

    def spun(self, degrees: float) -> Camera:
        """The same camera with the object turned a further ``degrees`` about y (``idle()``)."""
        return replace(self, rotate_y=self.rotate_y + degrees)


def _fmt(vec: tuple[float, ...]) -> str:
    return ",".join(f"{v:g}" for v in vec)


class GLState:
    """The matrices a fixed-function OpenGL context holds when the program is drawn.

    Kept as ``Mat4`` tuples (``modelview4``, ``projection4``, ``texture4``); ``modelview``,
    ``projection``, ``texture`` and ``modelview_projection`` give them as NumPy arrays.  The
    constructor takes either form (or nested lists)."""

    __slots__ = ("modelview4", "projection4", "texture4")

    def __init__(
        self, modelview: Any = None, projection: Any = None, texture: Any = None
    ) -> None:
        self.modelview4: Mat4 = mat4.IDENTITY if modelview is None else mat4.from_rows(modelview)
        self.projection4: Mat4 = (
            mat4.IDENTITY if projection is None else mat4.from_rows(projection)
        )
        self.texture4: tuple[Mat4, ...] = (
            (mat4.IDENTITY,) * 8 if texture is None else tuple(mat4.from_rows(t) for t in texture)
        )

    @classmethod
    def from_camera(cls, camera: Camera, width: int, height: int) -> GLState:
        state = cls()
        state.projection4 = mat4.perspective(camera.fov, width / height, camera.near, camera.far)
        state.modelview4 = mat4.product(
            mat4.look_at(camera.eye, camera.center, camera.up),
            mat4.rotate(camera.rotate_y, 0.0, 1.0, 0.0),
            mat4.rotate(camera.rotate_x, 1.0, 0.0, 0.0),
        )
        return state

    @property
    def modelview(self) -> Matrix:
        return mat4.to_array(self.modelview4)

    @property
    def projection(self) -> Matrix:
        return mat4.to_array(self.projection4)

    @property
    def texture(self) -> tuple[Matrix, ...]:
        return tuple(mat4.to_array(t) for t in self.texture4)

    @property
    def modelview_projection4(self) -> Mat4:
        return mat4.mul(self.projection4, self.modelview4)

    @property
    def modelview_projection(self) -> Matrix:
        return mat4.to_array(self.modelview_projection4)

    def __repr__(self) -> str:
        return f"GLState(modelview={self.modelview4}, projection={self.projection4})"


class StateMatrix(Enum):
    """``CG_GL_*_MATRIX``."""

    MODELVIEW = "MODELVIEW"
    PROJECTION = "PROJECTION"
    TEXTURE = "TEXTURE"
    MODELVIEW_PROJECTION = "MODELVIEW_PROJECTION"


class StateTransform(Enum):
    """``CG_GL_MATRIX_*``."""

    IDENTITY = "IDENTITY"
    TRANSPOSE = "TRANSPOSE"
    INVERSE = "INVERSE"
    INVERSE_TRANSPOSE = "INVERSE_TRANSPOSE"


def _base_matrix(state: GLState, which: StateMatrix, unit: int = 0) -> Mat4:
    if which is StateMatrix.MODELVIEW:
        return state.modelview4
    if which is StateMatrix.PROJECTION:
        return state.projection4
    if which is StateMatrix.TEXTURE:
        return state.texture4[unit]
    return state.modelview_projection4


def _apply(m: Mat4, xform: StateTransform) -> Mat4:
    if xform is StateTransform.TRANSPOSE:
        return mat4.transpose(m)
    if xform is StateTransform.INVERSE:
        return mat4.inverse(m)  # ValueError when singular, as NumPy's LinAlgError is one
    if xform is StateTransform.INVERSE_TRANSPOSE:
        return mat4.transpose(mat4.inverse(m))
    return m


def state_matrix4(state: GLState, which: StateMatrix, xform: StateTransform) -> Mat4:
    """What ``cgGLSetStateMatrixParameter(p, which, xform)`` gives a ``float4x4`` uniform,
    row by row (``state_matrix`` as a ``Mat4``)."""
    return _apply(_base_matrix(state, which), xform)


def state_matrix(state: GLState, which: StateMatrix, xform: StateTransform) -> Matrix:
    """What ``cgGLSetStateMatrixParameter(p, which, xform)`` gives a ``float4x4`` uniform, row
    i of the result being the uniform's row ``M[i]``."""
    return mat4.to_array(state_matrix4(state, which, xform))


def parse_state_binding(text: str) -> tuple[StateMatrix, StateTransform]:
    """``"MODELVIEW:INVERSE_TRANSPOSE"`` → (MODELVIEW, INVERSE_TRANSPOSE).

    Names are case-insensitive; the Cg spellings ``CG_GL_MODELVIEW_MATRIX`` and
    ``CG_GL_MATRIX_INVERSE_TRANSPOSE`` are accepted too.  Raises ``ValueError`` with the valid
    names when the text names neither.
    """
    matrix_text, _, xform_text = text.strip().partition(":")
    m = matrix_text.strip().upper()
    m = m.removeprefix("CG_GL_").removesuffix("_MATRIX")
    x = xform_text.strip().upper() or "IDENTITY"
    x = x.removeprefix("CG_GL_MATRIX_")
    try:
        matrix = StateMatrix(m)
    except ValueError:
        names = ", ".join(s.value for s in StateMatrix)
        raise ValueError(f"unknown state matrix '{matrix_text.strip()}' (one of {names})") from None
    try:
        xform = StateTransform(x)
    except ValueError:
        names = ", ".join(s.value for s in StateTransform)
        raise ValueError(
            f"unknown matrix transform '{xform_text.strip()}' (one of {names})"
        ) from None
    return matrix, xform


# ----------------------------------------------------------------------------- state.matrix.*

_STATE_RE = re.compile(
    r"^state\.matrix\."
    r"(?P<name>modelview|projection|mvp|texture|palette|program)"
    r"(?:\[(?P<unit>\d+)\])?"
    r"(?:\.(?P<mod>inverse|transpose|invtrans))?"
    r"(?:\.row\[(?P<r0>\d+)(?:\.\.(?P<r1>\d+))?\])?$"
)


@dataclass(frozen=True)
class StateReference:
    """A parsed ``state.matrix.*`` binding: which matrix, how it is transformed, which rows."""

    matrix: StateMatrix
    unit: int
    xform: StateTransform
    rows: tuple[int, int]  # first and last row, inclusive


def parse_state_semantic(semantic: str) -> StateReference:
    """``state.matrix.modelview[0].invtrans.row[0..2]`` and the other ARB_vertex_program matrix
    state names.  Raises ``ValueError`` for names cgpy cannot bind (palette and program
    matrices have no meaning without the Cg runtime's matrix stack)."""
    m = _STATE_RE.match(semantic.strip().lower())
    if not m:
        raise ValueError(f"'{semantic}' is not an OpenGL matrix state name")
    name = m.group("name")
    if name in ("palette", "program"):
        raise ValueError(f"'{semantic}': {name} matrices are not supported")
    matrix = {
        "modelview": StateMatrix.MODELVIEW,
        "projection": StateMatrix.PROJECTION,
        "mvp": StateMatrix.MODELVIEW_PROJECTION,
        "texture": StateMatrix.TEXTURE,
    }[name]
    unit = int(m.group("unit") or 0)
    if matrix is StateMatrix.TEXTURE and unit > 7:
        raise ValueError(f"'{semantic}': texture unit {unit} out of range (0..7)")
    if matrix in (StateMatrix.MODELVIEW, StateMatrix.PROJECTION, StateMatrix.MODELVIEW_PROJECTION):
        if unit != 0:
            raise ValueError(f"'{semantic}': only {name}[0] exists")
    xform = {
        None: StateTransform.IDENTITY,
        "inverse": StateTransform.INVERSE,
        "transpose": StateTransform.TRANSPOSE,
        "invtrans": StateTransform.INVERSE_TRANSPOSE,
    }[m.group("mod")]
    if m.group("r0") is None:
        rows = (0, 3)
    else:
        r0 = int(m.group("r0"))
        r1 = int(m.group("r1")) if m.group("r1") is not None else r0
        if not 0 <= r0 <= r1 <= 3:
            raise ValueError(f"'{semantic}': rows must lie in 0..3")
        rows = (r0, r1)
    return StateReference(matrix, unit, xform, rows)


def state_semantic_rows(state: GLState, ref: StateReference) -> tuple[tuple[float, ...], ...]:
    """The rows ``ref`` selects, row i of the matrix first, each of 4 numbers."""
    full = mat4.rows(_apply(_base_matrix(state, ref.matrix, ref.unit), ref.xform))
    return full[ref.rows[0] : ref.rows[1] + 1]


def state_semantic_value(state: GLState, ref: StateReference) -> Matrix:
    """The rows ``ref`` selects, as a (rows, 4) array (row i of the matrix first)."""
    import numpy as np

    return np.array(state_semantic_rows(state, ref), dtype=np.float64).reshape(-1, 4)
