"""Cg standard-library calls in GLSL, spelled by the intrinsics table (``cgpy.stdlib.table``).

The spelling comes from the entry of the overload sema recorded on the call (``overload``).

The table spells a call from its argument texts and names the helper functions the spelling
needs.  If a spelling uses an argument more than once and that argument is not a cheap pure
expression, the call is wrapped in a generated function so the argument is evaluated once.
Arguments made of constants only keep their literal text everywhere (GLSL wants texel offsets
constant).
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from cgpy.backends.glsl import helpers as H
from cgpy.backends.glsl.analysis import atomic, call_text, is_simple
from cgpy.backends.glsl.helpers import GlslBackendError
from cgpy.ir import nodes as N
from cgpy.ir.types import VOID
from cgpy.ir.walk import walk
from cgpy.stdlib.records import Intrinsic, Overload, overload_of

if TYPE_CHECKING:
    from cgpy.backends.glsl.expr import ExprWriter


def find_overload(e: N.IntrinsicCall) -> Overload:
    """The overload sema chose for the call, as it recorded it in the IR (no lookup)."""
    return overload_of(e)


def entry_of(ov: Overload) -> Intrinsic:
    if ov.intrinsic is None:
        raise GlslBackendError(f"intrinsic {ov} has no entry in cgpy.stdlib.table.INTRINSICS")
    return ov.intrinsic


def spell(ov: Overload, args: list[str]) -> str:
    glsl = entry_of(ov).glsl
    return glsl.format(*args) if isinstance(glsl, str) else glsl(args, ov)


def helper_texts(ov: Overload, args: list[str]) -> dict[str, str]:
    helpers = entry_of(ov).glsl_helpers
    return helpers(ov, args) if helpers is not None else {}


def is_constant(e: N.Expr) -> bool:
    """Built from literals only (no variable, call or assignment inside)."""
    return not any(
        isinstance(n, (N.VarRef, N.Call, N.Assign, N.IncDec, N.IntrinsicCall)) for n in walk(e)
    )


def probe_args(w: ExprWriter, e: N.IntrinsicCall, stand_in: str) -> list[str]:
    """Argument texts with ``stand_in.format(i)`` for every non-constant argument."""
    return [w.expr(a) if is_constant(a) else stand_in.format(i) for i, a in enumerate(e.args)]


def intrinsic_call(w: ExprWriter, e: N.IntrinsicCall) -> str:
    ov = find_overload(e)
    entry_of(ov)
    outs = ov.out_params
    directions = [N.Direction.OUT if i in outs else N.Direction.IN for i in range(len(e.args))]
    if w.needs_write_back(directions, e.args):

        def spell_inner(xs: list[str]) -> str:
            for key, text in helper_texts(ov, xs).items():
                w.helpers.add_keyed(key, text)
            return spell(ov, xs)

        return w.write_back_call(directions, list(e.param_types), e.type, e.args, spell_inner)
    args = [w.out_arg(a) if i in outs else w.expr(a) for i, a in enumerate(e.args)]
    probe = spell(ov, probe_args(w, e, "cg_ph{}_"))
    repeated = [i for i in range(len(args)) if len(re.findall(rf"\bcg_ph{i}_\b", probe)) > 1]
    if all(is_simple(e.args[i]) for i in repeated):
        for key, text in helper_texts(ov, args).items():
            w.helpers.add_keyed(key, text)
        return atomic(spell(ov, args))
    tags = "_".join(w.tag(t) for t in e.param_types)
    name = f"cg_intr_{e.name}_{tags}"
    inner_args = probe_args(w, e, "a{}")
    for key, text in helper_texts(ov, inner_args).items():
        w.helpers.add_keyed(key, text)
    if not w.helpers.has(name):
        params = [
            ("out " if i in outs else "") + w.types.decl(t, f"a{i}")
            for i, t in enumerate(e.param_types)
        ]
        inner = spell(ov, inner_args)
        body = [f"{inner};"] if e.type == VOID else [f"return {inner};"]
        w.helpers.add(name, H.function(w.types, e.type, name, params, body))
    return call_text(name, args)
