"""GPU time of shading-bound RetroArch passes: cgpy's GLSL against cgc's (issue 14).

Run: python benchmarks/gpu_shading.py [--output 3840x2160] [--frames 20]
     [--common-shaders DIR] [SHADER.cg ...]

A frame drawn 4x or more is bound by the fragment shader, not by framebuffer writes (the lab's
teapot at 2048² is: ``gpu_time.py``).  Each shader is one full-screen pass from a 320x240 frame
to the output size, as RetroArch draws a bare shader.  Side by side in one run, interleaved:

* cgpy: ``cgpy run SHADER.cg``'s chain runner on the GPU (its GLSL, its uniforms);
* cgc: ``cgc -profile glslv/glslf -po version=150 -DPARAMETER_UNIFORM`` of the same file, drawn
  into the same framebuffer with the same quad, frame texture and uniform values.  cgc's GLSL
  needs two fix-ups to link in a core profile, as RetroArch's ``tools/cg2glsl.py`` does its
  own: ``input`` is a reserved word of GLSL 1.50 (the struct ``input`` is renamed), and the
  two stages declare the uniform structs with members numbered per stage (each stage's are
  renamed apart).  cgc drops the varyings that have no semantic, so its fragment stage reads
  zeros where cgpy's reads the vertex stage's values: the work is the same code.

The GPU time of one pass (clear and draw; GL timer queries, on llvmpipe the wall time to
glFinish; the median), the ratio cgpy/cgc (target <= 1.0), the output pixels per second, and
each picture's mean colour (both drew something).
"""

from __future__ import annotations

import argparse
import re
import statistics
import sys
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

DEFAULT = (
    "xbr/shaders/xbr-lv3.cg",
    "crt/shaders/crt-geom.cg",
    "windowed/shaders/jinc2.cg",
    "sabr/shaders/sabr-v3.0.cg",
)
_STRUCTS = ("input", "orig", "prev")
_INSTANCES = re.compile(r"\b(_IN1|_ORIG1|_PREV1)\b")


def _apart(glsl: str, suffix: str) -> str:
    """cgc's GLSL with its uniform structs and their instances named for one stage."""
    for ty in _STRUCTS:
        glsl = re.sub(rf"\b{ty}\b", f"cg_{ty}{suffix}", glsl)
    return _INSTANCES.sub(lambda m: m.group(1) + suffix, glsl)


def _ortho() -> np.ndarray:
    """RetroArch's modelViewProj for the [0, 1]² quad: ortho(0, 1, 0, 1, -1, 1), as rows."""
    return np.array([[2, 0, 0, -1], [0, 2, 0, -1], [0, 0, -1, 0], [0, 0, 0, 1]], np.float32)


def _pragma_defaults(path: Path) -> dict[str, float]:
    found = re.findall(r'#pragma\s+parameter\s+(\w+)\s+"[^"]*"\s+([-+.\deE]+)', path.read_text())
    return {name: float(value) for name, value in found}


class CgcPass:
    """cgc's translation of a RetroArch pass, drawn as the chain runner draws cgpy's."""

    def __init__(self, ctx: Any, path: Path, frame: tuple[int, int], texture: tuple[int, int],
                 output: tuple[int, int], image: np.ndarray) -> None:  # fmt: skip
        import moderngl

        from cgpy.oracle import cgc_glsl

        defines = {"PARAMETER_UNIFORM": ""}
        v = cgc_glsl.translate(path, "main_vertex", "vertex", defines)
        f = cgc_glsl.translate(path, "main_fragment", "fragment", defines)
        cgc_glsl.fix_up(v, f)
        self.ctx = ctx
        self.prog = ctx.program(vertex_shader=_apart(v.glsl, "_v"),
                                fragment_shader=_apart(f.glsl, "_f"))  # fmt: skip
        values: dict[str, Any] = {
            "IN.video_size": frame, "IN.texture_size": texture, "IN.output_size": output,
            "IN.frame_count": 1.0, "IN.frame_direction": 1.0, "modelViewProj": _ortho(),
            **_pragma_defaults(path),
        }  # fmt: skip
        for stage, suffix in ((v, "_v"), (f, "_f")):
            for var in stage.uniforms():
                name, _rows = var.glsl
                name = _INSTANCES.sub(lambda m, s=suffix: m.group(1) + s, name)
                name = name.removesuffix("[0]")  # a matrix: an array of its rows
                if name in self.prog and var.name in values:
                    self.prog[name].write(np.asarray(values[var.name], np.float32).tobytes())
        xa, ya = frame[0] / texture[0], frame[1] / texture[1]
        quad = np.array([[0, 0, 0, 1, 0, 0], [1, 0, 0, 1, xa, 0], [0, 1, 0, 1, 0, ya],
                         [1, 1, 0, 1, xa, ya]], np.float32)  # fmt: skip
        self.vbo = ctx.buffer(quad.tobytes())
        content = [(self.vbo, "4f 2f", "cg_Vertex", "TEXCOORD0")]
        if "TEXCOORD0" not in self.prog:
            content = [(self.vbo, "4f 8x", "cg_Vertex")]
        self.vao = ctx.vertex_array(self.prog, content)
        if "COLOR" in self.prog:
            self.prog["COLOR"].value = (1.0, 1.0, 1.0, 1.0)  # a constant attribute
        self.tex = ctx.texture(texture, 4, image.tobytes())
        self.tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.color = ctx.texture(output, 4)
        self.depth = ctx.depth_renderbuffer(output)
        self.fbo = ctx.framebuffer([self.color], self.depth)
        self.size = output

    def draw(self) -> None:
        import moderngl

        self.fbo.use()
        self.ctx.viewport = (0, 0, *self.size)
        self.ctx.enable(moderngl.DEPTH_TEST)
        self.fbo.clear(0, 0, 0, 1, depth=1.0)
        self.tex.use(0)
        self.vao.render(moderngl.TRIANGLE_STRIP)

    def release(self) -> None:
        for o in (self.vao, self.vbo, self.tex, self.fbo, self.color, self.depth, self.prog):
            o.release()


