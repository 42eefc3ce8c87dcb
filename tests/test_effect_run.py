"""``cgpy run EFFECT.cgfx``: techniques, passes and their render states, on both backends.

The example effect (``examples/effects/toon_outline.cgfx``: three passes, culling, blending,
a depth mask, SAS matrices, a ResourceName texture) must draw alike on the GPU and the NumPy
backend; small effects written here check each rule of ``cgpy.runtime.host.effect``: the
technique chosen, the states each pass applies (and the ones it ignores, with one warning
each), uniform defaults and overrides, textures, and every error located in the effect.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from cgpy.api import compile_effect
from cgpy.cli.main import main
from cgpy.runtime.host.effect import plan_effect
from cgpy.runtime.host.render_state import BlendFactor, CompareFunc, Face, RenderState

ROOT = Path(__file__).resolve().parent.parent
TOON = ROOT / "examples" / "effects" / "toon_outline.cgfx"
WOOD = ROOT / "examples" / "textures" / "wood.png"

PROGRAMS = """
float4x4 WVP : WorldViewProjection;
float4 Tint = { 1, 0.5, 0.25, 0.5 };
float Scale = 1;

float4 vmain(float4 p : POSITION, uniform float4x4 m, uniform float s) : POSITION
{
    return mul(m, float4(p.xyz * s, 1));
}

