"""A worker process running a benchmark's script on one tree of cgpy (its own PYTHONPATH and
folder, bytecode written), asked jobs as JSON lines: so two trees are timed side by side, in
one run, each in a process of its own."""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import tempfile
from pathlib import Path
from typing import Any

from compile import PYTHON, ROOT, Item, corpus, libretro


class TreeWorker:
    """``script`` (read a JSON job a line from stdin, print a JSON answer a line) on ``tree``."""

    def __init__(self, tree: Path, script: str) -> None:
        env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
        env["PYTHONPATH"] = str(tree)
        self.proc = subprocess.Popen(
            [PYTHON, "-c", script], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
            env=env, cwd=str(tree),
        )  # fmt: skip

    def ask(self, job: dict[str, Any]) -> Any:
        assert self.proc.stdin and self.proc.stdout
        self.proc.stdin.write(json.dumps(job) + "\n")
        self.proc.stdin.flush()
        return json.loads(self.proc.stdout.readline())

    def close(self) -> None:
        assert self.proc.stdin
        self.proc.stdin.close()
        self.proc.wait()


def side_by_side(
    doc: str, script: str, prefix: str
) -> tuple[argparse.Namespace, Path, dict[str, TreeWorker], dict[str, list[Item]]]:
    """The start of a benchmark that times this tree against ``--against``'s: its arguments
    (``--against``, ``--libretro``, ``--repeats``), a scratch folder, a worker running ``script``
    on each tree ("this", "other"), and the programs by group (the toolkit and lab, the first
    ``--libretro`` libretro files)."""
    ap = argparse.ArgumentParser(description=doc)
    ap.add_argument("--against", type=Path, required=True, help="the other tree's root")
    ap.add_argument("--libretro", type=int, default=60)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix=prefix))
    trees = {"this": ROOT, "other": args.against.resolve()}
    workers = {name: TreeWorker(tree, script) for name, tree in trees.items()}
    print(f"load average at the start: {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs")
    print(f"this tree: {ROOT}; other: {trees['other']}")
    groups = {"toolkit + lab": corpus(), "libretro": libretro(tmp, args.libretro)}
    return args, tmp, workers, groups


def ask_in_turn(workers: dict[str, TreeWorker], job: dict[str, Any], k: int) -> dict[str, Any]:
    """Each worker's answer to ``job``, the one asked first alternating with ``k`` (so that
    neither tree always runs on the caches the other warmed)."""
    order = list(workers) if k % 2 == 0 else list(reversed(workers))
    return {name: workers[name].ask(job) for name in order}
