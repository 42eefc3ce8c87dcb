"""Time the NumPy pipeline (cgpy.runtime.cpu.pipeline) on lit sphere frames and the lab's teapot.

Run: ``python benchmarks/cpu_raster.py [--repeat N]``.  Each frame is a perspective view with
per-pixel Lambert shading of interpolated normals (normalise, dot, clamp), written as NumPy
stages; the time covers the whole frame: vertex stage, clipping, rasterization, depth race,
quads, interpolation, shading and colour conversion.  The best of N runs is printed.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from functools import partial

import numpy as np

from cgpy.runtime.cpu import pipeline as cpu

F32 = np.float32


def sphere(nu: int, nv: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, nu + 1), np.linspace(0, np.pi, nv + 1))
    p = np.stack([np.sin(v) * np.cos(u), np.cos(v), np.sin(v) * np.sin(u)], -1).reshape(-1, 3)
    a = (np.arange(nv)[:, None] * (nu + 1) + np.arange(nu)[None, :]).ravel()
    idx = np.concatenate(
        [np.stack([a, a + nu + 1, a + 1], 1), np.stack([a + 1, a + nu + 1, a + nu + 2], 1)]
    )
    return p.astype(F32), p.astype(F32), idx


def teapot() -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    try:
        from cgpy.runtime.assets import meshes
    except ImportError:
        return None
    m = meshes.teapot()
    if m.normals is None:
        return None
    return m.positions, m.normals, m.indices.astype(np.int64)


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


def lambert_stages(distance: float) -> tuple[cpu.VertexStage, cpu.FragmentStage]:
    c, s = np.cos(np.radians(30)), np.sin(np.radians(30))
    mv = np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, -distance], [0, 0, 0, 1]])
    mvp = (perspective(45, 1, 1, 100) @ mv).astype(F32)
    nrm = mv[:3, :3].astype(F32)
    light = (np.array([1, 1, 1]) / np.sqrt(3)).astype(F32)

    def vertex(a: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return {"POSITION": a["ATTR0"] @ mvp.T, "TEXCOORD0": a["ATTR2"][:, :3] @ nrm.T}

    def fragment(b: cpu.FragmentBatch) -> dict[str, np.ndarray]:
        n = b["TEXCOORD0"][:, :3]
        n = n / np.sqrt((n * n).sum(axis=1, keepdims=True))
        d = np.clip(n @ light, 0, 1)
        return {"COLOR0": np.stack([d, d, d, np.ones_like(d)], axis=1)}

    return vertex, fragment


def best_of(repeat: int, frame: Callable[[], np.ndarray]) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        frame()
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    scenes = [("sphere 64x32", sphere(64, 32), 3.0)]
    pot = teapot()
    if pot is not None:
        scenes.append(("teapot", pot, 4.0))
    for name, (pos, nrm, idx), distance in scenes:
        vertex, fragment = lambert_stages(distance)
        attrs = {"ATTR0": pos, "ATTR2": nrm}
        for size in (512, 2048):
            frame = partial(
                cpu.render, attrs, idx, vertex, fragment, size, size, clear_color=(0, 0, 0.3)
            )
            t = best_of(args.repeat, frame)
            lit = int((frame()[..., 2] != 76).sum())
            print(
                f"{name:14s} {len(idx):6d} triangles  {size:4d}²  {t * 1000:8.1f} ms"
                f"  ({lit} pixels shaded)"
            )


if __name__ == "__main__":
    main()
