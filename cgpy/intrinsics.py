"""The Cg standard library: one table, one entry per function, every backend's spelling side by side.

Each ``Intrinsic`` gives the function's signatures (as patterns expanded to concrete overloads
for the checker), its GLSL spelling, its NumPy implementation and the tolerance the conformance
tests allow it.  A backend never special-cases a stdlib function anywhere else.

Signature patterns (expanded by ``overloads``):
  ``F``  a floating scalar or vector: float, float1..float4 and the same for half and fixed;
         every ``F`` in one signature is the same type
  ``S``  the scalar of F's kind            ``B``  bool of F's shape
  ``I``  int scalar or vector, like F      ``V``  a floating vector of 2..4 (not scalar)
  ``M``  a floating matrix (any rows×cols) ``Mt`` its transpose
  ``s1 s2 s3 s4 f2 f3 f4 ...`` fixed types spelled in Cg (``float2``, ``sampler2D``, ``bool``)
A pattern reads ``RESULT(PARAM, PARAM, ...)``; ``out PARAM`` marks an out parameter.

NumPy implementations take ``(ctx, *args)``: ``ctx`` is the NumPy backend's ``LaneContext``
(derivatives over 2×2 quads, texture sampling, the execution mask); every argument is an array
with a leading lane axis (length N, or 1 for a uniform): scalar → (L,), floatK → (L, K),
floatRxC → (L, R, C).  Functions with out parameters return a tuple (result, out1, ...).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache
from typing import Any

from cgpy.ir.nodes import Stage
from cgpy.ir.types import Type

GlslSpelling = str | Callable[[list[str], "Overload"], str]


@dataclass(frozen=True)
class Overload:
    """One concrete signature of an intrinsic."""

    name: str
    params: tuple[Type, ...]
    result: Type
    out_params: frozenset[int] = frozenset()


@dataclass(frozen=True)
class Intrinsic:
    name: str
    signatures: tuple[str, ...]
    #: a format string over the argument expressions (``"inversesqrt({0})"``), or a function of
    #: (argument strings, overload) → GLSL expression text
    glsl: GlslSpelling
    numpy: Callable[..., Any]
    #: GLSL helper functions this spelling calls, keyed by a name used once per program
    glsl_helpers: Callable[[Overload], dict[str, str]] | None = None
    stages: frozenset[Stage] = frozenset({Stage.VERTEX, Stage.FRAGMENT})
    #: allowed error in conformance tests: (relative ulps of float32, absolute)
    tolerance: tuple[float, float] = (4.0, 0.0)
    doc: str = ""
    extra: dict[str, Any] = field(default_factory=dict)


INTRINSICS: dict[str, Intrinsic] = {}


def lookup(name: str) -> Intrinsic | None:
    return INTRINSICS.get(name)


@cache
def overloads(name: str) -> tuple[Overload, ...]:
    """Every concrete overload of ``name`` (empty if it is no stdlib function)."""
    raise NotImplementedError("filled in by the intrinsics table")
