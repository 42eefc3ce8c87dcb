"""Tracing mode of the NumPy backend: what one lane did, statement by statement.

``load(program, trace=True)`` emits the same Python source as the normal mode plus calls to
``ctx.trace`` (a ``Tracer``) around every statement; the normal mode's source has none of them,
so it runs exactly as fast as before.  The caller runs the traced program on only the lanes it
needs (the three vertices of a triangle, the 2×2 quad of a pixel) and passes a ``Tracer`` naming
which of those lanes to follow (``run_vertex(..., tracer=...)``, ``run_fragment(...)``).

Each ``TraceSite`` (one per hook in the source, indexed by the emitted calls) says where in the
Cg source the hook is and which variables it writes; a ``Tracer`` keeps, per followed lane, the
``Event`` list in execution order: ``step`` (a statement and the values it wrote), ``call``
(a user function entered, its parameters), ``branch`` (an ``if``: which way), ``loop`` (an
iteration begins), ``return`` (the value and the ``out`` parameters), ``discard``, and the
intrinsics that look at other lanes or at textures (``ddx``/``ddy``: the quad's four values;
texture lookups: coordinate, level, result, and the texels blended with their weights, from
the sampler's report path ``Texture.reporting``), attached to the statement that called them.  The
first non-finite value a lane writes is kept with the values the statement read.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from cgpy.backends.numpy import driver_models
from cgpy.core.dataclass import dataclass, field
from cgpy.core.source import Span

#: intrinsics whose arguments and result the trace shows on the statement that calls them
QUAD_INTRINSICS = ("ddx", "ddy", "fwidth")


@dataclass(frozen=True)
class TraceSite:
    """One hook in the traced source."""

    kind: str  # step, call, branch, loop, return, discard
    span: Span | None
    source: str | None  # the Cg source line (stripped)
    function: str  # the Cg function it is in
    names: tuple[str, ...] = ()  # what it writes (Cg names)
    types: tuple[str, ...] = ()  # their Cg types
    reads: tuple[str, ...] = ()  # the variables it reads (Cg names)


@dataclass
class Event:
    """One thing a followed lane did."""

    site: TraceSite
    values: dict[str, Any] = field(default_factory=dict)  # name → the lane's value
    taken: bool | None = None  # branch: the condition held
    iteration: int | None = None  # loop
    lookups: list[dict[str, Any]] = field(default_factory=list)  # textures and derivatives


@dataclass
class NonFinite:
    """The first non-finite value a lane wrote: where, which variable, and the operands."""

    event: Event
    name: str
    operands: dict[str, Any]


def lane_value(v: Any, lane: int) -> Any:
    """The value of lane ``lane`` of a lane value (uniform values: their only row)."""
    if type(v) is dict:
        return {k: lane_value(x, lane) for k, x in v.items()}
    if type(v) is list or type(v) is tuple:
        return [lane_value(x, lane) for x in v]
    if isinstance(v, np.ndarray):
        if v.ndim == 0:
            return v.copy()
        return v[lane if v.shape[0] > 1 else 0].copy()
    return v


def _on(mask: Any, lane: int) -> bool:
    if mask is None:
        return True
    if mask is False or mask is True:
        return bool(mask)
    a = np.asarray(mask)
    if a.ndim == 0:
        return bool(a)
    return bool(a[lane if a.shape[0] > 1 else 0])


def _finite(v: Any) -> bool:
    if type(v) is dict:
        return all(_finite(x) for x in v.values())
    if type(v) is list:
        return all(_finite(x) for x in v)
    if isinstance(v, np.ndarray | np.generic | float) and np.asarray(v).dtype.kind == "f":
        return bool(np.isfinite(v).all())
    return True


class Tracer:
    """Records what the lanes ``lanes`` (indices into the run's lanes) execute."""

    def __init__(self, sites: Sequence[TraceSite], lanes: Sequence[int]) -> None:
        self.sites = list(sites)
        self.lanes = list(lanes)
        self.events: list[list[Event]] = [[] for _ in self.lanes]
        self.nonfinite: list[NonFinite | None] = [None for _ in self.lanes]
        self._reads: list[dict[str, Any]] = [{} for _ in self.lanes]
        self._lookups: list[list[dict[str, Any]]] = [[] for _ in self.lanes]

    def _active(self, mask: Any) -> list[int]:
        return [i for i, lane in enumerate(self.lanes) if _on(mask, lane)]

    def _add(self, i: int, event: Event) -> None:
        event.lookups, self._lookups[i] = self._lookups[i], []
        self.events[i].append(event)
        if self.nonfinite[i] is None and event.site.kind in ("step", "return"):
            for name, v in event.values.items():
                if not _finite(v):
                    self.nonfinite[i] = NonFinite(event, name, dict(self._reads[i]))
                    break

    def _values(self, site: TraceSite, values: Sequence[Any], lane: int) -> dict[str, Any]:
        return {n: lane_value(v, lane) for n, v in zip(site.names, values, strict=False)}

    # -- the hooks the traced source calls
    def reads(self, mask: Any, values: Sequence[Any], site: int) -> None:
        s = self.sites[site]
        for i in self._active(mask):
            lane = self.lanes[i]
            self._reads[i] = {n: lane_value(v, lane) for n, v in zip(s.reads, values, strict=False)}

    def step(self, site: int, mask: Any, values: Sequence[Any]) -> None:
        s = self.sites[site]
        for i in self._active(mask):
            self._add(i, Event(s, self._values(s, values, self.lanes[i])))

    def branch(self, site: int, mask: Any, taken: Any, values: Sequence[Any] = ()) -> None:
        s = self.sites[site]
        for i in self._active(mask):
            lane = self.lanes[i]
            self._add(i, Event(s, self._values(s, values, lane), taken=_on(taken, lane)))

    def loop(self, site: int, mask: Any, iteration: int) -> None:
        s = self.sites[site]
        for i in self._active(mask):
            self._add(i, Event(s, iteration=iteration))

    def discard(self, site: int, mask: Any) -> None:
        s = self.sites[site]
        for i in self._active(mask):
            self._add(i, Event(s))

    def lookup(
        self,
        name: str,
        args: Sequence[Any],
        result: Any,
        mask: Any,
        reports: Sequence[Any] | None = None,
    ) -> None:
        """An intrinsic that reads a texture or the quad: its inputs and result per lane;
        ``reports`` the sampler's ``TexelReport``s of the call (texels and weights)."""
        for i in self._active(mask):
            lane = self.lanes[i]
            record: dict[str, Any] = {"intrinsic": name}
            if name in QUAD_INTRINSICS:
                a = args[0]
                q = (lane // 4) * 4
                if isinstance(a, np.ndarray) and a.ndim and a.shape[0] > 1:
                    record["quad"] = [a[q + k].copy() for k in range(4)]
                else:
                    record["quad"] = [lane_value(a, 0)] * 4
            else:
                sampler = args[0]
                coords = args[1] if len(args) > 1 else None
                record["coord"] = lane_value(coords, lane)
                record["filter"] = getattr(sampler, "filter", None)
                record["size"] = getattr(sampler, "size", None)
                record["level"] = _level(sampler, coords, lane) if sampler is not None else None
                if sampler is None:
                    record["unbound"] = True
                if reports:
                    record.update(_texels(sampler, reports[-1], lane))
            record["result"] = lane_value(result, lane)
            self._lookups[i].append(record)


def _texels(sampler: Any, report: Any, lane: int) -> dict[str, Any]:
    """The texels lane ``lane``'s lookup blended, their weights, the level blend weight, and
    the arithmetic that rounds the blend (so a reader knows how close Σ weight·value is)."""
    row = min(lane, len(report.taps) - 1)
    fixed = getattr(sampler, "fixed_point", False)
    model = getattr(sampler, "model", "llvmpipe")
    lerp = driver_models.get(model).lerp if fixed else "float"
    arithmetic = {"fixed8": "lerp8", "unorm16": "unorm16"}.get(lerp, "float")
    return {
        "texels": [dict(t) for t in report.taps[row]],
        "level_weight": report.level_weight[row],
        "arithmetic": arithmetic,
    }


def _level(sampler: Any, coords: Any, lane: int) -> Any:
    """The mip level the implicit-LOD lookup of the quad of ``lane`` uses, where the texture
    says (``Texture.quad_lod``), else None."""
    quad_lod = getattr(sampler, "quad_lod", None)
    if quad_lod is None or not isinstance(coords, np.ndarray) or coords.shape[0] % 4:
        return None
    try:
        lod = np.asarray(quad_lod(coords))
    except Exception:  # noqa: BLE001 - a level the texture cannot tell is left out
        return None
    if lod.ndim == 0:
        return float(lod)
    return float(lod.reshape(-1)[min(lane, lod.size - 1)])


def traced_intrinsic(name: str, impl: Callable[..., Any]) -> Callable[..., Any]:
    """``impl`` reporting its arguments and result to ``ctx.trace`` (textures, derivatives)."""

    @functools.wraps(impl)
    def call(ctx: Any, *args: Any) -> Any:
        tracer = getattr(ctx, "trace", None)
        if tracer is None:
            return impl(ctx, *args)
        reporting = getattr(args[0], "reporting", None) if args else None
        if reporting is not None:  # the sampler's report path: texels and weights per lane
            sampler = reporting()
            result = impl(ctx, sampler, *args[1:])
            tracer.lookup(name, args, result, ctx.mask, sampler.report)
            return result
        result = impl(ctx, *args)
        tracer.lookup(name, args, result, ctx.mask)
        return result

    return call


def wants_lookup(name: str) -> bool:
    return name in QUAD_INTRINSICS or name.startswith("tex")
