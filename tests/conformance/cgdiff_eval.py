"""Reference evaluation of generated programs: Cg's semantics over ``Val`` lanes.

Independent of cgpy's front end: it reads the generator's own tree (``cgdiff_ast``), so a
mistake of the checker (a wrong implicit conversion, a misread swizzle) shows up as both
backends disagreeing with the reference.  Control flow runs per lane under masks like a GPU's;
a lane whose branch or loop condition is too close to call is *poisoned*: none of its outputs
is compared.
"""

from __future__ import annotations

import cgdiff_bounds as B
import cgdiff_intrinsics as R
import numpy as np
from cgdiff_ast import (
    Asg,
    Bin,
    Break,
    Call,
    CallStmt,
    Case,
    Cast,
    Continue,
    Ctor,
    Decl,
    Expr,
    For,
    Idx,
    If,
    Lit,
    MSwz,
    Return,
    Sel,
    Stmt,
    Swz,
    Un,
    Var,
    While,
)
from cgdiff_bounds import INF, Val
from cgdiff_types import Ty

SWIZZLE = {c: i for i, c in enumerate("xyzw")} | {c: i for i, c in enumerate("rgba")}
MAX_ITERATIONS = 64


def _expand(x: Val, shape: tuple[int, ...]) -> Val:
    """A scalar (L,) smeared to (L, *shape)."""
    if x.v.ndim - 1 == len(shape):
        return x
    idx = (slice(None),) + (None,) * len(shape)
    full = (x.v.shape[0], *shape)

    def spread(a: np.ndarray | None) -> np.ndarray | None:
        return None if a is None else np.broadcast_to(a[idx], full)

    return Val(spread(x.v), spread(x.e), spread(x.mass), spread(x.terms))


def convert_to(x: Val, src: Ty, dst: Ty) -> Val:
    """An implicit or explicit conversion (Cg's rules, as ``(dst)x``)."""
    x = B.convert(x, dst.kind)
    lanes = x.v.shape[0]
    if src.shape == dst.shape:
        return x
    if src.is_scalar or src.shape == (1,):  # smear (a float1 smears like a scalar)
        s = x if src.is_scalar else x[:, 0]
        return _expand(s, dst.shape) if dst.shape else s
    if dst.is_scalar:  # truncation to the first component
        return Val(x.v.reshape(lanes, -1)[:, 0], x.e.reshape(lanes, -1)[:, 0])
    if src.is_vector and dst.is_vector:
        return x[:, : dst.shape[0]]
    if src.is_matrix and dst.is_matrix:
        return x[:, : dst.shape[0], : dst.shape[1]]
    # a same-count vector ↔ matrix reshape, row by row
    return Val(x.v.reshape(lanes, *dst.shape), x.e.reshape(lanes, *dst.shape))


def _flat(x: Val, ty: Ty) -> Val:
    lanes = x.v.shape[0]

    def flat(a: np.ndarray | None) -> np.ndarray | None:
        return None if a is None else np.broadcast_to(a, x.v.shape).reshape(lanes, ty.size)

    return Val(flat(x.v), flat(x.e), flat(x.mass), flat(x.terms))


