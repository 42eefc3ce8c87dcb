"""Sampler resolution: every sampler a program reads is traced back to the uniform it copies.

Cg lets a sampler be copied like any value: into a local (``const sampler2D t = IN.texture``),
into a global that the entry assigns (``s0_global = PASSPREV.texture``), into a struct that is
passed to a function (``blur(IN, ...)`` reading ``IN.texture``), out of a function's return.
GLSL has no such values: a sampler is a uniform or a function's ``in`` parameter, nothing
else.  cgc resolves the copies by inlining and propagation; where that cannot find one
uniform (a sampler chosen at run time) its assembly profiles fail with C5208 ("Sampler needs
to be a uniform ..., need to inline function or resolve conditional expression") while its
GLSL profiles write a sampler variable that no GLSL compiler takes.

This pass does what cgc's propagation does, on the IR, for both backends:

* a sampler value is followed through locals, assigned globals, struct members and array
  elements, branches (where both arms give the same sampler, or the condition is a constant)
  and loops (where the loop leaves it alone);
* a function whose samplers depend on its caller (a struct parameter holding a sampler, a
  sampler return value, a global sampler assigned elsewhere, a sampler parameter it copies)
  gets one copy per distinct set of samplers it is called with, those parameters dropped;
* every read of a sampler becomes the uniform's own access path; sampler locals, sampler
  assignments and sampler globals that are not uniforms disappear, and so do uniform ones
  that nothing reads any more (a global the entry assigns a parameter to, then reads).  A
  struct that holds a sampler stays a struct (its other members; GLSL's struct drops the
  sampler member).

A sampler that cannot be traced to one uniform where it is read is an E1300 error there.  A
program without such copies is returned untouched.
"""

from __future__ import annotations

import copy

from cgpy.core import dataclass as dc
from cgpy.core.dataclass import dataclass, field
from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import Span
from cgpy.ir import nodes as ir
from cgpy.ir.types import (
    INT,
    VOID,
    ArrayType,
    SamplerKind,
    SamplerType,
    StructType,
    Type,
    holds_sampler,
)
from cgpy.ir.walk import map_children, walk
from cgpy.sema.constant import fold, fold_int


def is_sampler_value(t: Type) -> bool:
    """A sampler or an array of samplers: a value GLSL holds only as a uniform or parameter."""
    while isinstance(t, ArrayType):
        t = t.element
    return isinstance(t, SamplerType)


# ----------------------------------------------------------------------------- abstract values


@dataclass(frozen=True)
class Path:
    """A sampler-holding value that an expression denotes as is: a uniform's access path
    (``IN.texture``, ``lights[1].map``) or the function's own sampler parameter."""

    expr: ir.Expr

    @property
    def key(self) -> tuple[object, ...]:
        return _path_key(self.expr)


@dataclass(frozen=True)
class Unknown:
    """No single sampler: chosen at run time, or never assigned (why, and where)."""

    why: str
    span: Span | None


@dataclass(frozen=True)
class StructValue:
    fields: tuple[tuple[str, Value], ...]

    def get(self, name: str) -> Value | None:
        return next((v for n, v in self.fields if n == name), None)


@dataclass(frozen=True)
class ArrayValue:
    elements: tuple[Value, ...]


Value = Path | Unknown | StructValue | ArrayValue


def _path_key(e: ir.Expr) -> tuple[object, ...]:
    if isinstance(e, ir.VarRef):
        return ("var", e.var.id)
    if isinstance(e, ir.Member):
        return (*_path_key(e.base), e.field)
    if isinstance(e, ir.Index):
        i = fold_int(e.index)
        return (*_path_key(e.base), i if i is not None else ("dyn", id(e.index)))
    return ("expr", id(e))


def value_key(v: Value | None) -> object:
    if v is None:
        return None
    if isinstance(v, Path):
        return v.key
    if isinstance(v, Unknown):
        return ("unknown", id(v))
    if isinstance(v, StructValue):
        return ("struct", tuple((n, value_key(x)) for n, x in v.fields))
    return ("array", tuple(value_key(x) for x in v.elements))


def _same(a: Value, b: Value) -> bool:
    return a is b or value_key(a) == value_key(b)


def _copy_path(e: ir.Expr) -> ir.Expr:
    """A fresh copy of an access path (each use site gets its own nodes)."""
    if isinstance(e, ir.VarRef):
        return ir.VarRef(e.var, e.span)
    if isinstance(e, ir.Member):
        return ir.Member(e.type, _copy_path(e.base), e.field, e.span)
    if isinstance(e, ir.Index):
        return ir.Index(e.type, _copy_path(e.base), e.index, e.span)
    return e


