"""``cgpy export``: a lab scene as one self-contained web page that draws it with WebGL2.

    cgpy export SCENE.toml --html OUT.html [cgpy run's scene options]
    cgpy export VERTEX.cg FRAGMENT.cg --html OUT.html [options]
    cgpy export PRESET.cgp --html OUT.html --input FRAME.png [cgpy run's chain options]

The page (``cgpy.formats.html``) holds the GLSL ES 3.00 translation of both programs, the
mesh, the textures and the Cg sources; it computes the state matrices from the camera as
``cgpy run`` does, turns the object when dragged and has a control for every uniform.
``OUT.html?embed`` shows the canvas alone.  A RetroArch preset (or a bare shader with
``--input``) becomes a page that runs its pass chain (``cgpy.formats.html.chain``), with a
slider per ``#pragma parameter``.  A CgFX effect (.cgfx, .fx) becomes a page that draws its
technique's passes in order, each with its render states (``cgpy.formats.html.effect``).
Exit status: 0 written, 1 compile or export error, 2 usage.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from cgpy.core.diagnostics import CgError


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    from cgpy.cli.run import add_scene_options

    p = subparsers.add_parser(
        "export",
        help="write a scene as one web page (WebGL2) that anyone can open, turn and tune",
        description="Write a lab scene, or a vertex/fragment pair, as one self-contained HTML "
        "page: WebGL2 draws it with cgpy's GLSL ES translation; drag to turn it, a control "
        "per uniform, the Cg sources beside it; or a RetroArch preset (.cgp, with --input) "
        "as a page that runs its pass chain.  OUT.html?embed shows the canvas alone.",
    )
    p.add_argument("inputs", nargs="+", metavar="FILE",
                   help="SCENE.toml, VERTEX.cg FRAGMENT.cg, or PRESET.cgp (with --input)")
    p.add_argument("--html", required=True, metavar="OUT.html", help="the page to write")
    p.add_argument("--title", metavar="TEXT", help="the page's title (the scene's name)")
    p.add_argument("--technique", metavar="NAME",
                   help="an effect's technique to draw (default: the first that validates)")
    add_scene_options(p)
    from cgpy.cli.retroarch import add_chain_options

    add_chain_options(p)
    p.set_defaults(handler=run)
    return p


def run(args: argparse.Namespace) -> int:
    from cgpy.cli.options import CHAIN_BINDS_NONE, flag_diagnostics, render_error
    from cgpy.cli.retroarch import is_chain
    from cgpy.cli.run import compile_scene, interfaces_not_applied, is_effect
    from cgpy.formats.html import page_document, unsupported_input, write_page
    from cgpy.runtime.host.params import render_warnings

    if is_chain(args):
        interfaces_not_applied(args, CHAIN_BINDS_NONE)
        return export_chain(args)
    if is_effect(args):
        return export_effect(args)
    if getattr(args, "input", None) is not None:
        return _input_is_for_a_chain()
    for name in args.inputs:
        problem = unsupported_input(str(name))
        if problem is not None:
            print(render_error(CgError([problem])), file=sys.stderr)
            return 1
    scene = _scene(args)
    if isinstance(scene, int):
        return scene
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


def export_effect(args: argparse.Namespace) -> int:
    """``cgpy export EFFECT.cgfx --html OUT.html``: the technique as ``cgpy run`` draws it."""
    from cgpy.cli.options import flag_diagnostics, render_error
    from cgpy.cli.run import compile_effect_plan
    from cgpy.core.diagnostics import error
    from cgpy.formats.html import write_page
    from cgpy.formats.html.effect import effect_document

    if getattr(args, "input", None) is not None:
        return _input_is_for_a_chain()
    scene = _scene(args)
    if isinstance(scene, int):
        return scene
    plan = None
    try:
        if scene.frames > 1 or scene.geometry or scene.tess_control or scene.tess_eval:
            raise error("E3790", f"{args.inputs[0]}: the page of an effect draws one still "
                        "frame of its vertex and fragment programs; leave out --frames, "
                        "--geometry, --tess-control and --tess-eval")  # fmt: skip
        plan = compile_effect_plan(args)
        document, warnings, notes = effect_document(scene, plan, title=args.title)
        if warnings:
            shown = "\n".join(w.render(plan.compiled.sources) for w in flag_diagnostics(warnings))
            print(shown, file=sys.stderr)
        size = write_page(args.html, document)
    except CgError as e:
        if e.sources is None and plan is not None:
            e = CgError(e.diagnostics, plan.compiled.sources)
        print(render_error(e), file=sys.stderr)
        return 1
    for note in notes:
        print(f"note: {note}", file=sys.stderr)
    w, h = scene.size
    n = len(plan.passes)
    print(f"wrote {args.html} ({size / 1e6:.1f} MB, {w}x{h}, {n} pass{'es' if n > 1 else ''}; "
          f"{args.html}?embed: the canvas alone)")
    return 0


def export_chain(args: argparse.Namespace) -> int:
    """``cgpy export PRESET.cgp --html OUT.html --input FRAME``: the chain as ``cgpy run``
    would run it on the first frame of ``--input``, as one page."""
    from cgpy.cli.options import render_error
    from cgpy.cli.retroarch import _check_sizes, _viewport, load_chain
    from cgpy.core.diagnostics import DiagnosticBag, error
    from cgpy.core.source import SourceRegistry
    from cgpy.formats.html import write_page
    from cgpy.formats.html.chain import chain_document
    from cgpy.runtime.chain.frames import read_frames
    from cgpy.runtime.chain.plan import plan_chain

    path = str(args.inputs[0])
    if args.input is None:
        print(f"cgpy export: error: {path} is a RetroArch preset: give the frame with --input "
              "FRAME.png", file=sys.stderr)
        return 2
    bag = DiagnosticBag()
    sources = SourceRegistry()
    try:
        chain = load_chain(path, bag, sources)
        frames = read_frames(args.input)
        frame = (frames[0].shape[1], frames[0].shape[0])
        viewport = _viewport(args, chain, frame)
        texture = tuple(args.texture_size) if args.texture_size else None
        plans = plan_chain(chain, frame, viewport, texture, args.smooth)
        _check_sizes(plans, frame, viewport)
        params = dict(args.param)
        for name, values in args.uniform:
            if len(values) != 1:
                raise error("E3613", f"--uniform {name}: a chain's parameters take one value")
            params[name] = float(values[0])
        document, warnings, notes = chain_document(
            chain, frames[0], viewport, plans, parameters=params,
            frame_count=args.frame_count, include_dirs=args.include_dirs, title=args.title,
            frames_in_input=len(frames), arithmetic=args.arithmetic,
        )  # fmt: skip
        document["run"] = _run_options(args, viewport)
        for w in warnings:
            if w.code.startswith("W36"):
                print(CgError([w], sources).render(), file=sys.stderr)
        size = write_page(args.html, document)
    except CgError as e:
        print(render_error(e if e.sources is not None else CgError(e.diagnostics, sources)),
              file=sys.stderr)  # fmt: skip
        return 1
    for note in notes:
        print(f"note: {note}", file=sys.stderr)
    if len(frames) > 1:
        print(f"note: --input has {len(frames)} frames; the page runs the first", file=sys.stderr)
    n = len(chain.passes)
    print(f"wrote {args.html} ({size / 1e6:.1f} MB, {viewport[0]}x{viewport[1]}, {n} "
          f"pass{'es' if n > 1 else ''}; {args.html}?embed: the canvas alone)")
    return 0


def _run_options(args: argparse.Namespace, viewport: tuple[int, int]) -> list[str]:
    """The ``cgpy run`` options that draw what the page draws (the page adds --param and
    --frame-count as they change)."""
    out = [f"--input {Path(str(args.input)).name}", f"--output-size {viewport[0]}x{viewport[1]}"]
    if args.texture_size:
        out.append(f"--texture-size {args.texture_size[0]}x{args.texture_size[1]}")
    if args.smooth:
        out.append("--smooth")
    return out


def _input_is_for_a_chain() -> int:
    """The message and exit status of ``--input`` given for a scene or an effect."""
    print("cgpy export: error: --input is for a RetroArch preset (.cgp) or shader (.cg)",
          file=sys.stderr)  # fmt: skip
    return 2


def _scene(args: argparse.Namespace) -> Any:
    """The scene ``cgpy run`` would draw for ``args``, or the exit status after its message
    (2 for a usage error, 1 for a located one)."""
    from cgpy.cli.options import render_error
    from cgpy.cli.run import UsageError, build_scene

    try:
        return build_scene(args)
    except UsageError as e:
        print(f"cgpy export: error: {e}", file=sys.stderr)
        return 2
    except CgError as e:
        print(render_error(e), file=sys.stderr)
        return 1
