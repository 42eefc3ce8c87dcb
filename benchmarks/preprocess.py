"""Preprocessing speed: this tree against another (an older cgpy unpacked with ``git archive``),
side by side in one run, in CPU time (the machine may be loaded: read the ratios).

Run: python benchmarks/preprocess.py --against DIR [--libretro N] [--repeats N]
Two worker processes, one per tree, are handed the same programs in turn (the order of the two
alternating from program to program), and each reports the best of ``--repeats`` CPU times
(``time.process_time``), and the first of them (the program's first compile in the process: no
cache of its own warm, those of the programs before it may be), of
  * preprocessing alone (``cgpy.frontend.preprocess.preprocess``, as ``cgpy.compile`` calls it);
  * parsing alone (``cgpy.frontend.parser.parse`` of that preprocessed text: the type-name scan,
    the lexer, the LALR parse and the syntax tree);
  * the whole in-process compile (``cgpy.compile(...).glsl``: preprocess, parse, check, GLSL);
over the toolkit and lab corpus of benchmarks/compile.py and the first N libretro files (both
entries, ``-DPARAMETER_UNIFORM``), crt-royale's brightpass (both entries) and all crt-royale's
passes (preprocessing alone: the largest include trees), then preprocessing the 1 MB file of
``tests/fuzz/pathological._big_file`` as it is (no directive: the fast path) and with one
``#define`` at its top (the general path).  Prints medians and maxima per tree, and the median
of the per-program ratios.
"""

from __future__ import annotations

import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from compile import ROOT  # noqa: E402
from tree_worker import ask_in_turn, side_by_side  # noqa: E402

#: one tree's worker: reads one JSON request per line, answers the CPU seconds of each part
WORKER = r"""
import json, sys, time
import cgpy
from cgpy.core.diagnostics import CgError, DiagnosticBag
from cgpy.core.source import SourceRegistry
from cgpy.frontend.parser import parse
from cgpy.frontend.preprocess import preprocess
from cgpy.frontend.reading import read_source

FIRSTS = []

def best(f, repeats):
    out = float("inf")
    for k in range(repeats):
        t0 = time.process_time()
        try:
            f()
        except CgError:
            FIRSTS.append(None)
            return None
        t = time.process_time() - t0
        if k == 0:
            FIRSTS.append(t)
        out = min(out, t)
    return out

for line in sys.stdin:
    job = json.loads(line)
    path, defines, repeats = job["path"], job["defines"] or None, job["repeats"]
    text = read_source(path)
    FIRSTS.clear()
    pre = best(lambda: preprocess(text, path, DiagnosticBag(), SourceRegistry(), defines), repeats)
    parsed = None
    if job["entry"]:
        bag = DiagnosticBag()
        done = preprocess(text, path, bag, SourceRegistry(), defines)
        if not bag.has_errors:
            parsed = best(lambda: parse(done, DiagnosticBag()), repeats)
    whole = None
    if job["entry"]:
        whole = best(lambda: cgpy.compile(path, entry=job["entry"], stage=job["stage"],
                                          defines=defines).glsl, repeats)
    firsts = FIRSTS[:1] + ([FIRSTS[-1]] if whole is not None else [None])
    print(json.dumps([pre, whole, parsed] + firsts), flush=True)
"""


#: crt-royale's passes: the largest include trees of libretro's corpus (~25 files, 225 KB of
#: headers in, up to 157 KB out, each), under the extracted tree's root
ROYALE = "crt/shaders/crt-royale/src"
BRIGHTPASS = ROYALE + "/crt-royale-brightpass.cg"


def royale(root: Path) -> dict[str, list[tuple[Path, str, str, dict[str, str]]]]:
    """crt-royale's brightpass (both entries, whole compiles too) and all its passes
    (preprocessing alone), where ``libretro`` extracted the corpus."""
    if not (root / BRIGHTPASS).is_file():
        return {}
    defines = {"PARAMETER_UNIFORM": "1"}
    bright = root / BRIGHTPASS
    return {
        "brightpass": [(bright, "main_vertex", "vertex", defines),
                       (bright, "main_fragment", "fragment", defines)],
        "crt-royale": [(p, "", "", defines) for p in sorted((root / ROYALE).glob("*.cg"))],
    }  # fmt: skip


def _ms(t: float) -> str:
    return f"{t * 1e3:8.2f} ms"


def main() -> int:
    args, tmp, workers, groups = side_by_side(__doc__, WORKER, "cgpy-pp-bench-")
    groups.update(royale(tmp / "libretro"))
    for label, items in groups.items():
        got: dict[str, list[list[float | None]]] = {name: [] for name in workers}
        for k, (path, entry, stage, defines) in enumerate(items):
            job = {"path": str(path), "entry": entry, "stage": stage, "defines": defines,
                   "repeats": args.repeats}  # fmt: skip
            for name, answer in ask_in_turn(workers, job, k).items():
                got[name].append(answer)
        for part, index in (("preprocess", 0), ("  its first", 3), ("parse", 2),
                            ("whole compile", 1), ("  its first", 4)):  # fmt: skip
            pairs = [
                (a[index], b[index])
                for a, b in zip(got["this"], got["other"], strict=True)
                if a[index] is not None and b[index] is not None
            ]
            if not pairs:
                continue
            line = f"{label:14s} {part:14s} ({len(pairs)} programs):"
            for name, i in (("this", 0), ("other", 1)):
                times = [p[i] for p in pairs]
                line += f"  {name} median {_ms(statistics.median(times))} max {_ms(max(times))};"
            ratio = statistics.median(a / b for a, b in pairs if b > 0)
            print(line + f"  this/other median {ratio:.2f}")
    sys.path.insert(0, str(ROOT / "tests"))
    from fuzz.pathological import _big_file

    big = _big_file(tmp)
    directive = tmp / "big_define.cg"
    directive.write_text("#define UNUSED 1\n" + big.read_text())
    for label, path in (("1 MB, no directive", big), ("1 MB + a #define", directive)):
        job = {"path": str(path), "entry": "", "stage": "", "defines": {}, "repeats": 1}
        times = {name: w.ask(job)[0] for name, w in workers.items()}
        print(f"{label:20s} preprocess: this {_ms(times['this'] or 0)}, "
              f"other {_ms(times['other'] or 0)}")  # fmt: skip
    for w in workers.values():
        w.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
