"""``cgpy convert``: Cg presets and shaders as RetroArch GLSL and slang.

What is checked:

- the names RetroArch's drivers bind (``backends/glsl/libretro``), per pass, in both dialects;
- every converted file passes glslangValidator as RetroArch's drivers split it (desktop GLSL,
  GLSL ES as the GLES driver rewrites the version, SPIR-V with ``-V`` for slang), over a test
  preset and a slice of libretro/common-shaders here, all of common-shaders in the slow sweep;
- a moderngl host that lays a chain out as ``cgpy run``'s chain runner does and binds the
  converted files by the names RetroArch's GLSL driver binds (and, with the blocks made plain
  uniforms, by the slang semantics) draws them exactly as the runner draws the Cg: one pass,
  multipass presets of common-shaders, and a preset of three passes with an alias, a float
  framebuffer, a LUT, ORIG, PASS1, PASSPREV2, PREV, parameters with preset values and the
  stock pass;
- the ``.glslp`` / ``.slangp`` reads back (through the ``.cgp`` reader) as the same chain;
- bad input: located messages, a non-zero exit, nothing written.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest
from helpers.retroarch_host import ConvertedChain, GlslBinder, SlangBinder
from project_paths import COMMON_SHADERS

from cgpy.backends.glsl.libretro import RetroArchNames
from cgpy.cli.main import main as cli_main
from cgpy.core.diagnostics import CgError, DiagnosticBag
from cgpy.core.source import SourceRegistry
from cgpy.formats.retroarch.convert import Conversion, convert, write_output
from cgpy.formats.retroarch.preset import load_preset
from cgpy.formats.retroarch.stages import glsl_stage, slang_stages
from cgpy.runtime.chain.spec import ChainSpec

GLSLANG = shutil.which("glslangValidator")
TARGETS = ("glsl-retroarch", "slang")

# ----------------------------------------------------------------------------- fixtures

#: a last pass reading everything a pass can: the frame on TEXUNIT0, IN, ORIG with its
#: texcoords, PASS1, PASSPREV2, an alias, PREV, a LUT, a parameter, COLOR
MIX = """
#pragma parameter GAIN "Gain" 0.75 0.0 2.0 0.05
#ifdef PARAMETER_UNIFORM
uniform float GAIN;
#else
#define GAIN 0.75
#endif
// 1: ORIG read through ORIG.tex_coord, 0: through coordinates made from its sizes
#ifndef ORIG_TC
#define ORIG_TC 1.0
#endif

struct input
{
    float2 video_size;
    float2 texture_size;
    float2 output_size;
    float frame_count;
    float frame_direction;
};

struct frame
{
    uniform float2 video_size;
    uniform float2 texture_size;
    uniform sampler2D texture;
};

struct coords
{
    float2 tex_coord;
};

uniform sampler2D lut;

struct out_vertex
{
    float4 position : POSITION;
    float2 tex : TEXCOORD0;
    float2 orig_tex : TEXCOORD1;
    float4 color : COLOR0;
};

out_vertex main_vertex(float4 position : POSITION, float2 tex : TEXCOORD0,
    float4 color : COLOR, uniform float4x4 modelViewProj, uniform input IN, coords ORIG)
{
    out_vertex o;
    o.position = mul(modelViewProj, position);
    o.tex = tex;
    o.orig_tex = ORIG.tex_coord;
    o.color = color * (IN.frame_direction > 0.0 ? 1.0 : 0.5);
    return o;
}

