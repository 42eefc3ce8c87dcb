"""The command line: exit codes, messages without tracebacks, atomic outputs, reflection."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

GOOD = (
    "float4 main(float4 c : COLOR0, uniform float4 tint = {1, 0.5, 0.25, 1}) : COLOR\n"
    "{ return c * tint; }\n"
)
BAD = "float4 main(float4 c : COLOR0) : COLOR\n{\n    return c * gain;\n}\n"


def cgpy(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "cgpy.cli.main", *args], cwd=cwd, capture_output=True, text=True
    )


def test_compile_prints_glsl(tmp_path: Path):
    (tmp_path / "good.cg").write_text(GOOD)
    done = cgpy("compile", "good.cg", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("#version 330")


def test_compile_error_exit_code_and_message(tmp_path: Path):
    (tmp_path / "bad.cg").write_text(BAD)
    done = cgpy("compile", "bad.cg", cwd=tmp_path)
    assert done.returncode == 1
    assert "bad.cg:3:16: error E1001: undeclared identifier 'gain'" in done.stderr
    assert "Traceback" not in done.stderr


def test_failed_compile_leaves_the_old_output_alone(tmp_path: Path):
    (tmp_path / "bad.cg").write_text(BAD)
    out = tmp_path / "out.glsl"
    out.write_text("precious")
    assert cgpy("compile", "bad.cg", "-o", "out.glsl", cwd=tmp_path).returncode == 1
    assert out.read_text() == "precious"
    (tmp_path / "good.cg").write_text(GOOD)
    assert cgpy("compile", "good.cg", "-o", "out.glsl", cwd=tmp_path).returncode == 0
    assert out.read_text().startswith("#version 330")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.cg", "good.cg", "out.glsl"]


def test_usage_errors_exit_2(tmp_path: Path):
    assert cgpy("compile", cwd=tmp_path).returncode == 2
    assert cgpy("compile", "x.cg", "--stage", "hull", cwd=tmp_path).returncode == 2
    assert cgpy("frobnicate", cwd=tmp_path).returncode == 2


def test_missing_file(tmp_path: Path):
    done = cgpy("compile", "nope.cg", cwd=tmp_path)
    assert done.returncode == 1 and "no such file: nope.cg" in done.stderr


def test_werror_turns_warnings_into_errors(tmp_path: Path):
    (tmp_path / "w.cg").write_text(
        "float4 main(float4 c : COLOR0) : COLOR { float3 v = c; return v.xyzz; }\n"
    )
    assert cgpy("compile", "w.cg", cwd=tmp_path).returncode == 0
    done = cgpy("compile", "w.cg", "--werror", cwd=tmp_path)
    assert done.returncode == 1 and "W1011" in done.stderr


def test_defines_from_the_command_line(tmp_path: Path):
    (tmp_path / "d.cg").write_text("float4 main() : COLOR { return SCALE; }\n")
    assert cgpy("compile", "d.cg", cwd=tmp_path).returncode == 1
    assert cgpy("compile", "d.cg", "-D", "SCALE=0.5", cwd=tmp_path).returncode == 0


def test_inspect_json(tmp_path: Path):
    (tmp_path / "good.cg").write_text(GOOD)
    done = cgpy("inspect", "good.cg", "--json", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    info = json.loads(done.stdout)
    assert info["stage"] == "fragment"
    params = {p["name"]: p for p in info["parameters"]}
    assert params["tint"]["variability"] == "uniform"
    assert params["tint"]["default"] == [1.0, 0.5, 0.25, 1.0]
    assert params["tint"]["glsl_name"] == "tint"
    assert params["c"]["semantic"] == "COLOR0" and params["c"]["direction"] == "in"
    assert params["return"]["direction"] == "out"


@pytest.mark.parametrize("flag", ["--help", "--version"])
def test_help_and_version(flag: str, tmp_path: Path):
    assert cgpy(flag, cwd=tmp_path).returncode == 0
