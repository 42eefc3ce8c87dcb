"""Standard output that cannot be written: one clear ``cgpy: error:`` line, never a traceback.

A command's output may meet a full disk (``cgpy compile x.cg > /dev/full``), a closed file
descriptor (``>&-``) or a reader that left (``| head -1``).  Python reports the first two as an
``OSError`` from whatever ``print`` or ``write`` met them (which ``cli.main`` could not tell
from a bug: the failed text is dropped, so a second flush succeeds), or, where everything was
still buffered, as ``Exception ignored ... OSError`` when the interpreter flushes at its end,
with exit status 120; and with descriptor 1 closed, ``print`` writes nothing and says nothing.

``guard()`` wraps the interpreter's standard output in ``GuardedOutput``, whose ``write`` and
``flush`` turn such an error into ``UnwritableOutput``; ``cli.main`` reports it
(``cannot write to standard output: No space left on device``, exit status 1), and a reader
that left as it always has (nothing printed, the command's status kept: the reader has what
it wanted).  What could not be written is dropped (the descriptor is pointed at ``/dev/null``),
so the interpreter's own flush at the end finds nothing left to fail on.
"""

from __future__ import annotations

import errno
import os
import sys

TYPE_CHECKING = False
if TYPE_CHECKING:
    from typing import Any, TextIO


class UnwritableOutput(Exception):
    """Writing standard output failed with ``error`` (not an ``OSError``: a command's handler
    for its own files' errors must not take it for one of them)."""

    def __init__(self, error: OSError) -> None:
        super().__init__(error)
        self.error = error


class GuardedOutput:
    """The interpreter's standard output (None: it was closed when the process started), its
    write errors raised as ``UnwritableOutput``; everything else is the stream's own."""

    def __init__(self, stream: TextIO | None) -> None:
        self._stream = stream

    def write(self, text: str) -> int:
        if self._stream is None:
            raise UnwritableOutput(OSError(errno.EBADF, "it is closed"))
        try:
            return self._stream.write(text)
        except OSError as e:
            raise UnwritableOutput(e) from None

    def flush(self) -> None:
        if self._stream is None:
            return
        try:
            self._stream.flush()
        except OSError as e:
            raise UnwritableOutput(e) from None

    def isatty(self) -> bool:
        return self._stream is not None and self._stream.isatty()

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)


def guard() -> None:
    """Guard the interpreter's standard output (a stream a caller put there, a test's capture,
    is left as it is)."""
    if sys.stdout is None or sys.stdout is sys.__stdout__:
        sys.stdout = GuardedOutput(sys.stdout)  # what print and every write use


def _drop_buffered() -> None:
    """Point descriptor 1 at /dev/null: the bytes still buffered go nowhere, silently."""
    stream = sys.__stdout__
    if stream is None:
        return
    try:
        fd = stream.fileno()
    except (OSError, ValueError):
        return
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, fd)
    finally:
        os.close(null)


def report(e: UnwritableOutput) -> int:
    """Say why standard output could not be written; the exit status (0 for a reader that
    left, as ``cli.main`` has always treated a broken pipe)."""
    _drop_buffered()
    if isinstance(e.error, BrokenPipeError):
        return 0
    reason = e.error.strerror or str(e.error)
    print(f"cgpy: error: cannot write to standard output: {reason}", file=sys.stderr)
    return 1


def settle(code: int) -> int:
    """Flush standard output at the end of a command; the process's exit status (``code``, or
    1 where the flush failed other than for a reader that left)."""
    stream = sys.stdout
    if stream is None:
        return code
    try:
        stream.flush()
    except UnwritableOutput as e:
        return code if report(e) == 0 else code or 1
    except OSError as e:  # an unguarded stream (a caller's): the same report
        return code if report(UnwritableOutput(e)) == 0 else code or 1
    except ValueError:  # closed by the command: nothing of ours is left in it
        pass
    return code
