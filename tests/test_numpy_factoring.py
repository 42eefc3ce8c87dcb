"""The NumPy backend factors a shared operand out of a sum of products, as the GPU's compiler
does (``cgpy.backends.numpy.factoring``).

Mesa's NIR turns ``x*a + x*b`` into ``x*(a + b)`` where both products read one value, after
lowering ``dot`` to products added from the last component down; in float32 the two differ in
the last bit, and a hash (``fract(sin(dot(xy.yy * frame_count, float2(12.9898, 78.233))) *
43758.5453)``, libretro's pal-singlepass) turns that bit into another picture: NVIDIA's Cg
runtime on llvmpipe and cgpy's GPU backend agreed, the NumPy backend took the other value on
whole rows (issue 12).  The values below are ones where the two roundings differ.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import cgpy
from cgpy.backends.numpy.backend import load

F = np.float32
A, B, C, D = F(12.9898), F(78.233), F(3.7), F(5.1)


def _fragment(body: str, inputs: str = "float2 t : TEXCOORD0") -> cgpy.CompiledProgram:
    return cgpy.compile(f"float4 main({inputs}) : COLOR {{ {body} }}", name="t.cg",
                        stage="fragment")  # fmt: skip


def _run(prog: cgpy.CompiledProgram, **inputs: list[float]) -> np.ndarray:
    arrays = {k: np.array([v + [0.0] * (4 - len(v))], np.float32) for k, v in inputs.items()}
    return load(prog.ir).run_fragment(arrays, {})["COLOR0"][0]


def test_a_dot_of_a_vector_of_one_value_is_factored() -> None:
    # llvmpipe: t.y * (b + a), one rounding of the product (4.988747), not t.y*a + t.y*b
    # (4.9887466)
    prog = _fragment("return dot(t.yy, float2(12.9898, 78.233));")
    v = F(0.0546875)
    assert _run(prog, TEXCOORD0=[0.5, float(v)])[0] == F(v * F(A + B))
    assert F(v * F(A + B)) != F(F(v * A) + F(v * B))


@pytest.mark.parametrize("n, v", [(3, 0.0390625), (4, 0.0234375)])
def test_longer_dots_add_the_other_factors_from_the_last_down(n: int, v: float) -> None:
    consts = [A, B, C, D][:n]
    k = ", ".join(repr(float(c)) for c in consts)
    prog = _fragment(f"return dot(t.{'y' * n}, float{n}({k}));")
    total = consts[-1]
    for c in reversed(consts[:-1]):
        total = F(total + c)
    plain = F(F(v) * consts[-1])
    for c in reversed(consts[:-1]):
        plain = F(plain + F(F(v) * c))
    assert F(F(v) * total) != plain
    assert _run(prog, TEXCOORD0=[0.5, v])[0] == F(F(v) * total)


def test_a_sum_of_products_written_out_and_through_locals() -> None:
    # v*a + v*b in the source, v a local copied from another: one value, factored
    prog = _fragment("float v = t.y; float w = v; return v * 12.9898 + w * 78.233;")
    v = F(0.0546875)
    assert _run(prog, TEXCOORD0=[0.5, float(v)])[0] == F(v * F(A + B))


def test_products_of_two_values_are_not_factored() -> None:
    # t.x and t.y are equal here but not one value: the GPU multiplies each and adds
    prog = _fragment("return t.x * 12.9898 + t.y * 78.233;")
    v = F(0.0546875)
    assert _run(prog, TEXCOORD0=[float(v), float(v)])[0] == F(F(v * A) + F(v * B))


def test_a_difference_of_products_is_not_factored() -> None:
    # NIR's a - b is a + (-b), and -(v*b) no product: v*a - v*b rounds both products; a sum
    # before it is factored still
    prog = _fragment("float v = t.y; return float4(v * 12.9898 - v * 78.233,"
                     " v * 12.9898 + v * 78.233 - v * 3.7, 0, 0);")  # fmt: skip
    v = F(0.0546875)
    got = _run(prog, TEXCOORD0=[0.5, float(v)])
    assert got[0] == F(F(v * A) - F(v * B))
    assert got[1] == F(F(v * F(A + B)) - F(v * C))


def test_a_value_written_between_is_another_value() -> None:
    prog = _fragment("float v = t.y; float p = v * 12.9898; v = v * 1.0; "
                     "float q = p + v * 78.233; return q;")  # fmt: skip
    v = F(0.0546875)
    assert _run(prog, TEXCOORD0=[0.5, float(v)])[0] == F(F(v * A) + F(v * B))


#: pal-singlepass's rand(): the hash of a seed whose components are one value (``xy.yy``), or
#: not (``xy``)
RAND = """
float rand(float2 co) { return dot(co, float2(12.9898, 78.233)); }
float4 main(float2 t : TEXCOORD0) : COLOR { float2 seed = t.yy * 1.0; return rand(%s); }
"""


@pytest.mark.parametrize("arg, factored", [("seed", True), ("t", False)])
def test_a_parameter_is_one_value_where_every_call_makes_it_so(arg: str, factored: bool) -> None:
    prog = cgpy.compile(RAND % arg, name="t.cg", stage="fragment")
    v = F(0.0546875)
    want = F(v * F(A + B)) if factored else F(F(v * A) + F(v * B))
    assert _run(prog, TEXCOORD0=[float(v), float(v)])[0] == want


#: the probes drawn on both backends into a float framebuffer, at 48 rows of texture
#: coordinates: a dot of equal components, of three and four, and a sum written out; sums and
#: differences of products of one value, of one constant
PROBES = [
    """
