"""The GPU runner, image against independent expectations (never against its own output).

* Lambert on a finely tessellated sphere against the per-pixel value of the ray-sphere normal.
* A textured quad facing the camera against the image file's texels (orientation, wrap, filters).
* The default camera: which pixels a quad covers, projected here with the formulas written out.
* Depth test, attribute aliasing and re-routing, OpenGL's current values for missing attributes,
  uniform kinds (int, bool, arrays, a non-square matrix), state semantics binding themselves.
* Failures: GLSL that does not compile (a cgpy bug, said so), no GL context.

Programs are hand-written GLSL following the naming contract (``helpers/glsl_programs.py``);
``test_lab_*`` run the lab's own Cg files through cgpy.compile and the GLSL backend.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from helpers import glsl_programs as progs

from cgpy.core.diagnostics import CgError
from cgpy.runtime.assets.meshes import Mesh, quad, sphere
from cgpy.runtime.gpu import gl
from cgpy.runtime.gpu.gl import GLRunner
from cgpy.runtime.host.params import TextureSpec, bind_parameters
from cgpy.runtime.host.renderer import parse_routing
from cgpy.runtime.host.state import Camera, GLState

pytestmark = pytest.mark.gl

ROOT = Path(__file__).resolve().parent.parent
CLEAR = (0.0, 0.0, 0.3)
MVP = {"modelViewProj": "MODELVIEW_PROJECTION"}


def _is_clear(rgb: np.ndarray) -> np.ndarray:
    """0.3 * 255 = 76.5 is a rounding tie: llvmpipe gives 76 (float32, ties to even), others
    may give 77."""
    return (rgb[..., 0] == 0) & (rgb[..., 1] == 0) & (np.abs(rgb[..., 2] - 76.5) <= 0.5)


# ----------------------------------------------------------------------------- Lambert sphere


def _ray_sphere(w, h, fov, eye_dist, radius):
    """Eye-space ray through every pixel centre (row 0 at the bottom) against the sphere
    centred eye_dist in front of the camera: (hit mask, unit normal, closest approach / r)."""
    t = math.tan(math.radians(fov) / 2)
    x = ((np.arange(w) + 0.5) / w * 2 - 1) * t * (w / h)
    y = ((np.arange(h) + 0.5) / h * 2 - 1) * t
    d = np.stack(np.broadcast_arrays(x[None, :], y[:, None], -1.0), axis=-1)
    d = d / np.linalg.norm(d, axis=-1, keepdims=True)
    c = np.array([0.0, 0.0, -eye_dist])
    along = d @ c
    miss2 = eye_dist**2 - along**2  # squared distance of the centre from the ray
    hit = miss2 < radius**2
    s = along - np.sqrt(np.clip(radius**2 - miss2, 0, None))
    n = (d * s[..., None] - c) / radius
    return hit, n, np.sqrt(np.clip(miss2, 0, None)) / radius


@pytest.mark.parametrize("rotate", [(0.0, 0.0), (35.0, -20.0)])
def test_lambert_sphere_matches_the_analytic_normal(gl_context, rotate):
    w, h = 160, 120
    runner = GLRunner(progs.lambert_vertex(), progs.lambert_fragment(), (w, h), gl_context)
    runner.set_mesh(sphere(1.0, slices=256, stacks=128))
    light = np.array([1.0, 2.0, 3.0]) / math.sqrt(14.0)
    cam = Camera(rotate_y=rotate[0], rotate_x=rotate[1])
    b = bind_parameters(
        (runner.vertex, runner.fragment),
        GLState.from_camera(cam, w, h),
        uniforms={"lightDir": tuple(light)},
        state_bindings={**MVP, "modelViewIT": "MODELVIEW:INVERSE_TRANSPOSE"},
    )
    img = runner.render(b, CLEAR).astype(int)
    runner.release()
    hit, n, approach = _ray_sphere(w, h, 45.0, 4.0, 1.0)
    expected = np.round(np.clip(n @ light, 0, 1) * 255)
    inside = hit & (approach < 0.97)
    diff = np.abs(img[..., 0] - expected)[inside]
    assert inside.sum() > 3000
    assert diff.max() <= 2 and diff.mean() < 0.5
    assert np.array_equal(img[..., 0], img[..., 1]) and np.all(img[..., 3] == 255)
    outside = ~hit & (approach > 1.03)
    assert np.all(_is_clear(img[outside][:, :3]))


# ----------------------------------------------------------------------------- textures


def _square_mvp():
    """A uniform that maps the centred quad onto the whole viewport: diag(2, 2, 1, 1)."""
    return {"modelViewProj": tuple(np.diag([2.0, 2.0, 1.0, 1.0]).ravel())}


def _texture_file(tmp_path, w, h, seed=1):
    from PIL import Image

    rng = np.random.default_rng(seed)
    pixels = rng.integers(0, 256, size=(h, w, 3), dtype=np.uint8)  # row 0 = the file's top
    path = tmp_path / f"tex_{w}x{h}_{seed}.png"
    Image.fromarray(pixels, "RGB").save(path)
    return path, pixels


def _render_textured(gl_context, size, spec, tiling=1.0):
    runner = GLRunner(progs.passthrough_vertex("TEXCOORD0"), progs.texture_fragment(), size,
                      gl_context)  # fmt: skip
    runner.set_mesh(quad())
    b = bind_parameters(
        (runner.vertex, runner.fragment),
        GLState(),
        uniforms={**_square_mvp(), "tiling": (tiling,)},
        textures={"decal": spec},
    )
    img = runner.render(b)
    runner.release()
    return img[::-1, :, :3].astype(int)  # top row first, like the file


@pytest.mark.parametrize("filt", ["nearest", "linear"])
def test_textured_quad_shows_the_texels(gl_context, tmp_path, filt):
    path, pixels = _texture_file(tmp_path, 32, 16)
    img = _render_textured(gl_context, (32, 16), TextureSpec(str(path), filt))
    # every pixel centre falls on a texel centre: both filters give the texel itself, and the
    # file's top row is at t = 1, the top of the picture
    assert np.array_equal(img, pixels)


def test_texture_repeats(gl_context, tmp_path):
    path, pixels = _texture_file(tmp_path, 16, 8, seed=2)
    img = _render_textured(gl_context, (32, 16), TextureSpec(str(path), "nearest"), tiling=2.0)
    assert np.array_equal(img, np.tile(pixels, (2, 2, 1)))


def test_mipmap_filter_averages_what_linear_does_not(gl_context, tmp_path):
    path, pixels = _texture_file(tmp_path, 64, 64, seed=3)
    blocks = pixels.reshape(16, 4, 16, 4, 3).astype(float).mean(axis=(1, 3))
    mip = _render_textured(gl_context, (16, 16), TextureSpec(str(path), "mipmap"))
    lin = _render_textured(gl_context, (16, 16), TextureSpec(str(path), "linear"))
    # minified 4x: level 2 of the chain, each texel the mean of a 4x4 block of level 0
    assert np.abs(mip - blocks).max() <= 3
    # without mipmaps, bilinear reads just the 2x2 texels around each sample point
    two_by_two = pixels.reshape(16, 4, 16, 4, 3)[:, 1:3, :, 1:3].astype(float).mean(axis=(1, 3))
    assert np.abs(lin - two_by_two).max() <= 1
    assert np.abs(lin - blocks).mean() > 10


def test_unbound_sampler_reads_black_and_warns(gl_context):
    runner = GLRunner(progs.passthrough_vertex("TEXCOORD0"), progs.texture_fragment(), (8, 8),
                      gl_context)  # fmt: skip
    runner.set_mesh(quad())
    b = bind_parameters((runner.vertex, runner.fragment), GLState(), uniforms=_square_mvp())
    img = runner.render(b)
    runner.release()
    assert np.all(img == (0, 0, 0, 255))
    codes = [w.code for w in b.warnings]
    assert "W3002" in codes and "W3001" in codes  # the sampler, and `tiling` left at 1
    assert any("tiling" in w.message and "(1)" in w.message for w in b.warnings)


# ----------------------------------------------------------------------------- the camera


def _projected_quad_pixels(w, h, rotate_y):
    """Pixel centres inside the default camera's image of the centred unit quad, computed here:
    turn about y, move 4 back, divide by depth, map to the viewport.  Returns (inside, margin)
    where margin is each pixel's distance to the nearest edge in pixels."""
    a = math.radians(rotate_y)
    corners = np.array([(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)])
    x = corners[:, 0] * math.cos(a)
    z = -corners[:, 0] * math.sin(a) - 4.0
    y = corners[:, 1]
    t = math.tan(math.radians(45.0) / 2)
    px = (x / (-z * t * (w / h)) + 1) / 2 * w
    py = (y / (-z * t) + 1) / 2 * h
    poly = np.column_stack([px, py])
    cx, cy = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
    pts = np.stack([cx, cy], axis=-1)
    signed = []
    for k in range(4):
        p0, p1 = poly[k], poly[(k + 1) % 4]
        e = p1 - p0
        normal = np.array([-e[1], e[0]]) / np.linalg.norm(e)
        signed.append((pts - p0) @ normal)
    signed = np.stack(signed, axis=-1)
    return np.all(signed > 0, axis=-1), np.min(np.abs(signed), axis=-1)


