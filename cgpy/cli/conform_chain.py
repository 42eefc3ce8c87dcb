"""``cgpy conform PRESET.cgp --input F.png [--oracle cg-runtime]``: a RetroArch chain drawn by
cgpy's chain runner and compared.

Without ``--oracle`` the GPU backend is compared with the NumPy backend; with ``--oracle
cg-runtime`` both backends are compared with NVIDIA's Cg runtime driven as RetroArch drives it
(``cgpy.oracle.cg_chain``).  A bare ``SHADER.cg`` with ``--input`` is one pass, as RetroArch
loads it.  The options are ``cgpy run``'s for presets (``cgpy.cli.retroarch``: ``--input``,
``--output-size`` or ``--scale``, ``--texture-size``, ``--frame-count``, ``--frames``,
``--param``, ``--smooth``, ``--arithmetic``); the pictures compared are the last frame's.
This module is the glue between the preset reader (``cgpy.formats.retroarch``), the runner
(``cgpy.runtime.chain``) and the oracle, which do not import each other.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from cgpy.core.diagnostics import CgError


def run_cgpy_chain(
    chain: Any,
    frames: Sequence[np.ndarray],
    backend: str,
    texture_size: tuple[int, int] | None,
    viewport: tuple[int, int],
    *,
    frame_count: int = 0,
    parameters: dict[str, float] | None = None,
    smooth: bool = False,
    precision: str = "float32",
    arithmetic: str = "arbfp1",
) -> list[np.ndarray]:
    """cgpy's chain runner on ``backend`` ("gpu" or "numpy"): one picture per frame, (h, w, 4)
    uint8, top row first, like the frames."""
    from cgpy.runtime.chain.runner import ChainRunner

    h, w = frames[0].shape[:2]
    runner = ChainRunner(chain, (w, h), viewport, backend=backend, texture_size=texture_size,
                         parameters=parameters, video_smooth=smooth,
                         precision=precision, arithmetic=arithmetic)  # fmt: skip
    try:
        bottom_up = [np.ascontiguousarray(f[::-1]) for f in frames]
        return [np.ascontiguousarray(np.asarray(im)[::-1]) for im in
                runner.render(bottom_up, frame_count)]  # fmt: skip
    finally:
        runner.release()


def _viewport(args: argparse.Namespace, chain: Any, frame: np.ndarray) -> tuple[int, int]:
    """--output-size, --scale N, else the size the chain's scales give the frame (as ``cgpy
    run``)."""
    from cgpy.runtime.chain.plan import natural_viewport

    h, w = frame.shape[:2]
    if getattr(args, "output_size", None):
        w, h = args.output_size
        return int(w), int(h)
    if getattr(args, "scale", None):
        return max(1, round(w * args.scale)), max(1, round(h * args.scale))
    return natural_viewport(chain, (w, h))


def _texture_size(args: argparse.Namespace, frame: np.ndarray) -> tuple[int, int]:
    """--texture-size, else what RetroArch's GL driver allocates: 256 x next_pow2(max side)
    / 256 (video_driver.c's input_scale), square; worked out here, apart from the runner's
    own default, so that the judge does not inherit it."""
    from cgpy.oracle.cg_chain import next_pow2

    if getattr(args, "texture_size", None):
        w, h = args.texture_size
        return int(w), int(h)
    side = 256 * max(1, next_pow2(max(frame.shape[:2])) // 256)
    return side, side


def run(args: argparse.Namespace) -> int:
    from cgpy.cli.options import render_error

    if args.oracle not in (None, "cg-runtime"):
        print(f"cgpy conform: error: --oracle {args.oracle}: a RetroArch chain is judged by "
              "cg-runtime (NVIDIA's Cg runtime as RetroArch drives it)",
              file=sys.stderr)  # fmt: skip
        return 2
    if not getattr(args, "input", None):
        print("cgpy conform: error: a preset needs --input FRAME.png (the frame it draws)",
              file=sys.stderr)  # fmt: skip
        return 2
    try:
        return _conform(args)
    except CgError as e:
        print(render_error(e), file=sys.stderr)
        return 1


def _conform(args: argparse.Namespace) -> int:
    from cgpy.formats.retroarch.preset import load_preset
    from cgpy.runtime.assets.images import write_png
    from cgpy.runtime.chain.frames import read_frames
    from cgpy.runtime.chain.spec import ChainSpec
    from cgpy.tools.compare import compare, diff_image

    source = str(args.inputs[0])
    chain = ChainSpec.single(source) if source.lower().endswith(".cg") else load_preset(source)
    frames = [np.ascontiguousarray(f[::-1]) for f in read_frames(args.input)]  # top row first
    count = getattr(args, "frames", None) or len(frames)
    frames = [frames[k % len(frames)] for k in range(count)]
    viewport, texture = _viewport(args, chain, frames[0]), _texture_size(args, frames[0])
    given = dict(getattr(args, "param", []) or [])
    smooth = bool(getattr(args, "smooth", False))
    out_dir = Path(args.output or ".")
    out_dir.mkdir(parents=True, exist_ok=True)
    stem = Path(source).stem
    pictures: dict[str, np.ndarray] = {}
    for backend in ("gpu", "numpy"):
        pictures[backend] = run_cgpy_chain(chain, frames, backend, texture, viewport,
                                           frame_count=args.frame_count, parameters=given,
                                           smooth=smooth,
                                           precision=args.precision or "float32",
                                           arithmetic=getattr(args, "arithmetic", "arbfp1"),
                                           )[-1]  # fmt: skip
    pairs = [("gpu", "numpy")]
    if args.oracle:
        from cgpy.oracle.cg_chain import CgChainOracle, resolve_parameters

        values = {**resolve_parameters(chain), **given}
        oracle = CgChainOracle(chain, parameters=values, smooth=smooth)
        pictures[args.oracle] = oracle.render(frames, texture_size=texture, output_size=viewport,
                                              frame_count=args.frame_count).frames[-1]  # fmt: skip
        pairs = [("gpu", args.oracle), ("numpy", args.oracle)]
    print(f"conform {source} ({len(chain.passes)} pass{'es' if len(chain.passes) != 1 else ''}"
          f", frame {frames[0].shape[1]}x{frames[0].shape[0]} in a {texture[0]}x{texture[1]} "
          f"texture, viewport {viewport[0]}x{viewport[1]}, {len(frames)} "
          f"frame{'s' if len(frames) != 1 else ''})")  # fmt: skip
    failed = []
    for a, b in pairs:
        m = compare(pictures[a], pictures[b])
        ok = m.passes(1.0, 1 - args.max_over / 100, levels=args.tolerance,
                      max_delta=args.max_delta)  # fmt: skip
        psnr = "inf" if m.psnr == float("inf") else f"{m.psnr:.1f}"
        print(f"  {a} vs {b}: max |Δ| {m.max_delta}; {100 * m.share_over(args.tolerance):.3f}% "
              f"of {m.pixels} pixels over {args.tolerance}; PSNR {psnr} dB; "
              f"{'ok' if ok else 'OVER TOLERANCE'}")  # fmt: skip
        files = [out_dir / f"{stem}.{a}.png", out_dir / f"{stem}.{b}.png",
                 out_dir / f"{stem}.{a}-{b}.diff.png"]  # fmt: skip
        write_png(files[0], pictures[a][::-1])
        write_png(files[1], pictures[b][::-1])
        write_png(files[2], diff_image(pictures[a], pictures[b])[::-1])
        print("  wrote " + ", ".join(str(f) for f in files))
        if not ok:
            failed.append(f"{a} vs {b}")
    limits = f">= {100 - args.max_over:g}% within {args.tolerance} levels"
    if failed:
        print(f"OVER TOLERANCE ({', '.join(failed)}): {limits}")
        return 1
    print(f"within tolerance: {limits}")
    return 0
