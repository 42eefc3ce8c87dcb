"""The GLSL backend on hand-built IR: validity (glslangValidator, Mesa) and numbers (llvmpipe).

Every emitted shader is checked by ``glslangValidator`` and compiled by moderngl.  Numeric
tests run vertex programs with transform feedback (or fragment programs into a float
framebuffer) and compare with values computed here in Python/NumPy from Cg's definitions.
"""

from __future__ import annotations

import math
import shutil
import struct
import subprocess
import tempfile
from collections.abc import Callable, Iterator
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from cgpy.backends.glsl import expr as glsl_expr
from cgpy.backends.glsl import writer as glsl
from cgpy.backends.glsl.helpers import GlslBackendError
from cgpy.backends.glsl.names import is_internal_safe, safe
from cgpy.core.diagnostics import CgError
from cgpy.ir import binding
from cgpy.ir import nodes as N
from cgpy.ir import types as T
from cgpy.stdlib import table as intrinsics

F = T.ScalarKind.FLOAT
I = T.ScalarKind.INT
B = T.ScalarKind.BOOL
FLOAT, INT, BOOL = T.FLOAT, T.INT, T.BOOL
Op = N.BinaryOp


def fv(n: int) -> T.VectorType:
    return T.VectorType(F, n)


def iv(n: int) -> T.VectorType:
    return T.VectorType(I, n)


def bv(n: int) -> T.VectorType:
    return T.VectorType(B, n)


def fm(r: int, c: int) -> T.MatrixType:
    return T.MatrixType(F, r, c)


# ----------------------------------------------------------------------------- IR builders


def c(value: float | int | bool, t: T.Type | None = None) -> N.Constant:
    if t is None:
        t = BOOL if isinstance(value, bool) else INT if isinstance(value, int) else FLOAT
    return N.Constant(t, value)


def ref(v: N.Variable) -> N.VarRef:
    return N.VarRef(v)


def binop(op: N.BinaryOp, a: N.Expr, b: N.Expr) -> N.Binary:
    t = T.with_kind(a.type, B) if (op.is_comparison or op.is_logical) else a.type
    return N.Binary(t, op, a, b)


def smear(e: N.Expr, t: T.Type) -> N.Convert:
    return N.Convert(t, e, N.ConvertKind.SMEAR)


def cvt(e: N.Expr, t: T.Type, kind: N.ConvertKind) -> N.Convert:
    return N.Convert(t, e, kind)


def swz(e: N.Expr, comps: str) -> N.Swizzle:
    idx = tuple("xyzw".index(ch) for ch in comps)
    kind = T.scalar_kind(e.type)
    assert kind is not None
    t: T.Type = T.ScalarType(kind) if len(idx) == 1 else T.VectorType(kind, len(idx))
    return N.Swizzle(t, e, idx)


def index(e: N.Expr, i: N.Expr | int) -> N.Index:
    if isinstance(i, int):
        i = c(i)
    t = e.type
    if isinstance(t, T.ArrayType):
        et: T.Type = t.element
    elif isinstance(t, T.MatrixType):
        et = t.row_type
    else:
        assert isinstance(t, T.VectorType)
        et = t.element
    return N.Index(et, e, i)


def member(e: N.Expr, name: str) -> N.Member:
    assert isinstance(e.type, T.StructType)
    fld = e.type.field(name)
    assert fld is not None
    return N.Member(fld.type, e, name)


def ctor(t: T.Type, *args: N.Expr) -> N.Construct:
    return N.Construct(t, list(args))


def assign(target: N.Expr, value: N.Expr) -> N.ExprStmt:
    return N.ExprStmt(N.Assign(target, value))


def call(fn: N.Function, *args: N.Expr) -> N.Call:
    return N.Call(fn.return_type, fn, list(args))


#: test doubles of intrinsics by name (``fake_intrinsic``): the overload a call should carry
_FAKE_OVERLOADS: dict[str, intrinsics.Overload] = {}


def intr(name: str, result: T.Type, *args: N.Expr) -> N.IntrinsicCall:
    """A call as sema records it: with the overload it chose (a double's, the real table's, or
    for a name of neither an overload that belongs to no entry)."""
    params = tuple(a.type for a in args)
    if name in _FAKE_OVERLOADS:
        ov = replace(_FAKE_OVERLOADS[name], params=params, result=result)
    elif intrinsics.overloads(name):
        ov = intrinsics.find_overload(name, params)
    else:
        ov = intrinsics.Overload(name, params, result)
    return N.IntrinsicCall(result, ov, list(args))


def local(name: str, t: T.Type) -> N.Variable:
    return N.Variable(name, t, N.Storage.LOCAL)


def param(name: str, t: T.Type) -> N.Variable:
    return N.Variable(name, t, N.Storage.PARAM)


def leaves(root: N.Variable, t: T.Type, path: tuple[N.Access, ...], cg: str) -> Iterator[tuple]:
    """Uniform leaves the way the front end flattens them (numeric arrays stay arrays)."""
    if isinstance(t, T.StructType):
        for f in t.fields:
            yield from leaves(root, f.type, (*path, N.Access(member=f.name)), f"{cg}.{f.name}")
    elif isinstance(t, T.ArrayType) and isinstance(t.element, T.StructType):
        for i in range(t.size):
            yield from leaves(root, t.element, (*path, N.Access(index=i)), f"{cg}[{i}]")
    else:
        yield cg, t, path


def uniform_leaves(var: N.Variable) -> list[N.InterfaceVar]:
    return [
        N.InterfaceVar(cg, t, N.Direction.IN, N.Variability.UNIFORM, None, None, var, path)
        for cg, t, path in leaves(var, var.type, (), var.name)
    ]


def varying(
    var: N.Variable | None, t: T.Type, direction: N.Direction, semantic: str, path=(), cg=""
) -> N.InterfaceVar:
    return N.InterfaceVar(
        cg or (var.name if var else "return"),
        t,
        direction,
        N.Variability.VARYING,
        semantic,
        binding.canonical(semantic),
        var,
        tuple(path),
    )


class Entry:
    """Builds an entry function and its interface."""

    def __init__(self, stage: N.Stage = N.Stage.VERTEX) -> None:
        self.stage = stage
        self.params: list[N.Param] = []
        self.interface: list[N.InterfaceVar] = []
        self.functions: list[N.Function] = []
        self.globals: list[N.GlobalVar] = []
        self.structs: list[T.Type] = []
        self.body: list[N.Stmt] = []
        self.return_type: T.Type = T.VOID
        self.return_semantic: str | None = None

    def input(self, name: str, t: T.Type, semantic: str) -> N.Variable:
        v = param(name, t)
        self.params.append(N.Param(v, N.Direction.IN, semantic=semantic))
        self.interface.append(varying(v, t, N.Direction.IN, semantic))
        return v

    def output(self, name: str, t: T.Type, semantic: str) -> N.Variable:
        v = param(name, t)
        self.params.append(N.Param(v, N.Direction.OUT, semantic=semantic))
        self.interface.append(varying(v, t, N.Direction.OUT, semantic))
        return v

    def uniform(self, name: str, t: T.Type, default: tuple[float, ...] | None = None) -> N.Variable:
        v = param(name, t)
        self.params.append(N.Param(v, N.Direction.IN, uniform=True))
        ls = uniform_leaves(v)
        if default is not None:
            ls[0].default = default
        self.interface.extend(ls)
        return v

    def global_uniform(self, name: str, t: T.Type) -> N.Variable:
        v = N.Variable(name, t, N.Storage.UNIFORM)
        self.globals.append(N.GlobalVar(v))
        self.interface.extend(uniform_leaves(v))
        return v

    def program(self) -> N.Program:
        entry = N.Function(
            "main", self.params, self.return_type, self.return_semantic, N.Block(self.body)
        )
        return N.Program(
            self.stage,
            entry,
            [*self.functions, entry],
            self.structs,
            self.globals,
            self.interface,
        )


def function(
    name: str, ret: T.Type, params: list[N.Param], body: list[N.Stmt], unique=""
) -> N.Function:
    return N.Function(name, params, ret, None, N.Block(body), unique_name=unique or name)


# ----------------------------------------------------------------------------- tools


GLSLANG = shutil.which("glslangValidator")


def validate(src: str, stage: str) -> None:
    """glslangValidator must accept the shader (skipped with a reason when it is missing)."""
    if GLSLANG is None:
        pytest.skip("glslangValidator not installed (Debian package glslang-tools)")
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / f"shader.{stage}"
        path.write_text(src)
        r = subprocess.run([GLSLANG, "-S", stage, str(path)], capture_output=True, text=True)
    assert r.returncode == 0, f"glslangValidator rejected:\n{r.stdout}{r.stderr}\n{numbered(src)}"


def numbered(src: str) -> str:
    return "\n".join(f"{i + 1:3}: {line}" for i, line in enumerate(src.splitlines()))


@pytest.fixture(scope="module")
def gl(gl_context):
    ctx = gl_context
    fbo = ctx.simple_framebuffer((1, 1))  # Mesa refuses draws, even transform feedback,
    fbo.use()  # while no complete framebuffer is bound
    ctx.extra = fbo
    yield ctx
    fbo.release()


#: the reflection of each program emit_checked wrote (the IR holds no GLSL names)
REFLECTIONS: dict[N.Program, glsl.Reflection] = {}


