"""The conformance generator's own small model of Cg types (kept apart from ``cgpy.ir.types``
so the reference evaluation does not trust the code it checks).

A type is a base kind (``float``, ``half``, ``int``, ``bool``) and a shape: ``()`` for a
scalar, ``(n,)`` for a vector (``float1`` is ``(1,)``, distinct from ``float``), ``(r, c)`` for
a matrix of r rows and c columns.  Values are NumPy arrays with a leading lane axis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FLOATING = ("float", "half")
KINDS = ("float", "half", "int", "bool")


@dataclass(frozen=True)
class Ty:
    kind: str
    shape: tuple[int, ...] = ()

    @property
    def cg(self) -> str:
        if not self.shape:
            return self.kind
        if len(self.shape) == 1:
            return f"{self.kind}{self.shape[0]}"
        return f"{self.kind}{self.shape[0]}x{self.shape[1]}"

    def __str__(self) -> str:
        return self.cg

    @property
    def is_float(self) -> bool:
        return self.kind in FLOATING

    @property
    def is_scalar(self) -> bool:
        return self.shape == ()

    @property
    def is_vector(self) -> bool:
        return len(self.shape) == 1

    @property
    def is_matrix(self) -> bool:
        return len(self.shape) == 2

    @property
    def size(self) -> int:
        return int(np.prod(self.shape)) if self.shape else 1

    @property
    def width(self) -> int:
        """Components of a scalar or vector (1 for a scalar)."""
        return self.shape[0] if self.shape else 1

    def with_kind(self, kind: str) -> Ty:
        return Ty(kind, self.shape)

    def with_shape(self, shape: tuple[int, ...]) -> Ty:
        return Ty(self.kind, shape)

    @property
    def dtype(self) -> type:
        return {"int": np.int64, "bool": np.bool_}.get(self.kind, np.float64)


def vec(kind: str, n: int) -> Ty:
    """A scalar for n = 0, else an n-vector."""
    return Ty(kind, () if n == 0 else (n,))


FLOAT = Ty("float")
INT = Ty("int")
BOOL = Ty("bool")


def promote(a: str, b: str) -> str:
    """The kind of a binary arithmetic result: float > half > int (Cg's usual conversions)."""
    for k in ("float", "half", "int", "bool"):
        if k in (a, b):
            return k
    raise ValueError((a, b))
