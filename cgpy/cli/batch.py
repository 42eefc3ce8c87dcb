"""Compiling many programs in one process: ``cgpy compile A.cg B.cg ... --out-dir DIR``.

One process pays Python's and cgpy's start-up once for the whole list, which is what a build
system or RetroArch's shader converter wants.  Output names: ``DIR/<stem>.vert`` or
``DIR/<stem>.frag`` by the compiled entry's stage (GLSL targets; glslangValidator infers the
stage from these suffixes), ``DIR/<stem>.py`` for ``--target numpy``.  Where two inputs share a
stem, every output keeps its input's path relative to the inputs' common folder instead
(``DIR/sub/<stem>.frag``), so that no output overwrites another.  Each output is written
atomically and only when its program compiled; a failed program leaves any earlier output of
the same name as it was.  One report on standard error covers the whole list.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterable
from pathlib import Path

from cgpy.core.dataclass import dataclass
from cgpy.core.diagnostics import CgError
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


def compile_batch(
    paths: list[str],
    out_dir: Path,
    compile_one: Callable[[str], tuple[str, str, str]],
    report: Callable[[str], None],
    suffix_for: Callable[[str], str],
    describe_error: Callable[[CgError], str],
) -> BatchResult:
    """Compile each of ``paths`` with ``compile_one(path) -> (text, stage, diagnostics)`` and
    write its output under ``out_dir``.  ``report`` receives each program's diagnostics and the
    summary; ``suffix_for(stage)`` names the output's suffix."""
    stems = output_stems(paths)
    written: list[Path] = []
    failed: list[str] = []
    internal = 0
    for path in paths:
        try:
            text, stage, warnings = compile_one(path)
        except CgError as e:
            failed.append(path)
            report(describe_error(e))
            continue
        except Exception as e:  # noqa: BLE001 - one program's bug must not stop the others
            if os.environ.get("CGPY_DEBUG"):
                raise
            failed.append(path)
            internal += 1
            report(
                f"{path}: cgpy: internal error: {type(e).__name__}: {e}\n"
                "This is a bug in cgpy; please report it (set CGPY_DEBUG=1 for the traceback)."
            )
            continue
        if warnings:
            report(warnings)
        stem = stems[path]
        target = out_dir / stem.parent / (stem.name + suffix_for(stage))  # a.b.cg: a.b.frag
        try:
            write_atomically(target, text)
        except CgError as e:  # E3004: this output cannot be written; the others still can
            failed.append(path)
            report(describe_error(e))
            continue
        written.append(target)
    if failed:  # success is silent, as for one program
        n = len(paths)
        report(f"cgpy: compiled {n - len(failed)} of {n} programs; {len(failed)} failed")
    return BatchResult(written, failed, internal)
