"""The checker: Cg's typing rules as cgc applies them, and the typed IR they produce."""

from __future__ import annotations

import pytest

import cgpy
from cgpy.core.diagnostics import CgError
from cgpy.ir import nodes as ir
from cgpy.ir.types import BOOL, FLOAT, INT, MatrixType, ScalarKind, ScalarType, VectorType
from cgpy.ir.walk import walk

VS = "void main(float4 p : POSITION, out float4 o : POSITION{params}) {{ {body} o = p; }}"


def vertex(body: str, params: str = "") -> cgpy.CompiledProgram:
    return cgpy.compile(VS.format(body=body, params=params), name="t.cg")


def errors(src: str, **kw) -> list:
    with pytest.raises(CgError) as e:
        cgpy.compile(src, name="t.cg", **kw)
    return [d for d in e.value.diagnostics if d.is_error]


def decl_init(program: cgpy.CompiledProgram, name: str) -> ir.Expr:
    for n in walk(program.ir.entry.body):
        if isinstance(n, ir.VarDecl) and n.var.name == name:
            return n.init
    raise AssertionError(name)


def test_truncation_warns_like_cgc_c7011():
    p = vertex("float3 v = p; float s = p;")
    codes = [d.code for d in p.diagnostics]
    assert codes == ["W1011", "W1011"]
    init = decl_init(p, "v")
    assert isinstance(init, ir.Convert) and init.kind is ir.ConvertKind.TRUNCATE


def test_scalar_smears_and_kinds_convert_silently():
    p = vertex("float2 v = 3; bool b = 1.5; int i = 2.7;")
    assert not p.diagnostics
    v = decl_init(p, "v")
    assert v.type == VectorType(ScalarKind.FLOAT, 2)


def test_float1_does_not_smear():
    errs = errors(VS.format(body="float1 o1 = 2; float3 c = 1; float3 b = o1 + c;", params=""))
    assert errs and errs[0].span.line == 1 and "float1" in errs[0].message


def test_vector_operands_truncate_to_the_shorter():
    p = vertex("float3 c = 1; float3 a = p + c;")
    a = decl_init(p, "a")
    assert isinstance(a, ir.Binary) and a.type == VectorType(ScalarKind.FLOAT, 3)
    assert [d.code for d in p.diagnostics] == ["W1011"]


def test_matrix_to_vector_is_an_error():
    errs = errors(VS.format(body="float2x2 m = float2x2(1,2,3,4); float4 r = m;", params=""))
    assert errs[0].code == "E1002"


def test_comparisons_are_componentwise_and_select_per_component():
    p = vertex("float3 a = 1; float3 b = 2; bool3 e = a < b; float3 s = e ? a : b;")
    e = decl_init(p, "e")
    assert isinstance(e, ir.Binary) and e.type == VectorType(ScalarKind.BOOL, 3)
    s = decl_init(p, "s")
    assert isinstance(s, ir.Select) and s.cond.type == VectorType(ScalarKind.BOOL, 3)


def test_multiplication_is_componentwise_even_for_matrices():
    p = vertex("float4x4 a = 1; float4x4 b = 2; float4x4 c = a * b;", ", uniform float4x4 m")
    c = decl_init(p, "c")
    assert isinstance(c, ir.Binary) and c.op is ir.BinaryOp.MUL
    assert c.type == MatrixType(ScalarKind.FLOAT, 4, 4)


def test_matrix_swizzles_both_spellings():
    p = vertex("float2 d = m._m00_m11; float e = m._12;", ", uniform float4x4 m")
    d = decl_init(p, "d")
    assert isinstance(d, ir.MatrixSwizzle) and d.elements == ((0, 0), (1, 1))
    e = decl_init(p, "e")
    assert e.elements == ((0, 1),)  # 1-based: row 1, column 2


def test_swizzles_on_scalars_and_rgba():
    p = vertex("float s = 2; float3 v = s.xxx; float2 w = p.ra;")
    assert decl_init(p, "v").components == (0, 0, 0)
    assert decl_init(p, "w").components == (0, 3)


