"""Write runtime_verdicts.json: the Cg runtime's verdict on every toolkit .cgfx effect and on
every effect of tests/cgfx/cases/.

Run from the repository root: ``PYTHONPATH=$PWD:tests/cgfx python3 tests/cgfx/record_verdicts.py``
(needs what ``cgpy.oracle.cg_runtime.unavailable_reason`` asks for: gcc, the Cg Toolkit, GLUT,
Xvfb).
"""

from __future__ import annotations

import json

from runtime import VERDICTS, recorded_paths, verdicts

if __name__ == "__main__":
    found = verdicts(recorded_paths())
    VERDICTS.write_text(json.dumps(found, indent=1, sort_keys=True) + "\n")
    print(f"{VERDICTS}: {len(found)} effects")