float4 main_fragment(in out_vertex VOUT) : COLOR
{
    float v = VOUT.texCoord.y * 2.0;
    float d2 = dot(VOUT.texCoord.yy * 2.0, float2(12.9898, 78.233));
    float d3 = dot(VOUT.texCoord.yyy * 2.0, float3(12.9898, 78.233, 3.7));
    float d4 = dot(VOUT.texCoord.yyyy * 2.0, float4(12.9898, 78.233, 3.7, 5.1));
    return float4(d2, d3, d4, v * 12.9898 + v * 78.233);
}
""",
    """
float4 main_fragment(in out_vertex VOUT) : COLOR
{
    float v = VOUT.texCoord.y * 2.0;
    float w = VOUT.texCoord.y * 3.0 + 0.1;
    return float4(v * 12.9898 - v * 78.233, 0.37 * v + 0.37 * w,
                  v * 12.9898 + v * 78.233 - v * 3.7, v * 0.5 + w * 0.5);
}
""",
]
VERTEX = """
struct out_vertex { float4 position : POSITION; float2 texCoord : TEXCOORD0; };
out_vertex main_vertex(float4 position : POSITION, float2 tex : TEXCOORD0,
                       uniform float4x4 modelViewProj)
{
    out_vertex OUT;
    OUT.position = mul(modelViewProj, position);
    OUT.texCoord = tex;
    return OUT;
}
"""


def _draw(tmp_path: Path, backend: str, probe: str) -> np.ndarray:
    from cgpy.runtime.chain.runner import ChainRunner
    from cgpy.runtime.chain.spec import ChainSpec, PassSpec

    (tmp_path / "probe.cg").write_text(VERTEX + probe)
    one = PassSpec(shader=str(tmp_path / "probe.cg"), scale_type_x="source",
                   scale_type_y="source", float_framebuffer=True)  # fmt: skip
    runner = ChainRunner(ChainSpec(passes=(one,)), (8, 48), (8, 48), backend=backend,
                         texture_size=(64, 64))  # fmt: skip
    try:
        list(runner.render([np.zeros((48, 8, 4), np.uint8)]))
        target = runner.passes[0].target
        assert target is not None
        if backend == "gpu":
            w, h = target.size
            data = np.frombuffer(target.texture.read(), np.float32).reshape(h, w, 4)
        else:
            level = np.asarray(target.texture.levels[0])
            data = level.reshape(level.shape[-3:])
        return np.array(data[:48, :8], np.float32)
    finally:
        runner.release()


@pytest.mark.gl
@pytest.mark.parametrize("k", range(len(PROBES)))
def test_both_backends_compute_the_probes_bit_for_bit(tmp_path: Path, k: int) -> None:
    gpu, cpu = _draw(tmp_path, "gpu", PROBES[k]), _draw(tmp_path, "numpy", PROBES[k])
    assert np.array_equal(gpu, cpu)
