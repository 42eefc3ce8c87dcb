"""A worker process running a benchmark's script on one tree of cgpy (its own PYTHONPATH and
folder, bytecode written), asked jobs as JSON lines: so two trees are timed side by side, in
one run, each in a process of its own."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any

from compile import PYTHON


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
