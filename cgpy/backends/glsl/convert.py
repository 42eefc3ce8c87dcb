"""GLSL spelling of conversions (``Convert``) and constructors (``Construct``, ``InitList``).

Scalars and vectors use GLSL's constructors (which smear and convert); a native matrix is
built from its Cg rows (GLSL columns), so GLSL's ``matRxC(...)`` fills it in Cg's order, and
``mat3(m4)`` is the upper-left block.  A smear into a matrix names every element (GLSL's
``mat3(s)`` is diagonal).  Conversions GLSL cannot write as one expression go through
generated helpers that list the components.
"""

from __future__ import annotations

from cgpy.backends.glsl import helpers as H
from cgpy.backends.glsl.analysis import call_text, is_simple
from cgpy.backends.glsl.helpers import SWIZZLE, GlslBackendError, Helpers
from cgpy.backends.glsl.types import (
    GlslTypes,
    glsl_kind,
    is_glsl_scalar,
    is_native_matrix,
    same_glsl_kind,
)
from cgpy.ir import nodes as N
from cgpy.ir.types import (
    ArrayType,
    MatrixType,
    ScalarType,
    StructType,
    Type,
    VectorType,
    component_count,
    holds_sampler,
    numeric_kind,
)


class ConversionWriter:
    """Mixed into ``ExprWriter``, which provides ``expr`` and ``tag``."""

    types: GlslTypes
    helpers: Helpers

    def expr(self, e: N.Expr) -> str:
        raise NotImplementedError

    def tag(self, t: Type) -> str:
        raise NotImplementedError

    def convert(self, e: N.Convert) -> str:
        return self.conversion(self.expr(e.operand), e.operand.type, e.type, is_simple(e.operand))

    def conversion(self, src: str, f: Type, t: Type, simple: bool) -> str:
        if self.types.name(f) == self.types.name(t):
            return src
        if isinstance(t, (ScalarType, VectorType)) and isinstance(f, (ScalarType, VectorType)):
            return self.vector_conversion(src, f, t)
        if isinstance(t, MatrixType) and is_glsl_scalar(f):
            row_t = self.types.row_type(t)
            row = self.vector_conversion("a0" if not simple else src, f, row_t)
            if simple:
                return self.types.from_rows(t, [row] * t.rows)
            name = f"cg_smear_{self.tag(f)}_{self.tag(t)}"
            H.simple_function(
                self.types,
                self.helpers,
                name,
                t,
                [f],
                lambda x: self.types.from_rows(t, [row] * t.rows),
            )
            return call_text(name, [src])
        same = isinstance(f, (VectorType, MatrixType)) and same_glsl_kind(f.kind, numeric_kind(t))
        if same and glsl_kind(numeric_kind(f)) == "f":
            nf, nt = component_count(f), component_count(t)
            if isinstance(f, VectorType) and is_native_matrix(t) and nf == nt:
                return f"{self.types.name(t)}({src})"
            if is_native_matrix(f) and isinstance(t, VectorType) and nf == nt and nt > 1:
                return f"{self.types.name(t)}({src})"
            if (
                is_native_matrix(f)
                and is_native_matrix(t)
                and t.rows <= f.rows
                and t.cols <= f.cols
            ):
                return f"{self.types.name(t)}({src})"
        if isinstance(f, MatrixType) and is_glsl_scalar(t):
            first = H.components(self.types, src, f)[0]
            return self.vector_conversion(first, ScalarType(f.kind), t)
        return self.generic_conversion(src, f, t)

    def vector_conversion(self, src: str, f: Type, t: Type) -> str:
        """Scalars and vectors: smear, truncate, change kind."""
        nf, nt = component_count(f), component_count(t)
        same = same_glsl_kind(numeric_kind(f), numeric_kind(t))
        if is_glsl_scalar(f):
            if nt == 1:
                return src if same else f"{self.types.name(t)}({src})"
            return f"{self.types.name(t)}({src})"
        if nt < nf:
            src = f"{src}.{SWIZZLE[:nt]}"
        elif nt > nf:
            raise GlslBackendError(f"conversion of {f} to the longer {t}")
        return src if same else f"{self.types.name(t)}({src})"

    def generic_conversion(self, src: str, f: Type, t: Type) -> str:
        nf, nt = component_count(f), component_count(t)
        if nt > nf and nf != 1:
            raise GlslBackendError(f"conversion of {f} to the larger {t}")
        name = f"cg_cvt_{self.tag(f)}_{self.tag(t)}"

        def body(x: list[str]) -> str:
            comps = H.components(self.types, x[0], f)
            if len(comps) == 1:
                comps = comps * nt
            if isinstance(t, MatrixType) and isinstance(f, MatrixType) and nf != nt:
                comps = [  # the upper-left block
                    H.components(self.types, x[0], f)[r * f.cols + c]
                    for r in range(t.rows)
                    for c in range(t.cols)
                ]
            return H.build(self.types, t, comps)

        H.simple_function(self.types, self.helpers, name, t, [f], body)
        return call_text(name, [src])

    def construct(self, e: N.Construct) -> str:
        return self.build_from(e.type, e.args, e.span)

    def build_from(self, t: Type, args: list[N.Expr], span: object) -> str:
        texts = [self.expr(a) for a in args]
        if is_glsl_scalar(t):
            return self.vector_conversion(texts[0], args[0].type, t) if args else self.types.zero(t)
        if isinstance(t, VectorType):
            return call_text(self.types.name(t), texts)
        if not isinstance(t, MatrixType):
            raise GlslBackendError(f"constructor of {t}")
        if len(args) == 1 and is_glsl_scalar(args[0].type):
            return self.conversion(texts[0], args[0].type, t, is_simple(args[0]))
        if is_native_matrix(t):
            return call_text(self.types.name(t), texts)
        arg_types = [a.type for a in args]
        if all(is_simple(a) for a in args):
            comps = [
                c
                for x, at in zip(texts, arg_types, strict=True)
                for c in H.components(self.types, x, at)
            ]
            return H.build(self.types, t, comps)
        name = f"cg_ctor_{self.tag(t)}_" + "_".join(self.tag(at) for at in arg_types)

        def body(x: list[str]) -> str:
            comps = [
                c
                for xi, at in zip(x, arg_types, strict=True)
                for c in H.components(self.types, xi, at)
            ]
            return H.build(self.types, t, comps)

        H.simple_function(self.types, self.helpers, name, t, arg_types, body)
        return call_text(name, texts)

    def init_list(self, e: N.InitList) -> str:
        t = e.type
        if isinstance(t, ArrayType):
            parts = [self.types.wrap_element(t, self.expr(x)) for x in e.elements]
            return call_text(self.types.name(t), parts)
        if isinstance(t, StructType):
            parts = []
            for fld, x in zip(t.fields, e.elements, strict=True):
                if holds_sampler(fld.type):
                    continue  # GLSL's struct has no sampler member (sema traced the sampler)
                parts.append(self.expr(x))
            return call_text(self.types.name(t), parts)
        return self.build_from(t, e.elements, e.span)
