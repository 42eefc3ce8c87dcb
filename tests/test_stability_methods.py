"""Where methods break down, asserted: each case's values are computed here independently
(float16 arithmetic step by step, the handout's formulas in float64, a ray cast, a
point-in-triangle rasteriser of our own) and compared with what the backends produce and what
``--check`` reports.  The cases and their wording are ``cgpy.tools.bench.stability``'s.
"""

from __future__ import annotations

import math
from pathlib import Path

import gpu_drivers
import numpy as np
import pytest

from cgpy.runtime.host.state import GLState
from cgpy.tools.bench import stability as st
from cgpy.tools.compare import compare

ROOT = Path(__file__).resolve().parent.parent
LAB4_FRAGMENT = ROOT / "shaders_cg/lab5/task4_fragment.cg"
LAB4_VERTEX = ROOT / "shaders_cg/lab5/task4_vertex.cg"
UNGUARDED = ROOT / "shaders_cg/stability/cook_torrance_unguarded_fragment.cg"
F16 = np.float16


def line_of(path: Path, text: str) -> str:
    """``file.cg:N`` of the one line holding ``text``."""
    lines = [i for i, ln in enumerate(path.read_text().splitlines(), 1) if text in ln]
    assert len(lines) == 1, (path, text, lines)
    return f"{path.name}:{lines[0]}"


def sites(report, which: str = "sites") -> set[str]:
    return {Path(s.where).name for s in getattr(report, which)}


# ----------------------------------------------------------------------------- Beckmann D


def beckmann_f16(c: np.ndarray, m: float) -> np.ndarray:
    """The probe's D with every operation rounded to float16, in the Cg program's order."""
    with np.errstate(all="ignore"):
        c16, m16 = c.astype(F16), F16(m)
        m2 = m16 * m16
        c2 = c16 * c16
        num = np.exp(-(F16(1.0) - c2) / (m2 * c2))
        return (num / (m2 * c2 * c2)).astype(np.float64)


def beckmann_exact(c: np.ndarray, m: float) -> np.ndarray:
    with np.errstate(all="ignore"):
        return np.exp(-(1.0 - c * c) / (m * m * c * c)) / (m * m * c**4)


C = np.geomspace(1e-4, 1.0, 161)


@pytest.mark.parametrize("m", [0.3, 0.1, 0.01])
def test_float16_beckmann_is_nan_where_m2c4_underflows(m):
    d = st.beckmann_lanes(C, m, "float16")["COLOR0"][:, 0].astype(np.float64)
    # m²c⁴ rounds to zero in float16 below half the smallest subnormal, 2^-25
    threshold = (2.0**-25 / (m * m)) ** 0.25
    assert np.isnan(d[C < 0.8 * threshold]).all()
    assert np.isfinite(d[C > 1.25 * threshold]).all()
    want = beckmann_f16(C, m)
    both = np.isfinite(want) & np.isfinite(d)
    np.testing.assert_allclose(d[both], want[both], rtol=4e-3, atol=1e-7)
    assert np.array_equal(np.isnan(d), np.isnan(want))


@pytest.mark.parametrize("precision, rtol", [("float32", 2e-5), ("float64", 1e-12)])
@pytest.mark.parametrize("m", [0.3, 0.01])
def test_beckmann_float32_and_float64_stay_finite_at_the_lab_guard(precision, rtol, m):
    d = st.beckmann_lanes(C, m, precision)["COLOR0"][:, 0].astype(np.float64)
    assert np.isfinite(d).all()  # down to the lab's guard N·H = 1e-4
    want = beckmann_exact(C, m)
    big = want > 1e-30
    np.testing.assert_allclose(d[big], want[big], rtol=rtol)
    assert (np.abs(d[~big]) < 1e-30).all()


