"""What every uniform of a vertex/fragment program pair receives, as the lab's host gave it.

The host side of the Cg runtime, independent of any backend: ``bind_parameters`` takes the
programs' interfaces, the OpenGL matrix state and the user's settings (uniform values, state
matrix bindings, vectors to normalise, textures) and decides, for every uniform leaf of both
programs, its value and where it came from.  Unknown names, wrong component counts and
matrices bound to non-matrices are errors naming what the programs do have; uniforms left unset
are warnings saying the default they keep.  Messages name the settings in the runtime's words
(``cgpy.runtime.options.Worded``); ``cgpy run`` says them as its flags.
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import cgpy
from cgpy.backends.glsl.reflection import Reflection
from cgpy.core.dataclass import dataclass, field
from cgpy.core.diagnostics import CgError, Diagnostic, Severity, error
from cgpy.core.source import SourceRegistry
from cgpy.ir.binding import is_state_semantic
from cgpy.ir.nodes import Direction, InterfaceVar, Stage, Variability
from cgpy.ir.types import (
    ArrayType,
    MatrixType,
    SamplerKind,
    SamplerType,
    ScalarKind,
    ScalarType,
    Type,
    VectorType,
    component_count,
    scalar_kind,
)
from cgpy.runtime.host.sas import SasEntry, SasFrame, sas_entry
from cgpy.runtime.host.state import (
    GLState,
    parse_state_binding,
    parse_state_semantic,
    state_matrix4,
    state_semantic_rows,
)
from cgpy.runtime.options import Worded

if TYPE_CHECKING:
    import numpy as np

#: a uniform's value, flat and row by row: Python ints for int and bool kinds, else floats
Flat = tuple[Any, ...]


@dataclass
class HostProgram:
    """One compiled stage as the host sees it: a label for messages (its file), its stage, its
    interface (``InterfaceVar``s) and, for the GPU, its GLSL text and the ``Reflection`` that
    names the interface in it.  A program from ``cgpy.compile`` gets those only when the GPU
    asks (``gpu``), so the CPU path never runs the GLSL backend."""

    label: str
    stage: Stage
    parameters: list[InterfaceVar]
    glsl: str = ""
    compiled: Any = None  # the cgpy.api.CompiledProgram, when there is one
    reflection: Reflection | None = None
    #: a vertex program's geometry program: the runners run it on each assembled primitive
    #: before rasterising what it emits (``compile_programs(geometry=...)``)
    geometry: HostProgram | None = None
    #: a vertex program's tessellation control and evaluation programs (the GPU runs them
    #: on patches of the mesh's indices)
    tess_control: HostProgram | None = None
    tess_eval: HostProgram | None = None

    def between(self) -> tuple[HostProgram, ...]:
        """The programs a vertex program's output goes through before the fragment program,
        in the order the runners index their parameters (``Bindings.program`` 2, 3, ...)."""
        return tuple(p for p in (self.tess_control, self.tess_eval, self.geometry) if p)

    def last_before_fragment(self) -> HostProgram:
        """The program whose outputs the fragment program reads."""
        return self.geometry or self.tess_eval or self

    @classmethod
    def from_compiled(cls, compiled: Any, label: str | None = None) -> HostProgram:
        name = label or getattr(compiled, "path", None) or "<program>"
        return cls(
            label=str(name),
            stage=compiled.stage,
            parameters=list(compiled.parameters),
            compiled=compiled,
        )

    def gpu(self, target: str | None = None) -> HostProgram:
        """Fill in ``glsl`` and ``reflection`` from the compiled program for ``target`` (None:
        the default GLSL, unless text is there already); returns the program."""
        if self.compiled is not None and (target is not None or not self.glsl):
            out = self.compiled.glsl_output(target)
            self.glsl, self.reflection = out.text, out.reflection
        return self

    def glsl_name(self, var: InterfaceVar) -> str:
        """The leaf's name in ``glsl`` (its Cg name where there is no reflection)."""
        return self.reflection.name(var) if self.reflection is not None else var.cg_name

    def uniforms(self) -> list[InterfaceVar]:
        return [
            v
            for v in self.parameters
            if v.variability is Variability.UNIFORM and v.direction is Direction.IN
        ]

    def inputs(self) -> list[InterfaceVar]:
        return [
            v
            for v in self.parameters
            if v.variability is Variability.VARYING and v.direction is Direction.IN
        ]

    def outputs(self) -> list[InterfaceVar]:
        return [v for v in self.parameters if v.direction is Direction.OUT]

    @functools.cached_property
    def read_roots(self) -> frozenset[Any] | None:
        """The entry parameters and globals the program's functions read (None: no compiled
        IR here); worked out once, as runners ask for it every frame."""
        from cgpy.ir.walk import referenced_variables

        program = getattr(self.compiled, "ir", None)
        if program is None:
            return None
        read: set[Any] = set()
        for fn in program.functions:
            if fn.body is not None:
                read |= referenced_variables(fn.body)
        return frozenset(read)

    @functools.cached_property
    def sampler_order(self) -> list[InterfaceVar] | None:
        """The sampler uniforms the program's texture lookups read, in the order it makes
        them (``cgpy.ir.walk.sampler_lookup_order``: the order cgc gives them texture units
        in); None: no compiled IR here."""
        from cgpy.ir.walk import sampler_lookup_order

        program = getattr(self.compiled, "ir", None)
        if program is None:
            return None
        leaves = {(v.root, v.path): v for v in self.uniforms() if v.root is not None}
        found = (leaves.get(key) for key in sampler_lookup_order(program.entry))
        return [v for v in found if v is not None]


