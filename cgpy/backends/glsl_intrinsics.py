"""Cg standard-library calls in GLSL, spelled by ``cgpy.intrinsics.INTRINSICS[name].glsl``.

The table gives a format string over the argument texts or a function of (texts, overload).
If a spelling uses an argument more than once and that argument is not a cheap pure
expression, the call is wrapped in a generated function so the argument is evaluated once.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from cgpy import intrinsics
from cgpy.backends import glsl_helpers as H
from cgpy.backends.glsl_helpers import GlslBackendError
from cgpy.backends.glsl_names import safe
from cgpy.ir import nodes as N
from cgpy.ir.types import VOID

if TYPE_CHECKING:
    from cgpy.backends.glsl_expr import ExprWriter


def find_overload(e: N.IntrinsicCall) -> intrinsics.Overload:
    """The table's overload with the call's parameter types (or one made from the call)."""
    finder = getattr(intrinsics, "find_overload", None)
    if finder is not None:
        try:
            return finder(e.name, tuple(e.param_types))
        except KeyError:
            pass
    return intrinsics.Overload(e.name, tuple(e.param_types), e.type)


def entry_of(name: str) -> intrinsics.Intrinsic:
    entry = intrinsics.INTRINSICS.get(name)
    if entry is None:
        raise GlslBackendError(f"intrinsic {name!r} has no entry in cgpy.intrinsics.INTRINSICS")
    return entry


def spell(entry: intrinsics.Intrinsic, args: list[str], ov: intrinsics.Overload) -> str:
    if callable(entry.glsl):
        return entry.glsl(args, ov)
    return entry.glsl.format(*args)


def helper_texts(e: N.IntrinsicCall) -> dict[str, str]:
    entry = entry_of(e.name)
    if entry.glsl_helpers is None:
        return {}
    return entry.glsl_helpers(find_overload(e))


def intrinsic_call(w: ExprWriter, e: N.IntrinsicCall) -> str:
    from cgpy.backends.glsl_expr import atomic, is_simple

    entry = entry_of(e.name)
    ov = find_overload(e)
    for key, text in helper_texts(e).items():
        w.helpers.add_keyed(key, text)
    outs = ov.out_params
    args = [w.out_arg(a) if i in outs else w.expr(a) for i, a in enumerate(e.args)]
    probe = spell(entry, [f"cg_ph{i}_" for i in range(len(args))], ov)
    repeated = [i for i in range(len(args)) if len(re.findall(rf"\bcg_ph{i}_\b", probe)) > 1]
    if all(is_simple(e.args[i]) for i in repeated):
        return atomic(spell(entry, args, ov))
    tags = "_".join(w.tag(t) for t in e.param_types)
    name = safe(f"intr_{e.name}_{tags}")
    name = name if name.startswith("cg_") else "cg_" + name
    if not w.helpers.has(name):
        params = [
            ("out " if i in outs else "") + w.types.decl(t, f"a{i}")
            for i, t in enumerate(e.param_types)
        ]
        inner = spell(entry, [f"a{i}" for i in range(len(args))], ov)
        body = [f"{inner};"] if e.type == VOID else [f"return {inner};"]
        w.helpers.add(name, H.function(w.types, e.type, name, params, body))
    return f"{name}({', '.join(args)})"
