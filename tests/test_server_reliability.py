"""The compile server's reliability (``cli/serve``): old code noticed, silence bounded.

* A server whose code changed in a way no file's (mtime, size) shows (a module or folder
  added, a file replaced keeping its time and size, a dependency it loaded) answers "stale"
  and exits; the command compiles in process, with the new code.  Editors' leftovers and
  ``__pycache__`` do not make it stale.
* A server that accepts connections but never answers (stopped: SIGSTOP) costs the command a
  bounded wait (``CGPY_SERVER_WAIT``), after which it runs in process with the same output;
  the request it left queued never runs or writes anything, even once the server goes on;
  ``cgpy server status`` says it does not answer.

Real processes, each server in a temporary runtime folder (``helpers/compile_server``).
"""

from __future__ import annotations

import os
import select
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from helpers.compile_server import Server, alive, children, package_copy, server_importing
from project_paths import ROOT

from cgpy.cli.serve import client, daemon, freshness

pytestmark = pytest.mark.skipif(
    sys.platform != "linux", reason="the compile server is Linux only (AF_UNIX, SCM_RIGHTS)"
)

PROGRAM = ROOT / "shaders_cg" / "lab5" / "task4_fragment.cg"
#: the bounded wait the tests give a client (seconds), short to keep them quick
WAIT = "0.5"
#: at most this long for a command that must not wait for a silent server (not a timing
#: check: today's main waited forever, and subprocess's timeout turns that into a failure)
NO_HANG_S = 60


# ------------------------------------------------------------------------------ staleness


