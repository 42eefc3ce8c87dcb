"""Every Cg file under shaders_cg/ is accepted by NVIDIA's cgc in its stage's profiles.

The lab's programs must be what a 2007 student could hand in: accepted by the ARB profiles the
lab ran on (arbvp1/arbfp1) and by cgc's GLSL profiles, without warnings.  The stage comes from
the file name (``*_vertex.cg`` / ``*_fragment.cg``).
"""

from __future__ import annotations

from pathlib import Path

import pytest
from cgc_oracle import PROFILES, find_cgc, run_cgc

ROOT = Path(__file__).resolve().parent.parent
SHADERS = sorted((ROOT / "shaders_cg").rglob("*.cg"))

pytestmark = [
    pytest.mark.cgc,
    pytest.mark.skipif(find_cgc() is None, reason="cgc (NVIDIA Cg Toolkit) is not installed"),
]


def stage_of(path: Path) -> str:
    stem = path.stem
    if stem.endswith("_vertex"):
        return "vertex"
    if stem.endswith("_fragment"):
        return "fragment"
    raise AssertionError(f"{path.name}: name it *_vertex.cg or *_fragment.cg")


CASES = [
    pytest.param(path, profile, id=f"{path.relative_to(ROOT / 'shaders_cg')}-{profile}")
    for path in SHADERS
    for profile in PROFILES[stage_of(path)]
]


def test_there_are_shaders() -> None:
    lab = [p for p in SHADERS if p.parent.name == "lab5"]
    # tasks 1-4, task 5 twice, task 6, two extras: a vertex and a fragment program each
    assert len(lab) == 2 * 9, [p.name for p in lab]


def test_every_program_has_its_partner() -> None:
    for path in SHADERS:
        if path.parent.name == "lab5":
            other = "_fragment" if stage_of(path) == "vertex" else "_vertex"
            partner = path.with_name(path.stem.rsplit("_", 1)[0] + other + ".cg")
            assert partner.exists(), f"{path.name} has no {partner.name}"


@pytest.mark.parametrize(("path", "profile"), CASES)
def test_cgc_accepts(path: Path, profile: str) -> None:
    result = run_cgc(path, profile)
    assert result.accepted, f"cgc -profile {profile} rejects {path.name}:\n{result.stderr}"
    assert result.code.strip(), "cgc accepted the program but generated no code"
    assert not result.warnings, f"cgc warns on {path.name}:\n{result.stderr}"
