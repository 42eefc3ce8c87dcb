"""GLSL spelling of writes: l-values, ``Assign``, ``IncDec`` and out arguments.

GLSL can assign to names, members, elements and swizzles, and assignment is an expression.
A matrix swizzle of several elements (``M._m01_m20 = v``) is no GLSL l-value: it becomes a
helper taking the matrix ``inout``; so do ``++``/``--`` on matrices stored as arrays.
"""

from __future__ import annotations

from cgpy.backends import glsl_helpers as H
from cgpy.backends.glsl_analysis import element, elements_tag, normalize_target
from cgpy.backends.glsl_context import Context, unsupported
from cgpy.backends.glsl_helpers import SWIZZLE, GlslBackendError, Helpers
from cgpy.backends.glsl_types import GlslTypes, is_array_matrix, is_glsl_scalar, literal
from cgpy.ir import nodes as N
from cgpy.ir.types import MatrixType, StructType, Type, VectorType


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
        if isinstance(target, N.MatrixSwizzle) and len(target.elements) > 1:
            raise unsupported("a matrix swizzle of several elements as an out argument", a.span)
        return self.lvalue(target)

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
            return f"{name}({self.lvalue(target.base)}, {value})"
        return f"({self.lvalue(target)} = {value})"

    def inc_dec(self, e: N.IncDec) -> str:
        target = normalize_target(e.target)
        t = target.type
        op = "++" if e.delta > 0 else "--"
        multi = isinstance(target, N.MatrixSwizzle) and len(target.elements) > 1
        if not multi and not is_array_matrix(t):
            lv = self.lvalue(target)
            return f"({op}{lv})" if e.prefix else f"({lv}{op})"
        base = target.base if multi else target
        bt = base.type
        when = "pre" if e.prefix else "post"
        kind = "inc" if e.delta > 0 else "dec"
        name = f"cg_{when}{kind}_{self.tag(bt)}"
        if multi:
            name += "_" + elements_tag(target.elements)
        if not self.helpers.has(name):
            one = literal(t.kind, 1) if isinstance(t, (VectorType, MatrixType)) else "1"
            sign = "+" if e.delta > 0 else "-"
            if multi:
                cells = [element("m", bt, r, c) for r, c in target.elements]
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
        return f"{name}({self.lvalue(base)})"
