"""RetroArch chains: frames per second of `cgpy run PRESET.cgp` per backend, and the host's share.

Run: python benchmarks/retroarch.py [--frame 320x240] [--frames 20] [--cpu-frames 2]
     [--gpu-only] [--common-shaders DIR] [PRESET.cgp ...]

Default presets (libretro/common-shaders, exported as files): a CRT preset drawn 4x
(crt/crt-geom.cgp, viewport 1280x960) and an xBR preset (xbr/xbr-lv2.cgp, 4x as well), on a
320x240 frame of pixel art.  For each preset and backend, side by side in one run: the set-up
time (compiling every pass, making the FBOs), the time per frame and frames per second, and, on
the GPU, the host's work per frame (issue 14's target: <= 0.2 ms): the CPU time of the calling
thread for one frame with the calls that make the renderer draw made no-ops (draws, clears,
mipmap builds; and the read-back of the picture), so that what is left is what the runner adds
(the frame's upload, every pass's uniforms, textures and state) and none of a software
renderer's drawing (llvmpipe clears and builds mipmaps on the calling thread).  The NumPy
backend runs fewer frames
(``--cpu-frames``): it is meant to be exact, not fast.  Last, the NumPy backend's time per
frame for bilinear.cgp beside a hand-written NumPy version of the same sampling.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

DEFAULT = ("crt/crt-geom.cgp", "xbr/xbr-lv2.cgp")


def pixel_art(w: int, h: int) -> np.ndarray:
    """A frame of flat colours (bottom row first), as a game console gives one."""
    yy, xx = np.mgrid[0:h, 0:w]
    img = np.zeros((h, w, 4), np.uint8)
    img[...] = (24, 32, 120, 255)
    img[(xx // 16 + yy // 16) % 5 == 0] = (250, 200, 0, 255)
    img[(xx - w * 0.7) ** 2 + (yy - h * 0.4) ** 2 < (h * 0.2) ** 2] = (0, 220, 90, 255)
    img[np.abs(xx - yy) < 2] = (255, 255, 255, 255)
    return img


def measure(chain: object, frame: np.ndarray, viewport: tuple[int, int], backend: str,
            frames: int) -> dict[str, float]:  # fmt: skip
    from cgpy.runtime.chain.runner import ChainRunner

    size = (frame.shape[1], frame.shape[0])
    t0 = time.perf_counter()
    runner = ChainRunner(chain, size, viewport, backend=backend)  # type: ignore[arg-type]
    setup = time.perf_counter() - t0
    try:
        runner.render_frame(frame, 0)  # warm-up: the first draw compiles the GL programs
        totals = []
        for k in range(frames):
            t = time.perf_counter()
            runner.render_frame(frame, k + 1)  # the picture read back: the GPU's work done
            totals.append(time.perf_counter() - t)
    finally:
        runner.release()
    per = statistics.median(totals)
    return {"setup": setup, "frame": per, "fps": 1.0 / per}


class _NoDraw:
    """A vertex array whose draws are no-ops (``host_ms``)."""

    def __init__(self, vao: object) -> None:
        self.vao = vao

    def render(self, *args: object, **kw: object) -> None:
        pass

    def release(self) -> None:
        self.vao.release()  # type: ignore[attr-defined]


def host_ms(chain: object, frame: np.ndarray, viewport: tuple[int, int],
            frames: int) -> float:  # fmt: skip
    """The calling thread's CPU milliseconds per frame of the GPU chain runner with its draws,
    clears, mipmap builds and read-back made no-ops: the median over ``frames`` after a real
    frame."""
    import moderngl

    from cgpy.runtime.chain.runner import ChainRunner

    size = (frame.shape[1], frame.shape[0])
    runner = ChainRunner(chain, size, viewport, backend="gpu")  # type: ignore[arg-type]
    clear, mipmaps = moderngl.Framebuffer.clear, moderngl.Texture.build_mipmaps
    try:
        runner.render_frame(frame, 0)  # a real frame first: the GL programs are compiled
        runner.surfaces.ctx.finish()
        for p in runner.passes:
            p.runner._vao = _NoDraw(p.runner._vao)
        runner.surfaces.screen = lambda r: np.zeros((1, 1, 4), np.uint8)
        moderngl.Framebuffer.clear = lambda *a, **k: None  # type: ignore[method-assign]
        moderngl.Texture.build_mipmaps = lambda *a, **k: None  # type: ignore[method-assign]
        times = []
        for k in range(frames):
            t = time.thread_time()
            runner.render_frame(frame, k + 1)
            times.append(time.thread_time() - t)
        runner.surfaces.ctx.finish()
    finally:
        moderngl.Framebuffer.clear = clear  # type: ignore[method-assign]
        moderngl.Texture.build_mipmaps = mipmaps  # type: ignore[method-assign]
        runner.release()
    return statistics.median(times) * 1e3


def hand_bilinear(frame: np.ndarray, texture: tuple[int, int],
                  viewport: tuple[int, int]) -> np.ndarray:  # fmt: skip
    """bilinear.cgp written by hand in NumPy: the frame in the corner of its texture, sampled
    bilinearly (clamp_to_border) at each viewport pixel's centre, float32."""
    h, w = frame.shape[:2]
    tw, th = texture
    W, H = viewport
    tex = np.zeros((th + 2, tw + 2, 4), np.float32)  # a border of zeros all round
    tex[1 : h + 1, 1 : w + 1] = frame[::-1] / np.float32(255)
    s = (np.arange(W, dtype=np.float32) + 0.5) / W * (w / tw)
    t = (np.arange(H, dtype=np.float32) + 0.5) / H * (h / th)
    u, v = s * tw - 0.5, t * th - 0.5
    i0, j0 = np.floor(u).astype(np.int64), np.floor(v).astype(np.int64)
    fu, fv = (u - i0)[None, :, None], (v - j0)[:, None, None]
    i0, j0 = np.clip(i0 + 1, 0, tw + 1), np.clip(j0 + 1, 0, th + 1)
    i1, j1 = np.clip(i0 + 1, 0, tw + 1), np.clip(j0 + 1, 0, th + 1)
    row0 = tex[j0][:, i0] * (1 - fu) + tex[j0][:, i1] * fu
    row1 = tex[j1][:, i0] * (1 - fu) + tex[j1][:, i1] * fu
    out: np.ndarray = row0 * (1 - fv) + row1 * fv
    return out


