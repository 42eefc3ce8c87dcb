"""The typed IR → Python source over NumPy lanes (the NumPy backend's code generator).

One Python function per Cg function.  Each IR expression becomes one NumPy expression over
lane arrays (see ``numpy_runtime`` for the value layout); constant subtrees are hoisted to
module level and computed once at load.  Control flow diverges per lane under execution masks:
every block of the Cg program has a mask variable (``None`` while every lane is active, which
the emitter knows statically at the top of the entry function), writes merge with ``np.where``
only under a mask, and a branch no lane takes is skipped at run time.

``return``, ``break``, ``continue`` and ``discard`` remove lanes from the current block's mask;
an ``if`` whose branches can do that joins the masks its branches end with.  Loops run while
any lane is active (``for _it in range(LOOP_LIMIT)``) with per-lane loop, continue and exit
masks.  A user function takes the caller's mask and returns its value (with ``out``/``inout``
parameters: a tuple whose rest the caller copies back under its own mask); ``discard`` in a
callee reaches the caller through ``ctx.discarded``.

Names in the generated source: Cg variables keep their names (renamed ``v_<name>`` where they
would meet Python keywords or the backend's names); functions are ``fn_<name>``; the backend's
own names start with ``_`` (``_m1`` masks, ``_t1`` temporaries, ``_k1`` constants, ``_rv``);
``rt`` is ``cgpy.backends.numpy.runtime``, ``cg`` the intrinsics' NumPy implementations,
``dt`` the dtypes of the chosen precision, ``g`` the program's globals, ``ctx`` the
``LaneContext``.
"""

from __future__ import annotations

import builtins
import keyword
from collections.abc import Callable
from pathlib import Path
from typing import Any

from cgpy.backends.numpy import factoring
from cgpy.backends.numpy.expr import ExprEmitter, intrinsic_discards
from cgpy.backends.numpy.trace import TraceSite
from cgpy.backends.numpy.values import unsupported, zero_code
from cgpy.core.dataclass import dataclass, field
from cgpy.core.source import SourceRegistry, Span
from cgpy.ir import nodes as ir
from cgpy.ir.types import VOID, Type
from cgpy.ir.walk import expressions, statements, walk

#: names a Cg identifier may not keep: Python's keywords and builtins (the generated code calls
#: ``range``; a local ``max`` would shadow nothing today, but stays safe), and the namespace's
_RESERVED = (
    set(keyword.kwlist)
    | set(keyword.softkwlist)
    | set(dir(builtins))
    | {"ctx", "g", "rt", "np", "cg", "dt", "LOOP_LIMIT", "init_globals"}
)


# ----------------------------------------------------------------------------- analyses


@dataclass
class _Exits:
    """What can take lanes out of a statement before its end."""

    ret: bool = False  # return or discard: lanes leave the function
    brk: bool = False  # break of an enclosing loop
    cont: bool = False  # continue of an enclosing loop

    @property
    def any(self) -> bool:
        return self.ret or self.brk or self.cont


# ----------------------------------------------------------------------------- the module


@dataclass
class EmitResult:
    source: str
    entry_name: str
    #: Python attribute name on ``g`` of every global variable
    global_names: dict[ir.Variable, str]
    #: check mode: site index → the span of the operation
    sites: list[Span | None]
    #: the intrinsics the source calls through ``cg.<name>``: their NumPy implementations, from
    #: the overloads sema chose (None: an overload that belongs to no table entry)
    intrinsics: dict[str, Callable[..., Any] | None]
    #: trace mode: hook index → where it is and what it writes (``numpy_trace``)
    trace_sites: list[TraceSite] = field(default_factory=list)


