"""Meshes: the lab's square as the handout gives it, analytic shapes against their geometry,
the teapot's refinements against each other, and the OBJ loader on small files written here."""

from __future__ import annotations

import numpy as np
import pytest

from cgpy.core.diagnostics import CgError
from cgpy.runtime.assets.meshes import load_mesh, load_obj, quad, sphere, teapot, torus


def _face_normals(mesh):
    p = mesh.positions.astype(np.float64)
    i = mesh.indices
    return np.cross(p[i[:, 1]] - p[i[:, 0]], p[i[:, 2]] - p[i[:, 0]])


def _check_frame(mesh, atol=1e-6):
    n, t, b = (a.astype(np.float64) for a in (mesh.normals, mesh.tangents, mesh.bitangents))
    for v in (n, t, b):
        np.testing.assert_allclose(np.linalg.norm(v, axis=1), 1.0, atol=atol)
    np.testing.assert_allclose(np.sum(n * t, axis=1), 0.0, atol=atol)
    np.testing.assert_allclose(np.sum(n * b, axis=1), 0.0, atol=atol)
    np.testing.assert_allclose(np.abs(np.sum(np.cross(n, t) * b, axis=1)), 1.0, atol=atol)


def _check_tangents_follow_texcoords(mesh, min_fraction=0.99):
    """Across each triangle, T·ΔP has the sign of Δs and B·ΔP the sign of Δt, for the edges
    where the texture coordinate changes clearly."""
    p, uv = mesh.positions.astype(np.float64), mesh.texcoords.astype(np.float64)
    i0, i1 = mesh.indices[:, 0], mesh.indices[:, 1]
    dp, duv = p[i1] - p[i0], uv[i1] - uv[i0]
    for axis, frame in ((0, mesh.tangents), (1, mesh.bitangents)):
        f = (frame[i0] + frame[i1]).astype(np.float64)
        proj = np.sum(f * dp, axis=1)
        clear = (np.abs(duv[:, axis]) > 1e-4) & (np.abs(proj) > 1e-9)
        agree = np.sign(proj[clear]) == np.sign(duv[clear, axis])
        assert clear.sum() > 0 and agree.mean() >= min_fraction


def test_quad_is_the_handouts_square_centred():
    q = quad()
    corners = np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], float) - (0.5, 0.5, 0)
    np.testing.assert_array_equal(q.positions, corners)
    np.testing.assert_array_equal(q.texcoords, [(0, 0), (1, 0), (1, 1), (0, 1)])
    for attr, value in (("normals", (0, 0, 1)), ("tangents", (1, 0, 0)), ("bitangents", (0, 1, 0))):
        np.testing.assert_array_equal(getattr(q, attr), np.tile(value, (4, 1)))
    # both triangles face +z, the way the normal points
    assert np.all(_face_normals(q)[:, 2] > 0)
    assert sorted(map(tuple, q.indices.tolist())) == [(0, 1, 2), (0, 2, 3)]


def test_sphere_geometry():
    s = sphere(radius=2.0, slices=48, stacks=24)
    r = np.linalg.norm(s.positions.astype(np.float64), axis=1)
    np.testing.assert_allclose(r, 2.0, rtol=1e-6)
    np.testing.assert_allclose(s.normals, s.positions / 2.0, atol=1e-6)
    _check_frame(s)
    _check_tangents_follow_texcoords(s)
    fn = _face_normals(s)
    big = np.linalg.norm(fn, axis=1) > 1e-9  # the pole rows hold zero-area triangles
    centroids = s.positions[s.indices].mean(axis=1)
    assert np.all(np.sum(fn[big] * centroids[big], axis=1) > 0)  # counter-clockwise outside
    assert s.texcoords.min() == 0.0 and s.texcoords.max() == 1.0


def test_torus_geometry():
    major, minor = 0.7, 0.3
    t = torus(major, minor, rings=40, sides=20)
    p = t.positions.astype(np.float64)
    ring = np.sqrt(p[:, 0] ** 2 + p[:, 1] ** 2)
    # every vertex lies on the tube: distance to the core circle is the minor radius
    np.testing.assert_allclose(np.hypot(ring - major, p[:, 2]), minor, atol=1e-6)
    core = np.column_stack([p[:, 0] / ring * major, p[:, 1] / ring * major, np.zeros(len(p))])
    np.testing.assert_allclose(t.normals, (p - core) / minor, atol=1e-5)
    _check_frame(t)
    _check_tangents_follow_texcoords(t)
    assert np.all(np.sum(_face_normals(t) * t.normals[t.indices].sum(axis=1), axis=1) > 0)


@pytest.mark.parametrize("n", [4, 8, 16, 32])
def test_teapot_subdivisions(n):
    pot = teapot(n)
    assert pot.vertex_count == 32 * n * n
    assert pot.triangle_count == 32 * 2 * (n - 1) ** 2
    assert not np.isnan(pot.normals).any()
    np.testing.assert_allclose(np.linalg.norm(pot.normals, axis=1), 1.0, atol=1e-5)
    # freeglut's teapot is centred: y from (0 - 1.575)/2 to (3.15 - 1.575)/2
    assert pot.positions[:, 1].min() == pytest.approx(-0.7875, abs=1e-6)
    assert pot.positions[:, 1].max() == pytest.approx(0.7875, abs=1e-6)
    # spout tip (x = 3.525 / 2 at most) and handle (x = -3 / 2 at least)
    assert -1.5 - 1e-6 <= pot.positions[:, 0].min() < -1.4
    assert 1.6 < pot.positions[:, 0].max() <= 1.7625 + 1e-6
    _check_frame(pot, atol=1e-5)