def hand_written(frame: np.ndarray, viewport: tuple[int, int], root: Path, frames: int) -> None:
    """The NumPy backend's time per frame for bilinear.cgp, beside the hand-written NumPy."""
    from cgpy.core.diagnostics import DiagnosticBag
    from cgpy.formats.retroarch.preset import load_preset
    from cgpy.runtime.chain.plan import default_texture_size

    chain = load_preset(root / "bilinear.cgp", DiagnosticBag())
    backend = measure(chain, frame, viewport, "numpy", frames)
    texture = default_texture_size(frame.shape[1], frame.shape[0])
    times = []
    for _ in range(max(3, frames)):
        t = time.perf_counter()
        hand_bilinear(frame, texture, viewport)
        times.append(time.perf_counter() - t)
    hand = statistics.median(times)
    print(f"bilinear.cgp at {viewport[0]}x{viewport[1]}: NumPy backend "
          f"{backend['frame'] * 1e3:.1f} ms/frame, hand-written NumPy {hand * 1e3:.1f} ms/frame "
          f"(ratio {backend['frame'] / hand:.1f})")  # fmt: skip


def main() -> int:
    from cgpy.core.diagnostics import DiagnosticBag
    from cgpy.formats.retroarch.preset import load_preset
    from cgpy.runtime.backend import renderer_name
    from cgpy.runtime.gpu.gl import create_context

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("presets", nargs="*", default=list(DEFAULT))
    ap.add_argument("--frame", default="320x240")
    ap.add_argument("--scale", type=int, default=4)
    ap.add_argument("--frames", type=int, default=20)
    ap.add_argument("--cpu-frames", type=int, default=2)
    ap.add_argument("--common-shaders", default=str(Path.home() / ".cache/cgpy/common-shaders"))
    ap.add_argument("--gpu-only", action="store_true", help="leave out the NumPy backend")
    args = ap.parse_args()
    w, h = (int(v) for v in args.frame.split("x"))
    frame = pixel_art(w, h)
    viewport = (w * args.scale, h * args.scale)
    print(f"OpenGL: {renderer_name(create_context())}; frame {w}x{h}, viewport "
          f"{viewport[0]}x{viewport[1]}")  # fmt: skip
    print(f"{'preset':28} {'backend':7} {'passes':>6} {'set-up s':>9} {'ms/frame':>9} "
          f"{'fps':>8} {'host ms/frame':>14}")  # fmt: skip
    for name in args.presets:
        path = Path(name) if Path(name).is_file() else Path(args.common_shaders) / name
        chain = load_preset(path, DiagnosticBag())
        backends = [("gpu", args.frames)] + ([] if args.gpu_only else [("numpy", args.cpu_frames)])
        for backend, n in backends:
            r = measure(chain, frame, viewport, backend, n)
            host = f"{host_ms(chain, frame, viewport, max(n, 50)):14.3f}" if backend == "gpu" \
                else f"{'-':>14}"
            print(f"{name:28} {backend:7} {len(chain.passes):6d} {r['setup']:9.2f} "
                  f"{r['frame'] * 1e3:9.1f} {r['fps']:8.2f} {host}", flush=True)  # fmt: skip
    if not args.gpu_only:
        hand_written(frame, viewport, Path(args.common_shaders), args.cpu_frames)
    return 0


if __name__ == "__main__":
    sys.exit(main())
