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

from collections.abc import Callable

from cgpy.backends.glsl import helpers as H
from cgpy.backends.glsl.analysis import (
    call_text,
    element,
    elements_tag,
    is_simple,
    row_or_self,
    wrapped,
)
from cgpy.backends.glsl.assign import AssignmentWriter
from cgpy.backends.glsl.context import Context, unsupported
from cgpy.backends.glsl.convert import ConversionWriter
from cgpy.backends.glsl.helpers import SWIZZLE, GlslBackendError
from cgpy.backends.glsl.intrinsics import intrinsic_call, is_pure
from cgpy.backends.glsl.types import (
    glsl_kind,
    is_array_matrix,
    is_glsl_scalar,
    is_native_matrix,
    literal,
    tag,
    vector_name,
)
from cgpy.core.source import Span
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
    holds_sampler,
    numeric_kind,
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
#: a vector's components in order, by its size (a swizzle of them all is the vector itself)
_IN_ORDER = {n: tuple(range(n)) for n in range(1, 5)}
#: a swizzle's letters by its components (few orders recur, each written often)
_LETTERS: dict[tuple[int, ...], str] = {}
#: ``BinaryOp.is_comparison`` and ``is_logical`` as tuples (an identity test each in C, where
#: the properties are a Python call per operator written)
_COMPARISONS = tuple(op for op in N.BinaryOp if op.is_comparison)
_LOGICAL = tuple(op for op in N.BinaryOp if op.is_logical)
_MAY_SHORT_CIRCUIT = (*_LOGICAL, N.BinaryOp.BITAND, N.BinaryOp.BITOR)


