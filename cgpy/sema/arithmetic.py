"""Arithmetic as NVIDIA's assembly profiles compute it: one pass over a checked program's IR.

The GLSL profiles of cgc keep ``x / y`` and ``sqrt(x)`` as GLSL's own operations, and so does
cgpy by default (``arithmetic="glsl"``).  The assembly profiles have neither (asked of ``cgc
-profile arbvp1|arbfp1|fp30|fp40|vp40|gp4fp|gp4vp|gp5fp|gp5vp``):

* a division ``x / y`` is ``RCP`` of each component of ``y``, then ``MUL``; only the gp4 and gp5
  profiles have ``DIV``, which cgc uses where both operands are scalars.  A division by a
  constant is a multiplication by its reciprocal, folded; a quotient of two constants is
  folded (``x * (4.0 * PI / 15.0)`` multiplies by it).  ``1 / y`` is ``RCP`` alone.
* ``sqrt(x)`` is ``RCP(RSQ(x))``, ``rsqrt(x)`` is ``RSQ(x)``, and ``RSQ`` takes the absolute
  value of its operand (ARB_vertex_program, ARB_fragment_program; Mesa's ``prog_to_nir``
  writes ``frsq(fabs(x))``): the square root of a number a hair below zero is a number, not
  NaN.  ``length``, ``distance`` and ``normalize`` take RSQ of a dot product, never negative.
* the library functions whose expansion divides divide with RCP: ``fmod(x, y)`` is
  ``sign(x) * FRC(|x * RCP(y)|) * |y|``, written ``fmod(x * (1 / y), 1) * y`` (the same
  roundings); ``mod(x, y)`` is ``x - y * FLR(x * RCP(y))``; ``smoothstep(a, b, x)`` takes
  ``t = saturate((x - a) * RCP(b - a))``, written ``smoothstep(0, 1, t)``; ``tan(x)`` is
  ``SIN(x) * RCP(COS(x))``.  These read an argument twice, so they are made only where it has
  no effects and is small; elsewhere the library's function (with ``/``) stays.
* ``exp(x)`` is ``POW(2.718282, x)``, the constant as cgc prints it.
* the constants of a chain of products are multiplied when cgc compiles:
  ``(x * c1) * c2``, ``(x * c1) / c2`` and ``(x / c1) * c2`` are ``x`` times one constant
  (float32 ``c1 * c2``, ``c1 * RCP(c2)``), as in a hash's ``sin(...) * 481344.0 / 11.0``.

Measured with NVIDIA's Cg runtime on Mesa llvmpipe (arbvp1/arbfp1, the judge of RetroArch's
chains; ``tests/oracle/test_arithmetic_oracle.py``): ``RCP`` is the float32 quotient ``1 / y``
and the product is not folded back into a quotient; ``RCP(RSQ(x))`` is folded by Mesa into
``sqrt(|x|)``, exactly; MAD is not fused.  So the pass writes ``x * (1 / y)``,
``sqrt(abs(x))`` and ``rsqrt(abs(x))``, which both backends then compute as written (the GLSL
one, on Mesa, without folding the product back: measured too).  Left alone (an ulp or a few
from the judge): cgc's polynomial ``atan``/``asin``/``acos``, ``sinh``/``cosh``/``tanh``,
``radians``; integer division.  What NVIDIA's hardware makes of RCP and RSQ
(its own approximations) cannot be measured here.

``arithmetic`` is one of ``ARITHMETICS``: ``glsl`` (nothing changes), ``arbfp1`` (the ARB
profiles, also fp30/fp40: every floating division; and, in a vertex program, an early
``return`` as arbvp1's flattened branches compute it: ``cgpy/sema/flatten.py``) or ``gp5``
(gp4 and gp5: a scalar by a scalar stays a division; their vertex profiles branch).
"""

from __future__ import annotations

from cgpy.core.source import Span
from cgpy.ir import nodes as ir
from cgpy.ir.types import MatrixType, ScalarKind, ScalarType, Type, VectorType
from cgpy.ir.walk import map_children, walk
from cgpy.sema.constant import fold
from cgpy.sema.flatten import flatten_returns
from cgpy.stdlib.table import find_overload

#: the arithmetics a compile may ask for, the default first
ARITHMETICS = ("glsl", "arbfp1", "gp5")
#: e as cgc writes it into its programs (``exp(x)`` is ``POW 2.718282, x``): 7 digits, read
#: back as float32 by the GL driver
_E_CGC = 2.718282
#: the most nodes an argument may have that a lowering evaluates twice
_CHEAP_NODES = 16


