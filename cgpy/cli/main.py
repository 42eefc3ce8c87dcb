"""The ``cgpy`` command: a thin dispatcher over ``cgpy.cli.<name>``.

Each subcommand module exposes ``add_parser(subparsers)`` and ``run(args) -> int``.  Exit codes:
0 success, 1 compile or runtime errors, 2 usage errors.  A ``CgError`` prints its rendered
diagnostics; any other exception is reported as a bug in cgpy, without a traceback unless
``CGPY_DEBUG`` is set.  Python warnings (NumPy's, Pillow's) are shown as one ``cgpy: warning:``
line each, not with Python's source excerpt.
"""

from __future__ import annotations

import os
import sys

from cgpy.cli import finish, stdout_errors

# this module is on the path of `cgpy compile` handed to a compile server (``console``), which
# must cost little more than the interpreter's start: argparse, typing and the rest are
# imported where they are used
TYPE_CHECKING = False  # typing's, without importing typing
if TYPE_CHECKING:
    import argparse
    from typing import NoReturn

COMMANDS = (
    "compile", "inspect", "run", "debug", "export", "conform", "bench", "convert", "server",
)  # fmt: skip


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The parser of every subcommand, or of ``only`` (the others are not imported)."""
    import importlib

    from cgpy import __version__
    from cgpy.cli.options import CommandParser as parser_class

    parser = parser_class(
        prog="cgpy",
        description="Run NVIDIA Cg shaders: compile to GLSL, run on "
        "the GPU (moderngl) or the CPU (NumPy).",
    )
    parser.add_argument("--version", action="version", version=f"cgpy {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=parser_class)
    for name in (only,) if only in COMMANDS else COMMANDS:
        try:
            module = importlib.import_module(f"cgpy.cli.{name}")
        except ModuleNotFoundError as e:
            if e.name == f"cgpy.cli.{name}":
                continue
            raise
        module.add_parser(sub)
    return parser


def _show_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: object = None,
    line: str | None = None,
) -> None:
    """Python warnings (NumPy's RuntimeWarning, Pillow's) as one cgpy line, not raw: cgpy
    reports what a user should know as its own diagnostics, so one reaching here is a bug."""
    where = f"{os.path.basename(filename)}:{lineno}"
    print(
        f"cgpy: warning: {category.__name__}: {message} ({where}; please report it)",
        file=sys.stderr,
    )


def main(argv: list[str] | None = None, *, resume_gc: bool = False) -> int:
    """Run the command ``argv`` (default: ``sys.argv[1:]``); its exit code.  ``resume_gc``: the
    cyclic collector was paused for the start-up (``console``) and is started again before
    the command runs, unless the command is one short job (``args.short_lived(args)``)."""
    import gc
    import warnings

    from cgpy.core import regex

    regex.prime()  # before the command's modules compile their patterns (nothing if done)
    from cgpy.cli.options import render_error
    from cgpy.core.diagnostics import CgError

    if not os.environ.get("CGPY_DEBUG"):
        warnings.showwarning = _show_warning
    words = sys.argv[1:] if argv is None else argv
    stdout_errors.guard()
    # `cgpy compile ...` imports the compile subcommand alone: the others' modules (the
    # runtime, the oracles) would cost a compile their start-up for nothing
    parser = build_parser(words[0] if words else None)
    try:
        args = parser.parse_args(words)
    except stdout_errors.UnwritableOutput as e:  # --help or --version to a full disk
        return stdout_errors.report(e)
    except SystemExit as e:  # after --help or --version: what stayed buffered must go too
        code = e.code or 0
        if isinstance(code, int) and (settled := stdout_errors.settle(code)) != code:
            return settled
        raise
    if not getattr(args, "command", None):
        parser.print_help(sys.stderr)
        return 2
    short_lived = getattr(args, "short_lived", None)
    if resume_gc and not (short_lived is not None and short_lived(args)):
        gc.enable()
    try:
        return int(args.handler(args) or 0)
    except CgError as e:
        print(render_error(e), file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("cgpy: interrupted", file=sys.stderr)
        return 130
    except stdout_errors.UnwritableOutput as e:  # a full disk, a closed descriptor: not a bug
        return stdout_errors.report(e)
    except BrokenPipeError:
        return 0
    except Exception as e:  # noqa: BLE001 - the last line of defence against tracebacks
        if os.environ.get("CGPY_DEBUG"):
            raise
        print(
            f"cgpy: internal error: {type(e).__name__}: {e}\n"
            "This is a bug in cgpy; please report it (set CGPY_DEBUG=1 for the traceback).",
            file=sys.stderr,
        )
        return 70


def console() -> NoReturn:
    """The ``cgpy`` command (the console script): ``main``, then the process's exit.

    The cyclic collector is paused while the command's modules are imported: the imports make
    ~10^5 objects (functions, classes, tables) that live until the process ends, and the
    collector's passes over them found nothing to free (~5 ms of a ``cgpy compile``).  It is
    started again before a command runs, except for one short job (one ``cgpy compile`` of
    one file, whose compile runs with it paused anyway: ``core.stack.run_deep``), which then
    keeps what it made until it exits (~10 ms more on the 2-core VM, where the collector's
    pass after the compile walked everything the compile had left).

    The interpreter's shutdown runs the cyclic collector over everything still alive (the
    modules, their caches, the compiled program) before freeing it: ~20 ms of a ~110 ms
    ``cgpy compile`` on the 2-core VM.  Nothing is left to collect once the process ends, so
    the survivors are frozen (``gc.freeze``: skipped by the collector) first; atexit handlers
    and the flushing of files still run.

    ``cgpy compile ...`` first asks this installation's compile server (``cli/serve``, started
    by ``cgpy server start``) to run it, and exits with its status; it runs in process where
    none listens, one refuses as stale, or ``CGPY_NO_SERVER`` is set; then, with
    ``CGPY_SERVER=auto``, it starts one in the background once its own compile is done."""
    import gc

    gc.disable()
    auto = False
    if len(sys.argv) > 1 and sys.argv[1] == "compile" and not os.environ.get("CGPY_NO_SERVER"):
        from cgpy.cli.serve.client import handoff

        served = handoff(sys.argv)
        if served is not None:  # a short job too: no teardown (~1-2 ms of the client's wall)
            finish.exit_process(served)
        auto = os.environ.get("CGPY_SERVER") == "auto"
    code = main(resume_gc=True)
    if auto:  # none answered: one starts in the background for the next compile
        from cgpy.cli.serve.daemon import start_in_background

        start_in_background(main)
    from cgpy.core import regex

    regex.save()  # the patterns this process compiled, for the next one (nothing if none)
    gc.freeze()
    finish.exit_process(code)  # after one short job: without the interpreter's teardown


if __name__ == "__main__":  # pragma: no cover
    console()
