"""A pool of forked worker processes, each input under a time cap and a memory cap.

The time cap counts the worker's CPU seconds on the job (from /proc), so that a loaded machine
does not turn slow inputs into hangs; ten times the cap in wall-clock time also ends a job that
sleeps or waits.

Each worker is forked from the parent (cgpy and Lark already imported, so an input costs only
its compile), sets ``RLIMIT_AS`` on itself and judges one job at a time.  The parent waits on
all workers' pipes: a job past its time cap gets its worker killed (HANG) and a fresh worker
forked; a worker that dies (a segfault, the kernel's OOM killer) is an INTERNAL crash; a
``MemoryError`` inside the cap is MEMORY (and that worker is replaced, its heap may be spoilt).
"""

from __future__ import annotations

import multiprocessing as mp
import os
import resource
import signal
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from typing import Any

from .verdict import HANG, INTERNAL, MEMORY, Verdict

#: a job is a picklable callable and its arguments; it returns a Verdict
Job = tuple[Callable[..., Verdict], tuple[Any, ...]]


@dataclass
class _Worker:
    process: Any
    conn: Connection
    job_id: int | None = None
    started: float = 0.0
    cpu_at_start: float = 0.0


_TICK = os.sysconf("SC_CLK_TCK")


def _cpu_seconds(pid: int) -> float:
    """User and system CPU seconds of ``pid`` (0 where /proc cannot tell)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / _TICK
    except (OSError, IndexError, ValueError):
        return 0.0


def _serve(conn: Connection, memory_bytes: int) -> None:
    resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles ^C
    while True:
        try:
            msg = conn.recv()
        except EOFError:
            return
        if msg is None:
            return
        job_id, fn, args = msg
        try:
            verdict = fn(*args)
        except MemoryError:
            verdict = Verdict(MEMORY, "MemoryError")
        except BaseException as e:  # noqa: BLE001 - a harness bug must not stop the run
            verdict = Verdict(INTERNAL, f"harness: {type(e).__name__}: {e}")
        try:
            conn.send((job_id, verdict))
        except MemoryError:
            conn.send((job_id, Verdict(MEMORY, "MemoryError")))
        if verdict.verdict == MEMORY:
            return


class Pool:
    """``Pool(workers, time_cap, memory_cap).map(jobs)`` yields ``(index, Verdict)`` as they end."""

    def __init__(self, workers: int = 2, time_cap: float = 10.0, memory_cap: int = 2 << 30):
        self.n = max(1, workers)
        self.time_cap = time_cap
        self.memory_cap = memory_cap
        self._ctx = mp.get_context("fork")
        self._workers: list[_Worker] = []

    def _spawn(self) -> _Worker:
        parent, child = self._ctx.Pipe()
        p = self._ctx.Process(target=_serve, args=(child, self.memory_cap), daemon=True)
        p.start()
        child.close()
        return _Worker(p, parent)

    def _kill(self, w: _Worker) -> None:
        if w.process.is_alive():
            os.kill(w.process.pid, signal.SIGKILL)
        w.process.join()
        w.conn.close()

    def map(self, jobs: Iterable[Job]) -> Iterator[tuple[int, Verdict]]:
        pending = iter(enumerate(jobs))
        self._workers = [self._spawn() for _ in range(self.n)]
        busy = 0
        try:
            exhausted = False
            while True:
                for w in self._workers:
                    if w.job_id is None and not exhausted:
                        nxt = next(pending, None)
                        if nxt is None:
                            exhausted = True
                            break
                        job_id, (fn, args) = nxt
                        w.conn.send((job_id, fn, args))
                        w.job_id, w.started = job_id, time.monotonic()
                        w.cpu_at_start = _cpu_seconds(w.process.pid)
                        busy += 1
                if busy == 0 and exhausted:
                    return
                ready = wait([w.conn for w in self._workers if w.job_id is not None], timeout=0.2)
                now = time.monotonic()
                for i, w in enumerate(self._workers):
                    if w.job_id is None:
                        continue
                    result: Verdict | None = None
                    replace = False
                    if w.conn in ready:
                        try:
                            _, result = w.conn.recv()
                            replace = result.verdict == MEMORY
                        except (EOFError, OSError):
                            code = w.process.exitcode
                            result = Verdict(INTERNAL, f"worker died (exit {code})")
                            replace = True
                    elif now - w.started > self.time_cap and (
                        _cpu_seconds(w.process.pid) - w.cpu_at_start > self.time_cap
                        or now - w.started > 10 * self.time_cap
                    ):
                        result = Verdict(HANG, f"over {self.time_cap:g} s")
                        replace = True
                    if result is None:
                        continue
                    job_id = w.job_id
                    w.job_id = None
                    busy -= 1
                    if replace:
                        self._kill(w)
                        self._workers[i] = self._spawn()
                    yield job_id, result
        finally:
            for w in self._workers:
                try:
                    w.conn.send(None)
                except OSError:
                    pass
                self._kill(w)
            self._workers = []
