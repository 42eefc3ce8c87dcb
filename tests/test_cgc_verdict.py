"""What cgc checks in functions the entry never calls (sema/reachability.py).

Each case is a tiny program with the verdict cgc 3.1 gave it in the GLSL profile of its stage
(recorded from a real run); the tests marked ``cgc`` ask cgc again when it is installed.  Where
cgc accepts a program that cgpy's strict check rejects, the strict finding must stay visible as
warning W1100 with its original message.
"""

from __future__ import annotations

from dataclasses import dataclass

import pytest

import cgpy
from cgpy.core.diagnostics import CgError, Diagnostic
from cgpy.ir import nodes as ir
from tests.cgc_oracle import GLSL_PROFILE, find_cgc, run_cgc_text

MAIN_V = "float4 main(float4 p : POSITION) : POSITION { return p; }\n"
CALLS_HELPER = "float4 main(float4 p : POSITION) : POSITION { return p * helper(1.0); }\n"


@dataclass(frozen=True)
class Case:
    id: str
    source: str
    cgc_accepts: bool
    #: cgpy's first error code where cgc rejects; where it accepts, the W1100 warnings' message
    #: starts (None: no W1100 expected)
    expect: str | None = None
    stage: str = "vertex"


CASES = [
    # unresolved names in an unreached body: no error
    Case(
        "undeclared-variable",
        "float helper(float x) { return undefined_name + 1; }\n" + MAIN_V,
        True,
        "undeclared identifier 'undefined_name'",
    ),
    Case(
        "undeclared-function",
        "struct S { float a; };\n"
        "float helper(float x) { S s; return nofunc(s, s) + s.a; }\n" + MAIN_V,
        True,
        "call to undeclared function 'nofunc'",
    ),
    Case(
        "declared-further-down",
        "float helper(float x) { return x + later + after(x); }\n"
        "static float later = 2;\nfloat after(float y) { return y; }\n" + MAIN_V,
        True,
        "'later' is used before its declaration",
    ),
    Case(
        "undeclared-then-member",
        "float helper(float x) { zz = 1; zz.x = 2; return zz.a.b.c; }\n" + MAIN_V,
        True,
        "undeclared identifier 'zz'",
    ),
    Case(
        "redeclared-with-unknown-value",
        "float h(float x) { float4 e = sin(x); float4 e = sin(x); return x; }\n" + MAIN_V,
        False,
        "E1034",
    ),
    Case(
        "library-function-as-value",
        "float h(float x) { float4 a = float4(1.0, -max, 1.0, 1.0); return x; }\n" + MAIN_V,
        False,
        "E1001",
    ),
    # standard-library calls are not resolved there, and their result fits anywhere
    Case(
        "intrinsic-no-overload",
        "struct S { float a; };\nfloat helper(float x) { S s; return sin(s); }\n" + MAIN_V,
        True,
        "no overload of 'sin' takes (S)",
    ),
    Case(
        "intrinsic-result-anywhere",
        "struct S { float a; };\nfloat g(S s) { return s.a; }\n"
        "float helper(float x) { S s = sin(x); return sin(x).q + g(cos(x)) + dot(x, x).yy; }\n"
        + MAIN_V,
        True,
        "cannot convert 'float' to 'S'",
    ),
    Case(
        "unknown-condition-body-checked",
        "struct S { float a; };\n"
        "float helper(float x) { S s; if (zz) x = s; return x; }\n" + MAIN_V,
        False,
        "E1002",
    ),
    Case(
        "uncalled-overload",
        "float helper(float x) { return x; }\n"
        "float helper(float2 x) { return zz + x.x; }\n" + CALLS_HELPER,
        True,
        "undeclared identifier 'zz'",
    ),
    Case(
        "called-only-by-uncalled",
        "float g(float x) { return zz; }\nfloat helper(float x) { return g(x); }\n" + MAIN_V,
        True,
        "undeclared identifier 'zz'",
    ),
    # everything else is checked in an unreached body too
    Case(
        "intrinsic-arguments-checked",
        "struct S { float a; };\nfloat helper(float x) { S s; return sin(s.b); }\n" + MAIN_V,
        False,
        "E1015",
    ),
    Case(
        "other-operand-checked",
        "struct S { float a; };\nfloat helper(float x) { S s; return zz + s.b; }\n" + MAIN_V,
        False,
        "E1015",
    ),
    Case(
        "swizzle-on-known-type",
        "float helper(float x) { float3 a = x; int q = a.xyzw; return q; }\n" + MAIN_V,
        False,
        "E1016",
    ),
    Case(
        "uncalled-overload-swizzle",
        "float helper(float x) { return x; }\n"
        "float helper(float2 x) { float3 a; float4 b = a.xyzw; return x.x; }\n" + CALLS_HELPER,
        False,
        "E1016",
    ),
    Case(
        "struct-operands",
        "struct S { float a; };\nfloat helper(float x) { S s; return x + s; }\n" + MAIN_V,
        False,
        "E1006",
    ),
    Case(
        "user-call-arguments",
        "float g(float x) { return x; }\nfloat helper(float x) { return g(x, x); }\n" + MAIN_V,
        False,
        "E1024",
    ),
    Case(
        "return-type",
        "struct S { float a; };\nfloat helper(float x) { S s; s.a = x; return s; }\n" + MAIN_V,
        False,
        "E1002",
    ),
    Case(
        "constructor-too-much",
        "float4 helper(float2 x) { return float4(x, x, x); }\n" + MAIN_V,
        False,
        "E1018",
    ),
    Case(
        "break-outside-loop",
        "float helper(float x) { break; return x; }\n" + MAIN_V,
        False,
        "E1040",
    ),
    Case(
        "not-an-lvalue",
        "float g(float x) { return x; }\nfloat helper(float x) { g(x) = 3; return x; }\n" + MAIN_V,
        False,
        "E1010",
    ),
    # a function a global initialiser calls is checked fully, even if the global is unused
    Case(
        "called-by-global-initialiser",
        "float g(float x) { return zz; }\nstatic float k = g(1);\n" + MAIN_V,
        False,
        "E1001",
    ),
    Case(
        "global-initialiser",
        "static float g = zz;\n" + MAIN_V,
        False,
        "E1001",
    ),
    # array sizes: a scalar int from literals and static const globals (C1307, C1309, C1310)
    Case(
        "array-size-float",
        "uniform float a[2.0];\nfloat4 main(float4 p : POSITION) : POSITION { return p * a[0]; }\n",
        False,
        "E1031",
    ),
    Case(
        "array-size-bool",
        "float4 main(float4 p : POSITION) : POSITION { float a[true]; a[0] = 1; return p; }\n",
        False,
        "E1031",
    ),
    Case(
        "array-size-vector",
        "float4 main(float4 p : POSITION) : POSITION { float a[int1(2)]; a[0] = 1; return p; }\n",
        False,
        "E1031",
    ),
    Case(
        "array-size-const-global",
        "const int N = 2;\nfloat4 main(float4 p : POSITION) : POSITION { float a[N]; return p; }\n",
        False,
        "E1031",
    ),
    Case(
        "array-size-const-local",
        "float4 main(float4 p : POSITION) : POSITION { const int N = 2; float a[N]; return p; }\n",
        False,
        "E1031",
    ),
    Case(
        "array-size-static-const",
        "static const int N = 2;\n"
        "float4 main(float4 p : POSITION) : POSITION { float a[N + 1]; return p * a[0]; }\n",
        True,
    ),
    Case(
        "array-size-cast",
        "float4 main(float4 p : POSITION) : POSITION { float a[(int)2.5]; return p * a[0]; }\n",
        True,
    ),
    # initial values of globals: constant unless the global is static and not const (C1059)
    Case(
        "uniform-from-uniform",
        "uniform float3 c = float3(1, 2, 3);\nuniform float b = c.x;\n"
        "float4 main(float4 p : POSITION) : POSITION { return p * b; }\n",
        False,
        "E1047",
    ),
    Case(
        "static-const-from-static",
        "static float a = 1;\nstatic const float b = a;\n"
        "float4 main(float4 p : POSITION) : POSITION { return p * b; }\n",
        False,
        "E1047",
    ),
    Case(
        "const-from-call",
        "float g(float x) { return x; }\nconst float b = g(1);\n" + MAIN_V,
        False,
        "E1047",
    ),
    Case(
        "static-from-anything",
        "float g(float x) { return x; }\nuniform float u;\n"
        "static float a = u * 2 + g(1);\nstatic const float k = 2;\n"
        "uniform float b = sin(1.0) + k + float3(1, 2, 3).y;\n"
        "float4 main(float4 p : POSITION) : POSITION { return p * a * b; }\n",
        True,
    ),
    # a constructor's last argument may run past the end; one that starts past it may not
    Case(
        "constructor-last-argument-overflows",
        "float4 main(float4 p : POSITION) : POSITION "
        "{ float4 m = float4(p.xyz, p); float4x3 q = float4x3(p.xyz, p.xyz, p.xyz, p); "
        "return m + q[3].xyzz; }\n",
        True,
    ),
    Case(
        "constructor-argument-past-the-end",
        "float4 main(float4 p : POSITION) : POSITION { return float4(p.xyz, p.x, p.y); }\n",
        False,
        "E1018",
    ),
    # spellings of semantics cgc takes only on one side (C5108, C5109, C5102)
    Case(
        "vertex-input-fog",
        "float4 main(float4 p : POSITION, float2 t : FOG) : POSITION { return p * t.x; }\n",
        False,
        "E2010",
    ),
    Case(
        "vertex-input-tex0",
        "float4 main(float4 p : POSITION, float2 t : TEX0) : POSITION { return p * t.x; }\n",
        False,
        "E2010",
    ),
    Case(
        "vertex-input-attr16",
        "float4 main(float4 p : POSITION, float2 t : ATTR16) : POSITION { return p * t.x; }\n",
        False,
        "E2010",
    ),
    Case(
        "vertex-output-fog",
        "void main(float4 p : POSITION, out float4 o : POSITION, out float t : FOG) "
        "{ o = p; t = p.x; }\n",
        True,
    ),
    Case(
        "vertex-output-fogcoord",
        "void main(float4 p : POSITION, out float4 o : POSITION, out float t : FOGCOORD) "
        "{ o = p; t = p.x; }\n",
        False,
        "E2010",
    ),
    Case(
        "fragment-input-diffuse",
        "float4 main(float4 c : DIFFUSE) : COLOR { return c; }\n",
        False,
        "E2010",
        "fragment",
    ),
    Case(
        "fragment-output-specular",
        "float4 main(float4 c : COLOR0) : SPECULAR { return c; }\n",
        False,
        "E2010",
        "fragment",
    ),
    Case(
        "fragment-input-fog",
        "float4 main(float4 c : COLOR0, float f : FOG) : COLOR { return c * f; }\n",
        True,
        None,
        "fragment",
    ),
    Case(
        "fragment-input-texcoord9",
        "float4 main(float4 c : TEXCOORD8, float4 d : TEX9) : COLOR { return c + d; }\n",
        True,
        None,
        "fragment",
    ),
    Case(
        "fragment-input-texcoord10",
        "float4 main(float4 c : TEXCOORD10) : COLOR { return c; }\n",
        False,
        "E2010",
        "fragment",
    ),
    # what glslv and glslf require of an entry's parameters and outputs
    Case(
        "sampler-parameter-without-uniform",
        "struct T { sampler2D s; float k; };\n"
        "float4 main(float2 uv : TEXCOORD0, in sampler2D s, T t) : COLOR "
        "{ return tex2D(s, uv) * tex2D(t.s, uv) * t.k; }\n",
        True,
        None,
        "fragment",
    ),
    Case(
        "sampler-out-parameter",
        "float4 main(float2 uv : TEXCOORD0, out sampler2D s) : COLOR { return 1; }\n",
        False,
        "E2012",
        "fragment",
    ),
    # cgc drops an if's branch that a literal or a static const global rules out before
    # checking it (crt-royale's intel passes); a local const does not count
    Case(
        "a-statically-dead-branch-is-not-checked",
        "static const bool yes = true;\n"
        "float4 main(float2 t : TEXCOORD0) : COLOR { float4 c; if (yes) c = 1; "
        "else c = undeclared.texture; if (false) c = nothing; return c; }\n",
        True,
        None,
        "fragment",
    ),
    Case(
        "a-local-const-does-not-rule-a-branch-out",
        "float4 main(float2 t : TEXCOORD0) : COLOR { float4 c; const bool yes = true; "
        "if (yes) c = 1; else c = undeclared; return c; }\n",
        False,
        "E1001",
        "fragment",
    ),
    # a bool is as far from float, half and fixed: the other arguments choose (hqx single-pass)
    Case(
        "dot-of-bool3-and-half3",
        "float4 main(float3 a : TEXCOORD0) : COLOR { bool3 p = a > 0.5; "
        "return dot(p, half3(1, 2, 4)); }\n",
        True,
        None,
        "fragment",
    ),
    Case(
        "sin-of-bool3-is-ambiguous",
        "float4 main(float3 a : TEXCOORD0) : COLOR { bool3 p = a > 0.5; "
        "return float4(sin(p), 1); }\n",
        False,
        "E1025",
        "fragment",
    ),
    # an output struct with a semantic of its own: members without one take it (libretro's
    # phosphorlut-pass1: ``output main_fragment(...) : COLOR``, its member ``: COLOR`` too)
    Case(
        "struct-return-with-a-semantic",
        "struct O { float4 color : COLOR; };\n"
        "O main(float2 uv : TEXCOORD0) : COLOR { O o; o.color = uv.xyxy; return o; }\n",
        True,
        None,
        "fragment",
    ),
    Case(
        "struct-out-parameter-with-a-semantic",
        "struct O { float4 a; float4 b : COLOR1; };\n"
        "void main(float2 uv : TEXCOORD0, out O o : COLOR) { o.a = uv.xyxy; o.b = 1; }\n",
        True,
        None,
        "fragment",
    ),
    Case(
        "vertex-without-position",
        "void main(float4 p : POSITION, out float4 c : COLOR) { c = p; }\n",
        True,
    ),
    Case(
        "fragment-without-color",
        "void main(float4 t : TEXCOORD0) { }\n",
        True,
        None,
        "fragment",
    ),
    Case(
        "duplicate-input-semantic",
        "float4 main(float4 p : POSITION, float4 c : COLOR, float4 d : COLOR0) : POSITION "
        "{ return p + c + d; }\n",
        True,
    ),
    Case(
        "duplicate-fragment-input-semantic",
        "float4 main(float4 c : TEXCOORD0, float2 d : TEXCOORD0) : COLOR { return c + d.x; }\n",
        True,
        None,
        "fragment",
    ),
    # qualifiers where cgc does not take them (C5060, C1004, C5110), and a const with no value
    Case("global-out", "out float k;\n" + MAIN_V, False, "E1045"),
    Case(
        "global-inout-used",
        "inout float k;\nfloat4 main(float4 p : POSITION) : POSITION { return p * k; }\n",
        False,
        "E1045",
    ),
    Case(
        "local-in",
        "float4 main(float4 p : POSITION) : POSITION { in float k = 2; return p * k; }\n",
        False,
        "E1046",
    ),
    Case(
        "unreached-local-inout",
        "float h(float x) { inout float k = 2; return x; }\n" + MAIN_V,
        False,
        "E1046",
    ),
    Case(
        "entry-uniform-out",
        "float4 main(float4 p : POSITION, uniform inout float k) : POSITION { return p * k; }\n",
        False,
        "E2020",
    ),
    Case(
        "helper-uniform-out",
        "float h(uniform out float x) { x = 1; return x; }\n"
        "float4 main(float4 p : POSITION) : POSITION { float y; return p * h(y); }\n",
        True,
    ),
    Case(
        "const-without-value",
        "static const float g;\n"
        "float4 main(float4 p : POSITION) : POSITION { const float k; return p * k * g; }\n",
        True,
    ),
    Case(
        "const-without-value-assigned",
        "float4 main(float4 p : POSITION) : POSITION { const float k; k = 2; return p * k; }\n",
        False,
        "E1011",
    ),
    Case("storage-class-twice", "static static float k = 1;\n" + MAIN_V, False, "E1048"),
    Case("static-extern", "static extern float k;\n" + MAIN_V, False, "E1048"),
    Case("extern-with-value", "extern float k = 1;\n" + MAIN_V, False, "E1048"),
    Case(
        "qualifiers-twice-are-warnings",
        "const const float k = 1;\nuniform static float u = 2;\n"
        "float4 main(float4 p : POSITION, in in float4 t : TEXCOORD0) : POSITION "
        "{ return p * k * u + t; }\n",
        True,
    ),
    # swizzles: xyzw, rgba and stpq, mixed as cgc takes them
    Case(
        "stpq-swizzles",
        "float4 main(float4 p : POSITION) : POSITION "
        "{ float2 x = p.ps + p.xq + p.sg; return p.stpq * x.s; }\n",
        True,
    ),
    # the comma operator inside an expression
    Case(
        "comma-without-effects",
        "float4 main(float4 p : POSITION) : POSITION "
        "{ float a = 1, b = 2; float c = (a, b); return p * c + (a + 1, sin(b)); }\n",
        True,
    ),
    # the reached body is strict
    Case(
        "reached-intrinsic",
        "struct S { float a; };\nfloat helper(float x) { S s; return sin(s); }\n" + CALLS_HELPER,
        False,
        "E1024",
    ),
    Case(
        "reached-declared-further-down",
        "float helper(float x) { return later(x); }\nfloat later(float y) { return y; }\n"
        + CALLS_HELPER,
        False,
        "E1023",
    ),
    # the parameters and the body's outermost locals share one scope (C1038), also unreached;
    # a nested scope may shadow a parameter
    Case(
        "local-redeclares-parameter",
        "float4 main(float4 p : POSITION) : POSITION { float4 p = 1; return p; }\n",
        False,
        "E1034",
    ),
    Case(
        "unreached-local-redeclares-parameter",
        "float helper(float a) { float a = 2; return a; }\n" + MAIN_V,
        False,
        "E1034",
    ),
    # a name after a struct's colon that is declared only further down is an old connector to
    # cgc (warning C7017), not the interface: the struct is plain
    Case(
        "struct-colon-name-declared-later",
        "struct S : I { float f() { return 1; } };\ninterface I { float f(); };\n"
        "float4 main(float4 p : POSITION) : POSITION { S s; return p * s.f(); }\n",
        True,
    ),
    # ... and so is one declared nowhere, or a variable's name
    Case(
        "struct-colon-name-declared-nowhere",
        "float J;\nstruct S : I { float f() { return 1; } };\nstruct T : J { float a; };\n"
        "float4 main(float4 p : POSITION) : POSITION { S s; return p * s.f(); }\n",
        True,
    ),
    Case(
        "loop-variable-shadows-parameter",
        "float helper(float a) { for (int a = 0; a < 2; a++) {} return a; }\n" + CALLS_HELPER,
        True,
    ),
]


