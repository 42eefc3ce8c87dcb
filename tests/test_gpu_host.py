"""The GPU runners' per-frame host work (issue 14): what a frame skips must not change a pixel.

``GLRunner`` looks each uniform's place up once and writes a uniform only when its bytes
changed; a runner in the default render state sets the state once per draw; the chain runner
rewrites only the frame's rectangle of its frame texture.  Each test checks the picture (or the
texels) against a runner or a texture that took none of those shortcuts, or against values
written out here, and checks that the shortcut is taken.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from helpers import glsl_programs as progs

from cgpy.runtime.assets.meshes import sphere
from cgpy.runtime.gpu import glstate
from cgpy.runtime.gpu.gl import GLRunner
from cgpy.runtime.host.params import bind_parameters
from cgpy.runtime.host.render_state import CompareFunc, RenderState
from cgpy.runtime.host.state import Camera, GLState

pytestmark = pytest.mark.gl

SIZE = (64, 48)
MVP = {"modelViewProj": "MODELVIEW_PROJECTION", "modelViewIT": "MODELVIEW:INVERSE_TRANSPOSE"}
LIGHTS = (np.array([1.0, 2.0, 3.0]) / math.sqrt(14.0),
          np.array([-3.0, 0.5, 1.0]) / math.sqrt(10.25))


def _lambert(ctx: object) -> GLRunner:
    runner = GLRunner(progs.lambert_vertex(), progs.lambert_fragment(), SIZE, ctx)
    runner.set_mesh(sphere(1.0, slices=64, stacks=32))
    return runner


def _bindings(runner: GLRunner, light: np.ndarray) -> object:
    return bind_parameters((runner.vertex, runner.fragment),
                           GLState.from_camera(Camera(), *SIZE),
                           uniforms={"lightDir": tuple(light)}, state_bindings=MVP)  # fmt: skip


def _fresh(ctx: object, light: np.ndarray) -> np.ndarray:
    runner = _lambert(ctx)
    try:
        return runner.render(_bindings(runner, light))
    finally:
        runner.release()


class _Counting:
    """A moderngl uniform that counts its writes."""

    def __init__(self, uniform: object) -> None:
        self.uniform, self.writes = uniform, 0

    def write(self, data: bytes) -> None:
        self.writes += 1
        self.uniform.write(data)  # type: ignore[attr-defined]

    def __getattr__(self, name: str) -> object:
        return getattr(self.uniform, name)


def test_a_changed_uniform_reaches_the_picture(gl_context: object) -> None:
    runner = _lambert(gl_context)
    try:
        first, second, again = (runner.render(_bindings(runner, light))
                                for light in (LIGHTS[0], LIGHTS[1], LIGHTS[0]))  # fmt: skip
    finally:
        runner.release()
    assert np.abs(first.astype(int) - second).max() > 50  # the lights light different sides
    assert np.array_equal(second, _fresh(gl_context, LIGHTS[1]))
    assert np.array_equal(again, first)


def test_an_unchanged_uniform_is_not_written_again(gl_context: object) -> None:
    runner = _lambert(gl_context)
    try:
        runner.render(_bindings(runner, LIGHTS[0]))
        counters = []
        for slot in runner._slots.values():
            if slot.uniform is not None:
                slot.uniform = _Counting(slot.uniform)
                counters.append((slot.var.cg_name, slot.uniform))
        assert {name for name, _ in counters} >= {"lightDir", "modelViewProj"}
        same = runner.render(_bindings(runner, LIGHTS[0]))
        assert sum(c.writes for _, c in counters) == 0
        moved = runner.render(_bindings(runner, LIGHTS[1]))
        assert {name: c.writes for name, c in counters if c.writes} == {"lightDir": 1}
    finally:
        runner.release()
    assert np.array_equal(same, _fresh(gl_context, LIGHTS[0]))
    assert np.array_equal(moved, _fresh(gl_context, LIGHTS[1]))


def test_a_default_state_draw_undoes_what_other_code_left_set(gl_context: object) -> None:
    runner = _lambert(gl_context)
    try:
        want = runner.render(_bindings(runner, LIGHTS[0]))
        # another user of the shared context leaves depth GREATER, no colour writes, culling
        glstate.apply(RenderState(depth_func=CompareFunc.GREATER, cull_face=True,
                                  color_mask=(False, False, True, False)))  # fmt: skip
        got = runner.render(_bindings(runner, LIGHTS[0]))
    finally:
        glstate.reset()
        runner.release()
    assert (want[..., 0] > 0).sum() > 500  # the sphere is there to lose
    assert np.array_equal(got, want)


# ----------------------------------------------------------------------------- the chain's frame


def _frame(seed: int, size: tuple[int, int] = (20, 12)) -> np.ndarray:
    rng = np.random.default_rng(seed)
    img = rng.integers(0, 256, (size[1], size[0], 4), dtype=np.uint8)
    img[..., 3] = 255
    return img


def test_a_rewritten_frame_texture_holds_the_new_frame_and_zeros(gl_context: object) -> None:
    from cgpy.runtime.chain.plan import Sampling
    from cgpy.runtime.chain.surfaces import GpuSurfaces

    surfaces = GpuSurfaces(gl_context)
    sampling = Sampling(False, "clamp_to_border", False)
    try:
        tex = surfaces.frame_texture(_frame(1), (32, 16), sampling)
        again = surfaces.frame_texture(_frame(2), (32, 16), sampling, tex)
        assert again is tex  # rewritten, not made anew
        got = np.frombuffer(tex.read(alignment=1), np.uint8).reshape(16, 32, 4)
    finally:
        surfaces.release()
    want = np.zeros((16, 32, 4), np.uint8)
    want[:12, :20] = _frame(2)[::-1]  # the frame's top row at t = 0
    assert np.array_equal(got, want)


def test_a_copy_chain_shows_every_new_frame(tmp_path: Path, gl_context: object) -> None:
    from helpers.chain_sources import INPUT, VERTEX

    from cgpy.formats.retroarch.preset import load_preset
    from cgpy.runtime.chain.runner import ChainRunner

    copy = (VERTEX + INPUT + "float4 main_fragment(float2 tex : TEXCOORD0, uniform sampler2D s "
            ": TEXUNIT0, uniform input IN) : COLOR\n{\n    return tex2D(s, tex);\n}\n")  # fmt: skip
    (tmp_path / "copy.cg").write_text(copy)
    (tmp_path / "p.cgp").write_text("shaders = 1\nshader0 = copy.cg\nfilter_linear0 = false\n")
    frames = [_frame(k) for k in range(4)]
    runner = ChainRunner(load_preset(tmp_path / "p.cgp"), (20, 12), (20, 12), backend="gpu")
    try:
        outputs = list(runner.render(frames))
    finally:
        runner.release()
    for frame, out in zip(frames, outputs, strict=True):
        assert np.array_equal(out, frame)


def test_bind_pass_gives_each_frame_its_values(tmp_path: Path) -> None:
    from helpers.chain_sources import INPUT, VERTEX

    from cgpy.runtime.chain.programs import compile_pass
    from cgpy.runtime.chain.runner import bind_pass
    from cgpy.runtime.chain.spec import PassSpec

    source = (VERTEX + INPUT + "#pragma parameter gain \"Gain\" 0.25 0.0 1.0 0.05\n"
              "float4 main_fragment(float2 tex : TEXCOORD0, uniform input IN, uniform float gain"
              ") : COLOR\n{\n    return float4(IN.frame_count, gain, 0, 1);\n}\n")  # fmt: skip
    (tmp_path / "probe.cg").write_text(source)
    programs = compile_pass(PassSpec(str(tmp_path / "probe.cg")), {"PARAMETER_UNIFORM": "1"})

    def arrays(values: dict) -> dict[str, object]:
        b = bind_pass(programs, values, {}, None)
        return {u.var.cg_name: u.value for u in b.uniforms if u.program == 1}

    def fragment_values(values: dict) -> dict[str, list[float]]:
        return {name: list(v) for name, v in arrays(values).items()}  # type: ignore[call-overload]

    first = fragment_values({"IN.frame_count": (3.0,)})
    second = fragment_values({"IN.frame_count": (4.0,), "gain": (0.5,)})
    wrong = fragment_values({"IN.frame_count": (1.0, 2.0)})  # a value of the wrong size
    assert first["IN.frame_count"] == [3.0] and first["gain"] == [0.25]  # the #pragma default
    assert second["IN.frame_count"] == [4.0] and second["gain"] == [0.5]
    assert wrong["IN.frame_count"] == [0.0]  # the uniform's own default
    # the same value again is the same read-only array (the GPU runner writes it once)
    once, again = arrays({"gain": (0.75,)}), arrays({"gain": (0.75,)})
    assert again["gain"] is once["gain"] and list(again["gain"]) == [0.75]  # type: ignore
    assert not once["gain"].flags.writeable  # type: ignore[attr-defined]


def test_read_only_values_are_written_when_another_value_came_between(gl_context: object) -> None:
    runner = _lambert(gl_context)

    def frozen_light(light: np.ndarray) -> object:
        b = _bindings(runner, light)
        for u in b.uniforms:  # type: ignore[attr-defined]
            u.value = np.array(u.value)
            u.value.setflags(write=False)  # as the chain runner's bindings are
        return b

    first, second = frozen_light(LIGHTS[0]), frozen_light(LIGHTS[1])
    try:
        images = [runner.render(b) for b in (first, second, first, first)]  # type: ignore[arg-type]
    finally:
        runner.release()
    assert np.array_equal(images[0], _fresh(gl_context, LIGHTS[0]))
    assert np.array_equal(images[1], _fresh(gl_context, LIGHTS[1]))
    assert np.array_equal(images[2], images[0]) and np.array_equal(images[3], images[0])
