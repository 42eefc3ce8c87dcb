"""What cgc checks in functions the entry never calls, and cgpy's stricter check as warnings.

cgc type-checks every function body, but in a body that neither the entry nor a global
initialiser reaches (directly or through other functions) it leaves two things unresolved:

- names it cannot find (variables, functions, also ones declared further down the file), and
- calls to the standard library (``sin``, ``tex2D``, ...): no overload is chosen.

Both give a value of no particular type that any use accepts.  Everything else is checked as in
a reachable body: the arguments of those calls, swizzles, members, operators and assignments on
known types, calls to user functions, initialisers, lvalues, ``break`` outside a loop, missing
returns.  (Found by asking cgc 3.1 about small programs; see tests/test_cgc_verdict.py.)

``relax_uncalled`` runs after ``Checker.check_unit`` has checked every body strictly: it
re-checks each unreached body the way cgc does.  What the second check still reports stays an
error; what only the strict check found becomes warning W1100, with the strict message and
code, so the stricter check stays visible.
"""

from __future__ import annotations

from cgpy.core.diagnostics import Diagnostic, DiagnosticBag
from cgpy.frontend import ast
from cgpy.ir import nodes as ir
from cgpy.ir.types import BOOL, ArrayType
from cgpy.sema import emission
from cgpy.sema.checker import Checker
from cgpy.sema.expressions import ExpressionChecker
from cgpy.sema.interfaces import InterfaceType
from cgpy.sema.values import Poison

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import TypeVar


class Unknown(Poison):
    """A value cgc leaves untyped in an unreached body; it silences the statement it is in."""


class CgcLenientExpressions(ExpressionChecker):
    """Expression checking of an unreached body: unresolved names and standard-library calls
    are ``Unknown`` (no diagnostic); every other error is reported as usual."""

    def x_Name(self, node: ast.Name) -> ir.Expr:
        var = self.c.scope.lookup(node.name)
        known = node.name in self.c.functions or bool(self.c.intrinsic_overloads(node.name))
        if var is None and not known:
            raise Unknown()  # undeclared (a function's name as a value is an error there too)
        if var is not None and not self.c.visible(var):
            raise Unknown()  # declared further down
        return super().x_Name(node)

    def x_CallExpr(self, node: ast.CallExpr) -> ir.Expr:
        if emission.is_emit_call(self, node):
            return super().x_CallExpr(node)  # inside an expression: E1104 there too
        declared = self.c.functions.get(node.name, [])
        if self._other_attrib_array(node, declared):
            # cgc instantiates a function taking an AttribArray for each caller's size; here
            # the callee has the entry's, and this caller (a program of another primitive or
            # patch, which the entry never calls) another
            for a in node.args:
                self._rest(a)
            raise Unknown()
        if any(self.c.visible(f) for f in declared):
            try:  # a user function: resolved as in a reached body
                return super().x_CallExpr(node)
            except Unknown:
                for a in node.args:  # every argument is checked, also after the unknown one
                    self._rest(a)
                raise
        library = bool(self.c.intrinsic_overloads(node.name))
        if not declared and not library and self.c.scope.lookup(node.name) is not None:
            return super().x_CallExpr(node)  # a variable called: an error there too
        # a library call, or a function cgc cannot find: the arguments are checked, not the call
        for a in node.args:
            self._rest(a)
        raise Unknown()

    def x_MethodCall(self, node: ast.MethodCall) -> ir.Expr:
        # a member function of an interface value that nothing binds: cgc finds that (C1306)
        # only where it inlines the call into an entry
        if isinstance(self.check(node.base).type, InterfaceType):
            for a in node.args:
                self._rest(a)
            raise Unknown()
        return super().x_MethodCall(node)

    def condition(self, node: ast.Expr) -> ir.Expr:
        try:
            return super().condition(node)
        except Unknown:  # the statement's other parts are still checked
            return ir.Constant(BOOL, True, node.span)

    def x_BinaryOp(self, node: ast.BinaryOp) -> ir.Expr:
        try:
            return super().x_BinaryOp(node)
        except Unknown:
            self._rest(node.right)  # cgc still checks the other operand
            raise

    def x_Assignment(self, node: ast.Assignment) -> ir.Expr:
        try:
            return super().x_Assignment(node)
        except Unknown:
            self._rest(node.value)
            raise

    def x_IndexExpr(self, node: ast.IndexExpr) -> ir.Expr:
        if isinstance(node.base, ast.Name):
            var = self.c.scope.lookup(node.base.name)
            if var is not None and var in self.c.attrib_arrays:
                # an AttribArray parameter takes its size from the call (cgc instantiates the
                # function per caller); a function no one calls has none to check against
                self._rest(node.index)
                raise Unknown()
        return super().x_IndexExpr(node)

    def _other_attrib_array(self, node: ast.CallExpr, declared: list[ir.Function]) -> bool:
        """Whether an argument is an array passed where a candidate takes an AttribArray of
        another size."""
        for fn in declared:
            for param, arg in zip(fn.params, node.args, strict=False):
                if param.var not in self.c.attrib_arrays or not isinstance(arg, ast.Name):
                    continue
                var = self.c.scope.lookup(arg.name)
                t, want = getattr(var, "type", None), param.var.type
                if isinstance(t, ArrayType) and isinstance(want, ArrayType) and t != want:
                    return t.element == want.element
        return False

    def _rest(self, node: ast.Expr) -> None:
        try:
            self.check(node)
        except Unknown:
            pass


