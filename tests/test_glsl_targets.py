"""The GLSL targets (``cgpy.backends.glsl.targets``): every target's output is valid GLSL of
its version (glslangValidator ``-S``, and ``-V`` for Vulkan), what a target cannot express is a
located E2901 error, the reflection says where each leaf went, and GLSL ES 3.00 and GLSL 1.20
really render the lab's scenes on Mesa as GLSL 330 does.

The default run checks the lab's programs and a slice of the Cg Toolkit corpus on every target;
``test_toolkit_corpus_is_valid_on_every_target`` (slow, about two minutes on two cores) takes
every corpus program cgpy accepts.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest
from project_paths import ROOT, TOOLKIT_EXAMPLES

import cgpy
from cgpy.backends.glsl import writer
from cgpy.backends.glsl.targets import TARGETS, get_target
from cgpy.core.diagnostics import CgError

GLSLANG = shutil.which("glslangValidator")
LAB = ROOT / "shaders_cg" / "lab5"
MANIFEST = json.loads((ROOT / "tests" / "corpus" / "toolkit_manifest.json").read_text())
GL_TARGETS = list(TARGETS)

#: corpus programs for the default run: two textures, structs, cube maps, projective lookups,
#: a vertex program with loops, a vertex texture fetch
CORPUS_SLICE = [
    "basic/07_two_texture_accesses/C3E6f_twoTextures.cg",
    "basic/11_two_lights_with_structs/C5E4v_twoLights.cg",
    "basic/16_keyframe_interpolation/C6E4v_litKeyFrame.cg",
    "basic/19_cube_map_refraction/C7E4f_refraction.cg",
    "basic/24_bump_map_torus/C8E6v_torus.cg",
    "basic/27_projective_texturing/C9E6f_projTex.cg",
    "advanced/vertex_texture/vertex_texture.cg",
]


def _lab_programs() -> list[tuple[Path, str, str]]:
    return [
        (p, "main", "vertex" if p.stem.endswith("vertex") else "fragment")
        for p in sorted(LAB.glob("*.cg"))
    ]


def _corpus_programs(files: list[str] | None = None) -> list[tuple[Path, str, str]]:
    root = Path(MANIFEST["root"])
    return [
        (root / p["file"], p["entry"], p["stage"])
        for p in MANIFEST["programs"]
        if files is None or p["file"] in files
    ]


def glslang_errors(text: str, stage: str, vulkan: bool = False) -> str:
    """glslangValidator's complaints about ``text`` ('' when it accepts it)."""
    if GLSLANG is None:
        pytest.skip("glslangValidator not installed (Debian package glslang-tools)")
    short = "vert" if stage == "vertex" else "frag"
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / f"shader.{short}"
        path.write_text(text)
        args = [GLSLANG, "-S", short]
        if vulkan:
            args += ["-V", "-o", str(Path(d) / "shader.spv")]
        r = subprocess.run([*args, str(path)], capture_output=True, text=True, timeout=60)
    return "" if r.returncode == 0 else r.stdout + r.stderr


def _check(programs: list[tuple[Path, str, str]], target: str) -> list[str]:
    """Failures over ``programs`` (front-end rejections are not this test's business)."""
    failures = []
    for path, entry, stage in programs:
        try:
            compiled = cgpy.compile(path, entry=entry, stage=stage)
        except CgError:
            continue
        try:
            text = compiled.glsl_output(target).text
        except CgError as e:
            if e.diagnostics[0].code == "E2901" and e.diagnostics[0].span is not None:
                continue  # a located "the target cannot express this" is a valid answer
            failures.append(f"{path}: {e.diagnostics[0].message}")
            continue
        errors = glslang_errors(text, stage, vulkan=target == "glsl-vulkan")
        if errors:
            failures.append(f"{path} ({entry}, {target}):\n{errors[:1200]}")
    return failures


@pytest.mark.parametrize("target", GL_TARGETS)
def test_lab_programs_are_valid_on_every_target(target):
    programs = _lab_programs()
    assert len(programs) >= 18
    assert not _check(programs, target)


