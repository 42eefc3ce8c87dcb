"""A NumPy model of the OpenGL pipeline that gives Mesa llvmpipe's pixels.

``render(attributes, indices, vertex, fragment, width, height, ...)`` draws indexed triangles
through a vertex stage and a fragment stage given as Python callables (the NumPy backend's
compiled programs, or hand-written NumPy in tests) and returns the RGBA8 image, **row 0 at the
top** (like a PNG; GL's row 0 is the bottom).  ``Framebuffer`` does the same in steps (several
draws may share it) and keeps the raw float colour, the 24-bit depth buffer, per-pixel fragment
counts and the written mask for inspection; its arrays are in GL order (row 0 at the bottom,
as ``cgpy.runtime.assets.images`` keeps images), ``Framebuffer.image()`` flips.

The pipeline, and what was measured on Mesa 22.3 llvmpipe to decide each step:

1. **Vertex stage** once per vertex: ``vertex({"ATTR0": (N,4), ...})`` returns ``"POSITION"``
   (N,4) clip coordinates and the varyings by binding (``"TEXCOORD0"``, ``"COLOR0"``, ...),
   each (N,k) and padded to 4 with (0, 0, 0, 1).
2. **Clipping** against all six planes of the view volume by splitting triangles
   (``cgpy.runtime.cpu.clip``; llvmpipe uses no guard band here, measured).  Triangles with a NaN
   position, or an infinite x, y or z, draw nothing (measured).
3. **Viewport**: window x = (x/w + 1)·W/2, y = (y/w + 1)·H/2 (GL, y up), z = (z/w + 1)/2,
   in float32; 1/w kept per vertex.
4. **Rasterization** with llvmpipe's 8-bit sub-pixel snapping and fill rule
   (``cgpy.runtime.cpu.raster``): coverage identical to llvmpipe's.
5. **Depth**: window z interpolated linearly in screen space, converted for the test as
   llvmpipe converts it for moderngl's ``DEPTH_COMPONENT24`` buffer, ``rint(z·(2²⁴−1))`` in
   float32; test LESS, ties keep the first fragment in submission order (measured: this
   predicts llvmpipe's winner in 300 of 300 near-tie cases, a float32 depth buffer in 292).
6. **Shading only what is seen.**  GL shades every covered fragment and lets the depth test
   decide; the result is the same if each pixel's winner — the lexicographic minimum of
   (depth, submission order) among fragments passing LESS against the buffer — is found first
   and only winners are shaded.  A fragment program that discards is handled exactly by
   peeling: discarded winners leave the race and the pixel's next candidate is shaded, until no
   winner discards.  One that writes ``DEPTH`` is shaded for every covered fragment and the
   race is run on its depths.
7. **Fragment quads.**  Winners are grouped by (triangle, 2×2 quad); each group is shaded as 4
   lanes, all interpolated from that triangle — lanes not won by it are *helpers*, computed
   for derivatives and never written.  Lane ``4q+k`` is at (x + (k&1), y + (k>>1)), x, y even,
   y up.  llvmpipe's derivatives are *fine*: ``ddx`` per row, ``ddy`` per column
   (``cgpy.backends.numpy.quads``); implicit texture LOD is per quad from lane 0.
8. **Interpolation**: varyings perspective-correct (screen-space barycentrics weighted by 1/w);
   ``WPOS`` = gl_FragCoord = (x + 0.5, y + 0.5, window z, 1/w interpolated linearly);
   ``FACE`` = +1 for triangles counter-clockwise in window coordinates, else −1.
9. **Colour write**: ``COLOR0`` clamped to [0, 1] and stored as ``rint(c·255)`` (ties to even,
   measured).  NaN is written as 0, +Inf as 255, −Inf as 0 (measured); the count of non-finite
   fragments is kept in ``Framebuffer.nonfinite``.  Discarded fragments write nothing.

The fragment stage gets a ``FragmentBatch``: ``batch.inputs`` (also ``batch[binding]``) holds
each varying (F,4) in ``float_dtype``, ``"WPOS"`` (F,4) and ``"FACE"`` (F,); ``batch.helper``
(F,) marks helper lanes; ``batch.x``/``batch.y`` (F,) the lanes' window pixels (GL, y up);
``batch.primitive`` (F,) the index of the source triangle in ``indices``.  F is a multiple of
4.  It returns ``"COLOR0"`` (F,4), optionally ``"DEPTH"`` (F,) and a ``"discard"`` (F,) mask.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence

import numpy as np
from numpy.typing import DTypeLike

from cgpy.backends.numpy.quads import LANES, OFFSETS
from cgpy.core.dataclass import dataclass, field, replace
from cgpy.runtime.cpu import clip, fragment_ops, raster
from cgpy.runtime.host.render_state import (
    Face,
    RenderState,
    StencilFace,
    Winding,
    alpha_passes,
    compare,
)

DEPTH_BITS = 24
DEPTH_MAX = (1 << DEPTH_BITS) - 1
_F32 = np.float32
_LOW32 = (1 << 32) - 1


@dataclass
class FragmentBatch:
    """Lanes handed to a fragment stage, in 2×2 quads (see the module docstring)."""

    inputs: dict[str, np.ndarray]
    helper: np.ndarray
    x: np.ndarray
    y: np.ndarray
    primitive: np.ndarray

    def __getitem__(self, binding: str) -> np.ndarray:
        return self.inputs[binding]

    def __contains__(self, binding: object) -> bool:
        return binding in self.inputs

    def __len__(self) -> int:
        return len(self.helper)

    @property
    def num_quads(self) -> int:
        return len(self.helper) // LANES


VertexStage = Callable[[dict[str, np.ndarray]], Mapping[str, np.ndarray]]
FragmentStage = Callable[[FragmentBatch], Mapping[str, np.ndarray]]


def pad4(a: np.ndarray, n: int, name: str) -> np.ndarray:
    """(n,) or (n,k≤4) → (n,4) float, missing components (0, 0, 0, 1) as GL fills them."""
    a = np.asarray(a, dtype=np.float64)
    if a.ndim == 1:
        a = a[:, None]
    if a.ndim != 2 or a.shape[1] > 4 or a.shape[0] not in (1, n):
        raise ValueError(f"{name}: expected ({n}, 1..4), got {a.shape}")
    out = np.zeros((n, 4))
    out[:, 3] = 1.0
    out[:, : a.shape[1]] = a
    return out


@dataclass
class _Primitives:
    """Clipped, set-up triangles with their per-vertex data in edge order."""

    setup: raster.Setup
    source: np.ndarray
    #: (K, 3, 2 + 4V): screen-space planes (value = [0]·x + [1]·y + [2]) of 1/w, window z and
    #: each varying component times 1/w — dividing the last by the first is perspective-correct
    coef: np.ndarray
    names: list[str]
    #: (K, 3, 1 + 4V) float32: llvmpipe's own coefficients (``raster.llvmpipe_coefficients``)
    #: of 1/w and each varying component times 1/w, which the fragments' varyings are
    #: interpolated from (depth keeps ``coef``)
    lp_coef: np.ndarray | None = None


@dataclass
class Framebuffer:
    """An RGBA8 colour buffer with a 24-bit depth buffer, GL row order (row 0 at the bottom)."""

    width: int
    height: int
    clear_color: Sequence[float] = (0.0, 0.0, 0.0, 1.0)
    clear_depth: float = 1.0
    clear_stencil: int = 0
    #: whose float → RGBA8 conversion the colour write copies (``driver_models``)
    gpu_model: str = "llvmpipe"
    color8: np.ndarray = field(init=False)
    color: np.ndarray = field(init=False)
    depth24: np.ndarray = field(init=False)
    stencil8: np.ndarray = field(init=False)
    coverage: np.ndarray = field(init=False)
    written: np.ndarray = field(init=False)
    nonfinite: int = field(init=False, default=0)

    def __post_init__(self) -> None:
        self.clear()

    def clear(self) -> None:
        rgba = list(self.clear_color) + [1.0] * (4 - len(self.clear_color))
        c = np.asarray(rgba[:4], dtype=np.float32)
        self.color = np.broadcast_to(c, (self.height, self.width, 4)).copy()
        self.color8 = np.broadcast_to(self._unorm8(c), (self.height, self.width, 4)).copy()
        d = np.rint(_F32(np.clip(self.clear_depth, 0.0, 1.0)) * _F32(DEPTH_MAX))
        self.depth24 = np.full((self.height, self.width), int(d), dtype=np.int64)
        st = int(self.clear_stencil) & fragment_ops.STENCIL_MAX
        self.stencil8 = np.full((self.height, self.width), st, dtype=np.int64)
        self.coverage = np.zeros((self.height, self.width), dtype=np.int32)
        self.written = np.zeros((self.height, self.width), dtype=bool)
        self.nonfinite = 0

    def _unorm8(self, c: np.ndarray) -> np.ndarray:
        if self.gpu_model == "llvmpipe":
            return to_unorm8(c)
        from cgpy.backends.numpy import driver_models

        return driver_models.to_unorm8(c, driver_models.get(self.gpu_model))

    @property
    def depth(self) -> np.ndarray:
        """The depth buffer as window z in [0, 1] (GL row order)."""
        return self.depth24 / DEPTH_MAX

    def image(self) -> np.ndarray:
        """The colour buffer as (H, W, 4) uint8, row 0 at the top."""
        return np.ascontiguousarray(self.color8[::-1])

    def draw(
        self,
        attributes: Mapping[str, np.ndarray],
        indices: np.ndarray,
        vertex: VertexStage,
        fragment: FragmentStage,
        *,
        depth_test: bool = True,
        float_dtype: DTypeLike = np.float32,
        fragment_inputs: Iterable[str] | None = None,
        max_lanes: int = 1 << 16,
        state: RenderState | None = None,
    ) -> None:
        """Draw indexed triangles (``indices`` (T,3)) into this framebuffer under ``state``
        (None: ``RenderState()``, depth test LESS; ``depth_test=False`` turns that test off)."""
        if state is not None and not state.is_default:
            self._draw_with_state(attributes, indices, vertex, fragment, state,
                                  float_dtype, fragment_inputs, max_lanes)  # fmt: skip
            return
        prims = self._primitives(attributes, indices, vertex, fragment_inputs)
        zplane = np.moveaxis(prims.coef[:, :, 1:2], 1, 2)
        frags = raster.rasterize(prims.setup, zplane)
        pix = frags.y * self.width + frags.x
        self.coverage += (
            np.bincount(pix, minlength=self.width * self.height)
            .reshape(self.coverage.shape)
            .astype(np.int32)
        )
        if len(frags) == 0:
            return
        z24 = to_depth24(frags.values[:, 0])
        shade = _Shader(self, prims, frags, fragment, float_dtype, max_lanes)

        alive = np.ones(len(frags), dtype=bool)
        winners = self._resolve(pix, z24, alive, depth_test)
        outputs = shade(winners)
        if outputs.depth is not None:
            self._draw_with_shader_depth(pix, alive, depth_test, shade)
            return
        while True:
            dropped = winners[outputs.discard]
            kept = winners[~outputs.discard]
            self._write(pix[kept], outputs.color[~outputs.discard], z24[kept], depth_test)
            if not len(dropped):
                return
            alive[dropped] = False
            retry = np.isin(pix, pix[dropped]) & alive
            if not retry.any():
                return
            winners = self._resolve(pix, z24, retry, depth_test)
            outputs = shade(winners)

    def _draw_with_state(
        self,
        attributes: Mapping[str, np.ndarray],
        indices: np.ndarray,
        vertex: VertexStage,
        fragment: FragmentStage,
        state: RenderState,
        float_dtype: DTypeLike,
        fragment_inputs: Iterable[str] | None,
        max_lanes: int,
    ) -> None:
        """GL's per-fragment operations in submission order: every covered fragment is shaded,
        then the k-th surviving fragment of every pixel goes through the alpha, stencil and
        depth tests, blending and the colour mask at once, k = 0, 1, ... (the fragments of
        one layer touch distinct pixels, so each layer is one vectorised step)."""
        prims = self._primitives(attributes, indices, vertex, fragment_inputs, state)
        zplane = np.moveaxis(prims.coef[:, :, 1:2], 1, 2)
        frags = raster.rasterize(prims.setup, zplane)
        pix = frags.y * self.width + frags.x
        self.coverage += (
            np.bincount(pix, minlength=self.width * self.height)
            .reshape(self.coverage.shape)
            .astype(np.int32)
        )
        if len(frags) == 0:
            return
        shade = _Shader(self, prims, frags, fragment, float_dtype, max_lanes)
        out = shade(np.arange(len(frags)))
        z24 = to_depth24(frags.values[:, 0] if out.depth is None else out.depth)
        alive = ~out.discard
        if state.alpha_test:
            alive &= alpha_passes(state, out.color[:, 3])
        front = prims.setup.front[frags.triangle]
        idx = np.nonzero(alive)[0]
        order = idx[np.lexsort((idx, pix[idx]))]
        p = pix[order]
        starts = np.r_[True, p[1:] != p[:-1]] if len(p) else np.zeros(0, dtype=bool)
        first = np.maximum.accumulate(np.where(starts, np.arange(len(p)), 0))
        rank = np.arange(len(p)) - first
        by_rank = order[np.argsort(rank, kind="stable")]
        bounds: np.ndarray | list[int] = (
            np.searchsorted(np.sort(rank), np.arange(1, rank.max() + 1)) if len(p) else []
        )
        for layer in np.split(by_rank, bounds):
            self._fragment_ops(pix[layer], out.color[layer], z24[layer], front[layer], state)

    def _fragment_ops(self, pix: np.ndarray, color: np.ndarray, z24: np.ndarray,
                      front: np.ndarray, state: RenderState) -> None:  # fmt: skip
        """Stencil test, depth test, stencil update, depth write, blending and colour mask
        for fragments at distinct pixels."""
        depth = self.depth24.reshape(-1)
        ok = np.ones(len(pix), dtype=bool)
        if state.depth_test:
            z_pass = compare(state.depth_func, z24, depth[pix])
        else:
            z_pass = ok
        if state.stencil_test:
            stencil = self.stencil8.reshape(-1)
            old = stencil[pix]
            new = old.copy()
            s_pass = np.zeros(len(pix), dtype=bool)
            for face, where in ((state.stencil_front, front), (state.stencil_back, ~front)):
                s_pass[where], new[where] = _stencil(face, old[where], z_pass[where])
            stencil[pix] = new
            ok = s_pass & z_pass
        else:
            ok = z_pass.copy()
        pix, color, z24 = pix[ok], color[ok], z24[ok]
        if not len(pix):
            return
        if state.depth_test and state.depth_mask:
            depth[pix] = z24
        self.nonfinite += int(np.count_nonzero(~np.isfinite(color.sum(axis=1, dtype=np.float64))))
        old8 = self.color8.reshape(-1, 4)[pix]
        if state.blend:
            new8 = fragment_ops.blend(state, color, old8)
            value = new8.astype(np.float32) / np.float32(255)
        else:
            new8 = self._unorm8(color)
            value = color
        mask = np.asarray(state.color_mask, dtype=bool)
        self.color8.reshape(-1, 4)[pix] = fragment_ops.masked(state, new8, old8)
        self.color.reshape(-1, 4)[pix] = np.where(mask, value, self.color.reshape(-1, 4)[pix])
        self.written.reshape(-1)[pix] = True

    def _draw_with_shader_depth(
        self, pix: np.ndarray, alive: np.ndarray, depth_test: bool, shade: _Shader
    ) -> None:
        everything = np.arange(len(pix))
        out = shade(everything)
        assert out.depth is not None
        z24 = to_depth24(out.depth)
        alive = alive & ~out.discard
        winners = self._resolve(pix, z24, alive, depth_test)
        self._write(pix[winners], out.color[winners], z24[winners], depth_test)

    def _resolve(
        self, pix: np.ndarray, z24: np.ndarray, candidates: np.ndarray, depth_test: bool
    ) -> np.ndarray:
        """Indices of the fragments that end up visible, one per pixel, among ``candidates``."""
        idx = np.nonzero(candidates)[0]
        p = pix[idx]
        flat = self.depth24.reshape(-1)
        if depth_test:
            # GL LESS, first in order wins ties: the smallest (depth, index)
            key = (z24[idx] << 32) | idx
            start = (flat << 32) - 1
            best = start.copy()
            np.minimum.at(best, p, key)
            return np.sort(best[best != start] & _LOW32)
        last = np.full(len(flat), -1, dtype=np.int64)
        np.maximum.at(last, p, idx)
        return np.sort(last[last >= 0])

    def _write(self, pix: np.ndarray, color: np.ndarray, z24: np.ndarray, depth_test: bool) -> None:
        if not len(pix):
            return
        self.nonfinite += int(np.count_nonzero(~np.isfinite(color.sum(axis=1, dtype=np.float64))))
        self.color.reshape(-1, 4)[pix] = color
        self.color8.reshape(-1, 4)[pix] = self._unorm8(color)
        self.written.reshape(-1)[pix] = True
        if depth_test:
            self.depth24.reshape(-1)[pix] = z24

    def _primitives(
        self,
        attributes: Mapping[str, np.ndarray],
        indices: np.ndarray,
        vertex: VertexStage,
        fragment_inputs: Iterable[str] | None,
        state: RenderState | None = None,
    ) -> _Primitives:
        indices = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
        n = max((len(np.asarray(a)) for a in attributes.values()), default=0)
        attrs = {k: pad4(v, n, k).astype(np.float32) for k, v in attributes.items()}
        out = vertex(attrs)
        if "POSITION" not in out:
            raise ValueError("the vertex stage wrote no POSITION")
        wanted = None if fragment_inputs is None else set(fragment_inputs)
        names = [
            k for k in out if k != "POSITION" and (wanted is None or k in wanted) and k != "PSIZE"
        ]
        per_vertex = np.concatenate(
            [pad4(out["POSITION"], n, "POSITION")] + [pad4(out[k], n, k) for k in names], axis=1
        )
        # the vertex stage computes in float32: its outputs are float32 values
        per_vertex = per_vertex.astype(np.float32).astype(np.float64)
        clipped = clip.clip_triangles(per_vertex[indices])
        v = clipped.vertices
        pos = v[..., :4].astype(np.float32)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv_w = _F32(1) / pos[..., 3]
            ndc = pos[..., :3] * inv_w[..., None]
        half_w, half_h = _F32(self.width / 2), _F32(self.height / 2)
        xw = ndc[..., 0] * half_w + half_w
        yw = ndc[..., 1] * half_h + half_h
        zw = ndc[..., 2] * _F32(0.5) + _F32(0.5)

        s = raster.setup(xw, yw, self.width, self.height)
        if state is not None:
            s = _faces(s, state)
        perm = s.perm

        def ordered(a: np.ndarray) -> np.ndarray:
            return np.take_along_axis(a, perm.reshape(perm.shape + (1,) * (a.ndim - 2)), axis=1)

        xw, yw, zw, inv_w = (ordered(a).astype(np.float64) for a in (xw, yw, zw, inv_w))
        # a vertex at w = 0 (a program that never sets its position) makes 1/w infinite and
        # its products NaN; such triangles have no area and no fragment reads them
        with np.errstate(invalid="ignore", over="ignore"):
            per_vertex = np.concatenate(
                [inv_w[..., None], zw[..., None], ordered(v[..., 4:]) * inv_w[..., None]], axis=2
            )
        coef = np.einsum("kic,kid->kcd", raster.barycentric_planes(xw, yw), per_vertex)
        if state is not None and state.polygon_offset_fill:
            coef[:, 2, 1] += polygon_offset(coef[:, 0, 1], coef[:, 1, 1], *state.polygon_offset)
        lp_coef = None
        if self.gpu_model == "llvmpipe":
            # llvmpipe premultiplies each varying by 1/w in float32 (apply_perspective_corr)
            inv_w32 = inv_w.astype(np.float32)
            with np.errstate(invalid="ignore", over="ignore"):
                varying = ordered(v[..., 4:]).astype(np.float32) * inv_w32[..., None]
            lp_values = np.concatenate([inv_w32[..., None], varying], axis=2)
            lp_coef = raster.llvmpipe_coefficients(xw, yw, lp_values)
        return _Primitives(setup=s, source=clipped.source, coef=coef, names=names,
                           lp_coef=lp_coef)  # fmt: skip


def _faces(s: raster.Setup, state: RenderState) -> raster.Setup:
    """The setup with GL's facing under ``glFrontFace`` (which ``FACE`` reads too) and the
    culled triangles no longer live."""
    front = s.front if state.front_face is Winding.CCW else ~s.front
    live = s.live
    if state.cull_face:
        keep = {Face.BACK: front, Face.FRONT: ~front, Face.FRONT_AND_BACK: np.zeros_like(front)}
        live = live & keep[state.cull_mode]
    return replace(s, front=front, live=live)


#: llvmpipe's minimum resolvable depth difference for a 24-bit depth buffer
#: (``util_get_depth_format_mrd``)
DEPTH_MRD = 1.0 / DEPTH_MAX


def polygon_offset(dzdx: np.ndarray, dzdy: np.ndarray, factor: float, units: float) -> np.ndarray:
    """``glPolygonOffset(factor, units)`` per triangle: factor · max |dz/dx|, |dz/dy| + units ·
    the depth buffer's resolvable difference."""
    slope = np.maximum(np.abs(dzdx), np.abs(dzdy))
    return np.float32(factor) * slope + np.float32(units) * DEPTH_MRD


