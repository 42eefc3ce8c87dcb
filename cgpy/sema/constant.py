"""Compile-time evaluation of the constant expressions Cg needs: array sizes and default values."""

from __future__ import annotations

import math
from collections.abc import Callable

from cgpy.ir import nodes as ir
from cgpy.ir.types import MatrixType, ScalarKind, VectorType, component_count

INT_MIN = -(1 << 31)


# Enum members read from module globals in the hot paths: CPython 3.11 reads a member off
# its class through ``EnumType.__getattr__`` (~90 ns, ten times a global)
_K_INT = ScalarKind.INT
_K_BOOL = ScalarKind.BOOL
_NEG = ir.UnaryOp.NEG
_NOT = ir.UnaryOp.NOT
_SMEAR = ir.ConvertKind.SMEAR
_TRUNCATE = ir.ConvertKind.TRUNCATE
_MATRIX_BLOCK = ir.ConvertKind.MATRIX_BLOCK


def wrap_int(value: int) -> int:
    """An integer wrapped to Cg's 32-bit two's-complement int (cgc: 2147483647 * 2 is -2)."""
    return ((value - INT_MIN) % (1 << 32)) + INT_MIN


def float_to_int(x: float) -> int:
    """Float to int as cgc folds it: truncation, and INT_MIN where the value does not fit
    (cgc folds ``int k = 3e38`` and ``-3e38`` to -2147483648, as x86's cvttss2si gives)."""
    if not math.isfinite(x) or not INT_MIN <= math.trunc(x) < -INT_MIN:
        return INT_MIN
    return math.trunc(x)


def fold(e: ir.Expr) -> list[float] | None:
    """The components of a constant expression (row by row for matrices), or None."""
    if isinstance(e, ir.Constant):
        if isinstance(e.value, int) and getattr(e.type, "kind", None) is _K_INT:
            return [float(wrap_int(e.value))]  # 4294967295 is -1 as an int (cgc C1043 on a[-1])
        return [float(e.value)]
    if isinstance(e, ir.VarRef):
        v = e.var
        return list(v.const_value) if v.const and v.const_value is not None else None
    if isinstance(e, ir.Unary):
        inner = fold(e.operand)
        if inner is None:
            return None
        if e.op is _NEG:
            return [-x for x in inner]
        if e.op is _NOT:
            return [float(not x) for x in inner]
        return None
    if isinstance(e, ir.Convert):
        inner = fold(e.operand)
        if inner is None:
            return None
        n = component_count(e.type)
        if e.kind is _SMEAR:
            inner = inner[:1] * n
        elif e.kind is _TRUNCATE:
            inner = inner[:n]
        elif e.kind is _MATRIX_BLOCK:
            src = e.operand.type
            assert isinstance(src, MatrixType) and isinstance(e.type, MatrixType)
            inner = [
                inner[r * src.cols + c] for r in range(e.type.rows) for c in range(e.type.cols)
            ]
        kind = getattr(e.type, "kind", None)
        if kind is _K_INT:
            inner = [float(float_to_int(x)) for x in inner]
        elif kind is _K_BOOL:
            inner = [float(x != 0) for x in inner]
        return inner
    if isinstance(e, (ir.Construct, ir.InitList)):
        parts = e.args if isinstance(e, ir.Construct) else e.elements
        out: list[float] = []
        for a in parts:
            f = fold(a)
            if f is None:
                return None
            out.extend(f)
        return out
    if isinstance(e, ir.Binary) and isinstance(e.type, (VectorType,)) is False:
        left, right = fold(e.left), fold(e.right)
        if left is None or right is None or len(left) != 1 or len(right) != 1:
            return None
        x, y = left[0], right[0]
        integral = getattr(e.type, "kind", None) is _K_INT
        if integral and all(math.isfinite(v) and v == int(v) for v in (x, y)):
            return _fold_int_binary(e.op, int(x), int(y))
        op = _FLOAT_BINARY.get(e.op)
        r = op(x, y, integral) if op else None
        return None if r is None else [float(r)]
    return None


#: the operators ``fold`` evaluates in doubles: (x, y, whether the type is int) -> the value
_FLOAT_BINARY: dict[ir.BinaryOp, Callable[[float, float, bool], float | None]] = {
    ir.BinaryOp.ADD: lambda x, y, integral: x + y,
    ir.BinaryOp.SUB: lambda x, y, integral: x - y,
    ir.BinaryOp.MUL: lambda x, y, integral: x * y,
    ir.BinaryOp.DIV: lambda x, y, integral: (
        (math.trunc(x / y) if integral else x / y) if y else None
    ),
    ir.BinaryOp.MOD: lambda x, y, integral: math.fmod(x, y) if y else None,
}


def _fold_int_binary(op: ir.BinaryOp, x: int, y: int) -> list[float] | None:
    """Integer arithmetic done exactly, then wrapped to 32 bits (not in doubles, which would
    round products past 2^53)."""
    if op is ir.BinaryOp.ADD:
        r = x + y
    elif op is ir.BinaryOp.SUB:
        r = x - y
    elif op is ir.BinaryOp.MUL:
        r = x * y
    elif op in (ir.BinaryOp.DIV, ir.BinaryOp.MOD) and y:
        q = abs(x) // abs(y) * (1 if (x < 0) == (y < 0) else -1)  # C: toward zero
        r = q if op is ir.BinaryOp.DIV else x - q * y
    else:
        return None
    return [float(wrap_int(r))]


def fold_int(e: ir.Expr) -> int | None:
    values = fold(e)
    if values is None or len(values) != 1:
        return None
    v = values[0]
    if not math.isfinite(v) or v != int(v):
        return None
    return int(v)
