"""Reliability of the command line (issue 10): bad options, files and sizes get a cgpy message
and a non-zero exit, never a traceback, and nothing the user had is overwritten; output files
get the mode a plain ``open()`` would give them."""

from __future__ import annotations

import os
import stat
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import pytest

from cgpy.cli.main import main
from cgpy.core.diagnostics import CgError
from cgpy.core.files import write_file
from cgpy.runtime.assets.meshes import load_obj
from cgpy.runtime.cpu import memory

ROOT = Path(__file__).resolve().parents[1]

VERTEX = """\
uniform float3 lightDir;
void main(float4 p : POSITION, out float4 clip : POSITION, out float4 col : COLOR0)
{ clip = float4(p.xy * 2.0, 0.0, 1.0); col = float4(lightDir, 1); }
"""
FRAGMENT = "float4 main(float4 c : COLOR0) : COLOR { return c; }\n"
TEXTURED = "float4 main(float4 c : COLOR0, uniform sampler2D decal) : COLOR"
TEXTURED += " { return tex2D(decal, c.xy); }\n"
OLD = b"the user's old file\n"


def cgpy(*args: str, cwd: Path, env: dict[str, str] | None = None, umask: int | None = None):
    full = {**os.environ, **(env or {})}
    full["PYTHONPATH"] = str(ROOT) + os.pathsep + full.get("PYTHONPATH", "")
    full.pop("CGPY_DEBUG", None)
    return subprocess.run(
        [sys.executable, "-m", "cgpy.cli.main", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        env=full,
        preexec_fn=None if umask is None else (lambda: os.umask(umask)),
    )


def run_main(capsys, *args: str) -> tuple[int, str]:
    code = main(list(args))
    return code, capsys.readouterr().err


@pytest.fixture
def pair(tmp_path: Path, monkeypatch) -> Path:
    (tmp_path / "v.cg").write_text(VERTEX)
    (tmp_path / "f.cg").write_text(FRAGMENT)
    (tmp_path / "t.cg").write_text(TEXTURED)
    (tmp_path / "out.png").write_bytes(OLD)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def unchanged(path: Path) -> bool:
    return path.read_bytes() == OLD


# ----------------------------------------------------------------------------- camera


@pytest.mark.parametrize(
    "options, message",
    [
        (["--fov", "0"], "--fov 0: the field of view must be between 0 and 180"),
        (["--fov", "180"], "--fov 180: the field of view"),
        (["--near", "0", "--far", "0"], "--near 0: the near plane must be in front"),
        (["--near", "5", "--far", "2"], "--far 2: the far plane must be farther than the near"),
        (["--fov", "nan"], "--fov nan: not a finite number"),
        (["--eye", "0,0,0"], "--eye 0,0,0: the eye is on the centre"),
    ],
)
def test_camera_ranges(pair: Path, capsys, options: list[str], message: str):
    code, err = run_main(capsys, "run", "v.cg", "f.cg", "--backend", "numpy", *options,
                         "-o", "out.png")  # fmt: skip
    assert code == 2 and message in err and "Traceback" not in err
    assert unchanged(pair / "out.png")


def test_camera_ranges_in_a_scene_file(pair: Path, capsys):
    (pair / "s.toml").write_text(
        'vertex = "v.cg"\nfragment = "f.cg"\nmesh = "quad"\n\n[camera]\nnear = 0.0\n'
    )
    code, err = run_main(capsys, "run", "s.toml", "-o", "out.png")
    assert code == 1
    assert "s.toml:6:1: error E3100: camera.near = 0: the near plane" in err
    assert unchanged(pair / "out.png")


# ----------------------------------------------------------------------------- images and sizes


def huge_png(path: Path, width: int, height: int) -> None:
    """A PNG header claiming ``width`` x ``height`` with no pixel data (cheap to make)."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        crc = zlib.crc32(kind + data) & 0xFFFFFFFF
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    path.write_bytes(
        b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b""))
        + chunk(b"IEND", b"")
    )  # fmt: skip


def test_a_16k_texture_is_refused_with_the_way_to_raise_the_limit(pair: Path, capsys, monkeypatch):
    # Pillow's DecompressionBombError used to come out as an internal error
    huge_png(pair / "big.png", 16384, 16384)
    monkeypatch.delenv("CGPY_MAX_IMAGE_PIXELS", raising=False)
    args = ("run", "v.cg", "t.cg", "--mesh", "quad", "--size", "8x8", "--backend", "numpy",
            "--texture", "decal=big.png", "-o", "out.png")  # fmt: skip
    code, err = run_main(capsys, *args)
    assert code == 1 and "error E3008: texture image 'big.png' is 16384x16384" in err
    assert "1,024 MiB" in err and "CGPY_MAX_IMAGE_PIXELS" in err
    assert unchanged(pair / "out.png")
    # with the limit lifted the same file is read, and turns out to be truncated
    monkeypatch.setenv("CGPY_MAX_IMAGE_PIXELS", "0")
    code, err = run_main(capsys, *args)
    assert code == 1 and "E3002" in err and "E3008" not in err


def test_a_bad_image_limit_setting(pair: Path, capsys, monkeypatch):
    huge_png(pair / "big.png", 64, 64)
    monkeypatch.setenv("CGPY_MAX_IMAGE_PIXELS", "lots")
    args = ("run", "v.cg", "t.cg", "--mesh", "quad", "--size", "8x8", "--backend", "numpy",
            "--texture", "decal=big.png", "-o", "out.png")  # fmt: skip
    code, err = run_main(capsys, *args)
    assert code == 1 and "CGPY_MAX_IMAGE_PIXELS='lots'" in err


def test_a_numpy_frame_too_large_for_memory_is_refused_up_front(pair: Path, capsys, monkeypatch):
    monkeypatch.setattr(memory, "available_bytes", lambda: 8 * 10**9)
    code, err = run_main(capsys, "run", "v.cg", "f.cg", "--mesh", "quad", "--size",
                         "16384x16384", "--backend", "numpy", "-o", "out.png")  # fmt: skip
    assert code == 1
    assert "error E3007: a 16384x16384 frame needs about 53.7 GB" in err
    assert "8.0 GB of memory is available" in err
    assert unchanged(pair / "out.png")


def test_frame_memory_estimate():
    assert memory.frame_problem(512, 512, available=10**9) is None
    problem = memory.frame_problem(4096, 4096, available=10**9)
    assert problem is not None and "3.4 GB" in problem.diagnostics[0].message


# ----------------------------------------------------------------------------- OBJ files


@pytest.mark.parametrize(
    "text, where, count",
    [
        ("v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n", ":2:", "has 2"),  # mixed: used to be ValueError
        ("v 0 0\nv 1 0\nv 0 1\nf 1 2 3\n", ":1:", "has 2"),  # 2-coordinate: used to be taken
        ("v 0 0 0 1 1\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", ":1:", "has 5"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 1\nf 1//1 2//1 3//1\n", ":4:", "has 2"),
    ],
)
def test_obj_vertices_with_the_wrong_count_of_numbers(tmp_path: Path, text, where, count):
    path = tmp_path / "bad.obj"
    path.write_text(text)
    with pytest.raises(CgError) as info:
        load_obj(path)
    d = info.value.diagnostics[0]
    assert d.code == "E3002" and f"bad.obj{where}" in d.message and count in d.message


def test_obj_with_mixed_vertices_through_the_cli(pair: Path, capsys):
    (pair / "mixed.obj").write_text("v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n")
    code, err = run_main(capsys, "run", "v.cg", "f.cg", "--mesh", "mixed.obj", "--size", "8x8",
                         "--backend", "numpy", "-o", "out.png")  # fmt: skip
    assert code == 1 and "mixed.obj:2: a vertex has x y z" in err
    assert unchanged(pair / "out.png")


# ----------------------------------------------------------------------------- output paths


@pytest.mark.parametrize(
    "target, message",
    [
        ("/proc/x.glsl", "cannot write '/proc/x.glsl': no new file can be made in '/proc'"),
        ("afile/x.glsl", "cannot write 'afile/x.glsl': 'afile' is not a directory"),
        ("afile/deeper/x.glsl", "cannot write 'afile/deeper/x.glsl': 'afile' is not a directory"),
        ("adir", "cannot write 'adir': it is a directory"),
    ],
)
def test_compile_output_problems(pair: Path, capsys, target: str, message: str):
    (pair / "afile").write_bytes(OLD)
    (pair / "adir").mkdir()
    (pair / "adir" / "keep").write_bytes(OLD)
    code, err = run_main(capsys, "compile", "f.cg", "-o", target)
    assert code == 1 and f"error E3004: {message}" in err and "Traceback" not in err
    assert unchanged(pair / "afile") and unchanged(pair / "adir" / "keep")
    assert sorted(p.name for p in pair.iterdir() if p.name.startswith(".")) == []


def test_run_output_onto_a_directory(pair: Path, capsys):
    (pair / "adir.png").mkdir()
    code, err = run_main(capsys, "run", "v.cg", "f.cg", "--mesh", "quad", "--size", "8x8",
                         "--backend", "numpy", "-o", "adir.png")  # fmt: skip
    assert code == 1 and "E3004: cannot write 'adir.png': it is a directory" in err


# ----------------------------------------------------------------------------- NumPy warnings


def test_non_finite_uniforms_give_no_raw_numpy_warning(pair: Path):
    args = ("run", "v.cg", "f.cg", "--mesh", "quad", "--size", "8x8", "--backend", "numpy")
    done = cgpy(*args, "--uniform", "lightDir=inf,0,0", "-o", "a.png", cwd=pair)
    assert done.returncode == 0, done.stderr
    assert "RuntimeWarning" not in done.stderr and "Warning:" not in done.stderr
    done = cgpy(*args, "--uniform", "lightDir=inf,0,0", "--normalize", "lightDir",
                "-o", "b.png", cwd=pair)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "RuntimeWarning" not in done.stderr
    assert "warning W3004: --normalize lightDir: (inf, 0, 0) is not finite" in done.stderr
    done = cgpy(*args, "--uniform", "lightDir=1e300,1e300,0", "--normalize", "lightDir",
                "-o", "c.png", cwd=pair)  # fmt: skip
    assert done.returncode == 0 and "Warning" not in done.stderr, done.stderr


def test_a_python_warning_is_one_cgpy_line(tmp_path: Path):
    # main() installs the hook; a NumPy warning afterwards is one line, without source excerpt
    code = (
        "from cgpy.cli.main import main\ntry:\n    main(['--version'])\nexcept SystemExit:\n"
        "    pass\nimport numpy as np\nnp.float32(1) / np.float32(0)\n"
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    env.pop("CGPY_DEBUG", None)
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("cgpy: warning: RuntimeWarning: divide by zero")


# ----------------------------------------------------------------------------- file modes


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_outputs_get_the_mode_open_would_give(tmp_path: Path, umask: int, mode: int):
    old = os.umask(umask)
    try:
        write_file(tmp_path / "x.glsl", "text")
        with open(tmp_path / "plain", "w") as f:  # what a plain open() gives, for comparison
            f.write("text")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "x.glsl").stat().st_mode) == mode
    assert stat.S_IMODE((tmp_path / "plain").stat().st_mode) == mode


def test_replacing_a_file_keeps_its_mode_as_open_does(tmp_path: Path):
    target = tmp_path / "x.glsl"
    target.write_text("old")
    target.chmod(0o640)
    write_file(target, "new")
    assert target.read_text() == "new" and stat.S_IMODE(target.stat().st_mode) == 0o640


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o027, 0o640)])
def test_cli_outputs_follow_the_umask(pair: Path, umask: int, mode: int):
    done = cgpy("compile", "f.cg", "-o", "f.glsl", cwd=pair, umask=umask)
    assert done.returncode == 0, done.stderr
    done = cgpy("run", "v.cg", "f.cg", "--mesh", "quad", "--size", "8x8", "--backend", "numpy",
                "-o", "new.png", cwd=pair, umask=umask)  # fmt: skip
    assert done.returncode == 0, done.stderr
    for name in ("f.glsl", "new.png"):
        assert stat.S_IMODE((pair / name).stat().st_mode) == mode, name


# ----------------------------------------------------------------------------- semantic-less pair

V2F = "struct V2F { float4 pos : POSITION; float2 uv; float4 tint; };\n"


def test_a_pair_sharing_a_struct_without_semantics_links(pair: Path):
    # libretro's pattern: the fragment input repeats the vertex output struct, POSITION and all;
    # both sides bind uv and tint to TEXCOORD0 and TEXCOORD1, as cgc's ARB profiles do
    (pair / "sv.cg").write_text(
        V2F + "V2F main(float4 p : POSITION) { V2F o; o.pos = float4(p.xy * 2.0, 0.0, 1.0);\n"
        "  o.uv = float2(0.25, 0.5); o.tint = float4(0, 0, 1, 1); return o; }\n"
    )
    (pair / "sf.cg").write_text(
        V2F + "float4 main(V2F i) : COLOR { return float4(i.uv, 0, 1) + i.tint * 0.5; }\n"
    )
    done = cgpy("run", "sv.cg", "sf.cg", "--mesh", "quad", "--size", "4x4", "--backend", "numpy",
                "-o", "s.png", cwd=pair)  # fmt: skip
    assert done.returncode == 0, done.stderr
    import numpy as np
    from PIL import Image

    rgb = np.asarray(Image.open(pair / "s.png").convert("RGB")).reshape(-1, 3)
    assert {tuple(int(v) for v in px) for px in rgb} == {(64, 128, 128)}