@dataclass(frozen=True)
class TextureSpec:
    """The file(s) bound to a sampler, with its filter (``linear``, ``nearest`` or ``mipmap``)
    and wrap mode (``repeat`` or ``clamp``; cube maps and RECT textures always clamp).

    ``path`` is one file or folder, or several (a cube map's six faces, a 3D texture's slices):
    a tuple, or one string of comma-separated names.  What each sampler kind takes is in
    ``cgpy.runtime.assets.textures``."""

    path: str | tuple[str, ...]
    filter: str = "linear"
    wrap: str = "repeat"

    @property
    def paths(self) -> tuple[str, ...]:
        if isinstance(self.path, tuple):
            return self.path
        return tuple(p.strip() for p in self.path.split(",")) if "," in self.path else (self.path,)


FILTERS = ("linear", "nearest", "mipmap")
WRAPS = ("repeat", "clamp")


class BoundUniform:
    """One numeric uniform leaf of one program and the value it gets (flat, row by row).

    ``values`` is the value as a tuple (ints for int and bool kinds, else floats), which the
    GPU runner packs without NumPy; ``value`` is the same as a NumPy array (float64 for
    floating kinds, int64 for int and bool), made on first use.  Either may be given (a
    tuple or an array) or assigned; an array given is the one ``value`` returns
    (``given``: the GPU runner skips a read-only one it has written already)."""

    __slots__ = ("program", "var", "source", "_values", "_array", "given")

    def __init__(self, program: int, var: InterfaceVar, value: Any, source: str) -> None:
        self.program = program  # index into the programs passed to bind_parameters
        self.var = var
        self.source = source  # "user", "state", "semantic", "pragma", "default" or "chain"
        self._values: Flat | None = None
        self._array: Any = None
        self.given: Any = None
        self.value = value

    @property
    def value(self) -> np.ndarray:
        if self._array is None:
            import numpy as np

            self._array = np.array(self._values, dtype=None if self._values else np.float64)
        return self._array

    @value.setter
    def value(self, value: Any) -> None:
        if isinstance(value, tuple):
            self._values, self._array, self.given = value, None, None
        else:  # an array (or a list): kept as given
            self._values, self._array, self.given = None, value, value

    @property
    def values(self) -> Flat:
        if self._values is None:
            self._values = tuple(self._array.tolist()) if hasattr(self._array, "tolist") else (
                tuple(self._array)
            )
        return self._values

    def __repr__(self) -> str:
        return (
            f"BoundUniform(program={self.program}, var={self.var.cg_name!r}, "
            f"value={self.values!r}, source={self.source!r})"
        )


