"""Cg constructs of docs/compatibility.md's old "not supported" list, as cgc takes them.

Each is checked three ways: cgpy's verdict (and its first error's line) is cgc's on small
programs (``cgc -profile glslf``, recorded here and asked again where cgc is installed), the
NumPy backend computes what C's rules say, and the GLSL backend's program, run on the GPU by
transform feedback, computes the same (where a GL context exists).

* ``switch``: fall-through, ``break``, ``default`` anywhere, a ``continue`` of an enclosing
  loop, one scope for the body, labels converted to int; C1211/C1214/C1215 and C7024.
* ``^^``: logical xor, between ``&&`` and ``||`` in precedence, component-wise on vectors.
* ``packed``: a qualifier cgc ignores.
* what libretro's shaders lean on: struct constructors ``S(a, b)`` and ``(S)0``, flat brace
  lists for arrays of vectors (C1058), GLSL's names that cgc knows (``vec3``, ``mat2x3`` as
  Cg's rows x columns, ``fract``, ``mix``, ``mod``, ``inversesqrt``, ``atan(y, x)``), GLSL's
  array constructors ``float[](...)``, a type's name naming a variable or a member, and
  one-row matrices as vectors.
"""

from __future__ import annotations

import numpy as np
import pytest
from cgc_oracle import find_cgc, run_cgc
from test_glsl_backend import run_vertex

import cgpy
from cgpy.backends.numpy.backend import load
from cgpy.core.diagnostics import CgError
from cgpy.ir.binding import attribute_location

HAVE_CGC = find_cgc() is not None

VERTEX = """{helpers}
void main(float4 p : POSITION, float4 a : TEXCOORD0,
          out float4 pos : POSITION, out float4 o : TEXCOORD0)
{{
    pos = p;
{body}
}}
"""

SWITCH = """
float pick(int i)
{
    float r = 0;
    for (int j = 0; j < 3; j++) {
        switch (i) {
        case 0:
            float q = 2;        // visible under the next labels: one scope
            r += q;
        case 1:
            r += 10;            // 0 falls through to here
            break;
        default:
            r += 100;
        case 3:
            if (j == 1) continue;   // the loop's continue, through the switch
            r += 1000;
            break;
        case 4.7:               // case 4
            q = 5;
            r += q;
        }
        r += 0.5;
    }
    return r;
}
"""

#: pick(i) by C's rules, written out
PICK = {
    0: 3 * (2 + 10 + 0.5),
    1: 3 * (10 + 0.5),
    2: 2 * (100 + 1000 + 0.5) + 100,
    3: 2 * (1000 + 0.5),
    4: 3 * (5 + 0.5),
    5: 2 * (100 + 1000 + 0.5) + 100,
}

XOR = """
float4 xors(float4 a)
{
    bool x = a.x > 0.5, y = a.y > 0.5;
    bool2 v = bool2(a.x > 0.5, a.y > 0.5) ^^ bool2(true, a.z > 0.5);
    int k = int(a.w);
    // ^^ binds tighter than || and looser than &&, == binds tighter still
    bool p = true || false ^^ true;      // true || (false ^^ true)
    bool q = false && true ^^ true;      // (false && true) ^^ true
    return float4(x ^^ y, v.x + 2 * v.y, (k ^^ 0) + 2 * p, q);
}
"""

PACKED = """
packed float3 scale(packed float3 v) { return v * 2; }
"""


EXTRAS = """
struct prev { float2 tex; };
struct pair { float4 a; float2 prev; };     // a member named like a type
struct zeros { float4 a; float2 b; bool q; float2x2 m; prev n; };

float4 extras(float4 a)
{
    pair p = pair(a.x, a.yz);               // a struct constructor: a.x fills a float4
    zeros z = (zeros)0;                     // cgc's zero cast
    const float3 flat[2] = {1, 2, 3, 4, 5, 6};   // brace elision (C1058)
    const float w[] = float[](0.25, 0.5);   // GLSL's array constructor, size from it
    vec2 v = vec2(mix(a.z, a.w, 0.25), fract(-1.25));
    mat2x3 m = mat2x3(1, 2, 3, 4, 5, 6);    // float2x3: two rows of three
    float prev = m[1].z;                    // a variable named like a type
    float3 row = float1x3(7, 8, 9);         // a one-row matrix as a vector
    float r = mod(-1.5, 1.0) + inversesqrt(4.0) + atan(0.0, -1.0);
    return float4(p.a.w + p.prev.y + z.a.x + z.m[1].y + z.n.tex.x,
                  flat[1].y + w[1] + v.x, v.y + prev + row.z, r);
}
"""


