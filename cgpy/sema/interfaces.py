"""Interfaces and member functions, lowered to plain functions before the IR.

Cg's object model (Cg 2.0 spec; the User's Manual, "Interfaces"), as cgc 3.1 gives it:

* a struct may hold member functions; inside one, the struct's members are named bare (they
  hide globals of the same name; a local or a parameter hides them), and there is no ``this``
  (a reserved word).  An assignment to a member lasts: ``b.bump(x)`` changes ``b``;
* ``interface Light { float3 illuminate(float3 P, out float3 L); };`` lists prototypes;
  ``struct SpotLight : Light { ... }`` must define each of them (cgc C1303);
* a value of interface type needs its concrete struct known at compile time (cgc C1306 at the
  call).  Here that comes from a binding (``compile(..., interfaces={"light": "SpotLight"})``,
  the runtime's cgCreateParameter/cgConnectParameter), from a struct passed where the interface
  is expected (``myfunc(spot)``: the function is checked once per concrete type), or, in a
  CgFX effect, from the instances connected to an interface parameter.

Each member function ``S::f(params)`` becomes the plain function ``S_f(inout S this, params)``
(``in`` where its body writes no member); ``s.f(a)`` becomes ``S_f(s, a)``.  An array of
interface instances (layers.cgfx's ``Layer layers[]``) becomes one dispatch function per method,
``if (i == 0) return inst0.m(...); ...``, and ``layers.length`` a constant.  Backends see only
structs and functions.
"""

from __future__ import annotations

from cgpy.core import dataclass as dc
from cgpy.core.dataclass import dataclass, field
from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import Span
from cgpy.frontend import ast
from cgpy.ir import nodes as ir
from cgpy.ir import walk
from cgpy.ir.types import INT, ArrayType, StructType, Type
from cgpy.sema.constant import fold
from cgpy.sema.values import Poison, is_lvalue, root_variable

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Any, Protocol
else:
    Protocol = object  # a protocol is a plain base class at run time

if TYPE_CHECKING:  # the effect model is not on a plain compile's path
    from cgpy.ir import effect as fx

#: the statement checker (``sema.checker.Checker``): its types, functions, scopes, diagnostics
if TYPE_CHECKING:  # a type for the checker alone (no typing at run time)
    Checker = Any


class ExpressionChecker(Protocol):
    """What this module needs of ``sema.expressions.ExpressionChecker`` (which calls it)."""

    c: Any

    def check(self, node: ast.Expr) -> ir.Expr: ...

    def fail(self, code: str, message: str, span: Span | None, *notes: str) -> Exception: ...

    def _call_user(
        self, node: ast.CallExpr, overloads: list[ir.Function], args: list[ir.Expr]
    ) -> ir.Expr: ...


#: the name of a member function's hidden first parameter in the checker's scopes: not an
#: identifier, so a program cannot name it (Cg has no ``this``: cgc reserves the word); the
#: backends see it as ``this``
THIS = "this()"

#: what an interface-typed variable is bound to: a struct type's name (a uniform of that type),
#: an instance's name (an effect parameter of a struct type connected to it), or for an array,
#: a list of either
Binding = str | list[str]


@dataclass(frozen=True)
class InterfaceType(Type):
    """The type of a value declared with an interface: it never reaches the IR (every use is
    resolved to a concrete struct here, or rejected)."""

    name: str

    @property
    def cg_name(self) -> str:
        return self.name


@dataclass
class Interface:
    name: str
    decl: ast.InterfaceDecl
    #: method name -> its prototypes (with the interface's types resolved)
    methods: dict[str, list[ast.FunctionDecl]] = field(default_factory=dict)


@dataclass
class InstanceArray:
    """An interface array bound to instances (``layers[]`` connected to six layers)."""

    name: str
    interface: Interface
    instances: list[ir.Variable]
    span: Span
    #: method name -> its dispatch function (made on first use)
    dispatchers: dict[str, list[ir.Function]] = field(default_factory=dict)


