"""The signature pattern language of the stdlib table, and its expansion to concrete overloads.

A pattern reads ``RESULT(PARAM, PARAM, ...)``, optionally followed by constraints in brackets
and tags after ``#``::

    F(F, F)                                  same-typed floating scalar or vector
    Tc(Tr, Trxc)                             mul: row vector times matrix
    F(F, F, T) [F=float|float2|float3|float4]
    float4(sampler2D, float3) #shadow

A parameter may be prefixed by ``out`` or ``inout`` (its index goes to ``out_params``).  Types:

``float3``, ``int``, ``bool2``, ``float2x3``, ``sampler2D``, ``void``
    a concrete Cg type.
``T``, ``Tn``, ``Trxc``
    a floating scalar, vector or matrix of the *kind variable* ``T`` (float, half or fixed;
    one kind per signature).  Letters after ``T`` are *dimension variables* (any single
    lowercase letter; each ranges over 1..4 and is the same wherever it occurs, so ``Tnxn``
    is square); digits are fixed dimensions (``T3``, ``T4x4``).
``floatn``, ``intn``, ``booln``, ``halfrxc``...
    a concrete kind with variable dimensions.
``F``, ``B``, ``I``
    the *shape variable*: a scalar or a vector of 1..4 components, of kind ``T`` (``F``),
    ``bool`` (``B``) or ``int`` (``I``); one shape per signature.

A constraint ``VAR=v1|v2|...`` keeps the expansions where the variable's value, spelled as Cg
spells it (``T=half|fixed``, ``F=float2|float3``) or as a digit (``n=2|3|4``), is listed.
Tags (``#shadow``) travel to ``Overload.tags`` for the backends.  ``expand`` gives unbound
overloads (``Overload.intrinsic`` None); the table binds them to their entry.
"""

from __future__ import annotations

import itertools
import re

from cgpy.core.dataclass import dataclass
from cgpy.ir.types import ScalarKind, Type, mat, parse_type_name, scalar, vec
from cgpy.stdlib.records import Overload

FLOAT_KINDS = (ScalarKind.FLOAT, ScalarKind.HALF, ScalarKind.FIXED)
#: the shape variable's values: 0 is the scalar, 1..4 vectors
SHAPES = (0, 1, 2, 3, 4)
DIMS = (1, 2, 3, 4)

_VARIABLE = re.compile(r"^(T|float|half|fixed|int|bool)([1-4a-z])?(?:x([1-4a-z]))?$")
_PATTERN = re.compile(
    r"^\s*(?P<result>\S+)\s*\((?P<params>[^)]*)\)\s*(?:\[(?P<where>[^\]]*)\])?\s*(?:#(?P<tags>.*))?$"
)


class PatternError(ValueError):
    """A malformed signature pattern (a bug in the table, caught by its tests)."""


@dataclass(frozen=True)
class _TypeTerm:
    """One type position of a pattern: concrete, or built from variables."""

    text: str
    concrete: Type | None = None
    kind: ScalarKind | None = None  # fixed kind of a variable-dimension term (None: T)
    shape_var: bool = False  # F, B, I
    dims: tuple[str, ...] = ()  # () scalar, (n,) vector, (r, c) matrix; digits or letters

    def variables(self) -> set[str]:
        out: set[str] = set()
        if self.concrete is not None:
            return out
        if self.shape_var:
            out.add("F")
            if self.text == "F":
                out.add("T")
            return out
        if self.kind is None:
            out.add("T")
        out.update(d for d in self.dims if d.isalpha())
        return out

    def build(self, env: dict[str, object]) -> Type:
        if self.concrete is not None:
            return self.concrete
        if self.shape_var:
            kind = {"F": env.get("T"), "B": ScalarKind.BOOL, "I": ScalarKind.INT}[self.text]
            assert isinstance(kind, ScalarKind)
            shape = env["F"]
            assert isinstance(shape, int)
            return scalar(kind) if shape == 0 else vec(kind, shape)
        kind = self.kind if self.kind is not None else env["T"]
        assert isinstance(kind, ScalarKind)
        sizes = [int(d) if d.isdigit() else _size(env, d) for d in self.dims]
        if not sizes:
            return scalar(kind)
        if len(sizes) == 1:
            return vec(kind, sizes[0])
        return mat(kind, sizes[0], sizes[1])


