"""How Cg types and literals are spelled in GLSL 330.

Storage (the team contract): a Cg ``floatRxC`` with R, C ≥ 2 is a GLSL ``matRxC`` whose R
columns are Cg's rows, so ``M_glsl[i]`` is Cg's row ``M[i]`` and ``M_glsl[r][c]`` is ``M[r][c]``.
GLSL has no matrix with one row or one column and no integer or bool matrix: those are stored
as an array of their Cg rows (``int3x3`` → ``ivec3[3]``, ``float4x1`` → ``float[4]``), which
indexes the same way.  ``float1`` is GLSL ``float``; ``half`` and ``fixed`` are ``float``.
"""

from __future__ import annotations

import math
import struct
from collections.abc import Callable
from functools import lru_cache

from cgpy.backends.glsl.names import Namer
from cgpy.ir.types import (
    ArrayType,
    MatrixType,
    SamplerKind,
    SamplerType,
    ScalarKind,
    ScalarType,
    StructField,
    StructType,
    Type,
    VectorType,
    VoidType,
    holds_sampler,
)
from cgpy.stdlib.glsl_spelling import glsl_sampler_type

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import TypeGuard


def sampler_name(kind: SamplerKind, shadow: bool = False) -> str:
    """The GLSL type of a Cg sampler, as the intrinsics table's texture spellings expect it
    (``samplerRECT`` is a ``sampler2D``; ``shadow``: used by depth-compare lookups)."""
    return glsl_sampler_type(kind, shadow)


def glsl_kind(kind: ScalarKind) -> str:
    """``f``, ``i`` or ``b``: the GLSL base a Cg scalar kind becomes."""
    # identity tests: asked of nearly every operand, and an enum's hash or property is a
    # Python call
    if kind is _INT:
        return "i"
    return "b" if kind is _BOOL else "f"


_INT, _BOOL = ScalarKind.INT, ScalarKind.BOOL


def same_glsl_kind(a: ScalarKind, b: ScalarKind) -> bool:
    return glsl_kind(a) == glsl_kind(b)


_SCALAR_NAMES = {"f": "float", "i": "int", "b": "bool"}
_VECTOR_NAMES = {"f": "vec", "i": "ivec", "b": "bvec"}
#: per GLSL base, the names of sizes 1 to 4 (index 0 unused)
_SIZED_NAMES = {
    g: ("", _SCALAR_NAMES[g], *(_VECTOR_NAMES[g] + str(n) for n in (2, 3, 4)))
    for g in _SCALAR_NAMES
}


def scalar_name(kind: ScalarKind) -> str:
    return _SCALAR_NAMES[glsl_kind(kind)]


def vector_name(kind: ScalarKind, size: int) -> str:
    """GLSL type of a Cg vector (size 1 is a scalar)."""
    names = _SIZED_NAMES[glsl_kind(kind)]  # asked of nearly every expression's type
    if 0 < size < len(names):  # (size 1: the scalar's name)
        return names[size]
    return _VECTOR_NAMES[glsl_kind(kind)] + str(size)


def is_native_matrix(t: Type) -> TypeGuard[MatrixType]:
    """A Cg matrix that is a GLSL ``mat``; other matrices are arrays of rows."""
    return isinstance(t, MatrixType) and t.kind.is_floating and t.rows >= 2 and t.cols >= 2


def is_array_matrix(t: Type) -> TypeGuard[MatrixType]:
    return isinstance(t, MatrixType) and not is_native_matrix(t)


def is_glsl_scalar(t: Type) -> bool:
    """A Cg scalar or one-component vector (both a GLSL scalar)."""
    return isinstance(t, ScalarType) or (isinstance(t, VectorType) and t.size == 1)


@lru_cache(maxsize=4096)  # asked of every struct, and again of its fields: linear, not quadratic
def is_sampler_value(t: Type) -> bool:
    """A sampler or an array of samplers: GLSL holds one only as a uniform or a parameter."""
    while isinstance(t, ArrayType):
        t = t.element
    return isinstance(t, SamplerType)


