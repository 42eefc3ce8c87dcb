"""cgc's own command-line options that ``cgpy compile`` takes, each applied as cgc applies it
or said to be ignored, none silently dropped or misread.

What cgc 3.1 does (recorded from runs, asked again by the tests marked ``cgc``):

* ``-posinv`` is arbvp1's profile option ``PosInv`` (``OPTION ARB_position_invariant``); for
  glslv it warns ``C6504: Unknown profile option 'PosInv' ignored`` and writes the GLSL it
  writes without it: cgpy warns W1410 and writes the same program as without it;
* ``-oglsl`` is a language option (read the source as OpenGL's GLSL), never an output file
  (cgc takes ``-o FILE`` as two words only: ``-ofoo.txt`` is a bad argument), where argparse
  would read ``-o glsl``: cgpy rejects it with a message;
* ``-DNAME`` defines NAME as 1, ``-DNAME=`` as nothing, ``-DNAME=V`` as V.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from cgpy.cli.main import main
from tests.cgc_oracle import find_cgc, run_cgc_text

VERTEX = (
    "float4 main(float4 p : POSITION, uniform float4x4 mvp) : POSITION\n"
    "{ return mul(mvp, p); }\n"
)
needs_cgc = pytest.mark.skipif(
    find_cgc() is None, reason="cgc (NVIDIA Cg Toolkit) is not installed"
)


def _compile(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(["compile", *argv])
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize("target", ["glsl", "glsl-compat", "numpy"])
def test_posinv_is_ignored_with_a_warning_as_cgc_ignores_it_for_glsl(
    tmp_path: Path, capsys, target: str
):
    path = tmp_path / "v.cg"
    path.write_text(VERTEX)
    code, plain, err = _compile(capsys, str(path), "--target", target)
    assert code == 0 and err == ""
    code, out, err = _compile(capsys, str(path), "--target", target, "-posinv")
    assert code == 0 and out == plain  # the same program: the position it computes
    assert err.startswith("warning W1410: -posinv is not applied") and "C6504" in err
    assert "Traceback" not in err


def test_posinv_with_werror_is_an_error(tmp_path: Path, capsys):
    path = tmp_path / "v.cg"
    path.write_text(VERTEX)
    out = tmp_path / "v.vert"
    code, _, err = _compile(capsys, str(path), "-posinv", "--werror", "-o", str(out))
    assert code == 1 and "error W1410" in err and not out.exists()


@pytest.mark.cgc
@needs_cgc
def test_cgc_ignores_posinv_for_glslv():
    plain = run_cgc_text(VERTEX, "glslv")
    posinv = run_cgc_text(VERTEX, "glslv", extra_args=("-posinv",))
    assert posinv.accepted and [d.code for d in posinv.diagnostics] == ["C6504", "C6504"]
    assert "PosInv" in posinv.diagnostics[0].message
    body = [ln for ln in plain.code.splitlines() if not ln.startswith("//")]
    assert body == [ln for ln in posinv.code.splitlines() if not ln.startswith("//")]
    # where it means something: arbvp1's position-invariant option
    assert "OPTION ARB_position_invariant;" in run_cgc_text(
        VERTEX, "arbvp1", extra_args=("-posinv",)
    ).code


def test_oglsl_is_cgc_s_language_option_not_an_output_file(tmp_path: Path, capsys, monkeypatch):
    path = tmp_path / "v.cg"
    path.write_text(VERTEX)
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as e:
        main(["compile", str(path), "-oglsl"])
    err = capsys.readouterr().err
    assert e.value.code == 2 and "-oglsl is cgc's option" in err and "-o glsl" in err
    assert not (tmp_path / "glsl").exists()
    # `-o glsl`, two words, is still an output file
    assert main(["compile", str(path), "-o", "glsl"]) == 0
    assert "gl_Position" in (tmp_path / "glsl").read_text()


DEFINED = "float4 main() : COLOR { return float4(X 0.5, 0, 0, 1); }\n"


@pytest.mark.parametrize(
    ("flag", "red"),
    [("-DX=", "vec4(0.5, "), ("-DX=2*", "vec4(2.0 * 0.5, "), ("-DX", None)],
    ids=["empty", "value", "bare"],
)
def test_a_define_is_read_as_cgc_reads_it(tmp_path: Path, capsys, flag: str, red: str | None):
    # -DX= defines X as nothing (cgc's red is 0.5); a bare -DX is 1, so `1 0.5` is a syntax
    # error in both
    path = tmp_path / "d.cg"
    path.write_text(DEFINED)
    code, out, err = _compile(capsys, str(path), flag)
    if red is None:
        assert code == 1 and "E0013" in err
    else:
        assert code == 0, err
        assert f"return {red}" in out


@pytest.mark.cgc
@needs_cgc
@pytest.mark.parametrize(("flag", "accepted"), [("-DX=", True), ("-DX=2*", True), ("-DX", False)])
def test_cgc_reads_the_defines_so(flag: str, accepted: bool):
    assert run_cgc_text(DEFINED, "glslf", extra_args=(flag,)).accepted is accepted


@pytest.mark.cgc
@needs_cgc
def test_the_cgc_oracle_is_given_an_empty_define_as_written(tmp_path: Path):
    """``cgpy conform --oracle cgc-glsl -DX=``: cgc is given ``-DX=``, not ``-DX`` (which is
    1, and `1 0.5` a syntax error), so it compiles what cgpy compiles."""
    from cgpy.oracle.cgc_glsl import translate

    path = tmp_path / "d.cg"
    path.write_text(DEFINED)
    program = translate(path, stage="fragment", defines={"X": ""})
    assert "vec4(5.00000000E-01, 0.00000000E+00" in program.glsl.replace("( ", "(")