@pytest.mark.parametrize("target", GL_TARGETS)
def test_toolkit_slice_is_valid_on_every_target(target):
    if not TOOLKIT_EXAMPLES.is_dir():
        pytest.skip(f"Cg Toolkit examples (nvidia-cg-doc) not under {TOOLKIT_EXAMPLES}")
    programs = _corpus_programs(CORPUS_SLICE)
    assert len(programs) >= len(CORPUS_SLICE)
    assert not _check(programs, target)


@pytest.mark.slow
@pytest.mark.parametrize("target", GL_TARGETS)
def test_toolkit_corpus_is_valid_on_every_target(target):
    if not TOOLKIT_EXAMPLES.is_dir():
        pytest.skip(f"Cg Toolkit examples (nvidia-cg-doc) not under {TOOLKIT_EXAMPLES}")
    assert not _check(_corpus_programs(), target)


def test_the_validator_rejects_what_a_target_lacks():
    """The checks above can fail: GLSL 330 text under ``#version 120`` or ``300 es`` is
    rejected, and so is GLSL 330's interface under ``-V``."""
    text = cgpy.compile(LAB / "task5_wood_fragment.cg", stage="fragment").glsl
    assert glslang_errors(text.replace("#version 330 core", "#version 120"), "fragment")
    assert glslang_errors(text.replace("#version 330 core", "#version 300 es"), "fragment")
    assert glslang_errors(text.replace("#version 330 core", "#version 450"), "fragment", True)


# ----------------------------------------------------------------------------- what changes


def _emit(source: str, target: str, stage: str = "fragment"):
    return cgpy.compile(source, stage=stage).glsl_output(target)


FRAGMENT = """
uniform sampler2D decal;
uniform float4 tint = float4(1, 0.5, 0.25, 1);
float4 main(float2 uv : TEXCOORD0) : COLOR { return tex2D(decal, uv) * tint; }
"""


def test_default_target_is_glsl_330_and_the_same_as_compiled_glsl():
    compiled = cgpy.compile(FRAGMENT, stage="fragment")
    assert compiled.glsl.startswith("#version 330 core\n")
    assert compiled.glsl_output("glsl").text == compiled.glsl
    assert writer.emit(compiled.ir).text == compiled.glsl
    assert get_target(None) is TARGETS["glsl"]


def test_glsl_es_has_precision_and_no_uniform_initialisers():
    text, refl = _emit(FRAGMENT, "glsl-es")
    assert text.startswith("#version 300 es\nprecision highp float;\n")
    assert "uniform vec4 tint;" in text and "= vec4(1.0" not in text
    assert "layout(location = 0) out vec4 cg_COLOR0;" in text
    assert "in vec4 cg_TEXCOORD0;" in text and "layout(location = 0) in" not in text
    assert not glslang_errors(text, "fragment")


def test_glsl_compat_writes_attribute_varying_and_gl_fragcolor():
    vertex = """
    void main(float4 p : POSITION, float2 uv : TEXCOORD0, uniform float4x4 mvp,
              out float4 hpos : POSITION, out float2 o : TEXCOORD0)
    { hpos = mul(mvp, p); o = uv; }
    """
    vtext, vrefl = _emit(vertex, "glsl-compat", "vertex")
    assert vtext.startswith("#version 120\n")
    assert "attribute vec4 cg_POSITION;" in vtext and "varying vec4 cg_TEXCOORD0;" in vtext
    assert " in vec4" not in vtext and "layout" not in vtext
    # the reflection keeps the attribute locations the host must bind (glBindAttribLocation)
    c = cgpy.compile(vertex, stage="vertex")
    slots = {v.cg_name: c.glsl_output("glsl-compat").reflection.slot(v) for v in c.parameters}
    assert (slots["p"].glsl_name, slots["p"].location) == ("cg_POSITION", 0)
    assert (slots["uv"].glsl_name, slots["uv"].location) == ("cg_in_TEXCOORD0", 8)
    text, _ = _emit(FRAGMENT, "glsl-compat")
    assert "gl_FragColor = " in text and "texture2D(decal, " in text
    assert "varying vec4 cg_TEXCOORD0;" in text
    assert not glslang_errors(vtext, "vertex") and not glslang_errors(text, "fragment")


