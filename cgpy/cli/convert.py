"""``cgpy convert PRESET.cgp|SHADER.cg --to glsl-retroarch|slang -o DIR``: a Cg preset or
shader as RetroArch GLSL (``.glslp`` + ``.glsl``) or slang (``.slangp`` + ``.slang``) files,
written by ``cgpy.formats.retroarch.convert``; nothing is written unless every pass converts."""

from __future__ import annotations

import argparse
import sys

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import SourceRegistry


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "convert",
        help="convert a RetroArch Cg preset or shader to RetroArch GLSL or slang",
        description="Convert a .cgp preset (every pass, its LUTs and parameters) or one .cg "
        "shader to the files RetroArch's GLSL driver (--to glsl-retroarch) or its slang "
        "drivers (--to slang: Vulkan, D3D, Metal, GL core) load.",
    )
    p.add_argument("source", metavar="PRESET.cgp|SHADER.cg")
    p.add_argument("--to", required=True, choices=["glsl-retroarch", "slang"])
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="the output folder")
    p.add_argument("--werror", action="store_true", help="treat warnings as errors")
    p.add_argument("--arithmetic", choices=("arbfp1", "gp5", "glsl"), default="arbfp1",
                   help="whose division and square root the converted passes compute: arbfp1 "
                   "(default: as RetroArch's Cg driver on Mesa and cgpy run), gp5, or glsl "
                   "(x / y, as cgc's GLSL profiles write it)")
    p.set_defaults(handler=run, parser=p)


def run(args: argparse.Namespace) -> int:
    from cgpy.formats.retroarch.convert import convert, write_output

    bag = DiagnosticBag(werror=args.werror)
    sources = SourceRegistry()
    result = convert(args.source, args.to, bag, sources, args.arithmetic)
    if bag.items:
        print(bag.render(sources), file=sys.stderr)
    if bag.has_errors:  # --werror
        return 1
    for path in write_output(result, args.output):
        print(path)
    return 0
