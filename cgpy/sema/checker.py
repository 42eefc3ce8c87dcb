"""Type checking of a translation unit: declarations, functions and statements into the IR.

Every function body is checked strictly here; ``sema.reachability`` then re-checks the bodies
the entry does not reach as cgc does (it leaves names and library calls unresolved there) and
keeps the strict findings as warnings.  The program keeps only what the entry reaches.
Several errors are reported at once: a wrong expression poisons its statement, and checking
goes on with the next one.
"""

from __future__ import annotations

import re

from cgpy.core import dataclass as dc
from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import Span
from cgpy.frontend import ast
from cgpy.ir import nodes as ir
from cgpy.ir.types import VOID, ArrayType, StructField, StructType, Type, VoidType, parse_type_name
from cgpy.sema import emission, interfaces, switch
from cgpy.sema.constant import fold
from cgpy.sema.constness import array_size, array_size_problem, is_constant
from cgpy.sema.expressions import ExpressionChecker
from cgpy.sema.interfaces import Binding, InterfaceType, Objects
from cgpy.sema.limits import MAX_ARRAY_SIZE
from cgpy.sema.scope import Scope, UniqueNames
from cgpy.sema.switch import SwitchContext
from cgpy.sema.values import Poison
from cgpy.stdlib.table import Overload
from cgpy.stdlib.table import overloads as intrinsic_overloads

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from collections.abc import Callable
    from typing import Any

#: cgc takes a const without a value, and warns where it is read (C7050)
_NO_INITIAL_VALUE = "const '{}' has no initial value: reading it gives an undefined value"

_NO_QUALIFIERS: frozenset[str] = frozenset()

_DIRECTIONS = {"in": ir.Direction.IN, "out": ir.Direction.OUT, "inout": ir.Direction.INOUT}


#: type name -> the built-in type it spells, or None (``Checker.builtin_type``)
_BUILTIN_TYPES: dict[str, Type | None] = {}
_BUILTIN_CACHE_SIZE = 4096


# Enum members read from module globals in the hot paths: CPython 3.11 reads a member off
# its class through ``EnumType.__getattr__`` (~90 ns, ten times a global)
_LOCAL = ir.Storage.LOCAL
_PARAM = ir.Storage.PARAM
_GLOBAL = ir.Storage.GLOBAL
_UNIFORM = ir.Storage.UNIFORM
_IN = ir.Direction.IN