def _cgpy(case: Case) -> tuple[bool, list[Diagnostic] | None, str | None]:
    try:
        prog = cgpy.compile(case.source, stage=case.stage)
    except CgError as e:
        first = next(d for d in e.diagnostics if d.is_error)
        return False, None, first.code
    return True, prog.diagnostics, None


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.id)
def test_cgpy_gives_cgcs_verdict(case: Case) -> None:
    accepted, diagnostics, code = _cgpy(case)
    assert accepted == case.cgc_accepts, code
    if not case.cgc_accepts:
        assert code == case.expect
        return
    assert diagnostics is not None
    relaxed = [d for d in diagnostics if d.code == "W1100"]
    if case.expect is None:
        assert relaxed == []
    else:
        assert relaxed and relaxed[0].message.startswith(case.expect)
        assert any("not called from 'main'" in n for n in relaxed[0].notes)


def test_comma_value_is_its_last_operand() -> None:
    src = "float4 main(float4 p : POSITION) : POSITION { return (p.x, p.y, p); }\n"
    ret = cgpy.compile(src, stage="vertex").ir.entry.body.body[0]
    assert isinstance(ret.value, ir.VarRef) and ret.value.var.name == "p"


def test_comma_with_an_effect_is_still_refused() -> None:
    src = "float4 main(float4 p : POSITION) : POSITION { float a; return p + (a = 3, 1); }\n"
    with pytest.raises(CgError) as e:
        cgpy.compile(src, stage="vertex")
    assert [d.code for d in e.value.diagnostics if d.is_error] == ["E1098"]


