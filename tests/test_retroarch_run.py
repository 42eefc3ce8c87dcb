"""RetroArch chains run as RetroArch's Cg and GL drivers run them (``cgpy.runtime.chain``), on
both backends: small probe shaders that print the uniforms they get as colours, the rules of
``plan.py`` against RetroArch's numbers, history, aliases, LUTs, parameters, float FBOs, and
real presets of libretro/common-shaders with the GPU and NumPy backends agreeing."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers.chain_sources import INPUT, VERTEX

from cgpy.core.diagnostics import CgError, DiagnosticBag
from cgpy.formats.retroarch.preset import load_preset
from cgpy.runtime.chain.plan import default_texture_size, natural_viewport, plan_chain
from cgpy.runtime.chain.runner import ChainRunner
from cgpy.runtime.chain.spec import ChainSpec, PassSpec
from tests.project_paths import COMMON_SHADERS

BACKENDS = [pytest.param("gpu", marks=pytest.mark.gl), "numpy"]
#: the conformance tolerance of texture filtering (tests/conformance/test_fragment.py): 2/255
TOLERANCE = 2



def _shader(body: str, params: str = "") -> str:
    return (INPUT + VERTEX + "float4 main_fragment(float2 tex : TEXCOORD0, float2 lut : TEXCOORD1,"
            " uniform input IN, uniform sampler2D s : TEXUNIT0" + params + ") : COLOR\n{\n"
            + body + "\n}\n")  # fmt: skip


COPY = _shader("return tex2D(s, tex);")


def _frame(seed: int = 0, size: tuple[int, int] = (16, 12)) -> np.ndarray:
    """A frame (bottom row first) with a distinct colour in every pixel."""
    rng = np.random.default_rng(seed)
    img = rng.integers(0, 256, (size[1], size[0], 4), dtype=np.uint8)
    img[..., 3] = 255
    return img


def _preset(tmp_path: Path, text: str, shaders: dict[str, str]) -> ChainSpec:
    for name, source in shaders.items():
        (tmp_path / name).write_text(source)
    (tmp_path / "p.cgp").write_text(text)
    return load_preset(tmp_path / "p.cgp")


def _run(spec: ChainSpec, frames: list[np.ndarray], viewport: tuple[int, int], backend: str,
         **kw: object) -> list[np.ndarray]:  # fmt: skip
    frame = (frames[0].shape[1], frames[0].shape[0])
    runner = ChainRunner(spec, frame, viewport, backend=backend, **kw)  # type: ignore[arg-type]
    try:
        return list(runner.render(frames))
    finally:
        runner.release()


# -- the GL driver's numbers --------------------------------------------------------------------


def test_default_texture_size_is_the_gl_drivers() -> None:
    # video_driver_init: 256 * max(1, next_pow2(max(w, h)) / 256), square
    assert default_texture_size(64, 48) == (256, 256)
    assert default_texture_size(256, 224) == (256, 256)
    assert default_texture_size(320, 240) == (512, 512)
    assert default_texture_size(640, 480) == (1024, 1024)


def test_pass_sizes_fbos_and_the_stock_pass() -> None:
    chain = ChainSpec((
        PassSpec("a.cg", "source", "source", 2.0, 2.0),
        PassSpec("b.cg", "viewport", "absolute", 0.5, 100.0),
        PassSpec("c.cg", "source", "source", 1.0, 1.0),
    ))  # fmt: skip
    p0, p1, p2, stock = plan_chain(chain, (320, 240), (1000, 800))
    # source 2x of 320x240 drawn; its FBO is next_pow2 of 2x the 512x512 frame texture, each
    # side (gl2_renderchain_init sizes the FBOs from the frame texture, gl_init_fbo(tex_w, tex_h))
    assert (p0.output_size, p0.fbo_size) == ((640, 480), (1024, 1024))
    assert (p1.input_size, p1.input_texture) == ((640, 480), (1024, 1024))
    assert (p1.output_size, p1.fbo_size) == ((500, 100), (512, 128))
    assert (p2.output_size, p2.fbo_size) == ((500, 100), (512, 128))
    # a scaled last pass: the stock pass draws its FBO to the viewport
    assert stock.index is None and stock.to_screen and stock.output_size == (1000, 800)


def test_one_pass_without_scale_draws_to_the_viewport() -> None:
    (only,) = plan_chain(ChainSpec.single("x.cg"), (64, 48), (128, 96))
    assert only.to_screen and only.input_texture == (256, 256)
    assert natural_viewport(ChainSpec.single("x.cg"), (64, 48)) == (64, 48)


@pytest.mark.parametrize("backend", BACKENDS)
def test_in_uniforms(tmp_path: Path, backend: str) -> None:
    probe = _shader("return float4(IN.video_size, IN.texture_size.x / 4, IN.output_size.x / 4)"
                    " / 255;")  # fmt: skip
    spec = _preset(tmp_path, "shaders = 2\nshader0 = probe.cg\nscale_type0 = source\n"
                   "scale0 = 2\nshader1 = probe.cg\n", {"probe.cg": probe})  # fmt: skip
    (out,) = _run(spec, [_frame(size=(32, 24))], (200, 160), backend)
    # pass 1 reads pass 0's 64x48 image in a 512x512 FBO (2x the 256x256 frame texture) and
    # writes the 200x160 viewport
    assert tuple(out[0, 0]) == (64, 48, 128, 50)
    assert out.shape == (160, 200, 4) and (out == out[0, 0]).all()


@pytest.mark.parametrize("backend", BACKENDS)
def test_frame_count_and_its_modulo(tmp_path: Path, backend: str) -> None:
    probe = _shader("return float4(IN.frame_count, IN.frame_direction, 0, 1) / 255;")
    spec = _preset(tmp_path, "shaders = 1\nshader0 = probe.cg\nframe_count_mod0 = 3\n",
                   {"probe.cg": probe})
    frame = (8, 8)
    runner = ChainRunner(spec, frame, (4, 4), backend=backend)
    try:
        counts = [int(o[0, 0, 0]) for o in runner.render([_frame(size=frame)] * 5, 10)]
        assert counts == [10 % 3, 11 % 3, 12 % 3, 13 % 3, 14 % 3]
    finally:
        runner.release()


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_copy_pass_is_upright_and_exact(tmp_path: Path, backend: str) -> None:
    spec = _preset(tmp_path, "shaders = 2\nshader0 = copy.cg\nfilter_linear0 = false\n"
                   "scale_type0 = source\nshader1 = copy.cg\nfilter_linear1 = false\n",
                   {"copy.cg": COPY})  # fmt: skip
    frame = _frame(3)
    (out,) = _run(spec, [frame], (16, 12), backend)
    assert np.array_equal(out, frame)  # both bottom row first: the picture is upright
    (big,) = _run(spec, [frame], (32, 24), backend)
    assert np.array_equal(big[::2, ::2], frame)  # nearest, 2x


@pytest.mark.parametrize("backend", BACKENDS)
def test_history_orig_passes_and_aliases(tmp_path: Path, backend: str) -> None:
    # pass 0 reads the frame's texture, so its coordinates fit PREV's and ORIG's too
    history = _shader(
        "return float4(tex2D(PREV.texture, tex).r, tex2D(PREV1.texture, tex).r, "
        "tex2D(ORIG.texture, tex).r, 0.5);",
        ", uniform tex_info PREV, uniform tex_info PREV1, uniform tex_info ORIG",
    )
    # pass 1 reads pass 0 by its alias; PASS1 and PASSPREV1 are pass 0 (its FBO: 1x the
    # 256x256 frame texture), PASSPREV2 the frame
    probe = _shader(
        "float4 c = tex2D(HIST.texture, tex);\n"
        "return float4(c.rgb, c.a * (PASS1.texture_size.x == 256) * (PASSPREV1.texture_size.x "
        "== 256) * (PASSPREV2.texture_size.x == 256) * (PASS1.video_size.x == 16) * "
        "(ORIG.video_size.x == 16));",
        ", uniform tex_info HIST, uniform tex_info PASS1, uniform tex_info PASSPREV1, "
        "uniform tex_info PASSPREV2, uniform tex_info ORIG",
    )
    spec = _preset(tmp_path, "shaders = 2\nshader0 = history.cg\nscale_type0 = source\n"
                   "alias0 = HIST\nfilter_linear0 = false\nshader1 = probe.cg\n"
                   "filter_linear1 = false\n", {"history.cg": history, "probe.cg": probe})
    frames = []
    for value in (10, 20, 30):
        f = np.zeros((12, 16, 4), np.uint8)
        f[...] = (value, 0, 0, 255)
        frames.append(f)
    outs = _run(spec, frames, (16, 12), backend)
    # frame 0: every PREV is texture 0 (gl2_init_textures_data), which the first frames do
    # not reach (gl2_frame turns the ring before the upload): black, as the judge draws it
    assert tuple(outs[0][5, 5]) == (0, 0, 10, 128)
    assert tuple(outs[1][5, 5]) == (10, 0, 20, 128)
    assert tuple(outs[2][5, 5]) == (20, 10, 30, 128)


@pytest.mark.parametrize("backend", BACKENDS)
def test_an_fbos_texels_beyond_its_image_are_transparent_black(tmp_path: Path,
                                                                backend: str) -> None:  # fmt: skip
    """Each FBO is cleared to (0, 0, 0, 0) before its pass (the judge draws so; opaque black
    before): pass 1 reads pass 0's 256x256 FBO beyond its 16x12 image."""
    probe = _shader("float4 c = tex2D(s, float2(0.5, 0.5));\n"
                    "return float4(c.rgb + 0.25, c.a * 0.5 + 0.25);")  # fmt: skip
    spec = _preset(tmp_path, "shaders = 2\nshader0 = copy.cg\nscale_type0 = source\n"
                   "filter_linear0 = false\nshader1 = probe.cg\nfilter_linear1 = false\n",
                   {"copy.cg": COPY, "probe.cg": probe})  # fmt: skip
    (out,) = _run(spec, [_frame(2)], (16, 12), backend)
    assert {tuple(p) for p in out.reshape(-1, 4)} == {(64, 64, 64, 64)}