class Evaluator:
    """Runs a case's body over ``lanes`` lanes from exact inputs ``env``."""

    def __init__(self, lanes: int, env: dict[str, Val], types: dict[str, Ty]):
        self.lanes = lanes
        self.env = dict(env)
        self.types = dict(types)
        self.poison = np.zeros(lanes, bool)
        #: lanes that ran break/continue/return in the current iteration or function
        self.stopped = np.zeros(lanes, bool)
        self.broken = np.zeros(lanes, bool)
        self.returned = np.zeros(lanes, bool)

    # -- expressions
    def expr(self, x: Expr) -> Val:
        match x:
            case Var():
                return self.env[x.name]
            case Lit():
                if x.ty.kind == "bool":
                    return Val(np.full(self.lanes, bool(x.value)), 0.0)
                if x.ty.kind == "int":
                    return Val(np.full(self.lanes, int(x.value), np.int64), 0.0)
                value = float(np.float32(x.value))
                return Val(np.full(self.lanes, value), 0.0)
            case Swz():
                base = self.expr(x.base)
                idx = [SWIZZLE[c] for c in x.comps]
                if x.base.ty.is_scalar:
                    base = Val(base.v[:, None], base.e[:, None])
                out = base[:, idx]
                return out[:, 0] if x.ty.is_scalar else out
            case MSwz():
                base = self.expr(x.base)
                rows = [r for r, _ in x.elems]
                cols = [c for _, c in x.elems]
                out = base[:, rows, cols]
                return out[:, 0] if x.ty.is_scalar else out
            case Idx():
                return self._index(self.expr(x.base), self.expr(x.index), x.base.ty)
            case Un():
                a = self.expr(x.x)
                if x.op == "!":
                    return B.not_(a)
                return B.ineg(a) if x.ty.kind == "int" else B.neg(a)
            case Bin():
                return self._binary(x)
            case Sel():
                c = self.expr(x.c)
                a = convert_to(self.expr(x.a), x.a.ty, x.ty)
                b = convert_to(self.expr(x.b), x.b.ty, x.ty)
                if x.c.ty.is_scalar and not x.ty.is_scalar:
                    c = _expand(c, x.ty.shape)
                return B.where(c, a, b)
            case Ctor():
                parts = [
                    _flat(convert_to(self.expr(a), a.ty, a.ty.with_kind(x.ty.kind)), a.ty)
                    for a in x.args
                ]
                shape = (self.lanes, *x.ty.shape) if x.ty.shape else (self.lanes,)

                def joined(key: str) -> np.ndarray:
                    return np.concatenate([getattr(p, key)() for p in parts], axis=1).reshape(shape)

                v = np.concatenate([p.v for p in parts], axis=1).reshape(shape)
                e = np.concatenate([p.e for p in parts], axis=1).reshape(shape)
                if any(p.mass is not None for p in parts):
                    return Val(v, e, joined("sum_mass"), joined("sum_terms"))
                return Val(v, e)
            case Cast():
                return convert_to(self.expr(x.x), x.x.ty, x.ty)
            case Call():
                args = [
                    convert_to(self.expr(a), a.ty, a.ty.with_kind("float"))
                    if a.ty.kind == "half"
                    else self.expr(a)
                    for a in x.args
                ]
                return R.evaluate(x.name, args, tuple(a.ty for a in x.args))
        raise TypeError(x)

    def _index(self, base: Val, index: Val, base_ty: Ty) -> Val:
        n = base_ty.shape[0]
        i = np.clip(index.v, 0, n - 1)
        lanes = np.arange(self.lanes)
        out = base[lanes, i]
        bad = (index.e > 0) | (index.v < 0) | (index.v >= n)
        e = np.where(bad.reshape((-1,) + (1,) * (out.e.ndim - 1)), INF, out.e)
        return Val(out.v, e, out.mass, out.terms)

    def _binary(self, x: Bin) -> Val:
        if x.op in ("+", "-") and x.ty.is_float:
            return self._sum(x)
        return self.binary(x.op, self.expr(x.a), x.a.ty, self.expr(x.b), x.b.ty, x.ty)

    def _sum(self, x: Bin) -> Val:
        """A chain of ``+``/``-`` (and negations) of one type, summed as a whole: the
        compiler may evaluate it in any order (``cgdiff_bounds.total``)."""
        terms: list[Val] = []

        def collect(node: Expr, negate: bool) -> None:
            if isinstance(node, Bin) and node.op in ("+", "-") and node.ty == x.ty:
                collect(node.a, negate)
                collect(node.b, negate ^ (node.op == "-"))
            elif isinstance(node, Un) and node.op == "-" and node.ty == x.ty:
                collect(node.x, not negate)
            else:
                t = convert_to(self.expr(node), node.ty, x.ty)
                terms.append(B.neg(t) if negate else t)

        collect(x, False)
        return B.total(terms)

    def binary(self, op: str, a: Val, at: Ty, b: Val, bt: Ty, ty: Ty) -> Val:
        """``a op b`` with Cg's conversions: both operands to the result's kind (the
        operands' common kind for comparisons), scalars smeared to the result's shape."""
        if op in ("&&", "||"):
            a, b = _converted(a, at, b, bt, Ty("bool", ty.shape))
            return B.and_(a, b) if op == "&&" else B.or_(a, b)
        if op in ("<", "<=", ">", ">=", "==", "!="):
            a, b = _converted(a, at, b, bt, Ty(_operand_kind(at.kind, bt.kind), ty.shape))
            return B.compare(op, a, b)
        a, b = _converted(a, at, b, bt, ty)
        if ty.kind == "int":
            fn = {"+": B.iadd, "-": B.isub, "*": B.imul, "/": B.idiv, "%": B.imod}[op]
        else:
            fn = {"+": B.add, "-": B.sub, "*": B.mul, "/": B.div}[op]
        return fn(a, b)

    # -- statements
    def run(self, body: tuple[Stmt, ...]) -> None:
        self.block(body, np.ones(self.lanes, bool))

    def block(self, body: tuple[Stmt, ...], mask: np.ndarray) -> None:
        for s in body:
            live = mask & ~self.stopped
            if not live.any():
                return
            self.stmt(s, live)

    def _cond(self, c: Val, mask: np.ndarray) -> np.ndarray:
        self.poison |= mask & (c.e > 0)
        return c.v.astype(bool)

    def stmt(self, s: Stmt, mask: np.ndarray) -> None:
        match s:
            case Decl():
                value = convert_to(self.expr(s.init), s.init.ty, s.ty)
                self.types[s.name] = s.ty
                old = self.env.get(s.name)
                self.env[s.name] = value if old is None else _merge(mask, value, old)
            case Asg():
                self._assign(s, mask)
            case CallStmt():
                self._call_stmt(s, mask)
            case If():
                c = self._cond(self.expr(s.cond), mask)
                self.block(s.then, mask & c)
                if s.els is not None:
                    self.block(s.els, mask & ~c)
            case For() | While():
                self._loop(s, mask)
            case Break():
                self.broken |= mask
                self.stopped |= mask
            case Continue():
                self.stopped |= mask
            case Return():
                self.returned |= mask
                self.stopped |= mask
            case _:
                raise TypeError(s)

    def _loop(self, s: For | While, mask: np.ndarray) -> None:
        outer_stopped, outer_broken = self.stopped, self.broken
        self.broken = np.zeros(self.lanes, bool)
        self.types[s.var] = Ty("int")
        counter = Val(np.zeros(self.lanes, np.int64), 0.0)
        old = self.env.get(s.var)
        self.env[s.var] = counter if old is None else _merge(mask, counter, old)
        active = mask.copy()
        first = True
        for _ in range(MAX_ITERATIONS):
            if not (isinstance(s, While) and s.do_while and first):
                bound = self.expr(s.bound)
                test = B.compare("<", self.env[s.var], B.convert(bound, "int"))
                active &= self._cond(test, active)
            first = False
            if not active.any():
                break
            self.stopped = outer_stopped.copy()
            if isinstance(s, While):
                self._step(s.var, active)
                self.block(s.body, active)
            else:
                self.block(s.body, active)
                active &= ~self.broken
                self._step(s.var, active)
            active &= ~self.broken & ~self.returned
        else:
            self.poison |= active  # did not finish: no comparison for those lanes
        self.stopped = outer_stopped | self.returned
        self.broken = outer_broken

    def _step(self, var: str, mask: np.ndarray) -> None:
        one = Val(np.ones(self.lanes, np.int64), 0.0)
        cur = self.env[var]
        self.env[var] = _merge(mask, B.iadd(cur, one), cur)

    def _assign(self, s: Asg, mask: np.ndarray) -> None:
        target_ty = s.target.ty
        value = self.expr(s.value)
        if s.op != "=":
            cur = self.expr(s.target)
            value = self.binary(s.op[0], cur, target_ty, value, s.value.ty, target_ty)
        else:
            value = convert_to(value, s.value.ty, target_ty)
        self.store(s.target, value, mask)

    def store(self, target: Expr, value: Val, mask: np.ndarray) -> None:
        match target:
            case Var():
                self.env[target.name] = _merge(mask, value, self.env[target.name])
            case Swz():
                base = self.expr(target.base)
                idx = [SWIZZLE[c] for c in target.comps]
                v, e = base.v.copy(), base.e.copy()
                val = value if not target.ty.is_scalar else Val(value.v[:, None], value.e[:, None])
                v[:, idx] = val.v
                e[:, idx] = val.e
                self.store(target.base, Val(v, e), mask)
            case MSwz():
                base = self.expr(target.base)
                v, e = base.v.copy(), base.e.copy()
                val = value if not target.ty.is_scalar else Val(value.v[:, None], value.e[:, None])
                for k, (r, c) in enumerate(target.elems):
                    v[:, r, c] = val.v[:, k]
                    e[:, r, c] = val.e[:, k]
                self.store(target.base, Val(v, e), mask)
            case Idx():
                base = self.expr(target.base)
                index = self.expr(target.index)
                v, e = base.v.copy(), base.e.copy()
                lanes = np.arange(self.lanes)
                i = np.clip(index.v, 0, target.base.ty.shape[0] - 1)
                v[lanes, i] = value.v
                e[lanes, i] = value.e
                self.poison |= mask & (index.e > 0)
                self.store(target.base, Val(v, e), mask)
            case _:
                raise TypeError(target)

    def _call_stmt(self, s: CallStmt, mask: np.ndarray) -> None:
        call = s.call
        n_in = {"modf": 1, "frexp": 1, "sincos": 1}[call.name]
        ins = [self.expr(a) for a in call.args[:n_in]]
        result, *outs = R.evaluate_out(call.name, ins)
        for target, value in zip(call.args[n_in:], outs, strict=True):
            self.store(target, value, mask)
        if s.result is not None and result is not None:
            self.store(s.result, convert_to(result, call.ty, s.result.ty), mask)


