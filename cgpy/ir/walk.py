"""The one generic traversal of IR trees: every nested expression and statement, in source order.

``children(node)`` is defined once for every node class, from its dataclass fields: the fields
that hold nodes or lists of nodes, in declaration order (which is source order: ``For``'s
``init``, ``cond``, ``step``, ``body``).  Everything that visits "every node" or "every
statement" goes through here; code emitters, which handle each node kind in their own way, keep
their per-node dispatch and use these helpers for the generic parts.

``walk(node)``               ``node`` and everything beneath it, parents before children
``tagged(roots, tags, tag)`` the nodes of those walks whose class has a tag, with it
``statements(stmt)``         the statements directly inside ``stmt`` (a block's body, an ``if``'s
                             branches, a ``for``'s init and body, a loop's body)
``expressions(stmt)``        the expressions directly in ``stmt`` (not in nested statements)
``referenced_variables``, ``called_functions``  what a tree reads and calls
``sampler_lookup_order(entry)``  the samplers an entry's texture lookups read, in the order it
                             makes them (cgc's assembly profiles give out texture units so)
"""

from __future__ import annotations

import copy
import re
from collections.abc import Callable, Iterable, Iterator
from operator import attrgetter

from cgpy.core import dataclass as dc
from cgpy.ir import nodes as ir
from cgpy.ir.types import SamplerType

#: fields that never hold a child node (types, spans, variables, callees, overload records)
_SKIP = {"type", "span", "var", "function", "overload"}


#: the words of a field's annotation that name no node: a field annotated with these alone
#: (``op: BinaryOp``, ``components: tuple[int, ...]``, ``value: bool | int | float``) holds
#: none, and the walker does not look there
_PLAIN_WORDS = frozenset(
    {"bool", "int", "float", "str", "tuple", "None", "BinaryOp", "UnaryOp", "ConvertKind"}
)
_WORD = re.compile(r"\w+")


def _may_hold_node(annotation: object) -> bool:
    """Whether a field with this annotation may hold a node (any annotation that is not a
    string of plain words may)."""
    if not isinstance(annotation, str):
        return True
    return not set(_WORD.findall(annotation)) <= _PLAIN_WORDS


#: per node class, the fields that may hold child nodes (filled on first use)
_CHILD_FIELDS: dict[type, tuple[str, ...]] = {}


def _child_fields(cls: type) -> tuple[str, ...]:
    """The fields of ``cls`` that may hold child nodes (none for a non-dataclass node class,
    which a backend then reports as unknown when it meets it)."""
    fields = _CHILD_FIELDS.get(cls)
    if fields is None:
        fields = ()
        if dc.is_dataclass(cls):
            fields = tuple(
                f.name for f in dc.fields(cls) if f.name not in _SKIP and _may_hold_node(f.type)
            )
        _CHILD_FIELDS[cls] = fields
    return fields


#: per node class, a function giving the list of the nodes directly beneath one, or None for a
#: class without child fields (a leaf: a variable, a constant); made on first use.  ``walk`` is
#: the compiler's most called helper, and a generator with a ``getattr`` and an ``isinstance``
#: per field and item cost a third of the sampler analysis
_KIDS: dict[type, Callable[[object], list[ir.Expr | ir.Stmt]] | None] = {}
_NODE = (ir.Expr, ir.Stmt)
_UNSEEN = object()


def _nodes_of(values: tuple[object, ...]) -> list[ir.Expr | ir.Stmt]:
    """The nodes among field values (a node, a list of nodes and others, anything else)."""
    out: list[ir.Expr | ir.Stmt] = []
    for value in values:
        if isinstance(value, list):
            out.extend(item for item in value if isinstance(item, _NODE))
        elif isinstance(value, _NODE):
            out.append(value)
    return out


