"""A vertex program's early ``return`` as the judge computes it: arbvp1 has no branches.

ARB_vertex_program has no branch instruction, so cgc flattens every ``if`` of an arbvp1 program
(asked of ``cgc -profile arbvp1``, Cg 3.1): the condition becomes a number, 0 or 1 (``SLT``,
``SGE``; ``==`` is ``SGE 0, |a - b|``, ``&&`` a ``MUL``, ``else`` ``SGE 0, |c|``); an arm's
predicate is the product of the conditions around it; every assignment under a predicate ``p``
is made where it stands, reading the values of the moment, as ``v = (e - v) * p + v`` (one
``MAD``; of the written components only); where the old value is dead (a local of the arm; the
``then`` arm of an ``if`` whose ``else`` assigns ``v`` before reading it; a register never
written) the assignment is plain.  ``c ? A : B`` with a scalar ``c`` is the ``if``/``else``,
with a vector ``c`` a per-component ``(A - B) * c + B``; loops are unrolled.  A ``return`` inside
an ``if`` writes the return value so and clears a "still running" flag, ``live = c * -1 + 1``
(a ``MAD``), which predicates everything after it: ``if (c) return A; ...; return B;`` is
``ret = A; live = 1 - c; ...; ret = (B - ret) * live + ret``.  (arbfp1 picks with ``CMP``,
which selects without arithmetic: a fragment program's branches compute what GLSL's do.)

What the judge computes is that program after Mesa's NIR optimiser, measured with NVIDIA's Cg
runtime on llvmpipe (``tests/oracle/test_flatten_oracle.py``): NIR rewrites ``a + b2f(c) * (b
- a)`` into ``bcsel(c, b, a)`` (``nir_opt_algebraic``, inexact), an exact select, wherever the
pattern is there to match: ``c`` a comparison's bool (``SLT``, ``SGE``, and their products)
and ``a`` the same value in both places.  So an assignment under an ``if`` (or a ``?:``) picks
exactly, an infinity in the arm not taken does not show, and ``(A - B) * 1 + B`` is ``A``, as
GLSL's branches compute.  The pattern is not there after a ``return`` inside an ``if``: ``live``
is ``1 - b2f(c)``, not a bool, so everything predicated by it is computed as the ``MAD``
writes it: ``(B - ret) * live + ret`` is NaN when the arm not taken (``B``, or the ``A``
returned) is infinite or NaN, and rounds where it is finite.  crt-royale's
``get_resized_mask_tile_size`` returns early under a condition its passes run alone do not
take, with a NaN in that arm: the judge's vertex outputs are NaN.

This pass computes that, for vertex programs only (``arithmetic="arbfp1"``; gp4vp and gp5vp have
branches): in a function with a ``return`` inside an ``if`` whose other paths go on, from that
``if`` on, every statement runs unconditionally, a return writes a return value and the flag,
and an assignment is plain where its old value is dead, a conditional assignment where no
return can have been taken before it (the exact select), and ``(e - v) * p + v`` where one can
(``p`` including ``live``).  Both backends compute those as written (Mesa finds no ``b2f`` to
fold in ``live``, as in the judge's program).

Not modelled (measured, and cgc-listing-dependent): cgc shares and negates subexpressions
across selects and folds a constant old value into a literal, which hides the pattern from NIR
in some programs (``float r = 7.0; if (c) r = inf;`` is NaN in the judge); a register read
before any write, which NIR folds to the other operand (``float u; if (c) u = 2.0;`` is 2).
Left as branches: an ``if`` whose arms hold a loop, ``break``, ``continue``, ``discard``, a
call with ``out`` parameters, an assignment to something other than a floating value held in a
variable, or an expression with an effect; an ``if`` with a ``return`` that is not at its
function's top level or is followed by such a statement.
"""

from __future__ import annotations