class Timer:
    """GPU milliseconds of a call: GL timer queries, or on a software renderer (which runs the
    draws at the flush, so that its queries read ~0) the wall time up to glFinish."""

    def __init__(self, ctx: Any) -> None:
        import time

        self.ctx, self.clock = ctx, time.perf_counter
        self.software = "llvmpipe" in str(ctx.info.get("GL_RENDERER", "")).lower()
        self.query = ctx.query(time=True)

    def ms(self, call: Any, *args: Any) -> float:
        if self.software:
            self.ctx.finish()
            t0 = self.clock()
            call(*args)
            self.ctx.finish()
            return (self.clock() - t0) * 1e3
        with self.query:
            call(*args)
        return float(self.query.elapsed) / 1e6


def main() -> int:
    from cgpy.runtime.backend import renderer_name
    from cgpy.runtime.chain.plan import default_texture_size
    from cgpy.runtime.chain.runner import ChainRunner
    from cgpy.runtime.chain.spec import ChainSpec
    from cgpy.runtime.gpu.gl import create_context

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("shaders", nargs="*", default=list(DEFAULT))
    ap.add_argument("--output", default="3840x2160")
    ap.add_argument("--frames", type=int, default=20)
    ap.add_argument("--common-shaders", default=str(Path.home() / ".cache/cgpy/common-shaders"))
    args = ap.parse_args()
    output = tuple(int(v) for v in args.output.split("x"))
    frame = (320, 240)
    texture = default_texture_size(*frame)
    ctx = create_context()
    rng = np.random.default_rng(1)
    image = rng.integers(0, 256, (texture[1], texture[0], 4), dtype=np.uint8)
    print(f"OpenGL: {renderer_name(ctx)}; {frame[0]}x{frame[1]} -> {output[0]}x{output[1]}")
    print(f"{'shader':34} {'cgpy ms':>9} {'cgc ms':>9} {'cgpy/cgc':>9} {'Gpix/s':>8}  mean colour")
    for name in args.shaders:
        path = Path(args.common_shaders) / name
        try:
            chain = ChainSpec.single(str(path))
            ours = ChainRunner(chain, frame, output, backend="gpu")  # type: ignore[arg-type]
            theirs = CgcPass(ctx, path, frame, texture, output, image)
        except Exception as e:  # noqa: BLE001 - report and go on with the next shader
            print(f"{name:34} failed: {type(e).__name__}: {str(e).splitlines()[0][:80]}")
            continue
        surfaces = ours.surfaces
        spent: list[float] = []
        draw = surfaces.draw
        timer = Timer(surfaces.ctx)

        def timed(*a: Any, draw: Any = draw, timer: Timer = timer, spent: list = spent) -> None:
            spent.append(timer.ms(draw, *a))

        surfaces.draw = timed
        frame_image = image[: frame[1], : frame[0]].copy()
        mine = ours.render_frame(frame_image, 0)
        theirs.draw()
        cgc_image = np.frombuffer(theirs.fbo.read(components=4), np.uint8)
        cgpy_ms, cgc_ms = [], []
        for k in range(args.frames):  # interleaved: both see the same clocks
            spent.clear()
            ours.render_frame(frame_image, k + 1)
            cgpy_ms.append(sum(spent))
            cgc_ms.append(timer.ms(theirs.draw))
        a, b = statistics.median(cgpy_ms), statistics.median(cgc_ms)
        gpix = output[0] * output[1] / (a / 1e3) / 1e9
        # the mean colours say both drew the picture (cgc's differs where it dropped varyings)
        ours_mean = np.asarray(mine)[..., :3].mean()
        means = f"{ours_mean:6.1f} {cgc_image.reshape(-1, 4)[:, :3].mean():6.1f}"
        print(f"{name:34} {a:9.3f} {b:9.3f} {a / b:9.2f} {gpix:8.2f}  {means}")
        ours.release()
        theirs.release()
    return 0


if __name__ == "__main__":
    sys.exit(main())
