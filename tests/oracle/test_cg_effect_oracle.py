"""Issue 13's effect oracle: NVIDIA's Cg runtime draws CgFX techniques through its effect API.

``cgpy.oracle.cg_effect`` (cgCreateEffectFromFile, cgGLRegisterStates, cgSetPassState and
cgResetPassState per pass, SAS matrices bound by semantic with cgGLSetStateMatrixParameter)
draws the same technique as ``cgpy run``; cgpy's GPU backend must agree as issue 5's oracle
tolerance asks: coverage mismatches at most 0.1% of the covered pixels, at least 99% of the
pixels within 2 levels.  The effects: the three-pass example, effects written here for the
states the runners emulate (stencil over two passes, the alpha test, separate blending, the
reset between passes), and the toolkit's effects whose techniques the runtime validates on
Mesa and cgpy reads.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from project_paths import ROOT as PROJECT

from cgpy.api import compile_effect
from cgpy.oracle.cg_runtime import unavailable_reason
from cgpy.runtime.gpu.gl import GPUEffectRenderer
from cgpy.runtime.host.effect import plan_effect
from cgpy.runtime.host.scene import Scene
from cgpy.runtime.host.state import Camera
from cgpy.tools.compare import compare

pytestmark = [
    pytest.mark.gl,
    pytest.mark.skipif(
        unavailable_reason() is not None, reason=f"Cg runtime oracle: {unavailable_reason()}"
    ),
]

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(PROJECT / "tests" / "cgfx"))
from toolkit_draws import DRAWS, EXAMPLES, scene  # noqa: E402

TOON = ROOT / "examples" / "effects" / "toon_outline.cgfx"

PROGRAMS = """
float4x4 WVP : WorldViewProjection;
float4x4 WIT : WorldInverseTranspose;
float4 Tint = { 1, 0.6, 0.2, 0.45 };
void vmain(float4 p : POSITION, float3 n : NORMAL, uniform float4x4 m, uniform float4x4 it,
           out float4 h : POSITION, out float4 c : TEXCOORD0)
{
    h = mul(m, p);
    float3 nn = normalize(mul(it, float4(n, 0)).xyz);
    c = float4(nn * 0.5 + 0.5, 0.5 + 0.45 * nn.x);
}
float4 fmain(float4 c : TEXCOORD0, uniform float4 tint) : COLOR { return c * tint * 2; }
"""
PASS = ("VertexProgram = compile glslv vmain(WVP, WIT); "
        "FragmentProgram = compile glslf fmain(Tint);")  # fmt: skip

#: effects written here, by name: the states under test
EFFECTS = {
    "stencil_two_passes": """technique T {
        pass mark { $PASS AlphaTestEnable = true; AlphaFunc = float2(Greater, 0.5);
                    StencilTestEnable = true; StencilFunc = int3(Always, 1, 255);
                    StencilOp = int3(Keep, Keep, Replace);
                    ColorMask = bool4(false, false, false, false); }
        pass draw { $PASS StencilTestEnable = true; StencilFunc = int3(NotEqual, 1, 255);
                    StencilOp = int3(Keep, Keep, Keep); DepthFunc = LEqual; }
    }""",
    "alpha_test": """technique T {
        pass { $PASS AlphaTestEnable = true; AlphaFunc = float2(Greater, 0.5); }
    }""",
    "blend_separate": """technique T {
        pass { $PASS }
        pass { $PASS BlendEnable = true; DepthTestEnable = false;
               BlendFuncSeparate = int4(SrcAlpha, OneMinusSrcAlpha, One, One);
               BlendEquationSeparate = int2(FuncAdd, Max); }
    }""",
    # no vertex program: GL's fixed-function vertex stage (the teapot's texture coordinate)
    "fixed_function_vertex": """technique T {
        pass { FragmentProgram = compile arbfp1 fmain(Tint); }
        pass { FragmentProgram = compile glslf fmain(Tint); DepthFunc = LEqual;
               BlendEnable = true; BlendFunc = int2(One, One); }
    }""",
    "reset_between_passes": """technique T {
        pass { $PASS DepthTestEnable = true; DepthFunc = Greater; CullFaceEnable = true; }
        pass { $PASS BlendEnable = true; BlendFunc = int2(One, One); }
    }""",
}

def _agree(gl_context, path: Path, technique: str | None, scene: Scene) -> None:
    from cgpy.oracle import open_oracle

    plan = plan_effect(compile_effect(path), technique)
    gpu = GPUEffectRenderer(scene, plan, ctx=gl_context)
    oracle = open_oracle("cg-runtime", scene, mesh=gpu.mesh, effect=plan)
    try:
        frame = next(iter(gpu.frames()))
        g, o = gpu.render_result(frame), oracle.render_result(frame)
    finally:
        oracle.release()
        gpu.release()
    m = compare(g.image[::-1], o.image[::-1], *_drawn(scene, g, o))
    assert m.covered > 100, "nothing drawn: the effect tests nothing"
    assert m.passes(0.001, 0.99, levels=2), f"{path.name}: {m.summary()}"


def _drawn(scene: Scene, *results: Any) -> list[np.ndarray]:
    """Where each picture differs from the clear colour (top row first): what a pass drew,
    depth written or not."""
    clear = np.rint(np.asarray(scene.clear[:3]) * 255)
    return [(np.abs(r.image[::-1, :, :3] - clear) > 2).any(axis=-1) for r in results]


def test_the_example_agrees_with_the_runtime(gl_context):
    scene = Scene(size=(160, 120), camera=Camera(rotate_y=30.0, rotate_x=20.0), source=str(TOON))
    _agree(gl_context, TOON, None, scene)


@pytest.mark.parametrize("name", list(EFFECTS))
def test_states_agree_with_the_runtime(gl_context, tmp_path, name):
    path = tmp_path / f"{name}.cgfx"
    path.write_text(PROGRAMS + EFFECTS[name].replace("$PASS", PASS))
    scene = Scene(size=(96, 80), camera=Camera(rotate_y=40.0, rotate_x=25.0), source=str(path))
    _agree(gl_context, path, None, scene)


@pytest.mark.parametrize("effect, technique", DRAWS, ids=[f"{Path(e).stem}-{t}" for e, t in DRAWS])
def test_toolkit_effects_agree_with_the_runtime(gl_context, tmp_path, effect, technique):
    """Every toolkit technique the runtime validates on Mesa, set up as its demo's host sets
    it (``tests/cgfx/toolkit_draws.py``)."""
    if not (EXAMPLES / effect).is_file():
        pytest.skip(f"{EXAMPLES / effect} is not installed (nvidia-cg-doc)")
    _agree(gl_context, EXAMPLES / effect, technique, scene(effect, tmp_path))


@pytest.mark.parametrize(
    "case, technique",
    [("interface_argument", "Spot"), ("interface_argument", "SpotArb"),
     ("interface_array_argument", "Spots"), ("interface_array_argument", "SpotsGlsl")],
)  # fmt: skip
def test_a_struct_argument_for_an_interface_agrees_with_the_runtime(gl_context, case, technique):
    path = ROOT / "tests" / "cgfx" / "cases" / f"{case}.cgfx"
    scene = Scene(size=(64, 64), camera=Camera(rotate_y=30.0), source=str(path))
    _agree(gl_context, path, technique, scene)


def test_a_planted_wrong_state_is_caught(gl_context, tmp_path):
    """The comparison can fail: cgpy under the blend factor swapped, the runtime as written."""
    from cgpy.oracle import open_oracle

    path = tmp_path / "e.cgfx"
    path.write_text(PROGRAMS + EFFECTS["blend_separate"].replace("$PASS", PASS))
    scene = Scene(size=(96, 80), camera=Camera(rotate_y=40.0, rotate_x=25.0), source=str(path))
    plan = plan_effect(compile_effect(path))
    oracle = open_oracle("cg-runtime", scene, effect=plan)
    from dataclasses import replace

    from cgpy.runtime.host.render_state import BlendFactor

    second = plan.passes[1]
    second.state = replace(second.state, blend_dst_rgb=BlendFactor.ONE_MINUS_DST_ALPHA)
    gpu = GPUEffectRenderer(scene, plan, ctx=gl_context)
    try:
        frame = next(iter(gpu.frames()))
        g, o = gpu.render_result(frame), oracle.render_result(frame)
    finally:
        gpu.release()
    m = compare(g.image[::-1], o.image[::-1], *_drawn(scene, g, o))
    assert m.covered > 100 and not m.passes(0.001, 0.99, levels=2)
