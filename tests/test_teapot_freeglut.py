"""cgpy's teapot against the real ``glutSolidTeapot(size)`` of the installed freeglut.

``helpers/teapot_capture.c`` (built here with gcc, run under Xvfb) gives two independent views
of what freeglut drew: the vertex/normal/texture-coordinate arrays it handed OpenGL, and every
triangle OpenGL received, captured in GL_FEEDBACK mode.  The teapot must match both, vertex for
vertex and triangle for triangle.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from cgpy.runtime.assets.meshes import teapot

HELPER_SRC = Path(__file__).parent / "helpers" / "teapot_capture.c"


@pytest.fixture(scope="module")
def capture_tool(tmp_path_factory) -> Path:
    gcc = shutil.which("gcc")
    if gcc is None:
        pytest.skip("gcc is not installed (needed to build helpers/teapot_capture.c)")
    if shutil.which("xvfb-run") is None:
        pytest.skip("xvfb-run is not installed (needed to run freeglut headless)")
    if not Path("/usr/include/GL/freeglut.h").exists():
        pytest.skip("freeglut development files are not installed (Debian: freeglut3-dev)")
    out = tmp_path_factory.mktemp("teapot") / "teapot_capture"
    res = subprocess.run(
        [gcc, "-O1", str(HELPER_SRC), "-o", str(out), "-lglut", "-lGL", "-lm"],
        capture_output=True,
        text=True,
    )
    if res.returncode != 0:
        pytest.skip(f"cannot build helpers/teapot_capture.c: {res.stderr.strip()}")
    return out


def _capture(tool: Path, size: float) -> tuple[np.ndarray, np.ndarray]:
    res = subprocess.run(
        ["xvfb-run", "-a", str(tool), repr(size)], capture_output=True, text=True, timeout=120
    )
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    head, n = lines[0].split()
    assert head == "ARRAYS"
    arrays = _rows(lines[1 : 1 + int(n)])
    head, m = lines[1 + int(n)].split()
    assert head == "TRIANGLES"
    tris = _rows(lines[2 + int(n) : 2 + int(n) + int(m)]).reshape(int(m), 3, 5)
    return arrays, tris


def _rows(lines: list[str]) -> np.ndarray:
    return np.array([[float(v) for v in line.split()] for line in lines])


@pytest.fixture(scope="module", params=[1.0, 0.5])
def freeglut(request, capture_tool):
    return request.param, *_capture(capture_tool, request.param)


def test_vertex_arrays_match_freeglut(freeglut):
    size, arrays, _ = freeglut
    mesh = teapot(8, size)
    assert mesh.vertex_count == arrays.shape[0] == 2048
    np.testing.assert_allclose(mesh.positions, arrays[:, 0:3], atol=2e-6 * max(size, 1))
    np.testing.assert_allclose(mesh.normals, arrays[:, 3:6], atol=1e-5)
    np.testing.assert_allclose(mesh.texcoords, arrays[:, 6:8], atol=1e-7)


def test_triangles_match_freeglut_feedback(freeglut):
    size, _, tris = freeglut
    mesh = teapot(8, size)
    assert mesh.triangle_count == tris.shape[0] == 3136
    # positions as OpenGL received them, in drawing order (so the winding is freeglut's too);
    # feedback goes through window coordinates of a 2x2 viewport, hence the looser tolerance
    np.testing.assert_allclose(mesh.positions[mesh.indices], tris[:, :, 0:3], atol=2e-5)
    np.testing.assert_allclose(mesh.texcoords[mesh.indices], tris[:, :, 3:5], atol=1e-6)


def test_the_normal_fix_rows_are_what_freeglut_sends(freeglut):
    """The lid's knob and the bottom's centre collapse to points; freeglut sends straight up
    and straight down there.  Those vertices must be exact, not merely close."""
    _, arrays, _ = freeglut
    mesh = teapot(8)
    up = np.all(arrays[:, 3:6] == (0.0, 1.0, 0.0), axis=1)
    down = np.all(arrays[:, 3:6] == (0.0, -1.0, 0.0), axis=1)
    assert up.sum() >= 8 * 4 and down.sum() >= 8 * 4
    assert np.all(mesh.normals[up] == (0.0, 1.0, 0.0))
    assert np.all(mesh.normals[down] == (0.0, -1.0, 0.0))