@dataclass
class BoundSampler:
    """A sampler and its texture; a sampler array has one per element in ``elements`` (bound
    as ``NAME[i]``) and ``texture`` None."""

    program: int
    var: InterfaceVar
    texture: TextureSpec | None
    elements: list[TextureSpec | None] | None = None
    #: a texture the runner already holds, in its own kind (a moderngl texture for the GPU
    #: runner, a NumPy ``Texture`` for the CPU runner): what a RetroArch chain binds, a pass's
    #: output or the frame; it wins over ``texture``
    image: Any = None

    @property
    def kind(self) -> SamplerKind:
        t = self.var.type
        while isinstance(t, ArrayType):
            t = t.element
        return t.kind if isinstance(t, SamplerType) else SamplerKind.S2D


@dataclass
class Bindings:
    uniforms: list[BoundUniform] = field(default_factory=list)
    samplers: list[BoundSampler] = field(default_factory=list)
    warnings: list[Diagnostic] = field(default_factory=list)


# ----------------------------------------------------------------------------- parsing values

_TRUE = {"true": 1.0, "false": 0.0}


def parse_values(text: str) -> tuple[float, ...]:
    """``"1,1,1"`` → (1.0, 1.0, 1.0); ``true``/``false`` are 1 and 0.  ``ValueError`` on junk."""
    out: list[float] = []
    for part in text.split(","):
        p = part.strip()
        if not p:
            raise ValueError(f"empty component in '{text}'")
        if p.lower() in _TRUE:
            out.append(_TRUE[p.lower()])
            continue
        try:
            out.append(float(p))
        except ValueError:
            raise ValueError(f"'{p}' is not a number") from None
    return tuple(out)


def flatten_value(value: Any) -> tuple[float, ...]:
    """A TOML value (number, bool, or nested lists of them) as flat floats, row by row."""
    if isinstance(value, bool):
        return (1.0 if value else 0.0,)
    if isinstance(value, (int, float)):
        return (float(value),)
    if isinstance(value, (list, tuple)):
        out: list[float] = []
        for v in value:
            out.extend(flatten_value(v))
        return tuple(out)
    raise ValueError(f"{value!r} is not a number or a list of numbers")


# ----------------------------------------------------------------------------- binding


def describe_type(t: Type) -> str:
    n = component_count(t)
    if isinstance(t, ArrayType):
        n = component_count(t.element) * t.size if component_count(t.element) else 0
    if isinstance(t, SamplerType) or n == 0:
        return t.cg_name
    return f"{t.cg_name}, {n} value{'s' if n != 1 else ''}"


def _leaf_count(t: Type) -> int:
    if isinstance(t, ArrayType):
        return _leaf_count(t.element) * t.size
    return component_count(t)


def base_kind(t: Type) -> ScalarKind | None:
    while isinstance(t, ArrayType):
        t = t.element
    return scalar_kind(t)


def _is_sampler(t: Type) -> bool:
    """A sampler or an array of them."""
    while isinstance(t, ArrayType):
        t = t.element
    return isinstance(t, SamplerType)


def _listing(programs: Sequence[HostProgram], want_samplers: bool | None) -> str:
    lines = []
    for prog in programs:
        for v in prog.uniforms():
            is_sampler = _is_sampler(v.type)
            if want_samplers is not None and is_sampler != want_samplers:
                continue
            sem = f" : {v.semantic}" if v.semantic else ""
            lines.append(f"{v.cg_name} ({describe_type(v.type)}{sem}) in {prog.label}")
    return "; ".join(lines) if lines else "none"


def _split_element(name: str) -> tuple[str, int | None]:
    m = re.match(r"^(.*)\[(\d+)\]$", name)
    if m:
        return m.group(1), int(m.group(2))
    return name, None


