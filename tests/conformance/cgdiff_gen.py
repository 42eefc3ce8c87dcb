"""Hypothesis strategies for well-typed Cg expressions and small vertex programs.

``Gen`` draws an expression of a requested type (``expr(ty, depth)``), creating the inputs it
reads on demand: per-lane attributes (``ATTR0``..``ATTR15``, a matrix taking one slot per row)
or uniforms, each with a value distribution (``cgdiff_data``).  ``expression_cases()`` gives
cases whose outputs are independent expressions; ``program_cases()`` adds locals, assignments
(also to swizzles, rows and matrix elements, compound), ``if``/``else`` on per-lane
conditions, ``for``/``while``/``do`` loops with per-lane trip counts, ``break``/``continue``,
and calls with out parameters.

Draw order puts simple choices first, so hypothesis shrinks a failure toward small programs.
"""

from __future__ import annotations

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
    Input,
    Lit,
    MSwz,
    Output,
    Sel,
    Stmt,
    Swz,
    Un,
    Var,
    While,
)
from cgdiff_types import Ty
from hypothesis import strategies as st

FLOAT_DISTS = ("mid", "unit", "grid", "pos", "big", "angle")
OUTPUT_BINDINGS = tuple(f"TEXCOORD{i}" for i in range(8)) + ("COLOR0", "COLOR1")

#: elementwise float → float functions, and the argument wrapper that keeps them in domain
UNARY_FLOAT = (
    "abs", "floor", "ceil", "trunc", "round", "frac", "saturate", "sign", "sin", "cos",
    "degrees", "radians", "atan", "tanh", "exp", "exp2", "sqrt", "log", "log2", "log10",
    "rsqrt", "asin", "acos", "tan", "sinh", "cosh", "noise_free", "neighbour",
)  # fmt: skip
POSITIVE_ARG = ("sqrt", "log", "log2", "log10", "rsqrt")
UNIT_ARG = ("asin", "acos")
BINARY_FLOAT = ("min", "max", "step", "atan2", "fmod", "pow", "ldexp")
TERNARY_FLOAT = ("clamp", "lerp", "smoothstep")
SHAPES_MATRIX = tuple((r, c) for r in (2, 3, 4) for c in (2, 3, 4))


def _lit_float(draw: st.DrawFn) -> float:
    return draw(st.sampled_from((1.0, 0.5, 2.0, -1.0, 0.25, 3.0, -0.75, 1.5, 10.0, 0.1)))


