"""GPU time per frame: cgpy's GLSL against cgc's own GLSL, and fragment throughput.

Run: python benchmarks/gpu_time.py [--size 2048] [--frames 50] [--overdraw 64] [SCENE.toml ...]
(default: the lab's scenes).  Needs an OpenGL context (EGL) and, for the comparison, NVIDIA's
cgc (``$CGC`` or on the PATH).  For each scene, side by side in one run, interleaved: the GPU
time of one draw (GL timer queries around clear + draw, no read-back) with cgpy's programs and
with cgc's translation of the same programs (``cgc -profile glslv/glslf -po version=150``),
the ratio cgpy / cgc (target <= 1.0), and the fragment throughput of cgpy's draw in covered
pixels per second.  A full-screen pass of the task-4 Cook-Torrance fragment program (cgpy's
GLSL, and a hand-written GLSL version of the same formulas) gives the throughput of the
fragment stage alone, in Gpix/s.

``--overdraw N`` draws each scene's mesh N times per frame with the depth test at ``<=`` (every
layer shaded, the framebuffer cleared once), so that the shading, not the clear and the
framebuffer writes of one layer, is what the timer sees (issue 14).  The ``host ms`` column is
the CPU time of one call of the runner's draw (uniforms, textures, state, clear and draw
issued; the GPU not waited for), the runner's per-frame overhead.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_SCENES = [
    "task2_lambert",
    "task3_phong",
    "task4_cook_torrance",
    "task5_wood",
    "task6_normal_map",
    "extra_a_normal_map_phong",
]

HAND_CT = """#version 330 core
uniform vec3 L; uniform float kd, ks, m, n;
in vec2 uv; out vec4 color;
void main() {
    vec3 N = normalize(vec3(uv * 2.0 - 1.0, 1.0));
    vec3 E = vec3(0.0, 0.0, 1.0);
    vec3 H = normalize(L + E);
    float NL = clamp(dot(N, L), 0.0, 1.0);
    float NE = clamp(dot(N, E), 1e-4, 1.0);
    float NH = max(dot(N, H), 1e-4);
    float EH = max(dot(E, H), 1e-4);
    float m2 = m * m, NH2 = NH * NH;
    float D = exp(-(1.0 - NH2) / (m2 * NH2)) / (m2 * NH2 * NH2);
    float F = n + (1.0 - n) * pow(1.0 - NE, 5.0);
    float g = 2.0 * NH / EH;
    float G = min(g * NE, g * NL);
    color = vec4(vec3(kd * NL + ks * D * G * F / NE), 1.0);
}
"""
QUAD_VS = """#version 330 core
in vec2 pos; out vec2 uv;
void main() { uv = pos * 0.5 + 0.5; gl_Position = vec4(pos, 0.0, 1.0); }
"""


def gpu_ms(ctx, draw, frames: int) -> float:  # type: ignore[no-untyped-def]
    """GPU time of one ``draw()`` in milliseconds, after two warm-ups: the median of timer
    queries where the driver has them, and never less than the wall time of ``frames`` draws
    ended by glFinish, divided by ``frames`` (software GL runs draws at the flush)."""
    draw()
    draw()
    ctx.finish()
    times = []
    q = ctx.query(time=True)
    t0 = time.perf_counter()
    for _ in range(frames):
        with q:
            draw()
        times.append(q.elapsed / 1e6)
    ctx.finish()
    wall = (time.perf_counter() - t0) * 1e3 / frames
    return (
        max(statistics.median(times), wall)
        if "llvmpipe" in ctx.info["GL_RENDERER"]
        else (statistics.median(times))
    )


def host_ms(draw, frames: int) -> float:  # type: ignore[no-untyped-def]
    """CPU time of one ``draw()`` call, the GPU not waited for: the median over ``frames``."""
    times = []
    for _ in range(frames):
        t0 = time.perf_counter()
        draw()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def scene_pair(name: str, size: int, frames: int, ctx, overdraw: int = 1) -> dict:  # type: ignore[no-untyped-def]
    import moderngl

    from cgpy.oracle import cgc_glsl
    from cgpy.runtime.host.params import compile_programs
    from cgpy.runtime.host.scene import load_scene

    path = Path(name) if name.endswith(".toml") else ROOT / "examples" / "lab5" / f"{name}.toml"
    scene = load_scene(path).with_overrides(size=(size, size))
    from cgpy.runtime.gpu.gl import GPUSceneRenderer

    vertex, fragment, _ = compile_programs(
        str(scene.vertex), str(scene.fragment), scene.vertex_entry, scene.fragment_entry
    )
    ours = GPUSceneRenderer(scene, vertex, fragment, ctx=ctx)
    frame = next(iter(ours.frames()))
    bindings = ours.bindings(frame)
    ours.runner.apply(bindings)
    result: dict = {"scene": path.stem}
    runner = ours.runner

    def draw_ours() -> None:
        runner.draw(bindings, scene.clear)
        if overdraw > 1:
            ctx.depth_func = "<="
            for _ in range(overdraw - 1):
                runner._vao.render(moderngl.TRIANGLES, vertices=runner._vertex_count)

    result["cgpy_ms"] = gpu_ms(ctx, draw_ours, frames)
    result["host_ms"] = host_ms(lambda: runner.draw(bindings, scene.clear), frames)
    ctx.finish()
    image = ours.render(frame)
    depth = np.frombuffer(ours.runner.fbo.read(attachment=-1, components=1, dtype="f4"), "f4")
    covered = int(np.count_nonzero(depth < 1.0))
    result["covered"] = covered
    result["cgpy_gpix_s"] = covered * overdraw / (result["cgpy_ms"] / 1e3) / 1e9
    if cgc_glsl.unavailable_reason() is None:
        theirs = cgc_glsl.CgcGlslOracle(scene, ctx=ctx)

        def draw_cgc() -> None:
            theirs.apply(frame)
            theirs.fbo.use()
            ctx.viewport = (0, 0, size, size)
            ctx.enable(moderngl.DEPTH_TEST)
            theirs.fbo.clear(0, 0, 0.3, 1.0, depth=1.0)
            theirs._vao.render(moderngl.TRIANGLES, vertices=theirs._count)
            if overdraw > 1:
                ctx.depth_func = "<="
                for _ in range(overdraw - 1):
                    theirs._vao.render(moderngl.TRIANGLES, vertices=theirs._count)
            ctx.depth_func = "<"

        result["cgc_ms"] = gpu_ms(ctx, draw_cgc, frames)
        result["ratio"] = result["cgpy_ms"] / result["cgc_ms"]
        theirs.release()
    del image
    ours.release()
    return result


def fullscreen(size: int, frames: int, ctx) -> dict:  # type: ignore[no-untyped-def]
    """Task 4's fragment program on every pixel: cgpy's GLSL against a hand-written pass."""
    import cgpy

    fbo = ctx.simple_framebuffer((size, size))
    quad = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], np.float32).tobytes())
    out = {}
    hand = ctx.program(vertex_shader=QUAD_VS, fragment_shader=HAND_CT)
    for k, v in {"L": (0.577, 0.577, 0.577), "kd": 0.5, "ks": 0.5, "m": 0.3, "n": 0.4}.items():
        hand[k].value = v
    vao = ctx.vertex_array(hand, [(quad, "2f", "pos")])

    def draw_hand() -> None:
        fbo.use()
        vao.render(mode=5)  # TRIANGLE_STRIP

    out["hand_ms"] = gpu_ms(ctx, draw_hand, frames)
    frag = cgpy.compile(ROOT / "shaders_cg" / "lab5" / "task4_fragment.cg", stage="fragment")
    reflection = frag.reflection
    names = {v.binding: reflection.name(v) for v in frag.ir.inputs()}
    varyings = "\n".join(f"out vec4 {n};" for n in names.values() if n)
    assign = "\n".join(
        f"    {n} = vec4(normalize(vec3(pos, 1.0)), 1.0);" if b == "TEXCOORD0" else
        f"    {n} = vec4(0.0, 0.0, 1.0, 1.0);"
        for b, n in names.items() if n
    )  # fmt: skip
    vs = (
        "#version 330 core\nin vec2 pos;\n" + varyings + "\nvoid main() {\n" + assign +
        "\n    gl_Position = vec4(pos, 0.0, 1.0);\n}\n"
    )  # fmt: skip
    prog = ctx.program(vertex_shader=vs, fragment_shader=frag.glsl)
    for v in frag.ir.uniforms():
        value = {"lightDir": (0.577, 0.577, 0.577), "kd": 0.5, "ks": 0.5, "m": 0.3, "n": 0.4}
        if reflection.name(v) in prog and v.cg_name in value:
            prog[reflection.name(v)].value = value[v.cg_name]
    vao2 = ctx.vertex_array(prog, [(quad, "2f", "pos")])

    def draw_cgpy() -> None:
        fbo.use()
        vao2.render(mode=5)

    out["cgpy_ms"] = gpu_ms(ctx, draw_cgpy, frames)
    pixels = size * size
    out["hand_gpix_s"] = pixels / (out["hand_ms"] / 1e3) / 1e9
    out["cgpy_gpix_s"] = pixels / (out["cgpy_ms"] / 1e3) / 1e9
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("scenes", nargs="*", default=DEFAULT_SCENES)
    ap.add_argument("--size", type=int, default=2048)
    ap.add_argument("--frames", type=int, default=50)
    ap.add_argument("--overdraw", type=int, default=1, help="draw each mesh N times per frame")
    args = ap.parse_args()
    from cgpy.runtime.gpu.gl import create_context

    ctx = create_context()
    print(f"GL: {ctx.info['GL_RENDERER']} ({ctx.info['GL_VERSION']}); frames {args.size}², "
          f"overdraw {args.overdraw}")  # fmt: skip
    print(f"{'scene':28} {'cgpy ms':>9} {'cgc ms':>9} {'cgpy/cgc':>9} {'covered':>9} {'Gpix/s':>8}"
          f" {'host ms':>8}")  # fmt: skip
    for name in args.scenes:
        try:
            r = scene_pair(name, args.size, args.frames, ctx, args.overdraw)
        except Exception as e:  # noqa: BLE001 - report and go on with the next scene
            print(f"{name:28} failed: {type(e).__name__}: {str(e).splitlines()[0]}")
            continue
        cgc_ms = f"{r['cgc_ms']:9.3f}" if "cgc_ms" in r else f"{'-':>9}"
        ratio = f"{r['ratio']:9.2f}" if "ratio" in r else f"{'-':>9}"
        print(f"{r['scene']:28} {r['cgpy_ms']:9.3f} {cgc_ms} {ratio} {r['covered']:9d} "
              f"{r['cgpy_gpix_s']:8.2f} {r['host_ms']:8.3f}")  # fmt: skip
    f = fullscreen(args.size, args.frames, ctx)
    print(
        f"full-screen task-4 fragment pass at {args.size}²: cgpy {f['cgpy_ms']:.3f} ms "
        f"({f['cgpy_gpix_s']:.2f} Gpix/s), hand-written {f['hand_ms']:.3f} ms "
        f"({f['hand_gpix_s']:.2f} Gpix/s); target cgpy >= 5 Gpix/s"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
