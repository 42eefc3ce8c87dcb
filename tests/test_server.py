"""The compile server (``cgpy server``, ``cli/serve``): byte-identical results, refusals, life.

A ``cgpy compile`` answered by a server must give what the in-process command gives: the same
stdout, stderr, exit code and files, for programs, batches, ``-`` lists and errors.  Each test
module's server runs in a temporary runtime folder and is stopped (killed if need be) by the
fixture's finaliser.  Every comparison checks that the server did answer (its count of
compiles grew), so a silently broken client that ran everything in process would fail.
Structural, not timed: the speed is measured by ``benchmarks/compile.py --server``.
"""

from __future__ import annotations

import os
import shutil
import signal
import site
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from helpers.compile_server import (
    TIMEOUT,
    Server,
    alive,
    children,
    package_copy,
    server_importing,
)
from helpers.fresh_env import fresh_env
from project_paths import ROOT, TOOLKIT_EXAMPLES

from cgpy.cli.serve import daemon

pytestmark = pytest.mark.skipif(
    sys.platform != "linux", reason="the compile server is Linux only (AF_UNIX, SCM_RIGHTS)"
)

LAB = ROOT / "shaders_cg" / "lab5"


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    srv = Server(tmp_path_factory.mktemp("server"))
    srv.start("--idle-timeout", "600")
    try:
        yield srv
    finally:
        srv.stop()


def both_ways(
    srv: Server, args: list[str], stdin: bytes | None = None, outputs: tuple[str, ...] = ()
) -> tuple[subprocess.CompletedProcess[bytes], dict[str, bytes]]:
    """Run ``args`` through the server and in process, each in a fresh folder (so relative
    paths and written files compare); assert the same status, output and files written."""
    results = []
    for served in (True, False):
        work = srv.root / ("work-served" if served else "work-inproc")
        shutil.rmtree(work, ignore_errors=True)
        work.mkdir()
        (work / "out").mkdir()
        before = srv.compiles()
        proc = srv.cgpy(*args, served=served, cwd=work, stdin=stdin)
        after = srv.compiles()
        assert before is not None, "the server is not running"
        assert after == (before + 1 if served else before), (served, before, after)
        files = {
            str(p.relative_to(work)): p.read_bytes() for p in sorted(work.rglob("*")) if p.is_file()
        }
        results.append((proc, files))
    (served_proc, served_files), (own, own_files) = results
    assert served_proc.returncode == own.returncode
    assert served_proc.stdout == own.stdout
    assert served_proc.stderr == own.stderr
    assert served_files == own_files
    for name in outputs:
        assert name in served_files, sorted(served_files)
    return own, own_files


PROGRAMS = [
    LAB / "task4_fragment.cg",
    LAB / "task4_vertex.cg",
    LAB / "task5_wood_fragment.cg",
    LAB / "extra_b_vertex.cg",
]


@pytest.mark.parametrize("program", PROGRAMS, ids=lambda p: p.name)
def test_a_program_compiles_the_same_to_stdout(server: Server, program: Path) -> None:
    own, _ = both_ways(server, ["compile", str(program)])
    assert own.returncode == 0 and b"void main()" in own.stdout


def test_a_toolkit_example_compiles_the_same(server: Server) -> None:
    examples = sorted(TOOLKIT_EXAMPLES.glob("basic/*/C*E*f_*.cg"))[:2]
    if not examples:
        pytest.skip(f"the Cg Toolkit examples are not installed ({TOOLKIT_EXAMPLES})")
    for example in examples:
        own, _ = both_ways(server, ["compile", str(example), "--entry", example.stem])
        assert own.returncode == 0


def test_an_output_file_and_relative_paths(server: Server) -> None:
    shutil.copy(LAB / "task4_fragment.cg", server.root / "t4.cg")
    own, files = both_ways(
        server, ["compile", "../t4.cg", "-o", "out/t4.glsl"], outputs=("out/t4.glsl",)
    )
    assert own.returncode == 0 and files["out/t4.glsl"].startswith(b"#version")


@pytest.mark.parametrize("jobs", ["1", "2"])  # in the worker, and in processes it forks
def test_a_batch_with_an_out_dir(server: Server, jobs: str) -> None:
    args = ["compile", *(str(p) for p in PROGRAMS), "--out-dir", "out", "-j", jobs]
    own, files = both_ways(server, args)
    assert own.returncode == 0 and len([n for n in files if n.startswith("out/")]) == 4


