"""Generated GLSL helper functions: one definition per name, emitted before user functions.

Some Cg operations have no single GLSL expression that evaluates each operand once (a smear
into a matrix, an integer matrix sum, ``&&`` on bool vectors, a matrix swizzle of a call's
result).  The backend turns those into small functions built here; the intrinsics table's
helpers (``Intrinsic.glsl_helpers``) join the same registry.
"""

from __future__ import annotations

import re
from collections.abc import Callable

from cgpy.backends.glsl.names import Namer, is_internal_safe
from cgpy.backends.glsl.types import GlslTypes, is_glsl_scalar
from cgpy.ir.types import MatrixType, ScalarType, Type, VectorType

_FUNCTION_NAME = re.compile(
    r"^(?!return\b|else\b)[A-Za-z_][\w\[\]]*\s+([A-Za-z_]\w*)\s*\(", re.MULTILINE
)

SWIZZLE = "xyzw"


class GlslBackendError(Exception):
    """An IR the GLSL backend cannot handle: a bug in the checker or in this backend."""


def defined_functions(text: str) -> list[str]:
    """Names of the functions a GLSL snippet defines (for reserving intrinsic helper names)."""
    return [m.group(1) for m in _FUNCTION_NAME.finditer(text)]


class Helpers:
    """The helper functions a program needs, in dependency order (dependencies first)."""

    def __init__(self, namer: Namer) -> None:
        self.namer = namer
        self._texts: dict[str, str] = {}

    def has(self, key: str) -> bool:
        return key in self._texts

    def add(self, name: str, text: str) -> str:
        """Register a backend helper named ``name`` (a ``cg_`` name clear of user names)."""
        if name not in self._texts:
            if not is_internal_safe(name, self.namer.reserved):
                raise GlslBackendError(f"helper name {name!r} could collide with user names")
            if self.namer.is_taken(name):
                raise GlslBackendError(f"helper name {name!r} is already a user name")
            self.namer.reserve(name)
            self._texts[name] = text
        return name

    def add_keyed(self, key: str, text: str) -> None:
        """Register an intrinsic's helper under the table's key (its names reserved up front)."""
        if ("intrinsic:" + key) not in self._texts:
            self._texts["intrinsic:" + key] = text

    def render(self) -> str:
        return "\n".join(t.rstrip() + "\n" for t in self._texts.values())


def components(types: GlslTypes, a: str, t: Type) -> list[str]:
    """GLSL expressions for every component of ``a`` (of Cg type ``t``), row by row."""
    if is_glsl_scalar(t):
        return [a]
    if isinstance(t, VectorType):
        return [f"{a}.{SWIZZLE[i]}" for i in range(t.size)]
    if isinstance(t, MatrixType):
        if t.cols == 1:
            return [f"{a}[{r}]" for r in range(t.rows)]
        return [f"{a}[{r}][{c}]" for r in range(t.rows) for c in range(t.cols)]
    raise GlslBackendError(f"type {t} has no components")


def build(types: GlslTypes, t: Type, comps: list[str]) -> str:
    """A value of Cg type ``t`` from component expressions (converted by the constructors)."""
    if isinstance(t, ScalarType) or (isinstance(t, VectorType) and t.size == 1):
        return f"{types.name(t)}({comps[0]})"
    if isinstance(t, VectorType):
        return f"{types.name(t)}({', '.join(comps[: t.size])})"
    if isinstance(t, MatrixType):
        row = types.row_type(t)
        rows = [build(types, row, comps[r * t.cols : (r + 1) * t.cols]) for r in range(t.rows)]
        return types.from_rows(t, rows)
    raise GlslBackendError(f"cannot build a {t} from components")


def function(types: GlslTypes, result: Type, name: str, params: list[str], body: list[str]) -> str:
    ret = types.name(result)
    inner = "\n".join("    " + line for line in body)
    return f"{ret} {name}({', '.join(params)})\n{{\n{inner}\n}}"


def rowwise(
    types: GlslTypes,
    helpers: Helpers,
    name: str,
    result: MatrixType,
    operands: list[Type],
    row_fn: Callable[[list[str]], str],
) -> str:
    """A helper applying ``row_fn`` to the Cg rows of matrix operands (scalars pass as is)."""
    if not helpers.has(name):
        params = [types.decl(t, f"a{k}") for k, t in enumerate(operands)]
        rows = []
        for i in range(result.rows):
            args = [
                f"a{k}[{i}]" if isinstance(t, MatrixType) else f"a{k}"
                for k, t in enumerate(operands)
            ]
            rows.append(row_fn(args))
        body = [f"return {types.from_rows(result, rows)};"]
        helpers.add(name, function(types, result, name, params, body))
    return name


def simple_function(
    types: GlslTypes,
    helpers: Helpers,
    name: str,
    result: Type,
    operands: list[Type],
    expr_fn: Callable[[list[str]], str],
) -> str:
    """A helper ``result name(a0, a1, ...) { return expr_fn(a0, a1, ...); }``."""
    if not helpers.has(name):
        params = [types.decl(t, f"a{k}") for k, t in enumerate(operands)]
        body = [f"return {expr_fn([f'a{k}' for k in range(len(operands))])};"]
        helpers.add(name, function(types, result, name, params, body))
    return name
