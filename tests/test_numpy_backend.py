"""The NumPy backend: Cg programs run per lane under execution masks, checked against NumPy
expectations computed independently (plain per-lane Python or vectorised NumPy formulas).

Programs come from Cg text through ``cgpy.compile``; the few intrinsics these tests need are
test doubles (``fk_*``) offered to sema for the test (the stdlib table stays as it is), so the
backend is tested on its own.  Tests of real stdlib functions (``mul``) skip while the table
lacks them.
"""

from __future__ import annotations

import inspect
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import cgpy
from cgpy.backends.numpy import emit as numpy_emit
from cgpy.backends.numpy import values as numpy_values
from cgpy.backends.numpy.backend import emit, load
from cgpy.backends.numpy.runtime import LaneContext, dtypes_for
from cgpy.core.diagnostics import CgError
from cgpy.ir import nodes as ir
from cgpy.ir.types import FLOAT, VOID, SamplerKind, SamplerType, float_vec
from cgpy.ir.walk import walk
from cgpy.sema import checker
from cgpy.stdlib import table as intrinsics
from cgpy.stdlib.table import Intrinsic, Overload

RNG = np.random.default_rng(1234)
N = 64


def frag(src: str, inputs: dict, uniforms: dict | None = None, **load_kw):
    prog = load(cgpy.compile(src).ir, **load_kw)
    return prog.run_fragment(inputs, uniforms or {})


def rand(n: int = N, k: int = 4, lo: float = 0.0, hi: float = 1.0) -> np.ndarray:
    return RNG.uniform(lo, hi, (n, k)).astype(np.float32)


# ----------------------------------------------------------------------------- test doubles

F3 = float_vec(3)
F2 = float_vec(2)
S2D = SamplerType(SamplerKind.S2D)
SEEN: dict[str, list] = {}


def _probe(ctx, x):
    SEEN.setdefault("probe", []).append((x.dtype, None if ctx.mask is None else ctx.mask.copy()))
    return x


def _clip(ctx, x):
    ctx.discard_lanes(x < 0)


_FAKES = {
    "fk_sincos": (
        Overload("fk_sincos", (FLOAT, FLOAT, FLOAT), VOID, frozenset({1, 2})),
        lambda ctx, a: (None, np.sin(a), np.cos(a)),
        {},
    ),
    "fk_clip": (Overload("fk_clip", (FLOAT,), VOID), _clip, {"discards": True}),
    "fk_ddx": (Overload("fk_ddx", (FLOAT,), FLOAT), lambda ctx, x: ctx.ddx(x), {}),
    "fk_ddy": (Overload("fk_ddy", (FLOAT,), FLOAT), lambda ctx, x: ctx.ddy(x), {}),
    "fk_probe": (Overload("fk_probe", (FLOAT,), FLOAT), _probe, {}),
    "fk_dot": (
        Overload("fk_dot", (F3, F3), FLOAT),
        lambda ctx, a, b: (a * b).sum(axis=-1),
        {},
    ),
    "fk_tex": (
        Overload("fk_tex", (S2D, F2), float_vec(4)),
        lambda ctx, s, uv: ctx.sample(s, uv),
        {},
    ),
}


@pytest.fixture
def fakes(monkeypatch):
    """Sema is offered the doubles, each overload bound to its own entry; the stdlib table is
    left alone, so the backend can reach a double only through the overload sema recorded."""
    real = checker.intrinsic_overloads
    bound = {
        name: (replace(ov, intrinsic=Intrinsic(name, (), glsl="", numpy=fn, **extra)),)
        for name, (ov, fn, extra) in _FAKES.items()
    }

    def fake_overloads(name):
        return bound[name] if name in bound else real(name)

    monkeypatch.setattr(checker, "intrinsic_overloads", fake_overloads)
    SEEN.clear()
    return SEEN


# ----------------------------------------------------------------------------- the emitter


def test_every_ir_node_has_a_handler():
    classes = [
        c
        for _, c in inspect.getmembers(ir, inspect.isclass)
        if c.__module__ == ir.__name__ and issubclass(c, ir.Expr | ir.Stmt)
    ]
    exprs = [c for c in classes if issubclass(c, ir.Expr) and c is not ir.Expr]
    stmts = [c for c in classes if issubclass(c, ir.Stmt) and c is not ir.Stmt]
    assert len(exprs) >= 15 and len(stmts) >= 10
    fe = numpy_emit.FunctionEmitter
    missing = [c.__name__ for c in exprs if not hasattr(fe, f"x_{c.__name__}")]
    missing += [c.__name__ for c in stmts if not hasattr(fe, f"s_{c.__name__}")]
    assert not missing, f"the NumPy emitter has no handler for {missing}"


def test_the_implementation_comes_from_the_recorded_overload(fakes):
    """The program calls the implementation of the overload on the IR call; one that belongs to
    no table entry is reported (E3302), not looked up by its name."""
    src = """float4 main(float4 c : COLOR0) : COLOR { return float4(fk_probe(c.x), abs(c.yzw)); }"""
    program = cgpy.compile(src).ir
    probe, absolute = [x for x in walk(program.entry.body) if isinstance(x, ir.IntrinsicCall)]
    ns = load(program).namespace["cg"]
    assert ns.fk_probe is _probe and ns.abs is intrinsics.INTRINSICS["abs"].numpy
    absolute.overload = replace(absolute.overload, intrinsic=None)
    with pytest.raises(CgError) as e:
        load(program)
    assert e.value.diagnostics[0].code == "E3302" and "abs" in e.value.diagnostics[0].message


