"""The vertex attributes of a pass's quad, and which vertex input reads which, as RetroArch's Cg
driver binds them (``gfx/drivers_shader/shader_gl_cg.c``).

By semantic (``gl_cg_set_program_base_attrib``): POSITION the quad's corners, TEXCOORD0 its
texture coordinates, COLOR white, TEXCOORD1 the LUT coordinates (0, 0) .. (1, 1).  Those go by
attribute location (``ROUTING``), as they always did here.

By name, through ``cgGetNamedParameter`` and ``cgGLSetParameterPointer``: the inputs declared
without a semantic, which cgc makes varyings of a free ATTRn slot (``orig ORIG`` with an
unqualified ``float2 tex_coord`` member):

- ``IN.vertex_coord``, ``IN.tex_coord``, ``IN.color``, ``IN.lut_tex_coord``: the four base
  attributes, each only where no top-level input carries its semantic;
- ``ORIG.tex_coord`` (else, in pass n > 1, ``PASSPREVn.tex_coord``): the frame's texture
  coordinates, as pass 1's TEXCOORD0;
- ``FEEDBACK.tex_coord``: those of the feedback texture (the frame's, without a
  ``feedback_pass``);
- ``PREV.tex_coord`` .. ``PREV6.tex_coord``: those of the frame each history slot holds; before
  the first frames (0, 0) .. (1, 1), as ``gl2_init_textures_data`` fills them;
- ``PASSk.tex_coord`` (else ``PASSPREVm.tex_coord``, else the pass's alias): those of pass k's
  output in its FBO.

Each texture has one coordinate pointer in the driver (``struct cg_fbo_params.coord``), taken
by the first of its names the vertex program declares; the other names are not fed.  Every
texture's coordinates are ``(0, 0) (x, 0) (0, y) (x, y)``, x and y its image's share of its
texture (``set_texture_coords``).

The values the driver sets with ``cgGLSetParameter2f`` / ``1f`` (``IN.video_size``,
``PASSPREV5.texture_size``, ``#pragma parameter`` names, ...) reach a varying of that name too:
"when called with a varying parameter, the appropriate immediate mode OpenGL entry point will
be called" (the Cg reference), so such an input reads the value at every vertex (scalefx's
``prev PASSPREV5`` has an unqualified ``float2 texture_size``).  An input fed by nothing reads
the attribute's current value (``host.renderer.CURRENT_VALUES``), as a disabled array does.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from cgpy.core.dataclass import dataclass, field
from cgpy.ir.binding import attribute_location
from cgpy.ir.nodes import InterfaceVar
from cgpy.runtime.assets.meshes import MESH_ATTRIBUTES, Mesh
from cgpy.runtime.chain.plan import (
    FBO_VERTICES,
    SCREEN_VERTICES,
    PassPlan,
    tex_coords,
)
from cgpy.runtime.host.params import HostProgram

#: where the quad's attributes go by semantic (gl_cg_set_program_base_attrib): the LUT
#: coordinates travel as the mesh's "tangent" array, the only spare one
ROUTING: dict[int, str] = {
    loc: attr
    for sem, attr in (("POSITION", "position"), ("TEXCOORD0", "texcoord"), ("COLOR0", "color"),
                      ("TEXCOORD1", "tangent"))
    if (loc := attribute_location(sem)) is not None
}  # fmt: skip

#: the base attributes the driver looks up by name where no input has the semantic: (the
#: semantics it compares against, the name, the mesh array)
BASE_BY_NAME = (
    (("TEXCOORD", "TEXCOORD0"), "IN.tex_coord", "texcoord"),
    (("COLOR", "COLOR0"), "IN.color", "color"),
    (("POSITION",), "IN.vertex_coord", "position"),
    (("TEXCOORD1",), "IN.lut_tex_coord", "tangent"),
)

PREV_NAMES = ("PREV", "PREV1", "PREV2", "PREV3", "PREV4", "PREV5", "PREV6")


@dataclass
class ChainQuad(Mesh):
    """The quad, with one extra per-vertex array for each input fed by name (keyed by the
    Cg name that reads it)."""

    extra: dict[str, np.ndarray] = field(default_factory=dict)

    def attribute(self, name: str) -> np.ndarray | None:
        if name in MESH_ATTRIBUTES:
            return super().attribute(name)
        return self.extra.get(name)


def corners(amount: tuple[float, float]) -> np.ndarray:
    """A texture's coordinates at the quad's four corners (set_texture_coords)."""
    x, y = amount
    return np.array([(0, 0), (x, 0), (0, y), (x, y)], dtype=np.float32)


def quad(plan: PassPlan, coords: Mapping[str, tuple[float, float]],
         constants: Mapping[str, tuple[float, ...]]) -> ChainQuad:
    """Pass ``plan``'s quad, with ``coords`` (name -> the texture's (x, y)) and ``constants``
    (name -> the value at every vertex) as extra arrays.  The last pass's is the one RetroArch
    feeds it, also where the runner draws it as into a window (turned over in y after the
    vertex program, ``plan.WINDOW_VERTICES``)."""
    vertices = SCREEN_VERTICES if plan.to_screen else FBO_VERTICES
    positions = np.array([(x, y, 0.0) for x, y in vertices], dtype=np.float32)
    lut = np.array([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)], dtype=np.float32)
    # the strip 0 1 2 3 as GL draws it: (0 1 2) and (2 1 3)
    return ChainQuad(
        "retroarch quad", positions, np.array([[0, 1, 2], [2, 1, 3]], dtype=np.uint32),
        texcoords=corners(tex_coords(plan.input_size, plan.input_texture)), tangents=lut,
        colors=np.ones((4, 4), dtype=np.float32),
        extra={
            **{name: np.tile(np.asarray(v, np.float32), (4, 1)) for name, v in constants.items()},
            **{name: corners(amount) for name, amount in coords.items()},
        },
    )  # fmt: skip


@dataclass
class NamedInputs:
    """Which textures' coordinates a pass's vertex program reads by name, and where."""

    #: the attribute locations, each to a mesh array or to the name of an input fed by name
    #: (ROUTING's entries where no such input took the location)
    routing: dict[int, str]
    #: input name -> the texture whose coordinates it reads: "ORIG", "FEEDBACK", ("PREV", k)
    #: or ("PASS", j) (j 0-based)
    sources: dict[str, object]
    #: the other inputs without a semantic: each reads the value the driver sets by its name,
    #: if it sets one
    constants: list[str]


def named_inputs(vertex: HostProgram, number: int, aliases: Sequence[str]) -> NamedInputs:
    """The by-name feeds of pass ``number`` (1-based; ``aliases`` those of the earlier passes,
    "" where a pass has none)."""
    leaves = vertex.parameters
    declared = {v.cg_name for v in leaves}
    routing = dict(ROUTING)
    unnamed = [v for v in vertex.inputs() if v.semantic is None and v.binding is not None]
    # the semantics of the top-level inputs, as the driver's loop sees them
    top = {v.semantic for v in vertex.inputs() if not v.path and v.semantic}
    feeds: dict[str, str] = {}
    for semantics, name, array in BASE_BY_NAME:
        if not top.intersection(semantics):
            feeds[name] = array
    sources: dict[str, object] = {}

    def first(names: Sequence[str], source: object) -> None:
        for prefix in names:
            if f"{prefix}.tex_coord" in declared:
                sources[f"{prefix}.tex_coord"] = source
                return

    first(["ORIG", *([f"PASSPREV{number}"] if number > 1 else [])], "ORIG")
    first(["FEEDBACK"], "FEEDBACK")
    for k, prefix in enumerate(PREV_NAMES):
        first([prefix], ("PREV", k))
    for j in range(number - 1):
        alias = aliases[j] if j < len(aliases) else ""
        first([f"PASS{j + 1}", f"PASSPREV{number - (j + 1)}", *([alias] if alias else [])],
              ("PASS", j))  # fmt: skip
    constants: list[str] = []
    for v in unnamed:
        loc = _location(v)
        if loc is None:
            continue
        # a free slot reads what its name is fed, never ROUTING's array for the location
        routing[loc] = feeds.get(v.cg_name, v.cg_name)
        if v.cg_name not in feeds and v.cg_name not in sources:
            constants.append(v.cg_name)
    fed = {v.cg_name for v in unnamed}
    return NamedInputs(routing, {n: s for n, s in sources.items() if n in fed}, constants)


def _location(v: InterfaceVar) -> int | None:
    return attribute_location(v.binding) if v.binding else None


def reads_window_y(fragment: HostProgram) -> bool:
    """Whether a fragment program sees which way up its framebuffer's rows go: it reads WPOS
    or calls ``ddy``.  On a window Mesa turns both to GL's upward y; a runner drawing the
    window's raster order (the runners' ``flip_y``) would hand such a program downward ones, so
    it draws that pass upright instead."""
    from cgpy.ir.nodes import IntrinsicCall
    from cgpy.ir.walk import walk

    if any((v.semantic or "").upper() in ("WPOS", "WPOS0", "VPOS") for v in fragment.inputs()):
        return True
    program = getattr(fragment.compiled, "ir", None)
    if program is None:
        return True  # nothing to look into: keep the upright drawing
    for function in program.functions:
        if function.body is None:
            continue
        for node in walk(function.body):
            if isinstance(node, IntrinsicCall) and node.overload.name == "ddy":
                return True
    return False
