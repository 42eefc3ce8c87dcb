"""``cgpy run PRESET.cgp --input FRAME`` (and ``cgpy run SHADER.cg --input FRAME``, a bare
shader being a one-pass chain): a RetroArch shader chain drawn as RetroArch draws it.

    cgpy run PRESET.cgp --input FRAME.png|DIR|ANIM.gif [-o OUT.png|OUT.gif|frame%03d.png]
        [--output-size WxH | --scale N] [--texture-size WxH] [--frame-count N] [--frames N]
        [--param NAME=V ...] [--smooth] [--rotation N] [--aspect W:H]
        [--backend gpu|numpy]

A .png output holds the last frame; a .gif or a numbered pattern every frame.  Nothing is
written unless every frame was drawn.  Exit status: 0 done, 1 a bad preset, shader or input,
2 usage.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from cgpy.core.diagnostics import CgError, DiagnosticBag, error

#: the longest side of a viewport, a texture or an FBO (a GL driver's usual maximum)
MAX_SIDE = 16384


def add_chain_options(p: argparse.ArgumentParser, rotation: bool = False) -> None:
    """The options of a RetroArch chain (``cgpy run PRESET.cgp``; ``rotation``: and
    ``--rotation``, which only ``cgpy run`` draws)."""
    from cgpy.cli.options import size_type

    g = p.add_argument_group("RetroArch presets (.cgp) and shaders (.cg with --input)")
    g.add_argument("--input", metavar="FRAME",
                   help="the frame(s) a preset runs on: an image, a folder of images (name "
                   "order) or an animated GIF")  # fmt: skip
    size = g.add_mutually_exclusive_group()
    size.add_argument("--output-size", type=size_type(1, MAX_SIDE), metavar="WxH",
                      help="the viewport (default: the size the chain's scales give the frame)")
    size.add_argument("--scale", type=_positive_float, metavar="N",
                      help="the viewport as N times the frame")
    g.add_argument("--texture-size", type=size_type(1, MAX_SIDE), metavar="WxH",
                   help="the texture the frame is uploaded into (default: RetroArch's GL "
                   "driver's, 256 x 2^k square)")  # fmt: skip
    g.add_argument("--frame-count", type=_count, default=0, metavar="N",
                   help="IN.frame_count of the first frame (0)")
    g.add_argument("--param", action="append", type=_param, default=[], metavar="NAME=V",
                   help="set a #pragma parameter (over the preset's value)")
    g.add_argument("--smooth", action="store_true",
                   help="RetroArch's video_smooth: passes without filter_linearN filter linearly")
    g.add_argument("--arithmetic", choices=("arbfp1", "gp5", "glsl"), default="arbfp1",
                   help="whose division and square root the passes compute: arbfp1 (default: "
                   "the ARB profiles NVIDIA's Cg runtime picks on Mesa, x * (1/y)), gp5 (NVIDIA "
                   "GPUs' profiles: the same, a scalar by a scalar divided) or glsl (x / y)")
    if rotation:
        g.add_argument("--rotation", type=int, choices=range(4), default=0, metavar="N",
                       help="RetroArch's rotation: the picture turned N quarter turns "
                       "counter-clockwise in the last pass (default viewport turned too)")
        g.add_argument("--aspect", type=_aspect, metavar="W:H",
                       help="keep this aspect ratio (RetroArch's video_force_aspect): the last "
                       "pass draws into the output letterboxed to it, black around")


def _aspect(text: str) -> float:
    """``4:3``, ``16:9`` or a number (1.333)."""
    try:
        if ":" in text:
            a, b = text.split(":", 1)
            value = float(a) / float(b)
        else:
            value = float(text)
    except (ValueError, ZeroDivisionError):
        raise argparse.ArgumentTypeError(f"expected W:H or a number, got '{text}'") from None
    if not 0.01 <= value <= 100:
        raise argparse.ArgumentTypeError(f"--aspect {text}: expected a ratio in [0.01, 100]")
    return value


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got '{text}'") from None
    if not 0 < value <= 64:
        raise argparse.ArgumentTypeError(f"--scale {text}: expected a number in (0, 64]")
    return value


def _count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got '{text}'") from None
    if value < 0:
        raise argparse.ArgumentTypeError("expected 0 or more")
    return value


def _param(text: str) -> tuple[str, float]:
    name, eq, value = text.partition("=")
    if not eq or not name.strip():
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got '{text}'")
    try:
        return name.strip(), float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--param {name}: '{value}' is not a number") from None


def is_chain(args: argparse.Namespace) -> bool:
    """Whether ``cgpy run``'s inputs are a RetroArch chain: a .cgp, or one .cg with --input."""
    inputs = [str(i) for i in args.inputs]
    if len(inputs) != 1:
        return False
    suffix = Path(inputs[0]).suffix.lower()
    return suffix == ".cgp" or (suffix == ".cg" and getattr(args, "input", None) is not None)


def _viewport(args: argparse.Namespace, chain: Any, frame: tuple[int, int]) -> tuple[int, int]:
    from cgpy.runtime.chain.plan import natural_viewport

    if args.output_size is not None:
        return tuple(args.output_size)
    if args.scale is not None:
        w, h = max(1, round(frame[0] * args.scale)), max(1, round(frame[1] * args.scale))
    else:
        w, h = natural_viewport(chain, frame)
    # a quarter turn shows the picture on its side: the window RetroArch sizes for it is too
    return (h, w) if getattr(args, "rotation", 0) % 2 else (w, h)