def lower_arithmetic(program: ir.Program, arithmetic: str) -> None:
    """Rewrite ``program`` in place so that both backends compute what ``arithmetic``'s
    profiles compute (see the module's text); ``glsl`` leaves it as it is."""
    if arithmetic not in ARITHMETICS:
        raise ValueError(f"unknown arithmetic {arithmetic!r}")
    if arithmetic == "glsl":
        return
    pass_ = _Lowering(scalar_div=arithmetic == "gp5")
    for g in program.globals:
        if g.init is not None:
            g.init = pass_.expr(g.init)
    for fn in program.functions:
        if fn.body is not None:
            pass_.node(fn.body)
    if arithmetic == "arbfp1":  # arbvp1 has no branches (gp4vp and gp5vp have)
        flatten_returns(program)


class _Lowering:
    """The rewrite, bottom-up; each node is rewritten once (sema shares nodes: ``x /= y`` is
    ``x = x / y`` with one ``x``), and the nodes it makes are not visited again."""

    def __init__(self, scalar_div: bool) -> None:
        #: gp4/gp5: a scalar divided by a scalar stays a division (``DIV.F``)
        self.scalar_div = scalar_div
        #: id of a node met -> (that node, what it became); the node is kept so that its id
        #: is not reused by a node made later
        self.done: dict[int, tuple[ir.Expr | ir.Stmt, ir.Expr | ir.Stmt]] = {}

    def expr(self, e: ir.Expr) -> ir.Expr:
        out = self.node(e)
        assert isinstance(out, ir.Expr)
        return out

    def node(self, n: ir.Expr | ir.Stmt) -> ir.Expr | ir.Stmt:
        hit = self.done.get(id(n))
        if hit is not None and hit[0] is n:
            return hit[1]
        map_children(n, self.node, in_place=True)
        out = self.rewrite(n) if isinstance(n, ir.Expr) else n
        self.done[id(n)] = (n, out)
        self.done[id(out)] = (out, out)
        return out

    def rewrite(self, e: ir.Expr) -> ir.Expr:
        """``e`` (its children already rewritten) as the profile computes it."""
        if isinstance(e, ir.Binary) and e.op is ir.BinaryOp.DIV and _floating(e.type):
            if fold(e.left) is not None and fold(e.right) is not None:
                return e  # cgc folds a constant quotient when it compiles (4.0 * PI / 15.0)
            if _is_one(e.left):
                if isinstance(e.right, ir.IntrinsicCall) and e.right.name == "rsqrt":
                    # RCP(RSQ(x)): pow(x, 0.5) as cgc lowers it; Mesa folds it into sqrt
                    return self._sqrt(e.right.args[0], e.type, e.span)
                return e  # RCP
            if self.scalar_div and isinstance(e.type, ScalarType):
                return e  # DIV.F
            return _merge_constants(
                ir.Binary(e.type, ir.BinaryOp.MUL, e.left, _rcp(e.right), e.span))
        if isinstance(e, ir.Binary) and e.op is ir.BinaryOp.MUL and _floating(e.type):
            return _merge_constants(e)
        if not isinstance(e, ir.IntrinsicCall) or not _floating(e.type):
            return e
        args, t, span = e.args, e.type, e.span
        if e.name == "sqrt":
            return self._sqrt(args[0], t, span)
        if e.name == "rsqrt":
            if not _is_abs(args[0]):
                e.args = [_abs(args[0])]
            return e
        if e.name == "exp":  # POW(2.718282, x): the constant as cgc writes it
            base = _smear(t, _E_CGC, span)
            return ir.IntrinsicCall(t, find_overload("pow", (t, t)), [base, args[0]], span)
        if self.scalar_div and isinstance(t, ScalarType):
            return e  # the rest divide with DIV.F in gp4/gp5
        if e.name == "fmod" and _cheap(args[1]):
            # sign(x) * frac(|x * RCP(y)|) * |y| == fmod(x * RCP(y), 1) * y (the signs agree,
            # and each rounding is the same one)
            x, y = args
            q = ir.Binary(t, ir.BinaryOp.MUL, x, _rcp(y), span)
            e.args = [q, _smear(t, 1.0, span)]
            return ir.Binary(t, ir.BinaryOp.MUL, e, y, span)
        if e.name == "mod" and _cheap(args[0]) and _cheap(args[1]):
            # GLSL's mod, as cgc writes it: x - y * FLR(x * RCP(y))
            x, y = args
            q = ir.Binary(t, ir.BinaryOp.MUL, x, _rcp(y), span)
            fl = ir.IntrinsicCall(t, find_overload("floor", (t,)), [q], span)
            return ir.Binary(t, ir.BinaryOp.SUB, x,
                             ir.Binary(t, ir.BinaryOp.MUL, y, fl, span), span)  # fmt: skip
        if e.name == "smoothstep" and _cheap(args[0]):
            # t = saturate((x - a) * RCP(b - a)): smoothstep(0, 1, t) is the rest exactly
            a, b, x = args
            width = ir.Binary(t, ir.BinaryOp.SUB, b, a, span)
            u = ir.Binary(t, ir.BinaryOp.MUL, ir.Binary(t, ir.BinaryOp.SUB, x, a, span),
                          _rcp(width), span)  # fmt: skip
            e.args = [_smear(t, 0.0, span), _smear(t, 1.0, span), u]
            return e
        if e.name == "tan" and _cheap(args[0]):  # SIN(x) * RCP(COS(x))
            x = args[0]
            sin = ir.IntrinsicCall(t, find_overload("sin", (t,)), [x], span)
            cos = ir.IntrinsicCall(t, find_overload("cos", (t,)), [x], span)
            return ir.Binary(t, ir.BinaryOp.MUL, sin, _rcp(cos), span)
        return e

    def _sqrt(self, x: ir.Expr, t: Type, span: Span | None) -> ir.Expr:
        arg = x if _is_abs(x) else _abs(x)
        return ir.IntrinsicCall(t, find_overload("sqrt", (arg.type,)), [arg], span)


