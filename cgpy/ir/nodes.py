"""The typed IR: what the checker produces and every backend consumes.

Invariants the checker guarantees (backends may rely on them and need not re-check):

* Every expression has a concrete ``type`` and, where it came from source, a ``span``.
* Implicit conversions are explicit ``Convert`` nodes.  The operands of a ``Binary`` have the
  same type (scalars are smeared with ``Convert``, matrices included), except the shift
  operators whose right side may be a scalar ``int``.  Comparisons yield ``bool`` of the operands'
  shape, component-wise; ``&&``/``||``/``!`` are component-wise on bool shapes.
* ``Select`` is Cg's ``?:``: ``cond`` is a bool scalar or a bool vector as wide as the result,
  selecting per component; both arms have the result type.
* Compound assignment (``a += b``) is lowered to ``Assign(a, Binary(ADD, a, b))``; ``++``/``--``
  whose value is unused (statements, ``for`` steps) are lowered to ``Assign`` too.  ``IncDec`` is
  left only where its value is used.
* The arguments of ``Call``/``IntrinsicCall`` already have the parameter types of the chosen
  overload; arguments of ``out``/``inout`` parameters are l-values.  An ``IntrinsicCall``
  carries the overload itself (``overload``, a stdlib table record), resolved once, by sema.
* Matrices are in Cg's terms: ``Index(M, i)`` is row ``i``; ``MatrixSwizzle`` elements are
  ``(row, col)`` pairs, 0-based; ``Construct`` arguments for a matrix fill it row by row.
"""

from __future__ import annotations

from enum import Enum

from cgpy.core.dataclass import dataclass, field
from cgpy.core.source import Span
from cgpy.ir.types import BOOL, VOID, Type

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Protocol
else:
    Protocol = object  # a protocol is a plain base class at run time


class Stage(Enum):
    VERTEX = "vertex"
    FRAGMENT = "fragment"
    GEOMETRY = "geometry"
    TESS_CONTROL = "tess-control"
    TESS_EVAL = "tess-eval"


class Storage(Enum):
    LOCAL = "local"
    PARAM = "param"
    GLOBAL = "global"  # a non-uniform global (``static`` or a plain global initialised once)
    UNIFORM = "uniform"  # a global uniform (or a non-static global, which Cg treats as uniform)


class Direction(Enum):
    IN = "in"
    OUT = "out"
    INOUT = "inout"


class Variability(Enum):
    UNIFORM = "uniform"
    VARYING = "varying"


_ids = iter(range(1, 1 << 62))


@dataclass(eq=False)
class Variable:
    """A named storage location.  Identity matters (two locals may share a name)."""

    name: str
    type: Type
    storage: Storage
    span: Span | None = None
    const: bool = False
    #: unique within its function (locals/params) or program (globals); safe to emit as is
    #: in any backend except for that backend's reserved words.
    unique_name: str = ""
    #: the components of a const variable's initial value, where it is a constant expression
    const_value: tuple[float, ...] | None = None
    id: int = field(default_factory=_ids.__next__)

    def __post_init__(self) -> None:
        if not self.unique_name:
            self.unique_name = self.name

    def __hash__(self) -> int:
        return self.id


# ----------------------------------------------------------------------------- expressions


class Expr:
    type: Type
    span: Span | None


class UnaryOp(Enum):
    NEG = "-"
    NOT = "!"
    BITNOT = "~"


class BinaryOp(Enum):
    ADD = "+"
    SUB = "-"
    MUL = "*"  # component-wise, also for matrices (Cg's ``*`` is never a matrix product)
    DIV = "/"
    MOD = "%"
    LT = "<"
    LE = "<="
    GT = ">"
    GE = ">="
    EQ = "=="
    NE = "!="
    AND = "&&"
    OR = "||"
    BITAND = "&"
    BITOR = "|"
    BITXOR = "^"
    SHL = "<<"
    SHR = ">>"

    @property
    def is_comparison(self) -> bool:
        return self in (
            BinaryOp.LT,
            BinaryOp.LE,
            BinaryOp.GT,
            BinaryOp.GE,
            BinaryOp.EQ,
            BinaryOp.NE,
        )

    @property
    def is_logical(self) -> bool:
        return self in (BinaryOp.AND, BinaryOp.OR)


