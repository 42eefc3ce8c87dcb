"""``results.csv`` and ``report.md``: what ``cgpy bench`` measured, as data and as prose.

``results.csv`` has one row per configuration, columns ``CSV_COLUMNS`` (described in
``COLUMN_DOCS``, and in ``docs/speed_accuracy.md``).  Empty cells mean "not measured" (the GPU
time on a software rasteriser, the triangle count of a mesh without refinement).
``report.md`` holds the machine, the table, the Pareto front, what the quality rules pick per
backend, the GPU's fragment throughput when measured, and the stability cases when run.
"""

from __future__ import annotations

import csv
import io
import math
import platform
from collections.abc import Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from cgpy.core.files import write_atomically
from cgpy.runtime.quality import PRESETS, QUALITIES
from cgpy.tools.bench.measure import Measurement, Throughput
from cgpy.tools.bench.quality import pick

COLUMN_DOCS: dict[str, str] = {
    "label": "short name: backend, precision, subdivisions, size, samples per pixel",
    "axis": "how the grid reached it: default, mesh, spp, precision, size, corner, reference",
    "backend": "gpu (GLSL on OpenGL) or numpy (NumPy backend on the CPU pipeline)",
    "precision": "arithmetic: float16, float32, float64 (the GPU is float32)",
    "subdivisions": "teapot subdivisions per patch (4, 8 = GLUT's, 16, 32); empty: no teapot",
    "triangles": "triangles drawn",
    "width": "output width, pixels",
    "height": "output height, pixels",
    "spp": "samples per pixel (k² on a k×k grid, box-filtered)",
    "repeats": "timed frames (after one untimed warm-up frame)",
    "time_s": "median wall seconds per frame (bind, draw, read back, filter)",
    "time_min_s": "fastest timed frame, seconds",
    "first_s": "the untimed first frame, seconds",
    "gpu_time_s": "median GL timer-query seconds per draw (GPU only; empty on llvmpipe)",
    "rmse": "root-mean-square error against the reference, 8-bit levels, over R, G, B",
    "max_abs": "largest |difference| on any channel, 8-bit levels",
    "psnr_db": "peak signal-to-noise ratio, dB (inf: identical)",
    "within_1": "share of pixels with every channel within 1 level of the reference",
    "pareto": "1 when no configuration of the same size is both faster and more accurate",
    "reference": "the configuration it is scored against",
}
CSV_COLUMNS = tuple(COLUMN_DOCS)


def row(m: Measurement) -> dict[str, Any]:
    c = m.config
    s = m.score
    gpu = m.gpu_time_s
    return {
        "label": c.label,
        "axis": c.axis,
        "backend": c.backend,
        "precision": c.precision,
        "subdivisions": "" if c.subdivisions is None else c.subdivisions,
        "triangles": m.triangles,
        "width": c.size[0],
        "height": c.size[1],
        "spp": c.spp,
        "repeats": len(m.times),
        "time_s": f"{m.time_s:.6g}",
        "time_min_s": f"{m.time_min_s:.6g}",
        "first_s": f"{m.first:.6g}",
        "gpu_time_s": "" if gpu is None else f"{gpu:.6g}",
        "rmse": "" if s is None else f"{s.rmse:.6g}",
        "max_abs": "" if s is None else s.max_abs,
        "psnr_db": "" if s is None else ("inf" if math.isinf(s.psnr) else f"{s.psnr:.4g}"),
        "within_1": "" if s is None else f"{s.within_1:.6f}",
        "pareto": int(m.pareto),
        "reference": m.reference,
    }


def csv_text(measurements: Sequence[Measurement]) -> str:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, lineterminator="\n")
    w.writeheader()
    for m in measurements:
        w.writerow(row(m))
    return buf.getvalue()


def write_csv(path: str | Path, measurements: Sequence[Measurement]) -> None:
    write_atomically(path, csv_text(measurements))


def read_csv(path: str | Path) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _ms(seconds: float | None) -> str:
    if seconds is None:
        return "–"
    return f"{seconds * 1000:.3g} ms" if seconds < 1 else f"{seconds:.3g} s"


def machine_lines(gl_renderer: str | None) -> list[str]:
    import os

    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    lines = [
        f"- CPU: {cpu}, {os.cpu_count()} logical cores; Python {platform.python_version()}",
        f"- OpenGL: {gl_renderer or 'none (GPU configurations skipped)'}",
        f"- date: {datetime.now(UTC).strftime('%Y-%m-%d %H:%M UTC')}",
    ]
    return lines


