"""Fragment-stage differential tests: ddx/ddy/fwidth of generated expressions, and texture
lookups of every 2D form, through the whole Cg → GLSL / NumPy path.

Derivatives are checked against the reference's quad differences (``cgdiff_fragment``);
texture lookups read exactly computed coordinates (power-of-two scales of ``WPOS``) and must
agree within the intrinsics table's texture tolerance (2/255: filtering of 8-bit texels).
"""

from __future__ import annotations

import gpu_drivers
import numpy as np
import pytest
from cgdiff_bounds import SLACK64
from cgdiff_fragment import (
    GlFragmentRunner,
    derivative_cases,
    derivative_program,
    derivative_reference,
    uniform_values,
    wpos_lanes,
)
from cgdiff_run import SESSION, Stats, hypothesis_settings
from hypothesis import example, given
from hypothesis import strategies as st
from regressions import FOUND_DERIVATIVES

import cgpy
from cgpy.backends.numpy import backend as numpy_backend
from cgpy.backends.numpy.texture import Texture
from cgpy.stdlib.table import INTRINSICS

SIZE = (16, 16)


@pytest.fixture(scope="module")
def frag(gl_context):
    runner = GlFragmentRunner(gl_context, SIZE)
    yield runner
    runner.fbo.release()
    runner.color.release()


def _numpy_fragment(compiled, uniforms, textures=None):  # noqa: ANN001, ANN202
    prog = numpy_backend.load(compiled.ir)
    out = prog.run_fragment({"WPOS": wpos_lanes(*SIZE)}, uniforms, textures=textures)
    return out["COLOR0"]


@pytest.mark.gl
def test_derivatives(frag) -> None:
    stats = SESSION.setdefault("fragment derivatives", Stats())

    @hypothesis_settings(150)
    @given(case=derivative_cases())
    @example(case=FOUND_DERIVATIVES[0])
    @example(case=FOUND_DERIVATIVES[1])
    def run(case) -> None:  # noqa: ANN001
        source = derivative_program(case)
        compiled = cgpy.compile(source, stage="fragment", name="<derivatives>")
        values = uniform_values(case)
        unis = {k: v[0] for k, v in values.items()}
        ref = derivative_reference(case, values, SIZE)
        bound = ref.e + SLACK64 * np.abs(ref.v)
        usable = np.isfinite(ref.e)
        stats.cases += 1
        stats.components += ref.v.size
        stats.compared += int(usable.sum())
        for side, got in (
            ("gl", frag.run(compiled, unis)),
            ("numpy", _numpy_fragment(compiled, unis)),
        ):
            with np.errstate(invalid="ignore"):
                bad = usable & ~(np.abs(got.astype(np.float64) - ref.v) <= bound)
            if bad.any():
                lane, comp = np.argwhere(bad)[0]
                what = ("ddx", "ddy", "fwidth", "f")[comp]
                raise AssertionError(
                    f"{side}: {what} at lane {lane}: got {got[lane, comp]!r}, reference "
                    f"{ref.v[lane, comp]!r} ± {bound[lane, comp]:.3g}\n{source}\nuniforms {unis}"
                )

    run()
    assert stats.compared_share > 0.8, stats.summary()


TEXTURE_LOOKUPS = {
    # name: (Cg expression over p (float2), the lookup's implicit level-of-detail needs)
    "tex2D": "tex2D(t, p)",
    "tex2Dbias": "tex2Dbias(t, float4(p, 0, k2.x))",
    "tex2Dlod": "tex2Dlod(t, float4(p, 0, k2.y))",
    "tex2D-grad": "tex2D(t, p, float2(k.x * k2.z, 0), float2(0, k.y * k2.w))",
    "tex2Dproj": "tex2Dproj(t, float3(p * 2.0, 2.0))",
    "texRECT": "texRECT(r, p * k3.xy)",
    "tex2D-offset": "tex2D(t, p, int2(1, -2))",
}


@st.composite
def texture_cases(draw: st.DrawFn) -> dict:
    return {
        "lookup": draw(st.sampled_from(sorted(TEXTURE_LOOKUPS))),
        "filter": draw(st.sampled_from(("nearest", "linear", "mipmap"))),
        "wrap": draw(st.sampled_from(("repeat", "clamp"))),
        "tex_size": draw(st.sampled_from(((8, 8), (16, 4), (5, 7), (32, 32)))),
        # power-of-two steps per pixel (exact coordinates), offsets in 1/64
        "scale": (2.0 ** draw(st.integers(-7, 0)), 2.0 ** draw(st.integers(-7, 0))),
        "offset": (draw(st.integers(-64, 64)) / 64, draw(st.integers(-64, 64)) / 64),
        "bias": draw(st.integers(-4, 8)) / 4,
        "lod": draw(st.integers(-2, 12)) / 4,
        "grad": (2.0 ** draw(st.integers(-2, 4)), 2.0 ** draw(st.integers(-2, 4))),
        "seed": draw(st.integers(0, 2**32 - 1)),
    }


