"""Host matrix state: the GLU/GL formulas, checked three independent ways.

1. Against the published formulas, written again here in another form (Rodrigues' rotation as
   a matrix exponential series, gluLookAt as an orthonormal change of basis, gluPerspective
   through where it sends known points).
2. Against Mesa's own fixed-function matrices (``glGetFloatv``), via ``helpers/gl_state.c``.
3. Against the real Cg runtime (``cgGLSetStateMatrixParameter`` + ``cgGLGetMatrixParameterfr``
   on an arbvp1 program), via the same helper, when libCg/libCgGL are installed.
"""

from __future__ import annotations

import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from cgpy.runtime.host.state import (
    Camera,
    GLState,
    StateMatrix,
    StateTransform,
    look_at,
    parse_state_binding,
    parse_state_semantic,
    perspective,
    rotate,
    scale,
    state_matrix,
    state_semantic_value,
    translate,
)

HELPERS = Path(__file__).parent / "helpers"


# ----------------------------------------------------------------------------- formulas


def _skew(a: np.ndarray) -> np.ndarray:
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]], dtype=np.float64)


def _rotation_by_series(angle_deg: float, axis: tuple[float, float, float]) -> np.ndarray:
    """exp(θK) summed as a power series: independent of the closed form glRotatef documents."""
    a = np.asarray(axis, dtype=np.float64)
    k = _skew(a / np.linalg.norm(a)) * math.radians(angle_deg)
    out, term = np.eye(3), np.eye(3)
    for n in range(1, 40):
        term = term @ k / n
        out = out + term
    m = np.eye(4)
    m[:3, :3] = out
    return m


@pytest.mark.parametrize(
    "angle, axis",
    [(30.0, (0, 1, 0)), (-75.0, (1, 0, 0)), (123.0, (1, 2, 3)), (0.0, (0, 0, 1)), (360, (1, 1, 0))],
)
def test_rotate_matches_the_exponential_of_the_axis(angle, axis):
    np.testing.assert_allclose(rotate(angle, *axis), _rotation_by_series(angle, axis), atol=1e-12)


def test_rotate_is_counter_clockwise_about_its_axis():
    # glRotatef(90, 0, 0, 1) takes +x to +y
    np.testing.assert_allclose(rotate(90, 0, 0, 1) @ [1, 0, 0, 1], [0, 1, 0, 1], atol=1e-12)
    np.testing.assert_allclose(rotate(90, 0, 1, 0) @ [0, 0, 1, 1], [1, 0, 0, 1], atol=1e-12)


@pytest.mark.parametrize(
    "eye, center, up",
    [((0, 0, 4), (0, 0, 0), (0, 1, 0)), ((3, 2, 1), (0.5, -1, 0), (0, 1, 0.2))],
)
def test_look_at_is_the_change_to_the_camera_basis(eye, center, up):
    m = look_at(eye, center, up)
    e = np.asarray(eye, float)
    forward = np.asarray(center, float) - e
    forward /= np.linalg.norm(forward)
    # the eye goes to the origin, the centre onto -z at its distance
    np.testing.assert_allclose(m @ [*e, 1], [0, 0, 0, 1], atol=1e-12)
    dist = np.linalg.norm(np.asarray(center, float) - e)
    np.testing.assert_allclose(m @ [*center, 1], [0, 0, -dist, 1], atol=1e-12)
    # rigid: the upper 3x3 is a rotation
    r = m[:3, :3]
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(r) == pytest.approx(1.0)
    # `up` lands in the y-z half plane with positive y
    up_eye = r @ np.asarray(up, float)
    assert abs(up_eye[0]) < 1e-12 and up_eye[1] > 0


@pytest.mark.parametrize("fov, aspect, near, far", [(45, 1.0, 1, 100), (60, 16 / 9, 0.1, 10)])
def test_perspective_maps_the_frustum_to_the_unit_cube(fov, aspect, near, far):
    p = perspective(fov, aspect, near, far)

    def ndc(x, y, z):
        c = p @ [x, y, z, 1.0]
        return c[:3] / c[3]

    t = math.tan(math.radians(fov) / 2)
    np.testing.assert_allclose(ndc(0, 0, -near), [0, 0, -1], atol=1e-12)
    np.testing.assert_allclose(ndc(0, 0, -far), [0, 0, 1], atol=1e-9)
    # the top edge of the field of view at any depth is y = 1, the right edge x = 1
    np.testing.assert_allclose(ndc(0, 7 * t, -7)[1], 1.0)
    np.testing.assert_allclose(ndc(5 * t * aspect, 0, -5)[0], 1.0)
    # clip w is the eye-space distance along -z
    assert (p @ [0.3, 0.2, -3.0, 1.0])[3] == pytest.approx(3.0)


