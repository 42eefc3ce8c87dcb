"""``cgpy export PRESET.cgp --html``: a RetroArch chain as a web page, checked in headless
Chromium against ``cgpy run`` of the same preset.

A two-pass preset written here (its own tiny .cg files and LUT) needs no corpus: a 2x
``source`` pass into a float FBO with an alias and a ``#pragma parameter``, then a pass to the
viewport that reads its input, ORIG, the alias, PREV, a LUT and the IN sizes.  Three presets of
libretro/common-shaders run where ``benchmarks/get_corpus.sh`` fetched it (skipped otherwise).
The browser machinery is ``helpers.browser`` (as tests/test_web_export.py).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers.browser import canvas_pixels, open_browser, open_page
from helpers.chain_sources import INPUT, VERTEX
from PIL import Image
from project_paths import COMMON_SHADERS

from cgpy.cli.main import main as cgpy_main
from cgpy.core.diagnostics import DiagnosticBag
from cgpy.formats.html.chain import chain_document
from cgpy.formats.retroarch.preset import load_preset
from cgpy.runtime.chain.frames import read_frames
from cgpy.runtime.chain.plan import plan_chain

FIRST = """#pragma parameter GAIN "Gain" 0.8 0.0 2.0 0.05
#ifdef PARAMETER_UNIFORM
uniform float GAIN;
#else
#define GAIN 0.8
#endif
""" + INPUT + VERTEX + """
float4 main_fragment(float2 tex : TEXCOORD0, uniform input IN,
                     uniform sampler2D s : TEXUNIT0) : COLOR
{
    float4 c = tex2D(s, tex);
    // more than 1 in a float FBO: the next pass scales it back
    return float4(c.rgb * GAIN * 1.5, 1.0);
}
"""
SECOND = INPUT + VERTEX + """
float4 main_fragment(float2 tex : TEXCOORD0, float2 lut : TEXCOORD1, uniform input IN,
                     uniform sampler2D decal : TEXUNIT0, uniform tex_info ORIG,
                     uniform tex_info FIRSTPASS, uniform tex_info PREV,
                     uniform sampler2D LUT) : COLOR
{
    float2 texel = floor(tex * IN.texture_size);
    float grid = fmod(texel.x + texel.y, 2.0) * 0.1;
    float3 a = tex2D(decal, tex).rgb / 1.5;
    float3 o = tex2D(ORIG.texture, tex * IN.texture_size / IN.video_size
                     * ORIG.video_size / ORIG.texture_size).rgb;
    float3 f = tex2D(FIRSTPASS.texture, tex).rgb / 1.5;
    float3 p = tex2D(PREV.texture, float2(0.01, 0.01)).rgb;
    float3 l = tex2D(LUT, lut).rgb;
    float size = IN.output_size.x / 1000.0 + fmod(IN.frame_count, 7.0) * 0.03;
    return float4(0.5 * a + 0.2 * o + 0.1 * f + 0.05 * p + 0.15 * l - grid + size, 1.0);
}
"""
PRESET = """shaders = 2
shader0 = first.cg
scale_type0 = source
scale0 = 2.0
filter_linear0 = false
float_framebuffer0 = true
alias0 = FIRSTPASS
shader1 = second.cg
filter_linear1 = true
frame_count_mod1 = 5
textures = LUT
LUT = lut.png
LUT_linear = false
GAIN = 0.9
"""


def _frame(size: tuple[int, int] = (16, 12)) -> np.ndarray:
    """Pixel art, top row first, as the PNG on disk: flat blocks of colour."""
    w, h = size
    yy, xx = np.mgrid[0:h, 0:w]
    img = np.zeros((h, w, 4), np.uint8)
    img[...] = (30, 40, 140, 255)
    img[(xx < w // 2) & (yy > h // 3)] = (240, 190, 10, 255)
    img[(xx - 3 * w // 4) ** 2 + (yy - h // 3) ** 2 < (h // 4) ** 2] = (0, 210, 90, 255)
    return img


def _write_preset(folder: Path) -> tuple[Path, Path]:
    (folder / "first.cg").write_text(FIRST)
    (folder / "second.cg").write_text(SECOND)
    lut = np.zeros((4, 4, 4), np.uint8)
    lut[..., 0] = np.arange(4)[None, :] * 80
    lut[..., 1] = np.arange(4)[:, None] * 80
    lut[..., 3] = 255
    Image.fromarray(lut, "RGBA").save(folder / "lut.png")
    (folder / "p.cgp").write_text(PRESET)
    Image.fromarray(_frame(), "RGBA").save(folder / "frame.png")
    return folder / "p.cgp", folder / "frame.png"


def _agreement(a: np.ndarray, b: np.ndarray) -> float:
    """The share of pixels whose RGB differ by at most 2 levels."""
    d = np.abs(a[..., :3].astype(int) - b[..., :3].astype(int)).max(axis=2)
    return float(np.mean(d <= 2))


def _export(preset: Path, frame: Path, out: Path, *options: str) -> None:
    rc = cgpy_main(["export", str(preset), "--html", str(out), "--input", str(frame), *options])
    assert rc == 0


def _cgpy_run(preset: Path, frame: Path, out: Path, *options: str) -> np.ndarray:
    """``cgpy run`` of the preset, as the page's canvas reads back: bottom row first."""
    rc = cgpy_main(["run", str(preset), "--input", str(frame), "-o", str(out), *options])
    assert rc == 0
    return np.asarray(Image.open(out).convert("RGBA"))[::-1]


