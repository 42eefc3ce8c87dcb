"""``#pragma parameter NAME "label" default min max [step]`` (RetroArch's convention, issue 11
item 4): in the program's reflection, shown by ``cgpy inspect``, the default of its uniform in
the runners, overridden by ``--uniform``; no warning for it, and other pragmas' warnings quote
the line as written."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import cgpy
from cgpy.cli.main import main
from cgpy.frontend.pragmas import parse_parameter
from cgpy.runtime.host.params import HostProgram, bind_parameters
from cgpy.runtime.host.state import GLState

SOURCE = """#pragma parameter GAIN "Gain (x)" 0.5 0.0 2.0 0.05
#pragma parameter BIAS "Bias" -1 -2 2
uniform float GAIN;
uniform float BIAS;
float4 main() : COLOR { return float4(GAIN, BIAS, 0, 1); }
"""


def test_parameters_are_reflected_without_a_warning() -> None:
    program = cgpy.compile(SOURCE, name="p.cg")
    gain, bias = program.pragma_parameters
    assert (gain.name, gain.label, gain.default, gain.minimum, gain.maximum, gain.step) == (
        "GAIN", "Gain (x)", 0.5, 0.0, 2.0, 0.05)
    # five fields: RetroArch's step is a tenth of the range
    assert bias.default == -1.0 and bias.step == pytest.approx(0.4)
    assert gain.span is not None and gain.span.line == 1
    assert program.diagnostics == []


def test_retroarchs_reading_of_a_line() -> None:
    assert parse_parameter('parameter X "x" 1 0') is None  # fewer than five fields
    assert parse_parameter("parameter X label 1 0 2") is None  # the label must be quoted
    p = parse_parameter('parameter X "a long label" .5 0 1e1 0.5')
    assert p is not None and (p.default, p.maximum) == (0.5, 10.0)


def test_a_bad_parameter_line_and_other_pragmas_quote_the_line() -> None:
    program = cgpy.compile('#pragma parameter GAIN "gain"\n#pragma   weird 4.0 1.0\n'
                           "float4 main() : COLOR { return 1; }", name="p.cg")  # fmt: skip
    codes = {d.code: d.message for d in program.diagnostics}
    assert set(codes) == {"W3609", "W0004"}
    assert "'#pragma parameter GAIN \"gain\"'" in codes["W3609"]
    assert "'#pragma   weird 4.0 1.0'" in codes["W0004"]  # as written, not '4 . 0 1 . 0'


def test_the_runners_use_the_default_and_uniform_overrides_it() -> None:
    program = HostProgram.from_compiled(cgpy.compile(SOURCE, name="p.cg"))
    bound = bind_parameters([program], GLState())
    values = {b.var.cg_name: (float(b.value[0]), b.source) for b in bound.uniforms}
    assert values == {"GAIN": (0.5, "pragma"), "BIAS": (-1.0, "pragma")}
    assert not [w for w in bound.warnings if w.code == "W3001"]
    bound = bind_parameters([program], GLState(), uniforms={"GAIN": (1.5,)})
    assert {b.var.cg_name: float(b.value[0]) for b in bound.uniforms}["GAIN"] == 1.5


def test_inspect_shows_them(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "p.cg").write_text(SOURCE)
    assert main(["inspect", str(tmp_path / "p.cg"), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert [p["name"] for p in info["pragma_parameters"]] == ["GAIN", "BIAS"]
    assert info["pragma_parameters"][0]["label"] == "Gain (x)"
    assert main(["inspect", str(tmp_path / "p.cg")]) == 0
    table = capsys.readouterr().out
    assert "#pragma parameter" in table and "Gain (x)" in table
