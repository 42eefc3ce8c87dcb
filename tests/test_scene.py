"""Scene files, command-line overrides, and ``cgpy run`` end to end (output files included).

The end-to-end tests swap ``cgpy.compile`` for hand-written GLSL of the same interfaces
(``helpers/glsl_programs.py``) so they test the host, not the compiler.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pytest
from helpers import glsl_programs as progs

from cgpy.cli import run as run_cmd
from cgpy.core.diagnostics import CgError
from cgpy.runtime.host.animation import frames, orbit, output_kind
from cgpy.runtime.host.params import TextureSpec
from cgpy.runtime.host.scene import DEFAULT_CLEAR, Scene, load_scene
from cgpy.runtime.host.state import Camera

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted((ROOT / "examples" / "lab5").glob("*.toml"))


def _write(tmp_path: Path, text: str, name: str = "scene.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_defaults_are_the_labs():
    s = Scene()
    assert s.size == (512, 512) and s.clear == DEFAULT_CLEAR and s.mesh == "teapot"
    assert s.camera == Camera(eye=(0, 0, 4), fov=45.0, near=1.0, far=100.0)
    assert s.frames == 1 and s.state == {} and s.uniforms == {}


def test_full_schema(tmp_path):
    path = _write(
        tmp_path,
        """
