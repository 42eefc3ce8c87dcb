"""The OpenGL render states a draw runs under, typed, independent of any file format.

``RenderState`` holds the per-fragment and rasterizer states both runners apply: depth test,
function and mask; face culling and the front face; blending (factors, separate factors,
equations, the constant colour); the colour mask; polygon offset; the stencil test and its
operations (front and back); polygon mode (the GPU runner only); the alpha test (which GLSL's
core profile lacks, so both runners emulate it, on 8-bit values as llvmpipe tests it:
``alpha_passes``); the point size.

``RenderState()`` is what the runners have always drawn with (the lab's ``main.c``: depth test
LESS, everything else as OpenGL starts), so ``state.is_default`` picks their fast path.  An
effect's pass (or any other caller) starts from it and replaces what it sets
(``dataclasses.replace``).  ``parse_enum`` reads the spellings of a value: GL's
(``GL_ONE_MINUS_SRC_ALPHA``, ``ONE_MINUS_SRC_ALPHA``) and CgFX's (``OneMinusSrcAlpha``,
``LEqual``, ``FuncAdd``), case-insensitively.
"""

from __future__ import annotations

from enum import Enum
from typing import TYPE_CHECKING, TypeVar

from cgpy.core.dataclass import dataclass, field

if TYPE_CHECKING:
    import numpy as np


class CompareFunc(Enum):
    """``glDepthFunc``/``glStencilFunc``/``glAlphaFunc`` functions, with their GL enums."""

    NEVER = 0x0200
    LESS = 0x0201
    EQUAL = 0x0202
    LEQUAL = 0x0203
    GREATER = 0x0204
    NOTEQUAL = 0x0205
    GEQUAL = 0x0206
    ALWAYS = 0x0207


class BlendFactor(Enum):
    ZERO = 0
    ONE = 1
    SRC_COLOR = 0x0300
    ONE_MINUS_SRC_COLOR = 0x0301
    SRC_ALPHA = 0x0302
    ONE_MINUS_SRC_ALPHA = 0x0303
    DST_ALPHA = 0x0304
    ONE_MINUS_DST_ALPHA = 0x0305
    DST_COLOR = 0x0306
    ONE_MINUS_DST_COLOR = 0x0307
    SRC_ALPHA_SATURATE = 0x0308
    CONSTANT_COLOR = 0x8001
    ONE_MINUS_CONSTANT_COLOR = 0x8002
    CONSTANT_ALPHA = 0x8003
    ONE_MINUS_CONSTANT_ALPHA = 0x8004


class BlendEquation(Enum):
    ADD = 0x8006
    MIN = 0x8007
    MAX = 0x8008
    SUBTRACT = 0x800A
    REVERSE_SUBTRACT = 0x800B


class Face(Enum):
    FRONT = 0x0404
    BACK = 0x0405
    FRONT_AND_BACK = 0x0408


class Winding(Enum):
    CW = 0x0900
    CCW = 0x0901


class StencilOp(Enum):
    ZERO = 0
    INVERT = 0x150A
    KEEP = 0x1E00
    REPLACE = 0x1E01
    INCR = 0x1E02
    DECR = 0x1E03
    INCR_WRAP = 0x8507
    DECR_WRAP = 0x8508


class PolygonMode(Enum):
    POINT = 0x1B00
    LINE = 0x1B01
    FILL = 0x1B02


#: other spellings of values (CgFX's and D3D-flavoured names), normalised as ``_key`` does
_ALIASES: dict[str, str] = {
    "funcadd": "ADD",
    "funcsubtract": "SUBTRACT",
    "funcreversesubtract": "REVERSE_SUBTRACT",
    "revsubtract": "REVERSE_SUBTRACT",
    "incrsat": "INCR",
    "decrsat": "DECR",
    "incrementwrap": "INCR_WRAP",
    "decrementwrap": "DECR_WRAP",
    "increment": "INCR",
    "decrement": "DECR",
    "srcalphasat": "SRC_ALPHA_SATURATE",
    "constantcolour": "CONSTANT_COLOR",
    "frontandback": "FRONT_AND_BACK",
    "solid": "FILL",
    "wireframe": "LINE",
}

E = TypeVar("E", bound=Enum)


def _key(text: str) -> str:
    return text.strip().lower().removeprefix("gl_").replace("_", "")


def parse_enum(kind: type[E], text: str) -> E:
    """``text`` as a value of ``kind`` in any of its spellings; ``ValueError`` naming the
    values otherwise."""
    key = _key(text)
    wanted = _ALIASES.get(key, key)
    for member in kind:
        if _key(member.name) == _key(wanted):
            return member
    names = ", ".join(m.name for m in kind)
    raise ValueError(f"'{text}' is not a {kind.__name__} ({names})")


@dataclass(frozen=True)
class StencilFace:
    """One face's stencil state: ``glStencilFuncSeparate``, ``glStencilOpSeparate`` and
    ``glStencilMaskSeparate``."""

    func: CompareFunc = CompareFunc.ALWAYS
    ref: int = 0
    value_mask: int = 0xFF
    write_mask: int = 0xFF
    fail: StencilOp = StencilOp.KEEP
    depth_fail: StencilOp = StencilOp.KEEP
    depth_pass: StencilOp = StencilOp.KEEP