def _stencil(
    face: StencilFace, old: np.ndarray, z_pass: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(stencil test passed, the stencil values after the face's operations)."""
    ref = face.ref & fragment_ops.STENCIL_MAX
    mask = face.value_mask
    passed = compare(face.func, np.full(len(old), ref & mask), old & mask)
    new = np.where(
        ~passed,
        fragment_ops.stencil_update(face.fail, old, ref, face.write_mask),
        np.where(
            z_pass,
            fragment_ops.stencil_update(face.depth_pass, old, ref, face.write_mask),
            fragment_ops.stencil_update(face.depth_fail, old, ref, face.write_mask),
        ),
    )
    return passed, new


@dataclass
class _Outputs:
    color: np.ndarray
    depth: np.ndarray | None
    discard: np.ndarray


class _Shader:
    """Shades chosen fragments in 2×2 quads, with helper lanes, in batches of ``max_lanes``."""

    def __init__(
        self,
        fb: Framebuffer,
        prims: _Primitives,
        frags: raster.Fragments,
        fragment: FragmentStage,
        float_dtype: DTypeLike,
        max_lanes: int,
    ) -> None:
        self.prims = prims
        self.frags = frags
        self.fragment = fragment
        self.dtype = float_dtype
        self.max_quads = max(max_lanes // LANES, 1)
        self.quads_x = (fb.width + 1) // 2
        self.quads = self.quads_x * ((fb.height + 1) // 2)

    def __call__(self, chosen: np.ndarray) -> _Outputs:
        if len(chosen) == 0:  # every fragment failed the depth test: nothing to shade
            return _Outputs(np.zeros((0, 4), np.float32), None, np.zeros(0, dtype=bool))
        f = self.frags
        tri, x, y = f.triangle[chosen], f.x[chosen], f.y[chosen]
        key = tri * self.quads + (y >> 1) * self.quads_x + (x >> 1)
        order = np.argsort(key, kind="stable")
        sorted_key = key[order]
        first = np.flatnonzero(np.r_[True, sorted_key[1:] != sorted_key[:-1]])
        groups = sorted_key[first]
        group_of_sorted = np.repeat(np.arange(len(groups)), np.diff(np.r_[first, len(key)]))
        lane_of_sorted = group_of_sorted * LANES + ((x & 1) + 2 * (y & 1))[order]
        n = len(chosen)
        color = np.zeros((n, 4), dtype=np.float32)
        depth: np.ndarray | None = None
        discard = np.zeros(n, dtype=bool)
        bounds = np.r_[first, n]
        for g0 in range(0, len(groups), self.max_quads):
            g1 = min(g0 + self.max_quads, len(groups))
            lo, hi = bounds[g0], bounds[g1]
            sel = order[lo:hi]
            out = self._run(groups[g0:g1], lane_of_sorted[lo:hi] - g0 * LANES)
            color[sel] = out.color
            discard[sel] = out.discard
            if out.depth is not None:
                if depth is None:
                    depth = np.zeros(n)
                depth[sel] = out.depth
        return _Outputs(color, depth, discard)

    def _run(self, groups: np.ndarray, live_lanes: np.ndarray) -> _Outputs:
        p = self.prims
        tri_q = groups // self.quads
        quad = groups % self.quads
        qx = (quad % self.quads_x) * 2
        qy = (quad // self.quads_x) * 2
        # with llvmpipe's own coefficients the varyings come from those: only 1/w and z here
        coef = p.coef[tri_q] if p.lp_coef is None else p.coef[tri_q, :, :2]
        # the four lanes: the value at the quad's first centre, then one step in x and/or y
        vals = np.empty((len(groups), LANES, coef.shape[2]))
        vals[:, 0] = (
            coef[:, 0] * (qx + 0.5)[:, None] + coef[:, 1] * (qy + 0.5)[:, None] + coef[:, 2]
        )
        vals[:, 1] = vals[:, 0] + coef[:, 0]
        vals[:, 2] = vals[:, 0] + coef[:, 1]
        vals[:, 3] = vals[:, 1] + coef[:, 1]
        vals = vals.reshape(-1, coef.shape[2])
        tri = np.repeat(tri_q, LANES)
        x = np.repeat(qx, LANES) + np.tile(OFFSETS[:, 0], len(groups))
        y = np.repeat(qy, LANES) + np.tile(OFFSETS[:, 1], len(groups))
        helper = np.ones(len(tri), dtype=bool)
        helper[live_lanes] = False

        one_over_w = vals[:, 0]
        if p.lp_coef is not None:
            # llvmpipe's interpolation: its float32 coefficients at the pixel, times the
            # reciprocal of the interpolated 1/w (lp_bld_interp.c)
            lp = raster.interpolate(p.lp_coef[tri], x, y)
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                varyings = lp[:, 1:] * (np.float32(1) / lp[:, :1])
        else:
            with np.errstate(divide="ignore", invalid="ignore"):
                varyings = vals[:, 2:] / one_over_w[:, None]
        dt = self.dtype
        inputs = {name: varyings[:, 4 * i : 4 * i + 4].astype(dt) for i, name in enumerate(p.names)}
        inputs["WPOS"] = np.stack([x + 0.5, y + 0.5, vals[:, 1], one_over_w], axis=1).astype(dt)
        inputs["FACE"] = np.where(p.setup.front[tri], 1.0, -1.0).astype(dt)
        batch = FragmentBatch(inputs, helper, x, y, p.source[tri])
        out = self.fragment(batch)
        if "COLOR0" not in out:
            raise ValueError("the fragment stage wrote no COLOR0")
        color = _lanes4(out["COLOR0"], len(tri))[live_lanes]
        discard = np.asarray(out.get("discard", False), dtype=bool)
        discard = np.broadcast_to(discard.reshape(-1), (len(tri),))[live_lanes]
        depth = None
        if "DEPTH" in out:
            d = np.asarray(out["DEPTH"], dtype=np.float64).reshape(-1)
            depth = np.broadcast_to(d, (len(tri),))[live_lanes]
        return _Outputs(color, depth, discard)


def _lanes4(a: np.ndarray, n: int) -> np.ndarray:
    """A fragment output as (n, 4) float32 (a uniform row broadcast; short vectors padded)."""
    a = np.asarray(a)
    if a.ndim == 2 and a.shape[1] == 4:
        a = a.astype(np.float32, copy=False)
    else:
        a = pad4(a, a.shape[0] if a.ndim else 1, "COLOR0").astype(np.float32)
    return np.broadcast_to(a, (n, 4))


def to_depth24(z: np.ndarray) -> np.ndarray:
    """Window z → the 24-bit depth llvmpipe stores and compares (float32 product, rint)."""
    zf = np.clip(np.nan_to_num(np.asarray(z, dtype=np.float32), nan=0.0), 0.0, 1.0)
    return np.rint(zf * _F32(DEPTH_MAX)).astype(np.int64)


def to_unorm8(c: np.ndarray) -> np.ndarray:
    """Fragment colour → RGBA8 as llvmpipe writes it: NaN → 0, clamp, rint(c·255)."""
    scaled = np.asarray(c, dtype=np.float32) * _F32(255)
    np.maximum(scaled, 0, out=scaled)
    np.minimum(scaled, 255, out=scaled)
    scaled[np.isnan(scaled)] = 0
    return np.rint(scaled, out=scaled).astype(np.uint8)


def render(
    attributes: Mapping[str, np.ndarray],
    indices: np.ndarray,
    vertex: VertexStage,
    fragment: FragmentStage,
    width: int,
    height: int,
    *,
    clear_color: Sequence[float] = (0.0, 0.0, 0.0, 1.0),
    depth_test: bool = True,
    float_dtype: DTypeLike = np.float32,
    fragment_inputs: Iterable[str] | None = None,
    max_lanes: int = 1 << 16,
    gpu_model: str = "llvmpipe",
    state: RenderState | None = None,
) -> np.ndarray:
    """Draw one mesh into a cleared framebuffer; the RGBA8 image (H, W, 4), row 0 at the top.
    ``gpu_model``: whose colour write to copy (``cgpy.backends.numpy.driver_models``)."""
    fb = Framebuffer(width, height, clear_color, gpu_model=gpu_model)
    fb.draw(
        attributes,
        indices,
        vertex,
        fragment,
        depth_test=depth_test,
        float_dtype=float_dtype,
        fragment_inputs=fragment_inputs,
        max_lanes=max_lanes,
        state=state,
    )
    return fb.image()