@dataclass
class Objects:
    """The checker's bookkeeping of interfaces and member functions."""

    interfaces: dict[str, Interface] = field(default_factory=dict)
    #: (struct name, method name) -> its overloads, as plain functions
    methods: dict[tuple[str, str], list[ir.Function]] = field(default_factory=dict)
    #: a member function -> its struct
    owner: dict[ir.Function, StructType] = field(default_factory=dict)
    #: a member function -> its place in its struct (a body sees only those above it)
    ordinal: dict[ir.Function, int] = field(default_factory=dict)
    #: a member function that writes its struct -> its copy called on values (``in`` this)
    by_value: dict[ir.Function, ir.Function] = field(default_factory=dict)
    #: a struct -> the interface it implements
    implements: dict[str, str] = field(default_factory=dict)
    #: interface-typed names -> what they are bound to (from the caller)
    bindings: dict[str, Binding] = field(default_factory=dict)
    instance_arrays: dict[str, InstanceArray] = field(default_factory=dict)
    #: every uniform or global declared with an interface type: (name, interface as written)
    #: -> what it is bound to (for reflection)
    declared: dict[str, tuple[str, str | tuple[str, ...] | None]] = field(default_factory=dict)
    #: the instance arrays each body used
    used_arrays: dict[str, set[ir.Function | None]] = field(default_factory=dict)
    #: a function with interface parameters -> its declaration (checked per concrete type)
    generic: dict[str, list[ast.FunctionDecl]] = field(default_factory=dict)
    #: (function declaration id, concrete types) -> the instance already made
    instances: dict[tuple[int, tuple[str, ...]], ir.Function] = field(default_factory=dict)


def method_key(struct: str, method: str) -> str:
    """The name a member function has among the checker's functions: one no program can
    write, so it never meets a global function's overloads."""
    return f"{struct}::{method}"


# ----------------------------------------------------------------------------- declarations


def declare_interface(c: Checker, decl: ast.InterfaceDecl) -> None:
    if decl.name in c.types or decl.name in c.objects.interfaces:
        c.diags.error("E1403", f"'{decl.name}' is already declared as a type", decl.span)
        return
    iface = Interface(decl.name, decl)
    for m in decl.methods:
        iface.methods.setdefault(m.name, []).append(m)
    c.objects.interfaces[decl.name] = iface
    c.types[decl.name] = InterfaceType(decl.name)


def declare_methods(c: Checker, decl: ast.StructDecl, st: StructType) -> None:
    """Declare a struct's member functions as plain functions and check that it implements
    its interface."""
    objects = c.objects
    for m in decl.methods:
        if st.field(m.name) is not None:
            c.diags.error(
                "E1407",
                f"the name '{m.name}' is already defined in '{st.name}' (cgc C1002)",
                m.name_span,
                "a member function cannot share a data member's name",
            )
            continue
        own = m.params
        if len(own) == 1 and own[0].name is None and own[0].type.name == "void" and not own[0].dims:
            own = []  # f(void)
        this = ast.ParamDecl(m.span, ["inout"], ast.TypeRef(m.span, st.name), THIS, [], None, None)
        lowered = dc.replace(m, name=method_key(st.name, m.name), params=[this, *own])
        before = list(c.functions.get(lowered.name, []))
        try:
            c.declare_function(lowered)
        except Poison:
            continue
        overloads = c.functions.get(lowered.name, [])
        for i, fn in enumerate(overloads):
            fn.unique_name = f"{st.name}_{m.name}" + (f"_{i}" if i else "")
            fn.params[0].var.unique_name = "this"
            if fn not in before:
                objects.owner[fn] = st
                objects.ordinal[fn] = len(objects.ordinal)
        objects.methods[(st.name, m.name)] = overloads
    if decl.interface is None:
        return
    iface = objects.interfaces.get(decl.interface.name)
    if iface is None and c.builtin_type(decl.interface.name) is not None:
        c.diags.error(
            "E1403", f"'{decl.interface.name}' is not an interface (cgc C1302)", decl.interface.span
        )
        return
    if iface is None and decl.interface.name not in c.types:
        # a name that is no type yet (an interface declared further down) is an old Cg
        # "connector" to cgc: it warns (C7017) and the struct is a plain one
        c.diags.warning(
            "W1400",
            f"use of connectors such as '{decl.interface.name}' is deprecated (cgc C7017); "
            "the struct implements no interface",
            decl.interface.span,
        )
        return
    if iface is None:
        c.diags.error("E1403", f"'{decl.interface.name}' is not an interface", decl.interface.span)
        return
    objects.implements[st.name] = iface.name
    for name, prototypes in iface.methods.items():
        defined = objects.methods.get((st.name, name), [])
        for proto in prototypes:
            if not any(_same_signature(c, proto, fn) for fn in defined):
                c.diags.error(
                    "E1400",
                    f"function '{name}' of interface '{iface.name}' not implemented (cgc C1303)",
                    decl.span,
                    f"'{iface.name}' declares it at {proto.span}",
                )


