"""Interfaces, structs that implement them and member functions (Cg 2.0 spec; the User's
Manual's "Interfaces"), as cgc 3.1 reads them.

What each case expects comes from cgc (its output on the same program, recorded in the
comments) or from the manual: members named bare inside member functions, writes to them that
last, implementation checks (C1303), interface values whose struct is unknown (C1306).  The
programs run on the NumPy backend, which checks values, not just acceptance.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import cgpy
from cgpy.core.diagnostics import CgError

LIGHTS = """
interface Light {
  float3 illuminate(float3 P, out float3 L);
  float3 color(void);
};
struct SpotLight : Light {
  float3 Plight, Clight;
  float3 color(void) { return Clight; }
  float3 illuminate(float3 P, out float3 L) { L = normalize(Plight - P); return 2 * color(); }
};
struct Sun : Light {
  float3 dir;
  float3 color(void) { return float3(1, 0.5, 0.25); }
  float3 illuminate(float3 P, out float3 L) { L = dir; return color(); }
};
"""


def _errors(src: str, **kw) -> list[tuple[str, int]]:
    with pytest.raises(CgError) as e:
        cgpy.compile(src, stage="fragment", **kw)
    return [(d.code, d.span.line if d.span else 0) for d in e.value.diagnostics
            if d.severity.value == "error"]  # fmt: skip


def _fragment(p: cgpy.CompiledProgram, uniforms: dict, inputs: dict | None = None) -> np.ndarray:
    """The fragment program's COLOR for one fragment, run by the NumPy backend."""
    from cgpy.backends.numpy.backend import load

    lanes = {k: np.asarray([v], dtype=np.float32) for k, v in (inputs or {}).items()}
    out = load(p.ir).run_fragment(lanes, uniforms)
    return np.asarray(out["COLOR0"], dtype=np.float64)[0]


def test_member_functions_lower_to_plain_functions():
    src = LIGHTS + """
float4 main(float3 P : TEXCOORD0, uniform SpotLight spot, uniform Sun sun) : COLOR {
  float3 L1, L2;
  return float4(spot.illuminate(P, L1) + sun.illuminate(P, L2) + L1 + L2, 1);
}"""
    p = cgpy.compile(src, stage="fragment")
    glsl = p.glsl
    assert "SpotLight_illuminate(" in glsl and "Sun_color(" in glsl
    # members of the struct are read through the hidden first parameter
    assert "cg_this.Clight" in glsl
    names = sorted(v.cg_name for v in p.parameters if v.variability.value == "uniform")
    assert names == ["spot.Clight", "spot.Plight", "sun.dir"]


def test_a_member_write_lasts_and_members_hide_globals():
    # cgc: `this4._k1 = _a1._k1 + x; ret = vec4(this4._k1, this4._k1, _a1._k1, 1)`: the
    # member k (not the global k = 5) is read and written, and b keeps the write
    src = """
float k = 5;
struct Acc {
  float k;
  float bump(float x) { k = k + x; return k; }
};
float4 main(uniform Acc a, uniform float x) : COLOR {
  Acc b = a;
  float r = b.bump(x);
  return float4(r, b.k, a.k, k);
}"""
    p = cgpy.compile(src, stage="fragment")
    assert "inout Acc" in p.glsl
    color = _fragment(p, {"a.k": 0.25, "x": 0.5, "k": 5.0})
    assert np.allclose(color, [0.75, 0.75, 0.25, 5.0])


def test_a_member_function_that_writes_nothing_takes_its_struct_by_value():
    src = """
struct S { float a; float twice() { return 2 * a; } };
S make(float v) { S s; s.a = v; return s; }
float4 main(uniform float v) : COLOR { return make(v).twice(); }"""
    p = cgpy.compile(src, stage="fragment")
    assert "float S_twice(S cg_this)" in p.glsl


def test_a_member_function_that_writes_called_on_a_value_writes_a_copy():
    # cgc: `_ret_0 = vec4(this14._a, this9._a, this9._a, 3.0)`: make(v).bump() is v + 1,
    # the variable t keeps its bump, make(2).bump() is 3
    src = """
struct S { float a; float bump() { a += 1; return a; } };
S mk(float v) { S s; s.a = v; return s; }
float4 main(uniform float v) : COLOR {
  S t = mk(v);
  float r = t.bump();
  return float4(mk(v).bump(), r, t.a, mk(2).bump());
}"""
    p = cgpy.compile(src, stage="fragment")
    assert np.allclose(_fragment(p, {"v": 0.25}), [1.25, 1.25, 1.25, 3.0])


