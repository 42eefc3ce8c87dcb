"""The NumPy pipeline (cgpy.runtime.cpu.pipeline) against Mesa's llvmpipe, scene by scene.

Each GL scene is drawn twice: by moderngl with hand-written GLSL, and by ``cpu.render`` with
NumPy stages that compute the same thing.  Coverage is compared through alpha (shaders write
alpha 1 over a clear alpha of 0); colours per channel in 8 bits.  The pure-NumPy tests check
the fill rule, clipping and the quad layout on cases worked out by hand.
"""

from __future__ import annotations

from collections.abc import Mapping

import gpu_drivers
import numpy as np
import pytest

from cgpy.backends.numpy import quads
from cgpy.runtime.cpu import clip, raster
from cgpy.runtime.cpu import pipeline as cpu

F32 = np.float32
CLEAR = (0.0, 0.0, 0.3, 0.0)


# -- GL side ---------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def gl(gl_context):
    return gl_context


def gl_draw(
    ctx,
    vs: str,
    fs: str,
    attrs: Mapping[str, np.ndarray],
    idx: np.ndarray,
    size: tuple[int, int],
    uniforms: Mapping[str, object] = {},
    *,
    depth: bool = True,
    count: bool = False,
    dtype: str = "f1",
) -> np.ndarray:
    """Render with moderngl; (H, W, 4) with row 0 at the top.  ``count`` adds fragments up
    (blend ONE, ONE) instead of depth testing."""
    import moderngl

    w, h = size
    prog = ctx.program(vertex_shader=vs, fragment_shader=fs)
    for name, value in uniforms.items():
        if name not in prog:
            continue
        if isinstance(value, np.ndarray) and value.shape == (4, 4):
            prog[name].write(value.T.astype("f4").tobytes())
        else:
            prog[name].value = value
    bufs = []
    content = []
    for name, a in attrs.items():
        if f"cg_{name}" in prog:
            b = ctx.buffer(cpu.pad4(a, len(a), name).astype("f4").tobytes())
            bufs.append(b)
            content.append((b, "4f", f"cg_{name}"))
    ib = ctx.buffer(np.asarray(idx, dtype="i4").tobytes())
    vao = ctx.vertex_array(prog, content, index_buffer=ib)
    color = ctx.texture((w, h), 4, dtype=dtype)
    zbuf = ctx.depth_renderbuffer((w, h))
    fbo = ctx.framebuffer([color], zbuf)
    fbo.use()
    ctx.viewport = (0, 0, w, h)
    fbo.clear(*CLEAR, depth=1.0)
    if count:
        ctx.disable(moderngl.DEPTH_TEST)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = (moderngl.ONE, moderngl.ONE)
    else:
        ctx.disable(moderngl.BLEND)
        if depth:
            ctx.enable(moderngl.DEPTH_TEST)
            ctx.depth_func = "<"
        else:
            ctx.disable(moderngl.DEPTH_TEST)
    vao.render(moderngl.TRIANGLES)
    np_dtype = np.uint8 if dtype == "f1" else np.float32
    img = np.frombuffer(fbo.read(components=4, dtype=dtype), dtype=np_dtype).reshape(h, w, 4)
    ctx.disable(moderngl.BLEND)
    for o in (vao, ib, color, zbuf, fbo, prog, *bufs):
        o.release()
    return img[::-1].copy()


# -- scenes ----------------------------------------------------------------------------------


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


def rotation(axis: int, degrees: float) -> np.ndarray:
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m = np.eye(4)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def translation(x: float, y: float, z: float) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def sphere(nu: int, nv: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, nu + 1), np.linspace(0, np.pi, nv + 1))
    p = np.stack([np.sin(v) * np.cos(u), np.cos(v), np.sin(v) * np.sin(u)], -1).reshape(-1, 3)
    uv = np.stack([u / (2 * np.pi), 1 - v / np.pi], -1).reshape(-1, 2)
    a = (np.arange(nv)[:, None] * (nu + 1) + np.arange(nu)[None, :]).ravel()
    idx = np.concatenate(
        [np.stack([a, a + nu + 1, a + 1], 1), np.stack([a + 1, a + nu + 1, a + nu + 2], 1)]
    )
    return p.astype(F32), uv.astype(F32), idx


#: per-face colours, kept away from the ties k + 0.5 (of 255) that rounding could go either way on
FACE_COLOURS = [
    [0.13, 0.62, 0.91, 1.0],
    [0.84, 0.27, 0.35, 1.0],
    [0.42, 0.81, 0.17, 1.0],
    [0.95, 0.74, 0.08, 1.0],
    [0.31, 0.44, 0.66, 1.0],
    [0.58, 0.12, 0.79, 1.0],
]