def _same_signature(c: Checker, proto: ast.FunctionDecl, fn: ir.Function) -> bool:
    try:
        ret = c.resolve_type(proto.return_type)
        types = [c.resolve_type(p.type, p.dims) for p in proto.params if p.name is not None]
    except Poison:
        return True  # already reported
    params = fn.params[1:]
    return ret == fn.return_type and types == [p.var.type for p in params]


def settle_this(c: Checker, fn: ir.Function) -> None:
    """After a member function's body is checked: its ``this`` is ``in`` unless the body writes
    a member (so that ``s.f()`` works on a value that cannot be assigned)."""
    if fn not in c.objects.owner or fn.body is None or not fn.params:
        return
    this = fn.params[0].var
    if not _writes(fn.body, this):
        fn.params[0].direction = ir.Direction.IN


def _writes(body: ir.Block, var: ir.Variable) -> bool:
    for n in walk.walk(body):
        if isinstance(n, (ir.Assign, ir.IncDec)) and root_variable(n.target) is var:
            return True
        if isinstance(n, ir.Call):
            for p, a in zip(n.function.params, n.args, strict=False):
                if p.direction is not ir.Direction.IN and root_variable(a) is var:
                    return True
        if isinstance(n, ir.IntrinsicCall):
            outs = getattr(n.overload, "out_params", ())
            if any(root_variable(n.args[i]) is var for i in outs if i < len(n.args)):
                return True
    return False


def bound_type(c: Checker, name: str, t: Type, span: Span) -> Type:
    """The type a uniform parameter or global declared with an interface has: the struct it is
    bound to by type name, or still the interface (unbound, or bound to instances)."""
    if not isinstance(t, InterfaceType):
        return t
    binding = c.objects.bindings.get(name)
    c.objects.declared[name] = (t.name, binding if isinstance(binding, str) else None)
    if isinstance(binding, str) and binding in c.types:
        concrete = c.types[binding]
        if not isinstance(concrete, StructType) or c.objects.implements.get(binding) != t.name:
            c.diags.error(
                "E1405",
                f"'{name}' is bound to '{binding}', which does not implement '{t.name}'",
                span,
            )
            raise Poison()
        return concrete
    return t


def local_type(c: Checker, t: Type, d: ast.Declarator) -> Type:
    """A local declared with an interface takes the struct of its initial value
    (``Light l = spot;``): cgc resolves its method calls through that assignment."""
    if not isinstance(t, InterfaceType) or d.init is None or d.dims:
        return t
    value = c.exprs.check(d.init)
    if isinstance(value.type, StructType) and c.objects.implements.get(value.type.name) == t.name:
        return value.type
    return t


def bound_array(c: Checker, p: ast.ParamDecl) -> Type | None:
    """A uniform parameter declared as an array of an interface (``uniform Light l[]``) bound
    to an array of a struct (``"SpotLight[4]"``: a compile statement passing ``spots``, an
    effect parameter ``SpotLight spots[4]``): that array type.  None where it is not bound so."""
    binding = c.objects.bindings.get(p.name or "")
    iface = c.types.get(p.type.name)
    if not isinstance(iface, InterfaceType) or len(p.dims) != 1:
        return None
    c.objects.declared[p.name or ""] = (
        iface.name + "[]", binding if isinstance(binding, str) else None
    )
    if binding is None and p.dims == [None]:
        # unsized and unbound: no element (what it holds is the compile statement's to say;
        # a call of an element's member function is C1306)
        return ArrayType(iface, 0)
    if not isinstance(binding, str) or not binding.endswith("]"):
        return None
    struct, _, size = binding[:-1].partition("[")
    concrete = c.types.get(struct)
    if not isinstance(concrete, StructType) or c.objects.implements.get(struct) != iface.name:
        c.diags.error(
            "E1405", f"'{p.name}' is bound to '{binding}', which does not implement "
            f"'{iface.name}'", p.span,
        )
        raise Poison()
    if not size.isdigit() or int(size) < 1:
        c.diags.error("E1405", f"'{p.name}' is bound to '{binding}': no array size", p.span)
        raise Poison()
    return ArrayType(concrete, int(size))