def default_value(var: InterfaceVar) -> np.ndarray:
    """The value a uniform nobody sets has: its initialiser, else zeros (flat, row by row)."""
    import numpy as np

    return np.asarray(_default_of(var), dtype=np.float64)


def _default_of(var: InterfaceVar) -> Flat:
    n = _leaf_count(var.type)
    if var.default is not None and len(var.default) == n:
        return tuple(float(x) for x in var.default)
    return (0.0,) * n


def flat_values(value: Any) -> Flat:
    """A uniform value as given (a number, a sequence, nested sequences, an array) as flat
    floats, row by row."""
    if hasattr(value, "ravel"):  # an array: NumPy is loaded already
        return tuple(float(x) for x in value.ravel().tolist())
    if isinstance(value, (list, tuple)):
        out: list[float] = []
        for v in value:
            out.extend(flat_values(v))
        return tuple(out)
    return (float(value),)


def _check_kind(values: Flat, var: InterfaceVar, where: str) -> Flat:
    kind = base_kind(var.type)
    if kind in (ScalarKind.INT, ScalarKind.BOOL):
        if not all(math.isfinite(v) and v == round(v) for v in values):
            raise error(
                "E3021",
                Worded(
                    "{where}: '{var}' is {type}: whole numbers",
                    where=where,
                    var=var.cg_name,
                    type=var.type.cg_name,
                ),
            )
        if kind is ScalarKind.BOOL:
            return tuple(int(v != 0) for v in values)
        return tuple(int(v) for v in values)
    return tuple(float(v) for v in values)


def _normalized(values: Flat, var: InterfaceVar) -> tuple[Flat, Diagnostic | None]:
    if not isinstance(var.type, VectorType) or not var.type.kind.is_floating:
        raise error(
            "E3023",
            Worded(
                "{normalize} {var}: it is {type}; only float vectors normalise",
                var=var.cg_name,
                type=var.type.cg_name,
            ),
        )
    if not all(math.isfinite(v) for v in values):
        # as the C host's normalisation gives it: inf/inf and nan are NaN; said once, not by
        # NumPy's RuntimeWarning
        shown = ", ".join(f"{x:g}" for x in values)
        warning = Diagnostic(
            Severity.WARNING,
            "W3004",
            Worded(
                "{normalize} {var}: ({shown}) is not finite; normalised it is NaN",
                var=var.cg_name,
                shown=shown,
            ),
            var.span,
        )
        return (math.nan,) * len(values), warning
    length = math.sqrt(_dot(values))  # float products overflow to inf, underflow to 0
    if length == 0.0 and any(values):  # squares too small for float64: scale up first
        length = math.inf
    if length == 0.0:
        raise error("E3023", Worded("{normalize} {var}: the vector is zero", var=var.cg_name))
    if not math.isfinite(length):  # finite components whose squares overflow: scale first
        biggest = max(abs(v) for v in values)
        values = tuple(v / biggest for v in values)
        length = math.sqrt(_dot(values))
    return tuple(v / length for v in values), None


def _dot(values: Flat) -> float:
    total = 0.0
    for v in values:
        total += v * v
    return total


def _state_value(state: GLState, var: InterfaceVar, text: str, label: str) -> Flat:
    try:
        which, xform = parse_state_binding(text)
    except ValueError as e:
        raise error(
            "E3022", Worded("{state} {var}={text}: {why}", var=var.cg_name, text=text, why=str(e))
        ) from None
    t = var.type
    if not (isinstance(t, MatrixType) and t.rows == 4 and t.cols == 4 and t.kind.is_floating):
        raise error(
            "E3022",
            Worded(
                "{state} {var}: cgGLSetStateMatrixParameter needs a float4x4, "
                "but '{var}' in {label} is {type}",
                var=var.cg_name,
                label=label,
                type=t.cg_name,
            ),
        )
    return state_matrix4(state, which, xform)