class ExprWriter(ConversionWriter, AssignmentWriter):
    def __init__(self, ctx: Context) -> None:
        self.ctx = ctx
        self.types = ctx.types
        self.helpers = ctx.helpers
        #: node class -> this writer's bound handler (``expr`` runs once per node written)
        self.handlers: dict[type, Callable[[N.Expr], str]] = {
            cls: getattr(self, name) for cls, name in HANDLERS.items()
        }

    # ------------------------------------------------------------------ dispatch

    def expr(self, e: N.Expr) -> str:
        handler = self.handlers.get(e.__class__)
        if handler is None:
            raise GlslBackendError(f"GLSL backend has no handler for IR node {type(e).__name__}")
        return handler(e)

    def tag(self, t: Type) -> str:
        return tag(t, self.types.struct_name)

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
        # asked at every level of every member and index chain: the root first, and a path
        # only for a root read from its leaves (few), not an Access per level of every chain
        node = e
        while node.__class__ is N.Member or node.__class__ is N.Index:
            node = node.base
        if node.__class__ is not N.VarRef or node.var.id not in self.ctx.uniform_roots:
            return None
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
        if holds_sampler(e.type):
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
            if is_pure(e.index, self.ctx.pure):
                return base
            return f"({self.expr(e.index)}, {base})"
        return f"{base}[{self.index_value(e.index)}]{self.types.element_suffix(e.base.type)}"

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
        components = tuple(e.components)
        in_order = _IN_ORDER.get(base_t.size)
        if components == (in_order if in_order is not None else tuple(range(base_t.size))):
            return base
        letters = _LETTERS.get(components)
        if letters is None:
            letters = _LETTERS[components] = "".join(SWIZZLE[c] for c in components)
        return f"{base}.{letters}"

    def matrix_swizzle(self, e: N.MatrixSwizzle) -> str:
        if len(e.elements) == 1:
            r, c = e.elements[0]
            return element(self.expr(e.base), e.base.type, r, c)
        if is_simple(e.base):
            base = self.expr(e.base)
            parts = [element(base, e.base.type, r, c) for r, c in e.elements]
            return call_text(self.types.name(e.type), parts)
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
                + ", ".join(element(a[0], mt, r, c) for r, c in e.elements)
                + ")"
            ),
        )
        return call_text(name, [self.expr(e.base)])

    # ------------------------------------------------------------------ operators

    def unary(self, e: N.Unary) -> str:
        if e.op is N.UnaryOp.BITNOT and not self.ctx.target.integer_ops:
            self.integer_op(e.op, e.operand.type, e.span)
        x = e.operand
        if (
            e.op is N.UnaryOp.NEG
            and isinstance(x, N.Select)
            and isinstance(x.type, MatrixType)
            and is_glsl_scalar(x.cond.type)
        ):
            # -(c ? A : B) on a matrix is written (c ? -A : -B): NVIDIA's GLSL compiler (driver
            # 580) drops the matrix when such a negated select is then indexed, and gives 0
            # (benchmarks/driver_probe.py matrix_select); the arms are negated alike
            arm_t = x.type
            return self.select(
                N.Select(
                    arm_t,
                    x.cond,
                    N.Unary(arm_t, N.UnaryOp.NEG, x.if_true, x.span),
                    N.Unary(arm_t, N.UnaryOp.NEG, x.if_false, x.span),
                    x.span,
                )
            )
        return self.unop(e.op, e.operand.type, self.expr(e.operand))

    def integer_op(self, op: N.UnaryOp | N.BinaryOp, t: Type, span: Span | None) -> None:
        """An error where the target has no integer operator ``op`` and ``t`` is integer."""
        base = t.element if isinstance(t, ArrayType) else t
        if isinstance(base, (ScalarType, VectorType, MatrixType)) and glsl_kind(base.kind) == "i":
            target = self.ctx.target
            raise unsupported(f"operator {op.value} on integers ({target.title})", span, target)

    def unop(self, op: N.UnaryOp, t: Type, a: str) -> str:
        if isinstance(t, MatrixType) and (is_array_matrix(t) or op is not N.UnaryOp.NEG):
            kind = ScalarKind.BOOL if op is N.UnaryOp.NOT else t.kind
            result = MatrixType(kind, t.rows, t.cols)
            row_t = row_or_self(t)
            name = f"cg_{op.name.lower()}_{self.tag(t)}"
            H.rowwise(
                self.types, self.helpers, name, result, [t], lambda r: self.unop(op, row_t, r[0])
            )
            return call_text(name, [a])
        g = glsl_kind(t.kind) if isinstance(t, (ScalarType, VectorType, MatrixType)) else "f"
        if op is N.UnaryOp.NEG:
            return wrapped(f"(-{a})")
        if op is N.UnaryOp.BITNOT and g == "i":
            return wrapped(f"(~{a})")
        # logical not (and ~ on bools)
        if g != "b":
            a = f"{self.types.name(with_kind(t, ScalarKind.BOOL))}({a})"
        return wrapped(f"(!{a})") if is_glsl_scalar(t) else f"not({a})"

    def binary(self, e: N.Binary) -> str:
        left, right = e.left, e.right
        if not self.ctx.target.integer_ops and (e.op in _BITWISE or e.op is N.BinaryOp.MOD):
            self.integer_op(e.op, left.type, e.span)
        # matrix ∘ smeared scalar: GLSL's own matrix-scalar operators are component-wise
        if e.op in _ARITH and is_native_matrix(e.type):
            for mat_side, other in ((left, right), (right, left)):
                if (
                    isinstance(other, N.Convert)
                    and is_glsl_scalar(other.operand.type)
                    and is_native_matrix(mat_side.type)
                ):
                    s = self.expr(other.operand)
                    if glsl_kind(numeric_kind(other.operand.type)) != "f":
                        s = f"float({s})"
                    m = self.expr(mat_side)
                    a, b = (m, s) if mat_side is left else (s, m)
                    return wrapped(f"({a} {e.op.value} {b})")
        # only && and || (and & and | of bools, which become them) ask whether an operand has
        # side effects: GLSL's short-circuit would skip the right one
        op = e.op
        impure = op in _MAY_SHORT_CIRCUIT and not (
            is_pure(left, self.ctx.pure) and is_pure(right, self.ctx.pure)
        )
        return self.binop(op, left.type, right.type, self.expr(left), self.expr(right), impure)

    def binop(self, op: N.BinaryOp, lt: Type, rt: Type, a: str, b: str, impure: bool) -> str:
        if isinstance(lt, MatrixType):
            if is_native_matrix(lt) and op in (N.BinaryOp.ADD, N.BinaryOp.SUB, N.BinaryOp.DIV):
                return wrapped(f"({a} {op.value} {b})")
            if is_native_matrix(lt) and op is N.BinaryOp.MUL:
                return f"matrixCompMult({a}, {b})"
            kind = ScalarKind.BOOL if (op in _COMPARISONS or op in _LOGICAL) else lt.kind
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
            return call_text(name, [a, b])
        if not isinstance(lt, (ScalarType, VectorType)):
            raise GlslBackendError(f"operator {op.value} on {lt}")
        g = glsl_kind(lt.kind)
        scalar = is_glsl_scalar(lt)
        if op in _ARITH:
            return wrapped(f"({a} {op.value} {b})")
        if op is N.BinaryOp.MOD:
            # C's remainder takes the dividend's sign; GLSL leaves % of negatives undefined
            if g == "i":
                spell = "sign({0}) * (abs({0}) % abs({1}))"
            elif self.ctx.target.lacks("trunc", self.ctx.stage):
                spell = "{0} - {1} * (sign({0} / {1}) * floor(abs({0} / {1})))"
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
            return call_text(name, [a, b])
        if op in _COMPARISONS:
            if g == "b" and op not in (N.BinaryOp.EQ, N.BinaryOp.NE):
                as_int = self.types.name(with_kind(lt, ScalarKind.INT))
                a, b = f"{as_int}({a})", f"{as_int}({b})"
            if scalar:
                return wrapped(f"({a} {op.value} {b})")
            return f"{_VECTOR_COMPARE[op]}({a}, {b})"
        if g == "b" and op in (N.BinaryOp.BITAND, N.BinaryOp.BITOR):
            op = N.BinaryOp.AND if op is N.BinaryOp.BITAND else N.BinaryOp.OR
        if op in _LOGICAL:
            if g != "b":
                bt = self.types.name(with_kind(lt, ScalarKind.BOOL))
                a, b = f"{bt}({a})", f"{bt}({b})"
            if scalar and not impure:
                return wrapped(f"({a} {op.value} {b})")
            bool_t = with_kind(lt, ScalarKind.BOOL)
            n = 1 if scalar else component_count(lt)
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
            return call_text(name, [a, b])
        if op is N.BinaryOp.BITXOR and g == "b":
            return wrapped(f"({a} != {b})") if scalar else f"notEqual({a}, {b})"
        if op in _BITWISE:
            return wrapped(f"({a} {op.value} {b})")
        raise GlslBackendError(f"operator {op.value} on {lt}")

    def select(self, e: N.Select) -> str:
        t = e.type
        c, a, b = self.expr(e.cond), self.expr(e.if_true), self.expr(e.if_false)
        if is_glsl_scalar(e.cond.type):
            arms_pure = is_pure(e.if_true, self.ctx.pure) and is_pure(e.if_false, self.ctx.pure)
            if arms_pure and not isinstance(t, ArrayType):
                return wrapped(f"({c} ? {a} : {b})")
            name = H.simple_function(
                self.types,
                self.helpers,
                f"cg_select_{self.tag(t)}",
                t,
                [BOOL, t, t],
                lambda x: f"{x[0]} ? {x[1]} : {x[2]}",
            )
            return call_text(name, [c, a, b])
        if not isinstance(t, VectorType):
            raise GlslBackendError(f"component-wise ?: yielding {t}")
        if glsl_kind(t.kind) == "f" and self.ctx.target.bool_mix:
            return f"mix({b}, {a}, {c})"
        n = t.size

        def pick(x: list[str]) -> str:
            parts = [f"{x[0]}.{s} ? {x[1]}.{s} : {x[2]}.{s}" for s in SWIZZLE[:n]]
            return call_text(self.types.name(t), parts)

        name = H.simple_function(
            self.types, self.helpers, f"cg_vselect_{self.tag(t)}", t, [e.cond.type, t, t], pick
        )
        return call_text(name, [c, a, b])

    # ------------------------------------------------------------------ calls

    def call(self, e: N.Call) -> str:
        name = self.ctx.function_name(e.function)
        directions = [p.direction for p in e.function.params]
        if self.needs_write_back(directions, e.args):
            types = [p.var.type for p in e.function.params]
            return self.write_back_call(
                directions, types, e.type, e.args, lambda xs: call_text(name, xs)
            )
        args = []
        for p, a in zip(e.function.params, e.args, strict=True):
            if p.direction is N.Direction.IN:
                args.append(self.expr(a))
            else:
                args.append(self.out_arg(a))
        return call_text(name, args)

    def intrinsic(self, e: N.IntrinsicCall) -> str:
        return intrinsic_call(self, e)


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
