"""The parse's phases one by one, in CPU time, this tree alone or against another side by side.

Run: python benchmarks/parse_phases.py [--against DIR] [--libretro N] [--repeats N] [--file F]...
Each tree gets a worker process (the order of the two alternating from file to file) that
preprocesses each file once (as ``cgpy.compile`` does: libretro's with ``-DPARAMETER_UNIFORM``)
and then times, in its main thread (no ``cgpy.core.stack`` thread, so a profiler sees it), the
best of ``--repeats`` CPU times (``time.process_time``, the cyclic GC paused as in a compile) of
  * ``scan``: the type-name scan ``parser.parse`` starts with (struct, typedef, CgFX names);
  * ``lex``: the Cg lexer over the preprocessed text (``Parser.lex``, the token lists; a tree
    before issue 15's ninth round: ``Parser.tokens``, its ``Token`` list);
  * ``tokens``: what the LALR parse reads (``Parser.ready``; before the ninth round
    ``Parser.prepared``: the lexer, then the type names in name places, then ``$END``);
  * ``LALR``: the LALR loop alone (``Parser.reduce_with`` with actions that do nothing);
  * ``LALR+AST``: the loop with the syntax tree's actions and spans (``DirectBuilder.run``);
  * ``parse``: the whole ``cgpy.frontend.parser.parse`` (all of the above, as a compile runs it);
over the toolkit and lab files of benchmarks/compile.py, the first N libretro files and each
``--file`` (libretro's defines; e.g. crt-royale's brightpass pass, the corpus's largest text).
Prints each phase's median and sum per tree, the sum per token in µs, and, against another
tree, the median of the per-file ratios (this / other).  The other tree must have the same
internals (``parser._parser``, ``direct.DirectBuilder``, ``direct._plan``,
``Parser.reduce_with``): main after issue 15's fifth round.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from compile import ROOT, corpus, libretro  # noqa: E402
from tree_worker import TreeWorker  # noqa: E402

PHASES = ("scan", "lex", "tokens", "LALR", "LALR+AST", "parse")

#: one tree's worker: reads one JSON request per line, answers each phase's CPU seconds
WORKER = r"""
import gc, json, sys, time
from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import SourceRegistry
from cgpy.frontend import parser as P
from cgpy.frontend.direct import DirectBuilder, _plan
from cgpy.frontend.limits import MAX_NESTING
from cgpy.frontend.preprocess import preprocess
from cgpy.frontend.reading import read_source

parser = P._parser()
lex = getattr(parser, "lex", parser.tokens)  # (the lists, where the tree has them)
ready = getattr(parser, "ready", parser.prepared)
actions, deep = _plan(parser)
noop = [lambda b, c, lo, hi: None] * len(actions)

def best(f, repeats):
    out = float("inf")
    gc.disable()
    try:
        for _ in range(repeats):
            t0 = time.process_time()
            f()
            out = min(out, time.process_time() - t0)
    finally:
        gc.enable()
    return out

def scan(text):
    found = P._COMMENTLESS_STRINGS.sub('""', text)
    P._type_names.clear()
    P._type_names.update(P.find_type_names(found))
    P._type_names.update(P._EFFECT_TYPE.findall(found))

for line in sys.stdin:
    job = json.loads(line)
    path, defines, repeats = job["path"], job["defines"] or None, job["repeats"]
    bag = DiagnosticBag()
    pre = preprocess(read_source(path), path, bag, SourceRegistry(), defines)
    if bag.has_errors or P.parse(pre, DiagnosticBag()) is None:
        print(json.dumps(None), flush=True)
        continue
    text = pre.text
    times = [best(lambda: scan(text), repeats)]
    scan(text)
    times.append(best(lambda: lex(text), repeats))
    times.append(best(lambda: ready(text), repeats))
    tokens = ready(text)
    times.append(best(lambda: parser.reduce_with(tokens, noop, deep, MAX_NESTING, None), repeats))
    times.append(best(lambda: DirectBuilder(pre, tokens).run(parser), repeats))
    times.append(best(lambda: P.parse(pre, DiagnosticBag()), repeats))
    print(json.dumps([times, len(getattr(tokens, "types", tokens))]), flush=True)
"""


def _ms(t: float) -> str:
    return f"{t * 1e3:7.3f}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--against", type=Path, help="the other tree's root")
    ap.add_argument("--libretro", type=int, default=60, help="libretro files (0: none)")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument(
        "--file", type=Path, action="append", default=[], help="a file timed on its own"
    )
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="cgpy-parse-phases-"))
    # (one parse a file: the two entries of a libretro file parse the same text)
    groups = {
        "toolkit + lab": sorted({p for p, *_ in corpus()}),
        "libretro": sorted({p for p, *_ in libretro(tmp, args.libretro)}),
    }
    defines = {"toolkit + lab": {}, "libretro": {"PARAMETER_UNIFORM": "1"}}
    for f in args.file:
        groups[f.name] = [f.resolve()]
        defines[f.name] = defines["libretro"]
    trees = [ROOT] + ([args.against.resolve()] if args.against else [])
    workers = [TreeWorker(t, WORKER) for t in trees]
    print(f"load average at the start: {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs")
    names = ["this", "other"]
    print("trees: " + "; ".join(f"{names[i]} {t}" for i, t in enumerate(trees)))
    try:
        for label, files in groups.items():
            if not files:
                continue
            got: list[list[list[float]]] = [[] for _ in trees]
            tokens = 0
            for k, path in enumerate(files):
                job = {"path": str(path), "defines": defines[label], "repeats": args.repeats}
                order = list(range(len(trees)))
                if k % 2:
                    order.reverse()
                answers: dict[int, list | None] = {i: workers[i].ask(job) for i in order}
                if any(a is None for a in answers.values()):
                    continue  # (rejected by a tree: not timed)
                for i in range(len(trees)):
                    got[i].append(answers[i][0])  # type: ignore[index]
                tokens += answers[0][1]  # type: ignore[index]
            n = len(got[0])
            print(f"\n{label}: {n} files, {tokens} tokens; ms, median / sum")
            for p, phase in enumerate(PHASES):
                cells = []
                for i in range(len(trees)):
                    col = [t[p] for t in got[i]]
                    cells.append(f"{_ms(statistics.median(col))} / {_ms(sum(col))}")
                per = [sum(t[p] for t in got[i]) / max(tokens, 1) * 1e6 for i in range(len(trees))]
                row = f"  {phase:9s} this {cells[0]} ({per[0]:.3f} µs/token)"
                if len(trees) > 1:
                    ratios = [a[p] / b[p] for a, b in zip(got[0], got[1], strict=True) if b[p]]
                    row += f";  other {cells[1]} ({per[1]:.3f});"
                    row += f"  this/other {statistics.median(ratios):.3f}"
                print(row)
    finally:
        for w in workers:
            w.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
