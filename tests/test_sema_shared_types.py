"""The checker's speed-ups that must not change what it decides (issue 15, round "sema3"):

* one shared object per scalar, vector and matrix type (``ir/types``: ``scalar``, ``vec``,
  ``mat``), handed out by the type-name parser, ``with_kind``, the standard library's table and
  the checker's swizzles;
* the operand shapes of the arithmetic and comparison operators remembered per (operator,
  operand types, literal flags) across compiles (``sema/expressions._OPERAND_SHAPES``): a
  remembered answer still makes its conversions and warnings, and a literal operand is told
  apart from a variable of the same type;
* ``build_program``'s one walk per body for the used globals and the sampler analysis
  (``sema/samplers.function_facts``).
"""

from __future__ import annotations

import pytest

import cgpy
from cgpy.api import CompiledProgram
from cgpy.core.diagnostics import CgError
from cgpy.ir import nodes as ir
from cgpy.ir.types import (
    BOOL,
    FLOAT,
    HALF,
    INT,
    MatrixType,
    ScalarKind,
    VectorType,
    mat,
    parse_type_name,
    scalar,
    vec,
    with_kind,
)
from cgpy.ir.walk import walk
from cgpy.sema import expressions
from cgpy.sema.samplers import function_facts, needs_resolution
from cgpy.stdlib.table import overloads as intrinsic_overloads


def test_type_names_and_with_kind_give_the_shared_objects():
    assert parse_type_name("float") is FLOAT is scalar(ScalarKind.FLOAT)
    assert parse_type_name("int") is INT and parse_type_name("bool") is BOOL
    assert parse_type_name("half3") is vec(ScalarKind.HALF, 3)
    assert parse_type_name("float3x4") is mat(ScalarKind.FLOAT, 3, 4)
    assert with_kind(parse_type_name("float4"), ScalarKind.BOOL) is parse_type_name("bool4")
    assert with_kind(parse_type_name("float2x3"), ScalarKind.INT) is parse_type_name("int2x3")
    assert with_kind(HALF, ScalarKind.FLOAT) is FLOAT
    # still values: a new object is equal to the shared one (and hashes alike)
    assert VectorType(ScalarKind.FLOAT, 4) == vec(ScalarKind.FLOAT, 4)
    assert hash(MatrixType(ScalarKind.INT, 2, 2)) == hash(mat(ScalarKind.INT, 2, 2))
    # sizes the shared tables do not hold are made as before
    assert vec(ScalarKind.FLOAT, 5) == VectorType(ScalarKind.FLOAT, 5)


def test_the_standard_library_table_uses_the_shared_objects():
    shared = {id(parse_type_name(n)) for n in ("float", "float1", "float2", "float3", "float4")}
    dots = [ov for ov in intrinsic_overloads("dot") if ov.result == FLOAT]
    assert dots and all(ov.result is FLOAT for ov in dots)
    for ov in intrinsic_overloads("normalize"):
        if ov.result.cg_name.startswith("float"):
            assert id(ov.result) in shared and all(id(p) in shared for p in ov.params)


def _binaries(program: CompiledProgram) -> list[ir.Binary]:
    body = program.ir.entry.body
    assert body is not None
    return [n for n in walk(body) if isinstance(n, ir.Binary)]


_MIXED = """
float4 main(float4 c : COLOR0, uniform half h, uniform float f, uniform int i) : COLOR {
    half a = h * f;      // half by float: float
    half b = h * 2.0;    // half by a float literal: half (the literal takes the other's kind)
    half d = 2.0 * h;
    float e = f * 2.0;
    bool t = i < 3.5;    // int by a float literal: float
    bool u = i < i;
    float3 v = c.xyz + c; // float3 + float4: float3, with a warning (C7011)
    float3 w = c.xyz + c; // the same again: warned again
    int k = i + true;    // bool in arithmetic: int
    return float4(a, b, d, e) + t + u + v.x + w.x + k;
}
"""


def _shapes(program: CompiledProgram) -> list[tuple[str, str, str, str]]:
    return [
        (str(b.type), b.op.value, str(b.left.type), str(b.right.type)) for b in _binaries(program)
    ]


def test_operator_types_are_the_same_with_the_shapes_remembered_or_not():
    expressions._OPERAND_SHAPES.clear()
    cold = cgpy.compile(_MIXED, stage="fragment")
    warm = cgpy.compile(_MIXED, stage="fragment")  # every operator's shape now remembered
    assert _shapes(warm) == _shapes(cold)
    assert cold.render_diagnostics() == warm.render_diagnostics()
    shapes = _shapes(warm)
    # what cgc's rules give (not read from the output): the literal takes the variable's kind
    assert ("float", "*", "float", "float") in shapes  # h * f
    assert shapes.count(("half", "*", "half", "half")) == 2  # h * 2.0 and 2.0 * h
    assert ("bool", "<", "float", "float") in shapes  # i < 3.5
    assert ("bool", "<", "int", "int") in shapes
    assert ("int", "+", "int", "int") in shapes  # i + true
    assert shapes.count(("float3", "+", "float3", "float3")) == 2
    # both truncations are warned about, the second from a remembered shape
    assert sum("W1011" in d.code for d in warm.diagnostics) == 2


def test_a_remembered_shape_still_converts_its_operands():
    src = """
    float4 main(uniform float f, uniform float4 v) : COLOR { return v * f + f * v; }
    """
    cgpy.compile(src, stage="fragment")
    again = cgpy.compile(src, stage="fragment")
    for b in _binaries(again):
        assert b.left.type == b.right.type == b.type  # the scalar smeared by a Convert
    converts = [n for n in walk(again.ir.entry.body) if isinstance(n, ir.Convert)]
    assert len(converts) == 2


def test_an_operator_error_is_reported_each_time():
    src = "float4 main(uniform float2 a, uniform float2x2 m) : COLOR { return (a + m).xxxx; }"
    for _ in range(2):
        with pytest.raises(CgError) as e:
            cgpy.compile(src, stage="fragment")
        assert "E1008" in str(e.value)


_GLOBALS = """
uniform float4 used_by_helper;
uniform float4 unused;
uniform float4 read_by_init;
static float4 derived = read_by_init * 2.0;
uniform sampler2D tex;
float4 helper() { return used_by_helper; }
float4 never_called() { return unused; }
float4 main(float2 uv : TEXCOORD0) : COLOR {
    return helper() + derived + tex2D(tex, uv);
}
"""


def test_the_used_globals_come_from_the_walks_of_the_reached_bodies():
    program = cgpy.compile(_GLOBALS, stage="fragment")
    names = [g.var.name for g in program.ir.globals]
    assert names == ["used_by_helper", "read_by_init", "derived", "tex"]
    facts = function_facts(program.ir.functions)
    assert set(facts) == {f for f in program.ir.functions if f.body is not None}
    assert needs_resolution(program.ir, facts) is needs_resolution(program.ir) is False