def gname(program: N.Program, leaf: N.InterfaceVar) -> str:
    return REFLECTIONS[program].name(leaf)


def gloc(program: N.Program, leaf: N.InterfaceVar) -> int | None:
    return REFLECTIONS[program].location(leaf)


def emit_checked(program: N.Program) -> str:
    src, REFLECTIONS[program] = glsl.emit(program)
    validate(src, "vert" if program.stage is N.Stage.VERTEX else "frag")
    return src


def set_uniforms(prog, program: N.Program, values: dict[str, object]) -> None:
    """Upload by Cg name: matrices as their row-major float32 bytes (the contract)."""
    by_cg = {leaf.cg_name: leaf for leaf in program.uniforms()}
    for cg_name, value in values.items():
        leaf = by_cg[cg_name]
        kind = T.scalar_kind(leaf.type.element if isinstance(leaf.type, T.ArrayType) else leaf.type)
        dtype = np.int32 if kind in (I, B) else np.float32
        if gname(program, leaf) in prog:
            u = prog[gname(program, leaf)]
            data = np.asarray(value, dtype).tobytes()
            u.write(data[: u.array_length * u.dimension * 4])  # GL may trim unused elements


def run_vertex(
    gl,
    program: N.Program,
    outputs: list[str],
    attributes: dict[str, np.ndarray] | None = None,
    uniforms: dict[str, object] | None = None,
    n: int = 1,
) -> np.ndarray:
    """Run a vertex program on ``n`` points; returns (n, len(outputs), 4) captured varyings."""
    import moderngl

    src = emit_checked(program)
    names = [binding.varying_name(b) for b in outputs]
    prog = gl.program(vertex_shader=src, varyings=names)
    set_uniforms(prog, program, uniforms or {})
    content = []
    bufs = []
    for leaf in program.inputs():
        data = np.asarray((attributes or {})[leaf.binding], np.float32).reshape(n, 4)
        buf = gl.buffer(data.tobytes())
        bufs.append(buf)
        if gname(program, leaf) in prog:
            content.append((buf, "4f", gname(program, leaf)))
    vao = gl.vertex_array(prog, content)
    out = gl.buffer(reserve=n * 16 * len(names))
    vao.transform(out, mode=moderngl.POINTS, vertices=n)
    result = np.frombuffer(out.read(), dtype=np.float32).reshape(n, len(names), 4).copy()
    for obj in (vao, out, prog, *bufs):
        obj.release()
    return result


FULLSCREEN = """#version 330 core
layout(location = 0) in vec2 pos;
void main() { gl_Position = vec4(pos, 0.0, 1.0); }
"""


def run_fragment(
    gl,
    fragment: N.Program,
    size: tuple[int, int] = (4, 4),
    vertex_src: str = FULLSCREEN,
    uniforms: dict[str, object] | None = None,
    attachments: int = 1,
    vertices: np.ndarray | None = None,
    attribute: str = "pos",
) -> list[np.ndarray]:
    """Draw a full-viewport quad into float colour buffers; returns each as (h, w, 4)."""
    src = emit_checked(fragment)
    prog = gl.program(vertex_shader=vertex_src, fragment_shader=src)
    set_uniforms(prog, fragment, uniforms or {})
    if vertices is None:
        vertices = np.array([-1, -1, 1, -1, -1, 1, -1, 1, 1, -1, 1, 1], np.float32)
    vbo = gl.buffer(np.asarray(vertices, np.float32).tobytes())
    vao = gl.vertex_array(prog, [(vbo, "2f", attribute)])
    texs = [gl.texture(size, 4, dtype="f4") for _ in range(attachments)]
    depth = gl.depth_texture(size)
    fbo = gl.framebuffer(color_attachments=texs, depth_attachment=depth)
    fbo.use()
    fbo.clear(0.25, 0.25, 0.25, 0.25, depth=1.0)
    vao.render()
    images = [
        np.frombuffer(fbo.read(components=4, dtype="f4", attachment=i), np.float32)
        .reshape(size[1], size[0], 4)
        .copy()
        for i in range(attachments)
    ]
    for obj in (vao, vbo, prog, fbo, depth, *texs):
        obj.release()
    gl.extra.use()
    return images


def fake_intrinsic(
    monkeypatch,
    name: str,
    spelling: intrinsics.GlslSpelling,
    out_params: frozenset[int] = frozenset(),
    helpers: Callable[[intrinsics.Overload, list[str]], dict[str, str]] | None = None,
) -> None:
    """A test double of an intrinsic: ``intr(name, ...)`` calls carry an overload bound to this
    entry.  The stdlib table is left alone: the backend reaches the double only through the
    overload on the call."""
    entry = intrinsics.Intrinsic(name, (), spelling, lambda ctx, *a: None, glsl_helpers=helpers)
    ov = intrinsics.Overload(name, (), T.VOID, out_params, intrinsic=entry)
    monkeypatch.setitem(_FAKE_OVERLOADS, name, ov)


MUL = "({1} * {0})"  # the contract's spelling of mul(A, B) over the transposed storage

RNG = np.random.default_rng(20070101)


def out4(e: Entry, k: int) -> N.Variable:
    return e.output(f"o{k}", fv(4), f"TEXCOORD{k}")


# ----------------------------------------------------------------------------- matrices