def _explode(v: Value, t: Type) -> Value:
    """A path into a struct or an array as the value of each of its parts."""
    if not isinstance(v, Path):
        return v
    if isinstance(t, StructType):
        return StructValue(
            tuple(
                (f.name, Path(ir.Member(f.type, v.expr, f.name, v.expr.span)))
                for f in t.fields
                if holds_sampler(f.type)
            )
        )
    if isinstance(t, ArrayType):
        return ArrayValue(
            tuple(
                Path(ir.Index(t.element, v.expr, ir.Constant(INT, i), v.expr.span))
                for i in range(t.size)
            )
        )
    return v


def member_of(v: Value, t: Type, name: str) -> Value:
    v = _explode(v, t)
    if isinstance(v, StructValue):
        found = v.get(name)
        if found is not None:
            return found
    if isinstance(v, Unknown):
        return v
    return Unknown(f"member '{name}' holds no sampler", None)


def element_of(v: Value, t: Type, index: ir.Expr, span: Span | None) -> Value:
    i = fold_int(index)
    if isinstance(v, Path) and (i is not None or _stable(index)):
        elem = t.element if isinstance(t, ArrayType) else t
        return Path(ir.Index(elem, v.expr, index, span))
    if i is None:
        return Unknown("an element chosen at run time", span)
    v = _explode(v, t)
    if isinstance(v, ArrayValue) and 0 <= i < len(v.elements):
        return v.elements[i]
    if isinstance(v, Unknown):
        return v
    return Unknown(f"element {i} is out of range", span)


def _stable(e: ir.Expr) -> bool:
    """An index that means the same wherever it is read: constants and uniforms."""
    for n in walk(e):
        if isinstance(n, ir.VarRef) and n.var.storage is not ir.Storage.UNIFORM:
            return False
        if isinstance(n, (ir.Call, ir.Assign, ir.IncDec)):
            return False
    return True


def _replace_part(whole: Value, t: Type, steps: list[tuple[str | int | None, Type]],
                  part: Value, span: Span | None) -> Value:  # fmt: skip
    """``whole`` with the part at ``steps`` (member names, constant indices, None for an
    index chosen at run time) replaced by ``part``."""
    if not steps:
        return part
    (step, _), rest = steps[0], steps[1:]
    whole = _explode(whole, t)
    if isinstance(t, StructType) and isinstance(whole, StructValue) and isinstance(step, str):
        ft = next(f.type for f in t.fields if f.name == step)
        return StructValue(
            tuple(
                (n, _replace_part(x, ft, rest, part, span) if n == step else x)
                for n, x in whole.fields
            )
        )
    if isinstance(t, ArrayType) and isinstance(whole, ArrayValue) and isinstance(step, int):
        return ArrayValue(
            tuple(
                _replace_part(x, t.element, rest, part, span) if k == step else x
                for k, x in enumerate(whole.elements)
            )
        )
    return Unknown("an element chosen at run time is assigned", span)


# ----------------------------------------------------------------------------- which functions


class Facts:
    """What the sampler analysis asks of one function's body, found in one walk of it (and the
    variables it names, which ``build_program`` reads for the globals a program uses)."""

    __slots__ = ("assigned_roots", "refs", "calls", "flow")

    def __init__(self, body: ir.Block) -> None:
        #: ids of the variables under a sampler-holding assignment's target or ``out`` argument
        self.assigned_roots: set[int] = set()
        #: ids of every variable the body reads or writes by name
        self.refs: set[int] = set()
        #: the functions called, in walk order
        self.calls: list[ir.Function] = []
        #: whether the body copies a sampler anywhere (a local, an assignment, a ``?:``, a call)
        self.flow = False
        VarRef, Call, Assign, Select, VarDecl = ir.VarRef, ir.Call, ir.Assign, ir.Select, ir.VarDecl
        IN = ir.Direction.IN
        refs, others = self.refs, _FACT_CLASSES
        for n in walk(body):
            # by exact class (these have no subclasses): most nodes are none of the five
            cls = n.__class__
            if cls is VarRef:
                refs.add(n.var.id)  # type: ignore[union-attr]
                continue
            if cls not in others:
                continue
            if isinstance(n, Call):
                self.calls.append(n.function)
                if not self.flow and holds_sampler(n.type):
                    self.flow = True
                for p, a in zip(n.function.params, n.args, strict=False):
                    if p.direction is not IN and holds_sampler(p.var.type):
                        root = _root(a)
                        if root is not None:
                            self.assigned_roots.add(root.id)
            elif isinstance(n, Assign):
                if holds_sampler(n.target.type):
                    root = _root(n.target)
                    if root is not None:
                        self.assigned_roots.add(root.id)
                if not self.flow and holds_sampler(n.type):
                    self.flow = True
            elif isinstance(n, Select):
                if not self.flow and holds_sampler(n.type):
                    self.flow = True
            elif isinstance(n, VarDecl):
                if not self.flow and holds_sampler(n.var.type):
                    self.flow = True


