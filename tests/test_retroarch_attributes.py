"""The vertex inputs RetroArch's Cg driver feeds by name (``cgpy.runtime.chain.attributes``):
``ORIG.tex_coord``, ``PREVn.tex_coord``, ``PASSn.tex_coord`` and ``IN.tex_coord`` ..., members
without a semantic of varying struct parameters, which cgc makes ATTRn inputs.  Probe shaders
pass the coordinates they get on to the fragment program, which prints them as colours; the
expected numbers are the GL driver's (``set_texture_coords``: each texture's image share of
it), worked out here by hand.  Both backends; and two upscalers of the corpus that read such
inputs, where common-shaders is present."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers.chain_sources import COPY

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.formats.retroarch.preset import load_preset
from cgpy.runtime.chain.runner import ChainRunner
from cgpy.runtime.chain.spec import ChainSpec
from tests.project_paths import COMMON_SHADERS

BACKENDS = [pytest.param("gpu", marks=pytest.mark.gl), "numpy"]


#: the fragment program prints one of its three inputs, SEL chooses which
PRINT = """
#pragma parameter SEL "which input" 0.0 0.0 2.0 1.0
float4 main_fragment(float4 a : TEXCOORD1, float4 b : TEXCOORD2, float4 c : TEXCOORD3,
                     uniform float SEL) : COLOR
{
    return SEL < 0.5 ? a : (SEL < 1.5 ? b : c);
}
"""

#: pass 2 of a chain: the frame, the history and pass 1 by name.  PREV1's coordinate takes
#: ATTR3, COLOR0's location, which must not get the quad's white.  PASSPREV1 is pass 1 too, and
#: the driver keeps one coordinate pointer per texture, taken by its first name: PASS1.
PROBE = """
struct orig { float2 tex_coord; uniform float2 video_size; uniform sampler2D texture; };
struct prev { float2 tex_coord; uniform sampler2D texture; };
struct fbo { float2 tex_coord; uniform float2 texture_size; };
void main_vertex(float4 position : POSITION, float2 tex : TEXCOORD0,
                 uniform float4x4 modelViewProj, orig ORIG, prev PREV, prev PREV1,
                 fbo PASS1, fbo PASSPREV1,
                 out float4 oPos : POSITION, out float4 a : TEXCOORD1, out float4 b : TEXCOORD2,
                 out float4 c : TEXCOORD3)
{
    oPos = mul(modelViewProj, position);
    a = float4(ORIG.tex_coord, PREV.tex_coord);
    b = float4(PASS1.tex_coord, PREV1.tex_coord);
    c = float4(PASSPREV1.tex_coord, ORIG.video_size / 64);
}
""" + PRINT

#: one pass whose vertex inputs have no semantics at all: the driver's IN.* fallbacks
BASE = """
struct vin { float4 vertex_coord; float2 tex_coord; float4 color; float2 lut_tex_coord;
             uniform float2 video_size; };
