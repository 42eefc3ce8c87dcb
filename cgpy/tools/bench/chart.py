"""``speed_accuracy.png``: time per frame (log x) against RMSE (y), one marker per backend.

Lines join the configurations along each refinement axis (mesh subdivisions at 1 and at 16
samples per pixel, samples per pixel on GLUT's mesh and on the finest, the NumPy backend's
precision); the size axis, scored against a reference of its own size, is dotted.  The Pareto
front (configurations of the scene's size that nothing beats on both time and error) is a
step line with ringed points.  RMSE is drawn on a symmetric-log axis so that the reference's
zero sits on it.

matplotlib is an optional extra (``pip install 'cgpy[bench]'``): it is imported only here, and
``ChartUnavailable`` says what to install when it is missing.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from cgpy.runtime.assets.images import atomic_write
from cgpy.tools.bench.measure import Measurement

MARKERS = {"gpu": "o", "numpy": "s"}
BACKEND_NAMES = {"gpu": "GPU (GLSL, float32)", "numpy": "NumPy backend"}
LINESTYLES = {"gpu": "-", "numpy": "--"}
SERIES_COLOURS = {
    "mesh, 1 spp": "tab:blue",
    "mesh, 16 spp": "tab:cyan",
    "spp, 8 subdivisions": "tab:orange",
    "spp, 32 subdivisions": "tab:red",
    "precision, 8 subdivisions 1 spp": "tab:purple",
    "size (own reference)": "0.6",
}
_PRECISION_ORDER = {"float16": 0, "half": 1, "float32": 2, "float64": 3}


class ChartUnavailable(RuntimeError):
    """matplotlib is not installed."""


def _pyplot() -> Any:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        raise ChartUnavailable(
            f"the chart needs matplotlib, which is not installed ({e}); "
            "install it with: pip install 'cgpy[bench]'  (or: pip install matplotlib)"
        ) from None
    return plt


def series(
    measurements: Sequence[Measurement], size: tuple[int, int]
) -> list[tuple[str, str, list[Measurement]]]:
    """(series name, backend, points in refinement order) for every line the chart draws."""
    out: list[tuple[str, str, list[Measurement]]] = []
    for backend in MARKERS:
        mine = [m for m in measurements if m.config.backend == backend and m.score is not None]
        at = [m for m in mine if m.config.size == size]
        f32 = [m for m in at if m.config.precision == "float32"]

        def line(name: str, pts: list[Measurement], key: Any, backend: str = backend) -> None:
            pts = sorted({m.config.key: m for m in pts}.values(), key=key)
            if len(pts) >= 2:
                out.append((name, backend, pts))

        def sub(m: Measurement) -> int:
            return m.config.subdivisions or 0

        line("mesh, 1 spp", [m for m in f32 if m.config.spp == 1], sub)
        line("mesh, 16 spp", [m for m in f32 if m.config.spp == 16], sub)
        line("spp, 8 subdivisions", [m for m in f32 if m.config.subdivisions == 8],
             lambda m: m.config.spp)  # fmt: skip
        line("spp, 32 subdivisions", [m for m in f32 if m.config.subdivisions == 32],
             lambda m: m.config.spp)  # fmt: skip
        line("precision, 8 subdivisions 1 spp",
             [m for m in at if m.config.subdivisions == 8 and m.config.spp == 1],
             lambda m: _PRECISION_ORDER.get(m.config.precision, 9))  # fmt: skip
        default = [m for m in mine if m.config.axis in ("default", "size")]
        line("size (own reference)", default, lambda m: m.config.size[0] * m.config.size[1])
    return out


def _short(m: Measurement, name: str) -> str:
    c = m.config
    if name.startswith("mesh"):
        return f"m{c.subdivisions}"
    if name.startswith("spp"):
        return f"{c.spp}spp"
    if name.startswith("precision"):
        return {"float16": "f16", "float32": "f32", "float64": "f64"}.get(c.precision, c.precision)
    if name.startswith("size"):
        return f"{c.size[0]}²"
    return ""


def draw(
    measurements: Sequence[Measurement],
    path: str | Path,
    *,
    title: str = "",
    size: tuple[int, int] | None = None,
) -> None:
    """Write the chart as a PNG (atomically)."""
    plt = _pyplot()

    scored = [m for m in measurements if m.score is not None]
    if not scored:
        raise ValueError("nothing measured to chart")
    if size is None:
        size = scored[0].config.size
    fig, ax = plt.subplots(figsize=(10.5, 6.0), dpi=110)
    ax.set_xscale("log")
    ax.set_yscale("symlog", linthresh=0.01, linscale=0.5)
    from matplotlib.lines import Line2D

    handles: list[Any] = []
    drawn: set[str] = set()
    for name, backend, pts in series(scored, size):
        colour = SERIES_COLOURS[name]
        style = ":" if name.startswith("size") else LINESTYLES[backend]
        if name not in drawn:
            drawn.add(name)
            handles.append(Line2D([], [], color=colour, lw=1.6, label=name))
        ax.plot([m.time_s for m in pts], [m.score.rmse for m in pts if m.score], style,
                color=colour, lw=1.3, alpha=0.9, zorder=2)  # fmt: skip
        for m in pts:
            assert m.score is not None
            ax.annotate(_short(m, name), (m.time_s, m.score.rmse), textcoords="offset points",
                        xytext=(4, 3), fontsize=6.5, color=colour)  # fmt: skip
    for backend, marker in MARKERS.items():
        pts = [m for m in scored if m.config.backend == backend]
        if not pts:
            continue
        same = [m for m in pts if m.config.size == size]
        other = [m for m in pts if m.config.size != size]
        ax.scatter([m.time_s for m in same], [m.score.rmse for m in same if m.score],
                   marker=marker, s=34, color="black", zorder=3)  # fmt: skip
        if other:
            ax.scatter([m.time_s for m in other], [m.score.rmse for m in other if m.score],
                       marker=marker, s=30, facecolors="none", edgecolors="0.4",
                       zorder=3)  # fmt: skip
        handles.append(Line2D([], [], color="black", marker=marker, ls=LINESTYLES[backend],
                              lw=1.0, label=BACKEND_NAMES[backend]))  # fmt: skip
    front = sorted((m for m in scored if m.pareto), key=lambda m: m.time_s)
    if front:
        xs = [m.time_s for m in front]
        ys = [m.score.rmse for m in front if m.score]
        ax.step(xs, ys, where="post", color="green", lw=2.2, alpha=0.45, zorder=1)
        ax.scatter(xs, ys, s=150, facecolors="none", edgecolors="green", lw=1.6, zorder=4)
        handles.append(Line2D([], [], color="green", lw=2.2, alpha=0.6, marker="o", mfc="none",
                              ms=10, label="Pareto front"))  # fmt: skip
    for m in scored:
        if m.config.axis == "reference" and m.config.size == size:
            ax.scatter([m.time_s], [0.0], marker="*", s=180, color="gold", edgecolors="black",
                       zorder=5)  # fmt: skip
            handles.append(Line2D([], [], color="gold", marker="*", ms=12, ls="none",
                                  mec="black", label="reference (error 0)"))  # fmt: skip
            break
    ax.set_xlabel("time per frame, s (log; median of warm frames)")
    ax.set_ylabel("RMSE against the reference, 8-bit levels (symlog)")
    w, h = size
    ax.set_title(title or f"speed against accuracy at {w}x{h}", fontsize=10)
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(handles=handles, fontsize=7.5, loc="upper left", bbox_to_anchor=(1.01, 1.0),
              title="hollow: other sizes", title_fontsize=7)  # fmt: skip
    fig.tight_layout()

    def write(f: Any) -> None:
        fig.savefig(f, format="png")

    try:
        atomic_write(path, write)
    finally:
        plt.close(fig)
