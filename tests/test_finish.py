"""The end of a ``cgpy`` process (``cgpy.cli.finish``): after one short job the interpreter's
teardown is skipped, and nothing a user can see changes: the exit status, ``atexit`` handlers,
non-daemon threads, buffered standard output, and a failing flush of it (a closed pipe, a full
disk) reported as cgpy's error (``cli/stdout_errors``), a reader that left as nothing."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from helpers.fresh_env import fresh_env
from project_paths import ROOT

#: ends through ``exit_process`` with the collector paused (argv[1] "short") or running; an
#: object's ``__del__`` shows whether the teardown ran, an atexit handler and a non-daemon
#: thread that they still do, and the print is buffered (no PYTHONUNBUFFERED) until the end
_SCRIPT = """
import atexit, gc, sys, time
from cgpy.cli import finish

class Witness:
    def __del__(self):
        sys.stderr.write("torn down\\n")

witness = Witness()
atexit.register(lambda: sys.stderr.write("atexit ran\\n"))
if sys.argv[2] == "thread":
    import threading
    def late():
        time.sleep(0.2)
        sys.stderr.write("thread done\\n")
    threading.Thread(target=late).start()
print("output " * 200)
if sys.argv[1] == "short":
    gc.disable()
finish.exit_process(int(sys.argv[3]))
"""


def _env(tmp_path: Path) -> dict[str, str]:
    env = fresh_env(tmp_path / "cache")
    env.pop("PYTHONUNBUFFERED", None)  # standard output buffered, as a user's usually is
    return env


def _run(
    tmp_path: Path, *args: str, stdout: int | None = subprocess.PIPE
) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", _SCRIPT, *args],
        stdout=stdout,
        stderr=subprocess.PIPE,
        text=True,
        env=_env(tmp_path),
        cwd=ROOT,
        timeout=120,
    )


@pytest.mark.parametrize("code", ["0", "1", "3"])
def test_a_short_job_skips_the_teardown_alone(tmp_path: Path, code: str) -> None:
    short = _run(tmp_path, "short", "none", code)
    assert short.returncode == int(code)
    assert short.stdout == "output " * 200 + "\n"  # flushed before the end
    assert short.stderr == "atexit ran\n"  # the handler ran; the teardown (__del__) did not
    normal = _run(tmp_path, "long", "none", code)
    assert normal.returncode == int(code)
    assert normal.stdout == short.stdout
    assert normal.stderr == "atexit ran\ntorn down\n"


def test_non_daemon_threads_are_waited_for(tmp_path: Path) -> None:
    short = _run(tmp_path, "short", "thread", "0")
    assert short.returncode == 0
    assert short.stderr == "thread done\natexit ran\n"


def _failing_flush(tmp_path: Path, mode: str, target: str) -> subprocess.CompletedProcess[str]:
    if target == "full":
        with open("/dev/full", "w") as full:
            return _run(tmp_path, mode, "none", "0", stdout=full.fileno())
    read, write = os.pipe()
    os.close(read)  # the reader is gone before the process writes: a closed pipe
    try:
        return _run(tmp_path, mode, "none", "0", stdout=write)
    finally:
        os.close(write)


@pytest.mark.parametrize("target", ["full", "pipe"])
def test_a_failing_flush_is_cgpys_error_either_way(tmp_path: Path, target: str) -> None:
    if target == "full" and not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full on this system to fill")
    short = _failing_flush(tmp_path, "short", target)
    normal = _failing_flush(tmp_path, "long", target)
    assert "Exception ignored" not in short.stderr + normal.stderr
    if target == "full":  # cli/stdout_errors: cgpy's line, status 1
        assert short.returncode == normal.returncode == 1
        assert "cgpy: error: cannot write to standard output: No space left on device\n" in (
            short.stderr
        )
    else:  # the reader left: nothing said, the command's status kept
        assert short.returncode == normal.returncode == 0
        assert "Broken pipe" not in short.stderr
    assert short.stderr.replace("atexit ran\n", "") == (
        normal.stderr.replace("atexit ran\n", "").replace("torn down\n", "")
    )


def _cgpy_compile(tmp_path: Path, stdout: int) -> subprocess.CompletedProcess[str]:
    program = tmp_path / "tiny.cg"
    program.write_text("float4 main(float4 c : COLOR) : COLOR { return c; }\n")
    return subprocess.run(
        [sys.executable, "-c", "from cgpy.cli.main import console; console()", "compile",
         str(program)],
        stdout=stdout, stderr=subprocess.PIPE, text=True, env=_env(tmp_path), cwd=ROOT,
        timeout=300,
    )  # fmt: skip


def test_cgpy_compile_to_standard_output_writes_it_all(tmp_path: Path) -> None:
    proc = _cgpy_compile(tmp_path, subprocess.PIPE)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("#version") and "void main()" in proc.stdout
    assert proc.stdout.endswith("}\n")