class ModuleEmitter:
    def __init__(
        self,
        program: ir.Program,
        *,
        check: bool = False,
        strict: bool = False,
        sources: SourceRegistry | None = None,
        trace: bool = False,
    ):
        self.program = program
        self.check = check
        #: trace mode: ``ctx.trace`` hooks around every statement (see ``numpy_trace``)
        self.trace = trace
        self.trace_sites: list[TraceSite] = []
        self.strict = strict
        self.consts: dict[str, str] = {}
        self.const_lines: list[str] = []
        self.sites: list[Span | None] = []
        self.intrinsics: dict[str, Callable[..., Any] | None] = {}
        self.factored = factoring.plan(program)
        self.fn_names: dict[ir.Function, str] = {}
        self.global_names: dict[ir.Variable, str] = {}
        self.sources = sources if sources is not None else SourceRegistry()
        used: set[str] = set()
        for fn in program.functions:
            self.fn_names[fn] = _unique(f"fn_{_safe(fn.unique_name)}", used)
        gused: set[str] = set()
        for gv in program.globals:
            self.global_names[gv.var] = _unique(_py_name(gv.var.unique_name), gused)
        #: the entry's parameters that other functions read (sema's sampler resolution spells
        #: a copied sampler as the entry's uniform): the entry keeps them on ``g`` too
        self.entry_shared: dict[ir.Variable, str] = {}
        entry_params = {p.var for p in program.entry.params}
        for fn in program.functions:
            if fn is program.entry or fn.body is None:
                continue
            for n in walk(fn.body):
                if isinstance(n, ir.VarRef) and n.var in entry_params:
                    if n.var not in self.entry_shared:
                        name = _unique(f"entry_{_safe(n.var.unique_name)}", gused)
                        self.entry_shared[n.var] = name
        self.discards: dict[ir.Function, bool] = {}
        for fn in program.functions:  # callees come first
            self.discards[fn] = fn.body is not None and self.discards_in(fn.body)

    def discards_in(self, node: ir.Expr | ir.Stmt) -> bool:
        """Whether ``node`` may discard lanes (itself, or through a call)."""
        for x in walk(node):
            if isinstance(x, ir.Discard):
                return True
            if isinstance(x, ir.Call) and self.discards.get(x.function, False):
                return True
            if isinstance(x, ir.IntrinsicCall) and intrinsic_discards(x):
                return True
        return False

    def const(self, code: str, comment: str = "") -> str:
        name = self.consts.get(code)
        if name is None:
            name = f"_k{len(self.consts)}"
            self.consts[code] = name
            self.const_lines.append(f"{name} = {code}" + (f"  # {comment}" if comment else ""))
        return name

    def site(self, span: Span | None) -> int:
        self.sites.append(span)
        return len(self.sites) - 1

    def source_line(self, span: Span) -> str | None:
        text = self.sources.line(span)
        return text.strip() if text else None

    def emit(self) -> EmitResult:
        p = self.program
        bodies: list[str] = []
        for fn in p.functions:
            bodies.append(FunctionEmitter(self, fn, entry=fn is p.entry).emit())
        bodies.append(self.emit_globals())
        header = [
            f'"""{p.stage.value} program {p.entry.name!r} from {p.source_name}, emitted by '
            "cgpy's NumPy backend.",
            "",
            "One lane per "
            + {ir.Stage.VERTEX: "vertex", ir.Stage.GEOMETRY: "primitive"}.get(p.stage, "fragment")
            + ": scalars are (L,), floatK (L, K), floatRxC (L, R, C) in Cg's row order;",
            "L is the lane count, or 1 for values that are the same on every lane.",
            '"""',
            "",
        ]
        consts = ["# constants", *self.const_lines, ""] if self.const_lines else []
        text = "\n".join(header + consts + ["", "\n\n".join(bodies)]) + "\n"
        return EmitResult(
            text,
            self.fn_names[p.entry],
            dict(self.global_names),
            self.sites,
            self.intrinsics,
            self.trace_sites,
        )

    def emit_globals(self) -> str:
        fe = FunctionEmitter(self, None, entry=True)
        fe.line("def init_globals(ctx, g):")
        fe.indent += 1
        fe.out.append(
            '    """Initialise the non-uniform globals (uniforms are set by the caller)."""'
        )
        for gv in self.program.globals:
            if gv.var.storage is ir.Storage.UNIFORM:
                continue
            name = self.global_names[gv.var]
            value = fe.e(gv.init) if gv.init is not None else fe.zero(gv.var.type)
            fe.line(f"g.{name} = {value}")
        fe.line("return None")
        return "\n".join(fe.out)


def _safe(name: str) -> str:
    return name if name.isidentifier() else "".join(c if c.isalnum() else "_" for c in name)


