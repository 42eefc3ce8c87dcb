"""cgpy: run NVIDIA Cg shaders today.

``cgpy.compile(path_or_text, entry="main", stage=None)`` checks a Cg program and returns a
``CompiledProgram`` with ``.glsl``, ``.parameters``, ``.diagnostics`` and ``.stage``.
Imports are lazy so that ``cgpy`` on the command line starts quickly.
"""

from __future__ import annotations

__version__ = "0.1.0"

# Importing the package does nothing more (no typing, no regex cache): ``cgpy compile``
# answered by a compile server imports it and must cost little more than the interpreter's
# start.  The regular expressions' cache (``core/regex.py``) is primed where a compile begins:
# ``cgpy.api`` (``cgpy.compile``) and ``cli.main.main``.

TYPE_CHECKING = False  # typing's, without importing typing (mypy reads it as typing's)
if TYPE_CHECKING:
    from typing import Any

    from cgpy.api import CompiledProgram, compile

__all__ = ["compile", "CompiledProgram", "__version__"]


def __getattr__(name: str) -> Any:
    if name in ("compile", "CompiledProgram"):
        from cgpy import api

        return getattr(api, name)
    raise AttributeError(name)