@pytest.mark.parametrize("semantic", [None, "state.matrix.mvp"])
def test_default_camera_places_the_quad(gl_context, semantic):
    w, h = 200, 150
    vertex = progs.passthrough_vertex("TEXCOORD0", mvp_semantic=semantic)
    runner = GLRunner(vertex, progs.value_fragment(), (w, h), gl_context)
    runner.set_mesh(quad())
    state = GLState.from_camera(Camera(rotate_y=40.0), w, h)
    b = bind_parameters((vertex, runner.fragment), state, state_bindings={} if semantic else MVP)
    assert [u.source for u in b.uniforms] == ["semantic" if semantic else "state"]
    img = runner.render(b, CLEAR)
    runner.release()
    covered = ~_is_clear(img[..., :3].astype(int))
    inside, margin = _projected_quad_pixels(w, h, 40.0)
    clear_cut = margin > 0.5
    assert inside.sum() > 500
    assert np.array_equal(covered[clear_cut], inside[clear_cut])
    # and the texture coordinates arrive as (s, t, 0, 1): red grows to the right, green upwards
    rows, cols = np.nonzero(inside & (margin > 2))
    r = img[rows, cols, 0].astype(float)
    assert np.corrcoef(cols, r)[0, 1] > 0.95 and np.all(img[rows, cols, 2] == 0)


