"""Backends stay linear on deep trees (issue 10): checked by size and by counting, never by time.

The fuzz harness's pathological cases (tests/fuzz/pathological.py) are the timed regression.
"""

from __future__ import annotations

import pickle

import cgpy
from cgpy.backends.glsl import intrinsics
from cgpy.ir.types import FLOAT, StructField, StructType
from tests.fuzz import pathological as P


def _nested_ifs(n: int) -> str:
    return P.FRAG + "float x = 0;\n" + "if (a < 1) {" * n + "x = 1;" + "}" * n + "return x; }\n"


def _glsl_size(build, n: int) -> int:
    return len(cgpy.compile(build(n), stage="fragment").glsl)


def test_nested_blocks_and_else_ifs_give_glsl_linear_in_the_depth() -> None:
    for build in (P.blocks, P.else_ifs):
        small, large = _glsl_size(build, 300), _glsl_size(build, 900)
        # three times the depth: three times the lines (quadratic indentation would be 9x)
        assert large < 3.5 * small, (build.__name__, small, large)


def test_else_if_chain_is_written_flat() -> None:
    glsl = cgpy.compile(P.else_ifs(3), stage="fragment").glsl
    assert glsl.count("else if (") == 3 and "else\n" not in glsl


def test_is_pure_looks_at_each_node_once(monkeypatch) -> None:
    calls = 0
    real = intrinsics.children

    def counting(e):
        nonlocal calls
        calls += 1
        return real(e)

    monkeypatch.setattr(intrinsics, "children", counting)
    n = 400
    assert "cg_main" in cgpy.compile(P.ternaries(n), stage="fragment").glsl
    # each ?: has 3 operands below it; re-walking every subtree would be ~n*n/2 calls
    assert calls < 10 * n, calls


def test_a_struct_keeps_its_hash_but_not_in_a_pickle() -> None:
    s: StructType = StructType("S0", (StructField("a", FLOAT),))
    for i in range(1, 50):
        s = StructType(f"S{i}", (StructField("a", s),))
    h = hash(s)
    assert s.__dict__.get("_hash") == h
    copy = pickle.loads(pickle.dumps(s))
    assert "_hash" not in copy.__dict__ and copy == s and hash(copy) == h


def test_numpy_backend_refuses_nesting_python_cannot_hold() -> None:
    from cgpy.backends.numpy.backend import load
    from cgpy.core.diagnostics import CgError

    for build in (P.else_ifs, _nested_ifs):
        program = cgpy.compile(build(200), stage="fragment")
        try:
            load(program.ir)
        except CgError as e:
            assert [d.code for d in e.diagnostics] == ["E3307"], str(e)
        else:
            raise AssertionError(f"{build.__name__}(200) loaded")
    assert load(cgpy.compile(P.else_ifs(40), stage="fragment").ir) is not None


def test_numpy_exits_looks_at_each_statement_once(monkeypatch) -> None:
    from cgpy.backends.numpy import emit

    calls = 0
    real = emit.statements

    def counting(s):
        nonlocal calls
        calls += 1
        return real(s)

    monkeypatch.setattr(emit, "statements", counting)
    n = 60
    assert "def fn_main" in cgpy.compile(P.else_ifs(n), stage="fragment").numpy_source
    # re-walking each else branch at every level would be ~n*n/2 calls
    assert calls < 20 * n, calls