# ----------------------------------------------------------------------------- no browser


def test_document_holds_the_plan_the_values_and_the_sliders(tmp_path: Path):
    preset, frame = _write_preset(tmp_path)
    chain = load_preset(preset, DiagnosticBag())
    (image,) = read_frames(frame)
    plans = plan_chain(chain, (16, 12), (32, 24))
    doc, _, notes = chain_document(chain, image, (32, 24), plans)
    assert doc["kind"] == "chain" and doc["size"] == [32, 24]
    assert doc["frame"]["texture_size"] == [256, 256]  # RetroArch's 256 x 2^k frame texture
    assert [p["fbo"] for p in doc["passes"]] == [0, None]
    # pass 0: 16x12 -> 32x24 in a float FBO sized from the frame texture, 2 x 256 = 512
    # square; read linearly (filter_linear1 is pass 1's)
    (fbo,) = doc["fbos"]
    assert fbo["size"] == [512, 512] and fbo["image"] == [32, 24] and fbo["format"] == "float"
    assert fbo["sampling"] == {"filter": "linear", "wrap": ["REPEAT", "REPEAT"]}
    assert doc["frame"]["sampling"] == {"filter": "nearest", "wrap": ["REPEAT", "REPEAT"]}
    # the 4x4 LUT fills its texture: clamp_to_border becomes CLAMP_TO_EDGE, and a note says so
    assert doc["luts"][0]["sampling"]["wrap"] == ["CLAMP_TO_EDGE", "CLAMP_TO_EDGE"]
    assert any(n.startswith("clamp_to_border") and "texture LUT (x and y)" in n for n in notes)
    second = {u["cg"]: u["value"] for u in doc["passes"][1]["uniforms"]}
    assert second["IN.texture_size"] == [512.0, 512.0]
    assert second["IN.video_size"] == [32.0, 24.0]
    assert second["IN.output_size"] == [32.0, 24.0]
    assert second["ORIG.video_size"] == [16.0, 12.0]
    assert second["FIRSTPASS.texture_size"] == [512.0, 512.0]
    assert second["PREV.video_size"] == [256.0, 256.0]  # before history: the full texture
    quad = doc["passes"][1]["quad"]
    assert quad["texcoord"] == [0.0, 0.0, 0.0625, 0.0, 0.0, 0.046875, 0.0625, 0.046875]
    assert quad["position"][:3] == [0.0, 1.0, 0.0]  # the last pass draws flipped
    samplers = {s["cg"]: s["texture"] for s in doc["passes"][1]["samplers"]}
    assert samplers == {"decal": "fbo:0", "ORIG.texture": "frame",
                        "FIRSTPASS.texture": "fbo:0", "PREV.texture": "empty",
                        "LUT": "lut:LUT"}  # fmt: skip
    (gain,) = doc["parameters"]
    assert (gain["default"], gain["min"], gain["max"], gain["step"], gain["start"]) == (
        0.8, 0.0, 2.0, 0.05, 0.9)  # fmt: skip
    first = {u["cg"]: u for u in doc["passes"][0]["uniforms"]}
    assert first["GAIN"]["param"] == "GAIN"
    (lut,) = doc["luts"]
    assert lut["size"] == [4, 4] and lut["png"].startswith("iVBORw0KGgo")


