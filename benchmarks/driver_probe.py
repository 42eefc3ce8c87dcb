"""Measure what an OpenGL driver does where the GL spec leaves it freedom (issue 14).

    python3 benchmarks/driver_probe.py OUT_DIR [--speed]

Raw GL (moderngl, EGL), no cgpy code on the GPU side, so the numbers describe the driver and
not cgpy.  Writes ``OUT_DIR/probe_<tag>.npz`` (the arrays) and ``probe_<tag>.json`` (the
renderer, the compile logs, the scalar findings, the timings); ``<tag>`` is ``nvidia`` or
``llvmpipe`` from GL_RENDERER.  Run it on each driver and compare offline:

* bilinear filter weights (sub-texel bits) on RGBA8 and R32F textures, read into RGBA32F;
* trilinear level selection: λ from per-quad texture-coordinate Jacobians (R32F and RGBA8
  mip chains whose level i holds i);
* ``glGenerateMipmap``'s averaging on RGBA8 (even and odd sizes);
* sin/cos/tan/asin/acos/atan/atan2/exp/exp2/log/log2/pow/sqrt/inversesqrt/degrees/radians,
  scalar ``length``, division, on inputs read with texelFetch (no constant folding);
* denormal inputs and results; float → unorm8 of NaN, ±inf, −0 and of values near k + ½;
* dFdx/dFdy (and the fine/coarse variants where GLSL 4.50 compiles) of a cubic;
* coverage of random clip-space triangles (clipping included) and of tiny ones;
* the compiler's log for shaders with known errors (with and without ``#line``);
* with ``--speed``: GL timer queries for clears and trivial passes at 2048² and 8192².
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Any

import moderngl
import numpy as np

VS_FULL = """#version 330
in vec2 p;
void main() { gl_Position = vec4(p, 0.0, 1.0); }
"""
TRI = np.array([-1, -1, 3, -1, -1, 3], dtype="f4")


class Probe:
    def __init__(self) -> None:
        self.ctx = moderngl.create_standalone_context(require=330, backend="egl")
        self.info = dict(self.ctx.info)
        self.arrays: dict[str, np.ndarray] = {}
        self.report: dict[str, Any] = {"info": {k: str(v) for k, v in self.info.items()}}
        self.tri = self.ctx.buffer(TRI.tobytes())

    # -------------------------------------------------------------- helpers

    def fullscreen(
        self, fs: str, size: tuple[int, int], dtype: str = "f4", comps: int = 4,
        textures: dict[str, Any] | None = None, uniforms: dict[str, Any] | None = None,
        vs: str = VS_FULL, raw: dict[str, bytes] | None = None,
    ) -> np.ndarray:
        """Draw one full-screen triangle with ``fs``; the target read back, (h, w, comps)."""
        prog = self.ctx.program(vertex_shader=vs, fragment_shader=fs)
        vao = self.ctx.vertex_array(prog, [(self.tri, "2f", "p")])
        tex = self.ctx.texture(size, comps, dtype=dtype)
        fbo = self.ctx.framebuffer([tex])
        fbo.use()
        self.ctx.viewport = (0, 0, *size)
        fbo.clear(0, 0, 0, 0)
        for unit, (name, t) in enumerate((textures or {}).items()):
            t.use(location=unit)
            if name in prog:
                prog[name].value = unit
        for name, v in (uniforms or {}).items():
            if name in prog:
                prog[name].value = v
        for name, data in (raw or {}).items():
            if name in prog:
                prog[name].write(data)
        vao.render(moderngl.TRIANGLES, vertices=3)
        np_dtype = {"f4": np.float32, "f1": np.uint8, "u4": np.uint32}[dtype]
        out = np.frombuffer(fbo.read(components=comps, dtype=dtype), dtype=np_dtype)
        out = out.reshape(size[1], size[0], comps).copy()
        for o in (vao, prog, fbo, tex):
            o.release()
        return out

    def data_texture(self, values: np.ndarray) -> Any:
        """An RGBA32F texture (h, w, 4) read with texelFetch."""
        h, w = values.shape[:2]
        t = self.ctx.texture((w, h), 4, np.ascontiguousarray(values, "f4").tobytes(), dtype="f4")
        t.filter = (moderngl.NEAREST, moderngl.NEAREST)
        return t

    # -------------------------------------------------------------- probes

    def bilinear(self) -> None:
        """Weights of a 2-texel texture (0, full) sampled at 4096 positions between the texel
        centres; RGBA8 and R32F, along s; the result in float32 (no output rounding)."""
        n = 4096
        w = 256  # wide texture so that s·w is exact for s = k/2^20
        x = (np.arange(n, dtype=np.float64) / n)  # fraction between texel centres 10 and 11
        s = ((10.5 + x) / w).astype(np.float32)
        coords = np.zeros((1, n, 4), np.float32)
        coords[0, :, 0] = s
        coords[0, :, 1] = 0.5
        fs = """#version 330
