"""A CgFX technique made ready to draw: its passes' programs, render states, uniforms, textures.

What a CgFX host does with ``cgSetPassState`` and the effect's parameters, independent of the
runner that draws:

* **The technique**: the one named, or the first that validates (as the toolkit's demos
  pick it); none valid is E3725, with each technique's reason.
* **Render states** (``pass_states``): each pass starts from the runner's ``RenderState()``;
  a state an earlier pass set and this one does not is back at OpenGL's initial value, since
  the host calls ``cgResetPassState`` after each pass and the runtime's reset callbacks
  restore GL's defaults (depth test off among them).  States core OpenGL has no notion of
  (lighting, fog, texture environments, the fixed-function matrices...) are ignored with one
  W3720 each; other registered states the runners do not apply (line width, scissor, clip
  planes, clear values...) with one W3721 each.  Unknown states never get here: the effect
  does not compile (``cgpy.api.compile_effect``).
* **Uniforms** (``EffectPlan.bindings``): each effect parameter's value is the command line's
  ``--uniform`` for its name, else its SAS semantic's value for the frame
  (``cgpy.runtime.host.sas``; ``ModelViewProjection`` and the toolkit's other spellings
  included), else its default in the file.  An entry uniform gets its compile argument
  evaluated over those values (``effect_args``); a global the program reads, the parameter's
  value.
* **Textures**: a sampler reads the texture its ``sampler_state`` names, loaded from the
  ``ResourceName`` annotation (of the texture or the sampler) relative to the effect file
  (Pillow: PNG, JPEG, TGA, BMP, DDS); a missing file is E3723 at the annotation.  ``--texture
  NAME=IMAGE`` overrides it, NAME the sampler, its texture or the program's sampler.  Its
  ``MinFilter`` and ``WrapS`` pick the filter and wrap mode.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from cgpy.api import pass_statements
from cgpy.core.dataclass import dataclass, field, replace
from cgpy.core.diagnostics import CgError, Diagnostic, Severity, error
from cgpy.ir.effect import EffectStage
from cgpy.ir.types import ArrayType, SamplerType, component_count
from cgpy.runtime.host.effect_args import evaluate, evaluate_in_effect
from cgpy.runtime.host.fixed_function import fixed_function_vertex
from cgpy.runtime.host.params import Bindings, HostProgram, TextureSpec, bind_parameters
from cgpy.runtime.host.render_state import (
    BlendEquation,
    BlendFactor,
    CompareFunc,
    Face,
    PolygonMode,
    RenderState,
    StencilFace,
    StencilOp,
    Winding,
)
from cgpy.runtime.host.sas import SasFrame, sas_entry, sas_value
from cgpy.runtime.host.state import GLState, parse_state_binding, state_matrix

if TYPE_CHECKING:
    from cgpy.api import CompiledEffect
    from cgpy.ir import effect as fx
    from cgpy.runtime.host.animation import Frame
    from cgpy.runtime.host.scene import Scene

#: OpenGL's initial state: what cgResetPassState leaves a state a pass had set
GL_INITIAL = RenderState(depth_test=False)

#: states of the fixed-function pipeline (W3720), by prefix of their lower-case names
FIXED_FUNCTION_PREFIXES = (
    "light", "fog", "material", "texgen", "textureenv", "texturefactor", "colormaterial",
    "colorvertex", "shademode", "ambient", "specularenable", "localviewer", "normalizeenable",
    "rescalenormalenable", "autonormalenable", "texture1d", "texture2d", "texture3d",
    "texturerectangle", "texturecubemap", "texturetransform", "texturematrix", "modelview",
    "projectionmatrix", "projectiontransform", "viewtransform", "worldtransform", "colormatrix",
    "colortransform", "alphaop", "alphaarg", "colorop", "colorarg", "bumpenv", "resultarg",
    "texcoordindex", "wrap", "vertexblend", "indexedvertexblendenable", "tweenfactor",
    "rangefogenable", "pointscale", "pointsprite", "pointdistanceattenuation",
    "pointfadethresholdsize", "pointsizemin", "pointsizemax", "diffusematerialsource",
    "ambientmaterialsource", "emissivematerialsource", "specularmaterialsource", "clipping",
)  # fmt: skip


def _enum(kind: Any, value: Any) -> Any:
    try:
        return kind(int(value))
    except (ValueError, TypeError):
        names = ", ".join(m.name for m in kind)
        raise ValueError(f"{value!r} is no {kind.__name__} ({names})") from None


def _faces(face: Any) -> tuple[str, ...]:
    f = _enum(Face, face)
    return {Face.FRONT: ("stencil_front",), Face.BACK: ("stencil_back",)}.get(
        f, ("stencil_front", "stencil_back")
    )


Changes = dict[str, Any]
Setter = Callable[[tuple[float, ...], Changes, RenderState], None]


def _set(name: str, convert: Callable[[Any], Any] = bool) -> Setter:
    def setter(v: tuple[float, ...], out: Changes, cur: RenderState) -> None:
        out[name] = convert(v[0])

    return setter


def _blend_func(v: tuple[float, ...], out: Changes, cur: RenderState) -> None:
    src, dst = _enum(BlendFactor, v[0]), _enum(BlendFactor, v[1])
    out.update(blend_src_rgb=src, blend_dst_rgb=dst, blend_src_alpha=src, blend_dst_alpha=dst)


def _blend_func_separate(v: tuple[float, ...], out: Changes, cur: RenderState) -> None:
    keys = ("blend_src_rgb", "blend_dst_rgb", "blend_src_alpha", "blend_dst_alpha")
    out.update({k: _enum(BlendFactor, x) for k, x in zip(keys, v, strict=True)})


def _one_factor(*keys: str) -> Setter:
    def setter(v: tuple[float, ...], out: Changes, cur: RenderState) -> None:
        out.update({k: _enum(BlendFactor, v[0]) for k in keys})

    return setter


def _blend_equation(v: tuple[float, ...], out: Changes, cur: RenderState) -> None:
    eq = _enum(BlendEquation, v[0])
    out.update(blend_equation_rgb=eq, blend_equation_alpha=eq)


def _blend_equation_separate(v: tuple[float, ...], out: Changes, cur: RenderState) -> None:
    out.update(blend_equation_rgb=_enum(BlendEquation, v[0]),
               blend_equation_alpha=_enum(BlendEquation, v[1]))  # fmt: skip


def _stencil(faces: tuple[str, ...] | None, **what: Callable[[tuple[float, ...]], Any]) -> Setter:
    """A stencil state: ``faces`` None takes the face from the first value."""

    def setter(v: tuple[float, ...], out: Changes, cur: RenderState) -> None:
        targets, rest = (faces, v) if faces is not None else (_faces(v[0]), v[1:])
        for face in targets:
            current: StencilFace = out.get(face, getattr(cur, face))
            out[face] = replace(current, **{k: f(rest) for k, f in what.items()})

    return setter


def _func(i: int) -> Callable[[tuple[float, ...]], Any]:
    return lambda v: _enum(CompareFunc, v[i])


def _op(i: int) -> Callable[[tuple[float, ...]], Any]:
    return lambda v: _enum(StencilOp, v[i])


def _int(i: int) -> Callable[[tuple[float, ...]], Any]:
    return lambda v: int(v[i])


BOTH = ("stencil_front", "stencil_back")


def _polygon_mode(v: tuple[float, ...], out: Changes, cur: RenderState) -> None:
    mode = _enum(PolygonMode, v[-1])
    current = out.get("polygon_mode", cur.polygon_mode)
    # one face's mode: fine where it is the mode both faces have (`int2(Front, Fill)`, as the
    # FX Composer-era effects reset it); core OpenGL cannot give the two faces two modes
    if len(v) > 1 and _enum(Face, v[0]) is not Face.FRONT_AND_BACK and mode is not current:
        raise ValueError("core OpenGL sets the polygon mode of both faces together")
    out["polygon_mode"] = mode


def _alpha_func(v: tuple[float, ...], out: Changes, cur: RenderState) -> None:
    out["alpha_func"] = _enum(CompareFunc, v[0])
    if len(v) > 1:
        out["alpha_ref"] = float(v[1])


def _cull(v: tuple[float, ...], out: Changes, cur: RenderState) -> None:
    out["cull_mode"] = _enum(Face, v[0])


#: the states the runners apply, by lower-case canonical name (D3D-flavoured aliases too)
SETTERS: dict[str, Setter] = {
    "depthtestenable": _set("depth_test"),
    "zenable": _set("depth_test"),
    "depthfunc": _set("depth_func", lambda x: _enum(CompareFunc, x)),
    "zfunc": _set("depth_func", lambda x: _enum(CompareFunc, x)),
    "depthmask": _set("depth_mask"),
    "zwriteenable": _set("depth_mask"),
    "cullfaceenable": _set("cull_face"),
    "cullface": _cull,
    "cullmode": _cull,
    "frontface": _set("front_face", lambda x: _enum(Winding, x)),
    "blendenable": _set("blend"),
    "alphablendenable": _set("blend"),
    "blendfunc": _blend_func,
    "blendfuncseparate": _blend_func_separate,
    "srcblend": _one_factor("blend_src_rgb", "blend_src_alpha"),
    "destblend": _one_factor("blend_dst_rgb", "blend_dst_alpha"),
    "blendequation": _blend_equation,
    "blendop": _blend_equation,
    "blendequationseparate": _blend_equation_separate,
    "blendcolor": lambda v, out, cur: out.update(blend_color=tuple(float(x) for x in v[:4])),
    "colormask": lambda v, out, cur: out.update(color_mask=tuple(bool(x) for x in v[:4])),
    "colorwriteenable": lambda v, out, cur: out.update(color_mask=tuple(bool(x) for x in v[:4])),
    "polygonoffset": lambda v, out, cur: out.update(polygon_offset=(float(v[0]), float(v[1]))),
    "slopscaledepthbias": lambda v, out, cur: out.update(
        polygon_offset=(float(v[0]), out.get("polygon_offset", cur.polygon_offset)[1])
    ),
    "depthbias": lambda v, out, cur: out.update(
        polygon_offset=(out.get("polygon_offset", cur.polygon_offset)[0], float(v[0]))
    ),
    "polygonoffsetfillenable": _set("polygon_offset_fill"),
    "stenciltestenable": _set("stencil_test"),
    "stencilenable": _set("stencil_test"),
    "stencilfunc": _stencil(BOTH, func=_func(0), ref=_int(1), value_mask=_int(2)),
    "stencilop": _stencil(BOTH, fail=_op(0), depth_fail=_op(1), depth_pass=_op(2)),
    "stencilmask": _stencil(BOTH, write_mask=_int(0)),
    "stencilwritemask": _stencil(BOTH, write_mask=_int(0)),
    "stencilref": _stencil(BOTH, ref=_int(0)),
    "stencilfail": _stencil(BOTH, fail=_op(0)),
    "stencilzfail": _stencil(BOTH, depth_fail=_op(0)),
    "stencilpass": _stencil(BOTH, depth_pass=_op(0)),
    "stencilfuncseparate": _stencil(None, func=_func(0), ref=_int(1), value_mask=_int(2)),
    "stencilopseparate": _stencil(None, fail=_op(0), depth_fail=_op(1), depth_pass=_op(2)),
    "stencilmaskseparate": _stencil(None, write_mask=_int(0)),
    "polygonmode": _polygon_mode,
    "fillmode": _polygon_mode,
    "alphatestenable": _set("alpha_test"),
    "alphafunc": _alpha_func,
    "alpharef": _set("alpha_ref", float),
    "pointsize": _set("point_size", float),
}


@dataclass
class EffectPass:
    """One pass ready to draw."""

    label: str  # "pass 'forward'" or "pass 0"
    source: fx.Pass
    vertex: HostProgram
    fragment: HostProgram
    state: RenderState
    #: each stage's compile arguments (index 0 vertex, 1 fragment)
    args: tuple[list[fx.ProgramArg], list[fx.ProgramArg]]


@dataclass
class EffectPlan:
    """A technique of a compiled effect, ready to draw: its passes, in order."""

    compiled: CompiledEffect
    technique: fx.Technique
    passes: list[EffectPass]
    warnings: list[Diagnostic] = field(default_factory=list)

    @property
    def effect(self) -> fx.Effect:
        return self.compiled.effect

    @property
    def folder(self) -> Path:
        return Path(self.compiled.path).resolve().parent

    def parameter_values(
        self,
        overrides: Mapping[str, tuple[float, ...]],
        sas: SasFrame | None,
        state: Mapping[str, str] | None = None,
    ) -> dict[str, np.ndarray]:
        """Every numeric effect parameter's value: a ``--state`` matrix binding (given the
        frame, ``sas``), the override, its SAS semantic, its default."""
        values: dict[str, np.ndarray] = {}
        for prm in self.effect.parameters:
            if state and prm.name in state and sas is not None:
                values[prm.name] = _state_matrix_value(prm, state[prm.name], sas)
                continue
            if prm.name in overrides:
                values[prm.name] = np.asarray(overrides[prm.name], dtype=np.float64)
                continue
            entry = sas_entry(prm.semantic)
            if entry is not None and sas is not None:
                if entry.cg_type != prm.type.replace("half", "float") or prm.dims:
                    raise error(
                        "E3721",
                        f"effect parameter '{prm.name}' : {prm.semantic}: the SAS semantic "
                        f"{entry.name} is a {entry.cg_type}, but '{prm.name}' is {prm.type}",
                        prm.span,
                    )
                values[prm.name] = sas_value(entry, sas)
                continue
            flat = _flat(prm.default)
            if flat is not None:
                values[prm.name] = flat
        return values

    def bindings(
        self, index: int, scene: Scene, frame: Frame, overrides: Mapping[str, tuple[float, ...]]
    ) -> Bindings:
        """Every parameter of pass ``index``'s programs for one frame of ``scene``."""
        p = self.passes[index]
        width, height = scene.size
        sas = SasFrame(frame.camera, width, height, time=frame.index / scene.fps)
        values = self.parameter_values(overrides, sas, scene.state)
        uniforms: dict[str, tuple[float, ...]] = {}
        textures: dict[str, TextureSpec] = {}
        for program, args in zip((p.vertex, p.fragment), p.args, strict=True):
            by_name = {a.binds: a for a in args if a.binds}
            for var in program.uniforms():
                arg = by_name.get(var.cg_name)
                if _is_sampler(var.type):
                    sampler = _bare_name(arg) if arg is not None else var.cg_name
                    spec = self.texture_for(var.cg_name, sampler, scene)
                    if spec is not None:
                        textures[var.cg_name] = spec
                    continue
                if var.cg_name in frame.uniforms:
                    continue  # the command line names the program's uniform itself
                member = self._member_of_argument(var, by_name, program, values)
                if arg is not None:
                    uniforms[var.cg_name] = self._argument(arg, var, values, program.label)
                elif member is not None:
                    uniforms[var.cg_name] = member
                elif var.cg_name in values:
                    uniforms[var.cg_name] = tuple(values[var.cg_name])
        names = {v.cg_name for prog in (p.vertex, p.fragment) for v in prog.uniforms()}
        uniforms.update({k: v for k, v in frame.uniforms.items() if k in names})
        unknown = [k for k in frame.uniforms if k not in names and k not in values]
        if unknown:
            uniforms[unknown[0]] = frame.uniforms[unknown[0]]  # bind_parameters says E3020
        return bind_parameters(
            (p.vertex, p.fragment),
            GLState.from_camera(frame.camera, width, height),
            uniforms=uniforms,
            # an effect parameter's binding reached the program through ``values``; a name
            # that is neither is passed on for bind_parameters to say so (E3020)
            state_bindings={k: v for k, v in scene.state.items()
                            if k in names or k not in values},  # fmt: skip
            normalize=scene.normalize,
            textures=textures,
            sas=sas,
        )

    @staticmethod
    def _member_of_argument(
        var: Any, by_name: Mapping[str, fx.ProgramArg], program: Any,
        values: Mapping[str, np.ndarray],
    ) -> tuple[float, ...] | None:
        """A member of a struct uniform that is a struct effect parameter, or whose compile
        argument is one (``compile glslf main(spot)`` for ``uniform Light l``: ``l.c`` is
        ``spot``'s ``c``): its components in the parameter's value, the members laid out in
        order."""
        root = var.cg_name.split(".", 1)[0].split("[", 1)[0]
        if root == var.cg_name:
            return None
        arg = by_name.get(root)
        source = _bare_name(arg) if arg is not None else root
        if source is None or source not in values:
            return None
        offset = 0
        for leaf in program.uniforms():
            if leaf.cg_name == var.cg_name:
                n = component_count(leaf.type)
                flat = values[source]
                return tuple(float(x) for x in flat[offset : offset + n]) if (
                    offset + n <= flat.size
                ) else None
            if leaf.cg_name.startswith((root + ".", root + "[")) and not _is_sampler(leaf.type):
                offset += component_count(leaf.type)
        return None

    def _argument(
        self, arg: fx.ProgramArg, var: Any, values: Mapping[str, np.ndarray], label: str
    ) -> tuple[float, ...]:
        if arg.value is not None and not arg.parameters:
            value = _flat(arg.value)
        else:
            try:
                value = evaluate(arg.text, values)
            except ValueError as simple:
                value = self._in_effect(arg, var, values, simple)
        assert value is not None
        want = None if isinstance(var.type, ArrayType) else component_count(var.type)
        if want is not None and want and value.size != want:
            raise error(
                "E3722",
                f"compile argument '{arg.text}' has {value.size} component"
                f"{'s' if value.size != 1 else ''}, but '{var.cg_name}' of {label} is "
                f"{var.type.cg_name} ({want})",
                arg.span,
            )
        return tuple(float(x) for x in value)

    def _in_effect(
        self, arg: fx.ProgramArg, var: Any, values: Mapping[str, np.ndarray], why: ValueError
    ) -> np.ndarray:
        """An argument the plain evaluator cannot take (a call of one of the effect's
        functions), run by the NumPy backend inside the effect's source."""
        try:
            return evaluate_in_effect(self.compiled.path, arg.text, var.type.cg_name, values)
        except ValueError as e:
            detail = str(e)
        except CgError as e:  # not Cg either: the simple evaluator's reason is the clearer
            detail = f"{why} ({e.diagnostics[0].message})"
        raise error("E3722", f"compile argument for '{var.cg_name}': {detail}", arg.span)

    def texture_for(self, var_name: str, sampler: str | None, scene: Scene) -> TextureSpec | None:
        """The texture of a program's sampler: an override, else the effect's resource."""
        prm = self.effect.parameter(sampler) if sampler else None
        texture_name = prm.sampler_state.texture if prm and prm.sampler_state else None
        filt, wrap = _sampling(prm)
        for key in (var_name, sampler, texture_name):
            if key and key in scene.textures:
                given = scene.textures[key]
                return replace(given, filter=filt, wrap=wrap) if scene_default(given) else given
        for name in (texture_name, sampler):
            holder = self.effect.parameter(name) if name else None
            note = holder.annotation("ResourceName") if holder is not None else None
            if note is None or not isinstance(note.value, str) or not note.value:
                continue
            path = self.folder / note.value
            if not path.is_file():
                raise error(
                    "E3723",
                    f"texture '{holder.name if holder else name}': ResourceName "
                    f"'{note.value}' is no file ({path})",
                    note.span,
                )
            return TextureSpec(str(path), filt, wrap)
        return None