class Gen:
    """One case's drawing state: the inputs created so far and the locals in scope."""

    def __init__(self, draw: st.DrawFn, *, allow_half: bool = True):
        self.draw = draw
        self.inputs: list[Input] = []
        self.slots = 0
        self.locals: list[Var] = []
        self.allow_half = allow_half
        self.names = 0

    # -- names and inputs
    def fresh(self, prefix: str) -> str:
        self.names += 1
        return f"{prefix}{self.names}"

    def new_input(self, ty: Ty, dist: str | None = None) -> Var:
        draw = self.draw
        if dist is None:
            if ty.kind == "bool":
                dist = "bool"
            elif ty.kind == "int":
                dist = "int"
            else:
                dist = draw(st.sampled_from(FLOAT_DISTS))
        rows = ty.shape[0] if ty.is_matrix else 1
        uniform = self.slots + rows > 16 or draw(st.integers(0, 3)) == 0
        if ty.is_matrix and not uniform:
            uniform = draw(st.booleans())
        name = self.fresh("u" if uniform else "a")
        slot = -1 if uniform else self.slots
        if not uniform:
            self.slots += rows
        self.inputs.append(Input(name, ty, uniform, slot, dist))
        return Var(name, ty)

    def var_of(self, ty: Ty, dist: str | None = None, *, inputs_only: bool = False) -> Var:
        """An existing input or local of exactly ``ty`` (``dist``: of that distribution, an
        input), or a new input."""
        pool = [v for v in self.locals if v.ty == ty and dist is None and not inputs_only]
        pool += [Var(i.name, i.ty) for i in self.inputs if i.ty == ty and dist in (None, i.dist)]
        if pool and self.draw(st.integers(0, 3)) > 0:
            return self.draw(st.sampled_from(pool))
        return self.new_input(ty, dist)

    def float_kind(self) -> str:
        if not self.allow_half:
            return "float"
        return self.draw(st.sampled_from(("float", "float", "float", "half")))

    # -- expressions
    def expr(self, ty: Ty, depth: int) -> Expr:
        if ty.is_matrix:
            return self.matrix(ty, depth)
        if ty.kind == "bool":
            return self.boolean(ty, depth)
        if ty.kind == "int":
            return self.integer(ty, depth)
        return self.floating(ty, depth)

    def leaf(self, ty: Ty) -> Expr:
        draw = self.draw
        choice = draw(st.integers(0, 4))
        if choice == 1 and not ty.is_matrix:
            return self.swizzle_of(ty)
        if choice == 2 and ty.is_scalar and ty.kind != "bool":
            return self.literal(ty)
        if choice == 3 and ty.kind in ("float", "half") and not ty.is_matrix:
            return self.matrix_part(ty)
        if choice == 4 and ty.is_scalar:
            return self.indexed(ty)
        return self.var_of(ty)

    def literal(self, ty: Ty) -> Lit:
        if ty.kind == "int":
            return Lit(self.draw(st.integers(-4, 6)), ty)
        if ty.kind == "bool":
            return Lit(self.draw(st.booleans()), ty)
        return Lit(_lit_float(self.draw), ty)

    def swizzle_of(self, ty: Ty) -> Expr:
        draw = self.draw
        width = draw(st.sampled_from((0, 1, 2, 3, 4)))
        src = Ty(ty.kind, () if width == 0 else (width,))
        base = self.var_of(src)
        n = 1 if ty.is_scalar else ty.shape[0]
        if ty.shape == (1,):  # a one-component swizzle is a scalar: float1 comes from a cast
            return Cast(
                ty, Swz(base, draw(st.sampled_from("xyzw"[: max(width, 1)])), ty.with_shape(()))
            )
        letters = draw(st.sampled_from(("xyzw", "rgba")))[: max(width, 1)]
        comps = "".join(draw(st.sampled_from(letters)) for _ in range(n))
        return Swz(base, comps, ty)

    def matrix_part(self, ty: Ty) -> Expr:
        """A row ``M[i]``, an element ``M[i][j]`` or a matrix swizzle of a matrix input."""
        draw = self.draw
        n = ty.width
        if ty.shape == (1,):
            return Cast(ty, self.matrix_part(ty.with_shape(())))
        rows, cols = draw(st.sampled_from(SHAPES_MATRIX))
        how = draw(st.integers(0, 2))
        if how == 0 and ty.is_vector:
            m = self.var_of(Ty("float", (rows, n)))
            return self._kind_cast(
                Idx(m, Lit(draw(st.integers(0, rows - 1)), Ty("int")), Ty("float", (n,))), ty
            )
        m = self.var_of(Ty("float", (rows, cols)))
        if how == 1 and ty.is_scalar:
            i, j = draw(st.integers(0, rows - 1)), draw(st.integers(0, cols - 1))
            row = Idx(m, Lit(i, Ty("int")), Ty("float", (cols,)))
            return self._kind_cast(Idx(row, Lit(j, Ty("int")), Ty("float")), ty)
        elems = tuple(
            (draw(st.integers(0, rows - 1)), draw(st.integers(0, cols - 1))) for _ in range(n)
        )
        return self._kind_cast(MSwz(m, elems, draw(st.booleans()), ty.with_kind("float")), ty)

    def _kind_cast(self, x: Expr, ty: Ty) -> Expr:
        return x if x.ty == ty else Cast(ty, x)

    def indexed(self, ty: Ty) -> Expr:
        """``v[i]``: a component with a constant or a per-lane index."""
        draw = self.draw
        n = draw(st.integers(2, 4))
        v = self.var_of(Ty(ty.kind, (n,)))
        if draw(st.booleans()):
            index: Expr = Lit(draw(st.integers(0, n - 1)), Ty("int"))
        else:
            index = self.var_of(Ty("int"), dist=f"index{n}")
        return Idx(v, index, ty)

    def floating(self, ty: Ty, depth: int) -> Expr:
        draw = self.draw
        if depth <= 0:
            return self.leaf(ty)
        choice = draw(st.integers(0, 12))
        d = depth - 1
        if choice == 0:
            return self.leaf(ty)
        if choice == 12:
            return self.matrix_row(ty, d)
        if choice == 1:
            return Un("-", self.expr(ty, d), ty)
        if choice in (2, 3):
            return self.arith(ty, d)
        if choice == 4:
            return self.select(ty, d)
        if choice == 5 and not ty.is_scalar:
            return self.construct(ty, d)
        if choice == 6:
            return self.cast_to(ty, d)
        if choice in (7, 8, 9):
            return self.intrinsic(ty, d)
        if choice == 10:
            return self.geometric(ty, d)
        if choice == 11 and ty.is_vector and ty.shape[0] >= 2:
            return self.matrix_product(ty, d)
        return self.arith(ty, d)

    def arith(self, ty: Ty, d: int) -> Expr:
        draw = self.draw
        op = draw(st.sampled_from(("+", "-", "*", "/")))
        mode = draw(st.integers(0, 3))
        a_ty = b_ty = ty
        if mode == 1 and not ty.is_scalar:  # scalar smeared against a vector or matrix
            a_ty = Ty(ty.kind)
        elif mode == 2 and not ty.is_scalar:
            b_ty = Ty(ty.kind)
        elif mode == 3 and ty.kind == "float" and not ty.is_matrix:  # int or half converted
            b_ty = Ty(draw(st.sampled_from(("int", "half"))), ty.shape)
        a = self.expr(a_ty, d)
        b = self.divisor(b_ty, d) if op == "/" else self.expr(b_ty, d)
        return Bin(op, a, b, ty)

    def divisor(self, ty: Ty, d: int) -> Expr:
        if ty.kind == "int":
            return (
                Lit(self.draw(st.integers(1, 5)), Ty("int")) if ty.is_scalar else self.expr(ty, d)
            )
        return self.expr(ty, d)

    def select(self, ty: Ty, d: int) -> Expr:
        draw = self.draw
        if ty.is_matrix or draw(st.booleans()):
            cond_ty = Ty("bool")
        else:
            cond_ty = Ty("bool", ty.shape)
        return Sel(self.boolean(cond_ty, d), self.expr(ty, d), self.expr(ty, d), ty)

    def construct(self, ty: Ty, d: int) -> Expr:
        """``float4(float2, float, int)``; matrices from rows or from scalars."""
        draw = self.draw
        if ty.is_matrix:
            r, c = ty.shape
            if draw(st.booleans()):
                return Ctor(ty, tuple(self.expr(Ty(ty.kind, (c,)), d) for _ in range(r)))
            return Ctor(ty, tuple(self.expr(Ty(ty.kind), d - 1) for _ in range(r * c)))
        left = ty.shape[0]
        parts: list[Expr] = []
        while left > 0:
            k = draw(st.integers(1, left))
            kind = (
                ty.kind
                if ty.kind in ("int", "bool")
                else draw(st.sampled_from((ty.kind, ty.kind, "int")))
            )
            parts.append(self.expr(Ty(kind, () if k == 1 else (k,)), d))
            left -= k
        return Ctor(ty, tuple(parts))

    def cast_to(self, ty: Ty, d: int) -> Expr:
        """Explicit casts: another kind, truncation, smear, a matrix block or reshape."""
        draw = self.draw
        how = draw(st.integers(0, 3))
        if how == 0:
            kinds = [k for k in ("float", "int", "bool") if k != ty.kind]
            if ty.kind == "float" and self.allow_half:
                kinds.append("half")
            src = Ty(draw(st.sampled_from(kinds)), ty.shape)
            if ty.is_matrix:
                src = ty.with_kind("float")
                if src == ty:
                    return self.expr(ty, d)
            return Cast(ty, self.expr(src, d))
        if how == 1 and ty.is_vector and ty.shape[0] < 4:
            wider = Ty(ty.kind, (draw(st.integers(ty.shape[0] + 1, 4)),))
            return Cast(ty, self.expr(wider, d))
        if how == 1 and ty.is_matrix:
            r, c = ty.shape
            big = Ty(ty.kind, (draw(st.integers(r, 4)), draw(st.integers(c, 4))))
            if big != ty:
                return Cast(ty, self.expr(big, d))
        if how == 2 and not ty.is_scalar:
            return Cast(ty, self.expr(Ty(ty.kind), d))
        if how == 3:
            reshape = {(4,): (2, 2), (2, 2): (4,)}.get(ty.shape)
            if reshape is not None and ty.kind in ("float", "half"):
                return Cast(ty, self.expr(Ty("float", reshape), d))
            if ty.is_scalar and ty.kind in ("float", "int"):
                return Cast(ty, self.expr(Ty(ty.kind, (1,)), d))
        if ty.is_matrix:
            return self.expr(ty, d)
        return Cast(ty, self.expr(ty.with_kind("int" if ty.kind != "int" else "float"), d))

    def intrinsic(self, ty: Ty, d: int) -> Expr:
        draw = self.draw
        arity = draw(st.sampled_from((1, 1, 2, 3)))
        fty = ty
        if arity == 1:
            name = draw(st.sampled_from(UNARY_FLOAT))
            if name == "neighbour":  # bit casts: the float k ULPs from an input
                if ty == Ty("float"):
                    return self.neighbour_float()
                name = "abs"
            if name == "noise_free":  # noise() is constant 0 in every GL profile
                return Bin(
                    "+", Call("noise", (self.expr(fty, d),), Ty(ty.kind)), self.expr(ty, d), ty
                )
            arg = self.expr(fty, d)
            if name in POSITIVE_ARG:
                arg = Call("abs", (arg,), fty)
            elif name in UNIT_ARG:
                one = Lit(1.0, Ty(ty.kind))
                arg = Call("clamp", (arg, Un("-", one, one.ty), one), fty)
            return Call(name, (arg,), ty)
        if arity == 2:
            name = draw(st.sampled_from(BINARY_FLOAT))
            a, b = self.expr(fty, d), self.expr(fty, d)
            if name == "pow":
                a = Call("abs", (a,), fty)
            return Call(name, (a, b), ty)
        name = draw(st.sampled_from(TERNARY_FLOAT))
        if name in ("clamp", "lerp") and not ty.is_scalar and draw(st.booleans()):
            rest = Ty(ty.kind)  # clamp(v, lo, hi) and lerp(a, b, w) with scalar lo/hi/w
            if name == "clamp":
                return Call(name, (self.expr(ty, d), self.expr(rest, d), self.expr(rest, d)), ty)
            return Call(name, (self.expr(ty, d), self.expr(ty, d), self.expr(rest, d)), ty)
        return Call(name, tuple(self.expr(fty, d) for _ in range(3)), ty)

    def geometric(self, ty: Ty, d: int) -> Expr:
        """dot, length, distance, determinant (scalars); normalize, reflect, refract,
        faceforward, cross, lit (vectors)."""
        draw = self.draw
        if ty.is_scalar:
            name = draw(st.sampled_from(("dot", "length", "distance", "determinant")))
            if name == "determinant":
                n = draw(st.integers(2, 4))
                return self._kind_cast(
                    Call(name, (self.expr(Ty("float", (n, n)), d),), Ty("float")), ty
                )
            vty = Ty(ty.kind, draw(st.sampled_from(((), (2,), (3,), (4,)))))
            args = (
                (self.expr(vty, d),) if name == "length" else (self.expr(vty, d), self.expr(vty, d))
            )
            return Call(name, args, ty)
        if ty.shape == (3,) and draw(st.integers(0, 3)) == 0:
            return Call("cross", (self.expr(ty, d), self.expr(ty, d)), ty)
        if ty.shape == (4,) and draw(st.integers(0, 3)) == 0:
            s = Ty(ty.kind)
            return Call("lit", (self.expr(s, d), self.expr(s, d), self.expr(s, d)), ty)
        name = draw(st.sampled_from(("normalize", "reflect", "refract", "faceforward")))
        if ty.shape == (1,) and name == "refract":
            name = "reflect"
        if name == "normalize":
            return Call(name, (self.expr(ty, d),), ty)
        if name == "reflect":
            return Call(name, (self.expr(ty, d), self.expr(ty, d)), ty)
        if name == "refract":
            eta = self.expr(Ty(ty.kind), d)
            return Call(name, (self.expr(ty, d), self.expr(ty, d), eta), ty)
        return Call(name, (self.expr(ty, d), self.expr(ty, d), self.expr(ty, d)), ty)

    def matrix_product(self, ty: Ty, d: int) -> Expr:
        """``mul(M, v)`` or ``mul(v, M)`` with M of any shape giving this width."""
        draw = self.draw
        n = ty.shape[0]
        k = draw(st.integers(2, 4))
        if draw(st.booleans()):
            m = self.matrix(Ty("float", (n, k)), d)
            call = Call("mul", (m, self.expr(Ty("float", (k,)), d)), Ty("float", (n,)))
        else:
            m = self.matrix(Ty("float", (k, n)), d)
            call = Call("mul", (self.expr(Ty("float", (k,)), d), m), Ty("float", (n,)))
        return self._kind_cast(call, ty)

    def matrix_row(self, ty: Ty, d: int) -> Expr:
        """A row (``M[i]``) or an element (``M[i][j]``) of a matrix expression."""
        draw = self.draw
        if ty.shape == (1,) or (ty.is_vector and ty.shape[0] < 2):
            return self.leaf(ty)
        n = ty.width if ty.is_vector else draw(st.integers(2, 4))
        rows = draw(st.integers(2, 4))
        m = self.matrix(Ty("float", (rows, n)), d)
        row = Idx(m, Lit(draw(st.integers(0, rows - 1)), Ty("int")), Ty("float", (n,)))
        if ty.is_scalar:
            row = Idx(row, Lit(draw(st.integers(0, n - 1)), Ty("int")), Ty("float"))
        return self._kind_cast(row, ty)

    def matrix(self, ty: Ty, depth: int) -> Expr:
        draw = self.draw
        if depth <= 0:
            return self.var_of(ty)
        d = depth - 1
        r, c = ty.shape
        choice = draw(st.integers(0, 8))
        if choice == 0:
            return self.var_of(ty)
        if choice == 1:
            return Un("-", self.matrix(ty, d), ty)
        if choice == 2:
            op = draw(st.sampled_from(("+", "-", "*")))
            other = ty if draw(st.booleans()) else Ty("float")
            return Bin(op, self.matrix(ty, d), self.expr(other, d), ty)
        if choice == 3:
            return self.construct(ty, d)
        if choice == 4:
            return self.cast_to(ty, d)
        if choice == 5:
            return Call("transpose", (self.matrix(Ty("float", (c, r)), d),), ty)
        if choice == 6:
            k = draw(st.integers(2, 4))
            a, b = self.matrix(Ty("float", (r, k)), d), self.matrix(Ty("float", (k, c)), d)
            return Call("mul", (a, b), ty)
        if choice == 7 and r == c:
            return Call("inverse", (self.matrix(ty, d),), ty)
        if choice == 8:
            return Sel(self.boolean(Ty("bool"), d), self.matrix(ty, d), self.matrix(ty, d), ty)
        return self.var_of(ty)

    def integer(self, ty: Ty, depth: int) -> Expr:
        draw = self.draw
        if depth <= 0:
            return self.leaf(ty)
        d = depth - 1
        choice = draw(st.integers(0, 7))
        if choice == 0:
            return self.leaf(ty)
        if choice == 1:
            return Un("-", self.integer(ty, d), ty)
        if choice == 2:
            op = draw(st.sampled_from(("+", "-", "*")))
            b_ty = ty if draw(st.booleans()) or ty.is_scalar else Ty("int")
            return Bin(op, self.integer(ty, d), self.integer(b_ty, d), ty)
        if choice == 3:
            op = draw(st.sampled_from(("/", "%")))
            # C division and remainder; GLSL leaves negative operands of % undefined
            num = self.integer(ty, d) if op == "/" else self.var_of(ty, dist="count")
            return Bin(op, num, Lit(draw(st.integers(1, 5)), Ty("int")), ty)
        if choice == 4:
            return self.select(ty, d)
        if choice == 5 and not ty.is_scalar:
            return self.construct(ty, d)
        if choice == 6:
            return Cast(ty, self.expr(Ty(draw(st.sampled_from(("float", "bool"))), ty.shape), d))
        if choice == 7 and ty.is_scalar:
            return self.bit_roundtrip(ty, d)
        return self.leaf(ty)

    def bit_roundtrip(self, ty: Ty, d: int) -> Expr:
        """floatToRawIntBits / floatToIntBits of an exact input; intBitsToFloat of bits a few
        ULPs away (a neighbouring float, exactly)."""
        draw = self.draw
        # bit patterns are meaningful only for exact values: inputs, not computed locals
        x = self.var_of(Ty("float"), inputs_only=True)
        name = draw(st.sampled_from(("floatToRawIntBits", "floatToIntBits")))
        bits = Call(name, (x,), Ty("int"))
        other = self.var_of(Ty("float"), inputs_only=True)
        return Bin("-", bits, Call(name, (other,), Ty("int")), ty)

    def neighbour_float(self) -> Expr:
        """``intBitsToFloat(floatToRawIntBits(x) + k)``: the float k ULPs from x, exactly."""
        bits = Call("floatToRawIntBits", (self.var_of(Ty("float"), inputs_only=True),), Ty("int"))
        k = Lit(self.draw(st.integers(-3, 3)), Ty("int"))
        return Call("intBitsToFloat", (Bin("+", bits, k, Ty("int")),), Ty("float"))

    def boolean(self, ty: Ty, depth: int) -> Expr:
        draw = self.draw
        if depth <= 0:
            return self.comparison(ty, 0) if draw(st.booleans()) else self.leaf(ty)
        d = depth - 1
        choice = draw(st.integers(0, 7))
        if choice in (0, 1, 2):
            return self.comparison(ty, d)
        if choice == 3:
            op = draw(st.sampled_from(("&&", "||")))
            return Bin(op, self.boolean(ty, d), self.boolean(ty, d), ty)
        if choice == 4:
            return Un("!", self.boolean(ty, d), ty)
        if choice == 5 and ty.is_scalar:
            name = draw(st.sampled_from(("all", "any")))
            src = Ty("bool", (draw(st.integers(1, 4)),))
            return Call(name, (self.boolean(src, d),), ty)
        if choice == 5:
            name = draw(st.sampled_from(("isnan", "isinf", "isfinite")))
            return Call(name, (self.floating(ty.with_kind("float"), d),), ty)
        if choice == 6:
            src = Ty(draw(st.sampled_from(("float", "int"))), ty.shape)
            return Cast(ty, self.expr(src, d))
        if choice == 7 and not ty.is_scalar:
            return self.construct(ty, d)
        return self.leaf(ty)

    def comparison(self, ty: Ty, d: int) -> Expr:
        draw = self.draw
        op = draw(st.sampled_from(("<", "<=", ">", ">=", "==", "!=")))
        kind = draw(st.sampled_from(("float", "float", "int")))
        a_ty = Ty(kind, ty.shape)
        b_ty = a_ty if ty.is_scalar or draw(st.booleans()) else Ty(kind)
        return Bin(op, self.expr(a_ty, d), self.expr(b_ty, d), ty)

    # -- statements
    def lvalue(self, var: Var) -> Expr:
        """``v``, ``v.zx`` (no repeats), ``v[i]``, ``M[i]``, ``M._m01_m10``."""
        draw = self.draw
        ty = var.ty
        how = draw(st.integers(0, 2))
        if how == 1 and ty.is_vector and ty.shape[0] > 1:
            n = ty.shape[0]
            k = draw(st.integers(1, n))
            comps = draw(st.permutations("xyzw"[:n]))[:k]
            return Swz(var, "".join(comps), ty.with_shape(() if k == 1 else (k,)))
        if how == 2 and ty.is_vector:
            return Idx(
                var, Lit(draw(st.integers(0, ty.shape[0] - 1)), Ty("int")), ty.with_shape(())
            )
        if how == 1 and ty.is_matrix:
            r, c = ty.shape
            return Idx(var, Lit(draw(st.integers(0, r - 1)), Ty("int")), ty.with_shape((c,)))
        if how == 2 and ty.is_matrix:
            r, c = ty.shape
            cells = [(i, j) for i in range(r) for j in range(c)]
            k = draw(st.integers(1, 3))
            elems = tuple(draw(st.permutations(cells))[:k])
            return MSwz(var, elems, draw(st.booleans()), ty.with_shape(() if k == 1 else (k,)))
        return var

    def statement(self, depth: int, in_loop: bool) -> list[Stmt]:
        draw = self.draw
        choice = draw(st.integers(0, 9))
        if choice <= 2 or depth <= 0 or not self.locals:
            return [self.assignment()]
        if choice in (3, 4):
            cond = self.boolean(Ty("bool"), 2)
            then = self.statements(depth - 1, in_loop)
            els = self.statements(depth - 1, in_loop) if draw(st.booleans()) else None
            return [If(cond, tuple(then), tuple(els) if els is not None else None)]
        if choice in (5, 6):
            return [self.loop(depth)]
        if choice == 7 and in_loop:
            jump = Break() if draw(st.booleans()) else Continue()
            return [If(self.boolean(Ty("bool"), 1), (jump,), None)]
        if choice == 8:
            return [self.out_call()]
        return [self.assignment()]

    def statements(self, depth: int, in_loop: bool) -> list[Stmt]:
        out: list[Stmt] = []
        for _ in range(self.draw(st.integers(1, 3))):
            out += self.statement(depth, in_loop)
        return out

    def loop(self, depth: int) -> Stmt:
        draw = self.draw
        var = self.fresh("i")
        if draw(st.booleans()):
            bound: Expr = self.var_of(Ty("int"), dist="count")
        else:
            bound = Lit(draw(st.integers(0, 4)), Ty("int"))
        counter = Var(var, Ty("int"))
        self.locals.append(counter)
        body = self.statements(depth - 1, True)
        self.locals.remove(counter)
        kind = draw(st.integers(0, 2))
        if kind == 0:
            return For(var, bound, tuple(body))
        return While(var, bound, tuple(body), do_while=kind == 2)

    def assignment(self) -> Stmt:
        draw = self.draw
        var = draw(st.sampled_from(self.writable()))
        target = self.lvalue(var)
        ty = target.ty
        op = "="
        if ty.kind in ("float", "half", "int") and draw(st.booleans()):
            op = draw(st.sampled_from(("+=", "-=", "*=")))
        return Asg(target, op, self.expr(ty, 2))

    def writable(self, ty: Ty | None = None) -> list[Var]:
        return [v for v in self.locals if not v.name.startswith("i") and (ty is None or v.ty == ty)]

    def out_call(self) -> Stmt:
        """``r = modf(x, ip)``, ``r = frexp(x, e)``, ``sincos(x, s, c)`` into locals (distinct
        ones: an out argument aliasing the result would make the order of writes matter)."""
        draw = self.draw
        name = draw(st.sampled_from(("modf", "frexp", "sincos")))
        tys = sorted({v.ty for v in self.writable() if v.ty.kind == "float" and not v.ty.is_matrix},
                     key=str)  # fmt: skip
        if name == "frexp":
            tys = [t for t in tys if self.writable(t.with_kind("int"))]
        else:
            tys = [t for t in tys if len(self.writable(t)) >= 2]
        if not tys:
            return self.assignment()
        ty = draw(st.sampled_from(tys))
        x = self.expr(ty, 2)
        if name == "frexp":
            result = draw(st.sampled_from(self.writable(ty)))
            exponent = draw(st.sampled_from(self.writable(ty.with_kind("int"))))
            return CallStmt(result, Call(name, (x, exponent), ty))
        first, second = draw(st.permutations(self.writable(ty)))[:2]
        if name == "sincos":
            return CallStmt(None, Call(name, (x, first, second), Ty("void")))
        return CallStmt(first, Call(name, (x, second), ty))


