"""``cgpy run``: draw a Cg vertex/fragment pair the way the lab's OpenGL/GLUT/Cg host did.

    cgpy run VERTEX.cg FRAGMENT.cg [--geometry G.cg] [options] -o OUT.png
    cgpy run VERTEX.cg FRAGMENT.cg --tess-control TC.cg --tess-eval TE.cg [options] -o OUT.png
    cgpy run SCENE.toml [options] [-o OUT.png|OUT.gif|frame%03d.png]
    cgpy run EFFECT.cgfx [--technique NAME] [options] -o OUT.png

Options override the scene file.  Exit status: 0 done, 1 compile or runtime error, 2 usage.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from cgpy.core.diagnostics import CgError

_EPILOG = """\
defaults (the lab's main.c): PROJECTION = gluPerspective(45, w/h, 1, 100);
MODELVIEW = gluLookAt(eye (0,0,4), centre (0,0,0), up (0,1,0)) * glRotatef(rotate-y, 0,1,0)
* glRotatef(rotate-x, 1,0,0); depth test LESS, no culling; clear 0,0,0.3 (dark blue).
Mesh attributes reach the programs by NVIDIA's aliasing: POSITION=ATTR0, NORMAL=ATTR2,
COLOR=ATTR3, TEXCOORD0=ATTR8, TANGENT=ATTR14, BINORMAL=ATTR15.  teapot is freeglut's
glutSolidTeapot(1.0); quad is the handout's task-6 square moved to (-0.5,-0.5,0)..(0.5,0.5,0).
Uniforms with state.matrix.* semantics (state.matrix.mvp, ...) bind themselves, and so do
SAS / FX Composer ones (WorldViewProjection, ViewInverse, Time, ...; docs/cgfx.md).
An effect (.cgfx, .fx) draws every pass of its technique in order, with the pass's render
states; --uniform and --texture name the effect's parameters.
"""

EFFECT_SUFFIXES = (".cgfx", ".fx")


def _pair(text: str, sep: str = "=") -> tuple[str, str]:
    name, eq, value = text.partition(sep)
    if not eq or not name.strip() or not value.strip():
        raise argparse.ArgumentTypeError(f"expected NAME{sep}VALUE, got '{text}'")
    return name.strip(), value.strip()


def _vector(count: int):
    def parse(text: str) -> tuple[float, ...]:
        from cgpy.runtime.host.params import parse_values

        try:
            values = parse_values(text)
        except ValueError as e:
            raise argparse.ArgumentTypeError(str(e)) from None
        if len(values) != count:
            raise argparse.ArgumentTypeError(f"expected {count} comma-separated numbers")
        return values

    return parse


def _uniform(text: str) -> tuple[str, tuple[float, ...]]:
    from cgpy.runtime.host.params import parse_values

    name, value = _pair(text)
    try:
        return name, parse_values(value)
    except ValueError as e:
        raise argparse.ArgumentTypeError(f"--uniform {name}: {e}") from None


def _state(text: str) -> tuple[str, str]:
    from cgpy.runtime.host.state import parse_state_binding

    name, value = _pair(text)
    try:
        parse_state_binding(value)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None
    return name, value


def _attribute(text: str) -> tuple[str, str]:
    from cgpy.runtime.assets.meshes import MESH_ATTRIBUTES

    name, value = _pair(text)
    if value not in MESH_ATTRIBUTES:
        raise argparse.ArgumentTypeError(f"'{value}' is not one of {', '.join(MESH_ATTRIBUTES)}")
    return name.upper(), value


def add_scene_options(p: argparse.ArgumentParser) -> None:
    """The options that describe the scene (programs, camera, parameters, geometry,
    animation): ``cgpy run``'s, and ``cgpy export``'s, which draws the same scene."""
    from cgpy.cli.options import (
        add_compiler_options,
        add_interface_option,
        positive_int,
        size_type,
    )

    g = p.add_argument_group("programs")
    g.add_argument("--vertex-entry", metavar="NAME", help="vertex entry function (main)")
    g.add_argument("--fragment-entry", metavar="NAME", help="fragment entry function (main)")
    g.add_argument(
        "--geometry",
        metavar="G.cg",
        help="a geometry program between the two: it runs on each primitive of the mesh (the "
        "one its entry names: POINT, LINE, LINE_ADJ, TRIANGLE, TRIANGLE_ADJ) and what it "
        "emits is rasterised",
    )
    g.add_argument("--geometry-entry", metavar="NAME", help="geometry entry function (main)")
    g.add_argument(
        "--tess-control",
        metavar="TC.cg",
        help="a tessellation control program (gp5tcp PATCH_N): the mesh's indices are drawn "
        "as patches of N (PATCH_3: its triangles); needs --tess-eval; GPU only",
    )
    g.add_argument("--tess-control-entry", metavar="NAME", help="its entry function (main)")
    g.add_argument(
        "--tess-eval", metavar="TE.cg", help="a tessellation evaluation program (gp5tep)"
    )
    g.add_argument("--tess-eval-entry", metavar="NAME", help="its entry function (main)")
    add_compiler_options(g)
    add_interface_option(g)
    g = p.add_argument_group("camera and image")
    g.add_argument("--size", type=size_type(1, 16384), metavar="WxH", help="image size (512x512)")
    g.add_argument("--fov", type=float, metavar="DEG", help="vertical field of view (45)")
    g.add_argument("--near", type=float, help="near plane (1)")
    g.add_argument("--far", type=float, help="far plane (100)")
    g.add_argument("--eye", type=_vector(3), metavar="X,Y,Z", help="camera position (0,0,4)")
    g.add_argument("--rotate-y", type=float, metavar="DEG", help="turn the object about y")
    g.add_argument("--rotate-x", type=float, metavar="DEG", help="then about x")
    g.add_argument("--clear", type=_vector(3), metavar="R,G,B", help="background (0,0,0.3)")
    g = p.add_argument_group("parameters")
    g.add_argument(
        "--state",
        action="append",
        type=_state,
        default=[],
        metavar="NAME=MATRIX[:XFORM]",
        help="bind a float4x4 as cgGLSetStateMatrixParameter: MATRIX is MODELVIEW, "
        "PROJECTION, MODELVIEW_PROJECTION or TEXTURE; XFORM IDENTITY, "
        "TRANSPOSE, INVERSE or INVERSE_TRANSPOSE",
    )
    g.add_argument(
        "--uniform",
        action="append",
        type=_uniform,
        default=[],
        metavar="NAME=V[,V...]",
        help="set a uniform (matrices row by row)",
    )
    g.add_argument(
        "--normalize",
        action="append",
        default=[],
        metavar="NAME",
        help="normalise a vector uniform before upload",
    )
    g.add_argument(
        "--texture",
        action="append",
        type=_pair,
        default=[],
        metavar="NAME=IMAGE",
        help="bind a sampler to an image; by the sampler's type: sampler1D the image's top "
        "row, sampler3D a .npy, a folder or A.png,B.png,... (slices), samplerCUBE six faces "
        "+x,-x,+y,-y,+z,-z (A.png,...,F.png or a folder of posx.png...negz.png) or one cross "
        "image (4:3 or 3:4), samplerRECT in texels; NAME[i]=... for an element of a sampler "
        "array",
    )
    g.add_argument(
        "--filter",
        choices=("linear", "nearest", "mipmap"),
        help="texture filtering (linear: bilinear, no mipmaps)",
    )
    g.add_argument(
        "--wrap",
        choices=("repeat", "clamp"),
        help="texture wrap mode (repeat; cube maps and RECT textures always clamp to the edge)",
    )
    g = p.add_argument_group("geometry")
    g.add_argument("--mesh", metavar="MESH", help="teapot, quad, sphere, torus or FILE.obj")
    g.add_argument(
        "--attribute",
        action="append",
        type=_attribute,
        default=[],
        metavar="SEMANTIC=ATTR",
        help="feed a mesh attribute (position, normal, texcoord, tangent, "
        "bitangent, color) to another semantic, e.g. TEXCOORD1=tangent",
    )
    g = p.add_argument_group("animation")
    g.add_argument("--frames", type=positive_int, metavar="N", help="number of frames")
    g.add_argument("--spin", type=float, metavar="DEG", help="turn the object DEG per frame")
    g.add_argument(
        "--orbit-light",
        metavar="NAME",
        help="turn the vector uniform NAME once about the view axis over the frames",
    )
    g.add_argument("--fps", type=float, help="GIF frame rate (25)")


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    from cgpy.cli.options import add_backend_options, add_quality_option

    p = subparsers.add_parser(
        "run",
        help="draw a Cg vertex/fragment pair on the GPU (OpenGL, headless)",
        description="Draw a Cg vertex/fragment pair, or a scene file, into an image.",
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "inputs",
        nargs="+",
        metavar="FILE",
        help="SCENE.toml, VERTEX.cg FRAGMENT.cg, EFFECT.cgfx, or a RetroArch PRESET.cgp (or "
        "SHADER.cg) with --input",
    )
    p.add_argument(
        "--technique", metavar="NAME",
        help="the effect's technique to draw (default: the first that validates)",
    )  # fmt: skip
    p.add_argument(
        "-o",
        "--output",
        metavar="OUT",
        help="OUT.png, OUT.gif, or a pattern such as frame%%03d.png "
        "(default: the scene's name, .png or .gif, in the current directory)",
    )
    add_scene_options(p)
    add_backend_options(p)
    add_quality_option(p)
    from cgpy.cli.retroarch import add_chain_options

    add_chain_options(p, rotation=True)
    p.set_defaults(handler=run)
    return p


class UsageError(Exception):
    pass


def build_scene(args: argparse.Namespace) -> Any:
    """The scene the inputs and the options describe."""
    from cgpy.runtime.host.params import TextureSpec
    from cgpy.runtime.host.scene import Scene, load_scene

    inputs = [str(i) for i in args.inputs]
    effect = is_effect(args)
    if len(inputs) == 1 and inputs[0].lower().endswith(".toml"):
        scene = load_scene(inputs[0])
    elif effect:
        scene = Scene(source=inputs[0])
    elif len(inputs) == 2 and not any(i.lower().endswith(".toml") for i in inputs):
        scene = Scene(vertex=inputs[0], fragment=inputs[1])
    else:
        raise UsageError("give either SCENE.toml or VERTEX.cg FRAGMENT.cg (or EFFECT.cgfx)")
    if getattr(args, "technique", None) is not None and not effect:
        raise UsageError("--technique names a technique of an effect (EFFECT.cgfx)")
    filt = args.filter
    wrap = getattr(args, "wrap", None)
    textures = {k: TextureSpec(v, filt or "linear", wrap or "repeat") for k, v in args.texture}
    camera = {
        "fov": args.fov, "near": args.near, "far": args.far, "eye": args.eye,
        "rotate_y": args.rotate_y, "rotate_x": args.rotate_x,
    }  # fmt: skip
    if args.fps is not None and args.fps <= 0:
        raise UsageError("--fps must be positive")
    scene = scene.with_overrides(
        vertex_entry=args.vertex_entry,
        fragment_entry=args.fragment_entry,
        geometry=getattr(args, "geometry", None),
        geometry_entry=getattr(args, "geometry_entry", None),
        tess_control=getattr(args, "tess_control", None),
        tess_control_entry=getattr(args, "tess_control_entry", None),
        tess_eval=getattr(args, "tess_eval", None),
        tess_eval_entry=getattr(args, "tess_eval_entry", None),
        mesh=args.mesh,
        size=args.size,
        clear=args.clear,
        camera=camera,
        state=dict(args.state),
        uniforms=dict(args.uniform),
        normalize=tuple(args.normalize),
        textures=textures,
        attributes=dict(args.attribute),
        frames=args.frames,
        spin=args.spin,
        orbit_light=args.orbit_light,
        fps=args.fps,
        filter=filt,
        wrap=wrap,
    )
    for key, value, reason in scene.camera.problems():
        option = f"--{key.replace('_', '-')}" if key != "center" else "camera.center ="
        raise UsageError(f"{option} {value}: {reason}")
    if not effect and (scene.vertex is None or scene.fragment is None):
        raise UsageError(f"{scene.source}: the scene names no 'vertex' and 'fragment' programs")
    if (scene.tess_control is None) != (scene.tess_eval is None):
        raise UsageError("--tess-control and --tess-eval go together")
    return scene


def interfaces_not_applied(args: argparse.Namespace, why: str) -> None:
    """W1411 on stderr for each ``--interface`` given to a command that does not apply it."""
    from cgpy.cli.options import interface_warnings

    for w in interface_warnings(args, [], why):
        print(w.render(), file=sys.stderr)


def is_effect(args: argparse.Namespace) -> bool:
    inputs = [str(i) for i in args.inputs]
    return len(inputs) == 1 and inputs[0].lower().endswith(EFFECT_SUFFIXES)


def compile_effect_plan(args: argparse.Namespace) -> Any:
    """The effect's technique, ready to draw (``cgpy.runtime.host.effect.plan_effect``); the
    effect's warnings go to stderr.  Errors carry the effect's sources, for the caret."""
    from cgpy.api import compile_effect
    from cgpy.cli.options import EFFECT_CONNECTS, defines
    from cgpy.runtime.host.effect import plan_effect

    compiled = compile_effect(
        str(args.inputs[0]), defines=defines(args), include_dirs=args.include_dirs
    )
    if compiled.diagnostics:
        print(compiled.render_diagnostics(), file=sys.stderr)
    interfaces_not_applied(args, EFFECT_CONNECTS)
    try:
        return plan_effect(compiled, args.technique)
    except CgError as e:
        raise CgError(e.diagnostics, e.sources or compiled.sources) from None


def compile_scene(scene: Any, args: argparse.Namespace) -> tuple[Any, Any]:
    """The scene's vertex and fragment programs, compiled with the command line's ``-D``/``-I``
    and ``--interface``; their warnings go to stderr (``cgpy run``, ``debug`` and ``export``
    share this)."""
    from cgpy.cli.options import defines, interface_warnings, interfaces
    from cgpy.runtime.host.params import compile_programs

    vertex, fragment, warnings = compile_programs(
        scene.vertex,
        scene.fragment,
        scene.vertex_entry,
        scene.fragment_entry,
        defines=defines(args),
        include_dirs=args.include_dirs,
        geometry_path=scene.geometry,
        geometry_entry=scene.geometry_entry,
        tess_paths=_tess_paths(scene),
        tess_entries=(scene.tess_control_entry, scene.tess_eval_entry),
        interfaces=interfaces(args),
    )
    for w in warnings:
        print(w, file=sys.stderr)
    programs = [p.compiled for p in (vertex, *vertex.between(), fragment) if p.compiled]
    for d in interface_warnings(args, programs):
        print(d.render(), file=sys.stderr)
    return vertex, fragment


def _tess_paths(scene: Any) -> tuple[str, str] | None:
    if scene.tess_control is None or scene.tess_eval is None:
        return None  # build_scene has refused one without the other
    return str(scene.tess_control), str(scene.tess_eval)


def default_output(args: argparse.Namespace, scene: Any) -> str:
    stem = Path(scene.source).stem if scene.source else Path(scene.fragment).stem
    return f"{stem}.gif" if scene.frames > 1 else f"{stem}.png"


def report_check(renderer: Any, output: str, inputs: list[str] | None = None) -> Any:
    """After ``cgpy run --check``: print the report and write the mask beside ``output``;
    with the run's ``inputs``, the ``cgpy debug`` command that traces the first NaN pixel."""
    if not renderer.reports:  # not in check mode (the GPU never is): no NumPy to import
        return None
    from cgpy.runtime.assets.images import write_png
    from cgpy.runtime.nonfinite import first_pixel, mask_path, merge

    report = merge(renderer.reports)
    if report is None:
        return None
    path = mask_path(output)
    write_png(path, report.mask_image())
    print(report.summary())
    print(f"wrote {path} (NaN red, +Inf yellow, -Inf blue, finite grey)")
    first = first_pixel(renderer.reports) if inputs else None
    if first is not None and inputs:
        from cgpy.tools.debug.command import debug_command

        frame, x, y = first
        print("trace the first one (with the same options): " + debug_command(inputs, x, y, frame))
    return report


def run(args: argparse.Namespace) -> int:
    from cgpy.cli.options import (
        CHAIN_BINDS_NONE,
        flag_diagnostics,
        flag_words,
        render_error,
        render_options,
    )
    from cgpy.cli.retroarch import is_chain, run_chain
    from cgpy.runtime.backend import open_renderer
    from cgpy.runtime.host.animation import output_kind, progress, write_frames
    from cgpy.runtime.host.params import render_warnings

    if is_chain(args):
        interfaces_not_applied(args, CHAIN_BINDS_NONE)
        return run_chain(args)
    if getattr(args, "input", None) is not None:
        print("cgpy run: error: --input is for a RetroArch preset (.cgp) or shader (.cg)",
              file=sys.stderr)
        return 2
    try:
        scene = build_scene(args)
    except UsageError as e:
        print(f"cgpy run: error: {e}", file=sys.stderr)
        return 2
    except CgError as e:
        print(render_error(e), file=sys.stderr)
        return 1
    options = render_options(args)
    problem = options.conflict()
    if problem:
        print(f"cgpy run: error: {flag_words(problem)}", file=sys.stderr)
        return 2
    output = args.output or default_output(args, scene)
    renderer = None
    plan = None
    try:
        output_kind(output, scene.frames)
        if is_effect(args):
            plan = compile_effect_plan(args)
            vertex = fragment = None
        else:
            vertex, fragment = compile_scene(scene, args)
        renderer = open_renderer(
            options,
            scene,
            vertex,
            fragment,
            tell=lambda message: print(f"cgpy run: {flag_words(message)}", file=sys.stderr),
            effect=plan,
        )
        if renderer.warnings:
            warnings = flag_diagnostics(renderer.warnings)
            if plan is not None:
                shown = "\n".join(w.render(plan.compiled.sources) for w in warnings)
            else:
                assert vertex is not None and fragment is not None
                shown = render_warnings((vertex, fragment), warnings)
            print(shown, file=sys.stderr)
        images = [  # Pixels: the GPU's read-back needs no NumPy
            renderer.render_pixels(frame)
            for frame in progress(renderer.frames(), scene.frames, "rendering", True)
        ]
        written = write_frames(output, images, scene.fps)
        report_check(renderer, output, [str(i) for i in args.inputs])
    except CgError as e:
        if plan is not None and e.sources is None:
            e = CgError(e.diagnostics, plan.compiled.sources)
        print(render_error(e), file=sys.stderr)
        return 1
    finally:
        if renderer is not None:
            renderer.release()
    w, h = scene.size
    what = written[0] if len(written) == 1 else f"{written[0]} ... {written[-1]}"
    print(f"wrote {what} ({w}x{h}, {scene.frames} frame{'s' if scene.frames != 1 else ''})")
    return 0


def main(argv: list[str] | None = None) -> int:
    """``python -m cgpy.cli.run``: the subcommand on its own (for tests and benchmarks)."""
    parser = argparse.ArgumentParser(prog="cgpy")
    sub = parser.add_subparsers(dest="command", required=True)
    add_parser(sub)
    args = parser.parse_args(argv)
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