def _state_matrix_value(prm: fx.EffectParameter, text: str, sas: SasFrame) -> np.ndarray:
    """``--state NAME=MATRIX[:XFORM]`` for an effect parameter: what
    ``cgGLSetStateMatrixParameter`` gives it under the lab's GL matrices for the frame."""
    try:
        which, xform = parse_state_binding(text)
    except ValueError as e:
        raise error("E3022", f"--state {prm.name}={text}: {e}") from None
    if prm.type not in ("float4x4", "half4x4") or prm.dims:
        raise error(
            "E3022",
            f"--state {prm.name}: cgGLSetStateMatrixParameter needs a float4x4, but effect "
            f"parameter '{prm.name}' is {prm.type}",
            prm.span,
        )
    gl = GLState.from_camera(sas.camera, sas.width, sas.height)
    return np.ascontiguousarray(state_matrix(gl, which, xform)).ravel()


def scene_default(spec: TextureSpec) -> bool:
    """Whether a ``--texture`` came without ``--filter``/``--wrap`` (the sampler's own then)."""
    return spec.filter == "linear" and spec.wrap == "repeat"


_MIPMAP_FILTERS = {0x2700, 0x2701, 0x2702, 0x2703}


def _sampling(prm: fx.EffectParameter | None) -> tuple[str, str]:
    """(filter, wrap) of a sampler's ``sampler_state``: MinFilter and WrapS (AddressU)."""
    filt, wrap = "linear", "repeat"
    if prm is None or prm.sampler_state is None:
        return filt, wrap
    s = prm.sampler_state
    minf = s.state("MinFilter")
    if minf is not None and isinstance(minf.value.value, (int, float)):
        v = int(minf.value.value)
        filt = "mipmap" if v in _MIPMAP_FILTERS else "nearest" if v == 0x2600 else "linear"
    for name in ("WrapS", "AddressU"):
        w = s.state(name)
        if w is not None and isinstance(w.value.value, (int, float)):
            wrap = "repeat" if int(w.value.value) in (0x2901, 0x8370) else "clamp"
    return filt, wrap


