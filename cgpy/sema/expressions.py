"""Type checking of Cg expressions: syntax AST expressions → typed IR expressions.

Implicit conversions are made explicit here (see ``conversions``), operators get their Cg
meaning (component-wise everything, ``*`` included), swizzles and matrix swizzles are resolved,
and calls are resolved against user overloads first and the standard library second.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import Span
from cgpy.frontend import ast
from cgpy.ir import nodes as ir
from cgpy.ir.types import (
    BOOL,
    FIXED,
    FLOAT,
    HALF,
    INT,
    ArrayType,
    MatrixType,
    ScalarKind,
    ScalarType,
    StructType,
    Type,
    VectorType,
    component_count,
    is_numeric,
    mat,
    numeric_kind,
    scalar,
    vec,
    with_kind,
)
from cgpy.sema import conversions as conv
from cgpy.sema import (
    emission,  # what is and is not an emission call
    interfaces,
)
from cgpy.sema.constant import float_to_int, wrap_int
from cgpy.sema.interfaces import Objects
from cgpy.sema.scope import Scope
from cgpy.sema.values import Poison, is_literal, is_lvalue, root_variable
from cgpy.stdlib.records import Overload

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Protocol, TypeVar
else:
    Protocol = object  # a protocol is a plain base class at run time

# Enum members read from module globals in the hot paths: CPython 3.11 reads a member off
# its class through ``EnumType.__getattr__`` (~90 ns, ten times a global), at nearly every
# node the checker makes
_K_BOOL = ScalarKind.BOOL
_K_INT = ScalarKind.INT
_K_FLOAT = ScalarKind.FLOAT
_NEG = ir.UnaryOp.NEG
_NOT = ir.UnaryOp.NOT
_BITNOT = ir.UnaryOp.BITNOT
_NE = ir.BinaryOp.NE
_ADD = ir.BinaryOp.ADD
_SUB = ir.BinaryOp.SUB
_IN = ir.Direction.IN
_LOCAL = ir.Storage.LOCAL
_PARAM = ir.Storage.PARAM

_LOCAL_STORAGE = (_LOCAL, _PARAM)
_SWIZZLE_INDEX = {ch: i for letters in ("xyzw", "rgba", "stpq") for i, ch in enumerate(letters)}
_BINARY = {op.value: op for op in ir.BinaryOp}
_ARITH = {"+", "-", "*", "/", "%"}
_COMPARE = {"<", "<=", ">", ">=", "==", "!="}
_BITWISE = {"&", "|", "^", "<<", ">>"}

#: a call's candidate (a user function or a stdlib overload) and its parameters (type, is out)
if TYPE_CHECKING:  # a type for the checker alone (no typing at run time)
    C = TypeVar("C")
Params = list[tuple[Type, bool]]


class CheckerContext(Protocol):
    """What expression checking needs of the statement checker (``cgpy.sema.checker.Checker``,
    which owns the scopes and the bookkeeping and creates the ``ExpressionChecker``)."""

    diags: DiagnosticBag
    scope: Scope
    functions: dict[str, list[ir.Function]]
    attrib_arrays: set[ir.Variable]
    objects: Objects
    current: ir.Function | None
    globals_scope: Scope
    exprs: ExpressionChecker
    types: dict[str, Type]

    def declare_function(self, decl: ast.FunctionDecl) -> None: ...

    def visible(self, thing: object) -> bool: ...

    def note_call(self, fn: ir.Function, span: Span) -> None: ...

    def note_intrinsic(self, overload: Overload, span: Span) -> None: ...

    def intrinsic_overloads(self, name: str) -> tuple[Overload, ...]: ...

    def resolve_type(self, ref: ast.TypeRef, dims: list[ast.Expr | None] | None = None) -> Type: ...

    def note_emission(self, span: Span) -> None: ...

    def semantic_of(self, var: ir.Variable) -> str | None: ...

    def array_of(
        self, t: Type, dims: list[ast.Expr | None], span: Span, init: ast.Expr | None = None
    ) -> Type: ...


#: the largest integer literal cgc takes (larger ones are C0125)
INT_LITERAL_MAX = 0xFFFFFFFF
#: the smallest magnitude that rounds to infinity as a float32 (FLT_MAX plus half an ulp)
FLOAT32_OVERFLOW = 2.0**128 - 2.0**103


#: a float literal's suffix -> its type (none or ``f``: float)
_SUFFIX_TYPES = {"h": HALF, "x": FIXED}

#: (operator, the identity of each operand's type, whether each is a literal) -> (the two
#: types, the operands' common type), for the arithmetic and comparison operators that were
#: checked without an error: ``_operand_kind`` and ``_unify`` find it from these alone, and
#: most programs ask it for the same few pairs (``float4 * float``) thousands of times.  Kept
#: across compiles (it depends on the types only); keyed by identity because a type's hash and
#: equality are Python calls; each entry holds its types, so that a reused id cannot match
_OPERAND_SHAPES: dict[tuple[str, int, int, bool, bool], tuple[Type, Type, Type]] = {}
_OPERAND_SHAPES_MAX = 4096


#: checker class -> {syntax node class -> the checker's ``x_`` function for it}
_METHODS: dict[type, dict[type, Callable[..., ir.Expr]]] = {}

#: (identity of the source type, of the destination type) -> (the two types, whether they are
#: equal, the implicit conversion's cost or None where there is none, whether it truncates):
#: what ``coerce`` and overload ranking ask of nearly every operand and argument depends on
#: the two types alone (``_conversion``).  Keyed and checked by identity as
#: ``_OPERAND_SHAPES`` is
_CONVERSIONS: dict[tuple[int, int], tuple[Type, Type, bool, int | None, bool]] = {}
_CONVERSIONS_MAX = 4096

#: a member name -> its swizzle's component indices, or None where it is not a swizzle
_SWIZZLES: dict[str, tuple[int, ...] | None] = {}
_SWIZZLES_MAX = 4096


class ExpressionChecker:
    def __init__(self, checker: CheckerContext):
        self.c = checker
        methods = _METHODS.get(self.__class__)
        if methods is None:
            methods = _METHODS[self.__class__] = {}
        #: this class's ``x_`` functions by syntax node class (shared by its instances)
        self._methods = methods

    @property
    def diags(self) -> DiagnosticBag:
        return self.c.diags

    def fail(self, code: str, message: str, span: Span | None, *notes: str) -> Poison:
        self.diags.error(code, message, span, *notes)
        return Poison()

    # ------------------------------------------------------------------ conversions

    def coerce(self, e: ir.Expr, dst: Type, span: Span | None, what: str = "assignment") -> ir.Expr:
        """Implicit conversion of ``e`` to ``dst`` with cgc's warnings and errors."""
        t = e.type
        if t is dst:  # (types are values; most are shared objects)
            return e
        _, _, equal, cost, truncates = _conversion(t, dst)
        if equal:
            return e
        if cost is None:
            raise self.fail(
                "E1002",
                f"cannot convert '{t}' to '{dst}' in {what}",
                span or e.span,
            )
        if truncates:
            self.diags.warning(
                "W1011",
                f"implicit cast from '{t}' to '{dst}' drops components (cgc C7011)",
                span or e.span,
            )
        if isinstance(e, ir.Constant) and isinstance(dst, ScalarType):  # a literal
            return self.constant(dst, e.value, e.span)
        return conv.convert(e, dst)

    def constant(self, t: ScalarType, value: bool | int | float, span: Span | None) -> ir.Constant:
        if t.kind is _K_BOOL:
            return ir.Constant(t, bool(value), span)
        if t.kind is _K_INT:
            if isinstance(value, float):
                return ir.Constant(t, float_to_int(value), span)
            return ir.Constant(t, wrap_int(int(value)), span)
        return ir.Constant(t, float(value), span)

    def to_bool(self, e: ir.Expr, span: Span | None) -> ir.Expr:
        if not is_numeric(e.type):
            raise self.fail("E1003", f"'{e.type}' cannot be used as a condition", span)
        return self.coerce(e, with_kind(e.type, _K_BOOL), span)

    def condition(self, node: ast.Expr) -> ir.Expr:
        e = self.check(node)
        if not isinstance(e.type, ScalarType) and not (
            isinstance(e.type, VectorType) and e.type.size == 1
        ):
            raise self.fail(
                "E1004",
                f"a condition must be a scalar, not '{e.type}' (use any() or all())",
                node.span,
            )
        return self.coerce(e, BOOL, node.span)

    # ------------------------------------------------------------------ dispatch

    def check(self, node: ast.Expr) -> ir.Expr:
        # the method for (this checker's class, the node's class), found once per process:
        # building the name and looking it up was a tenth of the checker's own time
        # (now one dict read per node: the dict is this class's own, no key to build)
        try:
            method = self._methods[node.__class__]
        except KeyError:
            found = getattr(self.__class__, f"x_{type(node).__name__}", None)
            if found is None:
                raise self.fail(
                    "E1099", f"unsupported expression {type(node).__name__}", node.span
                ) from None
            method = self._methods[node.__class__] = found
        result: ir.Expr = method(self, node)
        return result

    def x_Name(self, node: ast.Name) -> ir.Expr:
        var = self.c.scope.lookup(node.name)
        if var is not None and var.storage in _LOCAL_STORAGE:
            # a local or a parameter: always visible (only globals and functions are declared
            # at a position), never a member of ``this``; most names are these
            return ir.VarRef(var, node.span)
        if self.c.objects.owner:  # (a local or a parameter returned above)
            member = interfaces.implicit_member(self, node, var)
            if member is not None:
                return member
        if var is not None and not self.c.visible(var):
            raise self.fail(
                "E1001",
                f"'{node.name}' is used before its declaration",
                node.span,
                f"declared at {var.span}",
            )
        if var is None:
            if node.name in self.c.functions:
                raise self.fail("E1005", f"'{node.name}' is a function, not a value", node.span)
            if node.name in self.c.objects.instance_arrays:
                raise self.fail(
                    "E1401",
                    f"'{node.name}' is an array of interface instances: only its elements' "
                    "member functions and its length can be used",
                    node.span,
                )
            raise self.fail("E1001", f"undeclared identifier '{node.name}'", node.span)
        return ir.VarRef(var, node.span)

    def x_IntLit(self, node: ast.IntLit) -> ir.Expr:
        value = node.value
        if value > INT_LITERAL_MAX:
            # cgc takes literals up to 2^32 - 1 (0xFFFFFFFF) and rejects larger ones
            self.diags.error(
                "E1060", f"integer constant overflow: {node.text} (cgc C0125)", node.span
            )
            value = wrap_int(value)
        return ir.Constant(INT, value, node.span)

    def x_FloatLit(self, node: ast.FloatLit) -> ir.Expr:
        t = _SUFFIX_TYPES.get(node.suffix, FLOAT)
        value = node.value
        if not abs(value) < FLOAT32_OVERFLOW:
            # the literal rounds to infinity as a float32; cgc rejects it (1e400, 3.5e38)
            self.diags.error(
                "E1061", f"floating point constant overflow: {node.text} (cgc C0123)", node.span
            )
            value = math.copysign(math.inf, value)
        return ir.Constant(t, value, node.span)

    def x_BoolLit(self, node: ast.BoolLit) -> ir.Expr:
        return ir.Constant(BOOL, node.value, node.span)

    def x_UnaryOp(self, node: ast.UnaryOp) -> ir.Expr:
        e = self.check(node.operand)
        if not is_numeric(e.type):
            raise self.fail(
                "E1006", f"operator '{node.op}' needs a number, not '{e.type}'", node.span
            )
        if node.op == "+":
            return e
        if node.op == "-":
            t = e.type
            if numeric_kind(t) is _K_BOOL:
                e = self.coerce(e, with_kind(t, _K_INT), node.span)
            if isinstance(e, ir.Constant) and not isinstance(e.value, bool):
                return ir.Constant(e.type, -e.value, node.span)
            return ir.Unary(e.type, _NEG, e, node.span)
        if node.op == "!":
            b = self.coerce(e, with_kind(e.type, _K_BOOL), node.span)
            return ir.Unary(b.type, _NOT, b, node.span)
        if numeric_kind(e.type) is not _K_INT:
            raise self.fail("E1007", f"operator '~' needs an integer, not '{e.type}'", node.span)
        return ir.Unary(e.type, _BITNOT, e, node.span)

    def _operand_kind(self, a: ir.Expr, b: ir.Expr) -> ScalarKind:
        ka, kb = numeric_kind(a.type), numeric_kind(b.type)
        if is_literal(a) and not is_literal(b) and (kb.is_floating or ka is not _K_FLOAT):
            return kb if kb is not _K_BOOL else ka
        if is_literal(b) and not is_literal(a) and (ka.is_floating or kb is not _K_FLOAT):
            return ka if ka is not _K_BOOL else kb
        return conv.dominant(ka, kb)

    def _unify(
        self, a: ir.Expr, b: ir.Expr, kind: ScalarKind, span: Span
    ) -> tuple[ir.Expr, ir.Expr]:
        shape = self._common_type(a, b, kind, span)
        return self.coerce(a, shape, span, "an expression"), self.coerce(
            b, shape, span, "an expression"
        )

    def _common_type(self, a: ir.Expr, b: ir.Expr, kind: ScalarKind, span: Span) -> Type:
        shape = conv.unify_operands(with_kind(a.type, kind), with_kind(b.type, kind))
        if shape is None:
            raise self.fail("E1008", f"incompatible operand types '{a.type}' and '{b.type}'", span)
        return shape

    def binary(self, op: str, a: ir.Expr, b: ir.Expr, span: Span) -> ir.Expr:
        ta, tb = a.type, b.type
        # ``is_literal``, its first test inline (most operands are not literals)
        la = isinstance(a, ir.Constant) or (isinstance(a, ir.Unary) and is_literal(a))
        lb = isinstance(b, ir.Constant) or (isinstance(b, ir.Unary) and is_literal(b))
        key = (op, id(ta), id(tb), la, lb)
        known = _OPERAND_SHAPES.get(key)
        if known is not None and known[0] is ta and known[1] is tb:
            # an arithmetic or comparison operator on these types, checked before: only the
            # coercions (their warnings, their conversion nodes) are made again
            shape = known[2]
            if ta is not shape:
                a = self.coerce(a, shape, span, "an expression")
            if tb is not shape:
                b = self.coerce(b, shape, span, "an expression")
            if op in _COMPARE:
                return ir.Binary(with_kind(a.type, _K_BOOL), _BINARY[op], a, b, span)
            return ir.Binary(a.type, _BINARY[op], a, b, span)
        for e in (a, b):
            if not is_numeric(e.type):
                raise self.fail("E1006", f"operator '{op}' cannot take '{e.type}'", span)
        if op in ("&&", "||", "^^"):
            a, b = self._unify(a, b, _K_BOOL, span)
            # Cg's logical xor: both sides are evaluated, so it is != on the bools (as cgc
            # writes it)
            logical = _NE if op == "^^" else _BINARY[op]
            return ir.Binary(a.type, logical, a, b, span)
        if op in _BITWISE or op == "%":
            for e in (a, b):
                if numeric_kind(e.type) not in (_K_INT, _K_BOOL):
                    raise self.fail("E1009", f"operands to '{op}' must be integral", span)
            if op in ("<<", ">>"):
                a = self.coerce(a, with_kind(a.type, _K_INT), span)
                b = self.coerce(b, with_kind(b.type, _K_INT), span)
                if not isinstance(b.type, ScalarType):
                    a, b = self._unify(a, b, _K_INT, span)
                return ir.Binary(a.type, _BINARY[op], a, b, span)
            a, b = self._unify(a, b, _K_INT, span)
            return ir.Binary(a.type, _BINARY[op], a, b, span)
        kind = self._operand_kind(a, b)
        if op in _ARITH and kind is _K_BOOL:
            kind = _K_INT
        shape = self._common_type(a, b, kind, span)
        if len(_OPERAND_SHAPES) >= _OPERAND_SHAPES_MAX:
            _OPERAND_SHAPES.clear()
        _OPERAND_SHAPES[key] = (ta, tb, shape)
        a = self.coerce(a, shape, span, "an expression")
        b = self.coerce(b, shape, span, "an expression")
        if op in _COMPARE:
            return ir.Binary(with_kind(a.type, _K_BOOL), _BINARY[op], a, b, span)
        return ir.Binary(a.type, _BINARY[op], a, b, span)

    def x_BinaryOp(self, node: ast.BinaryOp) -> ir.Expr:
        return self.binary(node.op, self.check(node.left), self.check(node.right), node.span)

    def x_Ternary(self, node: ast.Ternary) -> ir.Expr:
        cond = self.check(node.cond)
        a = self.check(node.if_true)
        b = self.check(node.if_false)
        if not is_numeric(a.type) or not is_numeric(b.type):
            if a.type != b.type:
                raise self.fail("E1008", f"'?:' arms differ: '{a.type}' and '{b.type}'", node.span)
            return ir.Select(a.type, self.to_bool(cond, node.cond.span), a, b, node.span)
        kind = self._operand_kind(a, b)
        a, b = self._unify(a, b, kind, node.span)
        if isinstance(cond.type, MatrixType):
            # cgc takes a matrix condition's first element, warning C7011 (float2x2 to bool)
            self.diags.warning(
                "W1011",
                f"implicit cast from '{cond.type}' to 'bool' drops components (cgc C7011)",
                node.cond.span,
            )
            row = ir.Index(cond.type.row_type, cond, ir.Constant(INT, 0), cond.span)
            cond = ir.Index(scalar(cond.type.kind), row, ir.Constant(INT, 0), cond.span)
        if isinstance(cond.type, VectorType) and cond.type.size > 1:
            t = a.type
            if isinstance(t, ScalarType):
                t = vec(t.kind, cond.type.size)
            if not isinstance(t, VectorType):
                raise self.fail("E1008", "a vector condition needs vector arms", node.span)
            n = min(t.size, cond.type.size)
            t = vec(t.kind, n)
            a, b = self.coerce(a, t, node.span), self.coerce(b, t, node.span)
            c = self.coerce(cond, vec(_K_BOOL, n), node.cond.span)
            return ir.Select(t, c, a, b, node.span)
        return ir.Select(a.type, self.to_bool(cond, node.cond.span), a, b, node.span)

    def check_lvalue(self, node: ast.Expr, what: str) -> ir.Expr:
        target = self.check(node)
        if not is_lvalue(target):
            raise self.fail("E1010", f"the left side of {what} cannot be assigned to", node.span)
        var = root_variable(target)
        if var is not None and var.const:
            raise self.fail("E1011", f"'{var.name}' is const and cannot be assigned to", node.span)
        return target

    def x_Assignment(self, node: ast.Assignment) -> ir.Expr:
        target = self.check_lvalue(node.target, f"'{node.op}'")
        value = self.check(node.value)
        if node.op != "=":
            value = self.binary(node.op[:-1], target, value, node.span)
        elif self.c.objects.interfaces:
            interfaces.assign_struct(self, target, value, node)
        return ir.Assign(target, self.coerce(value, target.type, node.value.span), node.span)

    def x_IncDec(self, node: ast.IncDec) -> ir.Expr:
        target = self.check_lvalue(node.target, f"'{node.op}'")
        if not is_numeric(target.type):
            raise self.fail("E1006", f"'{node.op}' needs a number", node.span)
        return ir.IncDec(target, 1 if node.op == "++" else -1, node.prefix, node.span)

    def lower_incdec(self, e: ir.IncDec) -> ir.Assign:
        """``x++`` whose value is unused: ``x = x + 1``."""
        one = self.constant(scalar(numeric_kind(e.target.type)), e.delta, e.span)
        step = conv.convert(ir.Constant(one.type, abs(e.delta), e.span), e.target.type)
        op = _ADD if e.delta > 0 else _SUB
        return ir.Assign(e.target, ir.Binary(e.target.type, op, e.target, step, e.span), e.span)

    def x_CommaExpr(self, node: ast.CommaExpr) -> ir.Expr:
        """``(a, b)`` is ``b`` where ``a`` has no effect (cgc takes both, without a warning);
        an operand with an effect needs the IR to sequence it, which it cannot yet."""
        parts = [self.check(e) for e in node.exprs]
        for e in parts[:-1]:
            if not _pure(e):
                raise self.fail(
                    "E1098",
                    "the comma operator is only supported in statements and for-steps "
                    "where its left operands have effects",
                    e.span or node.span,
                )
        return parts[-1]

    # ------------------------------------------------------------------ access

    def x_IndexExpr(self, node: ast.IndexExpr) -> ir.Expr:
        base = self.check(node.base)
        index = self.check(node.index)
        if not is_numeric(index.type) or component_count(index.type) != 1:
            raise self.fail(
                "E1012", f"an index must be a scalar, not '{index.type}'", node.index.span
            )
        index = self.coerce(index, INT, node.index.span)
        t = base.type
        if isinstance(t, ArrayType):
            elem, size = t.element, t.size
        elif isinstance(t, VectorType):
            elem, size = t.element, t.size
        elif isinstance(t, MatrixType):
            elem, size = t.row_type, t.rows
        else:
            raise self.fail("E1013", f"'{t}' cannot be indexed", node.span)
        if isinstance(index, ir.Constant) and not 0 <= int(index.value) < (size or 1 << 31):
            raise self.fail(
                "E1014", f"index {index.value} is out of range for '{t}'", node.index.span
            )
        return ir.Index(elem, base, index, node.span)

    def x_MethodCall(self, node: ast.MethodCall) -> ir.Expr:
        return interfaces.method_call(self, node)

    def x_MemberExpr(self, node: ast.MemberExpr) -> ir.Expr:
        if self.c.objects.instance_arrays:
            n = interfaces.length(self, node)
            if n is not None:
                return n
        base = self.check(node.base)
        t = base.type
        name = node.member
        if isinstance(t, StructType):
            field = t.field(name)
            if field is None:
                raise self.fail(
                    "E1015",
                    f"'{t.name}' has no member '{name}'",
                    node.member_span,
                    f"its members: {', '.join(f.name for f in t.fields)}",
                )
            return ir.Member(field.type, base, name, node.span)
        if isinstance(t, MatrixType):
            return self._matrix_swizzle(base, t, name, node)
        if isinstance(t, (ScalarType, VectorType)):
            size = 1 if isinstance(t, ScalarType) else t.size
            try:
                comps = _SWIZZLES[name]
            except KeyError:
                comps = _swizzle(name)
            if comps is not None:
                if max(comps) >= size:
                    raise self.fail(
                        "E1016", f"swizzle '.{name}' reaches past '{t}'", node.member_span
                    )
                rt: Type = scalar(t.kind) if len(comps) == 1 else vec(t.kind, len(comps))
                return ir.Swizzle(rt, base, comps, node.span)
            raise self.fail("E1016", f"invalid swizzle '.{name}' on '{t}'", node.member_span)
        if isinstance(t, ArrayType) and name == "length":
            # cgc: every array (an AttribArray too) has a constant ``length``; an unsized
            # parameter's is its copy's (sema/unsized.py turns this member into the constant)
            if t.size == 0:
                return ir.Member(INT, base, "length", node.span)
            return ir.Constant(INT, t.size, node.span)
        raise self.fail("E1015", f"'{t}' has no members", node.member_span)

    def _matrix_swizzle(
        self, base: ir.Expr, t: MatrixType, name: str, node: ast.MemberExpr
    ) -> ir.Expr:
        elements: list[tuple[int, int]] = []
        i = 0
        while i < len(name):
            if name[i] != "_":
                break
            if name[i + 1 : i + 2] == "m" and len(name) >= i + 4:
                r, c = name[i + 2], name[i + 3]
                if not (r.isdigit() and c.isdigit()):
                    break
                elements.append((int(r), int(c)))
                i += 4
            elif len(name) >= i + 3 and name[i + 1].isdigit() and name[i + 2].isdigit():
                elements.append((int(name[i + 1]) - 1, int(name[i + 2]) - 1))
                i += 3
            else:
                break
        if i != len(name) or not elements or len(elements) > 4:
            raise self.fail("E1016", f"invalid matrix swizzle '.{name}' on '{t}'", node.member_span)
        for row, col in elements:
            if not (0 <= row < t.rows and 0 <= col < t.cols):
                raise self.fail(
                    "E1016", f"matrix swizzle '.{name}' reaches past '{t}'", node.member_span
                )
        rt: Type = scalar(t.kind) if len(elements) == 1 else vec(t.kind, len(elements))
        return ir.MatrixSwizzle(rt, base, tuple(elements), node.span)

    # ------------------------------------------------------------------ constructors and casts

    def x_ConstructorExpr(self, node: ast.ConstructorExpr) -> ir.Expr:
        t = self.c.resolve_type(node.type)
        args = [self.check(a) for a in node.args]
        if isinstance(t, StructType):
            return self._struct_constructor(t, args, node)
        return self.construct(t, _fit_last(t, args), node.span)

    def x_ArrayConstructorExpr(self, node: ast.ArrayConstructorExpr) -> ir.Expr:
        """``float[](a, b)``, ``float[2](a, b)``: GLSL's array constructor, which cgc takes
        (one dimension); each value is converted to the element type as an assignment is."""
        element = self.c.resolve_type(node.type)
        if len(node.dims) != 1:
            raise self.fail("E1074", "an array constructor takes one dimension", node.span)
        t = self.c.array_of(element, [None], node.span, ast.InitList(node.span, node.args))
        if node.dims[0] is not None:
            sized = self.c.array_of(element, node.dims, node.span)
            if sized != t:
                raise self.fail(
                    "E1074", f"'{sized}' constructed from {len(node.args)} values", node.span
                )
        if not node.args:
            raise self.fail("E1074", "an array constructor needs values", node.span)
        elements = [
            self.coerce(self.check(a), element, a.span, "an array constructor") for a in node.args
        ]
        return ir.InitList(t, elements, node.span)

    def _struct_constructor(
        self, t: StructType, args: list[ir.Expr], node: ast.ConstructorExpr
    ) -> ir.Expr:
        """``S(a, b)``: cgc builds a struct from one value per member, each converted to its
        member's type as an assignment converts it; one value alone is a cast (C1033)."""
        if len(args) == 1 and len(t.fields) != 1:
            raise self.fail("E1019", f"cannot cast '{args[0].type}' to '{t}'", node.span)
        if len(args) != len(t.fields):
            few = "too few" if len(args) < len(t.fields) else "too many"
            raise self.fail(
                "E1018", f"{few} values for '{t}': it has {len(t.fields)} members", node.span
            )
        elements = [
            self.coerce(a, f.type, a.span or node.span, f"member '{f.name}' of '{t}'")
            for a, f in zip(args, t.fields, strict=True)
        ]
        return ir.InitList(t, elements, node.span)

    def construct(self, t: Type, args: Sequence[ir.Expr], span: Span) -> ir.Expr:
        if isinstance(t, ScalarType):
            if len(args) != 1 or component_count(args[0].type) < 1:
                raise self.fail("E1017", f"'{t}(...)' takes one value", span)
            a = args[0]
            if isinstance(a, ir.Constant):
                return self.constant(t, a.value, span)
            if not isinstance(a.type, ScalarType):
                a = conv.convert(a, scalar(numeric_kind(a.type)), implicit=False)
            return conv.convert(a, t, implicit=False)
        if not isinstance(t, (VectorType, MatrixType)):
            raise self.fail("E1017", f"'{t}' has no constructor", span)
        total = 0
        for a in args:
            at = a.type
            if not is_numeric(at):
                raise self.fail("E1017", f"cannot build '{t}' from '{at}'", a.span or span)
            total += component_count(at)
        want = component_count(t)
        if len(args) == 1 and isinstance(t, MatrixType) and isinstance(args[0].type, MatrixType):
            src = args[0].type
            if src.rows >= t.rows and src.cols >= t.cols:  # float3x3(M): the upper-left block
                a = conv.convert(args[0], mat(t.kind, src.rows, src.cols), implicit=False)
                return conv.convert(a, t, implicit=False)
        if len(args) == 1 and component_count(args[0].type) == 1:
            return conv.convert(self.coerce(args[0], scalar(t.kind), span), t, implicit=False)
        if total != want:
            raise self.fail(
                "E1018",
                f"'{t}' needs {want} components, got {total}",
                span,
            )
        parts: list[ir.Expr] = []
        for a in args:
            if isinstance(a.type, MatrixType):
                for r in range(a.type.rows):
                    row = ir.Index(a.type.row_type, a, ir.Constant(INT, r), a.span)
                    parts.append(conv.convert(row, vec(t.kind, a.type.cols), implicit=False))
            else:
                at = a.type
                same = with_kind(at, t.kind)
                # (``convert`` gives an operand of its own type back as it is)
                parts.append(a if same is at else conv.convert(a, same, implicit=False))
        return ir.Construct(t, parts, span)

    def x_CastExpr(self, node: ast.CastExpr) -> ir.Expr:
        t = self.c.resolve_type(node.type, node.dims)
        e = self.check(node.operand)
        if e.type == t:
            return e
        if (
            isinstance(t, StructType)
            and isinstance(node.operand, (ast.IntLit, ast.FloatLit))
            and node.operand.value == 0
        ):
            zero = self._zero_struct(t, node.span)
            if zero is not None:
                return zero
        if not conv.explicit_allowed(e.type, t):
            raise self.fail("E1019", f"cannot cast '{e.type}' to '{t}'", node.span)
        if isinstance(e, ir.Constant) and isinstance(t, ScalarType):
            return self.constant(t, e.value, node.span)
        return conv.convert(e, t, implicit=False)

    def x_InitList(self, node: ast.InitList) -> ir.Expr:
        raise self.fail("E1020", "a brace initialiser is only allowed in a declaration", node.span)

    def initializer(self, node: ast.Expr, t: Type) -> ir.Expr:
        """An initialiser for a declaration of type ``t`` (brace lists allowed)."""
        if not isinstance(node, ast.InitList):
            return self.coerce(self.check(node), t, node.span, "initialization")
        if isinstance(t, ArrayType):
            if len(node.elements) > t.size and not isinstance(t.element, (ScalarType, StructType)):
                return self._elided(node, t)
            if len(node.elements) > t.size:
                raise self.fail("E1021", f"too many initialisers for '{t}'", node.span)
            if len(node.elements) < t.size:
                raise self.fail("E1021", f"too few initialisers for '{t}'", node.span)
            elems = [self.initializer(e, t.element) for e in node.elements]
            return ir.InitList(t, elems, node.span)
        if isinstance(t, StructType):
            if len(node.elements) != len(t.fields):
                raise self.fail("E1021", f"'{t}' has {len(t.fields)} members", node.span)
            elems = [
                self.initializer(e, f.type) for e, f in zip(node.elements, t.fields, strict=True)
            ]
            return ir.InitList(t, elems, node.span)
        if isinstance(t, (VectorType, MatrixType, ScalarType)):
            flat = [self.check(e) for e in _flatten(node)]
            total = sum(component_count(e.type) for e in flat)
            if total > component_count(t):
                raise self.fail("E1021", f"too much data in initialization of '{t}'", node.span)
            if total < component_count(t):
                raise self.fail("E1021", f"too little data in initialization of '{t}'", node.span)
            if isinstance(t, ScalarType):
                return self.coerce(flat[0], t, node.span, "initialization")
            return self.construct(t, flat, node.span)
        raise self.fail("E1021", f"'{t}' cannot be brace-initialised", node.span)

    def _elided(self, node: ast.InitList, t: ArrayType) -> ir.Expr:
        """A flat list for an array of vectors, matrices or arrays: C's brace elision, as cgc
        reads it (warning C1058): scalars fill each element's components in order, a nested
        brace list or a value of the element's own shape fills one element."""
        self.diags.warning(
            "W1102",
            f"a flat initialiser fills the elements of '{t}' in order (cgc C1058)",
            node.span,
        )
        items = node.elements
        pos = 0

        def fill(want: Type) -> ir.Expr:
            nonlocal pos
            if pos >= len(items):
                raise self.fail("E1021", f"too few initialisers for '{t}'", node.span)
            item = items[pos]
            if isinstance(item, ast.InitList) or isinstance(want, (ScalarType, StructType)):
                pos += 1
                return self.initializer(item, want)
            if isinstance(want, ArrayType):
                return ir.InitList(want, [fill(want.element) for _ in range(want.size)], item.span)
            first = self.check(item)
            if component_count(first.type) != 1:
                pos += 1
                return self.coerce(first, want, item.span, "initialization")
            scalars = [first]
            pos += 1
            while len(scalars) < component_count(want):
                if pos >= len(items) or isinstance(items[pos], ast.InitList):
                    raise self.fail("E1021", f"too few initialisers for '{t}'", node.span)
                e = self.check(items[pos])
                if component_count(e.type) != 1:
                    raise self.fail(
                        "E1021", f"'{e.type}' among the scalars of a '{want}'", items[pos].span
                    )
                scalars.append(e)
                pos += 1
            return self.construct(want, scalars, item.span)

        elements = [fill(t.element) for _ in range(t.size)]
        if pos < len(items):
            raise self.fail("E1021", f"too many initialisers for '{t}'", items[pos].span)
        return ir.InitList(t, elements, node.span)

    def _zero_struct(self, t: StructType, span: Span) -> ir.Expr | None:
        """``(S)0``: cgc casts a literal zero to a struct of numbers (nested structs too, no
        arrays or samplers), every member zero; None where it does not."""
        elements: list[ir.Expr] = []
        for f in t.fields:
            ft = f.type
            if isinstance(ft, StructType):
                inner = self._zero_struct(ft, span)
                if inner is None:
                    return None
                elements.append(inner)
            elif isinstance(ft, (ScalarType, VectorType, MatrixType)):
                zero: ir.Expr = self.constant(scalar(numeric_kind(ft)), 0, span)
                if not isinstance(ft, ScalarType):
                    zero = self.construct(ft, [zero], span)
                elements.append(zero)
            else:
                return None
        return ir.InitList(t, elements, span)

    # ------------------------------------------------------------------ calls

    def x_SemanticArg(self, node: ast.SemanticArg) -> ir.Expr:
        raise self.fail(
            "E1100",
            f"a semantic (': {node.semantic.text}') on an argument is only allowed in emitVertex",
            node.semantic.span,
        )

    def x_CallExpr(self, node: ast.CallExpr) -> ir.Expr:
        if node.name in emission.EMIT_NAMES and emission.is_emit_call(self, node):
            # the statement checker takes them
            raise self.fail(
                "E1104",
                f"{node.name}() is a statement: call it on its own, not inside an expression",
                node.span,
            )
        c, name = self.c, node.name
        objects = c.objects
        if objects.owner:
            sibling = interfaces.sibling_call(self, node)
            if sibling is not None:
                return sibling
        check = self.check
        args = [check(a) for a in node.args]
        generic = objects.generic
        if name in generic:
            interfaces.instantiate(self, node, args)
        declared = c.functions.get(name)
        if declared:
            visible = c.visible
            user = [f for f in declared if visible(f)]
            if user:
                return self._call_user(node, user, args)
            raise self.fail(
                "E1023",
                f"'{name}' is called before its declaration",
                node.name_span,
                f"declared at {declared[0].span}",
            )
        if name in generic:
            interfaces.no_instance(self, node, args)
        overloads = c.intrinsic_overloads(name)
        if overloads:
            return self._call_intrinsic(node, overloads, args)
        if self.c.scope.lookup(node.name) is not None:
            raise self.fail("E1022", f"'{node.name}' is not a function", node.name_span)
        raise self.fail("E1023", f"call to undeclared function '{node.name}'", node.name_span)

    def _rank(
        self, params: Sequence[tuple[Type, bool]], args: Sequence[ir.Expr], single: bool
    ) -> int | None:
        """The cost of a call with these arguments; None if not viable.  Like cgc, a vector
        argument truncates to a shorter parameter only when the name has a single overload."""
        if len(params) != len(args):
            return None
        total = 0
        for (pt, is_out), a in zip(params, args, strict=True):
            at = a.type
            if at is pt:
                continue  # (cost 0; an out argument of the parameter's own type)
            _, _, equal, cost, truncates = _conversion(at, pt)
            if is_out:
                if not equal:
                    return None
                continue
            if cost is None or (not single and truncates):
                return None
            total += cost
        return total

    def _choose(
        self,
        node: ast.CallExpr,
        candidates: list[tuple[C, Params]],
        args: list[ir.Expr],
        truncates: bool = False,
    ) -> tuple[C, Params]:
        """The best candidate.  ``truncates``: a vector argument may truncate to a shorter
        parameter whatever the number of overloads (cgc does so for user functions, with
        warning C7011; for the standard library only where the name has one overload)."""
        ranked: list[tuple[int, C, Params]] = []
        for cand, params in candidates:
            cost = self._rank(params, args, truncates or len(candidates) == 1)
            if cost is not None:
                ranked.append((cost, cand, params))
        if not ranked:
            arg_types = ", ".join(str(a.type) for a in args)
            sigs = sorted(
                {f"{node.name}({', '.join(str(t) for t, _ in p)})" for _, p in candidates}
            )
            shown = sigs[:6] + (["..."] if len(sigs) > 6 else [])
            raise self.fail(
                "E1024",
                f"no overload of '{node.name}' takes ({arg_types})",
                _last_line(node.span),
                "candidates: " + "; ".join(shown),
            )
        ranked.sort(key=lambda r: r[0])
        if len(ranked) > 1 and ranked[0][0] == ranked[1][0] and ranked[0][2] != ranked[1][2]:
            arg_types = ", ".join(str(a.type) for a in args)
            raise self.fail(
                "E1025", f"ambiguous call to '{node.name}' with ({arg_types})", node.span
            )
        return ranked[0][1], ranked[0][2]

    def _convert_args(
        self, node: ast.CallExpr, params: Params, args: list[ir.Expr]
    ) -> list[ir.Expr]:
        out = []
        for (pt, is_out), a, src in zip(params, args, node.args, strict=True):
            if is_out:
                if not is_lvalue(a):
                    raise self.fail("E1026", "an out argument must be assignable", src.span)
                var = root_variable(a)
                if var is not None and var.const:
                    raise self.fail(
                        "E1011", f"'{var.name}' is const and cannot be assigned to", src.span
                    )
                out.append(a)
            elif a.type is pt:
                out.append(a)  # (what ``coerce`` gives)
            else:
                out.append(self.coerce(a, pt, src.span, "a call"))
        return out

    def _call_user(
        self, node: ast.CallExpr, overloads: list[ir.Function], args: list[ir.Expr]
    ) -> ir.Expr:
        candidates = [
            (fn, [(p.var.type, p.direction is not _IN) for p in fn.params])
            for fn in overloads
        ]
        fn, params = self._choose(node, candidates, args, truncates=True)
        self.c.note_call(fn, node.span)
        return ir.Call(fn.return_type, fn, self._convert_args(node, params, args), node.span)

    def _call_intrinsic(
        self, node: ast.CallExpr, overloads: Sequence[Overload], args: list[ir.Expr]
    ) -> ir.Expr:
        # the winner depends only on the overloads and the argument types (``_rank``): a
        # program calls few distinct signatures, so each is ranked once per process (ranking
        # every overload was a sixth of a compile); a call with no winner is never cached,
        # it takes the full path for its diagnostic
        # keyed by the types' identity (a type's hash is a Python call, its kind's another);
        # the entry holds the types, compared with ``==``, which is an identity test for the
        # shared ones and a value test for another object that took a freed id
        types = tuple([a.type for a in args])
        key = (node.name, id(overloads), *map(id, types))
        hit = _INTRINSIC_CHOICE.get(key)
        if hit is None or hit[0] is not overloads or hit[1] != types:
            candidates = [
                (ov, [(t, i in ov.out_params) for i, t in enumerate(ov.params)])
                for ov in overloads
            ]
            hit = (overloads, types, *self._choose(node, candidates, args))
            if len(_INTRINSIC_CHOICE) >= _CHOICE_CACHE_SIZE:
                _INTRINSIC_CHOICE.clear()
            _INTRINSIC_CHOICE[key] = hit
        _, _, ov, params = hit
        self.c.note_intrinsic(ov, node.span)
        call = ir.IntrinsicCall(ov.result, ov, self._convert_args(node, params, args), node.span)
        if ov.name == "pow":
            from cgpy.sema.pow_lowering import lower_pow

            return lower_pow(call, _pure(call.args[0]))
        return call


