"""What ``cgpy compile`` and ``cgpy inspect`` do with a CgFX effect (``.cgfx``).

``is_effect_request`` says when a command means the effect rather than one program in it;
``compile_effect_program`` picks the program a technique's pass compiles; ``describe`` is the
effect as ``cgpy inspect --json`` prints it, and ``print_effect`` as a table.
"""

from __future__ import annotations

import argparse
import sys

from cgpy.cli.options import defines
from cgpy.core.diagnostics import CgError, DiagnosticBag

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Any

EFFECT_SUFFIXES = (".cgfx", ".fx")


def add_effect_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--technique",
        metavar="NAME",
        help="(a .cgfx effect) the technique whose program to take (default: the first that "
        "validates)",
    )
    p.add_argument(
        "--pass",
        dest="pass_",
        metavar="P",
        help="(a .cgfx effect) the technique's pass, by name or number from 0 (default: 0)",
    )


def is_effect_request(args: argparse.Namespace, path: str) -> bool:
    """An effect's technique and pass choose the program (not ``--entry``)."""
    if args.technique is not None or args.pass_ is not None:
        return True
    return args.entry is None and path.lower().endswith(EFFECT_SUFFIXES)


def compile_effect_program(args: argparse.Namespace, path: str):
    """The program that ``--technique``/``--pass``/``--stage`` choose, with the effect's
    warnings and, where the technique does not validate on the runtime, a note saying why."""
    import cgpy.api

    effect = cgpy.api.compile_effect(
        path, defines=defines(args), include_dirs=args.include_dirs, werror=args.werror
    )
    technique = effect.choose_technique(args.technique)
    _, statement, program = effect.choose_program(technique, args.pass_, args.stage)
    warnings = [effect.render_diagnostics()] if effect.diagnostics else []
    if not technique.valid:
        bag = DiagnosticBag(werror=args.werror)
        bag.warning(
            "W1200",
            f"technique '{technique.name}' does not validate on the Cg runtime (Mesa); "
            f"cgpy compiles '{statement.entry}' anyway",
            technique.span,
            *technique.problems[:4],
        )
        if bag.has_errors:
            raise CgError(bag.items, effect.sources)
        warnings.extend(d.render(effect.sources) for d in bag.items)
    if program.diagnostics:
        warnings.append(program.render_diagnostics())
    return program, "\n".join(w for w in warnings if w)


def _value(v: Any) -> Any:
    return list(v) if isinstance(v, tuple) else v


def _annotations(items) -> list[dict[str, Any]]:
    return [
        {"name": a.name, "type": a.type, "value": _value(a.value), "text": a.text} for a in items
    ]


def _states(items) -> list[dict[str, Any]]:
    out = []
    for s in items:
        entry: dict[str, Any] = {
            "name": s.canonical or s.name,
            "written": s.name,
            "index": s.index,
            "type": s.type,
            "text": s.value.text,
            "value": _value(s.value.value),
        }
        if s.value.enumerants:
            entry["enumerants"] = list(s.value.enumerants)
        if s.value.parameters:
            entry["parameters"] = list(s.value.parameters)
        if s.value.resource:
            entry["resource"] = s.value.resource
        if s.value.program_ref:
            entry["program_array"] = s.value.program_ref
        out.append(entry)
    return out


def _program(statement) -> dict[str, Any]:
    return {
        "stage": statement.stage.value,
        "profile": statement.profile,
        "runtime_profile": statement.resolved_profile,
        "entry": statement.entry,
        "options": list(statement.options),
        "option_words": list(statement.option_words),
        "profile_options": list(statement.profile_options),
        "args": [
            {
                "text": a.text,
                "binds": a.binds,
                "parameters": list(a.parameters),
                "value": _value(a.value),
            }
            for a in statement.args
        ],
    }