vertex = "shaders/v.cg"
fragment = "/abs/f.cg"
vertex_entry = "vmain"
mesh = "models/pot.obj"
size = [320, 200]
clear = [0.1, 0.2, 0.3]
normalize = ["lightDir"]
filter = "nearest"
[camera]
eye = [1, 2, 3]
fov = 30
rotate_y = 10.5
[state]
modelViewProj = "MODELVIEW_PROJECTION"
[uniforms]
lightDir = [1, 1, 1]
kd = 0.5
M = [[1, 0], [0, 1]]
flag = true
[textures]
decal = "tex/wood.png"
bump = { image = "tex/n.png", filter = "mipmap" }
[attributes]
TEXCOORD1 = "tangent"
[animation]
frames = 12
spin = 30
fps = 10
""",
    )
    s = load_scene(path)
    assert s.vertex == str(tmp_path / "shaders/v.cg") and s.fragment == "/abs/f.cg"
    assert s.vertex_entry == "vmain" and s.fragment_entry == "main"
    assert s.mesh == str(tmp_path / "models/pot.obj")
    assert s.size == (320, 200) and s.clear == (0.1, 0.2, 0.3)
    assert s.camera == Camera(eye=(1.0, 2.0, 3.0), fov=30.0, rotate_y=10.5)
    assert s.uniforms == {"lightDir": (1.0, 1.0, 1.0), "kd": (0.5,), "M": (1.0, 0.0, 0.0, 1.0),
                          "flag": (1.0,)}  # fmt: skip
    assert s.textures == {
        "decal": TextureSpec(str(tmp_path / "tex/wood.png"), "nearest"),
        "bump": TextureSpec(str(tmp_path / "tex/n.png"), "mipmap"),
    }
    assert s.attributes == {"TEXCOORD1": "tangent"} and s.state["modelViewProj"]
    assert (s.frames, s.spin, s.fps, s.orbit_light) == (12, 30.0, 10.0, None)


@pytest.mark.parametrize(
    "text, message, line",
    [
        ("vertx = 'a.cg'", "unknown key 'vertx' at the top level", 2),
        ("[camera]\nfov_y = 3", "unknown key 'fov_y' in [camera]", 3),
        ("size = [512]", "'size' needs 2 numbers", 2),
        ("size = [0, 10]", "positive whole numbers", 2),
        ("[camera]\nfov = 3\neye = 'front'", "must be a number or a list", 4),
        ("[textures]\nd = { filter = 'nearest' }", "needs an 'image'", 3),
        ("[textures]\nd = { image = 'x.png', filter = 'cubic' }", "filter must be one of", 3),
        ("[attributes]\nTEXCOORD1 = 'uv'", "one of position, normal", 3),
        ("[animation]\nframes = 0", "positive whole number", 3),
        ("camera = 3", "'camera' must be a table", 2),
    ],
)
def test_scene_errors(tmp_path, text, message, line):
    with pytest.raises(CgError) as info:
        load_scene(_write(tmp_path, "# a scene\n" + text))
    d = info.value.diagnostics[0]
    assert d.code == "E3100" and message in d.message and d.span.file.endswith("scene.toml")
    assert d.span.line == line


def test_toml_syntax_error_has_its_position(tmp_path):
    with pytest.raises(CgError) as info:
        load_scene(_write(tmp_path, 'mesh = "quad"\nsize = = [1, 2]\n'))
    d = info.value.diagnostics[0]
    assert (d.span.line, d.span.col) == (2, 8) and "TOML syntax" in d.message
    with pytest.raises(CgError) as info:
        load_scene(_write(tmp_path, 'mesh = "quad"\nsize = [1, 2\n'))
    assert info.value.diagnostics[0].span.line == 2  # "at end of document": the last line


def test_missing_scene_file(tmp_path):
    with pytest.raises(CgError, match="cannot read scene file"):
        load_scene(tmp_path / "nope.toml")


def test_overrides_win_and_merge():
    base = Scene(
        uniforms={"kd": (0.5,), "ks": (0.5,)},
        textures={"decal": TextureSpec("a.png", "mipmap")},
        normalize=("lightDir",),
        camera=Camera(eye=(0, 0, 5), rotate_x=15),
    )
    s = base.with_overrides(
        uniforms={"kd": (0.9,)},
        camera={"rotate_y": 30.0, "fov": None},
        normalize=("lightDir", "other"),
        size=None,
        filter="nearest",
    )
    assert s.uniforms == {"kd": (0.9,), "ks": (0.5,)}
    assert s.camera == Camera(eye=(0, 0, 5), rotate_x=15, rotate_y=30.0)
    assert s.normalize == ("lightDir", "other") and s.size == (512, 512)
    assert s.textures["decal"] == TextureSpec("a.png", "nearest")


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_lab_scenes_load_and_name_existing_files(path):
    s = load_scene(path)
    assert Path(s.vertex).is_file() and Path(s.fragment).is_file()
    for tex in s.textures.values():
        assert Path(tex.path).is_file()
    output_kind("out.gif" if s.frames > 1 else "out.png", s.frames)


# ----------------------------------------------------------------------------- animation


def test_spin_and_orbit_frames():
    cam = Camera(rotate_y=10.0)
    fs = list(frames(cam, {"L": (1.0, 0.0, 0.5)}, 4, spin=15.0, orbit_light="L"))
    assert [f.camera.rotate_y for f in fs] == [10.0, 25.0, 40.0, 55.0]
    np.testing.assert_allclose(fs[1].uniforms["L"], (0.0, 1.0, 0.5), atol=1e-12)
    np.testing.assert_allclose(fs[2].uniforms["L"], (-1.0, 0.0, 0.5), atol=1e-12)
    np.testing.assert_allclose(orbit((1.0, 2.0), 90.0), (-2.0, 1.0), atol=1e-12)
    with pytest.raises(CgError, match="orbit light L2: .* with uniform L2=x,y,z") as info:
        list(frames(cam, {}, 2, orbit_light="L2"))
    from cgpy.cli.options import render_error

    assert "--orbit-light L2: set the light's starting direction with --uniform L2=x,y,z" in (
        render_error(info.value)
    )


@pytest.mark.parametrize(
    "path, count, kind",
    [("a.png", 1, "png"), ("a.gif", 5, "gif"), ("f%03d.png", 5, "sequence"), ("a.gif", 1, "gif")],
)
def test_output_kinds(path, count, kind):
    assert output_kind(path, count) == kind


@pytest.mark.parametrize("path, count", [("a.png", 3), ("a.jpg", 1), ("f%03d.gif", 2)])
def test_output_kinds_that_cannot_hold_the_frames(path, count):
    with pytest.raises(CgError) as info:
        output_kind(path, count)
    assert info.value.diagnostics[0].code == "E3005"


# ----------------------------------------------------------------------------- cgpy run


@pytest.fixture
def fake_compile(monkeypatch):
    """cgpy.compile replaced by hand-written GLSL of the lab's task-2 interface."""
    import cgpy.runtime.host.params as params

    calls = []

    def compile_programs(vertex, fragment, vertex_entry="main", fragment_entry="main", **kw):
        calls.append((vertex, fragment, vertex_entry, fragment_entry, kw))
        v, f = progs.lambert_vertex(), progs.lambert_fragment()
        return v, f, []

    monkeypatch.setattr(params, "compile_programs", compile_programs)
    return calls


def _cli(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="cgpy")
    sub = parser.add_subparsers(dest="command")
    run_cmd.add_parser(sub)
    args = parser.parse_args(["run", *argv])
    return args.handler(args)


TASK2_ARGS = ["--state", "modelViewProj=MODELVIEW_PROJECTION",
              "--state", "modelViewIT=MODELVIEW:INVERSE_TRANSPOSE",
              "--uniform", "lightDir=0,0,2", "--normalize", "lightDir"]  # fmt: skip