def test_emitted_source_is_readable_python_with_cg_lines():
    src = """float4 main(float4 c : COLOR0, uniform float k) : COLOR {
        float4 r = c * k;
        if (r.x > 0.5) r.y = 1;
        return r;
    }"""
    compiled = cgpy.compile(src)
    text = emit(compiled.ir, sources=compiled.sources)
    compile(text, "<emitted>", "exec")
    assert "def fn_main(ctx, g, c, k):" in text
    assert "# line 3: if (r.x > 0.5) r.y = 1;" in text
    assert "rt.chk" not in text  # check mode off: no checks at all
    assert "rt.chk" in emit(cgpy.compile(src).ir, check=True)


def test_python_keywords_and_backend_names_are_renamed():
    src = """float4 main(float4 c : COLOR0) : COLOR {
        float lambda = c.x; float g = c.y; float _t1 = c.z; float range = c.w;
        for (int i = 0; i < 2; i++) range += 1;
        return float4(lambda, g, _t1, range - 2);
    }"""
    c = rand()
    c[:, 3] = 0.5  # exact in float32 after +1 +1 -2
    out = frag(src, {"COLOR0": c})
    np.testing.assert_array_equal(out["COLOR0"], c)


# ----------------------------------------------------------------------------- control flow


def test_if_else_with_divergent_lanes():
    src = """float4 main(float4 c : COLOR0, uniform float k) : COLOR {
        float4 r = float4(0, 0, 0, 1);
        if (c.x > 0.5) {
            r.x = c.y * k;
            if (c.z > 0.25) r.y = 2; else r.y = 3;
        } else {
            r.x = -c.y;
            r.z = c.x + c.z;
        }
        return r;
    }"""
    c = rand()
    out = frag(src, {"COLOR0": c}, {"k": 2.0})["COLOR0"]
    x, y, z = c[:, 0], c[:, 1], c[:, 2]
    want = np.zeros((N, 4), np.float32)
    want[:, 3] = 1
    want[:, 0] = np.where(x > 0.5, y * np.float32(2), -y)
    want[:, 1] = np.where(x > 0.5, np.where(z > 0.25, 2, 3), 0)
    want[:, 2] = np.where(x > 0.5, 0, x + z)
    assert (x > 0.5).any() and (x <= 0.5).any()
    np.testing.assert_array_equal(out, want)


def test_loop_with_per_lane_trip_counts_break_and_continue():
    src = """float4 main(float4 c : COLOR0) : COLOR {
        float acc = 0; float last = -1;
        for (int i = 0; i < 20; i++) {
            if (i == 3) continue;
            if (i >= (int)(c.x * 10)) break;
            acc += i;
            last = i;
        }
        int j = 0; float w = 0;
        while (j < (int)(c.y * 8)) { w += 0.5; j++; }
        float d = 0;
        do { d += 1; } while (d < c.z * 5);
        return float4(acc, last, w, d);
    }"""
    c = rand()
    out = frag(src, {"COLOR0": c})["COLOR0"]
    want = []
    for x, y, z, _ in c:
        acc, last = 0.0, -1.0
        for i in range(20):
            if i == 3:
                continue
            if i >= int(np.float32(x) * np.float32(10)):
                break
            acc += i
            last = i
        w = 0.5 * int(np.float32(y) * np.float32(8))
        d = 1.0
        while d < np.float32(z) * np.float32(5):
            d += 1
        want.append([acc, last, w, d])
    np.testing.assert_array_equal(out, np.array(want, np.float32))


def test_early_return_in_user_function_and_entry():
    src = """float classify(float x) {
        if (x < 0.25) return 1;
        if (x < 0.5) { if (x < 0.4) return 2; }
        for (int i = 0; i < 4; i++) { if (x < 0.6 + 0.1 * i) return 10 + i; }
        return 20;
    }
    float4 main(float4 c : COLOR0) : COLOR {
        if (c.y < 0.3) return float4(-1, -1, -1, -1);
        return float4(classify(c.x), 0, 0, 1);
    }"""
    c = rand()
    out = frag(src, {"COLOR0": c})["COLOR0"]

    def classify(x):
        x = np.float32(x)
        if x < np.float32(0.25):
            return 1
        if x < np.float32(0.5) and x < np.float32(0.4):
            return 2
        for i in range(4):
            if x < np.float32(0.6) + np.float32(0.1) * np.float32(i):
                return 10 + i
        return 20

    want = np.array(
        [[-1] * 4 if y < np.float32(0.3) else [classify(x), 0, 0, 1] for x, y, _, _ in c],
        np.float32,
    )
    np.testing.assert_array_equal(out, want)
    assert len({classify(x) for x in c[:, 0]}) >= 4


def test_discard_leaves_loops_and_reaches_callers():
    src = """void maybe(float x) { if (x > 0.7) discard; }
    float4 main(float4 c : COLOR0) : COLOR {
        float n = 0;
        while (true) {
            n += 1;
            if (n > c.x * 10) discard;
            if (n >= 3) break;
        }
        maybe(c.y);
        return float4(n, 0, 0, 1);
    }"""
    c = rand()
    out = frag(src, {"COLOR0": c})
    x, y = c[:, 0] * np.float32(10), c[:, 1]
    # lanes with x < 3 discard inside the loop (first n over x), the rest if y > 0.7
    want = (x < 3) | (y > np.float32(0.7))
    np.testing.assert_array_equal(out["discard"], want)
    kept = ~want
    np.testing.assert_array_equal(out["COLOR0"][kept, 0], 3)


def test_clip_intrinsic_discards_and_masks_later_writes(fakes):
    src = """float4 main(float4 c : COLOR0) : COLOR {
        float4 r = float4(1, 1, 1, 1);
        if (c.z > 0.5) fk_clip(c.x - 0.5);
        r.x = fk_probe(c.y);
        return r;
    }"""
    c = rand()
    out = frag(src, {"COLOR0": c})
    want = (c[:, 2] > 0.5) & (c[:, 0] < 0.5)
    np.testing.assert_array_equal(out["discard"], want)
    _, mask = fakes["probe"][0]
    np.testing.assert_array_equal(mask, ~want)  # ctx.mask at the later call excludes them