def test_float16_beckmann_overflows_at_the_highlight_for_tiny_m():
    c = np.array([1.0])
    m = 0.003  # D(1) = 1/m² = 111111 > 65504, float16's largest
    assert np.isposinf(st.beckmann_lanes(c, m, "float16")["COLOR0"][0, 0])
    d32 = float(st.beckmann_lanes(c, m, "float32")["COLOR0"][0, 0])
    assert d32 == pytest.approx(1.0 / m**2, rel=1e-5)


def test_lab_teapot_in_float16_is_nan_at_beckmann_and_black():
    scene = st.task4_scene(LAB4_FRAGMENT, 64)
    pair = st.programs(scene.vertex, scene.fragment)
    r16 = st.render(scene, pair, "numpy", precision="float16", check=True)
    rep = r16.nonfinite
    assert rep.count > 0 and rep.counts()["NaN"] == rep.count
    assert sites(rep) == {line_of(LAB4_FRAGMENT, "return exp(")}
    nan = rep.kind > 0
    assert (r16.image[nan, :3] == 0).all()  # NaN is written as 0
    for precision in ("float32", "float64"):
        r = st.render(scene, pair, "numpy", precision=precision, check=True)
        assert r.nonfinite.count == 0 and r.nonfinite.hidden == 0


# ----------------------------------------------------------------------------- pow


def test_float16_pow_at_a_high_exponent_bands_the_highlight():
    x = np.linspace(0.99, 1.0, 2001)
    v16 = st.pow_lanes(x, 1000.0, "float16")["COLOR0"][:, 0].astype(np.float64)
    v32 = st.pow_lanes(x, 1000.0, "float32")["COLOR0"][:, 0].astype(np.float64)
    exact = x**1000.0
    # float16 rounds the base first: the result is (float16 x)^1000, rounded to float16
    x16 = x.astype(F16).astype(np.float64)
    np.testing.assert_allclose(v16, (x16**1000.0).astype(F16).astype(np.float64), rtol=2e-3)
    assert len(np.unique(v16)) <= len(np.unique(x16)) <= 22  # 2^-11 steps below 1
    # half a base step near 1 is 2^-12: a relative error up to 1000·2^-12 ≈ 0.24
    err16 = np.abs(v16 - exact).max() * 255
    assert 20 < err16 < 255 * 1000 * 2.0**-11
    assert np.abs(v32 - exact).max() * 255 < 0.05


def test_float16_pow_overflows_past_65504():
    x = np.array([1.01])
    assert np.isposinf(st.pow_lanes(x, 1200.0, "float16")["COLOR0"][0, 0])
    v32 = float(st.pow_lanes(x, 1200.0, "float32")["COLOR0"][0, 0])
    assert v32 == pytest.approx(math.pow(1.01, 1200.0), rel=1e-4)
    assert v32 > 65504


# ----------------------------------------------------------------------------- grazing angles

KD, KS, M, N_IOR = 0.5, 0.5, 0.3, 0.4
LIGHT = np.array([1.0, 1.0, 1.0]) / math.sqrt(3.0)


def cook_torrance(n: np.ndarray, e: np.ndarray, guarded: bool) -> np.ndarray:
    """The handout's I = kd N·L + ks D G F p in float64, with the lab's guards or without."""
    h = (LIGHT + e) / np.linalg.norm(LIGHT + e, axis=1, keepdims=True)
    nl, ne = n @ LIGHT, np.sum(n * e, axis=1)
    nh, eh = np.sum(n * h, axis=1), np.sum(e * h, axis=1)
    if guarded:
        nl, ne = np.clip(nl, 0.0, 1.0), np.clip(ne, 1e-4, 1.0)
        nh, eh = np.maximum(nh, 1e-4), np.maximum(eh, 1e-4)
    with np.errstate(all="ignore"):
        d = np.exp(-(1 - nh**2) / (M**2 * nh**2)) / (M**2 * nh**4)
        f = N_IOR + (1 - N_IOR) * np.where(1 - ne >= 0, np.abs(1 - ne) ** 5, np.nan)
        gamma = 2 * nh / eh
        g = np.minimum(gamma * ne, gamma * nl)
        return KD * nl + KS * d * g * f * (1.0 / ne)