def describe(compiled) -> dict[str, Any]:
    """The effect as JSON-ready data: parameters, techniques, passes, programs, states."""
    from cgpy.api import pass_statements

    effect = compiled.effect
    parameters = []
    for p in effect.parameters:
        entry: dict[str, Any] = {
            "name": p.name,
            "type": p.type,
            "dims": list(p.dims),
            "semantic": p.semantic,
            "default": _value(p.default),
            "annotations": _annotations(p.annotations),
        }
        connected = compiled.connections.get(p.name)
        if connected is not None:  # an interface parameter: the instances connected to it
            entry["connected"] = [connected] if isinstance(connected, str) else list(connected)
        if p.sampler_state is not None:
            entry["sampler_state"] = {
                "texture": p.sampler_state.texture,
                "states": _states(p.sampler_state.states),
            }
        parameters.append(entry)
    techniques = []
    for t in effect.techniques:
        passes = []
        for i, p in enumerate(t.passes):
            passes.append(
                {
                    "name": p.name,
                    "index": i,
                    "annotations": _annotations(p.annotations),
                    "programs": [_program(s) for s in pass_statements(effect, p)],
                    "states": _states(p.render_states),
                }
            )
        techniques.append(
            {
                "name": t.name,
                "valid": t.valid,
                "problems": list(t.problems),
                "annotations": _annotations(t.annotations),
                "passes": passes,
            }
        )
    return {
        "file": compiled.path,
        "kind": "effect",
        "parameters": parameters,
        "techniques": techniques,
    }


def print_effect(info: dict[str, Any]) -> None:
    valid = sum(t["valid"] for t in info["techniques"])
    print(
        f"{info['file']}: CgFX effect, {len(info['techniques'])} technique(s), {valid} valid "
        "on the Cg runtime (Mesa)"
    )
    print("parameters:")
    rows: list[tuple[str, ...]] = [("name", "type", "semantic", "default", "annotations")]
    for p in info["parameters"]:
        dims = "".join(f"[{d}]" for d in p["dims"])
        notes = "; ".join(f"{a['name']}={a['text']}" for a in p["annotations"])
        if "sampler_state" in p:
            states = ", ".join(f"{s['name']}={s['text']}" for s in p["sampler_state"]["states"])
            notes = "; ".join(x for x in (notes, f"sampler_state {{ {states} }}") if x)
        default = p["default"]
        if "connected" in p:
            notes = "; ".join(x for x in (f"connected: {', '.join(p['connected'])}", notes) if x)
            dims = f"[{len(p['connected'])}]" if p["dims"] else dims
        rows.append(
            (
                p["name"],
                p["type"] + dims,
                p["semantic"] or "",
                "" if default is None else str(default),
                notes,
            )
        )
    _table(rows, "  ")
    for t in info["techniques"]:
        verdict = "valid" if t["valid"] else "invalid: " + "; ".join(t["problems"])
        print(f"technique {t['name'] or '(unnamed)'}: {verdict}")
        for a in t["annotations"]:
            print(f"  annotation {a['type']} {a['name']} = {a['text']}")
        for p in t["passes"]:
            print(f"  pass {p['name'] or p['index']}:")
            for prog in p["programs"]:
                args = ", ".join(
                    a["text"] + (f" -> {a['binds']}" if a["binds"] else "") for a in prog["args"]
                )
                print(f"    {prog['stage']:<9} {prog['profile']:<7} {prog['entry']}({args})")
            for s in p["states"]:
                index = f"[{s['index']}]" if s["index"] is not None else ""
                print(f"    state {s['name']}{index} = {s['text']}")


def _table(rows: list[tuple[str, ...]], indent: str) -> None:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    for r in rows:
        print(indent + "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip())


def run_inspect(args: argparse.Namespace) -> int:
    import json

    import cgpy.api

    compiled = cgpy.api.compile_effect(
        args.file, defines=defines(args), include_dirs=args.include_dirs
    )
    if compiled.diagnostics:
        print(compiled.render_diagnostics(), file=sys.stderr)
    info = describe(compiled)
    if args.json:
        json.dump(info, sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        print_effect(info)
    return 0
