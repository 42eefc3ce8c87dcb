"""``cgpy convert``: Cg presets and shaders as RetroArch GLSL and slang.

What is checked:

- the names RetroArch's drivers bind (``backends/glsl/libretro``), per pass, in both dialects;
- every converted file passes glslangValidator as RetroArch's drivers split it (desktop GLSL,
  GLSL ES as the GLES driver rewrites the version, SPIR-V with ``-V`` for slang), over a slice
  of libretro/common-shaders here and all of it in the slow sweep;
- a moderngl host that binds the converted files' names as RetroArch's GLSL driver (and, with
  the blocks made plain uniforms, the slang semantics) draws them exactly as the same host
  draws the Cg through cgpy's own target with the Cg driver's names: one pass, and a preset
  of three passes with an alias, a float framebuffer, a LUT, ORIG, PASS1 and PASSPREV2;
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
from helpers.retroarch_host import (
    CgBinder,
    PassSetup,
    RetroArchGlslBinder,
    SlangBinder,
    draw_chain,
)
from project_paths import COMMON_SHADERS

import cgpy
from cgpy.backends.glsl.libretro import RetroArchNames
from cgpy.cli.main import main as cli_main
from cgpy.core.diagnostics import CgError, DiagnosticBag
from cgpy.core.source import SourceRegistry
from cgpy.formats.retroarch.convert import Conversion, convert, write_output
from cgpy.formats.retroarch.pragmas import parse_parameters, read_parameters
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
    float4 b = tex2D(ORIG.texture, v.orig_tex);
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
@pytest.mark.parametrize("to", TARGETS)
def test_every_common_shader_cgpy_compiles_converts_and_validates(to: str) -> None:
    """The whole corpus, each .cg as a bare shader: a shader cgpy rejects (or whose GLSL the
    backend cannot write) is a located E3650 answer; every one converted must validate."""
    if not COMMON_SHADERS.is_dir():
        pytest.skip(f"libretro/common-shaders not exported at {COMMON_SHADERS}")
    converted, failures = 0, []
    for path in sorted(COMMON_SHADERS.rglob("*.cg")):
        try:
            conversion, _ = _convert(path, to)
        except CgError as e:
            assert e.diagnostics[0].code == "E3650", e.render()
            continue
        converted += 1
        failures += [f"{path}: {e}" for e in validation_errors(conversion, to)]
    assert converted > 400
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


def test_pragma_parameters_read_as_retroarch_reads_them() -> None:
    params = parse_parameters(
        '#pragma parameter A "first" 1.0 0.0 2.0 0.5\n'
        '  #pragma parameter B "no step" -1 -2 2\n'
        "#pragma parameter C missing quotes 1 2 3\n"
        '#pragma parameter A "again" 9 9 9 9\n'
    )
    assert [(p.name, p.initial, p.minimum, p.maximum, p.step) for p in params] == [
        ("A", 1.0, 0.0, 2.0, 0.5), ("B", -1.0, -2.0, 2.0, None)]  # fmt: skip
    assert params[1].text == '#pragma parameter B "no step" -1 -2 2'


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


def _cg_pass(path: Path, defines: dict[str, str]) -> tuple[object, object]:
    return (cgpy.compile(path, entry="main_vertex", defines=defines),
            cgpy.compile(path, entry="main_fragment", defines=defines))


def _parameters(paths: list[Path], overrides: dict[str, float]) -> dict[str, float]:
    values = {p.name: p.initial for path in paths for p in read_parameters(path)}
    return {**values, **{k: v for k, v in overrides.items() if k in values}}


def _setups(chain) -> list[PassSetup]:  # noqa: ANN001 - a ChainSpec
    setups = []
    for p in chain.passes:
        kind = p.scale_type_x if p.has_scale else None
        # the host scales both axes alike; the test preset's odd pass is checked for keys only
        setups.append(PassSetup(kind, p.scale_x, p.filter_linear, p.float_framebuffer))
    return setups


def _frame(w: int, h: int) -> np.ndarray:
    rng = np.random.default_rng(12)
    img = rng.integers(0, 256, (h, w, 4), dtype=np.uint8)
    img[..., 3] = 255
    return img


def _draw_both(gl_context, preset_path: Path, to: str, image: np.ndarray):  # noqa: ANN001
    if preset_path.suffix == ".cg":
        chain = ChainSpec.single(str(preset_path))
    else:
        chain = load_preset(preset_path)
    aliases = tuple(p.alias for p in chain.passes)
    defines = {"PARAMETER_UNIFORM": "1", **{f"{a}_ALIAS": "1" for a in aliases if a}}
    conversion, _ = _convert(preset_path, to)
    shaders = [Path(p.shader) for p in chain.passes]
    params = _parameters(shaders, chain.parameter_values())
    setups = _setups(chain)
    luts = {lut.name: _lut_pixels() for lut in chain.luts}
    cg = [CgBinder(gl_context, *_cg_pass(s, defines)) for s in shaders]
    if to == "slang":
        converted = [SlangBinder(gl_context, conversion.texts[n]) for n in conversion.passes]
    else:
        converted = [RetroArchGlslBinder(gl_context, conversion.texts[n], aliases)
                     for n in conversion.passes]
    kw = dict(parameters=params, aliases=aliases, luts=luts)
    a = draw_chain(gl_context, cg, setups, image, (96, 64), **kw)
    b = draw_chain(gl_context, converted, setups, image, (96, 64), **kw)
    return a, b


def _simple_preset(tmp_path: Path) -> Path:
    """The test preset with its odd pass (two scale types) made a plain source scale."""
    from PIL import Image

    (tmp_path / "mix.cg").write_text(MIX)
    (tmp_path / "tint.cg").write_text(TINT)
    Image.fromarray(_lut_pixels()).save(tmp_path / "lut.png")
    text = PRESET.replace("scale_type_x1 = viewport\nscale_x1 = 0.5\nscale_type_y1 = absolute"
                          "\nscale_y1 = 40", "scale_type1 = source\nscale1 = 0.5")
    path = tmp_path / "chain.cgp"
    path.write_text(text)
    return path


@pytest.mark.parametrize("to", TARGETS)
def test_the_converted_preset_draws_as_its_cg(gl_context, tmp_path: Path, to: str) -> None:
    path = _simple_preset(tmp_path)
    # slang textures are exactly their size: a power-of-two frame keeps the Cg side's alike
    image = _frame(32, 16) if to == "slang" else _frame(30, 20)
    a, b = _draw_both(gl_context, path, to, image)
    assert a.std() > 10  # a picture, not a cleared target
    assert np.abs(a.astype(int) - b.astype(int)).max() == 0


@pytest.mark.parametrize("path", ["stock.cg", "crt/shaders/crt-geom.cg",
                                  "crt/crt-hyllian-multipass.cgp"])
@pytest.mark.parametrize("to", TARGETS)
def test_common_shaders_draw_as_their_cg(gl_context, path: str, to: str) -> None:
    image = _frame(32, 16) if to == "slang" else _frame(30, 20)
    a, b = _draw_both(gl_context, _corpus(path), to, image)
    assert a.std() > 10
    assert np.abs(a.astype(int) - b.astype(int)).max() == 0


def test_the_comparison_can_fail(gl_context, tmp_path: Path) -> None:
    """A conversion that read OrigTexture where Texture is meant draws differently: the
    equality above can fail."""
    path = _simple_preset(tmp_path)
    chain = load_preset(path)
    aliases = tuple(p.alias for p in chain.passes)
    conversion, _ = _convert(path, "glsl-retroarch")
    image = _frame(30, 20)
    params = _parameters([Path(p.shader) for p in chain.passes], chain.parameter_values())
    luts = {"lut": _lut_pixels()}
    texts = [conversion.texts[n] for n in conversion.passes]
    good = [RetroArchGlslBinder(gl_context, t, aliases) for t in texts]
    swap = "uniform sampler2D Texture;\n#define Texture OrigTexture"
    wrong = texts[:2] + [texts[2].replace("uniform sampler2D Texture;", swap)]
    bad = [RetroArchGlslBinder(gl_context, t, aliases) for t in wrong]
    setups = _setups(chain)
    kw = dict(parameters=params, aliases=aliases, luts=luts)
    a = draw_chain(gl_context, good, setups, image, (96, 64), **kw)
    b = draw_chain(gl_context, bad, setups, image, (96, 64), **kw)
    assert np.abs(a.astype(int) - b.astype(int)).max() > 0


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
