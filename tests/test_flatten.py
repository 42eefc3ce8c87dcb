"""A vertex program's early ``return`` as arbvp1 computes it (``cgpy/sema/flatten.py``, run by
``arithmetic="arbfp1"``): both backends compute what cgc's flattened program computes on
Mesa, which the judge's values confirm (``tests/oracle/test_flatten_oracle.py``).

The probes (``tests/oracle/retroarch/probe_flatten*.cg``) are one pass into a float
framebuffer; IN.frame_count is 0 and IN.frame_direction 1 when the chain is drawn once, so
``one / zero`` is an infinity in an arm not taken, and ``tiny`` (3e-8) shows a MAD's rounding:
``(tiny - 5) * 1 + 5`` is 0, ``(tiny - 1) * 1 + 1`` is 2**-24."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import cgpy
from cgpy.runtime.chain.runner import ChainRunner
from cgpy.runtime.chain.spec import ChainSpec, PassSpec
from tests.test_retroarch_run import BACKENDS

HERE = Path(__file__).resolve().parent / "oracle" / "retroarch"
PROBES = [HERE / "probe_flatten.cg", HERE / "probe_flatten_more.cg"]
FRAME = (16, 12)
TEXTURE = (16, 16)
F = np.float32
NAN = F("nan")


def chain(probe: Path) -> ChainSpec:
    return ChainSpec((PassSpec(str(probe), "source", "source", 1, 1, float_framebuffer=True),
                      PassSpec(str(probe))))  # fmt: skip


def frame() -> np.ndarray:
    return np.zeros((FRAME[1], FRAME[0], 4), np.uint8)


def cgpy_values(probe: Path, backend: str, arithmetic: str) -> np.ndarray:
    """The four values the probe's vertex program computes, read back at one pixel."""
    runner = ChainRunner(chain(probe), FRAME, FRAME, backend=backend, texture_size=TEXTURE,
                         arithmetic=arithmetic)  # fmt: skip
    try:
        runner.render_frame(frame(), 0)
        p = runner.passes[0]
        if backend == "gpu":
            tex = p.target.texture
            data = np.frombuffer(tex.read(), np.float32).reshape(tex.height, tex.width, 4)
        else:
            data = np.asarray(p.runner.framebuffer.color, np.float32)
        return data[FRAME[1] // 2, FRAME[0] // 2].copy()
    finally:
        runner.release()


def expected(probe: Path, arithmetic: str) -> np.ndarray:
    """What cgc's arbvp1 program computes on Mesa (arbfp1), or GLSL's branches (glsl)."""
    one, tiny = F(1), F(1) * F(3e-8)

    def mad(new: F, old: F) -> F:  # (new - old) * 1 + old, each rounded
        return (new - old) * one + old

    if probe.name == "probe_flatten.cg":
        if arithmetic == "glsl":
            return np.array([1, tiny, 3, tiny], F)
        # the assignments pick exactly (NIR folds cgc's MAD); the returns do not:
        # early_inf is (3 - inf) * 1 + inf, early_five (tiny - 5) * 1 + 5
        return np.array([1, tiny, NAN, mad(tiny, F(5))], F)
    if arithmetic == "glsl":
        return np.array([3, tiny, 3, tiny], F)
    # nested and in_else are NaN; after is (tiny - 1) * 1 + 1 (r is assigned plainly after
    # the return: dead where the function returned), pair.y likewise
    return np.array([NAN, mad(tiny, one), NAN, mad(tiny, one)], F)


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(((a == b) | (np.isnan(a) & np.isnan(b))).all())


def test_the_rounding_shows() -> None:
    one, tiny = F(1), F(1) * F(3e-8)
    assert (tiny - F(5)) * one + F(5) == 0 and (tiny - one) * one + one == F(2.0**-24)


@pytest.mark.parametrize("arithmetic", ["arbfp1", "glsl"])
@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("probe", PROBES, ids=lambda p: p.stem)
def test_both_backends_compute_the_flattened_returns(probe: Path, backend: str,
                                                     arithmetic: str) -> None:  # fmt: skip
    got = cgpy_values(probe, backend, arithmetic)
    assert _same(got, expected(probe, arithmetic)), got


# -- which programs change ----------------------------------------------------------------------

HEAD = """
struct v2f { float4 pos : POSITION; float4 t : TEXCOORD0; };
"""


def _vertex(functions: str, value: str) -> str:
    return (HEAD + functions + "\nv2f main(float4 p : POSITION, uniform float a, uniform float b)"
            " {\n  v2f o; o.pos = p; o.t = float4(" + value + ", 0, 0, 1); return o;\n}\n")


def _glsl(source: str, stage: str = "vertex", arithmetic: str = "arbfp1") -> str:
    return cgpy.compile(source, entry="main", stage=stage, arithmetic=arithmetic).glsl


EARLY = "float f(float a, float b) { if (a > 0.5) return b / a; return b * 3.0; }\n"


def test_an_early_return_is_flattened_for_arbfp1_only() -> None:
    assert "flat_live" in _glsl(_vertex(EARLY, "f(a, b)"))
    for arithmetic in ("glsl", "gp5"):  # GLSL's branches; gp4vp and gp5vp branch too
        assert "flat_live" not in _glsl(_vertex(EARLY, "f(a, b)"), arithmetic=arithmetic)


def test_a_fragment_program_keeps_its_branches() -> None:
    """arbfp1 picks with CMP, which selects without arithmetic."""
    frag = EARLY + "float4 main(float4 t : TEXCOORD0) : COLOR { return float4(f(t.x, t.y)); }\n"
    assert "flat_" not in _glsl(frag, stage="fragment")


@pytest.mark.parametrize("body", [
    # every path returns: nothing runs after a return taken, nothing to flag
    "if (a > 0.5) return b / a; else return b * 3.0;",
    # an assignment under an if, no return: NIR folds cgc's MAD into an exact select
    "float r = b; if (a > 0.5) r = b / a; return r;",
    # a loop after the return: not flattened (cgc unrolls it; not modelled)
    "if (a > 0.5) return b / a; float s = 0; for (int i = 0; i < 2; i++) s += b; return s;",
    # a return inside a loop
    "for (int i = 0; i < 2; i++) { if (a > i) return b; } return a;",
])
def test_what_is_left_as_branches(body: str) -> None:
    assert "flat_" not in _glsl(_vertex("float f(float a, float b) { " + body + " }\n",
                                        "f(a, b)"))  # fmt: skip


@pytest.mark.parametrize("backend", BACKENDS)
def test_finite_values_are_the_branches_values(tmp_path: Path, backend: str) -> None:
    """Where nothing is infinite and nothing rounds (small integers), the flattened function
    computes what its branches compute, whichever way each condition goes: the flag, the
    exact selects before a return, the products of nested conditions."""
    functions = """
float g(float x, float y) {
    float r = x + 1.0;
    if (x > 1.5) { r = r * 2.0; if (y > 1.5) return r + y; }
    else if (y > 2.5) { return 7.0; }
    r = r + y;
    if (r > 4.5) return r * 3.0;
    return r;
}
"""
    src = tmp_path / "g.cg"
    src.write_text(
        "struct input { float2 video_size; float2 texture_size; float2 output_size;"
        " float frame_count; float frame_direction; };\n" + functions
        + "void main_vertex(float4 position : POSITION, uniform float4x4 modelViewProj,"
        " uniform input IN, out float4 oPosition : POSITION, out float4 oV : TEXCOORD0)\n"
        "{ oPosition = mul(modelViewProj, position); float k = IN.frame_direction;\n"
        "  oV = float4(g(1 * k, 1 * k), g(2 * k, 1 * k), g(2 * k, 2 * k), g(1 * k, 3 * k)); }\n"
        "float4 main_fragment(float4 v : TEXCOORD0) : COLOR { return v; }\n")  # fmt: skip

    def g(x: float, y: float) -> float:
        r = x + 1
        if x > 1.5:
            r *= 2
            if y > 1.5:
                return r + y
        elif y > 2.5:
            return 7
        r += y
        return r * 3 if r > 4.5 else r

    want = np.array([g(1, 1), g(2, 1), g(2, 2), g(1, 3)], F)
    assert "flat_live" in _glsl(src.read_text().replace("main_vertex", "main"))
    assert _same(cgpy_values(src, backend, "arbfp1"), want)
