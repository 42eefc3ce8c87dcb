"""``switch``: checked as cgc checks it and lowered to statements every backend already runs.

cgc's rules (asked of cgc 3.1, glslf/glslv): the selector is a scalar (C1211), converted to
``int`` (a float truncates, a bool is 0 or 1); each ``case`` label is a constant expression
(C1214), converted to ``int`` likewise (``case 1.5`` is ``case 1``); a label or ``default``
appears once (C1215); control falls through from one group of statements to the next until a
``break``; statements before the first label never run (warning C7024); the whole body is one
scope, so a variable declared under one label is visible under the next.

The lowering (``lower``) keeps C's meaning without a jump::

    { int sel = SELECTOR; bool fall = false; bool cont = false;
      do {
          if (fall || sel == 1) { fall = true; S1 }          // case 1:
          if (fall || sel != 1 && sel != 2) { fall = true; S2 }   // default:
          if (fall || sel == 2) { fall = true; S3 }          // case 2:
      } while (false);
      if (cont) continue; }

so a ``break`` leaves the ``do``, and a ``continue`` meant for an enclosing loop sets ``cont``
and leaves the ``do`` (``cont`` and its test exist only where the body has such a continue).
Variables declared at a group's top level are declared before the ``do`` and assigned where
they were declared, which keeps the one scope.
"""

from __future__ import annotations

from cgpy.core.dataclass import dataclass, field
from cgpy.core.source import Span
from cgpy.frontend import ast
from cgpy.ir import nodes as ir
from cgpy.ir.types import BOOL, INT, ScalarType, VectorType
from cgpy.sema.constant import float_to_int, fold
from cgpy.sema.scope import Scope

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Any

#: the checker (``cgpy.sema.checker.Checker``), which imports this module: not imported here
if TYPE_CHECKING:  # a type for the checker alone (no typing at run time)
    Checker = Any


@dataclass
class SwitchContext:
    """What a ``continue`` inside the switch body needs: the loop depth inside the ``do`` and
    the flag that carries the continue past it (made on first use)."""

    depth: int
    outer_loops: int
    span: Span
    cont: ir.Variable | None = None
    uses: list[Span] = field(default_factory=list)


def _local(c: Checker, name: str, t: ScalarType, span: Span) -> ir.Variable:
    return ir.Variable(name, t, ir.Storage.LOCAL, span, unique_name=c.local_names.claim(name))


def _ref(v: ir.Variable, span: Span) -> ir.VarRef:
    return ir.VarRef(v, span)


def _true(span: Span) -> ir.Constant:
    return ir.Constant(BOOL, True, span)


def _false(span: Span) -> ir.Constant:
    return ir.Constant(BOOL, False, span)


def _set(v: ir.Variable, value: ir.Expr, span: Span) -> ir.ExprStmt:
    return ir.ExprStmt(ir.Assign(_ref(v, span), value, span), span)


def _label_value(c: Checker, node: ast.Expr) -> int:
    x = c.exprs
    e = x.check(node)
    if not isinstance(e.type, ScalarType) and not (
        isinstance(e.type, VectorType) and e.type.size == 1
    ):
        raise x.fail("E1071", f"a case label must be a scalar constant, not '{e.type}'", node.span)
    values = fold(e)
    if values is None or len(values) != 1:
        raise x.fail("E1072", "a case label must be a constant expression", node.span)
    return float_to_int(values[0])


def _hoist(body: list[ir.Stmt], hoisted: list[ir.Stmt], span: Span) -> list[ir.Stmt]:
    """A group's top-level declarations move before the ``do`` (one scope for the body);
    an initial value becomes an assignment where the declaration was."""
    out: list[ir.Stmt] = []
    for s in body:
        if isinstance(s, ir.VarDecl) and not isinstance(s.init, ir.InitList) and not s.var.const:
            hoisted.append(ir.VarDecl(s.var, None, s.span))
            if s.init is not None:
                out.append(_set(s.var, s.init, s.span or s.var.span or span))
            continue
        out.append(s)
    return out


