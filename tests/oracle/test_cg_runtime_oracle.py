"""Issue 5's runtime oracle: NVIDIA's Cg runtime (ARB profiles, Mesa, Xvfb, GLUT's teapot).

First the oracle (``cgpy.oracle.cg_runtime`` and its C host) is checked against values computed
here from the camera formulas (gluPerspective, gluLookAt, glRotatef) and the shaders' maths, so
it is known to render what the lab's host rendered.  Then every lab scene and the Cg Tutorial's
pairs are rendered by the oracle and by cgpy (GPU and NumPy backends), and they must agree:
coverage mismatches at most 0.1% of the covered pixels, at least 99% of the pixels within 2
levels.  Images and diffs are written to ``out/oracle/`` for inspection.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import oracle_cases as cases
import pytest

from cgpy.core.diagnostics import CgError
from cgpy.oracle import cg_runtime
from cgpy.oracle.cg_runtime import host_arguments, run_host, unavailable_reason
from cgpy.runtime.host.scene import Scene

ROOT = Path(__file__).resolve().parents[2]
LAB = ROOT / "shaders_cg" / "lab5"

needs_runtime = pytest.mark.skipif(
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
) -> tuple[np.ndarray, np.ndarray]:
    """The host on the square; RGB and depth, row 0 at the top."""
    image, depth = run_host(
        [
            "-vp", str(LAB / vertex), "main", "-fp", str(LAB / fragment), "main",
            "-mesh", "quad", "-size", str(size), str(size),
            "-camera", "45", "1", "100", "0", "0", str(eye_z), str(roty), "0",
            "-state", "modelViewProj", "MODELVIEW_PROJECTION", "IDENTITY", *extra,
        ],
        (size, size),
    )  # fmt: skip
    return image[::-1, :, :3], depth[::-1]


def mvp_for(eye_z: float, roty: float = 0.0) -> np.ndarray:
    view = np.eye(4)
    view[2, 3] = -eye_z  # gluLookAt from (0, 0, eye_z) at the origin, y up
    return perspective(45.0, 1.0, 1.0, 100.0) @ view @ rotate_y(roty)


# --- the oracle against independent expectations ---------------------------------------------


@needs_runtime
def test_task1_square_covers_its_projection_and_depth_says_where() -> None:
    size, eye_z = 256, 2.0
    img, depth = host("task1_vertex.cg", "task1_fragment.cg", size, eye_z, 0.0)
    corners = window(QUAD, mvp_for(eye_z), size)
    inner = inside_convex(corners, size, 1.0)
    outer = ~inside_convex(corners, size, -1.0)
    assert inner.sum() > 0.3 * size * size
    assert (img[inner] == 255).all()
    background = img[outer]
    assert (background[:, :2] == 0).all()
    assert np.isin(background[:, 2], (76, 77)).all(), "clear colour 0.3 in 8 bits"
    # the square lies in z = 0, seen from z = eye_z: window depth from the projection
    p = perspective(45.0, 1.0, 1.0, 100.0)
    ndc_z = (p[2, 2] * -eye_z + p[2, 3]) / eye_z
    assert np.allclose(depth[inner], (ndc_z + 1) / 2, atol=1e-6)
    assert (depth[outer] == 1.0).all()


@needs_runtime
def test_task5_colours_are_the_texture_coordinates() -> None:
    size, eye_z = 256, 2.0
    img, _ = host("task5_texcoord_vertex.cg", "task5_texcoord_fragment.cg", size, eye_z, 0.0)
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


@needs_runtime
@pytest.mark.parametrize(("roty", "light"), [(30.0, (0.0, 0.0, 1.0)), (-50.0, (1.0, 0.0, 1.0))])
def test_task2_lambert_turns_with_the_object(roty: float, light: tuple[float, ...]) -> None:
    size, eye_z = 256, 2.0
    L = np.array(light) / np.linalg.norm(light)
    img, _ = host(
        "task2_vertex.cg", "task2_fragment.cg", size, eye_z, roty,
        "-state", "modelViewIT", "MODELVIEW", "INVERSE_TRANSPOSE",
        "-uniform", "lightDir", "3", *(repr(float(v)) for v in L),
    )  # fmt: skip
    normal = rotate_y(roty)[:3, :3] @ np.array([0.0, 0.0, 1.0])
    want = round(255 * max(0.0, float(normal @ L)))
    inner = inside_convex(window(QUAD, mvp_for(eye_z, roty), size), size, 1.0)
    assert inner.sum() > 1000
    assert np.abs(img[inner].astype(int) - want).max() <= 1


@needs_runtime
def test_a_stream_draws_the_triangles_it_is_given(tmp_path: Path) -> None:
    # one triangle covering the lower-left half of the view, sent as a vertex stream, with a
    # colour per vertex through COLOR0: the C2E2f passthrough shows the interpolated colour
    size = 64
    corners = np.array([[-1, -1, 0, 1], [1, -1, 0, 1], [-1, 1, 0, 1]])
    red = np.tile([1, 0, 0, 1], (3, 1))
    stream = np.ascontiguousarray(np.hstack([red, corners]), np.float32)
    (tmp_path / "tri.f32").write_bytes(stream.tobytes())
    (tmp_path / "v.cg").write_text(
        "void main(float4 p : POSITION, float4 c : COLOR0, out float4 o : POSITION,"
        " out float4 oc : COLOR0) { o = p; oc = c; }\n"
    )
    (tmp_path / "f.cg").write_text("float4 main(float4 c : COLOR0) : COLOR { return c; }\n")
    image, depth = run_host(
        ["-vp", str(tmp_path / "v.cg"), "main", "-fp", str(tmp_path / "f.cg"), "main",
         "-size", str(size), str(size), "-stream", str(tmp_path / "tri.f32"), "3",
         "COLOR0:4", "POSITION:4"],
        (size, size),
    )  # fmt: skip
    x, y = np.meshgrid(np.arange(size) + 0.5, np.arange(size) + 0.5)  # bottom row first
    below = x + y < size - 1
    above = x + y > size + 1
    assert (image[below][:, :3] == (255, 0, 0)).all()
    assert (depth[below] == 0.5).all() and (depth[above] == 1.0).all()


@needs_runtime
def test_host_arguments_follow_the_scene(tmp_path: Path) -> None:
    from cgpy.runtime.host.animation import frames
    from cgpy.runtime.host.state import Camera

    scene = Scene(
        vertex=str(tmp_path / "v.cg"),
        fragment=str(tmp_path / "f.cg"),
        mesh="quad",
        normalize=("L",),
        uniforms={"L": (3.0, 0.0, 4.0), "k": (2.0,)},
        camera=Camera(rotate_y=10.0, center=(0.0, 1.0, 0.0)),
        frames=4,
        spin=5.0,
        state={"mvp": "MODELVIEW:INVERSE"},
        attributes={"TEXCOORD1": "tangent"},
    )
    frame = list(frames(scene.camera, scene.uniforms, scene.frames, scene.spin))[2]
    args = host_arguments(scene, frame, tmp_path)
    joined = " ".join(args)
    assert f"-vp {tmp_path / 'v.cg'} main" in joined
    assert "-uniform L 3 0.6 0.0 0.8" in joined
    assert "-uniform k 1 2.0" in joined
    assert "-state mvp MODELVIEW INVERSE" in joined
    cam = args.index("-camera")
    assert args[cam + 7] == "20.0"  # rotate_y 10 plus 2 frames of 5 degrees
    assert args[args.index("-lookat") + 1 : args.index("-lookat") + 7] == [
        "0.0", "1.0", "0.0", "0.0", "1.0", "0.0",
    ]  # fmt: skip
    # TEXCOORD1 is generic attribute 9 under NVIDIA's aliasing: both names are sent
    assert "-attribute TEXCOORD1 tangent -attribute ATTR9 tangent" in joined


def test_a_missing_toolkit_says_what_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(cg_runtime, "HEADERS", {Path("/nonexistent/Cg/cgGL.h"): "the Cg Toolkit"})
    monkeypatch.setattr(cg_runtime.shutil, "which", lambda name: "/usr/bin/" + name)
    with pytest.raises(CgError) as e:
        cg_runtime.require()
    text = e.value.render()
    assert "E3501" in text and "cgGL.h" in text and "nvidia-cg-dev" in text


@needs_runtime
def test_a_compile_error_is_reported(tmp_path: Path) -> None:
    bad = tmp_path / "bad_fragment.cg"
    bad.write_text("float4 main() : COLOR { return undefined_name; }\n")
    with pytest.raises(CgError, match="undefined_name") as e:
        run_host(["-vp", str(LAB / "task1_vertex.cg"), "main", "-fp", str(bad), "main"],
                 (8, 8))  # fmt: skip
    assert "E3502" in e.value.render()


# --- cgpy against the oracle -----------------------------------------------------------------


def _check(name: str, scene: Scene, gl_context: object, backends: tuple[str, ...]) -> None:
    from cgpy.oracle import open_oracle

    ours = cases.cgpy_results(scene, gl_context, backends)
    oracle = open_oracle("cg-runtime", scene, mesh=ours["mesh"])
    result = oracle.render_result(cases.first_frame(scene))
    assert 0.01 < cases.covered_share(result) < 1.0, "the object should fill part of the view"
    failures = []
    for backend in backends:
        m = cases.metrics(result, ours[backend])
        diff = cases.save(name, "cg-runtime", result, ours[backend], backend)
        if not cases.passes(m):
            failures.append(f"{backend}: {cases.describe(m)} (see {diff})")
    assert not failures, f"{name} differs from the Cg runtime: " + "; ".join(failures)


@needs_runtime
@pytest.mark.gl
@pytest.mark.parametrize("path", cases.LAB_SCENES, ids=lambda p: p.stem)
def test_cgpy_matches_cg_runtime_on_lab_scenes(path: Path, gl_context: object) -> None:
    _check(path.stem, cases.lab_scene(path), gl_context, ("gpu", "numpy"))


@needs_runtime
@pytest.mark.gl
@pytest.mark.parametrize("pair", cases.TUTORIAL, ids=lambda p: p.name)
def test_cgpy_matches_cg_runtime_on_the_tutorial(pair: cases.Pair, gl_context: object) -> None:
    if not cases.TOOLKIT.is_dir():
        pytest.skip(f"the Cg Toolkit examples are not installed ({cases.TOOLKIT})")
    _check(f"tutorial_{pair.name}", cases.tutorial_scene(pair), gl_context, ("gpu", "numpy"))


@needs_runtime
@pytest.mark.gl
def test_cgpy_conform_with_the_runtime_oracle(tmp_path: Path, capsys: pytest.CaptureFixture):
    from cgpy.cli.main import main

    scene = ROOT / "examples" / "lab5" / "task3_phong.toml"
    rc = main(["conform", str(scene), "--oracle", "cg-runtime", "--size", "128x128",
               "-o", str(tmp_path)])  # fmt: skip
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "cg-runtime" in out and "within tolerance" in out
    for kind in ("gpu", "cg-runtime", "diff"):
        assert (tmp_path / f"task3_phong.{kind}.png").is_file()


# --- every texture kind against the Cg runtime ------------------------------------------------

KIND_CASES = [
    ("CUBE", "hcross", "linear", "repeat"),
    ("1D", "ramp", "linear", "clamp"),
    ("3D", "volume", "linear", "repeat"),
    ("3D", "slices", "nearest", "clamp"),
    ("RECT", "rect", "linear", "repeat"),
    ("RECT", "rect", "nearest", "repeat"),
]


@pytest.fixture(scope="module")
def kind_assets(tmp_path_factory) -> dict[str, Path]:
    from texture_assets import make_all

    return make_all(tmp_path_factory.mktemp("kinds"))


@needs_runtime
@pytest.mark.gl
@pytest.mark.parametrize("kind, asset, filt, wrap", KIND_CASES, ids=lambda x: str(x))
def test_each_texture_kind_matches_the_cg_runtime(
    tmp_path: Path, gl_context: object, kind_assets, kind: str, asset: str, filt: str, wrap: str
) -> None:
    from test_texture_kinds import FRAGMENTS, VERTEX

    from cgpy.runtime.host.params import TextureSpec

    (tmp_path / "v.cg").write_text(VERTEX)
    (tmp_path / "f.cg").write_text(FRAGMENTS[kind])
    scene = Scene(vertex=str(tmp_path / "v.cg"), fragment=str(tmp_path / "f.cg"), mesh="sphere",
                  size=(96, 96), state={"mvp": "MODELVIEW_PROJECTION"},
                  textures={"tex": TextureSpec(str(kind_assets[asset]), filt, wrap)})  # fmt: skip
    _check(f"kind_{kind}_{asset}_{filt}", scene, gl_context, ("gpu", "numpy"))


def test_layered_textures_go_as_texture_of(tmp_path: Path, kind_assets) -> None:
    from cgpy.ir.types import SamplerKind
    from cgpy.runtime.host.animation import frames
    from cgpy.runtime.host.params import TextureSpec

    scene = Scene(vertex="v.cg", fragment="f.cg", mesh="quad",
                  textures={"env": TextureSpec(str(kind_assets["cube"]), "mipmap"),
                            "decal": TextureSpec(str(kind_assets["rect"]))})  # fmt: skip
    frame = next(iter(frames(scene.camera, scene.uniforms, 1, 0.0)))
    kinds = {"env": SamplerKind.CUBE, "decal": SamplerKind.S2D}
    args = host_arguments(scene, frame, tmp_path, kinds=kinds)
    at = args.index("-texture-of")
    assert args[at + 1 : at + 5] == ["env", "CUBE", "6", "repeat"] and args[at + 6] == "mipmap"
    header = Path(args[at + 5]).read_bytes()[:64].decode("latin-1")
    assert "WIDTH 16\nHEIGHT 96\n" in header  # six 16x16 faces stacked
    assert args[args.index("-texture") + 1] == "decal"  # a repeating 2D texture as before
