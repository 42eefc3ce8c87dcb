"""Texture files of every sampler kind, made for tests: a cube map (six faces in a folder and
the same as crosses), ramps for 1D samplers, a 3D volume as a .npy and as slices, a RECT image.
Each is deterministic (seeded), with distinct faces and texel-level detail so that a wrong
face, flip or filter shows."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

from cgpy.runtime.assets.textures import CUBE_FACES

CROSS_CELLS = [(2, 1), (0, 1), (1, 0), (1, 2), (1, 1), (3, 1)]  # (column, row), GL face order


def cube_faces(n: int = 16, seed: int = 3) -> np.ndarray:
    """(6, n, n, 3) uint8 faces, top row first: a per-face hue, gradients and a noisy corner."""
    rng = np.random.default_rng(seed)
    faces = np.zeros((6, n, n, 3), np.uint8)
    ramp = (np.arange(n) * (200 // n)).astype(np.uint8)
    for k in range(6):
        faces[k, ..., k % 3] = 60 + 30 * k
        faces[k, ..., (k + 1) % 3] = ramp[None, :]
        faces[k, ..., (k + 2) % 3] = ramp[:, None]
        faces[k, : n // 2, : n // 2] = rng.integers(0, 256, (n // 2, n // 2, 3))
    return faces


def write_cube(folder: Path, faces: np.ndarray) -> dict[str, Path]:
    """The faces as ``folder/faces/posx.png...``, ``hcross.png`` (4:3) and ``vcross.png`` (3:4)."""
    n = faces.shape[1]
    (folder / "faces").mkdir(parents=True, exist_ok=True)
    for name, face in zip(CUBE_FACES, faces, strict=False):
        Image.fromarray(face).save(folder / "faces" / f"{name}.png")
    h = np.zeros((3 * n, 4 * n, 3), np.uint8)
    for (c, r), face in zip(CROSS_CELLS, faces, strict=False):
        h[r * n : (r + 1) * n, c * n : (c + 1) * n] = face
    Image.fromarray(h).save(folder / "hcross.png")
    v = np.zeros((4 * n, 3 * n, 3), np.uint8)
    for (c, r), face in zip(CROSS_CELLS[:5], faces[:5], strict=False):
        v[r * n : (r + 1) * n, c * n : (c + 1) * n] = face
    v[3 * n :, n : 2 * n] = faces[5][::-1, ::-1]
    Image.fromarray(v).save(folder / "vcross.png")
    return {
        "faces": folder / "faces",
        "hcross": folder / "hcross.png",
        "vcross": folder / "vcross.png",
    }


def write_ramp(path: Path, steps: list[tuple[float, int]], width: int = 256) -> Path:
    """A 1-pixel-high grey ramp: value v from x ≥ edge (steps sorted by edge)."""
    x = (np.arange(width) + 0.5) / width
    row = np.zeros(width, np.uint8)
    for edge, value in steps:
        row[x >= edge] = value
    Image.fromarray(row[None, :], "L").save(path)
    return path


def write_volume(folder: Path, shape: tuple[int, int, int] = (4, 8, 16), seed: int = 5) -> dict:
    """A random RGB volume (depth, height, width) as ``volume.npy`` and as ``slices/NN.png``."""
    vol = np.random.default_rng(seed).integers(0, 256, (*shape, 3)).astype(np.uint8)
    folder.mkdir(parents=True, exist_ok=True)
    np.save(folder / "volume.npy", vol)
    (folder / "slices").mkdir(exist_ok=True)
    for k, s in enumerate(vol):
        Image.fromarray(s).save(folder / "slices" / f"{k:02d}.png")
    return {"npy": folder / "volume.npy", "slices": folder / "slices", "array": vol}


def write_image(path: Path, size: tuple[int, int], seed: int = 7) -> Path:
    w, h = size
    Image.fromarray(np.random.default_rng(seed).integers(0, 256, (h, w, 3)).astype(np.uint8)).save(
        path
    )
    return path


def make_all(folder: Path) -> dict[str, Path]:
    """Every test texture under ``folder``, by name."""
    cube = write_cube(folder / "cube", cube_faces())
    vol = write_volume(folder / "volume")
    return {
        "cube": cube["faces"],
        "hcross": cube["hcross"],
        "vcross": cube["vcross"],
        "ramp": write_ramp(folder / "ramp.png", [(0.0, 40), (0.3, 120), (0.6, 255)], 32),
        "diffuse_ramp": write_ramp(folder / "diffuse.png", [(0.0, 80), (0.5, 160), (0.8, 255)]),
        "specular_ramp": write_ramp(folder / "specular.png", [(0.0, 0), (0.5, 255)]),
        "edge_ramp": write_ramp(folder / "edge.png", [(0.0, 0), (0.2, 255)]),
        "volume": vol["npy"],
        "slices": vol["slices"],
        "rect": write_image(folder / "rect.png", (37, 23)),
    }


def write_function_ramp(path: Path, func, size: int = 256) -> Path:
    """A 1-pixel-high grey ramp of ``func`` over [0, 1], as the Cg Tutorial's ``loadRamp``
    evaluates it (x = i / (size − 1)), rounded to 8 bits."""
    x = np.arange(size) / (size - 1)
    row = np.rint(np.clip([func(v) for v in x], 0.0, 1.0) * 255).astype(np.uint8)
    Image.fromarray(row[None, :], "L").save(path)
    return path


def normalisation_faces(n: int = 32) -> np.ndarray:
    """(6, n, n, 3) uint8: each texel the unit vector towards its centre, as colour
    (v · 0.5 + 0.5), by GL's face table (sc, tc, ma), faces top row first (row j at t)."""
    c = (np.arange(n) + 0.5) / n * 2.0 - 1.0
    tc, sc = np.meshgrid(c, c, indexing="ij")  # row j is t, column i is s
    one = np.ones_like(sc)
    dirs = [
        (one, -tc, -sc),
        (-one, -tc, sc),
        (sc, one, tc),
        (sc, -one, -tc),
        (sc, -tc, one),
        (-sc, -tc, -one),
    ]
    faces = np.zeros((6, n, n, 3), np.uint8)
    for k, (x, y, z) in enumerate(dirs):
        v = np.stack([x, y, z], -1)
        v /= np.linalg.norm(v, axis=-1, keepdims=True)
        faces[k] = np.rint((v * 0.5 + 0.5) * 255)
    return faces


def tutorial_textures(folder: Path) -> dict[str, Path]:
    """What the Cg Tutorial's cube-map, bump-map and toon programs bind, made here: an
    environment cube map (a folder of faces, 32×32), a normalisation cube map and the three
    ramps of 26_toon_shading.c."""
    cube = write_cube(folder / "environment", cube_faces(32, seed=11))
    normalise = write_cube(folder / "normalise", normalisation_faces())
    return {
        "@environment": cube["faces"],
        "@normalizeCube": normalise["faces"],
        "@diffuseRamp": write_function_ramp(
            folder / "diffuse.png", lambda x: x * x * (3 - 2 * x) if x > 0.5 else 0.5
        ),
        "@specularRamp": write_function_ramp(
            folder / "specular.png", lambda x: x if x > 0.2 else 0.0
        ),
        "@edgeRamp": write_function_ramp(folder / "edge.png", lambda x: 1.0 if x < 0.2 else 0.85),
    }
