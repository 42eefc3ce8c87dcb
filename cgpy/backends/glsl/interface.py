"""The program interface in GLSL: uniform, attribute, varying and output declarations, and the
``void main()`` that feeds the Cg entry function its inputs and stores its outputs.

Names and locations follow the team contract (see ``cgpy/ir/binding.py``): a uniform keeps its Cg
name, struct and array-of-struct leaves are flattened (``lights[0].color`` → ``lights_0_color``);
vertex inputs are ``layout(location = attribute_location(B)) in vec4 cg_B``; every varying is a
``vec4`` named ``binding.varying_name(B)``, padded with (0, 0, 0, 1) where the Cg type is
shorter; POSITION is ``gl_Position``, fragment ``COLORn`` is ``layout(location = n) out vec4
cg_COLORn``, DEPTH is ``gl_FragDepth``, WPOS ``gl_FragCoord`` and FACE ``gl_FrontFacing``.
An array or matrix varying takes consecutive semantics, one per element or row (TEXCOORD4,
TEXCOORD5, ...), as cgc assigns them.

That is the ``glsl`` target; others (``targets.Target``) change the declarations, not the names:
``attribute``/``varying`` and ``gl_FragColor``/``gl_FragData[n]`` (GLSL 1.20), locations on
varyings and uniforms in a block with samplers at bindings (Vulkan).  Where each leaf went is
returned as ``reflection.Slot``s (``InterfaceBuilder.slots``); the IR is not written.

Vertex outputs COLOR0/COLOR1 (and the back colours BCOL0/BCOL1) are clamped to [0, 1]: the
ARB vertex-program profiles the lab ran on clamp result.color (GL's CLAMP_VERTEX_COLOR, on by
default), and cgc's glslv output writes gl_FrontColor, which the compatibility pipeline clamps.
"""

from __future__ import annotations

import math

from cgpy.backends.glsl import helpers as H
from cgpy.backends.glsl.context import Context, unsupported
from cgpy.backends.glsl.helpers import SWIZZLE, GlslBackendError
from cgpy.backends.glsl.hostblocks import declare_host
from cgpy.backends.glsl.hostnames import HostValue
from cgpy.backends.glsl.reflection import Slot
from cgpy.backends.glsl.targets import varying_location
from cgpy.backends.glsl.types import (
    glsl_kind,
    is_array_like,
    is_glsl_scalar,
    literal,
    vector_name,
)
from cgpy.core.dataclass import dataclass, field
from cgpy.core.source import Span
from cgpy.ir import binding
from cgpy.ir import nodes as N
from cgpy.ir.types import (
    ArrayType,
    MatrixType,
    SamplerType,
    ScalarType,
    StructType,
    Type,
    VectorType,
    component_count,
    holds_sampler,
    numeric_kind,
)

_CLAMPED = {"COLOR0", "COLOR1", "BCOL0", "BCOL1"}
#: what a varying slot nobody writes holds
UNWRITTEN = "vec4(0.0, 0.0, 0.0, 1.0)"
#: a geometry (or tessellation control) program's inputs: ``in vec4 cg_gs_TEXCOORD0[]``, which
#: a vertex program written for a target that ``feeds_geometry`` writes (its fragment-side
#: names are the geometry program's outputs)
GEOMETRY_INPUT_PREFIX = "cg_gs_"
#: what a tessellation control program writes per control point and the evaluation program
#: reads: ``cg_tc_TEXCOORD0[]``
TESS_PREFIX = "cg_tc_"


@dataclass
class Interface:
    """Declarations and ``main`` pieces for one program."""

    uniforms: list[str] = field(default_factory=list)
    inputs: list[str] = field(default_factory=list)
    outputs: list[str] = field(default_factory=list)
    #: GLSL globals (declared without initialiser; main fills them)
    globals: list[str] = field(default_factory=list)
    #: main: copies of uniform leaves into their roots' GLSL globals
    uniform_copies: list[str] = field(default_factory=list)
    #: main: input leaves stored into globals (Cg globals bound to a semantic)
    global_inputs: list[str] = field(default_factory=list)
    #: Variable id → main's local holding that entry parameter
    param_locals: dict[int, str] = field(default_factory=dict)
    param_inputs: list[str] = field(default_factory=list)
    output_writes: list[str] = field(default_factory=list)


