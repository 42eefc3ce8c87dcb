"""GPU time of shading-bound RetroArch passes: cgpy's GLSL against cgc's and hand-written GLSL
(issue 14).

Run: python benchmarks/gpu_shading.py [--output 3840x2160] [--frames 20]
     [--common-shaders DIR] [SHADER.cg | PRESET.cgp ...]

Each shader (a bare ``.cg``: one full-screen pass, as RetroArch draws one) or preset (every
pass; crt-royale's twelve) runs on cgpy's chain runner from a 320x240 frame of pixel art to the
output size.  Then every pass is drawn again by the other programs, with exactly what the
chain gave cgpy's pass: the same quad and attribute routing, the same uniform values (the
bindings the chain runner made), the same input textures (the chain's own: the frame, the
earlier passes' outputs, the LUTs), into a target of the same size and format, cleared alike:

* cgc: ``cgc -profile glslv/glslf -po version=150`` of the pass with the chain's defines
  (``-DPARAMETER_UNIFORM``, the aliases).  Its GLSL needs fix-ups to mean in a core profile what
  the Cg means (``cgpy.oracle.cgc_glsl.fix_up``: the struct named ``input``, and the varyings
  without a semantic that cgc's GLSL drops); the two stages declare the uniform structs with
  members numbered per stage, so each stage's structs are renamed apart here.
* hand-written GLSL, where there is one (``HAND``): jinc2.cg's filter written directly.

A ratio is printed only where the pictures are the same: every pixel within 2 levels (8-bit;
float targets scaled by 255) of cgpy's, else ``differs``.  The time of a pass is its clear and
draw alone, the uniforms and textures put in place before the clock starts on both sides (the
host work a frame adds is ``retroarch.py``'s column): GL timer queries, or on llvmpipe (which
draws at the flush) the process's CPU time from glFinish to glFinish; the median of
``--frames``, interleaved.  Gpix/s is the pass's output pixels over cgpy's time; ``mean`` the
mean RGB level of cgpy's picture (it drew something); ``max Δ`` the largest difference of each
other picture from cgpy's.
"""

from __future__ import annotations

import argparse
import re
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from cgpy.runtime.host.renderer import CURRENT_VALUES, DEFAULT_ATTRIBUTE  # noqa: E402

DEFAULT = (
    "xbr/shaders/xbr-lv3.cg",
    "crt/shaders/crt-geom.cg",
    "windowed/shaders/jinc2.cg",
    "sabr/shaders/sabr-v3.0.cg",
    "crt/crt-royale.cgp",
)
FRAME = (320, 240)
#: the most a pixel may differ (8-bit levels) for two pictures to be the same
LEVELS = 2

_STRUCT = re.compile(r"^struct\s+(\w+)\s*\{", re.M)
_UNIFORM_STRUCT = re.compile(r"^uniform\s+(\w+)\s+(\w+)\s*;", re.M)
_INDEXED = re.compile(r"^(?P<base>.*)\[(?P<index>\d+)\]$")