def _program(helpers: str, body: str) -> str:
    return VERTEX.format(helpers=helpers, body=body)


def _numpy(src: str, a: np.ndarray) -> np.ndarray:
    prog = load(cgpy.compile(src, stage="vertex").ir)
    n = len(a)
    pos = np.tile(np.float32([0, 0, 0, 1]), (n, 1))
    return prog.run_vertex({"POSITION": pos, "TEXCOORD0": a})["TEXCOORD0"]


@pytest.fixture(scope="module")
def gpu(gl_context):  # noqa: ANN001, ANN201
    fbo = gl_context.simple_framebuffer((1, 1))  # Mesa draws nothing without a framebuffer
    fbo.use()
    gl_context.extra = fbo
    yield gl_context
    fbo.release()


def _gpu(gl, src: str, a: np.ndarray) -> np.ndarray:  # noqa: ANN001
    program = cgpy.compile(src, stage="vertex").ir
    point = np.tile(np.float32([0, 0, 0, 1]), (len(a), 1))
    texcoord0 = attribute_location("TEXCOORD0")
    attributes = {
        leaf.binding: a if attribute_location(leaf.binding) == texcoord0 else point
        for leaf in program.inputs()
    }
    return run_vertex(gl, program, ["TEXCOORD0"], attributes, n=len(a))[:, 0]


SWITCH_SRC = _program(SWITCH, "    o = float4(pick(int(a.x)), 0, 0, 1);")
XOR_SRC = _program(XOR, "    o = xors(a);")
PACKED_SRC = _program(PACKED, "    o = float4(scale(a.xyz), 1);")
EXTRAS_SRC = _program(EXTRAS, "    o = extras(a);")

SWITCH_IN = np.array([[i, 0, 0, 1] for i in PICK], np.float32)
SWITCH_OUT = np.array([[PICK[i], 0, 0, 1] for i in PICK], np.float32)
XOR_IN = np.array([[0, 0, 0, 0], [1, 0, 1, 3], [0, 1, 0, 0], [1, 1, 1, 2]], np.float32)
XOR_OUT = np.array(
    [  # x^^y, v.x + 2 v.y, (k^^0) + 2 p, q
        [0, 1 + 0, 0 + 2, 1],
        [1, 0 + 2 * 1, 1 + 2, 1],
        [1, 1 + 2 * 1, 0 + 2, 1],
        [0, 0 + 0, 1 + 2, 1],
    ],
    np.float32,
)
PACKED_IN = np.array([[1, 2, 3, 0]], np.float32)
PACKED_OUT = np.array([[2, 4, 6, 1]], np.float32)

EXTRAS_IN = np.array([[1, 2, 3, 5]], np.float32)
EXTRAS_OUT = np.array(
    [[1 + 3 + 0 + 0 + 0, 5 + 0.5 + (3 + 0.25 * 2), 0.75 + 6 + 9, 0.5 + 0.5 + np.pi]], np.float32
)

CASES = [
    pytest.param(SWITCH_SRC, SWITCH_IN, SWITCH_OUT, id="switch"),
    pytest.param(XOR_SRC, XOR_IN, XOR_OUT, id="xor"),
    pytest.param(PACKED_SRC, PACKED_IN, PACKED_OUT, id="packed"),
    pytest.param(EXTRAS_SRC, EXTRAS_IN, EXTRAS_OUT, id="libretro-extras"),
]


@pytest.mark.parametrize(("src", "inputs", "expected"), CASES)
def test_numpy_backend_runs_it(src: str, inputs: np.ndarray, expected: np.ndarray) -> None:
    np.testing.assert_allclose(_numpy(src, inputs), expected, rtol=2e-7)


@pytest.mark.gl
@pytest.mark.parametrize(("src", "inputs", "expected"), CASES)
def test_gpu_runs_it(gpu, src: str, inputs: np.ndarray, expected: np.ndarray) -> None:  # noqa: ANN001
    np.testing.assert_allclose(_gpu(gpu, src, inputs), expected, rtol=2e-7)


