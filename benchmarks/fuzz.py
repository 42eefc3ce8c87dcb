"""Long fuzzing campaigns (issue 10): mutants of the toolkit examples, common-shaders and
shaders_cg/, plus the pathological cases, each under a time and memory cap; prints (and writes)
the verdict table, GLSL validity per target and cgc's verdict on a sample; shrinks new crashes
into tests/fuzz/regressions/.

    bash benchmarks/get_corpus.sh            # once: common-shaders into ~/.cache/cgpy
    python benchmarks/fuzz.py --inputs 100000 --seed 1 --workers 2 --cgc-every 33 \\
        --table docs/fuzz_table.md

docs/reliability.md has the figures of the last long run.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from tests.fuzz import campaign, corpus, pathological, verdict  # noqa: E402
from tests.fuzz.pool import Pool  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--inputs", type=int, default=10_000, help="mutants to judge (default 10000)")
    ap.add_argument("--seed", type=int, default=1, help="campaign seed (with an index: one input)")
    ap.add_argument("--start", type=int, default=0, help="first mutant index")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--time-cap", type=float, default=20.0, help="seconds per input (HANG past)")
    ap.add_argument("--memory-cap", type=float, default=3.0, help="GiB of address space per worker")
    ap.add_argument("--corpus", choices=["all", "toolkit", "common-shaders", "repo"], default="all")
    ap.add_argument("--no-glsl", action="store_true", help="skip glslangValidator on accepted ones")
    ap.add_argument("--cgc-every", type=int, default=0, help="ask cgc about every Nth mutant")
    ap.add_argument("--no-cases", action="store_true", help="skip the pathological cases")
    ap.add_argument("--shrink", type=int, default=0, help="shrink up to N new failure kinds")
    ap.add_argument("--table", type=Path, help="also write the tables (Markdown) here")
    ap.add_argument("--chunk", type=int, default=2000, help="progress line every N inputs")
    args = ap.parse_args(argv)

    seeds = corpus.seeds(args.corpus)
    if not seeds:
        print("no seed programs found (see benchmarks/get_corpus.sh)", file=sys.stderr)
        return 2
    verdict.warm()  # the workers are forked from this process: each starts warm
    pool = Pool(args.workers, args.time_cap, int(args.memory_cap * (1 << 30)))
    glsl = not args.no_glsl
    t0 = time.monotonic()
    report = campaign.Report()
    for start in range(args.start, args.start + args.inputs, args.chunk):
        count = min(args.chunk, args.start + args.inputs - start)
        campaign.mutants(seeds, args.seed, start, count, pool, glsl, args.cgc_every, report)
        rate = report.inputs / (time.monotonic() - t0)
        print(f"{report.inputs} inputs, {report.bad_count} failures, {rate:.1f}/s", flush=True)
    cases_text = ""
    if not args.no_cases:
        rows = ["| case | owner | expected | verdict |", "|---|---|---|---|"]
        for case, v in campaign.pathological(pathological.cases(), pool, glsl):
            report.add(f"case {case.name}", v)
            rows.append(
                f"| {case.name} | {case.owner} | {case.expect} {case.code or ''} | "
                f"{v.verdict} {v.detail} |"
            )
        cases_text = "\n".join(rows)
    elapsed = time.monotonic() - t0
    text = report.table() + (f"\n\n{cases_text}" if cases_text else "")
    text += (
        f"\n\n{len(seeds)} seeds, campaign seed {args.seed}, {args.workers} workers, "
        f"{elapsed:.0f} s ({report.inputs / elapsed:.1f} inputs/s)\n"
    )
    print(text)
    if args.table:
        args.table.write_text(text)
    shrunk = 0
    for sig, (_, ident, _) in list(report.failures.items()):
        if shrunk >= args.shrink or not ident[0].isdigit():
            continue
        seed, index = (int(x) for x in ident.split("/"))
        path = campaign.shrink_failure(seeds, seed, index, Pool(1, args.time_cap))
        print(f"shrunk {sig} -> {path.relative_to(REPO)} ({path.stat().st_size} bytes)")
        shrunk += 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
