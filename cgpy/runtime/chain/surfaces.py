"""Textures and render targets of a chain on each backend: the frame's texture, the FBOs, the
LUTs, and drawing one pass with the existing runners (``gpu.gl.GLRunner``, ``cpu.runner.
CPURunner``).

Both keep RetroArch's memory layout: a texture's row 0 is t = 0 and holds the image's top row
(the frame is uploaded so, and FBO passes draw the quad unflipped, so every FBO holds its image
the same way up); an image sits in the corner of a larger power-of-two texture whose other texels
are the clear colour (FBOs) or zero (the frame's texture).  The last pass draws the quad flipped
into the viewport, so what is read back from it, bottom row first, is the picture upright.

sRGB framebuffers encode on write and decode on read (``GL_FRAMEBUFFER_SRGB`` on while drawing
into FBOs, as RetroArch has it), on the NumPy backend as its driver model's driver does
(``cgpy.backends.numpy.srgb``); float framebuffers keep the fragment colour unclamped.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from cgpy.backends.numpy import driver_models, srgb
from cgpy.core.dataclass import dataclass
from cgpy.runtime.chain.plan import CLEAR_COLOR, FBO_CLEAR_COLOR, PassPlan, Sampling
from cgpy.runtime.host.params import Bindings, HostProgram

#: RetroArch's wrap names → the NumPy backend's
_CPU_WRAP = {"clamp_to_border": "border", "clamp_to_edge": "clamp", "repeat": "repeat",
             "mirrored_repeat": "mirror"}  # fmt: skip
_FRAMEBUFFER_SRGB = 0x8DB9
_SRGB8_ALPHA8 = 0x8C43


def filter_name(s: Sampling) -> str:
    """The runners' filter for a sampling.  Only LUTs are mipmapped (a pass's input has one
    level, ``plan._sampling``), and ``gl_load_texture_data`` gives a mipmapped LUT
    GL_LINEAR_MIPMAP_NEAREST, or GL_NEAREST_MIPMAP_NEAREST when ``NAME_linear = false``: one
    level each lookup, not trilinear."""
    if s.mipmap:
        return "linear_mipmap_nearest" if s.linear else "nearest_mipmap_nearest"
    return "linear" if s.linear else "nearest"


def embed(image: np.ndarray, texture: tuple[int, int], fill: tuple[float, ...]) -> np.ndarray:
    """``image`` (h, w, 4) in the corner of a (th, tw, 4) array filled with ``fill`` (values in
    the image's own scale)."""
    tw, th = texture
    h, w = image.shape[:2]
    out = np.empty((th, tw, 4), dtype=image.dtype)
    out[...] = np.asarray(fill, dtype=image.dtype)
    out[: min(h, th), : min(w, tw)] = image[:th, :tw]
    return out


@dataclass
class Target:
    """One FBO: its texture size, format and the sampling its reader uses; ``texture`` is what
    samplers bind (the backend's own kind)."""

    size: tuple[int, int]
    image: tuple[int, int]
    sampling: Sampling
    float_fbo: bool = False
    srgb_fbo: bool = False
    texture: Any = None
    framebuffer: Any = None


class GpuSurfaces:
    """The chain on the GPU runner: moderngl textures and framebuffers."""

    backend = "gpu"

    def __init__(self, ctx: Any = None) -> None:
        from cgpy.runtime.gpu.gl import create_context

        self.ctx = ctx if ctx is not None else create_context()
        self._made: list[Any] = []

    def _sample(self, tex: Any, s: Sampling) -> None:
        import moderngl

        from cgpy.runtime.gpu.gl import set_wrap

        filt = filter_name(s)
        if filt == "linear_mipmap_nearest":
            tex.build_mipmaps()
            tex.filter = (moderngl.LINEAR_MIPMAP_NEAREST, moderngl.LINEAR)
        elif filt == "nearest_mipmap_nearest":
            tex.build_mipmaps()
            tex.filter = (moderngl.NEAREST_MIPMAP_NEAREST, moderngl.NEAREST)
        elif filt == "nearest":
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        else:
            tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
        set_wrap(tex, s.wrap)

    def texture(self, data: np.ndarray, s: Sampling, old: Any = None) -> Any:
        """A texture of ``data`` (th, tw, 4) uint8, row 0 at t = 0; ``old`` is rewritten when it
        has that size."""
        th, tw = data.shape[:2]
        raw = np.ascontiguousarray(data, dtype=np.uint8).tobytes()
        if old is not None and old.size == (tw, th):
            old.write(raw)
            if s.mipmap:
                old.build_mipmaps()
            return old
        tex = self.ctx.texture((tw, th), 4, raw, alignment=1)
        self._made.append(tex)
        self._sample(tex, s)
        return tex

    def frame_texture(self, frame: np.ndarray, texture: tuple[int, int], s: Sampling,
                      old: Any = None) -> Any:  # fmt: skip
        """The frame (h, w, 4) uint8, bottom row first, in the corner of a texture of size
        ``texture`` (its top row at t = 0, the other texels zero).  ``old``, a texture made so
        before, is rewritten where it has that size: only the frame's rectangle, the rest is
        still zero (a frame a frame's upload, not the whole texture's)."""
        tw, th = texture
        if old is None or old.size != (tw, th):
            return self.texture(embed(np.ascontiguousarray(frame[::-1]), texture, (0, 0, 0, 0)),
                                s)  # fmt: skip
        h, w = min(frame.shape[0], th), min(frame.shape[1], tw)
        rows = np.ascontiguousarray(frame[::-1][:h, :w], dtype=np.uint8)
        old.write(rows.tobytes(), viewport=(0, 0, w, h), alignment=1)
        if s.mipmap:
            old.build_mipmaps()
        return old

    def target(self, plan: PassPlan, reader: Sampling) -> Target:
        assert plan.fbo_size is not None
        tw, th = plan.fbo_size
        t = Target(plan.fbo_size, plan.output_size, reader, plan.float_fbo, plan.srgb_fbo)
        if plan.float_fbo:
            tex = self.ctx.texture((tw, th), 4, dtype="f4")
        elif plan.srgb_fbo:
            tex = self.ctx.texture((tw, th), 4, internal_format=_SRGB8_ALPHA8)
        else:
            tex = self.ctx.texture((tw, th), 4)
        self._sample(tex, reader)
        t.texture = tex
        t.framebuffer = self.ctx.framebuffer(color_attachments=[tex])
        self._made += [tex, t.framebuffer]
        return t

    def blank(self, target: Target) -> None:
        """Clear a target to (0, 0, 0, 0), as the driver clears its feedback FBO."""
        target.framebuffer.clear(0.0, 0.0, 0.0, 0.0)

    def runner(self, vertex: HostProgram, fragment: HostProgram, size: tuple[int, int],
               flip_y: bool = False) -> Any:  # fmt: skip
        from cgpy.runtime.gpu.gl import GLRunner

        return GLRunner(vertex, fragment, size, self.ctx, flip_y=flip_y)

    def draw(self, runner: Any, bindings: Bindings, target: Target | None) -> None:
        if target is None:
            self.ctx.disable_direct(_FRAMEBUFFER_SRGB)
            runner.draw(bindings, CLEAR_COLOR[:3])
            return
        self.ctx.enable_direct(_FRAMEBUFFER_SRGB)
        try:
            runner.draw(bindings, FBO_CLEAR_COLOR, target=(target.framebuffer, target.image))
        finally:
            self.ctx.disable_direct(_FRAMEBUFFER_SRGB)
        if target.sampling.mipmap:
            target.texture.build_mipmaps()

    def screen(self, runner: Any) -> np.ndarray:
        """The viewport as (h, w, 4) uint8, bottom row first (the picture upright)."""
        w, h = runner.size
        data = runner.fbo.read(components=4, alignment=1)
        return np.frombuffer(data, dtype=np.uint8).reshape(h, w, 4).copy()

    def release(self) -> None:
        for obj in reversed(self._made):
            obj.release()
        self._made = []


class CpuSurfaces:
    """The chain on the CPU runner: NumPy ``Texture`` objects made from each pass's
    framebuffer."""

    backend = "numpy"

    def __init__(self, precision: str = "float32", gpu_model: str = "llvmpipe") -> None:
        self.precision = precision
        self.gpu_model = gpu_model

    def texture(self, data: np.ndarray, s: Sampling, old: Any = None,
                fmt: str = "rgba8") -> Any:  # fmt: skip
        from cgpy.backends.numpy.texture import Texture

        return Texture.from_image(data, filter=filter_name(s),  # type: ignore[arg-type]
                                  wrap=_CPU_WRAP[s.wrap], top_first=False,  # type: ignore[arg-type]
                                  format=fmt, model=self.gpu_model)  # type: ignore[arg-type]

    def frame_texture(self, frame: np.ndarray, texture: tuple[int, int], s: Sampling,
                      old: Any = None) -> Any:  # fmt: skip
        """The frame in the corner of a texture of zeros, its top row at t = 0."""
        return self.texture(embed(np.ascontiguousarray(frame[::-1]), texture, (0, 0, 0, 0)), s)

    def target(self, plan: PassPlan, reader: Sampling) -> Target:
        assert plan.fbo_size is not None
        return Target(plan.fbo_size, plan.output_size, reader, plan.float_fbo, plan.srgb_fbo)

    def blank(self, target: Target) -> None:
        """A texture of (0, 0, 0, 0) in the target's size and format."""
        tw, th = target.size
        if target.float_fbo or target.srgb_fbo:
            data = np.zeros((th, tw, 4), np.float32)
            target.texture = self.texture(data, target.sampling, fmt="float")
        else:
            target.texture = self.texture(np.zeros((th, tw, 4), np.uint8), target.sampling)

    def runner(self, vertex: HostProgram, fragment: HostProgram, size: tuple[int, int],
               flip_y: bool = False) -> Any:  # fmt: skip
        from cgpy.runtime.cpu.runner import CPURunner

        return CPURunner(vertex, fragment, size, precision=self.precision,
                         gpu_model=self.gpu_model, flip_y=flip_y)  # fmt: skip

    def draw(self, runner: Any, bindings: Bindings, target: Target | None) -> None:
        # an FBO is cleared to transparent black before its pass draws, as on the GPU: what the
        # quad leaves uncovered reads alpha 0 in later passes (the window keeps alpha 1)
        clear = FBO_CLEAR_COLOR
        fb = runner.draw(bindings, CLEAR_COLOR[:3] if target is None else clear)
        if target is None:
            return
        if target.float_fbo:
            data = embed(fb.color.astype(np.float32), target.size, clear)
            target.texture = self.texture(data, target.sampling, fmt="float")
        elif target.srgb_fbo:
            # stored as the driver encodes it; readers get each texel decoded, then filtered
            # in float (kept here as the decoded floats), as llvmpipe samples sRGB8
            rule = driver_models.get(self.gpu_model).srgb
            linear = np.empty(fb.color.shape, np.float32)
            linear[..., :3] = srgb.decode8(srgb.encode8(fb.color[..., :3], rule), rule)
            linear[..., 3] = fb.color8[..., 3] / np.float32(255)  # alpha is not encoded
            data = embed(linear, target.size, clear)
            target.texture = self.texture(data, target.sampling, fmt="float")
        else:
            fill = tuple(round(c * 255) for c in clear)
            data = embed(fb.color8, target.size, fill)
            target.texture = self.texture(data, target.sampling)

    def screen(self, runner: Any) -> np.ndarray:
        return np.ascontiguousarray(runner.framebuffer.color8).copy()

    def release(self) -> None:
        pass
