"""The NumPy backend's llvmpipe model of two conversions the GL spec leaves to the driver (issue
12: crt-royale and xbrz-freescale against the judge): sRGB8 encode/decode
(``cgpy.backends.numpy.srgb``), an 8-bit texel level read as a float, and bilinear filtering in
llvmpipe's float path (RGBA8 with CLAMP_TO_BORDER or MIRRORED_REPEAT, float textures;
``cgpy.backends.numpy.texture``).

The expected values were read back from llvmpipe (LLVM 15.0.6, Mesa 22.3.6, an Intel Xeon) with
raw GL (``benchmarks/srgb_probe.py``), and ``rsqrtps`` from the CPU with a two-line C program;
the tests with a GL context compare with the driver itself.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from cgpy.backends.numpy import srgb
from cgpy.backends.numpy.texture import Texture

ROOT = Path(__file__).resolve().parents[1]
SHADERS = Path(__file__).parent / "oracle" / "retroarch"

#: llvmpipe's decode of these 8-bit levels, as float32 bit patterns (the spec's curve gives
#: 7 → 0.0021246, 100 → 0.1274377, ...)
DECODED = {7: 990824363, 16: 1001222186, 50: 1023563635, 100: 1040408362, 200: 1058249370,
           254: 1065202725}  # fmt: skip

#: what llvmpipe writes into an sRGB8 framebuffer for these colours (the spec's curve: 188, 98,
#: 210, 243 for the first four); the last three are where rsqrtps's steps decide the level
ENCODED = {0.5: 187, 0.12337881: 99, 0.6416651: 209, 0.89211226: 242, 0.20334607: 125,
           0.49466938: 187, 0.98604774: 253}  # fmt: skip

#: x86 rsqrtps on the Intel Xeon measured
RSQRT = {1.0: 0.99975586, 1.0009766: 0.9992676, 2.943439: 0.5827637, 2.0001853: 0.7069092,
         3.9999998: 0.5001221}  # fmt: skip


def test_llvmpipe_decodes_srgb_with_its_polynomial() -> None:
    levels = np.array(sorted(DECODED), np.uint8)
    got = srgb.decode8(levels, "llvmpipe").view(np.uint32)
    assert got.tolist() == [DECODED[k] for k in sorted(DECODED)]
    # the spec's curve is another function: the exact rule keeps it
    assert np.all(srgb.decode8(levels, "exact") != srgb.decode8(levels, "llvmpipe"))


def test_llvmpipe_encodes_srgb_as_measured() -> None:
    values = np.array(list(ENCODED), np.float32)
    assert srgb.encode8(values, "llvmpipe").tolist() == list(ENCODED.values())
    assert srgb.encode8(values[:4], "exact").tolist() == [188, 98, 210, 243]


def test_rsqrt_is_the_cpus_table() -> None:
    got = srgb.rsqrt_approx(np.array(list(RSQRT), np.float32))
    assert got.tolist() == [float(np.float32(v)) for v in RSQRT.values()]
    # a power of four away: the same mantissa, the exponent halved
    assert srgb.rsqrt_approx(np.array([16.0], np.float32))[0] == np.float32(0.99975586) / 4


def test_encode_of_nan_and_out_of_range_values() -> None:
    special = np.array([np.nan, -1.0, -0.0, 2.0, np.inf, -np.inf], np.float32)
    assert srgb.encode8(special, "llvmpipe").tolist() == [0, 0, 0, 255, 255, 0]


def test_every_level_survives_decode_then_encode() -> None:
    # what lp_bld_format_srgb.c promises (and D3D10 requires): each sRGB level comes back
    levels = np.arange(256, dtype=np.uint8)
    for rule in ("llvmpipe", "exact"):
        assert np.array_equal(srgb.encode8(srgb.decode8(levels, rule), rule), levels)


def test_llvmpipe_reads_an_8bit_level_as_k_times_the_reciprocal() -> None:
    ramp = np.zeros((1, 256, 4), np.uint8)
    ramp[0, :, 0] = np.arange(256)
    ramp[0, :, 3] = 255
    centres = np.stack([(np.arange(256) + 0.5) / 256, np.full(256, 0.5)], 1).astype(np.float32)
    k = np.arange(256, dtype=np.float32)
    for filt in ("nearest", "linear"):
        tex = Texture.from_image(ramp, filter=filt, wrap="clamp", top_first=False)
        got = tex.sample(centres)[:, 0]
        assert np.array_equal(got, k * np.float32(1 / 255)), filt
    # 3 · (1/255) is an ulp below 3 / 255: the level xBRZ's tie at 30/255 turns on
    assert np.float32(3) * np.float32(1 / 255) != np.float32(3) / np.float32(255)
    exact = Texture.from_image(ramp, filter="nearest", wrap="clamp", top_first=False,
                               model="exact")  # fmt: skip
    assert np.array_equal(exact.sample(centres)[:, 0], k / np.float32(255))


def _needs_llvmpipe_on_intel(ctx) -> None:  # noqa: ANN001 - a moderngl context
    """Skip unless the driver is llvmpipe on an Intel CPU: the encode model takes Intel's
    ``rsqrtps`` (other makers' tables move a few encodes)."""
    renderer = ctx.info["GL_RENDERER"]
    if "llvmpipe" not in renderer:
        pytest.skip(f"the model is llvmpipe's; this GL is {renderer}")
    try:
        info = Path("/proc/cpuinfo").read_text()
    except OSError:
        info = ""
    if "GenuineIntel" not in info:
        pytest.skip("the sRGB encode model takes an Intel CPU's rsqrtps; this CPU is not one "
                    "(or /proc/cpuinfo does not say)")  # fmt: skip


def _probe() -> object:
    spec = importlib.util.spec_from_file_location("srgb_probe", ROOT / "benchmarks/srgb_probe.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_model_equals_the_driver(gl_context) -> None:  # noqa: ANN001 - the fixture
    _needs_llvmpipe_on_intel(gl_context)
    assert _probe().main(["--encodes", "65536"]) == 0  # type: ignore[attr-defined]


def test_a_chain_through_srgb_framebuffers_is_the_same_on_both_backends(gl_context) -> None:  # noqa: ANN001
    from cgpy.cli.conform_chain import run_cgpy_chain
    from cgpy.runtime.chain.spec import ChainSpec, ParameterValue, PassSpec

    _needs_llvmpipe_on_intel(gl_context)
    # every level, scaled so that the colours fall between sRGB levels, through two sRGB FBOs
    frame = np.zeros((16, 16, 4), np.uint8)
    frame[..., 0] = np.arange(256).reshape(16, 16)
    frame[..., 1] = frame[..., 0].T
    frame[..., 2] = 255 - frame[..., 0]
    frame[..., 3] = 255
    chain = ChainSpec((
        PassSpec(str(SHADERS / "gain.cg"), "source", "source", 1, 1, srgb_framebuffer=True),
        PassSpec(str(SHADERS / "passthrough.cg"), "source", "source", 1, 1,
                 srgb_framebuffer=True),
        PassSpec(str(SHADERS / "passthrough.cg")),
    ), parameters=(ParameterValue("SCALE", 0.37),))  # fmt: skip
    gpu, cpu = (run_cgpy_chain(chain, [frame], b, (16, 16), (16, 16))[-1]
                for b in ("gpu", "numpy"))  # fmt: skip
    assert np.array_equal(cpu, gpu)


def test_rgba8_with_a_border_filters_in_float() -> None:
    # two texels, 0 and 255, CLAMP_TO_BORDER: llvmpipe's float path, fma(w, b - a, a) with the
    # weight in float32, not the 8-bit lerp of the REPEAT/CLAMP_TO_EDGE path
    image = np.zeros((1, 2, 4), np.uint8)
    image[0, 1] = 255
    s = np.float32((0.5 + 0.3) / 2)  # 0.3 of the way from texel 0 to texel 1
    at = np.array([[s, 0.5]], np.float32)
    u = s * np.float32(2) - np.float32(0.5)
    w = u - np.floor(u)
    border = Texture.from_image(image, filter="linear", wrap=("border", "clamp"), top_first=False)
    assert border.sample(at)[0, 0] == np.float32(np.float64(w) * 1.0)
    edge = Texture.from_image(image, filter="linear", wrap="clamp", top_first=False)
    assert edge.sample(at)[0, 0] == np.float32(77) * np.float32(1 / 255)  # the 8-bit lerp


def _draw_lookups(ctx, texture, coords: np.ndarray) -> np.ndarray:  # noqa: ANN001 - moderngl
    import moderngl

    n = len(coords)
    at = np.zeros((n, 4), np.float32)
    at[:, :2] = coords
    where = ctx.texture((n, 1), 4, at.tobytes(), dtype="f4")
    where.filter = (moderngl.NEAREST, moderngl.NEAREST)
    out = ctx.texture((n, 1), 4, dtype="f4")
    fbo = ctx.framebuffer(color_attachments=[out])
    prog = ctx.program(
        vertex_shader="#version 330\nin vec2 p; void main() { gl_Position = vec4(p, 0, 1); }",
        fragment_shader="#version 330\nuniform sampler2D t; uniform sampler2D c; out vec4 o;\n"
        "void main() { o = texture(t, texelFetch(c, ivec2(gl_FragCoord.xy), 0).xy); }",
    )
    prog["t"], prog["c"] = 0, 1
    tri = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], np.float32).tobytes())
    vao = ctx.vertex_array(prog, [(tri, "2f", "p")])
    fbo.use()
    ctx.viewport = (0, 0, n, 1)
    texture.use(0)
    where.use(1)
    vao.render(moderngl.TRIANGLES)
    got = np.frombuffer(out.read(alignment=1), np.float32).reshape(n, 4).copy()
    for obj in (vao, tri, prog, fbo, out, where):
        obj.release()
    return got


