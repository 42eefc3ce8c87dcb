"""Speed of `cgpy run` (the GPU runner), on whatever OpenGL the machine has.

Run: python benchmarks/run.py [--repeats N] [--frames N] [--json FILE] [--no-cgc] [--whole-only]

Measures, for the lab's task-4 scene (Cook-Torrance on GLUT's teapot):
  * whole process: `python -m cgpy.cli.main run examples/lab5/task4_cook_torrance.toml -o x.png` at
    512x512, median wall and CPU time of N runs, interleaved with Python's own start-up
    (`python -c pass`) for comparison, on the real interpreter (target <= 300 ms);
    ``--whole-only`` stops there;
  * in process: frames per second at 512x512 and 2048x2048, drawing with read-back to NumPy
    (what `render` returns) and drawing alone (GPU finished with ctx.finish());
  * GPU time per frame (GL timer queries) of cgpy's GLSL against cgc's own GLSL for the same
    programs (`cgc -profile glslv|glslf -po version=150`), when cgc is installed.  The target
    is cgpy/cgc <= 1.0.
"""

from __future__ import annotations

import argparse
import json
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
SCENE = ROOT / "examples" / "lab5" / "task4_cook_torrance.toml"


def whole_process(repeats: int) -> dict[str, float]:
    """Median wall and CPU (user + system) of `cgpy run` and of `python -c pass`, interleaved
    (a change in the machine's load hits both alike), on the real interpreter."""
    import os
    import resource

    python = os.path.realpath(sys.executable)  # not a version manager's shim
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "teapot.png"
        commands = {
            "cgpy_run": [python, "-m", "cgpy.cli.main", "run", str(SCENE), "-o", str(out)],
            "python_startup": [python, "-c", "pass"],
        }
        wall: dict[str, list[float]] = {k: [] for k in commands}
        cpu: dict[str, list[float]] = {k: [] for k in commands}
        for _ in range(repeats):
            for name, cmd in commands.items():
                r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
                t0 = time.perf_counter()
                subprocess.run(cmd, check=True, capture_output=True, cwd=ROOT)
                wall[name].append(time.perf_counter() - t0)
                r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpu[name].append(r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime)
    return {"cgpy_run_s": statistics.median(wall["cgpy_run"]),
            "cgpy_run_min_s": min(wall["cgpy_run"]),
            "cgpy_run_cpu_s": statistics.median(cpu["cgpy_run"]),
            "python_startup_s": statistics.median(wall["python_startup"]),
            "python_startup_cpu_s": statistics.median(cpu["python_startup"])}  # fmt: skip


def _renderer(ctx, size, vertex=None, fragment=None, routing=None):
    from cgpy.runtime.gpu.gl import GPUSceneRenderer
    from cgpy.runtime.host.params import compile_programs
    from cgpy.runtime.host.scene import load_scene

    scene = load_scene(SCENE).with_overrides(size=size)
    if vertex is None:
        vertex, fragment, _ = compile_programs(scene.vertex, scene.fragment)
    r = GPUSceneRenderer(scene, vertex, fragment, ctx=ctx)
    if routing is not None:
        r.runner.set_mesh(r.mesh, routing(r.runner))
    return r


def in_process(ctx, size: tuple[int, int], frames: int) -> dict[str, float]:
    r = _renderer(ctx, size)
    frame = next(iter(r.frames()))
    b = r.bindings(frame)
    r.runner.render(b, r.scene.clear)  # warm up: shader compilation, first upload
    t0 = time.perf_counter()
    for _ in range(frames):
        r.runner.render(b, r.scene.clear)
    with_readback = (time.perf_counter() - t0) / frames
    t0 = time.perf_counter()
    for _ in range(frames):
        r.runner.draw(b, r.scene.clear)
    ctx.finish()
    draw_only = (time.perf_counter() - t0) / frames
    r.release()
    return {"fps_render": 1.0 / with_readback, "fps_draw": 1.0 / draw_only}


# ----------------------------------------------------------------------------- cgc's GLSL

_VAR = re.compile(r"^//var (\S+) (\S+) : ([^:]*) : ([^:]*) : (-?\d+) : (\d)")
_CGC_ATTRIBUTES = {"cg_Vertex": "position", "NORMAL": "normal", "cg_Normal": "normal",
                   "cg_MultiTexCoord0": "texcoord", "TEXCOORD0": "texcoord"}  # fmt: skip


def cgc_programs(vertex_path: str, fragment_path: str):
    """cgc's GLSL 1.50 for the pair, as HostPrograms whose uniforms carry cgc's names."""
    from cgpy.backends.glsl.reflection import Reflection, Slot
    from cgpy.ir.nodes import Direction, InterfaceVar, Stage, Variability
    from cgpy.ir.types import parse_type_name
    from cgpy.runtime.host.params import HostProgram

    progs = []
    for path, profile, stage in ((vertex_path, "glslv", Stage.VERTEX),
                                 (fragment_path, "glslf", Stage.FRAGMENT)):  # fmt: skip
        res = subprocess.run(["cgc", "-quiet", "-profile", profile, "-po", "version=150",
                              "-entry", "main", path], capture_output=True, text=True)  # fmt: skip
        if res.returncode != 0:
            raise RuntimeError(res.stderr)
        params = []
        slots = {}
        for line in res.stdout.splitlines():
            m = _VAR.match(line)
            if not m or m.group(6) != "1":
                continue
            ctype, name, semantic, resource = m.group(1), m.group(2), m.group(3), m.group(4)
            if semantic.strip().startswith("$v"):
                continue  # varyings: matched by cgc's own names
            glsl = resource.strip().split("[")[0].split(",")[0]
            t = parse_type_name(ctype)
            var = InterfaceVar(name, t, Direction.IN, Variability.UNIFORM, None, None, None)
            params.append(var)
            slots[var] = Slot(glsl)
        progs.append(HostProgram(f"{path} (cgc)", stage, params, glsl=res.stdout,
                                 reflection=Reflection("cgc", slots)))  # fmt: skip
    return progs


