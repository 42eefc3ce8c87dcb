"""Where the project and the optional Cg Toolkit files are, for tests that need the paths.

(Tests import this rather than ``conftest``: a second conftest.py in a subfolder would shadow it.)
"""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TOOLKIT_EXAMPLES = Path("/usr/share/doc/nvidia-cg-doc/examples/OpenGL")
