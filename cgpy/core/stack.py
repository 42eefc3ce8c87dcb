"""Running the compiler's passes on a thread with a large stack, with the cyclic GC paused.

The syntax-tree builder is iterative, but the checker and the backends recurse over the tree, a
few Python frames per level.  ``MAX_NESTING`` (frontend/limits.py) bounds the depth of the tree;
``run_deep`` gives those passes a stack and a recursion limit that the deepest allowed tree fits
in, whatever the caller's thread has.  Python's recursion limit is one number for all threads:
it is raised while any deep call runs and put back when the last one ends.

The cyclic garbage collector is paused for the same time: a compile allocates millions of small
objects that live until it ends, and the collector's full passes over them made a 1 MB source
four to five times slower (50 s against 11 s CPU on the 2-core VM); reference counting still
frees everything that is not in a cycle.

The thread is started with ``_thread``, the module under ``threading``: importing ``threading``
(with ``_weakrefset``) was ~0.7 ms of every ``cgpy compile`` process on the 2-core VM, for one
thread that is started and joined here and nowhere else.
"""

from __future__ import annotations

import _thread
import gc
import sys
from collections.abc import Callable

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import TypeVar

if TYPE_CHECKING:  # a type for the checker alone (no typing at run time)
    T = TypeVar("T")

#: the worker thread's stack (reserved address space, mostly never touched)
STACK_BYTES = 256 * 1024 * 1024
#: the recursion limit while a deep call runs: ample for MAX_NESTING levels of every pass
RECURSION_LIMIT = 60_000

_local = _thread._local()
_lock = _thread.allocate_lock()
_active = 0
_saved_limit = 0
_gc_was_enabled = False


def _raise_limit() -> None:
    global _active, _saved_limit, _gc_was_enabled
    with _lock:
        if _active == 0:
            _saved_limit = sys.getrecursionlimit()
            if _saved_limit < RECURSION_LIMIT:
                sys.setrecursionlimit(RECURSION_LIMIT)
            _gc_was_enabled = gc.isenabled()
            gc.disable()
        _active += 1


def _restore_limit() -> None:
    global _active
    with _lock:
        _active -= 1
        if _active == 0:
            if _saved_limit:
                sys.setrecursionlimit(_saved_limit)
            if _gc_was_enabled:
                gc.enable()


def run_deep(fn: Callable[..., T], *args: object, **kwargs: object) -> T:
    """``fn(*args, **kwargs)`` on a thread with a large stack; its result or its exception."""
    if getattr(_local, "deep", False):
        return fn(*args, **kwargs)
    outcome: dict[str, object] = {}
    done = _thread.allocate_lock()  # held while the worker runs: acquiring it again is a join
    done.acquire()

    def work() -> None:
        try:
            _local.deep = True
            outcome["value"] = fn(*args, **kwargs)
        except BaseException as e:  # handed to the caller's thread below
            outcome["error"] = e
        finally:
            done.release()

    _raise_limit()
    try:
        with _lock:
            old = _thread.stack_size()
            _thread.stack_size(STACK_BYTES)
            try:  # the size applies to threads started while it is set
                _thread.start_new_thread(work, ())
            finally:
                _thread.stack_size(old)
        done.acquire()  # the worker's end (Ctrl-C interrupts the wait, as a join's)
    finally:
        _restore_limit()
    if "error" in outcome:
        raise outcome["error"]  # type: ignore[misc]
    return outcome["value"]  # type: ignore[return-value]