def test_strict_warning_is_an_error_with_werror() -> None:
    src = CASES[0].source
    with pytest.raises(CgError) as e:
        cgpy.compile(src, stage="vertex", werror=True)
    assert [d.code for d in e.value.diagnostics if d.is_error] == ["W1100"]


def test_program_keeps_only_reached_functions() -> None:
    prog = cgpy.compile(CASES[0].source, stage="vertex")
    assert [f.name for f in prog.ir.functions] == ["main"]
    assert "undefined_name" not in prog.glsl


@pytest.mark.cgc
@pytest.mark.parametrize("case", CASES, ids=lambda c: c.id)
def test_recorded_verdict_is_cgcs(case: Case) -> None:
    if find_cgc() is None:
        pytest.skip("cgc (NVIDIA Cg Toolkit) is not installed")
    result = run_cgc_text(case.source, GLSL_PROFILE[case.stage])
    assert result.accepted == case.cgc_accepts, result.summary()


# The preprocessor's verdicts, recorded from cgc 3.1 (`cgc -profile glslf -entry main x.cg`):
# (id, source, cgc accepts, cgpy's code: the first error where cgc rejects, else a warning)
MAIN_F = "float4 main() : COLOR { return float4(1, 0, 0, 1); }\n"
PREPROCESSOR_CASES = [
    ("error-directive", "#error boom\n" + MAIN_F, False, "E0007"),  # C0000: boom
    ("error-directive-empty", "#error\n" + MAIN_F, False, "E0007"),  # C0000
    ("warning-directive", "#warning careful\n" + MAIN_F, True, "W0005"),  # warning C0000
    ("unknown-directive", "#ele\n" + MAIN_F, False, "E0004"),  # C0104
    ("unmatched-if", "#if 1\n" + MAIN_F, True, "W0006"),  # warning C7102
    ("unmatched-else", MAIN_F + "#else\n", True, "W0006"),  # warning C7102
    ("unmatched-elif", MAIN_F + "#elif 1\n", True, "W0006"),  # warning C7102
    ("unmatched-endif", MAIN_F + "#endif\n", True, "W0006"),  # warning C7102
    ("missing-include", '#include "nope.h"\n' + MAIN_F, True, "W0002"),  # silent
    ("include-of-a-folder", '#include "."\n' + MAIN_F, True, "W0002"),  # silent
    ("if-not-defined-alone", "#if !defined\n#endif\n" + MAIN_F, False, "E0001"),  # C0105
    ("if-defined-paren-alone", "#if defined(\n#endif\n" + MAIN_F, False, "E0001"),  # C0105
    ("pragma-string-cut", '#pragma parameter X " blur\n' + MAIN_F, False, "E0008"),  # C0101
    ("include-string-cut", '#include "abc\n' + MAIN_F, False, "E0008"),  # C0101/C9999
    ("line-without-a-number", "#line x\n" + MAIN_F, True, None),  # silent
    ("skipped-error-and-unknown", "#if 0\n#error x\n#ele\n#endif\n" + MAIN_F, True, None),
]


