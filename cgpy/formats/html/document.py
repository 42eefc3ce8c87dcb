"""The data a web page needs to draw one lab scene: ``page_document``.

Everything is decided here, in Python, the way ``cgpy run`` decides it; the page only repeats
the arithmetic that changes while a person looks (the camera's state matrices, the values of
the controls).  The document is plain JSON:

* ``passes``: the programs to draw, in order (a lab scene has one, drawn into the canvas;
  a multi-pass source would list more, each with its target), each with its GLSL ES 3.00
  text, ``attributes`` (GLSL name, mesh array or constant value), ``uniforms`` (GLSL name,
  kind, count, exported value, and either ``state``: which matrix of the camera's, as the
  page computes it, or ``control``: how a person changes it) and ``samplers``;
* ``mesh``: base64 little-endian float32 arrays and uint32 indices;
* ``textures``: PNG images (top row first, as in the file; the page uploads them bottom row
  first, as ``cgpy run`` does) with their filters;
* ``camera``, ``size``, ``clear``, ``animation`` and the Cg ``sources``.

A state matrix is named as ``cgpy.runtime.host.state`` names it: ``matrix`` (MODELVIEW,
PROJECTION, TEXTURE, MODELVIEW_PROJECTION), ``unit``, ``xform`` (IDENTITY, TRANSPOSE,
INVERSE, INVERSE_TRANSPOSE) and the block of it the uniform takes: ``rows`` rows from row
``row``, ``cols`` columns.  ``state_values`` evaluates a document's state uniforms with
NumPy, the reference the page's JavaScript is tested against.
"""

from __future__ import annotations

import base64
import io
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from cgpy.core.diagnostics import Diagnostic, error
from cgpy.formats.html.controls import control_for
from cgpy.ir.types import ArrayType, MatrixType, ScalarKind, VectorType
from cgpy.runtime.assets.images import load_texture
from cgpy.runtime.assets.meshes import Mesh, load_mesh
from cgpy.runtime.host.animation import scene_frames
from cgpy.runtime.host.params import Bindings, BoundUniform, HostProgram, base_kind, scene_bindings
from cgpy.runtime.host.renderer import missing_attribute, parse_routing
from cgpy.runtime.host.scene import Scene
from cgpy.runtime.host.state import (
    Camera,
    GLState,
    StateMatrix,
    StateTransform,
    parse_state_binding,
    parse_state_semantic,
    state_matrix,
)

#: the GLSL target the page's programs are written in
TARGET = "glsl-es"
#: what ``cgpy export`` reads: a scene file, a vertex and a fragment program, a RetroArch
#: preset (``cgpy.formats.html.chain``), a CgFX effect (``cgpy.formats.html.effect``)
SUPPORTED_SUFFIXES = (".toml", ".cg", ".cgp", ".cgfx", ".fx")
#: inputs the export knows of but cannot write yet (their issues are open)
NOT_YET: dict[str, str] = {}


def unsupported_input(path: str) -> Diagnostic | None:
    """The error for an input ``cgpy export`` cannot export yet, or None."""
    what = NOT_YET.get(Path(path).suffix.lower())
    if what is None:
        return None
    return error(
        "E3050",
        f"cannot export {what} yet: '{path}'; cgpy export writes lab scenes "
        "(SCENE.toml, or VERTEX.cg FRAGMENT.cg) and RetroArch presets (PRESET.cgp --input FRAME)",
    ).diagnostics[0]


def _numbers(values: Any) -> list[float | str]:
    """Values for JSON, which has no NaN or infinity: those as the strings JavaScript's
    ``Number()`` reads back (``"NaN"``, ``"Infinity"``, ``"-Infinity"``)."""
    out: list[float | str] = []
    for v in values:
        f = float(v)
        if math.isfinite(f):
            out.append(f)
        else:
            out.append("NaN" if math.isnan(f) else "Infinity" if f > 0 else "-Infinity")
    return out


def _b64(data: bytes) -> str:
    return base64.b64encode(data).decode("ascii")


def _kind(bound: BoundUniform) -> str:
    kind = base_kind(bound.var.type)
    if kind is ScalarKind.BOOL:
        return "bool"
    if kind is ScalarKind.INT:
        return "int"
    return "float"


def _state_block(var_type: Any) -> tuple[int, int]:
    """How many rows and columns of a state matrix a uniform of ``var_type`` takes (the
    shapes ``cgpy.runtime.host.params`` binds)."""
    if isinstance(var_type, MatrixType):
        return var_type.rows, var_type.cols
    if isinstance(var_type, VectorType):
        return 1, var_type.size
    if isinstance(var_type, ArrayType) and isinstance(var_type.element, VectorType):
        return var_type.size, var_type.element.size
    return 4, 4