@dataclass(eq=False)
class Constant(Expr):
    """A scalar literal.  ``value`` is a Python bool, int or float matching ``type``."""

    type: Type
    value: bool | int | float
    span: Span | None = None


@dataclass(eq=False)
class VarRef(Expr):
    var: Variable
    span: Span | None = None

    @property
    def type(self) -> Type:  # type: ignore[override]
        return self.var.type


@dataclass(eq=False)
class Swizzle(Expr):
    """``v.xzy`` on a vector or a scalar (a scalar is one component ``x``).
    A single component yields a scalar; more yield a vector."""

    type: Type
    base: Expr
    components: tuple[int, ...]
    span: Span | None = None


@dataclass(eq=False)
class MatrixSwizzle(Expr):
    """``M._m00_m12`` / ``M._11_23``: elements as 0-based ``(row, col)`` pairs."""

    type: Type
    base: Expr
    elements: tuple[tuple[int, int], ...]
    span: Span | None = None


@dataclass(eq=False)
class Index(Expr):
    """``a[i]``: array element, vector component, or matrix row."""

    type: Type
    base: Expr
    index: Expr
    span: Span | None = None


@dataclass(eq=False)
class Member(Expr):
    type: Type
    base: Expr
    field: str
    span: Span | None = None


@dataclass(eq=False)
class Unary(Expr):
    type: Type
    op: UnaryOp
    operand: Expr
    span: Span | None = None


@dataclass(eq=False)
class Binary(Expr):
    type: Type
    op: BinaryOp
    left: Expr
    right: Expr
    span: Span | None = None


@dataclass(eq=False)
class Select(Expr):
    type: Type
    cond: Expr
    if_true: Expr
    if_false: Expr
    span: Span | None = None


class ConvertKind(Enum):
    """What a ``Convert`` does, so backends need not re-derive it from the two types."""

    KIND = "kind"  # same shape, another base kind (int3 → float3)
    SMEAR = "smear"  # scalar or 1-vector → vector or matrix (every component the same)
    TRUNCATE = "truncate"  # vector → shorter vector or scalar: the leading components
    MATRIX_BLOCK = "matrix_block"  # matrix → smaller matrix: the upper-left block
    RESHAPE = "reshape"  # float1 ↔ float, or a same-count vector ↔ matrix (row by row)


@dataclass(eq=False)
class Convert(Expr):
    """Conversion of ``operand`` to ``type``; may change the base kind at the same time."""

    type: Type
    operand: Expr
    kind: ConvertKind
    implicit: bool = True
    span: Span | None = None


@dataclass(eq=False)
class Construct(Expr):
    """``float4(v.xyz, 1)``, ``float3x3(r0, r1, r2)``: scalars and vectors (already of the
    result's base kind) whose components, in order, fill the vector or the matrix row by row."""

    type: Type
    args: list[Expr]
    span: Span | None = None


@dataclass(eq=False)
class InitList(Expr):
    """A brace initialiser ``{a, b, c}`` for an array, a struct, a vector or a matrix: one
    element per array element / struct field / component (already converted)."""

    type: Type
    elements: list[Expr]
    span: Span | None = None


@dataclass(eq=False)
class Call(Expr):
    """A call of a user function (overload already resolved)."""

    type: Type
    function: Function
    args: list[Expr]
    span: Span | None = None


class IntrinsicOverload(Protocol):
    """What the IR itself reads of a standard-library overload.

    The record sema puts here is a ``cgpy.stdlib.records.Overload``: its ``entry`` is the
    table entry (GLSL spelling, NumPy implementation, tolerance).  The IR names only this
    protocol, so it depends on no stdlib module (the stdlib depends on the IR's types).
    """

    @property
    def name(self) -> str: ...

    @property
    def params(self) -> tuple[Type, ...]: ...

    @property
    def result(self) -> Type: ...

    @property
    def out_params(self) -> frozenset[int]: ...