def test_a_list_on_stdin(server: Server) -> None:
    listing = "\n".join(str(p) for p in PROGRAMS[:2]).encode() + b"\n"
    own, files = both_ways(server, ["compile", "-", "--out-dir", "out"], stdin=listing)
    assert own.returncode == 0 and len([n for n in files if n.startswith("out/")]) == 2


_STDIO = """
import sys
if sys.argv[1] == "remade":
    from cgpy.cli.serve import daemon
    daemon._new_stdio()
streams = (sys.stdin, sys.stdout, sys.stderr)
described = [(s.encoding, s.errors, s.line_buffering, s.write_through) for s in streams]
print(repr(sys.stdin.read()), described)
"""


@pytest.mark.parametrize("unbuffered", [False, True])
def test_the_workers_stdio_is_made_as_the_interpreters(tmp_path: Path, unbuffered: bool) -> None:
    env = fresh_env(tmp_path)
    env.pop("PYTHONUNBUFFERED", None)
    if unbuffered:
        env["PYTHONUNBUFFERED"] = "1"
    got = [
        subprocess.run(
            [sys.executable, "-c", _STDIO, how],
            input=b"a\r\nb\xc3\xa9\n",
            capture_output=True,
            env=env,
            check=True,
        ).stdout  # fmt: skip
        for how in ("native", "remade")
    ]
    assert got[0] == got[1] and b"\\r\\n" in got[0]


def test_an_error_with_its_caret(server: Server) -> None:
    bad = server.root / "bad.cg"
    bad.write_text("float4 main() : COLOR\n{\n    return undeclared;\n}\n")
    own, _ = both_ways(server, ["compile", str(bad)])
    assert own.returncode == 1
    assert f"{bad}:3:12: error".encode() in own.stderr and b"^" in own.stderr


def test_a_batch_with_one_failure(server: Server) -> None:
    bad = server.root / "bad2.cg"
    bad.write_text("float4 main() : COLOR { return 1 +; }\n")
    own, files = both_ways(server, ["compile", str(PROGRAMS[0]), str(bad), "--out-dir", "out"])
    assert own.returncode == 1 and "out/task4_fragment.frag" in files


@pytest.mark.parametrize(
    "args",
    [
        ["compile", "no/such/file.cg"],
        ["compile", str(PROGRAMS[0]), "-o", "out"],  # a folder
        ["compile", "--help"],
        ["compile", "--bogus-option", str(PROGRAMS[0])],
        ["compile"],
        ["compile", str(PROGRAMS[0]), "--stage", "nope"],
        ["compile", "--version"],
    ],
    ids=["missing", "unwritable", "help", "bad-option", "no-file", "bad-choice", "version"],
)
def test_failures_and_usage_are_the_same(server: Server, args: list[str]) -> None:
    own, _ = both_ways(server, args)
    assert own.returncode != 0 or args[1] == "--help"
    assert b"Traceback" not in own.stderr


def test_the_help_follows_the_clients_columns(server: Server) -> None:
    narrow = server.cgpy("compile", "--help", env={**server.env, "COLUMNS": "52"})
    wide = server.cgpy("compile", "--help", env={**server.env, "COLUMNS": "200"})
    own = server.cgpy("compile", "--help", env={**server.env, "COLUMNS": "52"}, served=False)
    assert narrow.stdout == own.stdout and narrow.stdout != wide.stdout


def test_other_settings_are_not_served(server: Server, tmp_path: Path) -> None:
    """A keyed variable (here the cache folder) that differs: the client finds no server."""
    env = {**server.env, "CGPY_CACHE_DIR": str(tmp_path / "other-cache")}
    before = server.compiles()
    proc = server.cgpy("compile", str(PROGRAMS[0]), env=env)
    assert proc.returncode == 0 and server.compiles() == before


def test_no_zombies_and_the_spares(server: Server) -> None:
    for _ in range(3):
        assert server.cgpy("compile", str(PROGRAMS[1])).returncode == 0
    pid = server.pid()
    assert pid is not None
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        kids = children(pid)
        if len(kids) == daemon.SPARES and all(map(alive, kids)):
            break
        time.sleep(0.1)
    assert len(kids) == daemon.SPARES and all(map(alive, kids)), kids


