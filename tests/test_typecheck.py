"""mypy over cgpy/, with the configuration in pyproject.toml: CI runs only pytest, so this is
where the type check runs.  The core, the IR, the checker and the backends are strict."""

from __future__ import annotations

import subprocess
import sys
import tomllib

import pytest
from project_paths import ROOT

STRICT_PACKAGES = {"cgpy.core.*", "cgpy.ir.*", "cgpy.sema.*", "cgpy.backends.*"}
#: mypy --strict's per-module flags (the global ones are set in [tool.mypy] itself)
STRICT_FLAGS = {
    "disallow_any_generics": True,
    "disallow_subclassing_any": True,
    "disallow_untyped_calls": True,
    "disallow_untyped_defs": True,
    "disallow_incomplete_defs": True,
    "disallow_untyped_decorators": True,
    "warn_return_any": True,
    "implicit_reexport": False,
}


def _config() -> dict:
    with open(ROOT / "pyproject.toml", "rb") as f:
        return tomllib.load(f)["tool"]["mypy"]


def test_the_strict_packages_are_strict() -> None:
    config = _config()
    assert config["files"] == ["cgpy"]
    for flag in ("warn_unused_ignores", "warn_redundant_casts", "check_untyped_defs"):
        assert config[flag] is True
    strict = [o for o in config["overrides"] if STRICT_PACKAGES & set(o["module"])]
    assert len(strict) == 1 and set(strict[0]["module"]) == STRICT_PACKAGES
    assert STRICT_FLAGS.items() <= strict[0].items()


def test_mypy_finds_no_errors() -> None:
    pytest.importorskip("mypy", reason="mypy is in the test extra: pip install -e '.[test]'")
    proc = subprocess.run(
        [sys.executable, "-m", "mypy", "--config-file", str(ROOT / "pyproject.toml")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, f"mypy reports:\n{proc.stdout}{proc.stderr}"