def leaf_name(root: N.Variable, path: tuple[N.Access, ...]) -> str:
    """``lights[0].color`` → ``lights_0_color`` (before GLSL-reserved renaming)."""
    parts = [root.name]
    for a in path:
        parts.append(a.member if a.member is not None else str(a.index))
    return "_".join(parts)


def access_text(ctx: Context, t: Type, path: tuple[N.Access, ...]) -> str:
    """The GLSL suffix (``[0].color``) that walks ``path`` from a value of type ``t``."""
    out = []
    for a in path:
        if a.member is not None:
            if not isinstance(t, StructType):
                raise GlslBackendError(f"interface path member {a.member} on {t}")
            out.append("." + ctx.field_name(t, a.member))
            fld = t.field(a.member)
            if fld is None:
                raise GlslBackendError(f"struct {t.name} has no field {a.member}")
            t = fld.type
        else:
            if not isinstance(t, ArrayType):
                raise GlslBackendError(f"interface path index on {t}")
            out.append(f"[{a.index}]{ctx.types.element_suffix(t)}")
            t = t.element
    return "".join(out)


def default_value(ctx: Context, t: Type, values: tuple[float, ...]) -> str | None:
    """A GLSL constant for a uniform default (flat, row by row), or None if it cannot be one."""
    if not values or not all(math.isfinite(v) for v in values):
        return None
    if isinstance(t, ArrayType):
        n = component_count(t.element)
        if n == 0 or len(values) != n * t.size:
            return None
        parts = [default_value(ctx, t.element, values[i * n : (i + 1) * n]) for i in range(t.size)]
        if any(p is None for p in parts):
            return None
        return f"{ctx.types.name(t)}({', '.join(p for p in parts if p)})"
    if not isinstance(t, (ScalarType, VectorType, MatrixType)) or len(values) != component_count(t):
        return None
    lits = [literal(t.kind, v if glsl_kind(t.kind) == "f" else int(v)) for v in values]
    if is_glsl_scalar(t):
        return lits[0]
    return H.build(ctx.types, t, lits)


def _slots(t: Type) -> int:
    """Bindings a sampler (array) takes."""
    return t.size * _slots(t.element) if isinstance(t, ArrayType) else 1


def units(t: Type, suffix: str = "") -> list[tuple[str, Type]]:
    """The vec4 slots a varying of type ``t`` occupies: (access suffix, scalar/vector type)."""
    if isinstance(t, (ScalarType, VectorType)):
        return [(suffix, t)]
    if isinstance(t, MatrixType):
        return [(f"{suffix}[{r}]", VectorType(t.kind, t.cols)) for r in range(t.rows)]
    if isinstance(t, ArrayType):
        out: list[tuple[str, Type]] = []
        wrapped = ".a" if is_array_like(t.element) else ""
        for i in range(t.size):
            out.extend(units(t.element, f"{suffix}[{i}]{wrapped}"))
        return out
    raise GlslBackendError(f"varying of type {t}")


def binding_at(b: str, k: int, stage: N.Stage, direction: N.Direction) -> str:
    """The semantic of slot ``k`` of a varying bound at ``b``."""
    s = binding.slot(b, k, stage is N.Stage.VERTEX and direction is N.Direction.IN)
    if s is not None:
        return s
    raise GlslBackendError(f"semantic {b} cannot hold a varying of several slots")


def from_vec4(src: str, t: Type) -> str:
    """The leading components of a vec4 as Cg type ``t``."""
    n = component_count(t)
    comps = src if n == 4 else f"{src}.{SWIZZLE[:n]}"
    if glsl_kind(numeric_kind(t)) == "f":
        return comps
    return f"{_name(t)}({comps})"


def from_vec4_at(src: str, t: Type, component: int) -> str:
    """Components ``component``.. of a vec4 as Cg type ``t`` (a varying cgc packed beside
    another one: TEX0.z)."""
    if component == 0:
        return from_vec4(src, t)
    n = component_count(t)
    comps = f"{src}.{SWIZZLE[component : component + n]}"
    if glsl_kind(numeric_kind(t)) == "f":
        return comps
    return f"{_name(t)}({comps})"


