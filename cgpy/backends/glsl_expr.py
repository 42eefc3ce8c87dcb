"""GLSL spelling of IR expressions.

Every string ``ExprWriter.expr`` returns is *atomic*: a name, a literal, a call, an indexing or
a parenthesised expression, so it can stand as the operand of any operator or be swizzled.
Every operand is evaluated exactly once, as in Cg; where GLSL would need an operand twice (a
smear into a matrix, a matrix swizzle of a call) the writer uses it twice only when it is a
cheap pure expression, otherwise it calls a generated helper.  Cg evaluates both sides of
``&&``/``||`` and both arms of ``?:``; GLSL short-circuits, so those go through helpers when an
operand has side effects.
"""

from __future__ import annotations

import re

from cgpy.backends import glsl_helpers as H
from cgpy.backends.glsl_context import Context, unsupported
from cgpy.backends.glsl_helpers import SWIZZLE, GlslBackendError
from cgpy.backends.glsl_intrinsics import intrinsic_call
from cgpy.backends.glsl_types import (
    contains_sampler,
    glsl_kind,
    is_array_matrix,
    is_glsl_scalar,
    is_native_matrix,
    literal,
    same_glsl_kind,
    tag,
    vector_name,
)
from cgpy.ir import nodes as N
from cgpy.ir.types import (
    BOOL,
    ArrayType,
    MatrixType,
    ScalarKind,
    ScalarType,
    StructType,
    Type,
    VectorType,
    component_count,
    with_kind,
)

_OP_NAMES = {
    N.BinaryOp.ADD: "add",
    N.BinaryOp.SUB: "sub",
    N.BinaryOp.MUL: "mul",
    N.BinaryOp.DIV: "div",
    N.BinaryOp.MOD: "mod",
    N.BinaryOp.LT: "lt",
    N.BinaryOp.LE: "le",
    N.BinaryOp.GT: "gt",
    N.BinaryOp.GE: "ge",
    N.BinaryOp.EQ: "eq",
    N.BinaryOp.NE: "ne",
    N.BinaryOp.AND: "and",
    N.BinaryOp.OR: "or",
    N.BinaryOp.BITAND: "band",
    N.BinaryOp.BITOR: "bor",
    N.BinaryOp.BITXOR: "bxor",
    N.BinaryOp.SHL: "shl",
    N.BinaryOp.SHR: "shr",
}
_VECTOR_COMPARE = {
    N.BinaryOp.LT: "lessThan",
    N.BinaryOp.LE: "lessThanEqual",
    N.BinaryOp.GT: "greaterThan",
    N.BinaryOp.GE: "greaterThanEqual",
    N.BinaryOp.EQ: "equal",
    N.BinaryOp.NE: "notEqual",
}
_ARITH = (N.BinaryOp.ADD, N.BinaryOp.SUB, N.BinaryOp.MUL, N.BinaryOp.DIV)
_BITWISE = (N.BinaryOp.BITAND, N.BinaryOp.BITOR, N.BinaryOp.BITXOR, N.BinaryOp.SHL, N.BinaryOp.SHR)
_IDENT = re.compile(r"^[A-Za-z_]\w*$")
_NUMBER = re.compile(r"^[0-9][0-9.eE+\-]*u?$")


def is_atomic(text: str) -> bool:
    """Whether GLSL text needs no parentheses as an operand: a name, literal, call or (...)."""
    text = text.strip()
    if _IDENT.match(text) or _NUMBER.match(text) or text in ("true", "false"):
        return True
    m = re.match(r"^[A-Za-z_][\w\[\]]*\s*\(", text)
    start = m.end() - 1 if m else (0 if text.startswith("(") else -1)
    if start < 0:
        return False
    depth = 0
    for i in range(start, len(text)):
        ch = text[i]
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
            if depth == 0:
                return i == len(text) - 1
    return False


def atomic(text: str) -> str:
    return text if is_atomic(text) else f"({text})"


def children(e: N.Expr) -> list[N.Expr]:
    out: list[N.Expr] = []
    for value in vars(e).values():
        if isinstance(value, N.Expr):
            out.append(value)
        elif isinstance(value, list):
            out.extend(v for v in value if isinstance(v, N.Expr))
    return out


def is_pure(e: N.Expr) -> bool:
    """No side effects: no assignment, ++/--, user call or intrinsic with out parameters."""
    if isinstance(e, (N.Assign, N.IncDec, N.Call)):
        return False
    if isinstance(e, N.IntrinsicCall) and _has_out_args(e):
        return False
    return all(is_pure(c) for c in children(e))