def _flat(value: Any) -> np.ndarray | None:
    if isinstance(value, bool):
        return np.array([1.0 if value else 0.0])
    if isinstance(value, (int, float)):
        return np.array([float(value)])
    if isinstance(value, tuple) and all(isinstance(x, (bool, int, float)) for x in value):
        return np.array([float(x) for x in value])
    return None


def _is_sampler(t: Any) -> bool:
    while isinstance(t, ArrayType):
        t = t.element
    return isinstance(t, SamplerType)


def _bare_name(arg: fx.ProgramArg) -> str | None:
    text = arg.text.strip()
    return text if text.isidentifier() else None


def _state_value(s: fx.StateAssignment, values: Mapping[str, np.ndarray]) -> tuple[float, ...]:
    v = s.value.value
    flat = _flat(v)
    if flat is None:
        flat = evaluate(s.value.text, values)
    return tuple(float(x) for x in flat)


def pass_states(
    passes: list[fx.Pass], values: Mapping[str, np.ndarray]
) -> tuple[list[RenderState], list[Diagnostic]]:
    """Each pass's ``RenderState`` and the warnings for the states ignored (once a name)."""
    out: list[RenderState] = []
    warned: set[str] = set()
    warnings: list[Diagnostic] = []
    touched: set[str] = set()
    for p in passes:
        base = RenderState()
        reset = {k: getattr(GL_INITIAL, k) for k in touched}
        current = replace(base, **reset)
        changes: Changes = {}
        for s in p.render_states:
            name = (s.canonical or s.name).lower()
            setter = SETTERS.get(name)
            if setter is None:
                if s.type in ("texture", "program") or name in warned:
                    continue
                warned.add(name)
                if name.startswith(FIXED_FUNCTION_PREFIXES):
                    warnings.append(Diagnostic(
                        Severity.WARNING, "W3720", f"state '{s.name}' ignored: a fixed-function "
                        "state, which core OpenGL has no notion of", s.span,
                    ))  # fmt: skip
                else:
                    warnings.append(Diagnostic(
                        Severity.WARNING, "W3721",
                        f"state '{s.name}' ignored: cgpy's runners do not apply it", s.span,
                    ))  # fmt: skip
                continue
            try:
                setter(_state_value(s, values), changes, replace(current, **changes))
            except (ValueError, IndexError) as e:
                raise error("E3727", f"state '{s.name}' = {s.value.text}: {e}", s.span) from None
        state = replace(current, **changes)
        touched |= set(changes)
        problems = state.problems()
        if problems:
            raise error("E3727", f"pass states: {problems[0]}", p.span)
        out.append(state)
    return out, warnings