HAND_VERTEX = """#version 330 core
uniform mat4 mvp;  // Cg's rows as columns: position * mvp is mul(modelViewProj, position)
in vec4 position;
in vec2 texcoord;
out vec2 uv;
void main() { gl_Position = position * mvp; uv = texcoord; }
"""
#: windowed/shaders/jinc2.cg's fragment program, written as one would write it in GLSL
HAND_JINC2 = """#version 330 core
uniform sampler2D decal;
uniform vec2 texture_size;
uniform float JINC2_WINDOW_SINC, JINC2_SINC, JINC2_AR_STRENGTH;
in vec2 uv;
out vec4 color;
const float pi = 3.1415926535897932384626433832795;
void main() {
    float wa = JINC2_WINDOW_SINC * pi, wb = JINC2_SINC * pi;
    vec2 pc = uv * texture_size;
    vec2 tc = floor(pc - 0.5) + 0.5;
    vec3 sum = vec3(0.0), lo = vec3(1e30), hi = vec3(-1e30);
    float total = 0.0;
    for (int j = -1; j <= 2; j++) {
        for (int i = -1; i <= 2; i++) {
            vec2 at = tc + vec2(i, j);
            float x = distance(pc, at);
            float w = x == 0.0 ? wa * wb : sin(x * wa) * sin(x * wb) / (x * x);
            vec3 c = texture(decal, at / texture_size).rgb;
            sum += w * c;
            total += w;
            if (i >= 0 && i <= 1 && j >= 0 && j <= 1) { lo = min(lo, c); hi = max(hi, c); }
        }
    }
    vec3 filtered = sum / total;
    color = vec4(mix(filtered, clamp(filtered, lo, hi), JINC2_AR_STRENGTH), 1.0);
}
"""
#: hand-written programs by shader file: (vertex, fragment, GLSL uniform -> (stage, Cg name))
HAND = {
    "jinc2.cg": (HAND_VERTEX, HAND_JINC2, {
        "mvp": (0, "modelViewProj"), "decal": (1, "decal"), "texture_size": (1, "IN.texture_size"),
        "JINC2_WINDOW_SINC": (1, "JINC2_WINDOW_SINC"), "JINC2_SINC": (1, "JINC2_SINC"),
        "JINC2_AR_STRENGTH": (1, "JINC2_AR_STRENGTH"),
    }),
}  # fmt: skip


def apart(glsl: str, suffix: str) -> tuple[str, dict[str, str]]:
    """cgc's GLSL of one stage with its struct types and uniform struct instances renamed for
    that stage (``_IN1`` -> ``_IN1_v``), and the instance renames."""
    structs = set(_STRUCT.findall(glsl))
    instances = {name: name + suffix for ty, name in _UNIFORM_STRUCT.findall(glsl)
                 if ty in structs}  # fmt: skip
    for ty in sorted(structs, key=len, reverse=True):
        glsl = re.sub(rf"\b{ty}\b", ty + suffix, glsl)
    for old, new in instances.items():
        glsl = re.sub(rf"\b{old}\b", new, glsl)
    return glsl, instances


class Target:
    """Where a pass draws: the chain's kind of framebuffer, of the same size and format."""

    def __init__(self, runner: Any, k: int) -> None:
        from cgpy.runtime.gpu.gl import GLTarget

        p = runner.passes[k]
        self.surfaces = runner.surfaces
        if p.target is None:
            self.screen: Any = GLTarget(self.surfaces.ctx, p.plan.output_size)
            self.chain: Any = None
            self.fbo, self.size = self.screen.fbo, p.plan.output_size
        else:
            self.chain = self.surfaces.target(p.plan, p.target.sampling)
            self.fbo, self.size = self.chain.framebuffer, p.target.image

    def draw(self, render: Callable[[], None]) -> None:
        """Clear and ``render`` as ``GpuSurfaces.draw`` and ``GLRunner.draw`` do."""
        from cgpy.runtime.chain.plan import CLEAR_COLOR, FBO_CLEAR_COLOR
        from cgpy.runtime.chain.surfaces import _FRAMEBUFFER_SRGB, filter_name
        from cgpy.runtime.gpu import glstate
        from cgpy.runtime.gpu.gl import TEXTURE_CUBE_MAP_SEAMLESS

        ctx = self.surfaces.ctx
        (ctx.enable_direct if self.chain is not None else ctx.disable_direct)(_FRAMEBUFFER_SRGB)
        ctx.disable_direct(TEXTURE_CUBE_MAP_SEAMLESS)
        glstate.reset()
        if self.chain is None:
            self.screen.clear(CLEAR_COLOR[:3])
        else:
            self.fbo.clear(*FBO_CLEAR_COLOR, depth=1.0, viewport=None)
        self.fbo.use()
        ctx.viewport = (0, 0, *self.size)
        render()
        ctx.disable_direct(_FRAMEBUFFER_SRGB)
        if self.chain is not None and filter_name(self.chain.sampling) == "mipmap":
            self.chain.texture.build_mipmaps()

    def release(self) -> None:
        if self.chain is None:
            self.screen.release()
        else:
            self.chain.texture.release()
            self.chain.framebuffer.release()