float4 main_fragment(out_vertex v, uniform sampler2D src : TEXUNIT0, uniform input IN,
    frame ORIG, frame PASS1, frame PASSPREV2, frame FIRST, frame PREV) : COLOR
{
    float2 uv = v.tex * IN.texture_size / IN.video_size;
    float4 a = tex2D(src, v.tex);
    float4 b = tex2D(ORIG.texture, v.orig_tex * ORIG_TC + uv * ORIG.video_size / ORIG.texture_size
                     * (1.0 - ORIG_TC));
    float4 c = tex2D(PASS1.texture, uv * PASS1.video_size / PASS1.texture_size);
    float4 d = tex2D(PASSPREV2.texture, uv * PASSPREV2.video_size / PASSPREV2.texture_size);
    float4 e = tex2D(FIRST.texture, uv * FIRST.video_size / FIRST.texture_size);
    float4 p = tex2D(PREV.texture, uv * PREV.video_size / PREV.texture_size);
    float4 l = tex2D(lut, uv);
    float t = frac(IN.frame_count / 8.0);
    float4 sum = a * 0.2 + b * 0.1 + c * 0.15 + d * 0.15 + e * 0.1 + p * 0.1 + l * 0.2;
    return sum * GAIN * v.color + t * 0.05 + IN.output_size.x / 10000.0;
}
"""

#: an earlier pass: the frame scaled by a parameter, and by where in the frame it is
TINT = """
#pragma parameter TINT "Tint" 0.5 0.0 1.0 0.1
#ifdef PARAMETER_UNIFORM
uniform float TINT;
#else
#define TINT 0.5
#endif
struct input { float2 video_size; float2 texture_size; float2 output_size; float frame_count;
               float frame_direction; };
void main_vertex(float4 position : POSITION, float2 tex : TEXCOORD0,
                 uniform float4x4 modelViewProj,
                 out float4 oPosition : POSITION, out float2 oTex : TEXCOORD0)
{
    oPosition = mul(modelViewProj, position);
    oTex = tex;
}
float4 main_fragment(float2 tex : TEXCOORD0, uniform sampler2D s : TEXUNIT0,
                     uniform input IN) : COLOR
{
    float2 uv = tex * IN.texture_size / IN.video_size;
    return tex2D(s, tex) * float4(1.0, TINT, 1.0 - TINT, 1.0) + float4(uv, 0.0, 0.0) * 0.25;
}
"""

PRESET = """shaders = 3

shader0 = tint.cg
alias0 = FIRST
filter_linear0 = false
float_framebuffer0 = true
scale_type0 = source
scale0 = 2.0

shader1 = tint.cg
filter_linear1 = true
wrap_mode1 = clamp_to_edge
scale_type_x1 = viewport
scale_x1 = 0.5
scale_type_y1 = absolute
scale_y1 = 40

shader2 = mix.cg
filter_linear2 = false

textures = lut
lut = lut.png
lut_linear = true

parameters = "GAIN;TINT"
GAIN = 0.9
TINT = 0.25
"""


def _lut_pixels() -> np.ndarray:
    y, x = np.mgrid[0:8, 0:8]
    px = np.stack([x * 32, y * 32, (x + y) * 16, np.full_like(x, 255)], -1)
    return px.astype(np.uint8)


@pytest.fixture
def preset(tmp_path: Path) -> Path:
    from PIL import Image

    (tmp_path / "mix.cg").write_text(MIX)
    (tmp_path / "tint.cg").write_text(TINT)
    Image.fromarray(_lut_pixels()).save(tmp_path / "lut.png")
    path = tmp_path / "chain.cgp"
    path.write_text(PRESET)
    return path


def _convert(path: Path | str, to: str) -> tuple[Conversion, DiagnosticBag]:
    bag = DiagnosticBag()
    return convert(path, to, bag, SourceRegistry()), bag


# ----------------------------------------------------------------------------- validation


def _glslang(text: str, stage: str, vulkan: bool) -> str:
    """glslangValidator's complaints ('' when it accepts the text)."""
    if GLSLANG is None:
        pytest.skip("glslangValidator not installed (Debian package glslang-tools)")
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / ("shader.vert" if stage == "vertex" else "shader.frag")
        path.write_text(text)
        args = [GLSLANG, *(["-V", "-o", f"{d}/shader.spv"] if vulkan else []), str(path)]
        r = subprocess.run(args, capture_output=True, text=True, timeout=60)
    return "" if r.returncode == 0 else r.stdout + r.stderr


