"""``arithmetic=`` (``cgpy/sema/arithmetic.py``): the assembly profiles' division and square
root, lowered in the IR for both backends.

The IR-level tests check what the pass makes of each construct (cgc's listings in arbfp1 and
gp5fp are the reference: ``x / y`` is ``MUL x, RCP(y)``, gp5 keeps ``DIV.F`` for a scalar by a
scalar, ``sqrt`` is ``RCP(RSQ(|x|))``, ...); the value tests run the programs on the NumPy
backend and on the GPU and check every lane bit for bit against float32 arithmetic worked out
here, on inputs where ``x / y`` and ``x * (1 / y)`` differ (so that the tests can fail)."""

from __future__ import annotations

import numpy as np
import pytest
from cgdiff_fragment import GlFragmentRunner, wpos_lanes

import cgpy
from cgpy.backends.numpy import backend as numpy_backend
from cgpy.core.diagnostics import CgError
from cgpy.ir import nodes as ir
from cgpy.ir.walk import walk

F = np.float32


def nodes(src: str, arithmetic: str, kind: type) -> list:
    prog = cgpy.compile(src, stage="fragment", arithmetic=arithmetic)
    assert prog.ir.entry.body is not None
    found = []
    for fn in prog.ir.functions:
        if fn.body is not None:
            found += [n for n in walk(fn.body) if isinstance(n, kind)]
    return found


def divisions(src: str, arithmetic: str) -> list[ir.Binary]:
    return [b for b in nodes(src, arithmetic, ir.Binary) if b.op is ir.BinaryOp.DIV]


def is_one(e: ir.Expr) -> bool:
    if isinstance(e, ir.Convert):
        e = e.operand
    return isinstance(e, ir.Constant) and e.value == 1.0


def calls(src: str, arithmetic: str) -> list[str]:
    return [c.name for c in nodes(src, arithmetic, ir.IntrinsicCall)]


VEC = """float4 main(uniform float2 t, uniform float2 s) : COLOR { return (t / s).xyxy; }"""
SCALAR = """float4 main(uniform float a, uniform float b) : COLOR { return a / b; }"""


# --- what the pass writes ----------------------------------------------------------------------


def test_glsl_keeps_every_division() -> None:
    (div,) = divisions(VEC, "glsl")
    assert not is_one(div.left)


@pytest.mark.parametrize("arithmetic", ["arbfp1", "gp5"])
def test_a_vector_division_is_a_product_with_the_reciprocal(arithmetic: str) -> None:
    binaries = nodes(VEC, arithmetic, ir.Binary)
    (div,) = [b for b in binaries if b.op is ir.BinaryOp.DIV]
    assert is_one(div.left)  # RCP(s)
    products = [b for b in binaries if b.op is ir.BinaryOp.MUL]
    assert len(products) == 1 and products[0].right is div  # t * RCP(s)


def test_a_scalar_by_a_scalar_divides_in_gp5_only() -> None:
    assert not is_one(divisions(SCALAR, "gp5")[0].left)  # DIV.F
    assert is_one(divisions(SCALAR, "arbfp1")[0].left)  # RCP, MUL


def test_a_reciprocal_stays_one_rcp() -> None:
    src = "float4 main(uniform float2 s) : COLOR { return (1.0 / s).xyxy; }"
    (div,) = divisions(src, "arbfp1")
    assert is_one(div.left)
    assert not [b for b in nodes(src, "arbfp1", ir.Binary) if b.op is ir.BinaryOp.MUL]


def test_a_compound_division_is_lowered_once() -> None:
    """``x /= y`` is ``x = x / y`` with one ``x`` node: the pass meets it twice and must make
    one RCP, not RCP of RCP."""
    src = """float4 main(uniform float2 s, uniform float2 t) : COLOR {
    float2 x = t; x /= s; x.y /= 3.0; return x.xyxy; }"""
    divs = divisions(src, "arbfp1")
    assert len(divs) == 2 and all(is_one(d.left) for d in divs)
    assert all(not isinstance(d.right, ir.Binary) for d in divs)


