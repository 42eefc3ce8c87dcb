"""Every CgFX effect of the Cg Toolkit, judged by cgpy as NVIDIA's Cg runtime judges it.

``tests/cgfx/runtime_verdicts.json`` holds the runtime's verdicts (Cg 3.1 on Mesa, recorded by
``tests/cgfx/record_verdicts.py``): whether cgCreateEffectFromFile takes the file, with the
first error's code where it does not, and cgValidateTechnique's verdict on each technique.
cgpy must read the same effects, reject the same ones with the matching diagnostic, and find
the same techniques valid; the programs it compiles must pass glslangValidator.  Where cgpy
does not agree yet, the case says why (``DISAGREE``, ``PENDING``).  With the runtime at hand,
the recorded verdicts are checked against a fresh run.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import cgpy.api
from cgpy.core.diagnostics import CgError

sys.path.insert(0, str(Path(__file__).resolve().parent / "cgfx"))
from runtime import TOOLKIT, VERDICTS, effect_path, recorded_paths  # noqa: E402

RECORDED: dict[str, dict] = json.loads(VERDICTS.read_text())
#: the effects at hand: the toolkit's where it is installed, and tests/cgfx/cases/ always
EFFECTS = sorted(k for k in RECORDED if effect_path(k).is_file())
TOOLKIT_EFFECTS = [k for k in EFFECTS if not k.startswith("cases/")]

#: the runtime's codes for the effect errors and cgpy's for the same complaint
RUNTIME_CODES = {"C8001": {"E1200"}, "C1008": {"E1204", "E1209", "E1001"},
                 "C1056": {"E1201", "E1203"}, "C1068": {"E1202"}, "C5222": {"E1208"},
                 "C1060": {"E0201", "E0202", "E1002"},
                 "C1104": {"E1210"}, "C1103": {"E1211"}, "C0000": {"E0013"},
                 "C9999": {"E1201", "E3400"},
                 "C1102": {"E1406"}}  # fmt: skip

#: files cgpy cannot read yet, for language that other work brings (issue 11)
PENDING = {
    "OpenGL/advanced/gs_interp_quad/gs_interp_quad.cgfx": "geometry programs (LINE_ADJ ...)",
    "OpenGL/advanced/gs_md2render/gs_md2shadow.cgfx": "geometry programs (AttribArray<T>)",
    "OpenGL/advanced/gs_quadnormal/gs_quadnormal.cgfx": "geometry programs (TRIANGLE ...)",
    "OpenGL/tessellation/cgfx_tessellation/cgfx_tessellation.cgfx": "tessellation programs",
    "OpenGL/tessellation/terrain_tess/terrain_tess.cgfx": "tessellation programs (precise)",
}

#: where cgpy's verdict differs from the runtime's, and why (docs/compatibility.md lists them):
#: (effect, technique) or (effect, None) for the file; none among the effects cgpy reads now
DISAGREE: dict[tuple[str, str | None], str] = {}


def _case(name: str):
    if name in PENDING:
        return pytest.param(name, marks=pytest.mark.xfail(reason=PENDING[name], strict=False))
    return name


@pytest.mark.parametrize("name", [_case(n) for n in EFFECTS])
def test_effect_verdict_matches_the_runtime(name: str):
    expected = RECORDED[name]
    try:
        compiled = cgpy.api.compile_effect(effect_path(name))
    except CgError as e:
        if expected["effect"] == "ok":
            raise
        codes = [d.code for d in e.diagnostics if d.severity.value == "error"]
        assert codes[0] in RUNTIME_CODES[expected["error"]], e.render()
        assert e.diagnostics[0].span is not None and e.diagnostics[0].span.line > 0
        return
    if expected["effect"] == "fail":
        assert (name, None) in DISAGREE, f"the runtime rejects it ({expected['error']})"
        return
    verdicts = {t.name or "": t.valid for t in compiled.effect.techniques}  # unnamed: ""
    assert sorted(verdicts) == sorted(expected["techniques"])
    for technique, valid in expected["techniques"].items():
        if (name, technique) in DISAGREE:
            assert verdicts[technique] != valid, "now agrees: drop it from DISAGREE"
            continue
        problems = next(
            t.problems for t in compiled.effect.techniques if (t.name or "") == technique
        )
        assert verdicts[technique] == valid, f"{technique}: {problems}"


def test_most_toolkit_effects_are_judged_alike():
    if not TOOLKIT_EFFECTS:
        pytest.skip(f"the Cg Toolkit's examples are not installed ({TOOLKIT})")
    judged = [n for n in TOOLKIT_EFFECTS if n not in PENDING]
    assert len(judged) >= 26
    valid = sum(v for n in judged for v in RECORDED[n]["techniques"].values())
    assert valid >= 15  # the verdicts compared include a good number of valid techniques


GLSLANG = shutil.which("glslangValidator")


#: the effects both judges read (the rest have no programs to check)
READ = [
    n
    for n in EFFECTS
    if n not in PENDING and (RECORDED[n]["effect"] == "ok" or (n, None) in DISAGREE)
]


@pytest.mark.parametrize("name", READ)
def test_programs_of_effects_pass_glslang(name: str, tmp_path: Path):
    if GLSLANG is None:
        pytest.skip("glslangValidator not installed (Debian package glslang-tools)")
    compiled = cgpy.api.compile_effect(effect_path(name))
    for (entry, stage), program in compiled.programs.items():
        path = tmp_path / f"{entry}.{'vert' if stage == 'vertex' else 'frag'}"
        path.write_text(program.glsl)
        r = subprocess.run([GLSLANG, str(path)], capture_output=True, text=True)
        assert r.returncode == 0, f"{entry} ({stage}):\n{r.stdout}{r.stderr}"


@pytest.mark.slow
def test_recorded_verdicts_are_the_runtime_s():
    from cgpy.oracle.cg_runtime import unavailable_reason

    if unavailable_reason() is not None:
        pytest.skip(f"the Cg runtime cannot run here: {unavailable_reason()}")
    if not TOOLKIT_EFFECTS:
        pytest.skip(f"the Cg Toolkit's examples are not installed ({TOOLKIT})")
    from runtime import verdicts

    assert verdicts(recorded_paths()) == RECORDED


def test_the_compatibility_table_is_current():
    if not TOOLKIT_EFFECTS:
        pytest.skip(f"the Cg Toolkit's examples are not installed ({TOOLKIT})")
    from compat_table import table

    doc = (Path(__file__).resolve().parents[1] / "docs" / "compatibility.md").read_text()
    assert table() in doc, (
        "docs/compatibility.md's CgFX table is stale: "
        "PYTHONPATH=$PWD:tests/cgfx python3 tests/cgfx/compat_table.py"
    )