def test_glsl_compat_writes_gl_fragdata_for_several_outputs():
    source = """
    void main(float4 c : COLOR0, out float4 a : COLOR0, out float4 b : COLOR1)
    { a = c; b = c * 2; }
    """
    c = cgpy.compile(source, stage="fragment")
    text, refl = c.glsl_output("glsl-compat")
    assert "gl_FragData[0] = " in text and "gl_FragData[1] = " in text
    assert "gl_FragColor" not in text
    names = {v.cg_name: (refl.name(v), refl.location(v)) for v in c.parameters}
    assert names["a"] == ("gl_FragData[0]", 0) and names["b"] == ("gl_FragData[1]", 1)
    assert not glslang_errors(text, "fragment")


def test_glsl_vulkan_puts_uniforms_in_a_block_and_locates_everything():
    c = cgpy.compile(FRAGMENT, stage="fragment")
    text, refl = c.glsl_output("glsl-vulkan")
    assert text.startswith("#version 450\n")
    assert "layout(std140, set = 0, binding = 0) uniform cg_Uniforms\n{\n    vec4 tint;\n};" in text
    assert "layout(set = 0, binding = 1) uniform sampler2D decal;" in text
    assert "layout(location = 0) in vec4 cg_TEXCOORD0;" in text
    slots = {v.cg_name: refl.slot(v) for v in c.parameters}
    assert (slots["tint"].block, slots["tint"].set, slots["tint"].binding) == ("cg_Uniforms", 0, 0)
    assert (slots["decal"].block, slots["decal"].binding) == (None, 1)
    assert slots["uv"].location == 0
    assert not glslang_errors(text, "fragment", vulkan=True)


def test_vulkan_varyings_meet_by_semantic_across_stages():
    vertex = """
    void main(float4 p : POSITION, out float4 hpos : POSITION, out float3 n : TEXCOORD3,
              out float4 col : COLOR0) { hpos = p; n = p.xyz; col = p; }
    """
    fragment = """
    float4 main(float4 col : COLOR0, float3 n : TEXCOORD3) : COLOR { return col + n.xyzz; }
    """
    vtext, _ = _emit(vertex, "glsl-vulkan", "vertex")
    ftext, _ = _emit(fragment, "glsl-vulkan")
    for decl in (
        "layout(location = 3) {} vec4 cg_TEXCOORD3;",
        "layout(location = 8) {} vec4 cg_COLOR0;",
    ):
        assert decl.format("out") in vtext and decl.format("in") in ftext


def test_reserved_words_are_the_targets():
    # samplerExternalOES: a GLSL ES type, a plain name in Cg and GL GLSL (packed is a Cg qualifier)
    source = """
    uniform float4 subpassInput;
    uniform float4 samplerExternalOES;
    float4 main() : COLOR { return subpassInput + samplerExternalOES; }
    """
    c = cgpy.compile(source, stage="fragment")

    def names(target):
        refl = c.glsl_output(target).reflection
        return {
            v.cg_name: refl.name(v)
            for v in c.parameters
            if v.cg_name in ("subpassInput", "samplerExternalOES")
        }

    assert names("glsl") == {
        "subpassInput": "subpassInput",
        "samplerExternalOES": "samplerExternalOES",
    }
    assert names("glsl-vulkan")["subpassInput"] == "cg_subpassInput"  # a Vulkan GLSL type
    assert names("glsl-es")["samplerExternalOES"] == "cg_samplerExternalOES"  # reserved in GLSL ES
    for target in GL_TARGETS:
        out = c.glsl_output(target)
        assert not glslang_errors(out.text, "fragment", vulkan=target == "glsl-vulkan"), target


def test_glsl_compat_emulates_what_glsl_120_lacks():
    source = """
    float4 main(float4 x : TEXCOORD0, float2 e : TEXCOORD1) : COLOR
    {
        float4 r = trunc(x) + sinh(x) + cosh(x) + tanh(x) + ldexp(x, x.yzwx);
        float4 ip;
        r += modf(x, ip) + ip + fmod(x, e.xyxy);
        bool2 n = isnan(e);
        r.xy += x.xy < e ? x.zw : e;
        return r + (isinf(x.x) || n.x ? 1 : 0);
    }
    """
    text = _emit(source, "glsl-compat").text
    for name in ("trunc", "sinh", "cosh", "tanh", "isnan", "isinf", "modf"):
        assert f" {name}(" not in text and f"({name}(" not in text, name
    assert "bvec" not in text.split("mix(")[-1].split(";")[0]  # no mix(x, y, bvec)
    assert not glslang_errors(text, "fragment")
    assert not glslang_errors(_emit(source, "glsl").text, "fragment")


