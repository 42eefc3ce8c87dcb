"""How the NumPy backend represents each Cg type as a lane value, at code-generation time.

A numeric value (and an array of numerics) is one ndarray with a leading lane axis; its
per-lane shape is ``value_shape``.  A struct is a dict, an array of structs a dict of arrays
(struct of arrays), a sampler a texture object, an array of samplers a list.
"""

from __future__ import annotations

from cgpy.core.diagnostics import error
from cgpy.core.source import Span
from cgpy.ir import nodes as ir
from cgpy.ir.types import (
    ArrayType,
    MatrixType,
    SamplerType,
    ScalarKind,
    ScalarType,
    StructType,
    Type,
    VectorType,
    scalar_kind,
)
from cgpy.ir.walk import walk

#: the generated code's name for the dtype of each scalar kind
DT = {
    ScalarKind.FLOAT: "dt.float",
    ScalarKind.HALF: "dt.half",
    ScalarKind.FIXED: "dt.fixed",
    ScalarKind.INT: "dt.int",
    ScalarKind.BOOL: "dt.bool",
}


def unsupported(what: str, span: Span | None) -> Exception:
    return error("E3303", f"the NumPy backend does not support {what}", span)


def value_shape(t: Type) -> tuple[int, ...]:
    """The per-lane shape of a numeric value or an array of numerics."""
    if isinstance(t, ScalarType):
        return ()
    if isinstance(t, VectorType):
        return (t.size,)
    if isinstance(t, MatrixType):
        return (t.rows, t.cols)
    if isinstance(t, ArrayType):
        return (t.size,) + value_shape(t.element)
    raise TypeError(f"{t} has no array shape")


def base_element(t: Type) -> Type:
    while isinstance(t, ArrayType):
        t = t.element
    return t


def is_ndarray(t: Type) -> bool:
    """Whether values of ``t`` are one ndarray (numerics and arrays of numerics)."""
    return isinstance(base_element(t), (ScalarType, VectorType, MatrixType))


def is_floating(t: Type) -> bool:
    k = scalar_kind(t)
    return k is not None and k.is_floating


def dt_code(t: Type) -> str:
    k = scalar_kind(base_element(t))
    if k is None:
        raise TypeError(f"{t} has no dtype")
    return DT[k]


def zero_code(t: Type) -> str:
    """Code for the zero value of ``t`` (lane-uniform)."""
    if is_ndarray(t):
        return f"rt.zeros({dt_code(t)}, {value_shape(t)!r})"
    if isinstance(t, StructType):
        inner = ", ".join(f"{f.name!r}: {zero_code(f.type)}" for f in t.fields)
        return "{" + inner + "}"
    if isinstance(t, SamplerType):
        return "None"
    if isinstance(t, ArrayType):
        el = base_element(t)
        if isinstance(el, StructType):  # an array of structs is a struct of arrays
            inner = ", ".join(f"{f.name!r}: {zero_code(_rewrap(t, f.type))}" for f in el.fields)
            return "{" + inner + "}"
        return "[" + ", ".join([zero_code(t.element)] * t.size) + "]"
    raise unsupported(f"values of type {t}", None)


def _rewrap(array: Type, inner: Type) -> Type:
    """``inner`` inside the array dimensions of ``array`` (``S[2][3]``, ``f`` → ``f[2][3]``)."""
    if isinstance(array, ArrayType):
        return ArrayType(_rewrap(array.element, inner), array.size)
    return inner


def const_index(e: ir.Expr) -> int | None:
    """The value of an index expression that is a literal (possibly converted)."""
    while isinstance(e, ir.Convert):
        e = e.operand
    if isinstance(e, ir.Constant) and not isinstance(e.value, bool):
        return int(e.value)
    return None


#: the node kinds a literal-only expression is built of (its leaves are ``Constant``s)
_CONST_NODES = (
    ir.Constant,
    ir.Convert,
    ir.Unary,
    ir.Swizzle,
    ir.MatrixSwizzle,
    ir.Binary,
    ir.Select,
    ir.Construct,
    ir.InitList,
    ir.Index,
    ir.Member,
)


def is_const(e: ir.Expr) -> bool:
    """Whether ``e`` is built from literals only (no variables, calls or side effects)."""
    return all(isinstance(n, _CONST_NODES) for n in walk(e))