def test_bad_swizzles():
    # p.xq is valid (stpq is a swizzle set in cgc 3.1, tests/test_cgc_verdict.py); k is not
    errs = errors(VS.format(body="float2 z = p.xk; float3 a = 1; float b = a.w;", params=""))
    assert [e.code for e in errs] == ["E1016", "E1016"]


def test_cast_takes_upper_left_block():
    p = vertex("float3x3 n = (float3x3)m; float2 t = (float2)p;", ", uniform float4x4 m")
    n = decl_init(p, "n")
    assert isinstance(n, ir.Convert) and n.kind is ir.ConvertKind.MATRIX_BLOCK
    assert not p.diagnostics  # explicit casts do not warn


def test_constructors_flatten_their_arguments():
    p = vertex("float2 a = 1; float4 q = float4(a, a); float3x3 r = float3x3(p.xyz, p.xyz, p.xyz);")
    q = decl_init(p, "q")
    assert isinstance(q, ir.Construct) and [x.type for x in q.args] == [a.type for a in q.args]
    errs = errors(VS.format(body="float4 q = float4(1, 2, 3);", params=""))
    assert errs[0].code == "E1018"


def test_brace_initialisers():
    p = vertex("float3x3 k = {1,2,3,4,5,6,7,8,9}; float a[3] = {1, 2, 3};")
    assert decl_init(p, "k").type == MatrixType(ScalarKind.FLOAT, 3, 3)
    errs = errors(VS.format(body="float2 w = {1, 2, 3};", params=""))
    assert errs[0].code == "E1021"


def test_compound_assignment_and_increments_are_lowered():
    p = vertex("float x = 1; x += 2; int i = 0; i++; p.xy *= 2;")
    stmts = [n for n in walk(p.ir.entry.body) if isinstance(n, ir.ExprStmt)]
    kinds = [type(s.expr).__name__ for s in stmts]
    assert kinds[:3] == ["Assign", "Assign", "Assign"]
    assert all(isinstance(s.expr.value, ir.Binary) for s in stmts[:3])
    assert not any(isinstance(n, ir.IncDec) for n in walk(p.ir.entry.body))


def test_modulo_needs_integers_like_cgc():
    errs = errors(VS.format(body="float f = 7 % 3.5;", params=""))
    assert errs[0].code == "E1009"


def test_integer_and_bool_literal_types():
    p = vertex("int i = 7 / 2; bool b = true; float f = 1.5h;")
    assert decl_init(p, "i").type == INT
    assert decl_init(p, "b").type == BOOL
    assert decl_init(p, "f").type == FLOAT


def test_overloads_choose_the_closest_match():
    src = """
    float f(float x) { return 1; }
    float f(float3 x) { return 3; }
    float f(int x) { return 2; }
    void main(float4 p : POSITION, out float4 o : POSITION) {
        float a = f(1.0); float b = f(p.xyz); float c = f(2); o = p * a * b * c; }
    """
    p = cgpy.compile(src)
    calls = [n for n in walk(p.ir.entry.body) if isinstance(n, ir.Call)]
    chosen = [c.function.params[0].var.type for c in calls]
    assert chosen == [FLOAT, VectorType(ScalarKind.FLOAT, 3), INT]
    assert len({c.function.unique_name for c in calls}) == 3


def test_no_matching_overload_lists_candidates():
    src = """float f(float2 x) { return 1; }
    void main(float4 p : POSITION, out float4 o : POSITION) { o = f(p.xy, 1); }"""
    (e,) = errors(src)
    assert e.code == "E1024" and e.span.line == 2 and "f(float2)" in e.notes[0]


def test_several_errors_at_once():
    src = """void main(float4 p : POSITION, out float4 o : POSITION) {
        y = 3;
        float2 z = p.xk;
        o = undefined_fn(p);
    }"""
    errs = errors(src)
    assert [(e.code, e.span.line) for e in errs] == [("E1001", 2), ("E1016", 3), ("E1023", 4)]