def cube() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    pos, col, idx = [], [], []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            n = np.zeros(3)
            n[axis] = sign
            u, v = np.roll(np.eye(3), 1, axis=0)[axis], np.roll(np.eye(3), 2, axis=0)[axis]
            base = len(pos)
            for du, dv in [(-1, -1), (1, -1), (1, 1), (-1, 1)]:
                pos.append(n + du * u + dv * v)
            col += [FACE_COLOURS[len(col) // 4]] * 4
            idx += [[base, base + 1, base + 2], [base, base + 2, base + 3]]
    return np.array(pos, F32), np.array(col, F32), np.array(idx)


VS_MVP = """#version 330
layout(location = 0) in vec4 cg_ATTR0;
layout(location = 3) in vec4 cg_ATTR3;
layout(location = 8) in vec4 cg_ATTR8;
uniform mat4 mvp;
uniform mat4 mv;
out vec4 cg_COLOR0;
out vec4 cg_TEXCOORD0;
out vec4 cg_TEXCOORD1;
void main() {
    gl_Position = mvp * cg_ATTR0;
    cg_COLOR0 = cg_ATTR3;
    cg_TEXCOORD0 = vec4(mat3(mv) * cg_ATTR0.xyz, 0.0);
    cg_TEXCOORD1 = cg_ATTR8;
}
"""


def vertex_mvp(mvp: np.ndarray, mv: np.ndarray) -> cpu.VertexStage:
    mvp32, mv32 = mvp.astype(F32), mv.astype(F32)

    def vertex(a: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        p = a["ATTR0"]
        out = {"POSITION": p @ mvp32.T, "TEXCOORD0": p[:, :3] @ mv32[:3, :3].T}
        if "ATTR3" in a:
            out["COLOR0"] = a["ATTR3"]
        if "ATTR8" in a:
            out["TEXCOORD1"] = a["ATTR8"]
        return out

    return vertex


def fract(x: np.ndarray) -> np.ndarray:
    return x - np.floor(x)


def compare(gl_img: np.ndarray, cpu_img: np.ndarray) -> tuple[float, float, int]:
    """(coverage mismatches / covered pixels, fraction of pixels within 1 level, max diff)."""
    gc, cc = gl_img[..., 3] > 0, cpu_img[..., 3] > 0
    covered = max(int(gc.sum()), 1)
    diff = np.abs(gl_img.astype(int) - cpu_img.astype(int)).max(axis=-1)
    return float((gc != cc).sum()) / covered, float((diff <= 1).mean()), int(diff.max())


def assert_close(gl_img: np.ndarray, cpu_img: np.ndarray, *, min_covered: int = 100) -> None:
    cov, within, worst = compare(gl_img, cpu_img)
    assert (gl_img[..., 3] > 0).sum() >= min_covered, "scene drew (almost) nothing"
    assert cov <= 0.001, f"coverage mismatch {cov:.4%}"
    assert within >= 0.999, f"only {within:.4%} of pixels within 1/255 (max diff {worst})"


W, H = 160, 120
MV = translation(0, 0, -4) @ rotation(0, 25) @ rotation(1, 35)
MVP = perspective(45, W / H, 1, 100) @ MV


# -- GL comparisons --------------------------------------------------------------------------


@pytest.mark.gl
def test_rotated_cube_matches_the_driver(gl):
    pos, col, idx = cube()
    fs = """#version 330
    in vec4 cg_COLOR0; out vec4 o;
    void main() { o = vec4(cg_COLOR0.rgb, 1.0); }"""
    g = gl_draw(gl, VS_MVP, fs, {"ATTR0": pos, "ATTR3": col}, idx, (W, H), {"mvp": MVP, "mv": MV})

    def fragment(b: cpu.FragmentBatch) -> dict[str, np.ndarray]:
        return {"COLOR0": np.concatenate([b["COLOR0"][:, :3], np.ones((len(b), 1), F32)], 1)}

    driver = gpu_drivers.for_context(gl)
    c = cpu.render(
        {"ATTR0": pos, "ATTR3": col}, idx, vertex_mvp(MVP, MV), fragment, W, H, clear_color=CLEAR,
        gpu_model=driver.name,
    )
    # llvmpipe: the same coverage; other drivers: edge pixels of the 12 triangles within the
    # driver's sub-pixel allowance
    mismatched = int(((g[..., 3] > 0) != (c[..., 3] > 0)).sum())
    assert mismatched <= driver.coverage_pixels_per_triangle * len(idx), mismatched
    assert_close(g, c, min_covered=3000)


@pytest.mark.gl
def test_lit_sphere_with_interpolated_normals(gl):
    pos, uv, idx = sphere(96, 48)
    light = np.array([1.0, 1.0, 1.0]) / np.sqrt(3)
    fs = """#version 330
    in vec4 cg_TEXCOORD0; in vec4 cg_TEXCOORD1; out vec4 o; uniform vec3 L;
    void main() {
        vec3 n = normalize(cg_TEXCOORD0.xyz);
        o = vec4(clamp(dot(n, L), 0.0, 1.0), fract(cg_TEXCOORD1.xy * 8.0), 1.0);
    }"""
    attrs = {"ATTR0": pos, "ATTR8": uv}
    g = gl_draw(gl, VS_MVP, fs, attrs, idx, (W, H), {"mvp": MVP, "mv": MV, "L": tuple(light)})
    L = light.astype(F32)

    def fragment(b: cpu.FragmentBatch) -> dict[str, np.ndarray]:
        n = b["TEXCOORD0"][:, :3]
        n = n / np.linalg.norm(n, axis=1, keepdims=True)
        t = fract(b["TEXCOORD1"][:, :2] * F32(8))
        return {"COLOR0": np.c_[np.clip(n @ L, 0, 1), t, np.ones(len(b), F32)]}

    c = cpu.render(attrs, idx, vertex_mvp(MVP, MV), fragment, W, H, clear_color=CLEAR)
    assert np.array_equal(g[..., 3] > 0, c[..., 3] > 0)
    assert_close(g, c, min_covered=3000)


def jittered_grid(n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """An (n+1)² grid over the whole viewport, interior vertices jittered, some snapped to pixel
    centres or to sub-pixel ties (the hard cases for the fill rule)."""
    g = np.linspace(-1.0, 1.0, n + 1)
    x, y = np.meshgrid(g, g)
    inner = (np.abs(x) < 1) & (np.abs(y) < 1)
    x = x + inner * rng.uniform(-0.25, 0.25, x.shape) * (2 / n)
    y = y + inner * rng.uniform(-0.25, 0.25, y.shape) * (2 / n)
    wx, wy = (x + 1) * W / 2, (y + 1) * H / 2
    kind = rng.integers(0, 3, x.shape)
    wx = np.where(inner & (kind == 0), np.round(wx) + 0.5, wx)
    wy = np.where(inner & (kind == 0), np.round(wy) + 0.5, wy)
    wx = np.where(inner & (kind == 1), (np.round(wx * 256) + 0.5) / 256, wx)
    pos = np.stack([wx / (W / 2) - 1, wy / (H / 2) - 1, np.zeros_like(wx), np.ones_like(wx)], -1)
    a = (np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]).ravel()
    flip = rng.integers(0, 2, len(a)).astype(bool)
    t1 = np.where(
        flip[:, None], np.stack([a, a + 1, a + n + 2], 1), np.stack([a, a + 1, a + n + 1], 1)
    )
    t2 = np.where(
        flip[:, None],
        np.stack([a, a + n + 2, a + n + 1], 1),
        np.stack([a + 1, a + n + 2, a + n + 1], 1),
    )
    return pos.reshape(-1, 4).astype(F32), np.concatenate([t1, t2])


def passthrough(a: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    return {"POSITION": a["ATTR0"]}


def white(b: cpu.FragmentBatch) -> dict[str, np.ndarray]:
    return {"COLOR0": np.ones((len(b), 4), F32)}


VS_PASS = """#version 330
layout(location = 0) in vec4 cg_ATTR0;
void main() { gl_Position = cg_ATTR0; }
"""
FS_COUNT = """#version 330
out vec4 o;
void main() { o = vec4(1.0 / 255.0, 0.0, 0.0, 1.0); }
"""


@pytest.mark.gl
def test_shared_edges_cover_each_pixel_once(gl):
    pos, idx = jittered_grid(12, np.random.default_rng(7))
    counts = gl_draw(gl, VS_PASS, FS_COUNT, {"ATTR0": pos}, idx, (W, H), count=True)[..., 0]
    fb = cpu.Framebuffer(W, H, CLEAR)
    fb.draw({"ATTR0": pos}, idx, passthrough, white)
    mine = fb.coverage[::-1]
    assert np.all(mine == 1), "a shared edge was hit twice or missed"
    assert np.array_equal(counts, mine)


@pytest.mark.gl
def test_random_triangles_coverage_is_exact(gl):
    """Triangles anywhere, partly outside the viewport and behind the eye: llvmpipe's counts."""
    rng = np.random.default_rng(3)
    n = 400
    pos = rng.uniform(-1.6, 1.6, (n * 3, 4)).astype(F32)
    pos[:, 3] = rng.uniform(-0.3, 1.8, n * 3)
    snap = rng.random(pos.shape[0]) < 0.3
    wx = np.round((pos[:, 0] / pos[:, 3] + 1) * W / 2) + 0.5
    pos[snap, 0] = ((wx / (W / 2) - 1) * pos[:, 3])[snap]
    idx = np.arange(n * 3).reshape(n, 3)
    counts = gl_draw(gl, VS_PASS, FS_COUNT, {"ATTR0": pos}, idx, (W, H), count=True)[..., 0]
    fb = cpu.Framebuffer(W, H, CLEAR)
    fb.draw({"ATTR0": pos}, idx, passthrough, white)
    assert counts.sum() > 10000
    # llvmpipe: equal counts everywhere.  A driver with another sub-pixel precision (NVIDIA:
    # 9 edge pixels in 200 triangles, driver_probe) may differ by one hit on edge pixels only
    driver = gpu_drivers.for_context(gl)
    diff = np.abs(counts.astype(int) - np.minimum(fb.coverage[::-1], 255))
    assert diff.max() <= (0 if driver.coverage_pixels_per_triangle == 0 else 1), diff.max()
    assert (diff > 0).sum() <= driver.coverage_pixels_per_triangle * n, int((diff > 0).sum())


@pytest.mark.gl
def test_near_plane_clipping_of_a_ground_plane(gl):
    """A floor from behind the eye to far away, checkered by perspective-correct texcoords."""
    pos = np.array([[-20, -1, 6, 1], [20, -1, 6, 1], [20, -1, -60, 1], [-20, -1, -60, 1]], F32)
    uv = np.array([[0, 0, 0, 1], [8, 0, 0, 1], [8, 26, 0, 1], [0, 26, 0, 1]], F32)
    idx = np.array([[0, 1, 2], [0, 2, 3]])
    mv = rotation(0, 8)
    mvp = perspective(60, W / H, 0.5, 50) @ mv
    fs = """#version 330
    in vec4 cg_TEXCOORD1; out vec4 o;
    void main() {
        vec2 f = fract(cg_TEXCOORD1.xy);
        o = vec4(f, float((f.x < 0.5) != (f.y < 0.5)), 1.0);
    }"""
    attrs = {"ATTR0": pos, "ATTR8": uv}
    g = gl_draw(gl, VS_MVP, fs, attrs, idx, (W, H), {"mvp": mvp, "mv": mv})

    def fragment(b: cpu.FragmentBatch) -> dict[str, np.ndarray]:
        f = fract(b["TEXCOORD1"][:, :2])
        check = ((f[:, 0] < 0.5) != (f[:, 1] < 0.5)).astype(F32)
        return {"COLOR0": np.c_[f, check, np.ones(len(b), F32)]}

    driver = gpu_drivers.for_context(gl)
    c = cpu.render(
        attrs, idx, vertex_mvp(mvp, mv), fragment, W, H, clear_color=CLEAR, gpu_model=driver.name
    )
    if not driver.interpolation_exact:
        # another interpolation precision (NVIDIA) moves fract, and flips the checker, where
        # the texcoords are at a jump or change fast across pixels (the far rows, where a
        # pixel spans much of a tile): allowed there only, and on at most 2 % of the pixels
        off = np.abs(g.astype(int) - c.astype(int)).max(-1) > 1
        rg = c[..., :2].astype(int)
        at_jump = ((rg <= 2) | (rg >= 253) | (np.abs(rg - 127.5) <= 2.5)).any(-1)
        step = np.zeros(rg.shape[:2], int)
        for axis in (0, 1):
            d = np.abs(np.diff(rg, axis=axis)).max(-1)
            d = np.minimum(d, 255 - d)  # fract wraps
            pad = [(0, 0), (0, 0)]
            pad[axis] = (0, 1)
            step = np.maximum(step, np.pad(d, pad))
            pad[axis] = (1, 0)
            step = np.maximum(step, np.pad(d, pad))
        allowed = at_jump | (step >= 16)
        assert not (off & ~allowed).any(), f"{int((off & ~allowed).sum())} pixels off"
        assert off.mean() <= 0.02, f"{off.mean():.2%} pixels off"
        g = np.where((off & allowed)[..., None], c, g)
    assert_close(g, c, min_covered=W * H // 3)


@pytest.mark.gl
def test_subpixel_triangles_with_depth(gl):
    rng = np.random.default_rng(11)
    n = 3000
    centre = rng.uniform(-1, 1, (n, 1, 2))
    pos = np.zeros((n, 3, 4), F32)
    pos[..., :2] = centre + rng.normal(0, 1.2 / W, (n, 3, 2))
    pos[..., 2] = rng.uniform(-0.9, 0.9, (n, 1))
    pos[..., 3] = 1
    col = np.repeat(rng.uniform(0, 1, (n, 1, 4)), 3, axis=1).astype(F32)
    col[..., 3] = 1
    pos, col = pos.reshape(-1, 4), col.reshape(-1, 4)
    idx = np.arange(n * 3).reshape(n, 3)
    vs = """#version 330
    layout(location = 0) in vec4 cg_ATTR0; layout(location = 3) in vec4 cg_ATTR3;
    out vec4 cg_COLOR0;
    void main() { gl_Position = cg_ATTR0; cg_COLOR0 = cg_ATTR3; }"""
    fs = """#version 330
    in vec4 cg_COLOR0; out vec4 o; void main() { o = cg_COLOR0; }"""
    g = gl_draw(gl, vs, fs, {"ATTR0": pos, "ATTR3": col}, idx, (W, H))

    def vertex(a: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return {"POSITION": a["ATTR0"], "COLOR0": a["ATTR3"]}

    c = cpu.render(
        {"ATTR0": pos, "ATTR3": col},
        idx,
        vertex,
        lambda b: {"COLOR0": b["COLOR0"]},
        W,
        H,
        clear_color=CLEAR,
    )
    assert_close(g, c, min_covered=500)
    assert np.array_equal(g[..., 3] > 0, c[..., 3] > 0)


@pytest.mark.gl
def test_derivatives_face_and_fragcoord(gl):
    """ddx/ddy of a varying and of a non-linear function of WPOS, FACE, gl_FragCoord.z/w."""
    pos, uv, idx = sphere(24, 12)
    mv = translation(0, 0, -2.6) @ rotation(1, 20)
    mvp = perspective(50, W / H, 1, 10) @ mv
    keep = pos[idx].mean(axis=1)[:, 2] < 0.3  # open the sphere: back faces show through
    idx = idx[keep]
    fs = """#version 330
    in vec4 cg_TEXCOORD1; out vec4 o;
    void main() {
        vec4 p = gl_FragCoord;
        float f = p.x * p.y * p.y * 1e-4;
        o = vec4(abs(dFdx(cg_TEXCOORD1.x)) * 20.0 + (gl_FrontFacing ? 0.5 : 0.0),
                 dFdx(f) * 4.0 + dFdy(f) * 2.0,
                 abs(dFdy(cg_TEXCOORD1.y)) * 20.0 + fract(p.z * 16.0) * 0.3,
                 1.0 - 0.1 * p.w);
    }"""
    attrs = {"ATTR0": pos, "ATTR8": uv}
    g = gl_draw(gl, VS_MVP, fs, attrs, idx, (W, H), {"mvp": mvp, "mv": mv})

    def fragment(b: cpu.FragmentBatch) -> dict[str, np.ndarray]:
        p, t = b["WPOS"], b["TEXCOORD1"]
        f = p[:, 0] * p[:, 1] * p[:, 1] * F32(1e-4)
        front = (b["FACE"] > 0).astype(F32) * F32(0.5)
        r = np.abs(quads.ddx(t[:, 0])) * F32(20) + front
        gch = quads.ddx(f) * F32(4) + quads.ddy(f) * F32(2)
        bch = np.abs(quads.ddy(t[:, 1])) * F32(20) + fract(p[:, 2] * F32(16)) * F32(0.3)
        return {"COLOR0": np.c_[r, gch, bch, F32(1) - F32(0.1) * p[:, 3]]}

    c = cpu.render(attrs, idx, vertex_mvp(mvp, mv), fragment, W, H, clear_color=CLEAR)
    assert_close(g, c, min_covered=3000)


@pytest.mark.gl
def test_nan_and_inf_colours_are_written_like_llvmpipe(gl):
    pos = np.array([[-1, -1, 0, 1], [3, -1, 0, 1], [-1, 3, 0, 1]], F32)
    idx = np.array([[0, 1, 2]])
    fs = """#version 330
    uniform float zero; out vec4 o;
    void main() {
        float nan = zero / zero;
        float inf = 1.0 / zero;
        o = gl_FragCoord.x < 40.0 ? vec4(nan, inf, -inf, 1.0) : vec4(0.5 * nan, -nan, 0.25, 1.0);
    }"""
    g = gl_draw(gl, VS_PASS, fs, {"ATTR0": pos}, idx, (W, H), {"zero": 0.0})

    def fragment(b: cpu.FragmentBatch) -> dict[str, np.ndarray]:
        nan, inf = F32(np.nan), F32(np.inf)
        left = b["WPOS"][:, 0] < 40
        one = np.ones(len(b), F32)
        a = np.c_[one * nan, one * inf, -one * inf, one]
        c = np.c_[one * nan, one * nan, one * F32(0.25), one]
        return {"COLOR0": np.where(left[:, None], a, c)}

    fb = cpu.Framebuffer(W, H, CLEAR)
    fb.draw({"ATTR0": pos}, idx, passthrough, fragment)
    assert np.array_equal(g, fb.image())
    assert fb.nonfinite == W * H
    assert tuple(fb.image()[0, 0]) == (0, 255, 0, 255)


@pytest.mark.gl
def test_triangles_with_nonfinite_vertices_vanish(gl):
    good = [[-1, -1, 0, 1], [1, -1, 0, 1], [-1, 1, 0, 1]]
    pos = np.array(
        good
        + [[-1, -1, 0, 1], [1, 1, 0, 1], [0.5, np.nan, 0, 1]]
        + [[-1, -1, 0, 1], [1, 1, 0, 1], [np.inf, 0.5, 0, 1]]
        + [[-1, -1, 0, 1], [1, 1, 0, 1], [0.2, 0.5, -np.inf, 1]]
        # w = +inf needs no clipping here: the vertex lands on the centre, and is drawn
        + [[1, 1, 0, 1], [1, -1, 0, 1], [-1, 1, 0, np.inf]],
        F32,
    )
    idx = np.arange(15).reshape(5, 3)
    counts = gl_draw(gl, VS_PASS, FS_COUNT, {"ATTR0": pos}, idx, (W, H), count=True)[..., 0]
    fb = cpu.Framebuffer(W, H, CLEAR)
    fb.draw({"ATTR0": pos}, idx, passthrough, white)
    assert np.array_equal(counts, fb.coverage[::-1])
    assert fb.coverage.max() == 1 and fb.coverage.sum() > W * H // 3


DISCARD_FS = """#version 330
in vec4 cg_TEXCOORD1; out vec4 o;
void main() {
    vec2 f = fract(cg_TEXCOORD1.xy * vec2(12.0, 6.0));
    if ((f.x < 0.5) == (f.y < 0.5)) discard;
    o = vec4(f, gl_FrontFacing ? 1.0 : 0.2, 1.0);
}
"""


@pytest.mark.gl
def test_discard_reveals_what_lies_behind(gl):
    pos, uv, idx = sphere(48, 24)
    attrs = {"ATTR0": pos, "ATTR8": uv}
    g = gl_draw(gl, VS_MVP, DISCARD_FS, attrs, idx, (W, H), {"mvp": MVP, "mv": MV})

    def fragment(b: cpu.FragmentBatch) -> dict[str, np.ndarray]:
        f = fract(b["TEXCOORD1"][:, :2] * np.array([12, 6], F32))
        face = np.where(b["FACE"] > 0, F32(1), F32(0.2))
        return {
            "COLOR0": np.c_[f, face, np.ones(len(b), F32)],
            "discard": (f[:, 0] < 0.5) == (f[:, 1] < 0.5),
        }

    c = cpu.render(attrs, idx, vertex_mvp(MVP, MV), fragment, W, H, clear_color=CLEAR)
    back = (c[..., 2] == 51) & (c[..., 3] > 0)
    assert back.sum() > 200, "no back face visible through the holes"
    assert_close(g, c, min_covered=3000)


@pytest.mark.gl
def test_fragment_depth_output(gl):
    """Two crossing quads whose fragment programs write DEPTH: the race runs on those depths."""
    pos = np.array(
        [[-0.9, -0.9, 0.5, 1], [0.9, -0.9, 0.5, 1], [0.9, 0.9, 0.5, 1], [-0.9, 0.9, 0.5, 1]], F32
    )
    pos = np.concatenate([pos, pos * np.array([0.8, 1.1, -1, 1], F32)])
    col = np.repeat(np.array([[1, 0.3, 0, 1], [0, 0.6, 1, 1]], F32), 4, axis=0)
    idx = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])
    vs = """#version 330
    layout(location = 0) in vec4 cg_ATTR0; layout(location = 3) in vec4 cg_ATTR3;
    out vec4 cg_COLOR0;
    void main() { gl_Position = cg_ATTR0; cg_COLOR0 = cg_ATTR3; }"""
    fs = """#version 330
    in vec4 cg_COLOR0; out vec4 o;
    void main() {
        o = cg_COLOR0;
        gl_FragDepth = cg_COLOR0.r > 0.5 ? gl_FragCoord.x / 160.0 : 1.0 - gl_FragCoord.y / 120.0;
    }"""
    g = gl_draw(gl, vs, fs, {"ATTR0": pos, "ATTR3": col}, idx, (W, H))

    def vertex(a: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return {"POSITION": a["ATTR0"], "COLOR0": a["ATTR3"]}

    def fragment(b: cpu.FragmentBatch) -> dict[str, np.ndarray]:
        p, c = b["WPOS"], b["COLOR0"]
        z = np.where(c[:, 0] > 0.5, p[:, 0] / F32(160), F32(1) - p[:, 1] / F32(120))
        return {"COLOR0": c, "DEPTH": z}

    c = cpu.render({"ATTR0": pos, "ATTR3": col}, idx, vertex, fragment, W, H, clear_color=CLEAR)
    assert len(np.unique(c[c[..., 3] > 0][:, 2])) == 2, "both quads should be visible somewhere"
    assert_close(g, c, min_covered=5000)


# -- pure NumPy ------------------------------------------------------------------------------


def coverage_of(
    window_xy: list[tuple[float, float]], w: int = 8, h: int = 8
) -> set[tuple[int, int]]:
    xy = np.array(window_xy, dtype=np.float64)[None]
    s = raster.setup(xy[..., 0], xy[..., 1], w, h)
    f = raster.rasterize(s)
    return set(zip(f.x.tolist(), f.y.tolist(), strict=True))


def test_fill_rule_on_pixel_centres():
    # Right triangle with legs on pixel centres: (0.5,0.5) (4.5,0.5) (0.5,4.5).
    # Bottom edge y = 0.5 and left edge x = 0.5 are included (bottom-left rule in GL
    # coordinates), the hypotenuse x + y = 5 is not: pixel (i, j) is in iff i + j + 1 < 5.
    got = coverage_of([(0.5, 0.5), (4.5, 0.5), (0.5, 4.5)])
    expected = {(i, j) for i in range(4) for j in range(4) if i + j < 4}
    assert got == expected
    # Same triangle, vertices in the other order (clockwise): same pixels.
    assert coverage_of([(0.5, 0.5), (0.5, 4.5), (4.5, 0.5)]) == expected
    # The complementary triangle sharing the hypotenuse takes the centres on it; the top edge
    # y = 4.5 and right edge x = 4.5 are excluded.
    other = coverage_of([(4.5, 0.5), (4.5, 4.5), (0.5, 4.5)])
    assert other == {(i, j) for i in range(4) for j in range(4) if i + j >= 4}
    assert not (got & other)


def test_fill_rule_horizontal_and_vertical_edges():
    # A 2×2-pixel square made of two triangles, edges exactly on centres 1.5 and 3.5: the
    # square covers centres with 1.5 ≤ x < 3.5 and 1.5 ≤ y < 3.5 → pixels 1, 2 in each axis.
    a = coverage_of([(1.5, 1.5), (3.5, 1.5), (3.5, 3.5)])
    b = coverage_of([(1.5, 1.5), (3.5, 3.5), (1.5, 3.5)])
    assert not (a & b)
    assert a | b == {(1, 1), (2, 1), (1, 2), (2, 2)}


def test_subpixel_snapping_rounds_to_even_256ths():
    # 1.5 + 1/512 sits exactly between two 1/256 steps: llvmpipe rounds to even (1.5 itself),
    # so the centre at x = 1.5 lies on a left edge and is in.
    tie = 1.5 + 1 / 512
    assert (1, 0) in coverage_of([(tie, 0.0), (6.0, 0.0), (tie, 6.0)])
    # 1.5 + 3/512 rounds up to 1.5 + 1/256: the centre is left of the edge, out.
    assert (1, 0) not in coverage_of([(1.5 + 3 / 512, 0.0), (6.0, 0.0), (1.5 + 3 / 512, 6.0)])
    assert list(raster.snap(np.array([0.5, 0.5 + 1 / 512, 0.5 + 3 / 512]))) == [0, 0, 2]


def test_degenerate_and_offscreen_triangles_produce_nothing():
    assert coverage_of([(0.5, 0.5), (3.5, 3.5), (6.5, 6.5)]) == set()
    assert coverage_of([(-9.0, -9.0), (-2.0, -9.0), (-9.0, -2.0)]) == set()


def test_clipping_splits_a_triangle_through_the_near_plane():
    # One vertex behind the near plane (z < -w): the result is a quad, two triangles, and every
    # new vertex lies on z = -w.
    tri = np.array([[[0.0, 0.0, -2.0, 1.0], [1.0, 0.0, 0.5, 1.0], [0.0, 1.0, 0.5, 1.0]]])
    out = clip.clip_triangles(tri)
    assert out.vertices.shape == (2, 3, 4)
    v = out.vertices.reshape(-1, 4)
    assert np.all(v[:, 2] >= -v[:, 3] - 1e-12)
    new = v[np.isclose(v[:, 2], -v[:, 3])]
    # the edges from (0,0,-2) to the far vertices cross z = -1 at 40 % of their length
    assert np.allclose(sorted(new[:, 0].tolist() + new[:, 1].tolist())[-2:], [0.4, 0.4])
    assert list(out.source) == [0, 0]


def test_quad_derivatives_are_fine():
    # lanes 0..3 of one quad at (0,0) (1,0) (0,1) (1,1) holding f = 1 + 2x + 4y + 8xy
    f = np.array([1.0, 3.0, 5.0, 15.0])
    assert list(quads.ddx(f)) == [2.0, 2.0, 10.0, 10.0]
    assert list(quads.ddy(f)) == [4.0, 12.0, 4.0, 12.0]
    dx, dy = quads.coarse_derivatives(f)
    assert list(dx) == [2.0] * 4 and list(dy) == [4.0] * 4


def test_helper_lanes_and_quad_layout():
    """A one-pixel triangle at pixel (3, 2) gives one quad at (2, 2) with three helpers."""
    seen: list[cpu.FragmentBatch] = []

    def fragment(b: cpu.FragmentBatch) -> dict[str, np.ndarray]:
        seen.append(b)
        return {"COLOR0": np.ones((len(b), 4), F32)}

    w, h = 8, 8
    xy = np.array([[3.2, 2.2], [3.9, 2.2], [3.2, 2.9]])
    pos = np.c_[xy / [w / 2, h / 2] - 1, np.zeros(3), np.ones(3)].astype(F32)
    fb = cpu.Framebuffer(w, h)
    fb.draw({"ATTR0": pos}, np.array([[0, 1, 2]]), passthrough, fragment)
    (b,) = seen
    assert list(b.x) == [2, 3, 2, 3] and list(b.y) == [2, 2, 3, 3]
    assert list(b.helper) == [True, False, True, True]
    assert np.allclose(b["WPOS"][:, :2], np.c_[b.x + 0.5, b.y + 0.5])
    assert fb.written.sum() == 1 and fb.written[2, 3]


def test_depth_ties_keep_the_first_fragment():
    quad = np.array([[-1, -1, 0.2, 1], [1, -1, 0.2, 1], [1, 1, 0.2, 1], [-1, 1, 0.2, 1]], F32)
    pos = np.concatenate([quad, quad])
    col = np.repeat(np.array([[1, 0, 0, 1], [0, 1, 0, 1]], F32), 4, axis=0)
    idx = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]])

    def vertex(a: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return {"POSITION": a["ATTR0"], "COLOR0": a["ATTR3"]}

    img = cpu.render(
        {"ATTR0": pos, "ATTR3": col}, idx, vertex, lambda b: {"COLOR0": b["COLOR0"]}, 16, 16
    )
    assert np.all(img[..., 0] == 255) and np.all(img[..., 1] == 0)
    img = cpu.render(
        {"ATTR0": pos, "ATTR3": col},
        idx,
        vertex,
        lambda b: {"COLOR0": b["COLOR0"]},
        16,
        16,
        depth_test=False,
    )
    assert np.all(img[..., 1] == 255), "without a depth test the last fragment wins"


def test_colour_conversion_rounds_half_to_even():
    k = np.arange(256, dtype=F32)
    c = (k + F32(0.5)) / F32(255)
    got = cpu.to_unorm8(np.repeat(c[:, None], 4, axis=1))[:, 0].astype(int)
    expected = [min(int(np.rint(x * F32(255))), 255) for x in c]
    assert got.tolist() == expected
    assert got[:4].tolist() == [0, 2, 2, 4]
    assert cpu.to_unorm8(np.array([[np.nan, np.inf, -np.inf, 2.0]]))[0].tolist() == [0, 255, 0, 255]
