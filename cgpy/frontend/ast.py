"""The syntax tree: what the Cg source says, before names and types are resolved.

One small dataclass per construct, each with the ``span`` of the text it came from.  Types are
still written names here (``TypeRef``); the checker turns them into ``cgpy.ir.types``.
"""

from __future__ import annotations

from cgpy.core.dataclass import dataclass, field
from cgpy.core.source import Span


@dataclass
class Node:
    span: Span


@dataclass
class TypeRef(Node):
    name: str  # "float3", "sampler2D", "Light"; "AttribArray" for a template
    struct_keyword: bool = False
    #: ``AttribArray<float4>``, ``OutputPatch<T, 4>``: the element type and the written size
    element: TypeRef | None = None
    size: int | None = None


@dataclass
class Semantic(Node):
    text: str  # "POSITION", "TEXCOORD0", "state.matrix.mvp", "register(c0)"
    is_register: bool = False


# ----------------------------------------------------------------------------- expressions


@dataclass
class Expr(Node):
    pass


@dataclass
class Name(Expr):
    name: str


@dataclass
class IntLit(Expr):
    value: int
    text: str


@dataclass
class FloatLit(Expr):
    value: float
    text: str
    suffix: str  # "", "f", "h", "x"


@dataclass
class BoolLit(Expr):
    value: bool


@dataclass
class UnaryOp(Expr):
    op: str  # "-", "+", "!", "~"
    operand: Expr


@dataclass
class BinaryOp(Expr):
    op: str
    left: Expr
    right: Expr


@dataclass
class Ternary(Expr):
    cond: Expr
    if_true: Expr
    if_false: Expr


@dataclass
class Assignment(Expr):
    op: str  # "=", "+=", ...
    target: Expr
    value: Expr


@dataclass
class IncDec(Expr):
    op: str  # "++" or "--"
    prefix: bool
    target: Expr


@dataclass
class CallExpr(Expr):
    name: str
    name_span: Span
    args: list[Expr]


@dataclass
class SemanticArg(Expr):
    """``p : POSITION`` as an argument (only ``emitVertex`` takes one)."""

    value: Expr
    semantic: Semantic


@dataclass
class ConstructorExpr(Expr):
    type: TypeRef
    args: list[Expr]


@dataclass
class ArrayConstructorExpr(Expr):
    """``float[](1, 2, 3)`` or ``float[3](...)``: GLSL's array constructor, which cgc takes."""

    type: TypeRef
    dims: list[Expr | None]
    args: list[Expr]


@dataclass
class CastExpr(Expr):
    type: TypeRef
    dims: list[Expr | None]
    operand: Expr


@dataclass
class IndexExpr(Expr):
    base: Expr
    index: Expr


@dataclass
class MemberExpr(Expr):
    base: Expr
    member: str
    member_span: Span


@dataclass
class MethodCall(Expr):
    """``light.illuminate(P, L)``: a member function called on a struct or interface value."""

    base: Expr
    name: str
    name_span: Span
    args: list[Expr]


@dataclass
class CommaExpr(Expr):
    exprs: list[Expr]


@dataclass
class InitList(Expr):
    elements: list[Expr]


# ----------------------------------------------------------------------------- declarations


@dataclass
class Declarator(Node):
    name: str
    dims: list[Expr | None] = field(default_factory=list)
    semantic: Semantic | None = None
    init: Expr | None = None
    annotations: list[Annotation] = field(default_factory=list)  # CgFX ``< ... >``


@dataclass
class VarDecl(Node):
    qualifiers: list[str]
    type: TypeRef
    declarators: list[Declarator]


@dataclass
class StructMember(Node):
    type: TypeRef
    name: str
    dims: list[Expr | None]
    semantic: Semantic | None
    #: the member's qualifiers (``uniform float2 texture_size;``)
    qualifiers: list[str] = field(default_factory=list)


@dataclass
class StructDecl(Node):
    name: str
    members: list[StructMember]
    declarators: list[Declarator] = field(default_factory=list)
    #: member functions (``float3 color() { return Clight; }``), in the order written
    methods: list[FunctionDecl] = field(default_factory=list)
    #: ``struct S : Light``: the interface it implements, and where that name is written
    interface: Name | None = None


@dataclass
class InterfaceDecl(Node):
    """``interface Light { float3 illuminate(float3 P, out float3 L); };``"""

    name: str
    methods: list[FunctionDecl]


