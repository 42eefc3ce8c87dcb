"""Texture sampling (cgpy.backends.numpy.texture) against hand-worked cases and against llvmpipe.

The GL probes draw a full-screen triangle whose fragment shader computes texture coordinates
from gl_FragCoord with operations that are exact in float32 (power-of-two scales, small
offsets), so the CPU side can compute bit-identical coordinates and the comparison checks the
sampler alone.  The scene tests run the whole CPU pipeline with textures.
"""

from __future__ import annotations

from collections.abc import Mapping

import gpu_drivers
import numpy as np
import pytest

from cgpy.backends.numpy.texture import Texture, fast_log2, mipmap_chain
from cgpy.runtime.cpu import pipeline as cpu

F32 = np.float32


# -- hand-worked cases -----------------------------------------------------------------------


def ramp_texture(filter: str = "nearest", wrap: str = "repeat") -> Texture:
    """4×2 texture whose texel (i, j) (GL order, j = 0 at t = 0) has red = 10·i + 100·j."""
    gl_rows = np.zeros((2, 4, 4), np.uint8)
    for j in range(2):
        for i in range(4):
            gl_rows[j, i] = (10 * i + 100 * j, 0, 0, 255)
    return Texture.from_image(gl_rows, filter=filter, wrap=wrap, top_first=False)  # type: ignore[arg-type]


def red(t: Texture, coords: list[tuple[float, float]], lod: float | None = None) -> list[int]:
    out = t.sample(np.array(coords, np.float32), None if lod is None else np.full(len(coords), lod))
    return np.rint(out[:, 0] * 255).astype(int).tolist()


def test_nearest_picks_texel_under_the_coordinate():
    t = ramp_texture()
    # s·4 = 0.4 → texel 0; 1.2 → 1; 3.99 → 3; t·2 = 0.5 → row 0, 1.5 → row 1
    assert red(t, [(0.1, 0.25), (0.3, 0.25), (0.9975, 0.75)]) == [0, 10, 130]
    # repeat: s = 1.1 → 0.1 → texel 0; s = -0.1 → 0.9 → texel 3
    assert red(t, [(1.1, 0.25), (-0.1, 0.25)]) == [0, 30]
    c = ramp_texture(wrap="clamp")
    assert red(c, [(1.1, 0.25), (-0.1, 0.25), (0.5, 7.0)]) == [30, 0, 120]


def test_linear_weights_are_8_bit_fixed_point():
    t = ramp_texture("linear", "clamp")
    # texel centres are at (i + 0.5)/4: exactly on a centre the texel itself comes back
    assert red(t, [(0.125, 0.25), (0.375, 0.25)]) == [0, 10]
    # halfway between texels 0 and 1 (s = 0.25): u = 0.5, weight 128/256:
    # 0 + ((10·128 + 128) >> 8) = 5
    assert red(t, [(0.25, 0.25)]) == [5]
    # a quarter of the way (s = 0.1875): u = 0.25 → weight 64: (10·64 + 128) >> 8 = 3
    assert red(t, [(0.1875, 0.25)]) == [3]
    # vertical too: t = 0.5 is halfway between rows: 0 + ((100·128 + 128) >> 8) = 50
    assert red(t, [(0.125, 0.5)]) == [50]


def test_image_top_row_lands_at_t_equal_one():
    img = np.zeros((2, 1, 4), np.uint8)
    img[0] = (200, 0, 0, 255)  # top row of the picture
    img[1] = (50, 0, 0, 255)
    t = Texture.from_image(img, filter="nearest")
    assert red(t, [(0.5, 0.9), (0.5, 0.1)]) == [200, 50]


def test_channel_expansion_and_float_quantisation():
    t = Texture.from_image(np.array([[[0.5, 0.25, 1.0]]]), filter="nearest")
    got = np.rint(t.sample(np.array([[0.5, 0.5]]))[0] * 255).astype(int).tolist()
    assert got == [128, 64, 255, 255]  # rint(127.5) = 128 (even), rint(63.75) = 64, alpha 1
    g = Texture.from_image(np.array([[[0.7]]]), filter="nearest", format="float")
    assert np.allclose(g.sample(np.array([[0.5, 0.5]]))[0], [0.7, 0, 0, 1])