def test_a_struct_passed_for_an_interface_gets_its_own_copy_of_the_function():
    src = LIGHTS + """
float3 shade(Light light, float3 P) { float3 L; return light.illuminate(P, L) * L.x; }
float4 main(float3 P : TEXCOORD0, uniform SpotLight spot, uniform Sun sun) : COLOR {
  return float4(shade(spot, P) + shade(sun, P), 1);
}"""
    glsl = cgpy.compile(src, stage="fragment").glsl
    assert "vec3 shade(SpotLight light" in glsl and "vec3 shade_Sun(Sun light" in glsl


def test_an_interface_uniform_is_bound_to_a_struct_at_compile_time():
    src = LIGHTS + """
float4 main(float3 P : TEXCOORD0, uniform Light light) : COLOR {
  float3 L;
  return float4(light.illuminate(P, L), 1);
}"""
    # cgc: "error C1306: cannot determine type of interface variable" on the call's line
    assert _errors(src) == [("E1401", 19)]
    p = cgpy.compile(src, stage="fragment", interfaces={"light": "Sun"})
    assert [v.cg_name for v in p.parameters if v.variability.value == "uniform"] == ["light.dir"]
    assert _errors(src, interfaces={"light": "Light"})[0][0] == "E1405"


def test_an_unused_unbound_interface_uniform_is_left_out():
    # cgc compiles it and declares only the other uniform
    src = """
interface I { float f(); };
struct S : I { float a; float f() { return a; } };
I g;
float4 main(uniform I i, uniform float k) : COLOR { return k; }"""
    p = cgpy.compile(src, stage="fragment")
    assert [v.cg_name for v in p.parameters if v.variability.value == "uniform"] == ["k"]
    # reflected as bound to nothing (the unused global is not the program's)
    assert [(b.name, b.bound) for b in p.ir.interface_bindings] == [("i", None)]


def test_an_unused_local_of_interface_type_is_left_out():
    # cgc compiles it
    src = """
interface I { float f(); };
float4 main(uniform float k) : COLOR { I x; return k; }"""
    assert "I x" not in cgpy.compile(src, stage="fragment").glsl


def test_a_local_of_interface_type_takes_its_initial_value_s_struct():
    # cgc folds it to `_s1._a + 2.0 + _k1`
    src = """
interface I { float f(); };
struct S : I { float a; float f() { return a; } };
struct T : I { float f() { return 2; } };
float4 main(uniform S s, uniform float k) : COLOR {
  I x = s; T t; I y = t; return x.f() + y.f() + k;
}"""
    glsl = cgpy.compile(src, stage="fragment").glsl
    assert "S_f(x)" in glsl and "T_f(y)" in glsl


