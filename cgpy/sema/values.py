"""What expression checking and its helpers share: the error that unwinds a wrong expression,
and what an IR expression is (a literal, an assignable place, the variable under a place)."""

from __future__ import annotations

from cgpy.ir import nodes as ir

# Enum members read from module globals in the hot paths: CPython 3.11 reads a member off
# its class through ``EnumType.__getattr__`` (~90 ns, ten times a global)
_NEG = ir.UnaryOp.NEG


class Poison(Exception):
    """An expression already reported as wrong; unwinds to the enclosing statement."""


def is_literal(e: ir.Expr) -> bool:
    if isinstance(e, ir.Constant):
        return True
    return isinstance(e, ir.Unary) and e.op is _NEG and is_literal(e.operand)


def is_lvalue(e: ir.Expr) -> bool:
    if isinstance(e, ir.VarRef):
        return True
    if isinstance(e, ir.Swizzle):
        return len(set(e.components)) == len(e.components) and is_lvalue(e.base)
    if isinstance(e, ir.MatrixSwizzle):
        return len(set(e.elements)) == len(e.elements) and is_lvalue(e.base)
    if isinstance(e, (ir.Index, ir.Member)):
        return is_lvalue(e.base)
    return False


def root_variable(e: ir.Expr) -> ir.Variable | None:
    while isinstance(e, (ir.Swizzle, ir.MatrixSwizzle, ir.Index, ir.Member)):
        e = e.base
    return e.var if isinstance(e, ir.VarRef) else None
