"""GLSL spelling of writes: l-values, ``Assign``, ``IncDec`` and out arguments.

GLSL can assign to names, members, elements and swizzles, and assignment is an expression.
A matrix swizzle of several elements (``M._m01_m20 = v``) is no GLSL l-value: it becomes a
helper taking the matrix ``inout``; so do ``++``/``--`` on matrices stored as arrays.
"""

from __future__ import annotations

from collections.abc import Callable

from cgpy.backends.glsl import helpers as H
from cgpy.backends.glsl.analysis import (
    bare,
    call_text,
    element,
    elements_tag,
    is_constant,
    normalize_target,
    wrapped,
)
from cgpy.backends.glsl.context import Context
from cgpy.backends.glsl.helpers import SWIZZLE, GlslBackendError, Helpers
from cgpy.backends.glsl.types import GlslTypes, is_array_matrix, is_glsl_scalar, literal
from cgpy.ir import nodes as N
from cgpy.ir.types import VOID, MatrixType, StructType, Type, VectorType


def is_multi_swizzle(e: N.Expr) -> bool:
    return isinstance(e, N.MatrixSwizzle) and len(e.elements) > 1


class AssignmentWriter:
    """Mixed into ``ExprWriter``, which provides ``expr``, ``tag`` and ``index_value``."""

    ctx: Context
    types: GlslTypes
    helpers: Helpers

    def expr(self, e: N.Expr) -> str:
        raise NotImplementedError

    def tag(self, t: Type) -> str:
        raise NotImplementedError

    def index_value(self, i: N.Expr) -> str:
        raise NotImplementedError

    def out_arg(self, a: N.Expr) -> str:
        target = normalize_target(a)
        if is_multi_swizzle(target):
            raise GlslBackendError("matrix swizzle out argument outside a write-back call")
        return self.lvalue(target)

    def needs_write_back(self, directions: list[N.Direction], args: list[N.Expr]) -> bool:
        return any(
            d is not N.Direction.IN and is_multi_swizzle(normalize_target(a))
            for d, a in zip(directions, args, strict=True)
        )

    def write_back_call(
        self,
        directions: list[N.Direction],
        types: list[Type],
        result: Type,
        args: list[N.Expr],
        spell: Callable[[list[str]], str],
    ) -> str:
        """A call whose out arguments include matrix swizzles of several elements: a wrapper
        takes each such matrix ``inout``, passes the callee a vector and stores it back."""
        name = self.ctx.namer.fresh("cg_write_back")
        params: list[str] = []
        before: list[str] = []
        after: list[str] = []
        inner: list[str] = []
        outer: list[str] = []
        for k, (d, t, a) in enumerate(zip(directions, types, args, strict=True)):
            target = normalize_target(a)
            if d is not N.Direction.IN and is_multi_swizzle(target):
                assert isinstance(target, N.MatrixSwizzle)
                mt = target.base.type
                params.append(f"inout {self.types.decl(mt, f'm{k}')}")
                outer.append(self.lvalue(target.base))
                cells = [element(f"m{k}", mt, r, c) for r, c in target.elements]
                init = self.types.zero(t)
                if d is N.Direction.INOUT:
                    init = f"{self.types.name(t)}({', '.join(cells)})"
                before.append(f"{self.types.decl(t, f't{k}')} = {init};")
                after.extend(f"{cell} = t{k}.{SWIZZLE[i]};" for i, cell in enumerate(cells))
                inner.append(f"t{k}")
            elif d is N.Direction.IN and is_constant(a):
                inner.append(self.expr(a))  # constants stay literal (texel offsets)
            else:
                qual = "" if d is N.Direction.IN else d.value + " "
                params.append(qual + self.types.decl(t, f"a{k}"))
                outer.append(self.expr(a) if d is N.Direction.IN else self.out_arg(a))
                inner.append(f"a{k}")
        if result == VOID:
            body = [*before, f"{spell(inner)};", *after]
        else:
            body = [
                *before,
                f"{self.types.decl(result, 'r')} = {spell(inner)};",
                *after,
                "return r;",
            ]
        self.ctx.pending.append(H.function(self.types, result, name, params, body))
        return call_text(name, outer)

    def lvalue(self, e: N.Expr) -> str:
        e = normalize_target(e)
        if isinstance(e, N.VarRef):
            return self.ctx.var_name(e.var)
        if isinstance(e, N.Member):
            struct = e.base.type
            if not isinstance(struct, StructType):
                raise GlslBackendError(f"member .{e.field} of non-struct {struct}")
            return f"{self.lvalue(e.base)}.{self.ctx.field_name(struct, e.field)}"
        if isinstance(e, N.Index):
            base = self.lvalue(e.base)
            if is_glsl_scalar(e.base.type):
                return base
            return f"{base}[{self.index_value(e.index)}]{self.types.element_suffix(e.base.type)}"
        if isinstance(e, N.Swizzle):
            return f"{self.lvalue(e.base)}.{''.join(SWIZZLE[c] for c in e.components)}"
        if isinstance(e, N.MatrixSwizzle) and len(e.elements) == 1:
            r, c = e.elements[0]
            return element(self.lvalue(e.base), e.base.type, r, c)
        raise GlslBackendError(f"{type(e).__name__} is not an l-value")

    def assign(self, e: N.Assign) -> str:
        target = normalize_target(e.target)
        value = self.expr(e.value)
        if isinstance(target, N.MatrixSwizzle) and len(target.elements) > 1:
            mt = target.base.type
            name = f"cg_mswz_set_{self.tag(mt)}_{elements_tag(target.elements)}"
            if not self.helpers.has(name):
                lines = [
                    f"{element('m', mt, r, c)} = v.{SWIZZLE[k]};"
                    for k, (r, c) in enumerate(target.elements)
                ]
                params = [f"inout {self.types.decl(mt, 'm')}", self.types.decl(target.type, "v")]
                text = H.function(self.types, target.type, name, params, [*lines, "return v;"])
                self.helpers.add(name, text)
            return call_text(name, [self.lvalue(target.base), value])
        return wrapped(f"({self.lvalue(target)} = {bare(value)})")

    def inc_dec(self, e: N.IncDec) -> str:
        target = normalize_target(e.target)
        t = target.type
        op = "++" if e.delta > 0 else "--"
        swz = target if isinstance(target, N.MatrixSwizzle) and len(target.elements) > 1 else None
        if swz is None and not is_array_matrix(t):
            lv = self.lvalue(target)
            return wrapped(f"({op}{lv})" if e.prefix else f"({lv}{op})")
        base = swz.base if swz is not None else target
        bt = base.type
        assert isinstance(bt, MatrixType)  # a swizzled matrix, or a matrix kept as rows
        when = "pre" if e.prefix else "post"
        kind = "inc" if e.delta > 0 else "dec"
        name = f"cg_{when}{kind}_{self.tag(bt)}"
        if swz is not None:
            name += "_" + elements_tag(swz.elements)
        if not self.helpers.has(name):
            one = literal(t.kind, 1) if isinstance(t, (VectorType, MatrixType)) else "1"
            sign = "+" if e.delta > 0 else "-"
            if swz is not None:
                cells = [element("m", bt, r, c) for r, c in swz.elements]
                value = f"{self.types.name(t)}({', '.join(cells)})"
                steps = [f"{cell} = {cell} {sign} {one};" for cell in cells]
            else:
                value = "m"
                steps = [
                    f"{element('m', bt, r, c)} = {element('m', bt, r, c)} {sign} {one};"
                    for r in range(bt.rows)
                    for c in range(bt.cols)
                ]
            body = (
                [*steps, f"return {value};"]
                if e.prefix
                else [f"{self.types.decl(t, 'old')} = {value};", *steps, "return old;"]
            )
            params = [f"inout {self.types.decl(bt, 'm')}"]
            self.helpers.add(name, H.function(self.types, t, name, params, body))
        return call_text(name, [self.lvalue(base)])