def _rcp(y: ir.Expr) -> ir.Expr:
    """``1 / y``; of a smeared scalar of the same kind, the scalar's (one RCP), smeared (a
    smear may also convert: ``v / 16`` smears the int 16, whose own ``1 / 16`` would be 0)."""
    if (
        isinstance(y, ir.Convert)
        and y.kind is ir.ConvertKind.SMEAR
        and isinstance(y.operand.type, ScalarType)
        and isinstance(y.type, (VectorType, MatrixType))
        and y.operand.type.kind is y.type.kind
    ):
        inner = y.operand
        rcp = ir.Binary(inner.type, ir.BinaryOp.DIV, _one(inner.type, y.span), inner, y.span)
        return ir.Convert(y.type, rcp, ir.ConvertKind.SMEAR, y.implicit, y.span)
    return ir.Binary(y.type, ir.BinaryOp.DIV, _one(y.type, y.span), y, y.span)


def _merge_constants(e: ir.Binary) -> ir.Binary:
    """``(x * c1) * c2`` as ``x * (c1 * c2)``, either operand of either product a constant:
    cgc multiplies the constants of a chain of products when it compiles (in float32, a
    quotient's constant as ``c1 * RCP(c2)``): ``x * 481344.0 / 11.0`` is ``MUL x, 43758.547``
    and ``3.0 / x / 7.0`` is ``MUL RCP(x), 0.42857146``, one rounding instead of two."""
    for const, inner in ((e.right, e.left), (e.left, e.right)):
        if (
            isinstance(inner, ir.Binary)
            and inner.op is ir.BinaryOp.MUL
            and const.type == e.type == inner.type
            and fold(const) is not None
        ):
            for c1, x in ((inner.right, inner.left), (inner.left, inner.right)):
                if c1.type == e.type and fold(c1) is not None and fold(x) is None:
                    product = ir.Binary(e.type, ir.BinaryOp.MUL, c1, const, e.span)
                    return ir.Binary(e.type, ir.BinaryOp.MUL, x, product, e.span)
    return e


def _cheap(e: ir.Expr) -> bool:
    """``e`` may be evaluated twice: nothing in it writes (no assignment, no user call, no
    library call with an ``out`` parameter), and it is small (cgc computes it once)."""
    count = 0
    for n in walk(e):
        count += 1
        if count > _CHEAP_NODES or isinstance(n, (ir.Assign, ir.IncDec, ir.Call)):
            return False
        if isinstance(n, ir.IntrinsicCall) and n.overload.out_params:
            return False
    return True


def _floating(t: Type) -> bool:
    return isinstance(t, (ScalarType, VectorType, MatrixType)) and t.kind.is_floating


def _is_abs(e: ir.Expr) -> bool:
    return isinstance(e, ir.IntrinsicCall) and e.name == "abs"


def _abs(x: ir.Expr) -> ir.Expr:
    return ir.IntrinsicCall(x.type, find_overload("abs", (x.type,)), [x], x.span)


def _is_one(e: ir.Expr) -> bool:
    """``e`` is the constant 1 (smeared or not)."""
    if isinstance(e, ir.Convert) and e.kind is ir.ConvertKind.SMEAR:
        e = e.operand
    return isinstance(e, ir.Constant) and e.value == 1 and not isinstance(e.value, bool)


def _one(t: Type, span: Span | None) -> ir.Expr:
    return _smear(t, 1.0, span)


def _smear(t: Type, value: float, span: Span | None) -> ir.Expr:
    """The constant ``value`` of type ``t`` (a floating scalar, vector or matrix)."""
    assert isinstance(t, (ScalarType, VectorType, MatrixType))
    kind: ScalarKind = t.kind
    c = ir.Constant(ScalarType(kind), value, span)
    if isinstance(t, ScalarType):
        return c
    return ir.Convert(t, c, ir.ConvertKind.SMEAR, True, span)