#: FEEDBACK read by a pass: its texture and sizes by uniform, its coordinates as a vertex
#: input fed by name (a member without a semantic, as motionblur/feedback.cg declares it)
FEEDBACK = INPUT + """
struct fb { float2 tex_coord; uniform float2 video_size; uniform float2 texture_size;
            uniform sampler2D texture; };
void main_vertex(float4 position : POSITION, uniform float4x4 modelViewProj, fb FEEDBACK,
                 out float4 oPos : POSITION, out float2 oTex : TEXCOORD0)
{
    oPos = mul(modelViewProj, position);
    oTex = FEEDBACK.tex_coord;
}
float4 main_fragment(float2 tex : TEXCOORD0, fb FEEDBACK) : COLOR
{
    float4 c = tex2D(FEEDBACK.texture, tex);
    return float4(c.rgb, (FEEDBACK.video_size.x == 16) * (FEEDBACK.texture_size.x == 256));
}
"""


@pytest.mark.parametrize("backend", BACKENDS)
def test_feedback_is_the_frame_without_a_feedback_pass(tmp_path: Path, backend: str) -> None:
    """gl2_frame hands the Cg driver feedback_info = the frame's tex_info (a feedback_pass,
    which cgpy does not run, would replace it): FEEDBACK.* read as ORIG.* do (it was unset,
    and motionblur/feedback.cgp drew 42 % of the judge's pixels)."""
    spec = _preset(tmp_path, "shaders = 1\nshader0 = fb.cg\nfilter_linear0 = false\n",
                   {"fb.cg": FEEDBACK})  # fmt: skip
    frame = _frame(4)
    (out,) = _run(spec, [frame], (16, 12), backend)
    assert np.array_equal(out[..., :3], frame[..., :3])
    assert (out[..., 3] == 255).all()


