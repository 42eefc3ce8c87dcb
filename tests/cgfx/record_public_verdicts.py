"""Write public_verdicts.json: the Cg runtime's verdict on every public effect that
benchmarks/get_effects.sh fetches (docs/cgfx.md lists the sources).

Run from the repository root, after get_effects.sh:
``PYTHONPATH=$PWD:tests/cgfx python3 tests/cgfx/record_public_verdicts.py``.
"""

from __future__ import annotations

import json

from runtime import PUBLIC, PUBLIC_VERDICTS, verdicts

if __name__ == "__main__":
    found = verdicts(sorted(PUBLIC.rglob("*.cgfx")), base=PUBLIC)
    PUBLIC_VERDICTS.write_text(json.dumps(found, indent=1, sort_keys=True) + "\n")
    print(f"{PUBLIC_VERDICTS}: {len(found)} effects")
