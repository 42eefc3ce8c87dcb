"""The .cgp reader: RetroArch's config syntax and video_shader_parse.c's rules, each bad input a
located diagnostic, and every preset of libretro/common-shaders read without an error."""

from __future__ import annotations

from pathlib import Path

import pytest

from cgpy.core.diagnostics import CgError, DiagnosticBag
from cgpy.core.source import SourceRegistry
from cgpy.formats.retroarch.config import parse_config
from cgpy.formats.retroarch.preset import c_float, c_int, load_preset
from cgpy.runtime.chain.spec import ChainSpec, PassSpec
from tests.project_paths import COMMON_SHADERS


def _preset(tmp_path: Path, text: str, shaders: tuple[str, ...] = ("a.cg", "b.cg")) -> Path:
    for name in shaders:
        (tmp_path / name).write_text("float4 main() : COLOR { return 1; }\n")
    path = tmp_path / "p.cgp"
    path.write_text(text)
    return path


def _codes(bag: DiagnosticBag) -> list[str]:
    return [d.code for d in bag.items]


def _error(path: Path) -> CgError:
    with pytest.raises(CgError) as e:
        load_preset(path)
    return e.value


def test_two_passes_with_every_pass_key(tmp_path: Path) -> None:
    path = _preset(tmp_path, """# a comment
shaders = "2"
shader0 = a.cg
filter_linear0 = false
scale_type0 = source
scale0 = 2.0
float_framebuffer0 = true
alias0 = FIRST
frame_count_mod0 = 0x10
wrap_mode0 = repeat
mipmap_input0 = 1
shader1 = "b.cg"   # trailing comment
scale_type_x1 = absolute
scale_x1 = 320
scale_type_y1 = viewport
scale_y1 = 0.5
srgb_framebuffer1 = true
""")
    bag = DiagnosticBag()
    spec = load_preset(path, bag)
    assert bag.items == []
    first, second = spec.passes
    assert first == PassSpec(
        shader=str(tmp_path / "a.cg"), scale_type_x="source", scale_type_y="source",
        scale_x=2.0, scale_y=2.0, filter_linear=False, wrap_mode="repeat",
        float_framebuffer=True, mipmap_input=True, frame_count_mod=16, alias="FIRST",
        lines=first.lines, source=str(path),
    )  # fmt: skip
    assert (second.scale_type_x, second.scale_x) == ("absolute", 320.0)
    assert (second.scale_type_y, second.scale_y) == ("viewport", 0.5)
    assert second.srgb_framebuffer and second.filter_linear is None
    assert second.wrap_mode == "clamp_to_border" and second.alias == ""
    # each key's line, for messages later
    assert first.span("scale_type").line == 5 and second.span("shader").line == 12


def test_no_scale_key_means_no_scale(tmp_path: Path) -> None:
    spec = load_preset(_preset(tmp_path, "shaders = 1\nshader0 = a.cg\nscale0 = 3\n"))
    assert not spec.passes[0].has_scale and spec.passes[0].scale_x == 1.0
    # one axis given: the other is source at 1.0
    spec = load_preset(_preset(tmp_path, "shaders = 1\nshader0 = a.cg\nscale_type_x0 = viewport"
                                         "\nscale_x0 = 0.5\n"))
    p = spec.passes[0]
    assert (p.scale_type_x, p.scale_x, p.scale_type_y, p.scale_y) == ("viewport", 0.5,
                                                                       "source", 1.0)


def test_scale_wins_over_scale_x_and_absolute_is_an_integer(tmp_path: Path) -> None:
    spec = load_preset(_preset(tmp_path, "shaders = 1\nshader0 = a.cg\nscale_type0 = absolute\n"
                                         "scale0 = 2.7\nscale_x0 = 100\n"))
    assert (spec.passes[0].scale_x, spec.passes[0].scale_y) == (2.0, 2.0)


