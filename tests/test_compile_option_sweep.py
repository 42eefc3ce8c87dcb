"""``cgpy compile`` and ``cgpy inspect`` of every file under shaders_cg/ and examples/ with the
options the CLI has: whatever the verdict (a program, a located error, a usage error), never a
Python traceback or an internal error (exit 70), and exit 0, 1 or 2 only.

The full matrix (every file x target x stage, and every file with each option: about 3,400
runs, a few minutes on the 2-core VM) is ``slow``; the default run keeps a slice of it: every
file with the default options and one program and the effect with each option.  Found by the
sweep: ``--interface x=,`` was an internal error (IndexError), now a usage error
(``tests/test_interfaces.py``).
"""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest

from cgpy.cli.main import main

ROOT = Path(__file__).resolve().parent.parent
FILES = sorted(
    p for folder in ("shaders_cg", "examples") for p in (ROOT / folder).rglob("*") if p.is_file()
)
TARGETS = ["glsl", "glsl-es", "glsl-compat", "glsl-vulkan", "numpy"]
STAGES = [None, "vertex", "fragment", "geometry", "tess-control", "tess-eval"]
#: each option with values that work and values that must be refused cleanly
OPTIONS = [
    ["--werror"], ["-posinv"], ["-D", "X=1"], ["-DX="], ["-I", "/nonexistent"],
    ["--interface", "a=b"], ["--interface", "bad"], ["--technique", "T"],
    ["--technique", "nosuch"], ["--pass", "1"], ["--pass", "99"], ["--pass", "-1"],
    ["--entry", "main"], ["--entry", "nosuch"], ["--entry", "main_fragment"], ["-oglsl"],
    ["-o", "{tmp}/out.txt"], ["--out-dir", "{tmp}/d"], ["-o", "/nonexistent/dir/out"],
    ["--entry", "main", "--technique", "T"],
]  # fmt: skip


def _clean(argv: list[str], capsys, tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setenv("CGPY_DEBUG", "1")  # an unexpected exception escapes main: a failure
    monkeypatch.chdir(tmp_path)  # what a command writes next to the working folder stays there
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    try:
        code = main(argv)
    except SystemExit as e:  # argparse's usage errors
        code = e.code
    err = capsys.readouterr().err
    assert code in (0, 1, 2), (argv, code, err)
    assert "Traceback" not in err and "internal error" not in err, (argv, err)


def _name(p: Path) -> str:
    return str(p.relative_to(ROOT))


@pytest.mark.parametrize("path", FILES, ids=_name)
@pytest.mark.parametrize("command", ["compile", "inspect"])
def test_every_file_compiles_or_is_refused_cleanly(path, command, capsys, tmp_path, monkeypatch):
    _clean([command, str(path)], capsys, tmp_path, monkeypatch)


SLICE = [ROOT / "shaders_cg/lab5/task4_fragment.cg", ROOT / "examples/effects/toon_outline.cgfx"]


@pytest.mark.parametrize("option", OPTIONS, ids=" ".join)
@pytest.mark.parametrize("path", SLICE, ids=_name)
def test_each_option_on_a_program_and_an_effect(path, option, capsys, tmp_path, monkeypatch):
    _clean(["compile", str(path), *option], capsys, tmp_path, monkeypatch)


@pytest.mark.slow
@pytest.mark.parametrize("path", FILES, ids=_name)
def test_every_file_with_every_target_stage_and_option(path, capsys, tmp_path, monkeypatch):
    for target, stage in itertools.product(TARGETS, STAGES):
        _clean(["compile", str(path), "--target", target] + (["--stage", stage] if stage else []),
               capsys, tmp_path, monkeypatch)  # fmt: skip
    for option in OPTIONS:
        _clean(["compile", str(path), *option], capsys, tmp_path, monkeypatch)
        _clean(["compile", str(path), "--stage", "fragment", *option], capsys, tmp_path,
               monkeypatch)  # fmt: skip


def test_the_sweep_sees_the_files():
    # the folders exist in a checkout: an empty sweep would pass for nothing
    assert sum(p.suffix == ".cg" for p in FILES) >= 20 and any(p.suffix == ".cgfx" for p in FILES)
    assert all(p.is_file() for p in SLICE)