def packed_store(dest: str, src: str, t: Type, component: int) -> str:
    """The statement storing a scalar/vector into components ``component``.. of vec4
    ``dest``: after the store of the varying that holds the register's first components."""
    n = component_count(t)
    if glsl_kind(numeric_kind(t)) != "f":
        src = f"{'float' if n == 1 else f'vec{n}'}({src})"
    return f"{dest}.{SWIZZLE[component : component + n]} = {src};"


def to_vec4(src: str, t: Type) -> str:
    """A scalar/vector padded to vec4 with (0, 0, 0, 1)."""
    n = component_count(t)
    if n == 4:
        return src if glsl_kind(numeric_kind(t)) == "f" else f"vec4({src})"
    pad = ["0.0", "0.0", "1.0"][n - 1 :]
    return f"vec4({', '.join([src, *pad])})"


def to_float(src: str, t: Type) -> str:
    first = src if is_glsl_scalar(t) else f"{src}.x"
    return first if glsl_kind(numeric_kind(t)) == "f" else f"float({first})"


def _name(t: Type) -> str:
    assert isinstance(t, (ScalarType, VectorType))
    return vector_name(t.kind, 1 if isinstance(t, ScalarType) else t.size)


#: the tessellation levels a control program writes, and their sizes in GLSL
TESS_LEVELS = {"EDGETESS": ("gl_TessLevelOuter", 4), "INNERTESS": ("gl_TessLevelInner", 2)}