def declare_instances(c: Checker, decl: ast.VarDecl, d: ast.Declarator, iface: Interface) -> bool:
    """A global of interface type bound to instances (effect parameters connected to it):
    the name becomes those instances.  False where it is not bound so."""
    binding = c.objects.bindings.get(d.name)
    connected = tuple([binding] if isinstance(binding, str) else binding or [])
    c.objects.declared[d.name] = (iface.name + ("[]" if d.dims else ""), connected or None)
    if binding is None and d.dims == [None]:
        # an unsized array nothing connects has no element (cgc: its loops run 0 times, a
        # call of a given element is C1306)
        c.objects.instance_arrays[d.name] = InstanceArray(d.name, iface, [], d.span)
        return True
    if binding is None or (isinstance(binding, str) and binding in c.types):
        return False
    names = [binding] if isinstance(binding, str) else list(binding)
    found: list[ir.Variable] = []
    for n in names:
        var = c.globals_scope.lookup(n)
        if var is None or not isinstance(var.type, StructType):
            c.diags.error(
                "E1405", f"'{d.name}' is connected to '{n}', which is no struct instance", d.span
            )
            raise Poison()
        if c.objects.implements.get(var.type.name) != iface.name:
            c.diags.error(
                "E1405",
                f"'{d.name}' is connected to '{n}', whose type '{var.type.name}' does not "
                f"implement '{iface.name}'",
                d.span,
            )
            raise Poison()
        found.append(var)
    if not d.dims:
        if len(found) != 1:
            c.diags.error("E1405", f"'{d.name}' is one value, connected to {len(found)}", d.span)
            raise Poison()
        c.globals_scope.names[d.name] = found[0]  # the name stands for its instance
        return True
    c.objects.instance_arrays[d.name] = InstanceArray(d.name, iface, found, d.span)
    return True


# ----------------------------------------------------------------------------- expressions


def implicit_member(
    x: ExpressionChecker, node: ast.Name, var: ir.Variable | None
) -> ir.Expr | None:
    """Inside a member function, a bare name of a member of its struct (unless a local or a
    parameter of that name hides it)."""
    c = x.c
    fn = c.current
    if fn is None:
        return None
    st = c.objects.owner.get(fn)
    if st is None or (var is not None and var.storage in (ir.Storage.LOCAL, ir.Storage.PARAM)):
        return None
    f = st.field(node.name)
    if f is None:
        return None
    this = fn.params[0].var
    return ir.Member(f.type, ir.VarRef(this, node.span), node.name, node.span)


def instance_array(x: ExpressionChecker, node: ast.Expr) -> InstanceArray | None:
    if isinstance(node, ast.Name):
        var = x.c.scope.lookup(node.name)
        if var is None or var.storage is not ir.Storage.LOCAL:
            found: InstanceArray | None = x.c.objects.instance_arrays.get(node.name)
            if found is not None:
                x.c.objects.used_arrays.setdefault(node.name, set()).add(x.c.current)
            return found
    return None


def sibling_call(x: ExpressionChecker, node: ast.CallExpr) -> ir.Expr | None:
    """``g()`` inside a member function of S, where S has a member function g."""
    c = x.c
    fn = c.current
    st = c.objects.owner.get(fn) if fn is not None else None
    if st is None or fn is None or (st.name, node.name) not in c.objects.methods:
        return None
    # like a global function, a member function is known below its declaration only
    here = c.objects.ordinal[fn]
    above = [m for m in c.objects.methods[(st.name, node.name)] if c.objects.ordinal[m] < here]
    if not above:
        return None
    this = fn.params[0].var
    base = ir.VarRef(this, node.span)
    args = [x.check(a) for a in node.args]
    call = ast.CallExpr(
        node.span, node.name, node.name_span, [ast.Name(node.span, THIS), *node.args]
    )
    return _call_method(x, call, st, node.name, base, args, above)