def test_luts_and_parameters(tmp_path: Path) -> None:
    (tmp_path / "lut.png").write_bytes(b"")
    path = _preset(tmp_path, """shaders = 1
shader0 = a.cg
textures = "LUT;;OTHER"
LUT = lut.png
LUT_linear = true
LUT_wrap_mode = mirrored_repeat
OTHER = "lut.png"
OTHER_mipmap = true
parameters = "GAIN;BIAS"
GAIN = 0.25
BIAS = -1
STRAY = 3
""")
    spec = load_preset(path)
    lut, other = spec.luts
    assert (lut.name, lut.linear, lut.wrap_mode, lut.mipmap) == ("LUT", True, "mirrored_repeat",
                                                                  False)
    assert (other.linear, other.mipmap, other.span().line) == (None, True, 7)
    assert spec.parameter_values() == {"GAIN": 0.25, "BIAS": -1.0, "STRAY": 3.0}
    assert [p.listed for p in spec.parameters] == [True, True, False]


def test_first_value_wins_and_includes_read_in_place(tmp_path: Path) -> None:
    (tmp_path / "inc.cfg").write_text("scale_type0 = viewport\nGAIN = 2\n")
    path = _preset(tmp_path, 'shaders = 1\n#include "inc.cfg"\nshader0 = a.cg\n'
                             "scale_type0 = source\n")
    bag = DiagnosticBag()
    spec = load_preset(path, bag)
    assert spec.passes[0].scale_type_x == "viewport"
    assert _codes(bag) == ["W3608"] and bag.items[0].span.line == 4
    assert spec.parameter_values() == {"GAIN": 2.0}


def test_reference_takes_the_chain_and_overrides_values(tmp_path: Path) -> None:
    _preset(tmp_path, "shaders = 1\nshader0 = a.cg\nGAIN = 1\n")
    (tmp_path / "sub").mkdir()
    top = tmp_path / "sub" / "top.cgp"
    top.write_text('#reference "../p.cgp"\nGAIN = 0.5\n')
    spec = load_preset(top)
    assert spec.passes[0].shader == str(tmp_path / "a.cg")
    assert spec.parameter_values() == {"GAIN": 0.5}


def test_config_syntax_edges(tmp_path: Path) -> None:
    bag = DiagnosticBag()
    conf = parse_config("x.cgp", 'a = "has # inside"\nb = plain # gone\nc=1\nd =\n  e = "x',
                        bag)
    assert {k: e.value for k, e in conf.entries.items()} == {
        "a": "has # inside", "b": "plain", "d": "", "e": "x"}
    assert _codes(bag) == ["W3600"] and bag.items[0].span.line == 3


def test_c_number_readers() -> None:
    assert c_float("2.5") == (2.5, False) and c_float("2x") == (2.0, True)
    assert c_float("x") is None and c_float(".5e1") == (5.0, False)
    assert c_int("0x1F") == (31, False) and c_int("010") == (8, False)
    assert c_int("2.7") == (2, True) and c_int("-3") == (-3, False) and c_int("a") is None


# -- bad input: located, every error at once --------------------------------------------------


def test_missing_preset_file(tmp_path: Path) -> None:
    e = _error(tmp_path / "none.cgp")
    assert [d.code for d in e.diagnostics] == ["E3600"] and "none.cgp" in e.render()


@pytest.mark.parametrize(
    ("text", "code", "line", "words"),
    [
        ("shader0 = a.cg\n", "E3601", None, "no 'shaders = N'"),
        ("shaders = zero\nshader0 = a.cg\n", "E3601", 1, "positive integer"),
        ("shaders = 3\nshader0 = a.cg\nshader1 = b.cg\n", "E3602", 1, "no shader2"),
        ("shaders = 1\nshader0 = missing.cg\n", "E3603", 2, "does not exist"),
        ("shaders = 1\nshader0 = a.cg\nscale_type0 = screen\n", "E3604", 3, "not a scale type"),
        ("shaders = 1\nshader0 = a.cg\nscale_type0 = source\nscale0 = big\n", "E3605", 4,
         "not a number"),
        ("shaders = 1\nshader0 = a.cg\nframe_count_mod0 = often\n", "E3605", 3, "integer"),
        ("shaders = 1\nshader0 = a.cg\ntextures = LUT\n", "E3606", 3, "no 'LUT = "),
        ("shaders = 1\nshader0 = a.cg\ntextures = LUT\nLUT = no.png\n", "E3607", 4,
         "does not exist"),
        ("shaders = 1\nshader0 = a.cg\nparameters = G\nG = high\n", "E3605", 4, "not a number"),
        ('#reference "p.cgp"\n', "E3608", 1, "loop"),
        ('#reference "other.cgp"\n', "E3608", 1, "does not exist"),
    ],
)
def test_bad_preset_is_located(tmp_path: Path, text: str, code: str, line: int | None,
                               words: str) -> None:
    e = _error(_preset(tmp_path, text))
    assert [d.code for d in e.diagnostics] == [code], e.render()
    d = e.diagnostics[0]
    assert words in d.message
    if line is None:
        assert "p.cgp" in d.message
    else:
        assert d.span is not None and d.span.line == line and d.span.file.endswith("p.cgp")
        rendered = e.render()
        assert f"p.cgp:{line}:" in rendered and "^" in rendered  # the line, quoted, a caret


