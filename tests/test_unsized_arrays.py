"""Unsized array parameters (``float a[]``, sema/unsized.py): each call gets a copy of the
function sized by its argument, ``a.length`` a constant.  The verdicts are cgc 3.1's
(``cgc -profile glslf``, recorded from real runs; the ``cgc`` tests ask again); accepted
programs must give GLSL that glslangValidator takes, and the NumPy backend the value that
cgc's own output folds to or computes."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import cgpy
from cgpy.backends.numpy.backend import load
from cgpy.core.diagnostics import CgError
from tests.cgc_oracle import find_cgc, run_cgc_text

SUM = "float sum(float a[], int n) { float s = 0; for (int i = 0; i < n; i++) s += a[i];"
SUM += " return s; }\n"
#: (id, source, cgc accepts, cgpy's code where it rejects, the value of COLOR0.x at uv=(.25,.5)
#: with w = (1, 2, 3))
CASES = [
    ("two-sizes", SUM + "float4 main(float2 uv : TEXCOORD0, uniform float w[3]) : COLOR"
     " { float b[2] = {uv.x, uv.y}; return sum(w, 3) + sum(b, 2); }", True, None, 6.75),
    ("length", "float len(float a[]) { return a.length; }\nfloat4 main(float2 uv : TEXCOORD0)"
     " : COLOR { float b[2] = {uv.x, uv.y}; float c[4] = {1, 2, 3, 4};"
     " return len(b) + len(c); }", True, None, 6.0),  # cgc folds it to 6
    ("through-another", "float first(float a[]) { return a[0] + a.length; }\n"
     "float twice(float a[]) { return 2 * first(a); }\nfloat4 main(float2 uv : TEXCOORD0,"
     " uniform float w[3]) : COLOR { return twice(w); }", True, None, 8.0),
    ("inner-dimension", "float f(float a[][2]) { return a[0][1] + a.length; }\n"
     "float4 main(float2 uv : TEXCOORD0) : COLOR { float b[3][2]; b[0][1] = uv.x;"
     " return f(b); }", True, None, 3.25),
    # a local sized by its initialiser, with a second dimension (each `[]` kept: the parser
    # once dropped the empty one and read `float a[2]`)
    ("local-sized-by-its-list", "float4 main(float2 uv : TEXCOORD0) : COLOR"
     " { float a[][2] = {{1, 2}, {3, 4}, {5, 6}}; return a[2][1] + a.length; }", True, None,
     9.0),  # cgc folds it to 9
    ("on-the-entry", "float4 main(float2 uv : TEXCOORD0, uniform float4 w[]) : COLOR"
     " { return w[1]; }", False, "E1302", None),  # C1308
    ("out-parameter", "void f(out float a[]) { a[0] = 1; }\nfloat4 main(float2 uv : TEXCOORD0)"
     " : COLOR { float b[2]; f(b); return b[0]; }", False, "E1024", None),  # C1113
]  # fmt: skip


@pytest.mark.parametrize("case", CASES, ids=lambda c: c[0])
def test_unsized_parameters(case, tmp_path: Path) -> None:
    _, source, accepts, code, value = case
    if not accepts:
        with pytest.raises(CgError) as e:
            cgpy.compile(source, stage="fragment")
        assert next(d for d in e.value.diagnostics if d.is_error).code == code
        return
    prog = cgpy.compile(source, stage="fragment")
    assert "[]" not in prog.glsl, prog.glsl
    tool = shutil.which("glslangValidator")
    if tool is not None:
        path = tmp_path / "f.frag"
        path.write_text(prog.glsl)
        r = subprocess.run([tool, str(path)], capture_output=True, text=True)
        assert r.returncode == 0, r.stdout + prog.glsl
    runner = load(prog.ir)
    uniforms = {"w": np.array([1.0, 2.0, 3.0])} if prog.uniform("w") is not None else {}
    tc = np.tile([[0.25, 0.5, 0.0, 1.0]], (4, 1))
    out = runner.run_fragment({"TEXCOORD0": tc}, uniforms)["COLOR0"]
    assert out[0, 0] == pytest.approx(value)


@pytest.mark.cgc
@pytest.mark.parametrize("case", CASES, ids=lambda c: c[0])
def test_recorded_verdicts_are_cgcs(case) -> None:
    if find_cgc() is None:
        pytest.skip("cgc (NVIDIA Cg Toolkit) is not installed")
    _, source, accepts, _, _ = case
    assert run_cgc_text(source, "glslf").accepted == accepts
