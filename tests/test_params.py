"""Host parameter binding: which value each uniform gets, and the errors a user will make."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers import glsl_programs as progs

from cgpy.core.diagnostics import CgError
from cgpy.ir.types import ArrayType, MatrixType, ScalarKind, ScalarType, VectorType
from cgpy.runtime.host.params import (
    HostProgram,
    TextureSpec,
    bind_parameters,
    missing_varyings,
    parse_values,
)
from cgpy.runtime.host.state import Camera, GLState, look_at, perspective

F = ScalarKind.FLOAT


def _state() -> GLState:
    return GLState.from_camera(Camera(rotate_y=25.0), 400, 300)


def _pair():
    return progs.lambert_vertex(), progs.lambert_fragment()


def _values(b, name):
    return [u.value for u in b.uniforms if u.var.cg_name == name]


def test_state_bindings_and_user_values():
    v, f = _pair()
    b = bind_parameters(
        (v, f),
        _state(),
        uniforms={"lightDir": (0.0, 3.0, 4.0)},
        state_bindings={"modelViewProj": "MODELVIEW_PROJECTION", "modelViewIT": "MODELVIEW"},
        normalize=["lightDir"],
    )
    assert b.warnings == []
    mv = look_at((0, 0, 4), (0, 0, 0), (0, 1, 0))
    c, s = np.cos(np.radians(25.0)), np.sin(np.radians(25.0))
    mv = mv @ np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]])
    np.testing.assert_allclose(_values(b, "modelViewIT")[0].reshape(4, 4), mv, atol=1e-12)
    mvp = perspective(45.0, 400 / 300, 1.0, 100.0) @ mv
    np.testing.assert_allclose(_values(b, "modelViewProj")[0].reshape(4, 4), mvp, atol=1e-12)
    np.testing.assert_allclose(_values(b, "lightDir")[0], (0.0, 0.6, 0.8))
    assert {u.var.cg_name: u.source for u in b.uniforms}["lightDir"] == "user"


def test_unknown_uniform_lists_what_the_programs_have():
    with pytest.raises(CgError) as info:
        bind_parameters(_pair(), _state(), uniforms={"lightDirection": (1, 0, 0)})
    d = info.value.diagnostics[0]
    assert d.code == "E3020"
    for expected in ("lightDirection", "lightDir (float3, 3 values) in lambert_fragment.cg",
                     "modelViewProj (float4x4, 16 values) in lambert_vertex.cg"):  # fmt: skip
        assert expected in d.message


@pytest.mark.parametrize(
    "kwargs, code, text",
    [
        ({"uniforms": {"lightDir": (1, 0)}}, "E3021", "takes 3 values, got 2"),
        ({"state_bindings": {"lightDir": "MODELVIEW"}}, "E3022", "needs a float4x4"),
        ({"state_bindings": {"modelViewIT": "MODELVIEW:INVERT"}}, "E3022", "unknown matrix"),
        ({"normalize": ["modelViewIT"]}, "E3023", "only float vectors"),
        ({"uniforms": {"lightDir": (0, 0, 0)}, "normalize": ["lightDir"]}, "E3023", "zero"),
        ({"textures": {"lightDir": TextureSpec("x.png")}}, "E3020", "no sampler"),
        ({"normalize": ["nothing"]}, "E3020", "normalize nothing: no uniform"),
    ],
)
def test_user_errors(kwargs, code, text):
    with pytest.raises(CgError) as info:
        bind_parameters(_pair(), _state(), **kwargs)
    assert info.value.diagnostics[0].code == code
    assert text in info.value.diagnostics[0].message


@pytest.mark.parametrize(
    "kwargs, runtime, command_line",
    [
        ({"normalize": ["nothing"]}, "normalize nothing: no uniform", "--normalize nothing: no"),
        ({"uniforms": {"lightDir": (1, 0)}}, "uniform lightDir: float3", "--uniform lightDir: "),
        ({"state_bindings": {"lightDir": "MODELVIEW"}}, "state lightDir: cgGL", "--state lightDir"),
        ({"textures": {"x": TextureSpec("x.png")}}, "texture x: no sampler", "--texture x: no"),
    ],
)
def test_the_command_line_names_its_flags(kwargs, runtime, command_line):
    """The runtime words a setting in its own names; ``cgpy run`` says the same as its flags."""
    from cgpy.cli.options import render_error

    with pytest.raises(CgError) as info:
        bind_parameters(_pair(), _state(), **kwargs)
    assert info.value.diagnostics[0].message.startswith(runtime)
    assert "--" not in info.value.diagnostics[0].message
    assert render_error(info.value).startswith(f"error {info.value.diagnostics[0].code}: ")
    assert render_error(info.value).split(": ", 1)[1].startswith(command_line)


def test_unset_uniforms_warn_with_their_default():
    v, f = _pair()
    b = bind_parameters((v, f), _state())
    msgs = {w.message.split("'")[1]: w.message for w in b.warnings}
    assert set(msgs) == {"modelViewProj", "modelViewIT", "lightDir"}
    assert "the value 0 (0, 0, 0)" in msgs["lightDir"] and "lambert_fragment.cg" in msgs["lightDir"]
    tex = progs.texture_fragment()
    mvp = {"modelViewProj": "MODELVIEW_PROJECTION"}
    textures = {"decal": TextureSpec("t.png")}
    b = bind_parameters((progs.passthrough_vertex(), tex), _state(), state_bindings=mvp,
                        textures=textures)  # fmt: skip
    assert [w.code for w in b.warnings] == ["W3001"]
    assert "keeps its default (1)" in b.warnings[0].message
    np.testing.assert_array_equal(_values(b, "tiling")[0], [1.0])


def test_integer_boolean_array_and_element_values():
    frag = progs.uniforms_fragment()
    prog = (progs.passthrough_vertex(), frag)
    common = {"M": (1, 2, 3, 4, 5, 6), "flag": (3,), "colors": tuple(range(12))}
    b = bind_parameters(prog, _state(), uniforms={**common, "k": (2,)})
    assert _values(b, "k")[0].dtype.kind == "i" and _values(b, "flag")[0].tolist() == [1]
    with pytest.raises(CgError, match="whole numbers"):
        bind_parameters(prog, _state(), uniforms={**common, "k": (2.5,)})
    elementwise = {"M": common["M"], "flag": (0,), "k": (1,), "colors[1]": (9, 9, 9, 9)}
    b = bind_parameters(prog, _state(), uniforms=elementwise)
    np.testing.assert_array_equal(_values(b, "colors")[0], [0] * 4 + [9] * 4 + [0] * 4)
    with pytest.raises(CgError, match="the array has 3"):
        bind_parameters(prog, _state(), uniforms={**elementwise, "colors[3]": (1, 1, 1, 1)})


def test_state_semantics_bind_themselves_and_lose_to_explicit_settings():
    from cgpy.ir.nodes import Stage

    mvp = MatrixType(F, 4, 4)
    prog = HostProgram("s.cg", Stage.VERTEX, [
        progs.uniform("mvp", mvp, "state.matrix.mvp"),
        progs.uniform("it", mvp, "state.matrix.modelview.invtrans"),
        progs.uniform("r1", VectorType(F, 4), "state.matrix.projection.row[1]"),
        progs.uniform("rot", MatrixType(F, 3, 3), "state.matrix.modelview"),
        progs.uniform("rows", ArrayType(VectorType(F, 4), 2), "state.matrix.mvp.row[2..3]"),
    ])  # fmt: skip
    st = _state()
    b = bind_parameters([prog], st)
    got = {u.var.cg_name: u.value for u in b.uniforms}
    assert b.warnings == [] and {u.source for u in b.uniforms} == {"semantic"}
    np.testing.assert_allclose(got["mvp"], (st.projection @ st.modelview).ravel())
    np.testing.assert_allclose(got["it"], np.linalg.inv(st.modelview).T.ravel(), atol=1e-12)
    np.testing.assert_allclose(got["r1"], st.projection[1])
    np.testing.assert_allclose(got["rot"], st.modelview[:3, :3].ravel())
    np.testing.assert_allclose(got["rows"], (st.projection @ st.modelview)[2:4].ravel())
    b = bind_parameters([prog], st, state_bindings={"mvp": "PROJECTION"})
    np.testing.assert_allclose(b.uniforms[0].value, st.projection.ravel())


def test_state_semantic_that_cannot_bind_is_an_error():
    from cgpy.ir.nodes import Stage

    prog = HostProgram("s.cg", Stage.VERTEX, [
        progs.uniform("lp", VectorType(F, 4), "state.light[0].position")])  # fmt: skip
    with pytest.raises(CgError, match="state.light"):
        bind_parameters([prog], _state())


def test_missing_varying_names_both_programs_and_the_semantic():
    v = progs.passthrough_vertex()
    f = progs.lambert_fragment()
    f.parameters.append(progs.fin("eye", VectorType(F, 3), "TEXCOORD1"))
    errors = missing_varyings(v, f)
    assert len(errors) == 1
    msg = errors[0].diagnostics[0].message
    assert errors[0].diagnostics[0].code == "E3030"
    for part in ("lambert_fragment.cg", "passthrough_texcoord0_vertex.cg", "TEXCOORD1",
                 "writes: TEXCOORD0"):  # fmt: skip
        assert part in msg
    f.parameters.append(progs.fin("pos", VectorType(F, 4), "WPOS"))
    assert len(missing_varyings(v, f)) == 1  # WPOS comes from the rasteriser


def test_parse_values():
    assert parse_values("1, 2.5,-3e-1") == (1.0, 2.5, -0.3)
    assert parse_values("true,false") == (1.0, 0.0)
    for bad in ("1,,2", "x", ""):
        with pytest.raises(ValueError):
            parse_values(bad)


def test_defaults_are_kept_exactly():
    # a float uniform with a one-value default keeps it exactly
    from cgpy.ir.nodes import Stage

    prog = HostProgram("d.cg", Stage.FRAGMENT, [
        progs.uniform("kd", ScalarType(F), default=(0.5,))])  # fmt: skip
    b = bind_parameters([prog], _state())
    assert b.uniforms[0].value.tolist() == [0.5] and b.uniforms[0].source == "default"


def test_worded_messages_keep_their_template():
    import pickle

    from cgpy.cli.options import flag_words
    from cgpy.runtime.options import Worded

    inner = Worded("see {attribute}")
    w = Worded("{uniform} {name}: {why}", name="k{d}", why=inner)
    assert w == "uniform k{d}: see attribute"
    assert flag_words(w) == "--uniform k{d}: see --attribute"
    assert flag_words("a plain --message") == "a plain --message"
    again = pickle.loads(pickle.dumps(w))
    assert again == w and flag_words(again) == flag_words(w)


def test_stages_of_one_file_share_one_parse(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import cgpy.api
    from cgpy.runtime.host.params import compile_programs

    made: list[cgpy.api.ParseCache] = []

    class Recording(cgpy.api.ParseCache):
        def __init__(self) -> None:
            super().__init__()
            made.append(self)

    monkeypatch.setattr(cgpy.api, "ParseCache", Recording)
    both = tmp_path / "both.cg"
    both.write_text(
        "float4 mainV(float4 p : POSITION, uniform float4x4 mvp) : POSITION\n"
        "{ return mul(mvp, p); }\n"
        "float4 mainF(uniform float4 tint) : COLOR { return tint; }\n"
    )
    vertex, fragment, _ = compile_programs(str(both), str(both), "mainV", "mainF")
    assert [v.cg_name for v in vertex.uniforms()] == ["mvp"]
    assert [v.cg_name for v in fragment.uniforms()] == ["tint"]
    assert len(made) == 1 and made[0].hits == 1  # the fragment entry reused the vertex's parse
    other = tmp_path / "other.cg"
    other.write_text(both.read_text())
    compile_programs(str(both), str(other), "mainV", "mainF")
    assert made[1].hits == 0  # two files: two parses