float4 fmain(uniform float4 c) : COLOR { return c; }
"""
#: the line an effect's body starts on (after PROGRAMS)
BODY = PROGRAMS.count("\n") + 1
#: ``$PASS`` in an effect's body: both programs of a plain pass
PASS = (
    "VertexProgram = compile glslv vmain(WVP, Scale); FragmentProgram = compile glslf fmain(Tint);"
)


def _effect(tmp_path: Path, body: str, name: str = "e.cgfx") -> Path:
    path = tmp_path / name
    path.write_text(PROGRAMS + body.replace("$PASS", PASS))
    return path


def _run(capsys, *argv: str) -> tuple[int, str]:
    code = main(["run", *argv])
    captured = capsys.readouterr()
    return code, captured.out + captured.err


def _image(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path)).astype(int)


@pytest.mark.gl
def test_the_example_draws_alike_on_both_backends(capsys, tmp_path, gl_context):
    images = {}
    for backend in ("gpu", "numpy"):
        out = tmp_path / f"{backend}.png"
        code, text = _run(capsys, str(TOON), "--size", "160x120", "--rotate-y", "30",
                          "--rotate-x", "20", "--backend", backend, "-o", str(out))  # fmt: skip
        assert code == 0, text
        images[backend] = _image(out)
    d = np.abs(images["gpu"] - images["numpy"])
    assert (d > 1).any(axis=-1).mean() <= 0.001
    # the three passes are all there: the outline's dark rim and the blue glow
    gpu = images["gpu"]
    assert (gpu[..., :3].sum(axis=-1) < 100).sum() > 100, "no outline"
    assert (gpu[..., 2] > gpu[..., 0] + 40).sum() > 20, "no rim glow"


def test_each_pass_adds_what_its_states_say(tmp_path, capsys):
    """Pass 2 blends additively over pass 1 where depth is equal; removing it changes that."""
    one = _effect(tmp_path, "technique T { pass { $PASS } }", "one.cgfx")
    two = _effect(tmp_path, """technique T {
        pass { $PASS }
        pass { $PASS DepthFunc = LEqual; BlendEnable = true; BlendFunc = int2(One, One); }
    }""", "two.cgfx")  # fmt: skip
    images = []
    for effect in (one, two):
        out = tmp_path / f"{effect.stem}.png"
        code, text = _run(capsys, str(effect), "--size", "48x48", "--backend", "numpy", "-o",
                          str(out))  # fmt: skip
        assert code == 0, text
        images.append(_image(out))
    lone, both = images
    inside = (lone[..., :3] != lone[0, 0, :3]).any(axis=-1)
    assert inside.sum() > 100
    # (1, 0.5, 0.25) once, then twice added: (255, 255, 128) where the pass overlaps
    assert (lone[inside][:, :3] == [255, 128, 64]).all()
    assert (both[inside][:, :3] == [255, 255, 128]).all()


def test_pass_states_and_the_reset_between_passes(tmp_path):
    path = _effect(tmp_path, """technique T {
        pass a { $PASS BlendEnable = true; BlendFuncSeparate = int4(SrcAlpha, OneMinusSrcAlpha, One,
                 Zero); DepthFunc = Greater; CullFaceEnable = true; CullFace = Front;
                 StencilFuncSeparate = int4(Back, Equal, 3, 255); AlphaTestEnable = true;
                 AlphaFunc = float2(GEqual, 0.5); ColorMask = bool4(true, false, true, true);
                 DepthTestEnable = true; }
        pass b { $PASS CullFaceEnable = true; }
        pass c { $PASS }
    }""")  # fmt: skip
    plan = plan_effect(compile_effect(path))
    a, b, c = (p.state for p in plan.passes)
    assert a.blend and a.blend_src_rgb is BlendFactor.SRC_ALPHA
    assert a.blend_dst_rgb is BlendFactor.ONE_MINUS_SRC_ALPHA
    assert (a.blend_src_alpha, a.blend_dst_alpha) == (BlendFactor.ONE, BlendFactor.ZERO)
    assert a.depth_func is CompareFunc.GREATER and a.cull_face and a.cull_mode is Face.FRONT
    assert a.stencil_back.func is CompareFunc.EQUAL and a.stencil_back.ref == 3
    assert a.stencil_front.func is CompareFunc.ALWAYS
    assert a.alpha_test and a.alpha_func is CompareFunc.GEQUAL and a.alpha_ref == 0.5
    assert a.color_mask == (True, False, True, True)
    # cgResetPassState put pass a's states back at GL's initial values (the depth test off,
    # though the host had it on); states no pass set keep the host's
    assert b == RenderState(depth_test=False, cull_face=True)
    assert c == RenderState(depth_test=False)
    assert plan_effect(compile_effect(path)).passes[0].state.depth_test


def test_first_valid_technique_and_named_ones(tmp_path, capsys):
    path = _effect(tmp_path, """
        technique old { pass { VertexProgram = compile vp40 vmain(WVP, Scale);
                               FragmentProgram = compile fp40 fmain(Tint); } }
        technique plain { pass { $PASS } }
        technique added { pass { $PASS BlendEnable = true; BlendFunc = int2(One, One); } }
    """)  # fmt: skip
    assert plan_effect(compile_effect(path)).technique.name == "plain"
    assert plan_effect(compile_effect(path), "added").technique.name == "added"
    out = tmp_path / "x.png"
    code, text = _run(capsys, str(path), "--technique", "nosuch", "--backend", "numpy",
                      "-o", str(out))  # fmt: skip
    assert code == 1 and "E3724" in text and "old, plain, added" in text
    code, text = _run(capsys, str(path), "--technique", "old", "--backend", "numpy",
                      "-o", str(out))  # fmt: skip
    assert code == 1 and "E3725" in text and "fp40" in text
    assert not out.exists()


def test_no_valid_technique_is_located(tmp_path, capsys):
    path = _effect(
        tmp_path,
        """technique old {
        pass { VertexProgram = compile vp40 vmain(WVP, Scale);
               FragmentProgram = compile fp40 fmain(Tint); } }""",
    )
    out = tmp_path / "x.png"
    code, text = _run(capsys, str(path), "--backend", "numpy", "-o", str(out))
    assert code == 1 and "E3725" in text and "no technique validates" in text
    assert f"e.cgfx:{BODY}:" in text, text
    assert "^" in text and not out.exists() and "Traceback" not in text


def test_ignored_states_warn_once_each(tmp_path, capsys):
    path = _effect(tmp_path, """technique T {
        pass { $PASS LightingEnable = true; FogEnable = false; LineWidth = 2; }
        pass { $PASS LightingEnable = false; DepthFunc = LEqual; }
    }""")  # fmt: skip
    out = tmp_path / "x.png"
    code, text = _run(capsys, str(path), "--size", "16x16", "--backend", "numpy", "-o",
                      str(out))  # fmt: skip
    assert code == 0, text
    assert text.count("W3720") == 2  # LightingEnable once, FogEnable once
    assert text.count("W3721") == 1 and "LineWidth" in text


def test_uniform_defaults_and_overrides_by_name(tmp_path, capsys):
    path = _effect(tmp_path, "technique T { pass { $PASS } }")
    results = []
    for extra in ([], ["--uniform", "Tint=0,1,0,1"], ["--uniform", "c=0,0,1,1"]):
        out = tmp_path / f"u{len(results)}.png"
        code, text = _run(capsys, str(path), "--size", "32x32", "--backend", "numpy",
                          *extra, "-o", str(out))  # fmt: skip
        assert code == 0, text
        img = _image(out)
        results.append(tuple(img[16, 16, :3]))
    assert results == [(255, 128, 64), (0, 255, 0), (0, 0, 255)]
    code, text = _run(capsys, str(path), "--backend", "numpy", "--uniform", "Nope=1",
                      "-o", str(tmp_path / "n.png"))  # fmt: skip
    assert code == 1 and "E3020" in text


def test_an_argument_expression_is_evaluated(tmp_path, capsys):
    path = _effect(
        tmp_path,
        """technique T { pass {
        VertexProgram = compile glslv vmain(WVP, Scale * 0.5);
        FragmentProgram = compile glslf fmain(float4(Tint.zyx * 2, 1)); } }""",
    )
    plan = plan_effect(compile_effect(path))
    from cgpy.runtime.host.animation import Frame
    from cgpy.runtime.host.scene import Scene
    from cgpy.runtime.host.state import Camera

    b = plan.bindings(0, Scene(size=(8, 8)), Frame(0, Camera(), {}), {"Scale": (3.0,)})
    values = {u.var.cg_name: u.value.tolist() for u in b.uniforms}
    assert values["s"] == [1.5] and values["c"] == [0.5, 1.0, 2.0, 1.0]


def test_a_bad_argument_is_located(tmp_path, capsys):
    path = _effect(
        tmp_path,
        """technique T { pass {
        VertexProgram = compile glslv vmain(WVP, float2(Scale, 1));
        FragmentProgram = compile glslf fmain(Tint); } }""",
    )
    code, text = _run(capsys, str(path), "--backend", "numpy", "-o", str(tmp_path / "x.png"))
    assert code == 1 and "E3722" in text and f"e.cgfx:{BODY + 1}:" in text and "^" in text


def test_a_bad_state_value_is_located(tmp_path, capsys):
    path = _effect(tmp_path, "technique T { pass { $PASS\n PolygonMode = int2(Front, Line); } }")
    code, text = _run(capsys, str(path), "--backend", "numpy", "-o", str(tmp_path / "x.png"))
    assert code == 1 and "E3727" in text and f"e.cgfx:{BODY + 1}:" in text


def test_line_mode_needs_the_gpu(tmp_path, capsys):
    line = "PolygonMode = int2(FrontAndBack, Line);"
    path = _effect(tmp_path, "technique T { pass { $PASS " + line + " } }")
    code, text = _run(capsys, str(path), "--backend", "numpy", "-o", str(tmp_path / "x.png"))
    assert code == 1 and "E3720" in text and not (tmp_path / "x.png").exists()


TEXTURED = """
texture Pic < string ResourceName = "$RESOURCE"; >;
sampler2D PicSampler = sampler_state { Texture = <Pic>; MinFilter = Nearest; MagFilter = Nearest;
                                       WrapS = ClampToEdge; WrapT = ClampToEdge; };
