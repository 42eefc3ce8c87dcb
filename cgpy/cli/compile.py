"""``cgpy compile FILE...``: check Cg programs and print (or write) their GLSL or NumPy source.

In a CgFX effect (``.cgfx``), ``--technique``/``--pass``/``--stage`` choose the program that
a pass compiles (``cgpy.cli.effect``); ``--entry NAME --stage S`` compiles any function of it.

One file prints to standard output (or ``-o OUT``); several files, or ``-`` for a list of paths
on standard input, are compiled in one process into ``--out-dir DIR`` (``cgpy.cli.batch``),
each for every ``--entry`` given, in ``-j N`` worker processes.
"""

from __future__ import annotations

import argparse
import sys

from cgpy.backends.glsl.targets import TARGETS
from cgpy.cli.effect import add_effect_options, compile_effect_program, is_effect_request
from cgpy.cli.options import (
    EFFECT_CONNECTS,
    add_compiler_options,
    add_interface_option,
    defines,
    interface_warnings,
    interfaces,
    render_error,
)
from cgpy.core.diagnostics import CgError, Diagnostic, DiagnosticBag
from cgpy.core.files import write_atomically

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time

if TYPE_CHECKING:
    from cgpy.api import ParseCache
    from cgpy.cli.batch import Outcome

# cgpy.cli.batch (with pathlib) is imported by the batch alone: one file's compile needs neither


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("compile", help="compile Cg programs to GLSL (or NumPy source)")
    p.add_argument(
        "files",
        nargs="+",
        metavar="FILE",
        help="the .cg file; several files (or '-': a list of paths on standard input, one a "
        "line) are compiled in one process into --out-dir",
    )
    p.add_argument(
        "--entry",
        action="append",
        help="entry function (default: main; in a .cgfx effect, the program that --technique "
        "and --pass choose); given more than once, with --out-dir, each file is compiled for "
        "each entry (main_vertex and main_fragment: FILE.vert and FILE.frag), from one parse",
    )
    p.add_argument(
        "--stage",
        choices=["vertex", "fragment", "geometry", "tess-control", "tess-eval"],
        help="the entry's stage (inferred from its outputs when clear, and from the words "
        "before its return type: TRIANGLE is a geometry program, gp5tcp/gp5tep tessellation)",
    )
    p.add_argument(
        "--target",
        choices=[*TARGETS, "numpy"],
        default="glsl",
        help="what to emit: glsl (GLSL 330 core, the default), glsl-es (GLSL ES 3.00, WebGL2), "
        "glsl-compat (GLSL 1.20: attribute/varying, gl_FragColor), glsl-vulkan (Vulkan GLSL "
        "450), or numpy (the CPU backend's Python source)",
    )
    p.add_argument("-o", "--output", metavar="OUT", help="write here instead of standard output")
    p.add_argument(
        "--out-dir",
        metavar="DIR",
        help="write each program's output here: DIR/NAME.vert or DIR/NAME.frag by stage "
        "for every GLSL target (DIR/NAME.py for --target numpy), NAME being the file's name "
        "without .cg",
    )
    p.add_argument(
        "-j",
        "--jobs",
        type=_jobs,
        metavar="N",
        help="with several files: compile them in N worker processes (default: one per CPU "
        "for four files or more; 1: in this process); the outputs and the report are the same",
    )
    p.add_argument("--werror", action="store_true", help="treat warnings as errors")
    p.add_argument(
        "-posinv",
        action="store_true",
        help="cgc's position-invariant vertex program (arbvp1's PosInv): no GLSL profile has it, "
        "so it is ignored with a warning, as cgc ignores it for glslv",
    )
    # cgc's language option, which argparse would read as `-o glsl` (an output file "glsl")
    p.add_argument("-oglsl", action="store_true", help=argparse.SUPPRESS)
    add_effect_options(p)
    add_compiler_options(p)
    add_interface_option(p)
    p.set_defaults(handler=run, parser=p, short_lived=_one_file)


def _is_batch(args: argparse.Namespace) -> bool:
    return args.out_dir is not None or len(args.files) > 1 or args.files == ["-"]


def _one_file(args: argparse.Namespace) -> bool:
    """One program's compile: a short job, which ``cgpy`` runs with the collector paused
    (``cli.main.console``); a batch runs with it, as it compiles file after file."""
    return not _is_batch(args)


def _jobs(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"a number of processes, 1 or more: {text!r}")
    return n


