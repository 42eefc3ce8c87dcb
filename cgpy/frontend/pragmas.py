"""``#pragma parameter``: RetroArch's convention for a shader's tunable values.

    #pragma parameter NAME "label" default minimum maximum [step]

RetroArch reads each line with ``sscanf("#pragma parameter %63s \\"%63[^\\"]\\" %f %f %f %f")``
and keeps it when at least five fields match; a missing step is 0.1 × (maximum − minimum)
(``video_shader_resolve_parameters`` in ``gfx/video_shader_parse.c``).  The value reaches the
program as the uniform of that name (shaders declare it under ``#ifdef PARAMETER_UNIFORM``);
cgpy records it in the program's reflection (``CompiledProgram.pragma_parameters``), and the
runners use its default for a uniform nothing else sets.
"""

from __future__ import annotations

import re

from cgpy.core.dataclass import dataclass
from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import Span

#: the sscanf of RetroArch: a name (up to 63 non-space characters), a quoted label (up to 63),
#: then numbers (strtod's forms)
_NUMBER = r"([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)"
_LINE = re.compile(
    r"\s*parameter\s+(\S{1,63})\s+\"([^\"]{1,63})[^\"]*\"" + (r"\s+" + _NUMBER) * 3
    + r"(?:\s+" + _NUMBER + r")?"
)


@dataclass(frozen=True)
class PragmaParameter:
    """One ``#pragma parameter`` line."""

    name: str
    label: str
    default: float
    minimum: float
    maximum: float
    step: float
    span: Span | None = None


def parse_parameter(text: str, span: Span | None = None) -> PragmaParameter | None:
    """The parameter a pragma's text (what follows ``#pragma``) declares, or None when
    RetroArch would not read it."""
    m = _LINE.match(text)
    if m is None:
        return None
    name, label = m.group(1), m.group(2)
    default, low, high = (float(m.group(i)) for i in (3, 4, 5))
    step = float(m.group(6)) if m.group(6) is not None else 0.1 * (high - low)
    return PragmaParameter(name, label, default, low, high, step, span)


def is_parameter_pragma(text: str) -> bool:
    return text.split(None, 1)[:1] == ["parameter"]


def read_pragma(
    written: str, text: str, span: Span, diags: DiagnosticBag, parameters: list[PragmaParameter]
) -> None:
    """A ``#pragma`` line: ``written`` as the file has it, ``text`` its words joined.  A
    ``#pragma parameter`` goes into ``parameters``; any other pragma is W0004 (cgc's profile
    pragmas mean nothing to cgpy)."""
    body = written.split("pragma", 1)[1] if "pragma" in written else text
    if text.count('"') % 2:  # cgc: C0101 EOF/EOL inside preprocessor string
        diags.error("E0008", "the line ends inside the #pragma's string", span)
    elif is_parameter_pragma(body):
        param = parse_parameter(body, span)
        if param is None:
            diags.warning(
                "W3609",
                f"'{written}' is not a parameter RetroArch can read (#pragma "
                'parameter NAME "label" default minimum maximum [step]); ignored',
                span,
            )
        else:
            parameters.append(param)
    else:
        diags.warning("W0004", f"'{written}' ignored: cgpy has no use for pragmas", span)
