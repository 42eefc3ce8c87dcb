"""The stdlib table: completeness, overload sets (against counts worked out here, the Cg
Reference Manual's synopses and cgc), NumPy semantics (against ``math`` and the manual's
formulas), GLSL spellings (glslangValidator) and GLSL vs NumPy on llvmpipe (transform feedback).
"""

from __future__ import annotations

import html
import itertools
import math
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import gpu_drivers
import numpy as np
import pytest

from cgpy.ir.nodes import Stage
from cgpy.ir.types import (
    FLOAT,
    INT,
    VOID,
    MatrixType,
    SamplerKind,
    SamplerType,
    ScalarKind,
    ScalarType,
    Type,
    VectorType,
    VoidType,
)
from cgpy.stdlib import glsl_spelling as G
from cgpy.stdlib import table as I
from cgpy.stdlib.patterns import PatternError, expand, parse_pattern
from cgpy.stdlib.table import INTRINSICS, Overload, overloads

MANUAL = Path("/usr/share/doc/nvidia-cg-doc/html")
FK = (ScalarKind.FLOAT, ScalarKind.HALF, ScalarKind.FIXED)

REQUIRED = """abs acos all any asin atan atan2 ceil clamp cos cosh cross ddx ddy degrees determinant
distance dot exp exp2 faceforward floor fmod frac frexp isfinite isinf isnan ldexp length lerp lit
log log10 log2 max min modf mul noise normalize pow radians reflect refract round rsqrt saturate
sign sin sincos sinh smoothstep step sqrt tan tanh transpose clip fwidth trunc inverse
tex1D tex2D tex3D texCUBE texRECT tex1Dproj tex2Dproj tex3Dproj texCUBEproj texRECTproj
tex1Dlod tex2Dlod tex3Dlod texCUBElod texRECTlod tex1Dbias tex2Dbias tex3Dbias texCUBEbias
texRECTbias tex1Dcmplod tex2Dcmplod tex1Dcmpbias tex2Dcmpbias tex1Dfetch tex2Dfetch tex3Dfetch
texRECTfetch tex1Dsize tex2Dsize tex3Dsize texCUBEsize texRECTsize floatToIntBits
floatToRawIntBits intBitsToFloat""".split()


def f(n: int = 0, kind: ScalarKind = ScalarKind.FLOAT) -> Type:
    return ScalarType(kind) if n == 0 else VectorType(kind, n)


def m(r: int, c: int, kind: ScalarKind = ScalarKind.FLOAT) -> MatrixType:
    return MatrixType(kind, r, c)


def sampler(kind: SamplerKind) -> SamplerType:
    return SamplerType(kind)


# ----------------------------------------------------------------------------- the table


def test_required_functions_are_in_the_table() -> None:
    missing = [n for n in REQUIRED if n not in INTRINSICS]
    assert not missing


def test_every_entry_has_glsl_numpy_doc_and_tolerance() -> None:
    problems = []
    for name, info in INTRINSICS.items():
        if not (isinstance(info.glsl, str) and info.glsl) and not callable(info.glsl):
            problems.append(f"{name}: no GLSL spelling")
        if not callable(info.numpy):
            problems.append(f"{name}: no NumPy implementation")
        if not info.doc:
            problems.append(f"{name}: no doc")
        ulps, absolute = info.tolerance
        if ulps < 0 or absolute < 0:
            problems.append(f"{name}: negative tolerance")
        if not overloads(name):
            problems.append(f"{name}: no overloads")
        if name in I.SKIPPED:
            problems.append(f"{name}: both in the table and skipped")
    assert not problems


def _calling_program(ov: Overload) -> str:
    """A fragment program that calls ``ov`` once as a statement, uniforms as its inputs."""
    uniforms = [
        f"uniform {t.cg_name} p{i}" for i, t in enumerate(ov.params) if i not in ov.out_params
    ]
    outs = "".join(f"{ov.params[i].cg_name} p{i}; " for i in sorted(ov.out_params))
    args = ", ".join(f"p{i}" for i in range(len(ov.params)))
    return (
        f"float4 main({', '.join(uniforms)}) : COLOR {{ {outs}{ov.name}({args}); "
        "return float4(0, 0, 0, 0); }\n"
    )


def test_every_entry_goes_through_both_backends() -> None:
    """Compiled from Cg, a call of each entry reaches its GLSL spelling and its NumPy
    implementation through the overload sema recorded: a backend without a handler for an
    entry fails here, not in a user's program."""
    import cgpy
    from cgpy.backends.glsl import writer as glsl
    from cgpy.backends.numpy.backend import load

    problems = []
    for name, info in INTRINSICS.items():
        if Stage.FRAGMENT not in info.stages:
            continue  # tessellation only (fma): tests/test_tessellation.py compiles tess_bezier
        ov = next(o for o in overloads(name) if not G.texel_offset(o))
        program = cgpy.compile(_calling_program(ov), name=f"{name}.cg").ir
        try:
            text = glsl.emit(program).text
        except Exception as e:  # any failure is the finding
            problems.append(f"{ov}: GLSL backend: {e}")
        else:
            if not text.strip():
                problems.append(f"{ov}: no GLSL text")
        try:
            impl = getattr(load(program).namespace["cg"], name, None)
        except Exception as e:
            problems.append(f"{ov}: NumPy backend: {e}")
        else:
            if impl is not info.numpy:
                problems.append(f"{ov}: the NumPy program calls {impl!r}, not the entry's")
    assert not problems, "\n".join(problems)


def test_every_overload_spells_to_glsl_text() -> None:
    for name in INTRINSICS:
        for ov in overloads(name):
            args = [f"x{i}" for i in range(len(ov.params))]
            text = I.glsl_call(ov, args)
            assert text.strip(), ov
            # every non-constant argument reaches the GLSL text (inline or through a helper)
            for a in args:
                assert a in text, (str(ov), text)
            for key, definition in I.glsl_helper_definitions(ov, args).items():
                assert key.startswith("cg_") and definition.count("{") == definition.count("}")


def test_unknown_names_have_no_overloads() -> None:
    assert overloads("tex2DARRAYlod") == ()
    assert overloads("no_such_function") == ()
    assert I.lookup("tex2DARRAYlod") is None and "tex2DARRAYlod" in I.SKIPPED


def test_find_overload_by_parameter_types() -> None:
    ov = I.find_overload("mul", (m(4, 4), f(4)))
    assert ov.result == f(4)
    with pytest.raises(KeyError):
        I.find_overload("mul", (f(4), f(4)))


def test_fragment_only_functions() -> None:
    fragment_only = {n for n, i in INTRINSICS.items() if i.stages == {Stage.FRAGMENT}}
    expected = {"ddx", "ddy", "fwidth", "clip"} | {n for n in INTRINSICS if n.endswith("bias")}
    assert fragment_only == expected
    # fma: gp5 profiles only (cgc's glslv/glslf/glslg reject it), so tessellation programs
    tess_only = {n for n, i in INTRINSICS.items() if Stage.VERTEX not in i.stages} - expected
    assert tess_only == {"fma"}


# ----------------------------------------------------------------------------- patterns


def test_pattern_language() -> None:
    ovs = expand("x", ("Tc(Tr, Trxc) [T=half; r=2]",))
    assert [(o.params, o.result) for o in ovs] == [
        ((f(2, ScalarKind.HALF), m(2, c, ScalarKind.HALF)), f(c, ScalarKind.HALF))
        for c in range(1, 5)
    ]
    ov = expand("y", ("void(F, out F, inout I) [F=float3]",))
    assert ov == (Overload("y", (f(3), f(3), f(3, ScalarKind.INT)), VOID, frozenset({1, 2})),)
    assert expand("s", ("float4(sampler2D, float3) #shadow",))[0].shadow
    with pytest.raises(PatternError):
        parse_pattern("F(Q)")
    with pytest.raises(PatternError):
        expand("z", ("F(F) [n=2]",))


def _floating() -> list[Type]:
    return [f(n, k) for k in FK for n in range(5)]


