"""Write runtime_verdicts.json: the Cg runtime's verdict on every toolkit .cgfx effect.

Run from the repository root: ``PYTHONPATH=$PWD:tests/cgfx python3 tests/cgfx/record_verdicts.py``
(needs what ``cgpy.oracle.cg_runtime.unavailable_reason`` asks for: gcc, the Cg Toolkit, GLUT,
Xvfb).
"""

from __future__ import annotations

import json

from runtime import TOOLKIT, VERDICTS, verdicts

if __name__ == "__main__":
    found = verdicts(sorted(TOOLKIT.rglob("*.cgfx")))
    VERDICTS.write_text(json.dumps(found, indent=1, sort_keys=True) + "\n")
    print(f"{VERDICTS}: {len(found)} effects")
