"""Speed of the NumPy backend on the lab's task-4 scene, side by side with its floor and the GPU.

Run: ``python benchmarks/numpy_backend.py [--sizes 512 2048] [--repeat N] [--json FILE]``

For Cook-Torrance on GLUT's teapot (``examples/lab5/task4_cook_torrance.toml``) at each size:

* **numpy frame**: ``CPURunner.render`` — vertex program, clipping, rasterization, depth race,
  quads, interpolation, the fragment program, the 8-bit write — best of N;
* **numpy fragment stage**: the fragment program alone (``NumpyProgram.run_fragment``) over the
  very batches of fragments the frame handed it (captured once), best of N;
* **hand-vectorised**: the same formulas written directly in float32 NumPy over the same
  batches — the floor for a lane-array interpreter; its result is checked against the backend's;
* **gpu frame**: ``GLRunner.render`` on the machine's OpenGL (llvmpipe here), with read-back,
  and the draw alone (``ctx.finish``), best of N;
* **peak memory** of one NumPy frame at the largest size: tracemalloc's peak above the start
  (NumPy's buffers are traced), and the process's maximum resident set size.

Targets (issue 4): fragment stage within 1.5x of the hand-vectorised NumPy; a 512² frame in at
most 0.5 s on 2 cores; at most 1 GiB at 2048².  The runs interleave and keep each minimum, as
the machine may be shared.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
SCENE = ROOT / "examples" / "lab5" / "task4_cook_torrance.toml"
F32 = np.float32


def _setup(size: int) -> tuple[Any, Any, Any, Any]:
    from cgpy.runtime.cpu.runner import CPUSceneRenderer
    from cgpy.runtime.host.params import compile_programs
    from cgpy.runtime.host.scene import load_scene

    scene = load_scene(SCENE).with_overrides(size=(size, size))
    vertex, fragment, _ = compile_programs(scene.vertex, scene.fragment)
    renderer = CPUSceneRenderer(scene, vertex, fragment)
    frame = next(iter(renderer.frames()))
    return scene, vertex, fragment, (renderer, renderer.bindings(frame))


def _best(fn: Callable[[], Any], repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def hand_cook_torrance(normal: np.ndarray, eye: np.ndarray, u: dict[str, Any]) -> np.ndarray:
    """task4_fragment.cg written out in float32 NumPy: I = kd N.L + ks D G F / N.E."""
    light = np.asarray(u["lightDir"], F32).reshape(3)
    kd, ks, m, ior = (F32(np.asarray(u[k]).reshape(())) for k in ("kd", "ks", "m", "n"))
    n = normal[:, :3]
    e = eye[:, :3]
    n = n / np.sqrt(np.einsum("ij,ij->i", n, n))[:, None]
    e = e / np.sqrt(np.einsum("ij,ij->i", e, e))[:, None]
    h = light + e
    h /= np.sqrt(np.einsum("ij,ij->i", h, h))[:, None]
    n_l = np.clip(n @ light, F32(0), F32(1))
    n_e = np.clip(np.einsum("ij,ij->i", n, e), F32(1e-4), F32(1))
    n_h = np.maximum(np.einsum("ij,ij->i", n, h), F32(1e-4))
    e_h = np.maximum(np.einsum("ij,ij->i", e, h), F32(1e-4))
    m2 = m * m
    n_h2 = n_h * n_h
    d = np.exp(-(F32(1) - n_h2) / (m2 * n_h2)) / (m2 * n_h2 * n_h2)
    f = ior + (F32(1) - ior) * (F32(1) - n_e) ** F32(5)
    g = F32(2) * n_h / e_h
    geometry = np.minimum(g * n_e, g * n_l)
    intensity = kd * n_l + ks * d * geometry * f / n_e
    out = np.empty((len(intensity), 4), F32)
    out[:, :3] = intensity[:, None]
    out[:, 3] = 1
    return out


def numpy_side(size: int, repeat: int) -> dict[str, float]:
    _, _, _, (renderer, bindings) = _setup(size)
    runner = renderer.runner
    clear = renderer.scene.clear
    fp = runner.programs[1]
    (_, fu), (_, ft) = runner.inputs(bindings)

    # capture the batches one frame hands the fragment program, and time the stage in the frame
    batches: list[tuple[dict[str, np.ndarray], np.ndarray]] = []
    inside = [0.0]
    original = fp.run_fragment

    def spy(inputs, uniforms=None, **kw):
        t0 = time.perf_counter()
        out = original(inputs, uniforms, **kw)
        inside[0] += time.perf_counter() - t0
        batches.append(({k: inputs[k] for k in ("TEXCOORD0", "TEXCOORD1")}, kw["helper"]))
        return out

    fp.run_fragment = spy  # type: ignore[method-assign]
    runner.render(bindings, clear)
    fp.run_fragment = original  # type: ignore[method-assign]
    lanes = sum(len(h) for _, h in batches)
    covered = int(runner.framebuffer.written.sum()) if runner.framebuffer is not None else 0

    def backend_stage() -> list[np.ndarray]:
        return [fp.run_fragment(i, fu, helper=h, textures=ft)["COLOR0"] for i, h in batches]

    def hand_stage() -> list[np.ndarray]:
        return [hand_cook_torrance(i["TEXCOORD0"], i["TEXCOORD1"], fu) for i, _ in batches]

    ours = np.concatenate(backend_stage())
    floor = np.concatenate(hand_stage())
    worst = float(np.max(np.abs(ours - floor)))
    frame = stage = hand = float("inf")
    for _ in range(repeat):  # interleaved: each keeps its minimum
        frame = min(frame, _best(lambda: runner.render(bindings, clear), 1))
        stage = min(stage, _best(backend_stage, 1))
        hand = min(hand, _best(hand_stage, 1))
    return {
        "lanes": lanes,
        "covered": covered,
        "batches": len(batches),
        "frame_s": frame,
        "fragment_in_frame_s": inside[0],
        "fragment_s": stage,
        "hand_s": hand,
        "max_abs_diff_vs_hand": worst,
    }


def gpu_side(size: int, repeat: int) -> dict[str, float] | None:
    from cgpy.core.diagnostics import CgError
    from cgpy.runtime.gpu.gl import GPUSceneRenderer, create_context

    try:
        ctx = create_context()
    except CgError as e:
        print(f"no GPU numbers: {e.diagnostics[0].message}", file=sys.stderr)
        return None
    scene, vertex, fragment, _ = _setup(size)
    r = GPUSceneRenderer(scene, vertex, fragment, ctx=ctx)
    b = r.bindings(next(iter(r.frames())))
    r.runner.render(b, scene.clear)  # warm up: shader compilation, first upload

    def draw() -> None:
        r.runner.draw(b, scene.clear)
        ctx.finish()

    render = min(_best(lambda: r.runner.render(b, scene.clear), 1) for _ in range(repeat))
    draw_only = min(_best(draw, 1) for _ in range(repeat))
    r.release()
    return {"renderer": str(ctx.info["GL_RENDERER"]), "frame_s": render, "draw_s": draw_only}


def peak_memory(size: int) -> dict[str, float]:
    _, _, _, (renderer, bindings) = _setup(size)
    runner = renderer.runner
    runner.render(bindings, renderer.scene.clear)  # textures, caches and code made once
    runner.framebuffer = None
    tracemalloc.start()
    base = tracemalloc.get_traced_memory()[0]
    runner.render(bindings, renderer.scene.clear)
    peak = tracemalloc.get_traced_memory()[1] - base
    tracemalloc.stop()
    return {"tracemalloc_peak_mib": peak / 2**20, "max_rss_mib": _max_rss_mib()}


def _max_rss_mib() -> float:
    """This process's peak resident set: VmHWM (getrusage's maxrss would include the parent's
    peak when it started us by fork and exec)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # KiB on Linux


