"""The values of a CgFX compile statement's arguments and of non-constant states, on the host.

``compile glslf main(Ambient, float4(DiffuseMaterial * LightColor, 1))`` hands each entry
uniform an expression over the effect's parameters; the Cg runtime evaluates it whenever a
parameter changes.  ``evaluate(text, values)`` does the same for the expressions effects write
there: numbers (with Cg's ``f``/``h`` suffixes), ``true``/``false``, parameter names,
vector constructors (``float4(v3, 1)``, any of ``float``/``half``/``fixed``/``int``/``bool``),
swizzles, unary minus, ``+ - * /`` componentwise (a scalar spreads over a vector) and
parentheses.  Values are flat float64 arrays, row by row.  Anything else raises
``ValueError`` saying what, for the caller to locate (E3722).

``evaluate_in_effect(path, text, type_name, values)`` covers the rest, calls of the effect's
own functions included (``compile latest boxfilter(sampleCount(), ...)``): the expression
becomes the body of a small fragment program appended to the effect's source, compiled by
cgpy and run once by the NumPy backend in float32 (as the Cg runtime evaluates such
"dependent uniforms" on the CPU in float), the effect's parameters as its uniforms.
"""

from __future__ import annotations

import ast
import re
from collections.abc import Mapping
from functools import lru_cache
from pathlib import Path
from typing import Any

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


_ENTRY = "cgpy_host_eval"
_TYPE = re.compile(r"^(float|half|fixed|int|bool)([1-4])?(?:x([1-4]))?$")


@lru_cache(maxsize=256)
def _host_program(path: str, text: str, type_name: str, mtime: float) -> Any:
    import cgpy
    from cgpy.backends.numpy.backend import load

    m = _TYPE.match(type_name)
    if m is None:
        raise ValueError(f"a {type_name} argument is not evaluated on the host")
    rows, cols = int(m.group(2) or 1), int(m.group(3) or 0)
    if cols:  # a matrix: one output row each
        outs = ", ".join(f"out float4 r{i} : COLOR{i}" for i in range(rows))
        body = f"{type_name} v = {text};\n" + "".join(
            f"    r{i} = float4(v[{i}]{', 0' * (4 - cols)});\n" for i in range(rows)
        )
        wrapper = f"void {_ENTRY}({outs})\n{{\n    {body}}}\n"
    else:
        pad = ", 0" * (4 - rows)
        value = f"({type_name})({text})"
        wrapper = f"float4 {_ENTRY}() : COLOR0\n{{\n    return float4({value}{pad});\n}}\n"
    source = Path(path).read_text(encoding="utf-8", errors="replace") + "\n" + wrapper
    compiled = cgpy.compile(source, entry=_ENTRY, stage="fragment", name=path)
    return compiled, load(compiled.ir, "float32"), rows, cols


def evaluate_in_effect(
    path: str, text: str, type_name: str, values: Mapping[str, np.ndarray]
) -> np.ndarray:
    """``text`` (of Cg type ``type_name``) evaluated in the effect at ``path`` by the NumPy
    backend, reading the effect's parameters from ``values``.  Raises ``CgError`` where cgpy
    cannot compile it, ``ValueError`` for a type it does not evaluate."""
    mtime = Path(path).stat().st_mtime
    compiled, program, rows, cols = _host_program(path, text, type_name, mtime)
    uniforms = {
        v.cg_name: np.asarray(values[v.cg_name], dtype=np.float32)
        for v in compiled.parameters
        if v.cg_name in values
    }
    missing = [v.cg_name for v in program_uniforms(compiled) if v.cg_name not in values]
    if missing:
        raise ValueError(f"'{text}' reads '{missing[0]}', which has no value")
    out = program.run_fragment({}, uniforms, helper=np.zeros(4, dtype=bool), count=4)
    if not cols:  # a scalar or a vector: the first output's first components
        return np.asarray(out["COLOR0"], dtype=np.float64)[0, :rows]
    parts = [np.asarray(out[f"COLOR{i}"], dtype=np.float64)[0, :cols] for i in range(rows)]
    return np.concatenate(parts)


def program_uniforms(compiled: Any) -> list[Any]:
    from cgpy.ir.nodes import Direction, Variability

    return [
        v
        for v in compiled.parameters
        if v.variability is Variability.UNIFORM and v.direction is Direction.IN
    ]
