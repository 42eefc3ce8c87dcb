"""The teapot as cached bytes (``cgpy.runtime.assets.mesh_cache``) and ``PackedMesh``: what
the GPU runner uploads without NumPy must be ``meshes.teapot``'s arrays, byte for byte."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cgpy.runtime.assets import mesh_cache, meshes
from cgpy.runtime.assets.meshes import MESH_ATTRIBUTES, PackedMesh, quad, teapot


@pytest.fixture
def cache_dir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("CGPY_CACHE_DIR", str(tmp_path))
    return tmp_path


def _same_as_the_arrays(packed: PackedMesh, n: int) -> None:
    mesh = teapot(n)
    assert (packed.vertex_count, packed.triangle_count) == (mesh.vertex_count, mesh.triangle_count)
    assert packed.index_bytes() == np.ascontiguousarray(mesh.indices, np.uint32).tobytes()
    for name in MESH_ATTRIBUTES:
        array = mesh.attribute(name)
        if array is None:
            assert packed.attribute_bytes(name) is None, name
            continue
        data = np.ascontiguousarray(array, np.float32)
        assert packed.attribute_bytes(name) == (data.tobytes(), data.shape[1]), name


@pytest.mark.parametrize("n", [4, 8])
def test_the_cached_teapot_is_the_generated_one(cache_dir: Path, n: int) -> None:
    built = mesh_cache.packed_teapot(n)  # no cache yet: built, then written
    assert list(cache_dir.glob(f"teapot-{n}-*.bin"))
    _same_as_the_arrays(built, n)
    read = mesh_cache.packed_teapot(n)
    _same_as_the_arrays(read, n)


def test_a_good_cache_is_read_without_building(
    cache_dir: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    mesh_cache.packed_teapot(4)

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("the teapot was built though the cache holds it")

    monkeypatch.setattr(mesh_cache, "teapot", refuse)
    _same_as_the_arrays(mesh_cache.packed_teapot(4), 4)


def test_a_damaged_or_stale_cache_is_rebuilt(
    cache_dir: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    mesh_cache.packed_teapot(4)
    (path,) = cache_dir.glob("teapot-4-*.bin")
    blob = path.read_bytes()
    path.write_bytes(blob[:-100])  # cut short: its checksum no longer matches
    _same_as_the_arrays(mesh_cache.packed_teapot(4), 4)
    assert path.read_bytes() == blob  # written again
    # another generator (meshes.py or teapot_data.py edited, NumPy upgraded): another key
    calls: list[int] = []
    real = mesh_cache.teapot

    def counting(n: int, size: float = 1.0) -> meshes.Mesh:
        calls.append(n)
        return real(n, size)

    monkeypatch.setattr(mesh_cache, "teapot", counting)
    monkeypatch.setattr(mesh_cache, "_generator_digest", lambda: "another generator")
    _same_as_the_arrays(mesh_cache.packed_teapot(4), 4)
    assert calls == [4]


def test_an_unwritable_cache_folder_builds_every_time(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("CGPY_CACHE_DIR", str(blocker / "cache"))
    _same_as_the_arrays(mesh_cache.packed_teapot(4), 4)


def test_a_packed_mesh_unpacks_to_the_same_arrays() -> None:
    mesh = quad()
    packed = mesh.pack()
    assert packed.unpack() is packed.unpack()  # made once
    for name in MESH_ATTRIBUTES:
        a, b = mesh.attribute(name), packed.attribute(name)
        assert (a is None) == (b is None), name
        if a is not None:
            assert b is not None and b.dtype == np.float32 and np.array_equal(a, b), name
    assert np.array_equal(packed.indices, mesh.indices) and packed.indices.dtype == np.uint32
    assert np.array_equal(packed.positions, mesh.positions)
    assert packed.normals is not None and np.array_equal(packed.normals, mesh.normals)
    assert packed.colors is None


def test_load_packed_mesh_packs_only_the_teapot(cache_dir: Path) -> None:
    assert isinstance(mesh_cache.load_packed_mesh("teapot"), PackedMesh)
    other = mesh_cache.load_packed_mesh("quad")
    assert isinstance(other, meshes.Mesh) and other.index_bytes() == quad().index_bytes()