def _semantic_value(state: GLState, var: InterfaceVar) -> Flat:
    ref = parse_state_semantic(var.semantic or "")
    rows = state_semantic_rows(state, ref)
    t = var.type
    if isinstance(t, MatrixType) and t.rows <= len(rows):
        return tuple(x for row in rows[: t.rows] for x in row[: t.cols])
    if isinstance(t, VectorType) and len(rows) == 1:
        return rows[0][: t.size]
    if isinstance(t, ArrayType) and isinstance(t.element, VectorType):
        if t.size <= len(rows):
            return tuple(x for row in rows[: t.size] for x in row[: t.element.size])
    raise ValueError(f"{len(rows)} row(s) of 4 do not fit {t.cg_name}")


def bind_parameters(
    programs: Sequence[HostProgram],
    state: GLState,
    *,
    uniforms: Mapping[str, Sequence[float]] | None = None,
    state_bindings: Mapping[str, str] | None = None,
    normalize: Sequence[str] = (),
    textures: Mapping[str, TextureSpec] | None = None,
    sas: SasFrame | None = None,
) -> Bindings:
    """Every uniform leaf of ``programs`` with its value; raises ``CgError`` on bad settings.

    Precedence for a leaf: a state matrix binding, then a uniform value, then a
    ``state.matrix.*`` semantic, then (given ``sas``, the frame's camera and size) an SAS
    semantic (``cgpy.runtime.host.sas``), then its default (with a warning).  A name may match
    a uniform in both programs; it sets both.
    """
    uniforms = dict(uniforms or {})
    state_bindings = dict(state_bindings or {})
    textures = dict(textures or {})
    out = Bindings()

    # every name the user gave must exist in at least one program
    def check_known(names: Sequence[str], what: str, samplers: bool) -> None:
        for name in names:
            root, _ = _split_element(name)
            found = False
            for prog in programs:
                for v in prog.uniforms():
                    if _is_sampler(v.type) != samplers:
                        continue
                    if v.cg_name == name or (v.cg_name == root and isinstance(v.type, ArrayType)):
                        found = True
            if not found:
                kind = "sampler" if samplers else "uniform"
                raise error(
                    "E3020",
                    Worded(
                        "{" + what + "} {name}: no {kind} of that name; the programs have: "
                        "{listing}",
                        name=name,
                        kind=kind,
                        listing=_listing(programs, samplers),
                    ),
                )

    check_known(list(uniforms), "uniform", False)
    check_known(list(state_bindings), "state", False)
    check_known(list(normalize), "normalize", False)
    check_known(list(textures), "texture", True)
    for name, spec in textures.items():
        if spec.filter not in FILTERS:
            raise error(
                "E3024",
                Worded(
                    "{texture} {name}: unknown filter '{filter}' ({known})",
                    name=name,
                    filter=spec.filter,
                    known=", ".join(FILTERS),
                ),
            )

    for index, prog in enumerate(programs):
        for var in prog.uniforms():
            if isinstance(var.type, SamplerType):
                tex = textures.get(var.cg_name)
                if tex is not None and var.type.kind is SamplerKind.BUF:
                    # a buffer texture is GL buffer memory, not an image: neither runner
                    # makes one (an unbound buffer reads (0, 0, 0, 0) on both)
                    raise error(
                        "E3032",
                        f"texture for '{var.cg_name}': samplerBUF textures are not bound by "
                        "cgpy's runners (leave it unbound: it reads (0, 0, 0, 0))",
                        var.span,
                    )
                if tex is None:
                    out.warnings.append(
                        Diagnostic(
                            Severity.WARNING,
                            "W3002",
                            Worded(
                                "sampler '{var}' of {label} has no texture (use {texture}); "
                                "it reads " + ("(0, 0, 0, 0)" if var.type.kind is SamplerKind.BUF
                                               else "(0, 0, 0, 1)"),
                                var=var.cg_name,
                                label=prog.label,
                            ),
                            var.span,
                        )
                    )
                out.samplers.append(BoundSampler(index, var, tex))
                continue
            if isinstance(var.type, ArrayType) and isinstance(var.type.element, SamplerType):
                out.samplers.append(_sampler_array(index, prog, var, textures, out.warnings))
                continue
            out.uniforms.append(
                BoundUniform(
                    index, var, *_value_for(prog, var, state, uniforms, state_bindings, sas)
                )
            )
            if var.cg_name in normalize:
                bound = out.uniforms[-1]
                bound.value, warning = _normalized(bound.values, var)
                if warning is not None:
                    out.warnings.append(warning)
            if out.uniforms[-1].source == "default":
                value = out.uniforms[-1].values
                shown = ", ".join(f"{x:g}" for x in value[:16])
                has_default = var.default is not None
                out.warnings.append(
                    Diagnostic(
                        Severity.WARNING,
                        "W3001",
                        f"uniform '{var.cg_name}' of {prog.label} is never set; it keeps "
                        + (f"its default ({shown})" if has_default else f"the value 0 ({shown})"),
                        var.span,
                    )
                )
    return out


