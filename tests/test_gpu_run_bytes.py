"""``cgpy run`` on the GPU without NumPy draws what the NumPy-fed runner draws.

The GPU path now uploads the cached teapot's bytes (``PackedMesh``), packs uniforms with the
array module and writes the read-back's bytes (``Pixels``); a renderer given the teapot's NumPy
arrays and read back into an array is the reference, and so is the PNG it makes.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from cgpy.cli.main import main
from cgpy.runtime.assets.images import png_bytes
from cgpy.runtime.assets.meshes import PackedMesh, teapot
from cgpy.runtime.gpu.gl import GPUSceneRenderer
from cgpy.runtime.host.params import compile_programs
from cgpy.runtime.host.scene import load_scene

pytestmark = pytest.mark.gl

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "examples" / "lab5" / "task4_cook_torrance.toml"


def _renderers(ctx: Any, size: tuple[int, int]) -> tuple[GPUSceneRenderer, GPUSceneRenderer]:
    scene = load_scene(SCENE).with_overrides(size=size)
    assert scene.vertex is not None and scene.fragment is not None
    programs = [compile_programs(scene.vertex, scene.fragment)[:2] for _ in range(2)]
    packed = GPUSceneRenderer(scene, *programs[0], ctx=ctx)
    arrays = GPUSceneRenderer(scene, *programs[1], ctx=ctx, mesh=teapot(8))
    return packed, arrays


def test_the_packed_teapot_draws_the_arrays_pixels(
    gl_context: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("CGPY_CACHE_DIR", str(tmp_path))
    packed, arrays = _renderers(gl_context, (160, 120))
    try:
        assert isinstance(packed.mesh, PackedMesh) and not isinstance(arrays.mesh, PackedMesh)
        frame = next(iter(packed.frames()))
        pixels = packed.render_pixels(frame)
        reference = arrays.render(frame)
        assert reference[..., :3].std() > 10  # a picture, not a cleared frame
        assert np.array_equal(pixels.to_array(), reference)
        assert png_bytes(pixels) == png_bytes(reference)
        # the uniforms the packed path wrote are the bytes the other one wrote
        assert packed.runner._written == arrays.runner._written
    finally:
        packed.release()
        arrays.release()


def test_cgpy_run_writes_the_reference_pixels(
    gl_context: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("CGPY_CACHE_DIR", str(tmp_path / "cache"))
    out = tmp_path / "run.png"
    for _ in range(2):  # the first builds and caches the teapot, the second reads the cache
        assert main(["run", str(SCENE), "--backend", "gpu", "--size", "96x64",
                     "-o", str(out)]) == 0  # fmt: skip
        _, arrays = _renderers(gl_context, (96, 64))
        try:
            reference = arrays.render(next(iter(arrays.frames())))
        finally:
            arrays.release()
        with Image.open(io.BytesIO(out.read_bytes())) as im:
            assert np.array_equal(np.asarray(im), reference[::-1, :, :3])