def test_lab_defaults_compose_lookat_then_y_then_x():
    cam = Camera(rotate_y=30.0, rotate_x=20.0)
    st = GLState.from_camera(cam, 640, 480)
    mv = st.modelview
    p = np.array([0.3, -0.2, 0.5, 1.0])
    # x first, then y, then the camera: written out without the composed matrix
    ry = _rotation_by_series(30.0, (0, 1, 0))
    rx = _rotation_by_series(20.0, (1, 0, 0))
    in_eye = ry @ (rx @ p)
    in_eye[2] -= 4.0  # gluLookAt from (0,0,4) to the origin only moves z
    np.testing.assert_allclose(mv @ p, in_eye, atol=1e-12)
    np.testing.assert_allclose(st.projection, perspective(45.0, 640 / 480, 1.0, 100.0))
    np.testing.assert_allclose(st.modelview_projection, st.projection @ mv)


# ----------------------------------------------------------------------------- Cg runtime terms


def _state() -> GLState:
    st = GLState.from_camera(Camera(eye=(0.5, 1.0, 4.0), rotate_y=30, rotate_x=20), 512, 512)
    tex = translate(0.25, 0.5, 0.0) @ scale(2.0, 3.0, 1.0)
    return GLState(st.modelview, st.projection, (tex, *st.texture[1:]))


def test_state_matrix_transforms():
    st = _state()
    mv = st.modelview
    assert np.array_equal(state_matrix(st, StateMatrix.MODELVIEW, StateTransform.IDENTITY), mv)
    np.testing.assert_allclose(
        state_matrix(st, StateMatrix.MODELVIEW, StateTransform.TRANSPOSE), mv.T
    )
    inv = state_matrix(st, StateMatrix.MODELVIEW, StateTransform.INVERSE)
    np.testing.assert_allclose(inv @ mv, np.eye(4), atol=1e-12)
    it = state_matrix(st, StateMatrix.MODELVIEW, StateTransform.INVERSE_TRANSPOSE)
    np.testing.assert_allclose(it.T @ mv, np.eye(4), atol=1e-12)
    mvp = state_matrix(st, StateMatrix.MODELVIEW_PROJECTION, StateTransform.IDENTITY)
    np.testing.assert_allclose(mvp, st.projection @ mv)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("MODELVIEW", (StateMatrix.MODELVIEW, StateTransform.IDENTITY)),
        ("modelview:inverse_transpose", (StateMatrix.MODELVIEW, StateTransform.INVERSE_TRANSPOSE)),
        ("CG_GL_MODELVIEW_PROJECTION_MATRIX:CG_GL_MATRIX_TRANSPOSE",
         (StateMatrix.MODELVIEW_PROJECTION, StateTransform.TRANSPOSE)),
        ("TEXTURE:INVERSE", (StateMatrix.TEXTURE, StateTransform.INVERSE)),
        ("PROJECTION:", (StateMatrix.PROJECTION, StateTransform.IDENTITY)),
    ],
)  # fmt: skip
def test_parse_state_binding(text, expected):
    assert parse_state_binding(text) == expected


@pytest.mark.parametrize("text", ["MODELVEW", "MODELVIEW:INVERT", "", "MVP"])
def test_parse_state_binding_rejects_unknown_names(text):
    with pytest.raises(ValueError, match="one of"):
        parse_state_binding(text)


@pytest.mark.parametrize(
    "semantic, matrix, xform, rows",
    [
        ("state.matrix.mvp", StateMatrix.MODELVIEW_PROJECTION, StateTransform.IDENTITY, (0, 3)),
        ("state.matrix.modelview.invtrans", StateMatrix.MODELVIEW,
         StateTransform.INVERSE_TRANSPOSE, (0, 3)),
        ("state.matrix.modelview[0].inverse", StateMatrix.MODELVIEW, StateTransform.INVERSE,
         (0, 3)),
        ("state.matrix.projection.row[1]", StateMatrix.PROJECTION, StateTransform.IDENTITY,
         (1, 1)),
        ("STATE.MATRIX.TEXTURE[0].TRANSPOSE.ROW[0..2]", StateMatrix.TEXTURE,
         StateTransform.TRANSPOSE, (0, 2)),
    ],
)  # fmt: skip
def test_state_semantics(semantic, matrix, xform, rows):
    ref = parse_state_semantic(semantic)
    assert (ref.matrix, ref.xform, ref.rows) == (matrix, xform, rows)
    st = _state()
    value = state_semantic_value(st, ref)
    full = state_matrix(st, matrix, xform)
    np.testing.assert_allclose(value, full[rows[0] : rows[1] + 1])