def _has_out_args(e: N.IntrinsicCall) -> bool:
    from cgpy.backends.glsl_intrinsics import find_overload

    return bool(find_overload(e).out_params)


def is_simple(e: N.Expr) -> bool:
    """Cheap and pure enough to write twice."""
    if isinstance(e, (N.VarRef, N.Constant)):
        return True
    if isinstance(e, (N.Member, N.Swizzle, N.MatrixSwizzle)):
        return is_simple(e.base)
    if isinstance(e, N.Index):
        return is_simple(e.base) and isinstance(e.index, (N.Constant, N.VarRef))
    return False


def row_or_self(t: Type) -> Type:
    return VectorType(t.kind, t.cols) if isinstance(t, MatrixType) else t


def normalize_target(e: N.Expr) -> N.Expr:
    """Fold swizzles of swizzles (and of matrix swizzles) so l-values are GLSL-writable."""
    if isinstance(e, N.Swizzle):
        base = normalize_target(e.base)
        if isinstance(base, N.Swizzle):
            comps = tuple(base.components[c] for c in e.components)
            return N.Swizzle(e.type, base.base, comps, e.span)
        if isinstance(base, N.MatrixSwizzle):
            elems = tuple(base.elements[c] for c in e.components)
            return N.MatrixSwizzle(e.type, base.base, elems, e.span)
        if is_glsl_scalar(base.type) and len(e.components) == 1:
            return base
        return N.Swizzle(e.type, base, e.components, e.span)
    return e


def elements_tag(elements: tuple[tuple[int, int], ...]) -> str:
    return "_".join(f"m{r}{c}" for r, c in elements)


