"""Measure what ``docs/compatibility.md`` reports; run by hand: ``python tests/oracle/report.py``.

Prints Markdown tables to stdout: acceptance parity with cgc over the corpus
(``tests/corpus``: the toolkit's programs, the invalid programs and mutations, the valid edge
cases), cgpy's and cgc's verdicts on one probe program per language feature, and both oracles
against both backends on every lab scene and Cg Tutorial pair.  Writes the pictures of the worst
scenes to ``docs/images/`` (256² panels: oracle | cgpy | diff).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE), str(HERE.parent)]

import oracle_cases as cases  # noqa: E402
from cgc_oracle import (  # noqa: E402
    CORPUS,
    GLSL_PROFILE,
    load_corpus_dir,
    load_mutations,
    load_toolkit_manifest,
    run_cgc_text,
)

from cgpy.core.diagnostics import CgError  # noqa: E402
from cgpy.oracle import open_oracle  # noqa: E402
from cgpy.runtime.gpu.gl import create_context  # noqa: E402
from cgpy.tools.compare import diff_image  # noqa: E402

IMAGES = cases.ROOT / "docs" / "images"


def _compile(source: Any, entry: str, stage: str, name: str = "program.cg") -> int | None | str:
    """None when cgpy accepts, else the line of its first error (0 without one)."""
    import cgpy

    try:
        cgpy.compile(source, entry=entry, stage=stage, name=name)
    except CgError as e:
        first = [d for d in e.diagnostics if d.is_error][0]
        return first.span.line if first.span else 0
    return None


def acceptance() -> None:
    manifest = load_toolkit_manifest()
    root = Path(manifest["root"])  # type: ignore[arg-type]
    rows = {"accept": [0, 0], "reject": [0, 0, 0]}
    arb = [0, 0]
    for p in manifest["programs"]:  # type: ignore[union-attr]
        glsl = p["cgc"][GLSL_PROFILE[p["stage"]]]
        ours = _compile(root / p["file"], p["entry"], p["stage"])
        if glsl["accepted"]:
            rows["accept"][0] += 1
            rows["accept"][1] += ours is None
        else:
            rows["reject"][0] += 1
            rows["reject"][1] += ours is not None
            rows["reject"][2] += ours == glsl["error_line"]
        arb_profile = {"vertex": "arbvp1", "fragment": "arbfp1"}[p["stage"]]
        arb[0] += 1
        arb[1] += p["cgc"][arb_profile]["accepted"] == (ours is None)
    print("| toolkit programs (entry, stage) | cgc glslv/glslf | cgpy agrees | same line |")
    print("|---|---|---|---|")
    print(f"| accepted by cgc | {rows['accept'][0]} | {rows['accept'][1]} | - |")
    print(f"| rejected by cgc | {rows['reject'][0]} | {rows['reject'][1]} | "
          f"{rows['reject'][2]} |")  # fmt: skip
    print(f"\nagreement with arbvp1/arbfp1 on the same programs: {arb[1]}/{arb[0]}\n")

    cases_ = load_corpus_dir(CORPUS / "invalid") + load_mutations()
    print("| invalid program | cgc glsl | cgc arb | cgpy | verdict |")
    print("|---|---|---|---|---|")
    tally = {"same": 0, "line": 0, "n": 0, "glsl": 0}
    for c in cases_:
        ours = _compile(c.text, c.entry, c.stage, c.name)
        glsl = c.run_cgc(GLSL_PROFILE[c.stage])
        arbr = c.run_cgc({"vertex": "arbvp1", "fragment": "arbfp1"}[c.stage])
        g = "accepts" if glsl.accepted else f"line {glsl.first_error_line}"
        a = "accepts" if arbr.accepted else f"line {arbr.first_error_line}"
        o = "accepts" if ours is None else f"line {ours}"
        tally["n"] += 1
        if glsl.accepted:
            verdict = "accepts as glsl" if ours is None else "rejects unlike glsl"
        else:
            tally["glsl"] += 1
            tally["same"] += ours is not None
            tally["line"] += ours == glsl.first_error_line
            verdict = "same line" if ours == glsl.first_error_line else "rejects, other line"
        print(f"| {c.id} | {g} | {a} | {o} | {verdict} |")
    print(f"\ninvalid: {tally['n']} programs, {tally['glsl']} rejected by cgc's GLSL profile; "
          f"cgpy rejects {tally['same']}, on cgc's line {tally['line']}\n")  # fmt: skip
    valid = load_corpus_dir(CORPUS / "valid")
    ok = sum(_compile(c.text, c.entry, c.stage, c.name) is None for c in valid)
    print(f"valid edge cases: cgpy accepts {ok}/{len(valid)}\n")


PROBE = "float4 main(float4 c : COLOR0) : COLOR {{ {} }}"
FEATURES = [
    ("unsized array parameter", "float s(float a[]) { return a[0]; }\n"
     + PROBE.format("float a[2] = {1, 2}; return float4(s(a));")),
    ("struct member function", "struct S { float3 a; float3 f() { return a * 2; } };\n"
     + PROBE.format("S s; s.a = c.rgb; return float4(s.f(), 1);")),
    ("switch", PROBE.format("int i = 1; switch (i) { case 1: return c; default: return 0; }")),
    ("interface", "interface Light { float3 illum(); };\n"
     "struct Sun : Light { float3 illum() { return float3(1); } };\n"
     + PROBE.format("Sun s; return float4(s.illum(), 1);")),
    ("packed", PROBE.format("packed float4 x = c; return x;")),
    ("string global", 'string s = "x";\n' + PROBE.format("return c;")),
    ("samplerBUF", "samplerBUF b;\n" + PROBE.format("return texBUF(b, 0);")),
    ("logical xor ^^", PROBE.format("bool a = c.r > 0.5, b = c.g < 0.5; return (a ^^ b) ? c : 0;")),
    ("CgFX technique", PROBE.format("return c;")
     + "\ntechnique T { pass P { FragmentProgram = compile arbfp1 main(); } }\n"),
]  # fmt: skip
VERTEX_FEATURES = [
    ("glstate.matrix.mvp", "float4 main(float4 p : POSITION) : POSITION "
     "{ return mul(glstate.matrix.mvp, p); }"),
    ("ddx in a vertex program", "float4 main(float4 p : POSITION) : POSITION { return ddx(p); }"),
]  # fmt: skip


def features() -> None:
    print("| probe | cgpy | cgc glsl | cgc arb |")
    print("|---|---|---|---|")
    for stage, probes in (("fragment", FEATURES), ("vertex", VERTEX_FEATURES)):
        for name, src in probes:
            ours = _compile(src, "main", stage)
            g = run_cgc_text(src, GLSL_PROFILE[stage])
            a = run_cgc_text(src, {"vertex": "arbvp1", "fragment": "arbfp1"}[stage])
            say = ["accepts" if r.accepted else "rejects" for r in (g, a)]
            print(f"| {name} | {'accepts' if ours is None else 'rejects'} | {say[0]} | {say[1]} |")
    print()


def panel(image: np.ndarray, size: int = 256) -> Image.Image:
    pil = Image.fromarray(np.ascontiguousarray(image[::-1, :, :3]))
    return pil.resize((size, size), Image.NEAREST) if pil.size != (size, size) else pil


def picture(path: Path, oracle: Any, ours: Any) -> None:
    diff = diff_image(oracle.image, ours.image, oracle.coverage, ours.coverage)
    sheet = Image.new("RGB", (3 * 256 + 8, 256), (255, 255, 255))
    for k, img in enumerate((oracle.image, ours.image, diff)):
        sheet.paste(panel(img), (k * 260, 0))
    path.parent.mkdir(parents=True, exist_ok=True)
    sheet.save(path, optimize=True)


def oracles(ctx: Any) -> dict[str, list[tuple[str, Any, Any, Any]]]:
    scenes = [(p.stem, cases.lab_scene(p)) for p in cases.LAB_SCENES]
    scenes += [(f"tutorial {t.name}", cases.tutorial_scene(t)) for t in cases.TUTORIAL]
    worst: dict[str, list[tuple[str, Any, Any, Any]]] = {}
    print("| scene | size | oracle | backend | coverage mismatches | within 2 | max abs delta |")
    print("|---|---|---|---|---|---|---|")
    for name, scene in scenes:
        ours = cases.cgpy_results(scene, ctx)
        for oracle_name in ("cg-runtime", "cgc-glsl"):
            oracle = open_oracle(oracle_name, scene, mesh=ours["mesh"])
            result = oracle.render_result(cases.first_frame(scene))
            oracle.release()
            for backend in ("gpu", "numpy"):
                m = cases.metrics(result, ours[backend])
                worst.setdefault(oracle_name, []).append((name, m, result, ours[backend]))
                print(f"| {name} | {scene.size[0]} | {oracle_name} | {backend} | "
                      f"{m.coverage_mismatches}/{m.covered} | {100 * m.within_2:.2f}% | "
                      f"{m.max_delta} |")  # fmt: skip
    print()
    return worst


def main() -> None:
    ctx = create_context()
    print("## acceptance\n")
    acceptance()
    print("## feature probes\n")
    features()
    print("## oracles\n")
    worst = oracles(ctx)
    by_name = {p.stem: lambda p=p: cases.lab_scene(p, 256) for p in cases.LAB_SCENES}
    by_name.update({f"tutorial {t.name}": lambda t=t: cases.tutorial_scene(t, 256)
                    for t in cases.TUTORIAL})  # fmt: skip
    for oracle_name, rows in worst.items():
        rows.sort(key=lambda r: (r[1].within_2, -r[1].max_delta))
        names = list(dict.fromkeys(r[0] for r in rows))[:2]
        for name in names:
            scene = by_name[name]()
            ours = cases.cgpy_results(scene, ctx, ("gpu",))
            oracle = open_oracle(oracle_name, scene, mesh=ours["mesh"])
            result = oracle.render_result(cases.first_frame(scene))
            oracle.release()
            path = IMAGES / f"{oracle_name}_{name.replace('tutorial ', 'tutorial_')}.png"
            m = cases.metrics(result, ours["gpu"])
            if m.max_delta or m.coverage_mismatches:  # a picture of nothing says nothing
                picture(path, result, ours["gpu"])
            print(f"worst {oracle_name}: {name} at 256: {cases.describe(m)} -> {path.name}")
    # what the colour-clamp fix-up changes: cgc's GLSL as written, on per-vertex lighting
    pair = next(t for t in cases.TUTORIAL if t.name == "09_vertex_lighting")
    scene = cases.tutorial_scene(pair, 256)
    ours = cases.cgpy_results(scene, ctx, ("gpu",))
    for fix in (False, True):
        oracle = open_oracle("cgc-glsl", scene, mesh=ours["mesh"]) if fix else None
        if oracle is None:
            from cgpy.oracle.cgc_glsl import CgcGlslOracle

            oracle = CgcGlslOracle(scene, mesh=ours["mesh"], fix_ups=False)
        result = oracle.render_result(cases.first_frame(scene))
        oracle.release()
        m = cases.metrics(result, ours["gpu"])
        tag = "patched" if fix else "unpatched"
        print(f"09_vertex_lighting cgc-glsl {tag} vs gpu: {cases.describe(m)}")
        if not fix:
            picture(IMAGES / "cgc-glsl_unpatched_09_vertex_lighting.png", result, ours["gpu"])


if __name__ == "__main__":
    main()
