"""``cgpy conform``: draw a scene with both backends and measure how far apart the pictures are.

    cgpy conform SCENE.toml [run options] [-o DIR] [--tolerance N] [--max-over PCT]
    cgpy conform VERTEX.cg FRAGMENT.cg [run options] [-o DIR] ...
    cgpy conform EFFECT.cgfx [--technique NAME] [run options] [-o DIR] ...

The GPU backend (GLSL on OpenGL) and the NumPy backend (the CPU pipeline) draw every frame
from the same inputs; the report gives the coverage mismatches, the per-channel |Δ| histogram
in 8-bit levels, the largest |Δ|, the share of pixels off by more than the tolerance, the PSNR
and the largest depth difference.  ``DIR`` receives ``NAME.gpu.png``, ``NAME.numpy.png`` and
``NAME.diff.png`` (``cgpy.tools.compare.diff_image``: black equal, red to white for 1 to 16+ levels,
cyan where only one backend drew).  ``cgpy run``'s options all apply (``--precision`` and
``--check`` to the NumPy side).  Exit status: 0 within tolerance, 1 over it or on a compile or
runtime error, 2 usage.

``--oracle cg-runtime|cgc-glsl`` compares the GPU backend with NVIDIA's Cg Toolkit instead of
the NumPy backend (``cgpy.oracle``): the real Cg runtime (arbvp1/arbfp1 under Xvfb) or cgc's
own GLSL translation; the files are then ``NAME.gpu.png``, ``NAME.<oracle>.png`` and
``NAME.diff.png``, and the tolerance defaults to issue 5's: 2 levels, 99% of the pixels.

``cgpy conform PRESET.cgp --input F.png [--oracle cg-runtime]`` compares RetroArch chains
instead (``cgpy.cli.conform_chain``): cgpy's chain runner on both backends, with each other or
with the Cg runtime driven as RetroArch's Cg driver drives it.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from cgpy.backends.numpy.driver_models import MODEL_NAMES
from cgpy.core.diagnostics import CgError

_EPILOG = """\
tolerance (defaults as the conformance tests): coverage mismatches at most 0.1% of the pixels
either backend covered, and at least 99.9% of the pixels both covered within 1 level on every
channel.  Colour is compared where both backends drew.  With --oracle: at least 99% of the
pixels within 2 levels (the Cg runtime's ARB programs round differently from GLSL).
"""


def _percent(text: str) -> float:
    try:
        v = float(text.rstrip("%"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a percentage, got '{text}'") from None
    if not 0.0 <= v <= 100.0:
        raise argparse.ArgumentTypeError("a percentage is between 0 and 100")
    return v


def _levels(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got '{text}'") from None
    if not 0 <= v <= 255:
        raise argparse.ArgumentTypeError("8-bit levels are 0..255")
    return v


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    from cgpy.cli import run as run_command

    # every option of `cgpy run`, taken from its own parser so that the two never drift apart
    scratch = argparse.ArgumentParser(add_help=False)
    run_parser = run_command.add_parser(scratch.add_subparsers())
    p = subparsers.add_parser(
        "conform",
        parents=[run_parser],
        conflict_handler="resolve",
        help="draw a scene with the GPU and the NumPy backend and compare the pictures",
        description="Draw a scene (or a vertex/fragment pair) with both backends, report how "
        "far apart the images are, and write both images and a diff heat map.",
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "-o",
        "--output",
        metavar="DIR",
        help="folder for NAME.gpu.png, NAME.numpy.png, NAME.diff.png (default: current folder)",
    )
    p.add_argument("--backend", help=argparse.SUPPRESS)
    p.add_argument("--gpu-model", choices=("auto", *MODEL_NAMES), default="auto",
                   help="the NumPy backend's driver model: whose free choices in texture "
                   "filtering, mipmap level selection and colour rounding it copies "
                   "(cgpy.backends.numpy.driver_models); auto (default): the GL renderer's, "
                   "llvmpipe's for a driver not measured")  # fmt: skip
    p.add_argument("--oracle", choices=("cg-runtime", "cgc-glsl"),
                   help="compare the GPU backend with NVIDIA's Cg Toolkit instead: the Cg "
                   "runtime (libCg, arbvp1/arbfp1, Xvfb) or cgc's GLSL translation")  # fmt: skip
    g = p.add_argument_group("tolerance")
    g.add_argument("--tolerance", type=_levels, default=None, metavar="LEVELS",
                   help="a pixel matches when every channel is within LEVELS (1; 2 with "
                   "--oracle)")  # fmt: skip
    g.add_argument("--max-over", type=_percent, default=None, metavar="PCT",
                   help="compared pixels allowed beyond the tolerance (0.1%%; 1%% with "
                   "--oracle)")  # fmt: skip
    g.add_argument("--max-coverage", type=_percent, default=0.1, metavar="PCT",
                   help="coverage mismatches allowed, of the covered pixels (0.1%%)")  # fmt: skip
    g.add_argument("--max-delta", type=_levels, default=None, metavar="LEVELS",
                   help="fail when any channel is off by more than LEVELS")  # fmt: skip
    p.set_defaults(handler=run)
    return p


def format_report(metrics: Any, gpu: Any, cpu: Any, tolerance: int, other: str = "numpy") -> str:
    """The numbers of one frame, as ``cgpy conform`` prints them."""
    import numpy as np

    from cgpy.runtime.cpu.pipeline import DEPTH_MAX
    from cgpy.tools.compare import BIN_LABELS

    m = metrics
    lines = [
        f"  coverage: gpu {int(gpu.coverage.sum())}, {other} {int(cpu.coverage.sum())} pixels; "
        f"{m.coverage_mismatches} mismatches ({100 * m.coverage_mismatch_share:.3f}% of "
        f"{m.covered} covered)",
        "  |Δ| in 8-bit levels " + "".join(f"{label:>9}" for label in BIN_LABELS),
    ]
    for ch in "rgb":
        lines.append(f"    {ch.upper():<18}" + "".join(f"{c:>9}" for c in m.histogram[ch]))
    over = m.share_over(tolerance)
    n_over = round(over * m.pixels)
    psnr = "inf" if m.psnr == float("inf") else f"{m.psnr:.1f}"
    lines.append(
        f"  max |Δ| {m.max_delta}; pixels over {tolerance} level{'s' if tolerance != 1 else ''}: "
        f"{n_over} of {m.pixels} ({100 * over:.3f}%); PSNR {psnr} dB"
    )
    both = gpu.coverage & cpu.coverage
    if both.any():
        dz = np.abs(np.rint(gpu.depth[both] * DEPTH_MAX) - np.rint(cpu.depth[both] * DEPTH_MAX))
        lines.append(f"  depth: max |Δ| {int(dz.max())} of 2^24-1")
    lines.append(f"  time: gpu {gpu.seconds:.3f} s, {other} {cpu.seconds:.3f} s")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from cgpy.cli.options import defines, render_error
    from cgpy.cli.run import UsageError, build_scene

    if args.backend is not None:
        print("cgpy conform: error: --backend: conform draws with both backends", file=sys.stderr)
        return 2
    if args.oracle and (args.check or args.precision):
        print("cgpy conform: error: --precision and --check are for the NumPy backend, which "
              "--oracle replaces", file=sys.stderr)  # fmt: skip
        return 2
    if args.oracle and getattr(args, "interfaces", None):
        print("cgpy conform: error: --interface with --oracle: neither the Cg runtime host nor "
              "cgc is given bindings for interface parameters", file=sys.stderr)  # fmt: skip
        return 2
    if args.tolerance is None:
        args.tolerance = 2 if args.oracle else 1
    if args.max_over is None:
        args.max_over = 1.0 if args.oracle else 0.1
    from cgpy.cli import conform_chain
    from cgpy.cli.retroarch import is_chain

    if is_chain(args):
        from cgpy.cli.options import CHAIN_BINDS_NONE
        from cgpy.cli.run import interfaces_not_applied

        interfaces_not_applied(args, CHAIN_BINDS_NONE)
        return conform_chain.run(args)
    try:
        scene = build_scene(args)
    except UsageError as e:
        print(f"cgpy conform: error: {e}", file=sys.stderr)
        return 2
    except CgError as e:
        print(render_error(e), file=sys.stderr)
        return 1
    try:
        return _conform(args, scene, defines(args))
    except CgError as e:
        print(render_error(e), file=sys.stderr)
        return 1


def _conform(args: argparse.Namespace, scene: Any, macros: dict[str, str]) -> int:
    from cgpy.cli.options import flag_diagnostics, interface_warnings, interfaces
    from cgpy.runtime.cpu.runner import CPUSceneRenderer
    from cgpy.runtime.gpu.gl import GPUSceneRenderer, create_context
    from cgpy.runtime.host.params import compile_programs, render_warnings

    # the folder is made when the first images are written: nothing is, where anything fails
    out_dir = Path(args.output or ".")
    from cgpy.cli.run import compile_effect_plan, is_effect

    plan = compile_effect_plan(args) if is_effect(args) else None
    if plan is None:
        vertex, fragment, compile_warnings = compile_programs(
            scene.vertex,
            scene.fragment,
            scene.vertex_entry,
            scene.fragment_entry,
            defines=macros,
            include_dirs=args.include_dirs,
            geometry_path=scene.geometry,
            geometry_entry=scene.geometry_entry,
            interfaces=interfaces(args),
        )
        for w in compile_warnings:
            print(w, file=sys.stderr)
        programs = [p.compiled for p in (vertex, *vertex.between(), fragment) if p.compiled]
        for d in interface_warnings(args, programs):
            print(d.render(), file=sys.stderr)
    ctx = create_context()
    gpu: Any = None
    cpu: Any = None  # an oracle, or the NumPy renderer: both draw render_result(frame)
    try:
        if plan is not None:
            return _conform_effect(args, scene, plan, ctx, macros, out_dir)
        gpu = GPUSceneRenderer(scene, vertex, fragment, ctx=ctx)
        if args.oracle:
            from cgpy.oracle import open_oracle

            cpu = open_oracle(args.oracle, scene, ctx=ctx, mesh=gpu.mesh, defines=macros,
                              include_dirs=args.include_dirs)  # fmt: skip
        else:
            from cgpy.backends.numpy.driver_models import model_for_renderer

            model = getattr(args, "gpu_model", None) or "auto"
            if model == "auto":
                model = model_for_renderer(_renderer(gpu))
            cpu = CPUSceneRenderer(
                scene,
                vertex,
                fragment,
                mesh=gpu.mesh,
                precision=args.precision or "float32",
                check=args.check,
                gpu_model=model,
            )
        if gpu.warnings:
            warnings = flag_diagnostics(gpu.warnings)
            print(render_warnings((vertex, fragment), warnings), file=sys.stderr)
        return _compare_frames(args, scene, gpu, cpu, out_dir)
    finally:
        if cpu is not None:
            cpu.release()
        if gpu is not None:
            gpu.release()


def _conform_effect(
    args: argparse.Namespace, scene: Any, plan: Any, ctx: Any, macros: dict[str, str],
    out_dir: Path,
) -> int:  # fmt: skip
    """An effect's technique on the GPU against the NumPy backend or the Cg runtime's effect
    API (``cgpy.oracle.cg_effect``)."""
    from cgpy.cli.options import flag_diagnostics
    from cgpy.runtime.cpu.runner import CPUEffectRenderer
    from cgpy.runtime.gpu.gl import GPUEffectRenderer

    gpu: Any = None
    cpu: Any = None
    try:
        gpu = GPUEffectRenderer(scene, plan, ctx=ctx)
        if args.oracle:
            from cgpy.oracle import open_oracle

            cpu = open_oracle(args.oracle, scene, ctx=ctx, mesh=gpu.mesh, defines=macros,
                              include_dirs=args.include_dirs, effect=plan)  # fmt: skip
        else:
            from cgpy.backends.numpy.driver_models import model_for_renderer

            model = getattr(args, "gpu_model", None) or "auto"
            if model == "auto":
                model = model_for_renderer(_renderer(gpu))
            cpu = CPUEffectRenderer(scene, plan, mesh=gpu.mesh,
                                    precision=args.precision or "float32", check=args.check,
                                    gpu_model=model)  # fmt: skip
        if gpu.warnings:
            shown = flag_diagnostics(gpu.warnings)
            print("\n".join(w.render(plan.compiled.sources) for w in shown), file=sys.stderr)
        return _compare_frames(args, scene, gpu, cpu, out_dir)
    except CgError as e:
        if e.sources is None:  # raised while drawing: the effect's sources give the caret
            raise CgError(e.diagnostics, plan.compiled.sources) from None
        raise
    finally:
        if cpu is not None:
            cpu.release()
        if gpu is not None:
            gpu.release()


def _compare_frames(args: argparse.Namespace, scene: Any, gpu: Any, cpu: Any,
                    out_dir: Path) -> int:  # fmt: skip
    """Every frame drawn by both, compared; the report printed, the images written."""
    from cgpy.runtime.assets.images import write_png
    from cgpy.tools.compare import compare, diff_image

    other = args.oracle or "numpy"
    model = getattr(cpu, "gpu_model", None)
    stem = Path(scene.source).stem if scene.source else Path(scene.fragment).stem
    precision = args.precision or "float32"
    w, h = scene.size
    print(
        f"conform {scene.source or f'{scene.vertex} {scene.fragment}'} ({w}x{h}, "
        f"{scene.frames} frame{'s' if scene.frames != 1 else ''}; gpu: "
        f"{_renderer(gpu)}; {other}: "
        f"{'NVIDIA Cg Toolkit' if args.oracle else f'{precision}, {model} model'})"
    )
    for note in getattr(cpu, "notes", []):
        print(f"  {other}: {note}")
    failed = []
    for frame in gpu.frames():
        g = gpu.render_result(frame)
        c = cpu.render_result(frame)
        m = compare(g.image[::-1], c.image[::-1], g.coverage[::-1], c.coverage[::-1])
        ok = m.passes(
            args.max_coverage / 100,
            1 - args.max_over / 100,
            levels=args.tolerance,
            max_delta=args.max_delta,
        )
        name = stem if scene.frames == 1 else f"{stem}_{frame.index:03d}"
        if scene.frames > 1:
            print(f"frame {frame.index}: {'ok' if ok else 'OVER TOLERANCE'}")
        print(format_report(m, g, c, args.tolerance, other))
        files = [out_dir / f"{name}.{kind}.png" for kind in ("gpu", other, "diff")]
        try:
            out_dir.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            print(f"cgpy conform: error: cannot create '{out_dir}': {e.strerror}",
                  file=sys.stderr)  # fmt: skip
            return 1
        write_png(files[0], g.image)
        write_png(files[1], c.image)
        write_png(files[2], diff_image(g.image, c.image, g.coverage, c.coverage))
        print("  wrote " + ", ".join(str(f) for f in files))
        if c.nonfinite is not None:
            print("  numpy " + c.nonfinite.summary().replace("\n", "\n  "))
        if not ok:
            failed.append(frame.index)
    limits = (
        f"coverage <= {args.max_coverage:g}%, >= {100 - args.max_over:g}% within "
        f"{args.tolerance} level{'s' if args.tolerance != 1 else ''}"
        + (f", max |Δ| <= {args.max_delta}" if args.max_delta is not None else "")
    )
    if failed:
        which = "" if scene.frames == 1 else f" (frames {', '.join(map(str, failed))})"
        print(f"OVER TOLERANCE{which}: {limits}")
        return 1
    print(f"within tolerance: {limits}")
    return 0


def _renderer(gpu: Any) -> str:
    from cgpy.runtime.backend import renderer_name

    return renderer_name(gpu.runner.ctx)
