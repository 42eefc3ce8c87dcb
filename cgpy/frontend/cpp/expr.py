"""``#if``/``#elif`` arithmetic: C's integer constant expressions, as cgc evaluates them.

The line has had ``defined`` replaced and its macros expanded; a name left over is 0.  What
cgc rejects is an ``ExprError`` (C0105 "Syntax error in #if" there): a float, a character or
string literal, ``?:``, a function-like call of a name that is no macro, an operator missing an
operand, and (cgc crashes on it) a division by zero that is evaluated.
"""

from __future__ import annotations

import re

from cgpy.frontend.cpp.lex import ID, NL, NUM, PUNCT, WS, Token

_INT = re.compile(r"(0[xX][0-9a-fA-F]+|0[0-7]*|[1-9][0-9]*)([uU][lL]{0,2}|[lL]{1,2}[uU]?)?\Z")

#: binary operators by precedence, the loosest first
_BINARY: dict[str, int] = {
    "||": 1, "&&": 2, "|": 3, "^": 4, "&": 5, "==": 6, "!=": 6,
    "<": 7, ">": 7, "<=": 7, ">=": 7, "<<": 8, ">>": 8, "+": 9, "-": 9, "*": 10, "/": 10, "%": 10,
}  # fmt: skip


class ExprError(Exception):
    """The line is not an expression cgc can evaluate (the message says why)."""


def evaluate(toks: list[Token]) -> int:
    """The value of an ``#if`` line's (expanded) tokens."""
    items: list[Token] = []
    for t in toks:
        if t[0] == WS or t[0] == NL:
            continue
        if items and t[0] in (ID, NUM) and items[-1][0] == NUM and t[2] >= 0:
            last = items[-1]
            if last[2] >= 0 and last[2] + len(last[1]) == t[2]:
                # cgc reads C's literals here: 0x10, 1u (its text lexes them as 0 x10, 1 u)
                items[-1] = (NUM, last[1] + t[1], last[2], last[3])
                continue
        items.append(t)
    if not items:
        raise ExprError("#if needs an expression")
    parser = _Parser(items)
    value = parser.conditional(True)
    if parser.i != len(items):
        raise ExprError(f"unexpected '{items[parser.i][1]}' in #if")
    return value


def _wrap(v: int) -> int:
    """C's intmax_t (64 bits, two's complement)."""
    v &= (1 << 64) - 1
    return v - (1 << 64) if v >> 63 else v


class _Parser:
    def __init__(self, items: list[Token]):
        self.items = items
        self.i = 0

    def _peek(self) -> str | None:
        if self.i < len(self.items):
            t = self.items[self.i]
            return t[1] if t[0] == PUNCT else None
        return None

    def conditional(self, live: bool) -> int:
        value = self.binary(1, live)
        if self._peek() == "?":  # C has it; cgc's #if does not (C0105)
            raise ExprError("'?:' is not allowed in #if")
        return value

    def binary(self, level: int, live: bool) -> int:
        left = self.unary(live)
        while True:
            op = self._peek()
            prec = _BINARY.get(op) if op is not None else None
            if prec is None or prec < level:
                return left
            self.i += 1
            if op == "&&":
                right = self.binary(prec + 1, live and left != 0)
                left = int(bool(left) and bool(right))
            elif op == "||":
                right = self.binary(prec + 1, live and left == 0)
                left = int(bool(left) or bool(right))
            else:
                right = self.binary(prec + 1, live)
                left = _apply(op, left, right, live)  # type: ignore[arg-type]

    def unary(self, live: bool) -> int:
        if self.i >= len(self.items):
            raise ExprError("an operand is missing in #if")
        t = self.items[self.i]
        self.i += 1
        kind, value = t[0], t[1]
        if kind == PUNCT:
            if value == "(":
                v = self.conditional(live)
                if self._peek() != ")":
                    raise ExprError("')' is missing in #if")
                self.i += 1
                return v
            if value == "-":
                return _wrap(-self.unary(live))
            if value == "+":
                return self.unary(live)
            if value == "~":
                return _wrap(~self.unary(live))
            if value == "!":
                return int(not self.unary(live))
            raise ExprError(f"unexpected '{value}' in #if")
        if kind == NUM:
            m = _INT.match(value)
            if m is None:
                raise ExprError(f"'{value}' is not an integer (#if takes integers only)")
            digits = m.group(1)
            radix = 16 if digits[:2] in ("0x", "0X") else 8 if digits[0] == "0" else 10
            return _wrap(int(digits, radix))
        if kind == ID:
            if self._peek() == "(":
                raise ExprError(f"'{value}' is not a function-like macro (in #if)")
            return 0
        raise ExprError(f"unexpected {value} in #if")


def _apply(op: str, a: int, b: int, live: bool) -> int:
    if op in ("/", "%"):
        if b == 0:
            if live:
                raise ExprError("division by zero in #if")
            return 0
        q = abs(a) // abs(b)
        q = q if (a < 0) == (b < 0) else -q
        return _wrap(q) if op == "/" else _wrap(a - q * b)
    if op == "+":
        return _wrap(a + b)
    if op == "-":
        return _wrap(a - b)
    if op == "*":
        return _wrap(a * b)
    if op == "<<":
        return _wrap(a << b) if 0 <= b < 64 else 0
    if op == ">>":
        return a >> b if 0 <= b < 64 else (-1 if a < 0 else 0)
    if op == "&":
        return a & b
    if op == "|":
        return a | b
    if op == "^":
        return a ^ b
    return int(
        {"==": a == b, "!=": a != b, "<": a < b, ">": a > b, "<=": a <= b, ">=": a >= b}[op]
    )