def _state_plan(bound: BoundUniform, scene: Scene) -> dict[str, Any] | None:
    if bound.source == "state":
        matrix, xform = parse_state_binding(scene.state[bound.var.cg_name])
        return {"matrix": matrix.value, "unit": 0, "xform": xform.value,
                "row": 0, "rows": 4, "cols": 4}  # fmt: skip
    if bound.source == "semantic":
        ref = parse_state_semantic(bound.var.semantic or "")
        rows, cols = _state_block(bound.var.type)
        return {"matrix": ref.matrix.value, "unit": ref.unit, "xform": ref.xform.value,
                "row": ref.rows[0], "rows": rows, "cols": cols}  # fmt: skip
    return None


def state_values(plan: Mapping[str, Any], camera: Camera, size: Sequence[int]) -> np.ndarray:
    """The flat value a state plan gives at ``camera`` (NumPy, float64)."""
    state = GLState.from_camera(camera, int(size[0]), int(size[1]))
    which = StateMatrix(plan["matrix"])
    full = state_matrix(state, which, StateTransform(plan["xform"]))
    r0 = int(plan["row"])
    return full[r0 : r0 + int(plan["rows"]), : int(plan["cols"])].ravel()


def _uniforms(
    bindings: Bindings,
    programs: Sequence[HostProgram],
    names: Sequence[Mapping[Any, str]],
    scene: Scene,
    user: Mapping[str, Sequence[float]],
    sources: Sequence[str],
) -> list[dict[str, Any]]:
    """The uniform plan of the one pass: one entry per GLSL name (the stages share them)."""
    out: dict[str, dict[str, Any]] = {}
    for b in bindings.uniforms:
        name = names[b.program].get(b.var, b.var.cg_name)
        if name in out:
            prev = np.asarray([float(v) for v in out[name]["value"]])
            if prev.shape != b.value.shape or not np.array_equal(prev, b.value):
                raise error(
                    "E3031",
                    f"uniform '{b.var.cg_name}' has different values in {programs[0].label} and "
                    f"{programs[1].label}; cgpy's GLSL links both stages into one program, "
                    "where same-named uniforms are one",
                )
            continue
        kind = _kind(b)
        entry: dict[str, Any] = {
            "name": name,
            "cg": b.var.cg_name,
            "stage": programs[b.program].stage.value,
            "kind": kind,
            "type": b.var.type.cg_name,
            "source": b.source,
            "value": _numbers(b.value),
            "normalize": b.var.cg_name in scene.normalize,
            "orbit": b.var.cg_name == scene.orbit_light,
        }
        state = _state_plan(b, scene)
        if state is not None:
            entry["state"] = state
        else:
            # the control starts where the user's value was, before --normalize
            start = [float(v) for v in user.get(b.var.cg_name, b.value)]
            entry["start"] = _numbers(start)
            control = control_for(
                b.var.cg_name, kind, start, sources=sources,
                direction=bool(entry["normalize"] or entry["orbit"]),
            )  # fmt: skip
            if control is not None:
                entry["control"] = control
        out[name] = entry
    return list(out.values())


def _png(image: np.ndarray) -> bytes:
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(image, "RGBA").save(buffer, format="PNG", optimize=True)
    return buffer.getvalue()