def test_depth_test_keeps_the_nearest(gl_context):
    """Two squares drawn far after near: with LESS the near one stays in front."""
    q = quad()
    near_pos = q.positions.copy()
    far_pos = q.positions * (2, 2, 1) + (0, 0, -0.5)
    mesh = Mesh(
        "two squares",
        positions=np.concatenate([near_pos, far_pos]).astype(np.float32),
        indices=np.concatenate([q.indices, q.indices + 4]).astype(np.uint32),
        colors=np.array([(1, 0, 0, 1)] * 4 + [(0, 1, 0, 1)] * 4, dtype=np.float32),
    )
    vertex = progs.passthrough_vertex("COLOR0")
    runner = GLRunner(vertex, progs.value_fragment(), (64, 64), gl_context)
    assert runner.set_mesh(mesh) == []
    b = bind_parameters((vertex, runner.fragment), GLState.from_camera(Camera(), 64, 64),
                        state_bindings=MVP)  # fmt: skip
    img = runner.render(b, CLEAR)
    runner.release()
    assert tuple(img[32, 32, :3]) == (255, 0, 0)  # both cover the centre
    # the near square spans pixels 22..41 across, the far one 15..48
    assert tuple(img[32, 18, :3]) == (0, 255, 0)  # only the far one out here
    assert _is_clear(img[32, 8, :3].astype(int))


# ----------------------------------------------------------------------------- attributes


def _attribute_image(gl_context, semantic, mesh, routing=None):
    vertex = progs.passthrough_vertex(semantic)
    runner = GLRunner(vertex, progs.value_fragment(encode=True), (8, 8), gl_context)
    warnings = runner.set_mesh(mesh, parse_routing(routing or {}))
    b = bind_parameters((vertex, runner.fragment), GLState(), uniforms=_square_mvp())
    img = runner.render(b)
    runner.release()
    return img[4, 4, :3].astype(int), warnings


