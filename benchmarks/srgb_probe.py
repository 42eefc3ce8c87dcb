"""Measure how an OpenGL driver converts sRGB8 and compare it with the NumPy backend's model
(``cgpy.backends.numpy.srgb``).

    PYTHONPATH=. python3 benchmarks/srgb_probe.py [--encodes N]

Raw GL (moderngl), no cgpy code on the GPU side:

* decode: a 256x1 ``GL_SRGB8_ALPHA8`` texture holding 0..255, sampled nearest into RGBA32F;
* encode: float32 values (N evenly spaced in [0, 1], N random in [0, 1], N random in [0, 0.05],
  and NaN, ±inf, −0, −1, 2) drawn from an RGBA32F texture with ``texelFetch`` into an sRGB8
  framebuffer with ``GL_FRAMEBUFFER_SRGB`` on;
* bilinear filtering of an sRGB8 texture against the decoded texels filtered in float.

Prints how many values the ``llvmpipe`` and ``exact`` rules get wrong; exits 1 if the model of
the driver measured (``llvmpipe`` on llvmpipe) misses any.
"""

from __future__ import annotations

import argparse
import sys

import moderngl
import numpy as np

from cgpy.backends.numpy import srgb
from cgpy.runtime.gpu.gl import create_context

_SRGB8_ALPHA8 = 0x8C43
_FRAMEBUFFER_SRGB = 0x8DB9
_VS = "#version 330\nin vec2 p; void main() { gl_Position = vec4(p, 0.0, 1.0); }\n"
_TRI = np.array([-1, -1, 3, -1, -1, 3], np.float32)


class Probe:
    def __init__(self) -> None:
        self.ctx = create_context()
        self.tri = self.ctx.buffer(_TRI.tobytes())

    def draw(self, fs: str, target: moderngl.Texture, textures: list[moderngl.Texture],
             srgb_on: bool = False) -> None:  # fmt: skip
        prog = self.ctx.program(vertex_shader=_VS, fragment_shader=fs)
        for unit, name in enumerate(("t", "c")[: len(textures)]):
            prog[name] = unit
        vao = self.ctx.vertex_array(prog, [(self.tri, "2f", "p")])
        fbo = self.ctx.framebuffer(color_attachments=[target])
        fbo.use()
        self.ctx.viewport = (0, 0, *target.size)
        for unit, tex in enumerate(textures):
            tex.use(unit)
        if srgb_on:
            self.ctx.enable_direct(_FRAMEBUFFER_SRGB)
        vao.render(moderngl.TRIANGLES)
        self.ctx.disable_direct(_FRAMEBUFFER_SRGB)

    def encode(self, values: np.ndarray) -> np.ndarray:
        n, w = len(values), 1024
        h = (n + w - 1) // w
        data = np.zeros((h * w, 4), np.float32)
        data[:n, :3] = values[:, None]
        data[:n, 3] = 1.0
        src = self.ctx.texture((w, h), 4, data.tobytes(), dtype="f4")
        src.filter = (moderngl.NEAREST, moderngl.NEAREST)
        dst = self.ctx.texture((w, h), 4, internal_format=_SRGB8_ALPHA8)
        self.draw("#version 330\nuniform sampler2D t; out vec4 o;\n"
                  "void main() { o = texelFetch(t, ivec2(gl_FragCoord.xy), 0); }\n",
                  dst, [src], srgb_on=True)  # fmt: skip
        return np.frombuffer(dst.read(alignment=1), np.uint8).reshape(-1, 4)[:n, 0].copy()

    def sample(self, texels: np.ndarray, coords: np.ndarray, linear: bool) -> np.ndarray:
        """An sRGB8 texture (1 row) sampled at ``coords`` (s only, t = 0.5) into RGBA32F."""
        w, n = texels.shape[1], len(coords)
        src = self.ctx.texture((w, 1), 4, texels.tobytes(), internal_format=_SRGB8_ALPHA8)
        f = moderngl.LINEAR if linear else moderngl.NEAREST
        src.filter = (f, f)
        src.repeat_x = src.repeat_y = False
        at = np.zeros((n, 4), np.float32)
        at[:, 0], at[:, 1] = coords, 0.5
        ctex = self.ctx.texture((n, 1), 4, at.tobytes(), dtype="f4")
        ctex.filter = (moderngl.NEAREST, moderngl.NEAREST)
        dst = self.ctx.texture((n, 1), 4, dtype="f4")
        self.draw("#version 330\nuniform sampler2D t; uniform sampler2D c; out vec4 o;\n"
                  "void main() { o = texture(t, texelFetch(c, ivec2(gl_FragCoord.xy), 0).xy); }\n",
                  dst, [src, ctex])  # fmt: skip
        return np.frombuffer(dst.read(alignment=1), np.float32).reshape(-1, 4).copy()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--encodes", type=int, default=1 << 20, help="values of each kind")
    args = ap.parse_args(argv)
    from cgpy.backends.numpy.texture import Texture

    probe = Probe()
    renderer = probe.ctx.info["GL_RENDERER"]
    print(renderer, probe.ctx.info["GL_VERSION"])
    rng = np.random.default_rng(0)
    n = args.encodes
    values = np.concatenate([
        np.linspace(0, 1, n, dtype=np.float32), rng.random(n, dtype=np.float32),
        rng.random(n, dtype=np.float32) * np.float32(0.05),
        np.array([np.nan, np.inf, -np.inf, -0.0, -1.0, 2.0], np.float32),
    ])  # fmt: skip
    got = probe.encode(values)
    ramp = np.zeros((1, 256, 4), np.uint8)
    ramp[0, :, 0] = np.arange(256)
    ramp[0, :, 3] = 255
    decoded = probe.sample(ramp, (np.arange(256, dtype=np.float32) + 0.5) / 256, False)[:, 0]
    misses = {}
    for rule in ("llvmpipe", "exact"):
        enc = int((srgb.encode8(values, rule) != got).sum())
        model = srgb.decode8(np.arange(256), rule)
        dec = int((model != decoded).sum())
        misses[rule] = enc + dec
        print(f"{rule:9s}: encode {enc} of {len(values)} values differ, "
              f"decode {dec} of 256 (max {np.abs(model - decoded).max():.3g} off)")
    texels = rng.integers(0, 256, (1, 64, 4)).astype(np.uint8)
    texels[..., 3] = 255
    coords = rng.random(4096).astype(np.float32) * np.float32(0.9) + np.float32(0.05)
    gpu = probe.sample(texels, coords, True)
    linear = srgb.decode8(texels, "llvmpipe")
    linear[..., 3] = 1.0
    tex = Texture.from_image(linear, filter="linear", wrap="clamp", top_first=False,
                             format="float")  # fmt: skip
    cpu = tex.sample(np.stack([coords, np.full_like(coords, 0.5)], 1))
    print(f"bilinear of decoded texels in float: max {np.abs(cpu - gpu)[:, :3].max():.3g} off")
    if "llvmpipe" in renderer and misses["llvmpipe"]:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
