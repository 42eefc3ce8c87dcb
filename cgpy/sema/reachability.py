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

from cgpy.core.diagnostics import Diagnostic, DiagnosticBag, Severity
from cgpy.core.source import Span
from cgpy.frontend import ast
from cgpy.ir import nodes as ir
from cgpy.ir.types import BOOL
from cgpy.sema.checker import Checker
from cgpy.sema.expressions import ExpressionChecker, Poison

#: the warning that carries a strict error from a body cgc does not fully check
UNCHECKED = "W1100"

#: strict errors that are, in cgc's terms, an unresolved name: undeclared or declared later
_UNRESOLVED = {"E1001", "E1023"}


class Unknown(Poison):
    """A value cgc leaves untyped in an unreached body; it silences the statement it is in."""


class CgcLenientExpressions(ExpressionChecker):
    """Expression checking of an unreached body: unresolved names and standard-library calls
    are ``Unknown`` (no diagnostic); every other error is reported as usual."""

    def fail(self, code: str, message: str, span: Span | None, *notes: str) -> Poison:
        if code in _UNRESOLVED:
            return Unknown()
        return super().fail(code, message, span, *notes)

    def _call_intrinsic(self, node: ast.CallExpr, overloads, args):  # type: ignore[no-untyped-def]
        raise Unknown()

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

    def x_CallExpr(self, node: ast.CallExpr) -> ir.Expr:
        try:
            return super().x_CallExpr(node)
        except Unknown:
            for a in node.args:  # every argument is checked, before and after the unknown one
                self._rest(a)
            raise

    def _rest(self, node: ast.Expr) -> None:
        try:
            self.check(node)
        except Unknown:
            pass


def reached(checker: Checker, entry: str) -> set[ir.Function]:
    """The functions cgc checks fully: the entry's overloads, functions that global
    initialisers call, and everything they call in turn."""
    todo = [f for f in checker.functions.get(entry, []) if f in checker.bodies]
    todo += [fn for fn, _ in checker.calls.get(None, [])]  # type: ignore[call-overload]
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
    saved = [
        (table, _copy(table.get(fn)))  # type: ignore[attr-defined]
        for table in (checker.calls, checker.uses, checker.intrinsic_uses, checker.discards)
    ]
    diags, exprs, position = checker.diags, checker.exprs, checker.position
    checker.diags = DiagnosticBag(werror=False)
    checker.exprs = CgcLenientExpressions(checker)
    checker.position = checker.body_positions[fn]
    try:
        checker.check_body(fn, checker.bodies[fn])
        return [d for d in checker.diags.items if d.is_error]
    finally:
        checker.diags, checker.exprs, checker.position = diags, exprs, position
        fn.body, checker.structs, checker.types = body, structs, types
        for table, before in saved:
            if before is None:
                table.pop(fn, None)  # type: ignore[attr-defined]
            else:
                table[fn] = before  # type: ignore[index]


def _copy(value: list | set | None) -> list | set | None:  # type: ignore[type-arg]
    return None if value is None else type(value)(value)


def _as_warning(d: Diagnostic, fn: ir.Function, entry: str, werror: bool) -> Diagnostic:
    note = (
        f"{d.code} under a strict check; '{fn.name}' is not called from '{entry}', and cgc "
        "leaves undeclared names and standard-library calls unresolved there"
    )
    severity = Severity.ERROR if werror else Severity.WARNING
    return Diagnostic(severity, UNCHECKED, d.message, d.span, (*d.notes, note))