@pytest.mark.parametrize("backend", BACKENDS)
def test_luts_parameters_and_float_framebuffers(tmp_path: Path, backend: str) -> None:
    from PIL import Image

    lut = np.zeros((2, 2, 4), np.uint8)
    lut[0, 0] = (200, 0, 0, 255)  # the top-left texel, at LUT coordinate (0, 0)
    Image.fromarray(lut, "RGBA").save(tmp_path / "lut.png")
    bright = _shader("return float4(GAIN, 0.25, 0, 1);",
                     ", uniform float GAIN")  # fmt: skip
    bright = '#pragma parameter GAIN "gain" 3.0 0.0 8.0 0.5\n' + bright
    probe = _shader("return float4(tex2D(s, tex).r / 4, tex2D(LUT, float2(0.1, 0.1)).r, "
                    "BIAS, 1);", ", uniform sampler2D LUT, uniform float BIAS")  # fmt: skip
    probe = '#pragma parameter BIAS "bias" 0.5 0.0 1.0\n' + probe
    text = ("shaders = 2\nshader0 = bright.cg\nscale_type0 = source\nfloat_framebuffer0 = {fp}\n"
            "shader1 = probe.cg\ntextures = LUT\nLUT = lut.png\nLUT_linear = false\n"
            "parameters = BIAS\nBIAS = 0.25\n")  # fmt: skip
    shaders = {"bright.cg": bright, "probe.cg": probe}
    spec = _preset(tmp_path, text.format(fp="true"), shaders)
    (out,) = _run(spec, [_frame()], (4, 4), backend)
    # GAIN 3.0 (the #pragma default) kept unclamped by the float FBO: 3/4; BIAS from the preset
    assert tuple(out[0, 0][:3]) == (191, 200, 64)
    (out,) = _run(spec, [_frame()], (4, 4), backend, parameters={"GAIN": 2.0, "BIAS": 1.0})
    assert tuple(out[0, 0][:3]) == (128, 200, 255)
    spec = _preset(tmp_path, text.format(fp="false"), shaders)
    (out,) = _run(spec, [_frame()], (4, 4), backend)
    assert out[0, 0, 0] == 64  # an RGBA8 FBO clamps 3.0 to 1


