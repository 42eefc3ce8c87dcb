"""``cgpy bench``: time a scene in a grid of configurations and score each against a reference.

    cgpy bench SCENE.toml [-o DIR] [--quick] [--backends gpu,numpy | --gpu-only] [--size WxH]
                          [--repeats N] [--reference numpy|gpu] [--throughput N | --no-throughput]
                          [--stability | --no-stability] [--images]

Writes ``DIR/results.csv`` (one row per configuration), ``DIR/speed_accuracy.png`` (when
matplotlib is installed) and ``DIR/report.md``.  The grid and the measurements are described
in ``cgpy.tools.bench.grid`` and ``cgpy.tools.bench.measure``; the quality presets
(``cgpy.runtime.quality``) are checked against the results by ``cgpy.tools.bench.quality``.
Exit status: 0 done, 1 compile or runtime error, 2 usage.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from cgpy.core.diagnostics import CgError

QUICK_SIZE = (48, 48)
QUICK_THROUGHPUT = 256


def _backends(text: str) -> tuple[str, ...]:
    from cgpy.tools.bench.grid import BACKENDS

    names = tuple(dict.fromkeys(t.strip() for t in text.replace(" ", ",").split(",") if t.strip()))
    bad = [n for n in names if n not in BACKENDS]
    if bad or not names:
        raise argparse.ArgumentTypeError(
            f"backends are a comma-separated list of {', '.join(BACKENDS)}, got '{text}'"
        )
    return names


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    from cgpy.cli.options import add_compiler_options, positive_int, size_type

    p = subparsers.add_parser(
        "bench",
        help="time a scene in a grid of configurations and chart speed against accuracy",
        description="Render a scene with each backend, precision, mesh refinement, size and "
        "number of samples per pixel (one axis at a time around the default, plus a "
        "converged reference: NumPy float64, 32 subdivisions, 16 samples per pixel); write "
        "results.csv, speed_accuracy.png and report.md.",
    )
    p.add_argument("scene", metavar="SCENE.toml", help="the scene file")
    p.add_argument("-o", "--output", metavar="DIR",
                   help="folder for the results (default: bench-SCENE here)")  # fmt: skip
    p.add_argument("--quick", action="store_true",
                   help=f"a small grid: {QUICK_SIZE[0]}x{QUICK_SIZE[1]}, 2 timed frames, "
                   "no stability cases (for CI)")  # fmt: skip
    p.add_argument("--backends", type=_backends, default=None, metavar="LIST",
                   help="which backends to measure: gpu, numpy or gpu,numpy (default: both; "
                   "gpu is skipped with a warning where there is no OpenGL)")  # fmt: skip
    p.add_argument("--gpu-only", action="store_true",
                   help="the same as --backends gpu (the reference is still NumPy float64 "
                   "unless --reference gpu)")  # fmt: skip
    p.add_argument("--size", type=size_type(8, 8192), metavar="WxH",
                   help="override the scene's size")  # fmt: skip
    p.add_argument("--repeats", type=positive_int, default=None, metavar="N",
                   help="timed frames per configuration (default 5; 2 with --quick)")  # fmt: skip
    p.add_argument("--budget", type=float, default=30.0, metavar="SECONDS",
                   help="time allowed for one configuration's timed frames; slower ones get "
                   "fewer (at least 2) (default 30)")  # fmt: skip
    p.add_argument("--reference", choices=("numpy", "gpu"), default="numpy",
                   help="numpy (default): float64 on the NumPy backend; gpu: the GPU's own "
                   "32 subdivisions at 16 samples (no NumPy render in the grid)")  # fmt: skip
    g = p.add_mutually_exclusive_group()
    g.add_argument("--throughput", type=positive_int, default=None, metavar="N",
                   help="measure the GPU's fragment throughput at NxN (default 2048; "
                   f"{QUICK_THROUGHPUT} with --quick)")  # fmt: skip
    g.add_argument("--no-throughput", action="store_true", help="skip the throughput figure")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--stability", dest="stability", action="store_true", default=None,
                   help="stability cases in the report (default; off with --quick)")  # fmt: skip
    g.add_argument("--no-stability", dest="stability", action="store_false")
    p.add_argument("--images", action="store_true",
                   help="also write every configuration's picture to DIR/images/")  # fmt: skip
    add_compiler_options(p)
    p.set_defaults(handler=run)
    return p


class _Progress:
    """A rich progress bar on a terminal; one plain line per configuration otherwise."""

    def __init__(self, total: int, enabled: bool = True) -> None:
        self.total = total
        self.bar: Any = None
        self.task: Any = None
        if enabled and sys.stderr.isatty():
            try:
                from rich.console import Console
                from rich.progress import (
                    BarColumn,
                    MofNCompleteColumn,
                    Progress,
                    TextColumn,
                    TimeElapsedColumn,
                )
            except ImportError:
                pass
            else:
                self.bar = Progress(TextColumn("{task.description}"), BarColumn(),
                                    MofNCompleteColumn(), TimeElapsedColumn(),
                                    console=Console(stderr=True), transient=True)  # fmt: skip
                self.bar.start()
                self.task = self.bar.add_task("bench", total=total)

    def starting(self, label: str) -> None:
        if self.bar is not None:
            self.bar.update(self.task, description=label)

    def done(self, i: int, line: str) -> None:
        if self.bar is not None:
            self.bar.console.print(line, highlight=False)
            self.bar.advance(self.task)
        else:
            print(f"[{i:>2}/{self.total}] {line}", file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def _line(m: Any) -> str:
    s = m.score
    t = m.time_s
    when = f"{t * 1000:8.2f} ms" if t < 1 else f"{t:8.3f} s "
    err = (
        ""
        if s is None
        else f"  RMSE {s.rmse:7.3f}  max {s.max_abs:3d}  ≤1: {100 * s.within_1:6.2f}%"
    )
    shaky = f"  (warning: {m.unstable} pixels differ between draws)" if m.unstable else ""
    return f"{m.config.label:<34} {when}{err}{shaky}"


def run(args: argparse.Namespace) -> int:
    try:
        return _run(args)
    except CgError as e:
        from cgpy.cli.options import render_error

        print(render_error(e), file=sys.stderr)
        return 1


def _run(args: argparse.Namespace) -> int:
    from cgpy.cli.options import defines
    from cgpy.runtime.backend import choose, renderer_name
    from cgpy.runtime.host.params import compile_programs
    from cgpy.runtime.host.scene import load_scene
    from cgpy.tools.bench.grid import BACKENDS, build_grid, gpu_reference_for, reference_for

    prog = "cgpy bench"
    if not str(args.scene).lower().endswith(".toml"):
        print(f"{prog}: error: give a scene file (SCENE.toml)", file=sys.stderr)
        return 2
    if args.gpu_only and args.backends not in (None, ("gpu",)):
        print(f"{prog}: error: --gpu-only contradicts --backends", file=sys.stderr)
        return 2
    scene = load_scene(args.scene)
    if scene.vertex is None or scene.fragment is None:
        print(f"{prog}: error: {args.scene}: the scene names no 'vertex' and 'fragment' programs",
              file=sys.stderr)  # fmt: skip
        return 2
    vertex_path, fragment_path = scene.vertex, scene.fragment
    size = args.size or (QUICK_SIZE if args.quick else scene.size)
    scene = scene.with_overrides(size=size, frames=1)
    repeats = args.repeats or (2 if args.quick else 5)
    explicit = ("gpu",) if args.gpu_only else args.backends
    backends = explicit or BACKENDS

    gpu = None
    gl_name = None
    if "gpu" in backends or args.reference == "gpu":
        try:
            gpu = choose("gpu")
            gl_name = renderer_name(gpu.ctx)
        except CgError as e:
            if explicit and "gpu" in explicit or args.reference == "gpu":
                raise
            print(f"{prog}: no OpenGL context, measuring the NumPy backend only "
                  f"({e.diagnostics[0].message})", file=sys.stderr)  # fmt: skip
            backends = tuple(b for b in backends if b != "gpu")
    vertex, fragment, warnings = compile_programs(
        vertex_path, fragment_path, scene.vertex_entry, scene.fragment_entry,
        defines=defines(args), include_dirs=args.include_dirs,
    )  # fmt: skip
    for w in warnings:
        print(w, file=sys.stderr)

    from cgpy.tools.bench import chart, report
    from cgpy.tools.bench.measure import Bench, gpu_throughput, run_grid

    bench = Bench(scene, vertex, fragment, gpu=gpu)
    configs = build_grid(size, backends, teapot=bench.teapot, reference=args.reference)
    reference_of = gpu_reference_for if args.reference == "gpu" else reference_for
    out = Path(args.output or f"bench-{Path(args.scene).stem}")
    out.mkdir(parents=True, exist_ok=True)
    print(f"{prog}: {len(configs)} configurations of {args.scene} at {size[0]}x{size[1]} "
          f"({', '.join(backends)}; GL: {gl_name or 'none'})", file=sys.stderr)  # fmt: skip

    progress = _Progress(len(configs))
    t0 = time.perf_counter()
    try:
        measurements = run_grid(bench, configs, reference_of, repeats=repeats,
                                budget_s=args.budget,
                                on_done=lambda i, n, m: progress.done(i, _line(m)),
                                on_start=progress.starting)  # fmt: skip
    finally:
        progress.close()
    elapsed = time.perf_counter() - t0

    throughput = None
    if gpu is not None and "gpu" in backends and not args.no_throughput:
        n = args.throughput or (QUICK_THROUGHPUT if args.quick else 2048)
        throughput = gpu_throughput(bench, (n, n), frames=5 if args.quick else 20)

    stability_lines: list[str] = []
    if args.stability if args.stability is not None else not args.quick:
        from cgpy.tools.bench.stability import report_lines

        print(f"{prog}: stability cases", file=sys.stderr)
        stability_lines = report_lines(backends, ctx=gpu.ctx if gpu is not None else None)

    report.write_csv(out / "results.csv", measurements)
    written = [out / "results.csv"]
    chart_name = None
    try:
        chart.draw(measurements, out / "speed_accuracy.png",
                   title=f"{Path(args.scene).name} at {size[0]}x{size[1]}: speed against "
                   f"accuracy ({gl_name or 'no GPU'})")  # fmt: skip
        chart_name = "speed_accuracy.png"
        written.append(out / chart_name)
    except chart.ChartUnavailable as e:
        print(f"{prog}: warning: speed_accuracy.png not written: {e}", file=sys.stderr)
    if args.images:
        from cgpy.runtime.assets.images import write_png

        (out / "images").mkdir(exist_ok=True)
        for m in measurements:
            write_png(out / "images" / (m.config.label.replace(" ", "_") + ".png"), m.image)
    text = report.markdown(Path(args.scene).name, measurements, backends, gl_renderer=gl_name,
                           throughput=throughput, stability=stability_lines,
                           chart=chart_name)  # fmt: skip
    report.write_markdown(out / "report.md", text)
    written.append(out / "report.md")

    front = sorted((m for m in measurements if m.pareto), key=lambda m: m.time_s)
    print(f"measured {len(measurements)} configurations in {elapsed:.1f} s")
    print("Pareto front: " + "; ".join(m.config.label for m in front))
    if throughput is not None:
        g = throughput.gpix(throughput.fullscreen_gpu_s or throughput.fullscreen_wall_s,
                            throughput.pixels)  # fmt: skip
        print(f"GPU full-screen throughput at {throughput.size[0]}x{throughput.size[1]}: "
              f"{g:.3g} Gpix/s")  # fmt: skip
    print("wrote " + ", ".join(str(p) for p in written))
    return 0
