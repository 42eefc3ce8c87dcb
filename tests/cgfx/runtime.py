"""NVIDIA's Cg runtime as the judge of CgFX effects: builds ``effect_probe.c`` and reads its
verdicts (does cgCreateEffectFromFile take the file; which techniques cgValidateTechnique
passes).  ``record_verdicts.py`` writes them for the toolkit's effects to
``runtime_verdicts.json``, the facts ``tests/test_effect_toolkit.py`` compares cgpy with; and
for the small effects of ``cases/``."""

from __future__ import annotations

import hashlib
import os
import re
import subprocess
import tempfile
from pathlib import Path

from cgpy.oracle.cg_runtime import LIBS, unavailable_reason

HERE = Path(__file__).resolve().parent
PROBE = HERE / "effect_probe.c"
VERDICTS = HERE / "runtime_verdicts.json"
TOOLKIT = Path("/usr/share/doc/nvidia-cg-doc/examples")
#: small effects written for the edges the toolkit does not show (bad states, program arrays)
CASES = HERE / "cases"
#: the public effects benchmarks/get_effects.sh fetches (docs/cgfx.md lists their sources)
PUBLIC = Path(os.environ.get("CGPY_EFFECTS", str(Path.home() / ".cache/cgpy/effects")))
PUBLIC_VERDICTS = HERE / "public_verdicts.json"


def effect_path(key: str) -> Path:
    """The file a verdict's key names: ``cases/NAME.cgfx`` here, else a toolkit example."""
    return HERE / key if key.startswith("cases/") else TOOLKIT / key


def recorded_paths() -> list[Path]:
    """Every effect the verdicts cover: the toolkit's (where installed) and the cases."""
    toolkit = sorted(TOOLKIT.rglob("*.cgfx")) if TOOLKIT.is_dir() else []
    return toolkit + sorted(CASES.glob("*.cgfx"))


def probe_binary() -> Path:
    reason = unavailable_reason()
    if reason:
        raise RuntimeError(f"the Cg runtime cannot run here: {reason}")
    digest = hashlib.sha256(PROBE.read_bytes()).hexdigest()[:16]
    binary = Path(tempfile.gettempdir()) / f"cgpy-effect-probe-{digest}" / "effect_probe"
    if not binary.is_file():
        binary.parent.mkdir(parents=True, exist_ok=True)
        subprocess.run(["gcc", "-O1", "-o", str(binary), str(PROBE), *LIBS], check=True)
    return binary


def verdicts(paths: list[Path], base: Path | None = None) -> dict[str, dict]:
    """Per file (its path relative to ``base``, else to the toolkit's examples, or
    ``cases/NAME``): ``effect`` ok or fail, ``error`` the first error code of a failure
    (C8001), ``techniques`` name -> valid."""
    # one probe process a file under one X server: the runtime keeps state across effects of
    # a context, and after a `-noentry` program a later effect can crash it (measured)
    script = 'for f in "$@"; do "$0" "$f" || exit 1; done'
    out = subprocess.run(
        ["xvfb-run", "-a", "sh", "-c", script, str(probe_binary()), *map(str, paths)],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    found: dict[str, dict] = {}
    current: dict | None = None
    for line in out.splitlines():
        fields = line.split("\t")
        if fields[0] == "FILE":
            path = Path(fields[1])
            root = base or (TOOLKIT if path.is_relative_to(TOOLKIT) else HERE)
            key = str(path.relative_to(root))
            error = re.search(r"error (C\d{4})", fields[3]) if len(fields) > 3 else None
            current = {
                "effect": fields[2],
                "error": error.group(1) if error else None,
                "techniques": {},
            }
            found[key] = current
        elif fields[0] == "TECH" and current is not None:
            current["techniques"][fields[1]] = fields[2] == "valid"
    return found