@pytest.mark.parametrize("fmt", ["rgba8", "float"])
@pytest.mark.parametrize("wrap", ["clamp_to_border", "mirrored_repeat", "clamp_to_edge"])
def test_bilinear_lookups_equal_llvmpipes(gl_context, fmt: str, wrap: str) -> None:  # noqa: ANN001
    import moderngl

    from cgpy.runtime.gpu.gl import set_wrap

    if "llvmpipe" not in gl_context.info["GL_RENDERER"]:
        pytest.skip(f"the model is llvmpipe's; this GL is {gl_context.info['GL_RENDERER']}")
    rng = np.random.default_rng(3)
    if fmt == "rgba8":
        image = rng.integers(0, 256, (32, 32, 4)).astype(np.uint8)
        gpu_tex = gl_context.texture((32, 32), 4, image.tobytes())
    else:
        image = (rng.random((32, 32, 4)) * 3 - 1).astype(np.float32)
        gpu_tex = gl_context.texture((32, 32), 4, image.tobytes(), dtype="f4")
    gpu_tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
    set_wrap(gpu_tex, wrap)
    # the border included; MIRRORED_REPEAT inside [0, 1] only: beyond it llvmpipe mirrors the
    # coordinate in float, the NumPy backend the texel index (an ulp apart, not modelled)
    span = (0.9, 0.05) if wrap == "mirrored_repeat" else (1.2, -0.1)
    coords = (rng.random((2048, 2)) * span[0] + span[1]).astype(np.float32)
    gpu = _draw_lookups(gl_context, gpu_tex, coords)
    gpu_tex.release()
    cpu_wrap = {"clamp_to_border": "border", "mirrored_repeat": "mirror",
                "clamp_to_edge": "clamp"}[wrap]  # fmt: skip
    cpu = Texture.from_image(image, filter="linear", wrap=cpu_wrap, top_first=False,
                             format=fmt).sample(coords)  # type: ignore[arg-type]  # fmt: skip
    assert np.array_equal(cpu, gpu)
