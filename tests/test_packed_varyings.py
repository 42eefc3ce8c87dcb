"""A varying without a semantic, where no TEXCOORD register is free, goes beside another one.

cgc's arbvp1 and arbfp1 place the explicit semantics first, then each member without one in
declaration order: the first free register, else the first register with room left after the
components already in it (cgc 3.1, the listings quoted at each case).  libretro's
xbr-lv2-small-details passes ``float scale;`` after ``float2 texCoord : TEXCOORD0`` and seven
float4s on TEXCOORD1..7: arbvp1 writes it to ``result.texcoord[0].z`` and arbfp1 reads
``fragment.texcoord[0].z``; bicubic-fast's ``float2 t8`` is TEX0.zw.  cgpy used to drop the
output and read (0, 0, 0, 1) (W2013), so NVIDIA's Cg runtime drew another picture (issue 12).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers.single_pass import draw_single_pass

import cgpy
from cgpy.backends.numpy.backend import load
from cgpy.ir.nodes import Variability
from cgpy.oracle.cg_chain import unavailable_reason
from cgpy.runtime.chain.spec import ChainSpec

BACKENDS = [pytest.param("gpu", marks=pytest.mark.gl), "numpy"]


def _struct(members: list[tuple[str, str | None]]) -> str:
    body = "".join(f"{t} m{i}" + (f" : {s}; " if s else "; ") for i, (t, s) in enumerate(members))
    return f"struct V {{ float4 pos : POSITION; {body}}};\n"


def _places(members: list[tuple[str, str | None]], stage: str) -> dict[str, tuple[str, int]]:
    """Where each member without a semantic went, as (binding, first component), for a
    vertex program writing every member or a fragment program reading every one."""
    src = _struct(members)
    if stage == "vertex":
        writes = "".join(f"o.m{i} = ({t})(q.x + {i});" for i, (t, _) in enumerate(members))
        src += f"V main(float4 q : POSITION) {{ V o; o.pos = q; {writes} return o; }}"
    else:
        reads = " + ".join(f"i.m{i}.x" for i in range(len(members)))
        src += f"float4 main(V i) : COLOR {{ return {reads}; }}"
    prog = cgpy.compile(src, name="t.cg", stage=stage)
    return {
        v.cg_name.split(".")[-1]: (v.binding or "", v.component)
        for v in prog.ir.interface
        if v.variability is Variability.VARYING and v.cg_name.split(".")[-1].startswith("m")
        and members[int(v.cg_name.split(".")[-1][1:])][1] is None
    }  # fmt: skip


def _taken(first: list[tuple[str, str | None]], start: int) -> list[tuple[str, str | None]]:
    return first + [("float4", f"TEXCOORD{i}") for i in range(start, 8)]


#: (members, where cgc puts each one without a semantic), both profiles alike
CASES = {
    # xbr-lv2-small-details: 'MAD result.texcoord[0].z, ...', 'RCP R13, fragment.texcoord[0].z'
    "after-a-float2": (
        _taken([("float2", "TEXCOORD0")], 1) + [("float", None)],
        {"m8": ("TEXCOORD0", 2)},
    ),
    # '#var float2 ...t8 : $vout.TEX0' with 'ADD result.texcoord[0].zw' (bicubic-fast)
    "a-float2-after-a-float2": (
        _taken([("float2", "TEXCOORD0")], 1) + [("float2", None)],
        {"m8": ("TEXCOORD0", 2)},
    ),
    # result.texcoord[0].z, then .w
    "two-floats": (
        _taken([("float2", "TEXCOORD0")], 1) + [("float", None), ("float", None)],
        {"m8": ("TEXCOORD0", 2), "m9": ("TEXCOORD0", 3)},
    ),
    # TEX0.yzw after a float
    "a-float3-after-a-float": (
        _taken([("float", "TEXCOORD0")], 1) + [("float3", None)],
        {"m8": ("TEXCOORD0", 1)},
    ),
    # the first register with room, in register order: TEX0.w, then TEX1.w
    "first-fit": (
        _taken([("float3", "TEXCOORD0"), ("float3", "TEXCOORD1")], 2)
        + [("float", None), ("float", None)],
        {"m8": ("TEXCOORD0", 3), "m9": ("TEXCOORD1", 3)},
    ),
    # TEX0 before TEX1 although TEX1 would fill up exactly: TEX0.y, then TEX0.zw
    "register-order": (
        _taken([("float", "TEXCOORD0"), ("float3", "TEXCOORD1")], 2)
        + [("float", None), ("float2", None)],
        {"m8": ("TEXCOORD0", 1), "m9": ("TEXCOORD0", 2)},
    ),
    # a free register first (TEX7, whole), packing only once none is
    "a-free-register": (
        _taken([("float2", "TEXCOORD0")], 1)[:-1] + [("float", None)],
        {"m7": ("TEXCOORD7", 0)},
    ),
    # TEX0 free: the first float takes it, the second goes beside it (TEX0.x, TEX0.y)
    "beside-one-without": (
        [("float2", "TEXCOORD1")] + [("float4", f"TEXCOORD{i}") for i in range(2, 8)]
        + [("float", None), ("float", None)],
        {"m7": ("TEXCOORD0", 0), "m8": ("TEXCOORD0", 1)},
    ),
    # declared before the explicit ones, placed after them: TEX0.z
    "declared-first": (
        [("float", None)] + _taken([("float2", "TEXCOORD0")], 1),
        {"m0": ("TEXCOORD0", 2)},
    ),
}


@pytest.mark.parametrize("stage", ["vertex", "fragment"])
@pytest.mark.parametrize("case", sorted(CASES))
def test_members_without_a_semantic_go_where_cgc_puts_them(case: str, stage: str) -> None:
    members, want = CASES[case]
    assert _places(members, stage) == want


#: what does not fit beside anything: a float2 after a float3, a float3 after a float2, a
#: float after four float4s (cgc: 'error C5041: cannot locate suitable resource to bind
#: parameter "m8"'); cgc's GLSL profiles take them, so cgpy warns (W2013) as before
@pytest.mark.parametrize(
    "first, extra",
    [(("float3", "TEXCOORD0"), "float2"), (("float2", "TEXCOORD0"), "float3"),
     (("float4", "TEXCOORD0"), "float")],
)  # fmt: skip
def test_what_fits_nowhere_warns(first: tuple[str, str], extra: str) -> None:
    members = _taken([first], 1) + [(extra, None)]
    src = _struct(members) + "float4 main(V i) : COLOR { return "
    src += " + ".join(f"i.m{i}.x" for i in range(len(members))) + "; }"
    prog = cgpy.compile(src, name="t.cg", stage="fragment")
    assert [d.code for d in prog.diagnostics] == ["W2013"]


def test_an_unread_fragment_input_leaves_its_register_free() -> None:
    # arbfp1: '#var float4 i.t2 : $vin.TEXCOORD2 :  : 0 : 0' (no register: the program does
    # not read it) and '#var float i.b : $vin.TEX2', the first register left free
    members = "float2 t0 : TEXCOORD0; " + "".join(f"float4 t{i} : TEXCOORD{i}; " for i in
                                                  range(1, 8))  # fmt: skip
    src = f"struct V {{ float4 pos : POSITION; {members}float a; float b; }};\n"
    src += "float4 main(V i) : COLOR { return i.b + i.t1 + i.t0.x; }"
    prog = cgpy.compile(src, name="t.cg", stage="fragment")
    got = {v.cg_name: (v.binding, v.component) for v in prog.ir.interface}
    assert got["i.b"] == ("TEXCOORD2", 0) and got["i.a"] == (None, 0)
    assert prog.diagnostics == []


def test_numpy_programs_write_and_read_the_packed_components() -> None:
    members = [("float2", "TEXCOORD0")] + [("float4", f"TEXCOORD{i}") for i in range(1, 8)]
    src = _struct(members + [("float", None), ("float", None)])
    writes = "".join(f"o.m{i} = q; " for i in range(1, 8))
    vertex = cgpy.compile(
        src + f"V main(float4 q : POSITION) {{ V o; o.pos = q; o.m0 = q.yx; {writes}"
        "o.m8 = 5.0; o.m9 = q.x * 3.0; return o; }", name="t.cg", stage="vertex")  # fmt: skip
    q = np.array([[0.5, 0.25, 0.0, 1.0]], np.float32)
    out = load(vertex.ir).run_vertex({"ATTR0": q}, {})
    assert out["TEXCOORD0"].tolist() == [[0.25, 0.5, 5.0, 1.5]]
    reads = " + ".join(f"i.m{i}" for i in range(1, 8))
    fragment = cgpy.compile(
        src + f"float4 main(V i) : COLOR {{ return float4(i.m0, i.m8, i.m9) + ({reads}); }}",
        name="t.cg", stage="fragment")  # fmt: skip
    tex0 = np.array([[0.125, 0.25, 5.0, 1.5]], np.float32)
    col = load(fragment.ir).run_fragment({"TEXCOORD0": tex0}, {})["COLOR0"]
    # the TEXCOORDs not given read (0, 0, 0, 1): seven 1s in w
    assert col.tolist() == [[0.125, 0.25, 5.0, 8.5]]


def test_the_glsl_stores_the_packed_components_after_the_whole_register() -> None:
    members = [("float2", "TEXCOORD0")] + [("float4", f"TEXCOORD{i}") for i in range(1, 8)]
    src = _struct(members + [("int", None)])
    writes = "".join(f"o.m{i} = q; " for i in range(1, 8))
    glsl = cgpy.compile(
        src + f"V main(float4 q : POSITION) {{ V o; o.pos = q; o.m0 = q.xy; {writes}"
        "o.m8 = 3; return o; }", name="t.cg", stage="vertex").glsl  # fmt: skip
    lines = [ln.strip() for ln in glsl.splitlines() if "cg_TEXCOORD0" in ln and "=" in ln]
    assert lines == ["cg_TEXCOORD0 = vec4(cg_ret.m0, 0.0, 1.0);",
                     "cg_TEXCOORD0.z = float(cg_ret.m8);"]  # fmt: skip


#: xbr-lv2-small-details's interface: the fragment program draws the vertex program's
#: ``scale`` (0.75: 191 of 255) in red and the sum of t1..t7 (0.28: 71) in green, so every
#: TEXCOORD is read and scale has to share TEX0 with texCoord
SHADER = """
struct out_vertex {
    float4 position : POSITION;
    float2 texCoord : TEXCOORD0;
    float4 t1 : TEXCOORD1; float4 t2 : TEXCOORD2; float4 t3 : TEXCOORD3; float4 t4 : TEXCOORD4;
    float4 t5 : TEXCOORD5; float4 t6 : TEXCOORD6; float4 t7 : TEXCOORD7;
    float scale;
};
out_vertex main_vertex(float4 position : POSITION, float2 tex : TEXCOORD0,
                       uniform float4x4 modelViewProj)
{
    out_vertex OUT;
    OUT.position = mul(modelViewProj, position);
    OUT.texCoord = tex;
    OUT.t1 = 0.01; OUT.t2 = 0.02; OUT.t3 = 0.03; OUT.t4 = 0.04;
    OUT.t5 = 0.05; OUT.t6 = 0.06; OUT.t7 = 0.07;
    OUT.scale = 0.75;
    return OUT;
}
float4 main_fragment(in out_vertex VAR, uniform sampler2D decal : TEXUNIT0) : COLOR
{
    float4 sum = VAR.t1 + VAR.t2 + VAR.t3 + VAR.t4 + VAR.t5 + VAR.t6 + VAR.t7;
    return float4(VAR.scale, sum.x, tex2D(decal, VAR.texCoord).b, 1.0);
}
"""


def _run(tmp_path: Path, backend: str) -> tuple[np.ndarray, np.ndarray]:
    return draw_single_pass(tmp_path, SHADER, backend, seed=7)


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_chain_runner_passes_the_packed_varying(tmp_path: Path, backend: str) -> None:
    out, frame = _run(tmp_path, backend)
    assert (out[..., 0] == 191).all() and (out[..., 1] == 71).all()
    assert np.array_equal(out[..., 2], frame[..., 2])


@pytest.mark.skipif(unavailable_reason() is not None,
                    reason=f"needs the Cg runtime ({unavailable_reason()})")  # fmt: skip
def test_the_cg_runtime_reads_it_so(tmp_path: Path) -> None:
    from cgpy.oracle.cg_chain import CgChainOracle

    out, frame = _run(tmp_path, "numpy")
    judge = CgChainOracle(ChainSpec.single(str(tmp_path / "p.cg"))).render(
        [frame[::-1]], texture_size=(256, 256), output_size=(16, 12)).frames[-1]  # fmt: skip
    assert np.array_equal(judge[::-1][..., :3], out[..., :3])