def _merge(mask: np.ndarray, new: Val, old: Val) -> Val:
    m = mask.reshape((-1,) + (1,) * (new.v.ndim - 1))
    return Val(np.where(m, new.v, old.v), np.where(m, new.e, old.e))


def _converted(a: Val, at: Ty, b: Val, bt: Ty, ty: Ty) -> tuple[Val, Val]:
    return convert_to(a, at, ty), convert_to(b, bt, ty)


def _operand_kind(a: str, b: str) -> str:
    for k in ("float", "half", "int", "bool"):
        if k in (a, b):
            return k
    raise ValueError((a, b))


def reference(case: Case, env: dict[str, Val]) -> tuple[dict[str, Val], np.ndarray]:
    """Every output's reference value and bound, and the poisoned lanes."""
    types = {i.name: i.ty for i in case.inputs} | {o.name: o.ty for o in case.outputs}
    env = dict(env)
    for o in case.outputs:  # outputs start undefined: unknown until written
        shape = (case.lanes, *o.ty.shape) if o.ty.shape else (case.lanes,)
        env[o.name] = Val(np.zeros(shape, o.ty.dtype), INF)
    ev = Evaluator(case.lanes, env, types)
    ev.run(case.body)
    return {o.name: ev.env[o.name] for o in case.outputs}, ev.poison