def _interruptible() -> None:
    """SIGINT at its default in a child, as a terminal's foreground command has it (a shell's
    background job, which may run this suite, starts its commands with SIGINT ignored)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _busy_worker(
    srv: Server, preexec: Callable[[], None] = _interruptible
) -> tuple[subprocess.Popen[bytes], int]:
    """A served ``cgpy compile - ...`` waiting on its stdin, and its worker's pid (the child of
    the server whose stdin is the client's pipe)."""
    pid = srv.pid()
    assert pid is not None
    client = subprocess.Popen(
        [*srv.python, "-m", "cgpy.cli.main", "compile", "-", "--out-dir", str(srv.root / "o")],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=srv.env,
        cwd=srv.root,
        preexec_fn=preexec,
    )
    pipe = os.readlink(f"/proc/{client.pid}/fd/0")
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        for child in children(pid):
            try:
                if os.readlink(f"/proc/{child}/fd/0") == pipe:
                    return client, child
            except OSError:  # it ended meanwhile
                continue
        time.sleep(0.05)
    client.kill()
    raise AssertionError("no worker took the request")


def _finish(proc: subprocess.Popen[bytes]) -> tuple[bytes, bytes]:
    """Its output once it has ended (its stdin kept open until then: ``communicate`` would
    close it first, and an empty list would end the command before a signal reached it)."""
    proc.wait(timeout=TIMEOUT)
    assert proc.stdout is not None and proc.stderr is not None and proc.stdin is not None
    out, err = proc.stdout.read(), proc.stderr.read()
    for stream in (proc.stdin, proc.stdout, proc.stderr):
        stream.close()
    return out, err


def test_a_killed_worker_is_an_internal_error(server: Server) -> None:
    client, worker = _busy_worker(server)
    os.kill(worker, signal.SIGKILL)
    out, err = _finish(client)
    assert client.returncode == 70
    assert err.startswith(b"cgpy: internal error: the compile server's worker") and out == b""
    assert b"Traceback" not in err


def _wait_reading_a_pipe(pid: int) -> None:
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        with open(f"/proc/{pid}/wchan") as f:
            if "pipe_read" in f.read():
                return
        time.sleep(0.05)
    raise AssertionError(f"process {pid} never waited on its stdin")


def test_ctrl_c_reaches_the_worker(server: Server) -> None:
    client, worker = _busy_worker(server)
    client.send_signal(signal.SIGINT)
    out, err = _finish(client)
    own = subprocess.Popen(
        [*server.python, "-m", "cgpy.cli.main", "compile", "-", "--out-dir", "o"],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env={**server.env, "CGPY_NO_SERVER": "1"},
        cwd=server.root,
        preexec_fn=_interruptible,
    )
    _wait_reading_a_pipe(own.pid)  # its imports done (a Ctrl-C in them is a traceback)
    own.send_signal(signal.SIGINT)
    own_out, own_err = _finish(own)
    assert (client.returncode, out, err) == (own.returncode, own_out, own_err)
    assert client.returncode == 130 and err == b"cgpy: interrupted\n"
    assert not alive(worker)


def test_status_stop_and_start_again(tmp_path: Path) -> None:
    srv = Server(tmp_path)
    try:
        assert srv.control("status").returncode == 1
        assert srv.control("stop").returncode == 0  # nothing to stop: a no-op
        srv.start()
        again = srv.control("start")
        assert again.returncode == 0 and b"already runs" in again.stdout
        status = srv.control("status")
        assert status.returncode == 0 and b"0 compiles" in status.stdout
        pid = srv.pid()
        stopped = srv.control("stop")
        assert stopped.returncode == 0 and f"stopped (pid {pid})".encode() in stopped.stdout
        assert srv.control("status").returncode == 1
        assert not list((tmp_path / "run").glob("*.sock"))
        srv.start()
        assert srv.cgpy("compile", str(PROGRAMS[0])).returncode == 0 and srv.compiles() == 1
    finally:
        srv.stop()


def test_a_killed_server_leaves_a_socket_the_next_start_replaces(tmp_path: Path) -> None:
    srv = Server(tmp_path)
    try:
        srv.start()
        pid = srv.pid()
        assert pid is not None
        for child in children(pid):
            os.kill(child, signal.SIGKILL)
        os.kill(pid, signal.SIGKILL)
        deadline = time.monotonic() + 10
        while alive(pid) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert list((tmp_path / "run").glob("*.sock"))  # left behind, refusing connections
        proc = srv.cgpy("compile", str(PROGRAMS[0]))  # in process: the connection is refused
        assert proc.returncode == 0 and b"void main()" in proc.stdout
        srv.start()
        assert srv.cgpy("compile", str(PROGRAMS[0])).stdout == proc.stdout
        assert srv.compiles() == 1
    finally:
        srv.stop()


def test_the_idle_timeout_ends_the_server(tmp_path: Path) -> None:
    srv = Server(tmp_path)
    try:
        srv.start("--idle-timeout", "1")
        pid = srv.pid()
        assert pid is not None
        deadline = time.monotonic() + 30
        while alive(pid) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not alive(pid)
        assert not list((tmp_path / "run").glob("*.sock"))
        assert not list((tmp_path / "run").glob("*.lock"))
    finally:
        srv.stop()