def _sampler_array(
    index: int,
    prog: HostProgram,
    var: InterfaceVar,
    textures: Mapping[str, TextureSpec],
    warnings: list[Diagnostic],
) -> BoundSampler:
    """A sampler array's elements, bound as ``NAME[i]``; an element past the end is E3021,
    an element left out a warning."""
    assert isinstance(var.type, ArrayType)
    size = var.type.size
    elements: list[TextureSpec | None] = [None] * size
    for key, spec in textures.items():
        root, element = _split_element(key)
        if root != var.cg_name:
            continue
        if element is None or element >= size:
            raise error(
                "E3021",
                Worded(
                    "{texture} {key}: '{var}' in {label} is {type}: bind its elements as "
                    "{var}[0] to {var}[{last}]",
                    key=key,
                    var=var.cg_name,
                    label=prog.label,
                    type=describe_type(var.type),
                    last=size - 1,
                ),
            )
        elements[element] = spec
    for i, bound in enumerate(elements):
        if bound is None:
            warnings.append(
                Diagnostic(
                    Severity.WARNING,
                    "W3002",
                    Worded(
                        "sampler '{var}[{i}]' of {label} has no texture (use {texture}); "
                        "it reads (0, 0, 0, 1)",
                        var=var.cg_name,
                        i=i,
                        label=prog.label,
                    ),
                    var.span,
                )
            )
    return BoundSampler(index, var, None, elements)


def _value_for(
    prog: HostProgram,
    var: InterfaceVar,
    state: GLState,
    uniforms: Mapping[str, Sequence[float]],
    state_bindings: Mapping[str, str],
    sas: SasFrame | None = None,
) -> tuple[Flat, str]:
    n = _leaf_count(var.type)
    if var.cg_name in state_bindings:
        return _state_value(state, var, state_bindings[var.cg_name], prog.label), "state"
    if var.cg_name in uniforms:
        vals = flat_values(uniforms[var.cg_name])
        if len(vals) != n:
            raise error(
                "E3021",
                Worded(
                    "{uniform} {var}: {type} in {label} takes {n} value{s}, got {got}",
                    var=var.cg_name,
                    type=var.type.cg_name,
                    label=prog.label,
                    n=n,
                    s="s" if n != 1 else "",
                    got=len(vals),
                ),
            )
        return _check_kind(vals, var, Worded("{uniform}")), "user"
    elements = {
        idx: vals
        for name, vals in uniforms.items()
        for root, idx in [_split_element(name)]
        if root == var.cg_name and idx is not None
    }
    if elements and isinstance(var.type, ArrayType):
        base = list(_default_of(var))
        per = _leaf_count(var.type.element)
        for idx, element_vals in elements.items():
            arr = flat_values(element_vals)
            if idx >= var.type.size:
                raise error(
                    "E3021",
                    Worded(
                        "{uniform} {var}[{idx}]: the array has {size}",
                        var=var.cg_name,
                        idx=idx,
                        size=var.type.size,
                    ),
                )
            if len(arr) != per:
                raise error(
                    "E3021",
                    Worded(
                        "{uniform} {var}[{idx}]: {type} takes {n} value{s}, got {got}",
                        var=var.cg_name,
                        idx=idx,
                        type=var.type.element.cg_name,
                        n=per,
                        s="s" if per != 1 else "",
                        got=len(arr),
                    ),
                )
            base[idx * per : (idx + 1) * per] = arr
        return _check_kind(tuple(base), var, Worded("{uniform}")), "user"
    if var.semantic and is_state_semantic(var.semantic):
        try:
            return _semantic_value(state, var), "semantic"
        except ValueError as e:
            raise error(
                "E3026", f"uniform '{var.cg_name}' of {prog.label} : {var.semantic}: {e}", var.span
            ) from None
    entry = sas_entry(var.semantic) if sas is not None else None
    if entry is not None and sas is not None:
        return _sas_value(prog, var, entry, sas), "semantic"
    pragma = _pragma_value(prog, var)
    if pragma is not None:
        return pragma, "pragma"
    return _check_kind(_default_of(var), var, "default"), "default"