@pytest.mark.gl
def test_mul_over_transposed_storage_matches_numpy(gl, monkeypatch):
    fake_intrinsic(monkeypatch, "mul", MUL)
    e = Entry()
    v = e.input("v", fv(4), "POSITION")
    m = e.uniform("M", fm(3, 4))
    a = e.uniform("A", fm(2, 3))
    o = [out4(e, k) for k in range(4)]
    p = local("P", fm(2, 4))
    e.body = [
        assign(swz(ref(o[0]), "xyz"), intr("mul", fv(3), ref(m), ref(v))),
        assign(ref(o[1]), intr("mul", fv(4), swz(ref(v), "xyz"), ref(m))),
        N.VarDecl(p, intr("mul", fm(2, 4), ref(a), ref(m))),
        assign(ref(o[2]), index(ref(p), 0)),
        assign(ref(o[3]), index(ref(p), 1)),
    ]
    prog = e.program()
    mv = RNG.normal(size=(3, 4)).astype(np.float32)
    av = RNG.normal(size=(2, 3)).astype(np.float32)
    vv = RNG.normal(size=4).astype(np.float32)
    got = run_vertex(
        gl,
        prog,
        ["TEXCOORD0", "TEXCOORD1", "TEXCOORD2", "TEXCOORD3"],
        {"POSITION": vv},
        {"M": mv, "A": av},
    )[0]
    np.testing.assert_allclose(got[0, :3], mv @ vv, rtol=1e-5, atol=1e-6)
    assert got[0, 3] == 0.0  # an unwritten component of an out parameter
    np.testing.assert_allclose(got[1], vv[:3] @ mv, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(got[2:4], av @ mv, rtol=1e-5, atol=1e-6)
    src = glsl.emit(prog).text
    assert "uniform mat3x4 M;" in src and "uniform mat2x3 A;" in src


@pytest.mark.gl
def test_matrix_rows_elements_blocks_reshapes_and_smears(gl):
    e = Entry()
    m = e.uniform("M", fm(4, 4))
    s = e.uniform("s", FLOAT)
    v = e.uniform("v", fv(4))
    o = [out4(e, k) for k in range(8)]
    m3 = local("m3", fm(3, 3))
    m22 = local("m22", fm(2, 2))
    row = local("row", INT)
    e.body = [
        N.VarDecl(row, c(2)),
        assign(ref(o[0]), index(ref(m), ref(row))),  # dynamic row
        assign(
            ref(o[1]),
            ctor(
                fv(4),
                index(index(ref(m), 2), 1),
                index(index(ref(m), 0), 3),
                N.MatrixSwizzle(fv(2), ref(m), ((1, 2), (3, 0))),
            ),
        ),
        N.VarDecl(m3, cvt(ref(m), fm(3, 3), N.ConvertKind.MATRIX_BLOCK)),
        assign(swz(ref(o[2]), "xyz"), index(ref(m3), 2)),
        N.VarDecl(m22, cvt(ref(v), fm(2, 2), N.ConvertKind.RESHAPE)),
        assign(swz(ref(o[3]), "xy"), index(ref(m22), 1)),
        assign(swz(ref(o[3]), "zw"), index(ctor(fm(2, 2), c(1.0), c(2.0), c(3.0), c(4.0)), 1)),
        # matrix + smeared scalar, smear of a non-trivial scalar, component-wise *
        assign(ref(o[4]), index(binop(Op.ADD, ref(m), smear(ref(s), fm(4, 4))), 3)),
        assign(ref(o[5]), index(smear(binop(Op.MUL, ref(s), c(3.0)), fm(4, 4)), 0)),
        assign(ref(o[6]), index(binop(Op.MUL, ref(m), ref(m)), 1)),
        assign(ref(o[7]), cvt(ref(m22), fv(4), N.ConvertKind.RESHAPE)),
    ]
    prog = e.program()
    mv = RNG.normal(size=(4, 4)).astype(np.float32)
    vv = np.array([1, 2, 3, 4], np.float32)
    got = run_vertex(
        gl, prog, [f"TEXCOORD{k}" for k in range(8)], {}, {"M": mv, "s": 0.5, "v": vv}
    )[0]
    np.testing.assert_allclose(got[0], mv[2], rtol=1e-6)
    np.testing.assert_allclose(got[1], [mv[2, 1], mv[0, 3], mv[1, 2], mv[3, 0]], rtol=1e-6)
    np.testing.assert_allclose(got[2, :3], mv[2, :3], rtol=1e-6)
    np.testing.assert_allclose(got[3], [3, 4, 3, 4])
    np.testing.assert_allclose(got[4], mv[3] + 0.5, rtol=1e-6)
    np.testing.assert_allclose(got[5], [1.5] * 4)
    np.testing.assert_allclose(got[6], mv[1] * mv[1], rtol=1e-6)
    np.testing.assert_allclose(got[7], vv)
    src = glsl.emit(prog).text
    assert "matrixCompMult" in src
    assert "mat4(s)" not in src  # GLSL's mat4(s) is diagonal; a Cg smear fills every element


def kind(e: N.Expr, t: T.Type) -> N.Convert:
    return cvt(e, t, N.ConvertKind.KIND)


def sel(cnd: N.Expr, a: N.Expr, b: N.Expr) -> N.Select:
    return N.Select(a.type, cnd, a, b)


# ----------------------------------------------------------------------------- operators


@pytest.mark.gl
def test_vector_comparisons_logic_and_select(gl):
    e = Entry()
    a, b = e.uniform("a", fv(4)), e.uniform("b", fv(4))
    ia, ib = e.uniform("ia", iv(4)), e.uniform("ib", iv(4))
    o = [out4(e, k) for k in range(6)]
    lt = binop(Op.LT, ref(a), ref(b))
    pos = binop(Op.GT, ref(a), smear(c(0.0), fv(4)))
    e.body = [
        assign(ref(o[0]), kind(lt, fv(4))),
        assign(ref(o[1]), sel(lt, ref(a), ref(b))),
        assign(ref(o[2]), kind(sel(binop(Op.GE, ref(ia), ref(ib)), ref(ia), ref(ib)), fv(4))),
        assign(ref(o[3]), kind(binop(Op.AND, lt, pos), fv(4))),
        assign(ref(o[4]), kind(binop(Op.OR, N.Unary(bv(4), N.UnaryOp.NOT, lt), pos), fv(4))),
        assign(ref(o[5]), kind(binop(Op.NE, lt, pos), fv(4))),
    ]
    av = np.array([1.0, -2.0, 3.0, -0.5], np.float32)
    bv_ = np.array([2.0, -3.0, 3.0, 0.5], np.float32)
    iav, ibv = np.array([5, -7, 0, 3], np.int32), np.array([2, 3, 0, 4], np.int32)
    got = run_vertex(
        gl,
        e.program(),
        [f"TEXCOORD{k}" for k in range(6)],
        {},
        {"a": av, "b": bv_, "ia": iav, "ib": ibv},
    )[0]
    ltv, posv = av < bv_, av > 0
    np.testing.assert_array_equal(got[0], ltv.astype(np.float32))
    np.testing.assert_array_equal(got[1], np.where(ltv, av, bv_))
    np.testing.assert_array_equal(got[2], np.where(iav >= ibv, iav, ibv).astype(np.float32))
    np.testing.assert_array_equal(got[3], (ltv & posv).astype(np.float32))
    np.testing.assert_array_equal(got[4], (~ltv | posv).astype(np.float32))
    np.testing.assert_array_equal(got[5], (ltv != posv).astype(np.float32))


def c_div(x: int, y: int) -> int:
    q = abs(x) // abs(y)
    return q if (x >= 0) == (y >= 0) else -q


@pytest.mark.gl
def test_integer_arithmetic_follows_c(gl):
    e = Entry()
    ia, ib = e.uniform("ia", iv(4)), e.uniform("ib", iv(4))
    o = [out4(e, k) for k in range(4)]
    e.body = [
        assign(ref(o[0]), kind(binop(Op.MOD, ref(ia), ref(ib)), fv(4))),
        assign(ref(o[1]), kind(binop(Op.DIV, ref(ia), ref(ib)), fv(4))),
        assign(
            ref(o[2]),
            kind(
                binop(
                    Op.BITXOR,
                    binop(Op.SHL, ref(ia), c(2)),
                    N.Unary(iv(4), N.UnaryOp.BITNOT, ref(ib)),
                ),
                fv(4),
            ),
        ),
        assign(
            ref(o[3]),
            kind(
                binop(Op.BITOR, binop(Op.SHR, ref(ia), c(1)), binop(Op.BITAND, ref(ia), ref(ib))),
                fv(4),
            ),
        ),
    ]
    iav, ibv = [7, -7, 7, -7], [3, 3, -3, -3]
    got = run_vertex(
        gl, e.program(), [f"TEXCOORD{k}" for k in range(4)], {}, {"ia": iav, "ib": ibv}
    )[0]
    pairs = list(zip(iav, ibv, strict=True))
    assert list(got[0]) == [x - y * c_div(x, y) for x, y in pairs]  # C: -7 % 3 == -1
    assert list(got[1]) == [c_div(x, y) for x, y in pairs]
    assert list(got[2]) == [(x << 2) ^ ~y for x, y in pairs]
    assert list(got[3]) == [(x >> 1) | (x & y) for x, y in pairs]


@pytest.mark.gl
def test_logical_operators_and_select_evaluate_both_sides(gl):
    """Cg's && / || / ?: never short-circuit (Cg Users Manual, "Boolean" operators)."""
    e = Entry()
    o = out4(e, 0)
    x, y, z = local("x", INT), local("y", INT), local("z", INT)
    flag = local("flag", BOOL)
    bump = N.IncDec(ref(x), 1, prefix=True)
    e.body = [
        N.VarDecl(x, c(0)),
        N.VarDecl(y, c(0)),
        N.VarDecl(z, c(0)),
        N.VarDecl(flag, binop(Op.AND, c(False), binop(Op.GT, bump, c(0)))),
        assign(ref(flag), binop(Op.OR, c(True), binop(Op.GT, N.IncDec(ref(x), 1, False), c(0)))),
        assign(ref(z), sel(c(True), c(1), N.Assign(ref(y), c(5)))),
        assign(
            ref(o),
            ctor(
                fv(4),
                kind(ref(x), FLOAT),
                kind(ref(y), FLOAT),
                kind(ref(z), FLOAT),
                kind(ref(flag), FLOAT),
            ),
        ),
    ]
    got = run_vertex(gl, e.program(), ["TEXCOORD0"])[0, 0]
    assert list(got) == [2.0, 5.0, 1.0, 1.0]


# ----------------------------------------------------------------------------- assignment


@pytest.mark.gl
def test_assignment_expressions_incdec_and_matrix_swizzle_writes(gl):
    e = Entry()
    o = [out4(e, k) for k in range(4)]
    a, b, i = local("a", FLOAT), local("b", FLOAT), local("i", INT)
    m = local("m", fm(3, 3))
    v = local("v", fv(4))
    e.body = [
        N.VarDecl(a, c(1.0)),
        N.VarDecl(b, c(0.0)),
        N.VarDecl(i, c(3)),
        # b = (a = 2) + 1  → a 2, b 3; post/pre increments as values
        assign(ref(b), binop(Op.ADD, N.Assign(ref(a), c(2.0)), c(1.0))),
        assign(
            ref(o[0]),
            ctor(
                fv(4),
                ref(a),
                ref(b),
                kind(N.IncDec(ref(i), 1, False), FLOAT),
                kind(N.IncDec(ref(i), -1, True), FLOAT),
            ),
        ),
        N.VarDecl(m, smear(c(0.0), fm(3, 3))),
        # m._m01_m20 = float2(5, 6); written again through a swizzle of the matrix swizzle
        assign(N.MatrixSwizzle(fv(2), ref(m), ((0, 1), (2, 0))), ctor(fv(2), c(5.0), c(6.0))),
        assign(swz(N.MatrixSwizzle(fv(2), ref(m), ((1, 1), (2, 2))), "y"), c(7.0)),
        assign(ref(o[1]), ctor(fv(4), index(ref(m), 0), c(0.0))),
        # o1.w = (m._m10_m12 = float2(8, 9)).y: a matrix-swizzle assignment used as a value
        assign(
            swz(ref(o[1]), "w"),
            swz(
                N.Assign(
                    N.MatrixSwizzle(fv(2), ref(m), ((1, 0), (1, 2))), ctor(fv(2), c(8.0), c(9.0))
                ),
                "y",
            ),
        ),
        assign(ref(o[2]), ctor(fv(4), index(ref(m), 1), index(index(ref(m), 2), 2))),
        N.VarDecl(v, ctor(fv(4), c(1.0), c(2.0), c(3.0), c(4.0))),
        # v.wx = v.xw (a swizzled l-value), v.zy.x = 9 (a swizzle of a swizzle)
        assign(swz(ref(v), "wx"), swz(ref(v), "xw")),
        assign(swz(swz(ref(v), "zy"), "x"), c(9.0)),
        assign(ref(o[3]), ref(v)),
    ]
    got = run_vertex(gl, e.program(), [f"TEXCOORD{k}" for k in range(4)])[0]
    assert list(got[0]) == [2.0, 3.0, 3.0, 3.0]
    assert list(got[1]) == [0.0, 5.0, 0.0, 9.0]
    assert list(got[2]) == [8.0, 0.0, 9.0, 7.0]
    assert list(got[3]) == [4.0, 2.0, 9.0, 1.0]


# ----------------------------------------------------------------------------- control flow


@pytest.mark.gl
def test_loops_with_several_inits_and_steps_break_continue(gl):
    e = Entry()
    o = out4(e, 0)
    i, j, s, k, w = (
        local("i", INT),
        local("j", INT),
        local("s", INT),
        local("k", INT),
        local("w", INT),
    )
    e.body = [
        N.VarDecl(s, c(0)),
        N.VarDecl(i, None),
        N.VarDecl(j, None),
        # for (i = 0, j = 10; i < j; i++, j--) { if (i == 2) continue; s += i * j; }
        N.For(
            [assign(ref(i), c(0)), assign(ref(j), c(10))],
            binop(Op.LT, ref(i), ref(j)),
            [
                N.Assign(ref(i), binop(Op.ADD, ref(i), c(1))),
                N.Assign(ref(j), binop(Op.SUB, ref(j), c(1))),
            ],
            N.Block(
                [
                    N.If(binop(Op.EQ, ref(i), c(2)), N.Continue()),
                    assign(ref(s), binop(Op.ADD, ref(s), binop(Op.MUL, ref(i), ref(j)))),
                ]
            ),
        ),
        # for (int k = 0; ; k++) { if (k > 6) break; } then while/do-while
        N.For(
            [N.VarDecl(k, c(0))],
            None,
            [N.Assign(ref(k), binop(Op.ADD, ref(k), c(1)))],
            N.If(binop(Op.GT, ref(k), c(6)), N.Break(), None),
        ),
        N.VarDecl(w, c(0)),
        N.While(binop(Op.LT, ref(w), c(5)), assign(ref(w), binop(Op.ADD, ref(w), c(2)))),
        N.DoWhile(N.Block([assign(ref(w), binop(Op.ADD, ref(w), c(100)))]), c(False)),
        N.If(
            binop(Op.GT, ref(w), c(1000)),
            assign(ref(w), c(-1)),
            N.Block([assign(ref(w), binop(Op.ADD, ref(w), c(1)))]),
        ),
        assign(
            ref(o),
            ctor(
                fv(4),
                kind(ref(s), FLOAT),
                kind(ref(i), FLOAT),
                kind(ref(j), FLOAT),
                kind(ref(w), FLOAT),
            ),
        ),
    ]
    expected_s, ii, jj = 0, 0, 10
    while ii < jj:
        if ii != 2:
            expected_s += ii * jj
        ii, jj = ii + 1, jj - 1
    got = run_vertex(gl, e.program(), ["TEXCOORD0"])[0, 0]
    assert list(got) == [expected_s, ii, jj, 6 + 100 + 1]


# ----------------------------------------------------------------------------- uniforms


LIGHT = T.StructType(
    "Light",
    (
        T.StructField("color", fv(3)),
        T.StructField("power", FLOAT),
        T.StructField("weights", T.ArrayType(FLOAT, 2)),
    ),
)


@pytest.mark.gl
def test_struct_uniforms_are_flattened_and_read_statically_and_dynamically(gl):
    e = Entry()
    e.structs = [LIGHT]
    lights = e.uniform("lights", T.ArrayType(LIGHT, 2))
    single = e.global_uniform("sun", LIGHT)
    colors = e.uniform("colors", T.ArrayType(fv(4), 3))
    n = e.uniform("n", INT)
    o = [out4(e, k) for k in range(4)]
    dyn = index(ref(lights), ref(n))
    e.body = [
        assign(
            ref(o[0]),
            ctor(fv(4), member(index(ref(lights), 1), "color"), member(ref(single), "power")),
        ),
        assign(ref(o[1]), ctor(fv(4), member(dyn, "color"), index(member(dyn, "weights"), 1))),
        assign(ref(o[2]), index(ref(colors), ref(n))),
        assign(
            ref(o[3]),
            ctor(
                fv(4),
                index(member(ref(single), "weights"), 0),
                member(index(ref(lights), 0), "power"),
                c(0.0),
                c(0.0),
            ),
        ),
    ]
    prog = e.program()
    src = emit_checked(prog)
    names = {leaf.cg_name: gname(prog, leaf) for leaf in prog.uniforms()}
    assert names["lights[0].color"] == "lights_0_color"
    assert names["lights[1].weights"] == "lights_1_weights"
    assert names["sun.power"] == "sun_power"
    assert names["colors"] == "colors" and "uniform vec4 colors[3];" in src
    values = {
        "lights[0].color": [0.1, 0.2, 0.3],
        "lights[0].power": 4.0,
        "lights[0].weights": [5, 6],
        "lights[1].color": [0.4, 0.5, 0.6],
        "lights[1].power": 7.0,
        "lights[1].weights": [8, 9],
        "sun.color": [1, 1, 1],
        "sun.power": 10.0,
        "sun.weights": [11, 12],
        "colors": np.arange(12),
        "n": 1,
    }
    got = run_vertex(gl, prog, [f"TEXCOORD{k}" for k in range(4)], {}, values)[0]
    np.testing.assert_allclose(got[0], [0.4, 0.5, 0.6, 10.0], rtol=1e-6)
    np.testing.assert_allclose(got[1], [0.4, 0.5, 0.6, 9.0], rtol=1e-6)
    np.testing.assert_allclose(got[2], [4, 5, 6, 7])
    np.testing.assert_allclose(got[3], [11, 4, 0, 0])


def test_reserved_uniform_names_get_the_prefix_and_defaults_become_initialisers():
    e = Entry()
    tex = e.uniform("texture", fv(2), default=(1.5, -2.0))
    mat = e.uniform("sample", fm(2, 2), default=(1.0, 2.0, 3.0, 4.0))
    o = out4(e, 0)
    e.body = [assign(ref(o), ctor(fv(4), ref(tex), index(ref(mat), 1)))]
    prog = e.program()
    src = emit_checked(prog)
    names = {leaf.cg_name: gname(prog, leaf) for leaf in prog.uniforms()}
    assert names == {"texture": "cg_texture", "sample": "cg_sample"}
    assert "uniform vec2 cg_texture = vec2(1.5, (-2.0));" in src
    # row by row in Cg, so the GLSL columns (Cg rows) are (1, 2) and (3, 4)
    assert "uniform mat2 cg_sample = mat2(vec2(1.0, 2.0), vec2(3.0, 4.0));" in src


# ----------------------------------------------------------------------------- functions and names


@pytest.mark.gl
def test_user_functions_with_out_inout_and_reserved_names(gl):
    e = Entry()
    o = [out4(e, k) for k in range(2)]
    # float reflect(float input, out float output, inout float sample): a user function
    # named like a GLSL built-in, with parameters named like GLSL keywords
    pin, pout, pio = param("input", FLOAT), param("output", FLOAT), param("sample", FLOAT)
    tex = local("texture", FLOAT)
    reflect = function(
        "reflect",
        FLOAT,
        [N.Param(pin), N.Param(pout, N.Direction.OUT), N.Param(pio, N.Direction.INOUT)],
        [
            N.VarDecl(tex, binop(Op.MUL, ref(pin), c(2.0))),
            assign(ref(pout), binop(Op.ADD, ref(tex), c(1.0))),
            assign(ref(pio), binop(Op.MUL, ref(pio), c(10.0))),
            N.Return(binop(Op.SUB, ref(tex), ref(pio))),
        ],
    )
    # two overloads of one Cg name, told apart by unique_name
    q1, q2 = param("x", FLOAT), param("x", fv(2))
    f1 = function(
        "twice", FLOAT, [N.Param(q1)], [N.Return(binop(Op.MUL, ref(q1), c(2.0)))], unique="twice_f"
    )
    f2 = function(
        "twice",
        fv(2),
        [N.Param(q2)],
        [N.Return(binop(Op.MUL, ref(q2), smear(c(3.0), fv(2))))],
        unique="twice_f2",
    )
    # a function returning a struct and one returning an array
    sv = local("s", LIGHT)
    mk = function(
        "make",
        LIGHT,
        [],
        [
            N.VarDecl(sv, None),
            assign(member(ref(sv), "power"), c(4.5)),
            assign(index(member(ref(sv), "weights"), 1), c(-1.0)),
            N.Return(ref(sv)),
        ],
    )
    arr_t = T.ArrayType(FLOAT, 3)
    arr = function("arr", arr_t, [], [N.Return(N.InitList(arr_t, [c(7.0), c(8.0), c(9.0)]))])
    e.functions = [reflect, f1, f2, mk, arr]
    e.structs = [LIGHT]
    a, b, main_ = local("a", FLOAT), local("b", FLOAT), local("main", FLOAT)
    e.body = [
        N.VarDecl(a, None),
        N.VarDecl(b, c(3.0)),
        N.VarDecl(main_, call(reflect, c(1.5), ref(a), ref(b))),
        assign(ref(o[0]), ctor(fv(4), ref(main_), ref(a), ref(b), call(f1, c(1.25)))),
        assign(
            ref(o[1]),
            ctor(
                fv(4),
                call(f2, ctor(fv(2), c(1.0), c(2.0))),
                member(call(mk), "power"),
                index(call(arr), 2),
            ),
        ),
    ]
    prog = e.program()
    got = run_vertex(gl, prog, ["TEXCOORD0", "TEXCOORD1"])[0]
    assert list(got[0]) == [3.0 - 30.0, 4.0, 30.0, 2.5]
    assert list(got[1]) == [3.0, 6.0, 4.5, 9.0]
    src = glsl.emit(prog).text
    assert "float cg_reflect(float cg_input, out float cg_output, inout float cg_sample)" in src
    assert "float cg_texture = " in src
    assert "float cg_main_1 = cg_reflect(" in src  # a local 'main' meets the entry's cg_main


def test_safe_names():
    assert safe("input") == "cg_input"
    assert safe("mix") == "cg_mix" and safe("texture2D") == "cg_texture2D"
    assert safe("gl_Thing") == "cg_gl_Thing"
    assert safe("cg_mine") == "cg_cg_mine"  # the backend's namespace stays its own
    assert "__" not in safe("a__b") and "__" not in safe("__x")
    assert safe("lightDir") == "lightDir" and safe("_pos") == "_pos"
    for own in ("cg_POSITION", "cg_TEXCOORD7", "cg_smear_f_f4x4", "cg_ret", "cg_arg_0"):
        assert is_internal_safe(own)
    assert not is_internal_safe("cg_mix") and not is_internal_safe("cg_cg_x")


def test_locals_never_shadow_functions_or_globals():
    e = Entry()
    o = out4(e, 0)
    g = N.Variable("scale", FLOAT, N.Storage.GLOBAL)
    e.globals = [N.GlobalVar(g, c(2.0))]
    fparam = param("scale", FLOAT)  # a parameter with the global's name
    helper = function(
        "helper", FLOAT, [N.Param(fparam)], [N.Return(binop(Op.MUL, ref(fparam), c(3.0)))]
    )
    e.functions = [helper]
    shadow = local("helper", FLOAT)  # a local named like the function
    e.body = [
        N.VarDecl(shadow, call(helper, ref(g))),
        assign(ref(o), smear(ref(shadow), fv(4))),
    ]
    src = emit_checked(e.program())
    assert "float helper_1 = helper(scale);" in src
    assert "float helper(float scale_1)" in src


# ----------------------------------------------------------------------------- literals


FLOAT_CONSTANTS = [
    0.1,
    1e-30,
    3.4028235e38,
    16777217.0,
    -0.0,
    1.17549435e-38,
    2.5e-7,
    123456789.0,
    -7.25,
    math.inf,
    -math.inf,
    math.nan,
]


@pytest.mark.gl
def test_float_and_int_constants_round_trip_through_glsl(gl, monkeypatch):
    fake_intrinsic(monkeypatch, "asfloat", "intBitsToFloat({0})")
    e = Entry()
    n_out = (len(FLOAT_CONSTANTS) + 3) // 4
    o = [out4(e, k) for k in range(n_out + 1)]
    values = [*FLOAT_CONSTANTS, *[0.0] * (4 * n_out - len(FLOAT_CONSTANTS))]
    e.body = [
        assign(ref(o[k]), ctor(fv(4), *[c(float(x)) for x in values[4 * k : 4 * k + 4]]))
        for k in range(n_out)
    ]
    ints = [-(2**31), 2**31 - 1, -5, 3_000_000_000]  # the last wraps to 32 bits, as in GLSL
    e.body.append(assign(ref(o[n_out]), ctor(fv(4), *[intr("asfloat", FLOAT, c(x)) for x in ints])))
    got = run_vertex(gl, e.program(), [f"TEXCOORD{k}" for k in range(n_out + 1)])[0]
    flat = got[:n_out].reshape(-1)
    for want, have in zip(values, flat, strict=True):
        w = np.float32(want)
        if math.isnan(w):
            assert math.isnan(have)
        else:
            assert struct.pack("<f", w) == struct.pack("<f", have), (want, have)
    as_ints = np.frombuffer(got[n_out].tobytes(), np.int32)
    assert list(as_ints) == [-(2**31), 2**31 - 1, -5, 3_000_000_000 - 2**32]


# ----------------------------------------------------------------------------- intrinsics


@pytest.mark.gl
def test_intrinsic_spellings_helpers_out_params_and_single_evaluation(gl, monkeypatch):
    fake_intrinsic(monkeypatch, "sq", "({0} * {0})")
    helper = "float cg_mylerp(float a, float b, float t)\n{\n    return a + (b - a) * t;\n}"
    fake_intrinsic(
        monkeypatch,
        "mylerp",
        "cg_mylerp({0}, {1}, {2})",
        helpers=lambda ov, args: {"mylerp": helper},
    )
    fake_intrinsic(monkeypatch, "mymodf", "modf({0}, {1})", out_params=frozenset({1}))
    e = Entry()
    o = out4(e, 0)
    x, whole, frac = local("x", FLOAT), local("whole", FLOAT), local("frac", FLOAT)
    e.body = [
        N.VarDecl(x, c(2.0)),
        N.VarDecl(whole, c(0.0)),
        # sq(x = x + 1) must add 1 once: 9, not (3 * 4)
        N.VarDecl(frac, intr("mymodf", FLOAT, c(7.75), ref(whole))),
        assign(
            ref(o),
            ctor(
                fv(4),
                intr("sq", FLOAT, N.Assign(ref(x), binop(Op.ADD, ref(x), c(1.0)))),
                ref(x),
                intr("mylerp", FLOAT, c(1.0), c(3.0), c(0.25)),
                binop(Op.ADD, ref(whole), ref(frac)),
            ),
        ),
    ]
    src = glsl.emit(e.program()).text
    assert src.count("float cg_mylerp(") == 1
    got = run_vertex(gl, e.program(), ["TEXCOORD0"])[0, 0]
    assert list(got) == [9.0, 3.0, 1.5, 7.75]


def test_unknown_intrinsic_and_unknown_node_are_internal_errors():
    e = Entry()
    o = out4(e, 0)
    e.body = [assign(ref(o), intr("no_such_function", fv(4)))]
    with pytest.raises(GlslBackendError, match="no_such_function"):
        glsl.emit(e.program())

    class Mystery(N.Expr):
        type = FLOAT
        span = None

    e = Entry()
    o = out4(e, 0)
    e.body = [assign(ref(o), smear(Mystery(), fv(4)))]
    with pytest.raises(GlslBackendError, match="Mystery"):
        glsl.emit(e.program())

    class Odd(N.Stmt):
        span = None

    e = Entry()
    e.body = [Odd()]
    with pytest.raises(GlslBackendError, match="Odd"):
        glsl.emit(e.program())


def test_every_ir_node_class_has_a_handler():
    def subclasses(base: type) -> list[type]:
        return [
            obj
            for obj in vars(N).values()
            if isinstance(obj, type) and issubclass(obj, base) and obj is not base
        ]

    exprs, stmts = subclasses(N.Expr), subclasses(N.Stmt)
    assert len(exprs) >= 16 and len(stmts) >= 11
    missing = [k.__name__ for k in exprs if k not in glsl_expr.HANDLERS]
    missing += [k.__name__ for k in stmts if k not in glsl.STMT_HANDLERS]
    assert missing == []
    for method in glsl_expr.HANDLERS.values():
        assert callable(getattr(glsl_expr.ExprWriter, method))
    for method in glsl.STMT_HANDLERS.values():
        assert callable(getattr(glsl.StmtWriter, method))


def test_intrinsic_helper_names_stay_clear_of_user_names(gl):
    """The table's helpers live in the cg_ namespace; a user function named like one (Cg lets
    a program define its own ``smoothstep``) is renamed around it."""
    from cgpy.backends.glsl.helpers import defined_functions

    entry = intrinsics.INTRINSICS.get("smoothstep")
    if entry is None:
        pytest.skip("the intrinsics table has no smoothstep yet")
    for name, info in intrinsics.INTRINSICS.items():
        if info.glsl_helpers is None:
            continue
        for ov in intrinsics.overloads(name)[:4]:
            for text in info.glsl_helpers(ov, [f"a{i}" for i in range(len(ov.params))]).values():
                for fn in defined_functions(text):
                    assert fn.startswith("cg_") and "__" not in fn, (name, fn)
    e = Entry()
    o = out4(e, 0)
    x = param("x", FLOAT)
    user = function("smoothstep", FLOAT, [N.Param(x)], [N.Return(ref(x))], unique="smoothstep")
    e.functions = [user]
    std = intr("smoothstep", FLOAT, c(0.0), c(1.0), c(0.5))
    e.body = [assign(ref(o), ctor(fv(4), call(user, c(2.0)), std, c(0.0), c(0.0)))]
    prog = e.program()
    got = run_vertex(gl, prog, ["TEXCOORD0"])[0, 0]
    assert list(got[:2]) == [2.0, 0.5]


# ----------------------------------------------------------------------------- stage interfaces


def fragment_entry() -> Entry:
    return Entry(N.Stage.FRAGMENT)


@pytest.mark.gl
def test_vertex_varyings_link_with_a_fragment_program_reading_other_widths(gl):
    v = Entry()
    pos = v.input("position", fv(4), "POSITION")
    v_pos = v.output("hpos", fv(4), "POSITION")
    t1 = v.output("t1", fv(2), "TEXCOORD1")
    t2 = v.output("t2", FLOAT, "TEXCOORD2")
    t3 = v.output("t3", fv(4), "TEXCOORD3")
    col = v.output("col", fv(4), "COLOR0")
    v.body = [
        assign(ref(v_pos), ref(pos)),
        assign(ref(t1), ctor(fv(2), c(0.25), c(0.5))),
        assign(ref(t2), c(3.0)),
        assign(ref(t3), ctor(fv(4), c(-1.0), c(2.0), c(3.0), c(4.0))),
        assign(ref(col), ctor(fv(4), c(2.0), c(-1.0), c(0.5), c(1.0))),  # clamped to [0, 1]
    ]
    vertex = v.program()
    vsrc = emit_checked(vertex)
    assert [gname(vertex, leaf) for leaf in vertex.outputs()] == [
        "gl_Position",
        "cg_TEXCOORD1",
        "cg_TEXCOORD2",
        "cg_TEXCOORD3",
        "cg_COLOR0",
    ]
    first = vertex.inputs()[0]
    assert gloc(vertex, first) == 0 and gname(vertex, first) == "cg_POSITION"

    f = fragment_entry()
    r1 = f.input("r1", fv(4), "TEXCOORD1")
    r2 = f.input("r2", fv(4), "TEXCOORD2")
    r3 = f.input("r3", FLOAT, "TEXCOORD3")  # reads fewer components than were written
    rc = f.input("rc", fv(4), "COLOR0")
    outs = [f.output(f"c{k}", fv(4), f"COLOR{k}") for k in range(4)]
    f.body = [
        assign(ref(outs[0]), ref(r1)),
        assign(ref(outs[1]), ref(r2)),
        assign(ref(outs[2]), smear(ref(r3), fv(4))),
        assign(ref(outs[3]), ref(rc)),
    ]
    fragment = f.program()
    images = run_fragment(gl, fragment, vertex_src=vsrc, attachments=4, attribute="cg_POSITION")
    assert [gloc(fragment, leaf) for leaf in fragment.outputs()] == [0, 1, 2, 3]
    # the fragment reads varying COLOR0, so its COLOR0 output gives way
    assert [gname(fragment, leaf) for leaf in fragment.outputs()] == [
        "cg_out_COLOR0",
        "cg_COLOR1",
        "cg_COLOR2",
        "cg_COLOR3",
    ]
    np.testing.assert_allclose(images[0], np.broadcast_to([0.25, 0.5, 0.0, 1.0], (4, 4, 4)))
    np.testing.assert_allclose(images[1], np.broadcast_to([3.0, 0.0, 0.0, 1.0], (4, 4, 4)))
    np.testing.assert_allclose(images[2], np.broadcast_to([-1.0] * 4, (4, 4, 4)))
    np.testing.assert_allclose(images[3], np.broadcast_to([1.0, 0.0, 0.5, 1.0], (4, 4, 4)))


@pytest.mark.gl
def test_fragment_builtins_discard_depth_wpos_face(gl):
    f = fragment_entry()
    wpos = f.input("wpos", fv(4), "WPOS")
    face = f.input("face", FLOAT, "FACE")
    col = f.output("color", fv(4), "COLOR")
    depth = f.output("depth", FLOAT, "DEPTH")
    f.body = [
        N.If(binop(Op.LT, swz(ref(wpos), "x"), c(1.0)), N.Discard()),
        assign(ref(col), ctor(fv(4), swz(ref(wpos), "xy"), ref(face), swz(ref(wpos), "w"))),
        assign(ref(depth), c(0.25)),
    ]
    prog = f.program()
    img = run_fragment(gl, prog, size=(3, 2))[0]
    assert {leaf.cg_name: gname(prog, leaf) for leaf in prog.interface} == {
        "wpos": "gl_FragCoord",
        "face": "gl_FrontFacing",
        "color": "cg_COLOR0",
        "depth": "gl_FragDepth",
    }
    for y in range(2):
        np.testing.assert_allclose(img[y, 0], [0.25] * 4)  # discarded: the clear colour
        for x in (1, 2):
            np.testing.assert_allclose(img[y, x], [x + 0.5, y + 0.5, 1.0, 1.0])
    # back-facing triangles (clockwise) see FACE = -1
    cw = np.array([-1, -1, -1, 1, 1, -1, -1, 1, 1, 1, 1, -1], np.float32)
    img = run_fragment(gl, prog, size=(3, 2), vertices=cw)[0]
    assert img[0, 2, 2] == -1.0


@pytest.mark.gl
def test_matrix_array_and_struct_varyings_use_consecutive_semantics(gl):
    """A float4x4 input at TEXCOORD4 reads ATTR12..15 (cgc's arbvp1 binds texcoord[4..7]);
    an array at TEXCOORD1 takes TEXCOORD1, TEXCOORD2; struct members carry their semantics."""
    import moderngl

    v = Entry()
    m = v.input("m", fm(4, 4), "TEXCOORD4")
    arr = v.input("t", T.ArrayType(fv(2), 2), "TEXCOORD0")
    vs = T.StructType(
        "V2F",
        (
            T.StructField("a", fv(3), "TEXCOORD0"),
            T.StructField("b", T.ArrayType(fv(4), 2), "TEXCOORD1"),
        ),
    )
    v.structs = [vs]
    v.return_type = vs
    v.interface += [
        varying(None, fv(3), N.Direction.OUT, "TEXCOORD0", [N.Access(member="a")], "a"),
        varying(
            None, T.ArrayType(fv(4), 2), N.Direction.OUT, "TEXCOORD1", [N.Access(member="b")], "b"
        ),
    ]
    r = local("r", vs)
    v.body = [
        N.VarDecl(r, None),
        assign(member(ref(r), "a"), ctor(fv(3), index(ref(arr), 1), c(5.0))),
        assign(index(member(ref(r), "b"), 0), index(ref(m), 3)),
        assign(index(member(ref(r), "b"), 1), ctor(fv(4), index(ref(arr), 0), c(6.0), c(7.0))),
        N.Return(ref(r)),
    ]
    prog = v.program()
    src = emit_checked(prog)
    assert "layout(location = 15) in vec4 cg_TEXCOORD7;" in src
    # attributes give way where a varying output has the name (TEXCOORD0 in and out)
    assert "layout(location = 8) in vec4 cg_in_TEXCOORD0;" in src
    assert "layout(location = 9) in vec4 cg_in_TEXCOORD1;" in src
    assert {leaf.cg_name: (gname(prog, leaf), gloc(prog, leaf)) for leaf in prog.inputs()} == {
        "m": ("cg_TEXCOORD4", 12),
        "t": ("cg_in_TEXCOORD0", 8),
    }
    mv = np.arange(16, dtype=np.float32).reshape(4, 4)
    data = {
        "cg_in_TEXCOORD0": [1, 2, 0, 0],
        "cg_in_TEXCOORD1": [3, 4, 0, 0],
        **{f"cg_TEXCOORD{4 + i}": mv[i] for i in range(4)},
    }
    gprog = gl.program(vertex_shader=src, varyings=["cg_TEXCOORD0", "cg_TEXCOORD1", "cg_TEXCOORD2"])
    bufs = {k: gl.buffer(np.asarray(val, np.float32).tobytes()) for k, val in data.items()}
    vao = gl.vertex_array(gprog, [(b, "4f", k) for k, b in bufs.items() if k in gprog])
    out = gl.buffer(reserve=48)
    vao.transform(out, mode=moderngl.POINTS, vertices=1)
    got = np.frombuffer(out.read(), np.float32).reshape(3, 4)
    np.testing.assert_allclose(got[0], [3, 4, 5, 1])
    np.testing.assert_allclose(got[1], mv[3])
    np.testing.assert_allclose(got[2], [1, 2, 6, 7])


# ----------------------------------------------------------------------------- Cg Toolkit examples


MANIFEST = Path(__file__).resolve().parent / "corpus" / "toolkit_manifest.json"
#: toolkit programs cgc accepts that cgpy's front end does not (yet): no IR type for them
#: toolkit programs cgc accepts that cgpy's front end does not take yet (none, at present)
FRONT_END_GAPS: dict[str, str] = {}


def toolkit_folders() -> dict[str, list[dict]]:
    import json

    if not MANIFEST.is_file():
        return {}
    manifest = json.loads(MANIFEST.read_text())
    folders: dict[str, list[dict]] = {}
    for p in manifest["programs"]:
        folder = p["file"].rsplit("/", 1)[0]
        if not folder.startswith(("basic/", "advanced/")) or p["file"].endswith(".cgfx"):
            continue
        profiles = ("glslv", "arbvp1") if p["stage"] == "vertex" else ("glslf", "arbfp1")
        if any(p["cgc"].get(prof, {}).get("accepted") for prof in profiles):
            folders.setdefault(folder, []).append({**p, "root": manifest["root"]})
    return folders


TOOLKIT = toolkit_folders()


@pytest.mark.gl
@pytest.mark.parametrize("folder", sorted(TOOLKIT) or ["<none>"])
def test_toolkit_examples_validate_and_every_pair_links(gl, folder):
    """Every example program cgc accepts compiles, passes glslangValidator, and every vertex
    program of its folder links with every fragment program there (moderngl, Mesa)."""
    import cgpy

    if folder == "<none>":
        pytest.skip("no Cg Toolkit manifest (tests/corpus/toolkit_manifest.json)")
    root = Path(TOOLKIT[folder][0]["root"])
    if not root.is_dir():
        pytest.skip(f"Cg Toolkit examples not installed at {root}")
    shaders: dict[str, list[str]] = {"vertex": [], "fragment": []}
    for p in TOOLKIT[folder]:
        if p["file"] in FRONT_END_GAPS:
            with pytest.raises(CgError):
                cgpy.compile(root / p["file"], entry=p["entry"], stage=p["stage"])
            continue
        compiled = cgpy.compile(root / p["file"], entry=p["entry"], stage=p["stage"])
        src = compiled.glsl
        validate(src, "vert" if p["stage"] == "vertex" else "frag")
        for leaf in compiled.parameters:
            slot = compiled.reflection.slot(leaf)
            assert slot and slot.glsl_name, f"{p['file']}: {leaf.cg_name} got no GLSL name"
        shaders[p["stage"]].append(src)
    if not shaders["vertex"] and not shaders["fragment"]:
        pytest.skip(f"{folder}: only programs the front end cannot take yet ({FRONT_END_GAPS})")
    for vs in shaders["vertex"] or [FULLSCREEN]:
        for fs in shaders["fragment"] or [None]:
            prog = gl.program(vertex_shader=vs, fragment_shader=fs)
            prog.release()


@pytest.mark.gl
def test_compiled_cg_matrix_code_matches_numpy(gl):
    """End to end through the front end and the real intrinsics table."""
    import cgpy

    source = """
    void main(float4 v : POSITION, uniform float3x4 M, uniform float4x4 A,
              out float4 o0 : TEXCOORD0, out float4 o1 : TEXCOORD1,
              out float4 o2 : TEXCOORD2, out float4 o3 : TEXCOORD3,
              out float4 hpos : POSITION)
    {
        hpos = v;
        o0 = float4(mul(M, v), 1);
        o1 = mul(v.xyz, M);
        float3x3 B = (float3x3)A;
        o2 = float4(mul(B, v.xyz), fmod(v.x, 0.75));
        o3 = A[2] + M._m01_m12_m20_m23 * 2;
    }
    """
    compiled = cgpy.compile(source, stage="vertex")
    mv = RNG.normal(size=(3, 4)).astype(np.float32)
    av = RNG.normal(size=(4, 4)).astype(np.float32)
    vv = np.array([-2.125, 0.5, 1.5, 1.0], np.float32)
    got = run_vertex(
        gl, compiled.ir, [f"TEXCOORD{k}" for k in range(4)], {"POSITION": vv}, {"M": mv, "A": av}
    )[0]
    np.testing.assert_allclose(got[0], [*(mv @ vv), 1.0], rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(got[1], vv[:3] @ mv, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(got[2, :3], av[:3, :3] @ vv[:3], rtol=1e-5, atol=1e-6)
    assert got[2, 3] == pytest.approx(math.fmod(-2.125, 0.75))  # truncating: -0.625
    sw = np.array([mv[0, 1], mv[1, 2], mv[2, 0], mv[2, 3]], np.float32)
    np.testing.assert_allclose(got[3], av[2] + sw * 2, rtol=1e-6)


@pytest.mark.gl
def test_lab_shaders_validate_and_link(gl):
    import cgpy

    lab = Path(__file__).resolve().parent.parent / "shaders_cg" / "lab5"
    files = sorted(lab.glob("*_vertex.cg"))
    if not files:
        pytest.skip(f"no lab shaders at {lab}")
    for vertex_file in files:
        fragment_file = vertex_file.with_name(vertex_file.name.replace("_vertex", "_fragment"))
        vs = cgpy.compile(vertex_file, stage="vertex").glsl
        fs = cgpy.compile(fragment_file, stage="fragment").glsl
        validate(vs, "vert")
        validate(fs, "frag")
        gl.program(vertex_shader=vs, fragment_shader=fs).release()


# ----------------------------------------------------------------------------- matrices GLSL lacks


def im(r: int, c: int) -> T.MatrixType:
    return T.MatrixType(I, r, c)


@pytest.mark.gl
def test_integer_and_bool_matrices_are_arrays_of_rows(gl):
    e = Entry()
    a, b = e.uniform("A", im(2, 3)), e.uniform("B", im(2, 3))
    flag = e.uniform("flag", BOOL)
    o = [out4(e, k) for k in range(6)]
    s, x, p = local("S", im(2, 3)), local("X", im(2, 3)), local("P", im(2, 3))

    def row(m: N.Expr, r: int) -> N.Expr:
        return ctor(fv(4), kind(index(m, r), fv(3)), c(0.0))

    eq = binop(Op.EQ, ref(a), ref(b))
    e.body = [
        N.VarDecl(s, binop(Op.ADD, binop(Op.MUL, ref(a), ref(b)), smear(c(10), im(2, 3)))),
        N.VarDecl(x, ctor(im(2, 3), ctor(iv(3), c(1), c(2), c(3)), c(4), ctor(iv(2), c(5), c(6)))),
        N.VarDecl(p, N.IncDec(ref(x), 1, prefix=False)),  # x++ on an int matrix: p is the old x
        assign(ref(o[0]), row(ref(s), 0)),
        assign(ref(o[1]), row(N.Unary(im(2, 3), N.UnaryOp.NEG, ref(s)), 1)),
        assign(
            ref(o[2]),
            ctor(fv(4), kind(index(ref(p), 1), fv(3)), kind(index(index(ref(x), 1), 2), FLOAT)),
        ),
        assign(ref(o[3]), row(sel(ref(flag), ref(a), ref(b)), 1)),
        assign(ref(o[4]), ctor(fv(4), kind(index(eq, 0), fv(3)), c(0.0))),
        assign(ref(o[5]), row(kind(cvt(ref(a), fm(2, 3), N.ConvertKind.KIND), im(2, 3)), 0)),
    ]
    av = np.array([[1, -2, 3], [4, 5, -6]], np.int32)
    bv_ = np.array([[1, 2, 3], [0, 5, 1]], np.int32)
    prog = e.program()
    got = run_vertex(
        gl, prog, [f"TEXCOORD{k}" for k in range(6)], {}, {"A": av, "B": bv_, "flag": 0}
    )[0]
    sv = av * bv_ + 10
    assert list(got[0, :3]) == list(sv[0])
    assert list(got[1, :3]) == list(-sv[1])
    assert list(got[2]) == [4, 5, 6, 7]
    assert list(got[3, :3]) == list(bv_[1])
    assert list(got[4, :3]) == list((av == bv_)[0].astype(float))
    assert list(got[5, :3]) == list(av[0])
    assert "uniform ivec3 A[2];" in glsl.emit(prog).text


@pytest.mark.gl
def test_one_row_and_one_column_matrices(gl):
    e = Entry()
    r = e.uniform("R", fm(1, 4))
    col = e.uniform("C", fm(4, 1))
    m = e.uniform("M", fm(4, 4))
    o = [out4(e, k) for k in range(4)]
    blk = local("blk", fm(1, 3))
    v1234 = local("v", fv(4))
    e.body = [
        N.VarDecl(v1234, ctor(fv(4), c(1.0), c(2.0), c(3.0), c(4.0))),
        assign(ref(o[0]), index(binop(Op.ADD, ref(r), ref(r)), 0)),
        assign(ref(o[1]), cvt(ref(col), fv(4), N.ConvertKind.RESHAPE)),
        N.VarDecl(blk, cvt(ref(m), fm(1, 3), N.ConvertKind.MATRIX_BLOCK)),
        assign(ref(o[2]), ctor(fv(4), index(ref(blk), 0), index(index(ref(col), 2), 0))),
        assign(
            ref(o[3]),
            ctor(
                fv(4),
                index(cvt(ref(v1234), fm(4, 1), N.ConvertKind.RESHAPE), 3),
                N.MatrixSwizzle(fv(2), ref(r), ((0, 3), (0, 1))),
                binop(Op.MUL, index(ref(col), 1), c(2.0, fv(1))),
            ),
        ),
    ]
    rv = np.array([[1, 2, 3, 4]], np.float32)
    cv = np.array([[5], [6], [7], [8]], np.float32)
    mv = np.arange(16, dtype=np.float32).reshape(4, 4)
    got = run_vertex(
        gl, e.program(), [f"TEXCOORD{k}" for k in range(4)], {}, {"R": rv, "C": cv, "M": mv}
    )[0]
    assert list(got[0]) == [2, 4, 6, 8]
    assert list(got[1]) == [5, 6, 7, 8]
    assert list(got[2]) == [0, 1, 2, 7]
    assert list(got[3]) == [4, 4, 2, 12]


@pytest.mark.gl
def test_arrays_of_arrays_select_of_aggregates_and_scalar_swizzles(gl):
    e = Entry()
    flag = e.uniform("flag", BOOL)
    o = [out4(e, k) for k in range(3)]
    row_t = T.ArrayType(FLOAT, 3)
    grid_t = T.ArrayType(row_t, 2)
    g = local("g", grid_t)
    s = local("s", FLOAT)
    one = local("one", fv(1))
    la, lb = local("la", LIGHT), local("lb", LIGHT)
    e.structs = [LIGHT]
    init = N.InitList(
        grid_t,
        [N.InitList(row_t, [c(1.0), c(2.0), c(3.0)]), N.InitList(row_t, [c(4.0), c(5.0), c(6.0)])],
    )
    e.body = [
        N.VarDecl(g, init),
        assign(index(index(ref(g), 1), 2), c(60.0)),
        N.VarDecl(s, c(0.5)),
        N.VarDecl(one, c(7.0, fv(1))),
        N.VarDecl(la, None),
        N.VarDecl(lb, None),
        assign(member(ref(la), "power"), c(1.0)),
        assign(member(ref(lb), "power"), c(2.0)),
        assign(
            ref(o[0]),
            ctor(
                fv(4),
                index(index(ref(g), 0), 1),
                index(index(ref(g), 1), 2),
                member(sel(ref(flag), ref(la), ref(lb)), "power"),
                index(sel(ref(flag), index(ref(g), 0), index(ref(g), 1)), 0),
            ),
        ),
        assign(ref(o[1]), ctor(fv(4), swz(ref(s), "xxx"), swz(ref(one), "x"))),
        assign(ref(o[2]), ctor(fv(4), index(ref(one), 0), swz(ref(one), "xx"), c(0.0))),
    ]
    prog = e.program()
    src = emit_checked(prog)
    assert "struct cg_arr_fa3\n{\n    float a[3];\n};" in src and "#extension" not in src
    got = run_vertex(gl, prog, ["TEXCOORD0", "TEXCOORD1", "TEXCOORD2"], {}, {"flag": 0})[0]
    assert list(got[0]) == [2.0, 60.0, 2.0, 4.0]
    assert list(got[1]) == [0.5, 0.5, 0.5, 7.0]
    assert list(got[2]) == [7.0, 7.0, 7.0, 0.0]


@pytest.mark.gl
def test_written_uniform_parameters_get_a_copy(gl):
    """Cg passes uniform parameters by value, so the entry may change them; GLSL uniforms
    are read-only."""
    e = Entry()
    k = e.uniform("k", fv(4))
    o = out4(e, 0)
    e.body = [
        assign(swz(ref(k), "x"), binop(Op.MUL, swz(ref(k), "x"), c(2.0))),
        N.ExprStmt(N.IncDec(swz(ref(k), "y"), 1, prefix=False)),
        assign(ref(o), ref(k)),
    ]
    prog = e.program()
    got = run_vertex(gl, prog, ["TEXCOORD0"], {}, {"k": [1, 2, 3, 4]})[0, 0]
    assert list(got) == [2, 3, 3, 4]
    assert gname(prog, prog.uniforms()[0]) == "k"


def test_what_glsl_cannot_express_is_a_user_error():
    e = Entry()
    e.uniform("tex", T.SamplerType(T.SamplerKind.S2D))
    o = out4(e, 0)
    alias = local("alias", T.SamplerType(T.SamplerKind.S2D))
    e.body = [N.VarDecl(alias, ref(e.params[0].var)), assign(ref(o), smear(c(0.0), fv(4)))]
    with pytest.raises(CgError) as err:
        glsl.emit(e.program())
    assert "E2901" in err.value.render() and "alias" in err.value.render()
    e = Entry()
    e.body = [N.Discard()]
    with pytest.raises(CgError, match="discard"):
        glsl.emit(e.program())


def test_one_sampler_read_by_a_depth_compare_and_a_plain_lookup_is_located_e2901():
    """GLSL has no type for it (cgc's glslf: C6504; arbfp1 takes it); found by the fuzzer:
    a float2 -> float3 swap in C3E6f_twoTextures gave glslangValidator-invalid GLSL."""
    import cgpy

    source = (
        "float4 look(sampler2D s, float3 c) { return tex2D(s, c); }\n"
        "float4 main(float2 uv : TEXCOORD0, float3 pc : TEXCOORD1, uniform sampler2D decal)"
        " : COLOR\n{\n    return tex2D(decal, uv) + look(decal, pc);\n}\n"
    )
    compiled = cgpy.compile(source, stage="fragment", name="two.cg")
    with pytest.raises(CgError) as err:
        _ = compiled.glsl
    text = err.value.render()
    assert "E2901" in text and "'decal'" in text and "C6504" in text
    assert "two.cg:1:" in text  # at the depth-compare lookup, inside look()
    # each lookup alone is fine
    alone = source.replace("tex2D(decal, uv) + ", "")
    assert "sampler2DShadow" in cgpy.compile(alone, stage="fragment").glsl


@pytest.mark.gl
def test_samplers_in_uniform_structs_and_shadow_lookups(gl):
    import cgpy

    source = """
    struct Material { float4 tint; sampler2D tex; };
    float4 look(sampler2D s, float4 c) { return tex2D(s, c.xyz); }
    void main(float2 uv : TEXCOORD0, float4 pc : TEXCOORD1, uniform Material mat,
              uniform sampler2D depthMap, out float4 color : COLOR)
    {
        color = tex2D(mat.tex, uv) * mat.tint + look(depthMap, pc);
    }
    """
    compiled = cgpy.compile(source, stage="fragment")
    src = compiled.glsl
    validate(src, "frag")
    names = {leaf.cg_name: compiled.reflection.name(leaf) for leaf in compiled.parameters}
    assert names["mat.tex"] == "mat_tex" and names["mat.tint"] == "mat_tint"
    # a float3 tex2D is a depth-compare lookup (the table's shadow overload), so the
    # sampler and the parameter it reaches through are sampler2DShadow
    assert "uniform sampler2DShadow depthMap;" in src
    assert "sampler2DShadow s" in src
    assert "uniform sampler2D mat_tex;" in src
    vs = """#version 330 core
    layout(location = 0) in vec2 pos;
    out vec4 cg_TEXCOORD0;
    out vec4 cg_TEXCOORD1;
    void main()
    {
        gl_Position = vec4(pos, 0.0, 1.0);
        cg_TEXCOORD0 = vec4(0.5, 0.5, 0.0, 1.0);
        cg_TEXCOORD1 = vec4(1.0, 1.0, 0.5, 2.0);  // projected: (0.5, 0.5), reference 0.25
    }
    """
    f = gl.program(vertex_shader=vs, fragment_shader=src)
    tex = gl.texture((1, 1), 4, bytes([255, 128, 0, 255]))
    tex.use(0)
    f["mat_tex"].value = 0
    f["mat_tint"].value = (1.0, 0.5, 2.0, 1.0)
    depth = gl.depth_texture((1, 1), np.array([0.5], np.float32).tobytes())
    depth.compare_func = "<="  # passes (1.0) where the reference <= the stored depth
    depth.use(1)
    f["depthMap"].value = 1
    vbo = gl.buffer(np.array([-1, -1, 3, -1, -1, 3], np.float32).tobytes())
    vao = gl.vertex_array(f, [(vbo, "2f", "pos")])
    target = gl.texture((1, 1), 4, dtype="f4")
    fbo = gl.framebuffer([target])
    fbo.use()
    vao.render()
    img = np.frombuffer(fbo.read(components=4, dtype="f4"), np.float32)
    gl.extra.use()
    expected = np.array([1.0, 128 / 255 * 0.5, 0.0, 1.0]) + 1.0
    np.testing.assert_allclose(img, expected, atol=1e-6)
    for obj in (vao, vbo, fbo, target, depth, tex, f):
        obj.release()


@pytest.mark.gl
def test_matrix_swizzles_as_out_arguments_are_written_back(gl, monkeypatch):
    fake_intrinsic(monkeypatch, "mymodf", "modf({0}, {1})", out_params=frozenset({1}))
    e = Entry()
    o = [out4(e, k) for k in range(2)]
    pin, pio = param("a", fv(2)), param("b", fv(2))
    # void f(float2 a, inout float2 b) { b = b * 10 + a; }
    f = function(
        "f",
        T.VOID,
        [N.Param(pin), N.Param(pio, N.Direction.INOUT)],
        [
            assign(
                ref(pio), binop(Op.ADD, binop(Op.MUL, ref(pio), smear(c(10.0), fv(2))), ref(pin))
            ),
        ],
    )
    e.functions = [f]
    m = local("m", fm(2, 2))
    frac = local("frac", fv(2))
    e.body = [
        N.VarDecl(m, ctor(fm(2, 2), c(1.0), c(2.0), c(3.0), c(4.0))),
        N.ExprStmt(
            call(f, ctor(fv(2), c(5.0), c(6.0)), N.MatrixSwizzle(fv(2), ref(m), ((0, 1), (1, 0))))
        ),
        N.VarDecl(
            frac,
            intr(
                "mymodf",
                fv(2),
                ctor(fv(2), c(7.25), c(8.5)),
                N.MatrixSwizzle(fv(2), ref(m), ((1, 1), (0, 0))),
            ),
        ),
        assign(ref(o[0]), ctor(fv(4), index(ref(m), 0), index(ref(m), 1))),
        assign(ref(o[1]), ctor(fv(4), ref(frac), c(0.0), c(0.0))),
    ]
    got = run_vertex(gl, e.program(), ["TEXCOORD0", "TEXCOORD1"])[0]
    # m01 = 2*10 + 5, m10 = 3*10 + 6; then modf writes whole parts into m11 and m00
    assert list(got[0]) == [8.0, 25.0, 36.0, 7.0]
    assert list(got[1]) == [0.25, 0.5, 0.0, 0.0]