def test_cli_exports_a_preset(tmp_path: Path, capsys):
    preset, frame = _write_preset(tmp_path)
    out = tmp_path / "p.html"
    rc = cgpy_main(["export", str(preset), "--html", str(out), "--input", str(frame),
                    "--param", "GAIN=1.2", "--output-size", "40x30"])  # fmt: skip
    captured = capsys.readouterr()
    assert rc == 0, captured.err
    assert "wrote" in captured.out and "2 passes" in captured.out and "40x30" in captured.out
    assert "note: clamp_to_border" in captured.err and "texture LUT" in captured.err
    text = out.read_text(encoding="utf-8")
    assert '"kind":"chain"' in text and '"start":1.2' in text and "main_fragment" in text


def test_cli_preset_errors_are_readable(tmp_path: Path, capsys):
    preset, frame = _write_preset(tmp_path)
    out = tmp_path / "p.html"
    assert cgpy_main(["export", str(preset), "--html", str(out)]) == 2
    assert "--input" in capsys.readouterr().err
    rc = cgpy_main(["export", str(preset), "--html", str(out), "--input", str(frame),
                    "--param", "NOSUCH=1"])  # fmt: skip
    err = capsys.readouterr().err
    assert rc == 1 and "E3613" in err and "GAIN" in err and "Traceback" not in err
    (tmp_path / "second.cg").write_text("float4 main_fragment() : COLOR { return nosuch; }")
    rc = cgpy_main(["export", str(preset), "--html", str(out), "--input", str(frame)])
    err = capsys.readouterr().err
    assert rc == 1 and "E3610" in err and "p.cgp:8" in err and "Traceback" not in err
    assert not out.exists()


def test_a_pass_webgl2_cannot_run_is_E3770(tmp_path: Path, capsys):
    """GLSL ES 3.00 has no 1D textures: cgpy run runs the pass, the page cannot hold it."""
    preset, frame = _write_preset(tmp_path)
    (tmp_path / "first.cg").write_text(VERTEX + """
float4 main_fragment(float2 tex : TEXCOORD0, uniform sampler1D s : TEXUNIT0) : COLOR
{ return tex1D(s, tex.x); }
""")
    rc = cgpy_main(["export", str(preset), "--html", str(tmp_path / "p.html"),
                    "--input", str(frame)])  # fmt: skip
    err = capsys.readouterr().err
    assert rc == 1 and "E3770" in err and "p.cgp:2:1" in err and "sampler1D" in err
    assert "Traceback" not in err and not (tmp_path / "p.html").exists()


def test_a_bare_shader_with_input_exports(tmp_path: Path, capsys):
    _, frame = _write_preset(tmp_path)
    out = tmp_path / "one.html"
    rc = cgpy_main(["export", str(tmp_path / "first.cg"), "--html", str(out),
                    "--input", str(frame)])  # fmt: skip
    assert rc == 0, capsys.readouterr().err
    assert '"kind":"chain"' in out.read_text(encoding="utf-8")


# ----------------------------------------------------------------------------- in a browser


@pytest.fixture(scope="module")
def browser():
    with open_browser() as b:
        yield b


def test_fixture_preset_matches_cgpy_run(browser, tmp_path: Path):
    preset, frame = _write_preset(tmp_path)
    _export(preset, frame, tmp_path / "p.html", "--output-size", "32x24")
    want = _cgpy_run(preset, frame, tmp_path / "p.png", "--output-size", "32x24")
    page = open_page(browser, tmp_path / "p.html", "?embed")
    try:
        assert page.evaluate("window.cgpyPage.error") is None and page.cgpy_errors == []
        got = canvas_pixels(page)
        assert got.shape == want.shape
        share = _agreement(got, want)
        assert share >= 0.99, f"only {share:.2%} of pixels within 2 levels"
        assert got[..., :3].std() > 10  # a picture, not a flat colour
        box = page.locator("canvas").bounding_box()
        assert (box["x"], box["y"], box["width"], box["height"]) == (0, 0, 32, 24)
        assert not page.locator(".panel").is_visible()
    finally:
        page.close()


