"""4×4 matrices in plain Python: the one implementation of the host's matrix maths.

A ``Mat4`` is a tuple of 16 floats, row by row (``m[4 * i + j]`` is row i, column j), in
mathematical order: ``mul(M, v)`` transforms a column vector.  ``cgpy run`` on the GPU needs
a handful of these per frame (gluPerspective, gluLookAt, glRotatef, products, an inverse) and
uploads them as float32 bytes; computing them here keeps NumPy's import (~100 ms) off that
path.  ``cgpy.runtime.host.state`` builds its NumPy arrays from these (``to_array``), so the
NumPy backend reads the same numbers.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

Mat4 = tuple[float, ...]
Vec3 = tuple[float, float, float]

IDENTITY: Mat4 = (
    1.0, 0.0, 0.0, 0.0,
    0.0, 1.0, 0.0, 0.0,
    0.0, 0.0, 1.0, 0.0,
    0.0, 0.0, 0.0, 1.0,
)  # fmt: skip


def from_rows(rows: Any) -> Mat4:
    """A ``Mat4`` from 4 rows of 4 numbers: nested sequences, a (4, 4) array, or a flat 16."""
    if isinstance(rows, tuple) and len(rows) == 16 and not isinstance(rows[0], Sequence):
        return tuple(float(x) for x in rows)
    flat = tuple(float(x) for row in rows for x in row)
    if len(flat) != 16:
        raise ValueError(f"a 4x4 matrix has 16 numbers, not {len(flat)}")
    return flat


def to_array(m: Mat4) -> Any:
    """The matrix as a NumPy (4, 4) float64 array (imports NumPy)."""
    import numpy as np

    return np.array(m, dtype=np.float64).reshape(4, 4)


def rows(m: Mat4) -> tuple[tuple[float, ...], ...]:
    return (m[0:4], m[4:8], m[8:12], m[12:16])


def mul(a: Mat4, b: Mat4) -> Mat4:
    """The product ``a · b``."""
    return tuple(
        a[r] * b[c] + a[r + 1] * b[4 + c] + a[r + 2] * b[8 + c] + a[r + 3] * b[12 + c]
        for r in (0, 4, 8, 12)
        for c in (0, 1, 2, 3)
    )


def product(*ms: Mat4) -> Mat4:
    """``ms[0] · ms[1] · ...``, left to right."""
    out = ms[0]
    for m in ms[1:]:
        out = mul(out, m)
    return out


def transpose(m: Mat4) -> Mat4:
    return tuple(m[4 * r + c] for c in range(4) for r in range(4))


def inverse(m: Mat4) -> Mat4:
    """The inverse, by Gauss-Jordan elimination with partial pivoting (the row with the
    largest magnitude in each column, as LAPACK's LU does); ``ValueError`` when singular."""
    a = [list(m[4 * r : 4 * r + 4]) + [1.0 if c == r else 0.0 for c in range(4)] for r in range(4)]
    for col in range(4):
        pivot = max(range(col, 4), key=lambda r: abs(a[r][col]))
        if a[pivot][col] == 0.0:
            raise ValueError("the matrix is singular")
        a[col], a[pivot] = a[pivot], a[col]
        lead = a[col]
        p = lead[col]
        for k in range(8):
            lead[k] /= p
        for r in range(4):
            if r != col:
                row = a[r]
                f = row[col]
                if f != 0.0:
                    for k in range(8):
                        row[k] -= f * lead[k]
    return tuple(a[r][4 + c] for r in range(4) for c in range(4))


def transform(m: Mat4, v: Sequence[float]) -> tuple[float, float, float, float]:
    """``m · v`` for a 4-vector."""
    x, y, z, w = v
    return tuple(  # type: ignore[return-value]
        m[r] * x + m[r + 1] * y + m[r + 2] * z + m[r + 3] * w for r in (0, 4, 8, 12)
    )


# ----------------------------------------------------------------------------- vectors


def sub(a: Sequence[float], b: Sequence[float]) -> Vec3:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a: Sequence[float], b: Sequence[float]) -> Vec3:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a: Iterable[float], b: Iterable[float]) -> float:
    return sum(x * y for x, y in zip(a, b, strict=True))


def length(v: Sequence[float]) -> float:
    return math.sqrt(dot(v, v))


def normalized(v: Sequence[float]) -> Vec3:
    n = length(v)
    return (v[0] / n, v[1] / n, v[2] / n)


# ----------------------------------------------------------------------------- GL and GLU


def perspective(fovy: float, aspect: float, near: float, far: float) -> Mat4:
    """``gluPerspective(fovy, aspect, near, far)``; fovy in degrees."""
    f = 1.0 / math.tan(math.radians(fovy) / 2.0)
    return (
        f / aspect, 0.0, 0.0, 0.0,
        0.0, f, 0.0, 0.0,
        0.0, 0.0, (far + near) / (near - far), 2.0 * far * near / (near - far),
        0.0, 0.0, -1.0, 0.0,
    )  # fmt: skip


def translate(x: float, y: float, z: float) -> Mat4:
    """``glTranslatef(x, y, z)``."""
    return (
        1.0, 0.0, 0.0, float(x),
        0.0, 1.0, 0.0, float(y),
        0.0, 0.0, 1.0, float(z),
        0.0, 0.0, 0.0, 1.0,
    )  # fmt: skip


def scale(x: float, y: float, z: float) -> Mat4:
    """``glScalef(x, y, z)``."""
    return (
        float(x), 0.0, 0.0, 0.0,
        0.0, float(y), 0.0, 0.0,
        0.0, 0.0, float(z), 0.0,
        0.0, 0.0, 0.0, 1.0,
    )  # fmt: skip


def rotate(angle: float, x: float, y: float, z: float) -> Mat4:
    """``glRotatef(angle, x, y, z)``: angle in degrees, counter-clockwise about the axis."""
    n = length((float(x), float(y), float(z)))
    if n == 0.0:
        return IDENTITY
    x, y, z = x / n, y / n, z / n
    c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
    k = 1.0 - c
    return (
        x * x * k + c, x * y * k - z * s, x * z * k + y * s, 0.0,
        y * x * k + z * s, y * y * k + c, y * z * k - x * s, 0.0,
        x * z * k - y * s, y * z * k + x * s, z * z * k + c, 0.0,
        0.0, 0.0, 0.0, 1.0,
    )  # fmt: skip


def look_at(eye: Sequence[float], center: Sequence[float], up: Sequence[float]) -> Mat4:
    """``gluLookAt``: the camera at ``eye`` looking at ``center``, ``up`` roughly up."""
    e = (float(eye[0]), float(eye[1]), float(eye[2]))
    f = normalized(sub(center, e))
    s = normalized(cross(f, up))
    u = cross(s, f)
    frame = (
        s[0], s[1], s[2], 0.0,
        u[0], u[1], u[2], 0.0,
        -f[0], -f[1], -f[2], 0.0,
        0.0, 0.0, 0.0, 1.0,
    )  # fmt: skip
    return mul(frame, translate(-e[0], -e[1], -e[2]))