def _gl_texture(ctx, image: np.ndarray, filter_: str, wrap: str):  # noqa: ANN001, ANN202
    import moderngl

    h, w = image.shape[:2]
    tex = ctx.texture((w, h), 4, np.ascontiguousarray(image).tobytes(), alignment=1)
    tex.repeat_x = tex.repeat_y = wrap == "repeat"
    if filter_ == "mipmap":
        tex.build_mipmaps()
        tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
    else:
        f = moderngl.NEAREST if filter_ == "nearest" else moderngl.LINEAR
        tex.filter = (f, f)
    return tex


@pytest.mark.gl
def test_texture_lookups(frag, gl_context) -> None:
    stats = SESSION.setdefault("fragment texture lookups", Stats())
    tol = INTRINSICS["tex2D"].tolerance[1]
    driver = gpu_drivers.for_context(gl_context)

    @hypothesis_settings(150)
    @given(case=texture_cases())
    def run(case: dict) -> None:
        lookup = TEXTURE_LOOKUPS[case["lookup"]]
        source = (
            "float4 main(float4 wpos : WPOS, uniform sampler2D t, uniform samplerRECT r, "
            "uniform float4 k, uniform float4 k2, uniform float4 k3) : COLOR\n{\n"
            "    float2 p = wpos.xy * k.xy + k.zw;\n"
            f"    return {lookup};\n}}\n"
        )
        compiled = cgpy.compile(source, stage="fragment", name="<texture>")
        rng = np.random.default_rng(case["seed"])
        w, h = case["tex_size"]
        if case["filter"] == "mipmap" and not driver.odd_mipmaps_modelled and (w % 2 or h % 2):
            return  # this driver's odd-size glGenerateMipmap is not modelled (gpu_drivers)
        image = rng.integers(0, 256, (h, w, 4)).astype(np.uint8)
        gl_tex = _gl_texture(gl_context, image, case["filter"], case["wrap"])
        gl_rect = _gl_texture(
            gl_context, image, "nearest" if case["filter"] == "nearest" else "linear", "clamp"
        )
        np_tex = Texture.from_image(
            image, filter=case["filter"], wrap=case["wrap"], top_first=False, model=driver.name
        )
        np_rect = Texture.from_image(
            image,
            kind="RECT",
            filter="nearest" if case["filter"] == "nearest" else "linear",
            top_first=False,
            model=driver.name,
        )
        unis = {
            "k": np.array([*case["scale"], *case["offset"]], np.float32),
            "k2": np.array([case["bias"], case["lod"], *case["grad"]], np.float32),
            "k3": np.array([w, h, 0, 0], np.float32),
        }
        try:
            got_gl = frag.run(compiled, unis, {"t": gl_tex, "r": gl_rect})
        finally:
            gl_tex.release()
            gl_rect.release()
        got_np = _numpy_fragment(compiled, unis, {"t": np_tex, "r": np_rect})
        diff = np.abs(got_gl.astype(np.float64) - got_np)
        stats.cases += 1
        stats.components += diff.size
        stats.compared += diff.size
        assert diff.max() <= tol + 1e-7, (
            f"{case}: {int((diff > tol).sum())} components differ by more than 2/255 "
            f"(max {diff.max() * 255:.2f}/255)\n{source}"
        )

    run()


@pytest.mark.gl
def test_texel_offsets_at_mipmap_levels(frag, gl_context) -> None:
    """textureOffset under minification: GL 4.5 §8.14.2 adds the offset to the texel
    coordinates of each level sampled, so at level 2 of an 8×8 texture (1, -2) moves by
    (1/2, -1) in s, t, not by (1/8, -1/4)."""
    source = (
        "float4 main(float4 wpos : WPOS, uniform sampler2D t) : COLOR\n"
        "{ return tex2Dlod(t, float4(wpos.xy / 16.0, 0, 2.0), int2(1, -2)); }\n"
    )
    compiled = cgpy.compile(source, stage="fragment", name="<offset>")
    image = np.random.default_rng(0).integers(0, 256, (8, 8, 4)).astype(np.uint8)
    gl_tex = _gl_texture(gl_context, image, "mipmap", "repeat")
    try:
        got_gl = frag.run(compiled, {}, {"t": gl_tex})
    finally:
        gl_tex.release()
    model = gpu_drivers.for_context(gl_context).name
    np_tex = Texture.from_image(image, filter="mipmap", wrap="repeat", top_first=False, model=model)
    got_np = _numpy_fragment(compiled, {}, {"t": np_tex})
    assert np.abs(got_gl - got_np).max() <= INTRINSICS["tex2Dlod"].tolerance[1] + 1e-7
