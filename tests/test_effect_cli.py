"""``cgpy inspect EFFECT.cgfx`` and ``cgpy compile EFFECT.cgfx --technique/--pass/--stage``:
what they print, and bad effects: a located message, exit status 1, nothing written."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from cgpy.cli.main import main

EFFECT = """\
float4x4 WVP : WorldViewProjection;
float Gain < string UIName = "Gain"; float UIMin = 0.0; float UIMax = 2.0; > = 0.5;
texture ColorTex < string ResourceName = "color.png"; >;
sampler2D ColorSampler = sampler_state { Texture = <ColorTex>; MinFilter = Linear; };

float4 vs(float4 p : POSITION, out float2 uv : TEXCOORD0, float2 t : TEXCOORD0,
          uniform float4x4 m) : POSITION
{
    uv = t;
    return mul(m, p);
}
float4 fs(float2 uv : TEXCOORD0, uniform sampler2D s, uniform float gain) : COLOR
{
    return tex2D(s, uv) * gain;
}

technique Fancy {
    pass { FragmentProgram = compile fp40 fs(ColorSampler, Gain); }
}
technique Simple {
    pass first {
        VertexProgram = compile arbvp1 vs(WVP);
        FragmentProgram = compile arbfp1 fs(ColorSampler, Gain);
        DepthTestEnable = true;
        BlendFunc = int2(One, One);
    }
}
"""


@pytest.fixture
def effect(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "e.cgfx"
    path.write_text(EFFECT)
    return path


def test_inspect_lists_techniques_passes_programs_states_parameters(effect, capsys):
    assert main(["inspect", "e.cgfx"]) == 0
    out = capsys.readouterr().out
    assert "technique Fancy: invalid" in out and "fp40" in out
    assert "technique Simple: valid" in out
    assert "pass first:" in out
    assert "vs(WVP -> m)" in out
    assert "fs(ColorSampler -> s, Gain -> gain)" in out
    assert "state BlendFunc = int2(One, One)" in out
    assert 'UIName="Gain"' in out


def test_inspect_json(effect, capsys):
    assert main(["inspect", "e.cgfx", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    params = {p["name"]: p for p in info["parameters"]}
    assert params["WVP"]["semantic"] == "WorldViewProjection"
    assert {a["name"]: a["value"] for a in params["Gain"]["annotations"]} == {
        "UIName": "Gain", "UIMin": 0.0, "UIMax": 2.0,
    }  # fmt: skip
    assert params["ColorTex"]["annotations"][0]["value"] == "color.png"
    assert params["ColorSampler"]["sampler_state"]["texture"] == "ColorTex"
    simple = info["techniques"][1]
    assert simple["valid"] and simple["passes"][0]["name"] == "first"
    programs = {p["stage"]: p for p in simple["passes"][0]["programs"]}
    assert programs["vertex"]["args"][0]["binds"] == "m"
    states = {s["name"]: s for s in simple["passes"][0]["states"]}
    assert states["BlendFunc"]["value"] == [1, 1]  # GL_ONE
    assert states["DepthTestEnable"]["value"] is True


def test_compile_a_pass_program(effect, capsys):
    assert main(["compile", "e.cgfx", "--technique", "Simple", "--pass", "first",
                 "--stage", "fragment"]) == 0  # fmt: skip
    glsl = capsys.readouterr().out
    assert glsl.startswith("#version 330") and "uniform float gain;" in glsl


def test_compile_takes_the_first_valid_technique_and_its_first_pass(effect, capsys):
    assert main(["compile", "e.cgfx", "--stage", "vertex"]) == 0
    assert "uniform mat4" in capsys.readouterr().out


def test_compile_an_invalid_technique_warns(effect, capsys):
    assert main(["compile", "e.cgfx", "--technique", "Fancy"]) == 0
    err = capsys.readouterr().err
    assert "e.cgfx:17:1: warning W1200: technique 'Fancy' does not validate" in err
    assert "no profile 'fp40'" in err


def test_compile_any_function_of_an_effect(effect, capsys):
    assert main(["compile", "e.cgfx", "--entry", "vs", "--stage", "vertex"]) == 0
    assert "gl_Position" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--technique", "Nope"], "error E1206: the effect has no technique 'Nope'"),
        (["--technique", "Simple", "--pass", "7"], "error E1206: technique 'Simple' has no pass"),
        (["--technique", "Simple"], "error E1206: choose the pass's program"),
        (["--technique", "Fancy", "--stage", "vertex"], "error E1206: the pass compiles no vertex"),
    ],
)
def test_compile_names_what_the_effect_lacks(effect, capsys, args, message):
    assert main(["compile", "e.cgfx", *args, "-o", "out.glsl"]) == 1
    assert message in capsys.readouterr().err
    assert not Path("out.glsl").exists()


def _at(text: str, needle: str) -> str:
    """``file:line:col`` of ``needle`` in the effect ``text`` (counted here, from the text)."""
    for number, line in enumerate(text.splitlines(), 1):
        if needle in line:
            return f"e.cgfx:{number}:{line.index(needle) + 1}"
    raise AssertionError(needle)


@pytest.mark.parametrize(
    ("change", "where", "message"),
    [
        (("DepthTestEnable = true;", "DepthTestEnabled = true;"), "DepthTestEnabled",
         "error E1200: unknown state 'DepthTestEnabled'"),
        (("DepthTestEnable = true;", 'DepthTestEnable = "yes";'), '"yes"',
         "error E1201: 'DepthTestEnable' takes a bool, not a string"),
        (("MinFilter = Linear;", "MinFilter = Blurry;"), "Blurry",
         "error E1204: 'Blurry' is neither a value of 'MinFilter'"),
        (("compile arbvp1", "compile vp40"), None,
         "error E1205: no technique of e.cgfx validates"),
    ],
)  # fmt: skip
def test_bad_effects_fail_located_and_write_nothing(effect, capsys, change, where, message):
    text = EFFECT.replace(*change)
    effect.write_text(text)
    assert main(["compile", "e.cgfx", "--stage", "fragment", "-o", "out.glsl"]) == 1
    err = capsys.readouterr().err
    assert (f"{_at(text, where)}: {message}" if where else message) in err
    assert "Traceback" not in err
    assert not Path("out.glsl").exists()
