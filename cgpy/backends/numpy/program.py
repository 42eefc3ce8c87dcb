"""A NumPy-backend program ready to run: the emitted source compiled, and its interface bound.

``NumpyProgram.run_vertex`` / ``run_fragment`` take the CPU pipeline's stage I/O (dicts keyed by
canonical binding, each ``(N, 4)``) and the uniforms (keyed by ``InterfaceVar.cg_name``),
build the entry function's arguments from the program's interface, run it with NaN/Inf
flowing silently as on a GPU, and return the outputs keyed by binding, padded to ``(N, 4)``
with (0, 0, 0, 1) like the GLSL backend's varyings.
"""

from __future__ import annotations

import linecache
import math
from collections.abc import Mapping
from types import SimpleNamespace
from typing import Any

import numpy as np

from cgpy.backends.numpy import runtime as rt
from cgpy.backends.numpy.emit import EmitResult
from cgpy.backends.numpy.geometry import GeometryOutput, assemble
from cgpy.backends.numpy.trace import traced_intrinsic, wants_lookup
from cgpy.backends.numpy.values import value_shape, zero_code
from cgpy.core.dataclass import replace
from cgpy.core.diagnostics import error
from cgpy.core.source import Span
from cgpy.ir import nodes as ir
from cgpy.ir.binding import attribute_location
from cgpy.ir.types import (
    ArrayType,
    MatrixType,
    SamplerType,
    ScalarKind,
    StructType,
    Type,
    component_count,
    scalar_kind,
)

_Path = tuple[ir.Access, ...]
_DEFAULT_VARYING = np.array([0.0, 0.0, 0.0, 1.0])


