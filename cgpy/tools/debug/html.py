"""``cgpy debug --html``: one self-contained page per run (no scripts, no external files).

Per pixel: the colour (CPU and GPU), the primitive and the depth test, the rendered image with
the pixel marked, a zoomed crop around it, the varyings, and the vertex and fragment sources
with each executed line annotated in the margin with the values it wrote (the last time it ran,
and how many times it ran).
"""

from __future__ import annotations

import base64
import html
import io
from collections.abc import Sequence
from typing import Any

import numpy as np

from cgpy.backends.numpy.trace import Event
from cgpy.tools.debug.driver import PixelTrace, StageTrace
from cgpy.tools.debug.report import fmt, texel_where

#: the crop's half size in pixels, and its magnification
CROP, ZOOM = 8, 16

_STYLE = """
body { font: 14px/1.4 system-ui, sans-serif; margin: 1.5em; color: #222; background: #fafafa; }
h1 { font-size: 1.4em; } h2 { font-size: 1.15em; margin-top: 1.6em; }
.row { display: flex; gap: 2em; flex-wrap: wrap; align-items: flex-start; }
.frame { position: relative; display: inline-block; line-height: 0; }
.frame img { image-rendering: pixelated; border: 1px solid #999; }
.marker { position: absolute; border: 2px solid #ff2a6d; box-sizing: border-box;
          pointer-events: none; }
.swatch { display: inline-block; width: 2.2em; height: 1.2em; vertical-align: middle;
          border: 1px solid #555; margin-right: .4em; }
table.src { border-collapse: collapse; font: 13px/1.35 ui-monospace, monospace; }
table.src td { padding: 0 .6em; vertical-align: top; white-space: pre; }
table.src td.n { color: #999; text-align: right; user-select: none; }
table.src tr.ran td.code { background: #eef6ff; }
table.src tr.bad td { background: #ffe3e3; }
table.src td.vals { color: #0b5394; white-space: normal; max-width: 48em; }
table.kv td { padding: 0 .8em 0 0; font: 13px ui-monospace, monospace; }
.note { color: #a00; font-weight: bold; }
"""


def _png(rgba: np.ndarray) -> str:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgba, dtype=np.uint8), "RGBA").save(buf, "PNG")
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def _swatch(rgba: Sequence[int] | None) -> str:
    if rgba is None:
        return "<span>no OpenGL here</span>"
    r, g, b, a = rgba
    return f'<span class="swatch" style="background: rgb({r},{g},{b})"></span>{list(rgba)}'


def _annotations(events: Sequence[Event]) -> dict[tuple[str, int], tuple[int, str]]:
    """(file, line) → (times it ran, the last note) for the margin."""
    out: dict[tuple[str, int], tuple[int, str]] = {}
    for e in events:
        span = e.site.span
        if span is None:
            continue
        key = (span.file, span.line)
        s = e.site
        if s.kind == "branch":
            note = "taken" if e.taken else "not taken"
        elif s.kind == "loop":
            note = f"iteration {e.iteration}"
        elif s.kind == "discard":
            note = "DISCARD"
        else:
            note = ", ".join(f"{k} = {fmt(v)}" for k, v in e.values.items())
            if s.kind == "call":
                note = "enter: " + note
            elif s.kind == "return" and "return" not in s.names:
                note = "return: " + note
        for d in e.lookups:
            note += f" [{d['intrinsic']} → {fmt(d['result'])}]"
        # a function's return at its header line is not another run of that line
        count = out.get(key, (0, ""))[0] + (0 if s.kind == "return" and key in out else 1)
        previous = out.get(key, (0, ""))[1]
        # a line that runs several hooks (a call's entry and its return) keeps both notes
        if previous and s.kind == "return" and previous.startswith("enter"):
            note = previous + "; " + note
        out[key] = (count, note)
    return out


def _source_table(trace: StageTrace, program: Any) -> str:
    notes = _annotations(trace.events)
    bad = None
    if trace.nonfinite is not None and trace.nonfinite.event.site.span is not None:
        sp = trace.nonfinite.event.site.span
        bad = (sp.file, sp.line)
    files = list(dict.fromkeys(f for f, _ in notes))
    sources = getattr(program.compiled, "sources", None)
    parts = []
    for name in files:
        src = sources.get(name) if sources is not None else None
        if src is None:
            continue
        rows = []
        for i, text in enumerate(src.lines, start=1):
            count, note = notes.get((name, i), (0, ""))
            cls = "bad" if (name, i) == bad else ("ran" if count else "")
            times = f"×{count} " if count > 1 else ""
            rows.append(
                f'<tr class="{cls}"><td class="n">{i}</td>'
                f'<td class="code">{html.escape(text.rstrip())}</td>'
                f'<td class="vals">{html.escape(times + note)}</td></tr>'
            )
        parts.append(f'<h3>{html.escape(name)}</h3><table class="src">{"".join(rows)}</table>')
    if trace.nonfinite is not None:
        nf = trace.nonfinite
        span = nf.event.site.span
        where = f"{span.file}:{span.line}" if span else "?"
        ops = ", ".join(f"{k} = {fmt(v)}" for k, v in nf.operands.items())
        parts.insert(
            0,
            f'<p class="note">first non-finite value: {html.escape(nf.name)} at '
            f"{html.escape(where)} (operands: {html.escape(ops)})</p>",
        )
    return "".join(parts)


