"""The IR's one walker (``cgpy.ir.walk``): children in source order, once per node class."""

from __future__ import annotations

import dataclasses
import inspect
import typing

import cgpy
from cgpy.ir import nodes as ir
from cgpy.ir import walk as W
from cgpy.ir.types import BOOL, FLOAT, INT


def _var(name: str, t=FLOAT) -> ir.Variable:
    return ir.Variable(name, t, ir.Storage.LOCAL)


def test_walk_is_preorder_in_source_order():
    i, x = _var("i", INT), _var("x")
    init = ir.VarDecl(i, ir.Constant(INT, 0))
    cond = ir.Binary(BOOL, ir.BinaryOp.LT, ir.VarRef(i), ir.Constant(INT, 3))
    step = ir.IncDec(ir.VarRef(i), 1, prefix=False)
    then = ir.ExprStmt(ir.Assign(ir.VarRef(x), ir.Constant(FLOAT, 1.0)))
    branch = ir.If(ir.Constant(BOOL, True), then, ir.Discard())
    loop = ir.For([init], cond, [step], ir.Block([branch]))
    got = [type(n).__name__ for n in W.walk(loop)]
    assert got == [
        "For",
        "VarDecl",
        "Constant",  # init
        "Binary",
        "VarRef",
        "Constant",  # cond
        "IncDec",
        "VarRef",  # step
        "Block",
        "If",
        "Constant",
        "ExprStmt",
        "Assign",
        "VarRef",
        "Constant",
        "Discard",
    ]
    assert W.statements(loop) == [init, loop.body]
    assert W.expressions(loop) == [cond, step]
    assert W.statements(branch) == [then, branch.otherwise]
    assert W.expressions(branch) == [branch.cond]
    assert W.referenced_variables(loop) == {i, x}


def _node_classes() -> list[type]:
    return [
        c
        for _, c in inspect.getmembers(ir, inspect.isclass)
        if c.__module__ == ir.__name__
        and issubclass(c, ir.Expr | ir.Stmt)
        and dataclasses.is_dataclass(c)
    ]


def _mentions_node(hint: object) -> bool:
    if isinstance(hint, type):
        return issubclass(hint, ir.Expr | ir.Stmt)
    return any(_mentions_node(a) for a in typing.get_args(hint))


def test_fields_the_walker_skips_hold_no_nodes():
    """``children`` skips fields by name (types, spans, variables, callees, overloads); a node
    class with a child in such a field would hide it from every walk."""
    classes = _node_classes()
    assert len(classes) >= 25
    for cls in classes:
        hints = typing.get_type_hints(cls, vars(ir))
        for f in dataclasses.fields(cls):
            if f.name in W._SKIP:
                assert not _mentions_node(hints[f.name]), (cls.__name__, f.name)


def test_every_node_of_a_compiled_program_is_reached():
    p = cgpy.compile(
        """float4 main(float4 c : COLOR0, uniform sampler2D s) : COLOR {
            float4 r = 0;
            for (int i = 0; i < 2; i++) { r += tex2D(s, c.xy * i) * (c.x > 0.5 ? 1 : 2); }
            if (r.x < 0) discard;
            return r;
        }""",
        name="t.cg",
    )
    kinds = {type(n).__name__ for n in W.walk(p.ir.entry.body)}
    assert {"For", "If", "Discard", "Return", "IntrinsicCall", "Select", "Swizzle"} <= kinds
    calls = [n for n in W.walk(p.ir.entry.body) if isinstance(n, ir.IntrinsicCall)]
    assert [c.name for c in calls] == ["tex2D"]
    # the call's children are its arguments (the overload record is no child)
    assert list(W.children(calls[0])) == calls[0].args


def test_a_node_class_without_fields_has_no_children():
    class Odd(ir.Stmt):
        span = None

    assert list(W.children(Odd())) == []


def test_fields_skipped_for_their_annotation_hold_no_nodes():
    """``children`` also leaves out fields whose annotation names only plain values
    (``op: BinaryOp``, ``components: tuple[int, ...]``); every field whose type hint mentions a
    node is still looked at."""
    for cls in _node_classes():
        hints = typing.get_type_hints(cls, vars(ir))
        kept = set(W._child_fields(cls))
        for f in dataclasses.fields(cls):
            if f.name in W._SKIP:
                continue
            assert (f.name in kept) == _mentions_node(hints[f.name]), (cls.__name__, f.name)


def test_walk_meets_leaves_and_lists_alike():
    x, y = _var("x"), _var("y")
    ref_x, ref_y = ir.VarRef(x), ir.VarRef(y)
    one = ir.Constant(FLOAT, 1.0)
    call = ir.Construct(FLOAT, [ref_x, one])
    body = ir.Block([ir.ExprStmt(ir.Assign(ref_y, call)), ir.Return(None), ir.Break()])
    assert list(W.walk(ref_x)) == [ref_x]
    assert list(W.walk(body)) == [
        body, body.body[0], body.body[0].expr, ref_y, call, ref_x, one, body.body[1], body.body[2]
    ]
    assert W.child_list(call) == [ref_x, one] and W.child_list(one) == []


def test_tagged_gives_the_walks_nodes_of_the_tagged_classes_in_walk_order():
    i, x = _var("i", INT), _var("x")
    cond = ir.Binary(BOOL, ir.BinaryOp.LT, ir.VarRef(i), ir.Constant(INT, 3))
    body = ir.Block([ir.ExprStmt(ir.Assign(ir.VarRef(x), ir.Constant(FLOAT, 1.0)))])
    step = ir.IncDec(ir.VarRef(i), 1, prefix=False)
    loop = ir.For([ir.VarDecl(i, ir.Constant(INT, 0))], cond, [step], body)
    other = ir.Return(ir.VarRef(x))
    asked: list[type] = []

    def tag(cls: type) -> int:
        asked.append(cls)
        tags[cls] = {ir.VarRef: 1, ir.Assign: 2, ir.VarDecl: 3}.get(cls, 0)
        return tags[cls]

    tags: dict[type, int] = {}
    got = W.tagged(iter([loop, other]), tags, tag)
    want = [
        (tags[type(n)], n) for root in (loop, other) for n in W.walk(root) if tags[type(n)]
    ]
    assert got == want
    assert [t for t, _ in got] == [3, 1, 1, 2, 1, 1]  # decl, i < 3, i++, x = 1, return x
    assert len(asked) == len(set(asked))  # each class tagged once, then looked up
    assert W.tagged([], tags, tag) == []
