"""The data a web page needs to draw a CgFX technique: ``effect_document``.

A technique becomes the scene page's list of passes (``page.js`` draws them in order into the
canvas, the first clearing it), each with its GLSL ES 3.00 programs and its ``RenderState``
written out for WebGL2 calls (``state``).  Each pass's uniforms say where their value comes
from: an SAS matrix (``state``, ``matrix`` one of World/View/Projection and their products as
``cgpy.runtime.host.sas`` names them; the page computes it from the camera with the scene
page's matrix code), the effect parameter a compile argument or a global names (``param``:
every pass that reads it shares its one control), or a fixed value (a compile argument that is
an expression, Time, ViewportPixelSize).  Textures come from ``ResourceName`` as
``cgpy run`` loads them.  What WebGL2 cannot do (polygon modes) is a ``notes`` line.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from cgpy.core.diagnostics import Diagnostic
from cgpy.formats.html.controls import control_for
from cgpy.formats.html.document import (
    TARGET,
    _attributes,
    _kind,
    _numbers,
    _read_source,
    _state_block,
    _textures,
)
from cgpy.runtime.assets.meshes import load_mesh
from cgpy.runtime.gpu.glstate import with_alpha_test
from cgpy.runtime.host.animation import scene_frames
from cgpy.runtime.host.effect import EffectPlan
from cgpy.runtime.host.render_state import PolygonMode, RenderState
from cgpy.runtime.host.sas import SAS_ALIASES, sas_entry
from cgpy.runtime.host.scene import Scene

#: the SAS base matrices as the page names them (``page.js``'s ``sasMatrix``)
_SAS_BASES = ("WorldViewProjection", "ViewProjection", "WorldView", "World", "View", "Projection")
_SAS_XFORMS = (("InverseTranspose", "INVERSE_TRANSPOSE"), ("Inverse", "INVERSE"),
               ("Transpose", "TRANSPOSE"), ("", "IDENTITY"))  # fmt: skip


def _sas_plan(semantic: str | None, var_type: Any) -> dict[str, Any] | None:
    """The page's plan for an SAS matrix semantic, or None (not a matrix of the table)."""
    entry = sas_entry(semantic)
    if entry is None or entry.cg_type != "float4x4":
        return None
    name = SAS_ALIASES.get(entry.name, entry.name)
    for suffix, xform in _SAS_XFORMS:
        base = name[: len(name) - len(suffix)] if suffix else name
        if name.endswith(suffix) and base in _SAS_BASES:
            rows, cols = _state_block(var_type)
            return {"matrix": "SAS_" + base.upper(), "unit": 0, "xform": xform,
                    "row": 0, "rows": rows, "cols": cols}  # fmt: skip
    return None


def webgl_state(state: RenderState) -> dict[str, Any]:
    """``state`` as the page's WebGL2 calls take it (GL enum names)."""

    def stencil(face: Any) -> dict[str, Any]:
        return {"func": face.func.name, "ref": face.ref, "mask": face.value_mask,
                "write_mask": face.write_mask, "fail": face.fail.name,
                "depth_fail": face.depth_fail.name, "depth_pass": face.depth_pass.name}  # fmt: skip

    return {
        "depth_test": state.depth_test, "depth_func": state.depth_func.name,
        "depth_mask": state.depth_mask, "cull_face": state.cull_face,
        "cull_mode": state.cull_mode.name, "front_face": state.front_face.name,
        "blend": state.blend,
        "blend_func": [state.blend_src_rgb.name, state.blend_dst_rgb.name,
                       state.blend_src_alpha.name, state.blend_dst_alpha.name],
        "blend_equation": [state.blend_equation_rgb.name, state.blend_equation_alpha.name],
        "blend_color": list(state.blend_color), "color_mask": list(state.color_mask),
        "polygon_offset_fill": state.polygon_offset_fill,
        "polygon_offset": list(state.polygon_offset),
        "stencil_test": state.stencil_test,
        "stencil_front": stencil(state.stencil_front),
        "stencil_back": stencil(state.stencil_back),
    }  # fmt: skip


def _fragment_text(fragment: Any, output: Any, state: RenderState) -> str:
    """The fragment GLSL ES with the alpha test where ``state`` asks (as the GPU runner)."""
    if not state.alpha_test_active:
        return output.text
    color = [v for v in fragment.outputs() if v.binding in ("COLOR0", "COLOR")]
    if not color:
        return output.text
    return with_alpha_test(output.text, output.reflection.name(color[0]), state)


