"""A ``RenderState`` applied to the current OpenGL context, and the alpha test GLSL lacks.

moderngl names only some of the states (no stencil, no blend colour, no separate equations,
no point polygon mode), so every state is set here through the GL entry points themselves,
looked up with ``eglGetProcAddress`` (``glXGetProcAddressARB`` for a GLX context) and called
with ctypes; moderngl draws afterwards and leaves them alone.  ``reset`` puts the context
back as the runner always left it (depth test LESS, no culling, no blending, all masks on).

``with_alpha_test`` rewrites a fragment program's GLSL for the alpha test, which core GLSL
has no fixed-function stage for: the program's ``main`` becomes ``cg_alpha_main``, and a new
``main`` calls it and discards the fragment whose colour alpha fails the comparison with the
reference, both as the RGBA8 buffer stores them (``roundEven(clamp(a, 0, 1) * 255)``), as
llvmpipe's alpha test compares them.  The NumPy runner makes the same comparison
(``cgpy.runtime.host.render_state.alpha_passes``).
"""

from __future__ import annotations

import ctypes
import re
from collections.abc import Callable
from functools import cache
from typing import Any

from cgpy.core.diagnostics import error
from cgpy.runtime.host.render_state import CompareFunc, Face, RenderState

GL_DEPTH_TEST = 0x0B71
GL_CULL_FACE = 0x0B44
GL_BLEND = 0x0BE2
GL_STENCIL_TEST = 0x0B90
GL_POLYGON_OFFSET_FILL = 0x8037
GL_POLYGON_OFFSET_LINE = 0x2A02
GL_POLYGON_OFFSET_POINT = 0x2A01
GL_FRONT_AND_BACK = 0x0408
GL_STENCIL_BUFFER_BIT = 0x0400
GL_RENDERBUFFER = 0x8D41
GL_FRAMEBUFFER = 0x8D40
GL_DEPTH24_STENCIL8 = 0x88F0
GL_DEPTH_STENCIL_ATTACHMENT = 0x821A
GL_DEPTH_ATTACHMENT = 0x8D00

_u, _i, _f, _b = ctypes.c_uint, ctypes.c_int, ctypes.c_float, ctypes.c_ubyte
_SIGNATURES: dict[str, tuple[Any, ...]] = {
    "glEnable": (_u,),
    "glDisable": (_u,),
    "glDepthFunc": (_u,),
    "glDepthMask": (_b,),
    "glCullFace": (_u,),
    "glFrontFace": (_u,),
    "glBlendFuncSeparate": (_u, _u, _u, _u),
    "glBlendEquationSeparate": (_u, _u),
    "glBlendColor": (_f, _f, _f, _f),
    "glColorMask": (_b, _b, _b, _b),
    "glPolygonOffset": (_f, _f),
    "glStencilFuncSeparate": (_u, _u, _i, _u),
    "glStencilOpSeparate": (_u, _u, _u, _u),
    "glStencilMaskSeparate": (_u, _u),
    "glPolygonMode": (_u, _u),
    "glPointSize": (_f,),
    "glClearStencil": (_i,),
    "glClear": (_u,),
    "glGenRenderbuffers": (_i, ctypes.POINTER(_u)),
    "glDeleteRenderbuffers": (_i, ctypes.POINTER(_u)),
    "glBindRenderbuffer": (_u, _u),
    "glRenderbufferStorage": (_u, _u, _i, _i),
    "glBindFramebuffer": (_u, _u),
    "glFramebufferRenderbuffer": (_u, _u, _u, _u),
}


@cache
def _loader() -> Callable[[bytes], int | None]:
    for lib, name in (("libEGL.so.1", "eglGetProcAddress"), ("libGL.so.1", "glXGetProcAddressARB")):
        try:
            get = getattr(ctypes.CDLL(lib), name)
        except (OSError, AttributeError):
            continue
        get.restype = ctypes.c_void_p
        get.argtypes = [ctypes.c_char_p]
        return get
    raise error("E3010", "no OpenGL entry points: neither libEGL nor libGL can be loaded")


@cache
def gl(name: str) -> Any:
    """The GL function ``name`` of the current context's library, callable with ctypes."""
    address = _loader()(name.encode())
    if not address:
        raise error("E3010", f"the OpenGL library has no {name}")
    return ctypes.CFUNCTYPE(None, *_SIGNATURES[name])(address)


