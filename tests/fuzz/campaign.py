"""A fuzzing campaign: mutants and pathological cases through the pool, tallied; new crashes
shrunk into regression cases; cgc's verdict on a sample tabulated against cgpy's.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import tempfile
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from .corpus import Seed
from .mutate import mutant
from .pathological import Case
from .pool import Pool
from .shrink import shrink
from .verdict import BAD, DIAGNOSTIC, OK, Verdict, judge

REGRESSIONS = Path(__file__).resolve().parent / "regressions"

#: the seeds of the running campaign; set before the pool forks, so workers inherit them
_SEEDS: list[Seed] = []
#: the pathological cases of the running campaign (closures: not sent, inherited)
_CASES: list[Case] = []


def run_mutant(seed: int, index: int, folder: str, glsl: bool, cgc: bool) -> Verdict:
    m = mutant(_SEEDS, seed, index)
    origin = _SEEDS[m.seed_index]
    path = Path(folder) / f"m{seed}_{index}.cg"
    path.write_bytes(m.data)
    try:
        v = judge(str(path), origin.entry, [str(origin.folder)], glsl=glsl)
        v.how = f"{origin.path.name}: {m.how}"
        if cgc:
            v.cgc = cgc_verdict(path, origin.entry, v.stage or _guess_stage(origin), origin.folder)
    finally:
        path.unlink(missing_ok=True)
    return v


def run_case(number: int, folder: str, glsl: bool) -> Verdict:
    case = _CASES[number]
    path = case.make(Path(folder) / case.name.replace(" ", "_").replace("/", "_"))
    v = judge(str(path), case.entry, [], glsl=glsl)
    v.how = case.name
    return v


def run_file(path: str, entry: str, include_dirs: list[str], glsl: bool) -> Verdict:
    return judge(path, entry, include_dirs, glsl=glsl)


def _guess_stage(seed: Seed) -> str:
    text = seed.path.read_bytes()
    if b"fragment" in seed.entry.encode() or b": COLOR" in text and b"POSITION" not in text:
        return "fragment"
    return "vertex"


def cgc_verdict(path: Path, entry: str, stage: str, folder: Path) -> str:
    """cgc's accept/reject in the GLSL profile of the stage (glslv or glslf)."""
    tool = shutil.which("cgc")
    if tool is None:
        return "absent"
    profile = "glslv" if stage == "vertex" else "glslf"
    cmd = [
        tool,
        "-profile",
        profile,
        "-entry",
        entry,
        "-I",
        str(folder),
        "-o",
        "/dev/null",
        str(path),
    ]
    try:
        r = subprocess.run(cmd, capture_output=True, timeout=20)
    except subprocess.TimeoutExpired:
        return "timeout"
    return "accept" if r.returncode == 0 else "reject"


@dataclass
class Report:
    verdicts: Counter[str] = field(default_factory=Counter)
    #: signature -> (count, first input's id, how it was made)
    failures: dict[str, list] = field(default_factory=dict)
    glsl: dict[str, Counter[str]] = field(default_factory=dict)
    cgc: Counter[str] = field(default_factory=Counter)
    inputs: int = 0

    def add(self, ident: str, v: Verdict) -> None:
        self.inputs += 1
        self.verdicts[v.verdict] += 1
        for target, g in v.glsl.items():
            self.glsl.setdefault(target, Counter())[g.split(":")[0].split(" ")[0]] += 1
        if v.bad:
            sig = v.signature()
            entry = self.failures.setdefault(sig, [0, ident, v.how])
            entry[0] += 1
        if v.cgc in ("accept", "reject"):
            mine = "internal" if v.verdict in BAD else ("accept" if v.verdict == OK else "reject")
            self.cgc[f"cgpy {mine} / cgc {v.cgc}"] += 1

    @property
    def bad_count(self) -> int:
        return sum(n for n, _, _ in self.failures.values())

    def table(self) -> str:
        lines = [f"inputs: {self.inputs}", "", "| verdict | inputs |", "|---|---:|"]
        lines += [f"| {k} | {n} |" for k, n in sorted(self.verdicts.items())]
        if self.glsl:
            lines += [
                "",
                "| GLSL target | "
                + " | ".join(["valid", "invalid", "diagnostic", "INTERNAL"])
                + " |",
                "|---|---:|---:|---:|---:|",
            ]
            for target, c in sorted(self.glsl.items()):
                lines.append(
                    f"| {target} | {c['valid']} | {c['invalid']} | {c['diagnostic']} | "
                    f"{c['INTERNAL']} |"
                )
        if self.cgc:
            total = sum(self.cgc.values())
            same = self.cgc["cgpy accept / cgc accept"] + self.cgc["cgpy reject / cgc reject"]
            lines += ["", "| cgpy / cgc (glslv, glslf) | mutants |", "|---|---:|"]
            lines += [f"| {k} | {n} |" for k, n in sorted(self.cgc.items())]
            lines.append(f"| same verdict | {same} of {total} ({100 * same / total:.1f}%) |")
        if self.failures:
            lines += ["", "| failures | inputs | first input | made by |", "|---|---:|---|---|"]
            for sig, (n, ident, how) in sorted(self.failures.items(), key=lambda kv: -kv[1][0]):
                lines.append(f"| {sig} | {n} | {ident} | {how[:60]} |")
        return "\n".join(lines)


