"""SAS / FX Composer semantics: uniforms bound by name from the scene's object, camera and lens.

Effects written for NVIDIA FX Composer (and the NVIDIA Shader Library) declare
``float4x4 wvp : WorldViewProjection;`` and expect the host to fill it.  ``SAS_TABLE`` is the
one table of what cgpy binds; ``sas_value`` gives a semantic's value for one frame.

The matrices come from the lab's set-up (``cgpy.runtime.host.state``): **World** is the
object's turn, ``glRotatef(rotate_y, 0,1,0) · glRotatef(rotate_x, 1,0,0)``; **View** is
``gluLookAt(eye, center, up)``; **Projection** is ``gluPerspective(fov, w/h, near, far)``.
So WorldView is GL's MODELVIEW and WorldViewProjection its MODELVIEW_PROJECTION.  Each is
handed over as ``cgGLSetStateMatrixParameter`` hands a state matrix: row i of the uniform is
row i of the matrix in mathematical order, so ``mul(WorldViewProjection, pos)`` transforms a
column vector as in GL.  ``...Inverse``, ``...Transpose`` and ``...InverseTranspose`` are
``CG_GL_MATRIX_INVERSE`` and the others applied to it.  ``Time`` is the frame's time in seconds
(frame index / fps, 0 for a still picture); ``ViewportPixelSize`` the image's (width, height).

Names match case-insensitively, as FX Composer matches them; ``WorldViewProj``, ``ViewProj``,
the ``...IT`` spellings (``WorldIT``, ``WorldViewIT``, ``ViewIT``) and the Cg Toolkit's GL
names (``ModelView``, ``ModelViewProjection`` and their Inverse/Transpose/InverseTranspose,
``ModelViewProj``) are aliases (``SAS_ALIASES``).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from cgpy.core.dataclass import dataclass
from cgpy.runtime.host import mat4
from cgpy.runtime.host.mat4 import Mat4
from cgpy.runtime.host.state import Camera, Matrix, StateTransform

if TYPE_CHECKING:
    import numpy as np


@dataclass(frozen=True)
class SasFrame:
    """What SAS semantics are computed from: one frame's camera, the image size, the time."""

    camera: Camera
    width: int
    height: int
    time: float = 0.0

    @property
    def world4(self) -> Mat4:
        c = self.camera
        return mat4.mul(
            mat4.rotate(c.rotate_y, 0.0, 1.0, 0.0), mat4.rotate(c.rotate_x, 1.0, 0.0, 0.0)
        )

    @property
    def view4(self) -> Mat4:
        c = self.camera
        return mat4.look_at(c.eye, c.center, c.up)

    @property
    def projection4(self) -> Mat4:
        c = self.camera
        return mat4.perspective(c.fov, self.width / self.height, c.near, c.far)

    @property
    def world(self) -> Matrix:
        return mat4.to_array(self.world4)

    @property
    def view(self) -> Matrix:
        return mat4.to_array(self.view4)

    @property
    def projection(self) -> Matrix:
        return mat4.to_array(self.projection4)


#: the base matrices by SAS name, as products of World, View and Projection
_BASES: dict[str, Callable[[SasFrame], Mat4]] = {
    "World": lambda f: f.world4,
    "View": lambda f: f.view4,
    "Projection": lambda f: f.projection4,
    "WorldView": lambda f: mat4.mul(f.view4, f.world4),
    "ViewProjection": lambda f: mat4.mul(f.projection4, f.view4),
    "WorldViewProjection": lambda f: mat4.product(f.projection4, f.view4, f.world4),
}
_SUFFIXES: dict[str, StateTransform] = {
    "": StateTransform.IDENTITY,
    "Inverse": StateTransform.INVERSE,
    "Transpose": StateTransform.TRANSPOSE,
    "InverseTranspose": StateTransform.INVERSE_TRANSPOSE,
}


@dataclass(frozen=True)
class SasEntry:
    """One bound semantic: its canonical name, what it needs (``float4x4``, ``float``,
    ``float2``) and how it is computed."""

    name: str
    cg_type: str
    #: the value for a frame: flat, row by row
    value: Callable[[SasFrame], tuple[float, ...]]
    how: str


