"""Render states (``cgpy.runtime.host.render_state``) on both runners, compared pixel by pixel.

One Cg program pair draws the teapot with colours and alphas that vary over the surface and
leave [0, 1] (so clamping and every factor matter) under each state: blend factors, separate
factors and equations, the constant colour, depth functions and mask, culling and the front
face, the colour mask, polygon offset, the stencil test over two passes, the alpha test.  The
GPU's picture (llvmpipe) and the NumPy runner's must agree as the conformance suite asks
(``test_conformance_images``: at most 0.1% of the pixels off by more than one level, here on
all four channels), and a planted wrong state on the NumPy side must be caught.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

import cgpy
from cgpy.core.diagnostics import CgError
from cgpy.runtime.assets.meshes import teapot
from cgpy.runtime.cpu import fragment_ops
from cgpy.runtime.cpu.runner import CPURunner
from cgpy.runtime.host.params import HostProgram, bind_parameters
from cgpy.runtime.host.render_state import (
    BlendEquation,
    BlendFactor,
    CompareFunc,
    Face,
    PolygonMode,
    RenderState,
    StencilFace,
    StencilOp,
    Winding,
    alpha_passes,
    parse_enum,
)
from cgpy.runtime.host.state import Camera, GLState

SIZE = (96, 80)
CLEAR = (0.1, 0.2, 0.3)
MAX_OFF_SHARE = 0.001

VERTEX = """
void main(float4 pos : POSITION, float3 n : NORMAL,
          uniform float4x4 mvp : state.matrix.mvp,
          out float4 hpos : POSITION, out float4 col : TEXCOORD0)
{
    hpos = mul(mvp, pos);
    col = float4(n * 0.7 + 0.45, frac(pos.x * 2.3 + pos.y * 1.7) * 1.3 - 0.15);
}
"""
FRAGMENT = """
float4 main(float4 col : TEXCOORD0, uniform float gain) : COLOR
{
    return float4(col.xyz * gain, col.w);
}
"""

B, E, C = BlendFactor, BlendEquation, CompareFunc
OVER = RenderState(blend=True, blend_src_rgb=B.SRC_ALPHA, blend_dst_rgb=B.ONE_MINUS_SRC_ALPHA,
                   blend_src_alpha=B.SRC_ALPHA, blend_dst_alpha=B.ONE_MINUS_SRC_ALPHA,
                   depth_test=False)  # fmt: skip

#: one pass under each; every one must change the picture from RenderState() somewhere
STATES: dict[str, RenderState] = {
    "over": OVER,
    "additive": replace(OVER, blend_src_rgb=B.ONE, blend_dst_rgb=B.ONE),
    "dst_color": replace(OVER, blend_src_rgb=B.DST_COLOR, blend_dst_rgb=B.SRC_COLOR,
                         blend_src_alpha=B.ONE_MINUS_DST_ALPHA, blend_dst_alpha=B.DST_ALPHA),
    "constant": replace(OVER, blend_src_rgb=B.CONSTANT_COLOR,
                        blend_dst_rgb=B.ONE_MINUS_CONSTANT_ALPHA, blend_src_alpha=B.CONSTANT_ALPHA,
                        blend_dst_alpha=B.ONE_MINUS_CONSTANT_COLOR,
                        blend_color=(0.3, 0.65, 0.9, 0.4)),
    "saturate": replace(OVER, blend_src_rgb=B.SRC_ALPHA_SATURATE,
                        blend_dst_rgb=B.ONE_MINUS_SRC_COLOR, blend_dst_alpha=B.ONE_MINUS_DST_COLOR),
    "subtract": replace(OVER, blend_equation_rgb=E.SUBTRACT, blend_src_rgb=B.ONE,
                        blend_dst_rgb=B.DST_ALPHA, blend_equation_alpha=E.REVERSE_SUBTRACT),
    "min_max": replace(OVER, blend_equation_rgb=E.MIN, blend_equation_alpha=E.MAX),
    "depth_lequal_no_mask": RenderState(depth_func=C.LEQUAL, depth_mask=False),
    "no_depth_test": RenderState(depth_test=False),
    "cull_back": RenderState(cull_face=True),
    "cull_front_cw": RenderState(cull_face=True, cull_mode=Face.FRONT, front_face=Winding.CW),
    "color_mask": replace(OVER, color_mask=(True, False, True, False)),
    "alpha_greater": RenderState(alpha_test=True, alpha_func=C.GREATER, alpha_ref=0.55),
    "alpha_lequal_over": replace(OVER, alpha_test=True, alpha_func=C.LEQUAL, alpha_ref=0.3),
}  # fmt: skip

#: the second pass of two, after a plain first pass or the stencil marks
BEHIND = replace(OVER, depth_test=True, depth_func=C.GREATER, depth_mask=False)
#: additive: a pass drawn over itself with OVER would change nothing
OFFSET = replace(STATES["additive"], depth_test=True, polygon_offset_fill=True,
                 polygon_offset=(0.0, -2.0))  # fmt: skip
STENCIL_MARK = RenderState(
    cull_face=True,
    stencil_test=True,
    stencil_front=StencilFace(func=C.ALWAYS, ref=5, depth_pass=StencilOp.REPLACE),
    stencil_back=StencilFace(func=C.ALWAYS, ref=9, depth_pass=StencilOp.REPLACE),
)
STENCIL_USE = replace(
    OVER,
    stencil_test=True,
    stencil_front=StencilFace(func=C.NOTEQUAL, ref=5, value_mask=0x0F, fail=StencilOp.INCR_WRAP),
    stencil_back=StencilFace(func=C.NOTEQUAL, ref=5, value_mask=0x0F),
)
STENCIL_COUNT = RenderState(depth_test=False, stencil_test=True,
                            stencil_front=StencilFace(depth_pass=StencilOp.INCR),
                            stencil_back=StencilFace(depth_pass=StencilOp.INVERT))  # fmt: skip
STENCIL_OVER_2 = replace(OVER, stencil_test=True,
                         stencil_front=StencilFace(func=C.LESS, ref=2, write_mask=0),
                         stencil_back=StencilFace(func=C.LESS, ref=2, write_mask=0))  # fmt: skip
TWO_PASSES: dict[str, list[RenderState]] = {
    "depth_greater": [RenderState(), BEHIND],
    "polygon_offset": [RenderState(), OFFSET],
    "stencil_mark": [STENCIL_MARK, STENCIL_USE],
    "stencil_count": [STENCIL_COUNT, STENCIL_OVER_2],
}


def _programs() -> tuple[HostProgram, HostProgram]:
    v = cgpy.compile(VERTEX, stage="vertex", name="states_v.cg")
    f = cgpy.compile(FRAGMENT, stage="fragment", name="states_f.cg")
    return HostProgram.from_compiled(v, "states_v.cg"), HostProgram.from_compiled(f, "states_f.cg")


@pytest.fixture(scope="module")
def scene():
    vertex, fragment = _programs()
    mesh = teapot(4)
    state = GLState.from_camera(Camera(rotate_y=40.0, rotate_x=25.0, eye=(0, 0, 3.2)), *SIZE)
    bindings = bind_parameters((vertex, fragment), state, uniforms={"gain": (1.25,)})
    return vertex, fragment, mesh, bindings


def _gpu(gl_context, scene, passes: list[RenderState]) -> np.ndarray:
    from cgpy.runtime.gpu.gl import GLRunner, GLTarget

    vertex, fragment, mesh, bindings = scene
    stencil = any(p.stencil_test for p in passes)
    target = GLTarget(gl_context, SIZE, stencil=stencil)
    runners = [GLRunner(vertex, fragment, SIZE, gl_context, state=p, target=target) for p in passes]
    try:
        for k, r in enumerate(runners):
            r.set_mesh(mesh)
            r.draw(bindings, CLEAR, clear_first=k == 0)
        return target.read()
    finally:
        for r in runners:
            r.release()
        target.release()


def _cpu(scene, passes: list[RenderState]) -> np.ndarray:
    vertex, fragment, mesh, bindings = scene
    fb = None
    for p in passes:
        runner = CPURunner(vertex, fragment, SIZE, state=p)
        runner.set_mesh(mesh)
        fb = runner.draw(bindings, CLEAR, target=fb)
    assert fb is not None
    return fb.color8.copy()


def _off_share(a: np.ndarray, b: np.ndarray) -> float:
    off = (np.abs(a.astype(int) - b.astype(int)) > 1).any(axis=-1)
    return float(off.mean())


@pytest.mark.gl
@pytest.mark.parametrize("name", list(STATES))
def test_state_draws_alike_on_both_runners(gl_context, scene, name):
    state = STATES[name]
    gpu = _gpu(gl_context, scene, [state])
    cpu = _cpu(scene, [state])
    plain = _gpu(gl_context, scene, [RenderState()])
    assert (gpu != plain).any(axis=-1).mean() > 0.01, f"{name} changes nothing: it tests nothing"
    share = _off_share(gpu, cpu)
    assert share <= MAX_OFF_SHARE, f"{name}: {share:.2%} of the pixels off by more than 1 level"


@pytest.mark.gl
@pytest.mark.parametrize("name", list(TWO_PASSES))
def test_two_passes_draw_alike(gl_context, scene, name):
    passes = TWO_PASSES[name]
    gpu = _gpu(gl_context, scene, passes)
    cpu = _cpu(scene, passes)
    first = _gpu(gl_context, scene, passes[:1])
    assert (gpu != first).any(axis=-1).mean() > 0.01, f"{name}: the second pass changes nothing"
    share = _off_share(gpu, cpu)
    assert share <= MAX_OFF_SHARE, f"{name}: {share:.2%} of the pixels off by more than 1 level"


@pytest.mark.gl
def test_coplanar_pass_without_offset_draws_nothing(gl_context, scene):
    """The polygon offset case above needs its offset: without it the second pass fails LESS."""
    passes = [RenderState(), replace(OFFSET, polygon_offset_fill=False)]
    assert np.array_equal(_cpu(scene, passes), _cpu(scene, passes[:1]))
    assert np.array_equal(_gpu(gl_context, scene, passes), _gpu(gl_context, scene, passes[:1]))


@pytest.mark.gl
@pytest.mark.parametrize(
    "name, planted",
    [
        ("over", replace(OVER, blend_dst_rgb=B.ONE_MINUS_DST_ALPHA)),
        ("subtract", replace(STATES["subtract"], blend_equation_rgb=E.REVERSE_SUBTRACT)),
        ("depth_lequal_no_mask", RenderState(depth_func=C.LEQUAL)),
        ("cull_back", RenderState(cull_face=True, front_face=Winding.CW)),
        ("alpha_greater", replace(STATES["alpha_greater"], alpha_ref=0.45)),
        ("color_mask", replace(STATES["color_mask"], color_mask=(True, True, True, False))),
    ],
)
def test_a_planted_wrong_state_is_caught(gl_context, scene, name, planted):
    """The comparison above can fail: the NumPy runner under a slightly wrong state."""
    gpu = _gpu(gl_context, scene, [STATES[name]])
    cpu = _cpu(scene, [planted])
    assert _off_share(gpu, cpu) > 0.01


def test_blend_rounds_as_llvmpipe_does():
    """A few products by hand: x·f/255 rounded to nearest, computed in 8 bits."""
    x = np.array([255, 128, 200, 1, 0])
    f = np.array([77, 128, 255, 255, 255])
    assert fragment_ops.mul8(x, f).tolist() == [77, 64, 200, 1, 0]
    src = np.array([[1.2, 0.5, -0.1, 0.25]], dtype=np.float32)
    dst = np.array([[0, 100, 200, 255]], dtype=np.uint8)
    # source as unorm8: (255, 128, 0, 64); alpha 64: factor 64 and 191
    out = fragment_ops.blend(OVER, src, dst)
    expected = [round(255 * 64 / 255 + 0), round(128 * 64 / 255 + 100 * 191 / 255),
                round(0 + 200 * 191 / 255), round(64 * 64 / 255 + 255 * 191 / 255)]  # fmt: skip
    assert out[0].tolist() == expected


def test_stencil_operations():
    old = np.array([0, 1, 254, 255])
    up = fragment_ops.stencil_update
    assert up(StencilOp.INCR, old, 0, 0xFF).tolist() == [1, 2, 255, 255]
    assert up(StencilOp.INCR_WRAP, old, 0, 0xFF).tolist() == [1, 2, 255, 0]
    assert up(StencilOp.DECR, old, 0, 0xFF).tolist() == [0, 0, 253, 254]
    assert up(StencilOp.DECR_WRAP, old, 0, 0xFF).tolist() == [255, 0, 253, 254]
    assert up(StencilOp.INVERT, old, 0, 0x0F).tolist() == [15, 14, 241, 240]
    assert up(StencilOp.REPLACE, old, 0x1A7, 0xFF).tolist() == [0xA7] * 4


def test_alpha_test_compares_what_the_buffer_stores():
    """Clamped, then both sides as 8-bit values, as llvmpipe compares them (measured against
    the Cg runtime on Mesa: tests/oracle/test_cg_effect_oracle.py)."""
    state = RenderState(alpha_test=True, alpha_func=C.GEQUAL, alpha_ref=1.5)
    a = np.array([np.nan, 0.99, 1.0, 7.0], dtype=np.float32)
    assert alpha_passes(state, a).tolist() == [False, False, True, True]
    greater = RenderState(alpha_test=True, alpha_func=C.GREATER, alpha_ref=0.5)  # 128
    a = np.array([0.5, 0.5017, 0.503, 0.5041], dtype=np.float32)
    assert alpha_passes(greater, a).tolist() == [False, False, False, True]
    eq = RenderState(alpha_test=True, alpha_func=C.EQUAL, alpha_ref=0.1)  # rint(25.5) = 26
    a = np.array([0.1, 0.1000001, 0.098, 0.104], dtype=np.float32)
    assert alpha_passes(eq, a).tolist() == [True, True, False, False]


def test_enum_spellings():
    assert parse_enum(BlendFactor, "OneMinusSrcAlpha") is B.ONE_MINUS_SRC_ALPHA
    assert parse_enum(BlendFactor, "GL_ONE_MINUS_SRC_ALPHA") is B.ONE_MINUS_SRC_ALPHA
    assert parse_enum(CompareFunc, "LEqual") is C.LEQUAL
    assert parse_enum(BlendEquation, "FuncAdd") is E.ADD
    assert parse_enum(StencilOp, "IncrWrap") is StencilOp.INCR_WRAP
    with pytest.raises(ValueError, match="not a BlendFactor"):
        parse_enum(BlendFactor, "Half")


def test_default_state_is_the_fast_path():
    assert RenderState().is_default and RenderState(point_size=4.0).is_default
    assert not OVER.is_default


def test_numpy_refuses_line_mode():
    vertex, fragment = _programs()
    with pytest.raises(CgError) as e:
        CPURunner(vertex, fragment, SIZE, state=RenderState(polygon_mode=PolygonMode.LINE))
    assert e.value.diagnostics[0].code == "E3720"
    assert "--backend gpu" in e.value.diagnostics[0].render()