def test_out_and_inout_copy_back_under_the_callers_mask():
    src = """void bump(inout float a, out float2 b, float k) { a = a + k; b = float2(k, a); }
    float4 main(float4 c : COLOR0) : COLOR {
        float a = c.x; float2 b = float2(-1, -1);
        if (c.y > 0.5) bump(a, b, 10);
        float4 r = float4(0, 0, 0, 5);
        bump(r.w, r.zy, 1);
        return float4(a, b.x, b.y, r.w + r.z * 10 + r.y * 100);
    }"""
    c = rand()
    out = frag(src, {"COLOR0": c})["COLOR0"]
    x, taken = c[:, 0], c[:, 1] > 0.5
    a = np.where(taken, x + np.float32(10), x)
    # second call: r.w = 5 + 1 = 6, then (r.z, r.y) = (k, a) = (1, 6)
    want = np.stack(
        [a, np.where(taken, 10, -1), np.where(taken, a, -1), np.full(N, 6 + 10 + 600)], axis=1
    ).astype(np.float32)
    assert taken.any() and not taken.all()
    np.testing.assert_array_equal(out, want)


def test_out_params_keep_values_on_lanes_that_returned_early():
    src = """float f(float x, out float y) { y = 1; if (x > 0.5) return 5; y = 2; return 6; }
    float4 main(float4 c : COLOR0) : COLOR {
        float y; float r = f(c.x, y);
        return float4(r, y, 0, 1);
    }"""
    c = rand()
    out = frag(src, {"COLOR0": c})["COLOR0"]
    hi = c[:, 0] > 0.5
    np.testing.assert_array_equal(out[:, 0], np.where(hi, 5, 6))
    np.testing.assert_array_equal(out[:, 1], np.where(hi, 1, 2))


def test_loop_limit_is_an_error():
    src = """float4 main(float4 c : COLOR0) : COLOR {
        float x = 0;
        while (c.x >= 0) { x += 1; }
        return float4(x, 0, 0, 1);
    }"""
    prog = load(cgpy.compile(src).ir, max_loop_iterations=50)
    with pytest.raises(CgError) as e:
        prog.run_fragment({"COLOR0": rand()})
    assert "E3301" in e.value.render()


# ----------------------------------------------------------------------------- values


def test_swizzle_and_matrix_element_assignment_under_masks():
    src = """float4 main(float4 c : COLOR0, uniform float3x3 M) : COLOR {
        float4 v = c;
        float3x3 A = M;
        if (c.w > 0.5) {
            v.zx = float2(7, 8);
            v.y += 1;
            A._m01_m10 = float2(-1, -2);
            A[2].y = 9;
            A[0] = float3(c.x, c.y, c.z);
        }
        return float4(v.x + A[0][1], v.y + A[1][0], v.z + A[2][1], A[0].x + v.w);
    }"""
    c = rand()
    M = RNG.uniform(-1, 1, (3, 3)).astype(np.float32)
    out = frag(src, {"COLOR0": c}, {"M": M})["COLOR0"]
    t = c[:, 3] > 0.5
    v = c.copy()
    v[t, 2], v[t, 0] = 7, 8
    v[t, 1] += 1
    A = np.broadcast_to(M, (N, 3, 3)).copy()
    A[t, 0, 1], A[t, 1, 0], A[t, 2, 1] = -1, -2, 9
    A[t, 0] = c[t, :3]
    want = np.stack(
        [v[:, 0] + A[:, 0, 1], v[:, 1] + A[:, 1, 0], v[:, 2] + A[:, 2, 1], A[:, 0, 0] + v[:, 3]],
        axis=1,
    )
    np.testing.assert_array_equal(out, want)


def test_matrix_rows_are_cg_rows_and_uniform_upload_is_row_major():
    src = """float dot4(float4 a, float4 b) { return a.x*b.x + a.y*b.y + a.z*b.z + a.w*b.w; }
    float4 main(float4 c : COLOR0, uniform float4x4 M) : COLOR {
        float4 r;
        for (int i = 0; i < 4; i++) r[i] = dot4(M[i], c);
        return r + float4(0, 0, 0, M._m23 - M[2][3]);
    }"""
    c = rand()
    M = np.arange(16, dtype=np.float32).reshape(4, 4) / 7
    out = frag(src, {"COLOR0": c}, {"M": M})["COLOR0"]
    np.testing.assert_allclose(out, c @ M.T, rtol=1e-6)  # result_i = dot(M[i], c) = (M @ c)_i


def _has(name: str) -> bool:
    try:
        return bool(intrinsics.overloads(name)) and name in intrinsics.INTRINSICS
    except NotImplementedError:
        return False


@pytest.mark.skipif(not _has("mul"), reason="the stdlib table has no mul yet")
def test_mul_semantics_with_the_real_table():
    src = """float4 main(float4 c : COLOR0, uniform float4x4 M, uniform float3x4 A) : COLOR {
        float4 mv = mul(M, c);
        float4 vm = mul(c, M);
        float3 av = mul(A, c);
        return mv + vm + float4(av, 0);
    }"""
    c = rand()
    M = RNG.uniform(-1, 1, (4, 4)).astype(np.float32)
    A = RNG.uniform(-1, 1, (3, 4)).astype(np.float32)
    out = frag(src, {"COLOR0": c}, {"M": M, "A": A})["COLOR0"]
    want = c @ M.T + c @ M
    want[:, :3] += c @ A.T
    np.testing.assert_allclose(out, want, rtol=1e-5, atol=1e-6)


