"""Textures of every sampler kind bound by the runners: how files become 1D, 3D, RECT and cube
textures (cgpy.runtime.assets.textures), the errors for files that do not fit, scene files and
the command line, and each kind drawn by both runners (GPU on llvmpipe and the NumPy backend)
compared pixel by pixel."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers.scene_pair import first_frames
from texture_assets import CROSS_CELLS, cube_faces, make_all, write_image

from cgpy.core.diagnostics import CgError
from cgpy.ir.types import SamplerKind
from cgpy.runtime.assets.textures import load_for_sampler
from cgpy.runtime.host.params import TextureSpec, compile_programs
from cgpy.runtime.host.scene import Scene, load_scene
from cgpy.tools.compare import compare


@pytest.fixture(scope="module")
def assets(tmp_path_factory) -> dict[str, Path]:
    return make_all(tmp_path_factory.mktemp("textures"))


def load(paths, kind: SamplerKind):
    return load_for_sampler([str(p) for p in paths], kind, "tex")


# -- files for each kind ---------------------------------------------------------------------


def test_cube_faces_are_stored_top_row_first_in_gl_order(assets):
    faces = cube_faces()
    data = load([assets["cube"]], SamplerKind.CUBE)
    assert data.kind == "CUBE" and data.texels.shape == (6, 1, 16, 16, 4)
    # row 0 (t = 0) is each file's top row, unflipped, as a C host uploads a face
    assert np.array_equal(data.texels[:, 0, ..., :3], faces)
    assert (data.texels[..., 3] == 255).all()


@pytest.mark.parametrize("layout", ["hcross", "vcross"])
def test_cross_layouts_give_the_same_faces(assets, layout):
    faces = load([assets["cube"]], SamplerKind.CUBE).texels
    assert np.array_equal(load([assets[layout]], SamplerKind.CUBE).texels, faces)


def test_six_files_in_face_order(assets):
    files = [assets["cube"] / f"{n}.png" for n in ("posx", "negx", "posy", "negy", "posz", "negz")]
    assert np.array_equal(load(files, SamplerKind.CUBE).texels,
                          load([assets["cube"]], SamplerKind.CUBE).texels)  # fmt: skip
    swapped = [files[1], files[0], *files[2:]]
    assert not np.array_equal(load(swapped, SamplerKind.CUBE).texels,
                              load(files, SamplerKind.CUBE).texels)  # fmt: skip
    assert CROSS_CELLS[4] == (1, 1)  # +Z is the cross's centre


def test_1d_is_the_top_row(tmp_path):
    from PIL import Image

    img = np.zeros((3, 5, 3), np.uint8)
    img[0, :, 0] = [10, 20, 30, 40, 50]  # the file's top row
    img[1:, :, 0] = 99
    Image.fromarray(img).save(tmp_path / "ramp.png")
    data = load([tmp_path / "ramp.png"], SamplerKind.S1D)
    assert data.texels.shape == (1, 1, 1, 5, 4)
    assert data.texels[0, 0, 0, :, 0].tolist() == [10, 20, 30, 40, 50]


def test_3d_from_npy_folder_and_list_agree(assets):
    npy = load([assets["volume"]], SamplerKind.S3D).texels
    assert npy.shape == (1, 4, 8, 16, 4)
    assert np.array_equal(load([assets["slices"]], SamplerKind.S3D).texels, npy)
    files = sorted(assets["slices"].iterdir())
    assert np.array_equal(load(files, SamplerKind.S3D).texels, npy)
    # each slice is read as an image: its top row lands at t = 1 (the last GL row)
    vol = np.load(assets["volume"])
    assert np.array_equal(npy[0, 2, -1, :, :3], vol[2, 0])


def test_3d_npy_of_floats_and_grey(tmp_path):
    np.save(tmp_path / "grey.npy", np.full((2, 2, 2), 0.5, np.float32))
    data = load([tmp_path / "grey.npy"], SamplerKind.S3D).texels
    assert data[0, 0, 0, 0].tolist() == [128, 128, 128, 255]


@pytest.mark.parametrize(
    "case, match",
    [
        ("five", "six images"),
        ("oblong", "takes square faces of one size"),
        ("aspect", "cross"),
        ("two_for_2d", "takes one image, not 2"),
        ("slices", "takes slices of one size"),
        ("npy_shape", "depth, height, width"),
        ("folder", "has no posx"),
    ],
)
def test_files_that_do_not_fit_the_kind_are_E3032(tmp_path, assets, case, match):
    a = write_image(tmp_path / "a.png", (8, 8))
    b = write_image(tmp_path / "b.png", (8, 4))
    wide = write_image(tmp_path / "wide.png", (32, 8))
    np.save(tmp_path / "flat.npy", np.zeros((4, 4), np.uint8))
    (tmp_path / "empty").mkdir()
    paths, kind = {
        "five": ([a] * 5, SamplerKind.CUBE),
        "oblong": ([a] * 5 + [b], SamplerKind.CUBE),
        "aspect": ([wide], SamplerKind.CUBE),
        "two_for_2d": ([a, a], SamplerKind.S2D),
        "slices": ([a, b], SamplerKind.S3D),
        "npy_shape": ([tmp_path / "flat.npy"], SamplerKind.S3D),
        "folder": ([tmp_path / "empty"], SamplerKind.CUBE),
    }[case]
    with pytest.raises(CgError) as e:
        load(paths, kind)
    d = e.value.diagnostics[0]
    assert d.code == "E3032" and match in d.message and "texture for 'tex'" in d.message


def test_scene_file_takes_lists_and_wrap(tmp_path, assets):
    (tmp_path / "s.toml").write_text(
        'vertex = "v.cg"\nfragment = "f.cg"\n[textures]\n'
        'env = ["px.png", "nx.png", "py.png", "ny.png", "pz.png", "nz.png"]\n'
        'ramp = { image = "ramp.png", wrap = "clamp", filter = "nearest" }\n'
        '"maps[1]" = "b.png"\n'
    )
    scene = load_scene(tmp_path / "s.toml")
    assert scene.textures["env"].paths == tuple(
        str(tmp_path / f"{n}.png") for n in ("px", "nx", "py", "ny", "pz", "nz")
    )
    assert scene.textures["ramp"] == TextureSpec(str(tmp_path / "ramp.png"), "nearest", "clamp")
    assert scene.textures["maps[1]"].paths == (str(tmp_path / "b.png"),)
    (tmp_path / "bad.toml").write_text(
        'vertex = "v.cg"\nfragment = "f.cg"\n[textures]\nramp = { image = "r.png", wrap = "x" }\n'
    )
    with pytest.raises(CgError, match="wrap must be one of repeat, clamp"):
        load_scene(tmp_path / "bad.toml")


def test_command_line_splits_comma_lists():
    assert TextureSpec("a.png,b.png").paths == ("a.png", "b.png")
    assert TextureSpec("a.png").paths == ("a.png",)


# -- both runners, each kind -----------------------------------------------------------------

VERTEX = """\
void main(float4 p : POSITION, float3 n : NORMAL, float2 uv : TEXCOORD0,
          uniform float4x4 mvp,
          out float4 clip : POSITION, out float3 dir : TEXCOORD1, out float2 tc : TEXCOORD0)
{
    clip = mul(mvp, p);
    dir = n;
    tc = uv;
}
"""
FRAGMENTS = {
    "CUBE": "float4 main(float3 dir : TEXCOORD1, uniform samplerCUBE tex) : COLOR\n"
    "{ return texCUBE(tex, dir); }\n",
    "1D": "float4 main(float2 tc : TEXCOORD0, uniform sampler1D tex) : COLOR\n"
    "{ return tex1D(tex, tc.x * 3.0 - 1.0); }\n",
    "3D": "float4 main(float2 tc : TEXCOORD0, float3 dir : TEXCOORD1, uniform sampler3D tex)"
    " : COLOR\n{ return tex3D(tex, float3(tc * 2.0, dir.z * 0.5 + 0.5)); }\n",
    "RECT": "float4 main(float2 tc : TEXCOORD0, uniform samplerRECT tex) : COLOR\n"
    "{ return texRECT(tex, tc * float2(41.0, 29.0) - 2.0); }\n",
    "2D": "float4 main(float2 tc : TEXCOORD0, uniform sampler2D tex) : COLOR\n"
    "{ return tex2D(tex, tc * 3.0); }\n",
}
MAX_DELTA = {"1D": 0, "RECT": 0, "3D": 1, "2D": 1}
CASES = [
    ("CUBE", "cube", "linear", "repeat"),
    ("CUBE", "hcross", "nearest", "repeat"),
    pytest.param(
        "CUBE",
        "cube",
        "mipmap",
        "repeat",
        marks=pytest.mark.xfail(
            strict=True,
            reason="the NumPy backend's cube-map LOD (derivatives of the face "
            "coordinates) is not llvmpipe's yet: 11% of the pixels differ",
        ),
    ),
    ("1D", "ramp", "linear", "repeat"),
    ("1D", "ramp", "nearest", "clamp"),
    ("1D", "diffuse_ramp", "mipmap", "repeat"),
    ("3D", "volume", "linear", "repeat"),
    ("3D", "slices", "nearest", "clamp"),
    ("3D", "volume", "mipmap", "repeat"),
    ("RECT", "rect", "linear", "repeat"),
    ("RECT", "rect", "nearest", "repeat"),
    ("2D", "rect", "linear", "clamp"),
]


def draw_both(gl_context, tmp_path: Path, fragment: str, textures: dict[str, TextureSpec],
              mesh: str = "sphere", size: int = 96):  # fmt: skip
    (tmp_path / "v.cg").write_text(VERTEX)
    (tmp_path / "f.cg").write_text(fragment)
    scene = Scene(vertex=str(tmp_path / "v.cg"), fragment=str(tmp_path / "f.cg"), mesh=mesh,
                  size=(size, size), state={"mvp": "MODELVIEW_PROJECTION"},
                  textures=textures)  # fmt: skip
    return first_frames(gl_context, scene)


@pytest.mark.gl
@pytest.mark.parametrize("kind, asset, filt, wrap", CASES, ids=lambda x: str(x))
def test_each_kind_matches_across_backends(gl_context, tmp_path, assets, kind, asset, filt,
                                           wrap):  # fmt: skip
    spec = TextureSpec(str(assets[asset]), filt, wrap)
    g, c = draw_both(gl_context, tmp_path, FRAGMENTS[kind], {"tex": spec})
    covered = g.image[g.coverage]
    # the texture shows: several colours, not the (0, 0, 0, 1) of an unbound sampler
    assert len(np.unique(covered.reshape(-1, 4), axis=0)) >= 2
    assert (covered[:, :3] != 0).any()
    m = compare(g.image[::-1], c.image[::-1], g.coverage[::-1], c.coverage[::-1])
    assert m.passes(0.001, 0.999), m.summary()
    # measured: 1D and RECT texel for texel; 3D and 2D at most 1 level (llvmpipe's rounding);
    # cube maps texel for texel but for a pixel whose interpolated direction (an ulp apart)
    # falls on another face
    assert m.max_delta <= MAX_DELTA.get(kind, 255), m.summary()


@pytest.mark.gl
def test_the_gpu_runner_clamps_cube_maps_to_each_face(gl_context, assets):
    """moderngl's cube maps have no wrap properties and start at GL's REPEAT, which NVIDIA
    applies inside a face (llvmpipe clamps regardless): the runner sets CLAMP_TO_EDGE itself,
    as the NumPy backend's cube maps clamp."""
    import ctypes

    from cgpy.runtime.gpu.gl import upload_texture
    from cgpy.runtime.gpu.texture1d import _library

    tex = upload_texture(gl_context, TextureSpec(str(assets["cube"]), "linear", "repeat"),
                         SamplerKind.CUBE)  # fmt: skip
    gl = _library()
    gl.glBindTexture(0x8513, tex.glo)  # GL_TEXTURE_CUBE_MAP
    for axis in (0x2802, 0x2803, 0x8072):  # WRAP_S, WRAP_T, WRAP_R
        value = ctypes.c_int(0)
        gl.glGetTexParameteriv(0x8513, axis, ctypes.byref(value))
        assert value.value == 0x812F, hex(value.value)  # CLAMP_TO_EDGE
    gl.glBindTexture(0x8513, 0)
    tex.release()