def test_a_division_by_a_smeared_scalar_takes_one_reciprocal() -> None:
    src = "float4 main(uniform float2 t, uniform float a) : COLOR { return (t / a).xyxy; }"
    (div,) = divisions(src, "arbfp1")
    assert div.type == div.right.type and not hasattr(div.type, "size")  # a scalar RCP


@pytest.mark.parametrize("divisor", ["16", "a", "int2(16, 16)"])
def test_a_division_by_an_integer_is_by_its_float(divisor: str) -> None:
    """``v / 16`` smears (and converts) the int 16: its reciprocal is 1/16, not the integer
    1 / 16 (adaptive-sharpen's blur was black)."""
    src = f"float4 main(uniform float2 v, uniform int a) : COLOR {{ return (v / {divisor}).xyxy; }}"
    compiled = cgpy.compile(src, stage="fragment", arithmetic="arbfp1")
    out = numpy_backend.load(compiled.ir).run_fragment(
        {"WPOS": wpos_lanes(2, 2)}, {"v": np.array([8.0, 4.0], F), "a": np.array(16, np.int32)}
    )
    got = np.asarray(out["COLOR0"], np.float32).reshape(-1, 4)[0]
    assert got.tolist() == [0.5, 0.25, 0.5, 0.25]


def test_a_quotient_of_constants_is_left_to_fold() -> None:
    """cgc folds ``4.0 * PI / 15.0`` when it compiles: a division, not ``* RCP`` (ntsc's
    chroma frequency moved a level with it)."""
    src = """#define PI 3.14159265
    float4 main(uniform float x) : COLOR { return x * (4.0 * PI / 15.0); }"""
    divs = divisions(src, "arbfp1")
    assert divs and not any(is_one(d.left) for d in divs)


def test_integer_division_is_left_alone() -> None:
    src = "float4 main(uniform int a, uniform int b) : COLOR { return a / b; }"
    (div,) = divisions(src, "arbfp1")
    assert not is_one(div.left)


def test_square_roots_take_the_absolute_value() -> None:
    src = """float4 main(uniform float a, uniform float b) : COLOR {
    return float4(sqrt(a), rsqrt(b), pow(a, 0.5), 0); }"""
    assert sorted(calls(src, "glsl")) == ["rsqrt", "rsqrt", "sqrt"]  # pow(a, 0.5): 1/rsqrt
    # pow(a, 0.5) is RCP(RSQ(a)) in cgc: a square root too
    assert sorted(calls(src, "arbfp1")) == ["abs", "abs", "abs", "rsqrt", "sqrt", "sqrt"]


def test_exp_is_cgcs_pow_of_e() -> None:
    src = "float4 main(uniform float4 a) : COLOR { return exp(a); }"
    assert calls(src, "arbfp1") == ["pow"]
    assert calls(src, "glsl") == ["exp"]


@pytest.mark.parametrize("call", ["fmod(t, s)", "smoothstep(s, s + 1.0, t)", "tan(t)",
                                  "mod(t, s)"])  # fmt: skip
def test_intrinsics_that_divide_divide_by_rcp(call: str) -> None:
    src = f"float4 main(uniform float2 t, uniform float2 s) : COLOR {{ return {call}.xyxy; }}"
    assert divisions(src, "arbfp1") and all(is_one(d.left) for d in divisions(src, "arbfp1"))


def test_an_argument_with_effects_is_not_evaluated_twice() -> None:
    """fmod reads y twice once lowered; a y that writes keeps the library's fmod."""
    src = """float4 main(uniform float2 t, uniform float2 s) : COLOR {
    float2 y = s; float2 r = fmod(t, y += 1.0); return (r + y).xyxy; }"""
    assert "fmod" in calls(src, "arbfp1")
    assert not divisions(src, "arbfp1")  # the library's own division stays inside fmod


def test_an_unknown_arithmetic_is_e3830() -> None:
    with pytest.raises(CgError) as e:
        cgpy.compile("float4 main() : COLOR { return 1; }", arithmetic="fp40")
    assert e.value.diagnostics[0].code == "E3830"


# --- what the backends compute -----------------------------------------------------------------