def effect_document(
    scene: Scene, plan: EffectPlan, *, title: str | None = None
) -> tuple[dict[str, Any], list[Diagnostic], list[str]]:
    """The page's data for ``plan`` drawn in ``scene``, the warnings ``cgpy run`` would print
    and notes on what the page draws differently (WebGL2 lacks it)."""
    effect_path = plan.compiled.path
    text = _read_source(effect_path)
    mesh = load_mesh(scene.mesh)
    frame = next(iter(scene_frames(scene)))
    warnings: list[Diagnostic] = list(plan.warnings)
    notes: list[str] = []
    passes: list[dict[str, Any]] = []
    textures: list[dict[str, Any]] = []
    texture_index: dict[str, int] = {}
    mesh_doc: dict[str, Any] | None = None
    for k, p in enumerate(plan.passes):
        outputs = [prog.compiled.glsl_output(TARGET) for prog in (p.vertex, p.fragment)]
        names = [{v: out.reflection.name(v) for v in out.reflection} for out in outputs]
        locations = {v: outputs[0].reflection.location(v) for v in outputs[0].reflection}
        attributes, pass_mesh, missing = _attributes(p.vertex, names[0], locations, mesh, scene)
        if mesh_doc is None:
            mesh_doc = pass_mesh
        mesh_doc["arrays"].update(pass_mesh["arrays"])  # each pass reads the arrays it needs
        bindings = plan.bindings(k, scene, frame, frame.uniforms)
        for w in [*missing, *bindings.warnings]:
            if all((w.code, w.message) != (x.code, x.message) for x in warnings):
                warnings.append(w)
        programs = (p.vertex, p.fragment)
        args = [{a.binds: a for a in stage if a.binds} for stage in p.args]
        uniforms: dict[str, dict[str, Any]] = {}
        for b in bindings.uniforms:
            name = names[b.program].get(b.var, b.var.cg_name)
            if name in uniforms:
                continue
            arg = args[b.program].get(b.var.cg_name)
            if arg is not None:
                bare = arg.text.strip() if arg.text.strip().isidentifier() else None
            else:
                bare = b.var.cg_name
            prm = plan.effect.parameter(bare) if bare else None
            kind = _kind(b)
            entry: dict[str, Any] = {
                "name": name, "cg": prm.name if prm is not None else b.var.cg_name,
                "stage": programs[b.program].stage.value, "kind": kind,
                "type": b.var.type.cg_name, "source": b.source, "value": _numbers(b.value),
                "normalize": False, "orbit": False,
            }  # fmt: skip
            sas = _sas_plan(prm.semantic if prm is not None else b.var.semantic, b.var.type)
            if sas is None and b.source == "state":
                from cgpy.formats.html.document import _state_plan

                sas = _state_plan(b, scene)
            user = scene.uniforms.get(entry["cg"]) or scene.uniforms.get(b.var.cg_name)
            if sas is not None:
                entry["state"] = sas
            elif prm is not None and sas_entry(prm.semantic) is None and user is None:
                entry["param"] = prm.name
                entry["start"] = entry["value"]
                control = control_for(prm.name, kind, [float(v) for v in b.value],
                                      sources=[text])  # fmt: skip
                if control is not None:
                    entry["control"] = control
            uniforms[name] = entry
        samplers, pass_textures = _textures(bindings, names)
        for s in samplers:  # one texture list for the page
            if s["texture"] is not None:
                t = pass_textures[s["texture"]]
                key = t["png"] + t["filter"]
                if key not in texture_index:
                    texture_index[key] = len(textures)
                    textures.append(t)
                s["texture"] = texture_index[key]
        if p.state.polygon_mode is not PolygonMode.FILL:
            notes.append(f"{p.label}: PolygonMode {p.state.polygon_mode.name} has no WebGL2 "
                         "equivalent; the page fills the triangles")  # fmt: skip
        passes.append({
            "name": p.source.name or f"pass {k}",
            "target": "canvas",
            "vertex": outputs[0].text,
            "fragment": _fragment_text(p.fragment, outputs[1], p.state),
            "attributes": attributes,
            "uniforms": list(uniforms.values()),
            "samplers": samplers,
            "state": webgl_state(p.state),
        })  # fmt: skip
    cam = scene.camera
    document = {
        "format": "cgpy-page", "version": 1, "kind": "scene",
        "title": title or Path(effect_path).stem,
        "size": list(scene.size), "clear": list(scene.clear),
        "camera": {
            "eye": list(cam.eye), "center": list(cam.center), "up": list(cam.up),
            "fov": cam.fov, "near": cam.near, "far": cam.far,
            "rotate_y": cam.rotate_y, "rotate_x": cam.rotate_x,
        },  # fmt: skip
        "animation": {"frames": 1, "spin": 0.0, "orbit_light": None, "fps": scene.fps},
        "mesh": mesh_doc,
        "textures": textures,
        "passes": passes,
        "sources": [{"stage": "effect", "name": Path(effect_path).name,
                     "entry": plan.technique.name or "", "text": text}],  # fmt: skip
        "scene": Path(effect_path).name,
        "effect": {"technique": plan.technique.name},
        "notes": notes,
    }
    return document, warnings, notes