THETA = np.concatenate([np.linspace(80.0, 100.0, 40), [90.0]])


@pytest.mark.parametrize("precision, rtol", [("float32", 1e-4), ("float64", 1e-9)])
def test_unguarded_cook_torrance_is_nan_only_where_n_dot_e_is_zero(precision, rtol):
    inputs = st.grazing_inputs(THETA)
    n, e = inputs["TEXCOORD0"][:, :3], inputs["TEXCOORD1"][:, :3]
    want = cook_torrance(n, e, guarded=False)
    zero = np.sum(n * e, axis=1) == 0.0
    assert zero.sum() == 1 and np.isnan(want[zero]).all()
    out = st.grazing_lanes(THETA, "unguarded", precision, check=True)
    got = out["COLOR0"][:, 0].astype(np.float64)
    assert np.array_equal(np.isnan(got), zero)
    np.testing.assert_allclose(got[~zero], want[~zero], rtol=rtol)
    # --check names p = 1/N·E, the first operation to leave the finite numbers (+Inf)
    program = out["_program"]
    spans = {program.site_span(int(s)) for s in out["nonfinite_site"] if s >= 0}
    assert {f"{Path(sp.file).name}:{sp.line}" for sp in spans} == {
        line_of(UNGUARDED, "p = 1.0 / NdotE")
    }


def test_lab_cook_torrance_is_finite_at_grazing_angles():
    inputs = st.grazing_inputs(THETA)
    want = cook_torrance(inputs["TEXCOORD0"][:, :3], inputs["TEXCOORD1"][:, :3], guarded=True)
    for precision in ("float32", "float64"):
        out = st.grazing_lanes(THETA, "lab", precision, check=True)
        got = out["COLOR0"][:, 0].astype(np.float64)
        assert np.isfinite(got).all()
        assert (out["nonfinite_site"] < 0).all()
        np.testing.assert_allclose(got, want, rtol=1e-4)


@pytest.mark.gl
def test_unguarded_teapot_gpu_matches_numpy_and_check_is_clean(gl_context):
    scene = st.task4_scene(UNGUARDED, 64)
    pair = st.programs(scene.vertex, scene.fragment)
    gpu = st.render(scene, pair, "gpu", ctx=gl_context)
    cpu = st.render(scene, pair, "numpy", precision="float32", check=True,
                    gpu_model=gpu_drivers.for_context(gl_context).name)  # fmt: skip
    m = compare(gpu.image, cpu.image, gpu.coverage, cpu.coverage)
    assert m.passes(min_within_1=1 - gpu_drivers.for_context(gl_context).over_one_level), (
        m.summary()
    )
    assert cpu.nonfinite.count == 0


# ----------------------------------------------------------------------------- the poles