def test_switch_glsl_is_structured() -> None:
    glsl = cgpy.compile(SWITCH_SRC, stage="vertex").glsl
    assert "switch" not in glsl.split("void main")[0].replace("switch_", "")  # lowered
    assert "switch_fall" in glsl


# ----------------------------------------------------------------------------- verdicts

_FRAG = """float4 main(float4 c : COLOR0, uniform int i, uniform float f, uniform int k,
            uniform bool b, uniform int2 v) : COLOR
{{
    float r = 0;
    {body}
    return r;
}}
"""

#: (body on line 5, cgc's verdict: None accepts, else the first error's line, cgpy's code,
#: the warning lines cgc gives)
VERDICTS = [
    ("switch (f) { case 1: r = 1; break; }", None, None),
    ("switch (b) { case true: r = 1; }", None, None),
    ("switch (i) { case 1.5: r = 1; case 1+2: r = 2; }", None, None),
    ("switch (i) { }", None, None),
    ("switch (i) { case 1: float q = 2; r = q; break; case 2: q = 3; r = q; }", None, None),
    ("switch (i) { r = 5; case 1: r = 1; }", None, "W1101"),
    ("switch (v) { case 1: r = 1; }", 5, "E1070"),
    ("switch (i) { case k: r = 1; break; }", 5, "E1072"),
    ("switch (i) { case 1: r = 1; break; case 1: r = 2; }", 5, "E1073"),
    ("switch (i) { default: r = 1; default: r = 2; }", 5, "E1073"),
    ("case 1: r = 2;", 5, "E0013"),
    ("switch (i) { case 1: r = 1; }  break;", 5, "E1040"),
    ("switch (i) { case 1: continue; }", 5, "E1041"),
    ("r = (b ^^ (c.x > 0)) ? 1 : 0;", None, None),
    ("packed float2 p = c.xy; r = p.x;", None, None),
    ("float2 a[2] = {1, 2, 3, 4}; r = a[1].y;", None, "W1102"),
    ("float3 a[2] = {1, 2, 3, 4, 5}; r = a[1].y;", 5, "E1021"),
    ("float a[2] = float[2](1, 2, 3); r = a[1];", 5, "E1074"),
    ("vec3 w = c.xyz; mat3 m = mat3(1,0,0, 0,1,0, 0,0,1); r = mul(m, w).x;", None, None),
    ("r = mix(c.x, c.y, 0.5) + fract(c.z) + mod(c.w, 2.0) + dFdx(c.x);", None, None),
]


#: where cgpy differs from cgc's glslf on purpose: cgc takes a continue in a switch outside any
#: loop and writes a GLSL ``continue`` outside a loop, which no GLSL compiler takes (its arbfp1
#: rejects it too, C5054); cgpy rejects it, as cgc rejects a bare continue (C1119)
CGC_DIFFERS = {"switch (i) { case 1: continue; }": None}


def _verdict_id(case: tuple[str, int | None, str | None]) -> str:
    return case[0][:40]


@pytest.mark.parametrize("case", VERDICTS, ids=_verdict_id)
def test_cgpy_verdict(case: tuple[str, int | None, str | None]) -> None:
    body, line, code = case
    src = _FRAG.format(body=body)
    if line is None:
        program = cgpy.compile(src, stage="fragment")
        assert [d.code for d in program.diagnostics] == ([code] if code else [])
        return
    with pytest.raises(CgError) as caught:
        cgpy.compile(src, stage="fragment")
    first = next(d for d in caught.value.diagnostics if d.is_error)
    assert (first.code, first.span.line if first.span else None) == (code, line)


@pytest.mark.cgc
@pytest.mark.skipif(not HAVE_CGC, reason="cgc (NVIDIA Cg Toolkit) is not installed")
@pytest.mark.parametrize("case", VERDICTS, ids=_verdict_id)
def test_cgc_gives_the_recorded_verdict(tmp_path, case: tuple[str, int | None, str | None]) -> None:  # noqa: ANN001
    body, line, code = case
    path = tmp_path / "t.cg"
    path.write_text(_FRAG.format(body=body))
    result = run_cgc(path, "glslf", "main")
    line = CGC_DIFFERS.get(body, line)
    assert result.first_error_line == line, result.stderr
    if line is None:
        assert bool(result.warnings) == (code is not None and code.startswith("W")), result.stderr
