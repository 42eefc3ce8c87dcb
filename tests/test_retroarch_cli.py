"""``cgpy run PRESET.cgp --input FRAME`` and ``cgpy run SHADER.cg --input FRAME``: outputs,
options, and every bad input a located message with a non-zero exit and nothing written."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from cgpy.cli.main import main
from tests.test_retroarch_run import COPY, _shader

PROBE = _shader("return float4(IN.frame_count, IN.output_size.x, GAIN * 100, 255) / 255;",
                ", uniform float GAIN")  # fmt: skip
PROBE = '#pragma parameter GAIN "gain" 0.5 0.0 1.0 0.1\n' + PROBE


@pytest.fixture
def folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "copy.cg").write_text(COPY)
    (tmp_path / "probe.cg").write_text(PROBE)
    rng = np.random.default_rng(0)
    img = rng.integers(0, 256, (12, 16, 3), dtype=np.uint8)
    Image.fromarray(img, "RGB").save(tmp_path / "frame.png")
    (tmp_path / "copy.cgp").write_text("shaders = 1\nshader0 = copy.cg\nfilter_linear0 = false\n")
    return tmp_path


def _pixels(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB"))


def test_a_preset_is_drawn_upright(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "copy.cgp", "--input", "frame.png", "-o", "out.png", "--backend",
                 "numpy"]) == 0  # fmt: skip
    assert np.array_equal(_pixels(folder / "out.png"), _pixels(folder / "frame.png"))
    assert "wrote out.png (16x12, 1 pass, 1 frame, numpy)" in capsys.readouterr().out
    assert main(["run", "copy.cgp", "--input", "frame.png", "-o", "big.png", "--scale", "2",
                 "--backend", "numpy"]) == 0  # fmt: skip
    assert _pixels(folder / "big.png").shape == (24, 32, 3)


def test_a_bare_shader_is_one_pass(folder: Path) -> None:
    assert main(["run", "probe.cg", "--input", "frame.png", "-o", "p.png", "--output-size",
                 "8x4", "--frame-count", "7", "--param", "GAIN=0.25", "--backend",
                 "numpy"]) == 0  # fmt: skip
    assert tuple(_pixels(folder / "p.png")[0, 0]) == (7, 8, 25)
    # --uniform sets a parameter too; the #pragma default otherwise
    assert main(["run", "probe.cg", "--input", "frame.png", "-o", "q.png", "--output-size",
                 "8x4", "--uniform", "GAIN=1", "--backend", "numpy"]) == 0  # fmt: skip
    assert tuple(_pixels(folder / "q.png")[0, 0]) == (0, 8, 100)


def test_frames_gif_and_numbered_outputs(folder: Path) -> None:
    args = ["run", "probe.cg", "--input", "frame.png", "--output-size", "4x4", "--frames", "3",
            "--backend", "numpy"]  # fmt: skip
    assert main([*args, "-o", "f%02d.png"]) == 0
    counts = [int(_pixels(folder / f"f{k:02d}.png")[0, 0, 0]) for k in range(3)]
    assert counts == [0, 1, 2]
    assert main([*args, "-o", "anim.gif"]) == 0
    with Image.open(folder / "anim.gif") as gif:
        assert gif.n_frames == 3
    assert main([*args, "-o", "last.png"]) == 0  # a .png holds the last frame
    assert int(_pixels(folder / "last.png")[0, 0, 0]) == 2
    # a folder of frames
    (folder / "seq").mkdir()
    for k in range(2):
        Image.fromarray(np.full((4, 4, 3), 40 * k, np.uint8)).save(folder / "seq" / f"{k}.png")
    assert main(["run", "copy.cgp", "--input", "seq", "-o", "s%d.png", "--backend",
                 "numpy"]) == 0  # fmt: skip
    assert int(_pixels(folder / "s1.png")[0, 0, 0]) == 40
    # an animated GIF
    frames = [Image.fromarray(np.full((4, 4, 3), v, np.uint8)) for v in (0, 100, 200)]
    frames[0].save(folder / "in.gif", save_all=True, append_images=frames[1:])
    assert main(["run", "copy.cgp", "--input", "in.gif", "-o", "g%d.png", "--backend",
                 "numpy"]) == 0  # fmt: skip
    assert [int(_pixels(folder / f"g{k}.png")[0, 0, 0]) for k in range(3)] == [0, 100, 200]


@pytest.mark.parametrize(
    ("preset", "code", "where"),
    [
        ("shaders = 2\nshader0 = copy.cg\n", "E3602", "p.cgp:1:"),
        ("shaders = 1\nshader0 = gone.cg\n", "E3603", "p.cgp:2:"),
        ("shaders = 1\nshader0 = copy.cg\nscale_type0 = huge\n", "E3604", "p.cgp:3:"),
        ("shaders = 1\nshader0 = copy.cg\ntextures = L\nL = no.png\n", "E3607", "p.cgp:4:"),
        ("shaders = 1\nshader0 = copy.cg\ntextures = L\nL = copy.cg\n", "E3612", "p.cgp:4:"),
        ("shaders = 1\nshader0 = frame.png\n", "E3610", "p.cgp:2:"),
    ],
)
def test_bad_presets_are_located_and_write_nothing(
    folder: Path, capsys: pytest.CaptureFixture[str], preset: str, code: str, where: str
) -> None:
    (folder / "p.cgp").write_text(preset)
    assert main(["run", "p.cgp", "--input", "frame.png", "-o", "out.png", "--backend",
                 "numpy"]) == 1  # fmt: skip
    err = capsys.readouterr().err
    assert code in err and where in err and "Traceback" not in err, err
    assert not (folder / "out.png").exists()


@pytest.mark.parametrize(
    ("args", "code", "status"),
    [
        (["--input", "nothing.png"], "E3611", 1),
        (["--input", "frame.png", "--param", "NOPE=1"], "E3613", 1),
        (["--input", "frame.png", "--texture-size", "8x8"], "E3614", 1),
        (["--input", "frame.png", "-o", "out.jpg"], "E3005", 1),
        ([], "--input", 2),
    ],
)
def test_bad_options(folder: Path, capsys: pytest.CaptureFixture[str], args: list[str],
                     code: str, status: int) -> None:  # fmt: skip
    assert main(["run", "copy.cgp", *args, "--backend", "numpy"]) == status
    err = capsys.readouterr().err
    assert code in err and "Traceback" not in err, err
    assert not list(folder.glob("out*"))


def test_failure_leaves_an_earlier_output_alone(folder: Path) -> None:
    (folder / "out.png").write_bytes(b"earlier")
    (folder / "p.cgp").write_text("shaders = 1\nshader0 = copy.cg\nscale_type0 = huge\n")
    assert main(["run", "p.cgp", "--input", "frame.png", "-o", "out.png"]) == 1
    assert (folder / "out.png").read_bytes() == b"earlier"


def test_gpu_model_reaches_the_numpy_backend(folder: Path) -> None:
    for model in ("nvidia", "exact"):
        assert main(["run", "copy.cgp", "--input", "frame.png", "-o", f"{model}.png",
                     "--backend", "numpy", "--gpu-model", model]) == 0  # fmt: skip
        assert np.array_equal(_pixels(folder / f"{model}.png"), _pixels(folder / "frame.png"))
    assert main(["run", "copy.cgp", "--input", "frame.png", "--backend", "gpu",
                 "--gpu-model", "nvidia"]) == 2  # fmt: skip


#: a feedback-style pass (as motionblur/feedback.cg is written): every vertex input a member
#: without a semantic of a varying struct, the matrix a uniform member, FEEDBACK read by name,
#: the varyings built with a struct constructor
FEEDBACK_MIX = """
#pragma parameter mixfactor "mix" 0.75 0.0 1.0 0.01
#ifdef PARAMETER_UNIFORM
uniform float mixfactor;
#else
#define mixfactor 0.75
#endif
struct input { float2 tex_coord; float4 vertex_coord; uniform float4x4 mvp_matrix;
               uniform sampler2D texture; };