from cgpy.core.source import Span
from cgpy.ir import nodes as ir
from cgpy.ir.types import BOOL, FLOAT, VOID, MatrixType, ScalarKind, ScalarType, Type, VectorType
from cgpy.ir.walk import walk
from cgpy.sema.constant import fold

#: a predicate: a float expression whose value is 0 or 1, or None for "always"
Pred = ir.Expr | None


def flatten_returns(program: ir.Program) -> None:
    """Rewrite ``program`` in place so that both backends compute its early returns as the
    judge computes arbvp1's (see the module's text).  Only vertex programs change."""
    if program.stage is not ir.Stage.VERTEX:
        return
    pure = _PureFunctions(program.functions)
    taken = {g.var.unique_name for g in program.globals}
    for fn in program.functions:
        if fn.body is not None:
            _Flattener(pure, fn, taken).function()


class _PureFunctions:
    """Which user functions a flattened arm may call unconditionally: no ``out`` parameter
    and no write to anything but their own locals and parameters, nor a call that writes."""

    def __init__(self, functions: list[ir.Function]) -> None:
        self.pure: dict[int, bool] = {}
        for fn in functions:  # callees come first
            self.pure[id(fn)] = self._judge(fn)

    def __contains__(self, fn: ir.Function) -> bool:
        return self.pure.get(id(fn), False)

    def _judge(self, fn: ir.Function) -> bool:
        if fn.body is None or any(p.direction is not ir.Direction.IN for p in fn.params):
            return False
        for n in walk(fn.body):
            if isinstance(n, (ir.Assign, ir.IncDec)):
                root = _root(n.target)
                if root is None or root.storage not in (ir.Storage.LOCAL, ir.Storage.PARAM):
                    return False
            if isinstance(n, ir.Call) and n.function not in self:
                return False
            if isinstance(n, ir.IntrinsicCall) and n.overload.out_params:
                return False
            if isinstance(n, ir.Discard):
                return False
        return True


