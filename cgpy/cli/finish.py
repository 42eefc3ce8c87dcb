"""The end of a ``cgpy`` process: after one short job, exit without the interpreter's teardown.

When a process ends normally, the interpreter frees everything still alive: every module's
functions, classes and tables and the compiled program, ~10^5 objects for a ``cgpy compile``,
each deallocated in turn (~4.5 ms of a ~70 ms process on the 2-core VM), for memory the
operating system takes back at once anyway.  ``exit_process`` does what of that teardown a
user can see, in the interpreter's order, and then ends the process with ``os._exit``:

1. it waits for non-daemon threads, as the interpreter does (``threading._shutdown``; only if
   ``threading`` was imported: a one-file compile does not import it);
2. it runs the ``atexit`` handlers (the caches' saves; their errors are printed as Python
   prints them);
3. it flushes standard output and standard error.

It takes this path only after one short job (``cli.main.main`` leaves the cyclic collector
paused only for one: a one-file ``cgpy compile``); every other command ends as ever, through
``sys.exit``, which also closes and flushes the files a long command may leave open.  Either
way standard output is flushed first, and a flush that fails (a full disk, a closed
descriptor) is cgpy's error with status 1, a reader that left is nothing
(``cli/stdout_errors``).  Where a step cannot be done (a flush of standard error that fails; a
``threading`` without its shutdown hook), it ends through ``sys.exit`` too.
"""

from __future__ import annotations

import gc
import os
import sys

from cgpy.cli import stdout_errors

TYPE_CHECKING = False
if TYPE_CHECKING:
    from typing import NoReturn


def _flush_standard_streams() -> bool:
    """Flush ``sys.stdout`` and ``sys.stderr`` (and the originals, if replaced); False if a
    flush failed (what failed is still buffered, for the interpreter's own flush to report)."""
    ok = True
    seen: list[object] = []
    for stream in (sys.stdout, sys.stderr, sys.__stdout__, sys.__stderr__):
        if stream is None or any(stream is s for s in seen):
            continue
        seen.append(stream)
        try:
            stream.flush()
        except (OSError, ValueError):  # ValueError: a closed file
            ok = False
    return ok


def _shut_threads_down() -> bool:
    """Wait for non-daemon threads as the interpreter's finalisation does; False if the
    ``threading`` module in use offers no way to (then the interpreter should)."""
    threading = sys.modules.get("threading")
    if threading is None:
        return True
    shutdown = getattr(threading, "_shutdown", None)
    if shutdown is None:
        return False
    shutdown()
    return True


def exit_process(code: int) -> NoReturn:
    """End the process with exit status ``code`` (see the module's doc: after one short job
    without the interpreter's teardown, else through ``sys.exit``).  Standard output is
    flushed first: where that fails, cgpy's message and status (``cli/stdout_errors``)."""
    code = stdout_errors.settle(code)
    if gc.isenabled() or not _shut_threads_down():
        sys.exit(code)
    import atexit

    atexit._run_exitfuncs()
    if not _flush_standard_streams():
        sys.exit(code)
    os._exit(code)