#: x, y and z from the pixel position: products of float32 numbers both backends round alike
VALUES = """float4 main(float4 wpos : WPOS) : COLOR {
    float x = wpos.x * 0.37 + wpos.y * 0.011;
    float y = wpos.y * 0.173 + wpos.x * 0.0071 + 0.05;
    return float4(x, y, EXPR);
}
"""
SIZE = (16, 16)


def expected(x: np.ndarray, y: np.ndarray, arithmetic: str) -> dict[str, np.ndarray]:
    one = F(1)
    q = x * (one / y) if arithmetic == "arbfp1" else x / y
    z = x - F(3)  # negative on some lanes
    with np.errstate(invalid="ignore"):  # glsl: NaN below zero
        root = np.sqrt(np.abs(z)) if arithmetic == "arbfp1" else np.sqrt(z)
    return {"x / y, 0": q, "sqrt(x - 3.0), 0": root}


def numpy_lanes(compiled: cgpy.CompiledProgram) -> np.ndarray:
    out = numpy_backend.load(compiled.ir).run_fragment({"WPOS": wpos_lanes(*SIZE)}, {})
    return np.asarray(out["COLOR0"], np.float32).reshape(-1, 4)


def check(lanes: np.ndarray, expr: str, arithmetic: str) -> None:
    x, y = lanes[:, 0], lanes[:, 1]
    want = expected(x, y, arithmetic)[expr]
    got = lanes[:, 2]
    same = (got == want) | (np.isnan(got) & np.isnan(want))
    assert same.all(), f"{np.count_nonzero(~same)} of {same.size} lanes differ"


def test_the_inputs_tell_the_two_divisions_apart() -> None:
    lanes = numpy_lanes(cgpy.compile(VALUES.replace("EXPR", "0, 0"), stage="fragment"))
    x, y = lanes[:, 0], lanes[:, 1]
    assert np.count_nonzero(x / y != x * (F(1) / y)) > 10
    assert np.count_nonzero(x < 3) > 10


@pytest.mark.parametrize("arithmetic", ["glsl", "arbfp1"])
@pytest.mark.parametrize("expr", ["x / y, 0", "sqrt(x - 3.0), 0"])
def test_the_numpy_backend_computes_the_lowered_arithmetic(arithmetic: str, expr: str) -> None:
    compiled = cgpy.compile(VALUES.replace("EXPR", expr), stage="fragment", arithmetic=arithmetic)
    check(numpy_lanes(compiled), expr, arithmetic)


@pytest.mark.gl
@pytest.mark.parametrize("arithmetic", ["glsl", "arbfp1"])
@pytest.mark.parametrize("expr", ["x / y, 0", "sqrt(x - 3.0), 0"])
def test_the_gpu_computes_the_lowered_arithmetic(gl_context, arithmetic: str, expr: str) -> None:
    """Mesa does not fold ``x * (1.0 / y)`` back into ``x / y`` (nor the other way)."""
    runner = GlFragmentRunner(gl_context, SIZE)
    compiled = cgpy.compile(VALUES.replace("EXPR", expr), stage="fragment", arithmetic=arithmetic)
    check(runner.run(compiled, {}), expr, arithmetic)


@pytest.mark.parametrize(
    "expr, factor",
    [("(x * 3.1) * 7.3", F(3.1) * F(7.3)), ("3.1 * (x * 7.3)", F(7.3) * F(3.1)),
     ("x * 481344.0 / 11.0", F(481344) * (F(1) / F(11))), ("x / 7.0 * 3.0", (F(1) / F(7)) * F(3))],
)  # fmt: skip
def test_the_constants_of_a_product_are_multiplied_first(expr: str, factor: np.float32) -> None:
    """cgc's arbfp1 listing of each is ``MUL x, c`` with c the constants' float32 product
    (22.629999, 43758.547, 0.42857146): one rounding of ``x``, not two."""
    src = VALUES.replace("EXPR", f"{expr}, 0")
    lanes = numpy_lanes(cgpy.compile(src, stage="fragment", arithmetic="arbfp1"))
    x = lanes[:, 0]
    assert (lanes[:, 2] == x * factor).all()
    glsl = numpy_lanes(cgpy.compile(src, stage="fragment", arithmetic="glsl"))
    assert (glsl[:, 2] != x * factor).any()  # the lanes tell the two orders apart
