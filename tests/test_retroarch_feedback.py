"""``FEEDBACK`` and ``feedback_pass`` as RetroArch's Cg driver and GL driver run them.

``shader_gl_cg.c`` looks up ``FEEDBACK.texture``, ``.video_size``, ``.texture_size`` and
``.tex_coord`` in every pass and sets them from the GL driver's ``feedback_info``: the frame
(``feedback_info = gl->tex_info`` in ``gl2_frame``), or, where the preset names a
``feedback_pass`` that draws into an FBO, the feedback FBO: a texture of that pass's size and
format, cleared to (0, 0, 0, 0), which the driver swaps with the pass's own FBO after each frame
(``gl2_renderchain_bind_prev_texture``), so that FEEDBACK holds what the pass drew the frame
before.  A ``feedback_pass`` beyond the FBO passes is warned about and FEEDBACK stays the frame
(``gl2_renderchain_init``).  Probe shaders print what they read as colours, on both backends.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cgpy.core.diagnostics import CgError, DiagnosticBag
from cgpy.formats.retroarch.preset import load_preset
from cgpy.runtime.chain.runner import ChainRunner
from cgpy.runtime.chain.spec import ChainSpec

BACKENDS = [pytest.param("gpu", marks=pytest.mark.gl), "numpy"]

HEAD = """
struct input { float2 video_size; float2 texture_size; float2 output_size;
               float frame_count; float frame_direction; };
