"""Samplers copied into locals, globals, struct members and return values (sema/samplers.py).

Each case is a small fragment program with cgc 3.1's verdicts, recorded from real runs of
``cgc -profile glslf`` and ``cgc -profile arbfp1``: cgc's GLSL profile takes every one of
them (where it cannot resolve the copy it writes a sampler variable that no GLSL compiler
takes), its assembly profile fails with C5208 where no single uniform is found.  cgpy
follows the assembly profile's rule: it accepts and translates what resolves (GLSL valid per
glslangValidator, every sampler read spelled as its uniform), and rejects the rest with
E1300 on the line of the read.  The tests marked ``cgc`` ask cgc again; the ``gl`` tests draw
the copies with both runners and compare them with the same program written without copies.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from helpers.scene_pair import first_frames

import cgpy
from cgpy.core.diagnostics import CgError
from tests.cgc_oracle import find_cgc, run_cgc_text

HEAD = "float4 main(float2 uv : TEXCOORD0, uniform sampler2D a, uniform sampler2D b) : COLOR\n"
STRUCT = "struct S { float2 size; sampler2D tex; };\n"


@dataclass(frozen=True)
class Case:
    id: str
    source: str
    #: cgpy's verdict; where False, its E1300 is on ``error_line`` (where arbfp1's C5208 is)
    resolves: bool
    error_line: int | None = None
    #: uniforms the GLSL reads (each texture() call's sampler), in order
    reads: tuple[str, ...] = ()
    #: arbfp1's verdict where it differs from cgpy's (glslf accepts every case)
    asm: bool | None = None


CASES = [
    Case("local", HEAD + "{ sampler2D t = a; return tex2D(t, uv); }", True, reads=("a",)),
    Case("local-reassigned", HEAD + "{ sampler2D t = a; t = b; return tex2D(t, uv); }", True,
         reads=("b",)),  # fmt: skip
    Case("const-local-of-member", STRUCT + "float4 main(float2 uv : TEXCOORD0, uniform S IN)"
         " : COLOR\n{ const sampler2D t = IN.tex; return tex2D(t, uv * IN.size); }", True,
         reads=("IN_tex",)),  # fmt: skip
    Case("constant-branch", HEAD + "{ sampler2D t = a;\n if (1 > 0) t = b;\n"
         " return tex2D(t, uv); }", True, reads=("b",)),  # fmt: skip
    Case("same-on-both-branches", HEAD + "{ sampler2D t;\n if (uv.x > 0.5) t = a; else t = a;\n"
         " return tex2D(t, uv); }", True, reads=("a",), asm=False),  # fmt: skip
    Case("global-assigned-by-main", "sampler2D g;\nfloat4 f(float2 uv) { return tex2D(g, uv); }\n"
         + HEAD + "{ g = b; return f(uv); }", True, reads=("b",)),  # fmt: skip
    Case("struct-global-assigned", STRUCT + "S G;\nfloat4 f(float2 uv) { return tex2D(G.tex, uv"
         " * G.size); }\nfloat4 main(float2 uv : TEXCOORD0, uniform S IN) : COLOR"
         " { G = IN; return f(uv); }", True, reads=("IN_tex",)),  # fmt: skip
    Case("static-struct-global", STRUCT + "static S G;\nfloat4 f(float2 uv) { return tex2D(G.tex,"
         " uv); }\nfloat4 main(float2 uv : TEXCOORD0, uniform S IN) : COLOR"
         " { G = IN; return f(uv); }", True, reads=("IN_tex",)),  # fmt: skip
    Case("static-global", "static sampler2D g;\n" + HEAD + "{ g = a; return tex2D(g, uv); }",
         True, reads=("a",)),  # fmt: skip
    Case("struct-parameter", STRUCT + "float4 f(S s, float2 uv) { return tex2D(s.tex, uv); }\n"
         "float4 main(float2 uv : TEXCOORD0, uniform S A, uniform S B) : COLOR\n"
         "{ return f(A, uv) + f(B, uv * A.size); }", True, reads=("A_tex", "B_tex")),
    Case("struct-local", STRUCT + "float4 main(float2 uv : TEXCOORD0, uniform S IN) : COLOR\n"
         "{ S c = IN; c.size *= 2; return tex2D(c.tex, uv * c.size); }", True,
         reads=("IN_tex",)),  # fmt: skip
    Case("struct-member-assigned", STRUCT + "float4 main(float2 uv : TEXCOORD0, uniform S IN,"
         " uniform sampler2D b) : COLOR\n{ S c = IN; c.tex = b; return tex2D(c.tex, uv); }",
         True, reads=("b",)),  # fmt: skip
    Case("returned", "sampler2D pick(sampler2D x) { return x; }\n" + HEAD
         + "{ return tex2D(pick(b), uv); }", True, reads=("b",)),  # fmt: skip
    Case("out-parameter", "void pick(sampler2D x, out sampler2D o) { o = x; }\n" + HEAD
         + "{ sampler2D t; pick(b, t); return tex2D(t, uv); }", True, reads=("b",)),
    Case("parameter-copied", "float4 f(sampler2D x, float2 uv) { sampler2D y = x;"
         " return tex2D(y, uv); }\n" + HEAD + "{ return f(a, uv) + f(b, uv); }", True,
         reads=("a", "b")),  # fmt: skip
    # chosen at run time: cgc's glslf writes `sampler2D _t; _t = _a1; if (...) _t = _b1;`
    Case("run-time-branch", HEAD + "{ sampler2D t = a;\n if (uv.x > 0.5) t = b;\n"
         " return tex2D(t, uv); }", False, 4),  # fmt: skip
    Case("run-time-select", HEAD + "{\n return tex2D(uv.x > 0.5 ? a : b, uv); }", False, 3),
    Case("run-time-return", "sampler2D pick(sampler2D x, sampler2D y, float c)"
         " { if (c > 0) return x; return y; }\n" + HEAD + "{\n return tex2D(pick(a, b, uv.x),"
         " uv); }", False, 4),  # fmt: skip
    Case("never-assigned", HEAD + "{ sampler2D t;\n return tex2D(t, uv); }", False, 3),
]


def _glsl_reads(glsl: str) -> list[str]:
    return re.findall(r"texture\((\w+)", glsl)


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.id)
def test_cgpy_resolves_what_arbfp1_resolves(case: Case, tmp_path: Path) -> None:
    if not case.resolves:
        with pytest.raises(CgError) as e:
            cgpy.compile(case.source, stage="fragment")
        first = next(d for d in e.value.diagnostics if d.is_error)
        assert first.code == "E1300" and first.span is not None
        assert first.span.line == case.error_line, first.render()
        return
    prog = cgpy.compile(case.source, stage="fragment")
    glsl = prog.glsl
    assert _glsl_reads(glsl) == list(case.reads), glsl
    # no sampler left anywhere but in uniform declarations and function parameters
    assert not re.search(r"^\s+sampler\w*\s", glsl, re.M), glsl
    tool = shutil.which("glslangValidator")
    if tool is not None:
        path = tmp_path / "f.frag"
        path.write_text(glsl)
        r = subprocess.run([tool, str(path)], capture_output=True, text=True)
        assert r.returncode == 0, r.stdout + glsl
    # the NumPy backend's source builds from the same resolved program
    assert prog.numpy_source


def test_a_function_gets_one_copy_per_sampler_set() -> None:
    case = next(c for c in CASES if c.id == "struct-parameter")
    prog = cgpy.compile(case.source, stage="fragment")
    names = [f.unique_name for f in prog.ir.functions]
    assert names[-1] == "main" and len(names) == 3 and "f" not in names
    # the same call twice shares its copy
    twice = case.source.replace("f(B, uv * A.size)", "f(A, uv * A.size)")
    assert len(cgpy.compile(twice, stage="fragment").ir.functions) == 2


def test_a_program_without_copies_is_left_as_it_was() -> None:
    from cgpy.sema.samplers import needs_resolution

    src = "float4 f(sampler2D x, float2 uv) { return tex2D(x, uv); }\n" + HEAD
    src += "{ return f(a, uv); }"
    prog = cgpy.compile(src, stage="fragment")
    assert not needs_resolution(prog.ir)
    assert "vec4 f(sampler2D x, vec2 uv)" in prog.glsl


#: sampler globals that resolution replaces or keeps, with what NVIDIA's Cg runtime 3.1 reports
#: for each (``cgCreateProgram`` in arbfp1 and glslf, then ``cgGetFirstParameter`` over
#: CG_PROGRAM and CG_GLOBAL, ``cgIsParameterReferenced``): a global every read of which was
#: traced to a parameter is listed like a global nothing uses (CG_GLOBAL, not referenced, no
#: resource), and cgc's glslf declares neither; cgpy leaves both out of the program's
#: parameters (those it reports are the referenced ones)
REPLACED_GLOBALS = [
    # RetroArch's `s0_global = s0` (libretro common-shaders: 11 files); runtime: s0_global
    # referenced 0
    ("sampler2D s0_global;\nfloat4 main(float2 uv : TEXCOORD0, uniform sampler2D s0 : "
     "TEXUNIT0) : COLOR\n{ s0_global = s0; return tex2D(s0_global, uv); }",
     ["uv", "s0", "return"], ["s0"]),
    # the same, read in a function the entry calls (the global-assigned-by-main case)
    ("sampler2D g;\nfloat4 f(float2 uv) { return tex2D(g, uv); }\nfloat4 main(float2 uv : "
     "TEXCOORD0, uniform sampler2D b) : COLOR\n{ g = b; return f(uv); }",
     ["uv", "b", "return"], ["b"]),
    # a struct global the entry assigns: runtime: G, G.size and G.tex referenced 0 (cgpy keeps
    # G.size, read through G; its sampler member goes)
    (STRUCT + "S G;\nfloat4 f(float2 uv) { return tex2D(G.tex, uv * G.size); }\n"
     "float4 main(float2 uv : TEXCOORD0, uniform S IN) : COLOR { G = IN; return f(uv); }",
     ["uv", "IN.size", "IN.tex", "return", "G.size"], ["IN_tex"]),
    # read before it is assigned: runtime: g referenced 1, on texture unit 0; cgc's glslf
    # declares it: it stays
    ("sampler2D g;\nfloat4 main(float2 uv : TEXCOORD0, uniform sampler2D a) : COLOR\n"
     "{ float4 c = tex2D(g, uv); g = a; return c + tex2D(g, uv); }",
     ["uv", "a", "return", "g"], ["a", "g"]),
]  # fmt: skip


@pytest.mark.parametrize(("source", "parameters", "samplers"), REPLACED_GLOBALS,
                         ids=["s0_global", "read-in-a-callee", "struct-member", "read-first"])
def test_a_sampler_global_resolution_replaced_is_no_parameter(
    source: str, parameters: list[str], samplers: list[str]
) -> None:  # fmt: skip
    prog = cgpy.compile(source, stage="fragment")
    assert [v.cg_name for v in prog.parameters] == parameters
    declared = re.findall(r"^uniform sampler2D (\w+);", prog.glsl, re.M)
    assert sorted(declared) == sorted(samplers)
    # each sampler parameter is one the GLSL declares (reflection names its uniform)
    reflected = [prog.reflection.slot(v) for v in prog.parameters if "sampler" in str(v.type)]
    assert sorted(slot.glsl_name for slot in reflected) == sorted(samplers)


@pytest.mark.cgc
@pytest.mark.skipif(find_cgc() is None, reason="cgc (NVIDIA Cg Toolkit) is not installed")
@pytest.mark.parametrize(("source", "parameters", "samplers"), REPLACED_GLOBALS,
                         ids=["s0_global", "read-in-a-callee", "struct-member", "read-first"])
def test_cgc_declares_only_the_samplers_still_read(
    source: str, parameters: list[str], samplers: list[str]
) -> None:  # fmt: skip
    result = run_cgc_text(source, "glslf")
    declared = re.findall(r"^//var sampler2D (\S+) ", result.code, re.M)
    assert sorted(d.replace(".", "_") for d in declared) == sorted(samplers)


def test_the_message_says_why() -> None:
    src = next(c for c in CASES if c.id == "run-time-branch").source
    with pytest.raises(CgError) as e:
        cgpy.compile(src, stage="fragment", name="t.cg")
    text = e.value.render()
    assert "t.cg:4:" in text and "^" in text and "different samplers" in text
    assert "C5208" in text


@pytest.mark.cgc
@pytest.mark.parametrize("case", CASES, ids=lambda c: c.id)
def test_recorded_verdicts_are_cgcs(case: Case) -> None:
    if find_cgc() is None:
        pytest.skip("cgc (NVIDIA Cg Toolkit) is not installed")
    assert run_cgc_text(case.source, "glslf").accepted
    asm = run_cgc_text(case.source, "arbfp1")
    assert asm.accepted == (case.resolves if case.asm is None else case.asm), asm.summary()
    if not asm.accepted:
        assert asm.errors[0].code == "C5208"
        assert case.error_line is None or asm.errors[0].line == case.error_line


# -- both runners ------------------------------------------------------------------------------

VERTEX = """
void main(float4 p : POSITION, float2 uv : TEXCOORD0, uniform float4x4 mvp,
          out float4 clip : POSITION, out float2 tc : TEXCOORD0)
{
    clip = mul(mvp, p);
    tc = uv;
}
"""
#: the copies: a global assigned by main, a struct passed on, a local, a return value
COPIED = """
struct pass_t { float2 scale; sampler2D texture; };
sampler2D g;
float4 fetch(float2 uv) { return tex2D(g, uv); }
float4 blur(pass_t p, float2 uv) { return tex2D(p.texture, uv * p.scale); }
sampler2D pick(sampler2D x) { return x; }
float4 main(float2 uv : TEXCOORD0, uniform sampler2D first, uniform pass_t second) : COLOR
{
    g = second.texture;
    const sampler2D t = pick(first);
    return 0.5 * fetch(uv.yx) + 0.25 * blur(second, uv) + 0.25 * tex2D(t, uv);
}
"""
#: the same, each sampler written as its uniform
DIRECT = """
struct pass_t { float2 scale; sampler2D texture; };
float4 main(float2 uv : TEXCOORD0, uniform sampler2D first, uniform pass_t second) : COLOR
{
    return 0.5 * tex2D(second.texture, uv.yx) + 0.25 * tex2D(second.texture, uv * second.scale)
        + 0.25 * tex2D(first, uv);
}
"""


def _draw(gl_context, tmp_path: Path, fragment: str, picture_a: Path, picture_b: Path):
    from cgpy.runtime.host.params import TextureSpec
    from cgpy.runtime.host.scene import Scene

    (tmp_path / "v.cg").write_text(VERTEX)
    (tmp_path / "f.cg").write_text(fragment)
    textures = {
        "first": TextureSpec(str(picture_a), "linear", "repeat"),
        "second.texture": TextureSpec(str(picture_b), "linear", "repeat"),
    }
    scene = Scene(vertex=str(tmp_path / "v.cg"), fragment=str(tmp_path / "f.cg"), mesh="quad",
                  size=(48, 48), state={"mvp": "MODELVIEW_PROJECTION"},
                  uniforms={"second.scale": [2.0, 2.0]}, textures=textures)  # fmt: skip
    return first_frames(gl_context, scene)


@pytest.mark.gl
def test_copied_samplers_draw_as_the_uniforms_on_both_runners(gl_context, tmp_path: Path) -> None:
    from cgpy.runtime.assets.images import write_png
    from cgpy.tools.compare import compare

    y, x = np.mgrid[0:16, 0:16]
    a = np.stack([x * 16, y * 16, np.zeros_like(x), np.full_like(x, 255)], -1).astype(np.uint8)
    b = np.stack([((x // 4 + y // 4) % 2) * 255, np.zeros_like(x), y * 16,
                  np.full_like(x, 255)], -1).astype(np.uint8)  # fmt: skip
    write_png(str(tmp_path / "a.png"), a)
    write_png(str(tmp_path / "b.png"), b)
    gpu, cpu = _draw(gl_context, tmp_path, COPIED, tmp_path / "a.png", tmp_path / "b.png")
    direct, _ = _draw(gl_context, tmp_path, DIRECT, tmp_path / "a.png", tmp_path / "b.png")
    assert (gpu.image[gpu.coverage][:, :3] > 0).any()
    assert np.array_equal(gpu.image, direct.image)
    m = compare(gpu.image[::-1], cpu.image[::-1], gpu.coverage[::-1], cpu.coverage[::-1])
    assert m.passes(0.001, 0.999), m.summary()
    assert m.max_delta <= 1, m.summary()
    # the two textures are told apart: swapped, the picture changes
    swapped, _ = _draw(gl_context, tmp_path, COPIED, tmp_path / "b.png", tmp_path / "a.png")
    assert not np.array_equal(gpu.image, swapped.image)


# -- the untyped `sampler` ---------------------------------------------------------------------

#: (id, source, cgc glslf accepts, arbfp1 accepts, cgpy's code where it rejects)
UNTYPED = [
    ("parameter-2D", "float4 f(sampler s, float2 uv) { return tex2D(s, uv); }\n"
     "float4 main(float2 uv : TEXCOORD0, uniform sampler2D a) : COLOR { return f(a, uv); }",
     True, True, None),
    ("parameter-CUBE", "float4 f(sampler s, float3 d) { return texCUBE(s, d); }\n"
     "float4 main(float2 uv : TEXCOORD0, uniform samplerCUBE c) : COLOR"
     " { return f(c, uv.xyx); }", True, True, None),
    ("local", "float4 main(float2 uv : TEXCOORD0, uniform sampler2D a) : COLOR"
     " { sampler s = a; return tex2D(s, uv); }", True, True, None),
    # cgc's glslf writes `_TMP5 = sampler2D(sampler(_TMP6))` of a samplerCube: no GLSL
    ("read-as-another-kind", "float4 f(sampler s, float2 uv) { return tex2D(s, uv); }\n"
     "float4 main(float2 uv : TEXCOORD0, uniform samplerCUBE c) : COLOR { return f(c, uv); }",
     True, False, "E1301"),
    # cgc gives the uniform the kind of its reads; cgpy asks for it
    ("uniform", "float4 main(float2 uv : TEXCOORD0, uniform sampler s) : COLOR"
     " { return tex2D(s, uv); }", True, True, "E1301"),
    ("not-a-sampler", "float4 f(sampler s, float2 uv) { return tex2D(s, uv); }\n"
     "float4 main(float2 uv : TEXCOORD0) : COLOR { return f(0, uv); }", False, False, "E1024"),
]  # fmt: skip


@pytest.mark.parametrize("case", UNTYPED, ids=lambda c: c[0])
def test_untyped_sampler(case: tuple[str, str, bool, bool, str | None], tmp_path: Path) -> None:
    _, source, _, _, code = case
    if code is not None:
        with pytest.raises(CgError) as e:
            cgpy.compile(source, stage="fragment")
        assert next(d for d in e.value.diagnostics if d.is_error).code == code
        return
    prog = cgpy.compile(source, stage="fragment")
    glsl = prog.glsl
    assert re.search(r"texture\((a|c)\b", glsl) and "sampler " not in glsl, glsl
    tool = shutil.which("glslangValidator")
    if tool is not None:
        path = tmp_path / "f.frag"
        path.write_text(glsl)
        r = subprocess.run([tool, str(path)], capture_output=True, text=True)
        assert r.returncode == 0, r.stdout + glsl
    assert prog.numpy_source


@pytest.mark.cgc
@pytest.mark.parametrize("case", UNTYPED, ids=lambda c: c[0])
def test_untyped_sampler_verdicts_are_cgcs(case: tuple[str, str, bool, bool, str | None]) -> None:
    if find_cgc() is None:
        pytest.skip("cgc (NVIDIA Cg Toolkit) is not installed")
    _, source, glslf, arbfp1, _ = case
    assert run_cgc_text(source, "glslf").accepted == glslf
    assert run_cgc_text(source, "arbfp1").accepted == arbfp1
