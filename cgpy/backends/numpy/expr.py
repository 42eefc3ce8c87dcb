"""Expressions and l-values of the NumPy backend's code generator.

``ExprEmitter`` is mixed into the function emitter: ``e(expr)`` returns Python code for an IR
expression (one NumPy operation per node; constant subtrees hoisted to module constants), and
may first emit statements for side effects (assignments, ``++``, calls, whose results go to
temporaries).  ``lvalue(expr)`` gives a place's load code and a ``store`` that writes a value
under a mask by rebuilding the containers along the path (values are never changed in place).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, Protocol

from cgpy.backends.numpy.factoring import Factored
from cgpy.backends.numpy.values import (
    DT,
    const_index,
    dt_code,
    is_const,
    is_floating,
    is_ndarray,
    unsupported,
    value_shape,
)
from cgpy.core.dataclass import dataclass
from cgpy.core.source import Span
from cgpy.ir import nodes as ir
from cgpy.ir.types import (
    VOID,
    ArrayType,
    MatrixType,
    ScalarKind,
    ScalarType,
    StructType,
    Type,
    VectorType,
    component_count,
    scalar_kind,
)
from cgpy.stdlib.records import overload_of

_ARITH = {ir.BinaryOp.ADD, ir.BinaryOp.SUB, ir.BinaryOp.MUL, ir.BinaryOp.DIV}
_PY_OPS = {
    ir.BinaryOp.ADD: "+",
    ir.BinaryOp.SUB: "-",
    ir.BinaryOp.MUL: "*",
    ir.BinaryOp.DIV: "/",
    ir.BinaryOp.LT: "<",
    ir.BinaryOp.LE: "<=",
    ir.BinaryOp.GT: ">",
    ir.BinaryOp.GE: ">=",
    ir.BinaryOp.EQ: "==",
    ir.BinaryOp.NE: "!=",
    ir.BinaryOp.AND: "&",
    ir.BinaryOp.OR: "|",
    ir.BinaryOp.BITAND: "&",
    ir.BinaryOp.BITOR: "|",
    ir.BinaryOp.BITXOR: "^",
    ir.BinaryOp.SHL: "<<",
    ir.BinaryOp.SHR: ">>",
}


def intrinsic_discards(call: ir.IntrinsicCall) -> bool:
    """Whether the intrinsic sema chose for ``call`` may discard lanes (its entry says so)."""
    ov = overload_of(call)
    return ov.intrinsic is not None and ov.intrinsic.discards


class ModuleState(Protocol):
    """What expression emission needs of the module being emitted (``emit.ModuleEmitter``)."""

    check: bool
    strict: bool
    #: each user function's name in the generated module
    fn_names: dict[ir.Function, str]
    #: per user function: whether it may discard lanes
    discards: dict[ir.Function, bool]
    #: the NumPy implementations the source calls as ``cg.<name>`` (None: the overload sema
    #: chose belongs to no table entry, an internal error the program reports)
    intrinsics: dict[str, Callable[..., Any] | None]
    #: the sums and dot products the GPU's compiler factors (``factoring.plan``), by node id
    factored: dict[int, Factored]

    def const(self, code: str, comment: str = "") -> str: ...

    def site(self, span: Span | None) -> int: ...


# ----------------------------------------------------------------------------- l-values


@dataclass
class LValue:
    """A place that can be read (``load``: code) and written (``store``: emits a statement)."""

    load: str
    store: Callable[[str, str | None], None]
    type: Type


class ExprEmitter:
    """Expression and l-value emission for ``FunctionEmitter`` (which provides the state)."""

    mod: ModuleState
    m: str | None
    synced: bool
    pending_discard: bool
    const_mode: bool

    def line(self, text: str) -> None:
        raise NotImplementedError

    def tmp(self, prefix: str = "_t") -> str:
        raise NotImplementedError

    def mcode(self) -> str:
        raise NotImplementedError

    def var_code(self, var: ir.Variable) -> str:
        raise NotImplementedError

    out: list[str]
    indent: int

    #: temporaries whose one use is the expression code they were returned as
    single_use: set[str]

    def bind(self, name: str, value: str) -> None:
        """``name = value``; a single-use temporary assigned just before is renamed instead."""
        prefix = "    " * self.indent + f"{value} = "
        if value in self.single_use and self.out and self.out[-1].startswith(prefix):
            self.out[-1] = "    " * self.indent + f"{name} = " + self.out[-1][len(prefix) :]
        else:
            self.line(f"{name} = {value}")

    # -- l-values
    def lvalue(self, t: ir.Expr) -> LValue:
        if isinstance(t, ir.VarRef):
            name = self.var_code(t.var)

            def store_var(v: str, m: str | None) -> None:
                if m is None:
                    self.bind(name, v)
                else:
                    self.line(f"{name} = rt.merge({m}, {v}, {name})")

            return LValue(name, store_var, t.type)
        if isinstance(t, ir.Swizzle):
            base = self.lvalue(t.base)
            load = self.swizzle_code(base.load, t.base.type, t.components)
            if not isinstance(t.base.type, VectorType):

                def store_scalar(v: str, m: str | None) -> None:
                    base.store(v, m)

                return LValue(load, store_scalar, t.type)

            def store_swz(v: str, m: str | None) -> None:
                comps = t.components
                if m is None and comps == tuple(range(component_count(t.base.type))):
                    base.store(v, None)
                else:
                    base.store(f"rt.set_swz({base.load}, {comps!r}, {v}, {m})", None)

            return LValue(load, store_swz, t.type)
        if isinstance(t, ir.MatrixSwizzle):
            base = self.lvalue(t.base)
            load = self.mswizzle_code(base.load, t.elements)

            def store_mswz(v: str, m: str | None) -> None:
                base.store(f"rt.set_mswz({base.load}, {t.elements!r}, {v}, {m})", None)

            return LValue(load, store_mswz, t.type)
        if isinstance(t, ir.Index):
            base = self.lvalue(t.base)
            k = const_index(t.index)
            if k is not None:
                load = self.index_code(base.load, t.base.type, k)

                def store_at(v: str, m: str | None) -> None:
                    base.store(f"rt.set_at({base.load}, {k}, {v}, {m})", None)

                return LValue(load, store_at, t.type)
            i = self.e(t.index)
            if not i.isidentifier():
                name = self.tmp()
                self.line(f"{name} = {i}")
                i = name
            load = f"rt.index({base.load}, {i})"

            def store_index(v: str, m: str | None) -> None:
                base.store(f"rt.set_index({base.load}, {i}, {v}, {m})", None)

            return LValue(load, store_index, t.type)
        if isinstance(t, ir.Member):
            base = self.lvalue(t.base)
            load = f"{base.load}[{t.field!r}]"

            def store_member(v: str, m: str | None) -> None:
                base.store(f"rt.set_member({base.load}, {t.field!r}, {v}, {m})", None)

            return LValue(load, store_member, t.type)
        raise unsupported(f"assignment to {type(t).__name__}", getattr(t, "span", None))

    # -- expressions
    def e(self, x: ir.Expr) -> str:
        if not self.const_mode and not isinstance(x, ir.Constant | ir.VarRef) and is_const(x):
            saved = self.const_mode
            self.const_mode = True
            try:
                code = self.e(x)
            finally:
                self.const_mode = saved
            return self.mod.const(code, str(x.type))
        handler = getattr(self, f"x_{type(x).__name__}", None)
        if handler is None:
            raise unsupported(f"the expression {type(x).__name__}", getattr(x, "span", None))
        result: str = handler(x)
        return result

    def checked(self, code: str, x: ir.Expr) -> str:
        if not self.mod.check or self.const_mode or not is_floating(x.type):
            return code
        return f"rt.chk(ctx, {self.mcode()}, {code}, {self.mod.site(x.span)})"

    def x_Constant(self, x: ir.Constant) -> str:
        v = x.value
        if isinstance(v, float) and not math.isfinite(v):
            lit = f"float({str(v)!r})"
        else:
            lit = repr(v)
        code = f"rt.const({dt_code(x.type)}, {lit})"
        return code if self.const_mode else self.mod.const(code)

    def x_VarRef(self, x: ir.VarRef) -> str:
        return self.var_code(x.var)

    def swizzle_code(self, b: str, base_t: Type, comps: tuple[int, ...]) -> str:
        n = len(comps)
        if not isinstance(base_t, VectorType):  # a scalar: every component is x
            return b if n == 1 else f"rt.smear({b}, ({n},))"
        if n == 1:
            return f"{b}[:, {comps[0]}]"
        if comps == tuple(range(base_t.size)):
            return b
        if comps == tuple(range(comps[0], comps[0] + n)):
            return f"{b}[:, {comps[0]}:{comps[0] + n}]"
        if len(set(comps)) == 1:
            return f"rt.smear({b}[:, {comps[0]}], ({n},))"
        return f"{b}[:, {list(comps)!r}]"

    def x_Swizzle(self, x: ir.Swizzle) -> str:
        return self.swizzle_code(self.e(x.base), x.base.type, x.components)

    def mswizzle_code(self, b: str, elements: tuple[tuple[int, int], ...]) -> str:
        if len(elements) == 1:
            return f"{b}[:, {elements[0][0]}, {elements[0][1]}]"
        rows = [r for r, _ in elements]
        cols = [c for _, c in elements]
        return f"{b}[:, {rows!r}, {cols!r}]"

    def x_MatrixSwizzle(self, x: ir.MatrixSwizzle) -> str:
        return self.mswizzle_code(self.e(x.base), x.elements)

    def index_code(self, b: str, base_t: Type, k: int) -> str:
        if is_ndarray(base_t):
            return f"{b}[:, {k}]"
        return f"rt.at({b}, {k})"

    def x_Index(self, x: ir.Index) -> str:
        b = self.e(x.base)
        k = const_index(x.index)
        if k is not None:
            return self.index_code(b, x.base.type, k)
        return f"rt.index({b}, {self.e(x.index)})"

    def x_Member(self, x: ir.Member) -> str:
        return f"{self.e(x.base)}[{x.field!r}]"

    def x_Unary(self, x: ir.Unary) -> str:
        o = self.e(x.operand)
        if x.op is ir.UnaryOp.NEG:
            return f"(-{o})"
        return f"(~{o})"

    def factored(self, x: ir.Expr) -> str | None:
        """``x`` as the GPU's compiler computes it where it factors a shared operand out
        (``factoring``); None where it does not."""
        f = self.mod.factored.get(id(x))
        if f is None or self.const_mode:
            return None
        if f.component:  # a dot of a vector whose components are one value
            ((other, _),) = f.terms
            assert not isinstance(other, Factored)
            return self.checked(f"rt.dot_factored({self.e(f.shared)}, {self.e(other)})", x)
        return self.checked(f"({self.e(f.shared)} * {self.factored_sum(f)})", x)

    def factored_sum(self, f: Factored) -> str:
        """The other factors of a factored sum, added (subtracted) as the source has them."""
        parts = []
        for k, (term, negative) in enumerate(f.terms):
            code = self.factored_sum(term) if isinstance(term, Factored) else self.e(term)
            parts.append(code if k == 0 else f"{'-' if negative else '+'} {code}")
        return f"({' '.join(parts)})"

    def x_Binary(self, x: ir.Binary) -> str:
        done = self.factored(x)
        if done is not None:
            return done
        a, b = self.e(x.left), self.e(x.right)
        op = x.op
        kind = scalar_kind(x.left.type)
        integral = kind is ScalarKind.INT
        if op is ir.BinaryOp.DIV and integral:
            return f"rt.idiv({a}, {b})"
        if op is ir.BinaryOp.MOD:
            return f"rt.imod({a}, {b})" if integral else self.checked(f"np.fmod({a}, {b})", x)
        if op in (ir.BinaryOp.SHL, ir.BinaryOp.SHR):
            rt_ = x.right.type
            if isinstance(rt_, ScalarType) and not isinstance(x.left.type, ScalarType):
                b = f"{b}[:, None]"
        code = f"({a} {_PY_OPS[op]} {b})"
        if op in _ARITH:
            return self.checked(code, x)
        return code

    def x_Select(self, x: ir.Select) -> str:
        c, a, b = self.e(x.cond), self.e(x.if_true), self.e(x.if_false)
        if not is_ndarray(x.type):
            return f"rt.select({c}, {a}, {b})"
        rank = len(value_shape(x.type)) - len(value_shape(x.cond.type))
        if rank > 0:
            c = f"{c}[:{', None' * rank}]"
        return f"np.where({c}, {a}, {b})"

    def x_Convert(self, x: ir.Convert) -> str:
        o = self.e(x.operand)
        src, dst = x.operand.type, x.type
        kind = x.kind
        if kind is ir.ConvertKind.SMEAR:
            o = f"rt.smear({o}, {value_shape(dst)!r})"
        elif kind is ir.ConvertKind.TRUNCATE:
            if isinstance(dst, ScalarType):
                o = f"{o}[:, 0]"
            elif isinstance(dst, VectorType):
                o = f"{o}[:, :{dst.size}]"
            else:
                raise unsupported(f"truncating {src} to {dst}", x.span)
        elif kind is ir.ConvertKind.MATRIX_BLOCK:
            if not isinstance(dst, MatrixType):
                raise unsupported(f"a matrix block of type {dst}", x.span)
            o = f"{o}[:, :{dst.rows}, :{dst.cols}]"
        elif kind is ir.ConvertKind.RESHAPE:
            if isinstance(dst, ScalarType):
                if isinstance(src, MatrixType):  # its first element (a 1x3 matrix as cgc)
                    o = f"rt.reshape({o}, ({src.rows * src.cols},))[:, 0]"
                else:
                    o = f"{o}[:, 0]"
            elif isinstance(src, ScalarType):
                o = f"rt.reshape({o}, {value_shape(dst)!r})"
            elif value_shape(src) != value_shape(dst):
                o = f"rt.reshape({o}, {value_shape(dst)!r})"
        sk, dk = scalar_kind(src), scalar_kind(dst)
        if sk is not dk and dk is not None:
            if dk is ScalarKind.BOOL:
                o = f"rt.to_bool({o})"
            else:
                o = f"rt.cast({o}, {DT[dk]})"
        return o

    def x_Construct(self, x: ir.Construct) -> str:
        parts = [self.e(a) for a in x.args]
        if len(parts) == 1 and value_shape(x.args[0].type) == value_shape(x.type):
            return parts[0]
        inner = ", ".join(parts) + ("," if len(parts) == 1 else "")
        return f"rt.cons({dt_code(x.type)}, {value_shape(x.type)!r}, ({inner}))"

    def x_InitList(self, x: ir.InitList) -> str:
        t = x.type
        parts = [self.e(a) for a in x.elements]
        if isinstance(t, StructType):
            pairs = zip(t.fields, parts, strict=True)
            return "{" + ", ".join(f"{f.name!r}: {p}" for f, p in pairs) + "}"
        if isinstance(t, ArrayType):
            return f"rt.stack(({', '.join(parts)},))"
        inner = ", ".join(parts) + ("," if len(parts) == 1 else "")
        return f"rt.cons({dt_code(t)}, {value_shape(t)!r}, ({inner}))"

    def x_Call(self, x: ir.Call) -> str:
        fn = x.function
        args: list[str] = []
        outs: list[tuple[int, LValue]] = []
        for i, p in enumerate(fn.params):
            if i < len(x.args):
                a = x.args[i]
            elif p.default is not None:
                a = p.default
            else:
                raise unsupported(f"a call of {fn.name} without argument {i + 1}", x.span)
            if p.direction is ir.Direction.IN:
                args.append(self.e(a))
            else:
                lv = self.lvalue(a)
                args.append(lv.load)
                outs.append((i, lv))
        code = f"{self.mod.fn_names[fn]}(ctx, g, {self.mcode()}{''.join(', ' + a for a in args)})"
        if self.mod.discards.get(fn):
            self.pending_discard = True
        # a callee sets ctx.mask for its own intrinsics: call it before anything that reads it
        t = self.tmp()
        self.line(f"{t} = {code}")
        self.synced = False
        if not outs:
            self.single_use.add(t)
            return t
        for k, (_, lv) in enumerate(outs, start=1):
            lv.store(f"{t}[{k}]", self.m)
        return f"{t}[0]"

    def x_IntrinsicCall(self, x: ir.IntrinsicCall) -> str:
        done = self.factored(x)
        if done is not None:
            return done
        ov = overload_of(x)  # as sema chose it: the table entry comes with it
        self.mod.intrinsics[x.name] = ov.intrinsic.numpy if ov.intrinsic is not None else None
        out_params = ov.out_params
        args: list[str] = []
        outs: list[LValue] = []
        for i, a in enumerate(x.args):
            if i in out_params:  # outputs only: the implementation returns them
                outs.append(self.lvalue(a))
            else:
                args.append(self.e(a))
        if not self.synced:
            self.line(f"ctx.mask = {self.mcode()}")
            self.synced = True
        code = f"cg.{x.name}(ctx{''.join(', ' + a for a in args)})"
        if intrinsic_discards(x):
            self.pending_discard = True
        if outs:
            t = self.tmp()
            self.line(f"{t} = {code}")
            for k, lv in enumerate(outs, start=1):
                lv.store(f"{t}[{k}]", self.m)
            code = f"{t}[0]"
            if x.type == VOID:
                return code
        if x.type == VOID:
            return code
        if self.mod.strict and is_ndarray(x.type):
            code = f"rt.expect({code}, {dt_code(x.type)}, {value_shape(x.type)!r}, {x.name!r})"
        return self.checked(code, x)

    def x_Assign(self, x: ir.Assign) -> str:
        v = self.e(x.value)
        if not v.isidentifier():
            t = self.tmp()
            self.line(f"{t} = {v}")
            v = t
        self.lvalue(x.target).store(v, self.m)
        return v

    def x_IncDec(self, x: ir.IncDec) -> str:
        lv = self.lvalue(x.target)
        old, new = self.tmp(), self.tmp()
        one = self.mod.const(f"rt.const({dt_code(x.type)}, 1)")
        self.line(f"{old} = {lv.load}")
        self.line(f"{new} = ({old} {'+' if x.delta > 0 else '-'} {one})")
        lv.store(new, self.m)
        return new if x.prefix else old
