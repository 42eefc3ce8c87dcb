"""Lexical scopes: names of variables, and the unique names the backends emit for them."""

from __future__ import annotations

from cgpy.ir.nodes import Variable


class Scope:
    def __init__(self, parent: Scope | None = None):
        self.parent = parent
        self.names: dict[str, Variable] = {}

    def lookup(self, name: str) -> Variable | None:
        scope: Scope | None = self
        while scope is not None:
            if name in scope.names:
                return scope.names[name]
            scope = scope.parent
        return None

    def declare(self, var: Variable) -> Variable | None:
        """Declare ``var``; returns the variable it clashes with in this same scope, if any."""
        clash = self.names.get(var.name)
        self.names[var.name] = var
        return clash


class UniqueNames:
    """Hands out names unique within a function (or the program for globals)."""

    def __init__(self, taken: set[str] | None = None):
        self.taken = set(taken or ())

    def claim(self, name: str) -> str:
        candidate, n = name, 0
        while candidate in self.taken:
            n += 1
            candidate = f"{name}_{n}"
        self.taken.add(candidate)
        return candidate