#: (name, id of its overloads, the id of each argument's type) -> those overloads and types
#: (the ids are trusted only while they are the same overloads and equal types), the chosen
#: overload and its parameters
_INTRINSIC_CHOICE: dict[
    tuple[object, ...],
    tuple[Sequence[Overload], tuple[Type, ...], Overload, list[tuple[Type, bool]]],
] = {}
_CHOICE_CACHE_SIZE = 4096


def _conversion(t: Type, dst: Type) -> tuple[Type, Type, bool, int | None, bool]:
    """The two types, whether they are equal, the cost of converting ``t`` to ``dst``
    implicitly (None: not allowed) and whether that truncates; remembered in ``_CONVERSIONS``."""
    known = _CONVERSIONS.get((id(t), id(dst)))
    if known is None or known[0] is not t or known[1] is not dst:
        equal = t == dst
        cost = 0 if equal else conv.implicit_cost(t, dst)
        known = (t, dst, equal, cost, not equal and conv.is_truncation(t, dst))
        if len(_CONVERSIONS) >= _CONVERSIONS_MAX:
            _CONVERSIONS.clear()
        _CONVERSIONS[(id(t), id(dst))] = known
    return known


def _swizzle(name: str) -> tuple[int, ...] | None:
    """The component indices a member name spells as a swizzle (``.xgb``: cgc accepts mixing
    the two sets), or None; remembered per name in ``_SWIZZLES``."""
    comps = None
    if 1 <= len(name) <= 4 and all(ch in _SWIZZLE_INDEX for ch in name):
        comps = tuple(_SWIZZLE_INDEX[ch] for ch in name)
    if len(_SWIZZLES) >= _SWIZZLES_MAX:
        _SWIZZLES.clear()
    _SWIZZLES[name] = comps
    return comps


