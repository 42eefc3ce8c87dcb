"""A shader's ``#pragma parameter`` lines, read as RetroArch reads them.

``video_shader_resolve_parameters`` (gfx/video_shader_parse.c) reads the shader file's own
lines (not its includes) that start with ``#pragma parameter`` and takes
``NAME "description" initial minimum maximum [step]`` from each (sscanf, so a line that does
not match is skipped).  The converters keep each such line as written: RetroArch's GLSL and
slang drivers read the same syntax from the converted files.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

_LINE = re.compile(
    r'^\s*#\s*pragma\s+parameter\s+(\S{1,63})\s+"([^"]{0,63})"\s+(\S+)\s+(\S+)\s+(\S+)'
    r"(?:\s+(\S+))?"
)


@dataclass(frozen=True)
class Parameter:
    """One ``#pragma parameter`` line."""

    name: str
    description: str
    initial: float
    minimum: float
    maximum: float
    step: float | None
    #: the line as written (without its newline)
    text: str
    line: int


def _number(text: str) -> float | None:
    m = re.match(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?", text)
    return float(m.group()) if m else None


def parse_parameters(text: str) -> list[Parameter]:
    """The ``#pragma parameter`` lines of a shader's text, in order (a name once: the first)."""
    out: dict[str, Parameter] = {}
    for number, line in enumerate(text.splitlines(), start=1):
        m = _LINE.match(line)
        if m is None:
            continue
        values = [_number(v) for v in m.group(3, 4, 5)]
        if any(v is None for v in values):
            continue
        step = _number(m.group(6)) if m.group(6) else None
        initial, minimum, maximum = (v for v in values if v is not None)
        out.setdefault(
            m.group(1),
            Parameter(
                m.group(1), m.group(2), initial, minimum, maximum, step, line.strip(), number
            ),
        )
    return list(out.values())


def read_parameters(path: str | Path) -> list[Parameter]:
    """The ``#pragma parameter`` lines of the shader file ``path``."""
    return parse_parameters(Path(path).read_text(encoding="utf-8", errors="replace"))
