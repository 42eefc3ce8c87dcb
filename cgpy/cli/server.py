"""``cgpy server start|stop|status``: the warm compile server that ``cgpy compile`` hands its
work to (``cli/serve``).

``start`` returns once the server listens (a no-op with a message where one already runs);
``stop`` asks it to end and waits until its socket is gone; ``status`` says whether one runs
(exit 0) or not (exit 1).  Each acts on the server of this installation and settings only
(``serve/key.py``); a runtime folder that is not this user's alone is refused (exit 1), and
a server that does not answer within ``client.first_answer_wait()`` is reported (exit 1).
"""

from __future__ import annotations

import _socket
import os
import sys
import time
from typing import TYPE_CHECKING

from cgpy.cli.serve import client, daemon, key

if TYPE_CHECKING:
    import argparse

#: how long ``stop`` waits for the server to remove its socket
STOP_WAIT_S = 10.0


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "server",
        help="start, stop or query the compile server that `cgpy compile` hands its work to",
        description="A warm process that runs `cgpy compile` for each call, so that a "
        "compile costs about the interpreter's start (Linux). `cgpy compile` uses it when "
        "one of this installation runs, unless CGPY_NO_SERVER=1 is set.",
    )
    p.add_argument(
        "action",
        choices=["start", "stop", "status"],
        help="start (returns once it listens), stop (waits until it has ended), or status "
        "(exit 1 where none runs)",
    )
    p.add_argument(
        "--idle-timeout",
        type=float,
        default=daemon.DEFAULT_IDLE_TIMEOUT_S,
        metavar="SECONDS",
        help="with start: exit after this long without a compile "
        f"(default: {daemon.DEFAULT_IDLE_TIMEOUT_S:g})",
    )
    p.set_defaults(handler=run, parser=p)


def _say(message: str) -> None:
    print(f"cgpy: {message}")


def _fail(message: str) -> int:
    print(f"cgpy: error: {message}", file=sys.stderr)
    return 1


def run(args: argparse.Namespace) -> int:
    if sys.platform != "linux" or not hasattr(os, "fork"):
        return _fail("the compile server needs Linux (Unix sockets, fd passing, fork)")
    folder = key.runtime_folder()
    if folder is None:
        return _fail("no folder for the server's socket: set XDG_RUNTIME_DIR or HOME")
    if args.action == "start":
        try:
            os.makedirs(folder, mode=0o700, exist_ok=True)
        except OSError as e:
            return _fail(f"cannot make {folder}: {e.strerror}")
    elif not os.path.isdir(folder):
        _say(f"no compile server runs (no folder {folder})")
        return 1 if args.action == "status" else 0
    refusal = key.folder_refusal(folder)
    if refusal is not None:
        return _fail(f"refusing the runtime folder: {refusal}")
    text = key.key_text()
    path = key.socket_file(folder, text)
    running = query(path, text, "status")
    if running is not None and running[0] == "silent":
        return _fail(
            f"the compile server (pid {running[1]}, socket {path}) does not answer: stopped, "
            f"wedged or swamped; `cgpy compile` runs in process meanwhile (`kill -KILL "
            f"{running[1]}` ends it)"
        )
    if args.action == "status":
        if running is None or running[0] != "status":
            _say(f"no compile server runs (socket {path})")
            return 1
        pid, started, requests, idle = running[1:5]
        since = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(float(started)))
        _say(
            f"compile server running (pid {pid}, since {since}, {requests} compiles, "
            f"idle timeout {idle} s, socket {path})"
        )
        return 0
    if args.action == "stop":
        if running is None or running[0] != "status":
            _say("no compile server runs")
            return 0
        query(path, text, "stop")
        deadline = time.monotonic() + STOP_WAIT_S
        while os.path.exists(path) and time.monotonic() < deadline:
            time.sleep(0.02)
        _say(f"compile server stopped (pid {running[1]})")
        return 0
    if running is not None and running[0] == "status":
        _say(f"a compile server already runs (pid {running[1]}, socket {path})")
        return 0
    if args.idle_timeout <= 0:
        args.parser.error("--idle-timeout must be more than 0 seconds")  # exit 2
    from cgpy.cli.main import main

    daemon_pid, why = daemon.start(folder, text, args.idle_timeout, main)
    if daemon_pid is None:
        return _fail(f"the compile server did not start: {why}")
    _say(f"compile server started (pid {daemon_pid}, socket {path})")
    return 0


def query(path: str, text: str, kind: str) -> list[str] | None:
    """The words of the server's answer to the control request ``kind``; ``["silent", PID]``
    where one listens but gives no answer within ``client.first_answer_wait()`` (stopped,
    wedged or swamped; PID: the process that listens, from ``SO_PEERCRED``); None where no
    server listens at ``path``."""
    import struct

    sock = client.connect(path, client.first_answer_wait())
    if sock is None:
        return None
    try:
        sock.sendall(client.encode((key.PROTOCOL, kind, text)))
        line = client.read_line(sock, bytearray())
    except TimeoutError:
        creds = sock.getsockopt(_socket.SOL_SOCKET, _socket.SO_PEERCRED, struct.calcsize("3i"))
        return ["silent", str(struct.unpack("3i", creds)[0])]
    except OSError:
        return None
    finally:
        sock.close()
    return line.decode(errors="replace").split() if line else None