def method_call(x: ExpressionChecker, node: ast.MethodCall) -> ir.Expr:
    arr = instance_array(x, node.base.base) if isinstance(node.base, ast.IndexExpr) else None
    if arr is not None and isinstance(node.base, ast.IndexExpr):
        return _dispatch(x, node, arr, node.base.index)
    base = x.check(node.base)
    args = [x.check(a) for a in node.args]
    t = base.type
    if isinstance(t, InterfaceType):
        raise x.fail(
            "E1401",
            "cannot determine the type of interface variable: bind it to a struct (cgc C1306)",
            node.span,
            f"'{t.name}' is an interface; its concrete struct must be known at compile time",
        )
    if not isinstance(t, StructType):
        raise x.fail("E1404", f"'{t}' has no member functions", node.name_span)
    call = ast.CallExpr(node.span, node.name, node.name_span, [node.base, *node.args])
    return _call_method(x, call, t, node.name, base, args)


def _call_method(
    x: ExpressionChecker,
    call: ast.CallExpr,
    st: StructType,
    name: str,
    base: ir.Expr,
    args: list[ir.Expr],
    visible: list[ir.Function] | None = None,
) -> ir.Expr:
    overloads = visible or x.c.objects.methods.get((st.name, name))
    if not overloads:
        note = [f"its members: {', '.join(f.name for f in st.fields)}"] if st.fields else []
        raise x.fail(
            "E1402",
            f"'{name}' is not a member function of '{st.name}' (cgc C1009)",
            call.name_span,
            *note,
        )
    if not is_lvalue(base):
        # a member function that writes its struct, called on a value (``make().bump()``):
        # its writes go to a copy, as cgc's do, so it is called in a copy taking ``in`` this
        overloads = [_by_value(x.c, fn) for fn in overloads]
    shown = dc.replace(call, name=name)
    return x._call_user(shown, overloads, [base, *args])


def _by_value(c: Checker, fn: ir.Function) -> ir.Function:
    if fn.params[0].direction is ir.Direction.IN or fn not in c.bodies:
        return fn
    made: ir.Function | None = c.objects.by_value.get(fn)
    if made is None:
        decl = c.bodies[fn]
        this = dc.replace(decl.params[0], qualifiers=["in"])
        copy = dc.replace(
            decl, name=decl.name + " by value", params=[this, *decl.params[1:]]
        )
        c.declare_function(copy)
        made = c.functions[copy.name][-1]
        made.unique_name = fn.unique_name + "_copy"
        made.params[0].var.unique_name = "this"
        c.objects.owner[made] = c.objects.owner[fn]
        c.objects.ordinal[made] = c.objects.ordinal[fn]
        c.objects.by_value[fn] = made
    return made


def _dispatch(
    x: ExpressionChecker, node: ast.MethodCall, arr: InstanceArray, index: ast.Expr
) -> ir.Expr:
    """``layers[i].evaluate(...)``: the instance's method where ``i`` is a constant, else a
    function that picks the instance by ``i``."""
    i = x.check(index)
    folded = fold(i)
    if folded is not None and len(folded) == 1:
        k = int(folded[0])
        if not arr.instances:
            raise x.fail(
                "E1401",
                f"cannot determine the type of interface variable: nothing is connected to "
                f"'{arr.name}' (cgc C1306)",
                node.span,
            )
        if not 0 <= k < len(arr.instances):
            raise x.fail(
                "E1014",
                f"index {k} is outside '{arr.name}' ({len(arr.instances)} instances)",
                index.span,
            )
        inst = arr.instances[k]
        base = ast.Name(index.span, inst.name)
        return x.check(ast.MethodCall(node.span, base, node.name, node.name_span, node.args))
    fns = arr.dispatchers.get(node.name)
    if fns is None:
        fns = _make_dispatchers(x.c, arr, node)
        arr.dispatchers[node.name] = fns
    call = ast.CallExpr(node.span, node.name, node.name_span, [index, *node.args])
    args = [x.check(a) for a in node.args]
    return x._call_user(call, fns, [i, *args])