@pytest.mark.parametrize(
    "src, expected",
    [
        # cgc: f.cg(2) : error C1303: function "g" of interface "I" not implemented
        ("interface I { float f(float x); float g(); };\n"
         "struct S : I { float a; float f(float x) { return a * x; } };\n"
         "float4 main(uniform S s) : COLOR { return s.f(2); }", [("E1400", 2)]),
        # the same name with other parameter types does not implement it either
        ("interface I { float f(float x); };\n"
         "struct S : I { float f(float2 x) { return x.x; } };\n"
         "float4 main(uniform S s) : COLOR { return s.f(2); }", [("E1400", 2)]),
        # cgc: error C1009: "g" is not member of struct "S"
        ("struct S { float a; float f(float x) { return a * x; } };\n"
         "float4 main(uniform S s) : COLOR { return s.g(2); }", [("E1402", 2)]),
        # cgc: error C1008: undefined variable "color" (a member function declared later)
        ("struct S { float3 c;\n float3 get() { return color(); }\n"
         " float3 color() { return c; } };\n"
         "float4 main(uniform S s) : COLOR { return s.get().xyzz; }", [("E1023", 2)]),
        ("struct T { float a; };\nstruct S : T { float b; };\n"
         "float4 main(uniform S s) : COLOR { return s.b; }", [("E1403", 2)]),
        # cgc: error C1302: struct "S" interface specification "float4" is not an interface
        # (and so for sampler2D, half, GLSL's vec4; cgpy's parser took none of them: E0013)
        ("struct S : float4 { float b; };\n"
         "float4 main(uniform S s) : COLOR { return s.b; }", [("E1403", 1)]),
        ("struct S : sampler2D { float b; };\n"
         "float4 main(uniform S s) : COLOR { return s.b; }", [("E1403", 1)]),
        ("float4 main(uniform float x) : COLOR { return x.f(); }", [("E1404", 1)]),
        # cgc: syntax error, unexpected reserved word "this": members are named bare
        ("struct S { float a;\n float f() { return this.a; } };\n"
         "float4 main(uniform S s) : COLOR { return s.f(); }", [("E1001", 2)]),
        # cgc: error C1002: the name "f" is already defined
        ("struct S { float f;\n float f() { return 1; } };\n"
         "float4 main(uniform S s) : COLOR { return s.f; }", [("E1407", 2)]),
        # cgc: error C1102: incompatible type for parameter #1 ("i")
        ("interface I { float f(); };\nstruct S : I { float f() { return 1; } };\n"
         "float g(I i) { return i.f(); }\n"
         "float4 main() : COLOR { return g(1.0); }", [("E1024", 4)]),
        # cgc: C1306 where the method is called before a struct is assigned (the manual)
        ("interface I { float f(); };\nstruct S : I { float f() { return 1; } };\n"
         "float4 main() : COLOR {\n  I x; S s;\n  float r = x.f();\n  x = s;\n  return r;\n}",
         [("E1401", 5)]),
        # a struct that does not implement the interface passed for it (cgc: C1102)
        ("interface I { float f(); };\nstruct S { float f() { return 1; } };\n"
         "float g(I i) { return i.f(); }\n"
         "float4 main(uniform S s) : COLOR { return g(s); }", [("E1024", 4)]),
    ],
    ids=["missing", "other-signature", "no-method", "declared-later", "not-interface",
         "builtin-type", "sampler-type",
         "not-struct", "no-this", "member-name", "no-instance", "called-before-assigned",
         "not-implementing"],
)  # fmt: skip
def test_errors_as_cgc_gives_them(src: str, expected: list[tuple[str, int]]):
    assert _errors(src) == expected


def test_a_local_of_interface_type_holds_the_struct_assigned_to_it():
    # the User's Manual's example; cgc compiles it to the SpotLight's colour
    src = """
interface Light { float3 color(void); };
struct SpotLight : Light { float3 Clight; float3 color(void) { return Clight; } };
float4 main(uniform SpotLight s) : COLOR {
  Light mylight;
  SpotLight spot = s;
  mylight = spot;
  return float4(mylight.color(), 1);
}"""
    p = cgpy.compile(src, stage="fragment")
    assert np.allclose(_fragment(p, {"s.Clight": (0.25, 0.5, 0.75)}), [0.25, 0.5, 0.75, 1])


def test_interface_is_a_reserved_word():
    # cgc: syntax error, unexpected reserved word "interface"
    assert _errors("float interface = 1;\nfloat4 main() : COLOR { return 1; }")[0] == ("E0013", 1)


@pytest.mark.parametrize(
    "head",
    [
        "struct S : I { float4 c; float4 f() { return c; } };",  # I declared nowhere
        "float I;\nstruct S : I { float4 c; float4 f() { return c; } };",  # a variable's name
    ],
    ids=["declared-nowhere", "a-variable"],
)
def test_a_colon_name_that_is_no_type_is_an_old_connector(head: str):
    """cgc 3.1 (glslf): ``warning C7017: use of connectors such as 'I' is deprecated`` at the
    struct's line, and the program compiles, the struct a plain one with its member function."""
    src = head + "\nfloat4 main(uniform S s) : COLOR { return s.f() * 2; }"
    p = cgpy.compile(src, stage="fragment", name="conn.cg")
    (w,) = p.diagnostics
    line = head.count("\n") + 1
    assert (w.code, w.span.line, w.span.col) == ("W1400", line, 12)
    assert "'I'" in w.message and "C7017" in w.message
    assert f"conn.cg:{line}:12: warning W1400" in p.render_diagnostics()
    assert "^" in p.render_diagnostics()
    assert np.allclose(_fragment(p, {"s.c": (0.25, 0.5, 0.125, 1)}), [0.5, 1, 0.25, 2])