def _py_name(name: str) -> str:
    name = _safe(name)
    if name.startswith("_") or name.startswith("fn_") or name in _RESERVED:
        return f"v_{name}"
    return name


def _unique(name: str, used: set[str]) -> str:
    out, k = name, 2
    while out in used:
        out = f"{name}_{k}"
        k += 1
    used.add(out)
    return out


# ----------------------------------------------------------------------------- functions


@dataclass
class _Loop:
    exit_var: str | None  # lanes that left the loop normally (needed if lanes can return)
    cont_var: str | None  # lanes that continued in this iteration


@dataclass
class FunctionEmitter(ExprEmitter):
    mod: ModuleEmitter
    fn: ir.Function | None
    entry: bool
    out: list[str] = field(default_factory=list)
    indent: int = 0
    #: the current block's mask variable; None while every lane is statically active
    m: str | None = None
    dead: bool = False
    synced: bool = True  # ctx.mask == current mask
    names: dict[ir.Variable, str] = field(default_factory=dict)
    used: set[str] = field(default_factory=set)
    counter: int = 0
    loops: list[_Loop] = field(default_factory=list)
    accumulate_rv: bool = False
    direct_last: bool = False  # the function's only return is its last top-level statement
    pending_discard: bool = False
    returned: bool = False  # the function's final Python return has been emitted
    outs: list[ir.Param] = field(default_factory=list)
    const_mode: bool = False
    single_use: set[str] = field(default_factory=set)
    last_line: tuple[str, int] | None = None
    #: ``exits``' answers by statement id (with the statement, so that the id stays its)
    _exits: dict[int, tuple[ir.Stmt, _Exits]] = field(default_factory=dict)

    # -- output helpers
    def line(self, text: str) -> None:
        self.out.append("    " * self.indent + text)

    def tmp(self, prefix: str = "_t") -> str:
        self.counter += 1
        return f"{prefix}{self.counter}"

    def mcode(self) -> str:
        return "None" if self.m is None else self.m

    def set_mask(self, code: str) -> None:
        if self.m is None:
            self.m = self.tmp("_m")
        self.line(f"{self.m} = {code}")
        self.synced = False

    def comment(self, span: Span | None) -> None:
        if span is None:
            return
        key = (span.file, span.line)
        if key == self.last_line:
            return
        self.last_line = key
        where = (
            f"line {span.line}"
            if span.file == self.mod.program.source_name
            else f"{Path(span.file).name}:{span.line}"
        )
        text = self.mod.source_line(span)
        self.line(f"# {where}: {text}" if text else f"# {where}")

    # -- the function
    def emit(self) -> str:
        fn = self.fn
        assert fn is not None
        if fn.body is None:
            raise unsupported(f"the function {fn.name} without a body", fn.span)
        params = []
        for p in fn.params:
            params.append(self.declare(p.var))
        self.outs = [p for p in fn.params if p.direction is not ir.Direction.IN]
        head = ["ctx", "g"] + ([] if self.entry else ["_m"]) + params
        self.line(f"def {self.mod.fn_names[fn]}({', '.join(head)}):")
        self.indent += 1
        sig = ", ".join(
            f"{'' if p.direction is ir.Direction.IN else p.direction.value + ' '}"
            f"{p.var.type} {p.var.name}"
            for p in fn.params
        )
        self.line(f'"""Cg: {fn.return_type} {fn.name}({sig})"""')
        self.m = None if self.entry else "_m"
        if self.entry:
            for p in fn.params:
                if p.var in self.mod.entry_shared:
                    self.line(f"g.{self.mod.entry_shared[p.var]} = {self.names[p.var]}")
        if self.mod.trace:
            self.trace_call(fn)
        self.synced = self.entry
        body = list(fn.body.body)
        returns = [s for s in walk(fn.body) if isinstance(s, ir.Return)]
        self.direct_last = bool(body) and isinstance(body[-1], ir.Return) and len(returns) == 1
        self.accumulate_rv = fn.return_type != VOID and not self.direct_last
        if self.accumulate_rv:
            self.line("_rv = None")
        self.block_stmts(body, frees=self.last_uses(fn, body))
        if not self.returned:
            if self.mod.trace and self.outs and not self.dead:
                self.trace_return(fn.span, None)
            if self.accumulate_rv:
                self.line("if _rv is None:")
                self.line(f"    _rv = {self.zero(fn.return_type)}")
            self.line(f"return {self.result_code('_rv' if self.accumulate_rv else 'None')}")
        return "\n".join(self.out)

    def result_code(self, rv: str) -> str:
        if not self.outs:
            return rv
        return "(" + ", ".join([rv] + [self.names[p.var] for p in self.outs]) + ")"

    def declare(self, var: ir.Variable) -> str:
        name = _unique(_py_name(var.unique_name), self.used)
        self.names[var] = name
        return name

    def var_code(self, var: ir.Variable) -> str:
        if var.storage in (ir.Storage.GLOBAL, ir.Storage.UNIFORM):
            return f"g.{self.mod.global_names[var]}"
        name = self.names.get(var)
        if name is None and var in self.mod.entry_shared:
            return f"g.{self.mod.entry_shared[var]}"
        if name is None:
            raise unsupported(f"the variable {var.name} used before its declaration", var.span)
        return name

    def zero(self, t: Type) -> str:
        return self.mod.const(zero_code(t), f"zero {t}")

    # -- statements
    def block_stmts(
        self, stmts: list[ir.Stmt], frees: dict[int, list[ir.Variable]] | None = None
    ) -> None:
        for i, s in enumerate(stmts):
            if self.dead:
                return
            self.stmt(s)
            if self.pending_discard and not self.dead:
                self.pending_discard = False
                self.set_mask(f"rt.andnot({self.mcode()}, ctx.discarded)")
            if frees and i in frees and not self.dead:
                self.line(f"del {', '.join(self.names[v] for v in frees[i])}")

    def last_uses(self, fn: ir.Function, body: list[ir.Stmt]) -> dict[int, list[ir.Variable]]:
        """Top-level statement index → the variables it uses last, to ``del`` after it (a
        fragment-wide array is freed as soon as it is dead).  Only parameters and variables
        declared at the top level qualify: they are bound whatever the lanes do."""
        keep = {p.var for p in fn.params if p.direction is not ir.Direction.IN}
        owned = {p.var for p in fn.params} - keep
        last: dict[ir.Variable, int] = {}
        for i, s in enumerate(body):
            for d in [s] + (list(s.init) if isinstance(s, ir.For) else []):
                if isinstance(d, ir.VarDecl):
                    owned.add(d.var)
            for x in walk(s):
                if isinstance(x, ir.VarRef | ir.VarDecl):
                    last[x.var] = i
        out: dict[int, list[ir.Variable]] = {}
        for var, i in last.items():
            if var in owned and i < len(body) - 1:
                out.setdefault(i, []).append(var)
        return out

    def stmt(self, s: ir.Stmt) -> None:
        handler = getattr(self, f"s_{type(s).__name__}", None)
        if handler is None:
            raise unsupported(f"the statement {type(s).__name__}", s.span)
        if not isinstance(s, ir.Block):
            self.comment(s.span)
        traced = self.mod.trace and isinstance(s, ir.VarDecl | ir.ExprStmt)
        if traced:
            self.trace_reads(s)
        handler(s)
        if traced and not self.dead:
            self.trace_step(s)

    def nested(self, stmt: ir.Stmt | list[ir.Stmt], mask: str) -> bool:
        """Emit a nested block under ``mask`` (indented one level); whether it ended dead."""
        saved = (self.m, self.dead, self.synced)
        self.m, self.dead, self.synced = mask, False, False
        self.indent += 1
        start = len(self.out)
        self.block_stmts(stmt if isinstance(stmt, list) else [stmt])
        if len(self.out) == start or all(line.strip().startswith("#") for line in self.out[start:]):
            self.line("pass")
        self.indent -= 1
        dead = self.dead
        self.m, self.dead = saved[0], saved[1]
        self.synced = False
        return dead

    def guarded(self, stmt: ir.Stmt, mask: str) -> bool:
        """``if rt.live(mask):`` and the block under it (nothing if the block is empty)."""
        start = len(self.out)
        self.line(f"if rt.live({mask}):")
        dead = self.nested(stmt, mask)
        if self.out[-1].strip() == "pass" and len(self.out) == start + 2:
            del self.out[start:]
        return dead

    def exits(self, s: ir.Stmt | None) -> _Exits:
        """What can leave ``s`` early, worked out bottom-up once per statement (each if and loop
        asks of its bodies, so a fresh walk at every level of a deep chain is quadratic)."""
        if s is None:
            return _Exits()
        known = self._exits.get(id(s))
        if known is not None:
            return known[1]
        out = _Exits()
        if isinstance(s, ir.Return | ir.Discard):
            out.ret = True
        elif isinstance(s, ir.Break):
            out.brk = True
        elif isinstance(s, ir.Continue):
            out.cont = True
        if any(self.mod.discards_in(e) for e in expressions(s)):
            out.ret = True
        loop = isinstance(s, ir.For | ir.While | ir.DoWhile)
        for c in statements(s):
            inner = self.exits(c)
            out.ret = out.ret or inner.ret
            # a loop's own break/continue stay inside it (a for's init is outside the loop)
            if not loop or (isinstance(s, ir.For) and c in s.init):
                out.brk = out.brk or inner.brk
                out.cont = out.cont or inner.cont
        self._exits[id(s)] = (s, out)  # the statement is kept so that its id stays its
        return out

    def s_Block(self, s: ir.Block) -> None:
        self.block_stmts(list(s.body))

    def s_VarDecl(self, s: ir.VarDecl) -> None:
        value = self.e(s.init) if s.init is not None else self.zero(s.var.type)
        self.bind(self.declare(s.var), value)

    def s_ExprStmt(self, s: ir.ExprStmt) -> None:
        e = s.expr
        if isinstance(e, ir.Assign):
            self.lvalue(e.target).store(self.e(e.value), self.m)
        elif isinstance(e, ir.IncDec):
            self.e(e)
        elif isinstance(e, ir.Call | ir.IntrinsicCall):
            code = self.e(e)
            if not code.startswith("_t"):
                self.line(code)
        elif any(isinstance(x, ir.Call | ir.IntrinsicCall) for x in walk(e)):
            self.line(f"_ = {self.e(e)}")

    def s_EmitVertex(self, s: ir.EmitVertex) -> None:
        values = ", ".join(f"{b!r}: {self.e(v)}" for v, b in zip(s.values, s.bindings, strict=True))
        self.line(f"ctx.emit_vertex({self.mcode()}, {{{values}}})")

    def s_RestartStrip(self, s: ir.RestartStrip) -> None:
        self.line(f"ctx.restart_strip({self.mcode()})")

    def s_If(self, s: ir.If) -> None:
        c = self.e(s.cond)
        t, f = self.tmp("_m"), self.tmp("_m")
        self.line(f"{t}, {f} = rt.split({self.mcode()}, {c})")
        if self.mod.trace:
            self.trace_branch(s, t)
        t_dead = self.guarded(s.then, t)
        f_dead = self.guarded(s.otherwise, f) if s.otherwise is not None else False
        if self.exits(s.then).any or self.exits(s.otherwise).any:
            alive = [name for name, d in ((t, t_dead), (f, f_dead)) if not d]
            if not alive:
                self.dead = True
            elif len(alive) == 1:
                self.set_mask(alive[0])
            else:
                self.set_mask(f"rt.or_({t}, {f})")
        self.synced = False

    def s_For(self, s: ir.For) -> None:
        for init in s.init:
            self.stmt(init)
        self.loop(s.cond, s.body, s.step, s.span, cond_first=True)

    def s_While(self, s: ir.While) -> None:
        self.loop(s.cond, s.body, [], s.span, cond_first=True)

    def s_DoWhile(self, s: ir.DoWhile) -> None:
        self.loop(s.cond, s.body, [], s.span, cond_first=False)

    def loop(
        self,
        cond: ir.Expr | None,
        body: ir.Stmt,
        step: list[ir.Expr],
        span: Span | None,
        *,
        cond_first: bool,
    ) -> None:
        ex = self.exits(body)
        lm = self.tmp("_m")
        lx = self.tmp("_m") if ex.ret else None
        cont = self.tmp("_m") if ex.cont else None
        self.line(f"{lm} = {self.mcode()}")
        if lx:
            self.line(f"{lx} = False")
        self.line("for _it in range(LOOP_LIMIT):")
        self.indent += 1
        saved = (self.m, self.synced)
        self.m, self.synced = lm, False

        def test() -> None:
            if cond is None:
                return
            c = self.e(cond)
            if lx:
                self.line(f"{lx} = rt.or_({lx}, rt.andnot({lm}, {c}))")
            self.line(f"{lm} = rt.and_({lm}, {c})")
            self.synced = False

        if cond_first:
            test()
            self.line(f"if not rt.live({lm}):")
            self.line("    break")
        if self.mod.trace:
            site = self.trace_site("loop", span)
            self.line(f"ctx.trace.loop({site}, {lm}, _it)")
        b = self.tmp("_m")
        self.line(f"{b} = {lm}")
        if cont:
            self.line(f"{cont} = False")
        self.loops.append(_Loop(lx, cont))
        dead = self.nested_inline(body, b)
        self.loops.pop()
        if ex.any:
            ends = ([] if dead else [b]) + ([cont] if cont else [])
            if not ends:
                self.line(f"{lm} = False")
            elif len(ends) == 1:
                self.line(f"{lm} = {ends[0]}")
            else:
                self.line(f"{lm} = rt.or_({b}, {cont})")
        self.m, self.synced = lm, False
        for e in step:
            self.expr_stmt(e)
        if not cond_first:
            test()
        if not cond_first:
            self.line(f"if not rt.live({lm}):")
            self.line("    break")
        self.indent -= 1
        self.line("else:")
        where = str(span) if span else self.mod.program.source_name
        self.line(f"    rt.loop_limit({where!r}, LOOP_LIMIT)")
        self.m, self.synced = saved[0], False
        if lx:
            self.set_mask(lx)
        self.last_line = None

    def nested_inline(self, stmt: ir.Stmt, mask: str) -> bool:
        """Like ``nested`` but at the current indentation (a loop body)."""
        saved = (self.m, self.dead)
        self.m, self.dead, self.synced = mask, False, False
        self.block_stmts([stmt])
        dead = self.dead
        self.m, self.dead = saved
        self.synced = False
        return dead

    def expr_stmt(self, e: ir.Expr) -> None:
        self.s_ExprStmt(ir.ExprStmt(e, getattr(e, "span", None)))

    def s_Break(self, s: ir.Break) -> None:
        loop = self.loops[-1]
        if loop.exit_var:
            self.line(f"{loop.exit_var} = rt.or_({loop.exit_var}, {self.mcode()})")
        self.dead = True

    def s_Continue(self, s: ir.Continue) -> None:
        loop = self.loops[-1]
        assert loop.cont_var is not None
        self.line(f"{loop.cont_var} = rt.or_({loop.cont_var}, {self.mcode()})")
        self.dead = True

    def s_Return(self, s: ir.Return) -> None:
        value = self.e(s.value) if s.value is not None else None
        if self.mod.trace:
            if value is not None:
                self.line(f"_trv = {value}")
                value = "_trv"
            self.trace_return(s.span, value)
        if self.direct_last or (self.m is None and not self.loops):
            # every lane still running returns here: a Python return ends the function
            self.line(f"return {self.result_code(value or 'None')}")
            self.dead = self.returned = True
            return
        if value is not None:
            self.line(f"_rv = {self.merge(value, '_rv')}")
        self.dead = True

    def s_Discard(self, s: ir.Discard) -> None:
        if self.mod.trace:
            self.line(f"ctx.trace.discard({self.trace_site('discard', s.span)}, {self.mcode()})")
        self.line(f"ctx.discarded = rt.or_(ctx.discarded, {self.mcode()})")
        self.dead = True

    def merge(self, new: str, old: str) -> str:
        return new if self.m is None else f"rt.merge({self.m}, {new}, {old})"

    # -- trace mode (``numpy_trace``): hooks that report the followed lanes to ``ctx.trace``
    def trace_site(
        self,
        kind: str,
        span: Span | None,
        names: tuple[str, ...] = (),
        types: tuple[str, ...] = (),
        reads: tuple[str, ...] = (),
    ) -> int:
        fn = self.fn.name if self.fn is not None else ""
        text = self.mod.source_line(span) if span is not None else None
        self.mod.trace_sites.append(TraceSite(kind, span, text, fn, names, types, reads))
        return len(self.mod.trace_sites) - 1

    def _traced_vars(self, variables: list[ir.Variable]) -> list[ir.Variable]:
        out: list[ir.Variable] = []
        for v in variables:
            if v in out or str(v.type).startswith("sampler"):
                continue
            if v.storage in (ir.Storage.GLOBAL, ir.Storage.UNIFORM) or v in self.names:
                out.append(v)
        return out

    def _values_code(self, variables: list[ir.Variable]) -> str:
        codes = [self.var_code(v) for v in variables]
        return "(" + "".join(c + ", " for c in codes) + ")"

    def trace_reads(self, s: ir.Stmt) -> None:
        targets = {
            id(x.target)
            for x in walk(s)
            if isinstance(x, ir.Assign) and isinstance(x.target, ir.VarRef)
        }
        refs = [x.var for x in walk(s) if isinstance(x, ir.VarRef) and id(x) not in targets]
        used = self._traced_vars(refs)
        if not used:
            return
        site = self.trace_site("reads", s.span, reads=tuple(v.name for v in used))
        self.line(f"ctx.trace.reads({self.mcode()}, {self._values_code(used)}, {site})")

    def trace_step(self, s: ir.Stmt) -> None:
        written = self._traced_vars(_written(s))
        site = self.trace_site(
            "step",
            s.span,
            tuple(v.name for v in written),
            tuple(str(v.type) for v in written),
        )
        self.line(f"ctx.trace.step({site}, {self.mcode()}, {self._values_code(written)})")

    def trace_call(self, fn: ir.Function) -> None:
        params = self._traced_vars(
            [p.var for p in fn.params if p.direction is not ir.Direction.OUT]
        )
        site = self.trace_site(
            "call", fn.span, tuple(v.name for v in params), tuple(str(v.type) for v in params)
        )
        self.line(f"ctx.trace.step({site}, {self.mcode()}, {self._values_code(params)})")

    def trace_branch(self, s: ir.If, taken: str) -> None:
        used = self._traced_vars([x.var for x in walk(s.cond) if isinstance(x, ir.VarRef)])
        site = self.trace_site(
            "branch", s.span, tuple(v.name for v in used), tuple(str(v.type) for v in used)
        )
        self.line(f"ctx.trace.branch({site}, {self.mcode()}, {taken}, {self._values_code(used)})")

    def trace_return(self, span: Span | None, value: str | None) -> None:
        assert self.fn is not None
        outs = self._traced_vars([p.var for p in self.outs])
        names = (("return",) if value is not None else ()) + tuple(v.name for v in outs)
        types = ((str(self.fn.return_type),) if value is not None else ()) + tuple(
            str(v.type) for v in outs
        )
        codes = ([value] if value is not None else []) + [self.var_code(v) for v in outs]
        site = self.trace_site("return", span, names, types)
        values = "(" + "".join(c + ", " for c in codes) + ")"
        self.line(f"ctx.trace.step({site}, {self.mcode()}, {values})")


def _root(x: ir.Expr) -> ir.Variable | None:
    """The variable an l-value writes into (``a.b[i].xy`` → ``a``)."""
    while not isinstance(x, ir.VarRef):
        base = getattr(x, "base", None)
        if base is None:
            return None
        x = base
    return x.var


def _written(s: ir.Stmt) -> list[ir.Variable]:
    """The variables a declaration or expression statement writes, in order."""
    out: list[ir.Variable] = []
    if isinstance(s, ir.VarDecl):
        out.append(s.var)
    for x in walk(s):
        targets: list[ir.Expr] = []
        if isinstance(x, ir.Assign | ir.IncDec):
            targets = [x.target]
        elif isinstance(x, ir.Call):
            targets = [
                a
                for p, a in zip(x.function.params, x.args, strict=False)
                if p.direction is not ir.Direction.IN
            ]
        for t in targets:
            v = _root(t)
            if v is not None and v not in out:
                out.append(v)
    return out