#: the node classes ``Facts`` looks at besides ``VarRef``
_FACT_CLASSES = frozenset({ir.Call, ir.Assign, ir.Select, ir.VarDecl})


def function_facts(functions: list[ir.Function]) -> dict[ir.Function, Facts]:
    """Each function's ``Facts`` (those with a body), from one walk of each: what the sampler
    analysis asks, and the variables each names (``build_program``'s used globals)."""
    return {fn: Facts(fn.body) for fn in functions if fn.body is not None}


def _tracked_globals(program: ir.Program, facts: dict[ir.Function, Facts]) -> set[int]:
    """Sampler-holding globals whose value is not simply the uniform: static ones, and
    uniforms that some reachable function assigns."""
    tracked = {
        g.var.id
        for g in program.globals
        if holds_sampler(g.var.type) and g.var.storage is not ir.Storage.UNIFORM
    }
    ids = {g.var.id for g in program.globals if holds_sampler(g.var.type)}
    for f in facts.values():
        tracked |= f.assigned_roots & ids
    return tracked


def _root(e: ir.Expr) -> ir.Variable | None:
    while isinstance(e, (ir.Member, ir.Index, ir.Swizzle)):
        e = e.base
    return e.var if isinstance(e, ir.VarRef) else None


def _context_dependent(
    program: ir.Program, tracked: set[int], facts: dict[ir.Function, Facts]
) -> set[ir.Function]:
    """The functions whose samplers depend on their caller: each call gets its own copy."""
    out: set[ir.Function] = set()
    touches: set[ir.Function] = set()  # reads or writes a tracked global, maybe by a callee
    for fn in program.functions:  # callees before callers
        if fn is program.entry or fn.body is None:
            continue
        f = facts[fn]
        calls = f.calls
        if not f.refs.isdisjoint(tracked) or any(c in touches for c in calls):
            touches.add(fn)
        sampler_params = [p for p in fn.params if holds_sampler(p.var.type)]
        odd_params = any(
            not isinstance(p.var.type, SamplerType)
            or p.var.type.kind is SamplerKind.ANY
            or p.direction is not ir.Direction.IN
            for p in sampler_params
        )
        if (
            holds_sampler(fn.return_type)
            or odd_params
            or fn in touches
            or (sampler_params and (f.flow or any(c in out for c in calls)))
        ):
            out.add(fn)
    return out


def needs_resolution(program: ir.Program, facts: dict[ir.Function, Facts] | None = None) -> bool:
    """Whether any sampler read needs tracing.  ``facts``: ``function_facts`` of the program's
    functions, where the caller has them and has not changed a body since."""
    if facts is None:
        facts = function_facts(program.functions)
    tracked = _tracked_globals(program, facts)
    if tracked or _context_dependent(program, tracked, facts):
        return True
    return any(f.flow for f in facts.values())


# ----------------------------------------------------------------------------- cloning


def clone_function(fn: ir.Function, suffix: str) -> ir.Function:
    """A deep copy of ``fn`` with fresh parameters and locals (callees, globals and types
    shared)."""
    vmap: dict[int, ir.Variable] = {}

    def fresh(v: ir.Variable) -> ir.Variable:
        new = ir.Variable(v.name, v.type, v.storage, v.span, v.const, v.unique_name, v.const_value)
        vmap[v.id] = new
        return new

    params = [dc.replace(p, var=fresh(p.var)) for p in fn.params]
    if fn.body is not None:
        for n in walk(fn.body):
            if isinstance(n, ir.VarDecl):
                fresh(n.var)
    body = _clone_node(fn.body, vmap) if fn.body is not None else None
    assert body is None or isinstance(body, ir.Block)
    return ir.Function(fn.name, params, fn.return_type, fn.return_semantic, body, fn.span,
                       f"{fn.unique_name}{suffix}", fn.tags)  # fmt: skip


def _clone_node(node: ir.Expr | ir.Stmt, vmap: dict[int, ir.Variable]) -> ir.Expr | ir.Stmt:
    new = copy.copy(node)
    var = getattr(node, "var", None)
    if isinstance(var, ir.Variable) and var.id in vmap:
        object.__setattr__(new, "var", vmap[var.id])
    return map_children(new, lambda x: _clone_node(x, vmap), in_place=True)


# ----------------------------------------------------------------------------- the resolver


class _Stop(Exception):
    """A sampler read that cannot be resolved (the diagnostic is already in the bag)."""


Env = dict[int, Value]


@dataclass
class _Frame:
    """What one function's walk collects: its return values and the state at each exit."""

    fn: ir.Function
    returns: list[Value] = field(default_factory=list)
    exits: list[Env] = field(default_factory=list)