def pragma_default(prog: HostProgram, var: InterfaceVar) -> np.ndarray | None:
    """The default of a ``#pragma parameter`` of ``var``'s name (RetroArch's convention), for a
    float uniform of one component; None where there is none."""
    value = _pragma_value(prog, var)
    if value is None:
        return None
    import numpy as np

    return np.asarray(value, dtype=np.float64)


def _pragma_value(prog: HostProgram, var: InterfaceVar) -> Flat | None:
    if _leaf_count(var.type) != 1 or base_kind(var.type) not in (
        ScalarKind.FLOAT, ScalarKind.HALF, ScalarKind.FIXED,
    ):  # fmt: skip
        return None
    for param in getattr(prog.compiled, "pragma_parameters", None) or ():
        if param.name == var.cg_name:
            return (float(param.default),)
    return None


#: what each SAS type needs of a uniform: (rows, columns) of a float type, (1, n) a vector
_SAS_SHAPES = {"float4x4": (4, 4), "float": (0, 1), "float2": (1, 2)}


def _sas_value(prog: HostProgram, var: InterfaceVar, entry: SasEntry, sas: SasFrame) -> Flat:
    t = var.type
    if isinstance(t, MatrixType):
        shape = (t.rows, t.cols)
    elif isinstance(t, VectorType):
        shape = (1, t.size)
    elif isinstance(t, ScalarType):
        shape = (0, 1)
    else:
        shape = (-1, -1)
    kind = base_kind(t)
    if shape != _SAS_SHAPES[entry.cg_type] or kind is None or not kind.is_floating:
        raise error(
            "E3721",
            f"uniform '{var.cg_name}' of {prog.label} : {var.semantic}: the SAS semantic "
            f"{entry.name} is a {entry.cg_type}, but '{var.cg_name}' is {t.cg_name}",
            var.span,
        )
    return tuple(float(x) for x in entry.value(sas))


#: inputs the pipeline itself provides, not the program before
_FROM_THE_PIPELINE = (
    None, "WPOS", "FACE", "PRIMITIVEID", "INSTANCEID", "CONTROLPOINT_ID", "TESSCOORD", "UV"
)


def missing_varyings(vertex: HostProgram, fragment: HostProgram) -> list[CgError]:
    """One error per fragment input that no vertex output provides (WPOS and FACE come from
    the rasteriser, not from the vertex program)."""
    provided = {v.binding for v in vertex.outputs() if v.binding}
    if vertex.stage is not Stage.VERTEX:  # a geometry program passes on what it emits
        provided.add("POSITION")
    errors = []
    for v in fragment.inputs():
        if v.binding in _FROM_THE_PIPELINE:
            continue
        if v.binding not in provided:
            offered = ", ".join(sorted(b for b in provided if b != "POSITION")) or "none"
            errors.append(
                error(
                    "E3030",
                    f"{fragment.stage.value} program {fragment.label} reads '{v.cg_name}' : "
                    f"{v.binding}, but {vertex.stage.value} program {vertex.label} writes no "
                    f"{v.binding} (it writes: {offered})",
                    v.span,
                )
            )
    return errors


