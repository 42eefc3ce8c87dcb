"""The client side of the compile server: hand ``cgpy compile ...`` to a warm server.

``handoff(argv)`` connects to the server of this installation (``key``), sends the request
(argv, the current folder, the umask, the environment) and, once a worker has answered with
its pid, the go with the process's fds 0, 1 and 2 (``SCM_RIGHTS``: the worker writes straight
to the user's terminal, pipe or file, and reads ``-`` lists from its stdin), forwards
SIGINT/SIGTERM/SIGHUP to the worker, and returns the worker's exit status.  It returns None,
and the command runs in process, where no server listens (no socket, a refused connection, a
full queue of connections), the folder is unsafe, the server says it is stale (its code or
settings differ from this process's), breaks off before a worker took the request, or gives
no first answer within ``first_answer_wait()`` (2 s: a stopped, wedged or swamped server).  A
worker runs the command only with the go, which the client sends only for a pid it got in
time, so exactly one of them runs it, and an unanswered request holds none of the client's
fds.  A worker that took it and ended without a status is reported as an internal error (70):
the compile is not run a second time, as it may have written files.

This is the first thing ``cgpy compile`` runs, before argparse or any compile module: it imports
``_socket`` (not ``socket``, whose enum conversions cost more than the rest), ``_signal``,
``marshal`` and this package's ``key``; nothing else.
"""

from __future__ import annotations

import marshal
import os
import sys

from cgpy.cli.serve import key

TYPE_CHECKING = False  # typing's, without importing typing
if TYPE_CHECKING:
    from _socket import socket
    from collections.abc import Sequence
    from typing import Any

#: the request's first bytes: magic and the payload's length (4 bytes, big-endian)
MAGIC = b"CGPY"
#: exit status of an internal error (as ``cli.main.main``'s)
INTERNAL_ERROR = 70
#: the signals a client passes on to the worker that runs its command
FORWARDED = ("SIGINT", "SIGTERM", "SIGHUP")
#: how long a client waits for the server's first answer (the worker's pid, or "stale") from
#: its connect, before it compiles in process; ``CGPY_SERVER_WAIT`` (seconds) sets another.
#: Not the compile's time: the wait ends with the pid.  A healthy server answers in ~1 ms
FIRST_ANSWER_WAIT_S = 2.0
#: the client's word to the worker that it got the pid in time (with fds 0-2): run the command
GO = b"g"


def first_answer_wait(environ: dict[str, str] | None = None) -> float:
    """``CGPY_SERVER_WAIT`` where it is a positive number of seconds, else the default."""
    text = (os.environ if environ is None else environ).get("CGPY_SERVER_WAIT", "")
    try:
        wait = float(text)
    except ValueError:
        return FIRST_ANSWER_WAIT_S
    return wait if 0 < wait < 1e9 else FIRST_ANSWER_WAIT_S


def socket_path(environ: dict[str, str] | None = None) -> tuple[str, str] | None:
    """(the socket's path, the key text) of this installation's server, or None where there is
    no runtime folder or it is unsafe (``key.folder_refusal``)."""
    folder = key.runtime_folder(environ)
    if folder is None or key.folder_refusal(folder) is not None:
        return None
    text = key.key_text(environ)
    return key.socket_file(folder, text), text


def encode(fields: tuple[Any, ...]) -> bytes:
    """A request or control message: MAGIC, the length, the marshalled fields."""
    payload = marshal.dumps(fields)
    return MAGIC + len(payload).to_bytes(4, "big") + payload


def connect(path: str, wait: float) -> socket | None:
    """A stream socket connected to ``path``, its operations bounded by ``wait`` seconds
    each; None where nothing listens there or its queue of connections is full."""
    import _socket

    sock = _socket.socket(_socket.AF_UNIX, _socket.SOCK_STREAM)
    sock.settimeout(wait)
    try:
        sock.connect(path)
    # ENOENT, ECONNREFUSED (a dead server's socket file), EACCES, EAGAIN (a full backlog: a
    # Unix socket's connect does not wait for room once it has a timeout)...
    except OSError:
        sock.close()
        return None
    return sock


def read_line(sock: socket, pending: bytearray) -> bytes | None:
    """The next reply line (without its newline), or None at the end of the connection."""
    while b"\n" not in pending:
        chunk = sock.recv(4096)
        if not chunk:
            return None
        pending += chunk
    line, _, rest = bytes(pending).partition(b"\n")
    pending[:] = rest
    return line


def handoff(argv: Sequence[str]) -> int | None:
    """Run ``argv`` (``sys.argv``: the program's name, then its words) in this installation's
    server; its exit status, or None where the command must run in this process."""
    if not hasattr(os, "fork") or sys.platform != "linux":
        return None
    for fd in (0, 1, 2):  # a closed one: the socket would take its number, and be sent as it
        try:
            os.fstat(fd)
        except OSError:
            return None  # in process, which reports a closed standard output as such
    found = socket_path()
    if found is None:
        return None
    path, text = found
    wait = first_answer_wait()
    sock = connect(path, wait)
    if sock is None:
        return None
    try:
        return _converse(sock, text, list(argv), wait)
    finally:
        sock.close()