def test_overload_counts_and_shapes() -> None:
    # elementwise: float, half, fixed × scalar and 1..4
    for name in ("abs", "sin", "frac", "saturate", "round", "ddx", "normalize"):
        assert [o.params for o in overloads(name)] == [(t,) for t in _floating()]
        assert all(o.result == o.params[0] for o in overloads(name))
    # lerp and clamp add vector-with-scalar forms (1..4 only)
    expect = {(t, t, t) for t in _floating()} | {
        (f(n, k), f(n, k), f(0, k)) for k in FK for n in range(1, 5)
    }
    assert {o.params for o in overloads("lerp")} == expect
    assert len(overloads("clamp")) == 27
    # dot: scalars too, result the scalar of the kind
    assert {(o.params[0], o.result) for o in overloads("dot")} == {
        (t, ScalarType(t.kind)) for t in _floating()
    }
    # mul: every matrix×vector and vector×matrix shape in 3 kinds, matrix×matrix in float
    mv = {((m(r, c, k), f(c, k)), f(r, k)) for k in FK for r in range(1, 5) for c in range(1, 5)}
    vm = {((f(r, k), m(r, c, k)), f(c, k)) for k in FK for r in range(1, 5) for c in range(1, 5)}
    mm = {((m(r, n), m(n, c)), m(r, c)) for r, n, c in itertools.product(range(1, 5), repeat=3)}
    got = {(o.params, o.result) for o in overloads("mul")}
    assert got == mv | vm | mm and len(overloads("mul")) == 3 * 32 + 64
    assert {(o.params[0], o.result) for o in overloads("transpose")} == {
        (m(r, c), m(c, r)) for r in range(1, 5) for c in range(1, 5)
    }
    assert [o.params[0] for o in overloads("determinant")] == [m(n, n) for n in range(1, 5)]
    assert [o.params[0] for o in overloads("inverse")] == [m(n, n) for n in range(2, 5)]
    assert [o.params[0] for o in overloads("reflect")] == [f(0), f(2), f(3), f(4)]
    assert {o.params for o in overloads("refract")} == {
        (f(n), f(n), FLOAT) for n in (0, 2, 3, 4)
    } | {(f(3, k), f(3, k), ScalarType(k)) for k in (ScalarKind.HALF, ScalarKind.FIXED)}
    assert [o.result for o in overloads("lit")] == [f(4, k) for k in FK]


def test_out_parameters() -> None:
    (s,) = [o for o in overloads("sincos") if o.params[0] == f(3)]
    assert s.out_params == {1, 2} and s.result == VOID
    (e,) = [o for o in overloads("frexp") if o.params[0] == f(2, ScalarKind.HALF)]
    assert e.out_params == {1} and e.params[1] == f(2, ScalarKind.INT)
    assert all(o.out_params == {1} for o in overloads("modf"))
    assert all(not o.out_params for n in ("pow", "mul", "tex2D") for o in overloads(n))


def test_texture_overloads() -> None:
    s2 = sampler(SamplerKind.S2D)
    grad = (f(2), f(2))
    plain = [(f(2),), (f(3),)]
    forms = [p + g for p in plain for g in ((), grad)]
    expect = {(s2, *p, *o) for p in forms for o in ((), (INT,), (f(2, ScalarKind.INT),))}
    assert {o.params for o in overloads("tex2D")} == expect
    shadow = {o.params for o in overloads("tex2D") if o.shadow}
    assert shadow == {p for p in expect if p[1] == f(3)}
    assert [o.params for o in overloads("texCUBE")] == [
        (sampler(SamplerKind.CUBE), *p)
        for p in ((f(3),), (f(4),), (f(3), f(3), f(3)), (f(4), f(3), f(3)))
    ]
    assert [o.params[1] for o in overloads("tex2Dproj")] == [f(3)] * 3 + [f(4)] * 3
    s1 = sampler(SamplerKind.S1D)
    assert [o.params for o in overloads("tex1D")] == [
        (s1, *p, *o)
        for p in ((FLOAT,), (f(2),), (FLOAT, FLOAT, FLOAT), (f(2), FLOAT, FLOAT))
        for o in ((), (INT,))
    ]
    assert {o.result for n in INTRINSICS if n.startswith("tex") for o in overloads(n)} == {
        f(4),
        f(3, ScalarKind.INT),
    }


# ----------------------------------------------------------------------------- the manual


def _manual_signatures() -> dict[tuple[str, tuple[str, ...]], str]:
    """Every synopsis line of the stdlib pages: (name, params) → result, Cg spellings."""
    index = (MANUAL / "index_stdlib.html").read_text(errors="replace")
    pages = dict.fromkeys(re.findall(r'<a href="([A-Za-z0-9]+)\.html"', index))
    sig = re.compile(r"((?:unsigned |unsgined )?\w+)\s+(\w+)\s*\(([^)]*)\)")
    out: dict[tuple[str, tuple[str, ...]], str] = {}
    for page in pages:
        text = html.unescape(re.sub(r"<[^>]+>", "", (MANUAL / f"{page}.html").read_text()))
        syn = re.search(r"\nSynopsis\s*\n(.*?)\nParameters\s*\n", text, re.S)
        if not syn:
            syn = re.search(r"\nSynopsis\s*\n(.*?)\n\s*samp\s*\n", text, re.S)
        if not syn:
            continue
        body = re.sub(r"\s+", " ", re.sub(r"//.*", "", syn.group(1)))
        for result, name, params in sig.findall(body):
            ps = []
            for p in filter(None, (p.strip() for p in params.split(","))):
                words = p.split()
                prefix = "out " if words[0] in ("out", "inout") else ""
                words = words[1:] if prefix else words
                if words[0] in ("unsigned", "unsgined"):
                    words = ["u" + words[1]]
                ps.append(prefix + words[0])
            if result.startswith(("unsigned", "unsgined")):
                result = "u" + result.split()[-1]
            out[(name, tuple(ps))] = result
    return out


def _ours() -> dict[tuple[str, tuple[str, ...]], str]:
    out = {}
    for name in INTRINSICS:
        for ov in overloads(name):
            ps = tuple(
                ("out " if i in ov.out_params else "") + p.cg_name for i, p in enumerate(ov.params)
            )
            out[(name, ps)] = ov.result.cg_name
    return out


def _unsupported(key: tuple[str, tuple[str, ...]], result: str) -> bool:
    """Manual forms outside the IR: integer samplers and unsigned types."""
    text = " ".join(key[1]) + " " + result
    return bool(re.search(r"\b(i|u)sampler|\buint", text)) or result.startswith("u")


def test_overloads_match_the_reference_manual() -> None:
    if not (MANUAL / "index_stdlib.html").exists():
        pytest.skip(f"the Cg Reference Manual is not installed ({MANUAL}; Debian nvidia-cg-doc)")
    manual = _manual_signatures()
    assert len(manual) > 900  # the parser found the synopses
    ours = _ours()
    kept = {k: r for k, r in manual.items() if not _unsupported(k, r) and k[0] not in I.SKIPPED}
    # cgc, not the manual: frexp's exponent is out int, normalize returns the vector
    frexp_manual = {k for k in kept if k[0] == "frexp"}
    only_manual = set(kept) - set(ours) - frexp_manual
    assert {k for k in only_manual if k[0] not in I.PARTIAL} == set()
    assert {k[0] for k in only_manual} <= set(I.PARTIAL)
    differing = {k for k in kept if k in ours and kept[k] != ours[k]}
    assert differing == {k for k in kept if k[0] == "normalize" and k[1][0][-1] in "1234"}
    extra = set(ours) - set(kept)
    allowed = {
        k
        for k in extra
        if k[0] in ("frexp", "noise", "fma")  # fma: gp5 profiles only, not in the manual
        # GLSL's mod and atan(y, x), which cgc takes in Cg programs but the manual leaves out
        or k[0] == "mod"
        or (k[0] == "atan" and len(k[1]) == 2)
        or (k[0] == "refract" and k[1][0] in ("float", "float2", "float4"))
        or (k[0].startswith("tex") and re.fullmatch(r"int[234]", k[1][-1]))
        or (
            k[0].startswith("tex")
            and k[1][-1] == "int"
            and "int2" in str([kk for kk in kept if kk[0] == k[0]])
        )
    }
    assert extra == allowed
    # every name the manual lists is in the table or skipped with a reason
    names = {k[0] for k in manual}
    assert names <= set(INTRINSICS) | set(I.SKIPPED)


# ----------------------------------------------------------------------------- cgc

_KK_TYPES = [
    k + s for k in ("float", "half", "fixed", "int", "bool") for s in ("", "1", "2", "3", "4")
]
_KK_TYPES += [
    f"{k}{r}x{c}" for k in ("float", "half", "fixed", "int", "bool") for r in range(1, 5)
    for c in range(1, 5)
]  # fmt: skip
_MOV = re.compile(r"MOV\.F result_color(\d+)(?:\.(\w+))?, \{([^}]*)\}(?:\.(\w+))?;")


