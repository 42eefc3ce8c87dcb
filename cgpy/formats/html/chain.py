"""The data a web page needs to run one RetroArch chain: ``chain_document``.

Everything the GL driver computes is computed here, with ``cgpy.runtime.chain``'s own code,
so that the page does what ``cgpy run PRESET.cgp`` does: the plan (``plan_chain``: sizes,
FBO textures, sampling), the quad of every pass (texture coordinates, the flipped last pass),
the uniform values (``pass_values`` / ``bind_pass``, the runner's) and the parameters
(``chain_parameters``).  The page only repeats what changes while a person looks: the
``#pragma parameter`` values (sliders) and ``IN.frame_count`` (Play).

The document (``kind: "chain"``) holds:

* ``passes``: per draw, the GLSL ES 3.00 text of both programs, ``attributes`` (GLSL name,
  location, quad array or constant; the arrays include the inputs RetroArch feeds by name,
  ``ORIG.tex_coord``, ``PASSPREV5.texture_size`` .., as ``cgpy run`` feeds them on its first
  frame), ``uniforms`` (GLSL name, Cg name, value; ``param``: the
  parameter whose slider sets it; ``frame_count_mod`` for ``IN.frame_count``), ``samplers``
  (GLSL name, the texture by name: ``frame``, ``fbo:K``, ``lut:NAME``, ``empty`` for the
  history before its first frame), the viewport it draws
  (``output``), its target (``fbo``: index into ``fbos``, or None for the canvas) and its
  ``quad`` (the runner's: flat vertex arrays and the two triangles' indices);
* ``frame``: the input frame as PNG (top row first, uploaded unflipped into the corner of a
  zeroed texture of ``texture_size``: its top row at t = 0, as the driver uploads it);
* ``fbos``: each FBO's texture size, image size, format, and the sampling its reader uses;
* ``luts``: the look-up textures as PNG with their sampling;
* ``parameters``: the sliders (default, min, max, step of the compiled ``#pragma
  parameter``, and the value exported);
* ``notes``: what the page does differently from the GL driver because WebGL2 cannot.

A sampling is ``{"filter": F, "wrap": [S, T]}``: F the runners' filter (``filter_name``:
linear, nearest, linear_mipmap_nearest, nearest_mipmap_nearest), S and T WebGL2 wrap names.
WebGL2 has no ``CLAMP_TO_BORDER``: along an axis where the image leaves part of its texture
empty, the page wraps with REPEAT, which reads the texture's far, empty texels where GL reads
the border (transparent black; an FBO's empty texels are its clear colour, transparent
black too);
along an axis the image fills, it clamps to the edge, and a note says so.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from cgpy.core.diagnostics import CgError, Diagnostic, Severity
from cgpy.formats.html.document import TARGET, _b64, _numbers, _read_source
from cgpy.runtime.chain.attributes import ChainQuad, named_inputs, quad
from cgpy.runtime.chain.plan import PassPlan, Sampling
from cgpy.runtime.chain.programs import PassPrograms, chain_defines, compile_pass
from cgpy.runtime.chain.runner import (
    PREV_NAMES,
    ROUTING,
    TexInfo,
    bind_pass,
    chain_parameters,
    driver_number,
    lut_image,
    lut_sampling,
    named_feeds,
    pass_values,
)
from cgpy.runtime.chain.spec import ChainSpec
from cgpy.runtime.chain.surfaces import filter_name
from cgpy.runtime.host.renderer import missing_attribute

_WRAP = {"clamp_to_edge": "CLAMP_TO_EDGE", "repeat": "REPEAT",
         "mirrored_repeat": "MIRRORED_REPEAT"}  # fmt: skip


def _png(image: np.ndarray) -> bytes:
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(image), "RGBA").save(buffer, format="PNG", optimize=True)
    return buffer.getvalue()


def _sampling(s: Sampling, image: tuple[int, int], texture: tuple[int, int], what: str,
              notes: list[str]) -> dict[str, Any]:  # fmt: skip
    """The page's sampling of a texture holding ``image`` in its corner; ``what`` (and the
    axes) goes into ``notes`` where clamp_to_border becomes CLAMP_TO_EDGE."""
    wraps = []
    edge = []
    for axis, (i, t) in enumerate(zip(image, texture, strict=True)):
        if s.wrap != "clamp_to_border":
            wraps.append(_WRAP[s.wrap])
        elif i < t:
            wraps.append("REPEAT")  # lands in the texture's empty texels, where GL's border is
        else:
            wraps.append("CLAMP_TO_EDGE")
            edge.append("xy"[axis])
    if edge:
        notes.append(f"{what} ({' and '.join(edge)})")
    return {"filter": filter_name(s), "wrap": wraps}


def _attributes(programs: PassPrograms, reflection: Any, mesh: ChainQuad,
                routing: dict[int, str]) -> list[dict[str, Any]]:  # fmt: skip
    """The vertex inputs of a pass: the quad's arrays by location (``routing``: the semantics'
    arrays and the inputs fed by name, as the runner routes them), or the constant GL gives
    an input nothing feeds (as the runners give it)."""
    out: list[dict[str, Any]] = []
    seen: set[str] = set()
    for var in programs.vertex.inputs():
        name = reflection.name(var)
        location = reflection.location(var)
        if name in seen or location is None:
            continue
        seen.add(name)
        source = routing.get(location)
        if source is not None and mesh.attribute(source) is not None:
            out.append({"name": name, "location": location, "array": source})
        else:
            value, _ = missing_attribute(location, name, programs.vertex.label, "quad", source)
            out.append({"name": name, "location": location, "constant": list(value)})
    return out


def _quad(mesh: ChainQuad, attributes: list[dict[str, Any]]) -> dict[str, list[float]]:
    """The pass's quad as the runner draws it (``attributes.quad``): the arrays the pass's
    ``attributes`` read, flat, four vertices; ``indices`` its two triangles."""
    out: dict[str, list[float]] = {}
    for name in sorted({*ROUTING.values(), *(a["array"] for a in attributes if "array" in a)}):
        data = mesh.attribute(name)
        if data is not None:
            out[name] = [float(x) for x in np.asarray(data, dtype=np.float32).ravel()]
    out["indices"] = [int(i) for i in mesh.indices.ravel()]
    return out


def chain_document(
    chain: ChainSpec,
    frame: np.ndarray,
    viewport: tuple[int, int],
    plans: Sequence[PassPlan],
    *,
    parameters: dict[str, float] | None = None,
    frame_count: int = 0,
    include_dirs: list[str] | None = None,
    title: str | None = None,
    frames_in_input: int = 1,
    arithmetic: str = "arbfp1",
) -> tuple[dict[str, Any], list[Diagnostic], list[str]]:
    """The page's data for ``chain`` run on ``frame`` ((h, w, 4) uint8, bottom row first, as
    ``read_frames`` gives it) into ``viewport``; the compiler's warnings; and the notes on
    what the page does differently (also in the document)."""
    frame_size = (int(frame.shape[1]), int(frame.shape[0]))
    texture_size = plans[0].input_texture
    defines = chain_defines(chain)
    compiled = [compile_pass(p.spec, defines, include_dirs, p.number - 1, arithmetic)
                for p in plans]  # fmt: skip
    warnings: list[Diagnostic] = [w for c in compiled for w in c.warnings]
    values_of = chain_parameters(chain, compiled, parameters or {}, warnings)
    notes: list[str] = []

    # every texture a pass may read, by the name the page knows it by
    orig = TexInfo("frame", frame_size, texture_size)
    # before any frame reaches them, the history textures are the driver's texture 0,
    # never written: zero (the page's "empty" texture), with the texture's full size
    prev = [TexInfo("empty", texture_size, texture_size) for _ in PREV_NAMES]
    fbos: list[dict[str, Any]] = []
    for k, plan in enumerate(plans):
        if plan.fbo_size is None:
            continue
        reader = plans[k + 1].input_sampling if k + 1 < len(plans) else plan.input_sampling
        fmt = "float" if plan.float_fbo else "srgb" if plan.srgb_fbo else "rgba8"
        fbos.append({
            "pass": k, "size": list(plan.fbo_size), "image": list(plan.output_size),
            "format": fmt,
            "sampling": _sampling(reader, plan.output_size, plan.fbo_size,
                                  f"the output of pass {k}", notes),
        })  # fmt: skip
    luts: list[dict[str, Any]] = []
    lut_tokens: dict[str, str] = {}
    for lut in chain.luts:
        image = lut_image(lut)  # the runner's: top row first, row 0 at t = 0
        size = (int(image.shape[1]), int(image.shape[0]))
        luts.append({"name": lut.name, "file": Path(lut.path).name, "size": list(size),
                     "sampling": _sampling(lut_sampling(lut), size, size,
                                           f"texture {lut.name}", notes),
                     "png": _b64(_png(image))})  # fmt: skip
        lut_tokens[lut.name] = f"lut:{lut.name}"

    passes: list[dict[str, Any]] = []
    aliases = [p.alias for p in chain.passes]
    outputs: list[TexInfo] = []
    source = orig
    fbo_index = 0
    for k, (plan, programs) in enumerate(zip(plans, compiled, strict=True)):
        outs = []
        for prog in (programs.vertex, programs.fragment):
            assert prog.compiled is not None
            try:
                outs.append(prog.compiled.glsl_output(TARGET))
            except CgError as e:
                what = "the stock pass" if plan.spec is None else \
                    f"pass {k} ({Path(plan.spec.shader).name})"
                head = Diagnostic(Severity.ERROR, "E3770",
                                  f"{what}: {prog.label} cannot be written in GLSL ES 3.00 "
                                  "for WebGL2", plan.spec.span("shader") if plan.spec else None)
                raise CgError([head, *e.diagnostics], e.sources) from None
        values, textures = pass_values(plan, chain, source, orig, outputs, prev, lut_tokens,
                                       values_of, frame_count)  # fmt: skip
        # the inputs the driver feeds by name (ORIG.tex_coord, PASSPREVn.texture_size, ...),
        # as the runner feeds them on the page's one frame
        inputs = named_inputs(programs.vertex, driver_number(plan, chain), aliases)
        coords, constants = named_feeds(inputs, orig, prev, outputs, values)
        mesh = quad(plan, coords, constants)
        attributes = _attributes(programs, outs[0].reflection, mesh, inputs.routing)
        bindings = bind_pass(programs, values, textures, source.texture)
        uniforms: dict[str, dict[str, Any]] = {}
        for b in bindings.uniforms:
            name = outs[b.program].reflection.name(b.var)
            if name in uniforms:
                continue
            entry: dict[str, Any] = {"name": name, "cg": b.var.cg_name,
                                     "value": _numbers(b.value.ravel())}  # fmt: skip
            cg = b.var.cg_name
            if cg in values_of and values.get(cg) == (float(values_of[cg]),):
                entry["param"] = cg  # the slider's value (pass_values gives it, unless an
                # IN.* or texture name of the driver's takes the name first)
            if b.var.cg_name == "IN.frame_count":
                entry["frame_count_mod"] = plan.spec.frame_count_mod if plan.spec else 0
            uniforms[name] = entry
        samplers = []
        seen: set[str] = set()
        for smp in bindings.samplers:
            name = outs[smp.program].reflection.name(smp.var)
            if name in seen:
                continue
            seen.add(name)
            samplers.append({"name": name, "cg": smp.var.cg_name,
                             "texture": str(smp.image)})  # fmt: skip
        label = "stock" if plan.spec is None else Path(plan.spec.shader).name
        target = None
        if plan.fbo_size is not None:
            target = fbo_index
            fbo_index += 1
        passes.append({
            "name": f"pass {k}: {label}" if plan.spec is not None else f"pass {k}: stock",
            "vertex": outs[0].text, "fragment": outs[1].text,
            "attributes": attributes,
            "uniforms": list(uniforms.values()), "samplers": samplers,
            "input": list(plan.input_size), "input_texture": list(plan.input_texture),
            "output": list(plan.output_size), "fbo": target, "quad": _quad(mesh, attributes),
        })  # fmt: skip
        if target is not None and plan.fbo_size is not None:
            source = TexInfo(f"fbo:{target}", plan.output_size, plan.fbo_size)
            outputs.append(source)

    frame_sampling = _sampling(plans[0].input_sampling, frame_size, texture_size,
                               "the input frame", notes)  # fmt: skip
    sliders = []
    declared: dict[str, Any] = {}
    for programs in compiled:
        for p in programs.pragma_parameters:
            declared.setdefault(p.name, p)
    for name, p in declared.items():
        value = float(values_of[name])
        sliders.append({"name": name, "label": p.label or name, "default": p.default,
                        "min": min(p.minimum, value), "max": max(p.maximum, value),
                        "step": p.step if p.step > 0 else (p.maximum - p.minimum) / 100 or 0.01,
                        "start": value})  # fmt: skip
    if notes:
        notes[:] = [
            "clamp_to_border where an image fills its texture: WebGL2 has no border colour, "
            "so the page clamps to the edge there (a texel read outside the image is its "
            "edge's, not transparent black): " + ", ".join(notes)
        ]
    if any(f["format"] == "float" for f in fbos):
        notes.append("float framebuffers need WebGL2's EXT_color_buffer_float (and "
                     "OES_texture_float_linear to filter them linearly); the page says so "
                     "where the browser lacks them and falls back to half floats or RGBA8")
    reads_prev = any(u["cg"].split(".", 1)[0] in PREV_NAMES
                     for p in passes for u in [*p["uniforms"], *p["samplers"]])  # fmt: skip
    if reads_prev:
        history = ("PREV, PREV1 .. PREV6 (history): the page runs one frame, the first of the "
                   "input; each PREVn is the driver's frame texture 0, which no frame has "
                   "reached yet (transparent black), with the texture's full size, as "
                   "RetroArch sets them before it has history (cgpy run's first frame)")
    else:
        history = "the page runs one frame, the first of the input (no pass reads PREV)"
    if frames_in_input > 1:
        history += f"; the input has {frames_in_input} frames, the page holds the first"
    sources = []
    if chain.source is not None:
        sources.append({"name": Path(chain.source).name, "text": _read_source(chain.source)})
    for spec in chain.passes:
        if not any(s["name"] == Path(spec.shader).name for s in sources):
            sources.append({"name": Path(spec.shader).name, "text": _read_source(spec.shader)})
    label = title or Path(chain.source or chain.passes[0].shader).stem
    kept = list(dict.fromkeys(notes))
    document: dict[str, Any] = {
        "format": "cgpy-page",
        "version": 1,
        "kind": "chain",
        "title": label,
        "preset": Path(chain.source).name if chain.source else Path(chain.passes[0].shader).name,
        "size": list(viewport),
        "frame": {"size": list(frame_size), "texture_size": list(texture_size),
                  "sampling": frame_sampling,
                  "png": _b64(_png(frame[::-1]))},  # fmt: skip
        "frame_count": frame_count,
        "fbos": fbos,
        "luts": luts,
        "passes": passes,
        "parameters": sliders,
        "notes": kept,
        "history": history,
        "sources": sources,
    }
    return document, warnings, kept