@pytest.mark.parametrize("backend", BACKENDS)
def test_wrap_modes(tmp_path: Path, backend: str) -> None:
    probe = _shader("return tex2D(s, tex + float2(IN.video_size.x / IN.texture_size.x, 0));")
    results = {}
    for mode in ("clamp_to_border", "clamp_to_edge", "repeat", "mirrored_repeat"):
        spec = _preset(tmp_path, f"shaders = 2\nshader0 = copy.cg\nscale_type0 = absolute\n"
                       f"scale0 = 4\nshader1 = probe.cg\nwrap_mode1 = {mode}\n"
                       "filter_linear1 = false\n", {"copy.cg": COPY, "probe.cg": probe})
        (out,) = _run(spec, [_frame(size=(4, 4))], (4, 4), backend)
        results[mode] = out
    # the 4x4 image in a 4x4 FBO, read one image width to the right
    assert (results["clamp_to_border"][..., :3] == 0).all()
    assert (results["clamp_to_edge"] == results["clamp_to_edge"][:, 3:4]).all()
    frame = _frame(size=(4, 4))
    assert np.array_equal(results["repeat"], frame)
    assert np.array_equal(results["mirrored_repeat"], frame[:, ::-1])


def test_unknown_param_and_unused_preset_parameter(tmp_path: Path) -> None:
    spec = _preset(tmp_path, "shaders = 1\nshader0 = copy.cg\nparameters = NOPE\nNOPE = 1\n",
                   {"copy.cg": COPY})
    runner = ChainRunner(spec, (4, 4), (4, 4), backend="numpy")
    assert [w.code for w in runner.warnings] == ["W3610"]
    assert runner.warnings[0].span is not None and runner.warnings[0].span.line == 4
    runner.release()
    with pytest.raises(CgError) as e:
        ChainRunner(spec, (4, 4), (4, 4), backend="numpy", parameters={"X": 1.0})
    assert e.value.diagnostics[0].code == "E3613"


def test_a_pass_that_does_not_compile_points_at_the_preset(tmp_path: Path) -> None:
    spec = _preset(tmp_path, "shaders = 1\n\nshader0 = bad.cg\n",
                   {"bad.cg": "float4 main() : COLOR { return 1; }"})
    with pytest.raises(CgError) as e:
        ChainRunner(spec, (4, 4), (4, 4), backend="numpy")
    head = e.value.diagnostics[0]
    assert head.code == "E3610" and head.span.line == 3 and "main_vertex" in head.message
    assert "shader0 = bad.cg" in e.value.render()


def test_a_lut_that_does_not_load_points_at_the_preset(tmp_path: Path) -> None:
    (tmp_path / "lut.png").write_text("not an image")
    spec = _preset(tmp_path, "shaders = 1\nshader0 = copy.cg\ntextures = LUT\nLUT = lut.png\n",
                   {"copy.cg": COPY})
    with pytest.raises(CgError) as e:
        ChainRunner(spec, (4, 4), (4, 4), backend="numpy")
    assert e.value.diagnostics[0].code == "E3612" and e.value.diagnostics[0].span.line == 4


# -- real presets: the GPU and the NumPy backend agree -----------------------------------------

#: single pass, multi-pass, LUTs, history, float and sRGB framebuffers, every scale type
CORPUS = (
    "crt/crt-geom.cgp",  # one pass, #pragma parameters
    "crt/gtuv50.cgp",  # three passes, float FBOs, source and viewport scales
    "crt/crt-hyllian-multipass.cgp",  # sRGB FBOs
    "motionblur/braid-rewind.cgp",  # PREV..PREV6 bound (seven history textures)
)
#: more of the same, run with the slow tests
CORPUS_SLOW = (
    "xbr/xbr-lv2.cgp",
    "xbrz/xbrz-freescale-multipass.cgp",  # PASSPREV, viewport scale
    "scalefx/scalefx.cgp",  # five passes, float FBOs, aliases
    "handheld/lcd-grid-v2.cgp",
    "crt/dotmask.cgp",
)


