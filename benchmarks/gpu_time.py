"""GPU time per frame: cgpy's GLSL against cgc's own GLSL, and fragment throughput.

Run: python benchmarks/gpu_time.py [--size 2048] [--frames 50] [--overdraw 64] [SCENE.toml ...]
(default: the lab's scenes).  Needs an OpenGL context (EGL) and, for the comparison, NVIDIA's
cgc (``$CGC`` or on the PATH).  For each scene, side by side in one run: the GPU time of one
draw (GL timer queries around clear + draw, no read-back; the uniforms and textures put in
place before, untimed, on both sides) with cgpy's programs and with cgc's translation of the
same programs (``cgc -profile glslv/glslf -po version=150``), the ratio cgpy / cgc (target
<= 1.0; printed only where the two pictures are the same, every pixel within 2 levels, else
``differs``), and the fragment throughput of cgpy's draw in covered pixels per second.  A
full-screen pass of the task-4 Cook-Torrance fragment program (cgpy's GLSL, and a hand-written
GLSL version of the same formulas) gives the throughput of the fragment stage alone, in Gpix/s.

``--overdraw N`` draws each scene's mesh N times per frame with the depth test at ``<=`` (every
layer shaded, the framebuffer cleared once), so that the shading, not the clear and the
framebuffer writes of one layer, is what the timer sees (issue 14).  The last column gives the
largest difference of cgc's picture from cgpy's, and of cgpy's picture of N layers from its
picture of one (0: each layer shades the same fragments to the same colours again).

The ``host ms`` column is the runner's per-frame work on the host (issue 14's target: <= 0.2
ms): the calling thread's CPU time of one call of the runner's draw with its draw and clear
calls made no-ops (uniforms, textures, state; none of a software renderer's drawing).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
#: the most a pixel may differ (8-bit levels) between cgpy's and cgc's pictures for a ratio
LEVELS = 2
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
    queries, or on llvmpipe (which draws at the flush, its queries reading ~0) the median of
    the process's CPU time from glFinish to glFinish (every thread's, llvmpipe's rasteriser
    threads included; unlike the wall clock it leaves out other processes' share of a shared
    machine)."""
    draw()
    draw()
    ctx.finish()
    times = []
    if "llvmpipe" in ctx.info["GL_RENDERER"]:
        for _ in range(frames):
            ctx.finish()
            t0 = time.process_time()
            draw()
            ctx.finish()
            times.append((time.process_time() - t0) * 1e3)
        return statistics.median(times)
    q = ctx.query(time=True)
    for _ in range(frames):
        with q:
            draw()
        times.append(q.elapsed / 1e6)
    return statistics.median(times)


class _NoDraw:
    """A vertex array whose draws are no-ops (``host_ms``)."""

    def __init__(self, vao) -> None:  # type: ignore[no-untyped-def]
        self.vao = vao

    def render(self, *args, **kw) -> None:  # type: ignore[no-untyped-def]
        pass


def host_ms(runner, draw, frames: int) -> float:  # type: ignore[no-untyped-def]
    """The calling thread's CPU time of one ``draw()`` with the runner's draw and clear calls
    made no-ops (what is left is what the runner adds on the host: uniforms, textures, state;
    none of a software renderer's drawing, which llvmpipe does partly on the calling thread):
    the median over ``frames``."""
    import moderngl

    vao, clear = runner._vao, moderngl.Framebuffer.clear
    runner._vao = _NoDraw(vao)
    moderngl.Framebuffer.clear = lambda *a, **k: None  # type: ignore[method-assign]
    times = []
    try:
        for _ in range(frames):
            t0 = time.thread_time()
            draw()
            times.append((time.thread_time() - t0) * 1e3)
    finally:
        runner._vao = vao
        moderngl.Framebuffer.clear = clear  # type: ignore[method-assign]
    return statistics.median(times)