def validation_errors(conversion: Conversion, to: str) -> list[str]:
    """Every stage of every pass as RetroArch's drivers compile it, through glslangValidator:
    desktop GLSL and GLES (``#version 300 es``) for glsl-retroarch, SPIR-V for slang."""
    errors = []
    for name in conversion.passes:
        text = conversion.texts[name]
        if to == "slang":
            for stage, source in slang_stages(text).items():
                if problem := _glslang(source, stage, vulkan=True):
                    errors.append(f"{name} {stage}:\n{problem[:1500]}")
            continue
        for stage in ("vertex", "fragment"):
            for es in (False, True):
                if problem := _glslang(glsl_stage(text, stage, es=es), stage, vulkan=False):
                    errors.append(f"{name} {stage}{' (GLES)' if es else ''}:\n{problem[:1500]}")
    return errors


@pytest.mark.parametrize("to", TARGETS)
def test_the_preset_converts_and_validates(preset: Path, to: str) -> None:
    conversion, bag = _convert(preset, to)
    assert [d.code for d in bag.items] == []
    suffix = ".glsl" if to == "glsl-retroarch" else ".slang"
    # tint.cg runs twice: the second pass's file gets its own name
    assert conversion.passes == [f"shaders/tint{suffix}", f"shaders/tint-2{suffix}",
                                 f"shaders/mix{suffix}"]
    assert conversion.copies == {"textures/lut.png": str(preset.parent / "lut.png")}
    assert not validation_errors(conversion, to)


def test_the_validation_can_fail(preset: Path) -> None:
    """What the checks above would reject: a GLSL 3.30 function under 1.30, a UBO member
    glslang does not know, a slang file whose blocks the fragment stage lacks."""
    conversion, _ = _convert(preset, "glsl-retroarch")
    name = conversion.passes[2]
    broken = conversion.texts[name].replace("float t = ", "float t = intBitsToFloat(1) + ")
    broken = broken.replace("return sum", "float t2 = intBitsToFloat(1);\n    return sum")
    assert validation_errors(Conversion({name: broken}, passes=[name]), "glsl-retroarch")
    slang, _ = _convert(preset, "slang")
    name = slang.passes[2]
    cut = slang.texts[name].replace("layout(push_constant)", "layout(std140)")
    assert validation_errors(Conversion({name: cut}, passes=[name]), "slang")


#: a slice of libretro/common-shaders for the default run: parameters, CRT math, xBR-style
#: neighbourhoods, a multipass preset with PASSPREV
CORPUS_SLICE = [
    "stock.cg",
    "crt/shaders/crt-geom.cg",
    "crt/shaders/crt-hyllian-multipass/crt-hyllian-pass1.cg",
    "xbrz/shaders/xbrz-freescale-multipass/xbrz-freescale-pass1.cg",
    "bicubic/shaders/bicubic-normal.cg",
    "crt/crt-hyllian-multipass.cgp",
]


def _corpus(path: str) -> Path:
    full = COMMON_SHADERS / path
    if not full.is_file():
        pytest.skip(f"libretro/common-shaders not exported at {COMMON_SHADERS}")
    return full


@pytest.mark.parametrize("to", TARGETS)
@pytest.mark.parametrize("path", CORPUS_SLICE)
def test_common_shaders_slice_validates(path: str, to: str) -> None:
    conversion, _ = _convert(_corpus(path), to)
    assert conversion.passes
    assert not validation_errors(conversion, to)


