"""Cg's implicit and explicit conversions, and the costs overload resolution ranks them by.

What cgc accepts (checked against cgc 3.1): any numeric base kind converts to any other
(``bool b = 1.5`` and ``int i = 2.7`` pass silently); a scalar smears to a vector or matrix; a
longer vector truncates to a shorter one or to a scalar, and a matrix to a smaller matrix, with
warning C7011; ``float1`` is a vector of one (it does not smear: ``float1 + float3`` truncates
the ``float3``).  A matrix never converts implicitly to a vector or back.
"""

from __future__ import annotations

from cgpy.ir import nodes as ir
from cgpy.ir.types import (
    ArrayType,
    MatrixType,
    SamplerKind,
    SamplerType,
    ScalarKind,
    ScalarType,
    StructType,
    Type,
    VectorType,
    numeric_kind,
    scalar,
    vec,
    with_kind,
)

#: cost of converting one base kind to another in overload resolution
_KIND_COST = {
    (ScalarKind.HALF, ScalarKind.FLOAT): 1,
    (ScalarKind.FIXED, ScalarKind.FLOAT): 1,
    (ScalarKind.FIXED, ScalarKind.HALF): 1,
    (ScalarKind.INT, ScalarKind.FLOAT): 2,
    (ScalarKind.INT, ScalarKind.HALF): 3,
    (ScalarKind.INT, ScalarKind.FIXED): 4,
    (ScalarKind.FLOAT, ScalarKind.HALF): 3,
    (ScalarKind.FLOAT, ScalarKind.FIXED): 4,
    (ScalarKind.HALF, ScalarKind.FIXED): 3,
    (ScalarKind.BOOL, ScalarKind.INT): 3,
    # a bool is as far from each floating kind (cgc: sin(bool3) is ambiguous among the fixed,
    # half and float overloads, C1101), so the other arguments decide: lerp(half3, half3,
    # bool) and dot(bool3, half3) are the half overloads (fp40's DP3H; hqx's single-pass
    # shaders), which float would reach by converting a half argument as well
    (ScalarKind.BOOL, ScalarKind.FLOAT): 4,
    (ScalarKind.BOOL, ScalarKind.HALF): 4,
    (ScalarKind.BOOL, ScalarKind.FIXED): 4,
}
_DOMINANCE = [ScalarKind.BOOL, ScalarKind.INT, ScalarKind.FIXED, ScalarKind.HALF, ScalarKind.FLOAT]

SMEAR_COST = 10
TRUNCATE_COST = 40
NOT_CONVERTIBLE = None


# Enum members read from module globals in the hot paths: CPython 3.11 reads a member off
# its class through ``EnumType.__getattr__`` (~90 ns, ten times a global)
_KIND = ir.ConvertKind.KIND
_RESHAPE = ir.ConvertKind.RESHAPE
_SMEAR = ir.ConvertKind.SMEAR
_TRUNCATE = ir.ConvertKind.TRUNCATE
_MATRIX_BLOCK = ir.ConvertKind.MATRIX_BLOCK


def kind_cost(src: ScalarKind, dst: ScalarKind) -> int:
    if src is dst:
        return 0
    return _KIND_COST.get((src, dst), 6)


def dominant(a: ScalarKind, b: ScalarKind) -> ScalarKind:
    return a if _DOMINANCE.index(a) >= _DOMINANCE.index(b) else b


def _shape(t: Type) -> tuple[str, int, int]:
    if isinstance(t, ScalarType):
        return ("s", 1, 1)
    if isinstance(t, VectorType):
        return ("v", t.size, 1)
    if isinstance(t, MatrixType):
        return ("m", t.rows, t.cols)
    return ("?", 0, 0)


