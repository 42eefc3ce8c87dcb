"""Issue 5's runtime oracle: NVIDIA's Cg runtime (ARB profiles, Mesa, Xvfb, GLUT's teapot).

First the oracle is checked against values computed here from the camera formulas
(gluPerspective, gluLookAt, glRotatef) and the shaders' maths, so it is known to render what
the lab's host rendered.  Then every lab scene is rendered by the oracle and by cgpy, and the
two must agree: coverage mismatches at most 0.1% of the covered pixels, at least 99% of the
pixels within 2 levels.  Images and diffs are written to ``out/oracle/`` for inspection.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
import pytest
from cg_runtime import OracleFailed, render_scene, run_host, scene_arguments, unavailable_reason
from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
LAB = ROOT / "shaders_cg" / "lab5"
SCENES = sorted((ROOT / "examples" / "lab5").glob("*.toml"))
DIFFS = ROOT / "out" / "oracle"
MAGENTA = np.array([255, 0, 255], np.uint8)

pytestmark = pytest.mark.skipif(
    unavailable_reason() is not None, reason=f"Cg runtime oracle: {unavailable_reason()}"
)


# --- the camera, computed independently ------------------------------------------------------


def perspective(fov: float, aspect: float, near: float, far: float) -> np.ndarray:
    f = 1.0 / math.tan(math.radians(fov) / 2.0)
    return np.array(
        [
            [f / aspect, 0, 0, 0],
            [0, f, 0, 0],
            [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)],
            [0, 0, -1, 0],
        ]
    )


def rotate_y(deg: float) -> np.ndarray:
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]])


def window(points: np.ndarray, mvp: np.ndarray, size: int) -> np.ndarray:
    clip = np.c_[points, np.ones(len(points))] @ mvp.T
    ndc = clip[:, :2] / clip[:, 3:4]
    return (ndc + 1.0) / 2.0 * size


def inside_convex(poly: np.ndarray, size: int, margin: float) -> np.ndarray:
    """Pixels (row 0 at the top) whose centre lies inside ``poly`` by at least ``margin`` px."""
    xs = np.arange(size) + 0.5
    x, y = np.meshgrid(xs, size - xs)  # window y grows upwards
    ok = np.ones((size, size), bool)
    n = len(poly)
    e0, e1 = poly[1] - poly[0], poly[2] - poly[1]
    sign = np.sign(e0[0] * e1[1] - e0[1] * e1[0])
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        edge = b - a
        dist = sign * (edge[0] * (y - a[1]) - edge[1] * (x - a[0])) / np.hypot(*edge)
        ok &= dist >= margin
    return ok


QUAD = np.array([[-0.5, -0.5, 0.0], [0.5, -0.5, 0.0], [0.5, 0.5, 0.0], [-0.5, 0.5, 0.0]])


def host(
    vertex: str, fragment: str, size: int, eye_z: float, roty: float, *extra: str
) -> np.ndarray:
    return run_host(
        [
            "-vp", str(LAB / vertex), "main", "-fp", str(LAB / fragment), "main",
            "-mesh", "quad", "-size", str(size), str(size),
            "-camera", "45", "1", "100", "0", "0", str(eye_z), str(roty), "0",
            "-state", "modelViewProj", "MODELVIEW_PROJECTION", "IDENTITY", *extra,
        ]
    )  # fmt: skip


def mvp_for(eye_z: float, roty: float = 0.0) -> np.ndarray:
    view = np.eye(4)
    view[2, 3] = -eye_z  # gluLookAt from (0, 0, eye_z) at the origin, y up
    return perspective(45.0, 1.0, 1.0, 100.0) @ view @ rotate_y(roty)


# --- the oracle against independent expectations ---------------------------------------------


def test_task1_square_covers_its_projection() -> None:
    size, eye_z = 256, 2.0
    img = host("task1_vertex.cg", "task1_fragment.cg", size, eye_z, 0.0)
    corners = window(QUAD, mvp_for(eye_z), size)
    inner = inside_convex(corners, size, 1.0)
    outer = ~inside_convex(corners, size, -1.0)
    assert inner.sum() > 0.3 * size * size
    assert (img[inner] == 255).all()
    background = img[outer]
    assert (background[:, :2] == 0).all()
    assert np.isin(background[:, 2], (76, 77)).all(), "clear colour 0.3 in 8 bits"


def test_task5_colours_are_the_texture_coordinates() -> None:
    size, eye_z = 256, 2.0
    img = host("task5_texcoord_vertex.cg", "task5_texcoord_fragment.cg", size, eye_z, 0.0)
    corners = window(QUAD, mvp_for(eye_z), size)
    inner = inside_convex(corners, size, 1.0)
    # face-on, so s and t are affine in window x and y between the projected corners
    px = np.arange(size) + 0.5
    s = (px - corners[0, 0]) / (corners[1, 0] - corners[0, 0])
    t = ((size - px) - corners[0, 1]) / (corners[3, 1] - corners[0, 1])
    want_r = np.broadcast_to(np.rint(255 * s)[None, :], (size, size))
    want_g = np.broadcast_to(np.rint(255 * t)[:, None], (size, size))
    assert np.abs(img[..., 0].astype(int) - want_r)[inner].max() <= 1
    assert np.abs(img[..., 1].astype(int) - want_g)[inner].max() <= 1
    assert (img[..., 2][inner] == 0).all()


@pytest.mark.parametrize(("roty", "light"), [(30.0, (0.0, 0.0, 1.0)), (-50.0, (1.0, 0.0, 1.0))])
def test_task2_lambert_turns_with_the_object(roty: float, light: tuple[float, ...]) -> None:
    size, eye_z = 256, 2.0
    L = np.array(light) / np.linalg.norm(light)
    img = host(
        "task2_vertex.cg", "task2_fragment.cg", size, eye_z, roty,
        "-state", "modelViewIT", "MODELVIEW", "INVERSE_TRANSPOSE",
        "-uniform", "lightDir", "3", *(repr(float(v)) for v in L),
    )  # fmt: skip
    normal = rotate_y(roty)[:3, :3] @ np.array([0.0, 0.0, 1.0])
    want = round(255 * max(0.0, float(normal @ L)))
    inner = inside_convex(window(QUAD, mvp_for(eye_z, roty), size), size, 1.0)
    assert inner.sum() > 1000
    assert np.abs(img[inner].astype(int) - want).max() <= 1


def test_scene_arguments_follow_the_scene_file(tmp_path: Path) -> None:
    scene = tmp_path / "s.toml"
    scene.write_text(
        'vertex = "v.cg"\nfragment = "f.cg"\nnormalize = ["L"]\n[uniforms]\nL = [3.0, 0.0, 4.0]\n'
        "k = 2\n[camera]\nrotate_y = 10.0\n[animation]\nframes = 4\nspin = 5.0\n"
    )
    args = scene_arguments(scene, frame=2, workdir=tmp_path)
    joined = " ".join(args)
    assert f"-vp {tmp_path / 'v.cg'} main" in joined
    assert "-uniform L 3 0.6 0.0 0.8" in joined
    assert "-uniform k 1 2.0" in joined
    cam = args.index("-camera")
    assert args[cam + 7] == "20.0"  # rotate_y 10 plus 2 frames of 5 degrees


@pytest.mark.parametrize("scene", SCENES, ids=lambda p: p.stem)
def test_cg_runtime_renders_every_lab_scene(scene: Path) -> None:
    img = render_scene(scene)
    covered = (img != np.array([0, 0, img[0, 0, 2]])).any(axis=-1)
    assert 0.02 < covered.mean() < 0.9, "the object should fill part of the picture"


def test_a_compile_error_is_reported(tmp_path: Path) -> None:
    bad = tmp_path / "bad_fragment.cg"
    bad.write_text("float4 main() : COLOR { return undefined_name; }\n")
    with pytest.raises(OracleFailed, match="undefined_name"):
        run_host(["-vp", str(LAB / "task1_vertex.cg"), "main", "-fp", str(bad), "main"])


# --- cgpy against the oracle -----------------------------------------------------------------


def _cgpy_backends() -> list[str]:
    try:
        from cgpy.commands.run import add_parser
    except ImportError:
        return []
    parser = argparse.ArgumentParser()
    add_parser(parser.add_subparsers())
    actions = {a for p in parser._subparsers._group_actions for a in p.choices.values()}  # type: ignore[union-attr]
    options = {o for sub in actions for a in sub._actions for o in a.option_strings}
    return ["gpu", "numpy"] if "--backend" in options else ["gpu"]


def _cgpy_render(scene: Path, backend: str, out: Path) -> np.ndarray:
    from cgpy.commands.run import main

    argv = ["run", str(scene), "-o", str(out), "--clear", "1,0,1", "--frames", "1"]
    if backend != "gpu":
        argv += ["--backend", backend]
    rc = main(argv)
    assert rc == 0, f"cgpy run {scene.name} failed (exit {rc}); see the captured stderr"
    return np.asarray(Image.open(out).convert("RGB"))


def _oracle_render(scene: Path) -> np.ndarray:
    args = scene_arguments(scene)
    at = args.index("-clear")
    args[at + 1 : at + 4] = ["1.0", "0.0", "1.0"]
    return run_host(args)


def _write_diff(name: str, oracle: np.ndarray, ours: np.ndarray) -> None:
    DIFFS.mkdir(parents=True, exist_ok=True)
    delta = np.abs(oracle.astype(int) - ours.astype(int)).max(axis=-1)
    heat = np.clip(delta * 16, 0, 255).astype(np.uint8)
    Image.fromarray(oracle).save(DIFFS / f"{name}-cg-runtime.png")
    Image.fromarray(ours).save(DIFFS / f"{name}-cgpy.png")
    Image.fromarray(heat).save(DIFFS / f"{name}-diff.png")


@pytest.mark.gl
@pytest.mark.parametrize("backend", ["gpu", "numpy"])
@pytest.mark.parametrize("scene", SCENES, ids=lambda p: p.stem)
def test_cgpy_matches_cg_runtime(scene: Path, backend: str, tmp_path: Path) -> None:
    if backend not in _cgpy_backends():
        pytest.skip(f"cgpy run has no '{backend}' backend yet")
    oracle = _oracle_render(scene)
    ours = _cgpy_render(scene, backend, tmp_path / "cgpy.png")
    _write_diff(f"{scene.stem}-{backend}", oracle, ours)
    cov_o = (oracle != MAGENTA).any(axis=-1)
    cov_c = (ours != MAGENTA).any(axis=-1)
    mismatched = int((cov_o ^ cov_c).sum())
    covered = int((cov_o | cov_c).sum())
    both = cov_o & cov_c
    within_2 = float((np.abs(oracle.astype(int) - ours.astype(int)).max(axis=-1) <= 2)[both].mean())
    assert mismatched <= 0.001 * covered, f"coverage differs on {mismatched} of {covered} pixels"
    assert within_2 >= 0.99, f"only {100 * within_2:.2f}% of covered pixels within 2 levels"
