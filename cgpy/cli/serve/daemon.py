"""The compile server's process: warm once, then fork a worker per request.

``start`` detaches a daemon (two forks and ``setsid``; stdin and stdout on /dev/null, stderr on
a log file beside the socket) and returns once it listens.  The daemon imports the compile path
and warms it (compiles of small vertex and fragment programs through ``cli.main.main``, so the
parser tables, the dataclass methods, the intrinsics' overloads and every lazy import of a
compile are done), records its code (``freshness.Snapshot``: the files and folders of the cgpy
package, the grammar, the other modules it loaded), freezes what it made (``gc.freeze``: the
workers' forks then share it), binds the socket under a temporary name and renames it into
place (replacing a dead server's file).

It keeps two **spare** workers forked in advance, waiting on the socket, so no fork is on a
request's latency; each warms its copy of the server's pages with one more compile of each
warming program while no request is being served (``Worker.wait``), and while one warms the
other is there to accept.  The spare that accepts a connection checks the peer's uid
(``SO_PEERCRED``), the request's key and the recorded code; on a change it answers ``stale``
and tells the server, which exits (the client compiles in process).  Otherwise it tells the
server (which forks another spare), answers with its pid, takes the client's folder, umask,
environment and argv, and waits for the client's go, which brings its fds 0-2: a client that
got no answer in time (a stopped or swamped server) has closed the connection instead and
compiles in process, and the worker then ends without running or writing anything.  With the
go it runs ``cli.main.main`` as the ``cgpy`` command would, sends ``exit N`` and ends with
``os._exit``.
The server reaps its children, exits after ``idle_timeout`` seconds without a compile or on
``stop``, and removes its socket (if it is still its own) and lock on the way out.

Notes from a worker to the server, on a pipe: ``t`` (took a compile), ``u`` (its client gave
up waiting before the go: no compile), ``s`` (stale), ``q`` (asked to stop), each with the
worker's pid.
"""

from __future__ import annotations

import atexit
import gc
import io
import marshal
import mmap
import os
import select
import signal
import socket
import struct
import sys
import time
from typing import Any, NoReturn, Protocol

from cgpy.cli import stdout_errors
from cgpy.cli.serve import client, key
from cgpy.cli.serve.freshness import Snapshot


class Command(Protocol):
    """``cli.main.main``, which the server runs for each request (handed in: this module is
    imported by the command line's modules, so it does not import them)."""

    def __call__(self, argv: list[str] | None = ..., *, resume_gc: bool = ...) -> int: ...


#: the idle timeout of a server started by ``CGPY_SERVER=auto``, and ``start``'s default
DEFAULT_IDLE_TIMEOUT_S = 900.0

#: a small program of each stage, compiled with its GLSL to warm the compile path
_WARM_FRAGMENT = """
uniform sampler2D tex;
struct Light { float3 dir; float4 color; };
float4 main(float2 uv : TEXCOORD0, float3 n : TEXCOORD1, uniform Light light,
            uniform float4x4 m, uniform float k) : COLOR
{
    float4 c = tex2D(tex, uv) * light.color;
    float d = saturate(dot(normalize(n), -light.dir));
    for (int i = 0; i < 2; i++) { c.rgb += pow(d, k) * 0.5; }
    return lerp(c, mul(m, float4(n, 1)), step(0.5, uv.x)) + float4(sin(uv.x), cos(uv.y), 0, 1);
}
"""
_WARM_VERTEX = """
void main(float4 position : POSITION, float3 normal : NORMAL, float2 uv : TEXCOORD0,
          uniform float4x4 modelViewProj,
          out float4 oPosition : POSITION, out float2 oUv : TEXCOORD0, out float3 oN : TEXCOORD1)
{
    oPosition = mul(modelViewProj, position);
    oUv = uv;
    oN = normalize(normal);
}
"""
_WARM = (("fragment", _WARM_FRAGMENT), ("vertex", _WARM_VERTEX))


class Paths:
    """The socket, lock and log files of the server for one key."""

    def __init__(self, folder: str, text: str) -> None:
        base = os.path.join(folder, key.name(text))
        self.folder = folder
        self.socket = key.socket_file(folder, text)
        self.lock = base + ".lock"
        self.log = base + ".log"


