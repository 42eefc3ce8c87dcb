"""The environment of a fresh cgpy process in a test: no CGPY_ setting of the caller's, the
test's own cache folder, and this checkout first on the import path."""

from __future__ import annotations

import os
from pathlib import Path

from project_paths import ROOT


def fresh_env(cache_dir: Path) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("CGPY_")}
    env["CGPY_CACHE_DIR"] = str(cache_dir)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), env.get("PYTHONPATH")]))
    return env