def _make_kids(cls: type) -> Callable[[object], list[ir.Expr | ir.Stmt]] | None:
    fields = _child_fields(cls)
    if not fields:
        fn = None
    elif len(fields) == 1:
        name = fields[0]

        def one(node: object) -> list[ir.Expr | ir.Stmt]:
            value = getattr(node, name)
            if isinstance(value, list):
                return [item for item in value if isinstance(item, _NODE)]
            return [value] if isinstance(value, _NODE) else []

        fn = one
    elif len(fields) == 2:
        get_two = attrgetter(*fields)

        def two(node: object) -> list[ir.Expr | ir.Stmt]:
            # most such nodes hold two nodes (an operator's operands, an index and its base)
            a, b = get_two(node)
            if isinstance(a, _NODE) and isinstance(b, _NODE):
                return [a, b]
            return _nodes_of((a, b))

        fn = two
    else:
        get = attrgetter(*fields)

        def kids(node: object) -> list[ir.Expr | ir.Stmt]:
            return _nodes_of(get(node))

        fn = kids
    _KIDS[cls] = fn
    return fn


def _kids(node: object) -> list[ir.Expr | ir.Stmt]:
    fn = _KIDS.get(node.__class__, _UNSEEN)
    if fn is _UNSEEN:
        fn = _make_kids(node.__class__)
    return fn(node) if fn is not None else []  # type: ignore[operator]


def children(node: ir.Expr | ir.Stmt) -> Iterator[ir.Expr | ir.Stmt]:
    """The nodes directly beneath ``node``, in source order."""
    return iter(_kids(node))


def child_list(node: ir.Expr | ir.Stmt) -> list[ir.Expr | ir.Stmt]:
    """``children(node)`` as a new list (for the passes that ask it of every node)."""
    return _kids(node)


Node = ir.Expr | ir.Stmt


def map_children(node: Node, fn: Callable[[Node], Node], *, in_place: bool = False) -> Node:
    """``node`` with each node directly beneath it replaced by ``fn`` of it (a list field item by
    item): a shallow copy of ``node``, or ``node`` itself changed where ``in_place``."""
    new = node if in_place else copy.copy(node)
    for name in _child_fields(type(node)):
        value = getattr(node, name)
        if isinstance(value, list):
            setattr(new, name, [fn(x) if isinstance(x, (ir.Expr, ir.Stmt)) else x for x in value])
        elif isinstance(value, (ir.Expr, ir.Stmt)):
            setattr(new, name, fn(value))
    return new


def walk(node: ir.Expr | ir.Stmt) -> Iterator[ir.Expr | ir.Stmt]:
    """``node`` and everything beneath it, parents before children."""
    stack = [node]
    pop, push = stack.pop, stack.extend
    kids_of, make, unseen = _KIDS.get, _make_kids, _UNSEEN
    while stack:
        n = pop()
        yield n
        fn = kids_of(n.__class__, unseen)
        if fn is None:
            continue  # a leaf
        if fn is unseen:
            fn = make(n.__class__)
            if fn is None:
                continue
        kids = fn(n)  # type: ignore[operator]
        if kids:
            kids.reverse()
            push(kids)


def tagged(
    roots: Iterable[ir.Expr | ir.Stmt], tags: dict[type, int], tag: Callable[[type], int]
) -> list[tuple[int, ir.Expr | ir.Stmt]]:
    """The nodes of ``walk(root)`` for each root in turn, in that order, that have a tag: a
    class's tag is ``tags[cls]``, which ``tag(cls)`` gives (and should put there) where it is
    not there yet; 0 means untagged.  The same visit as ``walk``, in one loop without a
    generator, for a pass that looks at a few kinds of node among all of a program's."""
    out: list[tuple[int, ir.Expr | ir.Stmt]] = []
    append, tag_of = out.append, tags.get
    kids_of, make, unseen = _KIDS.get, _make_kids, _UNSEEN
    for root in roots:
        stack = [root]
        pop, push = stack.pop, stack.extend
        while stack:
            n = pop()
            cls = n.__class__
            t = tag_of(cls)
            if t is None:
                t = tag(cls)
            if t:
                append((t, n))
            fn = kids_of(cls, unseen)
            if fn is None:
                continue  # a leaf
            if fn is unseen:
                fn = make(cls)
                if fn is None:
                    continue
            kids = fn(n)  # type: ignore[operator]
            if kids:
                kids.reverse()
                push(kids)
    return out