# ------------------------------------------------------------------------------------ start


def start(folder: str, text: str, idle_timeout: float, command: Command) -> tuple[int | None, str]:
    """Start a server for ``text`` in ``folder`` (made and checked by the caller) that runs
    ``command`` (``cli.main.main``) for each request; (its pid, "") once it listens, or (None,
    why it did not start)."""
    paths = Paths(folder, text)
    ready_r, ready_w = os.pipe()
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:  # the first child: a new session, then the daemon as its child
        os.close(ready_r)
        try:
            os.setsid()
            if os.fork() == 0:
                _daemon(paths, text, idle_timeout, command, ready_w)  # never returns
        finally:
            os._exit(0)
    os.close(ready_w)
    os.waitpid(pid, 0)
    answer = b""
    while chunk := os.read(ready_r, 4096):
        answer += chunk
    os.close(ready_r)
    words = answer.decode(errors="replace").split(maxsplit=1)
    if words and words[0] == "ready":
        return int(words[1]), ""
    if words and words[0] == "busy":
        return None, "another compile server of this installation is starting or running"
    return None, _log_tail(paths.log) or "the server ended before it listened"


def _log_tail(path: str) -> str:
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            lines = f.read().splitlines()
    except OSError:
        return ""
    return "; ".join(line for line in lines[-3:] if line.strip())


def _daemon(
    paths: Paths, text: str, idle_timeout: float, command: Command, ready_w: int
) -> NoReturn:
    code = 1
    gc.enable()  # started by CGPY_SERVER=auto from a compile that paused it
    try:
        _detach(paths, keep=ready_w)
        lock = _lock(paths)
        if lock is None:
            os.write(ready_w, b"busy\n")
            os._exit(0)
        server = Server(paths, text, idle_timeout, command)
        try:
            server.warm()
            server.listen()
            os.write(ready_w, f"ready {os.getpid()}\n".encode())
            os.close(ready_w)
            server.loop()
        finally:
            server.remove_scratch()
        code = 0
    except BaseException as e:  # noqa: BLE001 - the daemon's last word goes to its log
        print(f"cgpy server {os.getpid()}: {type(e).__name__}: {e}", file=sys.stderr)
    finally:
        sys.stderr.flush()
        os._exit(code)


def _detach(paths: Paths, keep: int) -> None:
    # a fork keeps every fd of the `start` process: one left open (a caller's pipe) would
    # keep that caller waiting for its end as long as the server lives
    for name in os.listdir("/proc/self/fd") if os.path.isdir("/proc/self/fd") else ():
        fd = int(name)
        if fd > 2 and fd != keep:
            try:
                os.close(fd)
            except OSError:  # the listing's own fd, already closed
                pass
    null = os.open(os.devnull, os.O_RDWR)
    log = os.open(paths.log, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o600)
    os.dup2(null, 0)
    os.dup2(null, 1)
    os.dup2(log, 2)
    os.close(null)
    os.close(log)
    os.chdir("/")
    os.umask(0o077)


def _lock(paths: Paths) -> int | None:
    """The server's lock (held until it exits), or None where another server holds it."""
    import fcntl

    fd = os.open(paths.lock, os.O_RDWR | os.O_CREAT, 0o600)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        return None
    return fd


# ----------------------------------------------------------------------------------- server


#: the spares kept waiting: one warmed while the next warms
SPARES = 2
#: a worker's note to the server: what (``t`` took a compile, ``u`` untaken after all, ``s``
#: stale, ``q`` stop), its pid
_NOTE = struct.Struct("=ci")


def _forget(spares: dict[int, int], pid: int) -> None:
    go_w = spares.pop(pid, -1)
    if go_w >= 0:
        os.close(go_w)