def table(measurements: Sequence[Measurement]) -> list[str]:
    out = [
        "| configuration | axis | triangles | time/frame | RMSE | max abs | PSNR | within 1 "
        "| front |",
        "|---|---|---:|---:|---:|---:|---:|---:|:-:|",
    ]
    for m in measurements:
        s = m.score
        psnr = "∞" if s is None or math.isinf(s.psnr) else f"{s.psnr:.1f} dB"
        out.append(
            f"| {m.config.label} | {m.config.axis} | {m.triangles} | {_ms(m.time_s)} | "
            f"{s.rmse:.3f} | {s.max_abs} | {psnr} | {100 * s.within_1:.2f}% | "
            f"{'★' if m.pareto else ''} |"
            if s is not None
            else f"| {m.config.label} | {m.config.axis} | {m.triangles} | {_ms(m.time_s)} | "
            "| | | | |"
        )
    return out


def quality_lines(measurements: Sequence[Measurement], backends: Sequence[str]) -> list[str]:
    out = [
        "| quality | rule | preset (subdivisions, spp, precision) | "
        + " | ".join(f"cheapest passing on {b}" for b in backends)
        + " |",
        "|---|---|---|" + "---|" * len(backends),
    ]
    picks = {b: pick(measurements, b) for b in backends}
    for q in QUALITIES:
        p = PRESETS[q]
        cells = []
        for b in backends:
            m = picks[b][q]
            cells.append(
                "none passes"
                if m is None or m.score is None
                else f"{m.config.label} ({_ms(m.time_s)}, RMSE {m.score.rmse:.3f})"
            )
        out.append(
            f"| {q} | {p.rule} | {p.subdivisions}, {p.spp}, {p.precision} | "
            + " | ".join(cells)
            + " |"
        )
    return out


def throughput_lines(t: Throughput) -> list[str]:
    w, h = t.size
    px = t.pixels

    def rate(seconds: float | None, pixels: int) -> str:
        g = t.gpix(seconds, pixels)
        return "–" if g is None else f"{g:.3g} Gpix/s"

    return [
        f"GPU fragment throughput at {w}x{h} (median of {t.frames} draws; wall = draw + "
        "`ctx.finish()`, timer = GL timer query):",
        "",
        "| pass | wall/frame | timer/frame | frame pixels/s (wall) | (timer) | "
        "covered fragments/s (timer or wall) |",
        "|---|---:|---:|---:|---:|---:|",
        f"| scene (teapot) | {_ms(t.scene_wall_s)} | {_ms(t.scene_gpu_s)} | "
        f"{rate(t.scene_wall_s, px)} | {rate(t.scene_gpu_s, px)} | "
        f"{rate(t.scene_gpu_s or t.scene_wall_s, t.covered)} |",
        f"| full-screen quad, same programs | {_ms(t.fullscreen_wall_s)} | "
        f"{_ms(t.fullscreen_gpu_s)} | {rate(t.fullscreen_wall_s, px)} | "
        f"{rate(t.fullscreen_gpu_s, px)} | {rate(t.fullscreen_gpu_s or t.fullscreen_wall_s, px)} |",
    ]


def markdown(
    scene_name: str,
    measurements: Sequence[Measurement],
    backends: Sequence[str],
    *,
    gl_renderer: str | None = None,
    throughput: Throughput | None = None,
    stability: Sequence[str] = (),
    chart: str | None = None,
) -> str:
    ref = next((m for m in measurements if m.config.axis == "reference"), None)
    lines = [
        f"# cgpy bench: {scene_name}",
        "",
        *machine_lines(gl_renderer),
        "",
        "Time per frame: median wall time of warm frames in process (the first frame is not "
        "timed). Errors in 8-bit levels over R, G, B against the converged reference "
        + (f"(**{ref.config.label}**, one per size)" if ref else "")
        + ".",
        "",
    ]
    if chart:
        lines += [f"![speed against accuracy]({chart})", ""]
    lines += ["## Results", "", *table(measurements), ""]
    front = [m for m in measurements if m.pareto]
    front.sort(key=lambda m: m.time_s)
    if front:
        lines += ["## Pareto front (same size as the scene)", ""]
        for m in front:
            s = m.score
            assert s is not None
            lines.append(f"- {m.config.label}: {_ms(m.time_s)}, RMSE {s.rmse:.3f}")
        lines.append("")
    lines += ["## Quality presets", "", *quality_lines(measurements, backends), ""]
    if throughput is not None:
        lines += ["## GPU throughput", "", *throughput_lines(throughput), ""]
    if stability:
        lines += ["## Stability: where methods break down", "", *stability, ""]
    return "\n".join(lines)


def write_markdown(path: str | Path, text: str) -> None:
    write_atomically(path, text)