def _fit_last(t: Type, args: list[ir.Expr]) -> list[ir.Expr]:
    """cgc lets a constructor's last vector argument run past the end (``float4(v3, v4)`` is
    ``float4(v3, v4.x)``, no warning); an argument that starts past the end is still C1068."""
    if len(args) < 2 or not isinstance(t, (VectorType, MatrixType)):
        return args
    last = args[-1]
    if not isinstance(last.type, VectorType) or not all(is_numeric(a.type) for a in args):
        return args  # (the cheaper test first: most last arguments are scalars)
    want = component_count(t)
    before = sum(component_count(a.type) for a in args[:-1])
    if not before < want < before + last.type.size:
        return args
    keep = want - before
    kind = last.type.kind
    typ: Type = scalar(kind) if keep == 1 else vec(kind, keep)
    return [*args[:-1], ir.Swizzle(typ, last, tuple(range(keep)), last.span)]


def _pure(e: ir.Expr) -> bool:
    """Whether dropping ``e`` changes nothing: no assignment, no call that could write."""
    from cgpy.ir.walk import walk
    from cgpy.stdlib.table import overloads

    for n in walk(e):
        if isinstance(n, (ir.Assign, ir.IncDec, ir.Call)):
            return False
        if isinstance(n, ir.IntrinsicCall):
            try:
                if any(ov.out_params for ov in overloads(n.name)):
                    return False
            except NotImplementedError:
                return False
    return True


def _last_line(span: Span) -> Span:
    """cgc reports a call spanning several lines at its last line; so do we (at its ')')."""
    if span.end_line is None or span.end_line == span.line or span.end_col is None:
        return span
    return Span(span.file, span.end_line, max(1, span.end_col - 1))


def _flatten(node: ast.InitList) -> list[ast.Expr]:
    out: list[ast.Expr] = []
    for e in node.elements:
        out.extend(_flatten(e) if isinstance(e, ast.InitList) else [e])
    return out