def _make_dispatchers(c: Checker, arr: InstanceArray, node: ast.MethodCall) -> list[ir.Function]:
    prototypes = arr.interface.methods.get(node.name)
    if not prototypes:
        raise c.exprs.fail(
            "E1402",
            f"'{node.name}' is not a member function of '{arr.interface.name}' (cgc C1009)",
            node.name_span,
        )
    made: list[ir.Function] = []
    for k, proto in enumerate(prototypes):
        span = node.span
        params = [p for p in proto.params if p.name is not None]
        which = "which"
        while any(p.name == which for p in params):
            which += "_"
        selector = ast.ParamDecl(span, [], ast.TypeRef(span, "int"), which, [], None, None)
        body: list[ast.Node] = []
        void = proto.return_type.name == "void"
        if not arr.instances:  # never called: what cgc's loops over no element give
            zero = ast.CastExpr(span, proto.return_type, [], ast.IntLit(span, 0, "0"))
            body.append(ast.ReturnStmt(span, None if void else zero))
        for n, inst in enumerate(arr.instances):
            call = ast.MethodCall(
                span,
                ast.Name(span, inst.name),
                proto.name,
                node.name_span,
                [ast.Name(span, p.name or "") for p in params],
            )
            stmt: ast.Stmt = (
                ast.Block(span, [ast.ExprStmt(span, call), ast.ReturnStmt(span, None)])
                if void
                else ast.ReturnStmt(span, call)
            )
            if n == len(arr.instances) - 1:
                body.append(stmt)
            else:
                test = ast.BinaryOp(
                    span, "==", ast.Name(span, which), ast.IntLit(span, n, str(n))
                )
                body.append(ast.IfStmt(span, test, stmt, None))
        decl = ast.FunctionDecl(
            span,
            [],
            proto.return_type,
            f"{arr.name}[]::{proto.name}",
            node.name_span,
            [selector, *params],
            None,
            ast.Block(span, body),
        )
        c.declare_function(decl)
        fn = c.functions[decl.name][-1]
        fn.unique_name = f"{arr.name}_{proto.name}" + (f"_{k}" if k else "")
        made.append(fn)
    return made


def length(x: ExpressionChecker, node: ast.MemberExpr) -> ir.Expr | None:
    """``layers.length`` of an instance array: how many instances are connected."""
    arr = instance_array(x, node.base)
    if arr is None:
        return None
    if node.member != "length":
        raise x.fail("E1015", f"'{arr.name}' has no member '{node.member}'", node.member_span)
    return ir.Constant(INT, len(arr.instances), node.span)


# ------------------------------------------------------------------- functions of interfaces


def is_generic(c: Checker, decl: ast.FunctionDecl) -> bool:
    """A function with a parameter of interface type (not a uniform: those are bound): it is
    checked once per concrete struct passed to it."""
    return any(
        p.type.name in c.objects.interfaces and "uniform" not in p.qualifiers for p in decl.params
    )


def no_instance(x: ExpressionChecker, node: ast.CallExpr, args: list[ir.Expr]) -> None:
    """A call of a function of an interface whose arguments fit none of its declarations
    (cgc: C1102, incompatible type for the parameter)."""
    decls = x.c.objects.generic[node.name]
    sigs = "; ".join(
        f"{node.name}({', '.join(p.type.name for p in d.params if p.name is not None)})"
        for d in decls[:6]
    )
    arg_types = ", ".join(str(a.type) for a in args)
    raise x.fail(
        "E1024", f"no overload of '{node.name}' takes ({arg_types}) (cgc C1102)",
        node.span, f"candidates: {sigs}; an interface parameter takes a struct implementing it",
    )


def assign_struct(x: ExpressionChecker, target: ir.Expr, value: ir.Expr, node: ast.Expr) -> None:
    """``mylight = spot;`` on a local of interface type: from here on it holds a ``SpotLight``
    (the manual's example: a method call before the assignment is an error, one after it
    calls SpotLight's)."""
    if not isinstance(target, ir.VarRef) or not isinstance(target.var.type, InterfaceType):
        return
    var, iface = target.var, target.var.type
    t = value.type
    if var.storage is not ir.Storage.LOCAL or not isinstance(t, StructType):
        return
    if x.c.objects.implements.get(t.name) != iface.name:
        return  # the conversion reports it
    var.type = t