@dataclass
class UniformBlock(Node):
    """``uniform Name { members } instance : BUFFER[n];`` (Cg 3.1 uniform buffers)."""

    name: str
    members: list[StructMember]
    instance: str | None
    semantic: Semantic | None


@dataclass
class TypedefDecl(Node):
    type: TypeRef
    name: str
    dims: list[Expr | None]
    struct: StructDecl | None = None  # typedef struct { ... } Name;


@dataclass
class ParamDecl(Node):
    qualifiers: list[str]
    type: TypeRef
    name: str | None
    dims: list[Expr | None]
    semantic: Semantic | None
    default: Expr | None


@dataclass
class FunctionDecl(Node):
    qualifiers: list[str]
    return_type: TypeRef
    name: str
    name_span: Span
    params: list[ParamDecl]
    semantic: Semantic | None
    body: Block | None  # None for a prototype
    #: words before the return type: a geometry program's primitives (``TRIANGLE``,
    #: ``LINE_OUT``), a tessellation program's profile and patch (``gp5tcp``, ``PATCH_4``)
    tags: list[Name] = field(default_factory=list)


# ----------------------------------------------------------------------------- statements


@dataclass
class Stmt(Node):
    pass


@dataclass
class Block(Stmt):
    body: list[Node]


@dataclass
class DeclStmt(Stmt):
    decl: Node  # VarDecl, StructDecl or TypedefDecl


@dataclass
class ExprStmt(Stmt):
    expr: Expr | None


@dataclass
class IfStmt(Stmt):
    cond: Expr
    then: Stmt
    otherwise: Stmt | None


@dataclass
class ForStmt(Stmt):
    init: Stmt | None
    cond: Expr | None
    step: list[Expr]
    body: Stmt


@dataclass
class WhileStmt(Stmt):
    cond: Expr
    body: Stmt


@dataclass
class DoStmt(Stmt):
    body: Stmt
    cond: Expr


@dataclass
class BreakStmt(Stmt):
    pass


@dataclass
class ContinueStmt(Stmt):
    pass


@dataclass
class ReturnStmt(Stmt):
    value: Expr | None


@dataclass
class DiscardStmt(Stmt):
    pass


@dataclass
class SwitchGroup(Stmt):
    """``case 1: case 2: statements``: the labels (None for ``default``) and what follows."""

    labels: list[Expr | None]
    label_spans: list[Span]
    body: list[Node]


@dataclass
class SwitchStmt(Stmt):
    selector: Expr
    #: statements before the first label (cgc warns C7024: never run)
    unlabelled: list[Node]
    groups: list[SwitchGroup]


@dataclass
class TranslationUnit(Node):
    decls: list[Node]
    #: every CgFX value the parser built (strings, sampler_state, compile, <name>), in order:
    #: ``frontend/effect.py`` checks that each stands where the effect language allows it
    effect_values: list[Expr] = field(default_factory=list)


# ----------------------------------------------------------------------------- CgFX effects


@dataclass
class StringValue(Expr):
    """``"text"`` (adjacent strings joined), the value of a string parameter or annotation."""

    value: str


@dataclass
class ResourceRef(Expr):
    """``<name>``: a sampler state's reference to a texture parameter."""

    name: str


@dataclass
class CompileValue(Expr):
    """``compile PROFILE "options" entry(args)``: a program a pass (or a program array) holds."""

    profile: str
    profile_span: Span
    options: list[str]
    entry: str
    entry_span: Span
    args: list[Expr]
    options_span: Span | None = None  # the first options string's, where there is one


@dataclass
class StateAssignment(Node):
    """``Name[index] = value;`` in a pass or a ``sampler_state`` block."""

    name: str
    name_span: Span
    index: Expr | None
    value: Expr


@dataclass
class SamplerStateValue(Expr):
    """``sampler_state { states }``, a sampler parameter's initializer."""

    states: list[StateAssignment]


@dataclass
class Annotation(Node):
    """``type name = value;`` inside ``< ... >`` (``string ResourceName;``: no value, None,
    as the Cg runtime takes it)."""

    type: TypeRef
    name: str
    value: Expr | None


@dataclass
class PassDecl(Node):
    name: str | None
    annotations: list[Annotation]
    states: list[StateAssignment]


@dataclass
class TechniqueDecl(Node):
    name: str | None
    annotations: list[Annotation]
    passes: list[PassDecl]