def test_fast_log2_is_mesas_piecewise_linear_log():
    x = np.array([1.0, 2.0, 4.0, 0.5, 3.0, 1.5, 6.0, 0.0])
    # exponent + mantissa − 1: exact at powers of two, 1 + 0.5 at 3, 0.5 at 1.5, 2.5 at 6
    assert fast_log2(x).tolist() == [0.0, 1.0, 2.0, -1.0, 1.5, 0.5, 2.5, -np.inf]


def test_lod_from_derivatives():
    t = Texture.from_image(np.zeros((64, 32, 4), np.uint8), filter="mipmap")
    # ds/dx = 4/32 → 4 texels per pixel along x → ρ = 4, λ = 2
    assert t.lod(4 / 32, 0.0, 0.0, 0.0) == 2.0
    # ρ is the larger of the two directions' lengths: (3, 4) texels → 5; ρ² = 25 = 1.5625·2⁴,
    # so λ = ½(4 + 0.5625)
    got = t.lod(0.0, 0.0, 3 / 32, 4 / 64)
    assert abs(got - 0.5 * 4.5625) < 1e-6
    assert abs(t.exact_lod(0.0, 0.0, 3 / 32, 4 / 64) - np.log2(5)) < 1e-9


def test_trilinear_blends_two_levels_with_8_bit_weight():
    t = Texture.from_image(np.zeros((4, 4, 4), np.uint8), filter="mipmap")
    t.levels[1][...] = 255  # level 0 black, level 1 white
    # λ = 0.25: weight ⌊0.25·256⌋ = 64: (255·64 + 128) >> 8 = 64
    assert red(t, [(0.5, 0.5)], lod=0.25) == [64]
    assert red(t, [(0.5, 0.5)], lod=0.0) == [0]  # λ ≤ 0: magnified, level 0
    assert red(t, [(0.5, 0.5)], lod=9.0) == [t.levels[-1][0, 0, 0, 0, 0]]  # clamped to last


def test_mipmap_chain_rounds_each_pair():
    level0 = np.array([[[0, 1], [0, 0]]], np.uint8)[..., None].repeat(4, -1)[None]
    chain = mipmap_chain(level0)
    # rows (0, 1) and (0, 0): ((0+1+1)>>1 + (0+0+1)>>1 + 1) >> 1 = (1 + 0 + 1) >> 1 = 1,
    # where a rounded 2×2 box average would give (1 + 2) >> 2 = 0
    assert [lv.shape[2:4] for lv in chain] == [(2, 2), (1, 1)]
    assert chain[1][0, 0, 0, 0, 0] == 1


def test_cube_face_selection():
    t = Texture.cube([np.full((2, 2, 4), 40 * f, np.uint8) for f in range(6)], filter="nearest")
    dirs = [(1, 0.1, 0.2), (-1, 0.3, 0), (0.1, 1, 0.2), (0, -1, 0.5), (0.2, 0.1, 1), (0, 0, -1)]
    assert red(t, dirs) == [0, 40, 80, 120, 160, 200]  # type: ignore[arg-type]


# -- against llvmpipe ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def gl(gl_context):
    return gl_context


@pytest.fixture(scope="module")
def driver(gl):
    """The expectations of the GL driver under test (``tests/gpu_drivers.py``): llvmpipe's
    are bit-exact; other drivers are compared with their NumPy driver model."""
    return gpu_drivers.for_context(gl)


def assert_texels(mine: np.ndarray, theirs: np.ndarray, driver, what: str = "") -> None:
    """The NumPy model's texels (float) against the driver's RGBA8 read-back: within the
    driver's level bound, and equal on its share of texels (llvmpipe: every texel)."""
    diff = np.abs(gpu_drivers.to8(mine, driver) - theirs.astype(int))
    share = (diff == 0).mean()
    assert diff.max() <= driver.texture_levels and share >= driver.texture_exact_share, (
        f"{what}: {driver.name}: {(diff > 0).mean():.2%} texels differ, max {diff.max()}"
    )


PROBE_VS = """#version 330
layout(location = 0) in vec2 pos;
void main() { gl_Position = vec4(pos, 0.0, 1.0); }
"""
PROBE_FS = """#version 330
uniform sampler2D tex;
uniform vec2 scale;
uniform vec2 offset;
uniform int mode;
out vec4 o;
void main() {
    vec2 st = (gl_FragCoord.xy - 0.5) * scale + offset;
    float lod = (gl_FragCoord.x - 0.5) / 16.0 - 1.0;
    if (mode == 0) o = texture(tex, st);
    else if (mode == 1) o = textureLod(tex, st, lod);
    else o = textureGrad(tex, st, vec2(scale.x * (gl_FragCoord.x - 0.5) / 8.0, 0.0),
                           vec2(0.0, scale.y * 3.0));
}
"""