def _textures(
    bindings: Bindings, names: Sequence[Mapping[Any, str]]
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """The samplers of the pass (in ``cgpy run``'s unit order) and the textures they read."""
    textures: list[dict[str, Any]] = []
    index: dict[tuple[str, str], int] = {}
    samplers: list[dict[str, Any]] = []
    seen: set[str] = set()
    for s in bindings.samplers:
        name = names[s.program].get(s.var, s.var.cg_name)
        if name in seen:
            continue
        seen.add(name)
        texture = None
        if s.texture is not None:
            first = s.texture.paths[0]  # a 2D image: the page binds no other kind yet
            key = (first, s.texture.filter)
            if key not in index:
                image = load_texture(first)  # bottom row first, as cgpy run uploads it
                # the PNG keeps the file's top row first; the page uploads it flipped (FLIP_Y)
                index[key] = len(textures)
                textures.append({
                    "name": Path(first).name,
                    "width": int(image.shape[1]),
                    "height": int(image.shape[0]),
                    "filter": s.texture.filter,
                    "png": _b64(_png(image[::-1])),
                })  # fmt: skip
            texture = index[key]
        samplers.append({"name": name, "cg": s.var.cg_name, "texture": texture})
    return samplers, textures


def _attributes(
    vertex: HostProgram, names: Mapping[Any, str], locations: Mapping[Any, int | None],
    mesh: Mesh, scene: Scene,
) -> tuple[list[dict[str, Any]], dict[str, Any], list[Diagnostic]]:  # fmt: skip
    """The vertex inputs (by name, location, and what feeds them) and the mesh arrays."""
    routing = parse_routing(scene.attributes)
    attributes: list[dict[str, Any]] = []
    arrays: dict[str, Any] = {}
    warnings: list[Diagnostic] = []
    seen: set[str] = set()
    for var in vertex.inputs():
        name = names.get(var, var.cg_name)
        location = locations.get(var)
        if name in seen or location is None:
            continue
        seen.add(name)
        source = routing.get(location)
        data = mesh.attribute(source) if source else None
        if data is not None and source is not None:
            if source not in arrays:
                flat = np.ascontiguousarray(data, dtype="<f4")
                arrays[source] = {"size": int(flat.shape[1]), "data": _b64(flat.tobytes())}
            attributes.append({"name": name, "location": location, "array": source})
        else:
            value, warning = missing_attribute(location, name, vertex.label, mesh.name, source)
            warnings.append(warning)
            attributes.append({"name": name, "location": location, "constant": list(value)})
    indices = np.ascontiguousarray(mesh.indices, dtype="<u4")
    mesh_doc = {
        "name": mesh.name,
        "vertices": mesh.vertex_count,
        "count": int(indices.size),
        "arrays": arrays,
        "indices": _b64(indices.tobytes()),
    }
    return attributes, mesh_doc, warnings


def _read_source(path: str | None) -> str:
    if path is None:
        return ""
    try:
        return Path(path).read_text(encoding="utf-8", errors="replace")
    except OSError:
        return ""


def page_document(
    scene: Scene, vertex: HostProgram, fragment: HostProgram, *, title: str | None = None
) -> tuple[dict[str, Any], list[Diagnostic]]:
    """The page's data for ``scene`` drawn with the pair, and the warnings ``cgpy run`` would
    print for it (unset uniforms, samplers without texture, attributes the mesh lacks)."""
    programs = (vertex, fragment)
    outputs = []
    for prog in programs:
        if prog.compiled is None:
            raise ValueError(f"{prog.label}: the page needs the compiled program")
        outputs.append(prog.compiled.glsl_output(TARGET))
    names = [{v: out.reflection.name(v) for v in out.reflection} for out in outputs]
    locations = {v: outputs[0].reflection.location(v) for v in outputs[0].reflection}
    mesh = load_mesh(scene.mesh)
    attributes, mesh_doc, warnings = _attributes(vertex, names[0], locations, mesh, scene)
    frame = next(iter(scene_frames(scene)))
    bindings = scene_bindings(scene, programs, frame)
    warnings = [*warnings, *bindings.warnings]
    texts = [_read_source(scene.vertex), _read_source(scene.fragment)]
    uniforms = _uniforms(bindings, programs, names, scene, frame.uniforms, texts)
    samplers, textures = _textures(bindings, names)
    cam = scene.camera
    label = title or Path(scene.source or scene.fragment or "scene").stem
    document = {
        "format": "cgpy-page",
        "version": 1,
        "kind": "scene",
        "title": label,
        "size": list(scene.size),
        "clear": list(scene.clear),
        "camera": {
            "eye": list(cam.eye), "center": list(cam.center), "up": list(cam.up),
            "fov": cam.fov, "near": cam.near, "far": cam.far,
            "rotate_y": cam.rotate_y, "rotate_x": cam.rotate_x,
        },  # fmt: skip
        "animation": {
            "frames": scene.frames, "spin": scene.spin,
            "orbit_light": scene.orbit_light, "fps": scene.fps,
        },  # fmt: skip
        "mesh": mesh_doc,
        "textures": textures,
        "passes": [
            {
                "name": "scene",
                "target": "canvas",
                "vertex": outputs[0].text,
                "fragment": outputs[1].text,
                "attributes": attributes,
                "uniforms": uniforms,
                "samplers": samplers,
            }
        ],
        "sources": [
            {"stage": "vertex", "name": Path(scene.vertex or "").name,
             "entry": scene.vertex_entry, "text": texts[0]},
            {"stage": "fragment", "name": Path(scene.fragment or "").name,
             "entry": scene.fragment_entry, "text": texts[1]},
        ],  # fmt: skip
        "scene": Path(scene.source).name if scene.source else None,
    }
    return document, warnings