@pytest.mark.parametrize(
    ("source", "cgc_accepts", "code"),
    [c[1:] for c in PREPROCESSOR_CASES],
    ids=[c[0] for c in PREPROCESSOR_CASES],
)
def test_preprocessor_gives_cgcs_verdict(source: str, cgc_accepts: bool, code: str | None) -> None:
    try:
        prog = cgpy.compile(source, stage="fragment", name="x.cg")
    except CgError as e:
        assert not cgc_accepts, [str(d) for d in e.diagnostics]
        first = next(d for d in e.diagnostics if d.is_error)
        assert first.code == code and first.span is not None and first.span.line >= 1
        return
    assert cgc_accepts, code
    assert [d.code for d in prog.diagnostics] == ([code] if code else [])
    assert all(d.span is not None for d in prog.diagnostics)


@pytest.mark.cgc
@pytest.mark.parametrize(
    ("source", "cgc_accepts"),
    [c[1:3] for c in PREPROCESSOR_CASES],
    ids=[c[0] for c in PREPROCESSOR_CASES],
)
def test_recorded_preprocessor_verdict_is_cgcs(source: str, cgc_accepts: bool) -> None:
    if find_cgc() is None:
        pytest.skip("cgc (NVIDIA Cg Toolkit) is not installed")
    result = run_cgc_text(source, GLSL_PROFILE["fragment"])
    assert result.accepted == cgc_accepts, result.summary()