def _check_sizes(plans: list[Any], frame: tuple[int, int], viewport: tuple[int, int]) -> None:
    tex = plans[0].input_texture
    if tex[0] < frame[0] or tex[1] < frame[1]:
        raise error("E3614", f"--texture-size {tex[0]}x{tex[1]} is smaller than the frame "
                    f"({frame[0]}x{frame[1]})")
    if max(viewport) > MAX_SIDE:
        raise error("E3614", f"the viewport {viewport[0]}x{viewport[1]} is over {MAX_SIDE} "
                    "pixels a side")
    for plan in plans:
        if plan.fbo_size is not None and max(plan.fbo_size) > MAX_SIDE:
            w, h = plan.fbo_size
            raise error("E3614", f"pass {plan.number - 1} needs a {w}x{h} framebuffer, over "
                        f"{MAX_SIDE} pixels a side", plan.spec.span("scale_type")
                        if plan.spec is not None else None)  # fmt: skip


def in_window(image: Any, window: tuple[int, int], box: tuple[int, int, int, int]) -> Any:
    """The viewport's picture (bottom row first) in the window at ``box`` (x, y from the
    bottom, w, h), the rest the driver's clear colour: black."""
    import numpy as np

    x, y, w, h = box
    if (x, y, w, h) == (0, 0, *window):
        return image
    out = np.zeros((window[1], window[0], 4), np.uint8)
    out[..., 3] = 255
    out[y:y + h, x:x + w] = image
    return out


def load_chain(path: str, bag: DiagnosticBag, sources: Any) -> Any:
    """The chain ``path`` names: a .cgp preset, or a bare shader as one pass (as RetroArch
    loads one); the preset's warnings printed, its errors raised (CgError)."""
    from cgpy.formats.retroarch.preset import load_preset
    from cgpy.runtime.chain.spec import ChainSpec

    if path.lower().endswith(".cgp"):
        chain = load_preset(path, bag, sources)
    else:
        if not Path(path).is_file():
            raise error("E3001", f"no such file: {path}")
        chain = ChainSpec.single(path)
    if bag.items:
        print(CgError(bag.items, sources).render(), file=sys.stderr)
    return chain


def run_chain(args: argparse.Namespace) -> int:
    from cgpy.cli.options import flag_words, render_error, render_options
    from cgpy.core.source import SourceRegistry
    from cgpy.runtime.backend import choose
    from cgpy.runtime.chain.frames import read_frames
    from cgpy.runtime.chain.plan import letterbox, plan_chain
    from cgpy.runtime.chain.runner import ChainRunner
    from cgpy.runtime.host.animation import output_kind, write_frames

    path = str(args.inputs[0])
    problem = render_options(args).conflict()
    if problem:
        print(f"cgpy run: error: {flag_words(problem)}", file=sys.stderr)
        return 2
    if args.input is None:
        print(f"cgpy run: error: {path} is a RetroArch preset: give the frame with --input "
              "FRAME.png (or a folder, or a GIF)", file=sys.stderr)
        return 2
    bag = DiagnosticBag()
    sources = SourceRegistry()
    runner = None
    try:
        chain = load_chain(path, bag, sources)
        frames = read_frames(args.input)
        count = args.frames or len(frames)
        frame = (frames[0].shape[1], frames[0].shape[0])
        output = args.output or f"{Path(path).stem}.{'gif' if count > 1 else 'png'}"
        kind = output_kind(output, 1 if output.lower().endswith(".png") else count)
        window = _viewport(args, chain, frame)
        box = (0, 0, *window)
        if getattr(args, "aspect", None):
            box = letterbox(window, args.aspect)
        viewport = box[2], box[3]
        texture = tuple(args.texture_size) if args.texture_size else None
        _check_sizes(plan_chain(chain, frame, viewport, texture), frame, viewport)
        choice = choose(args.backend, precision=args.precision)
        params = dict(args.param)
        for name, values in args.uniform:
            if len(values) != 1:
                raise error("E3613", f"--uniform {name}: a chain's parameters take one value")
            params[name] = float(values[0])
        runner = ChainRunner(
            chain, frame, viewport, backend=choice.name, texture_size=texture,
            parameters=params, video_smooth=args.smooth, include_dirs=args.include_dirs,
            precision=args.precision or "float32",
            gpu_model=model if (model := getattr(args, "gpu_model", "auto")) != "auto"
            else "llvmpipe", rotation=getattr(args, "rotation", 0),
            arithmetic=getattr(args, "arithmetic", "arbfp1"),
        )  # fmt: skip
        for w in runner.warnings:
            if w.code.startswith(("W36", "W38")):
                print(CgError([w], sources).render(), file=sys.stderr)
        sequence = [frames[k % len(frames)] for k in range(count)]
        images = [in_window(im, window, box) for im in runner.render(sequence, args.frame_count)]
        written = write_frames(output, images[-1:] if kind == "png" else images, args.fps or 25.0)
    except CgError as e:
        print(render_error(e if e.sources is not None else CgError(e.diagnostics, sources)),
              file=sys.stderr)  # fmt: skip
        return 1
    finally:
        if runner is not None:
            runner.release()
    what = written[0] if len(written) == 1 else f"{written[0]} ... {written[-1]}"
    passes = len(chain.passes)
    print(f"wrote {what} ({window[0]}x{window[1]}, {passes} pass{'es' if passes > 1 else ''}"
          f", {count} frame{'s' if count != 1 else ''}, {choice.name})")
    return 0