def test_each_struct_naming_an_old_connector_is_warned_about():
    # cgc: C7017 twice, one per struct, and the program compiles
    src = ("struct S : I { float4 c; };\nstruct T : I { float4 d; };\n"
           "float4 main(uniform S s, uniform T t) : COLOR { return s.c + t.d; }")  # fmt: skip
    p = cgpy.compile(src, stage="fragment")
    assert [(d.code, d.span.line) for d in p.diagnostics] == [("W1400", 1), ("W1400", 2)]


INSTANCES = """
interface Layer { float4 evaluate(float2 uv); };
struct Constant : Layer { float4 c; float4 evaluate(float2 uv) { return c; } };
struct Ramp : Layer { float s; float4 evaluate(float2 uv) { return float4(uv * s, 0, 1); } };
Constant red = { float4(1, 0, 0, 1) };
Ramp ramp = { 0.5 };
Layer layers[];
float4 main(float2 uv : TEXCOORD0) : COLOR {
  float4 sum = 0;
  for (int i = 0; i < layers.length; i++) sum += layers[i].evaluate(uv);
  return sum + layers[1].evaluate(uv);
}
"""


def test_an_interface_array_connected_to_instances_dispatches_by_index():
    p = cgpy.compile(INSTANCES, stage="fragment", interfaces={"layers": ["red", "ramp", "red"]})
    glsl = p.glsl
    assert "vec4 layers_evaluate(int which, vec2 uv)" in glsl
    color = _fragment(p, {"red.c": (1.0, 0.0, 0.0, 1.0), "ramp.s": 0.5}, {"TEXCOORD0": (0.5, 1.0)})
    # red + ramp + red, then layers[1] (ramp) again: (2, 0, 0, 2) + 2 * (0.25, 0.5, 0, 1)
    assert np.allclose(color, [2.5, 1.0, 0.0, 4.0])


def test_an_unconnected_interface_array_has_no_element():
    # cgc: "inst.cg(11) : error C1306" for layers[1]; without that call it compiles, the
    # loop over no element giving float4(0)
    assert _errors(INSTANCES) == [("E1401", 11)]
    src = INSTANCES.replace("return sum + layers[1].evaluate(uv);", "return sum;")
    p = cgpy.compile(src, stage="fragment")
    assert np.allclose(_fragment(p, {}, {"TEXCOORD0": (0.5, 1.0)}), 0)
    assert _errors(INSTANCES, interfaces={"layers": ["red", "nothing"]})[0][0] == "E1405"


def test_layers_cgfx_connects_its_layers_from_the_annotation():
    path = LAYERS
    if not path.is_file():
        pytest.skip(f"{path} is not installed (nvidia-cg-doc)")
    from cgpy.api import compile_effect

    effect = compile_effect(path)
    valid = sorted(t.name for t in effect.effect.techniques if t.valid)
    assert valid == ["RenderLayers_arb", "RenderLayers_glsl"]  # as cgValidateTechnique on Mesa
    program = next(p for (e, _), p in effect.programs.items() if e == "RenderLayers")
    [binding] = program.ir.interface_bindings
    assert (binding.name, binding.interface, binding.bound[0]) == (
        "layers", "Layer[]", "thickYellowLayer")  # fmt: skip
    vertex = next(p for (e, _), p in effect.programs.items() if e == "RollTorus")
    assert vertex.ir.interface_bindings == []  # it does not use the layers
    # six layers, in the annotation's order: the first is thickYellowLayer's ConstantLayer
    assert "ConstantLayer_evaluate(thickYellowLayer" in program.glsl
    assert program.glsl.count("if (which == ") == 5


