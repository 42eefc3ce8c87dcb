"""Compiler options in CgFX compile statements (``cgpy.sema.compile_options``).

The facts are the Cg runtime's (Cg 3.1, ``cgCreateEffectFromFile`` and ``cgGetProgramOptions``;
the files of ``tests/cgfx/cases/options_*.cgfx`` carry its recorded verdicts, which
``tests/test_effect_toolkit.py`` compares with cgpy's): the string is split into words, adjacent
strings joined with nothing between; a word the compiler does not take rejects the file
(C9999), an unknown profile option is ignored with a warning (C6504); ``-DNAME`` changes
nothing (the file was preprocessed once: ``#ifdef NAME`` in the entry stays false); ``-nocode``
leaves no program.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import cgpy.api
from cgpy.cli.main import main
from cgpy.core.diagnostics import CgError, DiagnosticBag
from cgpy.sema.compile_options import read_options

CASES = Path(__file__).resolve().parent / "cgfx" / "cases"


def _read(text: str, profile: str | None = "arbvp1") -> tuple[object, list[str]]:
    bag = DiagnosticBag()
    options = read_options([text], profile, None, bag)
    return options, [d.code for d in bag.items]


@pytest.mark.parametrize("text", ["-bogus", "-o out.txt", "-E", "-O4", "-D X", "-UX", "-h",
                                  "-unroll", "-unroll sideways", "-maxunrollcount", "-po",
                                  "-entry", "-bl std430", "-type float"])  # fmt: skip
def test_a_word_the_compiler_does_not_take_is_an_error(text: str):
    _, codes = _read(text)
    assert codes and codes[0] == "E3400"


ACCEPTED = [
    "",
    "-O3 -fastmath",
    "-O",
    "-unroll all",
    "-ifcvt count=2",
    "-inline none",
    "-maxunrollcount 4",
    "-bl std140",
    "-strict",
    "-po NumTemps=4,MaxInstructions=64",
    "-profile arbvp1",
    "-nowarn=1234",
    "-MaxInstInBasicBlock 10",
    "--version",
]


@pytest.mark.parametrize("text", ACCEPTED)
def test_words_the_compiler_takes_pass_silently(text: str):
    options, codes = _read(text)
    assert codes == []
    assert options.words == tuple(text.split())


def test_words_are_split_at_white_space_and_profile_options_at_commas():
    options, codes = _read("  -po PosInv=0,NumTemps=8  MaxLocalParams=4 ", "arbvp1")
    assert codes == []
    assert options.profile_options == ("PosInv=0", "NumTemps=8", "MaxLocalParams=4")
    assert options.position_invariant is False


def test_adjacent_strings_join_into_one_word():
    bag = DiagnosticBag()
    options = read_options(["-O3", "-DX"], "arbfp1", None, bag)
    assert options.words == ("-O3-DX",)
    assert [d.code for d in bag.items] == ["E3400"]


def test_unknown_profile_options_are_warned_about_per_profile():
    _, codes = _read("-po NumTemps=4,version=130 userTexCoord", "glslf")
    assert codes == ["W3400"]  # NumTemps is arbfp1's and arbvp1's, not GLSL's
    _, codes = _read("-po version=130", "arbfp1")
    assert codes == ["W3400"]
    # a profile the runtime has no program for: only the words are checked
    _, codes = _read("-po anything", None)
    assert codes == []


def test_posinv_is_arbvp1_s_profile_option_posinv():
    options, codes = _read("-posinv", "arbvp1")
    assert options.position_invariant and codes == ["W3402"]  # the runtime applies it, not cgpy
    options, codes = _read("-posinv", "glslv")
    assert not options.position_invariant and codes == ["W3400"]


def test_defines_and_include_folders_have_no_effect():
    options, codes = _read("-DFOO=1 -I /usr/include -Ilocal", "arbfp1")
    assert codes == ["W3401", "W3401", "W3401"]
    assert options.profile_options == ()  # "/usr/include" is -I's, not a profile option


def test_the_effect_file_is_rejected_at_the_options_string():
    with pytest.raises(CgError) as e:
        cgpy.api.compile_effect(CASES / "options_bad_word.cgfx")
    d = e.value.diagnostics[0]
    assert d.code == "E3400" and "-bogus" in d.message
    assert (d.span.line, d.span.col) == (2, 55)  # the string, after `compile arbfp1 `


def test_nocode_and_noentry_leave_their_techniques_invalid():
    for name, option in (("options_nocode", "-nocode"), ("options_noentry", "-noentry")):
        compiled = cgpy.api.compile_effect(CASES / f"{name}.cgfx")
        (technique,) = compiled.effect.techniques
        assert technique.valid is False and option in technique.problems[0]


def test_the_model_keeps_the_options_as_read():
    compiled = cgpy.api.compile_effect(CASES / "options_accepted.cgfx")
    (p,) = compiled.effect.techniques[0].passes
    statements = {s.value.program.stage.value: s.value.program for s in p.states
                  if s.value.program is not None}  # fmt: skip
    vertex = statements["vertex"]
    assert vertex.options == ["-O3 -fastmath -unroll all -po PosInv=0 -ifcvt count=2 -DX=1 "
                              "-I /nowhere"]  # fmt: skip
    assert vertex.option_words[:3] == ("-O3", "-fastmath", "-unroll")
    assert vertex.profile_options == ("PosInv=0",)
    codes = [d.code for d in compiled.diagnostics]
    assert codes == ["W3401", "W3401"]


def test_inspect_fails_on_a_bad_option_with_a_located_message(capsys, tmp_path):
    out = tmp_path / "o.json"
    code = main(["inspect", str(CASES / "options_joined_strings.cgfx"), "--json"])
    text = capsys.readouterr()
    assert code != 0 and not out.exists()
    assert "options_joined_strings.cgfx:3:55: error E3400" in text.err
    assert "'-O3-DX'" in text.err and "^" in text.err and "Traceback" not in text.err


@pytest.mark.gl
def test_a_define_option_changes_what_neither_draws(tmp_path, capsys, gl_context):
    """``-DRED`` in the compile statement: the runtime does not apply it (measured: the
    ``#else`` branch's colour), and cgpy draws the same."""
    path = tmp_path / "d.cgfx"
    path.write_text(
        "float4x4 WVP : WorldViewProjection;\n"
        "float4 v(float4 p : POSITION, uniform float4x4 m) : POSITION { return mul(m, p); }\n"
        "float4 f() : COLOR {\n#ifdef RED\n  return float4(1, 0, 0, 1);\n#else\n"
        "  return float4(0, 0.5, 1, 1);\n#endif\n}\n"
        "technique T { pass { VertexProgram = compile arbvp1 v(WVP);\n"
        '  FragmentProgram = compile arbfp1 "-DRED" f(); } }\n'
    )
    png = tmp_path / "d.png"
    assert main(["run", str(path), "--size", "32x32", "-o", str(png)]) == 0
    from PIL import Image

    centre = Image.open(png).convert("RGB").getpixel((16, 16))
    assert centre == (0, 128, 255)
    assert "W3401" in capsys.readouterr().err


def test_inspect_json_shows_the_options_as_read(capsys):
    import json

    assert main(["inspect", str(CASES / "options_accepted.cgfx"), "--json"]) == 0
    model = json.loads(capsys.readouterr().out)
    (technique,) = model["techniques"]
    programs = {p["stage"]: p for p in technique["passes"][0]["programs"]}
    assert programs["vertex"]["option_words"][:2] == ["-O3", "-fastmath"]
    assert programs["vertex"]["profile_options"] == ["PosInv=0"]
    assert programs["fragment"]["profile_options"] == ["NumTemps=8"]