def bezier_normals(patch: int, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Positions and ∂/∂v × ∂/∂u (not normalised) of one teapot patch on an n×n grid, in the
    upright frame (x, z − 1.575, −y) / 2, computed here from the control points."""
    from cgpy.runtime.assets import teapot_data as td

    cp = np.asarray(td.CONTROL_POINTS, np.float64)
    cp = np.stack([cp[:, 0], cp[:, 2] - td.Z_OFFSET, -cp[:, 1]], axis=1) / 2
    p = cp[list(td.PATCHES[patch])].reshape(4, 4, 3)
    t = np.linspace(0.0, 1.0, n)
    s = 1 - t
    b = np.stack([s**3, 3 * t * s**2, 3 * t**2 * s, t**3], axis=1)
    db = np.stack([-3 * s**2, 3 * s**2 - 6 * t * s, 6 * t * s - 3 * t**2, 3 * t**2], axis=1)
    pos = np.einsum("ui,vj,ijk->uvk", b, b, p)
    dv = np.einsum("ui,vj,ijk->uvk", b, db, p)
    du = np.einsum("ui,vj,ijk->uvk", db, b, p)
    return pos, np.cross(dv, du)


@pytest.mark.parametrize("n", [4, 8, 16])
def test_pole_rows_are_degenerate_and_get_the_axis_normal(n):
    from cgpy.runtime.assets.meshes import teapot

    mesh = teapot(n)
    normals = mesh.normals.astype(np.float64)
    assert np.isfinite(normals).all()
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-6)
    for patch, sign in ((3, 1.0), (5, -1.0)):  # the lid's knob, the bottom's centre
        pos, cross = bezier_normals(patch, n)
        ring = np.hypot(pos[0, :, 0], pos[0, :, 2]).max()
        assert ring <= 0.0011  # the first row is a point (bottom) or a 0.002-wide ring (lid)
        raw = cross[0]
        if patch == 5:  # the bottom's row is one point: ∂/∂v = 0, the normal 0/0
            assert np.linalg.norm(raw, axis=1).max() < 1e-12
        else:  # the knob's ring: tiny raw normals, some pointing down into the lid
            assert np.linalg.norm(raw, axis=1).max() < 0.1 * np.linalg.norm(cross[1], axis=1).min()
            assert (raw[:, 1] < 0).any()
        near = (np.hypot(mesh.positions[:, 0], mesh.positions[:, 2]) <= ring + 1e-6) & (
            np.abs(mesh.positions[:, 1] - pos[0, 0, 1]) < 1e-6
        )
        assert near.sum() >= 4 * n  # the row, in its four rotated copies
        np.testing.assert_allclose(normals[near], np.tile([0.0, sign, 0.0], (near.sum(), 1)),
                                   atol=1e-7)  # fmt: skip


def pole_expected() -> float:
    """The bottom seen head-on: N = E = (0, 0, 1) in eye space, the pole light 60° off."""
    light = np.array(st.POLE_LIGHT) / np.linalg.norm(st.POLE_LIGHT)
    h = (light + [0, 0, 1]) / np.linalg.norm(light + [0, 0, 1])
    nh, nl = h[2], light[2]
    d = math.exp(-(1 - nh**2) / (M**2 * nh**2)) / (M**2 * nh**4)
    g = min(2 * nh / h[2], 2 * nh / h[2] * nl)
    return KD * nl + KS * d * g * N_IOR


def test_bottom_pole_shading_with_and_without_freeglut_fix():
    from cgpy.runtime.assets.meshes import teapot

    scene = st.pole_scene("bottom", 64)
    pair = st.programs(scene.vertex, scene.fragment)
    want = 255 * pole_expected()
    fixed = st.render(scene, pair, "numpy", check=True, mesh=teapot(8))
    assert fixed.nonfinite.count == 0 and fixed.nonfinite.vertices == 0
    # the pole projects to the image's centre, the corner of four pixels that see N ≈ E
    centre = fixed.image[31:33, 31:33, 0].astype(float)
    assert abs(centre.mean() - want) <= 1.5 and np.abs(centre - want).max() <= 4, (centre, want)
    raw = st.render(scene, pair, "numpy", check=True, mesh=st.unfixed_teapot(8))
    rep = raw.nonfinite
    assert rep.vertices > 0
    assert sites(rep, "vertex_sites") == {line_of(LAB4_VERTEX, "normalize(mul(modelViewIT")}
    assert rep.count == 0 and rep.hidden > 0  # the guards swallow the NaN: no NaN pixel...
    window = (slice(24, 40), slice(24, 40))
    broken = np.abs(raw.image[window][..., 0].astype(int) - fixed.image[window][..., 0]) > 16
    assert broken.sum() >= 8  # ...but a star of wrongly lit triangles round the pole


@pytest.mark.gl
def test_pole_views_agree_on_the_gpu(gl_context):
    for which in ("top", "bottom"):
        scene = st.pole_scene(which, 64)
        pair = st.programs(scene.vertex, scene.fragment)
        for mesh in (None, st.unfixed_teapot(8)):
            gpu = st.render(scene, pair, "gpu", mesh=mesh, ctx=gl_context)
            cpu = st.render(scene, pair, "numpy", mesh=mesh,
                            gpu_model=gpu_drivers.for_context(gl_context).name)  # fmt: skip
            m = compare(gpu.image, cpu.image, gpu.coverage, cpu.coverage)
            over = gpu_drivers.for_context(gl_context).over_one_level
            assert m.passes(min_within_1=1 - over), (which, m.summary())


# ----------------------------------------------------------------------------- near plane


def unproject_coverage(scene) -> np.ndarray:
    """Pixel centres whose line of sight meets the ±0.5 square at z = 0 at an eye depth in
    [near, far]: unproject each centre at two depths with the inverse MVP, intersect."""
    w, h = scene.size
    state = GLState.from_camera(scene.camera, w, h)
    inv = np.linalg.inv(state.projection @ state.modelview)
    x, y = np.meshgrid((np.arange(w) + 0.5) / w * 2 - 1, (np.arange(h) + 0.5) / h * 2 - 1)

    def at(z: float) -> np.ndarray:
        p = np.stack([x, y, np.full_like(x, z), np.ones_like(x)], axis=-1) @ inv.T
        return p[..., :3] / p[..., 3:]

    a, b = at(-1.0), at(1.0)  # object space, on the near and the far plane
    t = a[..., 2] / (a[..., 2] - b[..., 2])  # where the segment crosses z = 0
    hit = a + t[..., None] * (b - a)
    return (t >= 0) & (t <= 1) & (np.abs(hit[..., 0]) <= 0.5) & (np.abs(hit[..., 1]) <= 0.5)


def test_geometry_crossing_the_near_plane_is_clipped():
    scene = st.near_plane_scene(64)
    want = unproject_coverage(scene)
    unclipped = unproject_coverage(scene.with_overrides(camera={"near": 0.5}))
    assert 0 < want.sum() < 0.8 * unclipped.sum()  # a good part lies before the near plane
    pair = st.programs(scene.vertex, scene.fragment)
    r = st.render(scene, pair, "numpy", check=True)
    assert (r.coverage != want).sum() <= 2 * 64  # at most the edges' pixels
    assert r.nonfinite.count == 0 and r.nonfinite.vertices == 0


@pytest.mark.gl
def test_near_plane_clipping_on_the_gpu(gl_context):
    scene = st.near_plane_scene(64)
    pair = st.programs(scene.vertex, scene.fragment)
    gpu = st.render(scene, pair, "gpu", ctx=gl_context)
    assert (gpu.coverage != unproject_coverage(scene)).sum() <= 2 * 64
    cpu = st.render(scene, pair, "numpy")
    assert np.array_equal(gpu.coverage, cpu.coverage)


# ----------------------------------------------------------------------------- sub-pixel


def centres_inside(scene, mesh) -> tuple[np.ndarray, np.ndarray]:
    """Per triangle, how many pixel centres it holds, and the union as an (h, w) mask: a
    point-in-triangle test over each triangle's bounding box, projected here."""
    w, h = scene.size
    state = GLState.from_camera(scene.camera, w, h)
    p = np.c_[mesh.positions.astype(np.float64), np.ones(mesh.vertex_count)]
    clip = p @ (state.projection @ state.modelview).T
    win = np.c_[(clip[:, 0] / clip[:, 3] + 1) * w / 2, (clip[:, 1] / clip[:, 3] + 1) * h / 2]
    tri = win[mesh.indices.astype(np.int64)]
    counts = np.zeros(len(tri), int)
    union = np.zeros((h, w), bool)
    x0 = np.ceil(tri[..., 0].min(axis=1) - 0.5).astype(int)
    y0 = np.ceil(tri[..., 1].min(axis=1) - 0.5).astype(int)
    x1 = np.floor(tri[..., 0].max(axis=1) - 0.5).astype(int)
    y1 = np.floor(tri[..., 1].max(axis=1) - 0.5).astype(int)
    for k in np.nonzero((x1 >= x0) & (y1 >= y0))[0]:
        a, b, c = tri[k]
        for yy in range(y0[k], y1[k] + 1):
            for xx in range(x0[k], x1[k] + 1):
                q = (xx + 0.5, yy + 0.5)
                s = [(v[0] - u[0]) * (q[1] - u[1]) - (v[1] - u[1]) * (q[0] - u[0])
                     for u, v in ((a, b), (b, c), (c, a))]  # fmt: skip
                if min(s) >= 0 or max(s) <= 0:
                    counts[k] += 1
                    union[yy, xx] = True
    return counts, union


def test_subpixel_triangles_leave_no_cracks():
    from cgpy.runtime.assets.meshes import teapot

    scene = st.task4_scene(LAB4_FRAGMENT, 32)
    mesh = teapot(32)
    counts, union = centres_inside(scene, mesh)
    assert np.mean(counts == 0) > 0.95  # nearly every triangle is smaller than a pixel
    pair = st.programs(scene.vertex, scene.fragment)
    r = st.render(scene, pair, "numpy", check=True, mesh=mesh)
    assert (r.coverage != union).sum() <= 2  # ties on shared edges at most
    assert r.nonfinite.count == 0


@pytest.mark.gl
def test_subpixel_triangles_agree_on_the_gpu(gl_context):
    from cgpy.runtime.assets.meshes import teapot

    scene = st.task4_scene(LAB4_FRAGMENT, 32)
    mesh = teapot(32)
    pair = st.programs(scene.vertex, scene.fragment)
    gpu = st.render(scene, pair, "gpu", mesh=mesh, ctx=gl_context)
    cpu = st.render(scene, pair, "numpy", mesh=mesh,
                    gpu_model=gpu_drivers.for_context(gl_context).name)  # fmt: skip
    assert np.array_equal(gpu.coverage, cpu.coverage)
    assert (
        compare(gpu.image, cpu.image).max_delta
        <= gpu_drivers.for_context(gl_context).max_delta_smooth
    )


# ----------------------------------------------------------------------------- minification


def floor_errors(tmp_path: Path, backend: str, ctx=None) -> dict[str, object]:
    tex = st.checkerboard(tmp_path / "checker.png")
    base = st.floor_scene(tex, 64, "linear")
    pair = st.programs(base.vertex, base.fragment)
    ref = st.render(base, pair, "numpy", spp=64)
    out: dict[str, object] = {"ref": ref}
    for filt in ("linear", "mipmap"):
        r = st.render(st.floor_scene(tex, 64, filt), pair, backend, ctx=ctx)
        d = r.image[..., :3].astype(float) - ref.image[..., :3]
        out[filt] = float(np.sqrt(np.mean(d**2)))
        out[filt + "_result"] = r
    return out


def test_minification_without_mipmaps_aliases(tmp_path):
    e = floor_errors(tmp_path, "numpy")
    assert e["mipmap"] < 0.5 * e["linear"]
    # the farthest rows the floor covers from edge to edge: many texels per pixel, whose mean
    # is the checkerboard's grey, 127.5
    mip = e["mipmap_result"]
    full = [y for y in range(64) if mip.coverage[y].all()]
    far = full[-4:]
    assert len(far) == 4

    def red(r) -> np.ndarray:
        return r.image[far, :, 0].astype(float)

    ref, lin, mm = red(e["ref"]), red(e["linear_result"]), red(mip)
    assert abs(ref.mean() - 127.5) < 8 and abs(mm.mean() - 127.5) < 8
    assert mm.std() < 0.5 * ref.std() + 4  # mipmaps: grey
    assert lin.std() > 2 * ref.std()  # linear filtering: black and white texels, aliased


@pytest.mark.gl
def test_minification_on_the_gpu(tmp_path, gl_context):
    e = floor_errors(tmp_path, "gpu", gl_context)
    assert e["mipmap"] < 0.5 * e["linear"]