class Checker:
    def __init__(self, diags: DiagnosticBag, interfaces: dict[str, Binding] | None = None):
        self.diags = diags
        #: interfaces, member functions, and what interface-typed names are bound to
        self.objects = Objects(bindings=dict(interfaces or {}))
        self.globals_scope = Scope()
        self.scope = self.globals_scope
        self.types: dict[str, Type] = {}
        self.structs: list[StructType] = []
        self.functions: dict[str, list[ir.Function]] = {}
        self.globals: list[ir.GlobalVar] = []
        self.global_names = UniqueNames()
        self.exprs = ExpressionChecker(self)
        self.current: ir.Function | None = None
        self.loop_depth = 0
        #: the innermost switch being checked (a continue inside it needs its flag)
        self.switch_context: SwitchContext | None = None
        self.local_names = UniqueNames()
        #: per function: the functions it calls, intrinsics it calls, and whether it discards
        #: (for reachability and the stage rules); calls made by global initialisers are under
        #: None.  (The globals a body names are found from its IR: ``samplers.function_facts``.)
        self.calls: dict[ir.Function | None, list[tuple[ir.Function, Span]]] = {}
        self.intrinsic_uses: dict[ir.Function | None, list[tuple[Overload, Span]]] = {}
        self.discards: dict[ir.Function, list[Span]] = {}
        self.bodies: dict[ir.Function, ast.FunctionDecl] = {}
        #: where each global and function was first declared, and where checking is now:
        #: Cg, like C, sees only what was declared above
        self.declared_at: dict[object, int] = {}
        self.position = 0
        self.body_positions: dict[ir.Function, int] = {}
        self.global_inits: dict[ir.Variable, ir.GlobalVar] = {}
        #: where each body's diagnostics lie in ``diags.items`` (first, end)
        self.body_diagnostics: dict[ir.Function, tuple[int, int]] = {}
        #: ``static const`` globals: the only variables an array size may name (cgc)
        self.static_consts: set[ir.Variable] = set()
        #: elements of ``AttribArray<T>``: the entry's primitive or patch size
        #: (``sema.primitives.attrib_array_size``, set before checking)
        self.attrib_array_size = 1
        #: the semantics of locals declared with one (``float3 v : TEXCOORD1 = ...``) and of
        #: varying parameters: what an ``emitVertex`` argument naming them is bound to
        self.semantics: dict[ir.Variable, str] = {}
        #: parameters declared ``AttribArray<T>`` (their size is the entry's primitive's)
        self.attrib_arrays: set[ir.Variable] = set()
        #: per function: where it calls emitVertex or restartStrip (geometry programs only)
        self.emissions: dict[ir.Function | None, list[Span]] = {}

    # ------------------------------------------------------------------ bookkeeping

    def note_call(self, fn: ir.Function, span: Span) -> None:
        self.calls.setdefault(self.current, []).append((fn, span))

    def note_intrinsic(self, overload: Overload, span: Span) -> None:
        uses = self.intrinsic_uses.get(self.current)
        if uses is None:  # (setdefault made a new list at every call)
            uses = self.intrinsic_uses[self.current] = []
        uses.append((overload, span))

    def note_emission(self, span: Span) -> None:
        self.emissions.setdefault(self.current, []).append(span)

    def semantic_of(self, var: ir.Variable) -> str | None:
        return self.semantics.get(var)

    def intrinsic_overloads(self, name: str) -> tuple[Overload, ...]:
        try:
            return intrinsic_overloads(name)
        except NotImplementedError:  # the table is still being filled in
            return ()

    # ------------------------------------------------------------------ types

    def resolve_type(
        self, ref: ast.TypeRef, dims: list[ast.Expr | None] | None = None, unsized: bool = False
    ) -> Type:
        """``unsized``: a parameter, whose first dimension may be left out (``float a[]``)."""
        if ref.element is not None:
            return self.array_of(self.template_type(ref), dims or [], ref.span)
        try:  # (``builtin_type``'s table read here: a call less for every type written)
            t = _BUILTIN_TYPES[ref.name] or self.types.get(ref.name)
        except KeyError:
            t = self.builtin_type(ref.name) or self.types.get(ref.name)
        if t is None:
            self.diags.error("E1030", f"unknown type '{ref.name}'", ref.span)
            raise Poison()
        return self.array_of(t, dims or [], ref.span, unsized=unsized)

    @staticmethod
    def builtin_type(name: str) -> Type | None:
        """The built-in type ``name`` spells (``float4``, ``sampler2D``, GLSL's ``vec3``,
        ``cfloat`` as float), or None."""
        # asked for every type written in the source; the answer depends on the name alone
        # (types are values, so one shared object serves every use)
        try:
            return _BUILTIN_TYPES[name]
        except KeyError:
            pass
        t = parse_type_name(glsl_type_alias(name) or name)
        if t is None and (name.startswith("cfloat") or name.startswith("cint")):
            t = parse_type_name(name[1:])
        if len(_BUILTIN_TYPES) >= _BUILTIN_CACHE_SIZE:  # a process checking many programs
            _BUILTIN_TYPES.clear()
        _BUILTIN_TYPES[name] = t
        return t

    def template_type(self, ref: ast.TypeRef) -> Type:
        """``AttribArray<T>`` (one T per vertex of the primitive, or per control point),
        ``InputPatch<T, N>`` and ``OutputPatch<T, N>``: arrays of T."""
        assert ref.element is not None
        element = self.resolve_type(ref.element)
        if ref.name == "AttribArray":
            if ref.size is not None:
                self.diags.error("E1105", "AttribArray takes one type, and no size", ref.span)
                raise Poison()
            return ArrayType(element, self.attrib_array_size)
        if ref.name in ("InputPatch", "OutputPatch"):
            if ref.size is None or not 1 <= ref.size <= 32:
                self.diags.error(
                    "E1105",
                    f"{ref.name} needs a type and a patch size from 1 to 32 "
                    f"({ref.name}<float4, 4>)",
                    ref.span,
                )
                raise Poison()
            return ArrayType(element, ref.size)
        self.diags.error(
            "E1105",
            f"unknown template type '{ref.name}' (AttribArray, InputPatch or OutputPatch)",
            ref.span,
        )
        raise Poison()

    def array_of(
        self,
        t: Type,
        dims: list[ast.Expr | None],
        span: Span,
        init: ast.Expr | None = None,
        unsized: bool = False,
    ) -> Type:
        if not dims:
            return t  # (asked of every declaration and parameter, nearly all without)
        for i, d in reversed(list(enumerate(dims))):
            if d is None:
                if i == 0 and unsized:
                    size = 0
                elif i == 0 and isinstance(init, ast.InitList):
                    size = len(init.elements)
                elif i == 0 and isinstance(init, ast.ArrayConstructorExpr) and len(dims) == 1:
                    size = len(init.args)
                else:
                    self.diags.error("E1031", "an array needs a size", span)
                    raise Poison()
            else:
                e = self.exprs.check(d)
                problem = array_size_problem(e)
                if problem is not None:
                    raise self.exprs.fail("E1031", problem, d.span)
                folded = array_size(e, self.static_consts)
                if folded is None or folded <= 0:
                    self.diags.error("E1031", "an array size must be a positive constant", d.span)
                    raise Poison()
                size = folded
                if size > MAX_ARRAY_SIZE:
                    self.diags.error(
                        "E1062",
                        f"array size {size} is larger than cgpy's limit of {MAX_ARRAY_SIZE}",
                        d.span,
                    )
                    raise Poison()
            t = ArrayType(t, size)
        return t

    # ------------------------------------------------------------------ top level

    def visible(self, thing: object) -> bool:
        return self.declared_at.get(thing, -1) <= self.position

    def check_unit(self, unit: ast.TranslationUnit) -> None:
        for index, decl in enumerate(unit.decls):
            self.position = index
            try:
                if isinstance(decl, ast.StructDecl):
                    self.declare_struct(decl)
                elif isinstance(decl, ast.TypedefDecl):
                    self.declare_typedef(decl)
                elif isinstance(decl, ast.VarDecl):
                    self.declare_globals(decl)
                elif isinstance(decl, ast.UniformBlock):
                    self.declare_uniform_block(decl)
                elif isinstance(decl, ast.FunctionDecl):
                    if interfaces.is_generic(self, decl):
                        self.objects.generic.setdefault(decl.name, []).append(decl)
                    else:
                        self.declare_function(decl)
                elif isinstance(decl, ast.InterfaceDecl):
                    interfaces.declare_interface(self, decl)
            except Poison:
                pass
        # checking a body may add functions to check (a member function of an interface array
        # picks its instance through one; a function of an interface, one per struct)
        done: set[ir.Function] = set()
        while len(done) < len(self.bodies):
            for fn, decl in list(self.bodies.items()):
                if fn in done:
                    continue
                done.add(fn)
                self.position = self.body_positions[fn]
                first = len(self.diags.items)
                self.check_body(fn, decl)
                self.body_diagnostics[fn] = (first, len(self.diags.items))
                interfaces.settle_this(self, fn)

    def declare_struct(self, decl: ast.StructDecl) -> StructType:
        fields: list[StructField] = []
        seen: set[str] = set()
        for m in decl.members:
            t = self.resolve_type(m.type, m.dims)
            if _is_void(t):
                self.diags.error("E1064", _VOID_OBJECT.format(m.name), m.span)
            if m.name in seen:
                self.diags.error("E1032", f"'{decl.name}' already has a member '{m.name}'", m.span)
            seen.add(m.name)
            fields.append(
                StructField(
                    m.name, t, m.semantic.text if m.semantic else None,
                    uniform="uniform" in m.qualifiers, span=m.span,
                )
            )
        st = StructType(decl.name, tuple(fields))
        self.types[decl.name] = st
        self.structs.append(st)
        if decl.methods or decl.interface is not None:
            interfaces.declare_methods(self, decl, st)
        if decl.declarators:
            self.declare_globals(
                ast.VarDecl(decl.span, [], ast.TypeRef(decl.span, decl.name), decl.declarators)
            )
        return st

    def declare_uniform_block(self, decl: ast.UniformBlock) -> None:
        """A uniform buffer block: its instance is a struct uniform; without an instance name
        its members are global uniforms."""
        struct = ast.StructDecl(decl.span, decl.name, decl.members)
        self.declare_struct(struct)
        if decl.instance is not None:
            declarator = ast.Declarator(decl.span, decl.instance)
            self.declare_globals(
                ast.VarDecl(decl.span, ["uniform"], ast.TypeRef(decl.span, decl.name), [declarator])
            )
            return
        for m in decl.members:
            declarator = ast.Declarator(m.span, m.name, m.dims)
            self.declare_globals(ast.VarDecl(m.span, ["uniform"], m.type, [declarator]))

    def declare_typedef(self, decl: ast.TypedefDecl) -> None:
        if decl.struct is not None:
            st = self.declare_struct(decl.struct)
            self.types[decl.name] = st
            return
        self.types[decl.name] = self.resolve_type(decl.type, decl.dims)

    def storage_classes(self, decl: ast.VarDecl) -> None:
        """cgc's rules on a variable's storage class: one of ``static``/``extern``, once
        (C1062/C1063), an ``extern`` without a value (C1061), ``inline`` only on functions
        (C1005).  Other repeated qualifiers are only warnings there (C7001/C7002)."""
        quals = decl.qualifiers
        if "static" not in quals and "extern" not in quals and "inline" not in quals:
            return  # (most declarations: ``const``, ``uniform`` or nothing)
        storage = [q for q in quals if q in ("static", "extern")]
        if len(storage) > 1:
            twice = storage[0] == storage[1]
            self.diags.error(
                "E1048",
                "storage class specified twice (cgc C1062)"
                if twice
                else "'static' and 'extern' conflict (cgc C1063)",
                decl.span,
            )
        if "extern" in storage and any(d.init is not None for d in decl.declarators):
            self.diags.error(
                "E1048", "an extern variable cannot have an initial value (cgc C1061)", decl.span
            )
        if "inline" in decl.qualifiers:
            self.diags.error("E1048", "'inline' is only for functions (cgc C1005)", decl.span)

    def declare_globals(self, decl: ast.VarDecl) -> None:
        self.storage_classes(decl)
        quals = set(decl.qualifiers)
        for q in sorted(quals & {"out", "inout"}):
            self.diags.error(
                "E1045",
                f"'{q}' cannot be used on a global: only parameters vary (cgc C5060)",
                decl.span,
            )
        base = self.resolve_type(decl.type)
        for d in decl.declarators:
            try:
                if isinstance(base, InterfaceType):
                    iface = self.objects.interfaces[base.name]
                    if interfaces.declare_instances(self, decl, d, iface):
                        continue
                t = interfaces.bound_type(self, d.name, base, d.span)
                t = self.array_of(t, d.dims, d.span, d.init)
                if _is_void(t):
                    self.diags.error("E1064", _VOID_OBJECT.format(d.name), d.span)
                    continue
                const = "const" in quals
                if "static" in quals or (const and "uniform" not in quals):
                    storage = _GLOBAL
                else:
                    storage = _UNIFORM  # Cg: non-static globals are uniforms
                var = ir.Variable(
                    d.name,
                    t,
                    storage,
                    d.span,
                    const=const and storage is _GLOBAL,
                    unique_name=self.global_names.claim(d.name),
                )
                init = self.exprs.initializer(d.init, t) if d.init is not None else None
                needs_constant = const or "static" not in quals
                constant = init is None or is_constant(init, self.static_consts)
                if needs_constant and not constant:
                    self.diags.error(
                        "E1047",
                        f"the initial value of '{d.name}' must be a constant expression "
                        "(cgc C1059); only a static non-const global may start from anything",
                        d.init.span if d.init is not None else d.span,
                    )
                if var.const and init is not None:
                    folded = fold(init)
                    var.const_value = tuple(folded) if folded is not None else None
                if var.const and "static" in quals:
                    self.static_consts.add(var)
                if storage is _GLOBAL and const and init is None:
                    self.diags.warning("W1033", _NO_INITIAL_VALUE.format(d.name), d.span)
                self.declared_at[var] = self.position
                clash = self.globals_scope.declare(var)
                if clash is not None:
                    self.diags.error(
                        "E1034",
                        f"'{d.name}' is already declared",
                        d.span,
                        f"first declared at {clash.span}",
                    )
                g = ir.GlobalVar(var, init, d.semantic.text if d.semantic else None)
                self.globals.append(g)
                self.global_inits[var] = g
            except Poison:
                continue

    def declare_function(self, decl: ast.FunctionDecl) -> None:
        # a geometry or tessellation function's AttribArrays are its own primitive's size;
        # a helper's are the entry's
        own = None
        if decl.tags:  # (the import only then: most functions have no tags)
            from cgpy.sema.primitives import size_of

            own = size_of(tuple(t.name for t in decl.tags))
        shared = self.attrib_array_size
        self.attrib_array_size = own or shared
        try:
            self._declare_function(decl)
        finally:
            self.attrib_array_size = shared

    def _declare_function(self, decl: ast.FunctionDecl) -> None:
        ret = self.resolve_type(decl.return_type)
        params: list[ir.Param] = []
        names = UniqueNames()
        for p in decl.params:
            t = self.resolve_type(p.type)
            bound = interfaces.bound_array(self, p) if "uniform" in p.qualifiers else None
            if bound is not None:
                t = bound
            else:
                if "uniform" in p.qualifiers and p.name is not None:
                    t = interfaces.bound_type(self, p.name, t, p.span)
                t = self.array_of(t, p.dims, p.span, unsized=True)
            if isinstance(t, VoidType):
                if p.name is None and len(decl.params) == 1:
                    break
                self.diags.error("E1035", "a parameter cannot be void", p.span)
                raise Poison()
            if p.name is None:
                self.diags.error("E1036", "a parameter needs a name", p.span)
                raise Poison()
            quals = set(p.qualifiers)
            direction = _IN
            for q in ("inout", "out", "in"):
                if q in quals:
                    direction = _DIRECTIONS[q]
                    break
            var = ir.Variable(
                p.name,
                t,
                _PARAM,
                p.span,
                const="const" in quals,
                unique_name=names.claim(p.name),
            )
            params.append(
                ir.Param(
                    var, direction, "uniform" in quals, p.semantic.text if p.semantic else None
                )
            )
            if p.default is not None:
                params[-1].default = self.exprs.initializer(p.default, t)
        fn = ir.Function(
            decl.name,
            params,
            ret,
            decl.semantic.text if decl.semantic else None,
            None,
            decl.name_span,
            tags=self.function_tags(decl),
        )
        for param, p_decl in zip(params, decl.params, strict=False):
            if param.semantic and not param.uniform:
                self.semantics[param.var] = param.semantic
            if p_decl.type.name == "AttribArray" and p_decl.type.element is not None:
                self.attrib_arrays.add(param.var)
        same = self.functions.setdefault(decl.name, [])
        for other in same:
            if [p.var.type for p in other.params] == [p.var.type for p in params]:
                if other.return_type != ret:
                    self.diags.error(
                        "E1037",
                        f"'{decl.name}' redeclared with another return type",
                        decl.name_span,
                    )
                    return
                if decl.body is not None and other in self.bodies:
                    self.diags.error(
                        "E1038",
                        f"'{decl.name}' is defined twice",
                        decl.name_span,
                        f"first defined at {other.span}",
                    )
                    return
                if decl.body is not None:
                    # the definition replaces the prototype but keeps its identity
                    other.params, other.span, other.return_semantic, other.tags = (
                        params,
                        fn.span,
                        fn.return_semantic,
                        fn.tags or other.tags,
                    )
                    self.bodies[other] = decl
                    self.body_positions[other] = self.position
                return
        same.append(fn)
        self.declared_at[fn] = self.position
        if len(same) > 1:
            for i, f in enumerate(same):
                f.unique_name = f"{decl.name}_{i}" if i else decl.name
        if decl.body is not None:
            self.bodies[fn] = decl
            self.body_positions[fn] = self.position

    def function_tags(self, decl: ast.FunctionDecl) -> tuple[str, ...]:
        """The words before the return type; cgc warns of one it does not know (C7022)."""
        if not decl.tags:
            return ()  # (most functions; no import to run)
        from cgpy.sema.primitives import is_known

        for t in decl.tags:
            if not is_known(t.name):
                self.diags.warning(
                    "W2100", f"unrecognized profile specifier '{t.name}' (cgc C7022)", t.span
                )
        return tuple(t.name for t in decl.tags)

    # ------------------------------------------------------------------ function bodies

    def check_body(self, fn: ir.Function, decl: ast.FunctionDecl) -> None:
        self.current = fn
        self.scope = Scope(self.globals_scope)
        self.local_names = UniqueNames({p.var.unique_name for p in fn.params})
        for p in fn.params:
            clash = self.scope.declare(p.var)
            if clash is not None:
                self.diags.error("E1034", f"parameter '{p.var.name}' declared twice", p.var.span)
        assert decl.body is not None
        if not isinstance(fn.return_type, VoidType) and not _has_return(decl.body):
            # GLSL rejects such a function ("function does not return a value"); so does cgc
            cgc = "C1108: no statements" if not decl.body.body else "C1110"
            self.diags.error(
                "E1063", f"function '{fn.name}' has no return statement (cgc {cgc})", fn.span
            )
        fn.body = ir.Block(self.block_body(decl.body.body), decl.body.span)
        self.current = None
        self.scope = self.globals_scope

    def block_body(self, stmts: list[ast.Node]) -> list[ir.Stmt]:
        out: list[ir.Stmt] = []
        for s in stmts:
            try:
                out.extend(self.statement(s))
            except Poison:
                continue
        return out

    def static_branch(self, cond: ir.Expr) -> bool | None:
        """An ``if`` condition's value where cgc knows it while parsing (literals and static
        const globals, not a local ``const``); else None."""
        if not is_constant(cond, self.static_consts):
            return None
        folded = fold(cond)
        return None if folded is None or len(folded) != 1 else folded[0] != 0

    def nested(self, stmt: ast.Node) -> ir.Stmt:
        parent = self.scope
        self.scope = Scope(parent)
        try:
            body = self.statement(stmt)
        finally:
            self.scope = parent
        return body[0] if len(body) == 1 else ir.Block(body, stmt.span)

    def statement(self, s: ast.Node) -> list[ir.Stmt]:
        # the handler for the node's class, by one dict read (a chain of isinstance tests
        # came to a return statement after ten of them)
        handler = _STATEMENTS.get(s.__class__)
        if handler is None:
            handler = next((h for cls, h in _STATEMENTS.items() if isinstance(s, cls)), None)
            if handler is None:
                raise self.exprs.fail(
                    "E1099", f"unsupported statement {type(s).__name__}", s.span
                )
        return handler(self, s)

    def _block_statement(self, s: ast.Block) -> list[ir.Stmt]:
        parent = self.scope
        self.scope = Scope(parent)
        try:
            return [ir.Block(self.block_body(s.body), s.span)]
        finally:
            self.scope = parent

    def _decl_statement(self, s: ast.DeclStmt) -> list[ir.Stmt]:
        return self.local_declaration(s.decl)

    def _expr_statement(self, s: ast.ExprStmt) -> list[ir.Stmt]:
        if s.expr is None:
            return []
        x = self.exprs
        parts = s.expr.exprs if isinstance(s.expr, ast.CommaExpr) else [s.expr]
        out: list[ir.Stmt] = []
        for p in parts:
            if (
                isinstance(p, ast.CallExpr)
                and p.name in emission.EMIT_NAMES
                and emission.is_emit_call(x, p)
            ):
                out.append(emission.check(x, p))  # a statement of its own
            else:
                out.append(ir.ExprStmt(self.statement_expr(p), p.span))
        return out

    def _if_statement(self, s: ast.IfStmt) -> list[ir.Stmt]:
        cond = self.exprs.condition(s.cond)
        known = self.static_branch(cond)
        # cgc drops the branch a literal or a static const global rules out before it
        # checks it: its names need not exist (crt-royale's intel passes read an undeclared
        # MASK_RESIZE under `static const bool sample_orig_luts = true; if (...) ...`)
        if known is False:
            then: ir.Stmt = ir.Block([], s.then.span)
        else:
            then = self.nested(s.then)
        other = None
        if s.otherwise is not None and known is not True:
            other = self.nested(s.otherwise)
        return [ir.If(cond, then, other, s.span)]

    def _for_statement(self, s: ast.ForStmt) -> list[ir.Stmt]:
        x = self.exprs
        parent = self.scope
        self.scope = Scope(parent)
        try:
            init = self.statement(s.init) if s.init is not None else []
            test = x.condition(s.cond) if s.cond is not None else None
            step = [self.statement_expr(e) for e in s.step]
            self.loop_depth += 1
            try:
                body = self.nested(s.body)
            finally:
                self.loop_depth -= 1
        finally:
            self.scope = parent
        return [ir.For(init, test, step, body, s.span)]

    def _while_statement(self, s: ast.WhileStmt) -> list[ir.Stmt]:
        cond = self.exprs.condition(s.cond)
        self.loop_depth += 1
        try:
            body = self.nested(s.body)
        finally:
            self.loop_depth -= 1
        return [ir.While(cond, body, s.span)]

    def _do_statement(self, s: ast.DoStmt) -> list[ir.Stmt]:
        self.loop_depth += 1
        try:
            body = self.nested(s.body)
        finally:
            self.loop_depth -= 1
        return [ir.DoWhile(body, self.exprs.condition(s.cond), s.span)]

    def _break_statement(self, s: ast.BreakStmt) -> list[ir.Stmt]:
        if not self.loop_depth:
            raise self.exprs.fail("E1040", "'break' outside a loop", s.span)
        return [ir.Break(s.span)]

    def _continue_statement(self, s: ast.ContinueStmt) -> list[ir.Stmt]:
        return self.continue_statement(s.span)

    def _switch_statement(self, s: ast.SwitchStmt) -> list[ir.Stmt]:
        return switch.lower(self, s)

    def _return_statement(self, s: ast.ReturnStmt) -> list[ir.Stmt]:
        x = self.exprs
        assert self.current is not None
        rt = self.current.return_type
        if s.value is None:
            if rt != VOID:
                raise x.fail("E1042", f"'{self.current.name}' must return a '{rt}'", s.span)
            return [ir.Return(None, s.span)]
        if rt == VOID:
            raise x.fail("E1043", f"void function '{self.current.name}' returns a value", s.span)
        value = x.coerce(x.check(s.value), rt, s.value.span, "return")
        return [ir.Return(value, s.span)]

    def _discard_statement(self, s: ast.DiscardStmt) -> list[ir.Stmt]:
        assert self.current is not None
        self.discards.setdefault(self.current, []).append(s.span)
        return [ir.Discard(s.span)]

    def continue_statement(self, span: Span) -> list[ir.Stmt]:
        if not self.loop_depth:
            raise self.exprs.fail("E1041", "'continue' outside a loop", span)
        through = switch.continue_through(self, span)
        return through if through is not None else [ir.Continue(span)]

    def statement_expr(self, node: ast.Expr) -> ir.Expr:
        e = self.exprs.check(node)
        if isinstance(e, ir.IncDec):
            return self.exprs.lower_incdec(e)
        return e

    def local_declaration(self, decl: ast.Node) -> list[ir.Stmt]:
        if isinstance(decl, ast.StructDecl):
            self.declare_struct(decl)
            return []
        if isinstance(decl, ast.TypedefDecl):
            self.declare_typedef(decl)
            return []
        assert isinstance(decl, ast.VarDecl)
        quals: frozenset[str] | set[str] = _NO_QUALIFIERS
        if decl.qualifiers:  # (most locals have none, and then none of these rules applies)
            self.storage_classes(decl)
            quals = set(decl.qualifiers)
            if "uniform" in quals:
                raise self.exprs.fail("E1044", "a local variable cannot be uniform", decl.span)
            if quals & {"in", "out", "inout"}:
                raise self.exprs.fail(
                    "E1046",
                    "'in' and 'out' cannot be used on a local variable (cgc C1004)",
                    decl.span,
                )
        base = self.resolve_type(decl.type)
        out: list[ir.Stmt] = []
        for d in decl.declarators:
            try:
                t = self.array_of(
                    interfaces.local_type(self, base, d), d.dims, d.span, d.init
                )
                if _is_void(t):
                    raise self.exprs.fail("E1064", _VOID_OBJECT.format(d.name), d.span)
                try:
                    init = self.exprs.initializer(d.init, t) if d.init is not None else None
                except Poison:
                    # declare it anyway, so that its uses do not report it again as undeclared
                    # (a name declared twice is still an error, as cgc's C1038)
                    self.declare_local(ir.Variable(d.name, t, _LOCAL, d.span), d)
                    raise
                const = "const" in quals
                if const and init is None:
                    self.diags.warning("W1033", _NO_INITIAL_VALUE.format(d.name), d.span)
                var = ir.Variable(
                    d.name,
                    t,
                    _LOCAL,
                    d.span,
                    const=const,
                    unique_name=self.local_names.claim(d.name),
                )
                if const and init is not None:
                    folded = fold(init)
                    var.const_value = tuple(folded) if folded is not None else None
                    if "static" in quals:
                        self.static_consts.add(var)
                self.declare_local(var, d)
                if d.semantic is not None and not d.semantic.is_register:
                    self.semantics[var] = d.semantic.text
                out.append(ir.VarDecl(var, init, d.span))
            except Poison:
                continue
        return out

    def declare_local(self, var: ir.Variable, d: ast.Declarator) -> None:
        # The parameters and the body's outermost locals share one scope, as in cgc (C1038);
        # a nested block may shadow a parameter.
        clash = self.scope.declare(var)
        if clash is not None:
            what = (
                "redeclares a parameter of this function"
                if clash.storage is _PARAM
                else "is already declared in this scope"
            )
            self.diags.error(
                "E1034",
                f"'{d.name}' {what} (cgc C1038)",
                d.span,
                f"first declared at {clash.span}",
            )


