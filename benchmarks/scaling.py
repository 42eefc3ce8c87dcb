"""How cost grows with the work: time per frame against pixel count and against triangle count.

Run: python benchmarks/scaling.py [--backends gpu,numpy] [--repeats N] [--chart PNG]
                                  [--json FILE] [--quick] [--max-numpy-seconds S]

For lab 5's task-4 scene (Cook–Torrance on GLUT's teapot), per backend:
  * pixels: 256², 512², 1024², 2048², 4096² with GLUT's 8 subdivisions;
  * triangles: the teapot at 4, 8, 16, 32 and 64 subdivisions per patch (576 … 254 016
    triangles) at 512².
Each point is the median wall time of warm frames in process (``cgpy.tools.bench.measure``; on a
hardware GPU also the GL timer).  The fitted slope is the least-squares line through
(log N, log t): t ∝ N^slope.  A slope near 1 is cost proportional to the work; below 1 a fixed
cost per frame (binding, read-back, the vertex stage at low resolution) still matters.

The NumPy backend draws 4096² only when the fit over the smaller sizes predicts at most
``--max-numpy-seconds`` (default 20) per frame: its cost is the fragments it shades (a
4096² frame of this scene shades about 3 million), and memory grows with the frame (the CPU
framebuffer keeps float colour and depth per pixel, ~0.5 GB at 4096²).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
SCENE = ROOT / "examples" / "lab5" / "task4_cook_torrance.toml"
SIZES = (256, 512, 1024, 2048, 4096)
SUBDIVISIONS = (4, 8, 16, 32, 64)


def fit(x: list[float], y: list[float]) -> tuple[float, float]:
    """(slope, intercept) of the least-squares line through (log x, log y)."""
    lx, ly = np.log(np.asarray(x, float)), np.log(np.asarray(y, float))
    slope, intercept = np.polyfit(lx, ly, 1)
    return float(slope), float(intercept)


def measure(bench, backend: str, size: int, subdivisions: int, repeats: int) -> dict:
    from cgpy.runtime.assets.meshes import teapot
    from cgpy.tools.bench.grid import Config

    if subdivisions not in bench._meshes:
        bench._meshes[subdivisions] = teapot(subdivisions)
    config = Config(backend, "float32", subdivisions, (size, size), 1, "scaling")
    m = bench.measure(config, repeats, budget_s=60.0)
    return {"backend": backend, "pixels": size * size, "size": size,
            "subdivisions": subdivisions, "triangles": m.triangles, "time_s": m.time_s,
            "gpu_time_s": m.gpu_time_s, "repeats": len(m.times)}  # fmt: skip


def chart(rows: list[dict], fits: dict, path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), dpi=110)
    panels = (
        (axes[0], "pixels", "pixels per frame"),
        (axes[1], "triangles", "triangles per frame"),
    )
    for ax, axis, label in panels:
        key = axis
        for backend, marker, colour in (("gpu", "o", "tab:blue"), ("numpy", "s", "tab:orange")):
            pts = [r for r in rows if r["backend"] == backend and r["axis"] == axis]
            if not pts:
                continue
            x = [r[key] for r in pts]
            y = [r["time_s"] for r in pts]
            slope, icpt, tail = fits[(backend, axis)]
            ax.loglog(x, y, marker, color=colour,
                      label=f"{backend}: slope {slope:.2f} (upper half {tail:.2f})")  # fmt: skip
            xs = np.geomspace(min(x), max(x), 50)
            ax.loglog(xs, np.exp(icpt) * xs**slope, "-", color=colour, alpha=0.6)
        ax.set_xlabel(label + (" (8 subdivisions)" if axis == "pixels" else " (at 512²)"))
        ax.set_ylabel("time per frame, s")
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--backends", default="gpu,numpy")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--chart", default=str(ROOT / "docs" / "images" / "scaling.png"))
    ap.add_argument("--json", metavar="FILE")
    ap.add_argument("--quick", action="store_true", help="sizes 64..256, subdivisions 4..16")
    ap.add_argument("--max-numpy-seconds", type=float, default=20.0)
    args = ap.parse_args()

    from cgpy.runtime.backend import choose, renderer_name
    from cgpy.runtime.host.params import compile_programs
    from cgpy.runtime.host.scene import load_scene
    from cgpy.tools.bench.measure import Bench

    backends = [b.strip() for b in args.backends.split(",") if b.strip()]
    sizes = (64, 128, 256) if args.quick else SIZES
    subs = (4, 8, 16) if args.quick else SUBDIVISIONS
    tri_size = 128 if args.quick else 512
    scene = load_scene(SCENE)
    vertex, fragment, _ = compile_programs(scene.vertex, scene.fragment)
    gpu = choose("gpu") if "gpu" in backends else None
    gl = renderer_name(gpu.ctx) if gpu else "none"
    bench = Bench(scene, vertex, fragment, gpu=gpu)
    print(f"GL: {gl}")
    rows: list[dict] = []
    notes: list[str] = []
    for backend in backends:
        done: list[dict] = []
        for n in sizes:
            if backend == "numpy" and n == sizes[-1] and len(done) >= 2:
                slope, icpt = fit([r["pixels"] for r in done], [r["time_s"] for r in done])
                predicted = math.exp(icpt) * (n * n) ** slope
                if predicted > args.max_numpy_seconds:
                    notes.append(f"numpy {n}x{n} skipped: predicted {predicted:.1f} s per frame "
                                 f"> --max-numpy-seconds {args.max_numpy_seconds:g}")  # fmt: skip
                    print(notes[-1])
                    continue
                print(f"numpy {n}x{n}: predicted {predicted:.2f} s per frame, measuring")
            r = measure(bench, backend, n, 8, args.repeats)
            r["axis"] = "pixels"
            done.append(r)
            print(
                f"{backend:6s} {n:5d}² {r['time_s'] * 1000:10.2f} ms"
                + (f"  (GPU timer {r['gpu_time_s'] * 1000:.3f} ms)" if r["gpu_time_s"] else "")
            )
        rows += done
        for s in subs:
            r = measure(bench, backend, tri_size, s, args.repeats)
            r["axis"] = "triangles"
            rows.append(r)
            print(f"{backend:6s} {s:3d} subdivisions ({r['triangles']:6d} triangles) "
                  f"{r['time_s'] * 1000:10.2f} ms")  # fmt: skip
    fits = {}
    for backend in backends:
        for axis, key in (("pixels", "pixels"), ("triangles", "triangles")):
            pts = [r for r in rows if r["backend"] == backend and r["axis"] == axis]
            if len(pts) >= 2:
                slope, icpt = fit([r[key] for r in pts], [r["time_s"] for r in pts])
                upper = pts[len(pts) // 2 :]
                tail = fit([r[key] for r in upper], [r["time_s"] for r in upper])[0] \
                    if len(upper) >= 2 else float("nan")  # fmt: skip
                fits[(backend, axis)] = (slope, icpt, tail)
                print(f"slope {backend:6s} vs {axis:9s}: {slope:.3f} "
                      f"(upper half of the range: {tail:.3f})")  # fmt: skip
    if args.chart:
        try:
            Path(args.chart).parent.mkdir(parents=True, exist_ok=True)
            chart(rows, fits, Path(args.chart), f"task-4 scene, cost against work ({gl})")
            print(f"wrote {args.chart}")
        except ImportError:
            print("matplotlib is not installed: no chart (pip install 'cgpy[bench]')")
    if args.json:
        slopes = {f"{b} {a}": {"all": f[0], "upper_half": f[2]} for (b, a), f in fits.items()}
        data = {"gl": gl, "rows": rows, "notes": notes, "slopes": slopes}
        Path(args.json).write_text(json.dumps(data, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