def implicit_cost(src: Type, dst: Type) -> int | None:
    """The cost of converting ``src`` to ``dst`` implicitly; None if Cg does not allow it."""
    if src == dst:
        return 0
    if isinstance(src, SamplerType) and isinstance(dst, SamplerType):
        # the untyped ``sampler`` takes any kind and passes for any (cgc: C5021 where one
        # sampler ends up read as two kinds); no Convert: sampler resolution retypes the copy
        return 1 if SamplerKind.ANY in (src.kind, dst.kind) else None
    if (
        isinstance(src, ArrayType)
        and isinstance(dst, ArrayType)
        and dst.size == 0
        and src.element == dst.element
    ):
        return 1  # an unsized parameter takes an array of any size (sema/unsized.py)
    if isinstance(src, (StructType, ArrayType)) or isinstance(dst, (StructType, ArrayType)):
        return None
    sk = getattr(src, "kind", None)
    dk = getattr(dst, "kind", None)
    if not isinstance(sk, ScalarKind) or not isinstance(dk, ScalarKind):
        return None
    kc = kind_cost(sk, dk)
    (s, sn, sm), (d, dn, dm) = _shape(src), _shape(dst)
    if (s, sn, sm) == (d, dn, dm):
        return kc
    if s == "s":
        return kc + SMEAR_COST  # scalar → vector or matrix
    if s == "v" and d == "s":
        return kc + (1 if sn == 1 else TRUNCATE_COST)
    if s == "v" and d == "v":
        return kc + TRUNCATE_COST if dn < sn else None
    if s == "m" and d == "m":
        return kc + TRUNCATE_COST if dn <= sn and dm <= sm else None
    # a matrix of one row or one column is also a vector of its components, both ways, and
    # gives its first component as a scalar (cgc, with its warning C7011)
    if s == "m" and (sn == 1 or sm == 1) and (d == "s" or (d == "v" and dn == sn * sm)):
        return kc + TRUNCATE_COST
    if s == "v" and d == "m" and (dn == 1 or dm == 1) and dn * dm == sn:
        return kc + TRUNCATE_COST
    return None


def is_truncation(src: Type, dst: Type) -> bool:
    (s, sn, sm), (d, dn, dm) = _shape(src), _shape(dst)
    if s == "v" and d in ("v", "s"):
        return dn < sn and not (d == "s" and sn == 1)
    return s == "m" and d == "m" and (dn, dm) != (sn, sm)


def explicit_allowed(src: Type, dst: Type) -> bool:
    """What a cast ``(T)e`` accepts: any implicit conversion, and same-count reshapes."""
    if implicit_cost(src, dst) is not None:
        return True
    (s, sn, sm), (d, dn, dm) = _shape(src), _shape(dst)
    if "?" in (s, d):
        return False
    return sn * sm == dn * dm


def convert(expr: ir.Expr, dst: Type, implicit: bool = True) -> ir.Expr:
    """Wrap ``expr`` in the ``Convert`` that turns it into ``dst`` (no checks; see above)."""
    src = expr.type
    if src == dst or (isinstance(src, SamplerType) and isinstance(dst, SamplerType)):
        return expr
    if isinstance(src, ArrayType) and isinstance(dst, ArrayType):
        return expr  # to an unsized parameter: the copy of the function takes this size
    (s, sn, sm), (d, dn, dm) = _shape(src), _shape(dst)
    span = expr.span
    if (s, sn, sm) == (d, dn, dm):
        kind = _KIND
    elif s == "s" or (s == "v" and sn == 1 and d != "s"):
        if s == "v" and d == "v" and dn == 1:
            kind = _KIND
        else:
            if s == "v":  # a float1 smears through its one component
                expr = ir.Convert(
                    scalar(numeric_kind(src)),
                    expr,
                    _RESHAPE,
                    implicit,
                    span,
                )
            kind = _SMEAR
    elif s == "v" and d == "s" and sn == 1:
        kind = _RESHAPE
    elif s == "v" and d in ("v", "s") and dn < sn:
        kind = _TRUNCATE
    elif s == "m" and d == "m" and dn <= sn and dm <= sm:
        kind = _MATRIX_BLOCK
    else:
        kind = _RESHAPE
    return ir.Convert(dst, expr, kind, implicit, span)


def unify_operands(a: Type, b: Type) -> Type | None:
    """The common shape of a binary operation's operands (kinds are chosen by the caller)."""
    (s1, n1, m1), (s2, n2, m2) = _shape(a), _shape(b)
    if "?" in (s1, s2):
        return None
    kind = numeric_kind(a)
    if s1 == "s":
        return with_kind(b, kind)
    if s2 == "s":
        return a
    if s1 == "v" and s2 == "v":
        return vec(kind, min(n1, n2))
    if s1 == "m" and s2 == "m" and (n1, m1) == (n2, m2):
        return a
    return None