def test_integer_division_and_remainder_truncate_toward_zero():
    src = """float4 main(float4 c : COLOR0) : COLOR {
        int a = (int)c.x; int b = (int)c.y;
        int2 v = int2(a, -a) / int2(b, b);
        return float4(a / b, a % b, v.y, (float)(-7 / 2));
    }"""
    a = RNG.integers(-50, 50, N)
    b = RNG.choice([-7, -3, -1, 1, 2, 5, 9], N)
    c = np.stack([a + 0.5 * np.sign(a), b, np.zeros(N), np.zeros(N)], axis=1).astype(np.float32)
    out = frag(src, {"COLOR0": c})["COLOR0"]

    def cdiv(p, q):
        q_ = abs(p) // abs(q)
        return q_ if (p < 0) == (q < 0) else -q_

    want = np.array(
        [[cdiv(p, q), p - q * cdiv(p, q), cdiv(-p, q), -3] for p, q in zip(a, b, strict=True)],
        np.float32,
    )
    assert (a < 0).any() and (b < 0).any()
    np.testing.assert_array_equal(out, want)


def test_conversions_truncate_smear_and_take_blocks():
    src = """float4 main(float4 c : COLOR0, uniform float4x4 M) : COLOR {
        int i = (int)(c.x * 8 - 4);
        bool b = c.y > 0.5;
        float3x3 m3 = (float3x3)M;
        float1 one = c.z;
        float3 t = c;
        float fb = b;
        return float4(i, fb + (float)(bool)i, m3[2][2] + one.x, t.z + (c.w == 0));
    }"""
    c = rand()
    c[:4, 0] = [0.5, 0.0, 0.49, 0.51]  # exact 0 and values near ±0 for (int)
    M = np.arange(16, dtype=np.float32).reshape(4, 4)
    out = frag(src, {"COLOR0": c}, {"M": M})["COLOR0"]
    i = np.trunc(c[:, 0] * np.float32(8) - np.float32(4))
    want = np.stack(
        [
            i,
            (c[:, 1] > 0.5).astype(np.float32) + (i != 0),
            M[2, 2] + c[:, 2],
            c[:, 2] + (c[:, 3] == 0),
        ],
        axis=1,
    )
    np.testing.assert_array_equal(out, want.astype(np.float32))


def test_select_is_per_component():
    src = """float4 main(float4 c : COLOR0, float4 d : COLOR1) : COLOR {
        bool4 pick = c > d;
        float4 a = pick ? c : d;
        float s = c.x > 0.5 ? c.y : -c.y;
        return a + float4(s, 0, 0, 0);
    }"""
    c, d = rand(), rand()
    out = frag(src, {"COLOR0": c, "COLOR1": d})["COLOR0"]
    want = np.maximum(c, d)
    want[:, 0] += np.where(c[:, 0] > 0.5, c[:, 1], -c[:, 1])
    np.testing.assert_array_equal(out, want)


def test_dynamic_indexing_reads_and_writes_per_lane():
    src = """float4 main(float4 c : COLOR0, uniform float4 table[4]) : COLOR {
        float arr[4] = {10, 20, 30, 40};
        int i = (int)(c.x * 4);
        int j = (int)(c.y * 4);
        arr[j] = -1;
        float4 v = c;
        v[i] = 100;
        return float4(arr[i], table[j].y, v.x + v.y + v.z + v.w, arr[3 - j]);
    }"""
    c = rand()
    table = RNG.uniform(0, 1, (4, 4)).astype(np.float32)
    out = frag(src, {"COLOR0": c}, {"table": table})["COLOR0"]
    i = (c[:, 0] * np.float32(4)).astype(int)
    j = (c[:, 1] * np.float32(4)).astype(int)
    arr = np.tile(np.float32([10, 20, 30, 40]), (N, 1))
    arr[np.arange(N), j] = -1
    v = c.copy()
    v[np.arange(N), i] = 100
    want = np.stack(
        [arr[np.arange(N), i], table[j, 1], v.sum(axis=1), arr[np.arange(N), 3 - j]], axis=1
    )
    assert len(set(i)) == 4 and len(set(j)) == 4
    np.testing.assert_allclose(out, want, rtol=1e-6)


def test_structs_arrays_of_structs_and_copy_semantics():
    src = """struct Light { float3 color; float power; };
    uniform Light lights[2];
    struct Pair { float a; float b; };
    float4 main(float4 c : COLOR0) : COLOR {
        Pair p = {c.x, c.y};
        Pair q = p;
        q.a = 5;
        Light l = lights[(int)(c.z * 2)];
        if (c.w > 0.5) l.power = 0;
        return float4(p.a + q.b, q.a, l.color.x * l.power, lights[1].power);
    }"""
    c = rand()
    uniforms = {
        "lights[0].color": [1, 2, 3],
        "lights[0].power": 0.5,
        "lights[1].color": [4, 5, 6],
        "lights[1].power": 2.0,
    }
    out = frag(src, {"COLOR0": c}, uniforms)["COLOR0"]
    k = (c[:, 2] * np.float32(2)).astype(int)
    color_x = np.float32([1, 4])[k]
    power = np.where(c[:, 3] > 0.5, 0, np.float32([0.5, 2.0])[k])
    want = np.stack([c[:, 0] + c[:, 1], np.full(N, 5), color_x * power, np.full(N, 2)], axis=1)
    np.testing.assert_array_equal(out, want.astype(np.float32))


def test_incdec_values_and_globals_written_by_functions():
    src = """static float counter = 10;
    void tick(float x) { if (x > 0.5) counter += 1; }
    float4 main(float4 c : COLOR0) : COLOR {
        int i = 0;
        float a[3] = {1, 2, 3};
        float first = a[i++];
        float second = a[++i];
        tick(c.x);
        tick(c.y);
        return float4(first, second, i, counter);
    }"""
    c = rand()
    out = frag(src, {"COLOR0": c})["COLOR0"]
    want = np.stack(
        [np.ones(N), np.full(N, 3), np.full(N, 2), 10 + (c[:, 0] > 0.5) + (c[:, 1] > 0.5)], axis=1
    )
    np.testing.assert_array_equal(out, want.astype(np.float32))


