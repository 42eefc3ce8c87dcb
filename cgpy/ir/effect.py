"""The CgFX effect model: techniques, passes, states, samplers and parameters, typed, in one place.

``sema/effect.py`` builds it from an effect file; ``cgpy.api.compile_effect`` returns it with
the programs each pass compiles; ``cgpy inspect`` prints it and ``cgpy run`` draws from it.
Values are plain data (numbers, strings, tuples), never syntax: a state's value is the tuple
of numbers the Cg runtime would hand the 3D API, with enumerants already turned into their
values (``SrcAlpha`` -> 770), where it is constant; otherwise the source text and the effect
parameters it reads are given, for the host to evaluate.  Names of states are kept as
written and as the runtime registers them (``canonical``): CgFX state names are
case-insensitive.
"""

from __future__ import annotations

from enum import Enum

from cgpy.core.dataclass import dataclass, field
from cgpy.core.source import Span

#: a constant value: a bool, an int, a float, a string, or a flat tuple of numbers
Value = bool | int | float | str | tuple[bool | int | float, ...]


class EffectStage(Enum):
    """The program a compile statement makes, by its state's name."""

    VERTEX = "vertex"
    FRAGMENT = "fragment"
    GEOMETRY = "geometry"
    TESS_CONTROL = "tess_control"
    TESS_EVAL = "tess_eval"


@dataclass
class Annotation:
    """``type name = value;`` inside ``< ... >`` (UIName, UIMin, ResourceName, ...)."""

    name: str
    type: str  # as written: "string", "float", "int2"
    value: Value | None  # None where it is not a constant
    span: Span
    text: str = ""  # the value's source text


@dataclass
class ProgramArg:
    """One argument of ``compile PROFILE entry(args)``: it binds the entry's next uniform."""

    text: str  # the source text: "LightPosition", "float2(OuterRadius, InnerRadius)"
    parameters: tuple[str, ...]  # the effect parameters it reads
    value: Value | None  # its value where it is constant
    span: Span
    #: the entry's uniform parameter it binds (filled in when the program is compiled)
    binds: str | None = None


@dataclass
class CompileStatement:
    """``VertexProgram = compile arbvp1 "-options" main(args);``."""

    #: the profile's stage where it has one (the runtime binds a program by its profile:
    #: ``VertexProgram = compile arbfp1 f()`` sets the fragment program), else the state's
    stage: EffectStage
    profile: str  # as written: "arbvp1", "glslf", "latest", "fp40"
    entry: str
    args: list[ProgramArg]
    span: Span
    options: list[str] = field(default_factory=list)
    #: the profile that runs on a Mesa host (``latest`` resolved), None where there is none
    resolved_profile: str | None = None
    #: the options as the compiler reads them (``cgpy.sema.compile_options``): its words
    option_words: tuple[str, ...] = ()
    #: the profile options (``-po`` items, bare words; ``-posinv`` is ``PosInv``)
    profile_options: tuple[str, ...] = ()
    #: the option that leaves the statement without a program (``-nocode``, ``-noentry``)
    no_program: str | None = None


@dataclass
class StateValue:
    """The right-hand side of a state assignment."""

    text: str  # the source text
    value: Value | None = None  # constant value (enumerants as numbers); None if it is not one
    enumerants: tuple[str, ...] = ()  # the enumerant names it used, as written
    parameters: tuple[str, ...] = ()  # the effect parameters it reads
    program: CompileStatement | None = None  # a program state's compile statement
    program_ref: str | None = None  # a program state set from a program array (`Torus[i]`)
    resource: str | None = None  # `<tex>`: the texture parameter named


@dataclass
class StateAssignment:
    """``Name[index] = value;`` in a pass or a sampler_state block."""

    name: str  # as written
    index: int | None
    value: StateValue
    span: Span
    canonical: str | None = None  # the state as the Cg runtime registers it (None: unknown)
    type: str | None = None  # the state's type: "bool", "int2", "float4", "program", "texture"


@dataclass
class SamplerState:
    """A sampler parameter's ``sampler_state { ... }``."""

    states: list[StateAssignment]
    span: Span

    @property
    def texture(self) -> str | None:
        """The texture parameter the sampler reads (``Texture = <tex>``), if one is named."""
        for s in self.states:
            if (s.canonical or s.name).lower() == "texture":
                return s.value.resource or (s.value.parameters or (None,))[0]
        return None

    def state(self, name: str) -> StateAssignment | None:
        return next(
            (s for s in self.states if (s.canonical or s.name).lower() == name.lower()), None
        )


@dataclass
class EffectParameter:
    """A global of the effect: a uniform of its programs, a texture, a string, a sampler."""

    name: str
    type: str  # as written: "float4x4", "sampler2D", "texture", "string", a struct's name
    dims: tuple[int, ...]
    semantic: str | None
    annotations: list[Annotation]
    default: Value | None  # the initializer's value where it is constant
    span: Span
    qualifiers: tuple[str, ...] = ()
    default_text: str | None = None
    sampler_state: SamplerState | None = None

    def annotation(self, name: str) -> Annotation | None:
        """The annotation called ``name`` (case-insensitive, as FX Composer reads them)."""
        return next((a for a in self.annotations if a.name.lower() == name.lower()), None)


@dataclass
class Pass:
    name: str | None
    annotations: list[Annotation]
    states: list[StateAssignment]
    span: Span

    @property
    def programs(self) -> list[CompileStatement]:
        return [s.value.program for s in self.states if s.value.program is not None]

    def program(self, stage: EffectStage | str) -> CompileStatement | None:
        stage = EffectStage(stage)
        return next((p for p in self.programs if p.stage is stage), None)

    @property
    def render_states(self) -> list[StateAssignment]:
        """The states that are not programs."""
        return [s for s in self.states if s.type != "program"]


@dataclass
class Technique:
    name: str | None
    annotations: list[Annotation]
    passes: list[Pass]
    span: Span
    #: cgValidateTechnique's verdict as cgpy reaches it (set by ``cgpy.api.compile_effect``)
    valid: bool = False
    #: why it is not valid: one line each
    problems: list[str] = field(default_factory=list)

    def find_pass(self, key: str | int) -> Pass | None:
        """A pass by name, or by its 0-based index (a number given as text too)."""
        for p in self.passes:
            if p.name == key:
                return p
        text = str(key)
        if text.isdigit() and int(text) < len(self.passes):
            return self.passes[int(text)]
        return None


@dataclass
class Effect:
    path: str
    parameters: list[EffectParameter]
    techniques: list[Technique]
    #: program arrays (``vertexshader Torus[6] = { compile ..., ... }``) by name
    program_arrays: dict[str, list[CompileStatement]] = field(default_factory=dict)

    def parameter(self, name: str) -> EffectParameter | None:
        return next((p for p in self.parameters if p.name == name), None)

    def technique(self, name: str) -> Technique | None:
        return next((t for t in self.techniques if t.name == name), None)

    def first_valid_technique(self) -> Technique | None:
        return next((t for t in self.techniques if t.valid), None)