class NumpyProgram:
    """One compiled entry point of the NumPy backend (see ``cgpy.backends.numpy.backend.load``)."""

    def __init__(
        self,
        program: ir.Program,
        emitted: EmitResult,
        *,
        precision: str = "float32",
        check: bool = False,
        max_loop_iterations: int = 1 << 16,
    ):
        self.program = program
        self.source = emitted.source
        self.precision = precision
        self.check = check
        #: check mode: site index → span of the operation (``nonfinite_site`` indexes it)
        self.sites: list[Span | None] = list(emitted.sites)
        self.dtypes = rt.dtypes_for(precision)
        self.float_dtype = self.dtypes[ScalarKind.FLOAT]
        missing = sorted(n for n, impl in emitted.intrinsics.items() if impl is None)
        if missing:
            raise error(
                "E3302",
                "the NumPy backend has no implementation of " + ", ".join(missing),
            )
        #: trace mode: hook index → site (``numpy_trace``); empty when not traced
        self.trace_sites = list(emitted.trace_sites)
        impls = dict(emitted.intrinsics)
        if self.trace_sites:
            impls = {
                n: traced_intrinsic(n, f) if f is not None and wants_lookup(n) else f
                for n, f in impls.items()
            }
        cg = SimpleNamespace(**impls)
        self.namespace: dict[str, Any] = {
            "np": np,
            "rt": rt,
            "cg": cg,
            "dt": rt.DTypes(self.dtypes),
            "LOOP_LIMIT": max_loop_iterations,
        }
        filename = f"<cgpy-numpy {program.source_name}:{program.entry.name}>"
        linecache.cache[filename] = (
            len(self.source),
            None,
            self.source.splitlines(keepends=True),
            filename,
        )
        try:
            code = compile(self.source, filename, "exec")
        except (SyntaxError, RecursionError, MemoryError) as e:
            # Python's own limits: 100 levels of indentation, 20 nested loops
            raise error(
                "E3307",
                f"'{program.entry.name}' nests statements too deeply for the NumPy backend "
                f"({type(e).__name__}: {getattr(e, 'msg', e)})",
                program.entry.span,
                "the GLSL backend takes it; the NumPy backend writes one Python block a level",
            ) from None
        with np.errstate(all="ignore"):
            exec(code, self.namespace)
        self._entry = self.namespace[emitted.entry_name]
        self._init_globals = self.namespace["init_globals"]
        self._global_names = emitted.global_names
        self._leaves: dict[ir.Variable | None, dict[_Path, ir.InterfaceVar]] = {}
        for iv in program.interface:
            self._leaves.setdefault(iv.root, {})[iv.path] = iv

    @property
    def stage(self) -> ir.Stage:
        return self.program.stage

    def site_span(self, site: int) -> Span | None:
        """The span of check-mode site ``site`` (None for -1)."""
        return self.sites[site] if 0 <= site < len(self.sites) else None

    # -- running
    def run_vertex(
        self,
        attributes: Mapping[str, Any],
        uniforms: Mapping[str, Any] | None = None,
        *,
        textures: Mapping[str, Any] | None = None,
        count: int | None = None,
        tracer: Any = None,
    ) -> dict[str, np.ndarray]:
        """Run a vertex program over ``N`` vertices.

        ``attributes``: ``"ATTR0"``..``"ATTR15"`` (or a semantic's canonical binding such as
        ``"POSITION"``, which means its aliased attribute) → ``(N, 4)``; a parameter reads the
        leading components its type needs, missing attributes read (0, 0, 0, 1).
        Returns ``{binding: (N, 4)}`` (``"POSITION"``, ``"TEXCOORD0"``, ...).
        """
        if self.program.stage is not ir.Stage.VERTEX:
            raise error("E3304", "run_vertex needs a vertex program")
        attrs: dict[str, Any] = {}
        for key, value in attributes.items():
            loc = attribute_location(key)
            attrs[f"ATTR{loc}" if loc is not None else key] = value
        n = _lane_count(attrs, count)
        return self._run(n, attrs, uniforms or {}, textures or {}, None, tracer)

    def run_fragment(
        self,
        inputs: Mapping[str, Any],
        uniforms: Mapping[str, Any] | None = None,
        *,
        helper: np.ndarray | None = None,
        textures: Mapping[str, Any] | None = None,
        count: int | None = None,
        tracer: Any = None,
    ) -> dict[str, np.ndarray]:
        """Run a fragment program over ``F`` fragments laid out in 2×2 quads.

        ``inputs``: ``"TEXCOORD0"``, ``"COLOR0"``, ``"WPOS"`` ... → ``(F, 4)``, ``"FACE"`` →
        ``(F,)`` (±1); lanes ``4q..4q+3`` are one quad (see ``numpy_runtime``).  ``helper``
        marks lanes computed only for derivatives (they run, but report no NaN sites).
        Returns ``"COLOR0"``.. ``(F, 4)``, ``"DEPTH"`` ``(F,)`` if written, ``"discard"`` ``(F,)``
        bool, and in check mode ``"nonfinite_site"`` ``(F,)`` (index into ``sites``, -1: none).
        """
        if self.program.stage is not ir.Stage.FRAGMENT:
            raise error("E3304", "run_fragment needs a fragment program")
        n = _lane_count(inputs, count)
        padded = -n % 4
        if padded:  # derivatives need whole quads: repeat the last lane
            inputs = {k: _pad_lanes(np.asarray(v), padded) for k, v in inputs.items()}
            if helper is not None:
                helper = np.concatenate([np.asarray(helper, bool), np.ones(padded, bool)])
        out = self._run(n + padded, inputs, uniforms or {}, textures or {}, helper, tracer)
        if padded:
            out = {k: v[:n] for k, v in out.items()}
        return out

    def run_geometry(
        self,
        inputs: Mapping[str, Any],
        uniforms: Mapping[str, Any] | None = None,
        *,
        textures: Mapping[str, Any] | None = None,
        count: int | None = None,
    ) -> GeometryOutput:
        """Run a geometry program over ``P`` primitives at once (one lane each).

        ``inputs``: ``"POSITION"``, ``"TEXCOORD0"`` ... → ``(P, V, 4)``, the vertex program's
        outputs for the ``V`` vertices of each primitive, in the primitive's order;
        ``"PRIMITIVEID"`` → ``(P,)`` (default: 0, 1, 2, ...).  Returns what the program
        emitted, assembled into output primitives (``numpy.geometry.assemble``).
        """
        p = self.program
        if p.stage is not ir.Stage.GEOMETRY or p.primitives is None:
            raise error("E3304", "run_geometry needs a geometry program")
        n = _lane_count(inputs, count)
        varyings = dict(inputs)
        varyings.setdefault("PRIMITIVEID", np.arange(n, dtype=np.float64))
        ctx = self._execute(n, varyings, uniforms or {}, textures or {}, None, None)[0]
        prims = p.primitives
        return assemble(ctx.emitted, n, prims.output, prims.max_vertices, self.float_dtype)

    def _execute(
        self,
        n: int,
        varyings: Mapping[str, Any],
        uniforms: Mapping[str, Any],
        textures: Mapping[str, Any],
        helper: np.ndarray | None,
        tracer: Any,
    ) -> tuple[rt.LaneContext, Any]:
        """Bind the inputs, run the entry; its lane context and its result."""
        p = self.program
        ctx = rt.LaneContext(n, p.stage, self.dtypes, check=self.check)
        ctx.trace = tracer  # trace mode: the hooks report to it (``numpy_trace``)
        bind = _Binder(self, n, varyings, uniforms, textures)
        g = SimpleNamespace()
        with np.errstate(all="ignore"):
            for gv in p.globals:
                if gv.var.storage is ir.Storage.UNIFORM:
                    setattr(g, self._global_names[gv.var], bind.root(gv.var))
            self._init_globals(ctx, g)
            args = []
            for param in p.entry.params:
                if param.direction is ir.Direction.OUT:
                    args.append(self.zero(param.var.type))
                else:
                    args.append(bind.root(param.var))
            result = self._entry(ctx, g, *args)
        return ctx, result

    def _run(
        self,
        n: int,
        varyings: Mapping[str, Any],
        uniforms: Mapping[str, Any],
        textures: Mapping[str, Any],
        helper: np.ndarray | None,
        tracer: Any = None,
    ) -> dict[str, np.ndarray]:
        p = self.program
        ctx, result = self._execute(n, varyings, uniforms, textures, helper, tracer)
        outs = [q for q in p.entry.params if q.direction is not ir.Direction.IN]
        roots: dict[ir.Variable | None, Any] = {}
        if outs:
            roots[None] = result[0]
            for q, v in zip(outs, result[1:], strict=True):
                roots[q.var] = v
        else:
            roots[None] = result
        out: dict[str, np.ndarray] = {}
        # a leaf cgc packed beside another (TEX0.z) fills its components after that one
        for iv in sorted(p.outputs(), key=lambda iv: iv.component > 0):
            v = _follow(roots.get(iv.root), iv.path)
            if v is None:
                continue
            key = iv.binding or iv.cg_name
            if iv.component and key in out:
                part = rt.pad4(np.broadcast_to(v, (n,) + np.shape(v)[1:]), n, self.float_dtype)
                width = component_count(iv.type)
                whole = out[key].copy()
                whole[:, iv.component : iv.component + width] = part[:, :width]
                out[key] = whole
                continue
            if key == "DEPTH":
                flat = np.asarray(v).reshape(np.shape(v)[0], -1)[:, 0]
                out[key] = np.broadcast_to(flat, (n,)).astype(self.float_dtype)
            else:
                out[key] = rt.pad4(np.broadcast_to(v, (n,) + np.shape(v)[1:]), n, self.float_dtype)
        if p.stage is ir.Stage.FRAGMENT:
            out["discard"] = ctx.discard_mask().copy()
        if self.check:
            sites = ctx.nan_site
            assert sites is not None
            if helper is not None:
                sites[np.asarray(helper, bool)] = -1
            out["nonfinite_site"] = sites
        return out

    def zero(self, t: Type) -> Any:
        return eval(zero_code(t), self.namespace)  # noqa: S307 - our own generated code


