"""``cgpy compile FILE``: check a Cg program and print (or write) its GLSL or NumPy source."""

from __future__ import annotations

import argparse
import sys

from cgpy.backends.glsl.targets import TARGETS
from cgpy.cli.options import add_compiler_options, defines
from cgpy.core.files import write_atomically


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("compile", help="compile a Cg program to GLSL (or NumPy source)")
    p.add_argument("file", help="the .cg file")
    p.add_argument("--entry", default="main", help="entry function (default: main)")
    p.add_argument(
        "--stage",
        choices=["vertex", "fragment"],
        help="vertex or fragment (inferred from the entry's outputs when clear)",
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
    p.add_argument("--werror", action="store_true", help="treat warnings as errors")
    add_compiler_options(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    import cgpy

    program = cgpy.compile(
        args.file,
        entry=args.entry,
        stage=args.stage,
        defines=defines(args),
        include_dirs=args.include_dirs,
        werror=args.werror,
    )
    if program.diagnostics:
        print(program.render_diagnostics(), file=sys.stderr)
    if args.target == "numpy":
        text = program.numpy_source
    else:
        text = program.glsl_output(args.target).text
    if args.output:
        write_atomically(args.output, text)
    else:
        sys.stdout.write(text)
    return 0
