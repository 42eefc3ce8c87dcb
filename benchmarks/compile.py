"""Compile speed: in-process time per program, and whole-process `cgpy compile` against `cgc`.

Run: python benchmarks/compile.py [--repeats N]
Prints, side by side in one run over the corpus (the Cg Toolkit examples cgc accepts and the
lab's programs): the median in-process compile time per program (targets: <= 5 ms), and the
median whole-process time of `cgpy compile` and of `cgc` on the same files (target <= 2x cgc).
"""

from __future__ import annotations

import argparse
import compileall
import json
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MANIFEST = ROOT / "tests" / "corpus" / "toolkit_manifest.json"


def corpus() -> list[tuple[Path, str, str]]:
    items: list[tuple[Path, str, str]] = []
    if MANIFEST.is_file():
        data = json.loads(MANIFEST.read_text())
        root = Path(data["root"])
        for prog in data["programs"]:
            profile = "glslv" if prog["stage"] == "vertex" else "glslf"
            if prog["cgc"].get(profile, {}).get("accepted") and (root / prog["file"]).is_file():
                items.append((root / prog["file"], prog["entry"], prog["stage"]))
    for f in sorted((ROOT / "shaders_cg" / "lab5").glob("*.cg")):
        items.append((f, "main", "vertex" if "vertex" in f.name else "fragment"))
    return items


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--process-files", type=int, default=8, help="files for the whole-process runs")
    args = ap.parse_args()
    import cgpy

    items = corpus()
    per_program = []
    failures = 0
    for path, entry, stage in items:
        times = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            try:
                _ = cgpy.compile(path, entry=entry, stage=stage).glsl
            except Exception:  # noqa: BLE001 - a benchmark reports, it does not stop
                failures += 1
                break
            times.append(time.perf_counter() - t0)
        if times:
            per_program.append(statistics.median(times))
    print(f"corpus: {len(items)} programs, {failures} failed to compile")
    if per_program:
        print(
            f"in-process compile (parse+check+GLSL), median per program: "
            f"{statistics.median(per_program) * 1e3:.2f} ms (max {max(per_program) * 1e3:.2f} ms)"
            "   target <= 5 ms"
        )

    cgc = shutil.which("cgc")
    sample = items[: args.process_files]
    cgpy_cmd = [sys.executable, "-m", "cgpy.cli.main", "compile"]
    # an installed package has its bytecode compiled; PYTHONDONTWRITEBYTECODE (set in some
    # sandboxes) would make every run recompile cgpy's sources, so compile them once here
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    compileall.compile_dir(str(ROOT / "cgpy"), quiet=1)
    python_alone = [sys.executable, "-c", "pass"]

    def whole(cmd_for) -> float:  # type: ignore[no-untyped-def]
        runs = []
        for path, entry, stage in sample:
            cmd = cmd_for(path, entry, stage)
            for _ in range(args.repeats):
                t0 = time.perf_counter()
                subprocess.run(cmd, capture_output=True, env=env)
                runs.append(time.perf_counter() - t0)
        return statistics.median(runs)

    bare = whole(lambda p, e, s: python_alone)
    print(
        f"whole-process python -c pass, median: {bare * 1e3:.1f} ms (the floor for any Python CLI)"
    )

    ours = whole(lambda p, e, s: [*cgpy_cmd, str(p), "--entry", e, "--stage", s])
    print(f"whole-process cgpy compile, median: {ours * 1e3:.1f} ms")
    if cgc:
        theirs = whole(
            lambda p, e, s: [
                cgc,
                "-profile",
                "glslv" if s == "vertex" else "glslf",
                "-entry",
                e,
                str(p),
            ]
        )
        print(f"whole-process cgc,          median: {theirs * 1e3:.1f} ms")
        print(f"ratio cgpy / cgc: {ours / theirs:.2f}x   target <= 2x")
    else:
        print("cgc not installed: no whole-process comparison")
    return 0


if __name__ == "__main__":
    sys.exit(main())