float4 tfmain(float2 uv : TEXCOORD0, uniform sampler2D s) : COLOR { return tex2D(s, uv); }
void tvmain(float4 p : POSITION, float2 uv : TEXCOORD0, uniform float4x4 m,
            out float4 h : POSITION, out float2 o : TEXCOORD0) { h = mul(m, p); o = uv; }
technique T { pass { VertexProgram = compile glslv tvmain(WVP);
                     FragmentProgram = compile glslf tfmain(PicSampler); } }
"""


def test_textures_from_resource_names(tmp_path, capsys):
    red = tmp_path / "pics" / "red.tga"
    red.parent.mkdir()
    Image.new("RGB", (4, 4), (255, 0, 0)).save(red)
    path = _effect(tmp_path, TEXTURED.replace("$RESOURCE", "pics/red.tga"))
    plan = plan_effect(compile_effect(path))
    from cgpy.runtime.host.animation import Frame
    from cgpy.runtime.host.scene import Scene
    from cgpy.runtime.host.state import Camera

    b = plan.bindings(0, Scene(size=(8, 8)), Frame(0, Camera(), {}), {})
    spec = b.samplers[0].texture
    assert spec is not None and Path(spec.paths[0]) == red.resolve()
    assert (spec.filter, spec.wrap) == ("nearest", "clamp")
    out = tmp_path / "t.png"
    args = [str(path), "--size", "32x32", "--mesh", "quad", "--eye", "0,0,1.2", "--backend",
            "numpy", "-o", str(out)]  # fmt: skip
    code, text = _run(capsys, *args)
    assert code == 0, text
    assert tuple(_image(out)[16, 16, :3]) == (255, 0, 0)
    green = tmp_path / "green.png"
    Image.new("RGB", (4, 4), (0, 255, 0)).save(green)
    code, text = _run(capsys, *args, "--texture", f"Pic={green}")
    assert code == 0, text
    assert tuple(_image(out)[16, 16, :3]) == (0, 255, 0)


def test_a_missing_resource_is_located(tmp_path, capsys):
    path = _effect(tmp_path, TEXTURED.replace("$RESOURCE", "gone.png"))
    out = tmp_path / "t.png"
    code, text = _run(capsys, str(path), "--backend", "numpy", "-o", str(out))
    assert code == 1 and "E3723" in text and "gone.png" in text and f"e.cgfx:{BODY + 1}:" in text
    assert not out.exists()


def test_technique_needs_an_effect(tmp_path, capsys):
    code, text = _run(capsys, "v.cg", "f.cg", "--technique", "T")
    assert code == 2 and "--technique" in text


def test_an_argument_calling_an_effect_function(tmp_path, capsys):
    """A "dependent uniform" (toolkit's cgfx_boxfilter): the effect's own function, run by the
    NumPy backend over the parameters."""
    path = _effect(
        tmp_path,
        """
        float Width;
        float half_scale() { return Scale * 0.5 + Width; }
        float4 tinted() { return Tint.wzyx * float4(1, 2, 3, 4); }
        technique T { pass {
            VertexProgram = compile glslv vmain(WVP, half_scale());
            FragmentProgram = compile glslf fmain(tinted()); } }""",
    )
    plan = plan_effect(compile_effect(path))
    from cgpy.runtime.host.animation import Frame
    from cgpy.runtime.host.scene import Scene
    from cgpy.runtime.host.state import Camera

    frame = Frame(0, Camera(), {})
    b = plan.bindings(0, Scene(size=(8, 8)), frame, {"Scale": (3.0,), "Width": (0.25,)})
    values = {u.var.cg_name: u.value.tolist() for u in b.uniforms}
    assert values["s"] == [1.75] and values["c"] == [0.5, 0.5, 1.5, 4.0]
    code, text = _run(capsys, str(path), "--backend", "numpy", "-o", str(tmp_path / "x.png"))
    assert code == 1 and "E3722" in text and "'Width', which has no value" in text
    assert f"e.cgfx:{BODY + 5}:" in text


def test_one_face_s_polygon_mode_is_fine_where_both_faces_have_it(tmp_path):
    """``PolygonMode = int2(Front, Fill)``, as FX Composer-era effects reset it: the back face
    is filled already, so both are; a front face drawn as lines alone is E3727 (above)."""
    path = _effect(tmp_path, "technique T { pass { $PASS PolygonMode = int2(Front, Fill); } }")
    (p,) = plan_effect(compile_effect(path)).passes
    assert p.state.polygon_mode.name == "FILL"


FRAGMENT_ONLY = """
float4 tint(float2 uv : TEXCOORD0, float4 c : COLOR0, float4 t3 : TEXCOORD3) : COLOR
{
    return float4(frac(uv * 4), 0.25, 1) * c + t3;
}
technique T { pass { FragmentProgram = compile arbfp1 tint(); } }
"""


def test_a_pass_without_a_vertex_program_gets_the_fixed_function_stage(tmp_path, capsys):
    """OpenGL's fixed-function vertex stage: the teapot's position through the modelview and
    projection, its texture coordinate through the texture matrix, the current colour
    (1, 1, 1, 1) and texture coordinate (0, 0, 0, 1) where the host sends none."""
    path = tmp_path / "f.cgfx"
    path.write_text(FRAGMENT_ONLY)
    out = tmp_path / "f.png"
    code, text = _run(capsys, str(path), "--size", "48x48", "--backend", "numpy", "-o", str(out))
    assert code == 0, text
    image = _image(out)
    inside = (image[..., :3] != image[0, 0, :3]).any(axis=-1)
    assert inside.sum() > 300  # the teapot, where the plain pass draws it
    # colour (1, 1, 1, 1) times the pattern, plus TEXCOORD3's (0, 0, 0, 1): blue 0.25 everywhere
    assert (image[inside][:, 2] == 64).all()
    assert len(np.unique(image[inside][:, 0])) > 10  # uv varies over the surface
    from cgpy.runtime.host.fixed_function import fixed_function_source

    source = fixed_function_source({"TEXCOORD0", "COLOR0", "TEXCOORD3"})
    assert "mul(mvp, position)" in source and "mul(texture0, t0)" in source


def test_every_fragment_failing_the_depth_test_draws_nothing(tmp_path, capsys):
    """The second pass draws where the first did, with the default LESS: no fragment passes
    (the NumPy runner used to fail on the empty set)."""
    path = _effect(tmp_path, "technique T { pass { $PASS } pass { $PASS } }")
    out = tmp_path / "x.png"
    code, text = _run(capsys, str(path), "--size", "32x32", "--backend", "numpy", "-o", str(out))
    assert code == 0, text
    inside = (_image(out)[..., :3] != _image(out)[0, 0, :3]).any(axis=-1)
    assert inside.sum() > 50