def read_levels(chain_target: Any, screen: Any, size: tuple[int, int]) -> np.ndarray:
    """What a pass drew, (h, w, 4) in 8-bit levels (float targets scaled by 255)."""
    w, h = size
    if chain_target is None:
        raw = screen.fbo.read(components=4, alignment=1)
        return np.frombuffer(raw, np.uint8).reshape(h, w, 4).astype(np.float64)
    tex = chain_target.texture
    if chain_target.float_fbo:
        data = np.frombuffer(tex.read(alignment=1), np.float32).reshape(*tex.size[::-1], 4)
        return data[:h, :w].astype(np.float64) * 255.0
    data = np.frombuffer(tex.read(alignment=1), np.uint8).reshape(*tex.size[::-1], 4)
    return data[:h, :w].astype(np.float64)


class OtherPass:
    """A pass drawn by another GLSL program pair from what the chain gave cgpy's: ``uniforms``
    maps each of its GLSL uniforms to (stage, Cg name), whose value (row by row, every element
    of an array) it takes whole; ``attributes`` maps each of its inputs to the quad's array, or
    to the constant it reads where the quad has none (GL's current value)."""

    def __init__(self, runner: Any, k: int, bindings: Any, vertex: str, fragment: str,
                 uniforms: dict[str, tuple[int, str]],
                 attributes: Callable[[str], str | tuple[float, ...]]) -> None:  # fmt: skip
        from cgpy.runtime.chain.attributes import quad

        p = runner.passes[k]
        ctx = self.ctx = runner.surfaces.ctx
        self.program = ctx.program(vertex_shader=vertex, fragment_shader=fragment)
        values = {(b.program, b.var.cg_name): b.value for b in bindings.uniforms}
        images = {(s.program, s.var.cg_name): s.image for s in bindings.samplers}
        self.textures: list[Any] = []
        self.writes: list[tuple[Any, bytes]] = []
        for glsl, (stage, cg_name) in uniforms.items():
            if glsl not in self.program:
                continue  # not referenced: gone from the GLSL
            uni = self.program[glsl]
            if (stage, cg_name) in images:
                self.textures.append(images[stage, cg_name])
                uni.value = len(self.textures) - 1
                continue
            if (stage, cg_name) not in values:
                continue
            value = np.asarray(values[stage, cg_name], np.float64).ravel()
            buf = np.zeros(uni.array_length * uni.dimension)
            buf[: min(value.size, buf.size)] = value[: buf.size]  # the driver trims array tails
            kind = np.int32 if uni.fmt and uni.fmt[-1] in "iu" else np.float32
            self.writes.append((uni, buf.astype(kind).tobytes()))
        assert p.fed is not None and p.inputs is not None
        mesh = quad(p.plan, *p.fed, window=p.window)
        content, self.buffers = [], []
        for name in self.program:
            member = self.program[name]
            if type(member).__name__ != "Attribute":
                continue
            source = attributes(name)
            data = mesh.attribute(source) if isinstance(source, str) else None
            if data is None:
                constant = source if isinstance(source, tuple) else DEFAULT_ATTRIBUTE
                buf = ctx.buffer(np.array(constant, np.float32).tobytes())
                content.append((buf, "4f/i", name))
            else:
                buf = ctx.buffer(np.ascontiguousarray(data, np.float32).tobytes())
                content.append((buf, f"{data.shape[1]}f", name))
            self.buffers.append(buf)
        index = ctx.buffer(np.ascontiguousarray(mesh.indices, np.uint32).tobytes())
        self.buffers.append(index)
        self.count = int(mesh.indices.size)
        self.vao = ctx.vertex_array(self.program, content, index_buffer=index,
                                    index_element_size=4)  # fmt: skip
        self.target = Target(runner, k)

    def bind(self) -> None:
        """Uniforms and textures in place (not timed)."""
        for uni, raw in self.writes:
            uni.write(raw)
        for unit, tex in enumerate(self.textures):
            tex.use(location=unit)

    def draw(self) -> None:
        import moderngl

        self.target.draw(lambda: self.vao.render(moderngl.TRIANGLES, vertices=self.count))

    def image(self) -> np.ndarray:
        return read_levels(self.target.chain, getattr(self.target, "screen", None),
                           self.target.size)  # fmt: skip

    def release(self) -> None:
        for obj in (self.vao, *self.buffers, self.program):
            obj.release()
        self.target.release()