def plan_effect(compiled: CompiledEffect, technique: str | None = None) -> EffectPlan:
    """The technique named (None: the first that validates), ready to draw."""
    effect = compiled.effect
    if technique is not None:
        chosen = effect.technique(technique)
        if chosen is None:
            names = ", ".join(t.name or "(unnamed)" for t in effect.techniques) or "none"
            raise error("E3724", f"{compiled.path}: no technique '{technique}' (the effect "
                        f"has: {names})")  # fmt: skip
        if not chosen.valid:
            raise CgError([Diagnostic(Severity.ERROR, "E3725",
                                      f"technique '{technique}' does not validate",
                                      chosen.span, tuple(chosen.problems))])  # fmt: skip
    else:
        found = effect.first_valid_technique()
        if found is None:
            notes = tuple(f"technique '{t.name or '(unnamed)'}': {t.problems[0]}"
                          for t in effect.techniques if t.problems)  # fmt: skip
            span = effect.techniques[0].span if effect.techniques else None
            raise CgError([Diagnostic(Severity.ERROR, "E3725",
                                      f"{compiled.path}: no technique validates", span,
                                      notes or ("the effect has no technique",))])  # fmt: skip
        chosen = found
    plan = EffectPlan(compiled, chosen, [])
    values = plan.parameter_values({}, None)
    states, plan.warnings = pass_states(chosen.passes, values)
    for k, (p, state) in enumerate(zip(chosen.passes, states, strict=True)):
        label = f"pass '{p.name}'" if p.name else f"pass {k}"
        programs = compiled.pass_programs(p)
        if EffectStage.FRAGMENT in programs and EffectStage.VERTEX not in programs:
            # no vertex program: OpenGL's fixed-function vertex stage, as a program
            programs[EffectStage.VERTEX] = fixed_function_vertex(programs[EffectStage.FRAGMENT])
        missing = [s.value for s in (EffectStage.VERTEX, EffectStage.FRAGMENT)
                   if s not in programs]  # fmt: skip
        extra = [s.value for s in programs if s not in (EffectStage.VERTEX, EffectStage.FRAGMENT)]
        if missing or extra:
            why = (f"has no {' or '.join(missing)} program" if missing
                   else f"has a {extra[0]} program")  # fmt: skip
            raise error("E3726", f"{label} {why}: cgpy's runners draw a vertex and a "
                        "fragment program", p.span)  # fmt: skip
        statements = {s.stage: s for s in pass_statements(effect, p)}
        hosts = [HostProgram.from_compiled(programs[s], compiled.path)
                 for s in (EffectStage.VERTEX, EffectStage.FRAGMENT)]  # fmt: skip
        args = tuple(
            list(statements[s].args) if s in statements else []
            for s in (EffectStage.VERTEX, EffectStage.FRAGMENT)
        )
        plan.passes.append(EffectPass(label, p, hosts[0], hosts[1], state, (args[0], args[1])))
    return plan
