"""Draw docs/images/architecture.png: cgpy's layers, and the data that flows through them.

    python3 docs/make_architecture_diagram.py [OUT.png]

The left half is the layering rule as ``cgpy/core/layers.py`` writes it (one row per rank, the
top first; imports only go down, packages in one row do not import each other); the right half
is the pipeline from a ``.cg`` file to a picture, each stage coloured as the layer it lives in.
Needs matplotlib (the ``test`` and ``bench`` extras install it).
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from cgpy.core.layers import INNER, LAYERS  # noqa: E402

OUT = ROOT / "docs" / "images" / "architecture.png"

#: one line per package: what it holds
JOBS = {
    "cli": "one module per subcommand; argparse only here",
    "tools": "bench, compare",
    "oracle": "cgc, the Cg runtime: judges",
    "formats": "outside formats (to come)",
    "runtime": "host, assets, GPU and CPU runners",
    "api": "cgpy.compile, CompiledProgram",
    "backends": "glsl/, numpy/",
    "sema": "types, overloads, entry rules",
    "stdlib": "the intrinsics table",
    "frontend": "preprocess, parse, AST",
    "ir": "nodes, types, walk",
    "core": "sources, spans, diagnostics, codes",
}
#: a colour per package, from the top of the stack (warm) to the bottom (cool)
COLOURS = {
    "cli": "#f4a6a6",
    "tools": "#f7c59f",
    "oracle": "#f7c59f",
    "formats": "#f7c59f",
    "runtime": "#f9e79f",
    "api": "#d5f5a3",
    "backends": "#a9dfbf",
    "sema": "#a9dfbf",
    "stdlib": "#a3e4d7",
    "frontend": "#aed6f1",
    "ir": "#aed6f1",
    "core": "#d2b4de",
    "input": "#e5e7e9",
}


def box(ax, x, y, w, h, text, colour, *, size=11, dashed=False, bold_first=True):
    """A rounded box centred at (x, y); the first line of ``text`` in bold."""
    patch = FancyBboxPatch(
        (x - w / 2, y - h / 2), w, h,
        boxstyle="round,pad=0.02,rounding_size=0.12",
        facecolor=colour, edgecolor="#34495e", linewidth=1.4,
        linestyle="--" if dashed else "-",
    )  # fmt: skip
    ax.add_patch(patch)
    first, _, rest = text.partition("\n")
    if rest:
        ax.text(x, y + 0.14, first, ha="center", va="center", fontsize=size,
                weight="bold" if bold_first else "normal")  # fmt: skip
        ax.text(x, y - 0.18, rest, ha="center", va="center", fontsize=max(size - 2.5, 9),
                color="#2c3e50")  # fmt: skip
    else:
        ax.text(x, y, first, ha="center", va="center", fontsize=size, weight="bold")


def arrow(ax, start, end, label="", *, at=None, rad=0.0, colour="#2c3e50"):
    """An arrow from ``start`` to ``end``; ``label`` at ``at`` (default: above the middle)."""
    ax.add_patch(
        FancyArrowPatch(
            start,
            end,
            arrowstyle="-|>",
            mutation_scale=16,
            linewidth=1.6,
            color=colour,
            connectionstyle=f"arc3,rad={rad}",
            shrinkA=2,
            shrinkB=2,
        )  # fmt: skip
    )
    if label:
        x, y = at or ((start[0] + end[0]) / 2, (start[1] + end[1]) / 2 + 0.2)
        ax.text(x, y, label, ha="center", va="center", fontsize=9, style="italic",
                color="#1b2631",
                bbox={"facecolor": "white", "edgecolor": "none", "pad": 1.0})  # fmt: skip


def draw_layers(ax) -> None:
    left, right = 0.35, 6.55
    top, bottom = 8.25, 0.45
    ax.text((left + right) / 2, 8.72, "Layers: imports only go down", ha="center",
            fontsize=15, weight="bold")  # fmt: skip
    row_h = (top - bottom) / len(LAYERS)
    for rank, names in enumerate(LAYERS):
        y = top - (rank + 0.5) * row_h
        width = (right - left) / len(names)
        for i, name in enumerate(names):
            x = left + (i + 0.5) * width
            exists = name == "api" or (ROOT / "cgpy" / name).is_dir()
            label = "api.py" if name == "api" else f"{name}/"
            job = JOBS.get(name, "")
            if name in INNER and len(names) == 1:
                parts = " > ".join("/".join(r) for r in INNER[name])
                job = f"{job}\n{parts}"
            box(ax, x, y, width - 0.12, row_h - 0.14, f"{label}\n{job}",
                COLOURS.get(name, "#ffffff"), size=12 if len(names) < 3 else 11,
                dashed=not exists)  # fmt: skip
    ax.add_patch(
        FancyArrowPatch(
            (6.85, top - 0.1),
            (6.85, bottom + 0.1),
            arrowstyle="-|>",
            mutation_scale=22,
            linewidth=2.2,
            color="#7f8c8d",
        )  # fmt: skip
    )
    rule = "imports go down  ·  a row's packages do not meet  ·  no cycles"
    ax.text(7.05, (top + bottom) / 2, rule, rotation=-90, va="center", ha="center",
            fontsize=10, color="#566573")  # fmt: skip


def draw_flow(ax) -> None:
    ax.text(11.55, 8.72, "Data: a .cg file becomes a picture", ha="center", fontsize=15,
            weight="bold")  # fmt: skip
    c = COLOURS
    h = 0.8
    # row 1: the front end
    y1, w1 = 7.65, 1.6
    xs = [8.2, 10.4, 12.6, 14.8]
    box(ax, xs[0], y1, w1, h, ".cg text\n#include, #define", c["input"])
    box(ax, xs[1], y1, w1, h, "preprocess\nfrontend (pcpp)", c["frontend"])
    box(ax, xs[2], y1, w1, h, "parse\nfrontend (Lark)", c["frontend"])
    box(ax, xs[3], y1, w1, h, "check\nsema + stdlib", c["sema"])
    arrow(ax, (xs[0] + w1 / 2, y1), (xs[1] - w1 / 2, y1))
    arrow(ax, (xs[1] + w1 / 2, y1), (xs[2] - w1 / 2, y1), "text + line map", at=(11.5, 8.2))
    arrow(ax, (xs[2] + w1 / 2, y1), (xs[3] - w1 / 2, y1), "syntax AST", at=(13.7, 8.2))
    # row 2: the IR between the two backends
    y2, w2 = 5.7, 2.3
    xn, xi, xg = 8.85, 11.55, 14.25
    box(ax, xi, y2, 1.9, h, "typed IR\nir, one per entry", c["ir"])
    arrow(ax, (xs[3] - 0.3, y1 - h / 2), (xi + 0.5, y2 + h / 2), "types, spans,\ninterface",
          at=(13.75, 6.75))  # fmt: skip
    box(ax, xn, y2, w2, h, "NumPy emit\nbackends/numpy + stdlib", c["backends"])
    box(ax, xg, y2, w2, h, "GLSL writer\nbackends/glsl + stdlib", c["backends"])
    arrow(ax, (xi - 0.95, y2), (xn + w2 / 2, y2))
    arrow(ax, (xi + 0.95, y2), (xg - w2 / 2, y2))
    ax.plot([7.4, 15.75], [4.75, 4.75], color="#aab7b8", linewidth=1.0, linestyle="--")
    ax.text(11.55, 4.95, "cgpy.compile (api) runs everything above the line", ha="center",
            fontsize=9.5, color="#566573")  # fmt: skip
    # row 3: the runners, fed by the host side
    y3, w3 = 3.55, 2.5
    box(ax, xn, y3, w3, h, "CPU pipeline\nruntime/cpu (NumPy)", c["runtime"])
    box(ax, xg, y3, w3, h, "GPU runner\nruntime/gpu (moderngl)", c["runtime"])
    arrow(ax, (xn, y2 - h / 2), (xn, y3 + h / 2), "Python source", at=(xn, 4.35))
    arrow(ax, (xg, y2 - h / 2), (xg, y3 + h / 2), "GLSL text", at=(xg, 4.35))
    box(ax, xi, y3, 1.7, h, "host\nscene, params", c["runtime"], size=10)
    arrow(ax, (xi - 0.85, y3), (xn + w3 / 2, y3), colour="#7f8c8d")
    arrow(ax, (xi + 0.85, y3), (xg - w3 / 2, y3), colour="#7f8c8d")
    ax.text(xi, y3 - 0.65, "uniforms, matrices, mesh, textures", ha="center", fontsize=9,
            style="italic", color="#566573")  # fmt: skip
    # row 4: the picture
    y4 = 1.45
    box(ax, xi, y4, 2.3, h, "image\nRGBA8, bottom row first", c["input"])
    arrow(ax, (xn + 0.4, y3 - h / 2), (xi - 0.9, y4 + h / 2))
    arrow(ax, (xg - 0.4, y3 - h / 2), (xi + 0.9, y4 + h / 2))
    box(ax, xs[0], 0.55, 1.6, 0.7, "PNG, GIF\ncgpy run", c["cli"], size=10)
    box(ax, xs[3], 0.55, 1.6, 0.7, "diff, metrics\ntools/compare", c["tools"], size=10)
    arrow(ax, (xi - 1.15, y4 - 0.2), (xs[0] + 0.8, 0.65))
    arrow(ax, (xi + 1.15, y4 - 0.2), (xs[3] - 0.8, 0.65))


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else OUT
    fig = plt.figure(figsize=(16, 9), dpi=100)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(0, 16)
    ax.set_ylim(0, 9.1)
    ax.axis("off")
    draw_layers(ax)
    draw_flow(ax)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=100, facecolor="white")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