def instantiate(x: ExpressionChecker, node: ast.CallExpr, args: list[ir.Expr]) -> None:
    """Make the instances of ``node.name``'s generic overloads that these arguments call for
    (each becomes an ordinary overload of the name)."""
    c = x.c
    for decl in c.objects.generic.get(node.name, []):
        params = [p for p in decl.params if p.name is not None]
        if len(params) != len(args):
            continue
        concrete: list[str] = []
        new_params = []
        fits = True
        for p, a in zip(params, args, strict=True):
            if p.type.name in c.objects.interfaces and "uniform" not in p.qualifiers:
                if not isinstance(a.type, StructType) or (
                    c.objects.implements.get(a.type.name) != p.type.name
                ):
                    fits = False
                    break
                concrete.append(a.type.name)
                new_params.append(
                    dc.replace(p, type=ast.TypeRef(p.type.span, a.type.name))
                )
            else:
                new_params.append(p)
        if not fits:
            continue
        key = (id(decl), tuple(concrete))
        if key in c.objects.instances:
            continue
        made = dc.replace(decl, params=new_params)
        c.declare_function(made)
        fn = c.functions[decl.name][-1]
        fn.unique_name = f"{decl.name}_{'_'.join(concrete)}"
        c.objects.instances[key] = fn


# ----------------------------------------------------------------------------- the program


def reflected(
    c: Checker, uniforms: list[str], functions: list[ir.Function], globals_: list[ir.GlobalVar]
) -> list[ir.InterfaceBinding]:
    """The interface-typed names a program has: the entry's uniform parameters, and the
    globals and instance arrays its functions use, with what each is bound to."""
    reached = set(functions)
    names = list(uniforms) + [g.var.name for g in globals_]
    names += sorted(n for n, users in c.objects.used_arrays.items() if users & reached)
    out = []
    for n in dict.fromkeys(names):
        if n in c.objects.declared:
            iface, bound = c.objects.declared[n]
            out.append(ir.InterfaceBinding(n, iface, bound))
    return out


def drop_unbound(fn: ir.Function) -> None:
    """An entry's uniform parameters of interface type that nothing binds hold no data (cgc
    leaves them out of its program); a method call on one was already an error."""
    fn.params = [p for p in fn.params if not (p.uniform and _has_interface(p.var.type))]


def unresolved(c: Checker, functions: list[ir.Function], globals_: list[ir.GlobalVar]) -> None:
    """Report any value of interface type left in what the entry reaches (a local, a return
    value, a struct member): its concrete struct is not known, so no backend could hold it."""
    seen: set[int] = set()

    def report(var: ir.Variable) -> None:
        if var.id in seen:
            return
        seen.add(var.id)
        c.diags.error(
            "E1401",
            f"cannot determine the type of interface variable '{var.name}' (cgc C1306)",
            var.span,
            "a value of interface type needs a struct known at compile time: declare it "
            "with the struct, or bind it",
        )

    for g in globals_:
        if _has_interface(g.var.type):
            report(g.var)
    for fn in functions:
        for p in fn.params:
            if _has_interface(p.var.type):
                report(p.var)
        if _has_interface(fn.return_type):
            c.diags.error(
                "E1401",
                f"'{fn.name}' returns an interface: its concrete struct is not known (cgc C1306)",
                fn.span,
            )
        if fn.body is None:
            continue
        used = walk.referenced_variables(fn.body)
        for n in walk.walk(fn.body):
            if isinstance(n, ir.Block):
                # a local of interface type that nothing reads or assigns holds nothing (cgc
                # accepts it): it is left out
                n.body = [
                    s for s in n.body
                    if not (isinstance(s, ir.VarDecl) and _has_interface(s.var.type)
                            and s.var not in used)
                ]  # fmt: skip
        for n in walk.walk(fn.body):
            if isinstance(n, ir.VarDecl) and _has_interface(n.var.type):
                report(n.var)


def _has_interface(t: Type) -> bool:
    while isinstance(t, ArrayType):
        t = t.element
    if isinstance(t, InterfaceType):
        return True
    if isinstance(t, StructType):
        return any(_has_interface(f.type) for f in t.fields)
    return False


# ----------------------------------------------------------------------------- CgFX