def test_uniform_widens_when_written_per_lane():
    src = """float4 main(float4 c : COLOR0, uniform float4 tint) : COLOR {
        if (c.x > 0.5) tint.y = c.y;
        return tint;
    }"""
    c = rand()
    out = frag(src, {"COLOR0": c}, {"tint": [1, 2, 3, 4]})["COLOR0"]
    want = np.tile(np.float32([1, 2, 3, 4]), (N, 1))
    want[:, 1] = np.where(c[:, 0] > 0.5, c[:, 1], 2)
    np.testing.assert_array_equal(out, want)


def test_intrinsic_out_parameters(fakes):
    src = """float4 main(float4 c : COLOR0) : COLOR {
        float s = 0, k = 0;
        if (c.y > 0.5) fk_sincos(c.x, s, k);
        return float4(s, k, 0, 1);
    }"""
    c = rand()
    out = frag(src, {"COLOR0": c})["COLOR0"]
    t = c[:, 1] > 0.5
    np.testing.assert_array_equal(out[:, 0], np.where(t, np.sin(c[:, 0]), 0))
    np.testing.assert_array_equal(out[:, 1], np.where(t, np.cos(c[:, 0]), 0))


def test_ctx_mask_at_intrinsics_follows_branches_and_loops(fakes):
    src = """float4 main(float4 c : COLOR0) : COLOR {
        float r = fk_probe(c.x);
        if (c.x > 0.5) r = fk_probe(c.y);
        for (int i = 0; i < (int)(c.z * 3); i++) r += fk_probe(c.w);
        return float4(r, 0, 0, 1);
    }"""
    c = rand()
    frag(src, {"COLOR0": c})
    masks = [m for _, m in fakes["probe"]]
    assert masks[0] is None
    np.testing.assert_array_equal(masks[1], c[:, 0] > 0.5)
    trips = (c[:, 2] * np.float32(3)).astype(int)
    for it, m in enumerate(masks[2:]):
        np.testing.assert_array_equal(m if m is not None else np.ones(N, bool), trips > it)
    assert len(masks) - 2 == trips.max()


# ----------------------------------------------------------------------------- precision


def test_float32_arithmetic_stays_float32(fakes):
    src = """float4 main(float4 c : COLOR0, uniform float k) : COLOR {
        float a = fk_probe(c.x * 2.5 + 1 - k / 3.0);
        int i = (int)a;
        float b = fk_probe(i * 0.1);
        half h = c.y;
        float hh = fk_probe(h * 0.5);
        return float4(a, b, hh, 1);
    }"""
    c = rand()
    out = frag(src, {"COLOR0": c}, {"k": 0.3})
    assert [d for d, _ in fakes["probe"]] == [np.float32] * 3
    assert out["COLOR0"].dtype == np.float32
    k = np.float32(0.3)
    want = c[:, 0] * np.float32(2.5) + np.float32(1) - k / np.float32(3)
    np.testing.assert_array_equal(out["COLOR0"][:, 0], want)


@pytest.mark.parametrize(
    ("precision", "float_dt", "half_dt"),
    [("float64", np.float64, np.float64), ("float16", np.float16, np.float16),
     ("half", np.float32, np.float16)],
)  # fmt: skip
def test_precision_settings(fakes, precision, float_dt, half_dt):
    src = """float4 main(float4 c : COLOR0) : COLOR {
        float a = fk_probe(c.x / 3);
        half h = c.y;
        half h2 = h * 3;
        return float4(a, h2, 0, 1);
    }"""
    c = rand()
    out = frag(src, {"COLOR0": c}, precision=precision)
    assert fakes["probe"][0][0] == float_dt
    assert out["COLOR0"].dtype == float_dt
    h2 = (c[:, 1].astype(half_dt) * half_dt(3)).astype(float_dt)
    np.testing.assert_array_equal(out["COLOR0"][:, 1], h2)


# ----------------------------------------------------------------------------- NaN provenance


def test_check_mode_records_the_first_nonfinite_operation():
    src = """float4 main(float4 c : COLOR0) : COLOR {
        float z = c.x - c.x;
        float q = 1;
        if (c.y > 0.5) q = z / z;
        float inf = 1 / z;
        return float4(q, inf, q * 2, 1);
    }"""
    c = rand()
    prog = load(cgpy.compile(src, name="nan.cg").ir, check=True)
    out = prog.run_fragment({"COLOR0": c})
    sites = out["nonfinite_site"]
    lines = np.array([prog.site_span(s).line if s >= 0 else -1 for s in sites])
    want = np.where(c[:, 1] > 0.5, 4, 5)  # z/z is NaN on line 4 where taken, else 1/z on 5
    np.testing.assert_array_equal(lines, want)
    # with check off the same values come out and there is no site array
    plain = load(cgpy.compile(src).ir).run_fragment({"COLOR0": c})
    np.testing.assert_array_equal(plain["COLOR0"], out["COLOR0"])
    assert "nonfinite_site" not in plain


# ----------------------------------------------------------------------------- stages