struct vertex_data { float2 tex; float2 feedback_tex; };
void main_vertex(input IN, input FEEDBACK, out float4 oPosition : POSITION,
                 out vertex_data vert)
{
    oPosition = mul(IN.mvp_matrix, IN.vertex_coord);
    vert = vertex_data(IN.tex_coord, FEEDBACK.tex_coord);
}
float4 main_fragment(in vertex_data vert, input IN, input FEEDBACK) : COLOR
{
    float4 current = tex2D(IN.texture, vert.tex);
    float4 back = tex2D(FEEDBACK.texture, vert.feedback_tex);
    return (1.0 - mixfactor) * current + mixfactor * back;
}
"""


@pytest.mark.parametrize("backend", [pytest.param("gpu", marks=pytest.mark.gl), "numpy"])
def test_a_feedback_pass_runs_as_a_preset_and_as_a_scene(
    folder: Path, capsys: pytest.CaptureFixture[str], backend: str
) -> None:
    """Issue 12: ``cgpy run`` stopped with a Python ValueError on the motion-blur and feedback
    shaders (vertex inputs fed by name only).  As a preset it draws the frame (FEEDBACK is the
    frame, so the mix is the frame); as a scene, whose mesh feeds none of those inputs, it is
    drawn (nothing: the position reads (0, 0, 0, 1) through an unset matrix) with warnings,
    neither a traceback nor a Python warning."""
    (folder / "fb.cg").write_text(FEEDBACK_MIX)
    (folder / "fb.cgp").write_text("shaders = 1\nshader0 = fb.cg\nscale_type0 = source\n"
                                   "scale0 = 1.0\nfilter_linear0 = false\n")  # fmt: skip
    for frames in ("frame.png", "."):
        assert main(["run", "fb.cgp", "--input", frames, "-o", "fb.gif", "--backend",
                     backend]) == 0  # fmt: skip
    assert main(["run", "fb.cgp", "--input", "frame.png", "-o", "fb.png", "--backend",
                 backend]) == 0  # fmt: skip
    assert np.array_equal(_pixels(folder / "fb.png"), _pixels(folder / "frame.png"))
    capsys.readouterr()
    args = ["run", "fb.cg", "fb.cg", "--vertex-entry", "main_vertex", "--fragment-entry",
            "main_fragment", "--backend", backend, "--size", "16x16", "-o", "scene.png"]
    assert main(args) == 0
    err = capsys.readouterr().err
    assert "internal error" not in err and "Traceback" not in err and "Warning:" not in err
    assert "W3002" in err  # the samplers no --texture feeds, located
    assert (folder / "scene.png").is_file()