@dataclass(eq=False)
class IntrinsicCall(Expr):
    """A call of a Cg standard-library function; ``overload`` is the signature sema chose, a
    record of ``cgpy.stdlib.table`` that leads to its entry (backends read it, never a name)."""

    type: Type
    overload: IntrinsicOverload
    args: list[Expr]
    span: Span | None = None

    @property
    def name(self) -> str:
        return self.overload.name

    @property
    def param_types(self) -> tuple[Type, ...]:
        return self.overload.params


@dataclass(eq=False)
class Assign(Expr):
    """``target = value``; its value is the assigned value (so ``a = b = c`` nests)."""

    target: Expr
    value: Expr
    span: Span | None = None

    @property
    def type(self) -> Type:  # type: ignore[override]
        return self.target.type


@dataclass(eq=False)
class IncDec(Expr):
    """``++x``/``x++``/``--x``/``x--`` whose value is used.  ``delta`` is +1 or -1."""

    target: Expr
    delta: int
    prefix: bool
    span: Span | None = None

    @property
    def type(self) -> Type:  # type: ignore[override]
        return self.target.type


# ----------------------------------------------------------------------------- statements


class Stmt:
    span: Span | None


@dataclass(eq=False)
class Block(Stmt):
    body: list[Stmt]
    span: Span | None = None


@dataclass(eq=False)
class VarDecl(Stmt):
    var: Variable
    init: Expr | None = None
    span: Span | None = None


@dataclass(eq=False)
class ExprStmt(Stmt):
    expr: Expr
    span: Span | None = None


@dataclass(eq=False)
class If(Stmt):
    cond: Expr  # bool scalar
    then: Stmt
    otherwise: Stmt | None = None
    span: Span | None = None


@dataclass(eq=False)
class For(Stmt):
    init: list[Stmt]
    cond: Expr | None  # bool scalar; None means forever
    step: list[Expr]
    body: Stmt
    span: Span | None = None


@dataclass(eq=False)
class While(Stmt):
    cond: Expr
    body: Stmt
    span: Span | None = None


@dataclass(eq=False)
class DoWhile(Stmt):
    body: Stmt
    cond: Expr
    span: Span | None = None


@dataclass(eq=False)
class Break(Stmt):
    span: Span | None = None


@dataclass(eq=False)
class Continue(Stmt):
    span: Span | None = None


@dataclass(eq=False)
class Return(Stmt):
    value: Expr | None = None
    span: Span | None = None


@dataclass(eq=False)
class Discard(Stmt):
    span: Span | None = None


@dataclass(eq=False)
class EmitVertex(Stmt):
    """A geometry program's ``emitVertex(a : POSITION, b : COLOR, ...)``: one output vertex.
    ``bindings`` holds each value's canonical semantic (written or inferred by sema)."""

    values: list[Expr]
    bindings: tuple[str, ...]
    span: Span | None = None


@dataclass(eq=False)
class RestartStrip(Stmt):
    """``restartStrip()``: the next emitted vertex starts a new strip."""

    span: Span | None = None


# ----------------------------------------------------------------------------- functions


@dataclass(eq=False)
class Param:
    var: Variable
    direction: Direction = Direction.IN
    uniform: bool = False
    semantic: str | None = None
    default: Expr | None = None


@dataclass(eq=False)
class Function:
    name: str
    params: list[Param]
    return_type: Type = VOID
    return_semantic: str | None = None
    body: Block | None = None
    span: Span | None = None
    #: unique across the program (overloads get distinct names); safe to emit.
    unique_name: str = ""
    #: the words written before the return type (``TRIANGLE``, ``LINE_OUT``, ``gp5tcp``)
    tags: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not self.unique_name:
            self.unique_name = self.name


@dataclass(eq=False)
class GlobalVar:
    var: Variable
    init: Expr | None = None
    semantic: str | None = None


# ----------------------------------------------------------------------------- the interface