def statements(stmt: ir.Stmt) -> list[ir.Stmt]:
    """The statements directly inside ``stmt``, in source order."""
    return [c for c in _kids(stmt) if isinstance(c, ir.Stmt)]


def expressions(stmt: ir.Stmt) -> list[ir.Expr]:
    """The expressions directly in ``stmt`` (not those of nested statements)."""
    return [c for c in _kids(stmt) if isinstance(c, ir.Expr)]


def referenced_variables(node: ir.Expr | ir.Stmt) -> set[ir.Variable]:
    return {n.var for n in walk(node) if isinstance(n, ir.VarRef)}


def called_functions(node: ir.Expr | ir.Stmt) -> list[ir.Function]:
    return [n.function for n in walk(node) if isinstance(n, ir.Call)]


def _sampler_path(
    expr: ir.Expr, env: dict[ir.Variable, tuple[ir.Variable, tuple[ir.Access, ...]] | None]
) -> tuple[ir.Variable, tuple[ir.Access, ...]] | None:
    """(root, path) of a sampler expression that names one uniform leaf (``IN.texture``,
    ``maps[1]``, a called function's sampler parameter as its caller passed it); None for
    anything else (an index not constant)."""
    if isinstance(expr, ir.VarRef):
        return env[expr.var] if expr.var in env else (expr.var, ())
    if isinstance(expr, ir.Member):
        base = _sampler_path(expr.base, env)
        return None if base is None else (base[0], (*base[1], ir.Access(member=expr.field)))
    if isinstance(expr, ir.Index) and isinstance(expr.index, ir.Constant):
        base = _sampler_path(expr.base, env)
        index = int(expr.index.value)
        return None if base is None else (base[0], (*base[1], ir.Access(index=index)))
    return None


def sampler_lookup_order(entry: ir.Function) -> list[tuple[ir.Variable, tuple[ir.Access, ...]]]:
    """The samplers the entry's standard-library calls read (texture lookups and queries), each
    once, in the order the program makes those calls: operands before the call that takes
    them, a called function's body at its call (its sampler parameters as the caller's
    samplers), statements in order, a loop's body before its step.  cgc's assembly profiles
    give texture units in this order (``uniform sampler2D a, b`` read ``tex2D(b, ...)``
    first: b is unit 0), after the samplers written with a ``TEXUNITn`` of their own; what
    no call reaches gets none.  A lookup whose value is then unused still counts here (cgc
    drops it first)."""
    order: list[tuple[ir.Variable, tuple[ir.Access, ...]]] = []
    seen: set[tuple[ir.Variable, tuple[ir.Access, ...]]] = set()
    Env = dict[ir.Variable, tuple[ir.Variable, tuple[ir.Access, ...]] | None]

    def visit(node: ir.Expr | ir.Stmt, env: Env, depth: int) -> None:
        if isinstance(node, ir.For):
            parts: list[ir.Expr | ir.Stmt] = [*node.init]
            parts += [node.cond] if node.cond is not None else []
            parts += [node.body, *node.step]
            for part in parts:
                visit(part, env, depth)
            return
        for child in children(node):
            visit(child, env, depth)
        if isinstance(node, ir.IntrinsicCall):
            for arg in node.args:
                if isinstance(arg.type, SamplerType):
                    found = _sampler_path(arg, env)
                    if found is not None and found not in seen:
                        seen.add(found)
                        order.append(found)
        elif isinstance(node, ir.Call) and node.function.body is not None and depth < 64:
            inner: Env = {}
            for param, arg in zip(node.function.params, node.args, strict=False):
                if isinstance(param.var.type, SamplerType):
                    inner[param.var] = _sampler_path(arg, env)
            visit(node.function.body, inner, depth + 1)

    if entry.body is not None:
        visit(entry.body, {}, 0)
    return order