def test_vertex_program_reads_attributes_and_pads_outputs():
    src = """void main(float3 pos : POSITION, float2 uv : TEXCOORD0, float4 col : ATTR3,
                  uniform float4x4 mvp,
                  out float4 hpos : POSITION, out float2 tc : TEXCOORD0,
                  out float fog : TEXCOORD3, out float4 color : COLOR0) {
        hpos = float4(pos, 1) * mvp[0].x;
        tc = uv.yx;
        fog = pos.z;
        color = col;
    }"""
    prog = load(cgpy.compile(src, stage="vertex").ir)
    a0, a8, a3 = rand(k=4), rand(k=4), rand(k=4)
    out = prog.run_vertex({"ATTR0": a0, "ATTR8": a8, "COLOR0": a3}, {"mvp": np.eye(4) * 2})
    assert set(out) == {"POSITION", "TEXCOORD0", "TEXCOORD3", "COLOR0"}
    want_pos = np.concatenate([a0[:, :3], np.ones((N, 1))], axis=1) * 2
    np.testing.assert_array_equal(out["POSITION"], want_pos.astype(np.float32))
    np.testing.assert_array_equal(out["TEXCOORD0"][:, :2], a8[:, [1, 0]])
    np.testing.assert_array_equal(out["TEXCOORD0"][:, 2:], np.tile([0, 1], (N, 1)))
    np.testing.assert_array_equal(out["TEXCOORD3"], np.stack(
        [a0[:, 2], np.zeros(N), np.zeros(N), np.ones(N)], axis=1))  # fmt: skip
    np.testing.assert_array_equal(out["COLOR0"], a3)  # COLOR0 is ATTR3 by NVIDIA's aliasing


def _quad_inputs(w: int, h: int, f):
    """Fragment inputs for a w×h block in 2×2 quads, with ``f(x, y)`` in TEXCOORD0.x."""
    xs, ys = [], []
    for qy in range(0, h, 2):
        for qx in range(0, w, 2):
            for k in range(4):
                xs.append(qx + (k & 1))
                ys.append(qy + (k >> 1))
    x, y = np.array(xs, np.float32), np.array(ys, np.float32)
    tc = np.zeros((len(x), 4), np.float32)
    tc[:, 0] = f(x, y)
    return x, y, tc


def test_ddx_ddy_are_fine_derivatives_over_quads(fakes):
    src = """float4 main(float4 t : TEXCOORD0) : COLOR {
        return float4(fk_ddx(t.x), fk_ddy(t.x), 0, 1);
    }"""

    def f(x, y):
        return x * x * 10 + y * y * x * 100

    x, y, tc = _quad_inputs(8, 8, f)
    out = frag(src, {"TEXCOORD0": tc})["COLOR0"]
    x0, y0 = x - x % 2, y - y % 2
    np.testing.assert_array_equal(out[:, 0], f(x0 + 1, y) - f(x0, y))
    np.testing.assert_array_equal(out[:, 1], f(x, y0 + 1) - f(x, y0))


class _RecordingTexture:
    """Returns (lod, s, t, 1) and nothing else: enough to see what LOD ctx.sample chose."""

    size = (64, 64, 1)

    def sample(self, coords, lod=None):
        lam = np.zeros(len(coords)) if lod is None else np.asarray(lod, np.float64)
        return np.stack([lam, coords[:, 0], coords[:, 1], np.ones(len(coords))], axis=1)


def test_implicit_lod_is_per_quad_from_lane_0(fakes):
    src = """float4 main(float4 t : TEXCOORD0, uniform sampler2D tex) : COLOR {
        return fk_tex(tex, t.xy);
    }"""
    x, y, tc = _quad_inputs(8, 8, lambda x, y: x * x / 64)
    tc[:, 1] = y * x / 64
    prog = load(cgpy.compile(src).ir)
    out = prog.run_fragment({"TEXCOORD0": tc}, {"tex": _RecordingTexture()})["COLOR0"]
    q = tc[:, :2].reshape(-1, 4, 2).astype(np.float64) * 64
    rho = np.maximum(
        np.hypot(*(q[:, 1] - q[:, 0]).T), np.hypot(*(q[:, 2] - q[:, 0]).T)
    )  # texels per pixel from lane 0's neighbours
    with np.errstate(divide="ignore"):
        want = np.repeat(np.log2(rho), 4)
    np.testing.assert_allclose(out[:, 0], want.astype(np.float32), rtol=1e-6)
    np.testing.assert_array_equal(out[:, 1:3], tc[:, :2])


def test_sampling_an_unbound_sampler_gives_0001(fakes):
    src = """float4 main(float4 t : TEXCOORD0, uniform sampler2D tex) : COLOR {
        return fk_tex(tex, t.xy);
    }"""
    out = frag(src, {"TEXCOORD0": rand(8)})["COLOR0"]
    np.testing.assert_array_equal(out, np.tile(np.float32([0, 0, 0, 1]), (8, 1)))


def test_fragment_lane_counts_that_are_not_whole_quads():
    src = "float4 main(float4 c : COLOR0) : COLOR { return c * 2; }"
    c = rand(7)
    out = frag(src, {"COLOR0": c})
    assert out["COLOR0"].shape == (7, 4) and out["discard"].shape == (7,)
    np.testing.assert_array_equal(out["COLOR0"], c * np.float32(2))


def test_lane_context_outside_fragments_has_zero_derivatives():
    ctx = LaneContext(8, ir.Stage.VERTEX, dtypes_for("float32"))
    v = np.arange(8, dtype=np.float32) ** 2
    np.testing.assert_array_equal(ctx.ddx(v), np.zeros(8))
    np.testing.assert_array_equal(ctx.ddy(v), np.zeros(8))
    frag_ctx = LaneContext(8, ir.Stage.FRAGMENT, dtypes_for("float32"))
    assert frag_ctx.ddx(v)[0] == v[1] - v[0]


