"""Pinned cases of the differential tests: constructs that must be covered whatever hypothesis
draws, and cases that once failed (kept as they were found, with their seeds).

A failing generated case prints its ``repr`` (a ``Case(...)`` constructor call): paste it into
``FOUND`` with a line saying what went wrong and what fixed it.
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
from cgdiff_fragment import DerivativeCase
from cgdiff_types import Ty

F, F1, F2, F3, F4 = (Ty("float", s) for s in ((), (1,), (2,), (3,), (4,)))
H3 = Ty("half", (3,))
I, I2, I3 = (Ty("int", s) for s in ((), (2,), (3,)))
B, B2, B3 = (Ty("bool", s) for s in ((), (2,), (3,)))
M22, M23, M32, M33, M44 = (Ty("float", s) for s in ((2, 2), (2, 3), (3, 2), (3, 3), (4, 4)))


def _lit(x: float | int | bool) -> Lit:
    ty = B if isinstance(x, bool) else I if isinstance(x, int) else F
    return Lit(x, ty)


def _case(inputs: list[tuple[str, Ty, str]], outputs: list[Expr], seed: int) -> Case:
    """Inputs as (name, type, distribution); names starting with ``u`` are uniforms."""
    ins, slot = [], 0
    for name, ty, dist in inputs:
        uniform = name.startswith("u")
        ins.append(Input(name, ty, uniform, -1 if uniform else slot, dist))
        if not uniform:
            slot += ty.shape[0] if ty.is_matrix else 1
    outs = tuple(Output(f"o{k}", e.ty, f"TEXCOORD{k}") for k, e in enumerate(outputs))
    body = tuple(Asg(Var(o.name, o.ty), "=", e) for o, e in zip(outs, outputs, strict=True))
    return Case(tuple(ins), body, outs, seed)


def _v(name: str, ty: Ty) -> Var:
    return Var(name, ty)


a, b, c = _v("a", F3), _v("b", F3), _v("c", F4)
s, t = _v("s", F), _v("t", F)
k, k2 = _v("k", I), _v("k2", I3)
m4, m3, m23, m32, m22 = _v("u4", M44), _v("u3", M33), _v("u23", M23), _v("u32", M32), _v("m22", M22)
g = _v("g", F4)

EXPRESSION_CASES: list[Case] = [
    # matrix block casts, products in both orders, non-square shapes, rows and elements
    _case(
        [("a", F3, "mid"), ("u4", M44, "unit"), ("u23", M23, "mid"), ("c", F4, "unit"),
         ("u32", M32, "angle")],  # fmt: skip
        [
            Call("mul", (Cast(M33, m4), a), F3),
            Call("mul", (a, Cast(M33, m4)), F3),
            Call("mul", (m23, a), F2),
            Call("mul", (Swz(a, "xy", F2), m23), F3),
            Idx(m4, _lit(2), F4),
            Idx(Idx(m23, _lit(1), F3), _lit(2), F),
            Call("mul", (Call("mul", (m23, m32), M22), Swz(c, "wz", F2)), F2),
            Idx(Call("transpose", (m23,), M32), _lit(2), F2),
        ],
        seed=1,
    ),
    # matrix swizzles, 0- and 1-based, of one and of several elements
    _case(
        [("u4", M44, "mid"), ("u32", M32, "grid")],
        [
            MSwz(m4, ((0, 1), (1, 0), (3, 3)), False, F3),
            MSwz(m4, ((0, 1), (1, 2)), True, F2),
            MSwz(m32, ((2, 1),), False, F),
            Bin("*", MSwz(m32, ((0, 0), (2, 1), (1, 1), (0, 1)), True, F4), _lit(0.5), F4),
        ],
        seed=2,
    ),
    # swizzles of scalars and of float1, rgba sets, repeated components
    _case(
        [("s", F, "mid"), ("c", F4, "mid"), ("f1", F1, "unit")],
        [
            Swz(s, "xxx", F3),
            Swz(s, "rrrr", F4),
            Swz(c, "abgr", F4),
            Swz(c, "wwx", F3),
            Bin("+", Swz(_v("f1", F1), "xx", F2), Swz(s, "x", F), F2),
            Cast(F1, Swz(c, "z", F)),
        ],
        seed=3,
    ),
    # ?: with vector conditions, vector comparisons against scalars, logical operators
    _case(
        [("a", F3, "grid"), ("b", F3, "grid"), ("s", F, "grid"), ("bb", B3, "bool")],
        [
            Sel(Bin("<", a, b, B3), a, b, F3),
            Sel(Bin(">=", a, s, B3), Un("-", a, F3), Bin("*", b, s, F3), F3),
            Bin("&&", Bin("!=", a, b, B3), _v("bb", B3), B3),
            Bin("||", Un("!", _v("bb", B3), B3), Bin("==", a, s, B3), B3),
            Call("any", (Bin("<", a, b, B3),), B),
            Call("all", (Bin("<=", a, Call("max", (a, b), F3), B3),), B),
            Sel(Bin("<", s, _lit(0.0), B), a, b, F3),
        ],
        seed=4,
    ),
    # integers: C division and remainder, truncating casts, conversions in arithmetic
    _case(
        [("k", I, "int"), ("k2", I3, "count"), ("a", F3, "mid")],
        [
            Bin("/", k, _lit(3), I),
            Bin("%", k2, _lit(4), I3),
            Cast(I3, a),
            Bin("+", a, k2, F3),
            Bin("*", Cast(F, k), Swz(a, "x", F), F),
            Cast(B3, k2),
            Cast(F3, Cast(B3, a)),
        ],
        seed=5,
    ),
    # constructors: vectors from scalars, vectors and ints; matrices from rows and scalars
    _case(
        [("a", F3, "mid"), ("k", I, "int"), ("s", F, "unit"), ("c", F4, "pos")],
        [
            Ctor(F4, (Swz(a, "xy", F2), k, s)),
            Ctor(F3, (Ctor(F2, (s, k)), Swz(c, "w", F))),
            Call("mul", (Ctor(M22, (Swz(c, "xy", F2), Swz(c, "zw", F2))), Swz(a, "yz", F2)), F2),
            Call("determinant", (Ctor(M33, (a, Swz(c, "xyz", F3), Swz(a, "zxy", F3))),), F),
            Cast(F4, Ctor(M22, (s, k, Swz(c, "x", F), _lit(2.0)))),
        ],
        seed=6,
    ),
    # exact ties at discontinuities: grid inputs make floor/frac/round/step exact
    _case(
        [("g", F4, "grid"), ("a", F3, "grid")],
        [
            Call("floor", (g,), F4),
            Call("frac", (g,), F4),
            Call("round", (g,), F4),
            Call("step", (Swz(a, "xyz", F3), Swz(g, "xyz", F3)), F3),
            Call("fmod", (g, Swz(a, "xxxx", F4)), F4),
            Call("sign", (g,), F4),
            Call("trunc", (Bin("*", g, _lit(0.5), F4),), F4),
        ],
        seed=7,
    ),
    # geometric functions and lighting
    _case(
        [("a", F3, "unit"), ("b", F3, "unit"), ("s", F, "unit"), ("t", F, "pos")],
        [
            Call("reflect", (a, Call("normalize", (b,), F3)), F3),
            Call("refract", (Call("normalize", (a,), F3), Call("normalize", (b,), F3),
                             Bin("+", _lit(0.75), Bin("*", s, _lit(0.25), F), F)), F3),  # fmt: skip
            Call("faceforward", (a, b, Call("cross", (a, b), F3)), F3),
            Call("lit", (s, Swz(a, "x", F), Bin("*", t, _lit(4.0), F)), F4),
            Call("distance", (a, b), F),
            Call("length", (Call("cross", (a, b), F3),), F),
        ],
        seed=8,
    ),
    # lerp / clamp with scalar arguments, smoothstep, saturate, half vectors
    _case(
        [("a", F3, "mid"), ("b", F3, "mid"), ("s", F, "unit"), ("h", H3, "unit")],
        [
            Call("lerp", (a, b, s), F3),
            Call("clamp", (a, Un("-", Call("abs", (s,), F), F), _lit(1.5)), F3),
            Call("smoothstep", (Lit(-1.0, F), Lit(2.0, F), s), F),
            Call("saturate", (Bin("*", _v("h", H3), _lit(2.0), H3),), H3),
            Bin("+", _v("h", H3), a, F3),
        ],
        seed=9,
    ),
    # inverse and determinant of uniform matrices; sums a compiler may reassociate
    _case(
        [("u3", M33, "mid"), ("a", F3, "unit"), ("s", F, "mid"), ("m22", M22, "unit")],
        [
            Call("mul", (Call("inverse", (m3,), M33), a), F3),
            Call("determinant", (m3,), F),
            # found: llvmpipe evaluates s + (p - q) of an inlined determinant as (s + p) - q,
            # 1 ULP outside a per-node rounding bound; sums are now bounded for any order
            Bin("+", s, Call("determinant", (m22,), F), F),
            Bin("-", Bin("+", s, Call("dot", (a, a), F), F), Idx(a, _lit(0), F), F),
        ],
        seed=10,
    ),
    # exponentials, logarithms, trigonometry in their domains
    _case(
        [("a", F3, "mid"), ("p", F3, "pos"), ("w", F3, "angle")],
        [
            Call("exp", (Bin("*", a, _lit(2.0), F3),), F3),
            Call("log2", (_v("p", F3),), F3),
            Call("pow", (_v("p", F3), a), F3),
            Call("atan2", (Call("sin", (_v("w", F3),), F3), Call("cos", (_v("w", F3),), F3)), F3),
            Call("asin", (Call("clamp", (Bin("/", a, _lit(8.0), F3), Lit(-1.0, F), Lit(1.0, F)),
                               F3),), F3),
            Call("tanh", (a,), F3),
            Call("rsqrt", (_v("p", F3),), F3),
            Call("ldexp", (a, Swz(a, "zyx", F3)), F3),
        ],
        seed=11,
    ),
    # bit casts: exact integers through a float varying, and neighbouring floats
    _case(
        [("s", F, "mid"), ("t", F, "unit")],
        [
            Call("floatToRawIntBits", (s,), I),
            Bin("-", Call("floatToIntBits", (s,), I), Call("floatToIntBits", (t,), I), I),
            Call("intBitsToFloat", (Bin("+", Call("floatToRawIntBits", (s,), I), _lit(1), I),), F),
        ],
        seed=12,
    ),
]  # fmt: skip

CASE_CROSS = Case(
    inputs=(
        Input(name="u1", ty=Ty(kind="int", shape=()), uniform=True, slot=-1, dist="int"),
        Input(name="a2", ty=Ty(kind="float", shape=(4,)), uniform=False, slot=0, dist="mid"),
        Input(name="u3", ty=Ty(kind="float", shape=(3,)), uniform=True, slot=-1, dist="unit"),
        Input(name="a4", ty=Ty(kind="int", shape=(3,)), uniform=False, slot=1, dist="int"),
    ),
    body=(
        Asg(
            target=Var(name="o0", ty=Ty(kind="int", shape=())),
            op="=",
            value=Var(name="u1", ty=Ty(kind="int", shape=())),
        ),
        Asg(
            target=Var(name="o1", ty=Ty(kind="float", shape=(3,))),
            op="=",
            value=Bin(
                op="+",
                a=Call(
                    name="cross",
                    args=(
                        Cast(
                            ty=Ty(kind="float", shape=(3,)),
                            x=Var(name="a2", ty=Ty(kind="float", shape=(4,))),
                        ),
                        Var(name="u3", ty=Ty(kind="float", shape=(3,))),
                    ),
                    ty=Ty(kind="float", shape=(3,)),
                ),
                b=Var(name="a4", ty=Ty(kind="int", shape=(3,))),
                ty=Ty(kind="float", shape=(3,)),
            ),
        ),
    ),
    outputs=(
        Output(name="o0", ty=Ty(kind="int", shape=()), binding="TEXCOORD0"),
        Output(name="o1", ty=Ty(kind="float", shape=(3,)), binding="TEXCOORD1"),
    ),
    seed=0,
    lanes=128,
)


def _unary_coverage() -> list[Case]:
    """Every elementwise function of the generator on a float4 and a float, eight a case."""
    from cgdiff_gen import POSITIVE_ARG, UNARY_FLOAT, UNIT_ARG

    names = [n for n in UNARY_FLOAT if n not in ("noise_free", "neighbour")]
    x4, x1 = _v("x", F4), _v("y", F)
    exprs: list[Expr] = []
    for n in names:
        for arg in (x4, x1):
            if n in POSITIVE_ARG:
                arg = Call("abs", (arg,), arg.ty)
            elif n in UNIT_ARG:
                arg = Call("clamp", (arg, Lit(-1.0, F), Lit(1.0, F)), arg.ty)
            exprs.append(Call(n, (arg,), arg.ty))
    inputs = [("x", F4, "mid"), ("y", F, "angle")]
    return [_case(inputs, exprs[i : i + 8], seed=100 + i) for i in range(0, len(exprs), 8)]


EXPRESSION_CASES += _unary_coverage()

CASE_NORMALIZE_OVERFLOW = Case(
    inputs=(
        Input(name="u1", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="u2", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="u3", ty=Ty(kind="float", shape=(4,)), uniform=True, slot=-1, dist="unit"),
        Input(name="a4", ty=Ty(kind="float", shape=(4,)), uniform=False, slot=0, dist="big"),
    ),
    body=(
        Asg(
            target=Var(name="o0", ty=Ty(kind="float", shape=(4,))),
            op="=",
            value=Call(
                name="normalize",
                args=(
                    Ctor(
                        ty=Ty(kind="float", shape=(4,)),
                        args=(
                            Bin(
                                op="+",
                                a=Sel(
                                    c=Bin(
                                        op="<",
                                        a=Var(name="u1", ty=Ty(kind="float", shape=())),
                                        b=Var(name="u2", ty=Ty(kind="float", shape=())),
                                        ty=Ty(kind="bool", shape=()),
                                    ),
                                    a=Var(name="u3", ty=Ty(kind="float", shape=(4,))),
                                    b=Var(name="u3", ty=Ty(kind="float", shape=(4,))),
                                    ty=Ty(kind="float", shape=(4,)),
                                ),
                                b=Call(
                                    name="pow",
                                    args=(
                                        Call(
                                            name="abs",
                                            args=(Var(name="u3", ty=Ty(kind="float", shape=(4,))),),
                                            ty=Ty(kind="float", shape=(4,)),
                                        ),
                                        Var(name="a4", ty=Ty(kind="float", shape=(4,))),
                                    ),
                                    ty=Ty(kind="float", shape=(4,)),
                                ),
                                ty=Ty(kind="float", shape=(4,)),
                            ),
                        ),
                    ),
                ),
                ty=Ty(kind="float", shape=(4,)),
            ),
        ),
    ),
    outputs=(Output(name="o0", ty=Ty(kind="float", shape=(4,)), binding="TEXCOORD0"),),
    seed=0,
    lanes=128,
)

CASE_LDEXP_OVERFLOW = Case(
    inputs=(
        Input(name="u2", ty=Ty(kind="float", shape=(4,)), uniform=True, slot=-1, dist="unit"),
        Input(name="a3", ty=Ty(kind="float", shape=(3,)), uniform=False, slot=0, dist="big"),
        Input(name="u6", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="u8", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="u10", ty=Ty(kind="int", shape=(3,)), uniform=True, slot=-1, dist="int"),
        Input(name="u12", ty=Ty(kind="float", shape=(2,)), uniform=True, slot=-1, dist="mid"),
        Input(name="u14", ty=Ty(kind="float", shape=(2,)), uniform=True, slot=-1, dist="mid"),
        Input(name="u16", ty=Ty(kind="int", shape=()), uniform=True, slot=-1, dist="int"),
        Input(name="u17", ty=Ty(kind="float", shape=(3,)), uniform=True, slot=-1, dist="mid"),
    ),
    body=(
        Decl(
            name="v1",
            ty=Ty(kind="float", shape=(3,)),
            init=Call(
                name="ldexp",
                args=(
                    Cast(
                        ty=Ty(kind="float", shape=(3,)),
                        x=Var(name="u2", ty=Ty(kind="float", shape=(4,))),
                    ),
                    Un(
                        op="-",
                        x=Var(name="a3", ty=Ty(kind="float", shape=(3,))),
                        ty=Ty(kind="float", shape=(3,)),
                    ),
                ),
                ty=Ty(kind="float", shape=(3,)),
            ),
        ),
        Decl(
            name="v4",
            ty=Ty(kind="float", shape=(3,)),
            init=Var(name="v1", ty=Ty(kind="float", shape=(3,))),
        ),
        Decl(
            name="v5",
            ty=Ty(kind="float", shape=()),
            init=Var(name="u6", ty=Ty(kind="float", shape=())),
        ),
        Decl(
            name="v7",
            ty=Ty(kind="float", shape=()),
            init=Var(name="u8", ty=Ty(kind="float", shape=())),
        ),
        Decl(
            name="v9",
            ty=Ty(kind="int", shape=(3,)),
            init=Var(name="u10", ty=Ty(kind="int", shape=(3,))),
        ),
        Decl(
            name="v11",
            ty=Ty(kind="float", shape=(2,)),
            init=Var(name="u12", ty=Ty(kind="float", shape=(2,))),
        ),
        Decl(
            name="v13",
            ty=Ty(kind="float", shape=(2,)),
            init=Var(name="u14", ty=Ty(kind="float", shape=(2,))),
        ),
        Decl(
            name="v15",
            ty=Ty(kind="int", shape=()),
            init=Var(name="u16", ty=Ty(kind="int", shape=())),
        ),
        Asg(
            target=Var(name="v1", ty=Ty(kind="float", shape=(3,))),
            op="=",
            value=Var(name="u17", ty=Ty(kind="float", shape=(3,))),
        ),
        Asg(
            target=Var(name="o0", ty=Ty(kind="float", shape=(3,))),
            op="=",
            value=Var(name="v1", ty=Ty(kind="float", shape=(3,))),
        ),
        Asg(
            target=Var(name="o1", ty=Ty(kind="float", shape=(3,))),
            op="=",
            value=Var(name="v4", ty=Ty(kind="float", shape=(3,))),
        ),
        Asg(
            target=Var(name="o2", ty=Ty(kind="float", shape=())),
            op="=",
            value=Var(name="v5", ty=Ty(kind="float", shape=())),
        ),
        Asg(
            target=Var(name="o3", ty=Ty(kind="float", shape=())),
            op="=",
            value=Var(name="v7", ty=Ty(kind="float", shape=())),
        ),
        Asg(
            target=Var(name="o4", ty=Ty(kind="int", shape=(3,))),
            op="=",
            value=Var(name="v9", ty=Ty(kind="int", shape=(3,))),
        ),
        Asg(
            target=Var(name="o5", ty=Ty(kind="float", shape=(2,))),
            op="=",
            value=Var(name="v11", ty=Ty(kind="float", shape=(2,))),
        ),
        Asg(
            target=Var(name="o6", ty=Ty(kind="float", shape=(2,))),
            op="=",
            value=Var(name="v13", ty=Ty(kind="float", shape=(2,))),
        ),
        Asg(
            target=Var(name="o7", ty=Ty(kind="int", shape=())),
            op="=",
            value=Var(name="v15", ty=Ty(kind="int", shape=())),
        ),
    ),
    outputs=(
        Output(name="o0", ty=Ty(kind="float", shape=(3,)), binding="TEXCOORD0"),
        Output(name="o1", ty=Ty(kind="float", shape=(3,)), binding="TEXCOORD1"),
        Output(name="o2", ty=Ty(kind="float", shape=()), binding="TEXCOORD2"),
        Output(name="o3", ty=Ty(kind="float", shape=()), binding="TEXCOORD3"),
        Output(name="o4", ty=Ty(kind="int", shape=(3,)), binding="TEXCOORD4"),
        Output(name="o5", ty=Ty(kind="float", shape=(2,)), binding="TEXCOORD5"),
        Output(name="o6", ty=Ty(kind="float", shape=(2,)), binding="TEXCOORD6"),
        Output(name="o7", ty=Ty(kind="int", shape=()), binding="TEXCOORD7"),
    ),
    seed=2,
    lanes=128,
)

CASE_POW_ONE_INF = Case(
    inputs=(
        Input(name="a1", ty=Ty(kind="float", shape=(4,)), uniform=False, slot=0, dist="mid"),
        Input(name="u2", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="u3", ty=Ty(kind="float", shape=(2,)), uniform=True, slot=-1, dist="mid"),
        Input(name="u4", ty=Ty(kind="int", shape=()), uniform=True, slot=-1, dist="int"),
        Input(name="a5", ty=Ty(kind="float", shape=(4,)), uniform=False, slot=1, dist="big"),
    ),
    body=(
        Asg(
            target=Var(name="o0", ty=Ty(kind="float", shape=())),
            op="=",
            value=Swz(
                base=Var(name="a1", ty=Ty(kind="float", shape=(4,))),
                comps="x",
                ty=Ty(kind="float", shape=()),
            ),
        ),
        Asg(
            target=Var(name="o1", ty=Ty(kind="float", shape=(4,))),
            op="=",
            value=Call(
                name="pow",
                args=(
                    Call(
                        name="abs",
                        args=(
                            Ctor(
                                ty=Ty(kind="float", shape=(4,)),
                                args=(
                                    Var(name="u2", ty=Ty(kind="float", shape=())),
                                    Var(name="u3", ty=Ty(kind="float", shape=(2,))),
                                    Var(name="u4", ty=Ty(kind="int", shape=())),
                                ),
                            ),
                        ),
                        ty=Ty(kind="float", shape=(4,)),
                    ),
                    Call(
                        name="exp",
                        args=(Var(name="a5", ty=Ty(kind="float", shape=(4,))),),
                        ty=Ty(kind="float", shape=(4,)),
                    ),
                ),
                ty=Ty(kind="float", shape=(4,)),
            ),
        ),
    ),
    outputs=(
        Output(name="o0", ty=Ty(kind="float", shape=()), binding="TEXCOORD0"),
        Output(name="o1", ty=Ty(kind="float", shape=(4,)), binding="TEXCOORD1"),
    ),
    seed=0,
    lanes=128,
)

CASE_LDEXP_DENORMAL = Case(
    inputs=(
        Input(name="u2", ty=Ty(kind="float", shape=(3,)), uniform=True, slot=-1, dist="mid"),
        Input(name="u3", ty=Ty(kind="float", shape=(3,)), uniform=True, slot=-1, dist="big"),
        Input(name="u5", ty=Ty(kind="float", shape=(3,)), uniform=True, slot=-1, dist="mid"),
        Input(name="u7", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="u9", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="u11", ty=Ty(kind="int", shape=(3,)), uniform=True, slot=-1, dist="int"),
        Input(name="u13", ty=Ty(kind="float", shape=(2,)), uniform=True, slot=-1, dist="mid"),
        Input(name="u15", ty=Ty(kind="float", shape=(2,)), uniform=True, slot=-1, dist="mid"),
        Input(name="u17", ty=Ty(kind="int", shape=()), uniform=True, slot=-1, dist="int"),
        Input(name="u18", ty=Ty(kind="float", shape=(3,)), uniform=True, slot=-1, dist="mid"),
    ),
    body=(
        Decl(
            name="v1",
            ty=Ty(kind="float", shape=(3,)),
            init=Call(
                name="ldexp",
                args=(
                    Var(name="u2", ty=Ty(kind="float", shape=(3,))),
                    Un(
                        op="-",
                        x=Var(name="u3", ty=Ty(kind="float", shape=(3,))),
                        ty=Ty(kind="float", shape=(3,)),
                    ),
                ),
                ty=Ty(kind="float", shape=(3,)),
            ),
        ),
        Decl(
            name="v4",
            ty=Ty(kind="float", shape=(3,)),
            init=Var(name="u5", ty=Ty(kind="float", shape=(3,))),
        ),
        Decl(
            name="v6",
            ty=Ty(kind="float", shape=()),
            init=Var(name="u7", ty=Ty(kind="float", shape=())),
        ),
        Decl(
            name="v8",
            ty=Ty(kind="float", shape=()),
            init=Var(name="u9", ty=Ty(kind="float", shape=())),
        ),
        Decl(
            name="v10",
            ty=Ty(kind="int", shape=(3,)),
            init=Var(name="u11", ty=Ty(kind="int", shape=(3,))),
        ),
        Decl(
            name="v12",
            ty=Ty(kind="float", shape=(2,)),
            init=Var(name="u13", ty=Ty(kind="float", shape=(2,))),
        ),
        Decl(
            name="v14",
            ty=Ty(kind="float", shape=(2,)),
            init=Var(name="u15", ty=Ty(kind="float", shape=(2,))),
        ),
        Decl(
            name="v16",
            ty=Ty(kind="int", shape=()),
            init=Var(name="u17", ty=Ty(kind="int", shape=())),
        ),
        Asg(
            target=Var(name="v4", ty=Ty(kind="float", shape=(3,))),
            op="=",
            value=Var(name="u18", ty=Ty(kind="float", shape=(3,))),
        ),
        Asg(
            target=Var(name="o0", ty=Ty(kind="float", shape=(3,))),
            op="=",
            value=Var(name="v1", ty=Ty(kind="float", shape=(3,))),
        ),
        Asg(
            target=Var(name="o1", ty=Ty(kind="float", shape=(3,))),
            op="=",
            value=Var(name="v4", ty=Ty(kind="float", shape=(3,))),
        ),
        Asg(
            target=Var(name="o2", ty=Ty(kind="float", shape=())),
            op="=",
            value=Var(name="v6", ty=Ty(kind="float", shape=())),
        ),
        Asg(
            target=Var(name="o3", ty=Ty(kind="float", shape=())),
            op="=",
            value=Var(name="v8", ty=Ty(kind="float", shape=())),
        ),
        Asg(
            target=Var(name="o4", ty=Ty(kind="int", shape=(3,))),
            op="=",
            value=Var(name="v10", ty=Ty(kind="int", shape=(3,))),
        ),
        Asg(
            target=Var(name="o5", ty=Ty(kind="float", shape=(2,))),
            op="=",
            value=Var(name="v12", ty=Ty(kind="float", shape=(2,))),
        ),
        Asg(
            target=Var(name="o6", ty=Ty(kind="float", shape=(2,))),
            op="=",
            value=Var(name="v14", ty=Ty(kind="float", shape=(2,))),
        ),
        Asg(
            target=Var(name="o7", ty=Ty(kind="int", shape=())),
            op="=",
            value=Var(name="v16", ty=Ty(kind="int", shape=())),
        ),
    ),
    outputs=(
        Output(name="o0", ty=Ty(kind="float", shape=(3,)), binding="TEXCOORD0"),
        Output(name="o1", ty=Ty(kind="float", shape=(3,)), binding="TEXCOORD1"),
        Output(name="o2", ty=Ty(kind="float", shape=()), binding="TEXCOORD2"),
        Output(name="o3", ty=Ty(kind="float", shape=()), binding="TEXCOORD3"),
        Output(name="o4", ty=Ty(kind="int", shape=(3,)), binding="TEXCOORD4"),
        Output(name="o5", ty=Ty(kind="float", shape=(2,)), binding="TEXCOORD5"),
        Output(name="o6", ty=Ty(kind="float", shape=(2,)), binding="TEXCOORD6"),
        Output(name="o7", ty=Ty(kind="int", shape=()), binding="TEXCOORD7"),
    ),
    seed=96,
    lanes=128,
)

CASE_SCALAR_LENGTH_OVERFLOW = Case(
    inputs=(
        Input(name="u1", ty=Ty(kind="float", shape=(2,)), uniform=True, slot=-1, dist="mid"),
        Input(name="u2", ty=Ty(kind="float", shape=(3,)), uniform=True, slot=-1, dist="mid"),
        Input(name="a3", ty=Ty(kind="float", shape=(1,)), uniform=False, slot=0, dist="mid"),
        Input(name="u4", ty=Ty(kind="float", shape=(1,)), uniform=True, slot=-1, dist="mid"),
        Input(name="u5", ty=Ty(kind="float", shape=(2,)), uniform=True, slot=-1, dist="mid"),
        Input(name="u6", ty=Ty(kind="float", shape=(2, 2)), uniform=True, slot=-1, dist="mid"),
        Input(name="a7", ty=Ty(kind="float", shape=()), uniform=False, slot=1, dist="big"),
    ),
    body=(
        Asg(
            target=Var(name="o0", ty=Ty(kind="float", shape=())),
            op="=",
            value=Bin(
                op="+",
                a=Swz(
                    base=Var(name="u1", ty=Ty(kind="float", shape=(2,))),
                    comps="x",
                    ty=Ty(kind="float", shape=()),
                ),
                b=Swz(
                    base=Var(name="u2", ty=Ty(kind="float", shape=(3,))),
                    comps="x",
                    ty=Ty(kind="float", shape=()),
                ),
                ty=Ty(kind="float", shape=()),
            ),
        ),
        Asg(
            target=Var(name="o1", ty=Ty(kind="float", shape=())),
            op="=",
            value=Lit(value=1.0, ty=Ty(kind="float", shape=())),
        ),
        Asg(
            target=Var(name="o2", ty=Ty(kind="float", shape=(1,))),
            op="=",
            value=Var(name="a3", ty=Ty(kind="float", shape=(1,))),
        ),
        Asg(
            target=Var(name="o3", ty=Ty(kind="float", shape=(1,))),
            op="=",
            value=Var(name="u4", ty=Ty(kind="float", shape=(1,))),
        ),
        Asg(
            target=Var(name="o4", ty=Ty(kind="float", shape=())),
            op="=",
            value=Bin(
                op="+",
                a=Bin(
                    op="+",
                    a=Swz(
                        base=Var(name="u5", ty=Ty(kind="float", shape=(2,))),
                        comps="x",
                        ty=Ty(kind="float", shape=()),
                    ),
                    b=Call(
                        name="length",
                        args=(
                            Call(
                                name="pow",
                                args=(
                                    Call(
                                        name="abs",
                                        args=(
                                            MSwz(
                                                base=Var(
                                                    name="u6", ty=Ty(kind="float", shape=(2, 2))
                                                ),
                                                elems=((0, 0),),
                                                one_based=False,
                                                ty=Ty(kind="float", shape=()),
                                            ),
                                        ),
                                        ty=Ty(kind="float", shape=()),
                                    ),
                                    Var(name="a7", ty=Ty(kind="float", shape=())),
                                ),
                                ty=Ty(kind="float", shape=()),
                            ),
                        ),
                        ty=Ty(kind="float", shape=()),
                    ),
                    ty=Ty(kind="float", shape=()),
                ),
                b=Var(name="a7", ty=Ty(kind="float", shape=())),
                ty=Ty(kind="float", shape=()),
            ),
        ),
    ),
    outputs=(
        Output(name="o0", ty=Ty(kind="float", shape=()), binding="TEXCOORD0"),
        Output(name="o1", ty=Ty(kind="float", shape=()), binding="TEXCOORD1"),
        Output(name="o2", ty=Ty(kind="float", shape=(1,)), binding="TEXCOORD2"),
        Output(name="o3", ty=Ty(kind="float", shape=(1,)), binding="TEXCOORD3"),
        Output(name="o4", ty=Ty(kind="float", shape=()), binding="TEXCOORD4"),
    ),
    seed=0,
    lanes=128,
)

CASE_DO_WHILE_LLVMPIPE = Case(
    inputs=(
        Input(name="a2", ty=Ty(kind="float", shape=(3, 4)), uniform=False, slot=0, dist="mid"),
        Input(name="a3", ty=Ty(kind="float", shape=(3,)), uniform=False, slot=3, dist="mid"),
        Input(name="a4", ty=Ty(kind="float", shape=(4,)), uniform=False, slot=4, dist="mid"),
        Input(name="a6", ty=Ty(kind="bool", shape=()), uniform=False, slot=5, dist="bool"),
        Input(name="u8", ty=Ty(kind="float", shape=(2, 2)), uniform=True, slot=-1, dist="mid"),
        Input(name="a9", ty=Ty(kind="float", shape=()), uniform=False, slot=6, dist="mid"),
        Input(name="u11", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="a12", ty=Ty(kind="float", shape=(3, 3)), uniform=False, slot=7, dist="mid"),
        Input(name="u14", ty=Ty(kind="int", shape=(2,)), uniform=True, slot=-1, dist="int"),
        Input(name="a15", ty=Ty(kind="int", shape=()), uniform=False, slot=10, dist="int"),
        Input(name="a16", ty=Ty(kind="int", shape=(2,)), uniform=False, slot=11, dist="int"),
        Input(name="u17", ty=Ty(kind="int", shape=()), uniform=True, slot=-1, dist="int"),
        Input(name="a19", ty=Ty(kind="int", shape=()), uniform=False, slot=12, dist="index4"),
        Input(name="a20", ty=Ty(kind="float", shape=(1,)), uniform=False, slot=13, dist="mid"),
        Input(name="u21", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="u22", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="u23", ty=Ty(kind="float", shape=(2, 4)), uniform=True, slot=-1, dist="mid"),
        Input(name="u24", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="u26", ty=Ty(kind="float", shape=(3, 3)), uniform=True, slot=-1, dist="mid"),
        Input(name="a28", ty=Ty(kind="int", shape=()), uniform=False, slot=14, dist="count"),
        Input(name="u30", ty=Ty(kind="float", shape=(2,)), uniform=True, slot=-1, dist="mid"),
        Input(name="a31", ty=Ty(kind="float", shape=()), uniform=False, slot=15, dist="mid"),
        Input(name="u32", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="u33", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="u34", ty=Ty(kind="float", shape=(3,)), uniform=True, slot=-1, dist="mid"),
    ),
    body=(
        Decl(
            name="v1",
            ty=Ty(kind="float", shape=(3,)),
            init=Call(
                name="mul",
                args=(
                    Bin(
                        op="+",
                        a=Var(name="a2", ty=Ty(kind="float", shape=(3, 4))),
                        b=Swz(
                            base=Var(name="a3", ty=Ty(kind="float", shape=(3,))),
                            comps="x",
                            ty=Ty(kind="float", shape=()),
                        ),
                        ty=Ty(kind="float", shape=(3, 4)),
                    ),
                    Var(name="a4", ty=Ty(kind="float", shape=(4,))),
                ),
                ty=Ty(kind="float", shape=(3,)),
            ),
        ),
        Decl(
            name="v5",
            ty=Ty(kind="float", shape=(3,)),
            init=Un(
                op="-",
                x=Sel(
                    c=Var(name="a6", ty=Ty(kind="bool", shape=())),
                    a=Var(name="v1", ty=Ty(kind="float", shape=(3,))),
                    b=Var(name="v1", ty=Ty(kind="float", shape=(3,))),
                    ty=Ty(kind="float", shape=(3,)),
                ),
                ty=Ty(kind="float", shape=(3,)),
            ),
        ),
        Decl(
            name="v7",
            ty=Ty(kind="float", shape=()),
            init=Call(
                name="clamp",
                args=(
                    Bin(
                        op="+",
                        a=Idx(
                            base=Idx(
                                base=Var(name="u8", ty=Ty(kind="float", shape=(2, 2))),
                                index=Lit(value=0, ty=Ty(kind="int", shape=())),
                                ty=Ty(kind="float", shape=(2,)),
                            ),
                            index=Lit(value=0, ty=Ty(kind="int", shape=())),
                            ty=Ty(kind="float", shape=()),
                        ),
                        b=Lit(value=1.0, ty=Ty(kind="float", shape=())),
                        ty=Ty(kind="float", shape=()),
                    ),
                    MSwz(
                        base=Var(name="u8", ty=Ty(kind="float", shape=(2, 2))),
                        elems=((0, 0),),
                        one_based=False,
                        ty=Ty(kind="float", shape=()),
                    ),
                    Var(name="a9", ty=Ty(kind="float", shape=())),
                ),
                ty=Ty(kind="float", shape=()),
            ),
        ),
        Decl(
            name="v10",
            ty=Ty(kind="float", shape=()),
            init=Bin(
                op="+",
                a=Bin(
                    op="+",
                    a=Var(name="u11", ty=Ty(kind="float", shape=())),
                    b=MSwz(
                        base=Var(name="a12", ty=Ty(kind="float", shape=(3, 3))),
                        elems=((0, 0),),
                        one_based=False,
                        ty=Ty(kind="float", shape=()),
                    ),
                    ty=Ty(kind="float", shape=()),
                ),
                b=Lit(value=1.0, ty=Ty(kind="float", shape=())),
                ty=Ty(kind="float", shape=()),
            ),
        ),
        Decl(
            name="v13",
            ty=Ty(kind="int", shape=(3,)),
            init=Ctor(
                ty=Ty(kind="int", shape=(3,)),
                args=(
                    Bin(
                        op="+",
                        a=Swz(
                            base=Var(name="u14", ty=Ty(kind="int", shape=(2,))),
                            comps="x",
                            ty=Ty(kind="int", shape=()),
                        ),
                        b=Var(name="a15", ty=Ty(kind="int", shape=())),
                        ty=Ty(kind="int", shape=()),
                    ),
                    Swz(
                        base=Var(name="a16", ty=Ty(kind="int", shape=(2,))),
                        comps="x",
                        ty=Ty(kind="int", shape=()),
                    ),
                    Var(name="u17", ty=Ty(kind="int", shape=())),
                ),
            ),
        ),
        Decl(
            name="v18",
            ty=Ty(kind="float", shape=(2, 3)),
            init=Ctor(
                ty=Ty(kind="float", shape=(2, 3)),
                args=(
                    Idx(
                        base=Var(name="a4", ty=Ty(kind="float", shape=(4,))),
                        index=Var(name="a19", ty=Ty(kind="int", shape=())),
                        ty=Ty(kind="float", shape=()),
                    ),
                    Swz(
                        base=Var(name="a20", ty=Ty(kind="float", shape=(1,))),
                        comps="x",
                        ty=Ty(kind="float", shape=()),
                    ),
                    Var(name="u21", ty=Ty(kind="float", shape=())),
                    Var(name="u22", ty=Ty(kind="float", shape=())),
                    MSwz(
                        base=Var(name="u23", ty=Ty(kind="float", shape=(2, 4))),
                        elems=((0, 3),),
                        one_based=False,
                        ty=Ty(kind="float", shape=()),
                    ),
                    Var(name="u24", ty=Ty(kind="float", shape=())),
                ),
            ),
        ),
        Decl(
            name="v25",
            ty=Ty(kind="float", shape=(4,)),
            init=Bin(
                op="+",
                a=MSwz(
                    base=Var(name="u26", ty=Ty(kind="float", shape=(3, 3))),
                    elems=((0, 0),),
                    one_based=True,
                    ty=Ty(kind="float", shape=()),
                ),
                b=Call(
                    name="refract",
                    args=(
                        Swz(
                            base=Var(name="v7", ty=Ty(kind="float", shape=())),
                            comps="xxxx",
                            ty=Ty(kind="float", shape=(4,)),
                        ),
                        Var(name="a4", ty=Ty(kind="float", shape=(4,))),
                        Var(name="v7", ty=Ty(kind="float", shape=())),
                    ),
                    ty=Ty(kind="float", shape=(4,)),
                ),
                ty=Ty(kind="float", shape=(4,)),
            ),
        ),
        While(
            var="i27",
            bound=Var(name="a28", ty=Ty(kind="int", shape=())),
            body=(
                For(
                    var="i29",
                    bound=Lit(value=1, ty=Ty(kind="int", shape=())),
                    body=(
                        Asg(
                            target=Idx(
                                base=Var(name="v1", ty=Ty(kind="float", shape=(3,))),
                                index=Lit(value=0, ty=Ty(kind="int", shape=())),
                                ty=Ty(kind="float", shape=()),
                            ),
                            op="=",
                            value=Sel(
                                c=Bin(
                                    op="&&",
                                    a=Var(name="a6", ty=Ty(kind="bool", shape=())),
                                    b=Bin(
                                        op="<",
                                        a=Swz(
                                            base=Var(name="u30", ty=Ty(kind="float", shape=(2,))),
                                            comps="x",
                                            ty=Ty(kind="float", shape=()),
                                        ),
                                        b=Swz(
                                            base=Var(name="v10", ty=Ty(kind="float", shape=())),
                                            comps="x",
                                            ty=Ty(kind="float", shape=()),
                                        ),
                                        ty=Ty(kind="bool", shape=()),
                                    ),
                                    ty=Ty(kind="bool", shape=()),
                                ),
                                a=Var(name="a31", ty=Ty(kind="float", shape=())),
                                b=Var(name="u32", ty=Ty(kind="float", shape=())),
                                ty=Ty(kind="float", shape=()),
                            ),
                        ),
                    ),
                ),
                Asg(
                    target=Var(name="v10", ty=Ty(kind="float", shape=())),
                    op="=",
                    value=Var(name="u33", ty=Ty(kind="float", shape=())),
                ),
                Asg(
                    target=Var(name="v5", ty=Ty(kind="float", shape=(3,))),
                    op="=",
                    value=Var(name="u34", ty=Ty(kind="float", shape=(3,))),
                ),
            ),
            do_while=True,
        ),
        Asg(
            target=Var(name="o0", ty=Ty(kind="float", shape=(3,))),
            op="=",
            value=Var(name="v1", ty=Ty(kind="float", shape=(3,))),
        ),
        Asg(
            target=Var(name="o1", ty=Ty(kind="float", shape=(3,))),
            op="=",
            value=Var(name="v5", ty=Ty(kind="float", shape=(3,))),
        ),
        Asg(
            target=Var(name="o2", ty=Ty(kind="float", shape=())),
            op="=",
            value=Var(name="v7", ty=Ty(kind="float", shape=())),
        ),
        Asg(
            target=Var(name="o3", ty=Ty(kind="float", shape=())),
            op="=",
            value=Var(name="v10", ty=Ty(kind="float", shape=())),
        ),
        Asg(
            target=Var(name="o4", ty=Ty(kind="int", shape=(3,))),
            op="=",
            value=Var(name="v13", ty=Ty(kind="int", shape=(3,))),
        ),
        Asg(
            target=Var(name="o5", ty=Ty(kind="float", shape=(4,))),
            op="=",
            value=Var(name="v25", ty=Ty(kind="float", shape=(4,))),
        ),
    ),
    outputs=(
        Output(name="o0", ty=Ty(kind="float", shape=(3,)), binding="TEXCOORD0"),
        Output(name="o1", ty=Ty(kind="float", shape=(3,)), binding="TEXCOORD1"),
        Output(name="o2", ty=Ty(kind="float", shape=()), binding="TEXCOORD2"),
        Output(name="o3", ty=Ty(kind="float", shape=()), binding="TEXCOORD3"),
        Output(name="o4", ty=Ty(kind="int", shape=(3,)), binding="TEXCOORD4"),
        Output(name="o5", ty=Ty(kind="float", shape=(4,)), binding="TEXCOORD5"),
    ),
    seed=0,
    lanes=128,
)

CASE_FREXP_NAN = Case(
    inputs=(
        Input(name="u2", ty=Ty(kind="float", shape=(1,)), uniform=True, slot=-1, dist="mid"),
        Input(name="u3", ty=Ty(kind="float", shape=(4,)), uniform=True, slot=-1, dist="mid"),
        Input(name="a4", ty=Ty(kind="float", shape=(4, 3)), uniform=False, slot=0, dist="mid"),
        Input(name="a5", ty=Ty(kind="float", shape=(3,)), uniform=False, slot=4, dist="mid"),
        Input(name="u7", ty=Ty(kind="int", shape=()), uniform=True, slot=-1, dist="int"),
        Input(name="u8", ty=Ty(kind="int", shape=(2,)), uniform=True, slot=-1, dist="int"),
        Input(name="u9", ty=Ty(kind="float", shape=(3, 4)), uniform=True, slot=-1, dist="mid"),
        Input(name="u11", ty=Ty(kind="bool", shape=()), uniform=True, slot=-1, dist="bool"),
        Input(name="u12", ty=Ty(kind="float", shape=(4, 4)), uniform=True, slot=-1, dist="mid"),
        Input(name="u13", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="u14", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="a15", ty=Ty(kind="float", shape=(2,)), uniform=False, slot=5, dist="mid"),
        Input(name="u17", ty=Ty(kind="int", shape=()), uniform=True, slot=-1, dist="int"),
        Input(name="a19", ty=Ty(kind="int", shape=(3,)), uniform=False, slot=6, dist="int"),
        Input(name="a21", ty=Ty(kind="float", shape=(3, 2)), uniform=False, slot=7, dist="mid"),
        Input(name="u23", ty=Ty(kind="float", shape=(2, 2)), uniform=True, slot=-1, dist="mid"),
        Input(name="u24", ty=Ty(kind="float", shape=(3, 3)), uniform=True, slot=-1, dist="angle"),
        Input(name="a25", ty=Ty(kind="bool", shape=(2,)), uniform=False, slot=10, dist="bool"),
        Input(name="u26", ty=Ty(kind="int", shape=(3,)), uniform=True, slot=-1, dist="int"),
    ),
    body=(
        Decl(
            name="v1",
            ty=Ty(kind="float", shape=(3,)),
            init=Bin(
                op="+",
                a=Call(
                    name="clamp",
                    args=(
                        Swz(
                            base=Var(name="u2", ty=Ty(kind="float", shape=(1,))),
                            comps="xxx",
                            ty=Ty(kind="float", shape=(3,)),
                        ),
                        Swz(
                            base=Var(name="u3", ty=Ty(kind="float", shape=(4,))),
                            comps="xxx",
                            ty=Ty(kind="float", shape=(3,)),
                        ),
                        Idx(
                            base=Var(name="a4", ty=Ty(kind="float", shape=(4, 3))),
                            index=Lit(value=0, ty=Ty(kind="int", shape=())),
                            ty=Ty(kind="float", shape=(3,)),
                        ),
                    ),
                    ty=Ty(kind="float", shape=(3,)),
                ),
                b=Var(name="a5", ty=Ty(kind="float", shape=(3,))),
                ty=Ty(kind="float", shape=(3,)),
            ),
        ),
        Decl(
            name="v6",
            ty=Ty(kind="float", shape=(3,)),
            init=Bin(
                op="/",
                a=Bin(
                    op="+",
                    a=Swz(
                        base=Var(name="u3", ty=Ty(kind="float", shape=(4,))),
                        comps="x",
                        ty=Ty(kind="float", shape=()),
                    ),
                    b=Lit(value=1.0, ty=Ty(kind="float", shape=())),
                    ty=Ty(kind="float", shape=()),
                ),
                b=Ctor(
                    ty=Ty(kind="float", shape=(3,)),
                    args=(
                        Var(name="u7", ty=Ty(kind="int", shape=())),
                        Swz(
                            base=Var(name="u8", ty=Ty(kind="int", shape=(2,))),
                            comps="x",
                            ty=Ty(kind="int", shape=()),
                        ),
                        MSwz(
                            base=Var(name="u9", ty=Ty(kind="float", shape=(3, 4))),
                            elems=((0, 0),),
                            one_based=True,
                            ty=Ty(kind="float", shape=()),
                        ),
                    ),
                ),
                ty=Ty(kind="float", shape=(3,)),
            ),
        ),
        Decl(
            name="v10",
            ty=Ty(kind="float", shape=()),
            init=Bin(
                op="+",
                a=Sel(
                    c=Var(name="u11", ty=Ty(kind="bool", shape=())),
                    a=MSwz(
                        base=Var(name="u12", ty=Ty(kind="float", shape=(4, 4))),
                        elems=((0, 0),),
                        one_based=False,
                        ty=Ty(kind="float", shape=()),
                    ),
                    b=Var(name="u13", ty=Ty(kind="float", shape=())),
                    ty=Ty(kind="float", shape=()),
                ),
                b=Bin(
                    op="+",
                    a=Var(name="u14", ty=Ty(kind="float", shape=())),
                    b=Swz(
                        base=Var(name="a15", ty=Ty(kind="float", shape=(2,))),
                        comps="x",
                        ty=Ty(kind="float", shape=()),
                    ),
                    ty=Ty(kind="float", shape=()),
                ),
                ty=Ty(kind="float", shape=()),
            ),
        ),
        Decl(
            name="v16",
            ty=Ty(kind="float", shape=()),
            init=Cast(
                ty=Ty(kind="float", shape=()),
                x=Bin(
                    op="+",
                    a=Var(name="u7", ty=Ty(kind="int", shape=())),
                    b=Var(name="u17", ty=Ty(kind="int", shape=())),
                    ty=Ty(kind="int", shape=()),
                ),
            ),
        ),
        Decl(
            name="v18",
            ty=Ty(kind="int", shape=(3,)),
            init=Bin(
                op="+",
                a=Var(name="a19", ty=Ty(kind="int", shape=(3,))),
                b=Var(name="a19", ty=Ty(kind="int", shape=(3,))),
                ty=Ty(kind="int", shape=(3,)),
            ),
        ),
        Decl(
            name="v20",
            ty=Ty(kind="float", shape=(2, 3)),
            init=Call(
                name="transpose",
                args=(Var(name="a21", ty=Ty(kind="float", shape=(3, 2))),),
                ty=Ty(kind="float", shape=(2, 3)),
            ),
        ),
        While(
            var="i22",
            bound=Lit(value=2, ty=Ty(kind="int", shape=())),
            body=(
                If(
                    cond=Cast(
                        ty=Ty(kind="bool", shape=()),
                        x=Call(
                            name="length",
                            args=(Var(name="a15", ty=Ty(kind="float", shape=(2,))),),
                            ty=Ty(kind="float", shape=()),
                        ),
                    ),
                    then=(
                        CallStmt(
                            result=Var(name="v1", ty=Ty(kind="float", shape=(3,))),
                            call=Call(
                                name="modf",
                                args=(
                                    Call(
                                        name="sqrt",
                                        args=(
                                            Call(
                                                name="abs",
                                                args=(
                                                    Call(
                                                        name="normalize",
                                                        args=(
                                                            Var(
                                                                name="v1",
                                                                ty=Ty(kind="float", shape=(3,)),
                                                            ),
                                                        ),
                                                        ty=Ty(kind="float", shape=(3,)),
                                                    ),
                                                ),
                                                ty=Ty(kind="float", shape=(3,)),
                                            ),
                                        ),
                                        ty=Ty(kind="float", shape=(3,)),
                                    ),
                                    Var(name="v6", ty=Ty(kind="float", shape=(3,))),
                                ),
                                ty=Ty(kind="float", shape=(3,)),
                            ),
                        ),
                        CallStmt(
                            result=Var(name="v6", ty=Ty(kind="float", shape=(3,))),
                            call=Call(
                                name="modf",
                                args=(
                                    Call(
                                        name="refract",
                                        args=(
                                            Bin(
                                                op="+",
                                                a=Var(name="v1", ty=Ty(kind="float", shape=(3,))),
                                                b=Var(name="v1", ty=Ty(kind="float", shape=(3,))),
                                                ty=Ty(kind="float", shape=(3,)),
                                            ),
                                            Call(
                                                name="faceforward",
                                                args=(
                                                    Var(name="a5", ty=Ty(kind="float", shape=(3,))),
                                                    Var(name="a5", ty=Ty(kind="float", shape=(3,))),
                                                    Swz(
                                                        base=Var(
                                                            name="a15",
                                                            ty=Ty(kind="float", shape=(2,)),
                                                        ),
                                                        comps="ggr",
                                                        ty=Ty(kind="float", shape=(3,)),
                                                    ),
                                                ),
                                                ty=Ty(kind="float", shape=(3,)),
                                            ),
                                            Bin(
                                                op="+",
                                                a=Var(name="v10", ty=Ty(kind="float", shape=())),
                                                b=MSwz(
                                                    base=Var(
                                                        name="u23",
                                                        ty=Ty(kind="float", shape=(2, 2)),
                                                    ),
                                                    elems=((0, 0),),
                                                    one_based=False,
                                                    ty=Ty(kind="float", shape=()),
                                                ),
                                                ty=Ty(kind="float", shape=()),
                                            ),
                                        ),
                                        ty=Ty(kind="float", shape=(3,)),
                                    ),
                                    Var(name="v1", ty=Ty(kind="float", shape=(3,))),
                                ),
                                ty=Ty(kind="float", shape=(3,)),
                            ),
                        ),
                        Asg(
                            target=Idx(
                                base=Var(name="v20", ty=Ty(kind="float", shape=(2, 3))),
                                index=Lit(value=1, ty=Ty(kind="int", shape=())),
                                ty=Ty(kind="float", shape=(3,)),
                            ),
                            op="=",
                            value=Call(
                                name="reflect",
                                args=(
                                    Idx(
                                        base=Var(name="u24", ty=Ty(kind="float", shape=(3, 3))),
                                        index=Lit(value=1, ty=Ty(kind="int", shape=())),
                                        ty=Ty(kind="float", shape=(3,)),
                                    ),
                                    Call(
                                        name="faceforward",
                                        args=(
                                            Var(name="a5", ty=Ty(kind="float", shape=(3,))),
                                            Var(name="a5", ty=Ty(kind="float", shape=(3,))),
                                            Var(name="v6", ty=Ty(kind="float", shape=(3,))),
                                        ),
                                        ty=Ty(kind="float", shape=(3,)),
                                    ),
                                ),
                                ty=Ty(kind="float", shape=(3,)),
                            ),
                        ),
                    ),
                    els=(
                        CallStmt(
                            result=None,
                            call=Call(
                                name="sincos",
                                args=(
                                    Cast(
                                        ty=Ty(kind="float", shape=(3,)),
                                        x=Sel(
                                            c=Swz(
                                                base=Var(
                                                    name="a25", ty=Ty(kind="bool", shape=(2,))
                                                ),
                                                comps="rgg",
                                                ty=Ty(kind="bool", shape=(3,)),
                                            ),
                                            a=Var(name="v18", ty=Ty(kind="int", shape=(3,))),
                                            b=Var(name="u26", ty=Ty(kind="int", shape=(3,))),
                                            ty=Ty(kind="int", shape=(3,)),
                                        ),
                                    ),
                                    Var(name="v1", ty=Ty(kind="float", shape=(3,))),
                                    Var(name="v6", ty=Ty(kind="float", shape=(3,))),
                                ),
                                ty=Ty(kind="void", shape=()),
                            ),
                        ),
                    ),
                ),
                CallStmt(
                    result=Var(name="v1", ty=Ty(kind="float", shape=(3,))),
                    call=Call(
                        name="frexp",
                        args=(
                            Call(
                                name="asin",
                                args=(
                                    Call(
                                        name="clamp",
                                        args=(
                                            Call(
                                                name="sinh",
                                                args=(
                                                    Var(name="v6", ty=Ty(kind="float", shape=(3,))),
                                                ),
                                                ty=Ty(kind="float", shape=(3,)),
                                            ),
                                            Un(
                                                op="-",
                                                x=Lit(value=1.0, ty=Ty(kind="float", shape=())),
                                                ty=Ty(kind="float", shape=()),
                                            ),
                                            Lit(value=1.0, ty=Ty(kind="float", shape=())),
                                        ),
                                        ty=Ty(kind="float", shape=(3,)),
                                    ),
                                ),
                                ty=Ty(kind="float", shape=(3,)),
                            ),
                            Var(name="v18", ty=Ty(kind="int", shape=(3,))),
                        ),
                        ty=Ty(kind="float", shape=(3,)),
                    ),
                ),
            ),
            do_while=True,
        ),
        CallStmt(
            result=None,
            call=Call(
                name="sincos",
                args=(
                    Call(
                        name="intBitsToFloat",
                        args=(
                            Bin(
                                op="+",
                                a=Call(
                                    name="floatToRawIntBits",
                                    args=(Var(name="u14", ty=Ty(kind="float", shape=())),),
                                    ty=Ty(kind="int", shape=()),
                                ),
                                b=Lit(value=3, ty=Ty(kind="int", shape=())),
                                ty=Ty(kind="int", shape=()),
                            ),
                        ),
                        ty=Ty(kind="float", shape=()),
                    ),
                    Var(name="v16", ty=Ty(kind="float", shape=())),
                    Var(name="v10", ty=Ty(kind="float", shape=())),
                ),
                ty=Ty(kind="void", shape=()),
            ),
        ),
        Asg(
            target=Var(name="o0", ty=Ty(kind="float", shape=(3,))),
            op="=",
            value=Var(name="v1", ty=Ty(kind="float", shape=(3,))),
        ),
        Asg(
            target=Var(name="o1", ty=Ty(kind="float", shape=(3,))),
            op="=",
            value=Var(name="v6", ty=Ty(kind="float", shape=(3,))),
        ),
        Asg(
            target=Var(name="o2", ty=Ty(kind="float", shape=())),
            op="=",
            value=Var(name="v10", ty=Ty(kind="float", shape=())),
        ),
        Asg(
            target=Var(name="o3", ty=Ty(kind="float", shape=())),
            op="=",
            value=Var(name="v16", ty=Ty(kind="float", shape=())),
        ),
        Asg(
            target=Var(name="o4", ty=Ty(kind="int", shape=(3,))),
            op="=",
            value=Var(name="v18", ty=Ty(kind="int", shape=(3,))),
        ),
    ),
    outputs=(
        Output(name="o0", ty=Ty(kind="float", shape=(3,)), binding="TEXCOORD0"),
        Output(name="o1", ty=Ty(kind="float", shape=(3,)), binding="TEXCOORD1"),
        Output(name="o2", ty=Ty(kind="float", shape=()), binding="TEXCOORD2"),
        Output(name="o3", ty=Ty(kind="float", shape=()), binding="TEXCOORD3"),
        Output(name="o4", ty=Ty(kind="int", shape=(3,)), binding="TEXCOORD4"),
    ),
    seed=7596,
    lanes=128,
)

CASE_LDEXP_127 = Case(
    inputs=(
        Input(name="u2", ty=Ty(kind="float", shape=(3,)), uniform=True, slot=-1, dist="mid"),
        Input(name="a3", ty=Ty(kind="float", shape=(3,)), uniform=False, slot=0, dist="big"),
        Input(name="u5", ty=Ty(kind="float", shape=(3,)), uniform=True, slot=-1, dist="mid"),
        Input(name="u7", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="u9", ty=Ty(kind="float", shape=()), uniform=True, slot=-1, dist="mid"),
        Input(name="u11", ty=Ty(kind="int", shape=(3,)), uniform=True, slot=-1, dist="int"),
        Input(name="u13", ty=Ty(kind="float", shape=(2,)), uniform=True, slot=-1, dist="mid"),
        Input(name="u15", ty=Ty(kind="float", shape=(2,)), uniform=True, slot=-1, dist="mid"),
        Input(name="u17", ty=Ty(kind="float", shape=(4,)), uniform=True, slot=-1, dist="mid"),
    ),
    body=(
        Decl(
            name="v1",
            ty=Ty(kind="float", shape=(3,)),
            init=Call(
                name="ldexp",
                args=(
                    Var(name="u2", ty=Ty(kind="float", shape=(3,))),
                    Un(
                        op="-",
                        x=Var(name="a3", ty=Ty(kind="float", shape=(3,))),
                        ty=Ty(kind="float", shape=(3,)),
                    ),
                ),
                ty=Ty(kind="float", shape=(3,)),
            ),
        ),
        Decl(
            name="v4",
            ty=Ty(kind="float", shape=(3,)),
            init=Var(name="u5", ty=Ty(kind="float", shape=(3,))),
        ),
        Decl(
            name="v6",
            ty=Ty(kind="float", shape=()),
            init=Var(name="u7", ty=Ty(kind="float", shape=())),
        ),
        Decl(
            name="v8",
            ty=Ty(kind="float", shape=()),
            init=Var(name="u9", ty=Ty(kind="float", shape=())),
        ),
        Decl(
            name="v10",
            ty=Ty(kind="int", shape=(3,)),
            init=Var(name="u11", ty=Ty(kind="int", shape=(3,))),
        ),
        Decl(
            name="v12",
            ty=Ty(kind="float", shape=(2,)),
            init=Var(name="u13", ty=Ty(kind="float", shape=(2,))),
        ),
        Decl(
            name="v14",
            ty=Ty(kind="float", shape=(2,)),
            init=Var(name="u15", ty=Ty(kind="float", shape=(2,))),
        ),
        Decl(
            name="v16",
            ty=Ty(kind="float", shape=(4,)),
            init=Var(name="u17", ty=Ty(kind="float", shape=(4,))),
        ),
        Asg(
            target=Var(name="v1", ty=Ty(kind="float", shape=(3,))),
            op="=",
            value=Var(name="v1", ty=Ty(kind="float", shape=(3,))),
        ),
        Asg(
            target=Var(name="o0", ty=Ty(kind="float", shape=(3,))),
            op="=",
            value=Var(name="v1", ty=Ty(kind="float", shape=(3,))),
        ),
        Asg(
            target=Var(name="o1", ty=Ty(kind="float", shape=(3,))),
            op="=",
            value=Var(name="v4", ty=Ty(kind="float", shape=(3,))),
        ),
        Asg(
            target=Var(name="o2", ty=Ty(kind="float", shape=())),
            op="=",
            value=Var(name="v6", ty=Ty(kind="float", shape=())),
        ),
        Asg(
            target=Var(name="o3", ty=Ty(kind="float", shape=())),
            op="=",
            value=Var(name="v8", ty=Ty(kind="float", shape=())),
        ),
        Asg(
            target=Var(name="o4", ty=Ty(kind="int", shape=(3,))),
            op="=",
            value=Var(name="v10", ty=Ty(kind="int", shape=(3,))),
        ),
        Asg(
            target=Var(name="o5", ty=Ty(kind="float", shape=(2,))),
            op="=",
            value=Var(name="v12", ty=Ty(kind="float", shape=(2,))),
        ),
        Asg(
            target=Var(name="o6", ty=Ty(kind="float", shape=(2,))),
            op="=",
            value=Var(name="v14", ty=Ty(kind="float", shape=(2,))),
        ),
        Asg(
            target=Var(name="o7", ty=Ty(kind="float", shape=(4,))),
            op="=",
            value=Var(name="v16", ty=Ty(kind="float", shape=(4,))),
        ),
    ),
    outputs=(
        Output(name="o0", ty=Ty(kind="float", shape=(3,)), binding="TEXCOORD0"),
        Output(name="o1", ty=Ty(kind="float", shape=(3,)), binding="TEXCOORD1"),
        Output(name="o2", ty=Ty(kind="float", shape=()), binding="TEXCOORD2"),
        Output(name="o3", ty=Ty(kind="float", shape=()), binding="TEXCOORD3"),
        Output(name="o4", ty=Ty(kind="int", shape=(3,)), binding="TEXCOORD4"),
        Output(name="o5", ty=Ty(kind="float", shape=(2,)), binding="TEXCOORD5"),
        Output(name="o6", ty=Ty(kind="float", shape=(2,)), binding="TEXCOORD6"),
        Output(name="o7", ty=Ty(kind="float", shape=(4,)), binding="TEXCOORD7"),
    ),
    seed=33,
    lanes=128,
)

#: fragment derivatives that once failed
FOUND_DERIVATIVES = [
    # long profile: p.x·u + p.x·p.y: Mesa factors it as p.x·(u + p.y), one rounding more
    # than the per-term bound; sums now carry one U·M for a factored product
    DerivativeCase(
        uniforms=(Input("u1", F, uniform=True, slot=-1, dist="unit"),),
        f=Bin("+", Bin("*", Swz(Var("p", F2), "x", F), Swz(Var("u1", F), "x", F), F),
              Swz(Var("q", F3), "z", F), F),
        seed=0,
    ),
    # long profile: 0.1 + p.x with p = wpos.xy·0.125 - 1: Mesa folds (0.1 - 1.0) across the
    # statements; p now brings its own terms into the sum
    DerivativeCase(
        uniforms=(),
        f=Bin("+", Lit(0.1, F), Swz(Var("p", F2), "x", F), F),
        seed=0,
    ),
]  # fmt: skip

#: generated cases that once failed, verbatim (the first ones, found while the bounds were
#: designed, were lost with a generator change; what they exercised is pinned above by hand)
FOUND: list[Case] = [
    # long profile: cross(a, b) + int3 was bounded as a 2-term sum; the cross product's own
    # terms reassociate with the addition (a vector of sums lost its mass in the reference)
    CASE_CROSS,
    # long profile: normalize(v) with |v| ≈ 2.7e31: GPUs square v (dot overflows, rsqrt(inf) =
    # 0), the reference normalized exactly; now lanes whose dot(v, v) leaves float32 are out
    CASE_NORMALIZE_OVERFLOW,
    # long profile: pow(1, exp(big)) is 1 in exact arithmetic; GPUs give exp2(inf · 0) = NaN.
    # An intrinsic of an unknown (overflowed) argument is now unknown
    CASE_POW_ONE_INF,
    # long profile: length(x) of a scalar of 1.8e30 is |x|, but GPUs take sqrt(x · x) = inf
    CASE_SCALAR_LENGTH_OVERFLOW,
]

#: program cases that once failed, verbatim
FOUND_PROGRAMS: list[Case] = [
    # long profile: ldexp(x, 128) with |x| < 1 is finite, but GPUs compute x · exp2(128) =
    # x · inf; the reference now leaves lanes whose power of two overflows
    CASE_LDEXP_OVERFLOW,
    # long profile: ldexp(x, -127): llvmpipe flushes the denormal exp2(-127) to 0, NumPy keeps
    # it (x · 2^-127 is a normal float for |x| > 2); the flushed power's error is now bounded
    CASE_LDEXP_DENORMAL,
    # long profile: ldexp(x, 127): NumPy's float32 exp2(127) is 1 ULP above 2^127, llvmpipe's
    # exact; fixed in cgpy/intrinsics_numpy.py (the power built with np.ldexp)
    CASE_LDEXP_127,
    # long profile: a do-while with a per-lane trip count and a nested for loop: llvmpipe
    # selected with the loop-carried value of a later iteration (GLSL backend workaround)
    CASE_DO_WHILE_LLVMPIPE,
    # long profile: frexp of an unknown (NaN) value was taken as exact exponent 0 by the
    # reference; out-parameter results of unknown arguments are now unknown
    CASE_FREXP_NAN,
]


def _program(inputs: list[tuple[str, Ty, str]], locals_: list[tuple[str, Expr]],
             body: list[Stmt], seed: int) -> Case:  # fmt: skip
    """Locals declared first, then ``body``; every local but a matrix is an output."""
    base = _case(inputs, [], seed)
    decls = [Decl(name, e.ty, e) for name, e in locals_]
    shown = [(name, e) for name, e in locals_ if not e.ty.is_matrix]
    outs = tuple(Output(f"o{k}", e.ty, f"TEXCOORD{k}") for k, (_, e) in enumerate(shown))
    copies = [
        Asg(Var(o.name, o.ty), "=", Var(n, o.ty)) for o, (n, _) in zip(outs, shown, strict=True)
    ]
    return Case(base.inputs, tuple(decls + body + copies), outs, seed)


n, x, y, m = _v("n", I), _v("x", F3), _v("y", F), _v("m", M33)
i = _v("i", I)

PROGRAM_CASES: list[Case] = [
    # a do-while whose exit varies per lane, values computed before the loop-carried update:
    # Mesa llvmpipe 22.3 gave lanes that left early the later iterations' y (found by the long
    # profile; the GLSL backend now writes do-while as a for loop with a first-pass flag)
    _program(
        [("n", I, "count"), ("s", F, "mid")],
        [("y", _lit(0.0)), ("x", Ctor(F3, (s, s, s)))],
        [
            While(
                "j",
                n,
                (
                    Asg(y, "=", Bin("*", Idx(x, _lit(0), F), _lit(2.0), F)),
                    Asg(Idx(x, _lit(0), F), "+=", _lit(1.0)),
                ),
                do_while=True,
            ),
        ],
        seed=24,
    ),
    # a for loop with a per-lane trip count, a per-lane break and continue
    _program(
        [("n", I, "count"), ("a", F3, "unit"), ("s", F, "unit")],
        [("x", Bin("*", a, _lit(0.5), F3)), ("y", Lit(0.0, F))],
        [
            For(
                "i",
                n,
                (
                    If(Bin(">", Idx(x, _lit(0), F), _lit(0.75), B), (Break(),)),
                    Asg(y, "+=", Bin("*", s, Cast(F, i), F)),
                    If(Bin("==", Bin("%", i, _lit(2), I), _lit(1), B), (Continue(),)),
                    Asg(x, "+=", Swz(a, "zxy", F3)),
                ),
            ),
        ],
        seed=21,
    ),
    # while and do-while (the body runs once with a zero bound), nested branches
    _program(
        [("n", I, "count"), ("a", F3, "mid"), ("s", F, "grid")],
        [("x", a), ("y", s)],
        [
            While("j", n, (Asg(Swz(x, "zx", F2), "*=", Lit(0.5, F)),)),
            While(
                "k",
                n,
                (
                    If(
                        Bin("<", y, _lit(0.0), B),
                        (Asg(y, "=", Un("-", y, F)),),
                        (If(Bin(">", y, _lit(1.0), B), (Asg(y, "-=", _lit(1.0)),), None),),
                    ),
                ),
                do_while=True,
            ),
        ],
        seed=22,
    ),
    # writes to matrix rows, matrix swizzles and vector components; out parameters
    _program(
        [("u3", M33, "mid"), ("a", F3, "mid"), ("k", I, "index3")],
        [
            ("m", m3),
            ("x", a),
            ("y", _lit(0.0)),
            ("w", _lit(0.0)),
            ("z", Ctor(F3, (_lit(0.0), _lit(0.0), _lit(0.0)))),
            ("y3", Ctor(F3, (_lit(0.0), _lit(0.0), _lit(0.0)))),
            ("e", Ctor(I3, (_lit(0), _lit(0), _lit(0)))),
        ],
        [
            Asg(Idx(m, _lit(1), F3), "=", Swz(a, "yzx", F3)),
            Asg(MSwz(m, ((0, 2), (2, 0)), False, F2), "+=", Swz(a, "xy", F2)),
            Asg(Idx(x, _lit(2), F), "=", Idx(Idx(m, _lit(2), F3), _lit(1), F)),
            Asg(x, "=", Call("mul", (m, x), F3)),
            CallStmt(_v("z", F3), Call("modf", (Bin("*", x, _lit(0.25), F3), _v("y3", F3)), F3)),
            CallStmt(_v("z", F3), Call("frexp", (x, _v("e", I3)), F3)),
            CallStmt(None, Call("sincos", (Swz(a, "x", F), y, _v("w", F)), Ty("void"))),
        ],
        seed=23,
    ),
]
