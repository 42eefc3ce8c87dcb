"""The checker's cheaper steps per node must not change what it decides (issue 15, round
"sema4"):

* the answers about converting one type to another (equal, cost, truncation) remembered per
  pair of type objects (``sema/expressions._CONVERSIONS``), shared by ``coerce`` and overload
  ranking: a remembered answer still gives its warning and its error at every use;
* a member name's swizzle remembered per name (``_SWIZZLES``);
* the ``x_`` method found by one dict read per checker class (``_METHODS``), statements by class
  (``checker._STATEMENTS``, with the isinstance tests kept for a subclass);
* a local's or a parameter's name without the visibility test (only globals and functions are
  declared at a position);
* ``ScalarKind`` hashed by identity.
"""

from __future__ import annotations

import pickle

import pytest

import cgpy
from cgpy.core.diagnostics import CgError, DiagnosticBag
from cgpy.core.source import Span
from cgpy.frontend import ast
from cgpy.ir import nodes as ir
from cgpy.ir.types import FLOAT, ArrayType, ScalarKind, StructField, StructType, vec
from cgpy.ir.walk import walk
from cgpy.sema import expressions
from cgpy.sema.checker import Checker
from cgpy.sema.constness import is_constant
from cgpy.sema.reachability import CgcLenientExpressions
from cgpy.sema.values import Poison
from cgpy.stdlib.table import overloads as intrinsic_overloads

F3, F4 = vec(ScalarKind.FLOAT, 3), vec(ScalarKind.FLOAT, 4)


def _fragment(src: str) -> cgpy.CompiledProgram:
    return cgpy.compile(src, stage="fragment", name="t.cg")


def _errors(src: str) -> list[str]:
    with pytest.raises(CgError) as e:
        _fragment(src)
    return [f"{d.code} {d.span.line}:{d.span.col}" for d in e.value.diagnostics if d.is_error]


def test_a_conversion_answer_is_what_the_conversion_rules_say():
    s = StructType("S", (StructField("a", FLOAT),))
    _, _, equal, cost, truncates = expressions._conversion(F4, F3)
    assert (equal, truncates) == (False, True) and cost is not None and cost > 0
    assert expressions._conversion(F3, F4)[3] is None  # a vector never grows
    assert expressions._conversion(FLOAT, s)[3] is None
    # equal types that are two objects (an array type is made per declaration)
    a, b = ArrayType(FLOAT, 2), ArrayType(FLOAT, 2)
    assert a is not b
    assert expressions._conversion(a, b)[2:] == (True, 0, False)


def test_a_conversion_entry_is_trusted_only_for_its_own_objects():
    a, b = ArrayType(FLOAT, 2), ArrayType(FLOAT, 3)
    # an entry left under these ids by two other objects (ids are reused once freed)
    expressions._CONVERSIONS[(id(a), id(b))] = (FLOAT, FLOAT, True, 0, False)
    assert expressions._conversion(a, b)[2:] == (False, None, False)


def test_remembered_conversions_still_warn_and_fail_at_every_use():
    src = """
    float4 main(uniform float4 v) : COLOR {
        float3 a = v;
        float3 b = v;
        return float4(a + b, 1);
    }
    """
    expressions._CONVERSIONS.clear()
    cold = _fragment(src)
    warm = _fragment(src)  # every answer now remembered
    for p in (cold, warm):
        assert [d.code for d in p.diagnostics] == ["W1011", "W1011"]
        assert [d.span.line for d in p.diagnostics] == [3, 4]
    assert warm.glsl == cold.glsl
    bad = "struct S { float a; };\nfloat4 main(uniform S s) : COLOR { float f = s; return f; }"
    col = bad.splitlines()[1].index("= s;") + 3  # the value converted, 1-based
    assert _errors(bad) == _errors(bad) == [f"E1002 2:{col}"]


def test_overloads_are_ranked_by_the_remembered_costs():
    src = """
    float f(float3 x) { return 3; }
    float f(float4 x) { return 4; }
    float g(float2 x) { return 2; }
    float4 main(uniform float4 v, uniform half4 h) : COLOR {
        return float4(f(v), f(h), g(v), f(v.xyz));
    }
    """
    for _ in range(2):
        p = _fragment(src)
        calls = [n for n in walk(p.ir.entry.body) if isinstance(n, ir.Call)]
        assert [len(c.function.params) for c in calls] == [1, 1, 1, 1]
        assert [str(c.function.params[0].var.type) for c in calls] == [
            "float4", "float4", "float2", "float3"
        ]  # fmt: skip
        # a user function takes a longer vector, with cgc's C7011
        assert [d.code for d in p.diagnostics] == ["W1011"]


def test_a_call_error_still_names_the_argument_types():
    ambiguous = """
    float f(float2 x, half y) { return 1; }
    float f(half2 x, float y) { return 2; }
    float4 main(uniform int2 i, uniform int j) : COLOR { return f(i, j); }
    """
    with pytest.raises(CgError) as e:
        _fragment(ambiguous)
    assert "E1025" in str(e.value) and "with (int2, int)" in str(e.value)
    none = "float4 main(uniform float4x4 m) : COLOR { return normalize(m); }"
    with pytest.raises(CgError) as e:
        _fragment(none)
    assert "E1024" in str(e.value) and "takes (float4x4)" in str(e.value)