@pytest.mark.gl
def test_seamless_filtering_is_off_as_in_gl_default(gl_context, tmp_path, assets):
    """moderngl enables GL_TEXTURE_CUBE_MAP_SEAMLESS; the runner turns it off, so a linear
    lookup near a face's edge clamps to that face (as the NumPy backend does) and the two agree
    texel for texel but where the interpolated directions (an ulp apart) pick other faces
    (seamless, 28% of a linear probe differ, by up to 145)."""
    spec = TextureSpec(str(assets["cube"]), "linear")
    g, c = draw_both(gl_context, tmp_path, FRAGMENTS["CUBE"], {"tex": spec}, size=128)
    both = g.coverage & c.coverage
    diff = np.abs(g.image.astype(int) - c.image.astype(int)).max(-1)[both]
    assert (diff == 0).mean() >= 0.998  # measured: 5 of 4996 pixels


# -- sampler arrays ---------------------------------------------------------------------------

ARRAY_FRAGMENT = """\
float4 main(float2 tc : TEXCOORD0, float3 dir : TEXCOORD1,
            uniform sampler2D maps[2], uniform samplerCUBE envs[2]) : COLOR
{
    return tex2D(maps[0], tc) * 0.25 + tex2D(maps[1], tc.yx * 2.0) * 0.25
         + texCUBE(envs[1], dir) * 0.5;
}
"""


