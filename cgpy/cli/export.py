"""``cgpy export``: a lab scene as one self-contained web page that draws it with WebGL2.

    cgpy export SCENE.toml --html OUT.html [cgpy run's scene options]
    cgpy export VERTEX.cg FRAGMENT.cg --html OUT.html [options]

The page (``cgpy.formats.html``) holds the GLSL ES 3.00 translation of both programs, the
mesh, the textures and the Cg sources; it computes the state matrices from the camera as
``cgpy run`` does, turns the object when dragged and has a control for every uniform.
``OUT.html?embed`` shows the canvas alone.  RetroArch presets (.cgp) and CgFX effects
(.cgfx) are not exported yet (E3050).  Exit status: 0 written, 1 compile or export error,
2 usage.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from cgpy.core.diagnostics import CgError


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    from cgpy.cli.run import add_scene_options

    p = subparsers.add_parser(
        "export",
        help="write a scene as one web page (WebGL2) that anyone can open, turn and tune",
        description="Write a lab scene, or a vertex/fragment pair, as one self-contained HTML "
        "page: WebGL2 draws it with cgpy's GLSL ES translation; drag to turn it, a control "
        "per uniform, the Cg sources beside it.  OUT.html?embed shows the canvas alone.",
    )
    p.add_argument("inputs", nargs="+", metavar="FILE", help="SCENE.toml, or VERTEX.cg FRAGMENT.cg")
    p.add_argument("--html", required=True, metavar="OUT.html", help="the page to write")
    p.add_argument("--title", metavar="TEXT", help="the page's title (the scene's name)")
    add_scene_options(p)
    p.set_defaults(handler=run)
    return p


def run(args: argparse.Namespace) -> int:
    from cgpy.cli.options import flag_diagnostics, render_error
    from cgpy.cli.run import UsageError, build_scene, compile_scene
    from cgpy.formats.html import page_document, unsupported_input, write_page
    from cgpy.runtime.host.params import render_warnings

    for name in args.inputs:
        problem = unsupported_input(str(name))
        if problem is not None:
            print(render_error(CgError([problem])), file=sys.stderr)
            return 1
    try:
        scene = build_scene(args)
    except UsageError as e:
        print(f"cgpy export: error: {e}", file=sys.stderr)
        return 2
    except CgError as e:
        print(render_error(e), file=sys.stderr)
        return 1
    if scene.geometry or scene.tess_control or scene.tess_eval:
        print(
            "cgpy export: error: --geometry, --tess-control and --tess-eval are for cgpy run "
            "(WebGL2 has no geometry or tessellation shaders)",
            file=sys.stderr,
        )
        return 2
    try:
        vertex, fragment = compile_scene(scene, args)
        document, warnings = page_document(scene, vertex, fragment, title=args.title)
        if warnings:
            print(render_warnings((vertex, fragment), flag_diagnostics(warnings)), file=sys.stderr)
        size = write_page(args.html, document)
    except CgError as e:
        print(render_error(e), file=sys.stderr)
        return 1
    w, h = scene.size
    print(f"wrote {args.html} ({size / 1e6:.1f} MB, {w}x{h}; {args.html}?embed: the canvas alone)")
    return 0