def test_auto_starts_a_server_after_a_compile(tmp_path: Path) -> None:
    srv = Server(tmp_path)
    srv.env["CGPY_SERVER"] = "auto"
    try:
        first = srv.cgpy("compile", str(PROGRAMS[0]))
        assert first.returncode == 0 and b"void main()" in first.stdout and first.stderr == b""
        deadline = time.monotonic() + 60
        while srv.compiles() is None and time.monotonic() < deadline:
            time.sleep(0.2)
        assert srv.compiles() == 0
        second = srv.cgpy("compile", str(PROGRAMS[0]))
        assert (second.returncode, second.stdout, second.stderr) == (0, first.stdout, b"")
        assert srv.compiles() == 1
    finally:
        srv.stop()


def test_a_folder_open_to_others_is_refused(tmp_path: Path) -> None:
    srv = Server(tmp_path)
    (tmp_path / "run").mkdir(mode=0o755)
    os.chmod(tmp_path / "run", 0o755)
    proc = srv.control("start")
    assert proc.returncode == 1
    assert (
        b"cgpy: error: refusing the runtime folder" in proc.stderr
        and b"open to other" in proc.stderr
    )
    assert not list((tmp_path / "run").glob("*.sock"))
    compiled = srv.cgpy("compile", str(PROGRAMS[0]))  # the client too: it runs in process
    assert compiled.returncode == 0 and b"void main()" in compiled.stdout


def test_a_changed_module_makes_the_server_stale(tmp_path: Path) -> None:
    """A copy of the package: after a module of it changes, the server answers "stale" and
    exits; the client compiles in process, with the changed code."""
    tree = package_copy(tmp_path)
    srv = server_importing(tmp_path, tree)
    try:
        srv.start()
        first = srv.cgpy("compile", str(PROGRAMS[0]))
        assert first.returncode == 0 and srv.compiles() == 1
        pid = srv.pid()
        assert pid is not None
        writer = tree / "cgpy" / "backends" / "glsl" / "writer.py"
        writer.write_text(writer.read_text() + "\n# changed\n")
        again = srv.cgpy("compile", str(PROGRAMS[0]))
        assert (again.returncode, again.stdout, again.stderr) == (0, first.stdout, first.stderr)
        deadline = time.monotonic() + 10
        while alive(pid) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not alive(pid) and srv.pid() is None
    finally:
        srv.stop()


_CLIENT_MODULES = """
import atexit, sys
before = set(sys.modules)
out = sys.argv[2]
sys.argv = ["cgpy", "compile", sys.argv[1], "-o", out]
def listed():
    with open(out + ".modules", "w") as f:
        f.write("\\n".join(sorted(set(sys.modules) - before)))
atexit.register(listed)  # the process ends with os._exit, after its atexit handlers
from cgpy.cli.main import console
console()
"""


def test_the_clients_imports(tmp_path: Path) -> None:
    """A served compile imports none of typing, argparse, lark, the compiler (without site,
    whose .pth files may import typing first: the server is started the same way)."""
    srv = Server(tmp_path, python=[sys.executable, "-S"])
    paths = [p for p in site.getsitepackages() if os.path.isdir(p)]
    srv.env["PYTHONPATH"] = os.pathsep.join([srv.env["PYTHONPATH"], *paths])
    try:
        srv.start()
        out = tmp_path / "t4.glsl"
        proc = subprocess.run(
            [*srv.python, "-c", _CLIENT_MODULES, str(PROGRAMS[0]), str(out)],
            capture_output=True,
            env=srv.env,
            cwd=tmp_path,
            timeout=TIMEOUT,
        )
        assert proc.returncode == 0, proc.stderr
        assert srv.compiles() == 1 and out.read_bytes().startswith(b"#version")
        modules = (tmp_path / "t4.glsl.modules").read_text().split()
        banned = ("typing", "argparse", "lark", "cgpy.frontend", "cgpy.api", "re", "socket")
        assert [
            m for m in modules if m in banned or m.startswith(tuple(b + "." for b in banned))
        ] == []
        assert "cgpy.cli.serve.client" in modules
    finally:
        srv.stop()