@pytest.mark.gl
def test_sampler_arrays_bind_each_element(gl_context, tmp_path, assets):
    textures = {
        "maps[0]": TextureSpec(str(assets["rect"])),
        "maps[1]": TextureSpec(str(assets["hcross"])),
        "envs[1]": TextureSpec(str(assets["vcross"])),
    }
    g, c = draw_both(gl_context, tmp_path, ARRAY_FRAGMENT, textures)
    m = compare(g.image[::-1], c.image[::-1], g.coverage[::-1], c.coverage[::-1])
    assert m.passes(0.001, 0.999), m.summary()
    # each element reaches its own unit: without envs[1] the picture changes
    g2, _ = draw_both(gl_context, tmp_path, ARRAY_FRAGMENT,
                      {k: v for k, v in textures.items() if k != "envs[1]"})  # fmt: skip
    assert not np.array_equal(g.image, g2.image)


def test_sampler_array_binding_warns_and_refuses(tmp_path):
    from cgpy.runtime.host.params import bind_parameters
    from cgpy.runtime.host.state import GLState

    (tmp_path / "v.cg").write_text(VERTEX)
    (tmp_path / "f.cg").write_text(ARRAY_FRAGMENT)
    v, f, _ = compile_programs(str(tmp_path / "v.cg"), str(tmp_path / "f.cg"))
    spec = TextureSpec("a.png")
    b = bind_parameters([v, f], GLState(), state_bindings={"mvp": "MODELVIEW_PROJECTION"},
                        textures={"maps[1]": spec})  # fmt: skip
    maps = next(s for s in b.samplers if s.var.cg_name == "maps")
    assert maps.elements == [None, spec] and maps.kind is SamplerKind.S2D
    unbound = [str(w.message) for w in b.warnings if w.code == "W3002"]
    assert any("'maps[0]'" in w for w in unbound) and any("'envs[0]'" in w for w in unbound)
    with pytest.raises(CgError) as e:
        bind_parameters([v, f], GLState(), textures={"maps[2]": spec})
    assert e.value.diagnostics[0].code == "E3021"
    assert "maps[0] to maps[1]" in e.value.diagnostics[0].message