def test_teapot_refinements_share_their_grid_points():
    """u = k/3 on a 4-point grid is u = 5k/15 on a 16-point grid: the same surface points."""
    coarse, fine = teapot(4), teapot(16)
    c = coarse.positions.reshape(32, 4, 4, 3)
    f = fine.positions.reshape(32, 16, 16, 3)[:, ::5, ::5]
    np.testing.assert_allclose(c, f, atol=1e-6)
    cn = coarse.normals.reshape(32, 4, 4, 3)
    fnn = fine.normals.reshape(32, 16, 16, 3)[:, ::5, ::5]
    np.testing.assert_allclose(cn, fnn, atol=1e-5)


def test_teapot_scales_with_its_size():
    np.testing.assert_allclose(teapot(8, 2.0).positions, 2.0 * teapot(8, 1.0).positions, rtol=1e-6)


def test_teapot_normals_point_out_of_the_body():
    """On the body patches (1, 2: the widest part) the normal points away from the y axis."""
    pot = teapot(8)
    body = pot.positions.reshape(32, 64, 3)[4:12].reshape(-1, 3)
    normals = pot.normals.reshape(32, 64, 3)[4:12].reshape(-1, 3)
    radial = body * (1, 0, 1)
    assert np.all(np.sum(radial * normals, axis=1) > 0)


# ----------------------------------------------------------------------------- OBJ


def test_obj_polygons_negative_indices_and_uv_tangents(tmp_path):
    path = tmp_path / "square.obj"
    path.write_text(
        "# a square in the x-z plane, one polygon, uv along +x and -z\n"
        "v 0 0 0\nv 2 0 0\nv 2 0 -2\nv 0 0 -2\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
        "vn 0 1 0\n"
        "f -4/-4/1 -3/-3/1 -2/-2/1 -1/-1/1\n"
    )
    m = load_obj(path)
    assert m.triangle_count == 2 and m.vertex_count == 4
    np.testing.assert_allclose(m.normals, np.tile((0, 1, 0), (4, 1)))
    np.testing.assert_allclose(m.tangents, np.tile((1, 0, 0), (4, 1)), atol=1e-6)
    np.testing.assert_allclose(m.bitangents, np.tile((0, 0, -1), (4, 1)), atol=1e-6)
    assert np.all(_face_normals(m)[:, 1] > 0)


def test_obj_mirrored_uvs_flip_the_bitangent(tmp_path):
    path = tmp_path / "mirrored.obj"
    path.write_text(
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 1 0\nvt 0 0\nvt 0 1\nvt 1 1\nvn 0 0 1\n"
        "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
    )
    m = load_obj(path)
    np.testing.assert_allclose(m.tangents, np.tile((-1, 0, 0), (4, 1)), atol=1e-6)
    np.testing.assert_allclose(m.bitangents, np.tile((0, 1, 0), (4, 1)), atol=1e-6)


def test_obj_without_normals_gets_smooth_ones(tmp_path):
    path = tmp_path / "tetra.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
    m = load_obj(path)
    assert m.texcoords is None and m.tangents is None
    # the corner at the origin: its three faces' normals are -x, -y, -z with equal areas
    origin = np.flatnonzero(np.all(m.positions == 0, axis=1))[0]
    np.testing.assert_allclose(m.normals[origin], -np.ones(3) / np.sqrt(3), atol=1e-6)


def test_obj_vertex_colours(tmp_path):
    path = tmp_path / "c.obj"
    path.write_text("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n")
    m = load_obj(path)
    np.testing.assert_allclose(m.colors, [(1, 0, 0, 1), (0, 1, 0, 1), (0, 0, 1, 1)])


@pytest.mark.parametrize(
    "text, message",
    [("v 0 0 0\nf 1 2 3\n", "out of range"), ("v 0 0 0\nv 1 0 0\nf 1 2\n", "at least 3"),
     ("v a b c\n", "malformed"), ("v 0 0 0\n", "no faces")],
)  # fmt: skip
def test_obj_errors(tmp_path, text, message):
    path = tmp_path / "bad.obj"
    path.write_text(text)
    with pytest.raises(CgError, match=message) as info:
        load_obj(path)
    assert info.value.diagnostics[0].code == "E3002"


def test_load_mesh_names_and_files(tmp_path):
    assert load_mesh("quad").name == "quad"
    (tmp_path / "t.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    assert load_mesh("t.obj", tmp_path).triangle_count == 1
    with pytest.raises(CgError, match="not found"):
        load_mesh("missing.obj", tmp_path)
    with pytest.raises(CgError, match="unknown mesh 'cube'") as info:
        load_mesh("cube")
    assert info.value.diagnostics[0].code == "E3006"  # E3003 is the unknown stage