def memory_in_fresh_process(size: int) -> dict[str, float]:
    """``peak_memory`` in a new interpreter, so that its max RSS is that of one frame's work."""
    done = subprocess.run([sys.executable, __file__, "--memory-only", str(size)], check=True,
                          capture_output=True, text=True)  # fmt: skip
    return json.loads(done.stdout)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[512, 2048])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--json", help="also write the numbers to this file")
    ap.add_argument("--no-gpu", action="store_true")
    ap.add_argument("--memory-only", type=int, metavar="SIZE", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.memory_only:
        print(json.dumps(peak_memory(args.memory_only)))
        return 0

    results: dict[str, Any] = {
        "cpu": platform.processor() or platform.machine(),
        "cores": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "sizes": {},
    }
    for size in args.sizes:
        entry: dict[str, Any] = {"numpy": numpy_side(size, args.repeat)}
        if not args.no_gpu:
            entry["gpu"] = gpu_side(size, args.repeat)
        results["sizes"][str(size)] = entry
    results["memory"] = {str(max(args.sizes)): memory_in_fresh_process(max(args.sizes))}

    print(f"task-4 Cook-Torrance teapot, NumPy backend vs hand-vectorised NumPy vs GPU "
          f"({results['cores']} cores, NumPy {results['numpy']})")  # fmt: skip
    for size, entry in results["sizes"].items():
        n, g = entry["numpy"], entry.get("gpu")
        print(f"\n{size}x{size}: {n['covered']} pixels covered, {n['lanes']} fragment lanes "
              f"(helpers included) in {n['batches']} batches")  # fmt: skip
        print(f"  numpy frame            {1e3 * n['frame_s']:9.1f} ms")
        print(f"  numpy fragment stage   {1e3 * n['fragment_s']:9.1f} ms   "
              f"({1e3 * n['fragment_in_frame_s']:.1f} ms inside the first frame)")  # fmt: skip
        print(f"  hand-vectorised NumPy  {1e3 * n['hand_s']:9.1f} ms   "
              f"fragment stage / hand = {n['fragment_s'] / n['hand_s']:.2f}x "
              f"(target <= 1.5x); max |diff| {n['max_abs_diff_vs_hand']:.2e}")  # fmt: skip
        if g is not None:
            print(f"  gpu frame ({g['renderer']}) {1e3 * g['frame_s']:9.1f} ms with read-back, "
                  f"{1e3 * g['draw_s']:.1f} ms draw only; numpy frame / gpu frame = "
                  f"{n['frame_s'] / g['frame_s']:.1f}x")  # fmt: skip
        if size == "512":
            verdict = "meets" if n["frame_s"] <= 0.5 else "misses"
            print(f"  512² frame {n['frame_s']:.3f} s: {verdict} the 0.5 s target")
    for size, mem in results["memory"].items():
        verdict = "meets" if mem["tracemalloc_peak_mib"] <= 1024 else "misses"
        print(f"\npeak memory of one {size}x{size} NumPy frame: "
              f"{mem['tracemalloc_peak_mib']:.0f} MiB traced (NumPy buffers; {verdict} the 1 GiB "
              f"target); max RSS of a process drawing two such frames "
              f"{mem['max_rss_mib']:.0f} MiB")  # fmt: skip
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