class _Flattener:
    """The rewrite of one function."""

    def __init__(self, pure: _PureFunctions, fn: ir.Function, taken: set[str]) -> None:
        self.pure = pure
        self.fn = fn
        #: the names a temporary must not take (the globals', the function's own)
        self.names = set(taken) | {p.var.unique_name for p in fn.params}
        assert fn.body is not None
        for n in walk(fn.body):
            if isinstance(n, ir.VarDecl):
                self.names.add(n.var.unique_name)
        #: the return value (None for a void function) and the "still running" flag
        self.ret: ir.Variable | None = None
        self.live: ir.Variable | None = None
        #: whether a return may have been taken before the statement being rewritten (on
        #: this path of the source: an else arm does not follow its then arm)
        self.returned = False
        #: whether the return value has been written (in the flattened program's order)
        self.ret_written = False

    def _temp(self, stem: str, t: Type, span: Span | None) -> ir.Variable:
        k = 1
        while f"flat_{stem}{k}" in self.names:
            k += 1
        name = f"flat_{stem}{k}"
        self.names.add(name)
        return ir.Variable(name, t, ir.Storage.LOCAL, span, unique_name=name)

    # ------------------------------------------------------------------ the function

    def function(self) -> None:
        body = self.fn.body
        assert body is not None
        first = next((i for i, s in enumerate(body.body) if self._starts(body.body, i)), None)
        if first is None:
            return
        stmts = body.body
        span = stmts[first].span
        out: list[ir.Stmt] = list(stmts[:first])
        self.live = self._temp("live", FLOAT, span)
        out.append(ir.VarDecl(self.live, _const(1.0, span), span))
        if self.fn.return_type != VOID:
            self.ret = self._temp("ret", self.fn.return_type, span)
            out.append(ir.VarDecl(self.ret, None, span))
        for s in stmts[first:]:
            out.extend(self.flat(s, None, top=True))
        if self.ret is not None:
            out.append(ir.Return(ir.VarRef(self.ret, span), span))
        body.body = out

    def _starts(self, stmts: list[ir.Stmt], i: int) -> bool:
        """Does the flattening start at ``stmts[i]``: an ``if`` with a return that some path
        through it does not take, and everything from it on flattens?"""
        s = stmts[i]
        if not isinstance(s, ir.If) or fold(s.cond) is not None or not _has_return(s):
            return False
        if _always_returns(s):
            return False  # if (c) return A; else return B;: no path goes on, nothing to flag
        return all(self._flattenable(t) for t in stmts[i:])

    # ------------------------------------------------------------------ the rewrite

    def flat(self, s: ir.Stmt, pred: Pred, top: bool = False,
             plain: frozenset[int] = frozenset()) -> list[ir.Stmt]:  # fmt: skip
        """``s`` (flattenable) run under ``pred``, as statements that run unconditionally.
        ``top``: no predicate and no return so far encloses ``s``; ``plain``: ids of the
        variables whose old values are dead here (their assignments need no select)."""
        span = s.span
        #: under nothing but the flag: where it is 0 the function has returned, and its
        #: locals are dead (cgc assigns them plainly)
        at_live = self.returned and pred is None
        outer = pred
        if self.returned:
            assert self.live is not None
            pred = _and(pred, ir.VarRef(self.live, span), span)
            top = False
        if isinstance(s, ir.Block):
            out: list[ir.Stmt] = []
            for t in s.body:  # (each statement takes the flag itself)
                out.extend(self.flat(t, outer, top, plain))
                if isinstance(t, ir.VarDecl):  # a local of the arm has no old value
                    plain = plain | {id(t.var)}
            return [ir.Block(out, span)]
        if isinstance(s, ir.VarDecl):
            return [s]
        if isinstance(s, ir.ExprStmt):
            if not isinstance(s.expr, ir.Assign):
                return [s]  # no effect (flattenable): computing it changes nothing
            a = s.expr
            root = _root(a.target)
            whole = isinstance(a.target, ir.VarRef)
            dead = root is not None and whole and (
                id(root) in plain or (at_live and self._local(root)))
            return [self._select(a.target, a.value, pred, dead, span)]
        if isinstance(s, ir.Return):
            return self._return(s, pred, plain)
        assert isinstance(s, ir.If)
        known = fold(s.cond)
        if known is not None:  # cgc drops the arm a constant condition never takes
            arm = s.then if known[0] else s.otherwise
            return [] if arm is None else self.flat(arm, pred, top, plain)
        c = self._temp("c", FLOAT, span)
        out = [ir.VarDecl(c, _and(pred, _as_float(s.cond), span), span)]
        n: ir.Variable | None = None
        if s.otherwise is not None:
            # the else arm's predicate, made before the then arm can change what the
            # condition reads: cgc's SGE 0, |c| is a bool as NIR sees it, not 1 - c
            n = self._temp("c", FLOAT, span)
            notc = _as_float(ir.Unary(BOOL, ir.UnaryOp.NOT, s.cond, span))
            out.append(ir.VarDecl(n, _and(pred, notc, span), span))
        then_plain: frozenset[int] = frozenset()
        if top and s.otherwise is not None:
            then_plain = frozenset(id(v) for v in _written_first(s.otherwise, self.ret))
        before = self.returned
        out.extend(self.flat(s.then, ir.VarRef(c, span), plain=then_plain))
        if s.otherwise is not None:
            assert n is not None
            after_then, self.returned = self.returned, before
            out.extend(self.flat(s.otherwise, ir.VarRef(n, span)))
            self.returned = self.returned or after_then
        return [ir.Block(out, span)]

    def _local(self, v: ir.Variable) -> bool:
        """A variable of this function that dies when it returns (not an out parameter)."""
        if v.storage is ir.Storage.LOCAL:
            return v is not self.ret
        return v.storage is ir.Storage.PARAM and any(
            p.var is v and p.direction is ir.Direction.IN for p in self.fn.params)

    def _select(self, target: ir.Expr, value: ir.Expr, pred: Pred, dead: bool,
                span: Span | None) -> ir.Stmt:  # fmt: skip
        """``target = value`` under ``pred``: plain where the old value is dead (or there
        is no predicate), the exact select (a conditional assignment) where no return can
        have been taken before, cgc's ``MAD`` where one can."""
        assign = ir.ExprStmt(ir.Assign(target, value, span), span)
        if pred is None or dead:
            return assign
        if not self.returned:
            return ir.If(_is_set(pred, span), assign, None, span)
        sel = _mad(value, target, _spread(pred, target.type, span), span)
        return ir.ExprStmt(ir.Assign(target, sel, span), span)

    def _return(self, s: ir.Return, pred: Pred, plain: frozenset[int]) -> list[ir.Stmt]:
        span = s.span
        assert self.live is not None
        out: list[ir.Stmt] = []
        if self.ret is not None and s.value is not None:
            # the return value's register is never written before: its old value is dead
            dead = not self.ret_written or id(self.ret) in plain
            out.append(self._select(ir.VarRef(self.ret, span), s.value, pred, dead, span))
            self.ret_written = True
        live = ir.VarRef(self.live, span)
        taken = pred if pred is not None else _const(1.0, span)
        # still running where this return was not taken: cgc's MAD c, -1, 1 (the first
        # time; live - p after, the same number)
        out.append(ir.ExprStmt(ir.Assign(live, _sub(live, taken, span), span), span))
        self.returned = True
        return out

    # ------------------------------------------------------------------ what flattens

    def _flattenable(self, s: ir.Stmt) -> bool:
        if isinstance(s, ir.Block):
            return all(self._flattenable(t) for t in s.body)
        if isinstance(s, ir.VarDecl):
            return s.init is None or self._pure(s.init)
        if isinstance(s, ir.ExprStmt):
            e = s.expr
            if isinstance(e, ir.Assign):
                return (_floating(e.target.type) and e.value.type == e.target.type
                        and _root(e.target) is not None
                        and self._pure(e.target) and self._pure(e.value))  # fmt: skip
            return self._pure(e)
        if isinstance(s, ir.If):
            known = fold(s.cond)
            if known is not None:
                arm = s.then if known[0] else s.otherwise
                return arm is None or self._flattenable(arm)
            return self._pure(s.cond) and all(
                self._flattenable(a) for a in (s.then, s.otherwise) if a is not None
            )
        if isinstance(s, ir.Return):
            if s.value is None:
                return self.fn.return_type == VOID
            return _floating(s.value.type) and self._pure(s.value)
        return False

    def _pure(self, e: ir.Expr) -> bool:
        """``e`` may be evaluated where its arm is not taken: nothing in it writes."""
        for n in walk(e):
            if isinstance(n, (ir.Assign, ir.IncDec)):
                return False
            if isinstance(n, ir.Call) and n.function not in self.pure:
                return False
            if isinstance(n, ir.IntrinsicCall) and n.overload.out_params:
                return False
        return True