struct tex_info { float2 video_size; float2 texture_size; sampler2D texture; };
struct coords { float2 tex_coord; };
void main_vertex(float4 position : POSITION, float2 tex : TEXCOORD0, coords FEEDBACK,
                 uniform float4x4 modelViewProj,
                 out float4 oPos : POSITION, out float2 oTex : TEXCOORD0,
                 out float2 oFb : TEXCOORD1)
{
    oPos = mul(modelViewProj, position);
    oTex = tex;
    oFb = FEEDBACK.tex_coord;
}
"""


def _shader(body: str) -> str:
    return (HEAD + "float4 main_fragment(float2 tex : TEXCOORD0, float2 fb : TEXCOORD1, "
            "uniform input IN, uniform sampler2D s : TEXUNIT0, uniform tex_info FEEDBACK, "
            "uniform tex_info PASS1) : COLOR\n{\n" + body + "\n}\n")  # fmt: skip


#: pass 0 of the accumulator: red counts the frames, green and blue are what FEEDBACK held
ACCUMULATE = _shader("float4 f = tex2D(FEEDBACK.texture, fb);\n"
                     "return float4((IN.frame_count + 1) / 8, f.r, f.a, 1);")  # fmt: skip
#: the last pass: pass 0's picture
SHOW = _shader("return tex2D(PASS1.texture, tex);")
#: the last pass: FEEDBACK's sizes, / 2048 (8-bit: 32 -> 4, 512 -> 64)
SIZES = _shader("return float4(FEEDBACK.video_size / 2048, FEEDBACK.texture_size / 2048);")
#: the last pass: FEEDBACK's picture at its own coordinates
READ = _shader("return tex2D(FEEDBACK.texture, fb);")


def _preset(tmp_path: Path, text: str) -> ChainSpec:
    for name, source in (("acc.cg", ACCUMULATE), ("show.cg", SHOW), ("sizes.cg", SIZES),
                         ("read.cg", READ)):  # fmt: skip
        (tmp_path / name).write_text(source)
    (tmp_path / "p.cgp").write_text(text)
    return load_preset(tmp_path / "p.cgp")


def _frame(size: tuple[int, int] = (16, 12)) -> np.ndarray:
    rng = np.random.default_rng(7)
    img = rng.integers(0, 256, (size[1], size[0], 4), dtype=np.uint8)
    img[..., 3] = 255
    return img


def _run(spec: ChainSpec, frames: list[np.ndarray], viewport: tuple[int, int],
         backend: str) -> tuple[list[np.ndarray], list]:  # fmt: skip
    runner = ChainRunner(spec, (frames[0].shape[1], frames[0].shape[0]), viewport,
                         backend=backend)  # fmt: skip
    try:
        return list(runner.render(frames)), list(runner.warnings)
    finally:
        runner.release()


def test_the_preset_reads_feedback_pass(tmp_path: Path) -> None:
    spec = _preset(tmp_path, "shaders = 1\nshader0 = acc.cg\nfeedback_pass = 0x0\n")
    assert spec.feedback_pass == 0 and spec.feedback_line == 3
    assert _preset(tmp_path, "shaders = 1\nshader0 = acc.cg\n").feedback_pass == -1
    with pytest.raises(CgError) as e:
        _preset(tmp_path, "shaders = 1\nshader0 = acc.cg\nfeedback_pass = one\n")
    assert e.value.diagnostics[0].code == "E3605"


def test_a_referencing_preset_keeps_the_feedback_pass(tmp_path: Path) -> None:
    _preset(tmp_path, "shaders = 1\nshader0 = acc.cg\nscale_type0 = source\nfeedback_pass = 0\n")
    (tmp_path / "ref.cgp").write_text('#reference "p.cgp"\n')
    bag = DiagnosticBag()
    assert load_preset(tmp_path / "ref.cgp", bag).feedback_pass == 0


@pytest.mark.parametrize("backend", BACKENDS)
def test_feedback_holds_the_pass_output_of_the_frame_before(tmp_path: Path, backend: str) -> None:
    spec = _preset(tmp_path, "shaders = 2\nshader0 = acc.cg\nscale_type0 = source\n"
                   "filter_linear0 = false\nfilter_linear1 = false\nshader1 = show.cg\n"
                   "feedback_pass = 0\n")  # fmt: skip
    outs, warnings = _run(spec, [_frame()] * 3, (16, 12), backend)
    assert not [w for w in warnings if w.code == "W3820"]
    # frame 0 reads the cleared feedback FBO (0, 0, 0, 0); then the frame before's pass 0
    assert tuple(outs[0][5, 5][:3]) == (32, 0, 0)
    assert tuple(outs[1][5, 5][:3]) == (64, 32, 255)
    assert tuple(outs[2][5, 5][:3]) == (96, 64, 255)


@pytest.mark.parametrize("backend", BACKENDS)
def test_feedback_sizes_are_the_feedback_passes(tmp_path: Path, backend: str) -> None:
    # pass 0: 2x a 16x12 frame (32x24) in an FBO of 2x the 256x256 frame texture (512x512)
    spec = _preset(tmp_path, "shaders = 2\nshader0 = acc.cg\nscale_type0 = source\nscale0 = 2\n"
                   "shader1 = sizes.cg\nfeedback_pass = 0\n")  # fmt: skip
    outs, _ = _run(spec, [_frame()], (32, 24), backend)
    assert tuple(outs[0][3, 3]) == (4, 3, 64, 64)
    # without feedback_pass: the frame's (16x12 in its 256x256 texture)
    spec = _preset(tmp_path, "shaders = 2\nshader0 = acc.cg\nscale_type0 = source\nscale0 = 2\n"
                   "shader1 = sizes.cg\n")  # fmt: skip
    outs, _ = _run(spec, [_frame()], (32, 24), backend)
    assert tuple(outs[0][3, 3]) == (2, 1, 32, 32)


@pytest.mark.parametrize("backend", BACKENDS)
def test_without_feedback_pass_feedback_is_the_frame(tmp_path: Path, backend: str) -> None:
    # the second pass reads FEEDBACK at FEEDBACK.tex_coord: the frame, not its own input (pass
    # 0's 2x picture in a 512x512 FBO)
    spec = _preset(tmp_path, "shaders = 2\nshader0 = acc.cg\nscale_type0 = source\nscale0 = 2\n"
                   "filter_linear0 = false\nshader1 = read.cg\nfilter_linear1 = false\n")
    frame = _frame()
    outs, _ = _run(spec, [frame], (32, 24), backend)
    assert np.array_equal(outs[0][::2, ::2], frame)


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_feedback_pass_without_an_fbo_is_warned_about(tmp_path: Path, backend: str) -> None:
    # one pass without a scale draws to the viewport: no FBO, so no feedback FBO
    spec = _preset(tmp_path, "shaders = 1\nshader0 = read.cg\nfilter_linear0 = false\n"
                   "feedback_pass = 0\n")  # fmt: skip
    frame = _frame()
    outs, warnings = _run(spec, [frame], (16, 12), backend)
    found = [w for w in warnings if w.code == "W3820"]
    assert found and found[0].span is not None and found[0].span.line == 4
    assert np.array_equal(outs[0], frame)  # FEEDBACK is the frame
