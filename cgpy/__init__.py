"""cgpy: run NVIDIA Cg shaders today.

``cgpy.compile(path_or_text, entry="main", stage=None)`` checks a Cg program and returns a
``CompiledProgram`` with ``.glsl``, ``.parameters``, ``.diagnostics`` and ``.stage``.
Imports are lazy so that ``cgpy`` on the command line starts quickly.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from cgpy.core import regex as _regex

__version__ = "0.1.0"

# before any cgpy module compiles its patterns: re finds those earlier processes compiled made
_regex.prime()

if TYPE_CHECKING:
    from cgpy.api import CompiledProgram, compile

__all__ = ["compile", "CompiledProgram", "__version__"]


def __getattr__(name: str) -> Any:
    if name in ("compile", "CompiledProgram"):
        from cgpy import api

        return getattr(api, name)
    raise AttributeError(name)
