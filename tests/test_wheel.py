"""The built wheel carries the grammar and works on its own, in a fresh virtual environment."""

from __future__ import annotations

import os
import subprocess
import sys
import venv
import zipfile
from pathlib import Path

import pytest
from project_paths import ROOT

pytestmark = pytest.mark.slow

PROGRAM = "float4 main(float4 c : COLOR0) : COLOR { return c.bgra; }\n"


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("dist")
    try:
        subprocess.run(
            [sys.executable, "-m", "build", "--wheel", "--no-isolation", "--outdir", str(out)],
            cwd=ROOT,
            check=True,
            capture_output=True,
            text=True,
        )
    except subprocess.CalledProcessError as e:
        pytest.fail(f"building the wheel failed:\n{e.stdout}\n{e.stderr}")
    (whl,) = out.glob("cgpy-*.whl")
    return whl


def test_wheel_ships_the_grammar(wheel: Path):
    names = zipfile.ZipFile(wheel).namelist()
    assert "cgpy/grammar/cg.lark" in names
    assert "cgpy/oracle/cg_host.c" in names  # the Cg-runtime oracle's C host, built on demand
    assert "cgpy/oracle/cg_gl_io.h" in names  # its GL input and output, shared with cg_effect.c
    for asset in ("template.html", "page.js", "chain.js", "page.css"):  # cgpy export's web page
        assert f"cgpy/formats/html/{asset}" in names
    assert not any(n.startswith("tests/") for n in names)


def test_wheel_installs_and_compiles_in_a_fresh_venv(wheel: Path, tmp_path: Path):
    env_dir = tmp_path / "venv"
    # system site packages supply the dependencies (no network needed); cgpy itself comes only
    # from the wheel, and the source tree is not on the path
    venv.create(env_dir, with_pip=True, system_site_packages=True)
    py = env_dir / "bin" / "python"
    # a PYTHONPATH naming a source tree (a developer's shell, the GPU recipe) would win over
    # the venv's site-packages: the venv sees none
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    subprocess.run(
        [str(py), "-m", "pip", "install", "-q", "--no-deps", "--force-reinstall", str(wheel)],
        check=True,
        capture_output=True,
        env=env,
    )
    src = tmp_path / "swap.cg"
    src.write_text(PROGRAM)
    where = subprocess.run(
        [str(py), "-c", "import cgpy, pathlib; print(pathlib.Path(cgpy.__file__).parent)"],
        cwd=tmp_path,
        check=True,
        capture_output=True,
        text=True,
        env=env,
    ).stdout.strip()
    assert Path(where).is_relative_to(env_dir), where
    cli = env_dir / "bin" / "cgpy"
    done = subprocess.run(
        [str(cli), "compile", str(src)], cwd=tmp_path, capture_output=True, text=True, env=env
    )
    assert done.returncode == 0, done.stderr
    assert "#version 330" in done.stdout and ".zyxw" in done.stdout