@pytest.mark.parametrize(
    "semantic, routing, expected",
    [
        ("NORMAL", None, (0.0, 0.0, 1.0)),  # NORMAL = ATTR2
        ("ATTR2", None, (0.0, 0.0, 1.0)),  # the same slot by number
        ("TANGENT", None, (1.0, 0.0, 0.0)),  # ATTR14
        ("BINORMAL", None, (0.0, 1.0, 0.0)),  # ATTR15
        ("TEXCOORD1", {"TEXCOORD1": "tangent"}, (1.0, 0.0, 0.0)),  # the lab's glMultiTexCoord
        ("TEXCOORD2", {"TEXCOORD2": "bitangent"}, (0.0, 1.0, 0.0)),
        ("ATTR9", {"TEXCOORD1": "normal"}, (0.0, 0.0, 1.0)),  # TEXCOORD1 aliases ATTR9
    ],
)
def test_attributes_reach_their_semantics(gl_context, semantic, routing, expected):
    px, warnings = _attribute_image(gl_context, semantic, quad(), routing)
    assert warnings == []
    want = np.round((np.asarray(expected) * 0.5 + 0.5) * 255)
    assert np.abs(px - want).max() <= 1


@pytest.mark.parametrize(
    "semantic, expected", [("COLOR0", (1, 1, 1)), ("TEXCOORD3", (0, 0, 0)), ("NORMAL", (0, 0, 1))]
)
def test_missing_attributes_read_opengls_current_values(gl_context, semantic, expected):
    bare = Mesh("bare", quad().positions, quad().indices)
    px, warnings = _attribute_image(gl_context, semantic, bare)
    assert len(warnings) == 1 and warnings[0].code == "W3003"
    want = np.round((np.asarray(expected) * 0.5 + 0.5) * 255)
    assert np.abs(px - want).max() <= 1


def test_bad_routing_is_an_error():
    with pytest.raises(CgError, match="no vertex attribute semantic"):
        parse_routing({"WPOS": "normal"})
    with pytest.raises(CgError, match="no mesh attribute 'uv'"):
        parse_routing({"TEXCOORD1": "uv"})


# ----------------------------------------------------------------------------- uniforms


def test_uniform_kinds_arrive_as_written(gl_context):
    frag = progs.uniforms_fragment()
    vertex = progs.passthrough_vertex("TEXCOORD0")
    runner = GLRunner(vertex, frag, (4, 4), gl_context)
    runner.set_mesh(quad())
    m = np.array([[0.1, 0.2, 0.3], [0.3, -0.2, 0.1]])  # Cg rows
    colors = np.array([[0.1, 0.1, 0.1, 0], [0.9, 0.9, 0.9, 0], [0.2, 0.3, 0.4, 0]])
    b = bind_parameters(
        (vertex, frag),
        GLState(),
        uniforms={**_square_mvp(), "M": tuple(m.ravel()), "k": (2,), "flag": (1,),
                  "colors": tuple(colors.ravel())},
    )  # fmt: skip
    img = runner.render(b).astype(int)
    mv = m @ [1.0, 2.0, 3.0] / 10.0  # mul(M, v): v as a column
    want = np.array([mv[0], mv[1], 0.2 + 0.5]) + colors[2, :3] - colors[0, :3]
    assert np.abs(img[2, 2, :3] - np.round(np.clip(want, 0, 1) * 255)).max() <= 1


# ----------------------------------------------------------------------------- failures


def test_glsl_compile_failure_is_reported_as_a_cgpy_bug(gl_context):
    bad = progs.value_fragment()
    bad.glsl = bad.glsl.replace("void main() {", "#line 7\nvoid main() { undefined_thing;")
    with pytest.raises(CgError) as info:
        GLRunner(progs.passthrough_vertex(), bad, (4, 4), gl_context)
    d = info.value.diagnostics[0]
    assert d.code == "E3040" and "bug in cgpy" in d.message and bad.label in d.message
    assert d.span is not None and d.span.file == bad.label and d.span.line == 7
    assert any("undefined_thing" in n for n in d.notes)


