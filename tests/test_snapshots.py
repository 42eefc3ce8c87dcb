"""Snapshots of generated code: what cgpy writes for the lab's programs and a few Cg Toolkit
programs, per GLSL target and for the NumPy backend, kept under ``tests/snapshots/`` so that a
change to the output is reviewed as a diff.

A test fails on any difference and prints the unified diff (snapshot → now).  After a change
that is meant to alter the output, regenerate the snapshots and review ``git diff``::

    CGPY_UPDATE_SNAPSHOTS=1 PYTHONPATH=$PWD python3 -m pytest -q tests/test_snapshots.py

Layout: ``tests/snapshots/<target>/<program>.<vert|frag|py>``, ``<target>`` one of ``glsl``,
``glsl-es``, ``glsl-compat``, ``glsl-vulkan``, ``numpy``.  Toolkit programs are compiled from
their folder under the toolkit root (so no machine's path is in the text) and are skipped with
the reason where the toolkit is not installed.
"""

from __future__ import annotations

import difflib
import os
from pathlib import Path

import pytest
from project_paths import ROOT, TOOLKIT_EXAMPLES

import cgpy
from cgpy.backends.glsl.targets import TARGETS

SNAPSHOTS = ROOT / "tests" / "snapshots"
UPDATE = os.environ.get("CGPY_UPDATE_SNAPSHOTS") == "1"
OUTPUTS = [*TARGETS, "numpy"]

#: (snapshot name, root, file relative to the root, entry, stage)
LAB = [
    (f"lab5_{p.stem}", ROOT, f"shaders_cg/lab5/{p.name}", "main",
     "vertex" if p.stem.endswith("vertex") else "fragment")
    for p in sorted((ROOT / "shaders_cg" / "lab5").glob("*.cg"))
]  # fmt: skip
TOOLKIT = [
    ("toolkit_C3E3f_texture", TOOLKIT_EXAMPLES,
     "basic/05_texture_sampling/C3E3f_texture.cg", "C3E3f_texture", "fragment"),
    ("toolkit_C5E4v_twoLights", TOOLKIT_EXAMPLES,
     "basic/11_two_lights_with_structs/C5E4v_twoLights.cg", "C5E4v_twoLights", "vertex"),
    ("toolkit_C7E4f_refraction", TOOLKIT_EXAMPLES,
     "basic/19_cube_map_refraction/C7E4f_refraction.cg", "C7E4f_refraction", "fragment"),
]  # fmt: skip
PROGRAMS = LAB + TOOLKIT


def _generate(root: Path, file: str, entry: str, stage: str, output: str) -> str:
    cwd = os.getcwd()
    os.chdir(root)  # paths in the output (the NumPy docstring) stay relative
    try:
        compiled = cgpy.compile(file, entry=entry, stage=stage)
        return compiled.numpy_source if output == "numpy" else compiled.glsl_output(output).text
    finally:
        os.chdir(cwd)


def _snapshot_path(name: str, stage: str, output: str) -> Path:
    ext = "py" if output == "numpy" else ("vert" if stage == "vertex" else "frag")
    return SNAPSHOTS / output / f"{name}.{ext}"


@pytest.mark.parametrize("output", OUTPUTS)
@pytest.mark.parametrize(("name", "root", "file", "entry", "stage"), PROGRAMS,
                         ids=[p[0] for p in PROGRAMS])  # fmt: skip
def test_generated_code_matches_its_snapshot(name, root, file, entry, stage, output):
    if not (root / file).is_file():
        pytest.skip(f"{file} is not installed under {root} (Cg Toolkit examples)")
    text = _generate(root, file, entry, stage, output)
    path = _snapshot_path(name, stage, output)
    if UPDATE:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    assert path.is_file(), (
        f"no snapshot {path.relative_to(ROOT)}; make it with "
        "CGPY_UPDATE_SNAPSHOTS=1 python3 -m pytest tests/test_snapshots.py"
    )
    expected = path.read_text()
    if text != expected:
        diff = "".join(
            difflib.unified_diff(
                expected.splitlines(keepends=True),
                text.splitlines(keepends=True),
                f"{path.relative_to(ROOT)} (snapshot)",
                f"{file} --target {output} (now)",
            )
        )
        pytest.fail(
            f"generated code differs from its snapshot (if meant, regenerate with "
            f"CGPY_UPDATE_SNAPSHOTS=1 and review the diff):\n{diff}",
            pytrace=False,
        )


def test_every_snapshot_belongs_to_a_program():
    """A snapshot whose program left the list is stale (delete it, or regenerate all)."""
    expected = {_snapshot_path(p[0], p[4], o) for p in PROGRAMS for o in OUTPUTS}
    stale = [p for p in SNAPSHOTS.rglob("*") if p.is_file() and p not in expected]
    assert not stale, f"stale snapshots: {[str(p.relative_to(ROOT)) for p in stale]}"
    assert len(expected) == len(PROGRAMS) * len(OUTPUTS)