def test_cli_binds_an_interface_uniform(tmp_path, capsys):
    from cgpy.cli.main import main

    path = tmp_path / "light.cg"
    path.write_text(LIGHTS + """
float4 main(float3 P : TEXCOORD0, uniform Light light) : COLOR {
  float3 L;
  return float4(light.illuminate(P, L), 1);
}""")
    assert main(["inspect", str(path), "--stage", "fragment", "--interface", "light=Sun"]) == 0
    out = capsys.readouterr().out
    assert "light.dir" in out and "light  Light  -> Sun" in out
    assert main(["inspect", str(path), "--stage", "fragment", "--json", "--interface",
                 "light=Sun"]) == 0  # fmt: skip
    import json

    info = json.loads(capsys.readouterr().out)
    assert info["interfaces"] == [{"name": "light", "interface": "Light", "bound": "Sun"}]
    assert main(["compile", str(path), "--stage", "fragment"]) != 0
    assert "E1401" in capsys.readouterr().err


SHADED_VERTEX = """
void main(float4 p : POSITION, float3 n : NORMAL, uniform float4x4 mvp : state.matrix.mvp,
          out float4 o : POSITION, out float3 N : TEXCOORD0) { o = mul(mvp, p); N = n; }
"""
SHADED_FRAGMENT = LIGHTS + """
float4 main(float3 N : TEXCOORD0, uniform Light light) : COLOR {
  float3 L;
  return float4(light.illuminate(N, L), 1);
}"""


def _pair(tmp_path: Path) -> tuple[str, str]:
    v, f = tmp_path / "v.cg", tmp_path / "f.cg"
    v.write_text(SHADED_VERTEX)
    f.write_text(SHADED_FRAGMENT)
    return str(v), str(f)


def test_run_binds_an_interface_uniform(tmp_path, capsys):
    """``cgpy run V F --interface light=...``: the binding ``cgpy compile`` takes, in every
    program of the pair; each struct draws its own colour."""
    from cgpy.cli.main import main

    v, f = _pair(tmp_path)
    common = [v, f, "--mesh", "quad", "--backend", "numpy", "--size", "16x16"]
    out = tmp_path / "sun.png"
    assert main(["run", *common, "--interface", "light=Sun", "-o", str(out)]) == 0
    # Sun's colour (1, 0.5, 0.25) at the quad's centre, rounded to 8 bits
    assert Image.open(out).convert("RGB").getpixel((8, 8)) == (255, 128, 64)
    out = tmp_path / "spot.png"
    assert main(["run", *common, "--interface", "light=SpotLight", "--uniform",
                 "light.Clight=0.25,0.125,0.5", "-o", str(out)]) == 0  # fmt: skip
    # SpotLight: twice its Clight
    assert Image.open(out).convert("RGB").getpixel((8, 8)) == (128, 64, 255)
    err = capsys.readouterr().err
    assert "W1411" not in err and "error" not in err
    # cgpy debug and cgpy export take the scene options, --interface among them
    assert main(["debug", *common, "--interface", "light=Sun", "--pixel", "8,8"]) == 0
    assert "RGBA8 [255, 128, 64, 255]" in capsys.readouterr().out
    # unbound: cgc's C1306 at the call, as cgpy compile gives it
    assert main(["run", *common, "-o", str(tmp_path / "none.png")]) == 1
    err = capsys.readouterr().err
    assert "f.cg:19:17: error E1401" in err and "Traceback" not in err


def test_an_interface_binding_that_binds_nothing_is_warned_about(tmp_path, capsys):
    """A misspelt --interface name binds nothing: W1411, not silence (the program's own
    binding still applies), in compile, inspect and run; --werror makes it an error."""
    from cgpy.cli.main import main

    v, f = _pair(tmp_path)
    bad = ["--interface", "light=Sun", "--interface", "lihgt=SpotLight"]
    assert main(["compile", f, "--stage", "fragment", *bad]) == 0
    err = capsys.readouterr().err
    assert "warning W1411: --interface lihgt=SpotLight binds nothing" in err
    assert "note: the interface-typed uniforms: light" in err and "light=Sun" not in err
    assert main(["compile", f, "--stage", "fragment", "--werror", *bad]) == 1
    assert "error W1411" in capsys.readouterr().err
    assert main(["inspect", f, "--stage", "fragment", *bad]) == 0
    assert "W1411: --interface lihgt=SpotLight" in capsys.readouterr().err
    out = tmp_path / "o.png"
    assert main(["run", v, f, "--mesh", "quad", "--backend", "numpy", "--size", "8x8", *bad,
                 "-o", str(out)]) == 0  # fmt: skip
    err = capsys.readouterr().err
    # one warning for the pair: 'light' is the fragment program's, bound there
    assert err.count("W1411") == 1 and "lihgt" in err
    assert Image.open(out).convert("RGB").getpixel((4, 4)) == (255, 128, 64)