def test_glsl_compat_rejects_integer_operators():
    source = """
    float4 main(float4 x : TEXCOORD0) : COLOR
    {
        int i = int(x.x);
        return float4(i % 3);
    }
    """
    with pytest.raises(CgError) as info:
        cgpy.compile(source, stage="fragment").glsl_output("glsl-compat")
    d = info.value.diagnostics[0]
    assert d.code == "E2901" and d.span is not None and d.span.line == 5
    assert "operator % on integers" in d.message
    assert _emit(source, "glsl-es").text  # GLSL ES 3.00 has them


@pytest.mark.parametrize(
    ("target", "source", "words"),
    [
        (
            "glsl-es",
            "uniform sampler1D ramp;\nfloat4 main(float u : TEXCOORD0) : COLOR"
            " { return tex1D(ramp, u); }",
            ("sampler1D", "GLSL ES 3.00"),  # at the uniform (line 1)
        ),
        (
            "glsl-compat",
            "uniform samplerRECT r;\nfloat4 main(float2 u : TEXCOORD0) : COLOR"
            " { return texRECT(r, u); }",
            ("textureSize", "GLSL 1.20"),
        ),
        (
            "glsl-compat",
            "uniform sampler2D s;\nfloat4 main(float4 u : TEXCOORD0) : COLOR"
            " { return tex2Dlod(s, u); }",
            ("texture2DLod", "fragment"),
        ),
        (
            "glsl-compat",
            "float4 main(float4 u : TEXCOORD0) : COLOR\n{ int e; return float4(frexp(u.x, e)); }",
            ("floatBitsToInt", "GLSL 1.20"),
        ),
    ],
)
def test_what_a_target_cannot_express_is_a_located_error(target, source, words):
    with pytest.raises(CgError) as info:
        cgpy.compile(source, stage="fragment", name="t.cg").glsl_output(target)
    d = info.value.diagnostics[0]
    line = 1 if target == "glsl-es" else 2  # the uniform, or the call
    assert d.code == "E2901" and d.span is not None and d.span.line == line, d
    assert f"target {target}" in d.message and all(w in d.message for w in words), d.message
    cgpy.compile(source, stage="fragment").glsl_output("glsl")  # GLSL 330 has it


@pytest.mark.parametrize("target", ["glsl-es", "glsl-compat"])
def test_clip_planes_need_gl_clipdistance(target):
    source = """
    void main(float4 p : POSITION, out float4 hpos : POSITION, out float c : CLP0)
    { hpos = p; c = p.x; }
    """
    with pytest.raises(CgError) as info:
        _emit(source, target, "vertex")
    d = info.value.diagnostics[0]
    assert d.code == "E2901" and d.span is not None and "gl_ClipDistance" in d.message
    assert "gl_ClipDistance[0]" in _emit(source, "glsl", "vertex").text


def test_unknown_target_is_a_value_error():
    with pytest.raises(ValueError, match="glsl-es"):
        get_target("glsl-2")


# ----------------------------------------------------------------------------- the NumPy path


def test_numpy_path_never_runs_the_glsl_backend(monkeypatch, tmp_path):
    """A CPU render and ``--target numpy`` work with the GLSL writer broken."""
    from cgpy.cli.main import main
    from cgpy.runtime.assets.meshes import quad
    from cgpy.runtime.cpu.runner import CPUSceneRenderer
    from cgpy.runtime.host.params import compile_programs
    from cgpy.runtime.host.scene import load_scene

    def broken(*args, **kwargs):
        raise AssertionError("the GLSL backend ran on the NumPy path")

    monkeypatch.setattr(writer.ProgramWriter, "write", broken)
    scene = load_scene(ROOT / "examples" / "lab5" / "task5_texcoords.toml")
    scene = scene.with_overrides(size=(16, 12))
    v, f, _ = compile_programs(scene.vertex, scene.fragment)
    renderer = CPUSceneRenderer(scene, v, f, mesh=quad())
    image = renderer.render(next(iter(renderer.frames())))
    assert image.shape == (12, 16, 4) and image[..., :3].any()
    out = tmp_path / "f.py"
    assert main(["compile", str(LAB / "task5_wood_fragment.cg"), "--target", "numpy",
                 "-o", str(out)]) == 0  # fmt: skip
    assert "def " in out.read_text()
    with pytest.raises(AssertionError, match="NumPy path"):  # the patch does bite
        _ = cgpy.compile(LAB / "task5_wood_fragment.cg").glsl