def cgc_pass(runner: Any, k: int, bindings: Any) -> OtherPass:
    """Pass ``k`` as cgc translates it."""
    from cgpy.ir.binding import attribute_location
    from cgpy.oracle import cgc_glsl
    from cgpy.runtime.chain.programs import STOCK, chain_defines

    p = runner.passes[k]
    defines = chain_defines(runner.chain)
    with tempfile.TemporaryDirectory(prefix="cgpy-bench-") as tmp:
        if p.plan.spec is None:  # the driver's pass-through: cgpy's copy of it, as a file
            path = Path(tmp) / "stock.cg"
            path.write_text(STOCK)
        else:
            path = Path(p.plan.spec.shader)
        v = cgc_glsl.translate(path, "main_vertex", "vertex", defines)
        f = cgc_glsl.translate(path, "main_fragment", "fragment", defines)
    cgc_glsl.fix_up(v, f)
    vs, v_renames = apart(v.glsl, "_v")
    fs, f_renames = apart(f.glsl, "_f")
    uniforms: dict[str, tuple[int, str]] = {}
    for stage, prog, renames in ((0, v, v_renames), (1, f, f_renames)):
        for var in prog.uniforms():
            name = var.glsl[0].split()[0] if var.glsl[0] else ""  # a sampler: "_decal 0"
            head, dot, rest = name.partition(".")
            outer = head.split("[")[0]
            if outer in renames:
                name = renames[outer] + head[len(outer):] + dot + rest
            cg_name = var.name
            m = _INDEXED.match(name)
            if m:  # a matrix (an array of its rows) or an array's element: the whole array
                name = m["base"]
                cm = _INDEXED.match(cg_name)
                cg_name = cm["base"] if cm else cg_name
            if name:
                uniforms.setdefault(name, (stage, cg_name))
    routing = p.inputs.routing if p.inputs is not None else {}

    def attribute(name: str) -> str | tuple[float, ...]:
        location = attribute_location(cgc_glsl.input_semantic(name))
        if location is None:
            return DEFAULT_ATTRIBUTE
        return routing.get(location) or CURRENT_VALUES.get(location, DEFAULT_ATTRIBUTE)

    return OtherPass(runner, k, bindings, vs, fs, uniforms, attribute)


def hand_pass(runner: Any, k: int, bindings: Any) -> OtherPass | None:
    p = runner.passes[k]
    if p.plan.spec is None or Path(p.plan.spec.shader).name not in HAND:
        return None
    vs, fs, names = HAND[Path(p.plan.spec.shader).name]
    return OtherPass(runner, k, bindings, vs, fs, names,
                     lambda name: name if name in ("position", "texcoord") else DEFAULT_ATTRIBUTE)


