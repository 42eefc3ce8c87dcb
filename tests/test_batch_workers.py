"""Batch compiles of several entries a file, from one parse, in worker processes.

* ``api.ParseCache``: a second entry of a file reuses the first one's preprocess and parse,
  gives the same GLSL and diagnostics as a compile of its own, and parses again where an
  include changed;
* ``cgpy compile ... --entry main_vertex --entry main_fragment --out-dir DIR`` writes both
  stages of each file; two entries of one stage fail the second (E3900);
* ``-j N``: the files are compiled in N worker processes, and the outputs, the report and the
  exit code are those of ``-j 1``; a failure still overwrites nothing.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from cgpy import api
from cgpy.cli import batch
from cgpy.core.diagnostics import CgError

HEADER = "#define GAIN 0.5\n"
PASS = """#include "common.h"
#pragma optimize(off)
struct v_out { float4 pos : POSITION; float2 tex : TEXCOORD0; };
v_out main_vertex(float4 p : POSITION, float2 t : TEXCOORD0, uniform float4x4 mvp)
{
    v_out o;
    o.pos = mul(mvp, p);
    o.tex = t;
    return o;
}
float4 main_fragment(float2 tex : TEXCOORD0, uniform sampler2D s) : COLOR
{
    return tex2D(s, tex) * GAIN;
}
"""
TWO_FRAGMENTS = (
    "float4 a(float4 c : COLOR0) : COLOR { return c; }\n"
    "float4 b(float4 c : COLOR0) : COLOR { return c * 2; }\n"
)
BROKEN = "float4 main_fragment() : COLOR { return undefined_thing; }\n"


def cgpy(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "cgpy.cli.main", *args], cwd=cwd, capture_output=True, text=True
    )


def _pass(tmp_path: Path, name: str = "pass.cg", text: str = PASS) -> Path:
    (tmp_path / "common.h").write_text(HEADER)
    path = tmp_path / name
    path.write_text(text)
    return path


# ----------------------------------------------------------------------------- the parse cache


def test_two_entries_share_one_parse(tmp_path: Path) -> None:
    path = _pass(tmp_path)
    cache = api.ParseCache()
    cached = [
        api.compile(path, entry=e, parse_cache=cache) for e in ("main_vertex", "main_fragment")
    ]
    assert cache.hits == 1
    alone = [api.compile(path, entry=e) for e in ("main_vertex", "main_fragment")]
    for got, want in zip(cached, alone, strict=True):
        assert got.stage == want.stage
        assert got.glsl == want.glsl
        assert got.render_diagnostics() == want.render_diagnostics()
        assert "W0004" in got.render_diagnostics()  # the preprocessor's warning, reported again
    assert [c.stage.value for c in cached] == ["vertex", "fragment"]
    assert "0.5" in cached[1].glsl


def test_an_edited_include_is_parsed_again(tmp_path: Path) -> None:
    path = _pass(tmp_path)
    cache = api.ParseCache()
    first = api.compile(path, entry="main_fragment", parse_cache=cache)
    (tmp_path / "common.h").write_text("#define GAIN 0.25\n")
    second = api.compile(path, entry="main_fragment", parse_cache=cache)
    assert cache.hits == 0
    assert "0.5" in first.glsl and "0.25" in second.glsl and "0.5" not in second.glsl
    (tmp_path / "common.h").unlink()  # gone: parsed again, and the include is reported missing
    third = api.compile(path, entry="main_vertex", parse_cache=cache)
    assert cache.hits == 0 and "W0002" in third.render_diagnostics()


def test_other_defines_are_another_parse(tmp_path: Path) -> None:
    path = _pass(tmp_path, text=PASS.replace("#include", "//").replace("GAIN", "SCALE"))
    cache = api.ParseCache()
    one = api.compile(path, "main_fragment", defines={"SCALE": "3.0"}, parse_cache=cache)
    two = api.compile(path, "main_fragment", defines={"SCALE": "7.0"}, parse_cache=cache)
    assert cache.hits == 0 and "3.0" in one.glsl and "7.0" in two.glsl


def test_a_cached_failure_fails_alike(tmp_path: Path) -> None:
    path = _pass(tmp_path, text=PASS + "float4 broken( : COLOR { }\n")
    cache = api.ParseCache()
    rendered = []
    for entry in ("main_vertex", "main_fragment"):
        with pytest.raises(CgError) as e:
            api.compile(path, entry=entry, parse_cache=cache)
        rendered.append(e.value.render())
    assert cache.hits == 1
    assert rendered[0] == rendered[1] and "E0013" in rendered[0]


# ----------------------------------------------------------------------------- the command


def test_both_entries_of_each_file(tmp_path: Path) -> None:
    _pass(tmp_path)
    _pass(tmp_path, "other.cg")
    done = cgpy(
        "compile", "pass.cg", "other.cg", "--out-dir", "o", "--entry", "main_vertex",
        "--entry", "main_fragment", cwd=tmp_path,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    names = sorted(p.name for p in (tmp_path / "o").iterdir())
    assert names == ["other.frag", "other.vert", "pass.frag", "pass.vert"]
    assert "gl_Position" in (tmp_path / "o" / "pass.vert").read_text()
    assert "W0004" in done.stderr  # each program's warnings, in the one report
    one = cgpy("compile", "pass.cg", "--entry", "main_fragment", cwd=tmp_path)
    assert one.returncode == 0
    assert (tmp_path / "o" / "pass.frag").read_text() == one.stdout


def test_two_entries_of_one_stage(tmp_path: Path) -> None:
    (tmp_path / "two.cg").write_text(TWO_FRAGMENTS)
    done = cgpy("compile", "two.cg", "--out-dir", "o", "--entry", "a", "--entry", "b",
                cwd=tmp_path)  # fmt: skip
    assert done.returncode == 1
    assert "error E3900" in done.stderr and "two.frag" in done.stderr
    assert "compiled 1 of 2 programs; 1 failed" in done.stderr
    written = (tmp_path / "o" / "two.frag").read_text()
    assert "vec4 a(" in written and "vec4 b(" not in written  # the first entry's, kept
    again = cgpy("compile", "two.cg", "--out-dir", "o2", "--entry", "b", "--entry", "b",
                 cwd=tmp_path)  # fmt: skip
    assert again.returncode == 0 and again.stderr == ""  # one name twice is one program
    assert [p.name for p in (tmp_path / "o2").iterdir()] == ["two.frag"]


def test_usage_errors(tmp_path: Path) -> None:
    _pass(tmp_path)
    two = cgpy("compile", "pass.cg", "--entry", "main_vertex", "--entry", "main_fragment",
               cwd=tmp_path)  # fmt: skip
    assert two.returncode == 2 and "--out-dir" in two.stderr
    for bad in ("0", "-1", "many"):
        done = cgpy("compile", "pass.cg", "pass.cg", "--out-dir", "o", "-j", bad, cwd=tmp_path)
        assert done.returncode == 2 and "a number of processes" in done.stderr
        assert "Traceback" not in done.stderr


def _tree(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def test_workers_write_what_one_process_writes(tmp_path: Path) -> None:
    for i in range(5):
        _pass(tmp_path, f"p{i}.cg", PASS.replace("GAIN", f"GAIN * {i + 1}.0"))
    (tmp_path / "broken.cg").write_text(BROKEN)
    listed = ["p0.cg", "broken.cg", "p1.cg", "p2.cg", "missing.cg", "p3.cg", "p4.cg"]
    reports = []
    for jobs in ("1", "2"):
        out = tmp_path / f"o{jobs}"
        out.mkdir()
        (out / "broken.frag").write_text("precious")
        done = cgpy(
            "compile", *listed, "--out-dir", out.name, "--entry", "main_vertex",
            "--entry", "main_fragment", "-j", jobs, cwd=tmp_path,
        )  # fmt: skip
        assert done.returncode == 1, done.stderr
        assert "Traceback" not in done.stderr
        reports.append(done.stderr)
    assert reports[0] == reports[1]
    assert "compiled 10 of 14 programs; 4 failed" in reports[0]
    assert reports[0].index("broken.cg") < reports[0].index("missing.cg")  # the list's order
    one, two = _tree(tmp_path / "o1"), _tree(tmp_path / "o2")
    assert one == two
    assert len(one) == 11 and one["broken.frag"] == b"precious"
    assert b"5.0" in one["p4.frag"]


def _report_pid(path: str) -> list[batch.Outcome]:
    return [batch.Outcome(path, f"// {path}\n", "fragment", f"{path}: pid {os.getpid()}")]


def test_the_pool_runs_elsewhere_and_keeps_the_order(tmp_path: Path) -> None:
    if batch.worker_count(2, 8) != 2:
        pytest.skip("no fork start method here: batches run in one process")
    paths = [f"f{i}.cg" for i in range(8)]
    lines: list[str] = []
    result = batch.compile_batch(
        paths, tmp_path, _report_pid, lines.append, lambda s: ".frag", str, workers=2
    )
    assert result.exit_code == 0 and result.failed == []
    assert [line.split(":")[0] for line in lines] == paths
    pids = {line.rsplit(" ", 1)[1] for line in lines}
    assert str(os.getpid()) not in pids
    assert [p.name for p in result.written] == [f"f{i}.frag" for i in range(8)]
    assert (tmp_path / "f3.frag").read_text() == "// f3.cg\n"


def test_how_many_workers() -> None:
    if batch.worker_count(2, 8) == 1:
        pytest.skip("no fork start method here: batches run in one process")
    assert batch.worker_count(None, batch.MIN_FILES_PER_POOL - 1) == 1
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    assert batch.worker_count(None, 100) == cpus
    assert batch.worker_count(8, 3) == 3
    assert batch.worker_count(1, 100) == 1