def _served_then(srv: Server, change: Callable[[], None]) -> bool:
    """Start ``srv``, compile once through it, make ``change``, compile again (its output
    asserted equal to the first's): whether the server was left running and serving (False:
    it answered "stale" and ended)."""
    srv.start()
    first = srv.cgpy("compile", str(PROGRAM))
    assert first.returncode == 0 and srv.compiles() == 1, first.stderr
    pid = srv.pid()
    assert pid is not None
    change()
    again = srv.cgpy("compile", str(PROGRAM))
    assert (again.returncode, again.stdout, again.stderr) == (0, first.stdout, first.stderr)
    deadline = time.monotonic() + 10
    while alive(pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    if alive(pid):
        assert srv.compiles() == 2, "a live server that did not serve the second compile"
        return True
    assert srv.pid() is None
    return False


@pytest.fixture(scope="module")
def shared_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One cache folder for the servers of the trees (its parse tables built once)."""
    return tmp_path_factory.mktemp("cache")


def _add_module(tree: Path) -> None:
    (tree / "cgpy" / "backends" / "glsl" / "added.py").write_text('"""New."""\n')


def _add_folder(tree: Path) -> None:
    (tree / "cgpy" / "backends" / "added").mkdir()  # a namespace package, importable


def _replace_keeping_time_and_size(tree: Path) -> None:
    """What ``cp -p`` or ``tar`` of another version can leave: the same mtime and size."""
    path = tree / "cgpy" / "backends" / "glsl" / "writer.py"
    before = path.stat()
    text = path.read_text()
    at = text.index('"""') + 3
    path.write_text(text[:at] + text[at].swapcase() + text[at + 1 :])
    os.utime(path, ns=(before.st_atime_ns, before.st_mtime_ns))
    after = path.stat()
    assert (after.st_mtime_ns, after.st_size) == (before.st_mtime_ns, before.st_size)


@pytest.mark.parametrize(
    "change",
    [_add_module, _add_folder, _replace_keeping_time_and_size],
    ids=["module-added", "folder-added", "replaced-same-time-and-size"],
)
def test_a_change_no_files_time_and_size_show_makes_the_server_stale(
    tmp_path: Path, shared_cache: Path, change: Callable[[Path], None]
) -> None:
    tree = package_copy(tmp_path)
    srv = server_importing(tmp_path, tree, cache=shared_cache)
    try:
        running = _served_then(srv, lambda: change(tree))
        assert not running, "the server answered with the code it had before the change"
    finally:
        srv.stop()


def test_editor_leftovers_and_pycache_leave_the_server_fresh(
    tmp_path: Path, shared_cache: Path
) -> None:
    tree = package_copy(tmp_path)
    glsl = tree / "cgpy" / "backends" / "glsl"

    def leftovers() -> None:
        (glsl / ".writer.py.swp").write_text("")
        (glsl / "writer.py~").write_text("")
        (tree / "cgpy" / "tools" / "bench" / "probes" / "__pycache__").mkdir()

    srv = server_importing(tmp_path, tree, cache=shared_cache)
    try:
        running = _served_then(srv, leftovers)
        assert running
    finally:
        srv.stop()


def test_a_dependency_the_server_loaded_changing_makes_it_stale(tmp_path: Path) -> None:
    """Lark, copied before the installed one on the import path: a server of an empty cache
    builds its parse tables with it (so holds it in memory); rewriting a module of it, as an
    upgrade does, makes the server stale."""
    import lark

    deps = tmp_path / "deps"
    shutil.copytree(
        Path(lark.__file__).parent, deps / "lark", ignore=shutil.ignore_patterns("__pycache__")
    )
    srv = server_importing(tmp_path, ROOT, deps)  # its own, empty cache: the tables are built
    probe = "import lark; print(lark.__file__)"
    where = subprocess.run(
        [sys.executable, "-c", probe], env=srv.env, capture_output=True, text=True, check=True
    ).stdout
    assert where.startswith(str(deps)), where

    def upgrade() -> None:
        init = deps / "lark" / "__init__.py"
        init.write_text(init.read_text() + "\n# another version\n")

    try:
        running = _served_then(srv, upgrade)
        assert not running, "the server answered with the Lark it had loaded before"
    finally:
        srv.stop()


def test_the_snapshot_sees_names_and_replacements(tmp_path: Path) -> None:
    """``freshness.Snapshot`` itself: an added or removed name, a replaced file, not noise."""
    folder = tmp_path / "pkg"
    folder.mkdir()
    module = folder / "a.py"
    module.write_text("A = 1\n")
    old = time.time_ns() - 60 * 10**9  # not recent: the folder's mtime shortcut is used
    os.utime(folder, ns=(old, old))

    def snap() -> freshness.Snapshot:
        return freshness.Snapshot([str(module)], [str(folder)])

    shot = snap()
    assert shot.folder_times[0] == old and shot.first_change() is None
    (folder / ".a.py.swp").write_text("")
    (folder / "a.py~").write_text("")
    (folder / "__pycache__").mkdir()
    assert shot.first_change() is None  # the folder's mtime moved, its names did not
    (folder / "b.py").write_text("")
    assert shot.first_change() == str(folder)
    (folder / "b.py").unlink()
    assert shot.first_change() is None
    recent = snap()
    assert recent.folder_times == [None]  # changed just now: listed at every check
    (folder / "c").mkdir()
    assert recent.first_change() == str(folder)
    shot = snap()
    st = module.stat()
    module.write_text("B = 1\n")
    os.utime(module, ns=(st.st_atime_ns, st.st_mtime_ns))
    assert shot.first_change() == str(module)
    shot = snap()
    module.unlink()
    assert shot.first_change() == str(module)


def test_the_loaded_files_are_the_dependencies_and_the_interpreter(tmp_path: Path) -> None:
    import json

    (tmp_path / "serve4_probe_module.py").write_text("X = 1\n")
    sys.path.insert(0, str(tmp_path))
    try:
        import serve4_probe_module  # type: ignore[import-not-found]

        found = freshness.loaded_files()
    finally:
        sys.path.remove(str(tmp_path))
        sys.modules.pop("serve4_probe_module", None)
    assert os.path.abspath(serve4_probe_module.__file__) in found
    assert os.path.realpath(sys.executable) in found
    assert json.__file__ not in found  # the standard library: the interpreter's key and stamp
    assert not [f for f in found if f.startswith(os.path.join(str(ROOT / "cgpy"), ""))]


# ------------------------------------------------------------------------------- silence


@pytest.fixture
def silenced(tmp_path: Path) -> Iterator[tuple[Server, Callable[[], list[int]]]]:
    """A server whose clients wait ``WAIT`` s, and a way to stop it and its spares (SIGSTOP):
    their pids.  They go on (SIGCONT) and the server is stopped at the test's end."""
    srv = Server(tmp_path)
    srv.env["CGPY_SERVER_WAIT"] = WAIT
    held: list[int] = []

    def silence() -> list[int]:
        pid = srv.pid()
        assert pid is not None
        pids = [pid, *children(pid)]
        assert len(pids) == 1 + daemon.SPARES, pids
        for p in pids:
            os.kill(p, signal.SIGSTOP)
        held.extend(pids)
        return pids

    try:
        yield srv, silence
    finally:
        for p in held:
            try:
                os.kill(p, signal.SIGCONT)
            except ProcessLookupError:
                pass
        srv.stop()


def _bounded(srv: Server, *args: str) -> tuple[int, bytes, bytes]:
    """``cgpy ARGS`` with its stdout and stderr on pipes: its status and output, failing (not
    hanging) where it does not end, or its pipes stay open after it has, within NO_HANG_S (a
    request left queued with the command's fds would hold them open)."""
    proc = subprocess.Popen(
        [*srv.python, "-m", "cgpy.cli.main", *args],
        stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        env=srv.env, cwd=srv.root,
    )  # fmt: skip
    assert proc.stdout is not None and proc.stderr is not None
    deadline = time.monotonic() + NO_HANG_S
    try:
        code = proc.wait(timeout=NO_HANG_S)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        raise AssertionError(f"cgpy {' '.join(args)} waited on a silent server") from None
    out_fd, err_fd = proc.stdout.fileno(), proc.stderr.fileno()
    got = {out_fd: b"", err_fd: b""}
    open_fds = [out_fd, err_fd]
    while open_fds:
        ready, _, _ = select.select(open_fds, [], [], max(0.0, deadline - time.monotonic()))
        if not ready:
            raise AssertionError(f"cgpy {' '.join(args)} ended, and its pipes stayed open")
        for fd in ready:
            chunk = os.read(fd, 65536)
            got[fd] += chunk
            if not chunk:
                open_fds.remove(fd)
    proc.stdout.close()
    proc.stderr.close()
    return code, got[out_fd], got[err_fd]


def _go_on(pids: list[int]) -> None:
    for p in pids:
        os.kill(p, signal.SIGCONT)


def _settled(srv: Server, pid: int) -> None:
    """Until the server answers again and only its spares are left (the workers that found
    their client gone have ended)."""
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        if srv.compiles() is not None:
            kids = children(pid)
            if len(kids) == daemon.SPARES and all(map(alive, kids)):
                return
        time.sleep(0.1)
    raise AssertionError("the server did not settle after it went on")


def test_a_stopped_server_costs_a_bounded_wait_then_runs_in_process(
    silenced: tuple[Server, Callable[[], list[int]]],
) -> None:
    srv, silence = silenced
    own = srv.cgpy("compile", str(PROGRAM), served=False)
    assert own.returncode == 0 and b"void main()" in own.stdout
    srv.start()
    assert srv.cgpy("compile", str(PROGRAM)).stdout == own.stdout and srv.compiles() == 1
    pids = silence()
    # to stdout (a pipe: it must see its end once the command has ended) and to a file
    assert _bounded(srv, "compile", str(PROGRAM)) == (0, own.stdout, b"")
    out = srv.root / "t4.glsl"
    assert _bounded(srv, "compile", str(PROGRAM), "-o", str(out)) == (0, b"", b"")
    assert out.read_bytes() == own.stdout
    out.unlink()
    _go_on(pids)  # the queued requests are accepted now, their clients long gone
    _settled(srv, pids[0])
    assert not out.exists(), "the unanswered request ran after all"
    assert srv.compiles() == 1  # not counted as compiles
    log = (srv.root / "run").glob("*.log")
    assert [p.read_text() for p in log] == [""]
    again = srv.cgpy("compile", str(PROGRAM))  # and it serves as before
    assert again.stdout == own.stdout and srv.compiles() == 2


def test_a_stopped_server_is_reported_by_status(
    silenced: tuple[Server, Callable[[], list[int]]],
) -> None:
    srv, silence = silenced
    srv.start()
    pids = silence()
    for action in ("status", "start", "stop"):
        code, _, err = _bounded(srv, "server", action)
        assert code == 1, (action, code, err)
        said = f"cgpy: error: the compile server (pid {pids[0]}, socket ".encode()
        assert err.startswith(said) and b"does not answer" in err, err
    _go_on(pids)
    _settled(srv, pids[0])
    assert srv.control("status").returncode == 0


def _waits_on_a_socket(pid: int) -> bool:
    """Whether ``pid`` has a socket open and sleeps in poll (a socket's timed wait)."""
    try:
        with open(f"/proc/{pid}/wchan") as f:
            if "poll" not in f.read():
                return False
        fds = os.listdir(f"/proc/{pid}/fd")
        return any(os.readlink(f"/proc/{pid}/fd/{fd}").startswith("socket:") for fd in fds)
    except OSError:
        return False


def test_a_ctrl_c_in_the_wait_interrupts_the_command(
    silenced: tuple[Server, Callable[[], list[int]]],
) -> None:
    """Ctrl-C while the command waits for a silent server: ``cgpy: interrupted``, 130, as a
    Ctrl-C of the in-process command (not a traceback, not the rest of the wait)."""
    srv, silence = silenced
    srv.start()
    silence()
    proc = subprocess.Popen(
        [*srv.python, "-m", "cgpy.cli.main", "compile", str(PROGRAM)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=srv.root,
        env={**srv.env, "CGPY_SERVER_WAIT": "600"},
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )  # fmt: skip
    deadline = time.monotonic() + NO_HANG_S
    while not _waits_on_a_socket(proc.pid):
        if time.monotonic() > deadline or proc.poll() is not None:
            proc.kill()
            proc.communicate()
            raise AssertionError("the command never waited for the server's answer")
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    try:
        out, err = proc.communicate(timeout=NO_HANG_S)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        raise AssertionError("the Ctrl-C did not end the wait") from None
    assert (proc.returncode, out, err) == (130, b"", b"cgpy: interrupted\n")


_BACK_TO_BACK = """
import os, sys
from cgpy.cli.serve import client
argv = ["cgpy", "compile", sys.argv[1], "-o", os.devnull]
print(*(client.handoff(argv) for _ in range(int(sys.argv[2]))))
"""


def test_back_to_back_compiles_keep_the_server(tmp_path: Path) -> None:
    """Requests one after another as fast as a client can send them (a build's sequence of
    compiles, without the interpreter's start between): each served, the server alive after
    them.  The server used to end with a BrokenPipeError when it told a spare to warm just
    as the spare took a request."""
    srv = Server(tmp_path)
    count = 40
    try:
        srv.start()
        proc = subprocess.run(
            [*srv.python, "-c", _BACK_TO_BACK, str(PROGRAM), str(count)],
            capture_output=True, text=True, env=srv.env, cwd=srv.root, timeout=NO_HANG_S,
        )  # fmt: skip
        assert proc.returncode == 0, proc.stderr
        assert proc.stdout.split() == ["0"] * count
        assert srv.compiles() == count
        assert [p.read_text() for p in (tmp_path / "run").glob("*.log")] == [""]
    finally:
        srv.stop()


def test_the_first_answers_wait() -> None:
    assert client.first_answer_wait({}) == client.FIRST_ANSWER_WAIT_S
    assert client.first_answer_wait({"CGPY_SERVER_WAIT": "0.25"}) == 0.25
    for bad in ("", "soon", "0", "-1", "nan", "inf"):
        assert client.first_answer_wait({"CGPY_SERVER_WAIT": bad}) == client.FIRST_ANSWER_WAIT_S
