"""Compiling many programs in one process: ``cgpy compile A.cg B.cg ... --out-dir DIR``.

One process pays Python's and cgpy's start-up once for the whole list, which is what a build
system or RetroArch's shader converter wants.  Output names: ``DIR/<stem>.vert`` or
``DIR/<stem>.frag`` by the compiled entry's stage (GLSL targets; glslangValidator infers the
stage from these suffixes), ``DIR/<stem>.py`` for ``--target numpy``.  Where two inputs share a
stem, every output keeps its input's path relative to the inputs' common folder instead
(``DIR/sub/<stem>.frag``), so that no output overwrites another.  Each output is written
atomically and only when its program compiled; a failed program leaves any earlier output of
the same name as it was.  One report on standard error covers the whole list.

``--entry`` given more than once compiles each file for each entry (a RetroArch shader's
``main_vertex`` and ``main_fragment``), from one preprocess and parse of the file
(``cgpy.api.ParseCache``); two entries of one stage would share an output name, and the second
fails with E3900.  ``-j N`` compiles the files in N worker processes (forked: they start with
what this process imported; default one per CPU for a batch of four files or more); the report
and the files are those of ``-j 1``, in the list's order, written by this process.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

from cgpy.core.dataclass import dataclass
from cgpy.core.diagnostics import CgError, error
from cgpy.core.files import write_atomically

#: the suffix of a GLSL output by stage
STAGE_SUFFIX = {"vertex": ".vert", "fragment": ".frag"}


def read_list(lines: Iterable[str]) -> list[str]:
    """Paths from a list, one a line (``-`` on the command line); blank lines are skipped."""
    return [line.strip() for line in lines if line.strip()]


def expand_inputs(files: list[str], stdin: Iterable[str] | None = None) -> list[str]:
    """``files`` with each ``-`` replaced by the paths read from ``stdin``, duplicates dropped
    (the first mention keeps its place)."""
    out: list[str] = []
    seen: set[str] = set()
    for f in files:
        for path in read_list(stdin if stdin is not None else sys.stdin) if f == "-" else [f]:
            key = os.path.normpath(os.path.abspath(path))
            if key not in seen:
                seen.add(key)
                out.append(path)
    return out


def output_stems(paths: list[str]) -> dict[str, Path]:
    """The output name (without suffix) of each input, relative to the output folder."""
    stems = [Path(p).stem for p in paths]
    if len(set(stems)) == len(stems):
        return {p: Path(s) for p, s in zip(paths, stems, strict=True)}
    absolute = [os.path.abspath(p) for p in paths]
    common = os.path.commonpath([os.path.dirname(a) for a in absolute])
    return {
        p: Path(os.path.relpath(os.path.splitext(a)[0], common))
        for p, a in zip(paths, absolute, strict=True)
    }


@dataclass
class Outcome:
    """One program of a batch, compiled (``text`` set) or not (``report`` says why)."""

    path: str
    #: the output's text; None where the program failed
    text: str | None
    stage: str = ""
    #: the rendered diagnostics: the warnings of a program that compiled, else its errors
    report: str = ""
    #: the failure is a bug in cgpy, not in the program
    internal: bool = False


def outcome_of(path: str, compile_it: Callable[[], tuple[str, str, str]],
               describe_error: Callable[[CgError], str]) -> Outcome:  # fmt: skip
    """``compile_it() -> (text, stage, warnings)`` as an ``Outcome``; a CgError and any other
    exception (a bug in cgpy, which must not stop the other programs) become failures."""
    try:
        text, stage, warnings = compile_it()
    except CgError as e:
        return Outcome(path, None, report=describe_error(e))
    except Exception as e:  # noqa: BLE001 - one program's bug must not stop the others
        if os.environ.get("CGPY_DEBUG"):
            raise
        return Outcome(
            path,
            None,
            report=f"{path}: cgpy: internal error: {type(e).__name__}: {e}\n"
            "This is a bug in cgpy; please report it (set CGPY_DEBUG=1 for the traceback).",
            internal=True,
        )
    return Outcome(path, text, stage, warnings)


@dataclass
class BatchResult:
    """What a batch did: outputs written, and the inputs that failed."""

    written: list[Path]
    failed: list[str]
    internal_errors: int

    @property
    def exit_code(self) -> int:
        if self.internal_errors:
            return 70
        return 1 if self.failed else 0


# ----------------------------------------------------------------------------- workers

#: what a worker runs, set before the pool forks (a forked worker inherits it, so the
#: function need not be picklable): the path list and the per-file function
_WORK: tuple[list[str], Callable[[str], list[Outcome]]] | None = None


def _ignore_interrupts() -> None:
    """A worker leaves Ctrl-C to the batch's own process, which stops the pool and reports
    it once (not one traceback a worker)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _work(index: int) -> list[Outcome]:
    assert _WORK is not None
    paths, compile_file = _WORK
    return compile_file(paths[index])