class Server:
    """The daemon's state: its socket, its files' signatures, its count of compiles."""

    def __init__(self, paths: Paths, text: str, idle_timeout: float, command: Command) -> None:
        self.command = command
        self.paths = paths
        self.text = text
        self.idle_timeout = idle_timeout
        self.started = time.time()
        # the count of compiles taken, in memory the spares share (they answer `status`)
        self.count = memoryview(mmap.mmap(-1, 8)).cast("q")
        self.code: Snapshot | None = None  # recorded once warm
        self.listener: socket.socket | None = None
        self.inode = 0
        self.scratch = os.path.join(paths.folder, f"warm-{os.getpid()}")

    def warm(self) -> None:
        """Import and run the compile path twice for each stage, then freeze the survivors."""
        from cgpy.cli import batch  # noqa: F401 - a batch's module, imported once here
        from cgpy.core import regex

        os.makedirs(self.scratch, exist_ok=True)
        for stage, text in _WARM:
            with open(os.path.join(self.scratch, f"{stage}.cg"), "w", encoding="utf-8") as f:
                f.write(text)
        for _ in range(2):
            self.warm_compiles()
        regex.save()  # what a `cgpy compile` process would leave for the next one
        atexit._run_exitfuncs()  # and what its exit runs (the code cache's save): it never exits so
        self.code = Snapshot.record()
        gc.collect()
        gc.freeze()

    def warm_compiles(self) -> None:
        """``cgpy compile`` of each warming program (its output written, then removed)."""
        for stage, _ in _WARM:
            source = os.path.join(self.scratch, f"{stage}.cg")
            out = os.path.join(self.scratch, f"{stage}-{os.getpid()}.glsl")
            code = self.command(["compile", source, "-o", out])
            os.unlink(out)
            if code != 0:
                raise RuntimeError(f"the warming compile of a {stage} program failed")

    def remove_scratch(self) -> None:
        if os.path.isdir(self.scratch):
            for name in os.listdir(self.scratch):
                os.unlink(os.path.join(self.scratch, name))
            os.rmdir(self.scratch)

    def listen(self) -> None:
        """Bind under a temporary name, then rename over the socket's (a dead server's file
        is replaced; a live one's lock kept this process from getting here)."""
        listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        temporary = f"{self.paths.socket}.{os.getpid()}"
        listener.bind(temporary)
        listener.listen(64)
        listener.setblocking(False)
        os.rename(temporary, self.paths.socket)
        self.inode = os.stat(self.paths.socket).st_ino
        self.listener = listener

    def loop(self) -> None:
        """Fork spares, count and reap workers, until idle, stale or stopped.

        ``SPARES`` spares wait, so that one warmed is there while the next warms.  A new spare
        is told to warm its pages (``Worker.wait``) only once no worker is compiling: its
        warming compiles would otherwise take the CPU from the request being served (2 cores:
        a served compile took 10-20 ms more while the next spare warmed)."""
        notify_r, notify_w = os.pipe()
        quit_r, quit_w = os.pipe()
        wake_r, wake_w = os.pipe()
        os.set_blocking(wake_w, False)
        signal.set_wakeup_fd(wake_w)
        signal.signal(signal.SIGCHLD, lambda signum, frame: None)
        signal.signal(signal.SIGTERM, lambda signum, frame: None)  # `stop`'s fallback: wakes
        pipes = (notify_r, notify_w, quit_r, quit_w, wake_r, wake_w)
        spares: dict[int, int] = {}  # pid: the fd of its "warm now" pipe (-1 once told)
        busy = 0  # workers compiling
        last = time.monotonic()
        stopping = False
        pending = b""
        while not stopping:
            while len(spares) < SPARES:
                pid, go_w = self._fork_spare(pipes, [fd for fd in spares.values() if fd >= 0])
                spares[pid] = go_w
            if not busy:
                for pid, go_w in spares.items():
                    if go_w >= 0:
                        try:
                            os.write(go_w, b"g")
                        except BrokenPipeError:
                            # it took a request (and closed its end) since the last notes
                            # were read: its "t" is on the way.  Uncaught, this ended the
                            # server within a few back-to-back compiles
                            pass
                        os.close(go_w)
                        spares[pid] = -1
            left = self.idle_timeout - (time.monotonic() - last)
            if left <= 0:
                break
            ready, _, _ = select.select([notify_r, wake_r], [], [], left)
            if wake_r in ready:
                woke = os.read(wake_r, 64)
                stopping = signal.SIGTERM in woke
            if notify_r in ready:
                pending += os.read(notify_r, 4096)
                while len(pending) >= _NOTE.size:
                    kind, pid = _NOTE.unpack(pending[: _NOTE.size])
                    pending = pending[_NOTE.size :]
                    if kind == b"t":  # took a compile: a worker now
                        self.count[0] += 1
                        busy += 1
                        last = time.monotonic()
                        _forget(spares, pid)
                    elif kind == b"u":  # its client gave up before the go: not a compile
                        self.count[0] -= 1
                    else:  # stale, or asked to stop
                        stopping = True
            for pid in self._reap():
                if pid in spares:  # it ended without a request (killed): fork another
                    _forget(spares, pid)
                else:
                    busy = max(0, busy - 1)
        self._shut_down(quit_w)

    def _fork_spare(self, pipes: tuple[int, ...], others: list[int]) -> tuple[int, int]:
        """A new spare's pid and the pipe that tells it to warm (``others``: the other
        spares' pipes, which it closes)."""
        go_r, go_w = os.pipe()
        pid = os.fork()
        if pid:
            os.close(go_r)
            return pid, go_w
        notify_r, notify_w, quit_r, quit_w, wake_r, wake_w = pipes
        signal.set_wakeup_fd(-1)
        for signum in (signal.SIGCHLD, signal.SIGTERM):
            signal.signal(signum, signal.SIG_DFL)
        for fd in (notify_r, quit_w, wake_r, wake_w, go_w, *others):
            os.close(fd)
        try:
            Worker(self, notify_w, quit_r, go_r).wait()
        except BaseException as e:  # noqa: BLE001
            print(f"cgpy server worker {os.getpid()}: {type(e).__name__}: {e}", file=sys.stderr)
        os._exit(0)

    def _reap(self) -> list[int]:
        """Reap ended children; their pids."""
        ended: list[int] = []
        while True:
            try:
                pid, _ = os.waitpid(-1, os.WNOHANG)
            except ChildProcessError:
                return ended
            if pid == 0:
                return ended
            ended.append(pid)

    def _shut_down(self, quit_w: int) -> None:
        try:
            if os.stat(self.paths.socket).st_ino == self.inode:
                os.unlink(self.paths.socket)
        except OSError:
            pass
        os.close(quit_w)  # the spare takes what is queued, then sees the end and exits
        while True:  # wait for the workers still compiling
            try:
                os.waitpid(-1, 0)
            except ChildProcessError:
                break
            except InterruptedError:
                continue
        os.unlink(self.paths.lock)