def test_const_and_out_arguments():
    src = """void g(out float x) { x = 1; }
    void main(float4 p : POSITION, out float4 o : POSITION) {
        const float k = 2; k = 3; g(k); g(p.x + 1); o = p; }"""
    assert [e.code for e in errors(src)] == ["E1011", "E1011", "E1026"]


def test_break_outside_loop_and_condition_must_be_scalar():
    src = """void main(float4 p : POSITION, out float4 o : POSITION) {
        break;
        if (p.xy) o = p;
        o = p; }"""
    assert [(e.code, e.span.line) for e in errors(src)] == [("E1040", 2), ("E1004", 3)]


def test_recursion_is_rejected():
    src = """float f(float x) { return f(x); }
    void main(float4 p : POSITION, out float4 o : POSITION) { o = f(p.x); }"""
    assert errors(src)[0].code == "E2003"


def test_array_sizes_from_constants():
    # static: cgc takes a plain const local for a variable here (tests/test_cgc_verdict.py)
    p = vertex("static const int N = 2 + 1; float a[N]; float b[] = {1, 2}; a[0] = b[1];")
    sizes = [
        n.var.type.size
        for n in walk(p.ir.entry.body)
        if isinstance(n, ir.VarDecl) and n.var.name in "ab"
    ]
    assert sizes == [3, 2]


def test_uniform_parameter_can_be_assigned_like_cgc_allows():
    p = vertex("c = p;", ", uniform float4 c")
    assert not [d for d in p.diagnostics if d.is_error]


def _intrinsic_calls(program: cgpy.CompiledProgram) -> list[ir.IntrinsicCall]:
    return [n for n in walk(program.ir.entry.body) if isinstance(n, ir.IntrinsicCall)]


def test_intrinsic_calls_carry_the_overload_sema_chose():
    """The IR records the chosen overload, bound to its table entry, so no backend resolves it
    again: dot on float3, on float4 and on half2 are three overloads; tex2D's plain,
    shadow-compare and derivative forms are three more."""
    from cgpy.stdlib import table as stdlib

    f2, f3, f4 = (VectorType(ScalarKind.FLOAT, n) for n in (2, 3, 4))
    h2 = VectorType(ScalarKind.HALF, 2)
    p = cgpy.compile(
        """float4 main(float4 uv : TEXCOORD0, uniform sampler2D s, uniform half2 h) : COLOR {
            float a = dot(uv.xyz, uv.xyz);
            float b = dot(uv, uv);
            float c = dot(h, h);
            float4 t = tex2D(s, uv.xy);
            float4 z = tex2D(s, uv.xyz);
            float4 d = tex2D(s, uv.xy, uv.zw, uv.wz);
            return float4(a, b, c, 0) + t + z + d;
        }""",
        name="t.cg",
    )
    calls = _intrinsic_calls(p)
    sampler = p.ir.uniforms()[0].type
    expected = [
        stdlib.find_overload("dot", (f3, f3)),
        stdlib.find_overload("dot", (f4, f4)),
        stdlib.find_overload("dot", (h2, h2)),
        stdlib.find_overload("tex2D", (sampler, f2)),
        stdlib.find_overload("tex2D", (sampler, f3)),
        stdlib.find_overload("tex2D", (sampler, f2, f2, f2)),
    ]
    assert [c.overload for c in calls] == expected
    # the very records of the table, each leading to its entry
    assert all(c.overload is ov for c, ov in zip(calls, expected, strict=True))
    assert {c.overload.entry.name for c in calls} == {"dot", "tex2D"}
    assert calls[0].overload.entry is stdlib.INTRINSICS["dot"]
    assert [c.overload.result for c in calls] == [FLOAT, FLOAT, ScalarType(ScalarKind.HALF)] + [
        f4
    ] * 3
    assert [c.overload.shadow for c in calls[3:]] == [False, True, False]
    assert [c.param_types for c in calls] == [ov.params for ov in expected]


def test_out_parameters_come_from_the_recorded_overload():
    p = vertex("float w; float f = modf(p.x, w); float s, c; sincos(p.y, s, c);")
    modf, sincos = _intrinsic_calls(p)
    assert modf.overload.out_params == {1} and sincos.overload.out_params == {1, 2}