def gl_texture(ctx, image_gl_order: np.ndarray, filter: str, wrap: str):
    import moderngl

    h, w = image_gl_order.shape[:2]
    tex = ctx.texture((w, h), 4, np.ascontiguousarray(image_gl_order).tobytes(), alignment=1)
    tex.repeat_x = tex.repeat_y = wrap == "repeat"
    if filter == "nearest":
        tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    elif filter == "linear":
        tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
    else:
        tex.build_mipmaps()
        tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
    return tex


def gl_probe(ctx, tex, size: tuple[int, int], uniforms: Mapping[str, object]) -> np.ndarray:
    w, h = size
    prog = ctx.program(vertex_shader=PROBE_VS, fragment_shader=PROBE_FS)
    for k, v in uniforms.items():
        if k in prog:
            prog[k].value = v
    vb = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], "f4").tobytes())
    vao = ctx.vertex_array(prog, [(vb, "2f", "pos")])
    color = ctx.texture((w, h), 4)
    fbo = ctx.framebuffer([color])
    fbo.use()
    ctx.viewport = (0, 0, w, h)
    fbo.clear()
    tex.use(0)
    prog["tex"].value = 0
    vao.render()
    img = np.frombuffer(fbo.read(components=4), np.uint8).reshape(h, w, 4).copy()
    for o in (vao, vb, color, fbo, prog):
        o.release()
    return img  # GL order, row 0 at the bottom


def probe_lanes(size: tuple[int, int], scale, offset) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The probe's texture coordinates and explicit LOD, lanes in 2×2 quads (as the CPU
    pipeline would hand them over), plus each lane's pixel index."""
    w, h = size
    qx, qy = np.meshgrid(np.arange(0, w, 2), np.arange(0, h, 2))
    x = (qx.ravel()[:, None] + np.array([0, 1, 0, 1])).ravel()
    y = (qy.ravel()[:, None] + np.array([0, 0, 1, 1])).ravel()
    st = np.stack(
        [
            x.astype(F32) * F32(scale[0]) + F32(offset[0]),
            y.astype(F32) * F32(scale[1]) + F32(offset[1]),
        ],
        axis=1,
    )
    lod = x.astype(F32) / F32(16) - F32(1)
    return st, lod, y * w + x


def to8(texels: np.ndarray) -> np.ndarray:
    return np.rint(texels * 255).astype(int)


CASES = [
    ((16, 16), "repeat"),
    ((32, 8), "clamp"),
    ((5, 7), "repeat"),
    ((12, 10), "clamp"),
]