def _cgc_routing(runner):
    return {a.location: _CGC_ATTRIBUTES[a.name] for a in runner.attributes}


def gpu_time(ctx, size, frames, vertex=None, fragment=None, routing=None):
    """Time of one draw (clear + teapot) in milliseconds: the median GL timer query (each
    draw finished before the next), the wall time of ``frames`` draws ended by ctx.finish(),
    and the image, to check that both programs draw the same thing."""
    r = _renderer(ctx, size, vertex, fragment, routing)
    b = r.bindings(next(iter(r.frames())))
    r.runner.draw(b, r.scene.clear)
    ctx.finish()
    q = ctx.query(time=True)
    timer = []
    for _ in range(frames):
        with q:
            r.runner.draw(b, r.scene.clear)
        ctx.finish()
        timer.append(q.elapsed / 1e6)
    t0 = time.perf_counter()
    for _ in range(frames):
        r.runner.draw(b, r.scene.clear)
    ctx.finish()
    wall = (time.perf_counter() - t0) / frames * 1000.0
    image = r.runner.render(b, r.scene.clear)
    r.release()
    return statistics.median(timer), wall, image


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--repeats", type=int, default=5, help="whole-process runs")
    ap.add_argument("--frames", type=int, default=50, help="frames per in-process figure")
    ap.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    ap.add_argument("--no-cgc", action="store_true", help="skip the comparison with cgc's GLSL")
    ap.add_argument("--whole-only", action="store_true", help="only the whole-process figure")
    args = ap.parse_args()

    import numpy as np

    from cgpy.runtime.gpu.gl import create_context
    from cgpy.runtime.host.scene import load_scene

    ctx = create_context()
    info = ctx.info
    figures: dict[str, object] = {
        "machine": platform.node(),
        "cpu": _cpu_name(),
        "gl_renderer": info.get("GL_RENDERER"),
        "gl_version": info.get("GL_VERSION"),
        "python": platform.python_version(),
    }
    print(f"GL: {figures['gl_renderer']} ({figures['gl_version']}); CPU: {figures['cpu']}")
    figures.update(whole_process(args.repeats))
    print(f"whole process, task 4 at 512x512: {figures['cgpy_run_s'] * 1000:.0f} ms median "
          f"(min {figures['cgpy_run_min_s'] * 1000:.0f} ms), CPU "
          f"{figures['cgpy_run_cpu_s'] * 1000:.0f} ms; python -c pass: "
          f"{figures['python_startup_s'] * 1000:.0f} ms, CPU "
          f"{figures['python_startup_cpu_s'] * 1000:.0f} ms   target <= 300 ms")  # fmt: skip
    if args.whole_only:
        return 0
    for n in (512, 2048):
        f = in_process(ctx, (n, n), args.frames)
        figures[f"fps_{n}_render"] = f["fps_render"]
        figures[f"fps_{n}_draw"] = f["fps_draw"]
        print(f"in process, {n}x{n}: {f['fps_render']:.1f} frames/s with read-back, "
              f"{f['fps_draw']:.1f} frames/s drawing only")  # fmt: skip

    if not args.no_cgc and shutil.which("cgc"):
        scene = load_scene(SCENE)
        cv, cf = cgc_programs(scene.vertex, scene.fragment)
        for n in (512, 2048):
            ours, ours_wall, img_ours = gpu_time(ctx, (n, n), args.frames)
            theirs, theirs_wall, img_cgc = gpu_time(ctx, (n, n), args.frames, cv, cf,
                                                    _cgc_routing)  # fmt: skip
            differ = int(np.count_nonzero(np.any(img_ours != img_cgc, axis=-1)))
            figures[f"gpu_ms_{n}_cgpy"], figures[f"gpu_ms_{n}_cgc"] = ours, theirs
            figures[f"wall_ms_{n}_cgpy"], figures[f"wall_ms_{n}_cgc"] = ours_wall, theirs_wall
            figures[f"pixels_differing_{n}"] = differ
            print(f"per frame, {n}x{n}: GL timer cgpy {ours:.3f} ms / cgc {theirs:.3f} ms "
                  f"(ratio {ours / theirs:.2f}); draw+finish cgpy {ours_wall:.3f} ms / cgc "
                  f"{theirs_wall:.3f} ms (ratio {ours_wall / theirs_wall:.2f}); "
                  f"{differ} pixels differ")  # fmt: skip
    if args.json:
        Path(args.json).write_text(json.dumps(figures, indent=2) + "\n")
    return 0


def _cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


if __name__ == "__main__":
    sys.exit(main())