def scene_pair(name: str, size: int, frames: int, ctx, overdraw: int = 1) -> dict:  # type: ignore[no-untyped-def]
    import moderngl

    from cgpy.oracle import cgc_glsl
    from cgpy.runtime.gpu import glstate
    from cgpy.runtime.gpu.gl import TEXTURE_CUBE_MAP_SEAMLESS
    from cgpy.runtime.host.params import Bindings, compile_programs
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
    result: dict = {"scene": path.stem}
    runner = ours.runner
    nothing = Bindings()

    def draw_ours() -> None:
        runner.draw(nothing, scene.clear)  # the uniforms and textures were put in place before
        if overdraw > 1:
            ctx.depth_func = "<="
            for _ in range(overdraw - 1):
                runner._vao.render(moderngl.TRIANGLES, vertices=runner._vertex_count)
            ctx.depth_func = "<"

    result["host_ms"] = host_ms(runner, lambda: runner.draw(bindings, scene.clear), max(frames, 50))
    runner.apply(bindings)
    result["cgpy_ms"] = gpu_ms(ctx, draw_ours, frames)
    ctx.finish()
    mine = runner.target.read()  # the picture of the timed draws (every layer)
    image = ours.render(frame)
    depth = np.frombuffer(ours.runner.fbo.read(attachment=-1, components=1, dtype="f4"), "f4")
    covered = int(np.count_nonzero(depth < 1.0))
    result["covered"] = covered
    result["cgpy_gpix_s"] = covered * overdraw / (result["cgpy_ms"] / 1e3) / 1e9
    # the layers drawn over the first change no pixel (each fragment is the same again)
    result["layers_same"] = int(np.abs(mine.astype(int) - image).max())
    if cgc_glsl.unavailable_reason() is None:
        theirs = cgc_glsl.CgcGlslOracle(scene, ctx=ctx)

        def draw_cgc() -> None:  # the GL calls GLRunner.draw makes, with cgc's programs
            ctx.disable_direct(TEXTURE_CUBE_MAP_SEAMLESS)
            glstate.reset()
            theirs.fbo.clear(0, 0, 0.3, 1.0, depth=1.0)
            theirs.fbo.use()
            ctx.viewport = (0, 0, size, size)
            theirs._vao.render(moderngl.TRIANGLES, vertices=theirs._count)
            if overdraw > 1:
                ctx.depth_func = "<="
                for _ in range(overdraw - 1):
                    theirs._vao.render(moderngl.TRIANGLES, vertices=theirs._count)
            ctx.depth_func = "<"

        theirs.apply(frame)
        result["cgc_ms"] = gpu_ms(ctx, draw_cgc, frames)
        ctx.finish()
        raw = theirs.fbo.read(components=4, alignment=1)
        cgc_image = np.frombuffer(raw, np.uint8).reshape(mine.shape)
        result["delta"] = int(np.abs(cgc_image.astype(int) - mine).max())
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
          f" {'host ms':>8}  max Δ cgc, layers")  # fmt: skip
    for name in args.scenes:
        try:
            r = scene_pair(name, args.size, args.frames, ctx, args.overdraw)
        except Exception as e:  # noqa: BLE001 - report and go on with the next scene
            print(f"{name:28} failed: {type(e).__name__}: {str(e).splitlines()[0]}")
            continue
        cgc_ms = f"{r['cgc_ms']:9.3f}" if "cgc_ms" in r else f"{'-':>9}"
        ratio = f"{r['ratio']:9.2f}" if "ratio" in r else f"{'-':>9}"
        if r.get("delta", 0) > LEVELS:
            ratio = f"{'differs':>9}"  # not the same picture: no ratio
        deltas = f"{r.get('delta', '-')}, {r['layers_same']}"
        print(f"{r['scene']:28} {r['cgpy_ms']:9.3f} {cgc_ms} {ratio} {r['covered']:9d} "
              f"{r['cgpy_gpix_s']:8.2f} {r['host_ms']:8.3f}  {deltas}")  # fmt: skip
    f = fullscreen(args.size, args.frames, ctx)
    print(
        f"full-screen task-4 fragment pass at {args.size}²: cgpy {f['cgpy_ms']:.3f} ms "
        f"({f['cgpy_gpix_s']:.2f} Gpix/s), hand-written {f['hand_ms']:.3f} ms "
        f"({f['hand_gpix_s']:.2f} Gpix/s); target cgpy >= 5 Gpix/s"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