@dataclass
class _Specialised:
    """A function's copy for one set of samplers: what it returns and leaves behind."""

    fn: ir.Function
    result: Value | None
    exit_env: Env
    #: the copy's variable id of each of the original's parameters, by position
    param_ids: list[int]


class _Resolver:
    def __init__(self, program: ir.Program, diags: DiagnosticBag) -> None:
        self.program = program
        self.diags = diags
        facts = function_facts(program.functions)
        self.tracked = _tracked_globals(program, facts)
        self.dependent = _context_dependent(program, self.tracked, facts)
        self.order: list[ir.Function] = []
        self.kept_done: set[ir.Function] = set()
        self.clones: dict[tuple[object, ...], _Specialised] = {}
        self.counter: dict[ir.Function, int] = {}
        self.frames: list[_Frame] = []

    # -- entry points ------------------------------------------------------------------

    def run(self) -> ir.Program:
        env: Env = {}
        for g in self.program.globals:
            if g.var.id in self.tracked:
                if g.var.storage is ir.Storage.UNIFORM:
                    env[g.var.id] = Path(ir.VarRef(g.var, g.var.span))
                elif g.init is not None:
                    env[g.var.id] = self.value(g.init, env)
                else:
                    env[g.var.id] = self._never(g.var)
        self.global_env = dict(env)
        self.kept(self.program.entry, env)
        # a sampler global goes where nothing reads a sampler of it any more: a static one
        # always, a uniform one where every read was traced elsewhere (RetroArch's
        # `s0_global = s0`), and with it its leaves of the interface, as do the sampler
        # members of a uniform struct global read so (`G = IN`).  The Cg runtime reports
        # those as it reports a global nothing uses (in CG_GLOBAL, cgIsParameterReferenced
        # false, no resource), which cgpy leaves out; cgc's GLSL declares none of them
        read = {
            root.id
            for fn in self.order
            if fn.body is not None
            for n in walk(fn.body)
            if isinstance(n, ir.Expr)
            and is_sampler_value(n.type)
            and (root := _root(n)) is not None
        }

        def unread(var: ir.Variable | None) -> bool:
            return var is not None and var.storage is ir.Storage.UNIFORM and var.id not in read

        globals_ = [
            g
            for g in self.program.globals
            if not is_sampler_value(g.var.type)
            or (g.var.storage is ir.Storage.UNIFORM and not unread(g.var))
        ]
        interface = [
            v for v in self.program.interface if not (is_sampler_value(v.type) and unread(v.root))
        ]
        return dc.replace(
            self.program, functions=self.order, globals=globals_, interface=interface
        )

    def kept(self, fn: ir.Function, env: Env | None = None) -> None:
        """Rewrite a function whose samplers do not depend on its callers, once, in place."""
        if fn in self.kept_done or fn.body is None:
            if fn not in self.kept_done:
                self.kept_done.add(fn)
                self.order.append(fn)
            return
        local: Env = dict(env if env is not None else self.global_env)
        self.frames.append(_Frame(fn))
        try:
            fn.body = ir.Block(self.stmts(fn.body.body, local), fn.body.span)
        finally:
            self.frames.pop()
        self.kept_done.add(fn)  # only once done: a failed trial walk (in a loop) retries
        self.order.append(fn)

    def specialise(self, fn: ir.Function, args: list[Value | None], env: Env) -> _Specialised:
        """The copy of ``fn`` for these sampler arguments and tracked globals."""
        key = (
            fn,
            tuple(value_key(a) for a in args),
            tuple(sorted((k, value_key(v)) for k, v in env.items() if k in self.tracked)),
        )
        found = self.clones.get(key)
        if found is not None:
            return found
        n = self.counter.get(fn, 0) + 1
        self.counter[fn] = n
        clone = clone_function(fn, f"_s{n}")
        local: Env = {k: v for k, v in env.items() if k in self.tracked}
        param_ids = [p.var.id for p in clone.params]
        for p, a in zip(clone.params, args, strict=True):
            if a is not None:
                local[p.var.id] = a
            elif holds_sampler(p.var.type):  # an out parameter: assigned in the body
                local[p.var.id] = self._never(p.var)
        frame = _Frame(clone)
        self.frames.append(frame)
        try:
            assert clone.body is not None
            body = self.stmts(clone.body.body, local)
            if not any(_ends(x) for x in body):
                frame.exits.append(local)
        finally:
            self.frames.pop()
        result: Value | None = None
        if holds_sampler(fn.return_type):
            result = self._merge_values(frame.returns, fn.span, "returned")
        exit_env = self._merge_envs(frame.exits, fn.span)
        out_params = [
            p for p in clone.params if p.direction is not ir.Direction.IN and holds_sampler(
                p.var.type)
        ]  # fmt: skip
        for p in out_params:
            exit_env[p.var.id] = exit_env.get(p.var.id, self._never(p.var))
        clone.params = [p for p in clone.params if not is_sampler_value(p.var.type)]
        if is_sampler_value(clone.return_type):
            clone.return_type = VOID
        clone.body = ir.Block(body, clone.body.span)
        done = _Specialised(clone, result, exit_env, param_ids)
        self.clones[key] = done
        self.order.append(clone)
        return done

    # -- diagnostics -------------------------------------------------------------------

    def check_kinds(self, args: list[ir.Expr], params: list[Type], span: Span | None) -> None:
        """A sampler passed on as an untyped ``sampler`` must reach a read of its own kind."""
        for a, t in zip(args, params, strict=False):
            got = a.type
            if (
                isinstance(t, SamplerType)
                and isinstance(got, SamplerType)
                and SamplerKind.ANY not in (t.kind, got.kind)
                and t.kind is not got.kind
            ):
                self.diags.error(
                    "E1301",
                    f"a {got.cg_name} is read here as a {t.cg_name}",
                    a.span or span,
                    "it reached this read through an untyped 'sampler' (cgc: C5021, one "
                    "sampler used as two kinds)",
                )
                raise _Stop()

    def _never(self, var: ir.Variable) -> Value:
        return Unknown(f"'{var.name}' is never assigned a sampler", var.span)

    def fail(self, v: Unknown, span: Span | None) -> _Stop:
        notes = [f"{v.why} (line {v.span.line})" if v.span else v.why]
        notes.append(
            "GLSL has no sampler variables: a sampler must be traced to one uniform, as cgc's "
            "assembly profiles require (C5208)"
        )
        self.diags.error("E1300", "this sampler cannot be traced to one uniform", span, *notes)
        return _Stop()

    # -- merging -----------------------------------------------------------------------

    def _merge_values(self, values: list[Value], span: Span | None, how: str) -> Value:
        if not values:
            return Unknown(f"no sampler is {how}", span)
        first = values[0]
        if all(_same(first, v) for v in values[1:]):
            return first
        return Unknown(f"different samplers are {how} on different paths", span)

    def _merge_envs(self, envs: list[Env], span: Span | None) -> Env:
        if not envs:
            return {}
        keys = set(envs[0]).intersection(*envs[1:])
        out: Env = {}
        for k in keys:
            vals = [e[k] for e in envs]
            out[k] = self._merge_values(vals, span, "assigned")
        return out

    # -- statements --------------------------------------------------------------------

    def stmts(self, body: list[ir.Stmt], env: Env) -> list[ir.Stmt]:
        out: list[ir.Stmt] = []
        for s in body:
            out.extend(self.stmt(s, env))
            if _ends(s):
                break
        return out

    def stmt(self, s: ir.Stmt, env: Env) -> list[ir.Stmt]:
        if isinstance(s, ir.Block):
            inner = dict(env)
            block = ir.Block(self.stmts(s.body, inner), s.span)
            self._update(env, inner)
            return [block]
        if isinstance(s, ir.VarDecl):
            return self.var_decl(s, env)
        if isinstance(s, ir.ExprStmt):
            e, _ = self.eval(s.expr, env)
            return [] if e is None else [ir.ExprStmt(e, s.span)]
        if isinstance(s, ir.If):
            return self.if_(s, env)
        if isinstance(s, (ir.For, ir.While, ir.DoWhile)):
            return self.loop(s, env)
        if isinstance(s, ir.Return):
            return self.return_(s, env)
        if isinstance(s, ir.EmitVertex):
            return [dc.replace(s, values=[self.expr(v, env) for v in s.values])]
        return [s]  # break, continue, discard, restartStrip

    def var_decl(self, s: ir.VarDecl, env: Env) -> list[ir.Stmt]:
        t = s.var.type
        if not holds_sampler(t):
            init = self.expr(s.init, env) if s.init is not None else None
            return [ir.VarDecl(s.var, init, s.span)]
        if s.init is not None:
            init, value = self.eval(s.init, env)
            assert value is not None
        else:
            init, value = None, self._never(s.var)
            if isinstance(t, StructType):
                value = StructValue(
                    tuple((f.name, value) for f in t.fields if holds_sampler(f.type))
                )
        env[s.var.id] = value
        if is_sampler_value(t):
            return []
        return [ir.VarDecl(s.var, init, s.span)]

    def if_(self, s: ir.If, env: Env) -> list[ir.Stmt]:
        cond = self.expr(s.cond, env)
        known = known_truth(cond)
        if known is not None:
            taken = s.then if known else s.otherwise
            if taken is None:
                return []
            return self.stmt(taken if isinstance(taken, ir.Block) else ir.Block([taken]), env)
        then_env, else_env = dict(env), dict(env)
        then = self._as_stmt(self.stmt(s.then, then_env), s.then.span)
        other = None
        if s.otherwise is not None:
            other = self._as_stmt(self.stmt(s.otherwise, else_env), s.otherwise.span)
        live = [e for e, st in ((then_env, s.then), (else_env, s.otherwise)) if not _ends(st)]
        self._update(env, self._merge_envs(live, s.span) if live else then_env, drop=True)
        return [ir.If(cond, then, other, s.span)]

    def loop(self, s: ir.For | ir.While | ir.DoWhile, env: Env) -> list[ir.Stmt]:
        init: list[ir.Stmt] = []
        if isinstance(s, ir.For):
            for x in s.init:
                init.extend(self.stmt(x, env))
        # a sampler the loop assigns is not one sampler through the iterations (cgc unrolls
        # loops and may still resolve it; this pass does not): a trial walk finds them
        trial = dict(env)
        diags, self.diags = self.diags, DiagnosticBag()
        try:
            self._loop_body(s, trial)
        except _Stop:
            pass
        finally:
            self.diags = diags
        for k, v in list(env.items()):
            if k in trial and not _same(trial[k], v):
                env[k] = Unknown("assigned in a loop", s.span)
        body_env = dict(env)
        new = self._loop_body(s, body_env)
        self._update(env, body_env, drop=True)
        if isinstance(new, ir.For):
            new.init = init
        return [new]

    def _loop_body(self, s: ir.For | ir.While | ir.DoWhile, env: Env) -> ir.Stmt:
        if isinstance(s, ir.For):
            cond = self.expr(s.cond, env) if s.cond is not None else None
            body = self._as_stmt(self.stmt(s.body, env), s.body.span)
            step = [e for e in (self.eval(x, env)[0] for x in s.step) if e is not None]
            return ir.For([], cond, step, body, s.span)
        if isinstance(s, ir.While):
            cond = self.expr(s.cond, env)
            return ir.While(cond, self._as_stmt(self.stmt(s.body, env), s.body.span), s.span)
        body = self._as_stmt(self.stmt(s.body, env), s.body.span)
        return ir.DoWhile(body, self.expr(s.cond, env), s.span)

    def return_(self, s: ir.Return, env: Env) -> list[ir.Stmt]:
        frame = self.frames[-1]
        frame.exits.append(dict(env))
        if s.value is None:
            return [s]
        if not holds_sampler(s.value.type):
            return [ir.Return(self.expr(s.value, env), s.span)]
        e, value = self.eval(s.value, env)
        assert value is not None
        frame.returns.append(value)
        return [ir.Return(e, s.span)]

    @staticmethod
    def _as_stmt(stmts: list[ir.Stmt], span: Span | None) -> ir.Stmt:
        if len(stmts) == 1:
            return stmts[0]
        return ir.Block(stmts, span)

    @staticmethod
    def _update(env: Env, inner: Env, drop: bool = False) -> None:
        for k in list(env):
            if k in inner:
                env[k] = inner[k]
            elif drop:
                del env[k]

    # -- expressions -------------------------------------------------------------------

    def expr(self, e: ir.Expr, env: Env) -> ir.Expr:
        """``e`` rewritten where its value is needed (a sampler there: its uniform path)."""
        new, value = self.eval(e, env)
        if new is not None:
            return new
        assert value is not None
        return self.use(value, e.span)

    def use(self, value: Value, span: Span | None) -> ir.Expr:
        if isinstance(value, Path):
            return _copy_path(value.expr)
        if isinstance(value, Unknown):
            raise self.fail(value, span)
        raise self.fail(Unknown("a sampler array copied element by element", span), span)

    def value(self, e: ir.Expr, env: Env) -> Value:
        _, value = self.eval(e, env)
        assert value is not None
        return value

    def eval(self, e: ir.Expr, env: Env) -> tuple[ir.Expr | None, Value | None]:
        """The rewritten expression (None for a sampler, which has no GLSL value of its own)
        and, where it holds samplers, which samplers."""
        t = e.type
        if isinstance(e, ir.VarRef):
            if not holds_sampler(t):
                return e, None
            value = env.get(e.var.id) or Path(e)
            return (None if is_sampler_value(t) else e), value
        if isinstance(e, ir.Member) and holds_sampler(e.base.type):
            base, bv = self.eval(e.base, env)
            assert bv is not None
            if not holds_sampler(t):
                assert base is not None
                return dc.replace(e, base=base), None
            value = member_of(bv, e.base.type, e.field)
            if isinstance(value, Path) and isinstance(bv, Path) and bv.expr is e.base:
                value = Path(e)  # the source's own node where nothing changed
            if is_sampler_value(t):
                return None, value
            assert base is not None  # a struct holding samplers has its value
            return dc.replace(e, base=base), value
        if isinstance(e, ir.Index) and holds_sampler(e.base.type):
            base, bv = self.eval(e.base, env)
            assert bv is not None
            index = self.expr(e.index, env)
            value = element_of(bv, e.base.type, index, e.span)
            if is_sampler_value(t):
                return None, value
            assert base is not None
            return dc.replace(e, base=base, index=index), value
        if isinstance(e, ir.Assign) and holds_sampler(t):
            return self.assign(e, env)
        if isinstance(e, ir.Select) and holds_sampler(t):
            return self.select(e, env)
        if isinstance(e, ir.Call):
            return self.call(e, env)
        if isinstance(e, ir.IntrinsicCall):
            new = self.generic(e, env)
            assert isinstance(new, ir.IntrinsicCall)
            self.check_kinds(new.args, list(e.overload.params), e.span)
            return new, None
        if isinstance(e, ir.InitList) and holds_sampler(t):
            return self.init_list(e, env)
        if holds_sampler(t) and is_sampler_value(t):
            raise self.fail(Unknown("an expression that is no copy of a uniform", e.span), e.span)
        return self.generic(e, env), None

    def generic(self, e: ir.Expr, env: Env) -> ir.Expr:
        new = map_children(e, lambda x: self.expr(x, env) if isinstance(x, ir.Expr) else x)
        assert isinstance(new, ir.Expr)
        return new

    def assign(self, e: ir.Assign, env: Env) -> tuple[ir.Expr | None, Value | None]:
        new_value, value = self.eval(e.value, env)
        assert value is not None
        self.store(e.target, value, env)
        if is_sampler_value(e.type):
            return None, value
        assert new_value is not None
        return ir.Assign(self.lvalue(e.target, env), new_value, e.span), value

    def lvalue(self, target: ir.Expr, env: Env) -> ir.Expr:
        """A struct-holding target: its indices rewritten, itself kept."""
        if isinstance(target, (ir.Member, ir.Swizzle)):
            return dc.replace(target, base=self.lvalue(target.base, env))
        if isinstance(target, ir.Index):
            return dc.replace(
                target, base=self.lvalue(target.base, env), index=self.expr(target.index, env)
            )
        return target

    def store(self, target: ir.Expr, value: Value, env: Env) -> None:
        steps: list[tuple[str | int | None, Type]] = []
        node = target
        while isinstance(node, (ir.Member, ir.Index)):
            if isinstance(node, ir.Member):
                steps.append((node.field, node.base.type))
            else:
                steps.append((fold_int(node.index), node.base.type))
            node = node.base
        if not isinstance(node, ir.VarRef):
            raise self.fail(Unknown("a sampler stored through an expression", target.span),
                            target.span)  # fmt: skip
        steps.reverse()
        var = node.var
        whole = env.get(var.id) or Path(ir.VarRef(var, var.span))
        env[var.id] = _replace_part(whole, var.type, steps, value, target.span)

    def select(self, e: ir.Select, env: Env) -> tuple[ir.Expr | None, Value | None]:
        cond = self.expr(e.cond, env)
        known = known_truth(cond)
        if known is not None:
            return self.eval(e.if_true if known else e.if_false, env)
        a, av = self.eval(e.if_true, env)
        b, bv = self.eval(e.if_false, env)
        assert av is not None and bv is not None
        if _same(av, bv):
            value = av
        else:
            value = Unknown("chosen at run time by ?:", e.span)
        if a is None or b is None:
            return None, value
        return ir.Select(e.type, cond, a, b, e.span), value

    def init_list(self, e: ir.InitList, env: Env) -> tuple[ir.Expr | None, Value | None]:
        t = e.type
        parts: list[Value] = []
        elements: list[ir.Expr] = []
        for x in e.elements:
            new, v = self.eval(x, env)
            parts.append(v if v is not None else Unknown("no sampler", x.span))
            if new is None:
                assert v is not None
                new = _copy_path(v.expr) if isinstance(v, Path) else x
            elements.append(new)
        if isinstance(t, StructType):
            value: Value = StructValue(
                tuple(
                    (f.name, p)
                    for f, p in zip(t.fields, parts, strict=True)
                    if holds_sampler(f.type)
                )
            )
        else:
            value = ArrayValue(tuple(parts))
        if is_sampler_value(t):
            return None, value
        return ir.InitList(t, elements, e.span), value

    def call(self, e: ir.Call, env: Env) -> tuple[ir.Expr | None, Value | None]:
        fn = e.function
        if fn not in self.dependent:
            args = [self.expr(a, env) for a in e.args]
            self.check_kinds(args, [p.var.type for p in fn.params], e.span)
            self.kept(fn)
            return dc.replace(e, args=args), None
        values: list[Value | None] = []
        kept_args: list[ir.Expr] = []
        outs: list[tuple[int, ir.Expr]] = []
        for k, (p, a) in enumerate(zip(fn.params, e.args, strict=True)):
            sampler = holds_sampler(p.var.type)
            if p.direction is ir.Direction.OUT:
                values.append(None)
                if sampler:
                    outs.append((k, a))
                if not is_sampler_value(p.var.type):
                    kept_args.append(self.lvalue(a, env))
                continue
            if sampler:
                new, v = self.eval(a, env)
                values.append(v)
                if p.direction is ir.Direction.INOUT:
                    outs.append((k, a))
                if not is_sampler_value(p.var.type):
                    assert new is not None
                    kept_args.append(new)
            else:
                values.append(None)
                kept_args.append(self.expr(a, env))
        done = self.specialise(fn, values, env)
        for k, v in done.exit_env.items():
            if k in self.tracked:
                env[k] = v
        for k, a in outs:
            param_id = done.param_ids[k]
            if param_id in done.exit_env:
                self.store(a, done.exit_env[param_id], env)
        call = ir.Call(done.fn.return_type, done.fn, kept_args, e.span)
        if is_sampler_value(fn.return_type):
            assert done.result is not None
            if not _trivial(done.fn):  # its call would have to stay, with nothing to return
                why = Unknown("a function returning a sampler that also has other effects", e.span)
                raise self.fail(why, e.span)
            return None, done.result
        return call, done.result


