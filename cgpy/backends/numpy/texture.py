"""Texture objects and sampling that give llvmpipe's texels, bit for bit where we could measure.

Storage follows GL: level 0 row 0 is t = 0.  ``Texture.from_image`` takes an image top row
first (as a PNG is) and flips it, so the image's top row lands at t = 1 — what a host that
flips on upload gets; pass ``top_first=False`` for arrays already in GL order
(``cgpy.runtime.assets.images.load_texture`` returns those).

Measured on Mesa 22.3 llvmpipe with RGBA8 textures (its "AoS" 8-bit path, used where every axis
wraps with REPEAT or CLAMP_TO_EDGE), every rule reproducing llvmpipe's output exactly in our
probes (with CLAMP_TO_BORDER or MIRRORED_REPEAT on an axis llvmpipe filters RGBA8 in float, as
``format="float"`` textures are, each texel read as ``k · float32(1/255)``):

* **nearest**: texel ``floor(s·w)`` in float32, wrapped (REPEAT on a non-power-of-two size
  takes ``fract(s)`` first);
* **levels → float**: the 8-bit result k is returned as ``k · float32(1/255)`` (not ``k / 255``);
* **linear**: ``u = s·w − 0.5`` in float32, rounded to 8 fraction bits; texel ``u >> 8``,
  weight ``u & 255``; lerp ``a + (((b − a)·w + 128) >> 8)`` along s, then t (then r);
* **mipmaps** (``glGenerateMipmap``): each level is the previous one sampled with that linear
  filter (clamped) at the new level's texel centres — for even sizes the rounded 2×2 average
  ``((a+b+1)>>1 + (c+d+1)>>1 + 1) >> 1``, not ``(a+b+c+d+2)>>2``;
* **LOD**: ρ² = max((∂s/∂x·w)² + (∂t/∂x·h)², (∂s/∂y·w)² + (∂t/∂y·h)²) (GL's exact ρ, squared),
  λ = ½·fast_log2(ρ²) where fast_log2 is Mesa's piecewise-linear ``e − 1 + m`` (x = m·2^e,
  m ∈ [1, 2)) — exact at powers of two, up to 0.086 low between them; magnified when λ ≤ 0;
* implicit derivatives are **per quad** from lane 0 (see ``cgpy.backends.numpy.quads``);
  explicit LOD and explicit derivatives are per lane;
* **trilinear** (LINEAR_MIPMAP_LINEAR): levels ⌊λ⌋ and ⌊λ⌋+1 (clamped to the last level with
  weight 0), weight ``⌊fract(λ)·256⌋``, the same 8-bit lerp.

Those are the ``llvmpipe`` driver model; ``model="nvidia"`` and ``model="exact"`` take the
rules of ``cgpy.backends.numpy.driver_models`` instead (8-bit weights with an exact lerp stored
in 16 bits, NVIDIA's approximate λ, box-filtered mipmaps; or the spec's exact formulas).

In trace mode (``Texture.reporting()``, used by ``cgpy debug``) every lookup also records, per
lane, the texels it blended and the weights it used (``TexelReport``); the normal path does
none of that work.

Float textures (``format="float"``) are filtered in float arithmetic, llvmpipe's SoA path: float32
weights ``u − ⌊u⌋`` and lerps ``fma(w, b − a, a)`` in float32, bilinear lookups bit for bit in
our probes (``tests/test_llvmpipe_conversions.py``; trilinear not measured).  The
``*_mipmap_nearest`` filters take the level λ rounds to.  CUBE (non-seamless, faces clamped
to edge: the 8-bit path, exact in our probes; its LOD is approximate), 1D, 3D and RECT
(unnormalised coordinates, level 0) are supported too.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from typing import Literal

import numpy as np

from cgpy.backends.numpy import driver_models
from cgpy.backends.numpy.quads import coarse_derivatives, per_quad
from cgpy.core.dataclass import dataclass, field

Kind = Literal["1D", "2D", "3D", "CUBE", "RECT"]
#: "mipmap" is LINEAR_MIPMAP_LINEAR; the two ``*_mipmap_nearest`` filters take one level each
Filter = Literal["nearest", "linear", "mipmap", "linear_mipmap_nearest", "nearest_mipmap_nearest"]
_MIPMAPPED = ("mipmap", "linear_mipmap_nearest", "nearest_mipmap_nearest")
#: GL's wrap modes: REPEAT, CLAMP_TO_EDGE, CLAMP_TO_BORDER (border colour (0, 0, 0, 0), GL's
#: default) and MIRRORED_REPEAT; the last two applied to texel indices as the GL spec says
Wrap = Literal["repeat", "clamp", "border", "mirror"]
Format = Literal["rgba8", "float"]

_F32 = np.float32
_FRACTION_BITS = 8
#: llvmpipe's unorm8 → float factor (``_normalise``)
_UNORM8_SCALE = _F32(1.0 / 255.0)


class TexelReport:
    """What one sampling call blended, per lane: ``taps[lane]`` is a list of
    ``{level, face, i, j, k, value, weight}`` (indices by the texture's dimensions, ``face`` for
    cube maps, ``value`` the stored RGBA as the lookup returns it, ``weight`` the product of the
    filter weights the sampler used), ``level_weight[lane]`` the weight of the second mip level
    of a trilinear lookup (None otherwise).  A view (``sub``) maps a subset's rows to lanes."""

    def __init__(self, n: int) -> None:
        self.taps: list[list[dict[str, object]]] = [[] for _ in range(n)]
        self.level_weight: list[float | None] = [None] * n
        self.lanes = np.arange(n)
        self.tag = 0

    def sub(self, sel: np.ndarray, tag: int | None = None) -> TexelReport:
        view = object.__new__(TexelReport)
        view.taps, view.level_weight = self.taps, self.level_weight
        view.lanes = self.lanes[sel]
        view.tag = self.tag if tag is None else tag
        return view

    def clear(self) -> None:
        for lane in self.lanes:
            self.taps[lane] = []