#: fewer files than this are compiled in the calling process whatever the CPUs: a worker's
#: start (forking, its first compile's set-up) costs more than it saves there
MIN_FILES_PER_POOL = 4


def worker_count(jobs: int | None, files: int) -> int:
    """How many worker processes a batch of ``files`` files uses: ``jobs`` (``-j N``), or with
    None one per CPU for a batch of ``MIN_FILES_PER_POOL`` files or more; 1 (no pool, the
    calling process) where fewer files than that, one CPU, or no ``fork`` (Windows)."""
    if not hasattr(os, "fork"):  # multiprocessing's "fork" start method needs it
        return 1
    if jobs is None:
        if files < MIN_FILES_PER_POOL:
            return 1
        jobs = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None
        jobs = jobs or os.cpu_count() or 1
    return max(1, min(jobs, files))


def _outcomes(
    paths: list[str], compile_file: Callable[[str], list[Outcome]], workers: int
) -> Iterator[list[Outcome]]:
    """Each file's outcomes, in the order of ``paths``, from ``workers`` processes."""
    if workers <= 1:
        for path in paths:
            yield compile_file(path)
        return
    import multiprocessing

    global _WORK
    _WORK = (paths, compile_file)
    try:
        with multiprocessing.get_context("fork").Pool(workers, _ignore_interrupts) as pool:
            # imap keeps the input order: the report and the files are those of -j1
            yield from pool.imap(_work, range(len(paths)), chunksize=1)
    finally:
        _WORK = None


def compile_batch(
    paths: list[str],
    out_dir: Path,
    compile_file: Callable[[str], list[Outcome]],
    report: Callable[[str], None],
    suffix_for: Callable[[str], str],
    describe_error: Callable[[CgError], str],
    workers: int = 1,
) -> BatchResult:
    """Compile each of ``paths`` with ``compile_file(path) -> [Outcome, ...]`` (one outcome
    per entry) and write each output under ``out_dir``, in the order of ``paths`` whatever
    ``workers`` does the compiling.  ``report`` receives each program's diagnostics and the
    summary; ``suffix_for(stage)`` names the output's suffix."""
    stems = output_stems(paths)
    written: list[Path] = []
    failed: list[str] = []
    internal = 0
    programs = 0
    for path, outcomes in zip(paths, _outcomes(paths, compile_file, workers), strict=True):
        targets: dict[Path, str] = {}  # this file's outputs so far: which entry wrote each
        for outcome in outcomes:
            programs += 1
            if outcome.text is None:
                failed.append(path)
                internal += outcome.internal
                report(outcome.report)
                continue
            if outcome.report:
                report(outcome.report)
            stem = stems[path]
            target = out_dir / stem.parent / (stem.name + suffix_for(outcome.stage))
            try:
                if target in targets:
                    raise error(
                        "E3900",
                        f"{path}: two of its entries are {outcome.stage} programs; their "
                        f"outputs would both be '{target}'",
                        None,
                        f"'{target}' holds the first one's; compile the other on its own",
                    )
                write_atomically(target, outcome.text)  # a.b.cg: a.b.frag
            except CgError as e:  # E3004: this output cannot be written; the others still can
                failed.append(path)
                report(describe_error(e))
                continue
            targets[target] = outcome.path
            written.append(target)
    if failed:  # success is silent, as for one program
        report(f"cgpy: compiled {programs - len(failed)} of {programs} programs; "
               f"{len(failed)} failed")  # fmt: skip
    return BatchResult(written, failed, internal)