def test_a_parameter_slider_changes_the_picture(browser, tmp_path: Path):
    preset, frame = _write_preset(tmp_path)
    _export(preset, frame, tmp_path / "p.html", "--output-size", "32x24")
    page = open_page(browser, tmp_path / "p.html")
    try:
        before = canvas_pixels(page)
        page.locator('input[type=range][data-param="GAIN"]').fill("0.3")
        assert page.evaluate("window.cgpyPage.params.GAIN") == pytest.approx(0.3)
        after = canvas_pixels(page)
        assert _agreement(before, after) < 0.5
        assert "--param GAIN=0.3" in page.locator("#command").inner_text()
        # the page at GAIN 0.3 is cgpy run --param GAIN=0.3
        want = _cgpy_run(preset, frame, tmp_path / "p3.png", "--output-size", "32x24",
                         "--param", "GAIN=0.3")  # fmt: skip
        assert _agreement(after, want) >= 0.99
        notes = page.locator("#notes").inner_text()
        assert "PREV" in notes and "clamp_to_border" in notes
        assert "first.cg" in page.locator("#tabs").inner_text()
    finally:
        page.close()


def test_frame_count_in_the_page_is_cgpy_runs(browser, tmp_path: Path):
    """IN.frame_count (Play steps it) with frame_count_mod1 = 5, as cgpy run --frame-count."""
    preset, frame = _write_preset(tmp_path)
    _export(preset, frame, tmp_path / "p.html", "--output-size", "32x24")
    page = open_page(browser, tmp_path / "p.html", "?embed")
    try:
        at0 = canvas_pixels(page)
        page.evaluate("window.cgpyPage.frameCount = 13")
        got = canvas_pixels(page)
        want = _cgpy_run(preset, frame, tmp_path / "p13.png", "--output-size", "32x24",
                         "--frame-count", "13")  # fmt: skip
        assert _agreement(got, want) >= 0.99 and _agreement(got, at0) < 0.5
    finally:
        page.close()


#: pass 2 of a chain whose vertex program reads what RetroArch's Cg driver feeds by name
#: (members without a semantic of varying struct parameters): the frame's and pass 1's texture
#: coordinates, and PASSPREV1.texture_size, which the driver sets with cgGLSetParameter2f and
#: so reaches a varying as a constant
BY_NAME = """
struct orig { float2 tex_coord; uniform sampler2D texture; };
struct fbo { float2 tex_coord; float2 texture_size; };
void main_vertex(float4 position : POSITION, float2 tex : TEXCOORD0,
                 uniform float4x4 modelViewProj, orig ORIG, fbo PASS1, fbo PASSPREV1,
                 out float4 oPos : POSITION, out float4 a : TEXCOORD1)
{
    oPos = mul(modelViewProj, position);
    a = float4(ORIG.tex_coord * 8.0, PASS1.tex_coord * 8.0 + PASSPREV1.texture_size / 1024.0);
}
float4 main_fragment(float4 a : TEXCOORD1) : COLOR
{
    return float4(a.x, a.y, a.z, 1.0) + float4(0.0, 0.0, 0.0, a.w);
}
"""


def _write_by_name_preset(folder: Path) -> tuple[Path, Path]:
    (folder / "first.cg").write_text(FIRST)
    (folder / "byname.cg").write_text(BY_NAME)
    (folder / "p.cgp").write_text("shaders = 2\nshader0 = first.cg\nscale_type0 = source\n"
                                  "scale0 = 2.0\nshader1 = byname.cg\n")  # fmt: skip
    Image.fromarray(_frame(), "RGBA").save(folder / "frame.png")
    return folder / "p.cgp", folder / "frame.png"