@pytest.mark.parametrize(
    "semantic",
    ["state.matrix.palette[0]", "state.matrix.modelview[1]", "state.light[0].position",
     "state.matrix.mvp.row[4]", "state.matrix.texture[9]"],
)  # fmt: skip
def test_state_semantics_cgpy_cannot_bind(semantic):
    with pytest.raises(ValueError):
        parse_state_semantic(semantic)


# ----------------------------------------------------------------------------- Mesa and libCg


@pytest.fixture(scope="module")
def gl_state_helper(tmp_path_factory) -> tuple[Path, bool]:
    """helpers/gl_state.c built with gcc (with the Cg runtime when it links)."""
    gcc = shutil.which("gcc")
    if gcc is None or shutil.which("xvfb-run") is None:
        pytest.skip("gcc and xvfb-run are needed to build and run helpers/gl_state.c")
    out = tmp_path_factory.mktemp("gl_state") / "gl_state"
    src = str(HELPERS / "gl_state.c")
    libs = ["-lglut", "-lGLU", "-lGL", "-lm"]
    with_cg = subprocess.run(
        [gcc, "-O1", "-DWITH_CG", src, "-o", str(out), "-lCgGL", "-lCg", *libs],
        capture_output=True,
        text=True,
    )
    if with_cg.returncode == 0:
        return out, True
    plain = subprocess.run([gcc, "-O1", src, "-o", str(out), *libs], capture_output=True, text=True)
    if plain.returncode != 0:
        pytest.skip(f"cannot build helpers/gl_state.c (freeglut/GLU dev files?): {plain.stderr}")
    return out, False


CASES = [
    (512, 512, 45.0, 1.0, 100.0, (0.0, 0.0, 4.0), 0.0, 0.0),
    (640, 480, 45.0, 1.0, 100.0, (0.0, 0.0, 4.0), 30.0, 20.0),
    (300, 500, 60.0, 0.5, 20.0, (1.0, 2.0, 3.0), -45.0, 110.0),
]


def _run_helper(helper: Path, case) -> dict[str, np.ndarray]:
    w, h, fov, near, far, eye, ry, rx = case
    args = [str(v) for v in (w, h, fov, near, far, *eye, ry, rx)]
    res = subprocess.run(
        ["xvfb-run", "-a", str(helper), *args], capture_output=True, text=True, timeout=60
    )
    assert res.returncode == 0, res.stderr
    out = {}
    for line in res.stdout.splitlines():
        name, *vals = line.split()
        out[name] = np.array([float(v) for v in vals])
    return out


@pytest.mark.parametrize("case", CASES)
def test_matrices_match_mesa_fixed_function(gl_state_helper, case):
    helper, _ = gl_state_helper
    got = _run_helper(helper, case)
    w, h, fov, near, far, eye, ry, rx = case
    st = GLState.from_camera(Camera(eye=eye, fov=fov, near=near, far=far, rotate_y=ry,
                                    rotate_x=rx), w, h)  # fmt: skip
    # glGetFloatv returns column-major: reshape(4, 4) is the transpose
    np.testing.assert_allclose(got["GL_PROJECTION"].reshape(4, 4).T, st.projection, atol=2e-6)
    np.testing.assert_allclose(got["GL_MODELVIEW"].reshape(4, 4).T, st.modelview, atol=2e-6)


@pytest.mark.parametrize("case", CASES[1:])
def test_state_matrices_match_the_cg_runtime(gl_state_helper, case):
    helper, with_cg = gl_state_helper
    if not with_cg:
        pytest.skip("the Cg runtime (libCg, libCgGL) is not installed")
    got = _run_helper(helper, case)
    w, h, fov, near, far, eye, ry, rx = case
    st = GLState.from_camera(Camera(eye=eye, fov=fov, near=near, far=far, rotate_y=ry,
                                    rotate_x=rx), w, h)  # fmt: skip
    tex = translate(0.25, 0.5, 0.0) @ scale(2.0, 3.0, 1.0)
    st = GLState(st.modelview, st.projection, (tex, *st.texture[1:]))
    compared = 0
    for matrix in StateMatrix:
        for xform in StateTransform:
            cg = got[f"CG_{matrix.value}:{xform.value}"].reshape(4, 4)  # row-major: Cg rows
            ours = state_matrix(st, matrix, xform)
            np.testing.assert_allclose(ours, cg, rtol=1e-5, atol=2e-6, err_msg=f"{matrix} {xform}")
            compared += 1
    assert compared == 16
