"""The CgFX table of docs/compatibility.md: per toolkit effect and technique, the Cg runtime's
verdict (runtime_verdicts.json) and cgpy's.  ``tests/test_effect_toolkit.py`` checks that the
document holds it as printed here; after a change, paste it in::

    PYTHONPATH=$PWD:tests/cgfx python3 tests/cgfx/compat_table.py
"""

from __future__ import annotations

import json

from runtime import VERDICTS, effect_path

import cgpy.api
from cgpy.core.diagnostics import CgError

HEAD = "| effect | technique | Cg runtime (Mesa) | cgpy |\n|---|---|---|---|"


def _short(problem: str) -> str:
    if "has no profile" in problem:
        return "no profile " + problem.rsplit("'", 2)[1]
    if "cannot be unrolled" in problem:
        return "loop not unrollable (ARB)"
    return problem[:60]


def rows() -> list[str]:
    recorded = json.loads(VERDICTS.read_text())
    out = []
    for name in sorted(k for k in recorded if not k.startswith("cases/")):
        expected = recorded[name]
        try:
            effect = cgpy.api.compile_effect(effect_path(name)).effect
        except CgError as e:
            first = next(d for d in e.diagnostics if d.severity.value == "error")
            theirs = (
                f"rejects the file ({expected['error']})"
                if expected["effect"] == "fail"
                else "reads it"
            )
            out.append(f"| {name} | (all) | {theirs} | rejects the file ({first.code}) |")
            continue
        if expected["effect"] == "fail":
            out.append(f"| {name} | (all) | rejects the file ({expected['error']}) | reads it |")
            continue
        for t in effect.techniques:
            runtime = "valid" if expected["techniques"].get(t.name) else "invalid"
            ours = "valid" if t.valid else "invalid: " + _short(t.problems[0])
            out.append(f"| {name} | {t.name} | {runtime} | {ours} |")
    return out


def table() -> str:
    return HEAD + "\n" + "\n".join(rows())


if __name__ == "__main__":
    print(table())
