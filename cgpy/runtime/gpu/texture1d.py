"""1D textures for the GPU runner, which moderngl does not make: a GL_TEXTURE_1D object made
with the driver's own GL entry points (GLVND's libOpenGL, or libGL) on the current context.

It offers what the runner uses of a moderngl texture: ``use(location)`` and ``release()``.
``clamp_cube_map`` sets the wrap modes of a moderngl cube map, which has no ``repeat_x``.
"""

from __future__ import annotations

import ctypes
from typing import TYPE_CHECKING, Any

from cgpy.core.diagnostics import error

if TYPE_CHECKING:
    import numpy as np

_TEXTURE_1D = 0x0DE0
_TEXTURE_BINDING_1D = 0x8068
_TEXTURE0 = 0x84C0
_RGBA8, _RGBA, _UNSIGNED_BYTE = 0x8058, 0x1908, 0x1401
_UNPACK_ALIGNMENT = 0x0CF5
_MIN_FILTER, _MAG_FILTER, _WRAP_S, _WRAP_T, _WRAP_R = 0x2801, 0x2800, 0x2802, 0x2803, 0x8072
_TEXTURE_CUBE_MAP, _TEXTURE_BINDING_CUBE_MAP = 0x8513, 0x8514
_NEAREST, _LINEAR, _LINEAR_MIPMAP_LINEAR = 0x2600, 0x2601, 0x2703
_REPEAT, _CLAMP_TO_EDGE = 0x2901, 0x812F

_gl: Any = None


def _library() -> Any:
    global _gl
    if _gl is None:
        reasons = []
        for name in ("libOpenGL.so.0", "libGL.so.1"):
            try:
                _gl = ctypes.CDLL(name)
                break
            except OSError as e:
                reasons.append(str(e))
        else:
            raise error("E3010", "no OpenGL library for 1D textures (" + "; ".join(reasons) + ")")
    return _gl


class Texture1D:
    """A GL_TEXTURE_1D of RGBA8 texels (w, 4), filtered (``linear``, ``nearest``, ``mipmap``)
    and wrapped (``clamp`` or repeat) as GL's texture parameters say."""

    def __init__(self, texels: np.ndarray, filter: str, clamp: bool) -> None:
        import numpy as np

        gl = _library()
        data = np.ascontiguousarray(texels, dtype=np.uint8)
        name = ctypes.c_uint(0)
        gl.glGenTextures(1, ctypes.byref(name))
        self.glo = name.value
        # made on the active unit, whose 1D binding is put back: a sampler already placed there
        # keeps its texture
        previous = ctypes.c_int(0)
        gl.glGetIntegerv(_TEXTURE_BINDING_1D, ctypes.byref(previous))
        gl.glBindTexture(_TEXTURE_1D, self.glo)
        gl.glPixelStorei(_UNPACK_ALIGNMENT, 1)
        gl.glTexImage1D(_TEXTURE_1D, 0, _RGBA8, len(data), 0, _RGBA, _UNSIGNED_BYTE,
                        data.ctypes.data_as(ctypes.c_void_p))  # fmt: skip
        minify = magnify = _NEAREST if filter == "nearest" else _LINEAR
        if filter == "mipmap":
            gl.glGenerateMipmap(_TEXTURE_1D)
            minify = _LINEAR_MIPMAP_LINEAR
        gl.glTexParameteri(_TEXTURE_1D, _MIN_FILTER, minify)
        gl.glTexParameteri(_TEXTURE_1D, _MAG_FILTER, magnify)
        gl.glTexParameteri(_TEXTURE_1D, _WRAP_S, _CLAMP_TO_EDGE if clamp else _REPEAT)
        gl.glBindTexture(_TEXTURE_1D, previous.value)

    def use(self, location: int = 0) -> None:
        gl = _library()
        gl.glActiveTexture(_TEXTURE0 + location)
        gl.glBindTexture(_TEXTURE_1D, self.glo)

    def release(self) -> None:
        if self.glo:
            name = ctypes.c_uint(self.glo)
            _library().glDeleteTextures(1, ctypes.byref(name))
            self.glo = 0


def clamp_cube_map(tex: Any) -> None:
    """Clamp a moderngl cube map to each face's edge (S, T and R).  moderngl's TextureCube has
    no wrap properties, so GL's default REPEAT stayed: llvmpipe clamps cube maps anyway, but
    NVIDIA applies REPEAT inside each face when seamless filtering is off, as the GL spec says
    (probe ``cube_seamless``), and a linear lookup near an edge then blends the far side."""
    gl = _library()
    previous = ctypes.c_int(0)
    gl.glGetIntegerv(_TEXTURE_BINDING_CUBE_MAP, ctypes.byref(previous))
    gl.glBindTexture(_TEXTURE_CUBE_MAP, tex.glo)
    for axis in (_WRAP_S, _WRAP_T, _WRAP_R):
        gl.glTexParameteri(_TEXTURE_CUBE_MAP, axis, _CLAMP_TO_EDGE)
    gl.glBindTexture(_TEXTURE_CUBE_MAP, previous.value)