def fast_log2(x: np.ndarray) -> np.ndarray:
    """Mesa's ``lp_build_fast_log2``: exponent plus mantissa − 1, exact at powers of two."""
    x = np.asarray(x, dtype=np.float64)
    m, e = np.frexp(x)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = (e - 1) + (2.0 * m - 1.0)
    out = np.where(x > 0, out, -np.inf)
    return np.where(np.isposinf(x), np.inf, out)


def lerp8(a: np.ndarray, b: np.ndarray, w: np.ndarray) -> np.ndarray:
    """llvmpipe's 8-bit lerp with weight w ∈ [0, 255] (in 1/256 units)."""
    result: np.ndarray = a + (((b - a) * w + 128) >> 8)
    return result


def to_rgba(image: np.ndarray) -> np.ndarray:
    """Expand (…, C) channels to RGBA as GL does for RED, RG, RGB (missing → 0, alpha → 1)."""
    image = np.asarray(image)
    if image.ndim < 2:
        raise ValueError("a texture image needs at least one spatial axis and a channel axis")
    c = image.shape[-1]
    if c == 4:
        return image
    if c not in (1, 2, 3):
        raise ValueError(f"texture images have 1 to 4 channels, not {c}")
    one = 255 if image.dtype == np.uint8 else 1.0
    out = np.zeros((*image.shape[:-1], 4), dtype=image.dtype)
    out[..., :c] = image
    out[..., 3] = one
    return out


def quantize_rgba8(image: np.ndarray) -> np.ndarray:
    """Float texels in [0, 1] → RGBA8 as a GL upload converts them (round to nearest)."""
    if image.dtype == np.uint8:
        return image
    f = np.nan_to_num(np.asarray(image, dtype=np.float32), nan=0.0)
    result: np.ndarray = np.rint(np.clip(f, 0.0, 1.0) * _F32(255)).astype(np.uint8)
    return result