def test_nested_loops_with_break_continue_and_return():
    src = """float f(float x) {
        float s = 0;
        for (int i = 0; i < 4; i++) {
            for (int j = 0; j < 4; j++) {
                if (j > i) break;
                if (i + j == 3) continue;
                s += i * 10 + j;
                if (s > x * 100) return s;
            }
            s += 0.5;
        }
        return -s;
    }
    float4 main(float4 c : COLOR0) : COLOR { return float4(f(c.x), 0, 0, 1); }"""
    c = rand()

    def f(x):
        s = np.float32(0)
        for i in range(4):
            for j in range(4):
                if j > i:
                    break
                if i + j == 3:
                    continue
                s += np.float32(i * 10 + j)
                if s > np.float32(x) * np.float32(100):
                    return s
            s += np.float32(0.5)
        return -s

    want = np.array([f(x) for x in c[:, 0]], np.float32)
    assert len(set(want.tolist())) > 3
    np.testing.assert_array_equal(frag(src, {"COLOR0": c})["COLOR0"][:, 0], want)


def test_wpos_face_and_depth():
    src = """float4 main(float4 wpos : WPOS, float face : FACE, out float depth : DEPTH) : COLOR {
        depth = wpos.z * 0.5;
        return float4(wpos.xy, face, 1);
    }"""
    wpos, face = rand(), np.where(RNG.random(N) > 0.5, 1.0, -1.0).astype(np.float32)
    out = frag(src, {"WPOS": wpos, "FACE": face})
    np.testing.assert_array_equal(out["DEPTH"], wpos[:, 2] * np.float32(0.5))
    np.testing.assert_array_equal(out["COLOR0"][:, :3], np.column_stack([wpos[:, :2], face]))


def test_masks_stay_none_while_every_lane_is_active(monkeypatch):
    src = """float4 main(float4 c : COLOR0, uniform float k) : COLOR {
        float4 r = c;
        if (k > 0.5) r.x = 1; else r.x = 2;
        for (int i = 0; i < 3; i++) r.y += 1;
        if (c.w >= 0) r.z = 3;
        if (c.x > 0.5) r.w = 4;
        return r;
    }"""
    prog = load(cgpy.compile(src).ir)
    calls = []
    real_where = np.where

    def counting_where(*args):
        calls.append(args[0].shape)
        return real_where(*args)

    monkeypatch.setattr(np, "where", counting_where)
    c = rand()
    out = prog.run_fragment({"COLOR0": c}, {"k": 1.0})["COLOR0"]
    # only the last if diverges (c.w >= 0 holds on every lane): one masked write
    assert len(calls) == 1
    np.testing.assert_array_equal(
        out[:, :3], np.column_stack([np.ones(N), c[:, 1] + 1 + 1 + 1, 3 * np.ones(N)])
    )
    np.testing.assert_array_equal(out[:, 3], np.where(c[:, 0] > 0.5, 4, c[:, 3]))


def test_a_branch_no_lane_takes_is_skipped(fakes):
    src = """float4 main(float4 c : COLOR0) : COLOR {
        float r = 0;
        if (c.x > 2) r = fk_probe(c.y);
        else r = fk_probe(c.z);
        return float4(r, 0, 0, 1);
    }"""
    c = rand()
    out = frag(src, {"COLOR0": c})["COLOR0"]
    assert len(fakes["probe"]) == 1  # the then-branch never ran
    np.testing.assert_array_equal(out[:, 0], c[:, 2])


# ----------------------------------------------------------------------------- the lab's shaders

_SHADERS = sorted((Path(__file__).resolve().parent.parent / "shaders_cg").glob("*/*.cg"), key=str)


def _random_uniform(iv, rng):
    from cgpy.backends.numpy.texture import Texture
    from cgpy.ir.types import SamplerType as _S

    if isinstance(iv.type, _S):
        image = rng.integers(0, 256, (16, 16, 4), dtype=np.uint8)
        return Texture.from_image(image, filter="mipmap")
    shape = numpy_values.value_shape(iv.type)
    return rng.uniform(0.1, 1.0, shape).astype(np.float32)