def _has_odd_level(w: int, h: int) -> bool:
    """Whether glGenerateMipmap meets an odd size (other than 1) anywhere in the chain: 12×10
    is even, but its level 1 is 6×5."""
    while w > 1 or h > 1:
        if (w > 1 and w % 2) or (h > 1 and h % 2):
            return True
        w, h = max(1, w // 2), max(1, h // 2)
    return False


def test_odd_levels_are_found_below_the_base():
    assert not _has_odd_level(16, 16) and not _has_odd_level(32, 8)
    assert _has_odd_level(12, 10) and _has_odd_level(5, 7) and _has_odd_level(6, 1)


@pytest.mark.parametrize("name", sorted(gpu_drivers.DRIVERS))
def test_each_drivers_texture_bound_still_catches_planted_errors(name):
    """The texel bound of every driver, NVIDIA's looser share included, against its own model
    with an error planted: a half-texel shift, the other wrap mode, nearest for linear, the
    wrong mipmap level.  Each must fail the bound; the model itself must pass it."""
    driver = gpu_drivers.DRIVERS[name]
    rng = np.random.default_rng(3)
    img = rng.integers(0, 256, (16, 16, 4)).astype(np.uint8)
    st, lod, _ = probe_lanes((128, 64), (1 / 64, 1 / 32), (-0.25, -0.5))
    def texture(**kw):  # noqa: ANN003, ANN202
        args = {"filter": "linear", "wrap": "repeat", "top_first": False, "model": name} | kw
        return Texture.from_image(img, **args)

    truth = gpu_drivers.to8(texture().sample(st), driver)
    assert_texels(texture().sample(st), truth, driver, "the model itself")
    half = st + np.array([0.5 / 16, 0], np.float32)
    planted = {
        "half-texel shift": texture().sample(half),
        "clamp for repeat": texture(wrap="clamp").sample(st),
        "nearest for linear": texture(filter="nearest").sample(st),
        "one level off": texture(filter="mipmap").sample(st, np.full(len(st), 1, np.float32)),
    }
    for what, texels in planted.items():
        with pytest.raises(AssertionError):
            assert_texels(texels, truth, driver, what)


@pytest.mark.gl
@pytest.mark.parametrize("filter", ["nearest", "linear", "mipmap"])
@pytest.mark.parametrize(("tex_size", "wrap"), CASES)
def test_probe_matches_the_driver(gl, driver, filter, tex_size, wrap):
    """llvmpipe bit for bit; other drivers through their model, within their bound."""
    rng = np.random.default_rng(sum(tex_size))
    img = rng.integers(0, 256, (tex_size[1], tex_size[0], 4)).astype(np.uint8)
    if filter == "mipmap" and not driver.odd_mipmaps_modelled and _has_odd_level(*tex_size):
        pytest.skip(f"{driver.name}'s glGenerateMipmap of odd sizes is not modelled")
    tex = gl_texture(gl, img, filter, wrap)
    mine = Texture.from_image(img, filter=filter, wrap=wrap, top_first=False, model=driver.name)
    size = (128, 64)
    for scale, offset in [((1 / 64, 1 / 32), (-0.25, -0.5)), ((3 / 256, 5 / 512), (0.3, 0.07))]:
        for mode in (0, 1, 2) if filter == "mipmap" else (0,):
            g = gl_probe(gl, tex, size, {"scale": scale, "offset": offset, "mode": mode})
            st, lod, pix = probe_lanes(size, scale, offset)
            if mode == 0:
                out = mine.sample_quads(st)
            elif mode == 1:
                out = mine.sample(st, lod)
            else:
                x = (pix % size[0]).astype(F32)
                zero = np.zeros_like(x)
                dx = np.stack([F32(scale[0]) * (x / F32(8)), zero], 1)
                dy = np.stack([zero, np.full_like(x, F32(scale[1]) * F32(3))], 1)
                out = mine.sample_grad(st, dx, dy)
            assert_texels(out, g.reshape(-1, 4)[pix], driver, f"mode {mode}")
    tex.release()


@pytest.mark.gl
def test_mipmap_chain_equals_glGenerateMipmap(gl, driver):
    """llvmpipe: every level bit for bit.  NVIDIA (even sizes only; its odd-size filter is
    not modelled): the box average, all but the exact halves it rounds up (0.7 % measured)."""
    rng = np.random.default_rng(5)
    sizes = [(16, 16), (20, 6), (7, 13)] if driver.odd_mipmaps_modelled else [(16, 16), (64, 32)]
    for w, h in sizes:
        img = rng.integers(0, 256, (h, w, 4)).astype(np.uint8)
        tex = gl.texture((w, h), 4, img.tobytes(), alignment=1)
        tex.build_mipmaps()
        chain = mipmap_chain(img[None, None], driver.name)
        for level, mine in enumerate(chain):
            lh, lw = mine.shape[2:4]
            theirs = np.frombuffer(tex.read(level=level, alignment=1), np.uint8)
            diff = theirs.reshape(lh, lw, 4).astype(int) - mine[0, 0]
            if driver.odd_mipmaps_modelled:
                assert not diff.any(), (w, h, level)
                continue
            # the box average with halves rounded down, except that the driver rounds some
            # exact halves up: differences are +1 and only at halves of the previous level
            prev = chain[level - 1][0, 0].astype(int) if level else None
            assert diff.min() >= 0 and diff.max() <= 1, (w, h, level)
            if prev is not None and diff.any():
                total = sum(prev[i::2, j::2] for i in (0, 1) for j in (0, 1))
                assert ((total % 4 == 2) | (diff == 0)).all(), (w, h, level)
        tex.release()


SCENE_VS = """#version 330
layout(location = 0) in vec4 cg_ATTR0;
layout(location = 8) in vec4 cg_ATTR8;
uniform mat4 mvp;
out vec4 cg_TEXCOORD0;
void main() { gl_Position = mvp * cg_ATTR0; cg_TEXCOORD0 = cg_ATTR8; }
"""
SCENE_FS = """#version 330
in vec4 cg_TEXCOORD0;
uniform sampler2D decal;
out vec4 o;
void main() { o = vec4(texture(decal, cg_TEXCOORD0.xy).rgb, 1.0); }
"""


def perspective(fov: float, aspect: float, near: float, far: float) -> np.ndarray:
    f = 1.0 / np.tan(np.radians(fov) / 2)
    return np.array(
        [
            [f / aspect, 0, 0, 0],
            [0, f, 0, 0],
            [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)],
            [0, 0, -1, 0],
        ]
    )


