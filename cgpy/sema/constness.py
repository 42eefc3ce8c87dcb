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

from typing import TYPE_CHECKING

from cgpy.frontend import ast
from cgpy.ir import nodes as ir
from cgpy.ir.types import ScalarKind, ScalarType
from cgpy.ir.walk import walk
from cgpy.sema.constant import fold_int

if TYPE_CHECKING:
    from cgpy.sema.checker import Checker


def array_size(checker: Checker, node: ast.Expr) -> int | None:
    """The folded size of ``node``; None when it is no constant (the caller reports that)."""
    e = checker.exprs.check(node)
    if not isinstance(e.type, ScalarType):
        raise checker.exprs.fail(
            "E1031",
            f"an array size must be a scalar integer, not '{e.type}' (cgc C1310)",
            node.span,
        )
    if e.type.kind is not ScalarKind.INT:
        raise checker.exprs.fail(
            "E1031", f"an array size must be an integer, not '{e.type}' (cgc C1309)", node.span
        )
    if not is_constant(checker, e):
        return None
    return fold_int(e)


def is_constant(checker: Checker, e: ir.Expr) -> bool:
    """Whether ``e`` is a constant expression in cgc's sense (see the module doc)."""
    for n in walk(e):
        if isinstance(n, ir.VarRef) and n.var not in checker.static_consts:
            return False
        if isinstance(n, (ir.Call, ir.Assign, ir.IncDec)):
            return False
    return True