@dataclass
class Texture:
    """A texture: ``levels[l]`` is (faces, depth, height, width, 4), uint8 (RGBA8) or float32.

    ``faces`` is 6 for CUBE (GL order +X −X +Y −Y +Z −Z) and 1 otherwise; ``depth`` is 1 except
    for 3D; ``height`` is 1 for 1D.
    """

    levels: list[np.ndarray]
    kind: Kind = "2D"
    filter: Filter = "linear"
    wrap: tuple[Wrap, Wrap, Wrap] = ("repeat", "repeat", "repeat")
    lod_bias: float = 0.0
    #: the driver model (``driver_models.MODEL_NAMES``): whose filtering this texture copies
    model: str = "llvmpipe"
    #: trace mode only (``reporting``): one ``TexelReport`` per sampling call, else None
    report: list[TexelReport] | None = field(default=None, repr=False, compare=False)
    _sizes: list[tuple[int, int, int]] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if self.kind in ("CUBE", "RECT"):
            self.wrap = ("clamp", "clamp", "clamp")
        self._sizes = [(lv.shape[3], lv.shape[2], lv.shape[1]) for lv in self.levels]

    # -- construction -------------------------------------------------------------------------

    @classmethod
    def from_image(
        cls,
        image: np.ndarray,
        *,
        kind: Kind = "2D",
        filter: Filter = "linear",
        wrap: Wrap | Sequence[Wrap] = "repeat",
        top_first: bool = True,
        format: Format = "rgba8",
        model: str = "llvmpipe",
    ) -> Texture:
        """A texture from an image array: (W, C) for 1D, (H, W, C) for 2D/RECT, (D, H, W, C) for
        3D; uint8 or float in [0, 1].  With ``top_first`` row 0 of the image is t = 1."""
        if kind == "CUBE":
            raise ValueError("use Texture.cube for cube maps")
        img = to_rgba(np.asarray(image))
        if kind == "1D":
            img = img[None, None, None]
        elif kind == "3D":
            img = img[None]
            if top_first:
                img = img[:, :, ::-1]
        else:
            img = img[None, None]
            if top_first:
                img = img[:, :, ::-1]
        return cls._build(img, kind, filter, wrap, format, model)

    @classmethod
    def cube(
        cls,
        faces: Sequence[np.ndarray],
        *,
        filter: Filter = "linear",
        top_first: bool = False,
        format: Format = "rgba8",
        model: str = "llvmpipe",
    ) -> Texture:
        """A cube map from six square (H, W, C) faces in GL order +X −X +Y −Y +Z −Z.  Faces are
        taken in GL memory order (row 0 at t = 0) unless ``top_first``."""
        if len(faces) != 6:
            raise ValueError("a cube map has six faces")
        arr = np.stack([to_rgba(np.asarray(f)) for f in faces])[:, None]
        if top_first:
            arr = arr[:, :, ::-1]
        return cls._build(arr, "CUBE", filter, "clamp", format, model)

    @classmethod
    def _build(
        cls,
        level0: np.ndarray,
        kind: Kind,
        filter: Filter,
        wrap: Wrap | Sequence[Wrap],
        format: Format,
        model: str = "llvmpipe",
    ) -> Texture:
        if format == "rgba8":
            level0 = quantize_rgba8(level0)
        else:
            level0 = level0.astype(np.float32) / (255 if level0.dtype == np.uint8 else 1)
        wraps = (wrap,) * 3 if isinstance(wrap, str) else tuple(wrap) + ("repeat",) * 3
        levels = [np.ascontiguousarray(level0)]
        if filter in _MIPMAPPED and kind != "RECT":
            levels = mipmap_chain(levels[0], model)
        return cls(levels, kind, filter, (wraps[0], wraps[1], wraps[2]), model=model)

    def reporting(self) -> Texture:
        """A shallow copy (same texels) whose lookups append a ``TexelReport`` to ``report``:
        the trace mode's path; the texture itself stays on the normal one."""
        other = copy.copy(self)
        other.report = []
        return other

    # -- properties ---------------------------------------------------------------------------

    @property
    def fixed_point(self) -> bool:
        """Texels stored as RGBA8 (0..255)."""
        return self.levels[0].dtype == np.uint8

    @property
    def _aos(self) -> bool:
        """Filtered in llvmpipe's 8-bit fixed point (RGBA8).  Cube maps too, when they are not
        seamless (GL's default, and the runners'): that matches llvmpipe texel for texel, where
        its float path is within 1 level on half the pixels (measured)."""
        return self.fixed_point and self._driver.lerp == "fixed8" and self._simple_wraps

    @property
    def _simple_wraps(self) -> bool:
        """Every wrap mode of the texture's axes REPEAT or CLAMP_TO_EDGE: llvmpipe's condition
        for its 8-bit path (``lp_is_simple_wrap_mode``); CLAMP_TO_BORDER or MIRRORED_REPEAT on
        an axis send RGBA8 lookups to its float path (measured: the 8-bit rules are up to 1.3
        levels off there, the float path within 6e-8)."""
        dims = {"1D": 1, "3D": 3}.get(self.kind, 2)
        return all(m in ("repeat", "clamp") for m in self.wrap[:dims])

    @property
    def _soa8(self) -> bool:
        """RGBA8 filtered in llvmpipe's float path: each texel k read as k · float32(1/255),
        float weights and lerps."""
        return self.fixed_point and self._driver.lerp == "fixed8" and not self._simple_wraps

    @property
    def _driver(self) -> driver_models.DriverModel:
        return driver_models.get(self.model)

    @property
    def _fixed_weights(self) -> bool:
        """Bilinear weights on the 8-bit sub-texel grid (llvmpipe's RGBA8 path, NVIDIA always)."""
        return self._aos or (self.fixed_point and self._driver.lerp == "unorm16")

    @property
    def size(self) -> tuple[int, int, int]:
        """(width, height, depth) of level 0."""
        return self._sizes[0]

    @property
    def dims(self) -> int:
        return {"1D": 1, "2D": 2, "RECT": 2, "3D": 3, "CUBE": 2}[self.kind]

    # -- LOD ----------------------------------------------------------------------------------

    def lod(
        self,
        dsdx: np.ndarray,
        dtdx: np.ndarray,
        dsdy: np.ndarray,
        dtdy: np.ndarray,
        drdx: np.ndarray | None = None,
        drdy: np.ndarray | None = None,
    ) -> np.ndarray:
        """λ from the derivatives of the (normalised) coordinates, as the driver model's driver
        computes it (llvmpipe's by default)."""
        w, h, d = (_F32(v) for v in self.size)
        rule = self._driver.lod
        if rule != "mesa":
            gx = [_F32(dsdx) * w]
            gy = [_F32(dsdy) * w]
            if self.dims >= 2:
                gx.append(_F32(dtdx) * h)
                gy.append(_F32(dtdy) * h)
            if self.dims >= 3 and drdx is not None and drdy is not None:
                gx.append(_F32(drdx) * d)
                gy.append(_F32(drdy) * d)
            if rule == "nvidia":
                return driver_models.nvidia_lod(gx, gy)
            return driver_models.exact_lod(gx, gy)
        rx = np.square(_F32(dsdx) * w)
        ry = np.square(_F32(dsdy) * w)
        if self.dims >= 2:
            rx = rx + np.square(_F32(dtdx) * h)
            ry = ry + np.square(_F32(dtdy) * h)
        if self.dims >= 3 and drdx is not None and drdy is not None:
            rx = rx + np.square(_F32(drdx) * d)
            ry = ry + np.square(_F32(drdy) * d)
        return 0.5 * fast_log2(np.maximum(rx, ry))

    def exact_lod(
        self, dsdx: np.ndarray, dtdx: np.ndarray, dsdy: np.ndarray, dtdy: np.ndarray
    ) -> np.ndarray:
        """GL's λ = log2 ρ with the exact logarithm (the spec's formula), for comparison."""
        w, h, _ = self.size
        rx = np.hypot(np.asarray(dsdx) * w, np.asarray(dtdx) * h)
        ry = np.hypot(np.asarray(dsdy) * w, np.asarray(dtdy) * h)
        with np.errstate(divide="ignore"):
            result: np.ndarray = np.log2(np.maximum(rx, ry))
            return result

    def quad_lod(self, coords: np.ndarray) -> np.ndarray:
        """Implicit λ per lane for coordinates laid out in 2×2 quads (one value per quad)."""
        c = self._lod_coords(np.asarray(coords, dtype=np.float32))
        dx, dy = coarse_derivatives(c)
        zeros = np.zeros(len(c), dtype=np.float32)
        cols = [c.shape[1] > i for i in range(3)]
        return self.lod(
            dx[:, 0],
            dx[:, 1] if cols[1] else zeros,
            dy[:, 0],
            dy[:, 1] if cols[1] else zeros,
            dx[:, 2] if cols[2] else None,
            dy[:, 2] if cols[2] else None,
        )

    def _lod_coords(self, coords: np.ndarray) -> np.ndarray:
        coords = coords.reshape(len(coords), -1)
        if self.kind == "CUBE":
            face, s, t = cube_face(coords[:, :3])
            # llvmpipe picks the face per lane; derivatives across a face seam are meaningless
            return np.stack([s, t], axis=1)
        if self.kind == "RECT":
            w, h, _ = self.size
            return coords[:, :2] / np.array([w, h], dtype=np.float32)
        return coords[:, : self.dims]

    # -- sampling -----------------------------------------------------------------------------

    def sample_quads(
        self,
        coords: np.ndarray,
        bias: np.ndarray | float | None = None,
        offset: np.ndarray | None = None,
    ) -> np.ndarray:
        """Sample with implicit derivatives (``tex2D`` in a fragment program): λ per quad."""
        lod = self.quad_lod(coords)
        if bias is not None:
            lod = lod + per_quad(np.broadcast_to(np.asarray(bias, dtype=np.float64), lod.shape))
        return self.sample(coords, lod, offset)

    def sample_grad(
        self,
        coords: np.ndarray,
        dx: np.ndarray,
        dy: np.ndarray,
        offset: np.ndarray | None = None,
    ) -> np.ndarray:
        """Sample with explicit derivatives (``tex2D(s, uv, dx, dy)``): λ per lane."""
        dx = np.asarray(dx, dtype=np.float32).reshape(len(dx), -1)
        dy = np.asarray(dy, dtype=np.float32).reshape(len(dy), -1)
        if self.kind == "RECT":
            w, h, _ = self.size
            scale = np.array([w, h], dtype=np.float32)[: dx.shape[1]]
            dx, dy = dx / scale, dy / scale
        zeros = np.zeros(len(dx), dtype=np.float32)

        def col(a: np.ndarray, i: int) -> np.ndarray:
            return a[:, i] if a.shape[1] > i else zeros

        lod = self.lod(col(dx, 0), col(dx, 1), col(dy, 0), col(dy, 1), col(dx, 2), col(dy, 2))
        n = max(len(np.asarray(coords)), len(lod))
        return self.sample(coords, np.broadcast_to(lod, (n,)), offset)

    def sample(
        self,
        coords: np.ndarray,
        lod: np.ndarray | float | None = None,
        offset: np.ndarray | None = None,
    ) -> np.ndarray:
        """Texels (L, 4) float32 at coordinates (L, 1..3).  ``lod`` None samples level 0 with the
        magnification filter (λ = 0, as in a vertex program).  ``offset`` (L or 1, D) integer
        texels is added in the texels of each level sampled, as GL's ``textureOffset`` does."""
        with np.errstate(invalid="ignore", over="ignore"):
            out = self._sample(coords, lod, offset)
        if self.report:  # trace mode: the level tags were only needed inside
            for taps in self.report[-1].taps:
                for tap in taps:
                    tap.pop("_set", None)
        return out

    def _sample(
        self, coords: np.ndarray, lod: np.ndarray | float | None, offset: np.ndarray | None
    ) -> np.ndarray:
        coords = np.asarray(coords, dtype=np.float32)
        coords = coords.reshape(len(coords), -1) if coords.ndim != 1 else coords[:, None]
        n = len(coords)
        if lod is None:
            lam = np.zeros(n)
        else:
            lam = np.broadcast_to(np.asarray(lod, dtype=np.float64), (n,))
        if self.lod_bias:
            lam = lam + self.lod_bias
        face, s, t, r = self._coords(coords)
        rep = None
        if self.report is not None:
            rep = TexelReport(n)
            self.report.append(rep)
        off = (
            None
            if offset is None
            else np.broadcast_to(np.asarray(offset), (n, np.shape(offset)[-1]))
        )

        if self.filter not in _MIPMAPPED or len(self.levels) == 1:
            linear = self.filter not in ("nearest", "nearest_mipmap_nearest")
            out = self._sample_level(0, face, s, t, r, linear, off, rep)
            return self._normalise(out)
        if self.filter != "mipmap":
            return self._normalise(self._nearest_level(lam, face, s, t, r, off, rep))

        minify = lam > 0
        out = self._sample_level(0, face, s, t, r, True, off, rep)
        if minify.any():
            idx = np.nonzero(minify)[0]
            last = len(self.levels) - 1
            lm = np.minimum(lam[idx], float(last))
            level0 = np.floor(lm)
            frac = lm - level0
            level0 = level0.astype(np.int64)
            at_end = level0 >= last
            level0 = np.minimum(level0, last)
            level1 = np.minimum(level0 + 1, last)
            frac = np.where(at_end, 0.0, frac)
            sub = None if off is None else off[idx]
            subrep = None
            if rep is not None:
                subrep = rep.sub(idx)
                subrep.clear()
            out[idx] = self._trilinear(
                level0, level1, frac, face[idx], s[idx], t[idx], r[idx], sub, subrep
            )
        return self._normalise(out)

    def _nearest_level(
        self, lam: np.ndarray, face: np.ndarray, s: np.ndarray, t: np.ndarray, r: np.ndarray,
        offset: np.ndarray | None, report: TexelReport | None,
    ) -> np.ndarray:
        """LINEAR_MIPMAP_NEAREST / NEAREST_MIPMAP_NEAREST: the level λ rounds to (to nearest,
        ties to even, as llvmpipe's ``lp_build_iround``; level 0 where magnified), filtered
        within it."""
        linear = self.filter == "linear_mipmap_nearest"
        level = np.clip(np.rint(np.maximum(lam, 0.0)), 0, len(self.levels) - 1).astype(np.int64)
        out = np.empty((len(s), 4), dtype=np.int64 if self._aos else np.float64)
        for lv in np.unique(level):
            m = level == lv
            off = None if offset is None else offset[m]
            sub = None if report is None else report.sub(m)
            out[m] = self._sample_level(int(lv), face[m], s[m], t[m], r[m], linear, off, sub)
        return out

    def _normalise(self, texels: np.ndarray) -> np.ndarray:
        if self.fixed_point and self._driver.lerp == "unorm16" and self.kind != "CUBE":
            texels = driver_models.quantize_unorm16(texels)
        if self._aos:
            # llvmpipe turns an 8-bit level k into k · float32(1/255), not k / 255: an ulp
            # apart for 126 of the 256 levels (measured), which decides exact ties such as
            # xBRZ's colour distance against 30/255
            return (texels.astype(np.float32) * _UNORM8_SCALE).astype(np.float32)
        if self._soa8:  # already k · (1/255), filtered in float
            return texels.astype(np.float32)
        if self.fixed_point:
            return (texels.astype(np.float32) / _F32(255)).astype(np.float32)
        return texels.astype(np.float32)

    def _coords(self, coords: np.ndarray) -> tuple[np.ndarray, ...]:
        n = len(coords)
        zero = np.full(n, 0.5, dtype=np.float32)
        face = np.zeros(n, dtype=np.int64)
        if self.kind == "CUBE":
            face, s, t = cube_face(coords[:, :3])
            return face, s, t, zero
        if self.kind == "RECT":
            w, h, _ = self.size
            return face, coords[:, 0] / _F32(w), coords[:, 1] / _F32(h), zero
        s = coords[:, 0]
        t = coords[:, 1] if coords.shape[1] > 1 and self.dims >= 2 else zero
        r = coords[:, 2] if coords.shape[1] > 2 and self.dims >= 3 else zero
        return face, s, t, r

    def _trilinear(
        self,
        level0: np.ndarray,
        level1: np.ndarray,
        frac: np.ndarray,
        face: np.ndarray,
        s: np.ndarray,
        t: np.ndarray,
        r: np.ndarray,
        offset: np.ndarray | None = None,
        report: TexelReport | None = None,
    ) -> np.ndarray:
        a = np.empty((len(s), 4), dtype=np.int64 if self._aos else np.float64)
        b = np.empty_like(a)
        for lv in np.unique(np.concatenate([level0, level1])):
            for tag, (m, dest) in enumerate(((level0 == lv, a), (level1 == lv, b))):
                if m.any():
                    off = None if offset is None else offset[m]
                    rep = None if report is None else report.sub(m, tag)
                    dest[m] = self._sample_level(int(lv), face[m], s[m], t[m], r[m], True, off, rep)
        if self._aos:
            w = np.floor(frac * 256).astype(np.int64)[:, None]
            if report is not None:
                _level_weights(report, w[:, 0] / 256.0)
            return lerp8(a, b, w)
        if self._fixed_weights:  # NVIDIA: the level weight on the same 1/256 grid
            frac = np.floor(frac * 256 + 0.5) / 256
        if report is not None:
            _level_weights(report, frac)
        result: np.ndarray = a + frac[:, None] * (b - a)
        return result

    def _sample_level(
        self,
        level: int,
        face: np.ndarray,
        s: np.ndarray,
        t: np.ndarray,
        r: np.ndarray,
        linear: bool,
        offset: np.ndarray | None = None,
        report: TexelReport | None = None,
    ) -> np.ndarray:
        """Filtered texels of one level: int64 (0..255) for RGBA8, float64 otherwise; ``offset``
        in this level's texels; ``report`` (trace mode) gets the texels and weights."""
        store = self.levels[level]
        w, h, d = self._sizes[level]
        if offset is not None:
            shifted = [s, t, r]
            for axis, n in enumerate((w, h, d)[: offset.shape[1]]):
                shifted[axis] = (shifted[axis] + offset[:, axis] / _F32(n)).astype(np.float32)
            s, t, r = shifted
        wide = np.int64 if self._aos else np.float64
        soa8 = self._soa8

        border = "border" in self.wrap

        def read(f: np.ndarray, k: np.ndarray, j: np.ndarray, i: np.ndarray) -> np.ndarray:
            texels = store[f, k, j, i]
            if soa8:
                texels = texels.astype(np.float32) * _UNORM8_SCALE
            result: np.ndarray = texels.astype(wide)
            return result

        def data(f: np.ndarray, k: np.ndarray, j: np.ndarray, i: np.ndarray) -> np.ndarray:
            if border:  # indices outside the texture read the border colour, (0, 0, 0, 0)
                outside = (i < 0) | (i >= w) | (j < 0) | (j >= h) | (k < 0) | (k >= d)
                i, j, k = np.clip(i, 0, w - 1), np.clip(j, 0, h - 1), np.clip(k, 0, d - 1)
                picked = read(f, k, j, i)
                picked[outside] = 0
                return picked
            return read(f, k, j, i)

        axes = [(s, w, self.wrap[0]), (t, h, self.wrap[1]), (r, d, self.wrap[2])]
        if not linear:
            i, j, k = (_nearest(c, n, m) for c, n, m in axes)
            if report is not None:
                one = np.ones(len(i))
                self._report_taps(report, level, face, [(i, one)], [(j, one)], [(k, one)])
            return data(face, k, j, i)
        fixed = self._fixed_weights
        (i0, i1, fi), (j0, j1, fj), (k0, k1, fk) = (
            _linear(c, n, m, fixed, half_up=not self._aos) for c, n, m in axes
        )
        if fixed and not self._aos:  # NVIDIA: 8-bit weights, exact lerp
            fi, fj, fk = (f / float(1 << _FRACTION_BITS) for f in (fi, fj, fk))
        if report is not None:
            unit = float(1 << _FRACTION_BITS) if self._aos else 1.0
            wi, wj, wk = (f[:, 0] / unit for f in (fi, fj, fk))
            self._report_taps(
                report,
                level,
                face,
                [(i0, 1 - wi), (i1, wi)],
                [(j0, 1 - wj), (j1, wj)],
                [(k0, 1 - wk), (k1, wk)] if d > 1 else [(k0, np.ones(len(k0)))],
            )
        mix = lerp8 if self._aos else _lerp_fma32 if self._driver.lerp == "fixed8" else _lerpf
        row0 = mix(data(face, k0, j0, i0), data(face, k0, j0, i1), fi)
        row1 = mix(data(face, k0, j1, i0), data(face, k0, j1, i1), fi)
        out = mix(row0, row1, fj)
        if d > 1:
            row0 = mix(data(face, k1, j0, i0), data(face, k1, j0, i1), fi)
            row1 = mix(data(face, k1, j1, i0), data(face, k1, j1, i1), fi)
            out = mix(out, mix(row0, row1, fj), fk)
        return out

    def _report_taps(
        self,
        report: TexelReport,
        level: int,
        face: np.ndarray,
        ii: list[tuple[np.ndarray, np.ndarray]],
        jj: list[tuple[np.ndarray, np.ndarray]],
        kk: list[tuple[np.ndarray, np.ndarray]],
    ) -> None:
        """Trace mode: every texel a lane's filter reads at ``level``, with its weight (the
        product of the per-axis weights; the axes the kind does not have are left out)."""
        store = self.levels[level]
        scale = 255.0 if self.fixed_point else 1.0
        dims = self.dims
        jj = jj if dims >= 2 else jj[:1]
        kk = kk if dims >= 3 else kk[:1]
        for row, lane in enumerate(report.lanes):
            f = int(face[row])
            for k, wk in kk:
                for j, wj in jj:
                    for i, wi in ii:
                        tap: dict[str, object] = {"level": level}
                        if self.kind == "CUBE":
                            tap["face"] = f
                        tap["i"] = int(i[row])
                        if dims >= 2:
                            tap["j"] = int(j[row])
                        if dims >= 3:
                            tap["k"] = int(k[row])
                        value = store[f, k[row], j[row], i[row]].astype(np.float64) / scale
                        tap["value"] = value.astype(np.float32)
                        tap["weight"] = float(wi[row] * wj[row] * wk[row])
                        tap["_set"] = report.tag
                        report.taps[lane].append(tap)


