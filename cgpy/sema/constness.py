"""What cgc counts as constant: array sizes and the initial values of globals.

A constant is built from literals, standard-library calls and ``static const`` globals: a plain
``const`` global is a uniform that the host may set, and a local ``const`` is a variable, so
neither is constant.  An array size must moreover be a scalar integer (C1310 for a vector,
C1309 for a float or bool, even ``2.0``; C1307 where it is not constant).  The initial value of
a uniform, of a plain or ``const`` global and of a ``static const`` one must be constant
(C1059); only a ``static`` non-const global may start from anything, uniforms and calls
included.
"""

from __future__ import annotations

from cgpy.ir import nodes as ir
from cgpy.ir.types import ScalarKind, ScalarType
from cgpy.ir.walk import walk
from cgpy.sema.constant import fold_int


def array_size_problem(e: ir.Expr) -> str | None:
    """What is wrong with the type of an array size (the checker reports it as E1031)."""
    if not isinstance(e.type, ScalarType):
        return f"an array size must be a scalar integer, not '{e.type}' (cgc C1310)"
    if e.type.kind is not ScalarKind.INT:
        return f"an array size must be an integer, not '{e.type}' (cgc C1309)"
    return None


def array_size(e: ir.Expr, static_consts: set[ir.Variable]) -> int | None:
    """The folded size; None when ``e`` is no constant (the caller reports that)."""
    return fold_int(e) if is_constant(e, static_consts) else None


def is_constant(e: ir.Expr, static_consts: set[ir.Variable]) -> bool:
    """Whether ``e`` is a constant expression in cgc's sense (see the module doc)."""
    if e.__class__ is ir.Constant:
        return True  # (most initial values of globals: no walk to start)
    for n in walk(e):
        if isinstance(n, ir.VarRef) and n.var not in static_consts:
            return False
        if isinstance(n, (ir.Call, ir.Assign, ir.IncDec)):
            return False
    return True