def _corpus_frame() -> np.ndarray:
    """Pixel art, 64x48: flat colours, a disc, a diagonal and a gradient strip.  Flat colours
    matter: shaders like ScaleFX compare colour distances, and on a smooth gradient their
    near-ties fall either way with the last bit of float arithmetic (GPU or NumPy)."""
    yy, xx = np.mgrid[0:48, 0:64]
    img = np.zeros((48, 64, 4), np.uint8)
    img[...] = (24, 32, 120, 255)
    img[(xx > 4) & (xx < 30) & (yy > 26) & (yy < 42)] = (250, 200, 0, 255)
    img[(xx - 46) ** 2 + (yy - 20) ** 2 < 150] = (0, 220, 90, 255)
    img[np.abs(xx - yy - 8) < 1] = (255, 255, 255, 255)
    img[:4, :, 0] = (xx[:4] * 4).astype(np.uint8)  # a strip of gradient for the filters
    return img


@pytest.mark.gl
@pytest.mark.skipif(not COMMON_SHADERS.is_dir(), reason=f"no common-shaders at {COMMON_SHADERS}")
@pytest.mark.parametrize(
    "name", [*CORPUS, *(pytest.param(n, marks=pytest.mark.slow) for n in CORPUS_SLOW)]
)
def test_corpus_presets_agree_across_backends(name: str, gl_context: object) -> None:
    path = COMMON_SHADERS / name
    if not path.is_file():
        pytest.skip(f"{name} is not in this copy of common-shaders")
    spec = load_preset(path, DiagnosticBag())
    frames = [_corpus_frame(), np.roll(_corpus_frame(), 3, axis=1)]
    gpu = _run(spec, frames, (128, 96), "gpu")[-1]
    cpu = _run(spec, frames, (128, 96), "numpy")[-1]
    diff = np.abs(gpu.astype(int) - cpu.astype(int))
    assert gpu[..., :3].max() > 0, "the GPU drew nothing"
    assert (diff > TOLERANCE).mean() < 0.001, f"{int((diff > TOLERANCE).sum())} components differ"


@pytest.mark.parametrize("backend", BACKENDS)
def test_an_unset_filter_is_video_smooth(tmp_path: Path, backend: str) -> None:
    spec = _preset(tmp_path, "shaders = 1\nshader0 = copy.cg\n", {"copy.cg": COPY})
    frame = _frame(5, (4, 4))
    (sharp,) = _run(spec, [frame], (8, 8), backend)
    assert np.array_equal(sharp[::2, ::2], frame) and np.array_equal(sharp[1::2, 1::2], frame)
    (smooth,) = _run(spec, [frame], (8, 8), backend, video_smooth=True)
    assert not np.array_equal(smooth[1::2, 1::2], frame)  # bilinear between texels


def test_a_passs_two_entries_come_from_one_parse(tmp_path: Path) -> None:
    import cgpy
    from cgpy.api import ParseCache
    from cgpy.runtime.chain.programs import chain_defines, compile_pass

    spec = _preset(tmp_path, 'shaders = 2\nshader0 = "a.cg"\nshader1 = "a.cg"\n',
                   {"a.cg": VERTEX + "float4 main_fragment(float2 tex : TEXCOORD0, "
                            "uniform sampler2D s : TEXUNIT0) : COLOR { return tex2D(s, tex); }"})
    defines = chain_defines(spec)
    cache = ParseCache()
    first = compile_pass(spec.passes[0], defines, parse_cache=cache)
    assert cache.hits == 1  # main_fragment reused main_vertex's parse
    compile_pass(spec.passes[1], defines, parse_cache=cache)
    assert cache.hits == 3  # the second pass's file is the first's: no parse at all
    # the same programs as compiles of their own
    for prog, entry in ((first.vertex, "main_vertex"), (first.fragment, "main_fragment")):
        alone = cgpy.compile(tmp_path / "a.cg", entry=entry, defines=defines, arithmetic="arbfp1")
        assert prog.compiled.glsl == alone.glsl
    # without a cache given (one of the pass's own), the same programs
    again = compile_pass(spec.passes[0], defines)
    assert again.fragment.compiled.glsl == first.fragment.compiled.glsl