def _cgc_result_types(
    cgc: str, ovs: list[Overload], profile: str = "gp4fp"
) -> list[str | None] | None:
    """The result type cgc gives each call (one gp4fp program for up to 32 calls; gp5fp for
    the functions only gp5 profiles have).

    Each call is the argument of an overloaded ``kk`` returning a code per type; cgc folds
    ``kk`` to its code, which the assembly's ``MOV.F result_colorN, {...}`` shows.
    """
    kk = "".join(f"float kk({t} x) {{ return {i + 1}; }}\n" for i, t in enumerate(_KK_TYPES))
    params, locals_, exprs = [], [], []
    for j, ov in enumerate(ovs):
        args = []
        for i, t in enumerate(ov.params):
            name = f"p{j}_{i}"
            if i in ov.out_params:
                locals_.append(f"{t.cg_name} {name};")
            else:
                params.append(f"uniform {t.cg_name} {name}")
            args.append(name)
        exprs.append(f"kk({ov.name}({', '.join(args)}))")
    exprs += ["0"] * (-len(exprs) % 4)
    outs = [f"out float4 c{i} : COLOR{i}" for i in range(len(exprs) // 4)]
    body = " ".join(locals_) + " ".join(
        f"c{i} = float4({', '.join(exprs[4 * i : 4 * i + 4])});" for i in range(len(outs))
    )
    src = kk + f"void main({', '.join(params + outs)}) {{ {body} }}\n"
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "t.cg"
        path.write_text(src)
        p = subprocess.run([cgc, "-profile", profile, "-entry", "main", str(path)],
                           capture_output=True, text=True, timeout=60)  # fmt: skip
    out = p.stdout + p.stderr
    if p.returncode != 0 or re.search(r"(error|warning) C\d", out):
        return None
    codes: list[float | None] = [None] * len(exprs)
    for mo in _MOV.finditer(out):
        k, mask, vals, swz = mo.groups()
        values = [float(v) for v in vals.split(",")]
        swz = (swz or "xyzw") * (4 if swz and len(swz) == 1 else 1)
        for di, comp in enumerate("xyzw"):
            if comp in (mask or "xyzw"):
                codes[int(k) * 4 + di] = values["xyzw".index(swz[di])]
    return [_KK_TYPES[int(c) - 1] if c else None for c in codes[: len(ovs)]]


#: cgc 3.1 quirks we do not copy (the manual says fixed): gp4fp gives half results here
CGC_QUIRKS = {"fixed log2(fixed)"} | {f"fixed{s} rsqrt(fixed{s})" for s in ("", "1", "2", "3", "4")}


@pytest.mark.cgc
def test_result_types_match_cgc() -> None:
    cgc = shutil.which("cgc")
    if cgc is None:
        pytest.skip("cgc (NVIDIA Cg Toolkit) is not installed")
    calls = [o for n in INTRINSICS for o in overloads(n) if not isinstance(o.result, VoidType)]
    mismatches = []
    for profile in ("gp4fp", "gp5fp"):
        # the functions of gp5 profiles only (fma: tessellation programs) are asked of gp5fp
        mine = [o for o in calls if (Stage.FRAGMENT in INTRINSICS[o.name].stages) == (
            profile == "gp4fp")]  # fmt: skip
        for k in range(0, len(mine), 32):
            chunk = mine[k : k + 32]
            got = _cgc_result_types(cgc, chunk, profile)
            if got is None:  # find the call cgc rejects
                got = [(_cgc_result_types(cgc, [o], profile) or [None])[0] for o in chunk]
            mismatches += [
                str(o) for o, r in zip(chunk, got, strict=True) if r != o.result.cg_name
            ]
    assert set(mismatches) == CGC_QUIRKS
    # void functions: cgc accepts each call as a statement
    void = [o for n in INTRINSICS for o in overloads(n) if isinstance(o.result, VoidType)]
    assert {o.name for o in void} == {"sincos", "clip"}
    for ov in void:
        params = [f"uniform {t.cg_name} p{i}" for i, t in enumerate(ov.params) if i == 0]
        locals_ = " ".join(f"{t.cg_name} p{i};" for i, t in enumerate(ov.params) if i)
        args = ", ".join(f"p{i}" for i in range(len(ov.params)))
        src = (f"float4 main({', '.join(params)}) : COLOR {{ {locals_} {ov.name}({args}); "
               "return 0; }\n")  # fmt: skip
        with tempfile.TemporaryDirectory() as d:
            path = Path(d) / "v.cg"
            path.write_text(src)
            p = subprocess.run([cgc, "-profile", "gp4fp", "-entry", "main", str(path)],
                               capture_output=True, text=True, timeout=60)  # fmt: skip
        assert p.returncode == 0 and "error" not in p.stdout + p.stderr.replace("0 errors", ""), ov


# ----------------------------------------------------------------------------- GLSL text


_OFFSETS = {INT: "1", f(2, ScalarKind.INT): "ivec2(1, -2)", f(3, ScalarKind.INT): "ivec3(1, -2, 3)"}


def _glsl_program(ovs: list[Overload], stage: str) -> str:
    """A GLSL 330 shader calling every overload once, with helpers and uniforms declared."""
    helpers: dict[str, str] = {}
    uniforms, body = [], []
    for j, ov in enumerate(ovs):
        args: list[str] = []
        for i, t in enumerate(ov.params):
            name = f"p{j}_{i}"
            shadow = ov.shadow and isinstance(t, SamplerType)
            if i in ov.out_params:
                body.append(f"{G.glsl_decl(t, name)};")
            else:
                uniforms.append(f"uniform {G.glsl_decl(t, name, shadow)};")
            args.append(name)
        args_names = list(args)
        for i in G.texel_offset(ov):  # GLSL wants texel offsets constant
            args[i] = _OFFSETS[ov.params[i]]
            uniforms.remove(f"uniform {G.glsl_decl(ov.params[i], args_names[i])};")
        call = I.glsl_call(ov, args)
        helpers.update(I.glsl_helper_definitions(ov, args))
        if isinstance(ov.result, VoidType):
            body.append(f"{call};")
        else:
            body.append(f"{G.glsl_decl(ov.result, f'r{j}')} = {call};")
    out = "out vec4 color;" if stage == "frag" else ""
    return "\n".join(
        [
            "#version 330 core",
            out,
            *uniforms,
            *helpers.values(),
            "void main() {",
            *("    " + b for b in body),
            "}",
            "",
        ]  # fmt: skip
    )


def _validate(tool: str, source: str, stage: str) -> str:
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / f"t.{stage}"
        path.write_text(source)
        p = subprocess.run([tool, str(path)], capture_output=True, text=True, timeout=60)
    return "" if p.returncode == 0 else p.stdout + p.stderr


def test_glsl_spellings_compile_with_glslang() -> None:
    tool = shutil.which("glslangValidator")
    if tool is None:
        pytest.skip("glslangValidator is not installed (Debian glslang-tools)")
    failures = []
    for name, info in INTRINSICS.items():
        stages = ["frag"] if Stage.VERTEX not in info.stages else ["vert", "frag"]
        for stage in stages:
            source = _glsl_program(list(overloads(name)), stage)
            err = _validate(tool, source, stage)
            if err:
                failures.append(f"{name} ({stage}):\n{err[:1500]}")
    assert not failures, "\n".join(failures)


def test_discard_helper_is_rejected_in_a_vertex_shader() -> None:
    """The check above can fail: clip's helper (with discard) is fragment-only GLSL."""
    tool = shutil.which("glslangValidator")
    if tool is None:
        pytest.skip("glslangValidator is not installed (Debian glslang-tools)")
    source = _glsl_program([I.find_overload("clip", (f(3),))], "vert")
    assert "discard" in source and _validate(tool, source, "vert")


def test_fragment_only_spellings_do_not_compile_in_vertex_shaders() -> None:
    """Why the fragment-only entries are fragment-only: GLSL rejects them in vertex shaders."""
    tool = shutil.which("glslangValidator")
    if tool is None:
        pytest.skip("glslangValidator is not installed (Debian glslang-tools)")
    for name, info in INTRINSICS.items():
        if info.stages == {Stage.FRAGMENT}:
            ov = overloads(name)[0]
            assert _validate(tool, _glsl_program([ov], "vert"), "vert"), name


# ----------------------------------------------------------------------------- NumPy semantics


class FakeCtx:
    """A LaneContext stand-in: records texture calls, answers with fixed values."""

    float_dtype = np.dtype(np.float32)

    def __init__(self) -> None:
        self.calls: list[tuple[str, tuple, dict]] = []
        self.discarded = np.zeros(0, bool)

    def ddx(self, a: np.ndarray) -> np.ndarray:
        return a * 2

    def ddy(self, a: np.ndarray) -> np.ndarray:
        return a * -3

    def sample(self, sampler, coords, **kw):  # noqa: ANN001, ANN003
        self.calls.append(("sample", (sampler, np.array(coords)), kw))
        out = np.zeros((np.shape(coords)[0], 4), np.float32)
        out[:, 0] = 0.25
        out[:, 1] = 0.5
        return out

    def fetch(self, sampler, texel, lod, **kw):  # noqa: ANN001, ANN003
        self.calls.append(("fetch", (sampler, np.array(texel), np.array(lod)), kw))
        return np.ones((np.shape(texel)[0], 4), np.float32)

    def texture_size(self, sampler, lod):  # noqa: ANN001
        self.calls.append(("size", (sampler, np.array(lod)), {}))
        return np.array([[8, 4]], np.int32) if sampler != "3d" else np.array([[8, 4, 2]])

    def discard_lanes(self, cond: np.ndarray) -> None:
        self.discarded = np.asarray(cond, bool)


def run(name: str, *args: object, ctx: FakeCtx | None = None) -> object:
    arrays = [np.asarray(a, np.float32) if isinstance(a, (list, float)) else a for a in args]
    return INTRINSICS[name].numpy(ctx or FakeCtx(), *arrays)


def lanes(*values: float) -> np.ndarray:
    return np.array(values, np.float32)


def test_fmod_truncates_and_frac_floors() -> None:
    x = lanes(-3.5, 3.5, 3.5, -3.5, 5.5, -0.25, 7.25)
    y = lanes(2.0, 2.0, -2.0, -2.0, 4.0, 1.0, 0.5)
    assert run("fmod", x, y).tolist() == [math.fmod(a, b) for a, b in zip(x, y, strict=True)]
    # cgc's expansion frac(|x/y|)·|y| rounds where x − y·trunc(x/y) would not
    third = np.float32(5) / np.float32(3)
    assert run("fmod", lanes(5), lanes(3))[0] == (third - np.floor(third)) * np.float32(3) != 2
    assert run("fmod", lanes(-3.5), lanes(2))[0] == -1.5
    assert run("frac", lanes(-0.25, 1.5, -2.0, 3.0))[:].tolist() == [0.75, 0.5, 0.0, 0.0]
    rng = np.random.default_rng(5)
    a = rng.uniform(-100, 100, 1000).astype(np.float32)
    b = rng.uniform(0.5, 10, 1000).astype(np.float32) * rng.choice([-1, 1], 1000)
    ref = np.array([math.fmod(p, q) for p, q in zip(a, b, strict=True)])
    assert I.within_tolerance("fmod", run("fmod", a, b), ref, (a, b)).all()


def test_round_is_half_up_and_the_others_as_python() -> None:
    x = lanes(0.5, -0.5, 1.5, 2.5, -2.5, -1.25, 7.75)
    assert run("round", x).tolist() == [math.floor(v + 0.5) for v in x]
    assert run("trunc", x).tolist() == [math.trunc(float(v)) for v in x]
    assert run("ceil", x).tolist() == [math.ceil(v) for v in x]
    assert run("sign", lanes(-2, 0, 3, np.nan)).tolist() == [-1, 0, 1, 0]


def test_unary_math_against_python_math() -> None:
    rng = np.random.default_rng(7)
    cases = {
        "sin": (math.sin, -100, 100), "cos": (math.cos, -100, 100), "tan": (math.tan, -1.5, 1.5),
        "asin": (math.asin, -1, 1), "acos": (math.acos, -1, 1), "atan": (math.atan, -50, 50),
        "sinh": (math.sinh, -20, 20), "cosh": (math.cosh, -20, 20), "tanh": (math.tanh, -9, 9),
        "exp": (math.exp, -40, 40), "exp2": (lambda v: 2.0**v, -60, 60),
        "log": (math.log, 1e-6, 1e6), "log2": (math.log2, 1e-6, 1e6),
        "log10": (math.log10, 1e-6, 1e6), "sqrt": (math.sqrt, 0, 1e6),
        "rsqrt": (lambda v: 1 / math.sqrt(v), 1e-6, 1e6),
        "degrees": (math.degrees, -7, 7), "radians": (math.radians, -400, 400),
        "abs": (abs, -5, 5), "floor": (math.floor, -5, 5),
    }  # fmt: skip
    for name, (fn, lo, hi) in cases.items():
        x = rng.uniform(lo, hi, (200, 3)).astype(np.float32)
        got = run(name, x)
        assert got.dtype == np.float32 and got.shape == x.shape, name
        ref = np.vectorize(fn)(x.astype(np.float64))
        assert I.within_tolerance(name, got, ref, (x,)).all(), name


def test_dtype_follows_the_inputs() -> None:
    for dtype in (np.float16, np.float32, np.float64):
        x = np.linspace(0.1, 0.9, 8, dtype=dtype).reshape(4, 2)
        for name in ("sin", "frac", "rsqrt", "log10", "saturate", "round", "sign", "degrees",
                     "normalize", "exp"):  # fmt: skip
            assert run(name, x).dtype == dtype, (name, dtype)
        for name in ("fmod", "pow", "atan2", "step", "min", "ldexp"):
            assert run(name, x, x).dtype == dtype, (name, dtype)
        assert run("lerp", x, x, x[:, 0]).dtype == dtype
        assert run("smoothstep", x, x + 1, x).dtype == dtype
        assert run("dot", x, x).dtype == dtype and run("length", x).dtype == dtype


def test_lanes_broadcast_uniforms_and_scalars() -> None:
    a = np.array([[1, 2, 3]], np.float32)  # a uniform: one lane
    b = np.arange(12, dtype=np.float32).reshape(4, 3)
    assert run("dot", a, b).tolist() == [float(np.dot(a[0], r)) for r in b]
    w = lanes(0, 0.5, 1, 2)
    assert np.array_equal(run("lerp", b, a, w), b + w[:, None] * (a - b))
    assert run("clamp", b, lanes(2), lanes(5)).tolist() == np.clip(b, 2, 5).tolist()
    eta = lanes(1.0, 0.9, 1.1, 1.5)
    assert run("refract", b, a, eta).shape == (4, 3)


def test_min_max_clamp_saturate_drop_nan() -> None:
    nan = np.nan
    assert run("max", lanes(nan, 1), lanes(0, nan)).tolist() == [0, 1]
    assert run("min", lanes(nan, 1), lanes(0, nan)).tolist() == [0, 1]
    assert run("saturate", lanes(nan, -1, 2, 0.5)).tolist() == [0, 0, 1, 0.5]
    # Cg's clamp is max(a, min(b, x)): a NaN x gives b; a > b gives a
    assert run("clamp", lanes(nan, 0.5), lanes(0, 3), lanes(1, 2)).tolist() == [1, 3]
    assert run("step", lanes(0, 1, 1), lanes(nan, 1, 0.5)).tolist() == [0, 1, 0]


def test_pow_and_atan2_special_values_as_llvmpipe() -> None:
    inf, nan = np.inf, np.nan
    x = lanes(0, 0, 0, -0.0, nan, -2, 1, inf, 2, 4)
    y = lanes(0, -1, 2, 0, 0, 2, inf, 0, 0.5, -0.5)
    got = run("pow", x, y)
    expect = [0, 0, 0, 0, 0, nan, nan, nan, math.sqrt(2), 0.5]
    assert np.array_equal(got, np.array(expect, np.float32), equal_nan=True)
    got = run("atan2", lanes(0, -0.0, 0, 1, -1), lanes(0, 0, -0.0, 0, -1))
    ref = [0.75 * math.pi, -0.75 * math.pi, 0.75 * math.pi, math.pi / 2, math.atan2(-1, -1)]
    assert np.allclose(got, ref, rtol=1e-7)


def test_ldexp_frexp_modf() -> None:
    assert run("ldexp", lanes(1.5, 3, -1), lanes(3, -2.7, 0.9)).tolist() == [
        math.ldexp(1.5, 3), math.ldexp(3, -2), -1.0,
    ]  # fmt: skip
    x = lanes(8.0, -0.375, 1e-3, 3e30, 0.0, -0.0, np.inf)
    mant, exp = run("frexp", x)
    assert exp.dtype == np.int32
    for v, mv, ev in zip(x[:5], mant[:5], exp[:5], strict=True):
        assert (float(mv), int(ev)) == math.frexp(float(v))
    assert math.copysign(1, mant[5]) < 0 and exp[5] == 0 and mant[6] == np.inf
    frac, whole = run("modf", lanes(-2.75, 3.5, 4.0))
    assert [(float(a), float(b)) for a, b in zip(frac, whole, strict=True)] == [
        math.modf(v) for v in (-2.75, 3.5, 4.0)
    ]


def test_lit_follows_the_manual() -> None:
    n_dot_l = lanes(0.5, -0.5, 0.5, 0.0, 0.8)
    n_dot_h = lanes(0.8, 0.8, -0.2, 0.9, 0.0)
    m = lanes(10, 10, 10, 4, 2)
    got = run("lit", n_dot_l, n_dot_h, m)
    for row, (dl, dh, e) in zip(got, zip(n_dot_l, n_dot_h, m, strict=True), strict=True):
        specular = 0.0 if dl <= 0 or dh < 0 else float(dh) ** float(e)
        assert row.tolist() == pytest.approx([1.0, max(0.0, float(dl)), specular, 1.0], rel=1e-6)


def _py_dot(a: list[float], b: list[float]) -> float:
    return sum(p * q for p, q in zip(a, b, strict=True))


def test_reflect_refract_faceforward_follow_the_manual() -> None:
    rng = np.random.default_rng(3)
    i = rng.normal(size=(50, 3)).astype(np.float32)
    n = rng.normal(size=(50, 3)).astype(np.float32)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    i /= np.linalg.norm(i, axis=1, keepdims=True)
    eta = rng.uniform(0.6, 1.6, 50).astype(np.float32)
    got_r = run("reflect", i, n)
    got_t = run("refract", i, n, eta)
    got_f = run("faceforward", n, i, i[::-1].copy())
    for k in range(50):
        a, b, e = i[k].tolist(), n[k].tolist(), float(eta[k])
        d = _py_dot(b, a)
        reflect = [p - 2 * q * d for p, q in zip(a, b, strict=True)]
        assert got_r[k].tolist() == pytest.approx(reflect, abs=1e-6)
        cosi = -d  # the manual's reference: cosi = dot(-i, n)
        cost2 = 1 - e * e * (1 - cosi * cosi)
        t = [e * p + (e * cosi - math.sqrt(abs(cost2))) * q for p, q in zip(a, b, strict=True)]
        t = t if cost2 > 0 else [0.0, 0.0, 0.0]
        assert got_t[k].tolist() == pytest.approx(t, abs=2e-6)
        sign = 1 if _py_dot(i[::-1][k].tolist(), a) < 0 else -1
        assert got_f[k].tolist() == [sign * q for q in b]


def test_geometry() -> None:
    a = np.array([[1, 2, 3], [0, 0, 0], [-1, 0.5, 2]], np.float32)
    b = np.array([[4, -5, 6], [1, 0, 0], [2, 2, -1]], np.float32)
    for k in range(3):
        x, y = a[k].tolist(), b[k].tolist()
        cross = [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]]
        assert run("cross", a, b)[k].tolist() == cross
        assert run("dot", a, b)[k] == pytest.approx(_py_dot(x, y))
        assert run("distance", a, b)[k] == pytest.approx(math.dist(x, y))
        assert run("length", a)[k] == pytest.approx(math.hypot(*x))
    normal = run("normalize", a)
    assert np.isnan(normal[1]).all()  # normalize(0) is NaN, as on the GPU
    assert normal[0].tolist() == pytest.approx([v / math.hypot(1, 2, 3) for v in (1, 2, 3)])
    assert math.isnan(run("normalize", lanes(0.0))[0]) and run("normalize", lanes(-3))[0] == -1


def test_matrices_against_explicit_loops() -> None:
    rng = np.random.default_rng(11)
    for r, c, n in itertools.product((1, 2, 3, 4), repeat=3):
        mat = rng.normal(size=(5, r, c)).astype(np.float32)
        other = rng.normal(size=(5, c, n)).astype(np.float32)
        v = rng.normal(size=(5, c)).astype(np.float32)
        w = rng.normal(size=(5, r)).astype(np.float32)
        mv = [[_py_dot(mat[k, i].tolist(), v[k].tolist()) for i in range(r)] for k in range(5)]
        vm = [[_py_dot(w[k].tolist(), mat[k, :, j].tolist()) for j in range(c)] for k in range(5)]
        mm = [
            [
                [_py_dot(mat[k, i].tolist(), other[k, :, j].tolist()) for j in range(n)]
                for i in range(r)
            ]  # fmt: skip
            for k in range(5)
        ]
        assert np.allclose(run("mul", mat, v), mv, rtol=1e-5, atol=1e-6)
        assert np.allclose(run("mul", w, mat), vm, rtol=1e-5, atol=1e-6)
        assert np.allclose(run("mul", mat, other), mm, rtol=1e-5, atol=1e-6)
        assert run("transpose", mat).tolist() == [[list(col) for col in zip(*mk, strict=True)]
                                                  for mk in mat.tolist()]  # fmt: skip
    for n in (1, 2, 3, 4):
        a = rng.normal(size=(6, n, n)).astype(np.float32) + 2 * np.eye(n, dtype=np.float32)
        assert run("determinant", a) == pytest.approx(np.linalg.det(a.astype(np.float64)), 1e-4)
        if n > 1:
            inv = run("inverse", a)
            assert inv == pytest.approx(np.linalg.inv(a.astype(np.float64)), rel=1e-3, abs=1e-4)
    singular = np.zeros((1, 2, 2), np.float32)
    assert not np.isfinite(run("inverse", singular)).any()


def test_bits_noise_and_bool_reductions() -> None:
    x = lanes(1.0, -2.5, np.nan, np.inf)
    raw = [int.from_bytes(np.float32(v).tobytes(), "little", signed=True) for v in x]
    assert run("floatToRawIntBits", x).tolist() == raw
    canon = run("floatToIntBits", np.array([np.nan, -np.nan, 1.0], np.float32)).tolist()
    assert canon[:2] == [0x7FC00000] * 2 and canon[2] == raw[0]
    assert run("intBitsToFloat", np.array(raw[:2], np.int32)).tolist() == [1.0, -2.5]
    assert run("noise", np.ones((3, 2), np.float32)).tolist() == [0, 0, 0]
    b = np.array([[True, False], [True, True], [False, False]])
    assert run("all", b).tolist() == [False, True, False]
    assert run("any", b).tolist() == [True, True, False]
    assert run("isfinite", x).tolist() == [True, True, False, False]


def test_derivatives_clip_and_sincos_use_the_context() -> None:
    ctx = FakeCtx()
    x = lanes(1, -2)
    assert run("ddx", x, ctx=ctx).tolist() == [2, -4]
    assert run("ddy", x, ctx=ctx).tolist() == [-3, 6]
    assert run("fwidth", x, ctx=ctx).tolist() == [5, 10]
    assert run("clip", np.array([[1, 2], [1, -0.5]], np.float32), ctx=ctx) is None
    assert ctx.discarded.tolist() == [False, True]
    result, s, c = run("sincos", lanes(0.5))
    assert (
        result is None and s[0] == np.float32(math.sin(0.5)) and c[0] == np.float32(math.cos(0.5))
    )


def _close(got: np.ndarray, expect: list) -> bool:
    return np.allclose(np.asarray(got, np.float64), expect, rtol=1e-6, atol=0)


def test_texture_functions_call_the_context() -> None:
    ctx = FakeCtx()
    c4 = np.array([[2.0, 4.0, 0.5, 3.0]], np.float32)
    out = run("tex2Dproj", "s", c4[:, :3], ctx=ctx)
    kind, (s, coords), kw = ctx.calls[-1]
    assert coords.tolist() == [[2 / 0.5, 4 / 0.5]] and kw == {} and out[0, 0] == 0.25
    out = run("tex2Dproj", "s", c4, ctx=ctx)  # a projective colour lookup: z is ignored
    _, (_, coords), kw = ctx.calls[-1]
    assert _close(coords, [[2 / 3, 4 / 3]]) and "compare" not in kw
    out = run("tex2D", "s", c4[:, :3], ctx=ctx)  # shadow: the third coordinate is the reference
    _, (_, coords), kw = ctx.calls[-1]
    assert _close(coords, [[2, 4]]) and _close(kw["compare"], [0.5])
    assert out.tolist() == [[0.25, 0.25, 0.25, 1.0]]
    run("tex2Dlod", "s", c4, np.array([[1, -2]], np.int32), ctx=ctx)
    _, (_, coords), kw = ctx.calls[-1]
    assert (
        coords.tolist() == [[2, 4]]
        and kw["lod"].tolist() == [3]
        and kw["offset"].tolist() == [[1, -2]]
    )
    run("tex1D", "s", lanes(0.5), np.array([3], np.int32), ctx=ctx)
    assert ctx.calls[-1][1][1].shape == (1, 1) and ctx.calls[-1][2]["offset"].tolist() == [[3]]
    run("tex2D", "s", c4[:, :2], c4[:, 2:], c4[:, :2], ctx=ctx)
    assert set(ctx.calls[-1][2]) == {"dx", "dy"}
    run("texRECT", "r", c4[:, :2], ctx=ctx)  # unnormalised: divided by the size (8, 4)
    assert ctx.calls[-1][1][1].tolist() == [[2 / 8, 4 / 4]]
    run("texRECTproj", "r", c4[:, :3], ctx=ctx)
    assert _close(ctx.calls[-1][1][1], [[2 / 0.5 / 8, 4 / 0.5 / 4]])
    run("texCUBEproj", "c", c4, ctx=ctx)
    assert _close(ctx.calls[-1][1][1], [[2 / 3, 4 / 3, 0.5 / 3]])
    run("tex2Dcmpbias", "s", c4, ctx=ctx)
    _, (_, coords), kw = ctx.calls[-1]
    assert coords.tolist() == [[2, 4]] and kw["compare"].tolist() == [0.5]
    assert kw["bias"].tolist() == [3]
    run("tex3Dfetch", "3d", np.array([[1, 2, 3, 1]], np.int32), np.array([[1, 0, -1]], np.int32),
        ctx=ctx)  # fmt: skip
    _, (_, texel, lod), kw = ctx.calls[-1]
    assert (
        texel.tolist() == [[1, 2, 3]]
        and lod.tolist() == [1]
        and kw["offset"].tolist() == [[1, 0, -1]]
    )
    assert run("tex2Dsize", "s", np.array([0], np.int32), ctx=ctx).tolist() == [[8, 4, 0]]
    assert run("tex3Dsize", "3d", np.array([0], np.int32), ctx=ctx).tolist() == [[8, 4, 2]]


# ----------------------------------------------------------------------------- GLSL on llvmpipe


def _components(t: Type) -> int:
    if isinstance(t, MatrixType):
        return t.rows * t.cols
    return G.size_of(t)


def _kind(t: Type) -> ScalarKind:
    assert isinstance(t, (ScalarType, VectorType, MatrixType))
    return t.kind


def _build_glsl(t: Type, comps: list[str]) -> str:
    """A GLSL value of Cg type ``t`` from component expressions (matrices row by row)."""
    if isinstance(t, MatrixType):
        row = t.row_type
        rows = [_build_glsl(row, comps[i * t.cols : (i + 1) * t.cols]) for i in range(t.rows)]
        return f"{G.glsl_type(t)}({', '.join(rows)})"
    if G.size_of(t) == 1:
        return comps[0]
    return f"{G.glsl_type(t)}({', '.join(comps)})"


def _flatten_glsl(t: Type, v: str) -> list[str]:
    if isinstance(t, MatrixType):
        if t.cols == 1:
            return [f"{v}[{i}]" for i in range(t.rows)]
        return [f"{v}[{i}][{j}]" for i in range(t.rows) for j in range(t.cols)]
    n = G.size_of(t)
    return [v] if n == 1 else [f"{v}.{'xyzw'[k]}" for k in range(n)]


def _is_lanes(ov: Overload, i: int) -> bool:
    return not isinstance(ov.params[i], SamplerType)


class Llvmpipe:
    """Evaluates intrinsic calls in a vertex shader, read back with transform feedback."""

    def __init__(self, ctx) -> None:  # noqa: ANN001
        import moderngl

        self.ctx = ctx
        self.moderngl = moderngl
        self.fbo = ctx.simple_framebuffer((1, 1))  # transform feedback wants a framebuffer

    def eval(
        self, ov: Overload, args: list, constants: dict[int, str] | None = None
    ) -> list[np.ndarray]:
        """``args``: lane arrays, moderngl textures for samplers; ``constants``: GLSL literal
        text for arguments GLSL wants constant (texel offsets)."""
        constants = constants or {}
        n = max(np.shape(a)[0] for i, a in enumerate(args) if _is_lanes(ov, i))
        cols, refs, decls, uniforms, textures = [], [], [], [], {}
        k = 0
        for i, (t, a) in enumerate(zip(ov.params, args, strict=True)):
            if i in ov.out_params:
                decls.append(f"{G.glsl_decl(t, f'p{i}')};")
                continue
            if isinstance(t, SamplerType):
                uniforms.append(f"uniform {G.glsl_decl(t, f'p{i}', ov.shadow)};")
                textures[f"p{i}"] = a
                continue
            if i in constants:
                continue
            flat = np.broadcast_to(np.asarray(a).reshape(np.shape(a)[0], -1), (n, _components(t)))
            comps = []
            for j in range(flat.shape[1]):
                ref = f"in{k // 4}.{'xyzw'[k % 4]}"
                kind = _kind(t)
                if kind is ScalarKind.INT:
                    cols.append(flat[:, j].astype(np.int32).view(np.float32))
                    ref = f"floatBitsToInt({ref})"
                elif kind is ScalarKind.BOOL:
                    cols.append(flat[:, j].astype(np.float32))
                    ref = f"({ref} != 0.0)"
                else:
                    cols.append(flat[:, j].astype(np.float32))
                comps.append(ref)
                k += 1
            refs.append(comps)
            decls.append(f"{G.glsl_decl(t, f'p{i}')} = {_build_glsl(t, comps)};")
        names = [constants.get(i, f"p{i}") for i in range(len(ov.params))]
        call = I.glsl_call(ov, names)
        helpers = I.glsl_helper_definitions(ov, names)
        results: list[tuple[Type, str]] = []
        if not isinstance(ov.result, VoidType):
            decls.append(f"{G.glsl_decl(ov.result, 'r')} = {call};")
            results.append((ov.result, "r"))
        else:
            decls.append(f"{call};")
        results += [(ov.params[i], f"p{i}") for i in sorted(ov.out_params)]
        outs: list[str] = []
        for t, v in results:
            for e in _flatten_glsl(t, v):
                kind = _kind(t)
                outs.append(
                    f"intBitsToFloat({e})" if kind is ScalarKind.INT
                    else f"float({e})" if kind is ScalarKind.BOOL else e
                )  # fmt: skip
        outs += ["0.0"] * (-len(outs) % 4)
        n_in = -(-k // 4)
        cols += [np.zeros(n, np.float32)] * (n_in * 4 - k)
        src = "\n".join(
            ["#version 330 core"]
            + [f"in vec4 in{j};" for j in range(n_in)]
            + [f"out vec4 o{j};" for j in range(len(outs) // 4)]
            + uniforms
            + list(helpers.values())
            + ["void main() {"]
            + decls
            + [f"o{j} = vec4({', '.join(outs[4 * j : 4 * j + 4])});" for j in range(len(outs) // 4)]
            + ["}"]
        )
        prog = self.ctx.program(
            vertex_shader=src, varyings=[f"o{j}" for j in range(len(outs) // 4)]
        )
        data = np.stack(cols, axis=1).astype(np.float32) if cols else np.zeros((n, 0), np.float32)
        buf = self.ctx.buffer(data.tobytes() if n_in else np.zeros(n * 4, np.float32).tobytes())
        if n_in:
            present = [f"in{j}" for j in range(n_in) if f"in{j}" in prog]
            fmt = " ".join("4f" if f"in{j}" in prog else "16x" for j in range(n_in))
            vao = self.ctx.vertex_array(prog, [(buf, fmt, *present)] if present else [])
        else:
            vao = self.ctx.vertex_array(prog, [])
        for unit, (name, tex) in enumerate(textures.items()):
            prog[name] = unit
            tex.use(unit)
        out = self.ctx.buffer(reserve=n * len(outs) * 4)
        self.fbo.use()
        vao.transform(out, mode=self.moderngl.POINTS, vertices=n)
        flat = np.frombuffer(out.read(), np.float32).reshape(n, len(outs))
        for obj in (out, vao, buf, prog):
            obj.release()
        values, col = [], 0
        for t, _ in results:
            w = _components(t)
            v = flat[:, col : col + w]
            col += w
            kind = _kind(t)
            if kind is ScalarKind.INT:
                v = v.view(np.int32)
            elif kind is ScalarKind.BOOL:
                v = v != 0
            shape = (n,) if w == 1 and not isinstance(t, (VectorType, MatrixType)) else (n,)
            if isinstance(t, MatrixType):
                shape = (n, t.rows, t.cols)
            elif isinstance(t, VectorType):
                shape = (n, t.size)
            values.append(v.reshape(shape))
        return values


@pytest.fixture(scope="module")
def llvmpipe(gl_context) -> Llvmpipe:  # noqa: ANN001
    """The GL side (llvmpipe in CI); the comparisons follow its driver (``gpu_drivers``)."""
    _DRIVER[0] = gpu_drivers.for_context(gl_context)
    return Llvmpipe(gl_context)


#: the driver under test, set by the ``llvmpipe`` fixture (None: llvmpipe's rules)
_DRIVER: list = [None]


def _numpy_values(ov: Overload, args: list[np.ndarray]) -> list[np.ndarray]:
    ins = [a for i, a in enumerate(args) if i not in ov.out_params]
    out = INTRINSICS[ov.name].numpy(FakeCtx(), *ins)
    values = list(out) if isinstance(out, tuple) else [out]
    return [np.asarray(v) for v in values if v is not None]


def _agree(ov: Overload, gl: list[np.ndarray], ref: list[np.ndarray], args) -> list[str]:  # noqa: ANN001
    ins = tuple(a for i, a in enumerate(args) if i not in ov.out_params)
    bad = []
    for k, (g, r) in enumerate(zip(gl, ref, strict=True)):
        g = np.broadcast_to(g, np.broadcast_shapes(g.shape, r.shape))
        if r.dtype.kind in "bi":
            ok = g == r
        else:
            ok = I.within_tolerance(ov.name, g, r, ins)
            extra = gpu_drivers.trig_error(_DRIVER[0], ov.name, ins[0], r) if ins else 0.0
            if not np.all(np.asarray(extra) == 0):  # the driver's own law (NVIDIA's sin/cos)
                with np.errstate(invalid="ignore"):
                    d = np.abs(np.asarray(g, np.float64) - r)
                    ok = ok | (d <= I.allowed_error(ov.name, ins, r) + extra)
        if not ok.all():
            where = np.argwhere(~ok)[:3]
            lanes_ = sorted({int(w[0]) for w in where})
            bad.append(
                f"{ov} output {k}: lanes {lanes_}: gl {g[lanes_].tolist()} numpy "
                f"{r[lanes_].tolist()} args {[np.asarray(a)[lanes_].tolist() for a in ins]}"
            )
    return bad


LANES = 1024

#: per function, the range of each floating parameter (default (-10, 10))
DOMAINS: dict[str, tuple[tuple[float, float], ...]] = {
    "acos": ((-1, 1),), "asin": ((-1, 1),), "atan": ((-50, 50),), "atan2": ((-20, 20),) * 2,
    "sin": ((-100, 100),), "cos": ((-100, 100),), "tan": ((-1.5, 1.5),),
    "sinh": ((-20, 20),), "cosh": ((-20, 20),), "tanh": ((-9, 9),),
    "exp": ((-40, 40),), "exp2": ((-60, 60),), "log": ((1e-4, 1e6),),
    "log2": ((1e-4, 1e6),), "log10": ((1e-4, 1e6),), "sqrt": ((0, 1e6),),
    "rsqrt": ((1e-4, 1e6),), "pow": ((0, 10), (-10, 10)), "fmod": ((-100, 100), (0.5, 10)),
    "ldexp": ((-10, 10), (-20, 20)), "smoothstep": ((-2, 0), (0.5, 2), (-3, 3)),
    "lit": ((-1, 1), (-1, 1), (0, 64)), "refract": ((-1, 1), (-1, 1), (0.5, 1.5)),
    "degrees": ((-7, 7),), "radians": ((-400, 400),), "lerp": ((-10, 10), (-10, 10), (-1, 2)),
}  # fmt: skip

#: functions compared on float scalars and float3 (the others: see the tests below)
ELEMENTWISE = """abs acos asin atan atan2 ceil floor trunc round frac clamp saturate max min
sign step smoothstep lerp fmod ldexp modf frexp degrees radians sin cos tan sincos sinh cosh tanh
exp exp2 log log2 log10 pow sqrt rsqrt isfinite isinf isnan normalize length distance dot
faceforward noise floatToRawIntBits floatToIntBits""".split()


def _random_args(ov: Overload, rng: np.random.Generator) -> list[np.ndarray]:
    domain = DOMAINS.get(ov.name, ())
    args: list[np.ndarray] = []
    k = 0
    for t in ov.params:
        shape = (LANES,)
        if isinstance(t, VectorType):
            shape += (t.size,)
        elif isinstance(t, MatrixType):
            shape += (t.rows, t.cols)
        kind = _kind(t)
        if kind is ScalarKind.INT:
            args.append(rng.integers(-(2**31), 2**31 - 1, shape, dtype=np.int64).astype(np.int32))
            continue
        if kind is ScalarKind.BOOL:
            args.append(rng.random(shape) < 0.5)
            continue
        lo, hi = domain[k] if k < len(domain) else (-10, 10)
        k += 1
        a = rng.uniform(lo, hi, shape).astype(np.float32)
        if ov.name == "fmod" and k == 2:
            a *= rng.choice(np.array([-1, 1], np.float32), shape)
        args.append(a)
    if ov.name == "refract":  # unit vectors
        for i in (0, 1):
            if args[i].ndim == 2:
                args[i] /= np.linalg.norm(args[i], axis=1, keepdims=True)
    if ov.name in ("inverse", "determinant"):  # well conditioned
        n = ov.params[0].rows  # type: ignore[union-attr]
        args[0] = (args[0] * 0.1 + np.eye(n, dtype=np.float32)).astype(np.float32)
    return args


def _compare_random(llvmpipe: Llvmpipe, ovs: list[Overload], seed: int) -> list[str]:
    rng = np.random.default_rng(seed)
    bad: list[str] = []
    for ov in ovs:
        args = _random_args(ov, rng)
        bad += _agree(ov, llvmpipe.eval(ov, args), _numpy_values(ov, args), args)
    return bad


def _pick(name: str, *types: Type) -> Overload:
    for ov in overloads(name):
        if ov.params[0] in types:
            return ov
    raise LookupError(name)


@pytest.mark.gl
def test_elementwise_functions_on_llvmpipe_match_numpy(llvmpipe: Llvmpipe) -> None:
    ovs = []
    for name in ELEMENTWISE:
        ovs += [o for o in overloads(name) if o.params[0] in (FLOAT, f(3))][:2]
    ovs += [_pick("cross", f(3)), _pick("reflect", f(3)), _pick("refract", f(3))]
    ovs += [_pick("lit", FLOAT), _pick("intBitsToFloat", f(3, ScalarKind.INT))]
    ovs += [_pick("all", f(3, ScalarKind.BOOL)), _pick("any", f(2, ScalarKind.BOOL))]
    ovs += [_pick("lerp", f(4)), _pick("clamp", f(2))]
    ovs += [o for o in overloads("lerp") + overloads("clamp") if o.params[2] == FLOAT][:2]
    assert not _compare_random(llvmpipe, ovs, seed=1)


@pytest.mark.gl
def test_matrix_functions_on_llvmpipe_match_numpy(llvmpipe: Llvmpipe) -> None:
    ovs = [o for o in overloads("mul") if _kind(o.result) is ScalarKind.FLOAT]
    shapes = [(r, c) for r in range(1, 5) for c in range(1, 5)]
    mm = [o for o in ovs if all(isinstance(p, MatrixType) for p in o.params)]
    # every matrix×vector and vector×matrix shape; matrix×matrix where a dimension is 1 or
    # 4 (native and array-stored operands and results)
    keep = [o for o in ovs if o not in mm] + [
        o
        for o in mm
        if 1 in (o.params[0].rows, o.params[0].cols, o.params[1].cols)  # type: ignore[union-attr]
        or o.params[0].rows == o.params[1].cols == 4  # type: ignore[union-attr]
    ]
    keep += [o for o in overloads("transpose") if (o.params[0].rows, o.params[0].cols) in shapes]  # type: ignore[union-attr]
    keep += list(overloads("determinant")) + list(overloads("inverse"))
    assert not _compare_random(llvmpipe, keep, seed=2)


SPECIAL = np.array(
    [0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 2.5, -2.5, 3.0, 1e-30, 1e30, np.inf, -np.inf, np.nan],
    np.float32,
)


def _grid(k: int) -> list[np.ndarray]:
    """Every combination of the special values for ``k`` scalar parameters."""
    return [
        np.array(c, np.float32) for c in zip(*itertools.product(SPECIAL, repeat=k), strict=True)
    ]


@pytest.mark.gl
def test_special_values_on_llvmpipe_match_numpy(llvmpipe: Llvmpipe) -> None:
    """NaN, infinities, zeros and halves: the cases the NumPy side mirrors llvmpipe on."""
    bad = []
    for name in ("pow", "atan2", "min", "max", "step", "fmod", "ldexp", "lerp", "clamp",
                 "smoothstep", "saturate", "sign", "round", "frac", "floor", "trunc",
                 "normalize", "isnan", "isinf", "isfinite", "frexp", "modf", "floatToIntBits",
                 "abs", "sqrt", "rsqrt", "log", "exp2", "dot", "length", "distance", "lit",
                 "faceforward", "noise"):  # fmt: skip
        ov = _pick(name, FLOAT)
        n_in = len(ov.params) - len(ov.out_params)
        args = _grid(n_in) + [np.zeros(len(SPECIAL) ** n_in, np.float32)] * len(ov.out_params)
        bad += _agree(ov, llvmpipe.eval(ov, args), _numpy_values(ov, args), args)
    v = np.array([[0, 0, 0], [3, 4, 0], [np.inf, 0, 0], [1e-30, 0, 0]], np.float32)
    ov = _pick("normalize", f(3))
    bad += _agree(ov, llvmpipe.eval(ov, [v]), _numpy_values(ov, [v]), [v])
    # llvmpipe: none; another driver: only its recorded differences (tests/gpu_drivers.py)
    known = _DRIVER[0].special_value_differences if _DRIVER[0] is not None else ()
    unexpected = [b for b in bad if not b.startswith(known)] if known else bad
    assert not unexpected, "\n".join(unexpected)


class NearestCtx(FakeCtx):
    """A nearest-filtering, clamp-to-edge sampler over ``(H, W, 4)`` texels (row 0 at t = 0),
    or an ``(H, W)`` depth image for shadow lookups (GL_LEQUAL: 1 where ref <= depth)."""

    def sample(self, sampler, coords, lod=None, bias=None, dx=None, dy=None, offset=None,
               compare=None):  # noqa: ANN001  # fmt: skip
        h, w = sampler.shape[:2]
        x = np.floor(coords[:, 0] * w).astype(int)
        y = np.floor(coords[:, 1] * h).astype(int)
        if offset is not None:
            x, y = x + offset[:, 0], y + offset[:, 1]
        texel = sampler[np.clip(y, 0, h - 1), np.clip(x, 0, w - 1)]
        if compare is None:
            return texel.astype(np.float32)
        out = np.zeros((len(texel), 4), np.float32)
        out[:, 0] = compare <= texel
        return out

    def fetch(self, sampler, texel, lod, offset=None):  # noqa: ANN001
        if offset is not None:
            texel = texel + offset
        return sampler[texel[:, 1], texel[:, 0]].astype(np.float32)

    def texture_size(self, sampler, lod):  # noqa: ANN001
        return np.array([[sampler.shape[1], sampler.shape[0]]], np.int32)


@pytest.mark.gl
def test_texture_spellings_on_llvmpipe(llvmpipe: Llvmpipe) -> None:
    gl = llvmpipe.ctx
    rng = np.random.default_rng(4)
    w, h = 8, 4
    texels = rng.integers(0, 256, (h, w, 4), dtype=np.uint8)
    color = gl.texture((w, h), 4, texels.tobytes())
    depth_values = rng.uniform(0, 1, (h, w)).astype(np.float32)
    depth = gl.depth_texture((w, h), depth_values.tobytes())
    for t in (color, depth):
        t.filter = (llvmpipe.moderngl.NEAREST, llvmpipe.moderngl.NEAREST)
        t.repeat_x = t.repeat_y = False
    depth.compare_func = "<="
    data = texels.astype(np.float32) / 255
    # texel centres, unnormalised (RECT) and normalised
    ix, iy = rng.integers(0, w, 64), rng.integers(0, h, 64)
    cx, cy = (ix + 0.5).astype(np.float32), (iy + 0.5).astype(np.float32)
    u, v = cx / w, cy / h
    q = rng.uniform(0.5, 2, 64).astype(np.float32)
    ref = rng.uniform(0, 1, 64).astype(np.float32)
    s2, rect = sampler(SamplerKind.S2D), sampler(SamplerKind.RECT)
    i4 = f(4, ScalarKind.INT)
    texel4 = np.stack([ix, iy, np.zeros(64), np.zeros(64)], axis=1).astype(np.int32)
    cases = [
        (("tex2D", (s2, f(2))), [color, np.stack([u, v], 1)], {}),
        (
            ("tex2D", (s2, f(2), f(2, ScalarKind.INT))),
            [color, np.stack([u, v], 1), np.array([[1, -1]], np.int32)],
            {2: "ivec2(1, -1)"},
        ),  # fmt: skip
        (("tex2Dproj", (s2, f(3))), [color, np.stack([u * q, v * q, q], 1)], {}),
        (("tex2Dlod", (s2, f(4))), [color, np.stack([u, v, q, 0 * q], 1)], {}),
        (("tex2Dfetch", (s2, i4)), [color, texel4], {}),
        (("tex2Dsize", (s2, INT)), [color, np.zeros(64, np.int32)], {}),
        (("texRECT", (rect, f(2))), [color, np.stack([cx, cy], 1)], {}),
        (("texRECTproj", (rect, f(3))), [color, np.stack([cx * q, cy * q, q], 1)], {}),
        (
            ("texRECTlod", (rect, f(4), INT)),
            [color, np.stack([cx, cy, q, q], 1), np.array([2], np.int32)],
            {2: "2"},
        ),  # fmt: skip
        (("texRECTfetch", (rect, i4)), [color, texel4], {}),
        (("tex2D", (s2, f(3))), [depth, np.stack([u, v, ref], 1)], {}),
        (("tex2Dproj", (s2, f(4))), [color, np.stack([u * q, v * q, ref * q, q], 1)], {}),
        (("tex2Dcmplod", (s2, f(4))), [depth, np.stack([u, v, ref, 0 * q], 1)], {}),
    ]
    bad = []
    for (name, params), args, constants in cases:
        ov = I.find_overload(name, params)
        got = llvmpipe.eval(ov, args, constants)
        np_args = [depth_values if a is depth else data if a is color else a for a in args]
        want = INTRINSICS[name].numpy(NearestCtx(), *np_args)
        if name.endswith("size"):
            ok = np.array_equal(got[0], np.broadcast_to(want, got[0].shape))
        else:
            ok = np.allclose(got[0], want, atol=1e-6)
        if not ok:
            bad.append(f"{ov}: gl {got[0][:2].tolist()} numpy {np.asarray(want)[:2].tolist()}")
    for t in (color, depth):
        t.release()
    assert not bad, "\n".join(bad)


@pytest.mark.gl
def test_the_llvmpipe_comparison_can_fail(llvmpipe: Llvmpipe) -> None:
    """The harness reports a wrong implementation: sin on llvmpipe is not NumPy's cos."""
    ov = _pick("sin", FLOAT)
    x = [np.linspace(0.1, 3, 16, dtype=np.float32)]
    cos = _numpy_values(_pick("cos", FLOAT), x)
    assert _agree(ov, llvmpipe.eval(ov, x), cos, x)
    assert not _agree(ov, llvmpipe.eval(ov, x), _numpy_values(ov, x), x)