def _has_return(s: ir.Stmt) -> bool:
    return any(isinstance(n, ir.Return) for n in walk(s))


def _always_returns(s: ir.Stmt) -> bool:
    """Does every path through ``s`` end in a return?"""
    if isinstance(s, ir.Return):
        return True
    if isinstance(s, ir.Block):
        return any(_always_returns(t) for t in s.body)
    if isinstance(s, ir.If):
        known = fold(s.cond)
        if known is not None:
            arm = s.then if known[0] else s.otherwise
            return arm is not None and _always_returns(arm)
        return s.otherwise is not None and _always_returns(s.then) and \
            _always_returns(s.otherwise)  # fmt: skip
    return False


def _root(target: ir.Expr) -> ir.Variable | None:
    """The variable an lvalue writes into (through swizzles, members, indices)."""
    while isinstance(target, (ir.Swizzle, ir.MatrixSwizzle, ir.Member, ir.Index)):
        target = target.base
    return target.var if isinstance(target, ir.VarRef) else None


def _written_first(s: ir.Stmt, ret: ir.Variable | None) -> set[ir.Variable]:
    """The variables ``s`` assigns whole, at its own level, before anything in it reads them
    (their old value is dead where ``s`` runs); ``ret`` too where ``s`` returns so."""
    body = s.body if isinstance(s, ir.Block) else [s]
    read: set[ir.Variable] = set()
    out: set[ir.Variable] = set()
    for t in body:
        if isinstance(t, ir.ExprStmt) and isinstance(t.expr, ir.Assign):
            a = t.expr
            read |= _reads(a.value)
            if isinstance(a.target, ir.VarRef) and a.target.var not in read:
                out.add(a.target.var)
            else:
                read |= _reads(a.target)
            continue
        if isinstance(t, ir.Return):
            if ret is not None:
                out.add(ret)
            break
        if isinstance(t, ir.If) and t.otherwise is not None and fold(t.cond) is None:
            # an else-if chain: what both of its arms write first (and the condition does
            # not read) is written first
            read |= _reads(t.cond)
            out |= (_written_first(t.then, ret) & _written_first(t.otherwise, ret)) - read
        elif isinstance(t, ir.Block):
            out |= _written_first(t, ret) - read
        read |= {n.var for n in walk(t) if isinstance(n, ir.VarRef)}
    return out