def _level_weights(report: TexelReport, frac: np.ndarray) -> None:
    """Trace mode: a trilinear lookup's texels weighted by their level's share."""
    for row, lane in enumerate(report.lanes):
        w = float(frac[row])
        report.level_weight[lane] = w
        for tap in report.taps[lane]:
            share = w if tap.pop("_set") == 1 else 1.0 - w
            tap["weight"] = float(tap["weight"]) * share  # type: ignore[arg-type]


def _lerpf(a: np.ndarray, b: np.ndarray, w: np.ndarray) -> np.ndarray:
    result: np.ndarray = a + w * (b - a)
    return result


def _lerp_fma32(a: np.ndarray, b: np.ndarray, w: np.ndarray) -> np.ndarray:
    """llvmpipe's float lerp: ``fma(w, b − a, a)`` in float32 (measured exact on RGBA8 with
    CLAMP_TO_BORDER, whose float path it is, where float64 arithmetic is an ulp off on 3/4 of
    the lookups); float64 arrays holding float32 values in and out."""
    delta = (b - a).astype(np.float32).astype(np.float64)
    result: np.ndarray = (w * delta + a).astype(np.float32).astype(np.float64)
    return result


def _is_pot(n: int) -> bool:
    return n & (n - 1) == 0


def _wrap(i: np.ndarray, n: int, mode: Wrap) -> np.ndarray:
    if mode == "border":  # -1 and n stand for the border (see _sample_level)
        clipped: np.ndarray = np.clip(i, -1, n)
        return clipped
    if mode == "mirror":  # GL: (size - 1) - mirror((i mod 2 size) - size)
        m = np.mod(i, 2 * n)
        mirrored: np.ndarray = np.where(m < n, m, 2 * n - 1 - m)
        return mirrored
    result: np.ndarray = np.mod(i, n) if mode == "repeat" else np.clip(i, 0, n - 1)
    return result


