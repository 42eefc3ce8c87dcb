"""The CPU runner and ``cgpy run --backend numpy|auto``, against expectations worked out here.

No GL context is needed: every expected picture comes from the formulas or the input image
(a full-screen quad showing a texture texel for texel, the default camera's projection of the
lab's square, Lambert on a square facing the camera, OpenGL's current attribute values), and
the ``--check`` report from where the test's own shader puts its NaNs.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from cgpy.core.diagnostics import CgError
from cgpy.runtime import backend
from cgpy.runtime.assets.meshes import Mesh, quad
from cgpy.runtime.cpu.runner import CPURunner, CPUSceneRenderer
from cgpy.runtime.host.params import TextureSpec, bind_parameters, compile_programs
from cgpy.runtime.host.renderer import parse_routing
from cgpy.runtime.host.scene import Scene
from cgpy.runtime.host.state import Camera, GLState
from cgpy.runtime.nonfinite import NAN, NEG_INF, POS_INF, mask_path

ROOT = Path(__file__).resolve().parent.parent
LAB = ROOT / "shaders_cg" / "lab5"

FULLSCREEN_VERTEX = """\
void main(float4 p : POSITION, float2 uv : TEXCOORD0,
          out float4 clip : POSITION, out float2 ouv : TEXCOORD0)
{
    clip = float4(p.xy * 2.0, 0.0, 1.0);
    ouv = uv;
}
"""
TEXTURE_FRAGMENT = """\
float4 main(float2 uv : TEXCOORD0, uniform sampler2D decal) : COLOR
{
    return tex2D(decal, uv);
}
"""
# NaN on the left half (sqrt of a negative), -Inf swallowed by max() on the right half
NAN_FRAGMENT = """\
float4 main(float4 wpos : WPOS, uniform float zero, uniform float split) : COLOR
{
    float4 c = float4(0.25, 0.5, 0.75, 1.0);
    if (wpos.x < split) {
        c.g = sqrt(zero - 1.0);
    } else {
        c.a = max(log(zero), 1.0);
    }
    return c;
}
"""
INF_FRAGMENT = """\
float4 main(float4 wpos : WPOS, uniform float zero) : COLOR
{
    float4 c = float4(0.5, 0.5, 0.5, 1.0);
    if (wpos.y < 4.0) c.r = 1.0 / zero;
    if (wpos.y >= 12.0) c.b = -1.0 / zero;
    return c;
}
"""
ATTRIBUTE_VERTEX = """\
void main(float4 p : POSITION, float3 n : NORMAL, float4 col : COLOR0, float3 t : TEXCOORD1,
          out float4 clip : POSITION, out float4 o0 : TEXCOORD0, out float4 o1 : TEXCOORD1,
          out float4 o2 : TEXCOORD2)
{
    clip = float4(p.xy * 2.0, 0.0, 1.0);
    o0 = float4(n, 1.0);
    o1 = col;
    o2 = float4(t, 1.0);
}
"""
UNIFORM_FRAGMENT = """\
float4 main(float4 a : TEXCOORD0, uniform int k, uniform bool flag, uniform float3 w[2],
            uniform float2x3 M) : COLOR
{
    float r = flag ? 0.25 : 0.75;
    float g = k / 8.0;
    float b = dot(w[1], float3(1, 1, 1)) * 0.1;
    float alpha = M[1][2];
    return float4(r, g, b, alpha);
}
"""
SELECT_FRAGMENT = """\
float4 main(float4 o0 : TEXCOORD0, float4 o1 : TEXCOORD1, float4 o2 : TEXCOORD2,
            uniform float which) : COLOR
{
    float4 v = which < 0.5 ? o0 : (which < 1.5 ? o1 : o2);
    return float4(v.xyz * 0.5 + 0.5, 1.0);
}
"""


def _write(tmp_path: Path, name: str, text: str) -> str:
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def _pair(tmp_path: Path, vertex: str, fragment: str):
    v, f, _ = compile_programs(_write(tmp_path, "v.cg", vertex), _write(tmp_path, "f.cg", fragment))
    return v, f


def _bind(runner, uniforms=None, textures=None, camera=None, state=None):
    w, h = runner.size
    return bind_parameters(
        (runner.vertex, runner.fragment),
        GLState.from_camera(camera or Camera(), w, h),
        uniforms=uniforms or {},
        state_bindings=state or {},
        textures=textures or {},
    )


def _random_png(path: Path, w: int, h: int, seed: int = 1) -> np.ndarray:
    rgb = np.random.default_rng(seed).integers(0, 256, (h, w, 3), dtype=np.uint8)
    Image.fromarray(rgb, "RGB").save(path)
    return rgb


# ----------------------------------------------------------------------------- pictures


def test_full_screen_quad_shows_the_texture_texel_for_texel(tmp_path):
    w, h = 24, 10
    texels = _random_png(tmp_path / "t.png", w, h)
    v, f = _pair(tmp_path, FULLSCREEN_VERTEX, TEXTURE_FRAGMENT)
    runner = CPURunner(v, f, (w, h))
    runner.set_mesh(quad())
    tex = {"decal": TextureSpec(str(tmp_path / "t.png"), "nearest")}
    img = runner.render(_bind(runner, textures=tex), (0, 0, 0))
    # bottom row first, as the GPU runner returns it: flipped, it is the file
    assert np.array_equal(img[::-1, :, :3], texels)
    assert (img[..., 3] == 255).all()


def test_default_camera_covers_the_projected_square(tmp_path):
    w, h = 101, 77
    v, f, _ = compile_programs(str(LAB / "task1_vertex.cg"), str(LAB / "task1_fragment.cg"))
    runner = CPURunner(v, f, (w, h))
    runner.set_mesh(quad())
    result = runner.render_result(
        _bind(runner, state={"modelViewProj": "MODELVIEW_PROJECTION"}), (0, 0, 0.3)
    )
    # the square's corners (±0.5, ±0.5, 0) seen from (0, 0, 4) with gluPerspective(45, w/h)
    t = math.tan(math.radians(22.5))
    half_x = 0.5 / 4.0 / (t * w / h) * w / 2
    half_y = 0.5 / 4.0 / t * h / 2
    xc = np.arange(w) + 0.5
    yc = np.arange(h) + 0.5
    inside = (np.abs(yc[:, None] - h / 2) < half_y) & (np.abs(xc[None, :] - w / 2) < half_x)
    assert np.array_equal(result.coverage, inside)
    # window depth of the plane z = 0 at distance 4 (near 1, far 100)
    n_, f_ = 1.0, 100.0
    z_ndc = (f_ + n_) / (f_ - n_) - 2 * f_ * n_ / ((f_ - n_) * 4.0)
    assert np.allclose(result.depth[inside], (z_ndc + 1) / 2, atol=2.0 / (1 << 24))
    assert (result.depth[~inside] == 1.0).all()


@pytest.mark.parametrize("precision", ["float32", "float64", "float16"])
def test_lambert_on_a_square_facing_the_camera(tmp_path, precision):
    v, f, _ = compile_programs(str(LAB / "task2_vertex.cg"), str(LAB / "task2_fragment.cg"))
    runner = CPURunner(v, f, (32, 32), precision=precision)
    assert runner.programs[1].float_dtype == np.dtype(precision)
    runner.set_mesh(quad())
    light = (0.6, 0.0, 0.8)
    b = _bind(
        runner,
        uniforms={"lightDir": light},
        state={"modelViewProj": "MODELVIEW_PROJECTION",
               "modelViewIT": "MODELVIEW:INVERSE_TRANSPOSE"},
    )  # fmt: skip
    result = runner.render_result(b, (0, 0, 0))
    inside = result.image[result.coverage]
    assert len(inside) >= 64
    assert (inside[:, :3] == round(0.8 * 255)).all()


def _attribute_image(tmp_path, mesh, which, routing=None):
    v, f = _pair(tmp_path, ATTRIBUTE_VERTEX, SELECT_FRAGMENT)
    runner = CPURunner(v, f, (8, 8))
    warnings = runner.set_mesh(mesh, parse_routing(routing or {}))
    img = runner.render(_bind(runner, uniforms={"which": (float(which),)}), (0, 0, 0))
    return img[4, 4, :3].astype(int), warnings


def _expected(v):
    return [round((c * 0.5 + 0.5) * 255) for c in v]


def test_missing_attributes_read_opengls_current_values(tmp_path):
    bare = quad()
    bare = Mesh("bare", bare.positions, bare.indices)  # positions only
    colour, warnings = _attribute_image(tmp_path, bare, 1)
    assert colour.tolist() == _expected((1, 1, 1))  # glColor's initial (1, 1, 1, 1)
    normal, _ = _attribute_image(tmp_path, bare, 0)
    assert normal.tolist() == _expected((0, 0, 1))  # glNormal's initial (0, 0, 1)
    other, _ = _attribute_image(tmp_path, bare, 2)
    assert other.tolist() == _expected((0, 0, 0))  # generic attributes start at (0, 0, 0, 1)
    said = " ".join(w.message for w in warnings)
    assert all(w.code == "W3003" for w in warnings) and "has no normal" in said


def test_attributes_are_routed_by_semantic(tmp_path):
    routed, warnings = _attribute_image(tmp_path, quad(), 2, {"TEXCOORD1": "tangent"})
    assert routed.tolist() == _expected((1, 0, 0))  # the square's tangent
    normal, _ = _attribute_image(tmp_path, quad(), 0, {"TEXCOORD1": "tangent"})
    assert normal.tolist() == _expected((0, 0, 1))


def test_uniform_kinds_arrive_as_written(tmp_path):
    v, f = _pair(tmp_path, ATTRIBUTE_VERTEX, UNIFORM_FRAGMENT)
    runner = CPURunner(v, f, (8, 8))
    runner.set_mesh(quad())
    uniforms = {
        "k": (3.0,),
        "flag": (1.0,),
        "w": (9.0, 9.0, 9.0, 1.0, 2.0, 3.5),
        "M": (0.0, 0.0, 0.0, 0.0, 0.0, 0.4),
    }
    img = runner.render(_bind(runner, uniforms=uniforms), (0, 0, 0))
    expected = [0.25, 3 / 8, (1 + 2 + 3.5) * 0.1, 0.4]
    assert img[4, 4].tolist() == [round(c * 255) for c in expected]


def test_fragment_input_the_vertex_program_lacks_is_an_error(tmp_path):
    import cgpy
    from cgpy.ir.nodes import Stage
    from cgpy.runtime.host.params import HostProgram

    frag = "float4 main(float4 c : TEXCOORD5) : COLOR { return c; }\n"
    v = HostProgram.from_compiled(
        cgpy.compile(_write(tmp_path, "v.cg", FULLSCREEN_VERTEX), stage=Stage.VERTEX)
    )
    f = HostProgram.from_compiled(
        cgpy.compile(_write(tmp_path, "f.cg", frag), stage=Stage.FRAGMENT)
    )
    with pytest.raises(CgError) as info:
        CPURunner(v, f, (4, 4))
    d = info.value.diagnostics[0]
    assert d.code == "E3030" and "TEXCOORD5" in d.message


def test_scene_frames_follow_the_animation(tmp_path):
    scene = Scene(
        vertex=str(LAB / "task1_vertex.cg"),
        fragment=str(LAB / "task1_fragment.cg"),
        mesh="quad",
        size=(64, 64),
        state={"modelViewProj": "MODELVIEW_PROJECTION"},
        frames=3,
        spin=60.0,
    )
    v, f, _ = compile_programs(scene.vertex, scene.fragment)
    r = CPUSceneRenderer(scene, v, f)
    covered = [int(r.render_result(frame).coverage.sum()) for frame in r.frames()]
    r.release()
    # turned 60 and 120 degrees about y, the square shows about cos(60°) of its width
    assert covered[0] > 0
    assert 0.35 < covered[1] / covered[0] < 0.65
    assert abs(covered[2] - covered[1]) <= 0.1 * covered[1]


# ----------------------------------------------------------------------------- check mode


def _line_of(text: str, needle: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if needle in line)


def test_check_mode_counts_and_locates_the_nans(tmp_path):
    w, h = 40, 16
    v, f = _pair(tmp_path, FULLSCREEN_VERTEX, NAN_FRAGMENT)
    runner = CPURunner(v, f, (w, h), check=True)
    runner.set_mesh(quad())
    split = 15.0  # pixel centres x + 0.5 < 15: columns 0..14
    result = runner.render_result(
        _bind(runner, uniforms={"zero": (0.0,), "split": (split,)}), (0, 0, 0)
    )
    report = result.nonfinite
    assert report is not None
    left = int(split) * h
    assert report.count == left and report.counts()["NaN"] == left
    assert (report.kind[:, : int(split)] == NAN).all() and (report.kind[:, int(split) :] == 0).all()
    assert report.sites[0].count == left
    assert report.sites[0].where == f"{tmp_path / 'f.cg'}:{_line_of(NAN_FRAGMENT, 'sqrt')}"
    assert "sqrt(zero - 1.0)" in (report.sites[0].text or "")
    # the right half computed log(0) = -Inf, which max() swallowed
    assert report.hidden == (w - int(split)) * h
    # what was written: llvmpipe's rule, NaN -> 0
    assert (result.image[:, : int(split), 1] == 0).all()
    assert (result.image[:, int(split) :, 1] == round(0.5 * 255)).all()


def test_check_mode_tells_infinities_apart(tmp_path):
    v, f = _pair(tmp_path, FULLSCREEN_VERTEX, INF_FRAGMENT)
    runner = CPURunner(v, f, (8, 16), check=True)
    runner.set_mesh(quad())
    result = runner.render_result(_bind(runner, uniforms={"zero": (0.0,)}), (0, 0, 0))
    report = result.nonfinite
    assert report.counts() == {"NaN": 0, "+Inf": 4 * 8, "-Inf": 4 * 8}
    assert (report.kind[:4] == POS_INF).all() and (report.kind[12:] == NEG_INF).all()
    lines = {s.where.rsplit(":", 1)[1] for s in report.sites}
    assert lines == {str(_line_of(INF_FRAGMENT, "1.0 / zero")),
                     str(_line_of(INF_FRAGMENT, "-1.0 / zero"))}  # fmt: skip
    assert (result.image[:4, :, 0] == 255).all() and (result.image[12:, :, 2] == 0).all()
    mask = report.mask_image()
    assert tuple(mask[0, 0, :3]) == (255, 255, 0) and tuple(mask[15, 0, :3]) == (0, 96, 255)
    assert tuple(mask[8, 0, :3]) == (64, 64, 64)


def test_mask_path_sits_beside_the_output():
    assert mask_path("out/teapot.png") == "out/teapot.nonfinite.png"
    assert mask_path("spin.gif") == "spin.nonfinite.png"
    assert mask_path("f%03d.png") == "f.nonfinite.png"


# ----------------------------------------------------------------------------- backend choice


def _failing(message="eglGetDisplay failed"):
    from cgpy.core.diagnostics import error

    def create():
        raise error("E3010", f"cannot create an OpenGL 3.3 context ({message})")

    return create


def _unused():
    raise AssertionError("no context should be asked for")


def test_auto_falls_back_to_numpy_without_a_context():
    choice = backend.choose("auto", create_context=_failing())
    assert choice.name == "numpy" and "eglGetDisplay failed" in choice.why


def test_gpu_without_a_context_is_an_error():
    with pytest.raises(CgError):
        backend.choose("gpu", create_context=_failing())


def test_check_and_precision_choose_numpy_under_auto():
    assert backend.choose("auto", check=True, create_context=_unused).name == "numpy"
    assert backend.choose("auto", precision="float64", create_context=_unused).name == "numpy"
    assert backend.choose("numpy", create_context=_unused).name == "numpy"


def test_gpu_with_numpy_only_options_is_a_usage_problem():
    opts = backend.RenderOptions
    assert opts(backend="gpu", precision="float64", check=False).conflict()
    assert opts(backend="gpu", precision=None, check=True).conflict()
    assert opts(backend="gpu", precision="float32", check=False).conflict() is None
    assert opts(backend="auto", precision="float16", check=True).conflict() is None


# ----------------------------------------------------------------------------- cgpy run


def _cgpy(*args: str, cwd: Path, env: dict[str, str] | None = None):
    full = {**os.environ, **(env or {})}
    full["PYTHONPATH"] = str(ROOT) + os.pathsep + full.get("PYTHONPATH", "")
    return subprocess.run([sys.executable, "-m", "cgpy.cli.main", *args], cwd=cwd,
                          capture_output=True, text=True, env=full)  # fmt: skip


def test_run_numpy_backend_draws_the_texture(tmp_path):
    w, h = 16, 12
    texels = _random_png(tmp_path / "t.png", w, h, seed=7)
    _write(tmp_path, "v.cg", FULLSCREEN_VERTEX)
    _write(tmp_path, "f.cg", TEXTURE_FRAGMENT)
    done = _cgpy("run", "v.cg", "f.cg", "--mesh", "quad", "--size", f"{w}x{h}",
                 "--texture", "decal=t.png", "--filter", "nearest", "--backend", "numpy",
                 "-o", "out.png", cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert np.array_equal(np.asarray(Image.open(tmp_path / "out.png"))[..., :3], texels)


def test_run_auto_without_opengl_says_it_used_numpy(tmp_path):
    _write(tmp_path, "v.cg", FULLSCREEN_VERTEX)
    _write(tmp_path, "f.cg", TEXTURE_FRAGMENT)
    _random_png(tmp_path / "t.png", 4, 4)
    env = {"CGPY_GL_BACKEND": "no-such-backend", "DISPLAY": ""}
    done = _cgpy("run", "v.cg", "f.cg", "--mesh", "quad", "--size", "8x8",
                 "--texture", "decal=t.png", "-o", "out.png", cwd=tmp_path, env=env)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "backend numpy (no OpenGL context" in done.stderr
    assert (tmp_path / "out.png").is_file()


def test_run_check_prints_the_count_and_the_line_and_writes_the_mask(tmp_path):
    _write(tmp_path, "v.cg", FULLSCREEN_VERTEX)
    _write(tmp_path, "f.cg", NAN_FRAGMENT)
    done = _cgpy("run", "v.cg", "f.cg", "--mesh", "quad", "--size", "32x8",
                 "--uniform", "zero=0", "--uniform", "split=10", "--check",
                 "-o", "nan.png", cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "backend numpy (--check" in done.stderr
    assert f"check: {10 * 8} of {32 * 8} visible fragments are NaN or infinite" in done.stdout
    assert f"f.cg:{_line_of(NAN_FRAGMENT, 'sqrt')}" in done.stdout
    mask = np.asarray(Image.open(tmp_path / "nan.nonfinite.png"))
    assert (mask[:, :10, :3] == (255, 0, 0)).all() and (mask[:, 10:, :3] == (64, 64, 64)).all()


def test_run_gpu_with_check_is_a_usage_error(tmp_path):
    _write(tmp_path, "v.cg", FULLSCREEN_VERTEX)
    _write(tmp_path, "f.cg", NAN_FRAGMENT)
    done = _cgpy("run", "v.cg", "f.cg", "--backend", "gpu", "--check", "-o", "x.png",
                 cwd=tmp_path)  # fmt: skip
    assert done.returncode == 2 and "--check needs --backend numpy" in done.stderr
    assert "Traceback" not in done.stderr


def test_run_numpy_animation_writes_every_frame(tmp_path):
    done = _cgpy("run", str(ROOT / "examples" / "lab5" / "task2_lambert_spin.toml"),
                 "--size", "48x48", "--frames", "3", "--backend", "numpy",
                 "-o", "f%02d.png", cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stderr
    frames = [np.asarray(Image.open(tmp_path / f"f{k:02d}.png")) for k in range(3)]
    assert not np.array_equal(frames[0], frames[1])  # the teapot turned