def test_inputs_fed_by_name_are_in_the_document(tmp_path: Path):
    preset, frame = _write_by_name_preset(tmp_path)
    chain = load_preset(preset, DiagnosticBag())
    (image,) = read_frames(frame)
    plans = plan_chain(chain, (16, 12), (32, 24))
    doc, _, _ = chain_document(chain, image, (32, 24), plans)
    second = doc["passes"][1]
    arrays = {a["array"] for a in second["attributes"] if "array" in a}
    assert {"ORIG.tex_coord", "PASS1.tex_coord", "PASSPREV1.texture_size"} <= arrays
    quad = second["quad"]
    # the frame: 16x12 in its 256x256 texture; pass 1: 32x24 in a 512x512 FBO
    assert quad["ORIG.tex_coord"] == [0.0, 0.0, 0.0625, 0.0, 0.0, 0.046875, 0.0625, 0.046875]
    assert quad["PASS1.tex_coord"] == [0.0, 0.0, 0.0625, 0.0, 0.0, 0.046875, 0.0625, 0.046875]
    assert quad["PASSPREV1.texture_size"] == [512.0, 512.0] * 4


def test_inputs_fed_by_name_match_cgpy_run(browser, tmp_path: Path):
    preset, frame = _write_by_name_preset(tmp_path)
    _export(preset, frame, tmp_path / "p.html", "--output-size", "32x24")
    want = _cgpy_run(preset, frame, tmp_path / "p.png", "--output-size", "32x24")
    page = open_page(browser, tmp_path / "p.html", "?embed")
    try:
        assert page.evaluate("window.cgpyPage.error") is None and page.cgpy_errors == []
        got = canvas_pixels(page)
        assert _agreement(got, want) >= 0.99
        # a gradient of the fed coordinates (red, green), and blue from the constant: not the
        # (0, 0, 0, 1) an unfed input reads
        assert got[..., 0].max() > 100 and got[..., 1].max() > 80 and got[..., 2].min() > 100
    finally:
        page.close()


def test_without_webgl2_the_preset_page_says_so(browser, tmp_path: Path):
    preset, frame = _write_preset(tmp_path)
    _export(preset, frame, tmp_path / "p.html")
    stub = """
        const original = HTMLCanvasElement.prototype.getContext;
        HTMLCanvasElement.prototype.getContext = function (kind, ...rest) {
            return kind === "webgl2" ? null : original.call(this, kind, ...rest);
        };
    """
    page = open_page(browser, tmp_path / "p.html", init_script=stub)
    try:
        assert page.evaluate("window.cgpyPage.ready") is False
        assert "needs WebGL2" in page.locator("#error").inner_text()
        assert not page.locator("canvas").is_visible()
        assert "GAIN" in page.locator("#controls").inner_text()  # the sliders are still there
    finally:
        page.close()


#: a single pass with a LUT; three passes with float FBOs and a viewport scale; two xBRZ
#: passes with a free scale; ScaleFX, five passes read by alias whose vertex programs read
#: inputs RetroArch feeds by name (PASSPREVn.texture_size, ORIG.tex_coord): the page feeds them
#: as cgpy run does (it drew 71 % of its pixels alike while it did not)
CORPUS = (
    "handheld/gb-palette-pocket.cgp",
    "crt/gtuv50.cgp",
    "xbrz/xbrz-freescale-multipass.cgp",
    "scalefx/scalefx.cgp",
)


def _corpus_frame(path: Path) -> None:
    """Pixel art, 64x48, flat colours only: ScaleFX compares colour distances, and on a
    gradient its near-ties fall either way with the last bit of the arithmetic."""
    yy, xx = np.mgrid[0:48, 0:64]
    img = np.zeros((48, 64, 4), np.uint8)
    img[...] = (24, 32, 120, 255)
    img[(xx > 4) & (xx < 30) & (yy > 26) & (yy < 42)] = (250, 200, 0, 255)
    img[(xx - 46) ** 2 + (yy - 20) ** 2 < 150] = (0, 220, 90, 255)
    img[np.abs(xx - yy - 8) < 1] = (255, 255, 255, 255)
    Image.fromarray(img, "RGBA").save(path)


@pytest.mark.skipif(not COMMON_SHADERS.is_dir(), reason=f"no common-shaders at {COMMON_SHADERS} "
                    "(benchmarks/get_corpus.sh fetches it)")  # fmt: skip