class InterfaceBuilder:
    def __init__(self, ctx: Context, program: N.Program, referenced: set[int]) -> None:
        self.ctx = ctx
        self.program = program
        self.referenced = referenced
        self.out = Interface()
        self._attributes: dict[int, str] = {}
        self._varyings_in: dict[str, str] = {}
        self._varyings_out: dict[str, str] = {}
        self.target = ctx.target
        #: where each interface leaf lives in the text (the reflection)
        self.slots: dict[N.InterfaceVar, Slot] = {}
        #: GLSL 1.20 writes gl_FragData[n] where a program has several colour outputs
        self._frag_data = program.stage is N.Stage.FRAGMENT and any(
            v.direction is N.Direction.OUT
            and v.binding is not None
            and v.binding.startswith("COLOR")
            and (v.binding != "COLOR0" or len(units(v.type)) > 1)
            for v in program.interface
        )
        self._span: Span | None = None  # the leaf being planned, for located errors
        #: where the target's host puts each uniform and vertex-input leaf (``hostnames``)
        self._host_of: dict[N.InterfaceVar, HostValue] = {}
        #: the host's uniforms and samplers the program reads, by name, in order
        self.host_uniforms: dict[str, HostValue] = {}
        self._host_attributes: set[str] = set()
        names = self.target.names
        if names is not None:
            for leaf in program.interface:
                if leaf.variability is N.Variability.UNIFORM:
                    hv = names.uniform(leaf, program)
                elif leaf.direction is N.Direction.IN:
                    hv = names.attribute(leaf, program)
                else:
                    hv = None
                if hv is not None:
                    self._host_of[leaf] = hv
                    if hv.name is not None:
                        # the host's names come first: no user name may take one
                        ctx.namer.reserve(hv.name)

    # ------------------------------------------------------------------ uniforms

    def uniform_roots(self) -> list[N.Variable]:
        """Every variable that holds a uniform: uniform globals and uniform entry parameters."""
        roots: dict[int, N.Variable] = {}
        for leaf in self.program.uniforms():
            if leaf.root is None:
                raise GlslBackendError(f"uniform {leaf.cg_name} has no root variable")
            roots.setdefault(leaf.root.id, leaf.root)
        for g in self.program.globals:
            if g.var.storage is N.Storage.UNIFORM:
                roots.setdefault(g.var.id, g.var)
        for p in self.program.entry.params:
            if p.uniform:
                roots.setdefault(p.var.id, p.var)
        return list(roots.values())

    def name_uniforms(self) -> set[int]:
        """Give every uniform leaf its contract name (first, so user names cannot take it)."""
        ctx = self.ctx
        self._leaves_of: dict[int, list[N.InterfaceVar]] = {}
        for leaf in self.program.uniforms():
            assert leaf.root is not None
            self._leaves_of.setdefault(leaf.root.id, []).append(leaf)
        self._roots = self.uniform_roots()
        for var in self._roots:
            leaves = self._leaves_of.get(var.id, [])
            if not leaves and var.id in self.referenced:
                raise GlslBackendError(f"uniform {var.name} is used but not in the interface")
            for leaf in leaves:
                hv = self._host_of.get(leaf)
                if hv is not None:
                    self.slots[leaf] = Slot(hv.name or "")
                else:
                    self.slots[leaf] = Slot(ctx.namer.user(leaf_name(var, leaf.path)))
        return {v.id for v in self._roots}

    def host_read(self, leaf: N.InterfaceVar, hv: HostValue) -> str:
        """The GLSL text a read of a host-named leaf becomes; the host's uniform is declared
        (once) where the target declares plain uniforms."""
        if hv.name is None:
            text = hv.constant or default_value(self.ctx, leaf.type, leaf.default or ())
            return text or self.ctx.types.zero(leaf.type)
        if hv.name not in self.host_uniforms:
            self.host_uniforms[hv.name] = hv
            if not self.target.host_blocks:
                self.out.uniforms.append(f"uniform {hv.type} {hv.name};")
        return hv.text() or hv.name

    def declare_uniforms(self) -> None:
        """Uniform declarations, and GLSL globals for roots not read straight from a uniform."""
        ctx, target = self.ctx, self.target
        block: list[str] = []
        samplers = 1 if target.uniform_block else 0
        for var in self._roots:
            leaves = self._leaves_of.get(var.id, [])
            if not leaves:
                continue
            written = var.id in ctx.written
            reads: dict[N.InterfaceVar, str] = {}
            for leaf in leaves:
                hv = self._host_of.get(leaf)
                if hv is not None:
                    self.check_sampler(leaf)
                    reads[leaf] = self.host_read(leaf, hv)
                    continue
                reads[leaf] = self.slots[leaf].glsl_name
                if isinstance(leaf.type, ArrayType) and is_array_like(leaf.type.element):
                    raise unsupported(
                        f"uniform {leaf.cg_name}: an array of arrays or of int/bool matrices "
                        "(GLSL 330 has no arrays of arrays)",
                        leaf.span or var.span,
                    )
                name = self.slots[leaf].glsl_name
                shadow = (var.id, leaf.path) in ctx.shadow
                self.check_sampler(leaf)
                decl = ctx.types.decl(leaf.type, name, shadow)
                if target.uniform_block and not holds_sampler(leaf.type):
                    block.append(f"    {decl};")
                    self.slots[leaf] = Slot(name, set=0, binding=0, block=target.uniform_block)
                    continue
                if target.sampler_bindings and holds_sampler(leaf.type):
                    self.slots[leaf] = Slot(name, set=0, binding=samplers)
                    layout = f"layout(set = 0, binding = {samplers}) "
                    samplers += _slots(leaf.type)
                    self.out.uniforms.append(f"{layout}uniform {decl};")
                    continue
                init = None
                if (
                    leaf.default is not None
                    and not holds_sampler(leaf.type)
                    and target.uniform_initializers
                ):
                    init = default_value(ctx, leaf.type, leaf.default)
                self.out.uniforms.append(f"uniform {decl}" + (f" = {init};" if init else ";"))
            if len(leaves) == 1 and leaves[0].path == () and not written:
                ctx.globals[var.id] = reads[leaves[0]]
                continue
            copy = ctx.namer.user(var.name)
            ctx.globals[var.id] = copy
            self.out.globals.append(f"{ctx.types.decl(var.type, copy)};")
            for leaf in leaves:
                if holds_sampler(leaf.type):
                    # a write reaches only the copy's other members: sema's sampler
                    # resolution has turned every sampler write into the reads it feeds
                    ctx.read_from_leaf(var, leaf.path, reads[leaf])
                    continue
                dest = copy + access_text(ctx, var.type, leaf.path)
                self.out.uniform_copies.append(f"{dest} = {reads[leaf]};")
            if not written:
                for leaf in leaves:
                    ctx.read_from_leaf(var, leaf.path, reads[leaf])
        if block:
            head = f"layout(std140, set = 0, binding = 0) uniform {target.uniform_block}"
            self.out.uniforms.insert(0, "\n".join([head, "{", *block, "};"]))

    def check_sampler(self, leaf: N.InterfaceVar) -> None:
        """A sampler kind the target lacks is an error at the uniform."""
        t = leaf.type
        while isinstance(t, ArrayType):
            t = t.element
        if isinstance(t, SamplerType) and t.kind not in self.target.samplers:
            raise unsupported(
                f"uniform {leaf.cg_name}: {self.target.title} has no {t} textures",
                leaf.span,
                self.target,
            )

    # ------------------------------------------------------------------ varyings

    def source(self, b: str) -> str:
        """The vec4 GLSL expression an input slot bound at ``b`` reads."""
        stage = self.ctx.stage
        if stage is N.Stage.VERTEX:
            loc = binding.attribute_location(b)
            if loc is None:
                raise GlslBackendError(f"vertex input semantic {b} has no attribute")
            if loc not in self._attributes:
                name = binding.varying_name(b)
                if self.ctx.namer.is_taken(name):  # also a varying output (TEXCOORD0 → TEXCOORD0)
                    name = "cg_in_" + b
                name = self.ctx.namer.reserve(name)
                self._attributes[loc] = name
                if self.target.legacy_io:
                    decl = f"attribute vec4 {name};"
                elif self.target.attribute_locations:
                    decl = f"layout(location = {loc}) in vec4 {name};"
                else:
                    decl = f"in vec4 {name};"
                self.out.inputs.append(decl)
            return self._attributes[loc]
        if b == "WPOS":
            return "gl_FragCoord"
        if b == "FACE":
            return "vec4(gl_FrontFacing ? 1.0 : -1.0)"
        return self.varying(b, "in")

    def varying(self, b: str, direction: str) -> str:
        table = self._varyings_in if direction == "in" else self._varyings_out
        if b not in table:
            stage = self.ctx.stage
            # a geometry or tessellation stage reads what the stage before wrote under other
            # names than it writes itself (GLSL has no way to give one shader's input and
            # output one name): vertex → cg_gs_B → (geometry | tess control) → cg_tc_B →
            # tess evaluation → cg_B → fragment
            prefix = {
                (N.Stage.VERTEX, "out"): GEOMETRY_INPUT_PREFIX if self.target.feeds_geometry
                else "",
                (N.Stage.GEOMETRY, "in"): GEOMETRY_INPUT_PREFIX,
                (N.Stage.TESS_CONTROL, "in"): GEOMETRY_INPUT_PREFIX,
                (N.Stage.TESS_CONTROL, "out"): TESS_PREFIX,
                (N.Stage.TESS_EVAL, "in"): TESS_PREFIX,
            }.get((stage, direction), "")
            base = binding.varying_name(b)
            name = self.ctx.namer.reserve(prefix + b if prefix else base)
            table[b] = name
            decls = self.out.inputs if direction == "in" else self.out.outputs
            arrayed = (
                direction == "in" and stage in (N.Stage.GEOMETRY, N.Stage.TESS_CONTROL,
                                                 N.Stage.TESS_EVAL)
            ) or (direction == "out" and stage is N.Stage.TESS_CONTROL)  # fmt: skip
            array = "[]" if arrayed else ""
            if self.target.legacy_io:
                decls.append(f"varying vec4 {name};")
            elif self.target.varying_locations:
                loc = varying_location(b)
                if loc is None:
                    # a semantic the other targets take (TEXCOORD8, TEXCOORD9) but that has
                    # no slot of this target's location table
                    raise unsupported(
                        f"varying semantic {b} has no location", self._span, self.target
                    )
                decls.append(f"layout(location = {loc}) {direction} vec4 {name}{array};")
            else:
                decls.append(f"{direction} vec4 {name}{array};")
        return table[b]

    def vertex_source(self, b: str, i: int) -> str:
        """The vec4 a geometry or tessellation program reads for semantic ``b`` of input
        vertex (control point) ``i``, or for a per-primitive semantic."""
        if b == "POSITION":
            return f"gl_in[{i}].gl_Position"
        if b == "PSIZE":
            return f"vec4(gl_in[{i}].gl_PointSize, 0.0, 0.0, 1.0)"
        if b in ("PRIMITIVEID", "INSTANCEID"):
            name = "gl_PrimitiveIDIn" if self.ctx.stage is N.Stage.GEOMETRY else "gl_PrimitiveID"
            return f"vec4(float({name}), 0.0, 0.0, 1.0)"
        if b == "CONTROLPOINT_ID":
            return "vec4(float(gl_InvocationID), 0.0, 0.0, 1.0)"
        if b == "TESSCOORD":
            return "vec4(gl_TessCoord, 1.0)"
        if b == "UV":
            return "vec4(gl_TessCoord.xy, 0.0, 1.0)"
        return f"{self.varying(b, 'in')}[{i}]"

    def tess_sink(self, b: str, src: str, t: Type, k: int) -> str:
        """A tessellation control program's store of output slot ``k`` to ``b``: per control
        point (``gl_out[gl_InvocationID]``, ``cg_tc_B[gl_InvocationID]``) or a level."""
        if b in TESS_LEVELS:
            name, size = TESS_LEVELS[b]
            if k >= size:
                # an output larger than the levels (``float2x2 inner[2]``): cgc warns (C7019,
                # "too large for semantic") and stores what fits; GLSL rejects the index
                return f"// slot {k} of {b} is past {name}[{size}]"
            return f"{name}[{k}] = {to_float(src, t)};"
        if b == "POSITION":
            return f"gl_out[gl_InvocationID].gl_Position = {to_vec4(src, t)};"
        if b == "PSIZE":
            return f"gl_out[gl_InvocationID].gl_PointSize = {to_float(src, t)};"
        return f"{self.varying(b, 'out')}[gl_InvocationID] = {to_vec4(src, t)};"

    def sink(self, b: str, src: str, t: Type) -> str:
        """The statement storing output slot ``src`` (Cg type ``t``) to semantic ``b``."""
        if self.ctx.stage is N.Stage.GEOMETRY:
            if b == "PRIMITIVEID":
                return f"gl_PrimitiveID = int({to_float(src, t)});"
            if b == "LAYER":
                return f"gl_Layer = int({to_float(src, t)});"
        if self.ctx.stage in (N.Stage.VERTEX, N.Stage.GEOMETRY, N.Stage.TESS_EVAL):
            if b == "POSITION":
                return f"gl_Position = {to_vec4(src, t)};"
            if b == "PSIZE":
                return f"gl_PointSize = {to_float(src, t)};"
            if b.startswith("CLP"):
                if not self.target.clip_distance:
                    raise unsupported(
                        f"clip-plane output {b} ({self.target.title} has no gl_ClipDistance)",
                        self._span,
                        self.target,
                    )
                return f"gl_ClipDistance[{int(b[3:])}] = {to_float(src, t)};"
            value = to_vec4(src, t)
            if b in _CLAMPED:
                value = f"clamp({value}, 0.0, 1.0)"
            return f"{self.varying(b, 'out')} = {value};"
        if b == "DEPTH":
            return f"gl_FragDepth = {to_float(src, t)};"
        loc = binding.fragment_output_location(b)
        if loc is None:
            raise GlslBackendError(f"fragment output semantic {b}")
        if self.target.legacy_io:
            dest = f"gl_FragData[{loc}]" if self._frag_data else "gl_FragColor"
            self._varyings_out.setdefault(b, dest)
            return f"{dest} = {to_vec4(src, t)};"
        if b not in self._varyings_out:
            name = binding.varying_name(b)
            if b in self._varyings_in:  # the program also reads varying COLORn
                name = "cg_out_" + b
            self._varyings_out[b] = self.ctx.namer.reserve(name)
            layout = f"layout(location = {loc}) " if self.target.output_locations else ""
            self.out.outputs.append(f"{layout}out vec4 {self._varyings_out[b]};")
        return f"{self._varyings_out[b]} = {to_vec4(src, t)};"

    def glsl_name_of(self, b: str, direction: N.Direction) -> tuple[str, int | None]:
        stage = self.ctx.stage
        if stage is N.Stage.VERTEX and direction is N.Direction.IN:
            loc = binding.attribute_location(b)
            return self._attributes[loc] if loc is not None else "", loc
        between = (N.Stage.GEOMETRY, N.Stage.TESS_CONTROL, N.Stage.TESS_EVAL)
        if direction is N.Direction.IN and stage in between:
            special = {
                "POSITION": "gl_in", "PSIZE": "gl_in", "CONTROLPOINT_ID": "gl_InvocationID",
                "TESSCOORD": "gl_TessCoord", "UV": "gl_TessCoord",
                "PRIMITIVEID": "gl_PrimitiveIDIn" if stage is N.Stage.GEOMETRY
                else "gl_PrimitiveID",
            }  # fmt: skip
            if b in special:
                return special[b], None
            return self._varyings_in[b], self.varying_location(b)
        if stage is N.Stage.TESS_CONTROL:
            special = {"POSITION": "gl_out", "PSIZE": "gl_out", "EDGETESS": "gl_TessLevelOuter",
                       "INNERTESS": "gl_TessLevelInner"}  # fmt: skip
            if b in special:
                return special[b], None
            return self._varyings_out[b], self.varying_location(b)
        if direction is N.Direction.IN:
            special = {"WPOS": "gl_FragCoord", "FACE": "gl_FrontFacing"}
            if b in special:
                return special[b], None
            return self._varyings_in[b], self.varying_location(b)
        if stage is N.Stage.GEOMETRY and b in ("PRIMITIVEID", "LAYER"):
            return {"PRIMITIVEID": "gl_PrimitiveID", "LAYER": "gl_Layer"}[b], None
        if stage in (N.Stage.VERTEX, N.Stage.GEOMETRY, N.Stage.TESS_EVAL):
            special = {"POSITION": "gl_Position", "PSIZE": "gl_PointSize"}
            if b.startswith("CLP"):
                return f"gl_ClipDistance[{int(b[3:])}]", None
            if b in special:
                return special[b], None
            return self._varyings_out[b], self.varying_location(b)
        if b == "DEPTH":
            return "gl_FragDepth", None
        return self._varyings_out[b], binding.fragment_output_location(b)

    def varying_location(self, b: str) -> int | None:
        return varying_location(b) if self.target.varying_locations else None

    def plan_varyings(self, uniform_ids: set[int]) -> None:
        ctx = self.ctx
        entry = self.program.entry
        for k, p in enumerate(entry.params):
            if p.var.id in uniform_ids:
                continue
            if holds_sampler(p.var.type):
                raise unsupported(f"varying parameter {p.var.name} holds a sampler", p.var.span)
            name = ctx.namer.reserve(f"cg_arg_{k}")
            self.out.param_locals[p.var.id] = name
        varyings = [v for v in self.program.interface if v.variability is N.Variability.VARYING]
        # varyings between the stages keep their names (so any pair links); where a vertex
        # attribute or a fragment output would meet one, that one gives way
        first = N.Direction.OUT if ctx.stage is N.Stage.VERTEX else N.Direction.IN
        varyings.sort(key=lambda v: v.direction is not first)
        packed: list[str] = []
        for leaf in varyings:
            self._span = leaf.span
            hv = self._host_of.get(leaf)
            if hv is not None and len(units(leaf.type)) == 1:
                self.host_input(leaf, hv)
                continue
            if leaf.binding is None:
                # bound to nothing (a fragment input on POSITION, which sema does not let be
                # read, or one without a semantic and no free slot, W2013): an input reads
                # what a varying nobody writes reads, an output goes nowhere
                if leaf.direction is N.Direction.IN:
                    root = self.root_text(leaf)
                    for suffix, ut in units(leaf.type):
                        stmt = f"{root}{suffix} = {from_vec4(UNWRITTEN, ut)};"
                        into_global = (
                            leaf.root is not None and leaf.root.id not in self.out.param_locals
                        )
                        (self.out.global_inputs if into_global else self.out.param_inputs).append(
                            stmt
                        )
                continue
            if ctx.stage is N.Stage.GEOMETRY or (
                ctx.stage in (N.Stage.TESS_CONTROL, N.Stage.TESS_EVAL)
                and leaf.direction is N.Direction.IN
            ):
                self.plan_geometry_leaf(leaf)
                continue
            if ctx.stage is N.Stage.TESS_CONTROL:
                root = self.root_text(leaf)
                for k, (suffix, ut) in enumerate(units(leaf.type)):
                    b = leaf.binding if leaf.binding in binding.TESS_OUTPUTS else binding_at(
                        leaf.binding, k, ctx.stage, leaf.direction
                    )
                    self.out.output_writes.append(self.tess_sink(b, root + suffix, ut, k))
                name, location = self.glsl_name_of(leaf.binding, leaf.direction)
                self.slots[leaf] = Slot(name, location)
                continue
            root = self.root_text(leaf)
            is_in = leaf.direction is N.Direction.IN
            if leaf.component and not is_in:
                # cgc packed it beside another varying: its store follows that one's
                ((suffix, ut),) = units(leaf.type)
                dest = self.varying(leaf.binding, "out")
                packed.append(packed_store(dest, root + suffix, ut, leaf.component))
                name, location = self.glsl_name_of(leaf.binding, leaf.direction)
                self.slots[leaf] = Slot(name, location)
                continue
            for k, (suffix, ut) in enumerate(units(leaf.type)):
                b = binding_at(leaf.binding, k, ctx.stage, leaf.direction)
                if is_in:
                    src = from_vec4_at(self.source(b), ut, leaf.component)
                    stmt = f"{root}{suffix} = {src};"
                    into_global = (
                        leaf.root is not None and leaf.root.id not in self.out.param_locals
                    )
                    (self.out.global_inputs if into_global else self.out.param_inputs).append(stmt)
                else:
                    self.out.output_writes.append(self.sink(b, root + suffix, ut))
            name, location = self.glsl_name_of(leaf.binding, leaf.direction)
            self.slots[leaf] = Slot(name, location)
        self.out.output_writes.extend(packed)

    def plan_geometry_leaf(self, leaf: N.InterfaceVar) -> None:
        """A geometry program's leaf: an input read once per vertex of the primitive (an
        AttribArray) or once (PRIMITIVEID; another semantic reads vertex 0, as gp4gp does), or
        an output that emitVertex writes (``geometry.emit_lines``) and main does not."""
        assert leaf.binding is not None
        if leaf.direction is N.Direction.OUT:
            for k in range(len(units(leaf.type))):
                b = binding_at(leaf.binding, k, N.Stage.GEOMETRY, leaf.direction)
                if b not in ("POSITION", "PSIZE", "PRIMITIVEID", "LAYER") and not b.startswith(
                    "CLP"
                ):
                    self.varying(b, "out")
            name, location = self.glsl_name_of(leaf.binding, leaf.direction)
            self.slots[leaf] = Slot(name, location)
            return
        root = self.root_text(leaf)
        into_global = leaf.root is not None and leaf.root.id not in self.out.param_locals
        stmts = self.out.global_inputs if into_global else self.out.param_inputs
        vertices = range(leaf.per_vertex) if leaf.per_vertex else [None]
        for i in vertices:
            at = "" if i is None else f"[{i}]"
            for k, (suffix, ut) in enumerate(units(leaf.type)):
                b = binding_at(leaf.binding, k, self.ctx.stage, leaf.direction)
                src = self.vertex_source(b, 0 if i is None else i)
                stmts.append(f"{root}{at}{suffix} = {from_vec4(src, ut)};")
        name, location = self.glsl_name_of(leaf.binding, leaf.direction)
        self.slots[leaf] = Slot(name, location)

    def host_input(self, leaf: N.InterfaceVar, hv: HostValue) -> None:
        """A vertex input the host feeds through its own attribute, or a constant."""
        if hv.name is None:
            src = hv.constant or UNWRITTEN
        else:
            src = hv.name
            if src not in self._host_attributes:
                self._host_attributes.add(src)
                if self.target.legacy_io:
                    decl = f"attribute vec4 {src};"
                elif self.target.attribute_locations and hv.location is not None:
                    decl = f"layout(location = {hv.location}) in vec4 {src};"
                else:
                    decl = f"in vec4 {src};"
                self.out.inputs.append(decl)
        ((_, ut),) = units(leaf.type)
        stmt = f"{self.root_text(leaf)} = {from_vec4(src, ut)};"
        into_global = leaf.root is not None and leaf.root.id not in self.out.param_locals
        (self.out.global_inputs if into_global else self.out.param_inputs).append(stmt)
        self.slots[leaf] = Slot(hv.name or "", hv.location)

    def declare_host_blocks(self) -> None:
        """A stage on its own declares the host's blocks and samplers itself."""
        self.out.uniforms[:0] = declare_host(list(self.host_uniforms.values()))

    def root_text(self, leaf: N.InterfaceVar) -> str:
        if leaf.root is None:
            base, t = "cg_ret", self.program.entry.return_type
        elif leaf.root.id in self.out.param_locals:
            base, t = self.out.param_locals[leaf.root.id], leaf.root.type
        else:
            base, t = self.ctx.var_name(leaf.root), leaf.root.type
        return base + access_text(self.ctx, t, leaf.path)