def _reads(e: ir.Expr) -> set[ir.Variable]:
    return {n.var for n in walk(e) if isinstance(n, ir.VarRef)}


# ---------------------------------------------------------------------- building the IR


def _floating(t: Type) -> bool:
    return isinstance(t, (ScalarType, VectorType, MatrixType)) and t.kind.is_floating


def _const(value: float, span: Span | None) -> ir.Constant:
    return ir.Constant(FLOAT, value, span)


def _as_float(cond: ir.Expr) -> ir.Expr:
    """A scalar bool as the number SLT makes of it (0 or 1)."""
    return ir.Convert(FLOAT, cond, ir.ConvertKind.KIND, False, cond.span)


def _is_set(p: ir.Expr, span: Span | None) -> ir.Expr:
    """The bool a predicate (0 or 1) stands for."""
    return ir.Binary(BOOL, ir.BinaryOp.NE, p, _const(0.0, span), span)


def _sub(a: ir.Expr, b: ir.Expr, span: Span | None) -> ir.Expr:
    return ir.Binary(FLOAT, ir.BinaryOp.SUB, a, b, span)


def _and(a: Pred, b: ir.Expr, span: Span | None) -> ir.Expr:
    """The product of two predicates (cgc's ``MUL`` of the conditions)."""
    return b if a is None else ir.Binary(FLOAT, ir.BinaryOp.MUL, a, b, span)


def _spread(p: ir.Expr, t: Type, span: Span | None) -> ir.Expr:
    """The predicate ``p`` (float) as a value of ``t``, every component the same."""
    assert isinstance(t, (ScalarType, VectorType, MatrixType))
    if isinstance(t, ScalarType):
        if t.kind is ScalarKind.FLOAT:
            return p
        return ir.Convert(t, p, ir.ConvertKind.KIND, True, span)
    return ir.Convert(t, p, ir.ConvertKind.SMEAR, True, span)


def _mad(new: ir.Expr, old: ir.Expr, p: ir.Expr, span: Span | None) -> ir.Expr:
    """``(new - old) * p + old``: cgc's ``ADD`` (or ``MAD``) then ``MAD``, each rounded."""
    t = old.type
    diff = ir.Binary(t, ir.BinaryOp.SUB, new, old, span)
    return ir.Binary(t, ir.BinaryOp.ADD, ir.Binary(t, ir.BinaryOp.MUL, diff, p, span), old, span)
