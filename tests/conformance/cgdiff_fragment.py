"""Fragment-stage differential tests: derivatives and texture lookups over 2×2 quads.

A fragment program reads only ``WPOS`` (``gl_FragCoord``: pixel centres, exact), so both
backends see bit-identical inputs without any interpolation.  ``GlFragmentRunner`` draws a
full-screen triangle into an RGBA32F target (no clamping, no 8-bit rounding) and hands the
pixels back in the NumPy backend's lane order: quads of (x, y), (x+1, y), (x, y+1),
(x+1, y+1).  The reference derivative of a lane is the difference of the reference values of
its quad neighbours (llvmpipe's *fine* ``dFdx``/``dFdy``, as ``cgpy.backends.numpy.quads`` models).
"""

from __future__ import annotations

from dataclasses import dataclass

import cgdiff_bounds as B
import numpy as np
from cgdiff_ast import Bin, Expr, Input, Var, to_cg
from cgdiff_bounds import Val
from cgdiff_data import UNUSED, draw_values
from cgdiff_eval import Evaluator
from cgdiff_gen import Gen
from cgdiff_types import Ty
from hypothesis import strategies as st

import cgpy

FULLSCREEN_VS = """#version 330 core
const vec2 corners[3] = vec2[3](vec2(-1.0, -1.0), vec2(3.0, -1.0), vec2(-1.0, 3.0));
void main() { gl_Position = vec4(corners[gl_VertexID], 0.0, 1.0); }
"""