def _calls(state: RenderState) -> list[tuple[Any, tuple[Any, ...]]]:
    """The GL calls that set every state of ``state``, in order: (function, arguments)."""

    def toggle(cap: int, on: bool) -> tuple[Any, tuple[Any, ...]]:
        return gl("glEnable" if on else "glDisable"), (cap,)

    calls = [
        toggle(GL_DEPTH_TEST, state.depth_test),
        (gl("glDepthFunc"), (state.depth_func.value,)),
        (gl("glDepthMask"), (int(state.depth_mask),)),
        toggle(GL_CULL_FACE, state.cull_face),
        (gl("glCullFace"), (state.cull_mode.value,)),
        (gl("glFrontFace"), (state.front_face.value,)),
        toggle(GL_BLEND, state.blend),
        (gl("glBlendFuncSeparate"), (state.blend_src_rgb.value, state.blend_dst_rgb.value,
                                     state.blend_src_alpha.value, state.blend_dst_alpha.value)),
        (gl("glBlendEquationSeparate"), (state.blend_equation_rgb.value,
                                         state.blend_equation_alpha.value)),
        (gl("glBlendColor"), tuple(float(c) for c in state.blend_color)),
        (gl("glColorMask"), tuple(int(m) for m in state.color_mask)),
    ]  # fmt: skip
    for cap in (GL_POLYGON_OFFSET_FILL, GL_POLYGON_OFFSET_LINE, GL_POLYGON_OFFSET_POINT):
        calls.append(toggle(cap, state.polygon_offset_fill))
    calls.append((gl("glPolygonOffset"), tuple(float(v) for v in state.polygon_offset)))
    calls.append(toggle(GL_STENCIL_TEST, state.stencil_test))
    for face, s in ((Face.FRONT, state.stencil_front), (Face.BACK, state.stencil_back)):
        calls += [
            (gl("glStencilFuncSeparate"), (face.value, s.func.value, s.ref, s.value_mask)),
            (gl("glStencilOpSeparate"), (face.value, s.fail.value, s.depth_fail.value,
                                         s.depth_pass.value)),
            (gl("glStencilMaskSeparate"), (face.value, s.write_mask)),
        ]  # fmt: skip
    calls.append((gl("glPolygonMode"), (GL_FRONT_AND_BACK, state.polygon_mode.value)))
    calls.append((gl("glPointSize"), (float(state.point_size),)))
    return calls


def apply(state: RenderState) -> None:
    """Set every state of ``state`` on the current context (the framebuffer bound)."""
    for function, args in _calls(state):
        function(*args)


@cache
def _reset_calls() -> tuple[tuple[Any, tuple[Any, ...]], ...]:
    return tuple(_calls(RenderState()))


def reset() -> None:
    """The context as the runner has always drawn: ``RenderState()`` (its calls made once;
    each chain pass and lab frame resets)."""
    for function, args in _reset_calls():
        function(*args)


def clear_stencil(value: int = 0) -> None:
    """Clear the bound framebuffer's stencil buffer (all bits written)."""
    gl("glStencilMaskSeparate")(GL_FRONT_AND_BACK, 0xFF)
    gl("glClearStencil")(int(value))
    gl("glClear")(GL_STENCIL_BUFFER_BIT)


def attach_depth_stencil(fbo_glo: int, size: tuple[int, int]) -> int:
    """A DEPTH24_STENCIL8 renderbuffer attached to the framebuffer ``fbo_glo`` in place of its
    depth buffer; returns the renderbuffer's name (``delete_renderbuffer`` frees it)."""
    name = _u()
    gl("glGenRenderbuffers")(1, ctypes.byref(name))
    gl("glBindRenderbuffer")(GL_RENDERBUFFER, name.value)
    gl("glRenderbufferStorage")(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, size[0], size[1])
    gl("glBindFramebuffer")(GL_FRAMEBUFFER, fbo_glo)
    gl("glFramebufferRenderbuffer")(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                    name.value)  # fmt: skip
    return name.value


def delete_renderbuffer(name: int) -> None:
    handle = _u(name)
    gl("glDeleteRenderbuffers")(1, ctypes.byref(handle))


_GLSL_OPS = {
    CompareFunc.LESS: "<",
    CompareFunc.EQUAL: "==",
    CompareFunc.LEQUAL: "<=",
    CompareFunc.GREATER: ">",
    CompareFunc.NOTEQUAL: "!=",
    CompareFunc.GEQUAL: ">=",
}


_MAIN = re.compile(r"^void main\(\)$", re.MULTILINE)


def with_alpha_test(glsl: str, output: str, state: RenderState) -> str:
    """``glsl`` (a fragment program whose colour output is ``output``) with ``state``'s alpha
    test appended to ``main``; unchanged when the test passes everything."""
    if not state.alpha_test_active:
        return glsl
    if len(_MAIN.findall(glsl)) != 1:
        raise error("E3040", "internal error: the fragment GLSL has no single main() to wrap "
                    "for the alpha test; this is a bug in cgpy")  # fmt: skip
    alpha = f"roundEven(clamp({output}.a, 0.0, 1.0) * 255.0)"
    if state.alpha_func is CompareFunc.NEVER:
        test = "false"
    else:
        test = f"{alpha} {_GLSL_OPS[state.alpha_func]} {state.alpha_ref_unorm8}.0"
    wrapper = (
        "\n// the alpha test (OpenGL's fixed-function stage, which core GLSL lacks)\n"
        "void main()\n{\n    cg_alpha_main();\n"
        f"    if (!({test}))\n    {{\n        discard;\n    }}\n}}\n"
    )
    return _MAIN.sub("void cg_alpha_main()", glsl) + wrapper
