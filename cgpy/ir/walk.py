"""The one generic traversal of IR trees: every nested expression and statement, in source order.

``children(node)`` is defined once for every node class, from its dataclass fields: the fields
that hold nodes or lists of nodes, in declaration order (which is source order: ``For``'s
``init``, ``cond``, ``step``, ``body``).  Everything that visits "every node" or "every
statement" goes through here; code emitters, which handle each node kind in their own way, keep
their per-node dispatch and use these helpers for the generic parts.

``walk(node)``               ``node`` and everything beneath it, parents before children
``statements(stmt)``         the statements directly inside ``stmt`` (a block's body, an ``if``'s
                             branches, a ``for``'s init and body, a loop's body)
``expressions(stmt)``        the expressions directly in ``stmt`` (not in nested statements)
``referenced_variables``, ``called_functions``  what a tree reads and calls
"""

from __future__ import annotations

from collections.abc import Iterator

from cgpy.core import dataclass as dc
from cgpy.ir import nodes as ir

#: fields that never hold a child node (types, spans, variables, callees, overload records)
_SKIP = {"type", "span", "var", "function", "overload"}


#: per node class, the fields that may hold child nodes (filled on first use)
_CHILD_FIELDS: dict[type, tuple[str, ...]] = {}


def _child_fields(cls: type) -> tuple[str, ...]:
    """The fields of ``cls`` that may hold child nodes (none for a non-dataclass node class,
    which a backend then reports as unknown when it meets it)."""
    fields = _CHILD_FIELDS.get(cls)
    if fields is None:
        fields = ()
        if dc.is_dataclass(cls):
            fields = tuple(f.name for f in dc.fields(cls) if f.name not in _SKIP)
        _CHILD_FIELDS[cls] = fields
    return fields


def children(node: ir.Expr | ir.Stmt) -> Iterator[ir.Expr | ir.Stmt]:
    """The nodes directly beneath ``node``, in source order."""
    for name in _child_fields(type(node)):
        value = getattr(node, name)
        items = value if isinstance(value, list) else [value]
        for item in items:
            if isinstance(item, (ir.Expr, ir.Stmt)):
                yield item


def walk(node: ir.Expr | ir.Stmt) -> Iterator[ir.Expr | ir.Stmt]:
    """``node`` and everything beneath it, parents before children."""
    stack = [node]
    while stack:
        n = stack.pop()
        yield n
        stack.extend(reversed(list(children(n))))


def statements(stmt: ir.Stmt) -> list[ir.Stmt]:
    """The statements directly inside ``stmt``, in source order."""
    return [c for c in children(stmt) if isinstance(c, ir.Stmt)]


def expressions(stmt: ir.Stmt) -> list[ir.Expr]:
    """The expressions directly in ``stmt`` (not those of nested statements)."""
    return [c for c in children(stmt) if isinstance(c, ir.Expr)]


def referenced_variables(node: ir.Expr | ir.Stmt) -> set[ir.Variable]:
    return {n.var for n in walk(node) if isinstance(n, ir.VarRef)}


def called_functions(node: ir.Expr | ir.Stmt) -> list[ir.Function]:
    return [n.function for n in walk(node) if isinstance(n, ir.Call)]
