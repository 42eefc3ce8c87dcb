"""The values of a CgFX compile statement's arguments and of non-constant states, on the host.

``compile glslf main(Ambient, float4(DiffuseMaterial * LightColor, 1))`` hands each entry
uniform an expression over the effect's parameters; the Cg runtime evaluates it whenever a
parameter changes.  ``evaluate(text, values)`` does the same for the expressions effects write
there: numbers (with Cg's ``f``/``h`` suffixes), ``true``/``false``, parameter names,
vector constructors (``float4(v3, 1)``, any of ``float``/``half``/``fixed``/``int``/``bool``),
swizzles, unary minus, ``+ - * /`` componentwise (a scalar spreads over a vector) and
parentheses.  Values are flat float64 arrays, row by row.  Anything else raises
``ValueError`` saying what, for the caller to locate (E3722).
"""

from __future__ import annotations

import ast
import re
from collections.abc import Mapping

import numpy as np

_SUFFIX = re.compile(r"(?<![\w.])((?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?)[fFhHxX]\b")
_CONSTRUCTOR = re.compile(r"^(float|half|fixed|int|bool)([1-4])?(?:x([1-4]))?$")
_SWIZZLE = {c: i for i, c in enumerate("xyzw")} | {c: i for i, c in enumerate("rgba")}
_BOOLS = {"true": 1.0, "false": 0.0}


def evaluate(text: str, values: Mapping[str, np.ndarray]) -> np.ndarray:
    """The value of the Cg expression ``text``, reading effect parameters from ``values``."""
    source = _SUFFIX.sub(r"\1", text.strip())
    try:
        tree = ast.parse(source, mode="eval")
    except SyntaxError:
        raise ValueError(f"'{text}' is not an expression cgpy evaluates on the host") from None
    return _eval(tree.body, values, text)


def _eval(node: ast.AST, values: Mapping[str, np.ndarray], text: str) -> np.ndarray:
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
        return np.array([float(node.value)])
    if isinstance(node, ast.Name):
        if node.id in _BOOLS:
            return np.array([_BOOLS[node.id]])
        if node.id not in values:
            raise ValueError(f"'{node.id}' has no value (no effect parameter of that name)")
        return np.asarray(values[node.id], dtype=np.float64).ravel()
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        v = _eval(node.operand, values, text)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Add, ast.Sub, ast.Mult, ast.Div)):
        a, b = _eval(node.left, values, text), _eval(node.right, values, text)
        if a.size != b.size and 1 not in (a.size, b.size):
            raise ValueError(f"'{text}': {a.size} and {b.size} components do not combine")
        with np.errstate(divide="ignore", invalid="ignore"):
            if isinstance(node.op, ast.Add):
                return a + b
            if isinstance(node.op, ast.Sub):
                return a - b
            if isinstance(node.op, ast.Mult):
                return a * b
            return a / b
    if isinstance(node, ast.Attribute):
        v = _eval(node.value, values, text)
        picks = [_SWIZZLE.get(c) for c in node.attr]
        if not picks or len(picks) > 4 or any(p is None or p >= v.size for p in picks):
            raise ValueError(f"'{text}': .{node.attr} is no swizzle of a {v.size}-vector")
        return v[[p for p in picks if p is not None]]
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
        m = _CONSTRUCTOR.match(node.func.id)
        if m and not node.keywords:
            parts = [_eval(a, values, text) for a in node.args]
            flat = np.concatenate(parts) if parts else np.zeros(0)
            rows, cols = int(m.group(2) or 1), int(m.group(3) or 1)
            want = rows * cols
            if flat.size == 1 and want > 1:
                flat = np.repeat(flat, want)
            if flat.size != want:
                raise ValueError(
                    f"'{text}': {node.func.id} takes {want} components, got {flat.size}"
                )
            if m.group(1) == "int":
                flat = np.trunc(flat)
            elif m.group(1) == "bool":
                flat = (flat != 0).astype(np.float64)
            return flat
    shown = ast.unparse(node)
    raise ValueError(f"'{shown}' is not an expression cgpy evaluates on the host (in '{text}')")