def _prewrap(c: np.ndarray, n: int, mode: Wrap) -> np.ndarray:
    if mode == "repeat" and not _is_pot(n):
        result: np.ndarray = (c - np.floor(c)).astype(np.float32)
        return result
    return c


def _nearest(c: np.ndarray, n: int, mode: Wrap) -> np.ndarray:
    c = _prewrap(np.asarray(c, dtype=np.float32), n, mode)
    return _wrap(np.floor(c * _F32(n)).astype(np.int64), n, mode)


def _linear(
    c: np.ndarray, n: int, mode: Wrap, fixed: bool, half_up: bool = False
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    c = _prewrap(np.asarray(c, dtype=np.float32), n, mode)
    u = c * _F32(n) - _F32(0.5)
    if fixed:
        scaled = u.astype(np.float64) * (1 << _FRACTION_BITS)
        # llvmpipe rounds ties to even, NVIDIA up (measured: 4096 positions between centres)
        fx = (np.floor(scaled + 0.5) if half_up else np.rint(scaled)).astype(np.int64)
        i0 = fx >> _FRACTION_BITS
        weight = (fx & ((1 << _FRACTION_BITS) - 1))[:, None]
    else:
        fl = np.floor(u)
        i0 = fl.astype(np.int64)
        weight = (u - fl).astype(np.float64)[:, None]
    return _wrap(i0, n, mode), _wrap(i0 + 1, n, mode), weight


def mipmap_chain(level0: np.ndarray, model: str = "llvmpipe") -> list[np.ndarray]:
    """The levels ``glGenerateMipmap`` gives on llvmpipe: each level samples the previous one
    with the linear filter (clamped) at its own texel centres.  Other driver models box-filter
    even sizes (``driver_models.box_mipmap``)."""
    rule = driver_models.get(model).mipmaps
    levels = [level0]
    while True:
        prev = levels[-1]
        _, d, h, w, _ = prev.shape
        if w == 1 and h == 1 and d == 1:
            return levels
        if rule != "linear" and prev.dtype == np.uint8:
            box = driver_models.box_mipmap(prev, half_down=rule == "box_half_down")
            if box is not None:
                levels.append(box)
                continue
        nw, nh, nd = max(w // 2, 1), max(h // 2, 1), max(d // 2, 1)
        src = Texture([prev], "3D" if d > 1 else "2D", "linear", ("clamp", "clamp", "clamp"))
        s = (np.arange(nw, dtype=np.float32) + _F32(0.5)) / _F32(nw)
        t = (np.arange(nh, dtype=np.float32) + _F32(0.5)) / _F32(nh)
        r = (np.arange(nd, dtype=np.float32) + _F32(0.5)) / _F32(nd)
        rr, tt, ss = np.meshgrid(r, t, s, indexing="ij")
        faces = []
        for f in range(prev.shape[0]):
            face = np.full(ss.size, f, dtype=np.int64)
            texels = src._sample_level(0, face, ss.ravel(), tt.ravel(), rr.ravel(), True)
            faces.append(texels.reshape(nd, nh, nw, 4).astype(prev.dtype))
        levels.append(np.stack(faces))


def cube_face(direction: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """GL's cube-map face selection: (face, s, t) for directions (L, 3).  On ties the major axis
    is z, then y (llvmpipe's choice, measured)."""
    rx, ry, rz = (direction[:, i].astype(np.float32) for i in range(3))
    ax, ay, az = np.abs(rx), np.abs(ry), np.abs(rz)
    use_z = (az >= ax) & (az >= ay)
    use_y = ~use_z & (ay >= ax)
    use_x = ~use_z & ~use_y
    face = np.where(use_x, np.where(rx >= 0, 0, 1), np.where(use_y, np.where(ry >= 0, 2, 3), 0))
    face = np.where(use_z, np.where(rz >= 0, 4, 5), face)
    table = {
        0: (-rz, -ry, ax),
        1: (rz, -ry, ax),
        2: (rx, rz, ay),
        3: (rx, -rz, ay),
        4: (rx, -ry, az),
        5: (-rx, -ry, az),
    }
    sc = np.zeros_like(rx)
    tc = np.zeros_like(rx)
    ma = np.ones_like(rx)
    for f, (a, b, m) in table.items():
        sel = face == f
        sc = np.where(sel, a, sc)
        tc = np.where(sel, b, tc)
        ma = np.where(sel, m, ma)
    with np.errstate(divide="ignore", invalid="ignore"):
        half_over_ma = _F32(0.5) / ma
        s = sc * half_over_ma + _F32(0.5)
        t = tc * half_over_ma + _F32(0.5)
    return face.astype(np.int64), s.astype(np.float32), t.astype(np.float32)