def _converse(sock: socket, text: str, argv: list[str], wait: float) -> int | None:
    import _socket
    import time  # built in: no file to find

    try:
        cwd = os.getcwd()
    except OSError:  # a removed current folder: the in-process command reports it
        return None
    mask = os.umask(0)
    os.umask(mask)
    request = encode((key.PROTOCOL, "compile", text, argv, cwd, mask, dict(os.environb)))
    fds = b"".join(fd.to_bytes(4, sys.byteorder) for fd in (0, 1, 2))
    # from here on a Ctrl-C is held until the worker's pid is known, then passed on to it
    signals = Forwarder()
    # the request and the first answer within ``wait`` of now: a stopped, wedged or swamped
    # server's kernel queues the connection, and no worker ever takes it
    deadline = time.monotonic() + wait
    pending = bytearray()
    first = None
    try:
        try:
            signals.armed = True  # a signal now ends the wait (``Interrupted``)
            sock.sendall(request)
            sock.settimeout(max(deadline - time.monotonic(), 1e-3))
            first = read_line(sock, pending)
            signals.armed = False  # from here on signals are held until the pid is known
            if first is not None and first.startswith(b"pid "):
                # in time: the go, with fds 0-2, commits the worker to the command and this
                # process to wait for its end, however long it compiles.  A request left
                # unanswered holds no fd of this process (a pipe it writes to would stay
                # open while the request is queued) and its worker, whenever it reads it,
                # finds the connection closed without a go and runs nothing
                sock.settimeout(None)
                sock.sendmsg([GO], [(_socket.SOL_SOCKET, _socket.SCM_RIGHTS, fds)])
        finally:
            signals.armed = False
    # no answer in time (TimeoutError), a server that went away, a Ctrl-C in the wait
    except (OSError, Interrupted):
        first = None
    if first is None or not first.startswith(b"pid "):
        # "stale ...", no answer in time, or a server that broke off before a worker took it
        held = signals.give_back()
        if held == signals.interrupt:  # a Ctrl-C in the wait: as the in-process command's
            sys.stderr.write("cgpy: interrupted\n")
            return 130
        if held:
            _die_of(held)
        return None
    pid = int(first[4:])
    signals.to(pid)
    try:
        last = read_line(sock, pending)
    except OSError:
        last = None
    if last is not None and last.startswith(b"exit "):
        return int(last[5:])
    if signals.passed:  # the worker died of the signal passed on: so does this process
        _die_of(signals.passed[-1])
    sys.stderr.write(
        f"cgpy: internal error: the compile server's worker (pid {pid}) ended without an "
        "exit status\nThis is a bug in cgpy; please report it (CGPY_NO_SERVER=1 compiles "
        "without the server).\n"
    )
    return INTERNAL_ERROR


class Interrupted(Exception):
    """A forwarded signal came while the client waited for the server's first answer."""


class Forwarder:
    """Holds SIGINT, SIGTERM and SIGHUP until the worker's pid is known, then passes them (and
    later ones) on to it; ``give_back`` restores the handlers and says which one came
    meanwhile, for the command to end as it would have in process.  While ``armed`` (the
    wait for the first answer, before any go) a signal also ends the wait (``Interrupted``).
    A signal this process ignores is left ignored, as the in-process command leaves it."""

    def __init__(self) -> None:
        import _signal  # type: ignore[import-not-found]  # signal's core, without its enums

        self.pid = 0
        self.armed = False
        self.interrupt = _signal.SIGINT
        self.passed: list[int] = []
        self.held: list[int] = []
        self.before = {}
        for signame in FORWARDED:
            signum = getattr(_signal, signame)
            if _signal.getsignal(signum) == _signal.SIG_IGN:
                # ignored (nohup, a shell's background job): the in-process command would
                # ignore it too, so it is not passed on
                continue
            self.before[signum] = _signal.signal(signum, self._handle)

    def _handle(self, signum: int, frame: object) -> None:
        if not self.pid:
            self.held.append(signum)
            if self.armed:  # waiting for the server's first answer: that wait ends
                self.armed = False
                raise Interrupted
            return
        self.passed.append(signum)
        try:
            os.kill(self.pid, signum)
        except OSError:  # it has already ended
            pass

    def to(self, pid: int) -> None:
        self.pid = pid
        for signum in self.held:
            self._handle(signum, None)
        self.held.clear()

    def give_back(self) -> int:
        """Restore the handlers; the first signal held meanwhile (0 for none)."""
        import _signal

        for signum, handler in self.before.items():
            _signal.signal(signum, handler)
        return self.held[0] if self.held else 0


def _die_of(signum: int) -> None:
    import _signal

    sys.stderr.flush()
    _signal.signal(signum, _signal.SIG_DFL)
    os.kill(os.getpid(), signum)