def test_conform_binds_an_interface_uniform_but_gives_an_oracle_none(tmp_path, capsys):
    from cgpy.cli.main import main

    v, f = _pair(tmp_path)
    args = [v, f, "--mesh", "quad", "--size", "8x8", "--interface", "light=Sun"]
    # the Cg runtime host and cgc take no binding: said, not a C1306 from the oracle
    assert main(["conform", *args, "--oracle", "cg-runtime"]) == 2
    assert "--interface with --oracle" in capsys.readouterr().err


@pytest.mark.gl
def test_conform_draws_a_bound_interface_uniform_on_both_backends(tmp_path, capsys, gl_context):
    from cgpy.cli.main import main

    v, f = _pair(tmp_path)
    out = tmp_path / "out"
    assert main(["conform", v, f, "--mesh", "quad", "--size", "8x8", "--interface",
                 "light=Sun", "-o", str(out)]) == 0  # fmt: skip
    assert Image.open(out / "f.numpy.png").convert("RGB").getpixel((4, 4)) == (255, 128, 64)
    assert Image.open(out / "f.gpu.png").convert("RGB").getpixel((4, 4)) == (255, 128, 64)


@pytest.mark.parametrize("item", ["bad", "x=", "=S", "x=,", " =S"])
@pytest.mark.parametrize("command", ["compile", "run"])
def test_a_malformed_interface_option_is_a_usage_error(tmp_path, capsys, command, item):
    # `x=,` was an internal error (IndexError), `bad` exit 1 without the usage line
    from cgpy.cli.main import main

    v, f = _pair(tmp_path)
    files = [f] if command == "compile" else [v, f]
    with pytest.raises(SystemExit) as e:
        main([command, *files, "--interface", item])
    err = capsys.readouterr().err
    assert e.value.code == 2 and "Traceback" not in err and "internal error" not in err
    assert f"argument --interface: expected NAME=STRUCT[,STRUCT...], got '{item}'" in err


def test_an_effect_is_told_its_interface_option_is_not_applied(capsys):
    from cgpy.cli.main import main

    effect = str(CASES / "options_accepted.cgfx")
    assert main(["compile", effect, "--stage", "fragment", "--interface", "x=S"]) == 0
    err = capsys.readouterr().err
    assert "W1411: --interface x=S is not applied: an effect connects its interface" in err


LAYERS = Path("/usr/share/doc/nvidia-cg-doc/examples/OpenGL/advanced/cgfx_interfaces/layers.cgfx")
CASES = Path(__file__).resolve().parent / "cgfx" / "cases"


def _grid(path: Path, n: int = 40, m: int = 20) -> Path:
    """The cgfx_interfaces demo's mesh: (s, t) in [0, 1]², which RollTorus wraps into a torus."""
    lines = [f"v {i / n} {j / m} 0" for j in range(m + 1) for i in range(n + 1)]
    for j in range(m):
        for i in range(n):
            a = j * (n + 1) + i + 1
            lines += [f"f {a} {a + 1} {a + n + 2}", f"f {a} {a + n + 2} {a + n + 1}"]
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.gl
def test_layers_cgfx_draws_alike_on_both_backends(tmp_path, capsys, gl_context):
    if not LAYERS.is_file():
        pytest.skip(f"{LAYERS} is not installed (nvidia-cg-doc)")
    from cgpy.cli.main import main

    grid = _grid(tmp_path / "grid.obj")
    images = {}
    for backend in ("gpu", "numpy"):
        out = tmp_path / f"{backend}.png"
        code = main(["run", str(LAYERS), "--mesh", str(grid), "--eye", "0,0,18", "--size",
                     "96x96", "--backend", backend, "-o", str(out)])  # fmt: skip
        assert code == 0, capsys.readouterr().err
        images[backend] = np.asarray(Image.open(out)).astype(int)
    # the layers' values are the effect parameters' own: nothing is left "never set"
    assert "W3001" not in capsys.readouterr().err
    gpu = images["gpu"]
    d = np.abs(gpu - images["numpy"])[..., :3].max(axis=-1)
    assert (d > 2).mean() <= 0.005  # edges of the checkerboard's and triangles' steps
    # the layers are all there: the triangle layer's green and the checkerboard's red
    assert ((gpu[..., 1] > 180) & (gpu[..., 0] < 120)).sum() > 100, "no green triangles"
    assert (gpu[..., 0] > gpu[..., 1] + 40).sum() > 20, "no red checkers"