def quad_lanes(width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """Pixel x and y of every lane, 2×2 quads in the NumPy backend's order."""
    qx, qy = np.meshgrid(np.arange(0, width, 2), np.arange(0, height, 2))
    x = (qx.ravel()[:, None] + np.array([0, 1, 0, 1])).ravel()
    y = (qy.ravel()[:, None] + np.array([0, 0, 1, 1])).ravel()
    return x, y


def wpos_lanes(width: int, height: int) -> np.ndarray:
    x, y = quad_lanes(width, height)
    w = np.zeros((x.size, 4), np.float32)
    w[:, 0], w[:, 1], w[:, 2], w[:, 3] = x + 0.5, y + 0.5, 0.5, 1.0
    return w


class GlFragmentRunner:
    """Fragment programs over a ``size`` float target; results in quad lane order."""

    def __init__(self, ctx: object, size: tuple[int, int] = (16, 16)):
        self.ctx = ctx
        self.size = size
        self.color = ctx.texture(size, 4, dtype="f4")  # type: ignore[attr-defined]
        self.fbo = ctx.framebuffer([self.color])  # type: ignore[attr-defined]

    def run(
        self,
        compiled: cgpy.CompiledProgram,
        uniforms: dict[str, np.ndarray],
        textures: dict[str, object] | None = None,
    ) -> np.ndarray:
        from cgdiff_run import _uniform_bytes

        ctx = self.ctx
        glsl, reflection = compiled.glsl_output()
        prog = ctx.program(vertex_shader=FULLSCREEN_VS, fragment_shader=glsl)  # type: ignore[attr-defined]
        vao = ctx.vertex_array(prog, [])  # type: ignore[attr-defined]
        try:
            for iv in compiled.ir.uniforms():
                name = reflection.name(iv)
                if name not in prog:
                    continue
                if textures and iv.cg_name in textures:
                    unit = list(textures).index(iv.cg_name)
                    textures[iv.cg_name].use(unit)  # type: ignore[attr-defined]
                    prog[name].value = unit
                elif iv.cg_name in uniforms:
                    prog[name].write(_uniform_bytes(iv, uniforms[iv.cg_name]))
            self.fbo.use()
            ctx.viewport = (0, 0, *self.size)  # type: ignore[attr-defined]
            self.fbo.clear(UNUSED, UNUSED, UNUSED, UNUSED)
            vao.render(vertices=3)
            w, h = self.size
            img = np.frombuffer(self.fbo.read(components=4, dtype="f4"), np.float32)
            img = img.reshape(h, w, 4)  # GL order: row 0 at the bottom, as WPOS.y
            x, y = quad_lanes(w, h)
            return img[y, x].copy()
        finally:
            vao.release()
            prog.release()


# ----------------------------------------------------------------------------- derivatives


@dataclass(frozen=True)
class DerivativeCase:
    """``f`` over ``p = WPOS.xy / 8 - 1`` (exact), ``q = (p, p.x·p.y)`` and uniforms;
    the program returns (ddx(f), ddy(f), fwidth(f), f) of f's first component."""

    uniforms: tuple[Input, ...]
    f: Expr
    seed: int


def derivative_program(case: DerivativeCase) -> str:
    params = ", ".join(
        ["float4 wpos : WPOS"] + [f"uniform {u.ty.cg} {u.name}" for u in case.uniforms]
    )
    f_ty = case.f.ty.cg
    first = "f" if case.f.ty.is_scalar else "f.x"
    return (
        f"float4 main({params}) : COLOR\n{{\n"
        "    float2 p = wpos.xy * 0.125 - 1.0;\n"
        "    float3 q = float3(p, p.x * p.y);\n"
        f"    {f_ty} f = {to_cg(case.f)};\n"
        f"    return float4(ddx({first}), ddy({first}), fwidth({first}), {first});\n}}\n"
    )


def _quad_shift(x: Val, partner: np.ndarray) -> Val:
    return Val(x.v[partner], x.e[partner])


def derivative_reference(
    case: DerivativeCase, values: dict[str, np.ndarray], size: tuple[int, int]
) -> Val:
    """(ddx, ddy, fwidth, f) per lane with bounds: fine differences within each quad."""
    w, h = size
    x, y = quad_lanes(w, h)
    lanes = x.size
    w = np.stack([x + 0.5, y + 0.5], axis=1)
    p = w * 0.125 - 1.0
    # p is exact, but a sum the compiler may reassociate with the sums it is a term of
    # (0.1 + p.x becomes (0.1 - 1.0) + wpos.x·0.125): its terms' mass comes along
    mass = np.abs(w * 0.125) + 1.0
    qv = np.stack([p[:, 0], p[:, 1], p[:, 0] * p[:, 1]], 1)
    qmass = np.stack([mass[:, 0], mass[:, 1], np.abs(qv[:, 2])], 1)
    qterms = np.array([2.0, 2.0, 1.0]) * np.ones_like(qv)
    env = {
        "p": Val(p, 0.0, mass, np.full(p.shape, 2.0)),
        "q": Val(qv, 0.0, qmass, qterms),
    }
    for u in case.uniforms:
        env[u.name] = Val(np.broadcast_to(values[u.name], (lanes, *u.ty.shape)).copy(), 0.0)
    ev = Evaluator(lanes, env, {})
    f = ev.expr(case.f)
    f = f if case.f.ty.is_scalar else f[:, 0]
    f = B.convert(f, "float")
    base = np.arange(lanes) & ~3
    right = base + np.array([1, 1, 3, 3])[np.arange(lanes) % 4]
    left = base + np.array([0, 0, 2, 2])[np.arange(lanes) % 4]
    up = base + np.array([2, 3, 2, 3])[np.arange(lanes) % 4]
    down = base + np.array([0, 1, 0, 1])[np.arange(lanes) % 4]
    dx = B.sub(_quad_shift(f, right), _quad_shift(f, left))
    dy = B.sub(_quad_shift(f, up), _quad_shift(f, down))
    fw = B.add(B.abs_(dx), B.abs_(dy))
    return Val(np.stack([dx.v, dy.v, fw.v, f.v], 1), np.stack([dx.e, dy.e, fw.e, f.e], 1))


@st.composite
def derivative_cases(draw: st.DrawFn, max_depth: int = 4) -> DerivativeCase:
    """f of a scalar or float2 type over the per-pixel ``p``, ``q`` and uniforms (every input
    the generator creates is a uniform: a fragment program has no attributes)."""
    g = Gen(draw, allow_half=False)
    g.slots = 16
    g.locals = [Var("p", Ty("float", (2,))), Var("q", Ty("float", (3,)))]
    ty = Ty("float", draw(st.sampled_from(((), (2,)))))
    # at least one per-pixel term, so that the derivatives are not all zero
    f = Bin("+", g.expr(ty, draw(st.integers(1, max_depth))), g.swizzle_of(ty), ty)
    return DerivativeCase(tuple(g.inputs), f, draw(st.integers(0, 2**32 - 1)))


def uniform_values(case: DerivativeCase) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(case.seed)
    return {u.name: draw_values(rng, u.dist, (1, *u.ty.shape)) for u in case.uniforms}
