"""Generic traversal of IR trees: every nested expression and statement, in source order."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator

from cgpy.ir import nodes as ir

_SKIP = {"type", "span", "var", "function", "overload"}


def children(node: object) -> Iterator[ir.Expr | ir.Stmt]:
    for f in dataclasses.fields(node):  # type: ignore[arg-type]
        if f.name in _SKIP:
            continue
        value = getattr(node, f.name)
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


def referenced_variables(node: ir.Expr | ir.Stmt) -> set[ir.Variable]:
    return {n.var for n in walk(node) if isinstance(n, ir.VarRef)}


def called_functions(node: ir.Expr | ir.Stmt) -> list[ir.Function]:
    return [n.function for n in walk(node) if isinstance(n, ir.Call)]