@pytest.mark.parametrize("path", _SHADERS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_lab_shaders_run_on_the_numpy_backend(path):
    try:
        compiled = cgpy.compile(path)
    except CgError as e:  # the stdlib table may still lack a function these use
        pytest.skip(f"{path.name} does not compile yet: {e.render().splitlines()[0]}")
    program = compiled.ir
    missing = {
        x.name
        for fn in program.functions
        for x in walk(fn.body)
        if isinstance(x, ir.IntrinsicCall) and x.name not in intrinsics.INTRINSICS
    }
    if missing:
        pytest.skip(f"the stdlib table has no NumPy implementation of {sorted(missing)}")
    prog = load(program, strict=True)
    rng = np.random.default_rng(7)
    uniforms = {iv.cg_name: _random_uniform(iv, rng) for iv in program.uniforms()}
    n = 64
    if program.stage is ir.Stage.VERTEX:
        attrs = {f"ATTR{i}": rng.uniform(-1, 1, (n, 4)).astype(np.float32) for i in range(16)}
        out = prog.run_vertex(attrs, uniforms)
    else:
        inputs = {iv.binding: rng.uniform(-1, 1, (n, 4)).astype(np.float32)
                  for iv in program.inputs()}  # fmt: skip
        out = prog.run_fragment(inputs, uniforms, count=n)
        assert out["discard"].shape == (n,)
    bindings = {iv.binding for iv in program.outputs()}
    assert bindings and bindings <= set(out)
    for b in bindings:
        assert out[b].dtype == np.float32 and out[b].shape[0] == n
        if path.parent.name == "lab5":
            assert np.isfinite(out[b]).all(), f"{b} of {path.name} is not finite"


def test_return_inside_a_loop_of_the_entry_and_uniform_defaults():
    src = """uniform float k = 0.25;
    uniform float4 defaults = {1, 2, 3, 4};
    float4 main(float4 c : COLOR0) : COLOR {
        for (int i = 0; i < 8; i++) { if (c.x * 8 < i) return float4(i, k, defaults.y, 0); }
        return float4(-1, k, 0, 0);
    }"""
    c = rand()
    c[0, 0] = 0.99  # never below i: falls through to the last return
    out = frag(src, {"COLOR0": c})["COLOR0"]
    x8 = c[:, 0] * np.float32(8)
    first = np.array([next((i for i in range(8) if x < i), -1) for x in x8], np.float32)
    want = np.column_stack([first, np.full(N, 0.25), np.where(first >= 0, 2, 0), np.zeros(N)])
    assert first[0] == -1
    np.testing.assert_array_equal(out, want.astype(np.float32))
    out = frag(src, {"COLOR0": c}, {"k": 3.0})["COLOR0"]
    np.testing.assert_array_equal(out[:, 1], 3)


def test_matrix_vertex_input_reads_one_attribute_per_row():
    src = """float dot4(float4 a, float4 b) { return a.x*b.x + a.y*b.y + a.z*b.z + a.w*b.w; }
    void main(float4 p : POSITION, float4x4 m : ATTR8, out float4 o : POSITION) {
        o = float4(dot4(m[0], p), dot4(m[1], p), dot4(m[2], p), m[3].w);
    }"""
    attrs = {f"ATTR{i}": rand() for i in (0, 8, 9, 10, 11)}
    out = load(cgpy.compile(src).ir).run_vertex(attrs, {})["POSITION"]
    rows = [attrs[f"ATTR{8 + r}"] for r in range(4)]
    p = attrs["ATTR0"]
    dots = [((r * p)[:, 0] + (r * p)[:, 1] + (r * p)[:, 2] + (r * p)[:, 3]) for r in rows[:3]]
    np.testing.assert_allclose(out, np.column_stack(dots + [rows[3][:, 3]]), rtol=1e-6)


def test_lane_context_fetch_and_texture_size_with_a_real_texture():
    from cgpy.backends.numpy.texture import Texture

    image = RNG.integers(0, 256, (8, 16, 4), dtype=np.uint8)
    tex = Texture.from_image(image, filter="mipmap", top_first=False)
    ctx = LaneContext(4, ir.Stage.FRAGMENT, dtypes_for("float32"))
    size = ctx.texture_size(tex, np.array([0, 1, 3, 9]))
    np.testing.assert_array_equal(size, [[16, 8], [8, 4], [2, 1], [1, 1]])
    texel = np.array([[0, 0], [15, 7], [3, 5], [16, 0]])
    got = ctx.fetch(tex, texel, np.zeros(4, np.int32))
    want = image[[0, 7, 5, 0], [0, 15, 3, 0]] / np.float32(255)
    want[3] = 0  # outside the texture
    np.testing.assert_allclose(got, want, rtol=1e-6)


def test_early_return_from_a_void_function_only_stops_its_lanes():
    src = """void clampit(inout float x) { if (x > 0.5) return; x = 0; }
    float4 main(float4 c : COLOR0) : COLOR {
        float a = c.x;
        clampit(a);
        return float4(a, 0, 0, 1);
    }"""
    c = rand()
    out = frag(src, {"COLOR0": c})["COLOR0"]
    np.testing.assert_array_equal(out[:, 0], np.where(c[:, 0] > 0.5, c[:, 0], 0))


_MANIFEST = Path(__file__).resolve().parent / "corpus" / "toolkit_manifest.json"


def _toolkit_programs() -> list:
    import json

    if not _MANIFEST.is_file():
        return []
    manifest = json.loads(_MANIFEST.read_text())
    root = Path(manifest["root"])

    def accepted(e: dict) -> bool:
        profile = "glslv" if e["stage"] == "vertex" else "glslf"
        return bool(e["cgc"].get(profile, {}).get("accepted"))

    return [(root / e["file"], e["entry"], e["stage"], accepted(e)) for e in manifest["programs"]]


@pytest.mark.parametrize(
    ("path", "entry", "stage", "cgc_accepts"),
    _toolkit_programs(),
    ids=lambda x: getattr(x, "name", str(x)),
)
def test_cg_toolkit_examples_run_on_the_numpy_backend(path, entry, stage, cgc_accepts):
    if not path.is_file():
        pytest.skip(f"the Cg Toolkit examples are not installed ({path})")
    if not cgc_accepts:  # the front end agrees with cgc (tests/test_cgc_corpus.py)
        with pytest.raises(CgError):
            cgpy.compile(path, entry=entry, stage=stage)
        return
    program = cgpy.compile(path, entry=entry, stage=stage).ir
    prog = load(program, strict=True)  # every intrinsic result's dtype and shape checked
    array_samplers = [iv for iv in program.uniforms() if isinstance(iv.type, SamplerType)
                      and iv.type.kind in (SamplerKind.ARRAY1D, SamplerKind.ARRAY2D)]  # fmt: skip
    if array_samplers:  # texture arrays run on the GPU backend only, and say so
        inputs = {iv.binding: np.zeros((4, 4), np.float32) for iv in program.inputs()}
        with pytest.raises(CgError, match="E3303"):
            prog.run_fragment(inputs, {}, count=4)
        return
    rng = np.random.default_rng(3)
    uniforms = {
        iv.cg_name: rng.uniform(0.1, 1.0, numpy_values.value_shape(iv.type))
        for iv in program.uniforms()
        if numpy_values.is_ndarray(iv.type)
    }
    n = 16
    if program.stage is ir.Stage.VERTEX:
        attrs = {f"ATTR{i}": rng.uniform(-1, 1, (n, 4)).astype(np.float32) for i in range(16)}
        out = prog.run_vertex(attrs, uniforms)
    else:
        inputs = {iv.binding: rng.uniform(-1, 1, (n, 4)).astype(np.float32)
                  for iv in program.inputs()}  # fmt: skip
        out = prog.run_fragment(inputs, uniforms, count=n)
    for iv in program.outputs():
        assert out[iv.binding].shape[0] == n
