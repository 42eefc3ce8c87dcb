"""``pow(x, c)`` for the constant exponents cgc rewrites, rewritten the same way.

cgc turns ``pow(x, c)`` into arithmetic when ``c`` folds to a constant whose components are
all one of 0, 1, 2, 3, -1, 0.5 or -0.5 (asked of ``cgc -profile glslf`` and ``arbfp1``): 1,
x, x*x, x*x*x, 1/x, 1/rsqrt(x), rsqrt(x).  Any other constant, a vector of mixed values or a
non-constant exponent keeps ``pow``.  The rewrite is not only faster: it gives ``pow`` of a
negative base a value (``pow(-2, 2)`` is 4), where GPUs and the NumPy backend compute
``exp2(c * log2 x)`` and give NaN, so that shaders written for cgc (libretro's bicubic presets
square negative numbers) mean here what they meant there, on both backends."""

from __future__ import annotations

from cgpy.ir import nodes as ir
from cgpy.ir.types import ScalarType, Type, VectorType
from cgpy.sema.constant import fold
from cgpy.stdlib.table import find_overload

#: the exponents cgc rewrites
LOWERED = (0.0, 1.0, 2.0, 3.0, -1.0, 0.5, -0.5)


def lower_pow(call: ir.IntrinsicCall, pure: bool) -> ir.Expr:
    """``call`` (a ``pow``) rewritten as cgc rewrites it, or ``call`` itself; ``pure``: the
    base may be evaluated more than once (no assignment or writing call in it)."""
    x, y = call.args
    values = fold(y)
    if values is None or len(set(values)) != 1 or values[0] not in LOWERED:
        return call
    c, t, span = values[0], call.type, call.span
    if c == 1.0:
        return x
    if c == 0.0:
        return _smear(t, 1.0, span)
    if c in (2.0, 3.0):
        if not pure:
            return call
        product: ir.Expr = ir.Binary(t, ir.BinaryOp.MUL, x, x, span)
        if c == 3.0:
            product = ir.Binary(t, ir.BinaryOp.MUL, product, x, span)
        return product
    if c == -1.0:
        return ir.Binary(t, ir.BinaryOp.DIV, _smear(t, 1.0, span), x, span)
    root = ir.IntrinsicCall(t, find_overload("rsqrt", (t,)), [x], span)
    if c == -0.5:
        return root
    return ir.Binary(t, ir.BinaryOp.DIV, _smear(t, 1.0, span), root, span)  # 0.5: cgc's RCP(RSQ)


def _smear(t: Type, value: float, span: object) -> ir.Expr:
    kind = t.kind if isinstance(t, (ScalarType, VectorType)) else None
    scalar = ScalarType(kind) if kind is not None else t
    one = ir.Constant(scalar, value, span)  # type: ignore[arg-type]
    if isinstance(t, VectorType):
        return ir.Convert(t, one, ir.ConvertKind.SMEAR, True, span)  # type: ignore[arg-type]
    return one
