"""Cg's type system as immutable values shared by the checker and every backend.

Cg matrices are described the way Cg writes them: ``float3x4`` has 3 rows and 4 columns and
``M[i]`` is row ``i`` (a ``float4``).  Backends decide how to store them; the IR never does.
``float1`` is a vector of one component, distinct from the scalar ``float``.
"""

from __future__ import annotations

from enum import Enum

from cgpy.core.dataclass import dataclass, field
from cgpy.core.source import Span


class ScalarKind(Enum):
    """The base of every numeric type.  ``half`` and ``fixed`` are kept so a backend can choose."""

    FLOAT = "float"
    HALF = "half"
    FIXED = "fixed"
    INT = "int"
    BOOL = "bool"

    @property
    def is_floating(self) -> bool:
        return self in (ScalarKind.FLOAT, ScalarKind.HALF, ScalarKind.FIXED)

    # the identity's hash, in C, as equality is identity: ``Enum``'s hashes the member's name
    # in Python, a call at every use of a kind in a key (the shared vector and matrix types'
    # tables, the conversion costs).  A name's hash changes from process to process, so no
    # order could rest on the old one
    __hash__ = object.__hash__


class Type:
    """Base of all types.  Concrete types are frozen dataclasses, so they compare by value."""

    @property
    def cg_name(self) -> str:
        raise NotImplementedError

    def __str__(self) -> str:
        return self.cg_name


@dataclass(frozen=True)
class VoidType(Type):
    @property
    def cg_name(self) -> str:
        return "void"


@dataclass(frozen=True)
class ScalarType(Type):
    kind: ScalarKind

    @property
    def cg_name(self) -> str:
        return self.kind.value


@dataclass(frozen=True)
class VectorType(Type):
    kind: ScalarKind
    size: int  # 1..4

    @property
    def cg_name(self) -> str:
        return f"{self.kind.value}{self.size}"

    @property
    def element(self) -> ScalarType:
        return _SCALARS[self.kind]  # (the shared object: see ``scalar``)


@dataclass(frozen=True)
class MatrixType(Type):
    kind: ScalarKind
    rows: int  # 1..4
    cols: int  # 1..4

    @property
    def cg_name(self) -> str:
        return f"{self.kind.value}{self.rows}x{self.cols}"

    @property
    def row_type(self) -> VectorType:
        return vec(self.kind, self.cols)  # (the shared objects: see ``scalar``)

    @property
    def element(self) -> ScalarType:
        return _SCALARS[self.kind]


@dataclass(frozen=True)
class ArrayType(Type):
    #: ``size`` 0 is an unsized parameter (``float a[]``): it takes an array of any size, and
    #: sema gives each call a copy of the function with the argument's size (sema/unsized.py)
    element: Type
    size: int

    @property
    def cg_name(self) -> str:
        dims = ""
        t: Type = self
        while isinstance(t, ArrayType):
            dims += f"[{t.size}]" if t.size else "[]"  # size 0: an unsized parameter
            t = t.element
        return f"{t.cg_name}{dims}"


