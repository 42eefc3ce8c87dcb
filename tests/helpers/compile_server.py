"""A compile server (``cgpy server``) of a test's own runtime folder, and ways to run ``cgpy``
beside it and to look at its processes (``/proc``)."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

from helpers.fresh_env import fresh_env
from project_paths import ROOT

#: seconds a ``cgpy`` command of a test may take
TIMEOUT = 120


class Server:
    """A server in its own runtime folder, and ways to run ``cgpy`` beside it."""

    def __init__(
        self, root: Path, python: list[str] | None = None, cache: Path | None = None
    ) -> None:
        self.root = root
        self.python = python or [sys.executable]
        self.env = fresh_env(cache or root / "cache")
        self.env["CGPY_RUNTIME_DIR"] = str(root / "run")

    def cgpy(
        self,
        *args: str,
        served: bool = True,
        cwd: Path | None = None,
        stdin: bytes | None = None,
        env: dict[str, str] | None = None,
        timeout: float = TIMEOUT,
    ) -> subprocess.CompletedProcess[bytes]:
        """``cgpy ARGS`` as the console script runs it; ``served=False``: in process."""
        run_env = dict(self.env if env is None else env)
        if not served:
            run_env["CGPY_NO_SERVER"] = "1"
        return subprocess.run(
            [*self.python, "-m", "cgpy.cli.main", *args],
            input=stdin,
            capture_output=True,
            env=run_env,
            cwd=cwd or self.root,
            timeout=timeout,
        )

    def control(self, action: str, *more: str) -> subprocess.CompletedProcess[bytes]:
        return self.cgpy("server", action, *more)

    def compiles(self) -> int | None:
        """The server's count of compiles, or None where none runs."""
        proc = self.control("status")
        if proc.returncode != 0:
            return None
        words = proc.stdout.decode().replace(",", " ").split()
        return int(words[words.index("compiles") - 1])

    def pid(self) -> int | None:
        proc = self.control("status")
        if proc.returncode != 0:
            return None
        return int(proc.stdout.decode().split("pid ")[1].split(",")[0])

    def start(self, *more: str) -> None:
        proc = self.control("start", *more)
        assert proc.returncode == 0, proc.stderr.decode()
        assert b"compile server started" in proc.stdout, proc.stdout

    def stop(self) -> None:
        pid = self.pid()
        self.control("stop")
        if pid is not None and alive(pid):
            time.sleep(0.5)
            if alive(pid):
                os.kill(pid, signal.SIGKILL)


def alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(")")[-1].split()[0] != "Z"
    except OSError:
        return False


def children(pid: int) -> list[int]:
    out: list[int] = []
    for task in os.listdir(f"/proc/{pid}/task"):
        with open(f"/proc/{pid}/task/{task}/children") as f:
            out.extend(int(x) for x in f.read().split())
    return out


def package_copy(root: Path) -> Path:
    """A copy of the package and the grammar under ``root``, to change under a running
    server (its folder, for an import path)."""
    tree = root / "tree"
    shutil.copytree(ROOT / "cgpy", tree / "cgpy", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(ROOT / "grammar", tree / "grammar")
    return tree


def server_importing(root: Path, *first: Path, cache: Path | None = None) -> Server:
    """A server whose import path starts with ``first`` (in place of this checkout)."""
    srv = Server(root, cache=cache)
    rest = srv.env["PYTHONPATH"].split(os.pathsep)[1:]
    srv.env["PYTHONPATH"] = os.pathsep.join([*map(str, first), *rest])
    return srv
