"""The teapot as packed bytes, kept in cgpy's cache folder so that drawing it needs no NumPy.

``meshes.teapot`` evaluates freeglut's Bézier patches with NumPy (importing NumPy is ~100 ms
of ``cgpy run``'s start-up on the 2-core VM); the GPU runner only uploads the result's float32
and uint32 bytes.  ``packed_teapot(n)`` reads those bytes from a blob (``cgpy.core.cache``)
keyed by what made them: the source of ``meshes.py`` and ``teapot_data.py`` (the generator),
NumPy's version file, the subdivisions and the size.  A missing, stale or damaged blob is
rebuilt with ``meshes.teapot`` and written again; where the folder cannot be written the
teapot is built in every process, as before.
"""

from __future__ import annotations

import importlib.util
import marshal
from pathlib import Path

from cgpy.core import cache
from cgpy.runtime.assets.meshes import Mesh, PackedMesh, load_mesh, teapot

#: the layout of the payload (a marshalled dict of ints and bytes)
FORMAT = 1


def _generator_digest() -> str:
    """What the teapot's numbers depend on: its generator's source and NumPy's version."""
    here = Path(__file__).parent
    h = cache.sha256()
    for name in ("meshes.py", "teapot_data.py"):
        h.update((here / name).read_bytes())
    spec = importlib.util.find_spec("numpy")
    if spec is not None and spec.origin is not None:
        version = Path(spec.origin).parent / "version.py"
        try:
            h.update(version.read_bytes())
        except OSError:
            h.update(spec.origin.encode())
    return h.hexdigest()


def teapot_key(subdivisions: int, size: float = 1.0) -> str:
    return f"teapot {FORMAT} {subdivisions} {size!r} {_generator_digest()}"


def cache_file(subdivisions: int, size: float = 1.0) -> Path | None:
    folder = cache.cache_dir()
    return folder / f"teapot-{subdivisions}-{size!r}.bin" if folder is not None else None


def _encode(mesh: PackedMesh) -> bytes:
    return marshal.dumps({
        "vertex_count": mesh.vertex_count,
        "triangle_count": mesh.triangle_count,
        "indices": mesh.indices_data,
        "attributes": {k: [data, n] for k, (data, n) in mesh.attributes.items()},
    })  # fmt: skip


def _decode(payload: bytes) -> PackedMesh | None:
    try:
        d = marshal.loads(payload)
        attributes = {k: (bytes(v[0]), int(v[1])) for k, v in d["attributes"].items()}
        mesh = PackedMesh(
            "teapot", int(d["vertex_count"]), int(d["triangle_count"]), attributes, d["indices"]
        )
    except (ValueError, EOFError, TypeError, KeyError, IndexError):
        return None
    if len(mesh.indices_data) != 12 * mesh.triangle_count or any(
        len(data) != 4 * n * mesh.vertex_count for data, n in attributes.values()
    ):
        return None
    return mesh


def packed_teapot(subdivisions: int = 8, size: float = 1.0) -> PackedMesh:
    """``meshes.teapot(subdivisions, size)`` as a ``PackedMesh``: from the cache when it holds
    a good blob for the same generator, else built (and cached)."""
    key = teapot_key(subdivisions, size)
    path = cache_file(subdivisions, size)
    payload = cache.read(path, key)
    mesh = _decode(payload) if payload is not None else None
    if mesh is None:
        mesh = teapot(subdivisions, size).pack()
        cache.write(path, key, _encode(mesh))
    return mesh


def load_packed_mesh(spec: str, *, subdivisions: int = 8) -> Mesh | PackedMesh:
    """``meshes.load_mesh(spec)`` for a runner that uploads bytes: the teapot as the cache's
    ``PackedMesh``, any other mesh as ``load_mesh`` builds it (both offer ``attribute_bytes``
    and ``index_bytes``)."""
    if spec == "teapot":
        return packed_teapot(subdivisions)
    return load_mesh(spec, subdivisions=subdivisions)
