"""Reliability (issue 10): inputs that used to end in an internal error, a hang or invalid GLSL.

Each case gives output or a located diagnostic.  Where cgc has a verdict it is the expected
one; the figures quoted in comments are what cgc 3.1 prints for the same program.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest

import cgpy
from cgpy.backends.numpy.backend import load
from cgpy.backends.numpy.runtime import const
from cgpy.core.diagnostics import CgError
from cgpy.ir.nodes import Variability

GLSLANG = shutil.which("glslangValidator")


def errors(src: str, **kw) -> list:
    with pytest.raises(CgError) as e:
        cgpy.compile(src, name="t.cg", **kw)
    return [d for d in e.value.diagnostics if d.is_error]


def validate(src: str, stage: str) -> None:
    """glslangValidator must accept the shader (skipped with a reason when it is missing)."""
    if GLSLANG is None:
        pytest.skip("glslangValidator not installed (Debian package glslang-tools)")
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / f"shader.{stage}"
        path.write_text(src)
        r = subprocess.run([GLSLANG, "-S", stage, str(path)], capture_output=True, text=True)
    assert r.returncode == 0, f"glslangValidator rejected:\n{r.stdout}{r.stderr}\n{src}"


def compiled(src: str, **kw) -> cgpy.CompiledProgram:
    prog = cgpy.compile(src, name="t.cg", **kw)
    validate(prog.glsl, "frag" if prog.stage.value == "fragment" else "vert")
    return prog


def varyings(prog: cgpy.CompiledProgram) -> dict[tuple[str, str], str | None]:
    return {
        (v.cg_name, v.direction.value): v.binding
        for v in prog.ir.interface
        if v.variability is Variability.VARYING
    }


def frag(prog: cgpy.CompiledProgram, inputs: dict) -> np.ndarray:
    return load(prog.ir).run_fragment(inputs, {})["COLOR0"]


# ----------------------------------------------------------------------------- varyings


def test_fragment_input_struct_repeating_the_vertex_output_with_its_position():
    # used to raise GlslBackendError "varying i.pos has no semantic"; cgc glslf accepts it
    src = (
        "struct V2F { float4 pos : POSITION; float2 uv : TEXCOORD0; };\n"
        "float4 main(in V2F i) : COLOR { return float4(i.uv, 0, 1); }\n"
    )
    prog = compiled(src, stage="fragment")
    assert varyings(prog)[("i.pos", "in")] is None
    out = frag(prog, {"TEXCOORD0": np.array([[0.25, 0.5, 0, 0]], np.float32)})
    assert out.tolist() == [[0.25, 0.5, 0.0, 1.0]]


def test_members_without_semantics_take_free_slots_as_cgc_assigns_them():
    # arbfp1: i.uv $vin.TEX1, i.c TEXCOORD0, i.d TEX2, i.b TEX3, i.k TEX4, col COLOR0, z TEX5
    src = (
        "struct V2F { float4 pos : POSITION; float2 uv; float4 c : TEXCOORD0; float3 d;"
        " bool b; int k; };\n"
        "float4 main(V2F i, float4 col : COLOR0, float4 z) : COLOR {\n"
        "  return i.uv.xyxy + i.c + i.d.xyzz + z + (i.b ? 1 : 0) + i.k; }\n"
    )
    got = varyings(compiled(src))
    assert got == {
        ("i.pos", "in"): None,
        ("i.uv", "in"): "TEXCOORD1",
        ("i.c", "in"): "TEXCOORD0",
        ("i.d", "in"): "TEXCOORD2",
        ("i.b", "in"): "TEXCOORD3",
        ("i.k", "in"): "TEXCOORD4",
        ("col", "in"): "COLOR0",
        ("z", "in"): "TEXCOORD5",
        ("return", "out"): "COLOR0",
    }


def test_vertex_inputs_without_semantics_take_free_attributes_and_unread_ones_none():
    # arbvp1: 'float3 unused :  :  : 1 : 0', r $vin.ATTR1 (POSITION is ATTR0), t0 TEX0, t1 TEX1
    src = (
        "float4 main(float4 p : POSITION, float3 unused, float2 r, out float4 t0,"
        " out float4 t1) : POSITION { t1 = r.xyxy; t0 = p; return p; }\n"
    )
    got = varyings(compiled(src))
    assert got[("unused", "in")] is None and got[("r", "in")] == "ATTR1"
    assert got[("t0", "out")] == "TEXCOORD0" and got[("t1", "out")] == "TEXCOORD1"


def test_libretro_dummy_input_struct():
    # libretro's 'struct in_vertex { bool dummy; }': arbvp1 '#var bool v.dummy :  :  : 0 : 0'
    src = (
        "struct in_vertex { bool dummy; };\nstruct out_v { float4 pos : POSITION; float2 t; };\n"
        "out_v main(in_vertex v, float4 p : POSITION) { out_v o; o.pos = p; o.t = p.xy;"
        " return o; }\n"
    )
    got = varyings(compiled(src))
    assert got[("v.dummy", "in")] is None and got[("return.t", "out")] == "TEXCOORD0"


def test_output_member_without_semantic_in_a_fragment_program():
    # arbfp1: main.c $vout.COL, main.d $vout.COL1
    src = "struct FO { float4 c; float4 d; };\nFO main(float4 t : TEXCOORD0) { FO o; o.c = t;"
    src += " o.d = t.x; return o; }\n"
    got = varyings(compiled(src, stage="fragment"))
    assert got[("return.c", "out")] == "COLOR0" and got[("return.d", "out")] == "COLOR1"


def test_several_slots_on_depth_is_an_error():
    # cgc C5102: output semantic attribute "DEPTH" has too big of a numeric index (1)
    src = (
        "void main(float4 t : TEXCOORD0, out float4 c : COLOR, out float2x2 d : DEPTH)"
        " { c = t; d = float2x2(t); }"
    )
    (e,) = errors(src)
    assert e.code == "E2016" and "DEPTH" in e.message and e.span.col == 55


def test_matrix_vertex_input_on_color_runs_out_of_colors():
    # a float4x4 on COLOR0 would need COLOR2 as a vertex input (cgc C5102); used to be a
    # GlslBackendError in interface.source
    src = (
        "void main(float4 p : POSITION, float4x4 m : COLOR0, out float4 o : POSITION)"
        " { o = mul(m, p); }"
    )
    (e,) = errors(src)
    assert e.code == "E2016" and "COLOR0" in e.message


def test_no_slot_left_for_a_varying_without_semantic():
    # TEXCOORD0-7 taken by float4s and one more member without a semantic (libretro's
    # bicubic-fast, but its texCoord is a float2, so its t8 goes to TEX0.zw: see
    # test_packed_varyings); cgc's arbvp1/arbfp1 reject it (C5041), glslv drops it as an
    # output, glslf leaves it uninitialised as an input (W2013 for both).  Changed on purpose
    # (issue 12): the fragment program reads every TEXCOORD; where it read only t0, arbfp1
    # would give t8 an unread one's register (TEX1), as cgpy now does
    members = "".join(f"float4 t{i} : TEXCOORD{i}; " for i in range(8))
    src = f"struct V {{ float4 p : POSITION; {members}float2 t8; }};\n"
    writes = "".join(f"o.t{i} = q; " for i in range(8))
    vert = compiled(src + f"V main(float4 q : POSITION) {{ V o; o.p = q; {writes}o.t8 = q.xy;"
                    " return o; }", stage="vertex")  # fmt: skip
    assert [d.code for d in vert.diagnostics] == ["W2013"]
    assert varyings(vert)[("return.t8", "out")] is None
    reads = " + ".join(f"i.t{i}" for i in range(8))
    frag_src = src + f"float4 main(V i) : COLOR {{ return {reads} + i.t8.xyxy; }}"
    prog = compiled(frag_src, stage="fragment")
    assert [d.code for d in prog.diagnostics] == ["W2013"]
    t0 = np.array([[0.25, 0.25, 0.25, 0.25]], np.float32)
    # the TEXCOORDs not given read (0, 0, 0, 1)
    assert frag(prog, {"TEXCOORD0": t0}).tolist() == [[0.25, 0.25, 0.25, 7.25]]


# ----------------------------------------------------------------------------- ?: on a matrix


def test_matrix_condition_takes_its_first_element_with_a_warning():
    # cgc: warning C7011 (implicit cast from "float2x2" to "bool"), then a scalar ?:; used to be
    # GlslBackendError "component-wise ?: yielding float2x2"
    src = (
        "float4 main(float4 t : TEXCOORD0) : COLOR { float2x2 m = float2x2(t) ?"
        " float2x2(1, 2, 3, 4) : float2x2(5, 6, 7, 8); return float4(m[0], m[1]); }"
    )
    prog = compiled(src)
    assert [d.code for d in prog.diagnostics] == ["W1011"]
    out = frag(prog, {"TEXCOORD0": np.array([[0, 1, 1, 1], [1, 0, 0, 0]], np.float32)})
    assert out.tolist() == [[5, 6, 7, 8], [1, 2, 3, 4]]


def test_matrix_condition_with_int_arms():
    src = "float4 main(float4 t : TEXCOORD0) : COLOR { return float2x2(t) ? 1 : 0; }"
    out = frag(compiled(src), {"TEXCOORD0": np.array([[2, 0, 0, 0], [0, 2, 2, 2]], np.float32)})
    assert out.tolist() == [[1] * 4, [0] * 4]


# ----------------------------------------------------------------------------- literals


def test_huge_integer_literal_is_cgc_c0125():
    (e,) = errors(
        "float4 main(float4 c : COLOR0) : COLOR { int k = 99999999999999999999; return c * k; }"
    )
    assert e.code == "E1060" and "C0125" in e.message and (e.span.line, e.span.col) == (1, 50)


@pytest.mark.parametrize("text", ["1e400", "3.5e38", "1e39h", "1e39f"])
def test_float_literal_overflowing_float32_is_cgc_c0123(text: str):
    (e,) = errors(f"float4 main(float4 c : COLOR0) : COLOR {{ return c * {text}; }}")
    assert e.code == "E1061" and text in e.message


def test_every_overflowing_literal_is_reported():
    # cgc reports 4 errors for this line: two C0125 and two C0123
    src = (
        "float4 main(float4 c : COLOR0) : COLOR { const int k = 99999999999999999999 *"
        " 99999999999999; return c * k + (1e400 - 1e400); }"
    )
    assert [e.code for e in errors(src)] == ["E1060", "E1060", "E1061", "E1061"]


@pytest.mark.parametrize("text", ["4294967295", "0xFFFFFFFF", "3.4e38", "1e-400", "5000000000.0"])
def test_literals_cgc_takes(text: str):
    compiled(f"float4 main(float4 c : COLOR0) : COLOR {{ return c * {text}; }}")


def test_int_folding_wraps_as_cgc_folds():
    # cgc glslf folds these to -2147483648, -2, -1, 0 and -2147483520
    src = (
        "float4 main(float4 c : COLOR0) : COLOR {\n"
        "  int a = 3e38; int d = 2147483647 * 2; int e = 4294967295; int f = 65536 * 65536;\n"
        "  int g = 2147483648 + 128; return float4(a, d, e, f) + float4(0, 0, 0, g); }\n"
    )
    out = frag(compiled(src), {"COLOR0": np.zeros((1, 4), np.float32)})
    assert out.tolist() == [[-2147483648.0, -2.0, -1.0, -2147483520.0]]


def test_numpy_int_constants_wrap_to_32_bits():
    assert const(np.dtype(np.int32), 4294967295).tolist() == [-1]
    assert const(np.dtype(np.int32), 1 << 40 | 5).tolist() == [5]


def test_array_size_that_wraps_to_minus_one():
    # cgc: error C1043: size of dimension cannot be less than 1
    e = errors("uniform float a[4294967295];\nfloat4 main() : COLOR { return a[0]; }")[0]
    assert e.code == "E1031" and e.span.line == 1


# ----------------------------------------------------------------------------- limits


def test_array_larger_than_the_limit():
    e = errors("uniform float a[2147483647];\nfloat4 main() : COLOR { return a[0]; }")[0]
    assert e.code == "E1062" and "2147483647" in e.message and e.span.line == 1


def test_huge_uniform_array_of_structs_is_refused_before_it_is_flattened():
    # used to hang in sema/entry.py _uniform_leaves and grow past 2.8 GB
    src = (
        "struct L { float4 c; float4 d[4]; };\nstruct M { L l[65536]; };\n"
        "uniform M ms[65536];\nfloat4 main() : COLOR { return ms[1].l[2].c; }\n"
    )
    (e,) = errors(src)
    assert e.code == "E2017" and e.span.line == 3 and "ms" in e.message


def test_uniform_array_of_structs_below_the_limit():
    src = "struct L { float4 c; float4 d; };\nuniform L ls[1000];\n"
    src += "float4 main() : COLOR { return ls[999].c; }\n"
    prog = compiled(src)
    assert len(prog.ir.uniforms()) == 2000


# ----------------------------------------------------------------------------- GLSL validity


def test_non_void_function_without_return_is_cgc_c1110():
    src = "float f(float x) { x = x + 1; }\nfloat4 main(float4 c : COLOR0) : COLOR"
    src += " { return c * f(c.x); }\n"
    (e,) = errors(src)
    assert e.code == "E1063" and "'f'" in e.message and "C1110" in e.message
    assert (e.span.line, e.span.col) == (1, 7)


def test_empty_non_void_function_is_an_error_even_when_uncalled():
    # cgc: C1108 function "g" has no statements (and C1016), though main never calls g
    (e,) = errors("float g(float x) { }\nfloat4 main(float4 c : COLOR0) : COLOR { return c; }")
    assert e.code == "E1063" and "C1108" in e.message


def test_a_return_on_some_paths_is_enough_as_in_cgc():
    src = (
        "float f(float x) { if (x > 0) return 1; }\n"
        "float h(float x) { for (;;) { return x; } }\n"
        "float4 main(float4 c : COLOR0) : COLOR { return c * f(c.x) * h(c.y); }\n"
    )
    compiled(src)


def test_identifiers_longer_than_glsl_takes_are_shortened():
    # glslang: "name too long" past 1024 characters; cgc takes 5,000
    long = "x" * 5000
    src = (
        f"struct S{long} {{ float4 {long} : TEXCOORD1; }};\n"
        f"struct K {{ float4 {long}; float {long}2; }};\n"
        f"uniform K u__{long}[2];\nuniform float4 {long}u;\n"
        f"float4 f{long}(S{long} {long}) {{ return {long}.{long}; }}\n"
        f"float4 f{long}(float4 {long}) {{ return {long}; }}\n"
        f"float4 main(S{long} {long}, float4 {long}3 : TEXCOORD0) : COLOR {{\n"
        f"  return f{long}({long}) + u__{long}[1].{long} + {long}u + f{long}({long}3); }}\n"
    )
    prog = compiled(src)
    names = [
        prog.reflection.name(v) for v in prog.parameters if v.variability is Variability.UNIFORM
    ]
    assert len(names) == len(set(names)) == 5
    assert all(len(n) <= 1000 for n in names)


@pytest.mark.parametrize(
    "text",
    [
        "1e-45",
        "3.4028234e38",
        "1.17549435e-38",
        "0x7FFFFFFF",
        "0xFFFFFFFF",
        "2147483648",
        "0x80000000",
        "65504.0h",
        "-0.0",
        "6e-8",
        "1e30x",
    ],
)
def test_literals_are_written_in_a_form_glsl_takes(text: str):
    compiled(
        f"float4 main(float4 c : COLOR0) : COLOR {{ int4 k = int4(c); return c * {text}"
        f" + k * int({text}); }}"
    )


def test_a_leading_zero_makes_an_integer_octal():
    # cgc reads 017 as 15 (its glslf output draws the a == 15 branch) and rejects 019 (C0128)
    glsl = cgpy.compile("float4 main() : COLOR { int a = 017; return float4(a, 0, 0, 1); }").glsl
    assert "int a = 15;" in glsl
    e = errors("float4 main() : COLOR { int a = 019; return float4(a, 0, 0, 1); }")[0]
    assert e.code == "E0015" and "'9'" in e.message and (e.span.line, e.span.col) == (1, 33)