uniform sampler2D tex; uniform sampler2D crd; out vec4 o;
void main() { vec4 c = texelFetch(crd, ivec2(gl_FragCoord.xy), 0); o = texture(tex, c.xy); }
"""
        ct = self.data_texture(coords)
        for kind in ("rgba8", "r32f"):
            img = np.zeros((1, w, 4), np.float32)
            img[0, 11:, :] = 1.0
            img[0, :, 1] = 0.0
            img[0, 11:, 1] = 3 / 255  # a small step: the lerp's rounding on 8-bit data
            img[0, :, 2] = 250 / 255
            img[0, 11:, 2] = 7 / 255
            img[0, :, 3] = 1.0
            if kind == "rgba8":
                data = np.rint(img * 255).astype(np.uint8)
                tex = self.ctx.texture((w, 1), 4, data.tobytes())
            else:
                tex = self.ctx.texture((w, 1), 4, img.astype("f4").tobytes(), dtype="f4")
            tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
            tex.repeat_x = tex.repeat_y = False
            out = self.fullscreen(fs, (n, 1), textures={"tex": tex, "crd": ct})
            self.arrays[f"bilinear_{kind}"] = out[0]
            self.arrays["bilinear_s"] = s
            wts = np.unique(out[0, :, 0])
            self.report[f"bilinear_{kind}_distinct_weights"] = int(wts.size)
            tex.release()
        ct.release()

    def bilinear2d(self) -> None:
        """2D/3D filtering of random RGBA8 textures at random coordinates (read with texelFetch,
        so the coordinates are exactly the inputs), into RGBA32F and RGBA8 targets; a nearest
        cube map along a sweep that crosses faces and ties."""
        rng = np.random.default_rng(21)
        n = 128
        coords = np.zeros((n, n, 4), np.float32)
        coords[..., :3] = rng.uniform(-0.3, 1.3, (n, n, 3)).astype(np.float32)
        ct = self.data_texture(coords)
        img = rng.integers(0, 256, (16, 16, 4), dtype=np.uint8)
        self.arrays["bl2_img"] = img
        self.arrays["bl2_coords"] = coords
        fs = """#version 330
uniform sampler2D tex; uniform sampler2D crd; out vec4 o;
void main() { vec4 c = texelFetch(crd, ivec2(gl_FragCoord.xy), 0); o = texture(tex, c.xy); }
"""
        for wrap in ("repeat", "clamp"):
            tex = self.ctx.texture((16, 16), 4, img.tobytes(), alignment=1)
            tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
            tex.repeat_x = tex.repeat_y = wrap == "repeat"
            for dt in ("f4", "f1"):
                out = self.fullscreen(fs, (n, n), dtype=dt, textures={"tex": tex, "crd": ct})
                self.arrays[f"bl2_{wrap}_{dt}"] = out
            tex.release()
        vol = rng.integers(0, 256, (4, 8, 16, 4), dtype=np.uint8)
        self.arrays["vol_img"] = vol
        fs3 = """#version 330
uniform sampler3D tex; uniform sampler2D crd; out vec4 o;
void main() { vec4 c = texelFetch(crd, ivec2(gl_FragCoord.xy), 0); o = texture(tex, c.xyz); }
"""
        tex = self.ctx.texture3d((16, 8, 4), 4, vol.tobytes())
        tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
        for dt in ("f4", "f1"):
            self.arrays[f"vol_{dt}"] = self.fullscreen(
                fs3, (n, n), dtype=dt, textures={"tex": tex, "crd": ct}
            )
        tex.release()
        faces = rng.integers(0, 256, (6, 8, 8, 4), dtype=np.uint8)
        self.arrays["cube_img"] = faces
        dirs = np.zeros((n, n, 4), np.float32)
        dirs[..., :3] = rng.uniform(-1, 1, (n, n, 3)).astype(np.float32)
        # a share of exact ties |x| = |y|, |y| = |z|, |x| = |z|
        k = rng.random((n, n)) < 0.2
        dirs[..., 1] = np.where(k, np.abs(dirs[..., 2]) * np.sign(dirs[..., 1]), dirs[..., 1])
        self.arrays["cube_dirs"] = dirs
        dt_ = self.data_texture(dirs)
        fsc = """#version 330
