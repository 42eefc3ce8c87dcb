"""The page's control for each uniform it lets a person change: a slider per component, a
colour picker, or a checkbox, with its range.

Ranges come, first to last, from the uniform's annotations in the Cg source (``UIMin``,
``UIMax``, ``UIStep``, ``UIName``, ``UIWidget = "Color"``), from a RetroArch ``#pragma
parameter NAME "label" initial min max [step]`` line, or from the exported value itself
(``default_range``).  The IR keeps no annotations, so they are read from the source text.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from typing import Any

from cgpy.core.dataclass import dataclass

#: a name that says "colour" (a float3/float4 with every component in 0..1 gets a picker)
_COLOUR_NAME = re.compile(r"colou?r|diffuse|ambient|specular|emissi|tint|albedo", re.IGNORECASE)
_ANNOTATION_ITEM = re.compile(r"(\w+)\s+(\w+)\s*=\s*(\"[^\"]*\"|[^;]+);")
_PRAGMA = re.compile(
    r"^\s*#\s*pragma\s+parameter\s+(\w+)\s+\"([^\"]*)\"\s+([-+\d.eE]+)\s+([-+\d.eE]+)"
    r"\s+([-+\d.eE]+)(?:\s+([-+\d.eE]+))?",
    re.MULTILINE,
)


@dataclass(frozen=True)
class Hints:
    """What the source says about one uniform's control."""

    label: str | None = None
    lo: float | None = None
    hi: float | None = None
    step: float | None = None
    colour: bool = False


def annotations_of(source: str, name: str) -> dict[str, str]:
    """The annotations written on ``name`` in ``source`` (``<float UIMin = 0; ...>``), values
    as written (strings without their quotes)."""
    pattern = re.compile(
        r"\b" + re.escape(name) + r"\s*(?::\s*[A-Za-z_][\w.\[\]]*\s*)?<([^<>]*)>"
    )
    out: dict[str, str] = {}
    for m in pattern.finditer(source):
        for item in _ANNOTATION_ITEM.finditer(m.group(1)):
            out[item.group(2)] = item.group(3).strip().strip('"')
    return out


def _number(text: str | None) -> float | None:
    if text is None:
        return None
    try:
        value = float(text.strip().rstrip("fFhH"))
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def hints(sources: Sequence[str], name: str) -> Hints:
    """The hints for uniform ``name`` (a leaf's Cg name; annotations sit on its root)."""
    root = re.split(r"[.\[]", name, maxsplit=1)[0]
    for text in sources:
        notes = annotations_of(text, root)
        if notes:
            widget = notes.get("UIWidget", "").lower()
            return Hints(
                label=notes.get("UIName"),
                lo=_number(notes.get("UIMin")),
                hi=_number(notes.get("UIMax")),
                step=_number(notes.get("UIStep")),
                colour=widget in ("color", "colour"),
            )
    for text in sources:
        for m in _PRAGMA.finditer(text):
            if m.group(1) == root:
                return Hints(
                    label=m.group(2) or None,
                    lo=_number(m.group(4)),
                    hi=_number(m.group(5)),
                    step=_number(m.group(6)),
                )
    return Hints()


def _nice(x: float) -> float:
    """The smallest of 1, 2, 5 times a power of ten that is at least ``x`` (> 0)."""
    exponent = math.floor(math.log10(x))
    for m in (1.0, 2.0, 5.0, 10.0):
        if m * 10.0**exponent >= x * (1 - 1e-12):
            return m * 10.0**exponent
    return 10.0 ** (exponent + 1)


def default_range(values: Sequence[float], signed: bool) -> tuple[float, float]:
    """A slider range that holds every value with room to move: 0..1 for values in 0..1,
    else 0..(a round number past twice the largest); -m..m where a value is negative; for a
    direction (``signed``: normalised or orbiting) -m..m with m past twice the largest."""
    biggest = max((abs(v) for v in values), default=0.0)
    if signed:  # a direction: room to turn it every way, the value well inside
        top = _nice(2.0 * biggest) if biggest > 0.0 else 1.0
        return -top, top
    top = 1.0 if biggest <= 1.0 else _nice(2.0 * biggest)
    return (-top, top) if any(v < 0 for v in values) else (0.0, top)


def control_for(
    name: str,
    kind: str,
    values: Sequence[float],
    *,
    sources: Sequence[str],
    direction: bool = False,
) -> dict[str, Any] | None:
    """The control of a uniform of ``kind`` (``float``, ``int``, ``bool``) holding ``values``
    (1 to 4 components), or None where it gets none (matrices, arrays, values that are not
    finite)."""
    if not 1 <= len(values) <= 4 or not all(math.isfinite(v) for v in values):
        return None
    h = hints(sources, name)
    label = h.label or name
    if kind == "bool":
        return {"type": "checkbox", "label": label}
    in_unit = all(0.0 <= v <= 1.0 for v in values)
    if kind == "float" and len(values) in (3, 4) and (h.colour or _COLOUR_NAME.search(name)):
        if in_unit or h.colour:
            return {"type": "colour", "label": label, "alpha": len(values) == 4}
    lo, hi = default_range(values, direction)
    if h.lo is not None:
        lo = h.lo
    if h.hi is not None:
        hi = h.hi
    lo, hi = min(lo, *values), max(hi, *values)
    if hi <= lo:
        hi = lo + 1.0
    if kind == "int":
        step = max(1.0, round(h.step or 1.0))
    else:
        step = h.step or (hi - lo) / 1000.0
    return {"type": "slider", "label": label, "min": lo, "max": hi, "step": step}
