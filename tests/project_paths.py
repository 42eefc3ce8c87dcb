"""Where the project and the optional Cg Toolkit files are, for tests that need the paths.

(Tests import this rather than ``conftest``: a second conftest.py in a subfolder would shadow it.)
"""

from __future__ import annotations

import os
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TOOLKIT_EXAMPLES = Path("/usr/share/doc/nvidia-cg-doc/examples/OpenGL")

#: libretro/common-shaders exported as files (``git archive`` of the mirror); tests that read
#: real presets skip, saying so, where it is not there
COMMON_SHADERS = Path(
    os.environ.get("CGPY_COMMON_SHADERS", str(Path.home() / ".cache/cgpy/common-shaders"))
)