# ----------------------------------------------------------------------------------- worker


class Worker:
    """A forked spare: waits for one connection and serves it."""

    def __init__(self, server: Server, notify_w: int, quit_r: int, go_r: int) -> None:
        self.server = server
        self.notify_w = notify_w
        self.quit_r = quit_r
        self.go_r = go_r
        assert server.listener is not None
        self.listener = server.listener

    def wait(self) -> None:
        """Serve control requests until a compile (which ends the process) or the end.

        Told by the server that no worker is compiling, the spare compiles the warming
        programs once more: a fork shares the server's memory until a page is written, and a
        compile writes to most of what it touches (reference counts), so the first compile in
        a fresh fork spent ~20 ms copying pages (30 against 6 ms on the 2-core VM); this one
        copies them (and the staleness check's) before a request is there."""
        waiting = [self.listener.fileno(), self.quit_r, self.go_r]
        while True:
            ready, _, _ = select.select(waiting, [], [])
            if self.listener.fileno() in ready:
                try:
                    conn, _ = self.listener.accept()
                except BlockingIOError:
                    continue
                self.serve(conn)  # returns only for a request that was not a compile
            elif self.quit_r in ready:
                return
            elif self.go_r in ready:
                waiting.remove(self.go_r)  # once (or the server is gone: its end)
                if os.read(self.go_r, 1):
                    self.server.warm_compiles()
                    self.stale()

    def stale(self) -> str | None:
        """The first file or folder of the server's code that changed since it warmed."""
        code = self.server.code
        return None if code is None else code.first_change()

    def note(self, kind: bytes) -> None:
        os.write(self.notify_w, _NOTE.pack(kind, os.getpid()))

    def serve(self, conn: socket.socket) -> None:
        conn.setblocking(True)
        fds: list[int] = []
        try:
            creds = conn.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED, struct.calcsize("3i"))
            if struct.unpack("3i", creds)[1] != os.getuid():
                return  # another user's process: no answer
            fields, fds = _receive(conn)
            if fields is None:
                return
            if fields[0] != key.PROTOCOL or fields[2] != self.server.text:
                conn.sendall(b"stale settings or version\n")
                return
            kind = fields[1]
            if kind == "status":
                s = self.server
                conn.sendall(
                    f"status {os.getppid()} {s.started:.0f} {s.count[0]} "
                    f"{s.idle_timeout:g}\n".encode()
                )
            elif kind == "stop":
                self.note(b"q")
                conn.sendall(f"stopping {os.getppid()}\n".encode())
                os._exit(0)
            elif kind == "compile" and not fds:  # they come with the go
                changed = self.stale()
                if changed is not None:
                    self.note(b"s")
                    conn.sendall(f"stale {changed}\n".encode())
                    os._exit(0)
                self.compile(conn, *fields[3:7])  # never returns
        except (BrokenPipeError, ConnectionResetError):
            pass  # a client that gave up waiting (``client.first_answer_wait``): not an error
        except OSError as e:
            print(f"cgpy server worker {os.getpid()}: {e}", file=sys.stderr)
        finally:
            for fd in fds:
                os.close(fd)
            conn.close()

    def compile(
        self,
        conn: socket.socket,
        argv: list[str],
        cwd: str,
        umask: int,
        environ: dict[bytes, bytes],
    ) -> NoReturn:
        """Become the client's process, run its command, report the status, end."""
        try:
            os.chdir(cwd)
        except OSError:
            conn.sendall(b"stale cannot enter the current folder\n")
            os._exit(0)
        self.note(b"t")
        signal.signal(signal.SIGINT, signal.default_int_handler)
        signal.signal(signal.SIGHUP, signal.SIG_DFL)
        try:
            conn.sendall(f"pid {os.getpid()}\n".encode())
        except OSError:  # the client gave up waiting (``client.first_answer_wait``)
            self.abandon()
        for fd in (self.quit_r, self.go_r):
            os.close(fd)
        self.listener.close()
        for stream in (sys.stdout, sys.stderr):  # what the server left buffered stays its own
            stream.flush()
        os.umask(umask)
        os.environ.clear()
        os.environb.update(environ)
        sys.argv = list(argv)
        # the client's go, with its fds 0-2: it got the pid in time and runs nothing itself.
        # Without it (it gave up waiting and compiles in process) this worker ends, having
        # run and written nothing
        try:
            go, fds = _receive_fds(conn, len(client.GO))
        except OSError:
            go, fds = b"", []
        if go != client.GO or len(fds) != 3:
            for fd in fds:
                os.close(fd)
            self.abandon()
        for target, fd in enumerate(fds):
            os.dup2(fd, target)
            os.close(fd)
        os.close(self.notify_w)
        _new_stdio()
        code = _run_command(self.server.command, argv[1:])
        try:
            conn.sendall(f"exit {code}\n".encode())
        finally:
            os._exit(0)

    def abandon(self) -> NoReturn:
        """End a request whose client stopped waiting before its go: nothing was run or
        written; the server takes it off its count of compiles."""
        self.note(b"u")
        os._exit(0)