def _output_types(draw: st.DrawFn, allow_half: bool) -> Ty:
    kinds = ("float", "float", "int", "bool") + (("half",) if allow_half else ())
    kind = draw(st.sampled_from(kinds))
    return Ty(kind, draw(st.sampled_from(((), (1,), (2,), (3,), (4,)))))


@st.composite
def expression_cases(draw: st.DrawFn, max_outputs: int = 8, max_depth: int = 4) -> Case:
    """Cases whose outputs are independent expressions (up to ``max_outputs`` per program)."""
    g = Gen(draw)
    n = draw(st.integers(1, max_outputs))
    outputs, body = [], []
    for k in range(n):
        ty = _output_types(draw, True)
        name = f"o{k}"
        outputs.append(Output(name, ty, OUTPUT_BINDINGS[k]))
        body.append(Asg(Var(name, ty), "=", g.expr(ty, draw(st.integers(1, max_depth)))))
    seed = draw(st.integers(0, 2**32 - 1))
    return Case(tuple(g.inputs), tuple(body), tuple(outputs), seed)


@st.composite
def program_cases(draw: st.DrawFn, max_depth: int = 3) -> Case:
    """Cases with locals, assignments, branches, loops and out-parameter calls."""
    g = Gen(draw)
    body: list[Stmt] = []
    local_tys = [Ty("float", (3,)), Ty("float", (3,)), Ty("float"), Ty("float"), Ty("int", (3,))]
    for _ in range(draw(st.integers(0, 3))):
        local_tys.append(draw(st.sampled_from((
            Ty("float", (2,)), Ty("float", (4,)), Ty("int"), Ty("int", (2,)), Ty("float", (3, 3)),
            Ty("float", (2, 3)), Ty("half", (3,)), Ty("bool", (2,)), Ty("float", (1,)),
        ))))  # fmt: skip
    for ty in local_tys:
        name = g.fresh("v")
        body.append(Decl(name, ty, g.expr(ty, 2)))
        g.locals.append(Var(name, ty))
    for _ in range(draw(st.integers(1, 4))):
        body += g.statement(max_depth, False)
    outputs = []
    for k, v in enumerate([v for v in g.locals if not v.ty.is_matrix][:8]):
        outputs.append(Output(f"o{k}", v.ty, OUTPUT_BINDINGS[k]))
        body.append(Asg(Var(f"o{k}", v.ty), "=", v))
    seed = draw(st.integers(0, 2**32 - 1))
    return Case(tuple(g.inputs), tuple(body), tuple(outputs), seed)