def test_every_error_is_reported_at_once(tmp_path: Path) -> None:
    e = _error(_preset(tmp_path, "shaders = 2\nshader0 = gone.cg\nscale_type0 = big\n"))
    assert [d.code for d in e.diagnostics] == ["E3603", "E3604", "E3602"]


@pytest.mark.parametrize(
    ("text", "code", "line"),
    [
        ("shaders = 1\nshader0 = a.cg\nwrap_mode0 = clamp\n", "W3601", 3),
        ("shaders = 1\nshader0 = a.cg\nfilter_linear0 = True\n", "W3602", 3),
        ("shaders = 1\nshader0 = a.cg\nscale_type0 = source\nscale0 = 2x\n", "W3603", 4),
        ("shaders = 1\nshader0 = a.cg\nshader1 = b.cg\nscale1 = 2\n", "W3604", 3),
        ("shaders = 1\nshader0 = a.cg\nparameters = G\n", "W3606", 3),
        ('shaders = 1\nshader0 = a.cg\n#include "nope.cfg"\n', "W3607", 3),
    ],
)
def test_warnings_are_located(tmp_path: Path, text: str, code: str, line: int) -> None:
    bag = DiagnosticBag()
    sources = SourceRegistry()
    load_preset(_preset(tmp_path, text), bag, sources)
    assert _codes(bag)[0] == code and bag.items[0].span.line == line
    assert "^" in bag.items[0].render(sources)


def test_warned_values_keep_retroarchs_fallbacks(tmp_path: Path) -> None:
    spec = load_preset(_preset(tmp_path, "shaders = 1\nshader0 = a.cg\nwrap_mode0 = clamp\n"
                                         "filter_linear0 = True\n"), DiagnosticBag())
    assert spec.passes[0].wrap_mode == "clamp_to_border" and spec.passes[0].filter_linear is None


def test_single_shader_chain() -> None:
    spec = ChainSpec.single("x.cg")
    assert len(spec.passes) == 1 and not spec.passes[0].has_scale and spec.luts == ()


# -- the corpus --------------------------------------------------------------------------------


def _corpus_presets() -> list[Path]:
    if not COMMON_SHADERS.is_dir():
        return []
    return sorted(COMMON_SHADERS.rglob("*.cgp"))


_SLICE = ("crt/crt-geom.cgp", "motionblur/motionblur-simple.cgp", "xbr/xbr-lv2.cgp",
          "crt/crt-royale.cgp", "nearest.cgp")  # fmt: skip


@pytest.mark.skipif(not COMMON_SHADERS.is_dir(), reason=f"no common-shaders at {COMMON_SHADERS}")
@pytest.mark.parametrize("name", _SLICE)
def test_corpus_presets_read(name: str) -> None:
    path = COMMON_SHADERS / name
    if not path.is_file():
        pytest.skip(f"{name} is not in this copy of common-shaders")
    spec = load_preset(path)
    assert spec.passes and all(Path(p.shader).is_file() for p in spec.passes)


@pytest.mark.slow
@pytest.mark.skipif(not COMMON_SHADERS.is_dir(), reason=f"no common-shaders at {COMMON_SHADERS}")
def test_every_corpus_preset_reads() -> None:
    failures = []
    for path in _corpus_presets():
        try:
            load_preset(path)
        except CgError as e:
            failures.append(e.render())
    assert not failures, "\n".join(failures[:20])