def lower(c: Checker, s: ast.SwitchStmt) -> list[ir.Stmt]:
    x = c.exprs
    span = s.span
    selector = x.check(s.selector)
    if not isinstance(selector.type, ScalarType) and not (
        isinstance(selector.type, VectorType) and selector.type.size == 1
    ):
        raise x.fail(
            "E1070", f"a switch selector must be a scalar, not '{selector.type}'", s.selector.span
        )
    selector = x.coerce(selector, INT, s.selector.span, "a switch selector")
    if s.unlabelled:
        c.diags.warning(
            "W1101", "statements before the first case label never run (cgc C7024)",
            s.unlabelled[0].span,
        )  # fmt: skip
    seen: dict[int | None, Span] = {}
    labels: list[list[int | None]] = []
    for group in s.groups:
        values: list[int | None] = []
        for node, where in zip(group.labels, group.label_spans, strict=True):
            value = None if node is None else _label_value(c, node)
            if value in seen:
                what = "default label" if value is None else f"case label {value}"
                raise x.fail("E1073", f"duplicate {what} in switch", where)
            seen[value] = where
            values.append(value)
        labels.append(values)
    every = [v for v in seen if v is not None]

    sel = _local(c, "switch_value", INT, span)
    fall = _local(c, "switch_fall", BOOL, span)

    def matches(values: list[int | None]) -> ir.Expr:
        tests: list[ir.Expr] = []
        for v in values:
            if v is None:
                others: ir.Expr | None = None
                for w in every:
                    ne = ir.Binary(
                        BOOL, ir.BinaryOp.NE, _ref(sel, span), ir.Constant(INT, w, span), span
                    )
                    others = (
                        ne if others is None else ir.Binary(BOOL, ir.BinaryOp.AND, others, ne, span)
                    )
                tests.append(others if others is not None else _true(span))
            else:
                tests.append(
                    ir.Binary(
                        BOOL, ir.BinaryOp.EQ, _ref(sel, span), ir.Constant(INT, v, span), span
                    )
                )
        test: ir.Expr = _ref(fall, span)
        for t in tests:
            test = ir.Binary(BOOL, ir.BinaryOp.OR, test, t, span)
        return test

    context = SwitchContext(depth=c.loop_depth + 1, outer_loops=c.loop_depth, span=span)
    outer_context = c.switch_context
    c.switch_context = context
    c.loop_depth += 1
    hoisted: list[ir.Stmt] = []
    arms: list[ir.Stmt] = []
    parent_scope = c.scope
    c.scope = Scope(parent_scope)  # the body is one scope, as in C
    try:
        c.block_body(s.unlabelled)  # checked (cgc checks them), never run
        for group, values in zip(s.groups, labels, strict=True):
            body = _hoist(c.block_body(group.body), hoisted, group.span)
            arm = ir.Block([_set(fall, _true(span), span), *body], group.span)
            arms.append(ir.If(matches(values), arm, None, group.span))
    finally:
        c.scope = parent_scope
        c.loop_depth -= 1
        c.switch_context = outer_context
    out: list[ir.Stmt] = [
        ir.VarDecl(sel, selector, span),
        ir.VarDecl(fall, _false(span), span),
    ]
    if context.cont is not None:
        out.append(ir.VarDecl(context.cont, _false(span), span))
    out.extend(hoisted)
    out.append(ir.DoWhile(ir.Block(arms, span), _false(span), span))
    if context.cont is not None:
        out.append(ir.If(_ref(context.cont, span), ir.Block(c.continue_statement(span), span)))
    return [ir.Block(out, span)]


def continue_through(c: Checker, span: Span) -> list[ir.Stmt] | None:
    """A ``continue`` directly inside a switch body (no loop in between) continues the loop
    around the switch: set the switch's flag and leave its ``do``.  None where the innermost
    construct is a loop (a plain continue)."""
    context = c.switch_context
    if context is None or c.loop_depth != context.depth:
        return None
    if not context.outer_loops:
        raise c.exprs.fail("E1041", "'continue' outside a loop", span)
    if context.cont is None:
        context.cont = _local(c, "switch_continue", BOOL, context.span)
    return [_set(context.cont, _true(span), span), ir.Break(span)]
