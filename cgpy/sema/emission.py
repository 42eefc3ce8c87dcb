"""``emitVertex(...)`` and ``restartStrip()``: a geometry program's output, checked.

Each argument of ``emitVertex`` is one attribute of the emitted vertex and needs a binding
semantic.  It is written (``lerp(a, b, t) : POSITION``) or, as cgc infers it, taken from the
variable the argument names: an element of an ``AttribArray`` input (``color[i]`` is COLOR),
a varying parameter, or a local declared with one (``float3 v : TEXCOORD1 = ...``).  Anything
else is cgc's C6021 ("No semantic for emitVertex arg #n", counted from 1 as glslg counts),
E1101 here; a semantic a geometry program cannot output is C6027, E1102.
"""

from __future__ import annotations

from cgpy.core.source import Span
from cgpy.frontend import ast
from cgpy.ir import binding
from cgpy.ir import nodes as ir
from cgpy.ir.types import ArrayType, ScalarKind, ScalarType, VectorType

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Any, Protocol
else:
    Protocol = object  # a protocol is a plain base class at run time


class ExpressionChecker(Protocol):
    """What this module needs of ``sema.expressions.ExpressionChecker`` (which calls it)."""

    c: Any  # the statement checker: functions, note_emission, semantic_of

    def check(self, node: ast.Expr) -> ir.Expr: ...

    def fail(self, code: str, message: str, span: Span | None, *notes: str) -> Exception: ...


#: what one emitted vertex may carry (gp4gp's output semantics)
GEOMETRY_OUTPUTS = frozenset(
    {"POSITION", "PSIZE", "FOGCOORD", "COLOR0", "COLOR1", "BCOL0", "BCOL1", "PRIMITIVEID"}
    | {f"TEXCOORD{i}" for i in range(8)}
    | {f"CLP{i}" for i in range(6)}
    | {"LAYER"}
)


#: the geometry built-ins' names (what ``is_emit_call`` may answer yes for)
EMIT_NAMES = frozenset({"emitVertex", "restartStrip"})


def is_emit_call(x: ExpressionChecker, node: ast.CallExpr) -> bool:
    """Whether ``node`` calls the geometry built-ins (a user function of the name wins)."""
    return node.name in EMIT_NAMES and not x.c.functions.get(node.name)


def check(x: ExpressionChecker, node: ast.CallExpr) -> ir.Stmt:
    """The statement ``emitVertex(...)`` or ``restartStrip()`` standing as an expression
    statement (anywhere else it is E1104: ``sema.expressions``)."""
    if node.name == "restartStrip":
        if node.args:
            raise x.fail("E1104", "restartStrip() takes no arguments", node.span)
        x.c.note_emission(node.span)
        return ir.RestartStrip(node.span)
    values: list[ir.Expr] = []
    bindings: list[str] = []
    for k, arg in enumerate(node.args, start=1):
        sem_node = arg.semantic if isinstance(arg, ast.SemanticArg) else None
        value_node = arg.value if isinstance(arg, ast.SemanticArg) else arg
        value = x.check(value_node)
        t = value.type
        if not isinstance(t, (ScalarType, VectorType)) or t.kind is ScalarKind.BOOL:
            raise x.fail(
                "E1103",
                f"emitVertex argument #{k} is a '{t}': a vertex attribute is a number or a "
                "vector of numbers",
                value_node.span,
            )
        text = sem_node.text if sem_node is not None else inferred_semantic(x, value)
        if text is None:
            raise x.fail(
                "E1101",
                f"no semantic for emitVertex argument #{k} (cgc C6021)",
                value_node.span,
                "write one after the value (emitVertex(v : TEXCOORD0)), or pass a variable "
                "declared with one",
            )
        b = binding.canonical(text)
        if b not in GEOMETRY_OUTPUTS:
            span = sem_node.span if sem_node is not None else value_node.span
            raise x.fail("E1102", f"invalid semantic '{text}' in emitVertex (cgc C6027)", span)
        values.append(value)
        bindings.append(b)
    x.c.note_emission(node.span)
    return ir.EmitVertex(values, tuple(bindings), node.span)


def inferred_semantic(x: ExpressionChecker, e: ir.Expr) -> str | None:
    """The semantic of the variable ``e`` names (``v``, or ``a[i]`` of an AttribArray)."""
    while isinstance(e, ir.Convert):
        e = e.operand
    if isinstance(e, ir.Index) and isinstance(e.base.type, ArrayType):
        e = e.base
    if not isinstance(e, ir.VarRef):
        return None
    found: str | None = x.c.semantic_of(e.var)
    return found