class Timer:
    """GPU milliseconds of a call: GL timer queries, or on a software renderer (which runs the
    draws at the flush, so that its queries read ~0) the CPU time of the process from glFinish
    to glFinish (every thread's: llvmpipe's rasteriser threads do the drawing; unlike the wall
    clock it leaves out what other processes take of a shared machine)."""

    def __init__(self, ctx: Any) -> None:
        self.ctx = ctx
        self.software = "llvmpipe" in str(ctx.info.get("GL_RENDERER", "")).lower()
        self.query = ctx.query(time=True)

    def ms(self, call: Callable[[], None]) -> float:
        if self.software:
            self.ctx.finish()
            t0 = time.process_time()
            call()
            self.ctx.finish()
            return (time.process_time() - t0) * 1e3
        with self.query:
            call()
        return float(self.query.elapsed) / 1e6


def same(a: np.ndarray, b: np.ndarray) -> tuple[bool, float]:
    """Whether two pictures are the same (every pixel within ``LEVELS``), and the largest
    difference."""
    if a.shape != b.shape:
        return False, float("inf")
    with np.errstate(invalid="ignore"):
        equal = (a == b) | (np.isnan(a) & np.isnan(b))  # the same inf or NaN: no difference
        delta = np.where(equal, 0.0, np.abs(a - b))
    worst = float(np.nan_to_num(delta, nan=np.inf).max()) if delta.size else 0.0
    return worst <= LEVELS, worst


def write_pictures(path: Path, pictures: list[np.ndarray]) -> None:
    """The pictures side by side, upright, as one PNG."""
    from PIL import Image

    path.parent.mkdir(parents=True, exist_ok=True)
    row = np.concatenate([np.clip(np.nan_to_num(p), 0, 255)[::-1] for p in pictures], axis=1)
    Image.fromarray(row.astype(np.uint8)[..., :3]).save(path)


def load_chain(name: str, root: Path) -> Any:
    from cgpy.core.diagnostics import DiagnosticBag
    from cgpy.formats.retroarch.preset import load_preset
    from cgpy.runtime.chain.spec import ChainSpec

    path = Path(name) if Path(name).is_file() else root / name
    if path.suffix == ".cgp":
        return load_preset(path, DiagnosticBag())
    return ChainSpec.single(str(path))


