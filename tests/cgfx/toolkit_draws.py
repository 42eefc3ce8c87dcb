"""How each toolkit CgFX technique that the Cg runtime validates on Mesa is drawn in the tests.

The demos' hosts set what the effects leave to them (image sizes, key-frame blends, a matrix
bound with ``cgGLSetStateMatrixParameter``, textures); ``scene(name, tmp)`` gives the same as a
``Scene``: the uniforms, ``--state`` bindings, textures and the mesh each demo draws (the bump
demos' parametric grid, a unit quad for the box filter, the teapot with its positions and
normals fed again as the md2 demo's second key frame).  ``tests/test_effect_toolkit_draw.py``
draws them with both backends, ``tests/oracle/test_cg_effect_oracle.py`` against the runtime.
"""

from __future__ import annotations

from pathlib import Path

from cgpy.runtime.host.params import TextureSpec
from cgpy.runtime.host.scene import Scene
from cgpy.runtime.host.state import Camera

EXAMPLES = Path("/usr/share/doc/nvidia-cg-doc/examples")
KNIGHT = EXAMPLES / "OpenGL/advanced/gs_md2render/knight_decal.tga"

BUMP = ("bumpdemo", "bumpdemo_glsl", "bumpdemo_arb")
#: (effect, technique): every technique runtime_verdicts.json holds valid
DRAWS: list[tuple[str, str]] = [
    ("Direct3D11/advanced/cgfx_bumpdemo/bumpdemo.cgfx", "bumpdemo_arb"),
    ("Direct3D11/advanced/cgfx_latest/latest.cgfx", "bumpdemo"),
    ("Direct3D9/advanced/cgfx_bumpdemo/bumpdemo.cgfx", "bumpdemo_arb"),
    *(("OpenGL/advanced/cgfx_boxfilter/cgfx_boxfilter.cgfx", t)
      for t in ("bilinear", "bilinear_glsl", "boxfilter_glsl", "boxfilter_bilinear_glsl")),
    ("OpenGL/advanced/cgfx_bumpdemo/bumpdemo.cgfx", "bumpdemo_arb"),
    ("OpenGL/advanced/cgfx_bumpdemo/bumpdemo.cgfx", "bumpdemo_glsl"),
    # six layers connected to its `Layer layers[]` (the LayerOrderList annotation), two passes
    ("OpenGL/advanced/cgfx_interfaces/layers.cgfx", "RenderLayers_arb"),
    ("OpenGL/advanced/cgfx_interfaces/layers.cgfx", "RenderLayers_glsl"),
    *(("OpenGL/advanced/cgfx_bumpdemo/bumpdemo2.cgfx", t)
      for t in ("bump_selfShadow_GLSL", "bump_selfShadow_arb", "bumpdemo_GLSL", "bumpdemo_arb",
                "bumpdemo_book_GLSL", "bumpdemo_book_arb", "nobump_GLSL", "nobump_arb")),
    ("OpenGL/advanced/cgfx_latest/latest.cgfx", "bumpdemo"),
    ("OpenGL/advanced/gs_md2render/gs_md2shadow.cgfx", "MD2_AmbientOnly"),
    ("OpenGL/advanced/gs_md2render/gs_md2shadow.cgfx", "MD2_VisualizeTexCoordContinuity"),
    ("OpenGL/advanced/gs_quadnormal/gs_quadnormal.cgfx", "LinearNormalInterpolation"),
    ("OpenGL/advanced/gs_quadnormal/gs_quadnormal.cgfx", "LinearNormalInterpolationTorus"),
]  # fmt: skip
#: techniques left out of DRAWS, and why
NOT_DRAWN: dict[str, str] = {}


def _grid(folder: Path) -> str:
    """The bump demos' mesh: (s, t) in [0, 1]² that their vertex program wraps into a torus."""
    path = folder / "grid.obj"
    n, m = 40, 20
    lines = [f"v {i / n} {j / m} 0" for j in range(m + 1) for i in range(n + 1)]
    for j in range(m):
        for i in range(n):
            a = j * (n + 1) + i + 1
            lines += [f"f {a} {a + 1} {a + n + 2}", f"f {a} {a + n + 2} {a + n + 1}"]
    path.write_text("\n".join(lines) + "\n")
    return str(path)


def _quad(folder: Path) -> str:
    path = folder / "quad.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n")
    return str(path)


def scene(effect: str, folder: Path) -> Scene:
    """The scene technique ``effect``'s demo draws, at 96x96 (``folder``: for its mesh)."""
    path = str(EXAMPLES / effect)
    turn = Camera(rotate_y=20.0, rotate_x=30.0)
    if "bumpdemo" in effect or "latest" in effect or "cgfx_interfaces" in effect:
        # cgfx_interfaces' host draws the same grid for its RollTorus
        camera = Camera(eye=(0.0, 0.0, 18.0), rotate_y=20.0, rotate_x=30.0)
        return Scene(size=(96, 96), camera=camera, mesh=_grid(folder), source=path)
    if "boxfilter" in effect:
        # the demo's host: a 256² image drawn as a 60x50 rectangle at (20, 30) of the window
        sizes = {"sourceWidth": (256.0,), "sourceHeight": (256.0,), "destWidth": (60.0,),
                 "destHeight": (50.0,), "windowSize": (96.0, 96.0),
                 "imageWindowOffset": (20.0, 30.0)}  # fmt: skip
        return Scene(
            size=(96, 96),
            camera=turn,
            mesh=_quad(folder),
            source=path,
            uniforms=sizes,
            textures={"sourceImage": TextureSpec(str(KNIGHT))},
        )
    if "gs_md2render" in effect:
        uniforms = {
            "keyFrameBlend": (0.3,),
            "scaleFactor": (1.0, 1.0),
            "eyePosition": (0.0, 0.0, 4.0),
            "lightPosition": (3.0, 4.0, 5.0),
        }
        return Scene(size=(96, 96), camera=turn, source=path, uniforms=uniforms,
                     state={"modelViewProj": "MODELVIEW_PROJECTION"},
                     textures={"decalGlossMap": TextureSpec(str(KNIGHT))},
                     attributes={"TEXCOORD1": "position", "TEXCOORD2": "normal"})  # fmt: skip
    return Scene(size=(96, 96), camera=turn, source=path)