# ----------------------------------------------------------------------------- rendering


@pytest.mark.gl
@pytest.mark.parametrize("target", ["glsl-es", "glsl-compat"])
@pytest.mark.parametrize("scene_name", ["task3_phong", "task5_wood"])
def test_lab_scenes_render_the_same_on_es_and_compat(gl_context, target, scene_name):
    """Mesa takes ``#version 300 es`` and ``#version 120`` in moderngl's context; the images
    equal GLSL 330's (GLSL 1.20 has no layout(location): the runner routes attributes by the
    reflection's locations)."""
    from cgpy.runtime.assets.meshes import sphere
    from cgpy.runtime.gpu.gl import GPUSceneRenderer
    from cgpy.runtime.host.params import compile_programs
    from cgpy.runtime.host.scene import load_scene

    scene = load_scene(ROOT / "examples" / "lab5" / f"{scene_name}.toml")
    scene = scene.with_overrides(size=(64, 48))
    mesh = sphere(1.0, slices=64, stacks=32)
    images = {}
    for t in ("glsl", target):
        v, f, _ = compile_programs(scene.vertex, scene.fragment)
        v.gpu(t)
        f.gpu(t)
        assert v.glsl.startswith(get_target(t).version)
        r = GPUSceneRenderer(scene, v, f, ctx=gl_context, mesh=mesh)
        images[t] = r.render(next(iter(r.frames()))).astype(int)
        r.release()
    assert images["glsl"][..., :3].max() > 50  # something was drawn
    diff = np.abs(images[target] - images["glsl"])
    assert diff.max() <= 1, diff.max()


# ----------------------------------------------------------------------------- every intrinsic

_OFFSETS = {"int": "1", "ivec2": "ivec2(1, -2)", "ivec3": "ivec3(1, -2, 3)"}


def _spelling_program(target_name: str, names: list[str], stage: str) -> tuple[str, list[str]]:
    """A shader of ``target_name`` calling every overload of the intrinsics ``names`` as the
    target spells them, and the overloads the target refuses (a sampler kind or a function it
    lacks)."""
    from cgpy.backends.glsl import intrinsics as GI
    from cgpy.ir.nodes import Stage
    from cgpy.ir.types import SamplerType, VoidType
    from cgpy.stdlib import glsl_spelling as G
    from cgpy.stdlib.table import overloads

    target = get_target(target_name)
    st = Stage.VERTEX if stage == "vertex" else Stage.FRAGMENT
    helpers: dict[str, str] = {}
    uniforms: list[str] = []
    body: list[str] = []
    refused: list[str] = []
    extensions: dict[str, None] = {}
    for j, ov in enumerate(ov for name in names for ov in overloads(name)):
        samplers = [t for t in ov.params if isinstance(t, SamplerType)]
        if any(t.kind not in target.samplers for t in samplers):
            refused.append(str(ov))
            continue
        args, decls, lines = [], [], []
        for i, t in enumerate(ov.params):
            arg = f"p{j}_{i}"
            if isinstance(t, SamplerType):
                layout = f"layout(binding = {len(uniforms)}) " if target.sampler_bindings else ""
                decls.append(f"{layout}uniform {G.glsl_decl(t, arg, ov.shadow)};")
            elif i in G.texel_offset(ov):
                arg = _OFFSETS[G.glsl_type(t)]
            else:
                lines.append(f"{G.glsl_decl(t, arg)};")  # unset: only the types matter
            args.append(arg)
        call = GI.spell(ov, args, target)
        texts = [call, *GI.helper_texts(ov, args, target).values()]
        called = [m.group(1) for x in texts for m in GI._CALLED.finditer(x)]
        if any(target.lacks(fn, st) for fn in called):
            refused.append(str(ov))
            continue
        extensions.update(dict.fromkeys(x for fn in called if (x := target.extension(fn, st))))
        helpers.update(GI.helper_texts(ov, args, target))
        uniforms.extend(decls)
        body.extend(lines)
        result = "" if isinstance(ov.result, VoidType) else f"{G.glsl_decl(ov.result, f'r{j}')} = "
        body.append(f"{result}{call};")
    head = [target.version, *(f"#extension {x} : enable" for x in extensions), *target.preamble]
    if stage == "fragment":
        out = "gl_FragColor" if target.legacy_io else "cg_out"
        if not target.legacy_io:
            head.append("layout(location = 0) out vec4 cg_out;")
        body.append(f"{out} = vec4(0.0);")
    text = "\n".join([*head, *uniforms, *helpers.values(), "void main() {", *body, "}", ""])
    return text, refused