def _size(env: dict[str, object], var: str) -> int:
    value = env[var]
    assert isinstance(value, int), f"dimension {var} is {value!r}"
    return value


def _term(text: str) -> _TypeTerm:
    text = text.strip()
    if text in ("F", "B", "I"):
        return _TypeTerm(text, shape_var=True)
    concrete = parse_type_name(text)
    if concrete is not None:
        return _TypeTerm(text, concrete=concrete)
    m = _VARIABLE.match(text)
    if not m:
        raise PatternError(f"unknown type {text!r} in a signature pattern")
    base, d1, d2 = m.groups()
    dims = tuple(d for d in (d1, d2) if d)
    kind = None if base == "T" else ScalarKind(base)
    return _TypeTerm(text, kind=kind, dims=dims)


def _spell(var: str, value: object) -> str:
    """How a constraint names a variable's value."""
    if isinstance(value, ScalarKind):
        return value.value
    return str(value)


@dataclass(frozen=True)
class Pattern:
    text: str
    result: _TypeTerm
    params: tuple[_TypeTerm, ...]
    out_params: frozenset[int]
    where: tuple[tuple[str, frozenset[str]], ...]
    tags: frozenset[str]

    def expand(self, name: str) -> list[Overload]:
        terms = (self.result, *self.params)
        found = set().union(*(t.variables() for t in terms))
        # kind outermost, then shape, then dimensions in order of first appearance
        letters = [d for t in terms for d in t.dims if d.isalpha()]
        variables = [v for v in ("T", "F") if v in found] + list(dict.fromkeys(letters))
        domains: list[tuple[object, ...]] = []
        for v in variables:
            if v == "T":
                domains.append(FLOAT_KINDS)
            elif v == "F":
                domains.append(SHAPES)
            else:
                domains.append(DIMS)
        unknown = {v for v, _ in self.where} - set(variables)
        if unknown:
            raise PatternError(f"{self.text!r}: constraint on unused variable {sorted(unknown)}")
        out: list[Overload] = []
        for values in itertools.product(*domains):
            env = dict(zip(variables, values, strict=True))
            if not all(self._allows(var, allowed, env) for var, allowed in self.where):
                continue
            params = tuple(t.build(env) for t in self.params)
            out.append(Overload(name, params, self.result.build(env), self.out_params, self.tags))
        return out

    def _allows(self, var: str, allowed: frozenset[str], env: dict[str, object]) -> bool:
        if var == "F":
            shape_type = _TypeTerm("F", shape_var=True).build({"T": env.get("T"), "F": env["F"]})
            return shape_type.cg_name in allowed
        return _spell(var, env[var]) in allowed


def parse_pattern(text: str) -> Pattern:
    m = _PATTERN.match(text)
    if not m:
        raise PatternError(f"malformed signature pattern {text!r}")
    params: list[_TypeTerm] = []
    outs: set[int] = set()
    raw = m.group("params").strip()
    for i, p in enumerate(raw.split(",") if raw else []):
        p = p.strip()
        for prefix in ("out ", "inout "):
            if p.startswith(prefix):
                outs.add(i)
                p = p[len(prefix) :]
        params.append(_term(p))
    where: list[tuple[str, frozenset[str]]] = []
    if m.group("where"):
        for clause in m.group("where").split(";"):
            var, _, values = clause.partition("=")
            if not values:
                raise PatternError(f"{text!r}: constraint {clause!r} is not VAR=a|b")
            where.append((var.strip(), frozenset(v.strip() for v in values.split("|"))))
    tags = frozenset((m.group("tags") or "").split())
    return Pattern(
        text, _term(m.group("result")), tuple(params), frozenset(outs), tuple(where), tags
    )


def expand(name: str, patterns: tuple[str, ...]) -> tuple[Overload, ...]:
    """Every concrete overload the patterns describe, in order, without duplicates."""
    seen: dict[tuple[Type, ...], Overload] = {}
    for text in patterns:
        for ov in parse_pattern(text).expand(name):
            if ov.params in seen and seen[ov.params] != ov:
                raise PatternError(f"{name}: two results for ({', '.join(map(str, ov.params))})")
            seen.setdefault(ov.params, ov)
    return tuple(seen.values())
