"""``cgpy compile A.cg B.cg ... --out-dir DIR``: many programs in one process, one report,
every good program written even where another fails, a failure overwriting nothing."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from cgpy.cli.batch import expand_inputs, output_stems

GOOD = "float4 main(float4 c : COLOR0) : COLOR { return c * 0.5; }\n"
BAD = "float4 main(float4 c : COLOR0) : COLOR\n{\n    return c * gain;\n}\n"
VERTEX = (
    "void main(float4 p : POSITION, uniform float4x4 mvp, out float4 o : POSITION)\n"
    "{ o = mul(mvp, p); }\n"
)


def cgpy(*args: str, cwd: Path, stdin: str | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "cgpy.cli.main", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        input=stdin,
    )


def test_several_files_one_failing(tmp_path: Path):
    (tmp_path / "a.cg").write_text(GOOD)
    (tmp_path / "bad.cg").write_text(BAD)
    (tmp_path / "v.cg").write_text(VERTEX)
    out = tmp_path / "out"
    out.mkdir()
    (out / "bad.frag").write_text("precious")
    done = cgpy("compile", "a.cg", "bad.cg", "v.cg", "--out-dir", "out", cwd=tmp_path)
    assert done.returncode == 1
    assert "bad.cg:3:16: error E1001: undeclared identifier 'gain'" in done.stderr
    assert "compiled 2 of 3 programs; 1 failed" in done.stderr
    assert "Traceback" not in done.stderr
    assert sorted(p.name for p in out.iterdir()) == ["a.frag", "bad.frag", "v.vert"]
    assert (out / "a.frag").read_text().startswith("#version 330")
    assert "gl_Position" in (out / "v.vert").read_text()
    assert (out / "bad.frag").read_text() == "precious"  # a failure overwrites nothing


def test_all_good_is_silent_and_exit_0(tmp_path: Path):
    (tmp_path / "a.cg").write_text(GOOD)
    (tmp_path / "b.cg").write_text(GOOD)
    done = cgpy("compile", "a.cg", "b.cg", "--out-dir", "o", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stderr == "" and done.stdout == ""
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["a.frag", "b.frag"]
    es = cgpy("compile", "a.cg", "b.cg", "--out-dir", "es", "--target", "glsl-es", cwd=tmp_path)
    assert es.returncode == 0, es.stderr
    assert (tmp_path / "es" / "b.frag").read_text().startswith("#version 300 es")


def test_list_on_stdin_and_shared_names(tmp_path: Path):
    (tmp_path / "x").mkdir()
    (tmp_path / "a.cg").write_text(GOOD)
    (tmp_path / "x" / "a.cg").write_text(VERTEX)
    (tmp_path / "p.q.cg").write_text(GOOD)
    done = cgpy("compile", "-", "--out-dir", "o", cwd=tmp_path, stdin="a.cg\n\nx/a.cg\np.q.cg\n")
    assert done.returncode == 0, done.stderr
    files = sorted(str(p.relative_to(tmp_path / "o")) for p in (tmp_path / "o").rglob("*.*"))
    assert files == ["a.frag", "p.q.frag", "x/a.vert"]


def test_same_file_twice_is_compiled_once(tmp_path: Path):
    (tmp_path / "a.cg").write_text(GOOD)
    done = cgpy("compile", "a.cg", "./a.cg", "--out-dir", "o", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert [p.name for p in (tmp_path / "o").iterdir()] == ["a.frag"]


def test_batch_respects_options(tmp_path: Path):
    (tmp_path / "inc").mkdir()
    (tmp_path / "inc" / "k.h").write_text("#define K 0.25\n")
    src = '#include "k.h"\nfloat4 shade(float4 c : COLOR0) : COLOR { return c * K * SCALE; }\n'
    (tmp_path / "a.cg").write_text(src)
    (tmp_path / "b.cg").write_text(src)
    done = cgpy(
        "compile", "a.cg", "b.cg", "--out-dir", "o", "--entry", "shade", "--stage", "fragment",
        "-I", "inc", "-D", "SCALE=3.0", "--target", "numpy", cwd=tmp_path,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["a.py", "b.py"]
    no_d = cgpy("compile", "a.cg", "b.cg", "--out-dir", "o2", "--entry", "shade", "-I", "inc",
                cwd=tmp_path)  # fmt: skip
    assert no_d.returncode == 1 and "undeclared identifier 'SCALE'" in no_d.stderr
    assert "compiled 0 of 2 programs" in no_d.stderr


def test_missing_file_in_a_batch(tmp_path: Path):
    (tmp_path / "a.cg").write_text(GOOD)
    done = cgpy("compile", "nope.cg", "a.cg", "--out-dir", "o", cwd=tmp_path)
    assert done.returncode == 1 and "no such file: nope.cg" in done.stderr
    assert (tmp_path / "o" / "a.frag").is_file()


def test_usage_errors(tmp_path: Path):
    (tmp_path / "a.cg").write_text(GOOD)
    assert cgpy("compile", "a.cg", "a.cg", cwd=tmp_path).returncode == 2  # no --out-dir
    both = cgpy("compile", "a.cg", "b.cg", "-o", "x", "--out-dir", "o", cwd=tmp_path)
    assert both.returncode == 2 and "--out-dir" in both.stderr
    empty = cgpy("compile", "-", "--out-dir", "o", cwd=tmp_path, stdin="\n")
    assert empty.returncode == 2 and "empty" in empty.stderr


def test_expand_inputs_and_names():
    listed = expand_inputs(["a.cg", "-", "a.cg"], ["b.cg\n", "  \n", "c.cg"])
    assert listed == ["a.cg", "b.cg", "c.cg"]
    assert output_stems(["d/a.cg", "e/b.x.cg"]) == {"d/a.cg": Path("a"), "e/b.x.cg": Path("b.x")}
    shared = output_stems(["r/d/a.cg", "r/e/a.cg"])
    assert shared == {"r/d/a.cg": Path("d/a"), "r/e/a.cg": Path("e/a")}


def test_an_output_that_cannot_be_written(tmp_path: Path):
    (tmp_path / "a.cg").write_text(GOOD)
    (tmp_path / "b.cg").write_text(GOOD)
    (tmp_path / "o").mkdir()
    (tmp_path / "o" / "a.frag").mkdir()  # a folder where a's output would go
    done = cgpy("compile", "a.cg", "b.cg", "--out-dir", "o", cwd=tmp_path)
    assert done.returncode == 1 and "E3004" in done.stderr and "Traceback" not in done.stderr
    assert "compiled 1 of 2 programs; 1 failed" in done.stderr
    assert (tmp_path / "o" / "b.frag").read_text().startswith("#version 330")