def tag(t: Type, struct_name: Callable[[StructType], str]) -> str:
    """A short name for a type inside generated helper names: ``f3``, ``i3x3``, ``f4a2``."""
    if isinstance(t, ScalarType):
        return glsl_kind(t.kind)
    if isinstance(t, VectorType):
        return glsl_kind(t.kind) + (str(t.size) if t.size > 1 else "")
    if isinstance(t, MatrixType):
        return f"{glsl_kind(t.kind)}{t.rows}x{t.cols}"
    if isinstance(t, ArrayType):
        return f"{tag(t.element, struct_name)}a{t.size}"
    if isinstance(t, StructType):
        return "s" + struct_name(t)
    if isinstance(t, SamplerType):
        return "smp" + t.kind.value.lower()
    return "v"


def is_array_like(t: Type) -> bool:
    """Stored as a GLSL array (a Cg array or a matrix GLSL lacks)."""
    return isinstance(t, ArrayType) or is_array_matrix(t)


class GlslTypes:
    """Spells types, and declares the structs they need in dependency order.

    GLSL 330 has no arrays of arrays, so an array whose elements are arrays (``float a[2][3]``,
    ``int2x2 m[4]``) is an array of wrapper structs ``cg_arr_<tag> { <inner> a; }``:
    element ``i`` is ``a[i].a``.
    """

    def __init__(self, namer: Namer) -> None:
        self.namer = namer
        self.struct_names: dict[StructType, str] = {}
        #: struct → {Cg field name: GLSL field name}
        self.fields: dict[StructType, dict[str, str]] = {}
        self.wrappers: dict[Type, str] = {}
        #: struct declarations, each after the structs it uses
        self.declarations: list[str] = []

    def struct_name(self, t: StructType) -> str:
        if t not in self.struct_names:
            self.struct_names[t] = self.namer.user(t.name)
            field_names = Namer(reserved=self.namer.reserved)
            self.fields[t] = {f.name: field_names.user(f.name) for f in t.fields}
            kept = glsl_fields(t)
            lines = [f"    {self.decl(f.type, self.fields[t][f.name])};" for f in kept]
            if not kept:
                lines = ["    bool cg_unused;"]
            body = "\n".join(lines)
            self.declarations.append(f"struct {self.struct_names[t]}\n{{\n{body}\n}};")
        return self.struct_names[t]

    def wrapper(self, inner: Type) -> str:
        if inner not in self.wrappers:
            name = self.namer.reserve(f"cg_arr_{tag(inner, self.struct_name)}")
            self.wrappers[inner] = name
            self.declarations.append(f"struct {name}\n{{\n    {self.decl(inner, 'a')};\n}};")
        return self.wrappers[inner]

    def base_and_dims(self, t: Type, shadow: bool = False) -> tuple[str, list[int]]:
        if isinstance(t, ScalarType):
            return scalar_name(t.kind), []
        if isinstance(t, VectorType):
            return vector_name(t.kind, t.size), []
        if isinstance(t, MatrixType):
            if is_native_matrix(t):
                return (f"mat{t.rows}" if t.rows == t.cols else f"mat{t.rows}x{t.cols}"), []
            return vector_name(t.kind, t.cols), [t.rows]
        if isinstance(t, ArrayType):
            if is_array_like(t.element):
                return self.wrapper(t.element), [t.size]
            base, _ = self.base_and_dims(t.element, shadow)
            return base, [t.size]
        if isinstance(t, StructType):
            return self.struct_name(t), []
        if isinstance(t, SamplerType):
            return sampler_name(t.kind, shadow), []
        if isinstance(t, VoidType):
            return "void", []
        raise TypeError(f"no GLSL spelling for type {t}")

    def element_suffix(self, array: Type) -> str:
        """What follows ``[i]`` to reach an element of ``array`` (``.a`` past a wrapper)."""
        if isinstance(array, ArrayType) and is_array_like(array.element):
            return ".a"
        return ""

    def wrap_element(self, array: ArrayType, element: str) -> str:
        if is_array_like(array.element):
            return f"{self.wrapper(array.element)}({element})"
        return element

    def name(self, t: Type) -> str:
        """The type as a constructor or return type: ``vec3``, ``float[3]``, ``ivec2[2]``."""
        # vectors and scalars first (most names asked: every conversion asks two)
        cls = t.__class__
        if cls is VectorType:
            return vector_name(t.kind, t.size)  # type: ignore[attr-defined]
        if cls is ScalarType:
            return scalar_name(t.kind)  # type: ignore[attr-defined]
        base, dims = self.base_and_dims(t)
        return base + "".join(f"[{d}]" for d in dims)

    def decl(self, t: Type, name: str, shadow: bool = False) -> str:
        """A declarator: ``vec4 colors[4]`` (``shadow``: samplers of depth-compare lookups)."""
        cls = t.__class__
        if cls is VectorType or cls is ScalarType:
            return f"{self.name(t)} {name}"
        base, dims = self.base_and_dims(t, shadow)
        return f"{base} {name}" + "".join(f"[{d}]" for d in dims)

    def row_type(self, t: MatrixType) -> VectorType:
        return VectorType(t.kind, t.cols)

    def from_rows(self, t: MatrixType, rows: list[str]) -> str:
        """A matrix built from its Cg rows (GLSL columns, or array elements)."""
        return f"{self.name(t)}({', '.join(rows)})"

    def zero(self, t: Type) -> str:
        """A constant of type ``t`` with every component 0 / false."""
        if isinstance(t, (ScalarType, VectorType)):
            lit = literal(t.kind, 0)
            return lit if is_glsl_scalar(t) else f"{self.name(t)}({lit})"
        if isinstance(t, MatrixType):
            if is_native_matrix(t):
                return f"{self.name(t)}(0.0)"
            row = self.zero(self.row_type(t))
            return self.from_rows(t, [row] * t.rows)
        if isinstance(t, ArrayType):
            element = self.wrap_element(t, self.zero(t.element))
            return f"{self.name(t)}({', '.join([element] * t.size)})"
        if isinstance(t, StructType):
            parts = [self.zero(f.type) for f in glsl_fields(t)] or ["false"]
            return f"{self.name(t)}({', '.join(parts)})"
        raise TypeError(f"no zero value for type {t}")