@pytest.mark.parametrize("target", [t for t in GL_TARGETS if t != "glsl"])
def test_every_intrinsic_spelling_is_valid_or_refused_on_every_target(target):
    """The target's spelling of every overload of every intrinsic compiles, or the backend
    refuses it (test_intrinsics.py checks GLSL 330 the same way).  One shader per stage; on
    a failure, one per intrinsic says which."""
    from cgpy.ir.nodes import Stage
    from cgpy.stdlib.table import INTRINSICS

    vulkan = target == "glsl-vulkan"
    failures, refused = [], []
    for stage in (Stage.VERTEX, Stage.FRAGMENT):
        names = [n for n, info in INTRINSICS.items() if stage in info.stages]
        text, no = _spelling_program(target, names, stage.value)
        refused.extend(no)
        if glslang_errors(text, stage.value, vulkan):
            for name in names:
                errors = glslang_errors(_spelling_program(target, [name], stage.value)[0],
                                        stage.value, vulkan)  # fmt: skip
                if errors:
                    failures.append(f"{name} ({stage.value}):\n{errors[:800]}")
            assert failures, "the shader of all intrinsics fails, none alone does"
    assert not failures, "\n".join(failures)
    if target == "glsl-compat":  # GLSL 1.20 lacks texel fetches, sizes and offsets
        names = {r.split()[1].split("(")[0] for r in refused}
        assert {"tex2Dfetch", "tex2Dsize", "texRECT", "frexp"} <= names
        assert "float4 tex2D(sampler2D, float2)" not in refused
        assert not names & {"trunc", "modf", "fmod", "sinh", "isnan", "ldexp"}, names
    elif target == "glsl-es":  # ES 3.00 lacks 1D and buffer textures only
        assert {r.split()[1][:5] for r in refused} == {"tex1D", "texBU"}, refused
    else:
        assert not refused, refused


# ----------------------------------------------------------------------------- the command line


def test_cgpy_compile_target_option(capsys, tmp_path):
    from cgpy.cli.main import main

    src = str(LAB / "task5_wood_fragment.cg")
    for target in GL_TARGETS:
        assert main(["compile", src, "--target", target]) == 0
        out = capsys.readouterr().out
        assert out == cgpy.compile(src).glsl_output(target).text
        assert out.startswith(get_target(target).version + "\n")
    bad = tmp_path / "lod.cg"
    bad.write_text("uniform sampler2D s;\nfloat4 main(float4 u : TEXCOORD0) : COLOR"
                   " { return tex2Dlod(s, u); }\n")  # fmt: skip
    assert main(["compile", str(bad), "--target", "glsl-compat"]) == 1
    err = capsys.readouterr().err
    assert f"{bad}:2:52: error E2901" in err and "tex2Dlod(s, u)" in err and "^~~~" in err
    with pytest.raises(SystemExit) as info:
        main(["compile", src, "--target", "glsl-2"])
    assert info.value.code == 2


def test_a_varying_without_a_location_is_a_located_error() -> None:
    # found by the fuzz slice: TEXCOORD8 as a fragment input has no location in glsl-vulkan
    import cgpy as _cgpy
    from cgpy.core.diagnostics import CgError as _CgError

    src = "float4 main(float4 t : TEXCOORD8) : COLOR { return t; }\n"
    prog = _cgpy.compile(src, stage="fragment")
    assert "void main()" in prog.glsl  # the default target has a slot for it
    try:
        prog.glsl_output("glsl-vulkan")
    except _CgError as e:
        (d,) = e.diagnostics
        assert d.code == "E2901" and "TEXCOORD8" in d.message and d.span is not None
    else:
        raise AssertionError("glsl-vulkan wrote a location for TEXCOORD8")
