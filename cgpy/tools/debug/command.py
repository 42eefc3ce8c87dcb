"""The ``cgpy debug`` command line for a pixel, for the commands that point at one
(``cgpy run --check`` prints it for its first NaN pixel)."""

from __future__ import annotations

import shlex


def debug_command(source: str | list[str], x: int, y: int, frame: int = 0) -> str:
    """``cgpy debug FILES --pixel X,Y [--frame N]``, quoted for a POSIX shell."""
    files = [source] if isinstance(source, str) else list(source)
    parts = ["cgpy", "debug", *files, "--pixel", f"{x},{y}"]
    if frame:
        parts += ["--frame", str(frame)]
    return " ".join(shlex.quote(p) for p in parts)