def _trivial(fn: ir.Function) -> bool:
    """A body with nothing left but returns and branches (its only effect was the sampler)."""
    if fn.body is None:
        return True
    for n in walk(fn.body):
        if isinstance(n, (ir.Assign, ir.IncDec, ir.Call, ir.Discard, ir.EmitVertex)):
            return False
        if isinstance(n, ir.IntrinsicCall) and n.overload.out_params:
            return False
    return True


_COMPARE = {
    ir.BinaryOp.LT: lambda x, y: x < y,
    ir.BinaryOp.LE: lambda x, y: x <= y,
    ir.BinaryOp.GT: lambda x, y: x > y,
    ir.BinaryOp.GE: lambda x, y: x >= y,
    ir.BinaryOp.EQ: lambda x, y: x == y,
    ir.BinaryOp.NE: lambda x, y: x != y,
}


def known_truth(e: ir.Expr) -> bool | None:
    """The value of a scalar condition that is a constant expression (``1 > 0``,
    ``!(a && b)`` of constants), as cgc folds it before resolving samplers; else None."""
    if isinstance(e, ir.Unary) and e.op is ir.UnaryOp.NOT:
        inner = known_truth(e.operand)
        return None if inner is None else not inner
    if isinstance(e, ir.Binary) and e.op.is_logical:
        a, b = known_truth(e.left), known_truth(e.right)
        if a is None or b is None:
            return None
        return (a and b) if e.op is ir.BinaryOp.AND else (a or b)
    if isinstance(e, ir.Binary) and e.op.is_comparison:
        x, y = fold(e.left), fold(e.right)
        if x is None or y is None or len(x) != 1 or len(y) != 1:
            return None
        return bool(_COMPARE[e.op](x[0], y[0]))
    values = fold(e)
    if values is None or len(values) != 1:
        return None
    return bool(values[0])


