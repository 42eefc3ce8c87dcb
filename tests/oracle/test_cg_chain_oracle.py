"""Issue 12's judge: the Cg runtime draws RetroArch chains as shader_gl_cg.c and gl2.c do.

Each test builds a small chain of the passes in ``tests/oracle/retroarch/`` and checks what the
oracle (``cgpy.oracle.cg_chain``) drew against values worked out here from RetroArch's rules:
FBO texture sizes from the frame *texture* size, drawn regions from the frame size, viewport
and absolute scales, frame_count_mod, the history ring with black before the first frame,
``#pragma parameter`` values under ``-DPARAMETER_UNIFORM`` with preset overrides, alias
defines, ``PASSPREVn``, LUT orientation and filtering, float and sRGB framebuffers, and the
stock pass after a scaled last pass.  The pictures are upright (top row first), like the input.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cgpy.core.diagnostics import CgError
from cgpy.oracle.cg_chain import (
    CgChainOracle,
    chain_layout,
    next_pow2,
    resolve_parameters,
    unavailable_reason,
)
from cgpy.runtime.chain.spec import ChainSpec, LutSpec, ParameterValue, PassSpec

HERE = Path(__file__).resolve().parent / "retroarch"

needs_runtime = pytest.mark.skipif(
    unavailable_reason() is not None, reason=f"Cg runtime oracle: {unavailable_reason()}"
)


def shader(name: str) -> str:
    return str(HERE / name)


def random_frame(w: int, h: int, seed: int = 1) -> np.ndarray:
    rng = np.random.default_rng(seed)
    frame = rng.integers(0, 256, (h, w, 4), dtype=np.uint8)
    frame[..., 3] = 255
    return frame


def solid(w: int, h: int, rgb: tuple[int, int, int]) -> np.ndarray:
    frame = np.zeros((h, w, 4), np.uint8)
    frame[..., :3] = rgb
    frame[..., 3] = 255
    return frame


# --- the arithmetic, without the runtime ------------------------------------------------------


def test_next_pow2_is_retroarchs() -> None:
    assert [next_pow2(v) for v in (1, 2, 3, 15, 16, 17, 240, 256, 320)] == [
        1, 2, 4, 16, 16, 32, 256, 256, 512,
    ]  # fmt: skip


def test_fbo_textures_are_sized_from_the_frame_texture() -> None:
    # gl2_renderchain_init is called with tex_w x tex_h, not the frame size: a 2x source pass
    # over a 20x12 frame in a 64x64 texture gets a 128x128 FBO texture (not 64x32)
    passes = [
        PassSpec("a.cg", "source", "source", 2.0, 2.0),
        PassSpec("b.cg", "viewport", "viewport", 0.5, 0.5),
        PassSpec("c.cg", "absolute", "absolute", 7, 5),
        PassSpec("d.cg"),
    ]
    layout = chain_layout(passes, (20, 12), (64, 64), (30, 18))
    assert [(p.fbo, p.img, p.texture) for p in layout] == [
        (True, (40, 24), (128, 128)),
        (True, (15, 9), (16, 16)),
        (True, (7, 5), (8, 8)),
        (False, (30, 18), (30, 18)),
    ]


def test_a_scaled_last_pass_gets_an_fbo_and_an_unscaled_middle_pass_is_source() -> None:
    passes = [PassSpec("a.cg"), PassSpec("b.cg", "source", "source", 3.0, 1.5)]
    layout = chain_layout(passes, (10, 8), (16, 16), (40, 20))
    assert [(p.fbo, p.img, p.texture) for p in layout] == [
        (True, (10, 8), (16, 16)),
        (True, (30, 12), (64, 32)),
    ]


def test_parameters_come_from_pragmas_then_the_preset(tmp_path: Path) -> None:
    a = tmp_path / "a.cg"
    a.write_text('#pragma parameter X "x" 0.5 0 1 0.1\n #pragma parameter Y "y" 1 0 2 0.1\n'
                 '#pragma parameter Z "" 1 0 2\n#pragma parameter W "w" 3 0 9\n')  # fmt: skip
    b = tmp_path / "b.cg"
    b.write_text('#pragma parameter X "again" 0.9 0 1 0.1\n#pragma parameter V "v" 2 0\n')
    chain = ChainSpec((PassSpec(str(a)), PassSpec(str(b))),
                      parameters=(ParameterValue("W", 4.0), ParameterValue("Q", 1.0)))  # fmt: skip
    # X: first declaration wins; Y: not at the line start; Z: empty description; V: two numbers
    # only; W: the preset's value; Q: not declared, not set
    assert resolve_parameters(chain) == {"X": 0.5, "W": 4.0}


# --- the runtime ----------------------------------------------------------------------------


@needs_runtime
def test_the_in_sizes_frame_count_mod_and_output_size() -> None:
    chain = ChainSpec((
        PassSpec(shader("probe_sizes.cg"), "source", "source", 2.0, 2.0, float_framebuffer=True),
        PassSpec(shader("probe_sizes.cg"), "viewport", "viewport", 0.5, 0.5,
                 float_framebuffer=True),
        PassSpec(shader("probe_output.cg"), "absolute", "absolute", 7, 5, float_framebuffer=True,
                 frame_count_mod=3),
        PassSpec(shader("passthrough.cg")),
    ))  # fmt: skip
    frame = random_frame(20, 12)
    run = CgChainOracle(chain).render([frame, frame], texture_size=(64, 64),
                                      output_size=(30, 18), frame_count=5, dump=True)  # fmt: skip
    for k, count in enumerate((5 % 3, 6 % 3)):
        p0, p1, p2 = run.passes[k]
        assert p0.shape == (24, 40, 4) and p1.shape == (9, 15, 4) and p2.shape == (5, 7, 4)
        assert np.all(p0 == [20, 12, 64, 64])  # the frame, in its 64x64 texture
        assert np.all(p1 == [40, 24, 128, 128])  # FBO 0: 40x24 drawn, 128x128 allocated
        assert np.all(p2 == [7, 5, count, 1])  # its own FBO's size; frame_count % 3; forward
    assert run.frames[0].shape == (18, 30, 4)


@needs_runtime
@pytest.mark.parametrize(
    "passes, out",
    [
        ((PassSpec(shader("passthrough.cg")),), 1),
        ((PassSpec(shader("passthrough.cg"), "source", "source", 1, 1),
          PassSpec(shader("passthrough.cg"))), 1),
        # a scaled last pass: RetroArch's stock pass draws its FBO, filter unset: nearest
        ((PassSpec(shader("passthrough.cg"), "source", "source", 1, 1),), 2),
    ],
    ids=["one-pass", "fbo-then-screen", "stock-pass"],
)
def test_the_picture_is_upright_and_unchanged(passes: tuple[PassSpec, ...], out: int) -> None:
    frame = random_frame(20, 12, seed=3)
    run = CgChainOracle(ChainSpec(passes)).render([frame], texture_size=(32, 16),
                                                  output_size=(20 * out, 12 * out))  # fmt: skip
    assert np.array_equal(run.frames[0], frame.repeat(out, 0).repeat(out, 1))


@needs_runtime
def test_history_prev_is_the_frame_before_and_black_before_the_first() -> None:
    colours = [(255, 0, 0), (0, 255, 0), (0, 0, 255)]
    frames = [solid(6, 4, c) for c in colours]
    chain = ChainSpec((PassSpec(shader("history.cg"), filter_linear=False),))
    run = CgChainOracle(chain).render(frames, texture_size=(8, 8), output_size=(6, 4))
    thirds = [[tuple(int(v) for v in f[1, c, :3]) for c in (0, 3, 5)] for f in run.frames]
    black = (0, 0, 0)
    assert thirds == [
        [black, black, colours[0]],
        [black, colours[0], colours[1]],
        [colours[0], colours[1], colours[2]],
    ]


@needs_runtime
@pytest.mark.parametrize("preset, gain", [((), 0.5), ((ParameterValue("GAIN", 0.25),), 0.25)])
def test_parameters_aliases_orig_and_passprev(preset: tuple[ParameterValue, ...],
                                              gain: float) -> None:  # fmt: skip
    chain = ChainSpec((
        PassSpec(shader("passthrough.cg"), "source", "source", 1, 1, alias="FIRST"),
        PassSpec(shader("probe_param.cg"), "source", "source", 1, 1, float_framebuffer=True),
        PassSpec(shader("passthrough.cg")),
    ), parameters=preset)  # fmt: skip
    run = CgChainOracle(chain).render([random_frame(20, 12)], texture_size=(64, 32),
                                      output_size=(20, 12), dump=True)  # fmt: skip
    # GAIN a uniform (-DPARAMETER_UNIFORM) at the pragma's or the preset's value; FIRST_ALIAS
    # defined for every program; PASSPREV2 of pass 2 is ORIG, the frame (with ORIG declared
    # too, shader_gl_cg.c would keep ORIG's handles and leave PASSPREV2's sizes unset)
    assert np.all(run.passes[0][1] == np.float32([gain, 1.0, 20.0, 64.0]))


@needs_runtime
@pytest.mark.parametrize("linear", [False, True])
def test_a_lut_is_upright_and_filtered_as_asked(tmp_path: Path, linear: bool) -> None:
    from PIL import Image

    table = random_frame(4, 2, seed=7)
    path = tmp_path / "table.png"
    Image.fromarray(table).save(path)
    chain = ChainSpec((PassSpec(shader("lut.cg")),),
                      luts=(LutSpec("table", str(path), linear=linear),))  # fmt: skip
    run = CgChainOracle(chain).render([random_frame(8, 4)], texture_size=(8, 8),
                                      output_size=(8, 4))  # fmt: skip
    got = run.frames[0][..., :3].astype(int)
    if not linear:
        assert np.array_equal(got, table.repeat(2, 0).repeat(2, 1)[..., :3])
    else:
        # bilinear with clamp_to_border (the default): the corner pixel mixes in the
        # transparent black border, a centre pixel sits between four texels
        t = table[..., :3].astype(float)
        # pixel (0, 0) samples texel space (-0.25, -0.25): 0.75 x 0.75 of texel (0, 0)
        assert np.all(np.abs(got[0, 0] - 0.5625 * t[0, 0]) <= 1)
        # pixel (1, 1) samples (0.25, 0.25): 3/4 of row 0 and column 0
        want = 0.5625 * t[0, 0] + 0.1875 * (t[0, 1] + t[1, 0]) + 0.0625 * t[1, 1]
        assert np.all(np.abs(got[1, 1] - want) <= 1)


@needs_runtime
@pytest.mark.parametrize(
    "fmt, value, scale, expected",
    [
        ("rgba8", 2.0, 0.2, 51),  # clamped to 1 on write
        ("rgba32f", 2.0, 0.2, 102),  # kept
        ("rgba8", 0.002, 100.0, 100),  # 0.002 -> 1/255
        # sRGB8: 0.002 encoded 12.92 * 0.002 * 255 = 6.6 -> 7, decoded 7/255/12.92 -> 54
        # (llvmpipe's decode gives 56: its sRGB tables are approximate)
        ("srgb8", 0.002, 100.0, 55),
    ],
)
def test_float_and_srgb_framebuffers(fmt: str, value: float, scale: float,
                                     expected: int) -> None:  # fmt: skip
    chain = ChainSpec((
        PassSpec(shader("constant.cg"), "source", "source", 1, 1,
                 float_framebuffer=fmt == "rgba32f", srgb_framebuffer=fmt == "srgb8"),
        PassSpec(shader("gain.cg")),
    ), parameters=(ParameterValue("VALUE", value), ParameterValue("SCALE", scale)))  # fmt: skip
    run = CgChainOracle(chain).render([random_frame(4, 4)], texture_size=(4, 4),
                                      output_size=(4, 4))  # fmt: skip
    slack = 2 if fmt == "srgb8" else 1
    assert np.all(np.abs(run.frames[0][..., :3].astype(int) - expected) <= slack)


@needs_runtime
def test_a_program_the_runtime_rejects_is_e3700_at_the_preset_line(tmp_path: Path) -> None:
    bad = tmp_path / "bad.cg"
    bad.write_text("float4 main_fragment() : COLOR { return undefined_thing; }\n"
                   "void main_vertex() {}\n")  # fmt: skip
    chain = ChainSpec((PassSpec(str(bad), lines=(("shader", 3),), source=str(tmp_path / "p.cgp")),))
    with pytest.raises(CgError) as info:
        CgChainOracle(chain).render([random_frame(4, 4)], texture_size=(4, 4), output_size=(4, 4))
    d = info.value.diagnostics[0]
    assert d.code == "E3700" and d.span is not None and d.span.line == 3
    assert "undefined_thing" in "\n".join(d.notes)


@needs_runtime
def test_the_source_stays_on_unit_0_beside_orig_over_frames() -> None:
    # the driver binds each pass's input with glBindTexture on the active unit (0) after the
    # Cg runtime bound ORIG to another unit in the frame before
    frames = [random_frame(8, 4, seed=s) for s in (11, 12)]
    chain = ChainSpec((
        PassSpec(shader("gain.cg"), "source", "source", 1, 1),
        PassSpec(shader("source_and_orig.cg")),
    ), parameters=(ParameterValue("SCALE", 0.5),))  # fmt: skip
    run = CgChainOracle(chain).render(frames, texture_size=(8, 8), output_size=(8, 4))
    for frame, got in zip(frames, run.frames, strict=True):
        half = np.rint(frame[..., :3].astype(float) * 0.5)  # 8-bit FBO: rounded on write
        assert np.all(np.abs(got[:, :4, :3] - half[:, :4]) <= 1)
        assert np.array_equal(got[:, 4:, :3], frame[:, 4:, :3])