@pytest.mark.gl
def test_run_pair_writes_a_png(tmp_path, fake_compile, capsys):
    from PIL import Image

    out = tmp_path / "lambert.png"
    rc = _cli(["v.cg", "f.cg", *TASK2_ARGS, "--mesh", "sphere", "--size", "96x64",
               "--clear", "0,1,0", "-o", str(out)])  # fmt: skip
    assert rc == 0, capsys.readouterr().err
    assert fake_compile[0][:2] == ("v.cg", "f.cg")
    img = np.asarray(Image.open(out))
    assert img.shape == (64, 96, 3)
    # light along the view axis: the sphere's centre faces it (white), the corners are clear
    assert tuple(img[32, 48]) == (255, 255, 255)
    assert tuple(img[0, 0]) == (0, 255, 0)
    assert list(tmp_path.iterdir()) == [out]  # no temporary file left behind
    assert "wrote" in capsys.readouterr().out


@pytest.mark.gl
def test_run_scene_animation_gif_and_sequence(tmp_path, fake_compile, capsys):
    from PIL import Image

    scene = _write(tmp_path, """
vertex = "v.cg"
fragment = "f.cg"
mesh = "teapot"
size = [48, 32]
normalize = ["lightDir"]
[state]
modelViewProj = "MODELVIEW_PROJECTION"
modelViewIT = "MODELVIEW:INVERSE_TRANSPOSE"
[uniforms]
lightDir = [1, 0, 1]
[animation]
frames = 4
orbit_light = "lightDir"
""")  # fmt: skip
    gif = tmp_path / "anim.gif"
    assert _cli([str(scene), "-o", str(gif)]) == 0, capsys.readouterr().err
    with Image.open(gif) as im:
        assert im.n_frames == 4 and im.size == (48, 32)
        firsts = []
        for k in range(4):
            im.seek(k)
            firsts.append(np.asarray(im.convert("RGB")).astype(int))
    # the light turns: the frames differ
    assert np.abs(firsts[0] - firsts[2]).sum() > 0
    pattern = str(tmp_path / "f%02d.png")
    assert _cli([str(scene), "--frames", "3", "--spin", "20", "-o", pattern]) == 0
    assert sorted(p.name for p in tmp_path.glob("f*.png")) == ["f00.png", "f01.png", "f02.png"]
    assert fake_compile[0][0] == str(tmp_path / "v.cg")


@pytest.mark.gl
def test_run_reports_user_errors(tmp_path, fake_compile, capsys):
    rc = _cli(["v.cg", "f.cg", "--uniform", "lightDri=1,0,0", "-o", str(tmp_path / "x.png")])
    err = capsys.readouterr().err
    assert rc == 1 and "E3020" in err and "lightDir (float3" in err and "Traceback" not in err
    assert "--uniform lightDri: no uniform of that name" in err  # the runtime's words, as flags
    rc = _cli(["v.cg", "f.cg", *TASK2_ARGS, "--frames", "3", "-o", str(tmp_path / "x.png")])
    assert rc == 1 and "E3005" in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()


@pytest.mark.gl
def test_run_warns_about_unset_uniforms(tmp_path, fake_compile, capsys):
    rc = _cli(["v.cg", "f.cg", "--mesh", "quad", "--size", "8x8", "-o", str(tmp_path / "a.png")])
    err = capsys.readouterr().err
    assert rc == 0 and err.count("W3001") == 3 and "never set" in err


def test_usage_errors_exit_2(tmp_path, capsys):
    assert _cli(["only_one.cg"]) == 2
    assert "SCENE.toml or VERTEX.cg FRAGMENT.cg" in capsys.readouterr().err
    bad_options = (
        ["--size", "512"],
        ["--eye", "1,2"],
        ["--state", "M=MODELVEW"],
        ["--attribute", "TEXCOORD1=uv"],
        ["--uniform", "kd"],
        ["--frames", "0"],
    )
    for bad in bad_options:
        with pytest.raises(SystemExit) as info:
            _cli(["v.cg", "f.cg", *bad])
        assert info.value.code == 2


def test_outputs_are_written_atomically(tmp_path, monkeypatch):
    from cgpy.runtime.assets import images

    img = np.zeros((4, 6, 4), np.uint8)
    img[0] = (255, 0, 0, 255)  # bottom row red
    target = tmp_path / "a.png"
    images.write_png(target, img)
    from PIL import Image

    with Image.open(target) as im:
        assert im.mode == "RGB" and im.getpixel((0, 3)) == (255, 0, 0)  # the bottom row
    before = target.read_bytes()

    def broken(image, alpha=False):  # the disk fills after the first piece
        yield b"half a PNG"
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(images, "png_chunks", broken)
    with pytest.raises(CgError, match="No space left"):
        images.write_png(target, np.ones((4, 6, 4), np.uint8))
    assert target.read_bytes() == before and sorted(tmp_path.iterdir()) == [target]
    with pytest.raises(CgError, match="does not exist"):
        images.write_png(tmp_path / "no" / "b.png", img)
