"""Generate the textures the lab 5 example scenes use: wood, a brick normal map, a detail map.

Deterministic (integer-hash value noise, no random state, no downloads): running it again
gives the same PNGs byte for byte.  Run from anywhere:

    python examples/textures/make_textures.py

Conventions the scenes and tests rely on:
* Image row 0 is the top of the picture, which cgpy maps to t = 1 (OpenGL's convention after
  flipping the image for glTexImage2D).  So +s runs left to right across a row and +t runs
  from the bottom row up.
* ``normalmap.png`` holds tangent-space normals with T = +s, B = +t, N = out of the surface,
  encoded RGB = round(255 * (N + 1) / 2); a flat texel is (128, 128, 255).
* Everything tiles (the noise lattices and the brick pattern wrap at the image size), so the
  detail texture can repeat across the task 6 square.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

SIZE = 256
HERE = Path(__file__).resolve().parent


def _hash(ix: np.ndarray, iy: np.ndarray, seed: int) -> np.ndarray:
    """A value in [0, 1) per integer lattice point (a 32-bit integer mix)."""
    h = (ix.astype(np.uint32) * np.uint32(0x8DA6B343)) ^ (
        iy.astype(np.uint32) * np.uint32(0xD8163841)
    )
    h ^= np.uint32(seed * 0x9E3779B1 & 0xFFFFFFFF)
    h ^= h >> np.uint32(13)
    h *= np.uint32(0x5BD1E995)
    h ^= h >> np.uint32(15)
    return (h >> np.uint32(8)).astype(np.float64) / float(1 << 24)


def value_noise(size: int, period: int, seed: int) -> np.ndarray:
    """Smooth value noise on a size×size grid whose lattice has ``period`` cells and wraps."""
    coords = (np.arange(size) + 0.5) * period / size
    x, y = np.meshgrid(coords, coords)
    x0, y0 = np.floor(x).astype(np.int64), np.floor(y).astype(np.int64)
    fx, fy = x - x0, y - y0
    fx, fy = fx * fx * (3 - 2 * fx), fy * fy * (3 - 2 * fy)

    def corner(dx: int, dy: int) -> np.ndarray:
        return _hash((x0 + dx) % period, (y0 + dy) % period, seed)

    top = corner(0, 0) * (1 - fx) + corner(1, 0) * fx
    bottom = corner(0, 1) * (1 - fx) + corner(1, 1) * fx
    return top * (1 - fy) + bottom * fy


def fractal_noise(size: int, base_period: int, octaves: int, seed: int) -> np.ndarray:
    """Sum of value-noise octaves, each twice the frequency and half the amplitude; in [0, 1]."""
    total = np.zeros((size, size))
    weight = 0.0
    for k in range(octaves):
        amplitude = 0.5**k
        total += amplitude * value_noise(size, base_period * 2**k, seed + 101 * k)
        weight += amplitude
    return total / weight


def to_rgb8(rgb: np.ndarray) -> Image.Image:
    return Image.fromarray(np.clip(np.rint(rgb * 255.0), 0, 255).astype(np.uint8), "RGB")


def wood(size: int = SIZE) -> Image.Image:
    """Growth rings of a log cut across, the centre off the picture, wobbled by noise."""
    u = (np.arange(size) + 0.5) / size
    x, y = np.meshgrid(u, u)
    wobble = fractal_noise(size, 4, 4, seed=1) - 0.5
    r = np.hypot(x + 0.35, y - 0.4) * 9.0 + 0.9 * wobble
    ring = r - np.floor(r)
    # late wood (dark) is a thin band at the end of each year's ring
    profile = np.clip((ring - 0.65) / 0.2, 0.0, 1.0) ** 1.5
    grain = fractal_noise(size, 32, 3, seed=2)
    light = np.array([0.80, 0.58, 0.33])
    dark = np.array([0.45, 0.26, 0.11])
    t = np.clip(profile + 0.25 * (grain - 0.5), 0.0, 1.0)[..., None]
    return to_rgb8(light * (1 - t) + dark * t)


def brick_height(size: int = SIZE) -> np.ndarray:
    """Height field of a running-bond brick wall: bricks at 1, mortar at 0, bevelled edges."""
    brick_w, brick_h, mortar, bevel = 64, 32, 3.0, 5.0
    py, px = np.mgrid[0:size, 0:size].astype(np.float64) + 0.5
    row = np.floor(py / brick_h)
    px_shifted = px + (row % 2) * (brick_w / 2)
    lx = np.mod(px_shifted, brick_w)
    ly = np.mod(py, brick_h)
    edge = np.minimum(np.minimum(lx, brick_w - lx), np.minimum(ly, brick_h - ly))
    h = np.clip((edge - mortar / 2) / bevel, 0.0, 1.0)
    h = h * h * (3 - 2 * h)
    rough = fractal_noise(size, 16, 3, seed=3) - 0.5
    return h + 0.08 * rough * (h > 0)


def normal_map(height: np.ndarray, strength: float = 6.0) -> Image.Image:
    """Tangent-space normals of a height field (wrapping), encoded RGB = (N + 1) / 2.

    s grows with the column, t grows as the row index falls (row 0 is t = 1), so
    dh/dt = -dh/drow.
    """
    dh_ds = (np.roll(height, -1, axis=1) - np.roll(height, 1, axis=1)) / 2.0
    dh_dt = -(np.roll(height, -1, axis=0) - np.roll(height, 1, axis=0)) / 2.0
    n = np.stack([-strength * dh_ds, -strength * dh_dt, np.ones_like(height)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return to_rgb8((n + 1.0) / 2.0)


def detail(size: int = SIZE) -> Image.Image:
    """A tileable, grainy sandstone colour to repeat across a surface."""
    coarse = fractal_noise(size, 8, 5, seed=4)
    speckle = fractal_noise(size, 64, 2, seed=5)
    v = np.clip(0.55 + 0.6 * (coarse - 0.5) + 0.35 * (speckle - 0.5), 0.0, 1.0)[..., None]
    tint = np.array([1.0, 0.86, 0.68])
    return to_rgb8(0.35 + 0.65 * v * tint)


def main() -> None:
    outputs = {
        "wood.png": wood(),
        "normalmap.png": normal_map(brick_height()),
        "detail.png": detail(),
    }
    for name, image in outputs.items():
        path = HERE / name
        tmp = path.with_suffix(".tmp.png")
        image.save(tmp, optimize=True)
        tmp.replace(path)
        print(f"wrote {path} ({image.width}x{image.height})")


if __name__ == "__main__":
    main()