def test_a_struct_argument_binds_an_interface_parameter(tmp_path, capsys):
    from cgpy.api import compile_effect
    from cgpy.cli.main import main

    effect = compile_effect(CASES / "interface_argument.cgfx")
    verdicts = {t.name: t.valid for t in effect.effect.techniques}
    assert verdicts == {"Spot": True, "SpotArb": True, "Unset": False}  # the runtime's
    out = tmp_path / "spot.png"
    code = main(["run", str(CASES / "interface_argument.cgfx"), "--technique", "SpotArb",
                 "--size", "32x32", "--backend", "numpy", "-o", str(out)])  # fmt: skip
    assert code == 0, capsys.readouterr().err
    # the teapot's middle is spot's colour: the struct's member passed on to l.c
    assert tuple(np.asarray(Image.open(out))[16, 16][:3]) == (51, 153, 230)


def test_inspect_shows_the_instances_connected_to_an_interface_parameter(capsys):
    import json

    from cgpy.cli.main import main

    if not LAYERS.is_file():
        pytest.skip(f"{LAYERS} is not installed (nvidia-cg-doc)")
    assert main(["inspect", str(LAYERS), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    layers = next(p for p in info["parameters"] if p["name"] == "layers")
    assert layers["connected"] == ["thickYellowLayer", "checkerBoardLayer", "diffuseLayer",
                                   "fresnelLayer", "specularLayer", "triangleLayer"]  # fmt: skip
    assert main(["inspect", str(LAYERS)]) == 0
    assert "Layer[6]" in capsys.readouterr().out


def test_an_interface_array_parameter_takes_a_struct_array():
    # the User's Manual's CgFX example: `uniform Light l[]` given `SpotLight spots[2]`
    src = (CASES / "interface_array_argument.cgfx").read_text().split("technique")[0]
    src = src.replace("SpotLight spots[2] =", "static SpotLight unused[2] =")
    p = cgpy.compile(src, entry="fmain", stage="fragment", interfaces={"l": "SpotLight[2]"})
    assert [v.cg_name for v in p.parameters if v.variability.value == "uniform"] == [
        "l[0].c", "l[1].c"]  # fmt: skip
    color = _fragment(p, {"l[0].c": (0.25, 0, 0, 0.5), "l[1].c": (0, 0.5, 0.25, 0.5)})
    assert np.allclose(color, [0.25, 0.5, 0.25, 1.0])
    assert _errors(src.replace("fmain", "main"), interfaces={"l": "Light[2]"})[0][0] == "E1405"


def test_an_effect_passes_a_struct_array_for_an_interface_array(tmp_path, capsys):
    from cgpy.api import compile_effect
    from cgpy.cli.main import main

    effect = compile_effect(CASES / "interface_array_argument.cgfx")
    assert all(t.valid for t in effect.effect.techniques)  # the runtime: both valid
    out = tmp_path / "spots.png"
    code = main(["run", str(CASES / "interface_array_argument.cgfx"), "--size", "32x32",
                 "--backend", "numpy", "-o", str(out)])  # fmt: skip
    assert code == 0, capsys.readouterr().err
    # spots[0].c + spots[1].c = (0.25, 0.5, 0.25, 1)
    assert tuple(np.asarray(Image.open(out))[16, 16][:3]) == (64, 128, 64)


def test_the_preprocessor_s_fast_path_reads_interfaces_as_pcpp_does(monkeypatch):
    """Interface programs (names and punctuation only), which the old fast path took: cgpy's
    preprocessor gives pcpp's tokens for them (tests/helpers/cpp_equivalence.py)."""
    from helpers.cpp_equivalence import run_both

    texts = [LIGHTS, INSTANCES]
    if LAYERS.is_file():
        texts.append(LAYERS.read_text())
    for text in texts:
        ours, pcpp = run_both(text, "t.cg")
        assert ours == pcpp and ours["tokens"]