@dataclass(frozen=True)
class Access:
    """One step from an interface root to a leaf: a struct member or an array element."""

    member: str | None = None
    index: int | None = None


@dataclass(eq=False)
class InterfaceVar:
    """One leaf of the entry point's interface: a uniform, a varying input or an output.

    ``root`` is the entry parameter or global variable the leaf lives in (None: the entry's
    return value); ``path`` leads from it to the leaf.  Leaves are numeric (scalar, vector,
    matrix), samplers, or arrays of those (uniform arrays stay arrays so they can be indexed).
    """

    cg_name: str  # as reflection shows it: "lights[0].color", "IN.position", "modelViewProj"
    type: Type
    direction: Direction  # IN or OUT
    variability: Variability
    semantic: str | None  # as written (upper-cased), e.g. "TEXCOORD0", "state.matrix.mvp"
    binding: str | None  # canonical: "POSITION", "ATTR2", "TEXCOORD0", "COLOR0", "DEPTH", ...
    root: Variable | None
    path: tuple[Access, ...] = ()
    default: tuple[float, ...] | None = None  # flat, row by row for matrices
    span: Span | None = None
    #: a geometry or tessellation input declared ``AttribArray<T>``: one value of ``type``
    #: per vertex of the primitive (the root holds an array of this many); 0 otherwise
    per_vertex: int = 0
    #: the first component of ``binding``'s vec4 the leaf lives in: 0, or where cgc packs a
    #: varying without a semantic beside another one (``TEX0.z`` after a float2 in TEX0.xy)
    component: int = 0


@dataclass(frozen=True)
class Primitives:
    """What a geometry or tessellation program takes and makes.

    Geometry: ``input`` is POINT, LINE, LINE_ADJ, TRIANGLE or TRIANGLE_ADJ (``vertices`` of
    them per primitive), ``output`` POINT_OUT, LINE_OUT or TRIANGLE_OUT (strips), and
    ``max_vertices`` bounds the vertices one invocation emits.  Tessellation: ``vertices`` is
    the patch size (``PATCH_N``), ``output_vertices`` the control program's output patch,
    ``domain`` TRIANGLES, QUADS or ISOLINES, ``partitioning`` and ``winding`` the evaluation
    program's layout (GLSL's words: ``equal_spacing``, ``cw``; cgc's defaults), ``output``
    POINT_MODE where it emits points.
    """

    input: str = ""
    output: str = ""
    vertices: int = 1
    max_vertices: int = 0
    output_vertices: int = 0
    domain: str = ""
    partitioning: str = "equal_spacing"
    winding: str = "cw"


@dataclass(frozen=True)
class InterfaceBinding:
    """A uniform or global the program declares with an interface type (``uniform Light l``),
    and what it is bound to: a struct's name (its members are then in ``interface``), the
    names of the instances connected to it, or None (nothing: it holds no data)."""

    name: str
    interface: str  # "Light", "Layer[]"
    bound: str | tuple[str, ...] | None


@dataclass(eq=False)
class Program:
    """One entry point, checked, with everything it reaches."""

    stage: Stage
    entry: Function
    functions: list[Function]  # callees before callers; the entry last
    structs: list[Type]  # StructTypes in declaration order
    globals: list[GlobalVar]
    interface: list[InterfaceVar]
    source_name: str = "<string>"
    #: geometry and tessellation programs' primitives; None for vertex and fragment programs
    primitives: Primitives | None = None
    #: its uniforms and globals of interface type, and what each is bound to (reflection)
    interface_bindings: list[InterfaceBinding] = field(default_factory=list)

    def inputs(self) -> list[InterfaceVar]:
        return [
            v
            for v in self.interface
            if v.direction is Direction.IN and v.variability is Variability.VARYING
        ]

    def outputs(self) -> list[InterfaceVar]:
        return [v for v in self.interface if v.direction is Direction.OUT]

    def uniforms(self) -> list[InterfaceVar]:
        return [v for v in self.interface if v.variability is Variability.UNIFORM]


TRUE = Constant(BOOL, True)