def textured_floor() -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
    pos = np.array([[-6, -1, 2, 1], [6, -1, 2, 1], [6, -1, -40, 1], [-6, -1, -40, 1]], F32)
    uv = np.array([[0, 0, 0, 1], [3, 0, 0, 1], [3, 10, 0, 1], [0, 10, 0, 1]], F32)
    idx = np.array([[0, 1, 2], [0, 2, 3]])
    c, s = np.cos(np.radians(10)), np.sin(np.radians(10))
    view = np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])
    return {"ATTR0": pos, "ATTR8": uv}, idx, perspective(50, 4 / 3, 0.5, 60) @ view


def floor_images(gl, filter: str, model: str = "llvmpipe") -> tuple[np.ndarray, np.ndarray]:
    """The textured floor drawn by llvmpipe and by the CPU pipeline (top row first, int)."""
    rng = np.random.default_rng(9)
    img = rng.integers(0, 256, (64, 64, 4)).astype(np.uint8)
    img[::8] = 255  # grid lines make aliasing and LOD differences visible
    img[:, ::8] = 0
    attrs, idx, mvp = textured_floor()
    w, h = 160, 120

    import moderngl

    tex = gl_texture(gl, img[::-1], filter, "repeat")
    prog = gl.program(vertex_shader=SCENE_VS, fragment_shader=SCENE_FS)
    prog["mvp"].write(mvp.T.astype("f4").tobytes())
    bufs = [gl.buffer(attrs[k].astype("f4").tobytes()) for k in ("ATTR0", "ATTR8")]
    ib = gl.buffer(idx.astype("i4").tobytes())
    vao = gl.vertex_array(
        prog, [(bufs[0], "4f", "cg_ATTR0"), (bufs[1], "4f", "cg_ATTR8")], index_buffer=ib
    )
    color, zbuf = gl.texture((w, h), 4), gl.depth_renderbuffer((w, h))
    fbo = gl.framebuffer([color], zbuf)
    fbo.use()
    gl.viewport = (0, 0, w, h)
    gl.enable(moderngl.DEPTH_TEST)
    fbo.clear(0, 0, 0, 0, depth=1.0)
    tex.use(0)
    prog["decal"].value = 0
    vao.render()
    g = np.frombuffer(fbo.read(components=4), np.uint8).reshape(h, w, 4)[::-1].astype(int)
    for o in (vao, ib, color, zbuf, fbo, prog, tex, *bufs):
        o.release()

    mine = Texture.from_image(img, filter=filter, wrap="repeat", model=model)
    mvp32 = mvp.astype(F32)

    def vertex(a: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return {"POSITION": a["ATTR0"] @ mvp32.T, "TEXCOORD0": a["ATTR8"]}

    def fragment(b: cpu.FragmentBatch) -> dict[str, np.ndarray]:
        rgb = mine.sample_quads(b["TEXCOORD0"][:, :2])[:, :3]
        return {"COLOR0": np.c_[rgb, np.ones(len(b), F32)]}

    c = cpu.render(
        attrs, idx, vertex, fragment, w, h, clear_color=(0, 0, 0, 0), gpu_model=model
    ).astype(int)
    return g, c


@pytest.mark.gl
@pytest.mark.parametrize("filter", ["nearest", "linear", "mipmap"])
def test_textured_floor_through_the_whole_pipeline(gl, driver, filter):
    g, c = floor_images(gl, filter, driver.name)
    w, h = g.shape[1], g.shape[0]
    covered = g[..., 3] > 0
    assert covered.sum() > w * h // 3
    assert (covered != (c[..., 3] > 0)).sum() <= 0.001 * covered.sum()
    diff = np.abs(g - c).max(axis=-1)
    assert (diff <= 1).mean() >= 1 - driver.over_one_level, (
        f"{driver.name}: {(diff > 1).mean():.3%} pixels off by more than 1"
    )


CUBE_FS = """#version 330
uniform samplerCube tex; out vec4 o;
void main() {
    vec2 p = (gl_FragCoord.xy - 0.5) / 64.0 - 1.0;
    o = texture(tex, vec3(p.x * 1.5, 0.75 - p.y, p.y * 2.0 - 0.25 * p.x));
}
"""
VOLUME_FS = """#version 330
uniform sampler3D tex; out vec4 o;
void main() {
    vec2 p = (gl_FragCoord.xy - 0.5) / 128.0;
    o = texture(tex, vec3(p.x * 1.5 - 0.2, p.y, p.x * 0.75 + p.y * 0.5));
}
"""


def gl_fullscreen(ctx, fs: str, tex, size: int = 128) -> np.ndarray:
    prog = ctx.program(vertex_shader=PROBE_VS, fragment_shader=fs)
    vb = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], "f4").tobytes())
    vao = ctx.vertex_array(prog, [(vb, "2f", "pos")])
    color = ctx.texture((size, size), 4)
    fbo = ctx.framebuffer([color])
    fbo.use()
    ctx.viewport = (0, 0, size, size)
    fbo.clear()
    tex.use(0)
    prog["tex"].value = 0
    vao.render()
    img = np.frombuffer(fbo.read(components=4), np.uint8).reshape(size, size, 4).astype(int)
    for o in (vao, vb, color, fbo, prog):
        o.release()
    return img