#: statement syntax class -> the ``Checker`` method that checks it
_STATEMENTS: dict[type, Callable[[Checker, Any], list[ir.Stmt]]] = {
    ast.Block: Checker._block_statement,
    ast.DeclStmt: Checker._decl_statement,
    ast.ExprStmt: Checker._expr_statement,
    ast.IfStmt: Checker._if_statement,
    ast.ForStmt: Checker._for_statement,
    ast.WhileStmt: Checker._while_statement,
    ast.DoStmt: Checker._do_statement,
    ast.BreakStmt: Checker._break_statement,
    ast.ContinueStmt: Checker._continue_statement,
    ast.SwitchStmt: Checker._switch_statement,
    ast.ReturnStmt: Checker._return_statement,
    ast.DiscardStmt: Checker._discard_statement,
}

_GLSL_TYPE = re.compile(r"([bid]?)vec([2-4])|d?mat([2-4])(?:x([2-4]))?|double(.*)")
_GLSL_KIND = {"": "float", "b": "bool", "i": "int", "d": "float"}


def glsl_type_alias(name: str) -> str | None:
    """The Cg type a GLSL type name stands for in cgc 3.1 (``vec3`` float3, ``ivec2`` int2,
    ``mat3`` float3x3, ``mat2x3`` float2x3 with Cg's rows x columns, as cgc reads it;
    ``double`` and ``dvecN`` are float in the GLSL profiles), or None."""
    m = _GLSL_TYPE.fullmatch(name)
    if m is None:
        return None
    if m.group(2):
        return f"{_GLSL_KIND[m.group(1)]}{m.group(2)}"
    if m.group(3):
        return f"float{m.group(3)}x{m.group(4) or m.group(3)}"
    return f"float{m.group(5)}"


def _has_return(body: ast.Node) -> bool:
    """Whether a return statement appears anywhere in ``body`` (walked without recursion)."""
    stack: list[object] = [body]
    while stack:
        n = stack.pop()
        if isinstance(n, ast.ReturnStmt):
            return True
        if isinstance(n, list):
            stack.extend(n)
        elif isinstance(n, ast.Stmt):
            names = _STMT_FIELDS.get(n.__class__)
            if names is None:
                names = _STMT_FIELDS[n.__class__] = tuple(f.name for f in dc.fields(n))
            stack.extend([getattr(n, name) for name in names])
    return False


#: a statement class -> its fields' names (``_has_return``)
_STMT_FIELDS: dict[type, tuple[str, ...]] = {}


_VOID_OBJECT = "'{}' cannot be void: only a function returns nothing (cgc C1003)"


def _is_void(t: Type) -> bool:
    """A variable or member of type void (or an array of void), which cgc refuses."""
    while isinstance(t, ArrayType):
        t = t.element
    return isinstance(t, VoidType)