def main() -> int:
    from benchmarks.retroarch import pixel_art
    from cgpy.runtime.backend import renderer_name
    from cgpy.runtime.chain.runner import ChainRunner
    from cgpy.runtime.host.params import Bindings

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("shaders", nargs="*", default=list(DEFAULT))
    ap.add_argument("--output", default="3840x2160")
    ap.add_argument("--frames", type=int, default=20)
    ap.add_argument("--common-shaders", default=str(Path.home() / ".cache/cgpy/common-shaders"))
    ap.add_argument("--pictures", metavar="DIR",
                    help="write each pass's pictures there, cgpy's | cgc's | hand-written")
    args = ap.parse_args()
    output = tuple(int(v) for v in args.output.split("x"))
    frame = pixel_art(*FRAME)
    root = Path(args.common_shaders)
    nothing = Bindings()
    header = False
    for name in args.shaders:
        try:
            runner = ChainRunner(load_chain(name, root), FRAME, output,  # type: ignore[arg-type]
                                 backend="gpu")  # fmt: skip
        except Exception as e:  # noqa: BLE001 - report and go on with the next shader
            print(f"{name:40} failed: {type(e).__name__}: {str(e).splitlines()[0][:80]}")
            continue
        surfaces = runner.surfaces
        if not header:
            print(f"OpenGL: {renderer_name(surfaces.ctx)}; {FRAME[0]}x{FRAME[1]} -> "
                  f"{output[0]}x{output[1]}; the median of {args.frames} frames")  # fmt: skip
            print(f"{'pass':44} {'output':>10} {'cgpy ms':>9} {'cgc ms':>9} {'cgpy/cgc':>9} "
                  f"{'hand ms':>8} {'cgpy/hand':>9} {'Gpix/s':>7} {'mean':>6}  "
                  "max Δ cgc, hand")  # fmt: skip
            header = True
        timer = Timer(surfaces.ctx)
        drawn: list[tuple[Any, Any, Any]] = []
        draw = surfaces.draw

        def record(r: Any, b: Any, t: Any, draw: Any = draw, drawn: list = drawn) -> None:
            drawn.append((r, b, t))
            draw(r, b, t)

        surfaces.draw = record
        runner.render_frame(frame, 0)  # warm-up: the first draw compiles the GL programs
        drawn.clear()
        runner.render_frame(frame, 1)
        surfaces.draw = draw
        totals = [0.0, 0.0, 0.0]
        complete = True  # every pass has a cgc time: the chain's ratio is printed
        for k, (glrunner, bindings, target) in enumerate(drawn):
            p = runner.passes[k]
            label = f"{Path(name).name} #{k}" if len(drawn) > 1 else Path(name).name
            if len(drawn) > 1 and p.plan.spec is not None:
                label += f" {Path(p.plan.spec.shader).stem[:28]}"
            mine = read_levels(target, glrunner.target, p.plan.output_size)
            others: list[OtherPass | None] = []
            status: list[str] = []  # per other: "", "-" (none), "differs" or why it failed
            deltas: list[str] = []
            pictures = [mine]
            for make in (cgc_pass, hand_pass):
                try:
                    other = make(runner, k, bindings)
                except Exception as e:  # noqa: BLE001 - the row says why
                    others.append(None)
                    status.append("failed")
                    deltas.append(f"{make.__name__}: {type(e).__name__}: "
                                  f"{str(e).splitlines()[0][:60]}")  # fmt: skip
                    continue
                if other is None:
                    others.append(None)
                    status.append("-")
                    deltas.append("-")
                    continue
                other.bind()
                other.draw()
                theirs = other.image()
                pictures.append(theirs)
                ok, delta = same(theirs, mine)
                deltas.append(f"{delta:.0f}")
                if not ok:
                    other.release()
                    other = None
                others.append(other)
                status.append("" if ok else "differs")
            if args.pictures:
                write_pictures(Path(args.pictures) / f"{Path(name).stem}_{k}.png", pictures)
            ours_ms: list[float] = []
            theirs_ms: list[list[float]] = [[], []]

            def ours(glrunner: Any = glrunner, target: Any = target, surfaces: Any = surfaces,
                     nothing: Any = nothing) -> None:
                surfaces.draw(glrunner, nothing, target)  # uniforms and textures set before

            for _ in range(args.frames):  # interleaved: both see the same clocks
                glrunner.apply(bindings)
                ours_ms.append(timer.ms(ours))
                for j, other in enumerate(others):
                    if other is not None:
                        other.bind()
                        theirs_ms[j].append(timer.ms(other.draw))
            a = statistics.median(ours_ms)
            totals[0] += a
            cols = []
            for j, width in ((0, 9), (1, 8)):
                if others[j] is None:
                    cols.append((f"{'-':>{width}}", f"{status[j]:>9}"))
                    continue
                b = statistics.median(theirs_ms[j])
                totals[j + 1] += b
                cols.append((f"{b:{width}.3f}", f"{a / b:9.2f}"))
            complete = complete and others[0] is not None
            w, h = p.plan.output_size
            gpix = w * h / (a / 1e3) / 1e9
            print(f"{label[:44]:44} {f'{w}x{h}':>10} {a:9.3f} {cols[0][0]} {cols[0][1]} "
                  f"{cols[1][0]} {cols[1][1]} {gpix:7.2f} {mine[..., :3].mean():6.1f}  "
                  f"{', '.join(deltas)}",
                  flush=True)  # fmt: skip
            for other in others:
                if other is not None:
                    other.release()
        if len(drawn) > 1:
            ratio = f"{totals[0] / totals[1]:9.2f}" if complete else f"{'-':>9}"
            print(f"{Path(name).name + ' (all passes)':44} {'':>10} {totals[0]:9.3f} "
                  f"{totals[1]:9.3f} {ratio}")  # fmt: skip
        runner.release()
    return 0


if __name__ == "__main__":
    sys.exit(main())