uniform samplerCube tex; uniform sampler2D crd; out vec4 o;
void main() { vec4 c = texelFetch(crd, ivec2(gl_FragCoord.xy), 0); o = texture(tex, c.xyz); }
"""
        tex = self.ctx.texture_cube((8, 8), 4, faces.tobytes())
        tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.arrays["cube_f4"] = self.fullscreen(
            fsc, (n, n), dtype="f4", textures={"tex": tex, "crd": dt_}
        )
        tex.release()
        dt_.release()
        ct.release()

    def matrix_select(self) -> None:
        """``(-(c ? mat3x2 : transpose(mat2x3)))[0]`` and variants: NVIDIA returned 0 for the
        matrix part in a generated conformance case (``test_derivatives``); the right answer of
        every variant but ``no_neg`` is (−0.5, −1.5), ``no_neg`` (1.5, 2.5)."""
        head = (
            "#version 330 core\nuniform bool u1; uniform bool u2; uniform mat3x2 u3;\n"
            "uniform mat2x3 u4; uniform float u5; out vec4 o;\n"
        )
        variants = {
            "as_cgpy": "vec2 f = (-((u1 && u2) ? u3 : transpose(u4)))[0] + vec2(u5);",
            "temp": "mat3x2 m = (u1 && u2) ? u3 : transpose(u4); vec2 f = (-m)[0] + vec2(u5);",
            "no_neg": "vec2 f = ((u1 && u2) ? u3 : transpose(u4))[0] + vec2(u5);",
            "if": "mat3x2 m; if (u1 && u2) m = u3; else m = transpose(u4);"
            " vec2 f = (-m)[0] + vec2(u5);",
            "neg_inside": "vec2 f = ((u1 && u2) ? -u3 : -transpose(u4))[0] + vec2(u5);",
            "plain": "vec2 f = (-u3)[0] + vec2(u5);",
            "true_literal": "vec2 f = (-(true ? u3 : transpose(u4)))[0] + vec2(u5);",
            "column_then_negate": "vec2 f = -(((u1 && u2) ? u3 : transpose(u4))[0]) + vec2(u5);",
        }
        u3 = np.array([[1, 2], [3, 4], [5, 6]], "f4")  # three columns of vec2
        u4 = np.array([[7, 8, 9], [10, 11, 12]], "f4")  # two columns of vec3
        res: dict[str, Any] = {}
        for name, body in variants.items():
            fs = head + "void main() { " + body + " o = vec4(f, 0.0, 1.0); }\n"
            try:
                out = self.fullscreen(
                    fs, (2, 2), uniforms={"u1": True, "u2": True, "u5": 0.5},
                    raw={"u3": u3.tobytes(), "u4": u4.tobytes()},
                )
                res[name] = out[0, 0, :2].tolist()
            except moderngl.Error as e:
                res[name] = f"compile error: {e}"
        self.report["matrix_select"] = res

    def matrix_inout(self) -> None:
        """A matrix written through an ``inout`` helper whose result is used as a value, after
        an element store (``test_assignment_expressions...``: NVIDIA read m[2][2] as 0); the
        right answer of every variant is (8, 0, 9, 7)."""
        head = (
            "#version 330 core\nout vec4 o;\n"
            "vec2 set_m10_m12(inout mat3 m, vec2 v) { m[1][0] = v.x; m[1][2] = v.y; return v; }\n"
            "void set_void(inout mat3 m, vec2 v) { m[1][0] = v.x; m[1][2] = v.y; }\n"
        )
        pre = "mat3 m = mat3(vec3(0.0), vec3(0.0), vec3(0.0)); m[2][2] = 7.0; float w = 0.0; "
        variants = {
            "as_cgpy": pre + "w = set_m10_m12(m, vec2(8.0, 9.0)).y;",
            "statement": pre + "set_m10_m12(m, vec2(8.0, 9.0)); w = 9.0;",
            "void_helper": pre + "set_void(m, vec2(8.0, 9.0)); w = 9.0;",
            "temp_result": pre + "vec2 t = set_m10_m12(m, vec2(8.0, 9.0)); w = t.y;",
            "inline": pre + "m[1][0] = 8.0; m[1][2] = 9.0; w = 9.0;",
            "column_store": pre + "vec3 c = m[1]; c.x = 8.0; c.z = 9.0; m[1] = c; w = 9.0;",
        }
        res: dict[str, Any] = {}
        for name, body in variants.items():
            fs = head + "void main() { " + body + " o = vec4(m[1].x, m[1].y, m[1].z, m[2][2]);"
            fs += " if (w != 9.0) o = vec4(-1.0); }\n"
            try:
                res[name] = self.fullscreen(fs, (2, 2))[0, 0].tolist()
            except moderngl.Error as e:
                res[name] = f"compile error: {e}"
        self.report["matrix_inout"] = res

    def cube_seamless(self) -> None:
        """A linear RGBA8 cube map of random 8×8 faces sampled at random directions (many near
        edges and corners), with GL_TEXTURE_CUBE_MAP_SEAMLESS off (GL's default) and on."""
        rng = np.random.default_rng(5)
        size = 8
        faces = rng.integers(0, 256, (6, size, size, 4), dtype=np.uint8)
        n = 128
        d = rng.normal(size=(n * n, 3))
        major = rng.integers(0, 3, n * n)
        # push half of them close to an edge or a corner of their face
        for k in range(n * n // 2):
            a = major[k]
            d[k, a] = np.sign(d[k, a]) * (abs(d[k, a]) + 1e-3)
            for b in range(3):
                if b != a and rng.random() < 0.6:
                    d[k, b] = np.sign(d[k, b]) * abs(d[k, a]) * rng.uniform(0.9, 1.0)
        coords = np.zeros((n, n, 4), np.float32)
        coords[..., :3] = d.reshape(n, n, 3)
        fs = """#version 330
uniform samplerCube tex; uniform sampler2D crd; out vec4 o;
void main() { vec4 c = texelFetch(crd, ivec2(gl_FragCoord.xy), 0); o = texture(tex, c.xyz); }
"""
        ct = self.data_texture(coords)
        tex = self.ctx.texture_cube((size, size), 4, faces.tobytes())
        tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self.arrays["cube_faces"] = faces
        self.arrays["cube_seamless_dirs"] = coords
        for mode, flag in (("off", False), ("on", True)):
            # GL_TEXTURE_CUBE_MAP_SEAMLESS (moderngl turns it on at context creation)
            (self.ctx.enable_direct if flag else self.ctx.disable_direct)(0x884F)
            self.arrays[f"cube_linear_{mode}"] = self.fullscreen(
                fs, (n, n), textures={"tex": tex, "crd": ct}
            )
        tex.release()
        ct.release()

    def lod(self) -> None:
        """λ from per-quad Jacobians: uv = J · (fragcoord − quad origin) + offset; a mip chain
        whose level i holds i (R32F) or 20·i (RGBA8), trilinear, read into RGBA32F."""
        rng = np.random.default_rng(14)
        qw, qh = 128, 64  # quads
        n = qw * qh
        size = 1024  # levels 0..10
        logs = rng.uniform(-3.0, 12.0, n)
        ang = rng.uniform(0, 2 * np.pi, n)
        aniso = np.where(rng.random(n) < 0.5, 1.0, 2.0 ** rng.uniform(0, 3, n))
        shear = np.where(rng.random(n) < 0.3, rng.uniform(-1, 1, n), 0.0)
        scale = 2.0 ** logs / size
        ca, sa = np.cos(ang), np.sin(ang)
        jac = np.zeros((n, 4))
        jac[:, 0] = scale * ca * aniso
        jac[:, 1] = scale * (-sa + shear)
        jac[:, 2] = scale * sa * aniso
        jac[:, 3] = scale * ca
        # exact powers of two and axis-aligned cases
        k = n // 8
        jac[:k] = 0
        p2 = 2.0 ** rng.integers(-2, 12, k) / size
        jac[:k, 0] = p2
        jac[:k, 3] = p2 * np.where(rng.random(k) < 0.5, 1, 0.5)
        jac = jac.astype(np.float32)
        params = np.zeros((qh, qw, 4), np.float32)
        params[...] = jac.reshape(qh, qw, 4)
        fs = """#version 330
uniform sampler2D tex; uniform sampler2D jac; out vec4 o;
void main() {
    ivec2 q = ivec2(gl_FragCoord.xy) / 2;
    vec4 j = texelFetch(jac, q, 0);
    vec2 d = gl_FragCoord.xy - vec2(q * 2);
    vec2 uv = vec2(j.x * d.x + j.y * d.y, j.z * d.x + j.w * d.y) + vec2(0.37, 0.61);
    o = texture(tex, uv);
}
"""
        jt = self.data_texture(params)
        levels = 11
        for kind in ("r32f", "rgba8"):
            tex = self.ctx.texture((size, size), 4, dtype="f4" if kind == "r32f" else "f1")
            tex.build_mipmaps()  # allocates the chain; every level is overwritten below
            for lv in range(levels):
                s = size >> lv
                if kind == "r32f":
                    data = np.full((s, s, 4), lv, np.float32).tobytes()
                else:
                    data = np.full((s, s, 4), 20 * lv, np.uint8).tobytes()
                tex.write(data, level=lv)
            tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
            out = self.fullscreen(fs, (2 * qw, 2 * qh), textures={"tex": tex, "jac": jt})
            self.arrays[f"lod_{kind}"] = out
            tex.release()
        self.arrays["lod_jac"] = jac
        jt.release()

    def mipmaps(self) -> None:
        """glGenerateMipmap of random RGBA8 images (even and odd sizes): every level read."""
        rng = np.random.default_rng(7)
        for w, h in ((64, 64), (63, 37)):
            img = rng.integers(0, 256, (h, w, 4), dtype=np.uint8)
            tex = self.ctx.texture((w, h), 4, img.tobytes(), alignment=1)
            tex.build_mipmaps()
            self.arrays[f"mip_{w}x{h}_0"] = img
            lv, cw, ch = 1, w, h
            while cw > 1 or ch > 1:
                cw, ch = max(1, cw // 2), max(1, ch // 2)
                data = tex.read(level=lv, alignment=1)
                self.arrays[f"mip_{w}x{h}_{lv}"] = np.frombuffer(data, np.uint8).reshape(
                    ch, cw, 4
                )
                lv += 1
            tex.release()

    def functions(self) -> None:
        """Transcendentals and friends on 65 536 inputs each (texelFetch: no folding)."""
        rng = np.random.default_rng(3)
        n = 256 * 256

        def mix(*parts: np.ndarray) -> np.ndarray:
            a = np.concatenate(parts).astype(np.float32)
            return np.resize(a, n)

        wide = mix(
            np.linspace(-100, 100, 20000),
            rng.uniform(-1000, 1000, 10000),
            rng.uniform(-10, 10, 10000),
            (np.pi / 2 * rng.integers(-60, 60, 5000)),
            10.0 ** rng.uniform(-8, 4, 10000) * rng.choice([-1, 1], 10000),
            rng.uniform(-1e5, 1e5, 10536),
        )
        unit = mix(
            np.linspace(-1, 1, 30000), 1 - 10.0 ** rng.uniform(-8, 0, 15000),
            -1 + 10.0 ** rng.uniform(-8, 0, 15000), rng.uniform(-1, 1, 5536),
        )
        pos = mix(
            10.0 ** rng.uniform(-38, 38, 30000), rng.uniform(0, 10, 20000),
            10.0 ** rng.uniform(-45, -38, 5000), rng.uniform(0.5, 2, 10536),
        )
        y = mix(rng.uniform(-30, 30, 40000), rng.integers(-8, 9, 25536).astype(float))
        scal = mix(
            10.0 ** rng.uniform(-45, 38, 50000) * rng.choice([-1, 1], 50000),
            rng.uniform(-4, 4, 15536),
        )
        inputs = np.stack([wide, unit, pos, y], axis=-1).reshape(256, 256, 4)
        inputs2 = np.stack([scal, rng.uniform(-50, 50, n), rng.uniform(-50, 50, n),
                            rng.uniform(-1e4, 1e4, n)], axis=-1).astype(np.float32)
        inputs2 = inputs2.reshape(256, 256, 4)
        self.arrays["fn_in"] = inputs.astype(np.float32)
        self.arrays["fn_in2"] = inputs2
        groups = {
            "a": ("sin(v.x)", "cos(v.x)", "tan(v.x)", "degrees(v.x)"),
            "b": ("asin(v.y)", "acos(v.y)", "atan(v.x)", "radians(v.x)"),
            "c": ("exp(v.w)", "exp2(v.w)", "log(v.z)", "log2(v.z)"),
            "d": ("sqrt(v.z)", "inversesqrt(v.z)", "pow(v.z, v.w)", "1.0 / v.x"),
            "e": ("length(u.x)", "atan(u.y, u.z)", "u.y / u.z", "normalize(u.x)"),
            "f": ("sin(u.w)", "cos(u.w)", "fract(v.x)", "mod(u.y, u.z)"),
        }
        t1 = self.data_texture(inputs)
        t2 = self.data_texture(inputs2)
        for key, exprs in groups.items():
            fs = (
                "#version 330\nuniform sampler2D a; uniform sampler2D b; out vec4 o;\n"
                "void main() { ivec2 i = ivec2(gl_FragCoord.xy);\n"
                "vec4 v = texelFetch(a, i, 0); vec4 u = texelFetch(b, i, 0);\n"
                f"o = vec4({', '.join(exprs)}); }}\n"
            )
            out = self.fullscreen(fs, (256, 256), textures={"a": t1, "b": t2})
            for c in range(len(exprs)):
                self.arrays[f"fn_{key}{c}"] = out[..., c]
            self.report[f"fn_{key}"] = list(exprs)
        t1.release()
        t2.release()

    def denormals(self) -> None:
        """Denormal inputs copied, multiplied by 1, added to 0; results below FLT_MIN."""
        rng = np.random.default_rng(5)
        n = 64 * 64
        a = np.concatenate([
            (rng.integers(1, 2**23, n // 2).astype(np.uint32)).view(np.float32),
            (2.0 ** rng.uniform(-126, -100, n // 2)).astype(np.float32),
        ]).reshape(64, 64)
        inp = np.zeros((64, 64, 4), np.float32)
        inp[..., 0] = a
        inp[..., 1] = rng.uniform(-150, -120, (64, 64)).astype(np.float32)
        t = self.data_texture(inp)
        fs = """#version 330
uniform sampler2D a; uniform float one; uniform float zero; uniform float tiny;
out vec4 o;
void main() { vec4 v = texelFetch(a, ivec2(gl_FragCoord.xy), 0);
    o = vec4(v.x * one, v.x + zero, v.x * tiny, exp2(v.y)); }
"""
        out = self.fullscreen(
            fs, (64, 64), textures={"a": t}, uniforms={"one": 1.0, "zero": 0.0, "tiny": 2.0**-20}
        )
        self.arrays["den_in"] = inp
        self.arrays["den_out"] = out
        fs2 = """#version 330
uniform sampler2D a; out vec4 o;
void main() { vec4 v = texelFetch(a, ivec2(gl_FragCoord.xy), 0); o = v; }
"""
        self.arrays["den_copy"] = self.fullscreen(fs2, (64, 64), textures={"a": t})
        t.release()

    def unorm8(self) -> None:
        """What the RGBA8 target stores for NaN, ±inf, −0, negatives, and (k + d)/255."""
        fs = """#version 330
uniform float zero; uniform float big; out vec4 o;
void main() { float n = zero / zero; float i = 1.0 / zero;
    int x = int(gl_FragCoord.x);
    if (x == 0) o = vec4(n, i, -i, -zero);
    else if (x == 1) o = vec4(-n, sqrt(-1.0 - zero), big * big, -0.5);
    else if (x == 2) o = vec4(n, n, n, n);
    else o = vec4(0.5, 1.5, 0.0, 1.0); }
"""
        out = self.fullscreen(fs, (4, 1), dtype="f1", uniforms={"zero": 0.0, "big": 1e30})
        self.arrays["unorm_special"] = out
        self.report["unorm_special"] = out.tolist()
        ks = np.arange(255, dtype=np.float64)
        ds = np.array([0.49, 0.499, 0.5, 0.501, 0.51])
        vals = ((ks[:, None] + ds[None, :]) / 255.0).astype(np.float32)  # (255, 5)
        inp = np.zeros((5, 255, 4), np.float32)
        inp[..., 0] = vals.T
        inp[..., 1] = vals.T
        inp[..., 2] = vals.T
        inp[..., 3] = 1
        t = self.data_texture(inp)
        fs2 = """#version 330
uniform sampler2D a; out vec4 o;
void main() { o = texelFetch(a, ivec2(gl_FragCoord.xy), 0); }
"""
        self.arrays["unorm_in"] = inp
        self.arrays["unorm_out"] = self.fullscreen(fs2, (255, 5), dtype="f1", textures={"a": t})
        t.release()

    def derivatives(self) -> None:
        """dFdx/dFdy of f = x³y/64 + 3y²x (and fwidth) on 16×16; fine/coarse with GLSL 4.50."""
        body = "vec2 p = gl_FragCoord.xy; float f = p.x*p.x*p.x*p.y/64.0 + 3.0*p.y*p.y*p.x;\n"
        fs = ("#version 330\nout vec4 o;\nvoid main() {" + body +
              "o = vec4(dFdx(f), dFdy(f), fwidth(f), f); }\n")
        self.arrays["deriv"] = self.fullscreen(fs, (16, 16))
        fs450 = ("#version 450\nout vec4 o;\nvoid main() {" + body +
                 "o = vec4(dFdxFine(f), dFdyFine(f), dFdxCoarse(f), dFdyCoarse(f)); }\n")
        try:
            self.arrays["deriv450"] = self.fullscreen(fs450, (16, 16))
            self.report["deriv450"] = "compiled"
        except moderngl.Error as e:
            self.report["deriv450"] = str(e)

    def coverage(self) -> None:
        """Random clip-space triangles (some with w ≤ 0: clipped) drawn one at a time into
        64×64; plus tiny triangles; masks returned packed."""
        rng = np.random.default_rng(11)
        vs = """#version 330
in vec4 p; void main() { gl_Position = p; }
"""
        fs = """#version 330
out vec4 o; void main() { o = vec4(1.0); }
"""
        prog = self.ctx.program(vertex_shader=vs, fragment_shader=fs)
        tex = self.ctx.texture((64, 64), 4)
        fbo = self.ctx.framebuffer([tex])
        tris = []
        for i in range(600):
            if i < 300:
                xy = rng.uniform(-1.5, 1.5, (3, 2))
                w = rng.uniform(0.5, 2.0, (3, 1)) if i < 200 else rng.uniform(-0.5, 2.0, (3, 1))
                z = rng.uniform(-1.2, 1.2, (3, 1)) * w
                v = np.concatenate([xy * np.abs(w), z, w], axis=1)
            elif i < 450:
                c = rng.uniform(-1, 1, 2)
                v = np.zeros((3, 4))
                v[:, :2] = c + rng.uniform(-0.04, 0.04, (3, 2))
                v[:, 3] = 1
            else:  # vertices on pixel centres and edges (tie rules)
                v = np.zeros((3, 4))
                v[:, :2] = (rng.integers(0, 64, (3, 2)) + rng.choice([0.0, 0.5], (3, 2))) / 32 - 1
                v[:, 3] = 1
            tris.append(v.astype(np.float32))
        masks = []
        buf = self.ctx.buffer(reserve=48)
        vao = self.ctx.vertex_array(prog, [(buf, "4f", "p")])
        fbo.use()
        self.ctx.viewport = (0, 0, 64, 64)
        for v in tris:
            buf.write(v.tobytes())
            fbo.clear(0, 0, 0, 0)
            vao.render(moderngl.TRIANGLES, vertices=3)
            img = np.frombuffer(fbo.read(components=1), np.uint8).reshape(64, 64)
            masks.append(img > 0)
        self.arrays["cov_tris"] = np.stack(tris)
        self.arrays["cov_masks"] = np.packbits(np.stack(masks), axis=-1)
        for o in (vao, buf, fbo, tex, prog):
            o.release()

    def compile_logs(self) -> None:
        """The compiler's messages for shaders with errors on known lines."""
        cases = {
            "undeclared_line4": "#version 330\nout vec4 o;\nvoid main() {\n  o = vec4(qq);\n}\n",
            "type_line3": "#version 330\nout vec4 o;\nvoid main() { vec3 a = vec2(1.0);\n"
            "  o = vec4(a, 1.0);\n}\n",
            "syntax_line4": "#version 330\nout vec4 o;\nvoid main() {\n  o = vec4(1.0)\n}\n",
            "line_directive_42": "#version 330\nout vec4 o;\n#line 41\nvoid main() {\n"
            "  o = vec4(qq);\n}\n",
            "line_directive_src7": "#version 330\nout vec4 o;\n#line 10 7\nvoid main() {\n"
            "  o = vec4(qq); float z = ww;\n}\n",
        }
        logs: dict[str, str] = {}
        for name, fs in cases.items():
            try:
                self.ctx.program(vertex_shader=VS_FULL, fragment_shader=fs)
                logs[name] = "(compiled)"
            except moderngl.Error as e:
                logs[name] = str(e)
        try:
            self.ctx.program(
                vertex_shader="#version 330\nin vec2 p;\nvoid main() {\n gl_Position = p;\n}\n",
                fragment_shader="#version 330\nout vec4 o; void main() { o = vec4(1.0); }\n",
            )
            logs["vertex_type_line4"] = "(compiled)"
        except moderngl.Error as e:
            logs["vertex_type_line4"] = str(e)
        try:
            self.ctx.program(
                vertex_shader="#version 330\nout vec3 c; in vec2 p;\nvoid main() { c = vec3(1);"
                " gl_Position = vec4(p, 0, 1); }\n",
                fragment_shader="#version 330\nin vec4 c; out vec4 o;\nvoid main() { o = c; }\n",
            )
            logs["link_mismatch"] = "(linked)"
        except moderngl.Error as e:
            logs["link_mismatch"] = str(e)
        self.report["compile_logs"] = logs

    def speed(self) -> None:
        """GL timer queries: clears and trivial passes at 2048² and 8192² (median of 30)."""
        res: dict[str, float] = {}
        prog = self.ctx.program(
            vertex_shader=VS_FULL,
            fragment_shader="#version 330\nout vec4 o;\n"
            "void main() { o = vec4(0.2, 0.4, 0.6, 1); }\n",
        )
        vao = self.ctx.vertex_array(prog, [(self.tri, "2f", "p")])
        for n in (2048, 8192):
            color = self.ctx.renderbuffer((n, n), 4)
            depth = self.ctx.depth_renderbuffer((n, n))
            fb_cd = self.ctx.framebuffer([color], depth)
            fb_c = self.ctx.framebuffer([color])
            self.ctx.viewport = (0, 0, n, n)

            def timed(fn: Any) -> float:
                q = self.ctx.query(time=True)
                times = []
                for _ in range(35):
                    with q:
                        fn()
                    times.append(q.elapsed / 1e6)
                return float(np.median(times[5:]))

            def draw(fb: Any, depth_test: bool) -> None:
                fb.use()
                if depth_test:
                    self.ctx.enable(moderngl.DEPTH_TEST)
                else:
                    self.ctx.disable(moderngl.DEPTH_TEST)
                vao.render(moderngl.TRIANGLES, vertices=3)

            res[f"{n}_clear_color"] = timed(lambda fb=fb_c: fb.clear(0, 0, 0.3, 1))
            res[f"{n}_clear_color_depth"] = timed(lambda fb=fb_cd: fb.clear(0, 0, 0.3, 1, 1.0))

            def clear_depth(fb: Any = fb_cd) -> None:
                fb.use()
                fb.clear(depth=1.0, color=None)

            try:
                res[f"{n}_clear_depth"] = timed(clear_depth)
            except Exception as e:  # moderngl versions differ in clear's signature
                self.report[f"{n}_clear_depth_error"] = str(e)
            res[f"{n}_pass_trivial"] = timed(lambda fb=fb_c: draw(fb, False))
            res[f"{n}_pass_trivial_depth"] = timed(lambda fb=fb_cd: draw(fb, True))
            res[f"{n}_clear_cd_plus_pass"] = timed(
                lambda fb=fb_cd: (fb.clear(0, 0, 0.3, 1, 1.0), draw(fb, True))
            )
            t0 = time.perf_counter()
            for _ in range(20):
                fb_cd.clear(0, 0, 0.3, 1, 1.0)
                draw(fb_cd, True)
            self.ctx.finish()
            res[f"{n}_wall_clear_pass_ms"] = (time.perf_counter() - t0) / 20 * 1e3
            for o in (fb_cd, fb_c, color, depth):
                o.release()
        self.report["speed_ms"] = res
        vao.release()
        prog.release()


def main(argv: list[str]) -> int:
    out = Path(argv[1] if len(argv) > 1 and not argv[1].startswith("-") else ".")
    out.mkdir(parents=True, exist_ok=True)
    p = Probe()
    renderer = p.info.get("GL_RENDERER", "")
    upper = renderer.upper()
    tag = "nvidia" if "NVIDIA" in upper else "llvmpipe" if "LLVMPIPE" in upper else "gl"
    steps = ["compile_logs", "bilinear", "bilinear2d", "lod", "mipmaps", "functions",
             "denormals", "unorm8", "derivatives", "coverage", "matrix_select",
             "matrix_inout", "cube_seamless"]
    only = [a.split("=", 1)[1] for a in argv if a.startswith("--only=")]
    if only:
        steps = only[0].split(",")
    if "--speed" in argv:
        steps.append("speed")
    for step in steps:
        t0 = time.perf_counter()
        try:
            getattr(p, step)()
            p.report[f"time_{step}"] = time.perf_counter() - t0
        except Exception as e:  # record and go on: one broken probe must not lose the rest
            import traceback

            p.report[f"error_{step}"] = traceback.format_exc()
            print(f"{step}: {e}", file=sys.stderr)
    np.savez_compressed(out / f"probe_{tag}.npz", **p.arrays)
    (out / f"probe_{tag}.json").write_text(json.dumps(p.report, indent=1, default=str))
    print(f"{tag}: {renderer}; wrote {out}/probe_{tag}.npz/.json")
    if "speed_ms" in p.report:
        for k, v in p.report["speed_ms"].items():
            print(f"  {k}: {v:.3f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