def reached(checker: Checker, entry: str) -> set[ir.Function]:
    """The functions cgc checks fully: the entry's overloads, functions that global
    initialisers call, and everything they call in turn."""
    todo = [f for f in checker.functions.get(entry, []) if f in checker.bodies]
    todo += [fn for fn, _ in checker.calls.get(None, [])]
    seen: set[ir.Function] = set()
    while todo:
        fn = todo.pop()
        if fn in seen:
            continue
        seen.add(fn)
        todo.extend(callee for callee, _ in checker.calls.get(fn, []))
    return seen


def relax_uncalled(checker: Checker, entry: str) -> None:
    """Re-check the bodies the entry does not reach as cgc checks them (see the module doc)."""
    if not any(f in checker.bodies for f in checker.functions.get(entry, [])):
        return  # no such entry: build_program reports it, and every body stays strict
    keep = reached(checker, entry)
    bag = checker.diags
    replaced: list[tuple[int, int, list[Diagnostic]]] = []
    for fn, (first, last) in checker.body_diagnostics.items():
        if fn in keep or not any(d.is_error for d in bag.items[first:last]):
            continue
        strict = bag.items[first:last]
        lenient = _lenient_errors(checker, fn)
        found = {(d.code, d.span) for d in lenient}
        out = [d for d in strict if not d.is_error]
        for d in strict:
            if d.is_error and (d.code, d.span) not in found:
                out.append(_as_warning(d, fn, entry, bag.werror))
        out += lenient
        replaced.append((first, last, out))
    for first, last, out in reversed(replaced):
        bag.items[first:last] = out


def _lenient_errors(checker: Checker, fn: ir.Function) -> list[Diagnostic]:
    """The errors of ``fn``'s body checked as cgc checks an unreached body; the checker's state
    (the body, the structs it declares, what it calls) is left as the strict check made it."""
    body, structs, types = fn.body, list(checker.structs), dict(checker.types)
    calls = _copied(checker.calls.get(fn))
    intrinsics = _copied(checker.intrinsic_uses.get(fn))
    discards = _copied(checker.discards.get(fn))
    diags, exprs, position = checker.diags, checker.exprs, checker.position
    checker.diags = DiagnosticBag(werror=False)
    checker.exprs = CgcLenientExpressions(checker)
    checker.position = checker.body_positions[fn]
    try:
        checker.check_body(fn, checker.bodies[fn])
        errors: dict[tuple[str, object, str], Diagnostic] = {}
        for d in checker.diags.items:  # an operand checked again may repeat its errors
            if d.is_error:
                errors.setdefault((d.code, d.span, d.message), d)
        return list(errors.values())
    finally:
        checker.diags, checker.exprs, checker.position = diags, exprs, position
        fn.body, checker.structs, checker.types = body, structs, types
        _restore(checker.calls, fn, calls)
        _restore(checker.intrinsic_uses, fn, intrinsics)
        _restore(checker.discards, fn, discards)


if TYPE_CHECKING:  # types for the checker alone (no typing at run time)
    _T = TypeVar("_T")
    _K = TypeVar("_K")
    _V = TypeVar("_V")


def _copied(items: list[_T] | None) -> list[_T] | None:
    return None if items is None else list(items)


def _restore(table: dict[_K, _V], key: _K, value: _V | None) -> None:
    if value is None:
        table.pop(key, None)
    else:
        table[key] = value


def _as_warning(d: Diagnostic, fn: ir.Function, entry: str, werror: bool) -> Diagnostic:
    note = (
        f"{d.code} under a strict check; '{fn.name}' is not called from '{entry}', and cgc "
        "leaves undeclared names and standard-library calls unresolved there"
    )
    one = DiagnosticBag(werror=werror)
    one.warning("W1100", d.message, d.span, *d.notes, note)
    return one.items[0]


def errors_without_entry(checker: Checker) -> list[Diagnostic]:
    """The errors cgc reports on the file as a whole, with no entry (cgCreateEffect compiles
    an effect so): every body checked as an unreached one, and the errors outside bodies."""
    bag = checker.diags
    inside: set[int] = set()
    out: list[Diagnostic] = []
    for fn, (first, last) in checker.body_diagnostics.items():
        inside.update(range(first, last))
        if any(d.is_error for d in bag.items[first:last]):
            out += _lenient_errors(checker, fn)
    out += [d for i, d in enumerate(bag.items) if i not in inside and d.is_error]
    return out
