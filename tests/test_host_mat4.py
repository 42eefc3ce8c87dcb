"""The host's matrices in plain Python (``cgpy.runtime.host.mat4``) against NumPy.

``cgpy run`` on the GPU uploads these as float32 without NumPy; before, they were NumPy's
arrays.  The references here are NumPy's own arithmetic (``@``, ``np.linalg.inv``, ``np.cross``)
on the published GL/GLU formulas, so the float32 bytes a program receives are checked to be
what the NumPy host gave it.
"""

from __future__ import annotations

import math
from array import array

import numpy as np
import pytest

from cgpy.runtime.host import mat4
from cgpy.runtime.host.state import (
    Camera,
    GLState,
    StateMatrix,
    StateTransform,
    parse_state_semantic,
    state_matrix,
    state_matrix4,
    state_semantic_rows,
    state_semantic_value,
)

RNG = np.random.default_rng(15)


def _np_look_at(eye: np.ndarray, center: np.ndarray, up: np.ndarray) -> np.ndarray:
    """gluLookAt as NumPy computed it (the host's code before mat4)."""
    f = center - eye
    f = f / np.linalg.norm(f)
    s = np.cross(f, up)
    s = s / np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    t = np.eye(4)
    t[:3, 3] = -eye
    return m @ t


def _np_rotate(angle: float, axis: tuple[float, float, float]) -> np.ndarray:
    x, y, z = np.asarray(axis, np.float64) / np.linalg.norm(axis)
    c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
    k = 1.0 - c
    m = np.eye(4)
    m[:3, :3] = [
        [x * x * k + c, x * y * k - z * s, x * z * k + y * s],
        [y * x * k + z * s, y * y * k + c, y * z * k - x * s],
        [x * z * k - y * s, y * z * k + x * s, z * z * k + c],
    ]
    return m


