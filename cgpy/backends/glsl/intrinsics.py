"""Cg standard-library calls in GLSL, spelled by the intrinsics table (``cgpy.stdlib.table``).

The spelling comes from the entry of the overload sema recorded on the call (``overload``).

The table spells a call from its argument texts and names the helper functions the spelling
needs.  If a spelling uses an argument more than once and that argument is not a cheap pure
expression, the call is wrapped in a generated function so the argument is evaluated once.
Arguments made of constants only keep their literal text everywhere (GLSL wants texel offsets
constant).  A target may replace an intrinsic's spelling (``Target.spellings``); a spelling that
calls a GLSL function the target lacks is an E2901 error at the call.
"""

from __future__ import annotations

import re

from cgpy.backends.glsl import helpers as H
from cgpy.backends.glsl.analysis import atomic, call_text, is_constant, is_simple
from cgpy.backends.glsl.context import ExprWriting, unsupported
from cgpy.backends.glsl.helpers import GlslBackendError
from cgpy.backends.glsl.targets import DEFAULT, Target
from cgpy.ir import nodes as N
from cgpy.ir.types import VOID
from cgpy.ir.walk import child_list as children
from cgpy.stdlib.records import Intrinsic, Overload, overload_of

_CALLED = re.compile(r"\b([A-Za-z_]\w*)\s*\(")


def find_overload(e: N.IntrinsicCall) -> Overload:
    """The overload sema chose for the call, as it recorded it in the IR (no lookup)."""
    return overload_of(e)


def entry_of(ov: Overload) -> Intrinsic:
    if ov.intrinsic is None:
        raise GlslBackendError(f"intrinsic {ov} has no entry in cgpy.stdlib.table.INTRINSICS")
    return ov.intrinsic


def spell(ov: Overload, args: list[str], target: Target = DEFAULT) -> str:
    own = target.spelling(ov.name)
    if own is not None:
        return own.spell(args, ov)
    glsl = entry_of(ov).glsl
    return glsl.format(*args) if isinstance(glsl, str) else glsl(args, ov)


def helper_texts(
    ov: Overload, args: list[str], target: Target = DEFAULT
) -> dict[str, str]:
    own = target.spelling(ov.name)
    if own is not None:
        return own.helpers(ov, args)
    helpers = entry_of(ov).glsl_helpers
    return helpers(ov, args) if helpers is not None else {}


_HEAD = re.compile(r"[A-Za-z_]\w*\(")
#: per spelling template, whether it is call-shaped (``_call_shaped``)
_SHAPED: dict[str, bool] = {}


#: a ``str.format`` template's pieces: an escaped brace, a field, a lone brace
_TEMPLATE_PIECE = re.compile(r"\{\{|\}\}|\{([^{}]*)\}|[{}]")


def _marked(template: str) -> str | None:
    """``template`` as ``str.format`` reads it, with a NUL for each argument; None for a
    template with a field other than a plain one (``{}``, ``{0}``) or a lone brace."""
    if "\0" in template:
        return None
    out: list[str] = []
    pos = 0
    for m in _TEMPLATE_PIECE.finditer(template):
        out.append(template[pos : m.start()])
        piece, field = m.group(), m.group(1)
        if piece in ("{{", "}}"):
            out.append(piece[0])
        elif field is not None and (field == "" or field.isdigit()):
            out.append("\0")
        else:
            return None  # a conversion, a format spec, an attribute, a lone brace
        pos = m.end()
    out.append(template[pos:])
    return "".join(out)


def _call_shaped(template: str) -> bool:
    """Whether ``template.format(*args)`` is atomic (``analysis.is_atomic``) for any argument
    texts whose parentheses balance, as every text the writer makes does: a call
    ``name(...)`` whose first parenthesis closes at its end, each argument inside it.  Then
    the call's text need not be read again to know (it holds its arguments' whole texts)."""
    known = _SHAPED.get(template)
    if known is None:
        known = False
        shape = _marked(template)
        if shape is not None and _HEAD.match(shape) and shape.endswith(")"):
            depth, closed_at, inside = 0, -1, True
            for i, ch in enumerate(shape):
                if ch == "(":
                    depth += 1
                elif ch == ")":
                    depth -= 1
                    if depth == 0 and closed_at < 0:
                        closed_at = i
                elif ch == "\0" and (depth < 1 or closed_at >= 0):
                    inside = False
            known = inside and closed_at == len(shape) - 1
        _SHAPED[template] = known
    return known


def spelt_atomic(ov: Overload, args: list[str], target: Target = DEFAULT) -> str:
    """``spell``'s text, parenthesised unless it is atomic."""
    text = spell(ov, args, target)
    if target.spelling(ov.name) is None:
        glsl = entry_of(ov).glsl
        if isinstance(glsl, str) and _call_shaped(glsl):
            return text
    return atomic(text)