@dataclass(frozen=True)
class RenderState:
    """Every state a draw applies; the defaults are the runners' long-standing ones."""

    depth_test: bool = True
    depth_func: CompareFunc = CompareFunc.LESS
    depth_mask: bool = True
    cull_face: bool = False
    cull_mode: Face = Face.BACK
    front_face: Winding = Winding.CCW
    blend: bool = False
    blend_src_rgb: BlendFactor = BlendFactor.ONE
    blend_dst_rgb: BlendFactor = BlendFactor.ZERO
    blend_src_alpha: BlendFactor = BlendFactor.ONE
    blend_dst_alpha: BlendFactor = BlendFactor.ZERO
    blend_equation_rgb: BlendEquation = BlendEquation.ADD
    blend_equation_alpha: BlendEquation = BlendEquation.ADD
    blend_color: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    color_mask: tuple[bool, bool, bool, bool] = (True, True, True, True)
    polygon_offset_fill: bool = False
    polygon_offset: tuple[float, float] = (0.0, 0.0)  # (factor, units)
    stencil_test: bool = False
    stencil_front: StencilFace = field(default_factory=StencilFace)
    stencil_back: StencilFace = field(default_factory=StencilFace)
    polygon_mode: PolygonMode = PolygonMode.FILL  # both faces (core GL has no other)
    alpha_test: bool = False
    alpha_func: CompareFunc = CompareFunc.ALWAYS
    alpha_ref: float = 0.0
    point_size: float = 1.0

    @property
    def is_default(self) -> bool:
        """True when the draw needs nothing beyond depth test LESS (the runners' fast path);
        the point size alone changes no triangle."""
        return self == RenderState(point_size=self.point_size)

    @property
    def alpha_test_active(self) -> bool:
        """Whether the alpha test can reject anything (ALWAYS passes every fragment)."""
        return self.alpha_test and self.alpha_func is not CompareFunc.ALWAYS

    @property
    def alpha_ref_f32(self) -> float:
        """The reference value as GL keeps it: clamped to [0, 1], rounded to float32."""
        import numpy as np

        return float(np.float32(min(max(float(self.alpha_ref), 0.0), 1.0)))

    @property
    def alpha_ref_unorm8(self) -> int:
        """The reference as the alpha test compares it on an RGBA8 buffer: ``rint(ref·255)``."""
        import numpy as np

        return int(np.rint(np.float32(self.alpha_ref_f32) * np.float32(255)))

    def problems(self) -> list[str]:
        """What this state holds that OpenGL would refuse (``GL_INVALID_VALUE``)."""
        out = []
        if not self.point_size > 0.0:
            out.append(f"point size {self.point_size:g} must be greater than 0")
        for name, face in (("front", self.stencil_front), ("back", self.stencil_back)):
            for what, v in (("value mask", face.value_mask), ("write mask", face.write_mask)):
                if not 0 <= v <= 0xFFFFFFFF:
                    out.append(f"{name} stencil {what} {v} is not a 32-bit mask")
        return out


def compare(
    func: CompareFunc, incoming: np.ndarray, stored: np.ndarray | np.generic | float
) -> np.ndarray:
    """GL's comparison ``incoming FUNC stored``, elementwise (False for NaN except NOTEQUAL
    and ALWAYS, as IEEE comparisons give it)."""
    import numpy as np

    a = np.asarray(incoming)
    if func is CompareFunc.NEVER:
        return np.zeros(a.shape, dtype=bool)
    if func is CompareFunc.ALWAYS:
        return np.ones(a.shape, dtype=bool)
    with np.errstate(invalid="ignore"):
        result: np.ndarray = {
            CompareFunc.LESS: np.less,
            CompareFunc.EQUAL: np.equal,
            CompareFunc.LEQUAL: np.less_equal,
            CompareFunc.GREATER: np.greater,
            CompareFunc.NOTEQUAL: np.not_equal,
            CompareFunc.GEQUAL: np.greater_equal,
        }[func](a, stored)
    return result


def alpha_passes(state: RenderState, alpha: np.ndarray) -> np.ndarray:
    """The alpha test on fragment alphas, as the GPU runner's GLSL does it and as Mesa's
    llvmpipe does it for an RGBA8 buffer: the alpha clamped to [0, 1] (NaN becomes 0, as
    llvmpipe's ``clamp`` gives it) and the reference, both quantised as the buffer stores them
    (``rint(x·255)`` in float32), compared.  (Compared in float instead, 14 of 914 pixels of
    an alpha-tested teapot differ from the Cg runtime's on Mesa: those with alpha in
    (0.5, 0.502) against a reference of 0.5.)"""
    import numpy as np

    a = np.asarray(alpha, dtype=np.float32)
    a = np.fmin(np.fmax(a, np.float32(0)), np.float32(1))
    if not state.alpha_test:
        return np.ones(a.shape, dtype=bool)
    a8 = np.rint(a * np.float32(255))
    return compare(state.alpha_func, a8, np.float32(state.alpha_ref_unorm8))