@pytest.mark.slow
def test_every_common_shader_cgpy_compiles_converts_and_validates(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The whole corpus, each .cg as a bare shader, to both targets (each program compiled
    once for the two): a shader cgpy rejects (or whose GLSL the backend cannot write) is a
    located E3650 answer; every one converted must validate.  About 20 minutes on two cores."""
    import functools

    from cgpy.formats.retroarch import convert as convert_module

    if not COMMON_SHADERS.is_dir():
        pytest.skip(f"libretro/common-shaders not exported at {COMMON_SHADERS}")
    compiled = functools.lru_cache(maxsize=4)(
        lambda spec, entry, items, *rest: convert_module.cgpy_compile(spec, entry, dict(items),
                                                                      *rest)
    )
    monkeypatch.setattr(
        convert_module, "_compile",
        lambda spec, entry, d, *rest: compiled(spec, entry, tuple(d.items()), *rest),
    )  # fmt: skip
    converted, failures = dict.fromkeys(TARGETS, 0), []
    for path in sorted(COMMON_SHADERS.rglob("*.cg")):
        for to in TARGETS:
            try:
                conversion, _ = _convert(path, to)
            except CgError as e:
                assert e.diagnostics[0].code == "E3650", e.render()
                continue
            converted[to] += 1
            failures += [f"{path}: {e}" for e in validation_errors(conversion, to)]
    assert min(converted.values()) > 400, converted
    assert not failures, "\n".join(failures[:10])


# ----------------------------------------------------------------------------- names


def _pass_text(preset: Path, to: str, index: int) -> str:
    conversion, _ = _convert(preset, to)
    return conversion.texts[conversion.passes[index]]


def test_glsl_names_are_the_glsl_drivers(preset: Path) -> None:
    text = _pass_text(preset, "glsl-retroarch", 2)
    assert text.startswith("#version 130\n")
    assert '#pragma parameter GAIN "Gain" 0.75 0.0 2.0 0.05' in text
    vertex, fragment = text.split("#elif defined(FRAGMENT)")
    assert "#if defined(VERTEX)" in vertex and fragment.rstrip().endswith("#endif")
    for decl in ("uniform mat4 MVPMatrix;", "in vec4 VertexCoord;", "in vec4 TexCoord;",
                 "in vec4 Color;", "in vec4 OrigTexCoord;", "uniform int FrameDirection;"):
        assert decl in vertex, decl
    for decl in ("uniform sampler2D Texture;", "uniform sampler2D OrigTexture;",
                 "uniform sampler2D Pass1Texture;", "uniform vec2 Pass1InputSize;",
                 "uniform sampler2D PassPrev2Texture;", "uniform sampler2D FIRSTTexture;",
                 "uniform vec2 FIRSTTextureSize;", "uniform sampler2D PrevTexture;",
                 "uniform sampler2D lut;", "uniform float GAIN;", "uniform int FrameCount;",
                 "uniform vec2 TextureSize;", "uniform vec2 OutputSize;"):
        assert decl in fragment, decl
    # Cg's column-major modelViewProj is the transpose of cgpy's row storage
    assert "transpose(MVPMatrix)" in vertex and "float(FrameCount)" in fragment


def test_slang_names_are_the_slang_specs(preset: Path) -> None:
    text = _pass_text(preset, "slang", 2)
    assert text.startswith("#version 450\n")
    shared, _, rest = text.partition("#pragma stage vertex")
    vertex, _, fragment = rest.partition("#pragma stage fragment")
    assert "layout(std140, set = 0, binding = 0) uniform UBO\n{\n    mat4 MVP;" in shared
    push = shared[shared.index("layout(push_constant) uniform Push"):]
    for member in ("vec4 SourceSize;", "vec4 OriginalSize;", "vec4 PassOutput0Size;",
                   "vec4 FIRSTSize;", "vec4 OutputSize;", "uint FrameCount;",
                   "int FrameDirection;", "float GAIN;"):
        assert member in push, member
    for sampler in ("Source", "Original", "PassOutput0", "FIRST",
                    "OriginalHistory1", "lut"):
        assert f"uniform sampler2D {sampler};" in shared, sampler
    assert "layout(location = 0) in vec4 Position;" in vertex
    assert "layout(location = 1) in vec4 TexCoord;" in vertex
    # every tex_coord is TexCoord in slang; COLOR is RetroArch's white
    assert "OrigTexCoord" not in vertex and "vec4(1.0)" in vertex
    assert "#pragma name" not in text  # the last pass has no alias
    assert "#pragma name FIRST" in _pass_text(preset, "slang", 0)


def test_push_constants_keep_to_128_bytes_and_the_rest_goes_to_the_ubo(tmp_path: Path) -> None:
    from cgpy.backends.glsl.hostblocks import PUSH_LIMIT, layout

    names = [f"P{i}" for i in range(40)]
    pragmas = "".join(f'#pragma parameter {n} "{n}" 0.5 0.0 1.0 0.1\n' for n in names)
    uniforms = "".join(f"uniform float {n};\n" for n in names)
    total = " + ".join(names)
    path = tmp_path / "many.cg"
    path.write_text(pragmas + uniforms + TINT.replace("return tex2D(s, tex)",
                                                      f"return ({total}) * tex2D(s, tex)"))
    conversion, bag = _convert(path, "slang")
    assert not bag.items
    assert not validation_errors(conversion, "slang")
    text = conversion.texts["many.slang"]
    ubo = text[text.index("uniform UBO"):text.index("};")]
    push = text[text.index("uniform Push"):]
    push = push[:push.index("};")]
    assert "mat4 MVP;" in ubo and "float P39;" in ubo and "float P0;" in push
    # the push block's members: 2 vec4 (SourceSize, OutputSize) and 4-byte scalars
    size = 16 * push.count("vec4 ") + 4 * (push.count("float ") + push.count("int "))
    assert size <= PUSH_LIMIT
    ubo_values, push_values, _ = layout([])
    assert ubo_values == push_values == []


def test_frames_by_pass() -> None:
    """PASSn, PASSPREVn and aliases mean what the drivers bind in that pass."""
    third = RetroArchNames("slang", pass_index=2, aliases=("A", "", "C"))
    assert third.frame("PASS1") == ("Pass1", "PassOutput0")
    assert third.frame("PASS2") == ("Pass2", "PassOutput1")
    assert third.frame("PASS3") == ("", "")  # this pass's own output: nothing
    assert third.frame("PASSPREV1") == ("PassPrev1", "PassOutput1")
    assert third.frame("PASSPREV2") == ("PassPrev2", "PassOutput0")
    assert third.frame("PASSPREV3") == ("PassPrev3", "Original")
    assert third.frame("A") == ("A", "A") and third.frame("C") is None
    assert third.frame("PREV") == ("Prev", "OriginalHistory1")
    assert third.frame("PREV6") == ("Prev6", "OriginalHistory7")
    first = RetroArchNames("glsl", pass_index=0)
    # shader_gl_cg.c binds PASSPREV<i> as ORIG only from the second pass on
    assert first.frame("PASSPREV1") == ("", "") and first.frame("PASS1") == ("", "")


def test_unset_uniforms_and_inputs_warn(tmp_path: Path) -> None:
    path = tmp_path / "a.cg"
    path.write_text(
        "uniform float gain = 0.5;\n"
        "void main_vertex(float4 p : POSITION, float3 n : NORMAL, out float4 o : POSITION,\n"
        "                 out float4 c : COLOR) { o = p; c = n.xyzz; }\n"
        "float4 main_fragment(float4 c : COLOR) : COLOR { return c * gain; }\n"
    )
    for to in TARGETS:
        conversion, bag = _convert(path, to)
        assert sorted(d.code for d in bag.items) == ["W3650", "W3651"]
        text = conversion.texts["a" + (".glsl" if to == "glsl-retroarch" else ".slang")]
        # the uniform's Cg default, the unfed attribute's (0, 0, 0, 1)
        assert "gain" not in text.split("main_fragment")[0].split("struct")[0]
        assert "0.5" in text and "vec4(0.0, 0.0, 0.0, 1.0)" in text


def test_pragma_parameter_lines_read_back_as_written(tmp_path: Path) -> None:
    from cgpy.frontend.pragmas import parse_parameter

    path = tmp_path / "a.cg"
    path.write_text('#pragma parameter A "first one" 0.05 -1.5 1000 0.001\n'
                    '#pragma parameter B "no step" 1 0 2\n' + TINT.replace("TINT", "A"))
    for to in TARGETS:
        conversion, _ = _convert(path, to)
        text = conversion.texts[conversion.passes[0]]
        lines = [ln for ln in text.splitlines() if ln.startswith("#pragma parameter")]
        read = [parse_parameter(ln.removeprefix("#pragma ")) for ln in lines]
        assert [(r.name, r.label, r.default, r.minimum, r.maximum, r.step) for r in read if r] \
            == [("A", "first one", 0.05, -1.5, 1000.0, 0.001),
                ("B", "no step", 1.0, 0.0, 2.0, 0.2)]  # fmt: skip


# ----------------------------------------------------------------------------- the preset


def test_the_written_preset_reads_back_as_the_same_chain(preset: Path, tmp_path: Path) -> None:
    original = load_preset(preset)
    for to, ext in (("glsl-retroarch", ".glslp"), ("slang", ".slangp")):
        conversion, _ = _convert(preset, to)
        out = tmp_path / f"out-{to}"
        write_output(conversion, out)
        back = load_preset(out / f"chain{ext}")
        assert [Path(p.shader).relative_to(out).as_posix() for p in back.passes] == \
            conversion.passes
        strip = ("shader", "lines", "source")
        for a, b in zip(original.passes, back.passes, strict=True):
            fields_a = {k: v for k, v in vars(a).items() if k not in strip}
            fields_b = {k: v for k, v in vars(b).items() if k not in strip}
            assert fields_a == fields_b
        assert [(lut.name, lut.linear, lut.wrap_mode, lut.mipmap) for lut in back.luts] == [
            (lut.name, lut.linear, lut.wrap_mode, lut.mipmap) for lut in original.luts]
        copied = (out / "textures" / "lut.png").read_bytes()
        assert copied == (preset.parent / "lut.png").read_bytes()
        assert back.parameter_values() == original.parameter_values()


# ----------------------------------------------------------------------------- drawing


def _frame(w: int, h: int) -> np.ndarray:
    rng = np.random.default_rng(12)
    img = rng.integers(0, 256, (h, w, 4), dtype=np.uint8)
    img[..., 3] = 255
    return img


def _chain(path: Path) -> ChainSpec:
    return ChainSpec.single(str(path)) if path.suffix == ".cg" else load_preset(path)


def _binders(gl_context, chain: ChainSpec, texts: list[str], to: str, tmp: Path) -> list:  # noqa: ANN001
    """One binder per draw of the chain: the converted passes, and the stock pass after a
    scaled last pass (the chain runner's stock Cg, converted too)."""
    from cgpy.runtime.chain.programs import STOCK

    texts = list(texts)
    if chain.passes[-1].has_scale:
        stock = tmp / "stock.cg"
        stock.write_text(STOCK)
        conversion, _ = _convert(stock, to)
        texts.append(conversion.texts[conversion.passes[0]])
    aliases = tuple(p.alias for p in chain.passes)
    if to == "slang":
        return [SlangBinder(gl_context, t) for t in texts]
    return [GlslBinder(gl_context, t, aliases) for t in texts]


def draw_both(gl_context, path: Path, to: str, image: np.ndarray, tmp: Path,  # noqa: ANN001
              viewport: tuple[int, int] = (96, 64), frame_count: int = 7):  # fmt: skip
    """``cgpy run``'s chain runner on the Cg, and the converted files on the host that binds
    RetroArch's names, over the same frame: (runner image, converted image)."""
    from cgpy.runtime.assets.images import load_texture
    from cgpy.runtime.chain.runner import ChainRunner

    chain = _chain(path)
    h, w = image.shape[:2]
    # slang textures are exactly their size: give the Cg side the same
    texture = (w, h) if to == "slang" else None
    runner = ChainRunner(chain, (w, h), viewport, backend="gpu", texture_size=texture)
    try:
        reference = runner.render_frame(image, frame_count)
        parameters = dict(runner.parameters)
    finally:
        runner.release()
    conversion, _ = _convert(path, to)
    host = ConvertedChain(
        gl_context, chain, _binders(gl_context, chain, [conversion.texts[n] for n in
                                                         conversion.passes], to, tmp),
        (w, h), viewport, texture, parameters,
        {lut.name: load_texture(lut.path) for lut in chain.luts},
    )  # fmt: skip
    return reference, host.render_frame(image, frame_count)


def _simple_preset(tmp_path: Path) -> Path:
    """The test preset with power-of-two scales (slang's textures are their images' size)."""
    from PIL import Image

    (tmp_path / "mix.cg").write_text(MIX_FOR_RUNNER)
    (tmp_path / "tint.cg").write_text(TINT)
    Image.fromarray(_lut_pixels()).save(tmp_path / "lut.png")
    text = PRESET.replace("scale_type_x1 = viewport\nscale_x1 = 0.5\nscale_type_y1 = absolute"
                          "\nscale_y1 = 40", "scale_type1 = source\nscale1 = 0.5")
    path = tmp_path / "chain.cgp"
    path.write_text(text)
    return path


@pytest.mark.parametrize("to", TARGETS)
def test_the_converted_preset_draws_as_cgpy_runs_it(gl_context, tmp_path: Path, to: str) -> None:
    path = _simple_preset(tmp_path) if to == "slang" else _preset_file(tmp_path)
    image = _frame(32, 16) if to == "slang" else _frame(30, 20)
    a, b = draw_both(gl_context, path, to, image, tmp_path, viewport=(64, 32))
    assert a.std() > 10  # a picture, not a cleared target
    assert np.abs(a.astype(int) - b.astype(int)).max() == 0


#: cgpy's chain runner feeds the quad's attributes by semantic only, not the frames'
#: ``*.tex_coord`` inputs shader_gl_cg.c looks up by name: compared with it, ORIG is read
#: through coordinates made from its sizes (``test_orig_tex_coord_is_fed`` checks the input)
MIX_FOR_RUNNER = "#define ORIG_TC 0.0\n" + MIX


def _preset_file(tmp_path: Path, mix: str = MIX_FOR_RUNNER) -> Path:
    from PIL import Image

    (tmp_path / "mix.cg").write_text(mix)
    (tmp_path / "tint.cg").write_text(TINT)
    Image.fromarray(_lut_pixels()).save(tmp_path / "lut.png")
    (tmp_path / "chain.cgp").write_text(PRESET)
    return tmp_path / "chain.cgp"


@pytest.mark.parametrize("path", ["stock.cg", "crt/shaders/crt-geom.cg",
                                  "crt/crt-hyllian-multipass.cgp",
                                  "xbrz/xbrz-freescale-multipass.cgp"])
@pytest.mark.parametrize("to", TARGETS)
def test_common_shaders_draw_as_cgpy_runs_them(gl_context, tmp_path: Path, path: str,
                                               to: str) -> None:  # fmt: skip
    image = _frame(32, 16) if to == "slang" else _frame(30, 20)
    a, b = draw_both(gl_context, _corpus(path), to, image, tmp_path, viewport=(64, 32))
    assert a.std() > 10
    assert np.abs(a.astype(int) - b.astype(int)).max() == 0


def _host_image(gl_context, tmp_path: Path, texts: list[str]) -> np.ndarray:  # noqa: ANN001
    from cgpy.runtime.assets.images import load_texture

    chain = load_preset(tmp_path / "chain.cgp")
    host = ConvertedChain(
        gl_context, chain, _binders(gl_context, chain, texts, "glsl-retroarch", tmp_path),
        (30, 20), (64, 32), None, {"GAIN": 0.9, "TINT": 0.25},
        {"lut": load_texture(tmp_path / "lut.png")},
    )  # fmt: skip
    return host.render_frame(_frame(30, 20), 7)


def test_orig_tex_coord_is_fed(gl_context, tmp_path: Path) -> None:
    """ORIG.tex_coord becomes the OrigTexCoord attribute the GLSL driver feeds with the
    frame's coordinates: reading ORIG through it draws what reading it through coordinates made
    from ORIG's sizes draws (up to texels on a boundary of nearest sampling), and an attribute
    nobody feeds draws something else."""

    def texts(mix: str) -> list[str]:
        conversion, _ = _convert(_preset_file(tmp_path, mix), "glsl-retroarch")
        return [conversion.texts[n] for n in conversion.passes]

    through_input = texts(MIX)
    computed = _host_image(gl_context, tmp_path, texts(MIX_FOR_RUNNER))
    fed = _host_image(gl_context, tmp_path, through_input)
    unfed = _host_image(gl_context, tmp_path, [t.replace("OrigTexCoord", "NoTexCoord")
                                               for t in through_input])  # fmt: skip
    assert "in vec4 OrigTexCoord;" in through_input[2]
    differ = (fed != computed).any(-1).mean()
    assert differ < 0.03, differ
    assert (unfed != computed).any(-1).mean() > 0.3


def test_the_comparison_can_fail(gl_context, tmp_path: Path) -> None:
    """A conversion that read OrigTexture where Texture is meant draws differently: the
    equality above can fail."""
    path = _preset_file(tmp_path)
    chain = load_preset(path)
    conversion, _ = _convert(path, "glsl-retroarch")
    texts = [conversion.texts[n] for n in conversion.passes]
    swap = "uniform sampler2D Texture;\n#define Texture OrigTexture"
    wrong = texts[:2] + [texts[2].replace("uniform sampler2D Texture;", swap)]
    from cgpy.runtime.assets.images import load_texture

    images = []
    for variant in (texts, wrong):
        host = ConvertedChain(
            gl_context, chain, _binders(gl_context, chain, variant, "glsl-retroarch", tmp_path),
            (30, 20), (64, 32), None, {"GAIN": 0.9, "TINT": 0.25},
            {"lut": load_texture(tmp_path / "lut.png")},
        )  # fmt: skip
        images.append(host.render_frame(_frame(30, 20), 7))
    assert np.abs(images[0].astype(int) - images[1].astype(int)).max() > 0


# ----------------------------------------------------------------------------- bad input


def test_a_pass_that_does_not_compile_is_located_at_the_preset_line(preset: Path) -> None:
    (preset.parent / "mix.cg").write_text(MIX.replace("float t = ", "float t = nope + "))
    with pytest.raises(CgError) as e:
        _convert(preset, "slang")
    first, second = e.value.diagnostics[:2]
    assert first.code == "E3650" and first.span.file == str(preset)
    assert first.span.line == PRESET.splitlines().index("shader2 = mix.cg") + 1
    assert second.span.file.endswith("mix.cg")
    assert "chain.cgp:" in e.value.render() and "^" in e.value.render()


def test_bad_inputs(tmp_path: Path) -> None:
    with pytest.raises(CgError) as e:
        _convert(tmp_path / "nothing.cg", "slang")
    assert e.value.diagnostics[0].code == "E3651"
    with pytest.raises(CgError) as e:
        _convert(tmp_path / "x.glsl", "slang")
    assert e.value.diagnostics[0].code == "E3651"
    (tmp_path / "a.cg").write_text(TINT)
    with pytest.raises(CgError) as e:
        _convert(tmp_path / "a.cg", "hlsl")
    assert e.value.diagnostics[0].code == "E3652"
    # a preset problem is the preset reader's located error
    (tmp_path / "p.cgp").write_text("shaders = 2\nshader0 = a.cg\n")
    with pytest.raises(CgError) as e:
        _convert(tmp_path / "p.cgp", "glsl-retroarch")
    assert e.value.diagnostics[0].code == "E3602"


def test_cli_writes_the_folder(preset: Path, tmp_path: Path, capsys) -> None:  # noqa: ANN001
    out = tmp_path / "converted"
    assert cli_main(["convert", str(preset), "--to", "slang", "-o", str(out)]) == 0
    assert sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file()) == [
        "chain.slangp", "shaders/mix.slang", "shaders/tint-2.slang", "shaders/tint.slang",
        "textures/lut.png"]  # fmt: skip
    assert str(out / "chain.slangp") in capsys.readouterr().out


def test_cli_writes_nothing_on_failure(preset: Path, tmp_path: Path, capsys) -> None:  # noqa: ANN001
    (preset.parent / "tint.cg").write_text(TINT.replace("return", "retrun"))
    out = tmp_path / "converted"
    assert cli_main(["convert", str(preset), "--to", "glsl-retroarch", "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert "E3650" in err and "Traceback" not in err and "chain.cgp:3:1" in err
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".converted")]
    # into a folder that exists, nothing either
    out.mkdir()
    assert cli_main(["convert", str(preset), "--to", "slang", "-o", str(out)]) == 1
    assert list(out.iterdir()) == []
    # -o naming a file
    (preset.parent / "tint.cg").write_text(TINT)
    (tmp_path / "file").write_text("x")
    assert cli_main(["convert", str(preset), "--to", "slang", "-o", str(tmp_path / "file")]) == 1
    assert "E3653" in capsys.readouterr().err