def scalar_type_of(var: InterfaceVar) -> ScalarType | None:
    kind = base_kind(var.type)
    return ScalarType(kind) if kind else None


def compile_programs(
    vertex_path: str,
    fragment_path: str,
    vertex_entry: str = "main",
    fragment_entry: str = "main",
    defines: Mapping[str, str] | None = None,
    include_dirs: Sequence[str] | None = None,
    geometry_path: str | None = None,
    geometry_entry: str = "main",
    tess_paths: tuple[str, str] | None = None,
    tess_entries: tuple[str, str] = ("main", "main"),
    interfaces: Mapping[str, str | list[str]] | None = None,
) -> tuple[HostProgram, HostProgram, list[str]]:
    """Compile the pair with ``cgpy.compile``; returns both and their rendered warnings.
    Raises CgError for compile errors and for fragment inputs the vertex program lacks.
    With ``geometry_path``, the geometry program is compiled too and rides on the vertex
    program (``HostProgram.geometry``); the fragment program then meets its outputs.
    Stages of one file share one preprocess and parse.  ``interfaces`` binds interface-typed
    uniforms in every stage (as ``cgpy.compile``'s)."""

    progs = []
    warnings: list[str] = []
    stages = [
        (vertex_path, vertex_entry, Stage.VERTEX),
        (fragment_path, fragment_entry, Stage.FRAGMENT),
    ]
    if geometry_path is not None:
        stages.append((geometry_path, geometry_entry, Stage.GEOMETRY))
    if tess_paths is not None:
        stages.append((tess_paths[0], tess_entries[0], Stage.TESS_CONTROL))
        stages.append((tess_paths[1], tess_entries[1], Stage.TESS_EVAL))
    # stages written in one file (``cgpy run shader.cg shader.cg --vertex-entry ...``) are
    # preprocessed and parsed once
    from cgpy.api import ParseCache

    parses = ParseCache()
    for path, entry, stage in stages:
        compiled = cgpy.compile(
            path,
            entry=entry,
            stage=stage,
            defines=dict(defines) if defines else None,
            include_dirs=list(include_dirs) if include_dirs else None,
            interfaces=dict(interfaces) if interfaces else None,
            parse_cache=parses,
        )
        if compiled.diagnostics:
            warnings.append(compiled.render_diagnostics())
        progs.append(HostProgram.from_compiled(compiled, path))
    vertex, fragment = progs[0], progs[1]
    rest = progs[2:]
    if geometry_path is not None:
        vertex.geometry = rest.pop(0)
    if tess_paths is not None:
        vertex.tess_control, vertex.tess_eval = rest
    chain = [vertex, *vertex.between(), fragment]
    errors = [e for a, b in zip(chain, chain[1:], strict=False) for e in missing_varyings(a, b)]
    if errors:
        raise CgError([d for e in errors for d in e.diagnostics], _sources(fragment))
    return vertex, fragment, warnings


def _sources(prog: HostProgram) -> Any:
    return getattr(prog.compiled, "sources", None)


def render_warnings(programs: Sequence[HostProgram], warnings: Sequence[Diagnostic]) -> str:
    """Warnings with their source lines quoted (each file from the program that owns it)."""

    registry = SourceRegistry()
    for p in programs:
        src = _sources(p)
        if src is not None:
            for name in (p.label,):
                f = src.get(name)
                if f is not None:
                    registry.add(f)
    return "\n".join(w.render(registry) for w in warnings)


def scene_bindings(scene: Any, programs: Sequence[HostProgram], frame: Any) -> Bindings:
    """Every parameter value of ``programs`` for one frame of ``scene``: its camera's state
    matrices, its uniforms (the frame's, for animated lights), normalisations and textures."""

    state = GLState.from_camera(frame.camera, *scene.size)
    width, height = scene.size
    return bind_parameters(
        programs,
        state,
        uniforms=frame.uniforms,
        state_bindings=scene.state,
        normalize=scene.normalize,
        textures=scene.textures,
        sas=SasFrame(frame.camera, width, height, time=frame.index / scene.fps),
    )