def _receive_fds(conn: socket.socket, size: int) -> tuple[bytes, list[int]]:
    """``size`` bytes (fewer at the connection's end) and the fds that came with them."""
    fds: list[int] = []
    got = b""
    space = socket.CMSG_SPACE(3 * struct.calcsize("i"))
    while len(got) < size:
        data, ancillary, _, _ = conn.recvmsg(size - len(got), space)
        for level, kind, blob in ancillary:
            if level == socket.SOL_SOCKET and kind == socket.SCM_RIGHTS:
                usable = len(blob) - len(blob) % 4
                fds.extend(struct.unpack(f"{usable // 4}i", blob[:usable]))
        if not data:
            break
        got += data
    return got, fds


def _receive(conn: socket.socket) -> tuple[tuple[Any, ...] | None, list[int]]:
    """The request's fields and any fds that came with it (none should: they come with the
    go); (None, fds) for a bad request."""
    head, fds = _receive_fds(conn, 8)
    if head[:4] != client.MAGIC or len(head) < 8:
        return None, fds
    size = int.from_bytes(head[4:8], "big")
    payload = bytearray()
    while len(payload) < size:
        chunk = conn.recv(min(size - len(payload), 1 << 20))
        if not chunk:
            return None, fds
        payload += chunk
    try:
        fields = marshal.loads(bytes(payload))
    except (EOFError, ValueError, TypeError):
        return None, fds
    if not isinstance(fields, tuple) or len(fields) < 3:
        return None, fds
    return fields, fds