@pytest.mark.gl
def test_cube_map_nearest_matches_the_driver(gl, driver):
    import moderngl

    faces = np.random.default_rng(1).integers(0, 256, (6, 8, 8, 4)).astype(np.uint8)
    tex = gl.texture_cube((8, 8), 4, faces.tobytes())
    tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    g = gl_fullscreen(gl, CUBE_FS, tex)
    tex.release()
    y, x = np.mgrid[0:128, 0:128].astype(F32)
    px, py = x / F32(64) - F32(1), y / F32(64) - F32(1)
    d = np.stack([px * F32(1.5), F32(0.75) - py, py * F32(2) - F32(0.25) * px], -1)
    # the probe crosses five faces and hits |y| = |z| ties along a diagonal
    mine = Texture.cube(list(faces), filter="nearest", model=driver.name).sample(d.reshape(-1, 3))
    # nearest: a texel is right or another one; llvmpipe: every texel; other drivers pick
    # another face or texel on ties and seams (NVIDIA: 0.07 % of this sweep)
    wrong = (gpu_drivers.to8(mine, driver) != g.reshape(-1, 4)).any(-1)
    assert wrong.mean() <= 1 - driver.texture_exact_share, f"{wrong.mean():.3%} texels differ"


@pytest.mark.gl
@pytest.mark.parametrize("filter", ["nearest", "linear"])
def test_3d_texture_matches_the_driver(gl, driver, filter):
    import moderngl

    vol = np.random.default_rng(2).integers(0, 256, (4, 8, 16, 4)).astype(np.uint8)
    tex = gl.texture3d((16, 8, 4), 4, vol.tobytes())
    f = moderngl.NEAREST if filter == "nearest" else moderngl.LINEAR
    tex.filter = (f, f)
    g = gl_fullscreen(gl, VOLUME_FS, tex)
    tex.release()
    y, x = np.mgrid[0:128, 0:128].astype(F32)
    px, py = x / F32(128), y / F32(128)
    d = np.stack([px * F32(1.5) - F32(0.2), py, px * F32(0.75) + py * F32(0.5)], -1)
    mine = Texture.from_image(vol, kind="3D", filter=filter, top_first=False, model=driver.name)
    assert_texels(mine.sample(d.reshape(-1, 3)), g.reshape(-1, 4), driver, "3D")


def test_1d_and_rect_textures():
    line = np.array([[0, 0, 0, 255], [100, 0, 0, 255], [200, 0, 0, 255], [250, 0, 0, 255]])
    t = Texture.from_image(line.astype(np.uint8), kind="1D", filter="linear", wrap="clamp")
    # s = 0.25 is halfway between texels 0 and 1 → 50; s = 0.5 halfway between 1 and 2 → 150
    assert red(t, [(0.25, 0.0), (0.5, 0.0)]) == [50, 150]
    img = np.arange(12, dtype=np.uint8).reshape(3, 4, 1).repeat(4, -1) * 20
    r = Texture.from_image(img, kind="RECT", filter="nearest", top_first=False)
    # RECT takes texel coordinates: (2.5, 1.5) is texel (2, 1) = 20·(4·1 + 2)
    assert red(r, [(2.5, 1.5), (9.0, -3.0)]) == [120, 60]
