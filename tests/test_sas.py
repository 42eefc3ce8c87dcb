"""SAS / FX Composer semantics (``cgpy.runtime.host.sas``) bound from the scene."""

from __future__ import annotations

import numpy as np
import pytest

import cgpy
from cgpy.core.diagnostics import CgError
from cgpy.runtime.assets.meshes import teapot
from cgpy.runtime.cpu.runner import CPURunner
from cgpy.runtime.host.animation import Frame
from cgpy.runtime.host.params import HostProgram, bind_parameters, scene_bindings
from cgpy.runtime.host.sas import SAS_TABLE, SasFrame, sas_entry, sas_value
from cgpy.runtime.host.scene import Scene
from cgpy.runtime.host.state import (
    Camera,
    GLState,
    StateMatrix,
    StateTransform,
    state_matrix,
)

CAMERA = Camera(eye=(1.0, 2.0, 5.0), rotate_y=30.0, rotate_x=-15.0, fov=50.0)
W, H = 64, 48


def _value(name: str, camera: Camera = CAMERA) -> np.ndarray:
    entry = sas_entry(name)
    assert entry is not None, name
    return sas_value(entry, SasFrame(camera, W, H, time=0.5)).reshape(4, 4)


def test_table_has_every_combination_once():
    names = [e.name for e in SAS_TABLE]
    assert len(names) == len(set(names)) == 6 * 4 + 2
    for base in ("World", "View", "Projection", "WorldView", "ViewProjection",
                 "WorldViewProjection"):  # fmt: skip
        for suffix in ("", "Inverse", "Transpose", "InverseTranspose"):
            assert base + suffix in names


@pytest.mark.parametrize(
    "name, which, xform",
    [
        ("WorldView", StateMatrix.MODELVIEW, StateTransform.IDENTITY),
        ("WorldViewInverseTranspose", StateMatrix.MODELVIEW, StateTransform.INVERSE_TRANSPOSE),
        ("Projection", StateMatrix.PROJECTION, StateTransform.IDENTITY),
        ("WorldViewProjection", StateMatrix.MODELVIEW_PROJECTION, StateTransform.IDENTITY),
        ("worldviewprojectioninverse", StateMatrix.MODELVIEW_PROJECTION, StateTransform.INVERSE),
        ("WorldViewProj", StateMatrix.MODELVIEW_PROJECTION, StateTransform.IDENTITY),
        ("WorldViewProjectionTranspose", StateMatrix.MODELVIEW_PROJECTION,
         StateTransform.TRANSPOSE),
    ],
)  # fmt: skip
def test_matrices_are_gl_state_matrices(name, which, xform):
    """As cgGLSetStateMatrixParameter gives GL's matrices for the same camera."""
    expected = state_matrix(GLState.from_camera(CAMERA, W, H), which, xform)
    np.testing.assert_allclose(_value(name), expected, rtol=1e-12, atol=1e-12)


def test_world_and_view_split_the_modelview():
    turned = Camera(rotate_y=90.0)
    # glRotatef(90, 0, 1, 0) takes +x to -z
    np.testing.assert_allclose(_value("World", turned) @ [1, 0, 0, 1], [0, 0, -1, 1], atol=1e-12)
    # the default eye at (0, 0, 4) looking at the origin: the origin is 4 in front
    np.testing.assert_allclose(_value("View", turned) @ [0, 0, 0, 1], [0, 0, -4, 1], atol=1e-12)
    eye = _value("ViewInverse") @ [0, 0, 0, 1]
    np.testing.assert_allclose(eye, [*CAMERA.eye, 1.0], atol=1e-12)
    np.testing.assert_allclose(
        _value("WorldInverseTranspose"), np.linalg.inv(_value("World")).T, atol=1e-12
    )


def _host(source: str, stage: str, label: str) -> HostProgram:
    return HostProgram.from_compiled(cgpy.compile(source, stage=stage, name=label), label)


FRAGMENT = "float4 main(float4 c : TEXCOORD0) : COLOR { return c; }"


def _draw(vertex_source: str) -> np.ndarray:
    vertex = _host(vertex_source, "vertex", "v.cg")
    fragment = _host(FRAGMENT, "fragment", "f.cg")
    scene = Scene(size=(W, H), camera=CAMERA)
    bindings = scene_bindings(scene, (vertex, fragment), Frame(0, CAMERA, {}))
    assert not [w for w in bindings.warnings if w.code == "W3001"]
    runner = CPURunner(vertex, fragment, (W, H))
    runner.set_mesh(teapot(3))
    return runner.render(bindings, (0.0, 0.0, 0.0))


def test_an_fx_composer_program_draws_as_the_state_matrix_one():
    body = "out float4 h : POSITION, out float4 c : TEXCOORD0) { h = %s; c = n.xyzz * 0.5 + 0.5; }"
    head = "void main(float4 p : POSITION, float4 n : NORMAL, "
    lab = _draw(head + "uniform float4x4 m : state.matrix.mvp, " + body % "mul(m, p)")
    sas = _draw(head + "uniform float4x4 m : WorldViewProjection, " + body % "mul(m, p)")
    tr = _draw(head + "uniform float4x4 m : WorldViewProjectionTranspose, " + body % "mul(p, m)")
    assert (lab != 0).any()
    assert np.array_equal(lab, sas) and np.array_equal(lab, tr)


def test_time_and_viewport_from_the_scene():
    vertex = _host(
        "float4 main(float4 p : POSITION, uniform float t : Time, "
        "uniform float2 vp : ViewportPixelSize) : POSITION { return p * t * vp.x; }",
        "vertex",
        "v.cg",
    )
    fragment = _host("float4 main() : COLOR { return 1; }", "fragment", "f.cg")
    scene = Scene(size=(W, H), fps=8.0)
    bindings = scene_bindings(scene, (vertex, fragment), Frame(3, Camera(), {}))
    values = {b.var.cg_name: b.value.tolist() for b in bindings.uniforms}
    assert values == {"t": [3 / 8], "vp": [W, H]}


def test_without_a_frame_nothing_is_bound():
    vertex = _host(
        "float4 main(float4 p : POSITION, uniform float4x4 m : World) : POSITION "
        "{ return mul(m, p); }",
        "vertex",
        "v.cg",
    )
    bindings = bind_parameters([vertex], GLState())
    assert bindings.uniforms[0].source == "default"


def test_a_wrong_type_is_located():
    vertex = _host(
        "float4 main(float4 p : POSITION,\n  uniform float3x3 m : WorldViewProjection) : POSITION"
        "\n{ return float4(mul(m, p.xyz), 1); }",
        "vertex",
        "v.cg",
    )
    with pytest.raises(CgError) as e:
        bind_parameters([vertex], GLState(), sas=SasFrame(Camera(), W, H))
    d = e.value.diagnostics[0]
    assert d.code == "E3721" and "float4x4" in d.message and "float3x3" in d.message
    assert d.span is not None and d.span.line == 2


def test_docs_show_the_table():
    from pathlib import Path

    from cgpy.runtime.host.sas import markdown_table

    doc = (Path(__file__).resolve().parent.parent / "docs" / "cgfx.md").read_text()
    assert markdown_table() in doc