@pytest.mark.parametrize("name", CORPUS)
def test_corpus_preset_matches_cgpy_run(browser, tmp_path: Path, name: str):
    preset = COMMON_SHADERS / name
    if not preset.is_file():
        pytest.skip(f"{name} is not in this copy of common-shaders")
    frame = tmp_path / "frame.png"
    _corpus_frame(frame)
    _export(preset, frame, tmp_path / "p.html", "--output-size", "128x96")
    want = _cgpy_run(preset, frame, tmp_path / "p.png", "--output-size", "128x96")
    page = open_page(browser, tmp_path / "p.html", "?embed")
    try:
        assert page.evaluate("window.cgpyPage.error") is None and page.cgpy_errors == []
        got = canvas_pixels(page)
        share = _agreement(got, want)
        assert share >= 0.99, f"{name}: only {share:.2%} of pixels within 2 levels"
        assert got[..., :3].max() > 0
    finally:
        page.close()


# ------------------------------------------------------------------ a mipmapped LUT

MIPMAP_FRAGMENT = INPUT + VERTEX + """
float4 main_fragment(float2 tex : TEXCOORD0, float2 lut : TEXCOORD1,
                     uniform sampler2D decal : TEXUNIT0, uniform sampler2D NOISE) : COLOR
{
    // 64 LUT texels over 13 pixels each way: 4.9 texels a pixel, a level of detail of 2.3, where
    // trilinear filtering would blend levels 2 and 3; the offset keeps level 2's texel edges
    // (16 texels over 13 pixels) off the pixel centres, where rounding would decide a texel
    return float4(tex2D(NOISE, lut + 0.013).rgb, 1.0);
}
"""
MIPMAP_PRESET = """shaders = 1
shader0 = noise.cg
textures = NOISE
NOISE = noise.png
NOISE_linear = {linear}
NOISE_mipmap = true
NOISE_wrap_mode = repeat
"""


def _write_mipmap_preset(folder: Path, linear: bool) -> tuple[Path, Path]:
    (folder / "noise.cg").write_text(MIPMAP_FRAGMENT)
    rng = np.random.default_rng(7)
    lut = rng.integers(0, 256, (64, 64, 4), dtype=np.uint8)
    lut[..., 3] = 255
    Image.fromarray(lut, "RGBA").save(folder / "noise.png")
    (folder / "p.cgp").write_text(MIPMAP_PRESET.format(linear=str(linear).lower()))
    Image.fromarray(_frame(), "RGBA").save(folder / "frame.png")
    return folder / "p.cgp", folder / "frame.png"


@pytest.mark.parametrize("linear", [True, False])
def test_a_mipmapped_lut_samples_as_the_gl_driver_does(tmp_path: Path, linear: bool):
    """``gl_load_texture_data`` gives a mipmapped LUT one level a lookup: LINEAR_MIPMAP_NEAREST,
    or NEAREST_MIPMAP_NEAREST when ``NAME_linear = false``; the page names the runners' filter."""
    preset, frame = _write_mipmap_preset(tmp_path, linear)
    chain = load_preset(preset, DiagnosticBag())
    (image,) = read_frames(frame)
    plans = plan_chain(chain, (16, 12), (13, 13))
    doc, _, _ = chain_document(chain, image, (13, 13), plans)
    (lut,) = doc["luts"]
    want = "linear_mipmap_nearest" if linear else "nearest_mipmap_nearest"
    assert lut["sampling"]["filter"] == want


@pytest.mark.parametrize("linear", [True, False])
def test_a_mipmapped_lut_matches_cgpy_run(browser, tmp_path: Path, linear: bool):
    preset, frame = _write_mipmap_preset(tmp_path, linear)
    _export(preset, frame, tmp_path / "p.html", "--output-size", "13x13")
    want = _cgpy_run(preset, frame, tmp_path / "p.png", "--output-size", "13x13")
    page = open_page(browser, tmp_path / "p.html", "?embed")
    try:
        assert page.evaluate("window.cgpyPage.error") is None and page.cgpy_errors == []
        got = canvas_pixels(page)
        # glGenerateMipmap's box filter rounds as each implementation likes (the GL spec leaves
        # it open): level 2, two halvings below the image, differs from Mesa's by a level or
        # two, a bilinear lookup of it by up to 3.  Trilinear filtering, or none, misses by far
        # more (no pixel within 2 levels before the page filtered as the driver does).
        d = np.abs(got[..., :3].astype(int) - want[..., :3].astype(int)).max(axis=2)
        assert d.max() <= 4 and float(np.mean(d <= 2)) >= 0.95, (d.max(), np.mean(d <= 2))
        assert got[..., :3].std() > 10  # noise, not one flat level
    finally:
        page.close()