@dataclass(frozen=True)
class StructField:
    name: str
    type: Type
    semantic: str | None = None
    #: declared ``uniform``: in an entry's varying struct parameter the member is a uniform
    #: (libretro's ``struct orig { float2 tex_coord; uniform float2 texture_size; }``)
    uniform: bool = False
    #: where the member is declared (for messages; not part of the type)
    span: Span | None = field(default=None, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class StructType(Type):
    name: str
    fields: tuple[StructField, ...]

    # A struct's hash is its fields' hashes, and so on down: 1,000 nested struct types cost
    # 1,000 steps a hash.  It is worked out once and kept (out of pickles and copies: a string's
    # hash differs between processes).
    def __hash__(self) -> int:
        known = self.__dict__.get("_hash")
        if known is None:
            known = hash((self.name, self.fields))
            object.__setattr__(self, "_hash", known)
        return known

    def __getstate__(self) -> dict[str, object]:
        return {k: v for k, v in self.__dict__.items() if k != "_hash"}

    @property
    def cg_name(self) -> str:
        return self.name

    def field(self, name: str) -> StructField | None:
        for f in self.fields:
            if f.name == name:
                return f
        return None


class SamplerKind(Enum):
    S1D = "1D"
    S2D = "2D"
    S3D = "3D"
    CUBE = "CUBE"
    RECT = "RECT"
    ARRAY1D = "1DARRAY"
    ARRAY2D = "2DARRAY"
    #: a buffer texture (``texBUF``: GLSL's samplerBuffer and texelFetch)
    BUF = "BUF"
    #: Cg's untyped ``sampler``: a function's parameter that takes a sampler of any kind (sema's
    #: sampler resolution gives each call its own copy, with the argument's kind)
    ANY = ""


@dataclass(frozen=True)
class SamplerType(Type):
    kind: SamplerKind

    @property
    def cg_name(self) -> str:
        return f"sampler{self.kind.value}"


VOID = VoidType()
FLOAT = ScalarType(ScalarKind.FLOAT)
HALF = ScalarType(ScalarKind.HALF)
FIXED = ScalarType(ScalarKind.FIXED)
INT = ScalarType(ScalarKind.INT)
BOOL = ScalarType(ScalarKind.BOOL)

NumericType = ScalarType | VectorType | MatrixType


# One object per scalar, vector and matrix type, which the checker, the standard library's
# table and the type-name parser hand out: types are values (an equal new object would do as
# well), but the caches keyed by a type's identity (the checker's operand types, whose hash and
# equality are Python calls) find a shared one at once.
_SCALARS: dict[ScalarKind, ScalarType] = {t.kind: t for t in (FLOAT, HALF, FIXED, INT, BOOL)}
_VECTORS = {(k, n): VectorType(k, n) for k in ScalarKind for n in (1, 2, 3, 4)}
_MATRICES = {
    (k, r, c): MatrixType(k, r, c) for k in ScalarKind for r in (1, 2, 3, 4) for c in (1, 2, 3, 4)
}


def scalar(kind: ScalarKind) -> ScalarType:
    """The scalar type of ``kind`` (the shared object)."""
    return _SCALARS[kind]


def vec(kind: ScalarKind, size: int) -> VectorType:
    """The vector type (the shared object for sizes 1 to 4)."""
    return _VECTORS.get((kind, size)) or VectorType(kind, size)


def float_vec(size: int) -> VectorType:
    return vec(ScalarKind.FLOAT, size)


def mat(kind: ScalarKind, rows: int, cols: int) -> MatrixType:
    """The matrix type (the shared object for 1 to 4 rows and columns)."""
    return _MATRICES.get((kind, rows, cols)) or MatrixType(kind, rows, cols)


def holds_sampler(t: Type) -> bool:
    """A sampler, or an array or struct with one inside."""
    if isinstance(t, SamplerType):
        return True
    if isinstance(t, ArrayType):
        return holds_sampler(t.element)
    if isinstance(t, StructType):
        return any(holds_sampler(f.type) for f in t.fields)
    return False


def scalar_kind(t: Type) -> ScalarKind | None:
    """The base kind of a scalar, vector or matrix type; None for anything else."""
    if isinstance(t, (ScalarType, VectorType, MatrixType)):
        return t.kind
    return None


def numeric_kind(t: Type) -> ScalarKind:
    """The base kind of a type the caller knows is a number (scalar, vector or matrix)."""
    kind = scalar_kind(t)
    if kind is None:
        raise TypeError(f"{t} has no scalar kind")
    return kind


def component_count(t: Type) -> int:
    """How many scalars a numeric type holds (a matrix counts rows × cols); 0 otherwise."""
    if isinstance(t, ScalarType):
        return 1
    if isinstance(t, VectorType):
        return t.size
    if isinstance(t, MatrixType):
        return t.rows * t.cols
    return 0


def with_kind(t: Type, kind: ScalarKind) -> Type:
    """The same shape with another base kind (float3 → bool3)."""
    # the checker asks this of nearly every operand: the common shapes are made once (types
    # are values, so one shared object serves every use)
    if t.__class__ is ScalarType:
        return _SCALARS[kind]
    if isinstance(t, VectorType):
        return _VECTORS.get((kind, t.size)) or VectorType(kind, t.size)
    if isinstance(t, ScalarType):
        return _SCALARS[kind]
    if isinstance(t, MatrixType):
        return _MATRICES.get((kind, t.rows, t.cols)) or MatrixType(kind, t.rows, t.cols)
    raise TypeError(f"{t} has no scalar kind")


def is_numeric(t: Type) -> bool:
    return isinstance(t, (ScalarType, VectorType, MatrixType))


def is_scalar_like(t: Type) -> bool:
    """A scalar or a one-component vector (both smear and both truncate to)."""
    return isinstance(t, ScalarType) or (isinstance(t, VectorType) and t.size == 1)


SCALAR_NAMES = {k.value: k for k in ScalarKind}


def parse_type_name(name: str) -> Type | None:
    """``float`` → FLOAT, ``half3`` → half vector of 3, ``float3x4`` → 3-row 4-column matrix."""
    if name == "void":
        return VOID
    if name.startswith("sampler"):
        for k in SamplerKind:
            if name == f"sampler{k.value}":
                return SamplerType(k)
        return None
    for base, kind in SCALAR_NAMES.items():
        if not name.startswith(base):
            continue
        rest = name[len(base) :]
        if rest == "":
            return _SCALARS[kind]
        if len(rest) == 1 and rest in "1234":
            return _VECTORS[(kind, int(rest))]
        if len(rest) == 3 and rest[0] in "1234" and rest[1] == "x" and rest[2] in "1234":
            return _MATRICES[(kind, int(rest[0]), int(rest[2]))]
    return None