def effect_connections(unit: ast.TranslationUnit) -> dict[str, Binding]:
    """The instances an effect connects to its interface parameters, as the toolkit's
    cgfx_interfaces host does (cgSetArraySize, then cgConnectParameter per element): an
    interface parameter with no value and a string annotation that lists effect parameters
    of structs implementing the interface, in order (layers.cgfx's ``LayerOrderList =
    "thickYellowLayer,checkerBoardLayer,..."``), is connected to those instances."""
    names = {d.name for d in unit.decls if isinstance(d, ast.InterfaceDecl)}
    if not names:
        return {}
    implements = {
        d.name: d.interface.name
        for d in unit.decls
        if isinstance(d, ast.StructDecl) and d.interface is not None
    }
    instances: dict[str, str] = {}  # instance name -> its struct
    for d in unit.decls:
        if isinstance(d, ast.VarDecl) and d.type.name in implements:
            for v in d.declarators:
                if not v.dims:
                    instances[v.name] = d.type.name
    found: dict[str, Binding] = {}
    for d in unit.decls:
        if not isinstance(d, ast.VarDecl) or d.type.name not in names:
            continue
        for v in d.declarators:
            if v.init is not None:
                continue
            for a in v.annotations:
                if not isinstance(a.value, ast.StringValue):
                    continue
                listed = [n.strip() for n in a.value.value.split(",") if n.strip()]
                if listed and all(
                    implements.get(instances.get(n, "")) == d.type.name for n in listed
                ):
                    found[v.name] = listed if v.dims else listed[0]
                    break
    return found


def argument_bindings(
    unit: ast.TranslationUnit, statement: fx.CompileStatement, diags: DiagnosticBag
) -> dict[str, str]:
    """A compile statement's arguments that resolve the entry's interface parameters: an
    effect parameter of a struct implementing the interface passed for one
    (``FragmentProgram = compile glslf main(spot);`` for ``main(uniform Light l)``) binds it to
    that struct, as the runtime's compile statement does (the User's Manual, "Interfaces and
    Unsized Arrays").  A struct that does not implement it is E1406 (the runtime's C1102)."""
    names = {d.name for d in unit.decls if isinstance(d, ast.InterfaceDecl)}
    fn = next(
        (d for d in unit.decls
         if isinstance(d, ast.FunctionDecl) and d.name == statement.entry and d.body is not None),
        None,
    )  # fmt: skip
    if not names or fn is None:
        return {}
    implements = {
        d.name: d.interface.name
        for d in unit.decls
        if isinstance(d, ast.StructDecl) and d.interface is not None
    }
    structs = {d.name for d in unit.decls if isinstance(d, ast.StructDecl)}
    typed: dict[str, str] = {}  # effect parameter -> its struct ("S", or "S[4]" for an array)
    for d in unit.decls:
        if isinstance(d, ast.VarDecl):
            for v in d.declarators:
                size = _array_size(v)
                if not v.dims:
                    typed[v.name] = d.type.name
                elif size is not None:
                    typed[v.name] = f"{d.type.name}[{size}]"
    uniforms = [p for p in fn.params if "uniform" in p.qualifiers and p.name is not None]
    found: dict[str, str] = {}
    for k, (p, arg) in enumerate(zip(uniforms, statement.args, strict=False)):
        bound = typed.get(arg.text.strip())
        if p.type.name not in names or bound is None or p.name is None:
            continue
        struct = bound.partition("[")[0]
        if len(p.dims) > 1 or bool(p.dims) != (struct != bound):
            continue  # an array for a single value or the other way round: the type check's
        if implements.get(struct) == p.type.name:
            found[p.name] = bound
        elif struct in structs:
            diags.error(
                "E1406",
                f"incompatible type for parameter #{k + 1} (\"{p.name}\") of "
                f"'{statement.entry}': '{struct}' does not implement '{p.type.name}' "
                "(the runtime's C1102)",
                arg.span,
            )
    return found


def _array_size(v: ast.Declarator) -> int | None:
    """The size of a one-dimensional array declarator, where it is written or counted."""
    if len(v.dims) != 1:
        return None
    d = v.dims[0]
    if isinstance(d, ast.IntLit):
        return d.value
    if d is None and isinstance(v.init, ast.InitList):
        return len(v.init.elements)
    return None