def glsl_fields(t: StructType) -> list[StructField]:
    """The fields a GLSL struct keeps: samplers cannot live in a non-uniform struct."""
    return [f for f in t.fields if not holds_sampler(f.type)]


def _float32(value: float) -> float:
    try:
        result: float = struct.unpack("<f", struct.pack("<f", value))[0]
        return result
    except OverflowError:
        return math.copysign(math.inf, value)


def _shortest_float32(f: float) -> str:
    """The shortest decimal that reads back as the float32 ``f`` (positional where short)."""
    for digits in range(1, 10):
        text = f"{f:.{digits}g}"
        if _float32(float(text)) == f:
            break
    if "e" in text:
        mantissa, exp = text.split("e")
        e = int(exp)
        if -5 < e < 7:
            text = f"{float(text):.{max(0, digits - 1 - e)}f}"
        else:
            return f"{mantissa}e{e}" if "." in mantissa else f"{mantissa}.0e{e}"
    return text if "." in text else text + ".0"


def float_literal(value: float) -> str:
    """A GLSL float literal that rounds to the same float32 (inf/nan via bit patterns)."""
    # a program writes few distinct constants, each often (finding the shortest digits
    # takes up to nine formattings); the zeros are answered first (-0.0 == 0.0, so they
    # cannot share a memo), and nothing not finite is remembered
    if not value:  # both zeros, apart (what _float_literal gives them)
        return "(-0.0)" if math.copysign(1.0, value) < 0 else "0.0"
    text = _FLOAT_TEXT.get(value)
    if text is None:
        text = _float_literal(value)
        if value and math.isfinite(value):
            if len(_FLOAT_TEXT) >= 4096:
                _FLOAT_TEXT.clear()
            _FLOAT_TEXT[value] = text
    return text


_FLOAT_TEXT: dict[float, str] = {}


def _float_literal(value: float) -> str:
    f = _float32(value)
    if math.isnan(f):
        return "uintBitsToFloat(0x7FC00000u)"
    if math.isinf(f):
        return "uintBitsToFloat(0x7F800000u)" if f > 0 else "uintBitsToFloat(0xFF800000u)"
    text = _shortest_float32(f)
    if text.startswith("-") or (f == 0 and math.copysign(1.0, f) < 0):
        text = text if text.startswith("-") else "-" + text
        return f"({text})"
    return text


def int_literal(value: int) -> str:
    """A GLSL int literal, wrapped to 32 bits as GLSL's int is."""
    v = ((int(value) + (1 << 31)) % (1 << 32)) - (1 << 31)
    if v == -(1 << 31):
        return "(-2147483647 - 1)"
    return f"({v})" if v < 0 else str(v)


def literal(kind: ScalarKind, value: bool | int | float) -> str:
    g = glsl_kind(kind)
    if g == "f":
        return float_literal(float(value))
    if g == "i":
        return int_literal(int(value))
    return "true" if value else "false"