def _new_stdio() -> None:
    """sys.stdin/stdout/stderr over the client's fds, made as the interpreter makes them on
    POSIX (``create_stdio``): the server's encoding and errors (the key's locale), no newline
    translation (``newline="\\n"``: a CRLF list on stdin keeps its CRs, as in process); with
    buffered stdio, line buffering for a terminal and for stderr; without (PYTHONUNBUFFERED,
    keyed: the server's streams tell), write-through and no buffer for stdout and stderr."""
    buffered_stdio = not getattr(sys.stdout, "write_through", False)
    for fd, name in ((0, "stdin"), (1, "stdout"), (2, "stderr")):
        old = getattr(sys, name)
        encoding = getattr(old, "encoding", None) or "utf-8"
        errors = getattr(old, "errors", None) or "strict"
        raw = io.FileIO(fd, "r" if fd == 0 else "w", closefd=False)
        binary: io.FileIO | io.BufferedReader | io.BufferedWriter = raw
        if fd == 0:
            binary = io.BufferedReader(raw)
        elif buffered_stdio:
            binary = io.BufferedWriter(raw)
        stream = io.TextIOWrapper(
            binary,  # a FileIO is what CPython wraps unbuffered
            encoding=encoding,
            errors=errors,
            newline="\n",
            line_buffering=buffered_stdio and (fd == 2 or raw.isatty()),
            write_through=not buffered_stdio,
        )
        setattr(sys, name, stream)
        setattr(sys, f"__{name}__", stream)  # typeshed marks them final; here they are not


def _run_command(command: Command, words: list[str]) -> int:
    """What ``cli.main.console`` does with ``words``: its exit status.  Not ``regex.save``:
    the server saved what the warming compiles made, and a worker's save re-read, re-made
    and re-wrote the file for patterns it had from the server (~6 ms a request)."""
    gc.disable()
    try:
        code = _exit_status(command(words, resume_gc=True))
    except SystemExit as e:  # argparse's --help, --version and usage errors
        code = _exit_status(e.code)
    code = stdout_errors.settle(code)  # as ``cli/finish`` ends a process: then its atexit
    atexit._run_exitfuncs()
    try:
        sys.stderr.flush()
    except OSError:
        pass  # nowhere left to say it
    return code


def _exit_status(code: object) -> int:
    """The process status ``sys.exit(code)`` gives (a text is printed, as Python does)."""
    if code is None:
        return 0
    if isinstance(code, int):
        return code & 0xFF
    print(code, file=sys.stderr)
    return 1


def start_in_background(command: Command) -> None:
    """Start this installation's server without waiting for it (``CGPY_SERVER=auto``): a
    forked child, its stdio on /dev/null at once (a caller reading this process's output
    sees its end when this process exits), runs ``start``.  Nothing where the folder is
    unsafe; the server's lock makes concurrent tries start one."""
    if sys.platform != "linux" or not hasattr(os, "fork"):
        return
    folder = key.runtime_folder()
    if folder is None:
        return
    try:
        os.makedirs(folder, mode=0o700, exist_ok=True)
    except OSError:
        return
    if key.folder_refusal(folder) is not None:
        return
    sys.stdout.flush()
    sys.stderr.flush()
    if os.fork():
        return
    try:
        null = os.open(os.devnull, os.O_RDWR)
        for fd in (0, 1, 2):
            os.dup2(null, fd)
        start(folder, key.key_text(), DEFAULT_IDLE_TIMEOUT_S, command)
    finally:
        os._exit(0)