def test_fragment_input_without_vertex_output_is_caught_before_gl(gl_context):
    """Mesa links such a pair without complaint (the input reads garbage); cgpy refuses it."""
    frag = progs.lambert_fragment()
    frag.parameters.append(progs.fin("eye", progs.FLOAT3, "TEXCOORD1"))
    with pytest.raises(CgError) as info:
        GLRunner(progs.passthrough_vertex(), frag, (4, 4), gl_context)
    d = info.value.diagnostics[0]
    assert d.code == "E3030" and "TEXCOORD1" in d.message and "lambert_fragment.cg" in d.message


def test_no_gl_context_says_what_to_install(monkeypatch):
    import moderngl

    def fail(*args, **kwargs):
        raise Exception("eglGetDisplay failed")

    monkeypatch.setattr(moderngl, "create_standalone_context", fail)
    monkeypatch.delenv("DISPLAY", raising=False)
    with pytest.raises(CgError) as info:
        gl._new_context()  # create_context() would hand back the process's shared context
    d = info.value.diagnostics[0]
    assert d.code == "E3010" and "eglGetDisplay failed" in d.message
    assert any("libegl" in n for n in d.notes)


# ----------------------------------------------------------------------------- the lab's programs

LAB = ROOT / "examples" / "lab5"


def _lab_renderer(gl_context, scene_name, mesh, size, **overrides):
    from cgpy.runtime.gpu.gl import GPUSceneRenderer
    from cgpy.runtime.host.params import compile_programs
    from cgpy.runtime.host.scene import load_scene

    scene = load_scene(LAB / f"{scene_name}.toml").with_overrides(size=size, **overrides)
    v, f, _ = compile_programs(scene.vertex, scene.fragment)
    return scene, GPUSceneRenderer(scene, v, f, ctx=gl_context, mesh=mesh)


def _phong(n, e, light, kd, ks, shininess):
    h = light + e
    h /= np.linalg.norm(h, axis=-1, keepdims=True)
    return kd * np.clip(n @ light, 0, 1) + ks * np.maximum(np.sum(n * h, -1), 0) ** shininess


def _cook_torrance(n, e, light, kd, ks, m, ior):
    h = light + e
    h /= np.linalg.norm(h, axis=-1, keepdims=True)
    n_l = np.clip(n @ light, 0, 1)
    n_e = np.clip(np.sum(n * e, -1), 1e-4, 1.0)
    n_h = np.maximum(np.sum(n * h, -1), 1e-4)
    e_h = np.maximum(np.sum(e * h, -1), 1e-4)
    d = np.exp(-(1 - n_h**2) / (m**2 * n_h**2)) / (m**2 * n_h**4)  # Beckmann
    f = ior + (1 - ior) * (1 - n_e) ** 5  # Schlick
    g = np.minimum(2 * n_h * n_e / e_h, 2 * n_h * n_l / e_h)  # the handout's G
    return kd * n_l + ks * d * g * f / n_e


@pytest.mark.parametrize("task", ["task2_lambert", "task3_phong", "task4_cook_torrance",
                                  "task4_light_above"])  # fmt: skip
def test_lab_lighting_on_a_sphere_matches_the_formulas(gl_context, task):
    w, h = 160, 120
    scene, r = _lab_renderer(gl_context, task, sphere(1.0, slices=384, stacks=192), (w, h))
    img = r.render(next(iter(r.frames())))[..., 0].astype(float)
    r.release()
    eye_dist = scene.camera.eye[2]
    hit, n, approach = _ray_sphere(w, h, scene.camera.fov, eye_dist, 1.0)
    # the eye-space hit point P = (n r + centre); E = -P / |P|
    p = n + np.array([0.0, 0.0, -eye_dist])
    e = -p / np.linalg.norm(p, axis=-1, keepdims=True)
    u = scene.uniforms
    light = np.asarray(u["lightDir"]) / np.linalg.norm(u["lightDir"])
    if task == "task2_lambert":
        value = np.clip(n @ light, 0, 1)
    elif task == "task3_phong":
        value = _phong(n, e, light, u["kd"][0], u["ks"][0], u["shininess"][0])
    else:
        value = _cook_torrance(n, e, light, u["kd"][0], u["ks"][0], u["m"][0], u["n"][0])
    expected = np.round(np.clip(value, 0, 1) * 255)
    inside = hit & (approach < 0.9)
    diff = np.abs(img - expected)[inside]
    assert inside.sum() > 2000
    assert diff.max() <= 3 and diff.mean() < 0.5, (diff.max(), diff.mean())