class ExprWriter:
    def __init__(self, ctx: Context) -> None:
        self.ctx = ctx
        self.types = ctx.types
        self.helpers = ctx.helpers

    # ------------------------------------------------------------------ dispatch

    def expr(self, e: N.Expr) -> str:
        method = HANDLERS.get(type(e))
        if method is None:
            raise GlslBackendError(f"GLSL backend has no handler for IR node {type(e).__name__}")
        return getattr(self, method)(e)

    def tag(self, t: Type) -> str:
        return tag(t, self.ctx.types.struct_name)

    # ------------------------------------------------------------------ leaves

    def constant(self, e: N.Constant) -> str:
        kind = e.type.kind if isinstance(e.type, (ScalarType, VectorType)) else ScalarKind.FLOAT
        text = literal(kind, e.value)
        if isinstance(e.type, VectorType) and e.type.size > 1:
            return f"{self.types.name(e.type)}({text})"
        return text

    def var_ref(self, e: N.VarRef) -> str:
        return self.ctx.var_name(e.var)

    # ------------------------------------------------------------------ access

    def static_uniform(self, e: N.Expr) -> str | None:
        """The uniform leaf a constant access path from a uniform root names, if any."""
        path: list[N.Access] = []
        node = e
        while isinstance(node, (N.Member, N.Index)):
            if isinstance(node, N.Member):
                path.append(N.Access(member=node.field))
            else:
                if not isinstance(node.base.type, ArrayType) or not isinstance(
                    node.index, N.Constant
                ):
                    return None
                path.append(N.Access(index=int(node.index.value)))
            node = node.base
        if not isinstance(node, N.VarRef):
            return None
        return self.ctx.uniform_leaf(node.var, tuple(reversed(path)))

    def member(self, e: N.Member) -> str:
        leaf = self.static_uniform(e)
        if leaf is not None:
            return leaf
        struct = e.base.type
        if not isinstance(struct, StructType):
            raise GlslBackendError(f"member .{e.field} of non-struct {struct}")
        if contains_sampler(e.type):
            raise unsupported(
                f"sampler member '{e.field}' reached other than as a uniform with constant indices",
                e.span,
            )
        return f"{self.expr(e.base)}.{self.ctx.field_name(struct, e.field)}"

    def index(self, e: N.Index) -> str:
        leaf = self.static_uniform(e)
        if leaf is not None:
            return leaf
        base = self.expr(e.base)
        if is_glsl_scalar(e.base.type):
            if is_pure(e.index):
                return base
            return f"({self.expr(e.index)}, {base})"
        return f"{base}[{self.index_value(e.index)}]"

    def index_value(self, i: N.Expr) -> str:
        text = self.expr(i)
        if isinstance(i.type, ScalarType) and i.type.kind is ScalarKind.INT:
            return text
        return f"int({text})"

    def swizzle(self, e: N.Swizzle) -> str:
        base_t = e.base.type
        base = self.expr(e.base)
        if is_glsl_scalar(base_t):
            if len(e.components) == 1:
                return base
            return f"{self.types.name(e.type)}({base})"
        if not isinstance(base_t, VectorType):
            raise GlslBackendError(f"swizzle of {base_t}")
        if list(e.components) == list(range(base_t.size)):
            return base
        return f"{base}.{''.join(SWIZZLE[c] for c in e.components)}"

    def matrix_swizzle(self, e: N.MatrixSwizzle) -> str:
        if len(e.elements) == 1:
            r, c = e.elements[0]
            return self.element(self.expr(e.base), e.base.type, r, c)
        if is_simple(e.base):
            base = self.expr(e.base)
            parts = [self.element(base, e.base.type, r, c) for r, c in e.elements]
            return f"{self.types.name(e.type)}({', '.join(parts)})"
        mt = e.base.type
        name = f"cg_mswz_{self.tag(mt)}_{elements_tag(e.elements)}"
        H.simple_function(
            self.types,
            self.helpers,
            name,
            e.type,
            [mt],
            lambda a: (
                f"{self.types.name(e.type)}("
                + ", ".join(self.element(a[0], mt, r, c) for r, c in e.elements)
                + ")"
            ),
        )
        return f"{name}({self.expr(e.base)})"

    @staticmethod
    def element(base: str, mt: Type, r: int, c: int) -> str:
        if isinstance(mt, MatrixType) and mt.cols == 1:
            return f"{base}[{r}]"
        return f"{base}[{r}][{c}]"

    # ------------------------------------------------------------------ operators

    def unary(self, e: N.Unary) -> str:
        return self.unop(e.op, e.operand.type, self.expr(e.operand))

    def unop(self, op: N.UnaryOp, t: Type, a: str) -> str:
        if isinstance(t, MatrixType) and (is_array_matrix(t) or op is not N.UnaryOp.NEG):
            kind = ScalarKind.BOOL if op is N.UnaryOp.NOT else t.kind
            result = MatrixType(kind, t.rows, t.cols)
            row_t = row_or_self(t)
            name = f"cg_{op.name.lower()}_{self.tag(t)}"
            H.rowwise(
                self.types, self.helpers, name, result, [t], lambda r: self.unop(op, row_t, r[0])
            )
            return f"{name}({a})"
        g = glsl_kind(t.kind) if isinstance(t, (ScalarType, VectorType, MatrixType)) else "f"
        if op is N.UnaryOp.NEG:
            return f"(-{a})"
        if op is N.UnaryOp.BITNOT and g == "i":
            return f"(~{a})"
        # logical not (and ~ on bools)
        if g != "b":
            a = f"{self.types.name(with_kind(t, ScalarKind.BOOL))}({a})"
        return f"(!{a})" if is_glsl_scalar(t) else f"not({a})"

    def binary(self, e: N.Binary) -> str:
        left, right = e.left, e.right
        # matrix ∘ smeared scalar: GLSL's own matrix-scalar operators are component-wise
        if e.op in _ARITH and is_native_matrix(e.type):
            for mat_side, other in ((left, right), (right, left)):
                if (
                    isinstance(other, N.Convert)
                    and is_glsl_scalar(other.operand.type)
                    and is_native_matrix(mat_side.type)
                ):
                    s = self.expr(other.operand)
                    if glsl_kind(other.operand.type.kind) != "f":
                        s = f"float({s})"
                    m = self.expr(mat_side)
                    a, b = (m, s) if mat_side is left else (s, m)
                    return f"({a} {e.op.value} {b})"
        impure = not (is_pure(left) and is_pure(right))
        return self.binop(e.op, left.type, right.type, self.expr(left), self.expr(right), impure)

    def binop(self, op: N.BinaryOp, lt: Type, rt: Type, a: str, b: str, impure: bool) -> str:
        if isinstance(lt, MatrixType):
            if is_native_matrix(lt) and op in (N.BinaryOp.ADD, N.BinaryOp.SUB, N.BinaryOp.DIV):
                return f"({a} {op.value} {b})"
            if is_native_matrix(lt) and op is N.BinaryOp.MUL:
                return f"matrixCompMult({a}, {b})"
            kind = ScalarKind.BOOL if (op.is_comparison or op.is_logical) else lt.kind
            result = MatrixType(kind, lt.rows, lt.cols)
            name = f"cg_{_OP_NAMES[op]}_{self.tag(lt)}"
            if rt != lt:
                name += f"_{self.tag(rt)}"
            lrow, rrow = row_or_self(lt), row_or_self(rt)
            H.rowwise(
                self.types,
                self.helpers,
                name,
                result,
                [lt, rt],
                lambda r: self.binop(op, lrow, rrow, r[0], r[1], False),
            )
            return f"{name}({a}, {b})"
        if not isinstance(lt, (ScalarType, VectorType)):
            raise GlslBackendError(f"operator {op.value} on {lt}")
        g = glsl_kind(lt.kind)
        scalar = is_glsl_scalar(lt)
        if op in _ARITH:
            return f"({a} {op.value} {b})"
        if op is N.BinaryOp.MOD:
            # C's remainder takes the dividend's sign; GLSL leaves % of negatives undefined
            if g == "i":
                spell = "sign({0}) * (abs({0}) % abs({1}))"
            else:
                spell = "{0} - {1} * trunc({0} / {1})"
            name = H.simple_function(
                self.types,
                self.helpers,
                f"cg_mod_{self.tag(lt)}",
                lt,
                [lt, lt],
                lambda x: spell.format(*x),
            )
            return f"{name}({a}, {b})"
        if op.is_comparison:
            if g == "b" and op not in (N.BinaryOp.EQ, N.BinaryOp.NE):
                as_int = self.types.name(with_kind(lt, ScalarKind.INT))
                a, b = f"{as_int}({a})", f"{as_int}({b})"
            if scalar:
                return f"({a} {op.value} {b})"
            return f"{_VECTOR_COMPARE[op]}({a}, {b})"
        if g == "b" and op in (N.BinaryOp.BITAND, N.BinaryOp.BITOR):
            op = N.BinaryOp.AND if op is N.BinaryOp.BITAND else N.BinaryOp.OR
        if op.is_logical:
            if g != "b":
                bt = self.types.name(with_kind(lt, ScalarKind.BOOL))
                a, b = f"{bt}({a})", f"{bt}({b})"
            if scalar and not impure:
                return f"({a} {op.value} {b})"
            bool_t = with_kind(lt, ScalarKind.BOOL)
            n = 1 if scalar else lt.size
            gl_op = op.value

            def both(x: list[str]) -> str:
                if n == 1:
                    return f"{x[0]} {gl_op} {x[1]}"
                parts = [f"{x[0]}.{SWIZZLE[i]} {gl_op} {x[1]}.{SWIZZLE[i]}" for i in range(n)]
                return f"{vector_name(ScalarKind.BOOL, n)}({', '.join(parts)})"

            name = H.simple_function(
                self.types,
                self.helpers,
                f"cg_{_OP_NAMES[op]}_{self.tag(bool_t)}",
                bool_t,
                [bool_t, bool_t],
                both,
            )
            return f"{name}({a}, {b})"
        if op is N.BinaryOp.BITXOR and g == "b":
            return f"({a} != {b})" if scalar else f"notEqual({a}, {b})"
        if op in _BITWISE:
            return f"({a} {op.value} {b})"
        raise GlslBackendError(f"operator {op.value} on {lt}")

    def select(self, e: N.Select) -> str:
        t = e.type
        c, a, b = self.expr(e.cond), self.expr(e.if_true), self.expr(e.if_false)
        if is_glsl_scalar(e.cond.type):
            arms_pure = is_pure(e.if_true) and is_pure(e.if_false)
            if arms_pure and not isinstance(t, ArrayType):
                return f"({c} ? {a} : {b})"
            name = H.simple_function(
                self.types,
                self.helpers,
                f"cg_select_{self.tag(t)}",
                t,
                [BOOL, t, t],
                lambda x: f"{x[0]} ? {x[1]} : {x[2]}",
            )
            return f"{name}({c}, {a}, {b})"
        if not isinstance(t, VectorType):
            raise GlslBackendError(f"component-wise ?: yielding {t}")
        if glsl_kind(t.kind) == "f":
            return f"mix({b}, {a}, {c})"
        n = t.size

        def pick(x: list[str]) -> str:
            parts = [f"{x[0]}.{s} ? {x[1]}.{s} : {x[2]}.{s}" for s in SWIZZLE[:n]]
            return f"{self.types.name(t)}({', '.join(parts)})"

        name = H.simple_function(
            self.types, self.helpers, f"cg_vselect_{self.tag(t)}", t, [e.cond.type, t, t], pick
        )
        return f"{name}({c}, {a}, {b})"

    # ------------------------------------------------------------ conversions and constructors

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
            return f"{name}({src})"
        same = isinstance(f, (VectorType, MatrixType)) and same_glsl_kind(f.kind, t.kind)
        if same and glsl_kind(f.kind) == "f":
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
        same = same_glsl_kind(f.kind, t.kind)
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
        return f"{name}({src})"

    def construct(self, e: N.Construct) -> str:
        return self.build_from(e.type, e.args, e.span)

    def build_from(self, t: Type, args: list[N.Expr], span: object) -> str:
        texts = [self.expr(a) for a in args]
        if is_glsl_scalar(t):
            return self.vector_conversion(texts[0], args[0].type, t) if args else self.types.zero(t)
        if isinstance(t, VectorType):
            return f"{self.types.name(t)}({', '.join(texts)})"
        if not isinstance(t, MatrixType):
            raise GlslBackendError(f"constructor of {t}")
        if len(args) == 1 and is_glsl_scalar(args[0].type):
            return self.conversion(texts[0], args[0].type, t, is_simple(args[0]))
        if is_native_matrix(t):
            return f"{self.types.name(t)}({', '.join(texts)})"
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
        return f"{name}({', '.join(texts)})"

    def init_list(self, e: N.InitList) -> str:
        t = e.type
        if isinstance(t, ArrayType):
            parts = [self.expr(x) for x in e.elements]
            return f"{self.types.name(t)}({', '.join(parts)})"
        if isinstance(t, StructType):
            parts = []
            for fld, x in zip(t.fields, e.elements, strict=True):
                if contains_sampler(fld.type):
                    raise unsupported(f"initialiser of struct {t.name} with a sampler", e.span)
                parts.append(self.expr(x))
            return f"{self.types.name(t)}({', '.join(parts)})"
        return self.build_from(t, e.elements, e.span)

    # ------------------------------------------------------------------ calls

    def call(self, e: N.Call) -> str:
        name = self.ctx.function_name(e.function)
        args = []
        for p, a in zip(e.function.params, e.args, strict=True):
            if p.direction is N.Direction.IN:
                args.append(self.expr(a))
            else:
                args.append(self.out_arg(a))
        return f"{name}({', '.join(args)})"

    def out_arg(self, a: N.Expr) -> str:
        target = normalize_target(a)
        if isinstance(target, N.MatrixSwizzle) and len(target.elements) > 1:
            raise unsupported("a matrix swizzle of several elements as an out argument", a.span)
        return self.lvalue(target)

    def intrinsic(self, e: N.IntrinsicCall) -> str:
        return intrinsic_call(self, e)

    # ------------------------------------------------------------------ assignment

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
            return f"{base}[{self.index_value(e.index)}]"
        if isinstance(e, N.Swizzle):
            return f"{self.lvalue(e.base)}.{''.join(SWIZZLE[c] for c in e.components)}"
        if isinstance(e, N.MatrixSwizzle) and len(e.elements) == 1:
            r, c = e.elements[0]
            return self.element(self.lvalue(e.base), e.base.type, r, c)
        raise GlslBackendError(f"{type(e).__name__} is not an l-value")

    def assign(self, e: N.Assign) -> str:
        target = normalize_target(e.target)
        value = self.expr(e.value)
        if isinstance(target, N.MatrixSwizzle) and len(target.elements) > 1:
            mt = target.base.type
            name = f"cg_mswz_set_{self.tag(mt)}_{elements_tag(target.elements)}"
            if not self.helpers.has(name):
                lines = [
                    f"{self.element('m', mt, r, c)} = v.{SWIZZLE[k]};"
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
                cells = [self.element("m", bt, r, c) for r, c in target.elements]
                value = f"{self.types.name(t)}({', '.join(cells)})"
                steps = [f"{cell} = {cell} {sign} {one};" for cell in cells]
            else:
                value = "m"
                steps = [
                    f"{self.element('m', bt, r, c)} = {self.element('m', bt, r, c)} {sign} {one};"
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


#: IR expression class → ExprWriter method
HANDLERS: dict[type, str] = {
    N.Constant: "constant",
    N.VarRef: "var_ref",
    N.Swizzle: "swizzle",
    N.MatrixSwizzle: "matrix_swizzle",
    N.Index: "index",
    N.Member: "member",
    N.Unary: "unary",
    N.Binary: "binary",
    N.Select: "select",
    N.Convert: "convert",
    N.Construct: "construct",
    N.InitList: "init_list",
    N.Call: "call",
    N.IntrinsicCall: "intrinsic",
    N.Assign: "assign",
    N.IncDec: "inc_dec",
}
