"""A standard output that cannot be written (``cli/stdout_errors``): a full disk and a closed
descriptor are one ``cgpy: error:`` line with status 1, never an internal error or Python's
``Exception ignored`` report; a reader that left is nothing; output to a file is unaffected."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from helpers.fresh_env import fresh_env
from project_paths import ROOT

FULL = "cgpy: error: cannot write to standard output: No space left on device\n"
CLOSED = "cgpy: error: cannot write to standard output: it is closed\n"


def _programs(tmp_path: Path) -> dict[str, Path]:
    """A program whose GLSL fits in the output buffer, and one whose GLSL does not (written
    while the command runs, not at its end)."""
    small = tmp_path / "small.cg"
    small.write_text("float4 main(float4 c : COLOR) : COLOR { return c; }\n")
    large = tmp_path / "large.cg"
    names = [f"weight_{i}" for i in range(600)]
    large.write_text(
        "".join(f"uniform float {n};\n" for n in names)
        + "float4 main(float4 c : COLOR) : COLOR {\n  float s = 0;\n"
        + "".join(f"  s += {n} * c.x;\n" for n in names)
        + "  return float4(s);\n}\n"
    )
    return {"small": small, "large": large}


def _cgpy(tmp_path: Path, *args: str, **streams: object) -> subprocess.CompletedProcess[str]:
    env = fresh_env(tmp_path / "cache")
    env.pop("PYTHONUNBUFFERED", None)  # buffered, as a user's standard output usually is
    env["CGPY_NO_SERVER"] = "1"
    return subprocess.run(
        [sys.executable, "-c", "from cgpy.cli.main import console; console()", *args],
        stderr=subprocess.PIPE, text=True, env=env, cwd=ROOT, timeout=300,
        **streams,  # type: ignore[call-overload]
    )  # fmt: skip


@pytest.mark.parametrize("size", ["small", "large"])
def test_a_full_disk_is_cgpys_error(tmp_path: Path, size: str) -> None:
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full on this system to fill")
    program = _programs(tmp_path)[size]
    with open("/dev/full", "w") as full:
        proc = _cgpy(tmp_path, "compile", str(program), stdout=full)
    assert (proc.returncode, proc.stderr) == (1, FULL)


@pytest.mark.parametrize("size", ["small", "large"])
def test_a_closed_standard_output_is_cgpys_error(tmp_path: Path, size: str) -> None:
    program = _programs(tmp_path)[size]
    # descriptor 1 closed in the child before Python starts (Python then leaves sys.stdout None)
    proc = _cgpy(tmp_path, "compile", str(program), preexec_fn=lambda: os.close(1))
    assert (proc.returncode, proc.stderr) == (1, CLOSED)


def test_a_closed_standard_output_does_not_matter_with_an_output_file(tmp_path: Path) -> None:
    program = _programs(tmp_path)["large"]
    out = tmp_path / "large.glsl"
    proc = _cgpy(tmp_path, "compile", str(program), "-o", str(out), preexec_fn=lambda: os.close(1))
    assert (proc.returncode, proc.stderr) == (0, "")
    assert "weight_599" in out.read_text()


@pytest.mark.parametrize("size", ["small", "large"])
def test_a_reader_that_left_is_nothing(tmp_path: Path, size: str) -> None:
    program = _programs(tmp_path)[size]
    read, write = os.pipe()
    os.close(read)  # gone before the command writes
    try:
        proc = _cgpy(tmp_path, "compile", str(program), stdout=write)
    finally:
        os.close(write)
    assert (proc.returncode, proc.stderr) == (0, "")


def test_the_whole_text_still_reaches_a_pipe(tmp_path: Path) -> None:
    program = _programs(tmp_path)["large"]
    proc = _cgpy(tmp_path, "compile", str(program), stdout=subprocess.PIPE)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("#version") and proc.stdout.endswith("}\n")
    assert "weight_599" in proc.stdout and len(proc.stdout) > 16384  # past one buffer


@pytest.mark.parametrize("words", [["compile", "--help"], ["--version"], ["--help"]])
@pytest.mark.parametrize("where", ["full", "closed"])
def test_help_and_version_that_cannot_be_written(
    tmp_path: Path, words: list[str], where: str
) -> None:
    """argparse prints them while it parses, before the command runs."""
    if where == "full":
        if not os.path.exists("/dev/full"):
            pytest.skip("no /dev/full on this system to fill")
        with open("/dev/full", "w") as full:
            proc = _cgpy(tmp_path, *words, stdout=full)
    else:
        proc = _cgpy(tmp_path, *words, preexec_fn=lambda: os.close(1))
    assert (proc.returncode, proc.stderr) == (1, FULL if where == "full" else CLOSED)
