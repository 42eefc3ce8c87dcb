"""``cgpy debug``'s output: a ``PixelTrace`` as JSON data (``to_json``) or text (``to_text``).

The JSON fields are documented in docs/debug.md and kept stable.  Values: a scalar is a number,
a vector a list, a matrix a list of rows, a struct an object; NaN and the infinities are the
strings ``"NaN"``, ``"Infinity"``, ``"-Infinity"`` (JSON has no such numbers).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from cgpy.backends.numpy.trace import Event
from cgpy.tools.debug.driver import Fragment, PixelTrace, StageTrace


def value(v: Any) -> Any:
    """A lane value as JSON data."""
    if type(v) is dict:
        return {k: value(x) for k, x in v.items()}
    if type(v) is list or type(v) is tuple:
        return [value(x) for x in v]
    if isinstance(v, np.ndarray):
        if v.ndim == 0:
            return value(v.item())
        return [value(x) for x in v]
    if isinstance(v, np.generic):
        return value(v.item())
    if isinstance(v, float):
        if math.isnan(v):
            return "NaN"
        if math.isinf(v):
            return "Infinity" if v > 0 else "-Infinity"
        return v
    if isinstance(v, bool | int | str) or v is None:
        return v
    return repr(v)


def _where(e: Event) -> tuple[str, int | None]:
    span = e.site.span
    return (span.file, span.line) if span is not None else ("", None)


def step(e: Event) -> dict[str, Any]:
    """One event as a trace step."""
    file, line = _where(e)
    s = e.site
    out: dict[str, Any] = {
        "file": file,
        "line": line,
        "source": s.source,
        "kind": s.kind,
        "function": s.function,
        "writes": {} if s.kind == "branch" else {k: value(x) for k, x in e.values.items()},
        "types": dict(zip(s.names, s.types, strict=False)),
    }
    if s.kind == "branch":
        out["taken"] = e.taken
        out["condition"] = {k: value(x) for k, x in e.values.items()}
    if e.iteration is not None:
        out["iteration"] = e.iteration
    if e.lookups:
        out["lookups"] = [{k: value(x) for k, x in d.items()} for d in e.lookups]
    return out


def trace(t: StageTrace) -> dict[str, Any]:
    out: dict[str, Any] = {"program": t.label, "steps": [step(e) for e in t.events]}
    nf = t.nonfinite
    out["nonfinite"] = (
        None
        if nf is None
        else {
            **{k: v for k, v in step(nf.event).items() if k in ("file", "line", "source")},
            "variable": nf.name,
            "value": value(nf.event.values.get(nf.name)),
            "operands": {k: value(x) for k, x in nf.operands.items()},
        }
    )
    if t.outputs:
        out["outputs"] = {k: value(x) for k, x in t.outputs.items()}
    return out


def _fragment(f: Fragment) -> dict[str, Any]:
    return {"primitive": f.primitive, "discarded": f.discarded, "color": value(f.color)}


def to_json(t: PixelTrace) -> dict[str, Any]:
    """The stable JSON object of one pixel (docs/debug.md)."""
    f = t.fragment
    primitive = None
    if f is not None:
        primitive = {
            "triangle": f.primitive,
            "vertices": t.vertices,
            "attributes": value(t.attributes),
            "window": t.window,
            "barycentric": t.barycentric,
            "perspective": t.perspective,
            "depth_test": {
                "covered": t.covered,
                "rejected": t.covered - 1,
                "shaded": [_fragment(s) for s in t.shaded],
            },
        }
    diff = None
    if t.gpu_color is not None:
        diff = [a - b for a, b in zip(t.color, t.gpu_color, strict=True)]
    return {
        "pixel": list(t.pixel),
        "size": list(t.size),
        "color": t.color,
        "color_float": value(t.color_float),
        "gpu_color": t.gpu_color,
        "gpu_difference": diff,
        "primitive": primitive,
        "vertex": [trace(v) for v in t.vertex],
        "varyings": None if f is None else {k: value(v) for k, v in f.inputs.items()},
        "quad": None if f is None else [list(p) for p in f.quad],
        "fragment": None if f is None else trace(f.trace),
    }


# ----------------------------------------------------------------------------- text


def fmt(v: Any) -> str:
    """A value for people: 4 significant digits, vectors in parentheses, matrices by rows."""
    if type(v) is dict:
        return "{" + ", ".join(f"{k}: {fmt(x)}" for k, x in v.items()) + "}"
    if isinstance(v, np.ndarray) and v.ndim >= 1:
        if v.ndim == 2:
            return "[" + "; ".join(fmt(r) for r in v) + "]"
        return "(" + ", ".join(fmt(x) for x in v) + ")"
    if type(v) is list:
        return "[" + ", ".join(fmt(x) for x in v) + "]"
    if isinstance(v, np.bool_ | bool):
        return "true" if v else "false"
    if isinstance(v, np.integer | int):
        return str(int(v))
    if isinstance(v, np.floating | float):
        return f"{float(v):.4g}"
    return str(v)


def _event_text(e: Event) -> tuple[str, str, str]:
    file, line = _where(e)
    where = f"{Path(file).name}:{line}" if line is not None else "?"
    s = e.site
    src = (s.source or "").strip()
    if s.kind == "branch":
        why = ", ".join(f"{k} = {fmt(x)}" for k, x in e.values.items())
        note = ("taken" if e.taken else "not taken") + (f" ({why})" if why else "")
    elif s.kind == "loop":
        note = f"iteration {e.iteration}"
    elif s.kind == "discard":
        note = "DISCARD"
    else:
        types = dict(zip(s.names, s.types, strict=False))
        prefix = "enter " + s.function + ": " if s.kind == "call" else ""
        if s.kind == "return" and "return" not in s.names:
            prefix = "return: "
        items = [
            f"{k}: {types[k]} = {fmt(x)}" if types.get(k) else f"{k} = {fmt(x)}"
            for k, x in e.values.items()
        ]
        joined = ", ".join(items)
        note = prefix + (joined if len(joined) <= 80 else "\n".join(items))
    for d in e.lookups:
        if "quad" in d:
            note += f"  [{d['intrinsic']}: quad {fmt(d['quad'])} → {fmt(d['result'])}]"
        else:
            note += (
                f"  [{d['intrinsic']}: coord {fmt(d.get('coord'))}, level {fmt(d.get('level'))}"
                f", filter {d.get('filter')} → {fmt(d['result'])}]"
            )
            note += "".join("\n" + line for line in texel_lines(d))
    return where, src, note


def texel_where(tap: dict[str, Any]) -> str:
    """``level 1 (3, 4)`` / ``level 0 face 2 (0, 7)``: where a blended texel is."""
    ijk = ", ".join(str(tap[k]) for k in ("i", "j", "k") if k in tap)
    face = f" face {tap['face']}" if "face" in tap else ""
    return f"level {tap['level']}{face} ({ijk})"


def texel_lines(d: dict[str, Any]) -> list[str]:
    """The texels a traced lookup blended, one a line with its weight (empty when the sampler
    did not report them)."""
    taps = d.get("texels")
    if not taps:
        return []
    blend = d.get("level_weight")
    head = f"    texels ({d.get('arithmetic')} blend"
    head += f", level weight {fmt(blend)})" if blend is not None else ")"
    return [head] + [
        f"      {texel_where(t)} = {fmt(t['value'])} × {fmt(t['weight'])}" for t in taps
    ]


def trace_text(t: StageTrace, title: str) -> list[str]:
    rows = [_event_text(e) for e in t.events]
    wa = max((len(r[0]) for r in rows), default=0)
    wb = min(max((len(r[1]) for r in rows), default=0), 60)
    lines = [title]
    for where, src, note in rows:
        src = src if len(src) <= 60 else src[:57] + "..."
        parts = note.split("\n")
        lines.append(f"  {where:<{wa}}  {src:<{wb}}  {parts[0]}")
        lines += [" " * (6 + wa + wb) + p for p in parts[1:]]
    nf = t.nonfinite
    if nf is not None:
        where, src, _ = _event_text(nf.event)
        ops = ", ".join(f"{k} = {fmt(x)}" for k, x in nf.operands.items())
        lines.append(
            f"  ! first non-finite value: {nf.name} = {fmt(nf.event.values.get(nf.name))}"
            f" at {where}: {src}" + (f"  (operands: {ops})" if ops else "")
        )
    return lines


def to_text(t: PixelTrace) -> str:
    x, y = t.pixel
    out = [f"pixel ({x}, {y}) of {t.size[0]}x{t.size[1]} (from the top-left)"]
    f = t.fragment
    if f is None:
        out.append(f"  no fragment: the background ({t.covered} fragment(s) covered it, none kept)")
    else:
        out.append(f"primitive: triangle {f.primitive}, vertices {t.vertices}")
        for j, attrs in enumerate(t.attributes):
            a = ", ".join(f"{k} = {fmt(v)}" for k, v in attrs.items())
            out.append(f"  v{j} (#{t.vertices[j]}): {a}")
        out.append(
            "  barycentrics: screen "
            + fmt(t.barycentric)
            + ", perspective-correct "
            + fmt(t.perspective)
        )
        discarded = sum(1 for s in t.shaded if s.discarded)
        out.append(
            f"  depth test: {t.covered} fragment(s) covered the pixel; the winner is from "
            f"triangle {f.primitive}, {t.covered - 1} rejected"
            + (f" ({discarded} shaded and discarded)" if discarded else "")
        )
        for j, v in enumerate(t.vertex):
            out += [""] + trace_text(v, f"vertex program, v{j} (#{t.vertices[j]}): {v.label}")
            pos = v.outputs.get("POSITION")
            if pos is not None:
                out.append(f"  → POSITION {fmt(pos)}")
        out += ["", "varyings (perspective-correct, as the fragment program receives them):"]
        for k, val in f.inputs.items():
            out.append(f"  {k:<10} {fmt(val)}")
        out.append(f"  2x2 quad: {', '.join(f'({a}, {b})' for a, b in f.quad)}")
        out += [""] + trace_text(f.trace, f"fragment program: {f.trace.label}")
    out.append("")
    out.append(f"colour: {fmt(np.asarray(t.color_float))} → RGBA8 {t.color}")
    if t.gpu_color is None:
        out.append("GPU:    no OpenGL here")
    else:
        diff = [a - b for a, b in zip(t.color, t.gpu_color, strict=True)]
        out.append(f"GPU:    RGBA8 {t.gpu_color}, difference {diff}")
    return "\n".join(out)