def mutants(
    seeds: list[Seed],
    seed: int,
    start: int,
    count: int,
    pool: Pool,
    glsl: bool = True,
    cgc_every: int = 0,
    report: Report | None = None,
) -> Report:
    """Judge mutants ``start .. start+count-1`` of campaign ``seed``."""
    global _SEEDS
    _SEEDS = seeds
    report = report or Report()
    with tempfile.TemporaryDirectory(prefix="cgpy-fuzz-") as folder:
        jobs = (
            (run_mutant, (seed, i, folder, glsl, bool(cgc_every) and i % cgc_every == 0))
            for i in range(start, start + count)
        )
        for job_id, v in pool.map(jobs):
            report.add(f"{seed}/{start + job_id}", v)
    return report


def pathological(cases: list[Case], pool: Pool, glsl: bool = True) -> list[tuple[Case, Verdict]]:
    global _CASES
    _CASES = cases
    with tempfile.TemporaryDirectory(prefix="cgpy-fuzz-cases-") as folder:
        jobs = [(run_case, (i, folder, glsl)) for i in range(len(cases))]
        found = dict(pool.map(jobs))
    return [(c, found[i]) for i, c in enumerate(cases)]


def shrink_failure(seeds: list[Seed], seed: int, index: int, pool: Pool, glsl: bool = True) -> Path:
    """Shrink mutant ``seed/index`` to a small input failing the same way; write it as the next
    regression case (NNN.cg and NNN.json) and return its path."""
    global _SEEDS
    _SEEDS = seeds
    m = mutant(seeds, seed, index)
    origin = seeds[m.seed_index]
    with tempfile.TemporaryDirectory(prefix="cgpy-shrink-") as folder:
        path = Path(folder) / "input.cg"

        def verdict_of(data: bytes) -> Verdict:
            path.write_bytes(data)
            ((_, v),) = pool.map(
                [(run_file, (str(path), origin.entry, [str(origin.folder)], glsl))]
            )
            return v

        want = verdict_of(m.data).signature()
        small = shrink(m.data, lambda d: verdict_of(d).signature() == want)
        uses_includes = b"#include" in small
    REGRESSIONS.mkdir(exist_ok=True)
    number = 1 + max((int(p.stem) for p in REGRESSIONS.glob("[0-9][0-9][0-9].cg")), default=0)
    out = REGRESSIONS / f"{number:03d}.cg"
    out.write_bytes(small)
    meta = {
        "entry": origin.entry,
        "was": want,
        "found_by": f"mutant {seed}/{index} of {origin.path.name} ({m.how})",
        "expect": [OK, DIAGNOSTIC],
        "needs_seed_folder": str(origin.folder) if uses_includes else None,
    }
    out.with_suffix(".json").write_text(json.dumps(meta, indent=1) + "\n")
    return out