def _lane_count(arrays: Mapping[str, Any], count: int | None) -> int:
    if count is not None:
        return count
    for v in arrays.values():
        shape = np.shape(v)
        if shape:
            result: int = shape[0]
            return result
    return 1


def _pad_lanes(a: np.ndarray, k: int) -> np.ndarray:
    return np.concatenate([a, np.repeat(a[-1:], k, axis=0)])


def _follow(v: Any, path: tuple[ir.Access, ...]) -> Any:
    for step in path:
        if v is None:
            return None
        if step.member is not None:
            v = v[step.member]
        elif step.index is not None:
            v = rt.at(v, step.index)
    return v


class _Binder:
    """Builds entry arguments and uniform globals from the caller's dicts."""

    def __init__(
        self,
        prog: NumpyProgram,
        n: int,
        varyings: Mapping[str, Any],
        uniforms: Mapping[str, Any],
        textures: Mapping[str, Any],
    ):
        self.prog = prog
        self.n = n
        self.varyings = varyings
        self.uniforms = uniforms
        self.textures = textures

    def root(self, var: ir.Variable) -> Any:
        return self.build(var.type, (), self.prog._leaves.get(var, {}))

    def build(self, t: Type, path: _Path, leaves: dict[_Path, ir.InterfaceVar]) -> Any:
        iv = leaves.get(path)
        if iv is not None:
            return self.leaf(iv, t)
        if isinstance(t, StructType):
            return {
                f.name: self.build(f.type, path + (ir.Access(member=f.name),), leaves)
                for f in t.fields
            }
        if isinstance(t, ArrayType) and any(len(k) > len(path) for k in leaves):
            return rt.stack(
                [self.build(t.element, path + (ir.Access(index=i),), leaves) for i in range(t.size)]
            )
        return self.prog.zero(t)

    def leaf(self, iv: ir.InterfaceVar, t: Type) -> Any:
        if iv.variability is ir.Variability.UNIFORM:
            return self.uniform(iv, t)
        return self.varying(iv, t)

    def uniform(self, iv: ir.InterfaceVar, t: Type) -> Any:
        name = iv.cg_name
        if name in self.textures:
            value = self.textures[name]
        elif name in self.uniforms:
            value = self.uniforms[name]
        elif isinstance(t, SamplerType) or (
            isinstance(t, ArrayType) and isinstance(t.element, SamplerType)
        ):
            value = None
        elif iv.default is not None:
            value = iv.default
        else:
            return self.prog.zero(t)
        if isinstance(t, SamplerType):
            return value
        if isinstance(t, ArrayType) and isinstance(t.element, SamplerType):
            return list(value) if value is not None else [None] * t.size
        kind = scalar_kind(_base(t))
        if kind is None:
            raise error("E3304", f"uniform {name} of type {t} cannot be set from the host")
        dtype = self.prog.dtypes[kind]
        shape = value_shape(t)
        a = np.asarray(value)
        a = (a != 0) if kind is ScalarKind.BOOL else a.astype(dtype)
        if a.shape == shape:
            return a.reshape((1,) + shape)
        if a.ndim == len(shape) + 1 and a.shape[1:] == shape and a.shape[0] in (1, self.n):
            return a  # one value per lane
        if a.size == math.prod(shape):
            return a.reshape((1,) + shape)
        raise error(
            "E3304",
            f"uniform {name} is {t} (shape {shape}); got a value of shape {np.shape(value)}",
            iv.span,
        )

    def varying(self, iv: ir.InterfaceVar, t: Type) -> Any:
        if iv.per_vertex:  # an AttribArray: (P, V, 4) in, one element per vertex
            assert isinstance(t, ArrayType)
            whole = self.varyings.get(iv.binding or iv.cg_name)
            elements = []
            for k in range(iv.per_vertex):
                one = _Binder(self.prog, self.n, {}, {}, {})
                if whole is not None:
                    one.varyings = {iv.binding or iv.cg_name: np.asarray(whole)[:, k]}
                elements.append(one.varying(replace(iv, per_vertex=0), t.element))
            return rt.stack(elements)
        if self.prog.stage is ir.Stage.GEOMETRY and self.varyings.get(iv.binding or "") is not None:
            a = np.asarray(self.varyings[iv.binding or ""])
            if a.ndim == 3:  # a per-vertex semantic read outside an AttribArray: vertex 0
                self.varyings = {**self.varyings, iv.binding or "": a[:, 0]}
        kind = scalar_kind(t)
        if kind is None:
            raise error("E3304", f"varying {iv.cg_name} of type {t} is not numeric", iv.span)
        binding = iv.binding or iv.cg_name
        loc = attribute_location(binding) if self.prog.stage is ir.Stage.VERTEX else None
        if loc is not None:
            binding = f"ATTR{loc}"
        if isinstance(t, MatrixType):  # one attribute per row
            rows = [
                self._read(f"ATTR{loc + r}" if loc is not None else binding, t.cols)
                for r in range(t.rows)
            ]
            a = np.stack(rows, axis=1)
        else:
            width = component_count(t)
            a = self._read(binding, iv.component + width)[:, iv.component :]
            if value_shape(t) == ():
                a = a[:, 0]
        if kind is ScalarKind.BOOL:
            return a != 0
        return a.astype(self.prog.dtypes[kind], copy=False)

    def _read(self, binding: str, width: int) -> np.ndarray:
        a = self.varyings.get(binding)
        if a is None:
            return _DEFAULT_VARYING[None, :width]
        a = np.asarray(a)
        if a.ndim == 1:
            a = a[:, None]
        if a.shape[1] < width:
            fill = _DEFAULT_VARYING[a.shape[1] : width].astype(a.dtype)
            a = np.concatenate([a, np.broadcast_to(fill, (a.shape[0], fill.shape[0]))], axis=1)
        return a[:, :width]


def _base(t: Type) -> Type:
    while isinstance(t, ArrayType):
        t = t.element
    return t
