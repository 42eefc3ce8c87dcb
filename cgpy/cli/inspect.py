"""``cgpy inspect FILE``: the entry's parameters, as the Cg runtime's reflection would list them.

A CgFX effect (``.cgfx``, unless ``--entry`` names one of its programs) lists its techniques,
passes, programs, states and parameters instead (``cgpy.cli.effect``).
"""

from __future__ import annotations

import argparse
import json
import sys

from cgpy.cli.effect import EFFECT_SUFFIXES, run_inspect
from cgpy.cli.options import (
    EFFECT_CONNECTS,
    add_compiler_options,
    add_interface_option,
    defines,
    interface_warnings,
    interfaces,
)


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("inspect", help="list a Cg program's parameters")
    p.add_argument("file", help="the .cg file, or a .cgfx effect")
    p.add_argument(
        "--entry",
        help="entry function (default: main; in a .cgfx effect, the effect is listed unless "
        "--entry names one of its programs)",
    )
    p.add_argument(
        "--stage", choices=["vertex", "fragment", "geometry", "tess-control", "tess-eval"]
    )
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    add_compiler_options(p)
    add_interface_option(p)
    p.set_defaults(handler=run)


def describe(program) -> dict:
    params = []
    reflection = program.reflection  # names and locations in the default target's GLSL
    for v in program.parameters:
        slot = reflection.slot(v)
        params.append(
            {
                "name": v.cg_name,
                "type": str(v.type),
                "direction": v.direction.value,
                "variability": v.variability.value,
                "semantic": v.semantic,
                "binding": v.binding,
                "default": list(v.default) if v.default is not None else None,
                "glsl_name": slot.glsl_name if slot is not None and slot.glsl_name else None,
                "location": slot.location if slot is not None else None,
            }
        )
    pragmas = [
        {"name": p.name, "label": p.label, "default": p.default, "minimum": p.minimum,
         "maximum": p.maximum, "step": p.step}
        for p in program.pragma_parameters
    ]  # fmt: skip
    interfaces = [
        {"name": b.name, "interface": b.interface,
         "bound": list(b.bound) if isinstance(b.bound, tuple) else b.bound}
        for b in program.ir.interface_bindings
    ]  # fmt: skip
    return {
        "file": program.path,
        "entry": program.entry,
        "stage": program.stage.value,
        "parameters": params,
        "pragma_parameters": pragmas,
        "interfaces": interfaces,
    }


def run(args: argparse.Namespace) -> int:
    import cgpy

    if args.entry is None and args.file.lower().endswith(EFFECT_SUFFIXES):
        for w in interface_warnings(args, [], EFFECT_CONNECTS):
            print(w.render(), file=sys.stderr)
        return run_inspect(args)
    program = cgpy.compile(
        args.file,
        entry=args.entry or "main",
        stage=args.stage,
        defines=defines(args),
        include_dirs=args.include_dirs,
        interfaces=interfaces(args),
    )
    if program.diagnostics:
        print(program.render_diagnostics(), file=sys.stderr)
    for w in interface_warnings(args, [program]):
        print(w.render(), file=sys.stderr)
    info = describe(program)
    if args.json:
        json.dump(info, sys.stdout, indent=2)
        sys.stdout.write("\n")
        return 0
    print(f"{info['file']}: {info['stage']} program '{info['entry']}'")
    head = ("name", "type", "dir", "variability", "semantic", "default", "glsl", "loc")
    rows = [head]
    for p in info["parameters"]:
        default = ",".join(f"{x:g}" for x in p["default"]) if p["default"] else ""
        rows.append(
            (
                p["name"],
                p["type"],
                p["direction"],
                p["variability"],
                p["semantic"] or "",
                default,
                p["glsl_name"] or "",
                "" if p["location"] is None else str(p["location"]),
            )
        )
    widths = [max(len(r[i]) for r in rows) for i in range(len(head))]
    for r in rows:
        print("  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip())
    if info["interfaces"]:
        # interface-typed uniforms: the struct each is bound to (its members are listed above)
        print("interfaces:")
        for i in info["interfaces"]:
            bound = i["bound"]
            text = (", ".join(bound) if isinstance(bound, list) else bound) or (
                "nothing bound: it holds no data"
            )
            print(f"  {i['name']}  {i['interface']}  -> {text}")
    if info["pragma_parameters"]:
        # RetroArch's '#pragma parameter' lines: the uniform of that name starts at the default
        print("#pragma parameter (RetroArch):")
        pragma_head = ("name", "label", "default", "min", "max", "step")
        pragma_rows: list[tuple[str, ...]] = [pragma_head] + [
            (p["name"], p["label"], *(f"{p[k]:g}" for k in ("default", "minimum", "maximum",
                                                            "step")))
            for p in info["pragma_parameters"]
        ]
        widths = [max(len(r[i]) for r in pragma_rows) for i in range(len(pragma_head))]
        for row in pragma_rows:
            print("  " + "  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip())
    return 0
