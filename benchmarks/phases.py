"""The passes after the parse, one by one: this tree against another (an older cgpy unpacked with
``git archive``), side by side in one run, in CPU time (the machine may be loaded: read the
ratios).

Run: python benchmarks/phases.py --against DIR [--libretro N] [--repeats N]
Two worker processes, one per tree, are handed the same programs in turn (the order of the two
alternating from program to program).  Each runs the passes as ``cgpy.api._compile`` and
``CompiledProgram.glsl`` do, but in its main thread (``core/stack``'s deep flag set), and
reports the best of ``--repeats`` CPU times (``time.process_time``, the collector off) of
  * preprocess and parse (``api._parse``);
  * check (``Checker.check_unit`` with ``relax_uncalled``);
  * build (``sema.entry.build_program`` with the sampler analysis, then ``lower_arithmetic``);
  * GLSL (``backends.glsl.writer.emit`` for the default target);
over the toolkit and lab corpus of benchmarks/compile.py and the first N libretro files (both
entries, ``-DPARAMETER_UNIFORM``).  Prints per tree the sums and medians, and the ratio of the
sums and the median of the per-program ratios.
"""

from __future__ import annotations

import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from tree_worker import ask_in_turn, side_by_side  # noqa: E402

PHASES = ("parse", "check", "build", "GLSL", "all four")

#: one tree's worker: reads one JSON request per line, answers the CPU seconds of each phase
#: (null where the program does not compile)
WORKER = r"""
import gc, json, sys, time
from cgpy import api
from cgpy.backends.glsl.targets import get_target
from cgpy.backends.glsl.writer import emit
from cgpy.core import stack
from cgpy.core.diagnostics import CgError, DiagnosticBag
from cgpy.core.source import SourceRegistry
from cgpy.frontend.reading import read_source
from cgpy.ir import nodes as ir
from cgpy.sema.arithmetic import lower_arithmetic
from cgpy.sema.checker import Checker
from cgpy.sema.entry import build_program
from cgpy.sema.primitives import attrib_array_size
from cgpy.sema.reachability import relax_uncalled

stack._local.deep = True  # the passes run here, not on core/stack's thread
target = get_target(None)

def once(path, text, entry, stage, defines):
    diags, sources = DiagnosticBag(), SourceRegistry()
    t0 = time.process_time()
    unit, _, _ = api._parse(text, path, defines, None, diags, sources)
    t1 = time.process_time()
    if unit is None or diags.has_errors:
        return None
    checker = Checker(diags, None)
    checker.attrib_array_size = attrib_array_size(unit, entry, stage)
    checker.check_unit(unit)
    relax_uncalled(checker, entry)
    t2 = time.process_time()
    program = build_program(checker, entry, stage, diags, path)
    if program is None or diags.has_errors:
        return None
    lower_arithmetic(program, "glsl")
    t3 = time.process_time()
    try:
        emit(program, target, True)
    except CgError:
        return None
    t4 = time.process_time()
    return [t1 - t0, t2 - t1, t3 - t2, t4 - t3, t4 - t0]

for line in sys.stdin:
    job = json.loads(line)
    text = read_source(job["path"])
    best = None
    gc.disable()
    try:
        for _ in range(job["repeats"]):
            got = once(job["path"], text, job["entry"], ir.Stage(job["stage"]),
                       job["defines"] or None)
            if got is None:
                best = None
                break
            best = got if best is None else [min(a, b) for a, b in zip(best, got)]
    finally:
        gc.enable()
    print(json.dumps(best), flush=True)
"""


def main() -> int:
    args, _, workers, groups = side_by_side(__doc__, WORKER, "cgpy-phases-bench-")
    try:
        for label, items in groups.items():
            pairs: list[tuple[list[float], list[float]]] = []
            for k, (path, entry, stage, defines) in enumerate(items):
                job = {"path": str(path), "entry": entry, "stage": stage, "defines": defines,
                       "repeats": args.repeats}  # fmt: skip
                got = ask_in_turn(workers, job, k)
                this, other = got["this"], got["other"]
                if this is not None and other is not None:
                    pairs.append((this, other))
            print(f"{label} ({len(pairs)} programs that both trees compile), CPU ms:")
            for i, phase in enumerate(PHASES):
                a = [p[0][i] for p in pairs]
                b = [p[1][i] for p in pairs]
                ratios = [x / y for x, y in zip(a, b, strict=True) if y > 0]
                ma, mb = statistics.median(a) * 1e3, statistics.median(b) * 1e3
                print(
                    f"  {phase:9s} this: sum {sum(a) * 1e3:7.1f} median {ma:6.2f}"
                    f" | other: sum {sum(b) * 1e3:7.1f} median {mb:6.2f}"
                    f" | this/other: sums {sum(a) / sum(b):.2f},"
                    f" median of ratios {statistics.median(ratios):.2f}"
                )
    finally:
        for w in workers.values():
            w.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