void main_vertex(vin IN, uniform float4x4 modelViewProj, out float4 oPos : POSITION,
                 out float4 a : TEXCOORD1, out float4 b : TEXCOORD2, out float4 c : TEXCOORD3)
{
    oPos = mul(modelViewProj, IN.vertex_coord);
    a = float4(IN.tex_coord, IN.lut_tex_coord);
    b = IN.color;
    c = float4(IN.video_size / 64, 0, 1);
}
""" + PRINT

FRAME = (20, 12)
TEXTURE = (64, 64)
VIEWPORT = (40, 24)
#: the frame's share of its 64x64 texture: ORIG.tex_coord at the far corner
ORIG = (20 / 64, 12 / 64)
#: pass 1's absolute 30x20 image in its FBO, next_pow2 of each side: 32x32
PASS1 = (30 / 32, 20 / 32)
#: a history slot before the frames reach it: the whole texture (gl2_init_textures_data)
FULL = (1.0, 1.0)


def _ramp(amount: tuple[float, float]) -> np.ndarray:
    """What a coordinate (0, 0) .. ``amount`` across the quad is at each viewport pixel (bottom
    row first): the last pass draws the quad flipped, t = 0 at the top."""
    w, h = VIEWPORT
    u = (np.arange(w) + 0.5) / w
    v = 1.0 - (np.arange(h) + 0.5) / h
    return np.stack(np.broadcast_arrays(amount[0] * u[None, :], amount[1] * v[:, None]), -1)


def _expect(*parts: np.ndarray | tuple[float, float]) -> np.ndarray:
    """Two (h, w, 2) ramps or constant pairs side by side, as the colour a pixel shows."""
    full = [np.broadcast_to(np.asarray(p, float), (VIEWPORT[1], VIEWPORT[0], 2)) for p in parts]
    return np.concatenate(full, -1) * 255


def _run(tmp_path: Path, preset: str, shaders: dict[str, str], backend: str, sel: int,
         frames: int = 1) -> list[np.ndarray]:  # fmt: skip
    for name, source in shaders.items():
        (tmp_path / name).write_text(source)
    (tmp_path / "p.cgp").write_text(preset)
    spec: ChainSpec = load_preset(tmp_path / "p.cgp")
    runner = ChainRunner(spec, FRAME, VIEWPORT, backend=backend, texture_size=TEXTURE,
                         parameters={"SEL": sel})  # fmt: skip
    try:
        frame = np.full((FRAME[1], FRAME[0], 4), 255, np.uint8)
        return [o.astype(float) for o in runner.render([frame] * frames)]
    finally:
        runner.release()


def _close(got: np.ndarray, want: np.ndarray) -> None:
    # 8-bit rounding and interpolation: within 1.5 of 255
    worst = np.abs(got - want).max()
    assert worst <= 1.5, f"off by {worst:.1f}/255 (got {got[0, 0]}, want {want[0, 0]})"


CHAIN = ("shaders = 2\nshader0 = copy.cg\nscale_type0 = absolute\nscale_x0 = 30\n"
         "scale_y0 = 20\nshader1 = probe.cg\n")  # fmt: skip


@pytest.mark.parametrize("backend", BACKENDS)
def test_orig_prev_and_pass_coordinates(tmp_path: Path, backend: str) -> None:
    shaders = {"copy.cg": COPY, "probe.cg": PROBE}
    a = _run(tmp_path, CHAIN, shaders, backend, 0, frames=3)
    # frame 0: PREV is the first frame's texture with full coordinates; then the frame's own
    _close(a[0], _expect(_ramp(ORIG), _ramp(FULL)))
    _close(a[1], _expect(_ramp(ORIG), _ramp(ORIG)))
    b = _run(tmp_path, CHAIN, shaders, backend, 1, frames=3)
    _close(b[0], _expect(_ramp(PASS1), _ramp(FULL)))
    _close(b[1], _expect(_ramp(PASS1), _ramp(FULL)))  # PREV1 is frame 0 only from frame 2 on
    _close(b[2], _expect(_ramp(PASS1), _ramp(ORIG)))
    # PASSPREV1.tex_coord is fed nothing (it reads (0, 0, 0, 1)); the uniform member beside
    # the varying one is set as ever
    (c,) = _run(tmp_path, CHAIN, shaders, backend, 2)
    _close(c, _expect((0.0, 0.0), (20 / 64, 12 / 64)))


@pytest.mark.parametrize("backend", BACKENDS)
def test_base_attributes_by_name(tmp_path: Path, backend: str) -> None:
    shaders = {"base.cg": BASE}
    preset = "shaders = 1\nshader0 = base.cg\n"
    (a,) = _run(tmp_path, preset, shaders, backend, 0)
    # IN.vertex_coord drew the quad over the viewport; IN.tex_coord is TEXCOORD0's, the frame
    # in its texture; IN.lut_tex_coord TEXCOORD1's, (0, 0) .. (1, 1)
    _close(a, _expect(_ramp(ORIG), _ramp(FULL)))
    (b,) = _run(tmp_path, preset, shaders, backend, 1)
    _close(b, _expect((1.0, 1.0), (1.0, 1.0)))  # IN.color: white
    (c,) = _run(tmp_path, preset, shaders, backend, 2)
    _close(c, _expect((20 / 64, 12 / 64), (0.0, 1.0)))


# -- the corpus: xBR and ScaleFX read ORIG.tex_coord and PASSPREV5.tex_coord ----------------

#: (preset, scale): xbr-lv2-pass1 reads ORIG.tex_coord, scalefx-pass4 PASSPREV5.tex_coord and
#: the varying PASSPREV5.texture_size (an unqualified member beside a sampler)
UPSCALERS = [
    ("xbr/xbr-lv2-multipass.cgp", 2),
    pytest.param("scalefx/scalefx.cgp", 3, marks=pytest.mark.slow),
]


@pytest.mark.gl
@pytest.mark.skipif(not COMMON_SHADERS.is_dir(), reason=f"no common-shaders at {COMMON_SHADERS}")
@pytest.mark.parametrize("name, scale", UPSCALERS)
def test_upscalers_find_the_frame_where_it_is(name: str, scale: int, gl_context: object) -> None:
    """An edge-directed upscaler keeps flat colours: the centre of each output block is the
    input pixel's colour, away from edges.  Read at coordinates 0 (the gap this closes) these
    presets drew the texture's corner colour nearly everywhere (63% of the blocks kept their
    colour).  The backends agree too."""
    from tests.test_retroarch_run import _corpus_frame

    path = COMMON_SHADERS / name
    if not path.is_file():
        pytest.skip(f"{name} is not in this copy of common-shaders")
    spec = load_preset(path, DiagnosticBag())
    frame = _corpus_frame()
    outs = {}
    for backend in ("gpu", "numpy"):
        runner = ChainRunner(spec, (64, 48), (64 * scale, 48 * scale), backend=backend)
        try:
            outs[backend] = list(runner.render([frame]))[-1].astype(int)
        finally:
            runner.release()
    gpu, cpu = outs["gpu"], outs["numpy"]
    assert (np.abs(gpu - cpu) > 2).mean() < 0.001, "the backends disagree"
    centres = gpu[scale // 2 :: scale, scale // 2 :: scale, :3]
    off = np.abs(centres - frame[..., :3].astype(int)).max(-1)
    assert (off <= 8).mean() > 0.97, f"{(off <= 8).mean():.0%} of the blocks keep their colour"


# -- the judge: NVIDIA's Cg runtime as RetroArch drives it --------------------------------------


@pytest.mark.gl
def test_xbr_multipass_matches_the_cg_runtime() -> None:
    """xbr-lv2-pass1 reads ORIG.tex_coord: 33% of the pixels matched the Cg runtime before,
    all of them now (the sweep's rule: within 2 levels on 99% of the pixels)."""
    from tests.oracle.test_retroarch_sweep import CORPUS, _check, unavailable_reason

    if unavailable_reason() is not None or not (CORPUS / "stock.cg").is_file():
        pytest.skip(f"needs the Cg runtime ({unavailable_reason() or 'present'}) and the "
                    f"common-shaders export in {CORPUS}")  # fmt: skip
    _check("xbr/xbr-lv2-multipass.cgp")