def test_the_key_holds_what_changes_a_compile_and_nothing_per_request() -> None:
    from cgpy.cli.serve import key

    base = {"HOME": "/home/u", "CGPY_CACHE_DIR": "/c", "PATH": "/bin", "LANG": "C.UTF-8"}
    same = key.key_text(base)
    for name, value in (("CGPY_DEBUG", "1"), ("COLUMNS", "40"), ("PATH", "/usr/bin"),
                        ("CGPY_NO_SERVER", ""), ("CGPY_SERVER", "auto"),
                        ("CGPY_SERVER_WAIT", "9")):  # fmt: skip
        assert key.key_text({**base, name: value}) == same, name
    changed = (("CGPY_CACHE_DIR", "/d"), ("LANG", "C"), ("PYTHONHASHSEED", "0"), ("LC_ALL", "C"),
               ("XDG_CACHE_HOME", "/x"), ("CGPY_MAX_IMAGE_PIXELS", "1"))  # fmt: skip
    for name, value in changed:
        other = key.key_text({**base, name: value})
        assert other != same and key.name(other) != key.name(same), name
    # the same name in another process (no per-process hash seed in it)
    script = "import sys; from cgpy.cli.serve import key; print(key.name(sys.stdin.read()))"
    proc = subprocess.run(
        [sys.executable, "-c", script], input=same,
        capture_output=True, text=True, env=fresh_env(ROOT / "unused-cache"), check=True,
    )  # fmt: skip
    assert proc.stdout.strip() == key.name(same)


def test_the_folder_checks(tmp_path: Path) -> None:
    from cgpy.cli.serve import key

    good = tmp_path / "good"
    good.mkdir(mode=0o700)
    os.chmod(good, 0o700)
    assert key.folder_refusal(str(good)) is None
    os.chmod(good, 0o770)
    assert "open to other users" in (key.folder_refusal(str(good)) or "")
    (tmp_path / "file").write_text("")
    assert "not a folder" in (key.folder_refusal(str(tmp_path / "file")) or "")
    assert key.folder_refusal(str(tmp_path / "missing")) is not None
    assert key.runtime_folder({"CGPY_RUNTIME_DIR": "/r", "XDG_RUNTIME_DIR": "/x"}) == "/r"
    assert key.runtime_folder({"XDG_RUNTIME_DIR": "/x"}) == "/x/cgpy"


@pytest.mark.parametrize("where", ["full", "closed"])
def test_an_unwritable_standard_output_is_the_same_error(server: Server, where: str) -> None:
    if where == "full" and not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full on this system to fill")
    results = []
    for served in (True, False):
        env = dict(server.env)
        if not served:
            env["CGPY_NO_SERVER"] = "1"
        before = server.compiles()
        with open("/dev/full" if where == "full" else os.devnull, "w") as sink:
            proc = subprocess.run(
                [*server.python, "-m", "cgpy.cli.main", "compile", str(PROGRAMS[0])],
                stdout=sink, stderr=subprocess.PIPE, env=env, cwd=server.root, timeout=TIMEOUT,
                preexec_fn=(lambda: os.close(1)) if where == "closed" else None,
            )  # fmt: skip
        # a closed descriptor is not handed over (the client's socket would take its number)
        assert server.compiles() == (before or 0) + (served and where == "full")
        results.append((proc.returncode, proc.stderr))
    reason = "No space left on device" if where == "full" else "it is closed"
    assert (
        results[0]
        == results[1]
        == (1, f"cgpy: error: cannot write to standard output: {reason}\n".encode())
    )


def test_an_ignored_ctrl_c_stays_ignored(server: Server) -> None:
    """Started with SIGINT ignored (``nohup``, a background job), the command ignores a
    Ctrl-C through the server as in process: it ends when its list ends, as if none came."""

    def ignore() -> None:
        signal.signal(signal.SIGINT, signal.SIG_IGN)

    results = []
    for served in (True, False):
        if served:
            proc, reader = _busy_worker(server, ignore)
        else:
            proc = subprocess.Popen(
                [*server.python, "-m", "cgpy.cli.main", "compile", "-", "--out-dir",
                 str(server.root / "o")],
                stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                env={**server.env, "CGPY_NO_SERVER": "1"}, cwd=server.root, preexec_fn=ignore,
            )  # fmt: skip
            reader = proc.pid
        _wait_reading_a_pipe(reader)
        proc.send_signal(signal.SIGINT)
        time.sleep(0.3)
        assert proc.poll() is None, "the ignored Ctrl-C ended it"
        assert proc.stdin is not None
        proc.stdin.write(str(PROGRAMS[0]).encode() + b"\n")
        proc.stdin.close()
        out, err = _finish(proc)
        results.append((proc.returncode, out, err))
    assert results[0] == results[1]
    assert results[0][0] == 0, results[0]
