"""``samplerBUF`` and ``texBUF`` (a buffer texture: GLSL's ``samplerBuffer`` and
``texelFetch``).  cgc 3.1's glslf takes ``texBUF(samplerBUF, int)`` and writes
``texelFetchBuffer``; its ``texBUFsize`` fails inside cgc itself (C5201), and cgpy leaves it
out.  GLSL 330 and Vulkan GLSL have buffer samplers, GLSL ES 3.00 and 1.20 do not (E2901).
The runners bind no buffer texture (a clear E3032); an unbound one reads (0, 0, 0, 0) on
llvmpipe, and on the NumPy backend too."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import cgpy
from cgpy.core.diagnostics import CgError
from tests.cgc_oracle import find_cgc, run_cgc_text
from tests.test_sampler_flow import VERTEX

SOURCE = (
    "float4 main(float2 uv : TEXCOORD0, uniform samplerBUF b) : COLOR\n"
    "{ return texBUF(b, int(uv.x * 16)) + float4(0.5, 0, 0, 0); }\n"
)


@pytest.mark.parametrize("target", ["glsl", "glsl-vulkan"])
def test_buffer_lookups_are_valid_glsl(target: str, tmp_path: Path) -> None:
    import shutil
    import subprocess

    prog = cgpy.compile(SOURCE, stage="fragment")
    text, _ = prog.glsl_output(target)
    assert "samplerBuffer b" in text and "texelFetch(b, " in text, text
    tool = shutil.which("glslangValidator")
    if tool is None:
        pytest.skip("glslangValidator is not installed")
    path = tmp_path / "f.frag"
    path.write_text(text)
    cmd = [tool, *(["-V", "-o", str(tmp_path / "f.spv")] if target == "glsl-vulkan" else []),
           str(path)]  # fmt: skip
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + text


@pytest.mark.parametrize("target", ["glsl-es", "glsl-compat"])
def test_targets_without_buffer_samplers_refuse(target: str) -> None:
    prog = cgpy.compile(SOURCE, stage="fragment")
    with pytest.raises(CgError) as e:
        prog.glsl_output(target)
    d = e.value.diagnostics[0]
    assert d.code == "E2901" and "BUF" in d.message and d.span is not None


def test_reflection_and_the_numpy_backend() -> None:
    from cgpy.backends.numpy.backend import load

    prog = cgpy.compile(SOURCE, stage="fragment")
    assert str(prog.uniform("b").type) == "samplerBUF"
    out = load(prog.ir).run_fragment({"TEXCOORD0": np.full((4, 4), 0.25)})["COLOR0"]
    assert out.tolist() == [[0.5, 0.0, 0.0, 0.0]] * 4


@pytest.mark.gl
def test_unbound_buffer_reads_zero_on_both_runners_and_binding_is_refused(
    gl_context, tmp_path: Path
) -> None:
    from cgpy.runtime.cpu.runner import CPUSceneRenderer
    from cgpy.runtime.gpu.gl import GPUSceneRenderer
    from cgpy.runtime.host.params import TextureSpec, compile_programs
    from cgpy.runtime.host.scene import Scene

    (tmp_path / "v.cg").write_text(VERTEX)
    (tmp_path / "f.cg").write_text(SOURCE)
    scene = Scene(vertex=str(tmp_path / "v.cg"), fragment=str(tmp_path / "f.cg"), mesh="quad",
                  size=(32, 32), state={"mvp": "MODELVIEW_PROJECTION"})  # fmt: skip
    v, f, _ = compile_programs(scene.vertex, scene.fragment)
    gpu = GPUSceneRenderer(scene, v, f, ctx=gl_context)
    cpu = CPUSceneRenderer(scene, v, f, mesh=gpu.mesh)
    try:
        frame = next(iter(gpu.frames()))
        g, c = gpu.render_result(frame), cpu.render_result(frame)
    finally:
        cpu.release()
        gpu.release()
    drawn = (g.image != g.image[0, 0]).any(-1)  # the quad, not the clear colour
    assert drawn.sum() > 16 and (g.image[drawn] == [128, 0, 0, 0]).all()
    assert np.array_equal(g.image, c.image)
    (tmp_path / "t.png").write_bytes(b"")
    bound = dataclasses.replace(scene, textures={"b": TextureSpec(str(tmp_path / "t.png"))})
    for runner in (lambda: GPUSceneRenderer(bound, v, f, ctx=gl_context),
                   lambda: CPUSceneRenderer(bound, v, f)):  # fmt: skip
        with pytest.raises(CgError, match="samplerBUF textures are not bound") as e:
            r = runner()
            try:
                r.render_result(next(iter(r.frames())))
            finally:
                r.release()
        assert e.value.diagnostics[0].code == "E3032"


@pytest.mark.cgc
def test_cgc_takes_texbuf_and_fails_on_texbufsize() -> None:
    if find_cgc() is None:
        pytest.skip("cgc (NVIDIA Cg Toolkit) is not installed")
    assert run_cgc_text(SOURCE, "glslf").accepted
    size = SOURCE.replace("+ float4(0.5, 0, 0, 0)", "+ texBUFsize(b, 0).x")
    assert not run_cgc_text(size, "glslf").accepted


def test_an_unbound_buffer_warns_that_it_reads_zero(tmp_path: Path) -> None:
    from cgpy.runtime.host.params import bind_parameters, compile_programs
    from cgpy.runtime.host.state import GLState

    (tmp_path / "v.cg").write_text(VERTEX)
    (tmp_path / "f.cg").write_text(SOURCE)
    v, f, _ = compile_programs(str(tmp_path / "v.cg"), str(tmp_path / "f.cg"))
    b = bind_parameters([v, f], GLState(), state_bindings={"mvp": "MODELVIEW_PROJECTION"})
    unbound = [str(w.message) for w in b.warnings if w.code == "W3002"]
    assert len(unbound) == 1 and "'b'" in unbound[0] and "(0, 0, 0, 0)" in unbound[0]