def _ends(s: ir.Stmt | None) -> bool:
    """Whether ``s`` never falls through (a return, discard, break or continue at its end)."""
    if s is None:
        return False
    if isinstance(s, (ir.Return, ir.Discard, ir.Break, ir.Continue)):
        return True
    if isinstance(s, ir.Block):
        return any(_ends(x) for x in s.body)
    if isinstance(s, ir.If):
        return s.otherwise is not None and _ends(s.then) and _ends(s.otherwise)
    return False


def resolve_samplers(
    program: ir.Program, diags: DiagnosticBag, facts: dict[ir.Function, Facts] | None = None
) -> ir.Program | None:
    """``program`` with every sampler read traced to its uniform (itself where nothing is
    copied); None where a sampler cannot be traced (E1300 in ``diags``).  ``facts``: as for
    ``needs_resolution``."""
    for v in program.uniforms():
        t = v.type
        while isinstance(t, ArrayType):
            t = t.element
        if isinstance(t, SamplerType) and t.kind is SamplerKind.ANY:
            diags.error(
                "E1301",
                f"the uniform {v.cg_name} has the untyped type 'sampler'",
                v.span,
                "cgpy binds a texture by its kind: declare it sampler2D, samplerCUBE, ... (cgc "
                "takes the kind of the lookups that read it)",
            )
            return None
    if not needs_resolution(program, facts):
        return program
    try:
        return _Resolver(program, diags).run()
    except _Stop:
        return None