def test_swizzles_remembered_per_name_are_checked_against_each_type():
    src = "float4 main(uniform float3 v) : COLOR { return float4(v.xgb, v.MEMBER); }"
    col = src.index("MEMBER") + 1  # where the member's name starts, 1-based
    for _ in range(2):
        assert "E1016" not in _fragment(src.replace("MEMBER", "x")).render_diagnostics()
        assert _errors(src.replace("MEMBER", "w")) == [f"E1016 1:{col}"]  # past a float3
        assert _errors(src.replace("MEMBER", "xk")) == [f"E1016 1:{col}"]  # not a swizzle
    assert expressions._SWIZZLES["xgb"] == (0, 1, 2)
    assert expressions._SWIZZLES["xk"] is None


def test_each_checker_class_has_its_own_methods():
    # the lenient checker of an unreached body with an error, and the strict one
    src = """
    float unused() { return undeclared_name; }
    float4 main(uniform float4 v) : COLOR { return v; }
    """
    p = _fragment(src)
    assert [d.code for d in p.diagnostics] == ["W1100"]
    assert expressions._METHODS[CgcLenientExpressions][ast.Name] is CgcLenientExpressions.x_Name
    strict = expressions._METHODS[expressions.ExpressionChecker][ast.Name]
    assert strict is expressions.ExpressionChecker.x_Name


def test_statements_by_class_and_by_subclass():
    span = Span("t.cg", 1, 1)
    checker = Checker(DiagnosticBag())

    class Other(ast.Stmt):
        pass

    class MyBreak(ast.BreakStmt):
        pass

    with pytest.raises(Poison):
        checker.statement(Other(span))
    assert [d.code for d in checker.diags.items] == ["E1099"]
    with pytest.raises(Poison):
        checker.statement(ast.BreakStmt(span))  # outside a loop
    checker.loop_depth = 1
    assert [type(s) for s in checker.statement(MyBreak(span))] == [ir.Break]


def test_names_of_locals_globals_and_later_globals():
    src = """
    float g = 2;
    float f(float g2) { float g = 1; return g + g2; }
    float4 main(uniform float4 v) : COLOR { return v * f(g); }
    """
    p = _fragment(src)
    f = next(fn for fn in p.ir.functions if fn.name == "f")
    refs = [n.var for n in walk(f.body) if isinstance(n, ir.VarRef)]
    assert [(v.name, v.storage) for v in refs] == [
        ("g", ir.Storage.LOCAL), ("g2", ir.Storage.PARAM)
    ]  # fmt: skip
    later = """
    float f() { return h; }
    float h = 1;
    float4 main(uniform float4 v) : COLOR { return v * f(); }
    """
    assert _errors(later) == ["E1001 2:24"]


def test_a_literal_is_constant_without_a_walk_and_a_variable_is_not():
    var = ir.Variable("x", FLOAT, ir.Storage.GLOBAL)
    assert is_constant(ir.Constant(FLOAT, 1.0), set())
    assert not is_constant(ir.VarRef(var), set())
    assert is_constant(ir.VarRef(var), {var})


def test_scalar_kinds_hash_by_identity_and_stay_enum_members():
    assert hash(ScalarKind.HALF) == object.__hash__(ScalarKind.HALF)
    assert {ScalarKind.INT: 1}[ScalarKind("int")] == 1
    assert pickle.loads(pickle.dumps(ScalarKind.BOOL)) is ScalarKind.BOOL
    assert vec(ScalarKind.HALF, 2) == vec(ScalarKind("half"), 2)


def test_a_glsl_alias_has_one_overload_tuple_and_its_choice_is_remembered():
    assert intrinsic_overloads("mix") is intrinsic_overloads("mix")
    assert [ov.name for ov in intrinsic_overloads("mix")] == [
        ov.name for ov in intrinsic_overloads("lerp")
    ]
    expressions._INTRINSIC_CHOICE.clear()
    src = "float4 main(uniform float4 a, uniform float4 b) : COLOR { return mix(a, b, 0.5); }"
    p = _fragment(src)
    keys = [k for k in expressions._INTRINSIC_CHOICE if k[0] == "mix"]
    assert len(keys) == 1 and keys[0][1] == id(intrinsic_overloads("mix"))
    call = next(n for n in walk(p.ir.entry.body) if isinstance(n, ir.IntrinsicCall))
    assert call.overload.name == "lerp" and str(call.type) == "float4"


@pytest.mark.parametrize(
    "decl",
    ["static extern float x;", "extern float x = 1;", "inline float x = 1;",
     "static static float x = 1;"],
)  # fmt: skip
def test_storage_class_rules_still_apply_where_a_storage_class_is_written(decl: str):
    for where in ("global", "local"):
        src = f"float4 main(uniform float4 v) : COLOR {{ {decl} return v * x; }}"
        if where == "global":
            src = f"{decl}\nfloat4 main(uniform float4 v) : COLOR {{ return v * x; }}"
        with pytest.raises(CgError) as e:
            _fragment(src)
        assert [d.code for d in e.value.diagnostics if d.is_error] == ["E1048"], (where, decl)


def test_const_and_plain_locals_have_no_storage_class_errors():
    src = "float4 main(uniform float4 v) : COLOR { const float a = 1; float b = 2; return v*a*b; }"
    assert [d.code for d in _fragment(src).diagnostics] == []
