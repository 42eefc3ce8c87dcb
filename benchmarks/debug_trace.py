"""Speed of ``cgpy debug``: one traced pixel against a full frame, side by side.

Run: ``python benchmarks/debug_trace.py [--size 512] [--repeat N]``

On the lab's task-4 scene (Cook-Torrance on GLUT's teapot) at ``--size``:

* **full frame**: ``CPURunner.render`` (the NumPy backend shading every fragment), best of N;
* **traced pixel**: ``trace_pixels`` for the centre pixel on the same ready renderer — the
  vertex program over the mesh, rasterization and the depth race, one quad shaded in tracing
  mode, the three vertices traced — best of N;
* **traced pixel, cold**: the same including the renderer's set-up (programs loaded, mesh
  routed), as ``cgpy debug`` pays it once per call (compilation not included).

Target (issue 16): one traced pixel of the task-4 scene at 512² in at most 1 s on this machine.
The runs interleave and keep each minimum, as the machine may be shared.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from cgpy.runtime.cpu.runner import CPUSceneRenderer  # noqa: E402
from cgpy.runtime.host.params import compile_programs  # noqa: E402
from cgpy.runtime.host.scene import load_scene  # noqa: E402
from cgpy.tools.debug.driver import trace_pixels  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    scene = load_scene(ROOT / "examples" / "lab5" / "task4_cook_torrance.toml")
    scene = scene.with_overrides(size=(args.size, args.size))
    v, f, _ = compile_programs(
        scene.vertex, scene.fragment, scene.vertex_entry, scene.fragment_entry
    )
    renderer = CPUSceneRenderer(scene, v, f)
    frame = next(iter(renderer.frames()))
    pixel = [(args.size // 2 + 3, args.size // 2 - 5)]
    best = {
        "full frame": float("inf"),
        "traced pixel": float("inf"),
        "traced pixel, cold": float("inf"),
    }
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        renderer.render(frame)
        best["full frame"] = min(best["full frame"], time.perf_counter() - t0)
        t0 = time.perf_counter()
        trace_pixels(scene, v, f, pixel, gpu=False, renderer=renderer)
        best["traced pixel"] = min(best["traced pixel"], time.perf_counter() - t0)
        t0 = time.perf_counter()
        trace_pixels(scene, v, f, pixel, gpu=False)
        best["traced pixel, cold"] = min(best["traced pixel, cold"], time.perf_counter() - t0)
    full = best["full frame"]
    print(f"task 4 at {args.size}x{args.size}, best of {args.repeat}:")
    for name, t in best.items():
        print(f"  {name:<20} {t * 1000:8.1f} ms   {t / full:5.2f}x the full frame")
    ok = best["traced pixel, cold"] <= 1.0
    print(f"target: a traced pixel in <= 1 s: {'met' if ok else 'NOT met'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