def check_target(w: ExprWriting, e: N.IntrinsicCall, texts: list[str]) -> None:
    """An error at the call if its GLSL calls a function the target does not have; notes the
    extensions the functions it calls need."""
    target, stage = w.ctx.target, w.ctx.stage
    for text in texts:
        for m in _CALLED.finditer(text):
            extension = target.extension(m.group(1), stage)
            if extension is not None:
                w.ctx.extensions.setdefault(extension, None)
            if target.lacks(m.group(1), stage):
                raise unsupported(
                    f"{e.name} is written with {m.group(1)}(), which {target.title} "
                    f"lacks in {stage.value} programs",
                    e.span,
                    target,
                )


def is_pure(e: N.Expr, memo: dict[int, tuple[object, bool]] | None = None) -> bool:
    """No side effects: no assignment, ++/--, user call or intrinsic with out parameters.

    With ``memo`` (``Context.pure``) each node is looked at once per program, so that asking
    at every level of a deep tree stays linear."""
    cls = e.__class__
    if cls is N.VarRef or cls is N.Constant:
        return True  # a leaf (most operands)
    if memo is not None:
        known = memo.get(id(e))
        if known is not None:
            return known[1]
    if cls is N.Assign or cls is N.IncDec or cls is N.Call:
        pure = False
    elif cls is N.IntrinsicCall and find_overload(e).out_params:  # type: ignore[arg-type]
        pure = False
    else:
        pure = True
        # an expression's children are expressions; the leaves are answered here, without a
        # call (most operands of most nodes)
        for c in children(e):
            k = c.__class__
            if k is not N.VarRef and k is not N.Constant and not is_pure(c, memo):  # type: ignore[arg-type]
                pure = False
                break
    if memo is not None:
        memo[id(e)] = (e, pure)
    return pure


def probe_args(w: ExprWriting, e: N.IntrinsicCall, stand_in: str) -> list[str]:
    """Argument texts with ``stand_in.format(i)`` for every non-constant argument (made once
    per call and stand-in in a program: a constant argument's text is the same each time)."""
    key = (id(e), stand_in)
    known = w.ctx.probes.get(key)
    if known is None:
        texts = [w.expr(a) if is_constant(a) else stand_in.format(i) for i, a in enumerate(e.args)]
        known = w.ctx.probes[key] = (e, texts)
    return list(known[1])


_STAND_IN = re.compile(r"\bcg_ph(\d+)_\b")


#: ``repeated``'s answers by (probe text, argument count): a function of the text alone, and
#: the same calls recur from program to program (cleared past 4,096 entries)
_REPEATS: dict[tuple[str, int], list[int]] = {}


def repeated(probe: str, count: int) -> list[int]:
    """The arguments (of the first ``count``) that ``probe``, a call spelt with ``cg_ph{i}_``
    stand-ins, uses more than once (one reading of the text)."""
    key = (probe, count)
    known = _REPEATS.get(key)
    if known is None:
        uses: dict[str, int] = {}
        for m in _STAND_IN.finditer(probe):
            uses[m.group(1)] = uses.get(m.group(1), 0) + 1
        known = [i for i in range(count) if uses.get(str(i), 0) > 1]
        if len(_REPEATS) >= 4096:
            _REPEATS.clear()
        _REPEATS[key] = known
    return known


def intrinsic_call(w: ExprWriting, e: N.IntrinsicCall) -> str:
    ov = find_overload(e)
    entry_of(ov)
    target = w.ctx.target
    outs = ov.out_params
    if target is not DEFAULT:
        stand_ins = probe_args(w, e, "a{}")
        texts = [spell(ov, stand_ins, target), *helper_texts(ov, stand_ins, target).values()]
        check_target(w, e, texts)
    # only a call with out parameters may need writing back (most have none)
    directions = [N.Direction.OUT if i in outs else N.Direction.IN for i in range(len(e.args))]
    if outs and w.needs_write_back(directions, e.args):

        def spell_inner(xs: list[str]) -> str:
            for key, text in helper_texts(ov, xs, target).items():
                w.helpers.add_keyed(key, text)
            return spell(ov, xs, target)

        return w.write_back_call(directions, list(e.param_types), e.type, e.args, spell_inner)
    args = [w.out_arg(a) if i in outs else w.expr(a) for i, a in enumerate(e.args)]
    probe = spell(ov, probe_args(w, e, "cg_ph{}_"), target)
    if all(is_simple(e.args[i]) for i in repeated(probe, len(args))):
        for key, text in helper_texts(ov, args, target).items():
            w.helpers.add_keyed(key, text)
        return spelt_atomic(ov, args, target)
    tags = "_".join(w.tag(t) for t in e.param_types)
    name = f"cg_intr_{e.name}_{tags}"
    inner_args = probe_args(w, e, "a{}")
    for key, text in helper_texts(ov, inner_args, target).items():
        w.helpers.add_keyed(key, text)
    if not w.helpers.has(name):
        params = [
            ("out " if i in outs else "") + w.types.decl(t, f"a{i}")
            for i, t in enumerate(e.param_types)
        ]
        inner = spell(ov, inner_args, target)
        body = [f"{inner};"] if e.type == VOID else [f"return {inner};"]
        w.helpers.add(name, H.function(w.types, e.type, name, params, body))
    return call_text(name, args)
