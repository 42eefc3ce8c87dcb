"""``cgpy debug``: follow one pixel through the Cg source, line by line.

    cgpy debug SCENE.toml|VERTEX.cg FRAGMENT.cg --pixel X,Y [--pixel X,Y ...] [run options]
               [--frame N] [--json] [--html OUT.html]

The pixel counts from the top-left of the output image.  Prints the primitive that covers it
(vertices, barycentrics, the depth test), the vertex program traced for its three vertices, the
interpolated varyings, the fragment program traced for the fragment, the final colour before and
after the framebuffer's clamp, and the GPU backend's pixel beside it (docs/debug.md).  Exit
status: 0 done, 1 compile or runtime error, 2 usage.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any


def _pixel(text: str) -> tuple[int, int]:
    parts = text.split(",")
    try:
        x, y = (int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y (two integers), got '{text}'") from None
    if x < 0 or y < 0:
        raise argparse.ArgumentTypeError(f"--pixel {text}: coordinates start at 0")
    return x, y


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    from cgpy.cli.options import add_backend_options, add_quality_option
    from cgpy.cli.run import _EPILOG, add_scene_options

    p = subparsers.add_parser(
        "debug",
        help="follow one pixel through the Cg source (values line by line)",
        description="Trace pixels of a Cg vertex/fragment pair, or a scene file, through the "
        "source: primitive, vertex program, varyings, fragment program, colour.",
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("inputs", nargs="+", metavar="FILE", help="SCENE.toml, or VERTEX.cg FRAGMENT.cg")
    p.add_argument(
        "--pixel",
        action="append",
        type=_pixel,
        required=True,
        metavar="X,Y",
        help="the pixel to trace, from the top-left (repeat for several)",
    )
    p.add_argument("--frame", type=int, default=0, metavar="N", help="the frame (0: the first)")
    p.add_argument("--json", action="store_true", help="the trace as JSON (docs/debug.md)")
    p.add_argument(
        "--html",
        metavar="OUT.html",
        help="also write one page: the sources annotated with the values, the frame with the "
        "pixel marked, a zoomed crop",
    )
    p.add_argument("-o", "--output", help=argparse.SUPPRESS)  # accepted as cgpy run's, unused
    add_scene_options(p)
    add_backend_options(p)
    add_quality_option(p)
    p.set_defaults(handler=run)
    return p


def run(args: argparse.Namespace) -> int:
    from cgpy.cli.options import render_error
    from cgpy.cli.run import UsageError, build_scene, compile_scene
    from cgpy.core.diagnostics import CgError
    from cgpy.tools.debug.driver import trace_pixels
    from cgpy.tools.debug.report import to_json, to_text

    try:
        scene = build_scene(args)
    except UsageError as e:
        print(f"cgpy debug: error: {e}", file=sys.stderr)
        return 2
    except CgError as e:
        print(render_error(e), file=sys.stderr)
        return 1
    if getattr(args, "quality", None) not in (None, "draft", "default"):
        print("cgpy debug: note: traces one sample per pixel (--quality ignored)", file=sys.stderr)
    if scene.geometry or scene.tess_control or scene.tess_eval:
        print(
            "cgpy debug: error: --geometry, --tess-control and --tess-eval are for cgpy run "
            "(it traces vertex and fragment programs only)",
            file=sys.stderr,
        )
        return 2
    try:
        vertex, fragment = compile_scene(scene, args)
        traces = trace_pixels(
            scene,
            vertex,
            fragment,
            args.pixel,
            frame=args.frame,
            precision=args.precision or "float32",
            gpu=args.backend != "numpy",
            image=bool(args.html),
        )
    except CgError as e:
        print(render_error(e), file=sys.stderr)
        return 1
    except ValueError as e:
        print(f"cgpy debug: error: {e}", file=sys.stderr)
        return 2
    if args.html:
        from pathlib import Path

        from cgpy.tools.debug.html import page

        try:
            Path(args.html).write_text(page(traces, vertex, fragment), encoding="utf-8")
        except OSError as e:
            print(f"cgpy debug: error: cannot write {args.html}: {e.strerror}", file=sys.stderr)
            return 1
        print(f"wrote {args.html}", file=sys.stderr)
    if args.json:
        data = [to_json(t) for t in traces]
        print(json.dumps(data[0] if len(data) == 1 else data, indent=1))
    else:
        print("\n\n".join(to_text(t) for t in traces))
    return 0
