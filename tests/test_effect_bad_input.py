"""Issue 13's bad input, item 6: an effect with no valid technique, a missing texture file, a
state with a wrong value type, an unknown technique name.  Each gets a message located in the
effect file (file:line:col and a caret, where the fault has a place in it), a non-zero exit,
no traceback, and nothing written: not the image of ``cgpy run``, not the folder of ``cgpy
conform``.  (The wrong value types are the Cg runtime's: its C1056 for a string or a matrix
parameter, ``tests/cgfx/cases/state_*_parameter.cgfx``.)
"""

from __future__ import annotations

from pathlib import Path

import pytest

from cgpy.cli.main import main

HEAD = """float4x4 WVP : WorldViewProjection;
texture Tex < string ResourceName = "$RESOURCE"; >;
sampler2D Samp = sampler_state { Texture = <Tex>; };
void vmain(float4 p : POSITION, float2 t : TEXCOORD0, uniform float4x4 m,
           out float4 h : POSITION, out float2 uv : TEXCOORD0) { h = mul(m, p); uv = t; }
float4 fmain(float2 uv : TEXCOORD0, uniform sampler2D s) : COLOR { return tex2D(s, uv); }
"""
PASS = "VertexProgram = compile glslv vmain(WVP); FragmentProgram = compile glslf fmain(Samp);"

#: name: (the effect's techniques, the resource, extra command-line words, the code, where:
#: (line, column) in the effect or None, a word the message must hold)
CASES = {
    "no valid technique": (
        "technique old {\n pass { VertexProgram = compile vp40 vmain(WVP);\n"
        " FragmentProgram = compile fp40 fmain(Samp); } }\n",
        "tex.png", [], "E3725", (7, 1), "vp40",
    ),
    "missing texture file": (
        f"technique T {{ pass {{ {PASS} }} }}\n", "gone.png", [], "E3723", (2, 15), "gone.png",
    ),
    "a string for a bool state": (
        f'technique T {{ pass {{ {PASS}\n  DepthTestEnable = "yes"; }} }}\n',
        "tex.png", [], "E1201", (8, 21), "string",
    ),
    "a matrix parameter for an int state": (
        f"technique T {{ pass {{ {PASS}\n  DepthFunc = WVP; }} }}\n",
        "tex.png", [], "E1201", (8, 15), "float4x4",
    ),
    "a value the runners cannot use": (
        f"technique T {{ pass {{ {PASS}\n  PolygonMode = int2(Front, Line); }} }}\n",
        "tex.png", [], "E3727", (8, 3), "PolygonMode",
    ),
    "unknown technique name": (
        f"technique T {{ pass {{ {PASS} }} }}\n", "tex.png", ["--technique", "nosuch"],
        "E3724", None, "nosuch",
    ),
}  # fmt: skip


def _effect(tmp_path: Path, name: str) -> tuple[Path, list[str], str, tuple | None, str]:
    body, resource, extra, code, where, word = CASES[name]
    from PIL import Image

    Image.new("RGB", (4, 4), (0, 255, 0)).save(tmp_path / "tex.png")
    path = tmp_path / "e.cgfx"
    path.write_text(HEAD.replace("$RESOURCE", resource) + body)
    return path, extra, code, where, word


def _check(text: str, code: str, where: tuple | None, word: str) -> None:
    assert f"error {code}" in text, text
    assert word in text and "Traceback" not in text, text
    if where is not None:
        assert f"e.cgfx:{where[0]}:{where[1]}: error {code}" in text, text
        assert "^" in text


@pytest.mark.parametrize("name", list(CASES))
def test_cgpy_run_fails_located_and_writes_nothing(tmp_path, capsys, name):
    path, extra, code, where, word = _effect(tmp_path, name)
    out = tmp_path / "out.png"
    status = main(["run", str(path), *extra, "--backend", "numpy", "-o", str(out)])
    captured = capsys.readouterr()
    assert status != 0
    _check(captured.out + captured.err, code, where, word)
    assert not out.exists()


@pytest.mark.gl
@pytest.mark.parametrize("name", list(CASES))
def test_cgpy_conform_fails_located_and_writes_nothing(tmp_path, capsys, gl_context, name):
    path, extra, code, where, word = _effect(tmp_path, name)
    out = tmp_path / "report"
    status = main(["conform", str(path), *extra, "--size", "16x16", "-o", str(out)])
    captured = capsys.readouterr()
    assert status != 0
    _check(captured.out + captured.err, code, where, word)
    assert not out.exists()


def test_the_good_effect_draws(tmp_path, capsys):
    """The cases' effect without its fault draws (what each case changes is the fault)."""
    path, extra, code, where, word = _effect(tmp_path, "unknown technique name")
    out = tmp_path / "out.png"
    assert main(["run", str(path), "--backend", "numpy", "--size", "16x16", "-o", str(out)]) == 0
    assert out.is_file()