def _compile(
    args: argparse.Namespace,
    path: str,
    entry: str | None = None,
    parse_cache: ParseCache | None = None,
) -> tuple[str, str, str]:
    """The output text, the stage and the rendered warnings of one program (``entry``: the
    only ``--entry``, or main)."""
    import cgpy.api

    if entry is None:
        entry = args.entry[0] if args.entry else None
    if is_effect_request(args, path):
        program, warnings = compile_effect_program(args, path)
        unapplied = interface_warnings(args, [], EFFECT_CONNECTS)
    else:
        program = cgpy.api.compile(
            path,
            entry=entry or "main",
            stage=args.stage,
            defines=defines(args),
            include_dirs=args.include_dirs,
            werror=args.werror,
            interfaces=interfaces(args),
            parse_cache=parse_cache,
        )
        warnings = program.render_diagnostics()
        unapplied = interface_warnings(args, [program])
    unapplied += _unapplied_cgc_options(args)
    if any(d.is_error for d in unapplied):  # --werror
        raise CgError(unapplied)
    if unapplied:
        warnings = "\n".join(w for w in [warnings, *(d.render() for d in unapplied)] if w)
    if args.target == "numpy":
        text = program.numpy_source
    else:
        text = program.glsl_output(args.target).text
    return text, program.stage.value, warnings


def _unapplied_cgc_options(args: argparse.Namespace) -> list[Diagnostic]:
    """W1410 for ``-posinv``: cgc 3.1 gives glslv and glslf ``warning C6504: Unknown profile
    option 'PosInv' ignored`` and writes the same GLSL (the position the program computes, no
    ftransform, no ``invariant``); the NumPy target has no fixed-function transform either."""
    bag = DiagnosticBag(werror=args.werror)
    if args.posinv:
        bag.warning(
            "W1410",
            "-posinv is not applied: it is arbvp1's option (PosInv), which cgc ignores for "
            "glslv (C6504: unknown profile option 'PosInv'), and cgpy for every --target",
            None,
            "the program's POSITION is the one it computes; a CgFX effect's "
            'compile arbvp1 "-posinv" is W3402',
        )
    return bag.items


def _suffix(args: argparse.Namespace, stage: str) -> str:
    from cgpy.cli.batch import STAGE_SUFFIX

    return ".py" if args.target == "numpy" else STAGE_SUFFIX[stage]


def _compile_file(args: argparse.Namespace, path: str) -> list[Outcome]:
    """Every ``--entry`` of one file (main where none is given), from one parse."""
    from cgpy.api import ParseCache
    from cgpy.cli.batch import outcome_of

    cache = ParseCache()  # one file's: its entries share a parse; a later file's text differs

    def one(entry: str | None) -> Outcome:
        return outcome_of(path, lambda: _compile(args, path, entry, cache), render_error)

    return [one(entry) for entry in dict.fromkeys(args.entry or [None])]  # each name once


def run(args: argparse.Namespace) -> int:
    if args.oglsl:
        args.parser.error(
            "-oglsl is cgc's option to read the source as OpenGL's GLSL, which cgpy does not "
            "take (cgpy reads Cg); for an output file named glsl, write -o glsl"
        )
    batch = _is_batch(args)
    if not batch and args.entry and len(args.entry) > 1:
        args.parser.error("several --entry names need --out-dir DIR for their outputs")
    if not batch:
        text, _, warnings = _compile(args, args.files[0])
        if warnings:
            print(warnings, file=sys.stderr)
        if args.output:
            write_atomically(args.output, text)
        else:
            sys.stdout.write(text)
        return 0
    if args.output:
        args.parser.error("-o names one output; with several files use --out-dir DIR")
    if args.out_dir is None:
        args.parser.error("several files need --out-dir DIR for their outputs")
    from pathlib import Path

    from cgpy.cli.batch import compile_batch, expand_inputs, worker_count

    paths = expand_inputs(args.files)
    if not paths:
        args.parser.error("no files to compile (the list on standard input is empty)")
    workers = worker_count(args.jobs, len(paths))
    if workers > 1:  # the workers fork from here: they start with the compiler imported
        import cgpy.api  # noqa: F401
        import cgpy.backends.glsl.writer  # noqa: F401
        import cgpy.frontend.parser  # noqa: F401
        import cgpy.sema.checker  # noqa: F401
    result = compile_batch(
        paths,
        Path(args.out_dir),
        lambda path: _compile_file(args, path),
        lambda text: print(text, file=sys.stderr),
        lambda stage: _suffix(args, stage),
        render_error,
        workers,
    )
    return result.exit_code