def _matrix(base: str, xform: StateTransform) -> Callable[[SasFrame], tuple[float, ...]]:
    def value(frame: SasFrame) -> tuple[float, ...]:
        m = _BASES[base](frame)
        if xform is StateTransform.INVERSE:
            m = mat4.inverse(m)
        elif xform is StateTransform.TRANSPOSE:
            m = mat4.transpose(m)
        elif xform is StateTransform.INVERSE_TRANSPOSE:
            m = mat4.transpose(mat4.inverse(m))
        return m

    return value


_HOW = {
    "World": "rotate_y about y · rotate_x about x (the object's turn)",
    "View": "gluLookAt(eye, center, up)",
    "Projection": "gluPerspective(fov, width/height, near, far)",
    "WorldView": "View · World (GL's MODELVIEW)",
    "ViewProjection": "Projection · View",
    "WorldViewProjection": "Projection · View · World (GL's MODELVIEW_PROJECTION)",
}

SAS_TABLE: tuple[SasEntry, ...] = (
    *(
        SasEntry(base + suffix, "float4x4", _matrix(base, xform),
                 _HOW[base] + ("" if not suffix else f", {xform.value.lower().replace('_', ' ')}"))
        for base in _BASES
        for suffix, xform in _SUFFIXES.items()
    ),
    SasEntry("Time", "float", lambda f: (float(f.time),),
             "seconds since the first frame: frame index / fps"),
    SasEntry("ViewportPixelSize", "float2", lambda f: (float(f.width), float(f.height)),
             "the image's width and height in pixels"),
)  # fmt: skip

#: other spellings → canonical names
SAS_ALIASES: dict[str, str] = {
    "WorldViewProj": "WorldViewProjection",
    "ViewProj": "ViewProjection",
    "WorldIT": "WorldInverseTranspose",
    "WorldViewIT": "WorldViewInverseTranspose",
    "ViewIT": "ViewInverseTranspose",
    "WorldViewProjInverse": "WorldViewProjectionInverse",
    "ViewProjInverse": "ViewProjectionInverse",
    # the Cg Toolkit's effects name GL's matrices (their hosts bind them with
    # cgGLSetStateMatrixParameter, found by these semantics)
    "ModelView": "WorldView",
    "ModelViewInverse": "WorldViewInverse",
    "ModelViewTranspose": "WorldViewTranspose",
    "ModelViewInverseTranspose": "WorldViewInverseTranspose",
    "ModelViewIT": "WorldViewInverseTranspose",
    "ModelViewProjection": "WorldViewProjection",
    "ModelViewProjectionInverse": "WorldViewProjectionInverse",
    "ModelViewProjectionTranspose": "WorldViewProjectionTranspose",
    "ModelViewProjectionInverseTranspose": "WorldViewProjectionInverseTranspose",
    "ModelViewProj": "WorldViewProjection",
    "InverseModelView": "WorldViewInverse",  # gs_quadnormal.cgfx
    "InverseModelViewProjection": "WorldViewProjectionInverse",
}

_BY_KEY: dict[str, SasEntry] = {e.name.lower(): e for e in SAS_TABLE}
_BY_KEY.update({alias.lower(): _BY_KEY[name.lower()] for alias, name in SAS_ALIASES.items()})


def sas_entry(semantic: str | None) -> SasEntry | None:
    """The table's entry for ``semantic`` (any case, aliases included), or None."""
    if not semantic:
        return None
    return _BY_KEY.get(semantic.strip().lower())


def sas_value(entry: SasEntry, frame: SasFrame) -> np.ndarray:
    """The semantic's value for ``frame``: flat float64, row by row."""
    import numpy as np

    return np.asarray(entry.value(frame), dtype=np.float64)


def markdown_table() -> str:
    """The table as docs/cgfx.md shows it."""
    rows = ["| Semantic | Type | Value |", "| --- | --- | --- |"]
    rows += [f"| `{e.name}` | `{e.cg_type}` | {e.how} |" for e in SAS_TABLE]
    return "\n".join(rows)