def _texel_swatch(value: Any) -> str:
    r, g, b = (int(round(min(max(float(c), 0.0), 1.0) * 255)) for c in list(value)[:3])
    return f'<span class="swatch" style="background: rgb({r},{g},{b})"></span>'


def _lookups(trace: StageTrace) -> str:
    """The fragment's texture lookups: coordinate, level, and the texels blended with their
    weights (a swatch each), where the sampler reported them."""
    parts = []
    for e in trace.events:
        for d in e.lookups:
            taps = d.get("texels")
            if not taps:
                continue
            span = e.site.span
            where = f"{span.file}:{span.line}" if span is not None else "?"
            blend = d.get("level_weight")
            head = (
                f"{d['intrinsic']} at {where}: coord {fmt(d.get('coord'))}, level "
                f"{fmt(d.get('level'))}, filter {d.get('filter')}, {d.get('arithmetic')} blend"
                + (f", level weight {fmt(blend)}" if blend is not None else "")
                + f" → {fmt(d['result'])}"
            )
            rows = "".join(
                f"<tr><td>{_texel_swatch(tap['value'])}{html.escape(texel_where(tap))}</td>"
                f"<td>{html.escape(fmt(tap['value']))}</td>"
                f"<td>× {html.escape(fmt(tap['weight']))}</td></tr>"
                for tap in taps
            )
            parts.append(
                f'<p>{html.escape(head)}</p><table class="kv texels">'
                f"<tr><th>texel</th><th>value</th><th>weight</th></tr>{rows}</table>"
            )
    if not parts:
        return ""
    return '<h2>texture lookups</h2><div class="lookups">' + "".join(parts) + "</div>"


def _pixel_section(t: PixelTrace, vertex: Any, fragment: Any) -> str:
    x, y = t.pixel
    w, h = t.size
    out = [f'<section id="pixel-{x}-{y}"><h1>cgpy debug: pixel ({x}, {y}) of {w}×{h}</h1>']
    out.append('<table class="kv">')
    out.append(f"<tr><td>colour (CPU)</td><td>{_swatch(t.color)}</td></tr>")
    out.append(f"<tr><td>colour (GPU)</td><td>{_swatch(t.gpu_color)}</td></tr>")
    out.append(
        f"<tr><td>before the clamp</td><td>{html.escape(fmt(np.asarray(t.color_float)))}</td></tr>"
    )
    f = t.fragment
    if f is None:
        out.append("<tr><td>primitive</td><td>none: the background</td></tr>")
    else:
        out.append(
            f"<tr><td>primitive</td><td>triangle {f.primitive}, vertices {t.vertices}; "
            f"{t.covered} fragment(s) covered the pixel, {t.covered - 1} rejected</td></tr>"
        )
        out.append(
            f"<tr><td>barycentrics</td><td>perspective-correct {fmt(t.perspective)}</td></tr>"
        )
    out.append("</table>")
    if t.image is not None:
        scale = max(1, 512 // max(w, h))
        marker = max(4, scale + 4)
        out.append('<div class="row"><div><h2>the frame</h2><div class="frame">')
        out.append(
            f'<img id="frame" src="{_png(t.image)}" width="{w * scale}" height="{h * scale}" '
            'alt="the rendered frame">'
        )
        left, top = x * scale - (marker - scale) // 2, y * scale - (marker - scale) // 2
        out.append(
            f'<div class="marker" style="left:{left}px;top:{top}px;width:{marker}px;'
            f'height:{marker}px"></div></div></div>'
        )
        crop = np.zeros((2 * CROP + 1, 2 * CROP + 1, 4), np.uint8)
        crop[..., 3] = 255
        y0, x0 = y - CROP, x - CROP
        for j in range(2 * CROP + 1):
            for i in range(2 * CROP + 1):
                if 0 <= y0 + j < h and 0 <= x0 + i < w:
                    crop[j, i] = t.image[y0 + j, x0 + i]
        size = (2 * CROP + 1) * ZOOM
        out.append(f'<div><h2>zoomed ×{ZOOM}</h2><div class="frame">')
        out.append(f'<img id="crop" src="{_png(crop)}" width="{size}" height="{size}" alt="crop">')
        out.append(
            f'<div class="marker" style="left:{CROP * ZOOM}px;top:{CROP * ZOOM}px;'
            f'width:{ZOOM}px;height:{ZOOM}px"></div></div></div>'
        )
        if f is not None:
            rows = "".join(
                f"<tr><td>{html.escape(k)}</td><td>{html.escape(fmt(v))}</td></tr>"
                for k, v in f.inputs.items()
            )
            out.append(f'<div><h2>varyings</h2><table class="kv">{rows}</table></div>')
        out.append("</div>")
    if f is not None:
        out.append("<h2>fragment program</h2>" + _source_table(f.trace, fragment))
        out.append(_lookups(f.trace))
        for j, v in enumerate(t.vertex):
            out.append(f"<h2>vertex program, vertex {j} (#{t.vertices[j]})</h2>")
            out.append(_source_table(v, vertex))
    out.append("</section>")
    return "\n".join(out)


def page(traces: Sequence[PixelTrace], vertex: Any, fragment: Any) -> str:
    """The whole page for ``traces`` (the programs give the source texts)."""
    body = "\n".join(_pixel_section(t, vertex, fragment) for t in traces)
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>cgpy debug</title><style>{_STYLE}</style></head>\n<body>\n{body}\n</body></html>\n"
    )
