"""Input values for a case's lanes, from its seed and each input's distribution.

Every value is a float32 (or a small integer, or 0/1 for bools), so the float64 reference
starts from exactly what both backends read.  Attribute components a parameter does not read
are filled with a marker value (77) that would show up if a backend read the wrong component.

Distributions: ``mid`` uniform in [-8, 8], ``unit`` [-1, 1], ``grid`` multiples of 1/4 in
[-4, 4] (exact ties for floor, frac, comparisons), ``pos`` log-uniform in [1/8, 8], ``big``
[-2000, 2000], ``angle`` [-π, π]; ``int`` integers in [-5, 5], ``count`` in [0, 5] (trip
counts), ``indexN`` in [0, N); ``bool`` 0 or 1.
"""

from __future__ import annotations

import numpy as np
from cgdiff_ast import Case, Input
from cgdiff_bounds import Val

UNUSED = 77.0


def draw_values(rng: np.random.Generator, dist: str, shape: tuple[int, ...]) -> np.ndarray:
    if dist == "mid":
        x = rng.uniform(-8, 8, shape)
    elif dist == "unit":
        x = rng.uniform(-1, 1, shape)
    elif dist == "grid":
        x = rng.integers(-16, 17, shape) / 4.0
    elif dist == "pos":
        x = np.exp2(rng.uniform(-3, 3, shape))
    elif dist == "big":
        x = rng.uniform(-2000, 2000, shape)
    elif dist == "angle":
        x = rng.uniform(-np.pi, np.pi, shape)
    elif dist == "int":
        return rng.integers(-5, 6, shape).astype(np.int64)
    elif dist == "count":
        return rng.integers(0, 6, shape).astype(np.int64)
    elif dist.startswith("index"):
        return rng.integers(0, int(dist[5:]), shape).astype(np.int64)
    elif dist == "bool":
        return rng.integers(0, 2, shape).astype(bool)
    else:
        raise ValueError(dist)
    return x.astype(np.float32).astype(np.float64)


def input_values(case: Case) -> dict[str, np.ndarray]:
    """Per input, its values: ``(lanes, *shape)`` for attributes, ``(1, *shape)`` for
    uniforms."""
    rng = np.random.default_rng(case.seed)
    out = {}
    for i in case.inputs:
        n = 1 if i.uniform else case.lanes
        out[i.name] = draw_values(rng, i.dist, (n, *i.ty.shape))
    return out


def reference_env(case: Case, values: dict[str, np.ndarray]) -> dict[str, Val]:
    """The inputs as exact ``Val``s with every lane materialised."""
    env = {}
    for i in case.inputs:
        v = np.broadcast_to(values[i.name], (case.lanes, *i.ty.shape)).copy()
        env[i.name] = Val(v, 0.0)
    return env


def attribute_arrays(case: Case, values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """``{"ATTRk": (lanes, 4) float32}``: one slot per vector attribute, one per matrix row."""
    out: dict[str, np.ndarray] = {}
    for i in case.inputs:
        if i.uniform:
            continue
        v = values[i.name].astype(np.float32)
        rows = [v] if not i.ty.is_matrix else [v[:, r] for r in range(i.ty.shape[0])]
        for r, row in enumerate(rows):
            flat = row.reshape(case.lanes, -1)
            slot = np.full((case.lanes, 4), UNUSED, np.float32)
            slot[:, : flat.shape[1]] = flat
            out[f"ATTR{i.slot + r}"] = slot
    return out


def uniform_values(case: Case, values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """``{name: value}`` with the value's own shape (no lane axis)."""
    return {i.name: values[i.name][0] for i in case.inputs if i.uniform}


def input_of(case: Case, name: str) -> Input:
    return next(i for i in case.inputs if i.name == name)