def _np_perspective(fov: float, aspect: float, near: float, far: float) -> np.ndarray:
    f = 1.0 / math.tan(math.radians(fov) / 2.0)
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1] = f / aspect, f
    m[2, 2], m[2, 3] = (far + near) / (near - far), 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def test_products_inverses_and_transposes_agree_with_numpy() -> None:
    for _ in range(50):
        a, b = RNG.normal(size=(4, 4)), RNG.normal(size=(4, 4))
        ma, mb = mat4.from_rows(a), mat4.from_rows(b)
        np.testing.assert_allclose(mat4.to_array(mat4.mul(ma, mb)), a @ b, rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(
            mat4.to_array(mat4.inverse(ma)), np.linalg.inv(a), rtol=1e-9, atol=1e-11
        )
        assert mat4.to_array(mat4.transpose(ma)).tolist() == a.T.tolist()
        v = RNG.normal(size=4)
        np.testing.assert_allclose(mat4.transform(ma, v), a @ v, rtol=1e-13, atol=1e-13)
    assert mat4.product(mat4.IDENTITY, mat4.scale(2, 3, 4)) == mat4.scale(2, 3, 4)


def test_a_singular_matrix_has_no_inverse() -> None:
    # NumPy's LinAlgError is a ValueError: callers that caught one catch the other
    with pytest.raises(ValueError, match="singular"):
        mat4.inverse(mat4.scale(1.0, 0.0, 1.0))
    with pytest.raises(ValueError):
        np.linalg.inv(np.diag([1.0, 0.0, 1.0, 1.0]))


def test_from_rows_takes_arrays_nested_lists_and_flat_tuples() -> None:
    a = RNG.normal(size=(4, 4))
    assert mat4.from_rows(a) == mat4.from_rows(a.tolist()) == mat4.from_rows(tuple(a.ravel()))
    with pytest.raises(ValueError, match="16 numbers"):
        mat4.from_rows([[1.0, 2.0]])


CAMERAS = [
    Camera(),
    Camera(eye=(0.0, 0.0, 5.0), rotate_x=15.0),  # the task-4 scene's
    Camera(eye=(0.5, 1.0, 4.0), rotate_y=30.0, rotate_x=20.0, fov=60.0, near=0.5, far=20.0),
    Camera(eye=(3.0, -2.0, 1.5), center=(0.2, 0.1, -0.3), up=(0.1, 0.0, 1.0), rotate_y=-140.0),
    Camera(eye=(1e-3, 2.0, 1e-3), up=(0.0, 0.0, 1.0), fov=10.0),
]


@pytest.mark.parametrize("camera", CAMERAS, ids=range(len(CAMERAS)))
def test_the_uploaded_float32_state_matrices_are_numpys(camera: Camera) -> None:
    w, h = 640, 480
    state = GLState.from_camera(camera, w, h)
    mv = (
        _np_look_at(np.array(camera.eye), np.array(camera.center), np.array(camera.up))
        @ _np_rotate(camera.rotate_y, (0.0, 1.0, 0.0))
        @ _np_rotate(camera.rotate_x, (1.0, 0.0, 0.0))
    )
    proj = _np_perspective(camera.fov, w / h, camera.near, camera.far)
    reference = {
        StateMatrix.MODELVIEW: mv,
        StateMatrix.PROJECTION: proj,
        StateMatrix.MODELVIEW_PROJECTION: proj @ mv,
    }
    for which, base in reference.items():
        for xform, m in {
            StateTransform.IDENTITY: base,
            StateTransform.TRANSPOSE: base.T,
            StateTransform.INVERSE: np.linalg.inv(base),
            StateTransform.INVERSE_TRANSPOSE: np.linalg.inv(base).T,
        }.items():
            got = np.frombuffer(array("f", state_matrix4(state, which, xform)).tobytes(),
                                np.float32).reshape(4, 4)  # fmt: skip
            want = m.astype(np.float32)
            # each float32 is NumPy's, except where the exact value is 0: an inverse's
            # rounding leaves ~1e-17 there (LAPACK's LU) or 0 (mat4's elimination)
            noise = 1e-15 * float(np.abs(m).max())
            same = (got == want) | ((np.abs(got) <= noise) & (np.abs(want) <= noise))
            assert same.all(), (which, xform, got[~same], want[~same])
            np.testing.assert_allclose(state_matrix(state, which, xform), m, atol=1e-12)


def test_the_task4_scenes_matrices_are_numpys_to_the_byte() -> None:
    # what examples/lab5/task4_cook_torrance.toml binds, as the NumPy host uploaded it
    camera = CAMERAS[1]
    state = GLState.from_camera(camera, 512, 512)
    look = _np_look_at(np.array(camera.eye), np.array(camera.center), np.array(camera.up))
    mv = look @ _np_rotate(camera.rotate_y, (0, 1, 0)) @ _np_rotate(camera.rotate_x, (1, 0, 0))
    mvp = _np_perspective(camera.fov, 1.0, camera.near, camera.far) @ mv
    for which, xform, m in (
        (StateMatrix.MODELVIEW_PROJECTION, StateTransform.IDENTITY, mvp),
        (StateMatrix.MODELVIEW, StateTransform.IDENTITY, mv),
        (StateMatrix.MODELVIEW, StateTransform.INVERSE_TRANSPOSE, np.linalg.inv(mv).T),
    ):
        got = array("f", state_matrix4(state, which, xform)).tobytes()
        assert got == np.ascontiguousarray(m, np.float32).tobytes(), (which, xform)


def test_glstate_keeps_what_it_was_given() -> None:
    tex = mat4.to_array(mat4.translate(0.25, 0.5, 0.0)) @ mat4.to_array(mat4.scale(2, 3, 1))
    st = GLState(np.eye(4) * 2.0, [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
                 (tex, *([np.eye(4)] * 7)))  # fmt: skip
    assert st.modelview.tolist() == (np.eye(4) * 2.0).tolist()
    assert st.projection.tolist() == np.eye(4).tolist()
    assert st.texture[0].tolist() == tex.tolist() and len(st.texture) == 8
    assert GLState().modelview4 == mat4.IDENTITY


def test_state_semantic_rows_are_the_arrays_rows() -> None:
    st = GLState.from_camera(CAMERAS[2], 512, 512)
    for name in ("state.matrix.mvp", "state.matrix.modelview.invtrans.row[1..2]",
                 "state.matrix.projection.row[3]", "state.matrix.texture[0].transpose"):
        ref = parse_state_semantic(name)
        rows = state_semantic_rows(st, ref)
        assert np.asarray(rows).tolist() == state_semantic_value(st, ref).tolist(), name
