"""What the Python source emitted by the NumPy backend calls at run time.

Every value has a leading lane axis (one lane per vertex or fragment): a scalar is ``(L,)``, a
``floatK`` ``(L, K)``, a ``floatRxC`` ``(L, R, C)`` in Cg's row order, an array of those
``(L, n, ...)``; ``L`` is the lane count ``N`` or 1 for values that are the same on every lane
(uniforms, constants), which broadcast.  A struct is a ``dict`` of its fields; an array of
structs is a ``dict`` of arrays (one per field); samplers are texture objects and arrays of
samplers Python lists.  Values are never modified in place: a write builds a new array, so
sharing one between variables is safe.

An execution mask is ``None`` (every lane active), ``False`` (no lane active) or an ``(N,)``
bool array.  ``split``/``and_``/``or_`` normalise to ``None``/``False`` where they can, so the
generated code skips ``np.where`` when every lane is active and skips a branch no lane takes.

``LaneContext`` is the ``ctx`` of intrinsic implementations (see ``cgpy.stdlib.table``): lane
count, stage, dtypes, the current mask, derivatives over 2×2 fragment quads, texture sampling
and the discard mask.

Derivatives come from ``cgpy.backends.numpy.quads`` (lanes ``4q..4q+3`` are a quad's (x, y),
(x+1, y), (x, y+1), (x+1, y+1), GL window coordinates, y up).  Our own measurement on Mesa
llvmpipe (LLVM 15, float framebuffer) agrees with that module's: ``dFdx``/``dFdy`` are *fine*
(``ddx`` is ``v(x+1, y') - v(x, y')`` within each row ``y'`` of the quad, ``ddy`` likewise per
column), and implicit texture LOD is *per quad*, from the coarse derivatives of lane 0: with
nearest-mipmap filtering of a 1024² texture under a non-linear mapping, 256 of 256 pixels
matched ``round(log2(max(|dx|, |dy|)))`` from those, only 217 from per-pixel fine ones.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from cgpy.backends.numpy import quads
from cgpy.backends.numpy.texture import Texture
from cgpy.core.diagnostics import error
from cgpy.ir.nodes import Stage
from cgpy.ir.types import ScalarKind

Mask = Any  # None | False | np.ndarray of bool, shape (N,)

#: precision name → dtype of each scalar kind.  ``half`` honours Cg's declared precisions (half
#: and fixed in float16, float in float32, as NV3x-class hardware did); ``float16`` runs every
#: floating value in float16.
PRECISIONS: dict[str, dict[ScalarKind, type[np.floating[Any]]]] = {
    "float32": {ScalarKind.FLOAT: np.float32, ScalarKind.HALF: np.float32},
    "float64": {ScalarKind.FLOAT: np.float64, ScalarKind.HALF: np.float64},
    "float16": {ScalarKind.FLOAT: np.float16, ScalarKind.HALF: np.float16},
    "half": {ScalarKind.FLOAT: np.float32, ScalarKind.HALF: np.float16},
}


def dtypes_for(precision: str) -> dict[ScalarKind, np.dtype]:
    """The dtype of every scalar kind under a precision setting (``fixed`` follows ``half``)."""
    if precision not in PRECISIONS:
        raise error(
            "E3305",
            f"unknown precision {precision!r}; expected one of {', '.join(PRECISIONS)}",
        )
    table = PRECISIONS[precision]
    return {
        ScalarKind.FLOAT: np.dtype(table[ScalarKind.FLOAT]),
        ScalarKind.HALF: np.dtype(table[ScalarKind.HALF]),
        ScalarKind.FIXED: np.dtype(table[ScalarKind.HALF]),
        ScalarKind.INT: np.dtype(np.int32),
        ScalarKind.BOOL: np.dtype(np.bool_),
    }


class DTypes:
    """``dt.float``, ``dt.half``, ... in generated code."""

    def __init__(self, table: dict[ScalarKind, np.dtype]):
        self.float = table[ScalarKind.FLOAT]
        self.half = table[ScalarKind.HALF]
        self.fixed = table[ScalarKind.FIXED]
        self.int = table[ScalarKind.INT]
        self.bool = table[ScalarKind.BOOL]


# ----------------------------------------------------------------------------- the lane context


class LaneContext:
    """Per-invocation state shared by generated code and intrinsic implementations."""

    def __init__(
        self,
        n: int,
        stage: Stage,
        dtypes: dict[ScalarKind, np.dtype],
        *,
        check: bool = False,
    ):
        self.n = n
        self.stage = stage
        self.dtypes = dtypes
        #: dtype of ``float`` values (and of sampled colours)
        self.float_dtype: np.dtype = dtypes[ScalarKind.FLOAT]
        #: dtype of ``half``/``fixed`` values
        self.half_dtype: np.dtype = dtypes[ScalarKind.HALF]
        #: the execution mask at the current intrinsic call (None: every lane)
        self.mask: Mask = None
        #: lanes that executed ``discard`` (or a failing ``clip``)
        self.discarded: Mask = False
        #: check mode: per lane, the site index of the first non-finite result (-1: none)
        self.nan_site: np.ndarray | None = np.full(n, -1, np.int32) if check else None
        #: trace mode: the ``numpy_trace.Tracer`` following some lanes (None: not traced)
        self.trace: Any = None
        #: a geometry program's emission, in program order: (mask, {binding: values}) per
        #: ``emitVertex``, (mask, None) per ``restartStrip`` (``numpy.geometry.assemble``)
        self.emitted: list[tuple[Mask, dict[str, np.ndarray] | None]] = []

    def emit_vertex(self, mask: Mask, values: dict[str, np.ndarray]) -> None:
        if mask is not False:
            self.emitted.append((mask, {b: pad4(np.broadcast_to(v, (self.n,) + np.shape(v)[1:]),
                                                self.n, self.float_dtype)
                                        for b, v in values.items()}))  # fmt: skip

    def restart_strip(self, mask: Mask) -> None:
        if mask is not False:
            self.emitted.append((mask, None))

    # -- derivatives over 2×2 quads (fragment stage); zero elsewhere and for uniform values
    def _flat(self, a: np.ndarray) -> bool:
        return self.stage is not Stage.FRAGMENT or np.shape(a)[0] == 1

    def ddx(self, a: np.ndarray) -> np.ndarray:
        """Fine x derivative: per quad row, right lane minus left lane (llvmpipe's dFdx)."""
        return np.zeros_like(a) if self._flat(a) else quads.ddx(a)

    def ddy(self, a: np.ndarray) -> np.ndarray:
        """Fine y derivative: per quad column, upper lane (y+1) minus lower lane."""
        return np.zeros_like(a) if self._flat(a) else quads.ddy(a)

    def coarse_derivatives(self, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Lane 1 − lane 0 and lane 2 − lane 0 of each quad, for all four lanes (LOD selection)."""
        if self._flat(a):
            return np.zeros_like(a), np.zeros_like(a)
        return quads.coarse_derivatives(a)

    # -- textures
    def sample(
        self,
        sampler: Any,
        coords: np.ndarray,
        *,
        lod: np.ndarray | None = None,
        bias: np.ndarray | None = None,
        dx: np.ndarray | None = None,
        dy: np.ndarray | None = None,
        compare: np.ndarray | None = None,
        offset: np.ndarray | None = None,
    ) -> np.ndarray:
        """Sample ``sampler`` (a texture object) at ``coords`` → ``(L, 4)`` in ``float_dtype``.

        ``coords`` are normalised for every kind (the intrinsics divide RECT coordinates by the
        size; a RECT ``Texture`` gets them back in texels).  ``lod`` given: that level of detail
        (plus ``bias``).  ``dx``/``dy`` given: the LOD of those derivatives, per lane.  Otherwise
        in the fragment stage the implicit LOD of GL's ``texture()``, per quad from the
        coordinates' coarse derivatives (plus ``bias``); in the vertex stage level 0.
        ``offset`` (texels) is added in the texels of each level sampled (GL's
        ``textureOffset``; a sampler without that support gets it at level 0's size);
        ``compare`` (shadow lookups) compares
        ``compare <= texel.r`` after filtering (GL compares before: exact for nearest filtering).
        Textures are ``cgpy.backends.numpy.texture.Texture``s (``sample``, ``sample_quads``,
        ``sample_grad``); an object with only ``sample(coords, lod)`` works too.
        """
        if sampler is None:  # GL: sampling an incomplete texture gives (0, 0, 0, 1)
            out = np.zeros((np.shape(coords)[0], 4), self.float_dtype)
            out[:, 3] = 1
            return out
        coords = np.asarray(coords)
        if coords.ndim == 1:
            coords = coords[:, None]
        scale = _texel_scale(sampler, coords.shape[1])
        size = _texel_scale(sampler, coords.shape[1], always=True)
        kw: dict[str, Any] = {}
        if offset is not None and isinstance(sampler, Texture):
            kw["offset"] = np.atleast_2d(np.asarray(offset))
        elif offset is not None and size is not None:
            coords = coords + np.asarray(offset, coords.dtype) / size
        if scale is not None:  # RECT textures take texel coordinates
            coords = coords * scale
            dx = None if dx is None else np.asarray(dx) * scale
            dy = None if dy is None else np.asarray(dy) * scale
        if lod is not None:
            lam = _lanes1(lod) if bias is None else _lanes1(lod) + _lanes1(bias)
            out = sampler.sample(coords, lam, **kw)
        elif dx is not None and dy is not None:
            grad = getattr(sampler, "sample_grad", None)
            if grad is not None:
                out = grad(coords, dx, dy, **kw)
            else:
                out = sampler.sample(coords, texture_lod(sampler, dx, dy))
        elif self.stage is Stage.FRAGMENT and coords.shape[0] > 1:
            implicit = getattr(sampler, "sample_quads", None)
            if implicit is not None:
                out = implicit(coords, None if bias is None else _lanes1(bias), **kw)
            else:
                ddx_, ddy_ = self.coarse_derivatives(coords)
                lam = texture_lod(sampler, ddx_, ddy_)
                out = sampler.sample(coords, lam if bias is None else lam + _lanes1(bias))
        else:
            out = sampler.sample(coords, None if bias is None else _lanes1(bias), **kw)
        out = np.asarray(out)
        if compare is not None:
            hit = (_lanes1(compare) <= out[:, 0]).astype(self.float_dtype)
            out = np.stack([hit, hit, hit, np.ones_like(hit)], axis=1)
        return out.astype(self.float_dtype, copy=False)

    def texture_size(self, sampler: Any, lod: np.ndarray) -> np.ndarray:
        """GLSL's ``textureSize``: ``(L, k)`` int32 sizes of level ``lod`` (k by the kind)."""
        lod = np.atleast_1d(np.asarray(lod, np.int64))
        if sampler is None:
            return np.zeros((lod.shape[0], 2), np.int32)
        w, h, d = sampler.size
        k = {"1D": 1, "3D": 3}.get(getattr(sampler, "kind", "2D"), 2)
        base = np.array([w, h, d][:k], np.int64)
        levels = len(getattr(sampler, "levels", [None]))
        lod = np.clip(lod, 0, max(levels - 1, 0))
        result: np.ndarray = np.maximum(base[None, :] >> lod[:, None], 1).astype(np.int32)
        return result

    def fetch(
        self, sampler: Any, texel: np.ndarray, lod: np.ndarray, offset: np.ndarray | None = None
    ) -> np.ndarray:
        """GLSL's ``texelFetch``: the unfiltered texel at integer ``texel`` of level ``lod``
        (out-of-range texels read 0, one of GL's allowed results)."""
        texel = np.asarray(texel, np.int64)
        if texel.ndim == 1:
            texel = texel[:, None]
        if offset is not None:
            texel = texel + np.asarray(offset, np.int64)
        n = max(texel.shape[0], np.shape(lod)[0] if np.ndim(lod) else 1)
        out = np.zeros((n, 4), self.float_dtype)
        if sampler is None:
            out[:, 3] = 1
            return out
        levels = sampler.levels
        lod = np.broadcast_to(np.asarray(lod, np.int64).reshape(-1), (n,))
        texel = np.broadcast_to(texel, (n, texel.shape[1]))
        scale = 255.0 if levels[0].dtype == np.uint8 else 1.0
        for lv in np.unique(lod):
            sel = np.flatnonzero(lod == lv)
            if not 0 <= lv < len(levels):
                continue
            store = levels[int(lv)]
            _, depth, height, width = store.shape[:4]
            i = texel[sel, 0]
            j = texel[sel, 1] if texel.shape[1] > 1 else np.zeros_like(i)
            k = texel[sel, 2] if texel.shape[1] > 2 else np.zeros_like(i)
            ok = (i >= 0) & (i < width) & (j >= 0) & (j < height) & (k >= 0) & (k < depth)
            good = sel[ok]
            out[good] = store[0, k[ok], j[ok], i[ok]] / scale
        return out

    # -- discard
    def discard_lanes(self, cond: np.ndarray) -> None:
        """Discard the active lanes where ``cond`` (``(L,)`` bool) holds (``clip``)."""
        cond = np.asarray(cond, bool)
        if cond.shape[0] == 1:
            hit: Mask = self.mask if bool(cond[0]) else False
        else:
            hit = and_(self.mask, cond)
        self.discarded = or_(self.discarded, hit)

    def discard_mask(self) -> np.ndarray:
        """The discard mask as an ``(N,)`` bool array."""
        return as_array(self.discarded, self.n)


def _texel_scale(sampler: Any, dims: int, always: bool = False) -> np.ndarray | None:
    """The level-0 size as a coordinate scale (for RECT textures, or ``always``)."""
    if not always and getattr(sampler, "kind", None) != "RECT":
        return None
    size = getattr(sampler, "size", None)
    if size is None:
        return None
    return np.asarray(size[:dims], np.float32)


def _lanes1(v: Any) -> np.ndarray:
    a = np.asarray(v)
    return a.reshape(a.shape[0]) if a.ndim else a.reshape(1)


def texture_lod(texture: Any, dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
    """GL's isotropic LOD, ``log2(max(|dx|, |dy|))`` with lengths in texels, for textures that
    do not compute their own (test doubles with a ``size``)."""
    size = np.asarray(getattr(texture, "size", (1, 1)), np.float64)
    dx2 = np.asarray(dx, np.float64).reshape(np.shape(dx)[0], -1)
    dy2 = np.asarray(dy, np.float64).reshape(np.shape(dy)[0], -1)
    k = min(dx2.shape[1], size.shape[0])
    rx = np.sqrt(((dx2[:, :k] * size[:k]) ** 2).sum(axis=1))
    ry = np.sqrt(((dy2[:, :k] * size[:k]) ** 2).sum(axis=1))
    with np.errstate(divide="ignore"):
        result: np.ndarray = np.log2(np.maximum(rx, ry))
        return result


# ----------------------------------------------------------------------------- masks


def as_array(m: Mask, n: int) -> np.ndarray:
    """A mask as an ``(n,)`` bool array."""
    if m is None:
        return np.ones(n, bool)
    if m is False:
        return np.zeros(n, bool)
    result: np.ndarray = m
    return result


def live(m: Mask) -> bool:
    """Whether any lane of ``m`` is active."""
    return m is None or (m is not False and bool(m.any()))


def _norm(r: np.ndarray, full: bool) -> Mask:
    if not r.any():
        return False
    if full and r.all():
        return None
    return r


def and_(m: Mask, c: np.ndarray) -> Mask:
    """Lanes active in ``m`` where the bool ``c`` (``(1,)`` or ``(N,)``) holds."""
    if m is False:
        return False
    if c.shape[0] == 1:
        return m if bool(c[0]) else False
    if m is None:
        return _norm(c, True)
    return _norm(m & c, False)


def andnot(m: Mask, c: Mask) -> Mask:
    """Lanes active in ``m`` and not in the mask ``c``."""
    if c is False or m is False:
        return m
    if c is None:
        return False
    if m is None:
        return _norm(~c, True)
    return _norm(m & ~c, False)


def or_(a: Mask, b: Mask) -> Mask:
    if a is None or b is None:
        return None
    if a is False:
        return b
    if b is False:
        return a
    return _norm(a | b, True)


def split(m: Mask, c: np.ndarray) -> tuple[Mask, Mask]:
    """(lanes of ``m`` where ``c``, lanes of ``m`` where not ``c``)."""
    if m is False:
        return False, False
    if c.shape[0] == 1:
        return (m, False) if bool(c[0]) else (False, m)
    if m is None:
        if c.all():
            return None, False
        if not c.any():
            return False, None
        return c, ~c
    t = m & c
    return _norm(t, False), _norm(m & ~c, False)


def merge(m: Mask, new: Any, old: Any) -> Any:
    """``new`` on the lanes of ``m``, ``old`` elsewhere (structs and arrays of them too)."""
    if m is None or old is None:
        return new
    if m is False:
        return old
    if type(new) is dict:
        return {k: merge(m, new[k], old[k]) for k in new}
    if type(new) is list or not isinstance(new, np.ndarray):
        return new  # samplers: no per-lane choice
    nd = max(new.ndim, old.ndim)
    return np.where(m.reshape((m.shape[0],) + (1,) * (nd - 1)), new, old)


def select(c: np.ndarray, a: Any, b: Any) -> Any:
    """Cg's ``?:`` with a scalar bool condition over struct (or any) operands."""
    if type(a) is dict:
        return {k: select(c, a[k], b[k]) for k in a}
    nd = max(a.ndim, b.ndim)
    return np.where(c.reshape((c.shape[0],) + (1,) * (nd - 1)), a, b)


# ----------------------------------------------------------------------------- values


def const(dtype: np.dtype, value: Any, shape: tuple[int, ...] = ()) -> np.ndarray:
    """A lane-uniform constant ``(1, *shape)``; Python ints wrap to 32 bits as Cg's int does."""
    if type(value) is int and np.dtype(dtype).kind in "iu":
        value = ((value + (1 << 31)) % (1 << 32)) - (1 << 31)
    return np.broadcast_to(np.asarray(value, dtype), shape).reshape((1,) + shape).copy()


def zeros(dtype: np.dtype, shape: tuple[int, ...]) -> np.ndarray:
    return np.zeros((1,) + shape, dtype)


def lanes(v: Any) -> int:
    if type(v) is dict:
        return max((lanes(x) for x in v.values()), default=1)
    if isinstance(v, np.ndarray):
        result: int = v.shape[0]
        return result
    return 1


def cast(x: np.ndarray, dtype: np.dtype) -> np.ndarray:
    return x if x.dtype == dtype else x.astype(dtype)


def to_bool(x: np.ndarray) -> np.ndarray:
    result: np.ndarray = x != 0
    return result


def dot_factored(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``dot(u, v)`` where every component of ``u`` is one value, as Mesa's compiler computes
    it: ``u.x * (v summed from its last component down)`` (``factoring``)."""
    u, v = np.asarray(u), np.asarray(v)
    with np.errstate(all="ignore"):
        s = v[..., -1]
        for k in range(v.shape[-1] - 2, -1, -1):
            s = s + v[..., k]
        out: np.ndarray = u[..., 0] * s
        return out


def smear(x: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """A scalar ``(L,)`` or one-vector ``(L, 1)`` as every component of ``(L, *shape)``."""
    n = x.shape[0]
    return np.broadcast_to(x.reshape((n,) + (1,) * len(shape)), (n,) + shape)


def reshape(x: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    return x.reshape((x.shape[0],) + shape)


def cons(dtype: np.dtype, shape: tuple[int, ...], parts: Sequence[np.ndarray]) -> np.ndarray:
    """A vector or matrix filled, row by row, with the components of ``parts`` in order."""
    n = max(p.shape[0] for p in parts)
    total = math.prod(shape)
    out = np.empty((n, total), dtype)
    k = 0
    for p in parts:
        if p.ndim == 1:
            out[:, k] = p
            k += 1
        else:
            w = math.prod(p.shape[1:])
            out[:, k : k + w] = p.reshape(p.shape[0], w)
            k += w
    return out.reshape((n,) + shape)


def stack(elements: Sequence[Any]) -> Any:
    """An array value from its elements (numeric, struct dicts, or samplers)."""
    first = elements[0]
    if type(first) is dict:
        return {k: stack([e[k] for e in elements]) for k in first}
    if not isinstance(first, np.ndarray):
        return list(elements)
    n = max(e.shape[0] for e in elements)
    out = np.empty((n, len(elements)) + first.shape[1:], first.dtype)
    for i, e in enumerate(elements):
        out[:, i] = e
    return out


def _widen(b: np.ndarray, n: int) -> np.ndarray:
    out = np.empty((max(n, b.shape[0]),) + b.shape[1:], b.dtype)
    out[...] = b
    return out


def _mask_lanes(m: Mask) -> int:
    return 1 if m is None or m is False else m.shape[0]


def _clamp_index(k: int, n: int) -> int:
    return 0 if k < 0 else (n - 1 if k >= n else k)


def _uniform_index(i: np.ndarray, n: int, what: str = "index") -> int:
    return _clamp_index(int(i[0]), n)


def at(b: Any, k: int) -> Any:
    """Element ``k`` (a Python int) of an array value, vector or matrix."""
    if type(b) is dict:
        return {f: at(v, k) for f, v in b.items()}
    if type(b) is list:
        return b[k]
    return b[:, k]


def index(b: Any, i: np.ndarray) -> Any:
    """Element ``i`` (an int ``(1,)`` or per-lane ``(N,)`` array) of an array, vector or matrix.

    Indices are clamped into range (out-of-range access is undefined in Cg and GLSL; lanes
    that are masked off may hold anything)."""
    if i.dtype.kind != "i":
        i = i.astype(np.int32)
    if type(b) is dict:
        return {f: index(v, i) for f, v in b.items()}
    if type(b) is list:
        if i.shape[0] != 1 and not (i == i[0]).all():
            raise error("E3303", "a sampler array is indexed with an index that varies per lane")
        return b[_clamp_index(int(i[0]), len(b))]
    n = b.shape[1]
    if i.shape[0] == 1:
        return b[:, _clamp_index(int(i[0]), n)]
    ii = np.clip(i, 0, n - 1)
    if b.shape[0] == 1:
        return b[0, ii]
    return b[np.arange(ii.shape[0]), ii]


def set_at(b: Any, k: int, v: Any, m: Mask) -> Any:
    """``b`` with element ``k`` replaced by ``v`` on the lanes of ``m``."""
    if m is False:
        return b
    if type(b) is dict:
        return {f: set_at(b[f], k, v[f], m) for f in b}
    if type(b) is list:
        items = list(b)
        items[k] = v
        return items
    out = _widen(b, max(lanes(v), _mask_lanes(m)))
    out[:, k] = v if m is None else merge(m, v, out[:, k])
    return out


def set_index(b: Any, i: np.ndarray, v: Any, m: Mask) -> Any:
    """``b`` with element ``i`` (per lane) replaced by ``v`` on the lanes of ``m``."""
    if m is False:
        return b
    if i.dtype.kind != "i":
        i = i.astype(np.int32)
    if type(b) is dict:
        return {f: set_index(b[f], i, v[f], m) for f in b}
    if type(b) is list:
        return set_at(b, _clamp_index(int(i[0]), len(b)), v, m)
    n = b.shape[1]
    if i.shape[0] == 1:
        return set_at(b, _clamp_index(int(i[0]), n), v, m)
    count = i.shape[0]
    out = _widen(b, count)
    vv = np.broadcast_to(v, (count,) + out.shape[2:])
    sel = np.arange(count) if m is None else np.flatnonzero(m)
    out[sel, np.clip(i[sel], 0, n - 1)] = vv[sel]
    return out


def set_swz(b: np.ndarray, comps: tuple[int, ...], v: np.ndarray, m: Mask) -> np.ndarray:
    """Vector ``b`` with components ``comps`` replaced by ``v`` on the lanes of ``m``."""
    if m is False:
        return b
    out = _widen(b, max(v.shape[0], _mask_lanes(m)))
    idx: Any = comps[0] if len(comps) == 1 else list(comps)
    out[:, idx] = v if m is None else merge(m, v, out[:, idx])
    return out


def set_mswz(
    b: np.ndarray, elements: tuple[tuple[int, int], ...], v: np.ndarray, m: Mask
) -> np.ndarray:
    """Matrix ``b`` with the ``(row, col)`` elements replaced by ``v`` on the lanes of ``m``."""
    if m is False:
        return b
    out = _widen(b, max(v.shape[0], _mask_lanes(m)))
    if len(elements) == 1:
        idx: Any = (slice(None), elements[0][0], elements[0][1])
    else:
        idx = (slice(None), [e[0] for e in elements], [e[1] for e in elements])
    out[idx] = v if m is None else merge(m, v, out[idx])
    return out


def set_member(b: dict[str, Any], field: str, v: Any, m: Mask) -> dict[str, Any]:
    out = dict(b)
    out[field] = merge(m, v, b[field])
    return out


# ----------------------------------------------------------------------------- integer arithmetic


def idiv(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """C integer division (truncates toward zero), as Cg specifies and cgc's GLSL emits."""
    q = np.floor_divide(a, b)
    fix = (a - q * b != 0) & ((a < 0) != (b < 0))
    result: np.ndarray = q + fix.astype(q.dtype)
    return result


def imod(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """C remainder (takes the sign of the dividend)."""
    result: np.ndarray = np.fmod(a, b)
    return result


# ----------------------------------------------------------------------------- checks and errors


def chk(ctx: LaneContext, m: Mask, v: np.ndarray, site: int) -> np.ndarray:
    """Check mode: record ``site`` for active lanes where ``v`` is first NaN or Inf."""
    bad = ~np.isfinite(v)
    if bad.ndim > 1:
        bad = bad.reshape(bad.shape[0], -1).any(axis=1)
    if m is False or not bad.any():
        return v
    if bad.shape[0] == 1:
        bad = np.full(ctx.n, True)
    sites = ctx.nan_site
    assert sites is not None
    bad = bad & (sites < 0)
    if m is not None:
        bad &= m
    sites[bad] = site
    return v


def expect(v: Any, dtype: np.dtype, shape: tuple[int, ...], name: str) -> Any:
    """Strict mode: an intrinsic's result must have the IR type's dtype and shape."""
    if not isinstance(v, np.ndarray) or v.dtype != dtype or v.shape[1:] != shape:
        got = f"{v.dtype}{v.shape}" if isinstance(v, np.ndarray) else type(v).__name__
        raise error(
            "E3306",
            f"intrinsic {name} returned {got}; expected {np.dtype(dtype)} (L, "
            f"{', '.join(map(str, shape))})",
        )
    return v


def loop_limit(where: str, limit: int) -> None:
    raise error(
        "E3301",
        f"{where}: loop still running after {limit} iterations on some lane "
        "(raise max_loop_iterations if it is meant to)",
    )


def pad4(v: np.ndarray, n: int, dtype: np.dtype) -> np.ndarray:
    """A varying or output as ``(n, 4)`` in ``dtype``: missing components are (0, 0, 0, 1)."""
    v = np.asarray(v)
    flat = v.reshape(v.shape[0], -1) if v.ndim > 1 else v.reshape(v.shape[0], 1)
    out = np.zeros((n, 4), dtype)
    out[:, 3] = 1
    k = min(4, flat.shape[1])
    out[:, :k] = flat[:, :k]
    return out
