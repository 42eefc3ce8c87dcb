"""Unsized array parameters (``float sum(float a[], int n)``): one copy per argument size.

Cg lets a parameter's first dimension be left out; the parameter then takes an ``in`` array of
any size, and ``a.length`` is that size (cgc inlines every call, so each call site sees its own
array).  GLSL has no such parameters, and NumPy code wants a shape, so each size a function is
called with gets its own copy of the function with the parameter sized, its ``.length`` a
constant.  The checker types the parameter ``ArrayType(element, 0)`` and ``.length`` of it as
a ``Member(..., "length")``; after this pass neither is left in the program.
"""

from __future__ import annotations

from cgpy.core import dataclass as dc
from cgpy.core.source import Span
from cgpy.ir import nodes as ir
from cgpy.ir.types import INT, ArrayType, Type
from cgpy.ir.walk import walk
from cgpy.sema.samplers import clone_function


def has_unsized(fn: ir.Function) -> bool:
    return any(_unsized(p.var.type) for p in fn.params)


def _unsized(t: Type) -> bool:
    return isinstance(t, ArrayType) and t.size == 0


def size_unsized(order: list[ir.Function], entry: ir.Function) -> list[ir.Function]:
    """``order`` (callees before callers) with each function of unsized parameters replaced by
    its copies for the sizes it is called with."""
    if not any(has_unsized(fn) for fn in order):
        return order
    out: list[ir.Function] = []
    done: set[ir.Function] = set()
    copies: dict[tuple[ir.Function, tuple[int, ...]], ir.Function] = {}

    def visit(fn: ir.Function) -> None:
        if fn in done:
            return
        done.add(fn)
        if fn.body is not None:
            for node in list(walk(fn.body)):
                if isinstance(node, ir.Call):
                    callee = node.function
                    if has_unsized(callee):
                        node.function = copy_for(callee, node.args)
                    visit(node.function)
            _lengths(fn)
        out.append(fn)

    def copy_for(fn: ir.Function, args: list[ir.Expr]) -> ir.Function:
        sizes = tuple(
            a.type.size if _unsized(p.var.type) and isinstance(a.type, ArrayType) else -1
            for p, a in zip(fn.params, args, strict=True)
        )
        key = (fn, sizes)
        found = copies.get(key)
        if found is None:
            found = clone_function(fn, f"_n{len(copies) + 1}")
            for p, n in zip(found.params, sizes, strict=True):
                if n >= 0:
                    assert isinstance(p.var.type, ArrayType)
                    p.var.type = ArrayType(p.var.type.element, n)
            copies[key] = found
        return found

    visit(entry)
    return out


def _lengths(fn: ir.Function) -> None:
    """Each ``a.length`` of a (now sized) parameter becomes its constant."""
    assert fn.body is not None
    for node in walk(fn.body):
        for f in dc.fields(node):  # type: ignore[arg-type]
            value = getattr(node, f.name)
            if isinstance(value, list):
                setattr(node, f.name, [_length_of(x) for x in value])
            elif isinstance(value, ir.Member):
                setattr(node, f.name, _length_of(value))


def _length_of(x: object) -> object:
    if isinstance(x, ir.Member) and x.field == "length" and isinstance(x.base.type, ArrayType):
        size = x.base.type.size
        if size:
            span: Span | None = x.span
            return ir.Constant(INT, size, span)
    return x