def _quad_texcoords(scene, w, h):
    """(s, t) of the lab's square under every pixel centre: the eye ray taken back to object
    space and met with the plane z = 0.  NaN where the ray misses the square."""
    state = GLState.from_camera(scene.camera, w, h)
    inv = np.linalg.inv(state.modelview)
    t = math.tan(math.radians(scene.camera.fov) / 2)
    x = ((np.arange(w) + 0.5) / w * 2 - 1) * t * (w / h)
    y = ((np.arange(h) + 0.5) / h * 2 - 1) * t
    d = np.stack(np.broadcast_arrays(x[None, :], y[:, None], -1.0, 0.0), axis=-1) @ inv.T
    o = inv @ [0.0, 0.0, 0.0, 1.0]
    k = -o[2] / d[..., 2]
    hit = o[None, None, :3] + k[..., None] * d[..., :3]
    st = hit[..., :2] + 0.5
    st[np.any((st < 0) | (st > 1), axis=-1)] = np.nan
    return st


def test_lab_task5_colours_are_the_texture_coordinates(gl_context):
    w, h = 120, 90
    # the scene's camera (rotate_x = 15 included), moved closer so the square fills the view
    scene, r = _lab_renderer(gl_context, "task5_texcoords", quad(), (w, h),
                             camera={"eye": (0.0, 0.0, 2.0)})  # fmt: skip
    img = r.render(next(iter(r.frames())))[..., :3].astype(float)
    r.release()
    st = _quad_texcoords(scene, w, h)
    on = ~np.isnan(st[..., 0])
    inner = on & np.all((st > 0.02) & (st < 0.98), axis=-1)
    assert inner.sum() > 1000
    assert np.abs(img[..., 0] - st[..., 0] * 255)[inner].max() <= 1.5
    assert np.abs(img[..., 1] - st[..., 1] * 255)[inner].max() <= 1.5
    assert np.all(img[inner][:, 2] == 0)


def test_lab_task6_is_tangent_space_lambert_of_the_normal_map(gl_context):
    from PIL import Image

    w, h = 160, 160
    scene, r = _lab_renderer(gl_context, "task6_normal_map", quad(), (w, h), filter="nearest")
    img = r.render(next(iter(r.frames())))[..., 0].astype(float)
    r.release()
    texels = np.asarray(Image.open(scene.textures["normalMap"].path).convert("RGB"), float)
    th, tw = texels.shape[:2]
    st = _quad_texcoords(scene, w, h)
    on = ~np.isnan(st[..., 0])
    fx, fy = st[..., 0] * tw, st[..., 1] * th
    # away from texel borders, where the nearest texel is not in doubt
    sure = on & (np.abs(fx - np.round(fx)) > 0.05) & (np.abs(fy - np.round(fy)) > 0.05)
    col = np.clip(np.floor(np.nan_to_num(fx)), 0, tw - 1).astype(int)
    row = th - 1 - np.clip(np.floor(np.nan_to_num(fy)), 0, th - 1).astype(int)  # t = 1: top row
    nm = 2.0 * texels[row, col] / 255.0 - 1.0
    nm /= np.linalg.norm(nm, axis=-1, keepdims=True)
    # the camera looks straight at the square: T, B, N are x, y, z in eye space too
    light = np.asarray(scene.uniforms["lightDir"]) / np.linalg.norm(scene.uniforms["lightDir"])
    expected = np.round(np.clip(nm @ light, 0, 1) * 255)
    assert sure.sum() > 5000
    assert np.abs(img - expected)[sure].max() <= 2
