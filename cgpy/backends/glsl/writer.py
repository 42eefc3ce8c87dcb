"""The GLSL backend: ``emit(program, target)`` turns one checked Cg entry point into a vertex
or fragment shader in one GLSL dialect (``targets``: GLSL 330 core for moderngl by default) and
returns it with its ``Reflection``, the name and location of each interface leaf (the contract
is in ``interface``; matrix storage in ``types``).  The IR is not changed.

Layout of the output: structs, uniforms, inputs and outputs, globals, helper functions, every
user function (the Cg entry among them, as an ordinary function whose uniform parameters are
read from the uniforms directly), then ``void main()``, which fills globals, builds the entry's
varying arguments, calls it and stores its outputs.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

from cgpy.backends.glsl import intrinsics as I
from cgpy.backends.glsl.analysis import bare, forget_texts, normalize_target
from cgpy.backends.glsl.context import Context, unsupported
from cgpy.backends.glsl.expr import ExprWriter
from cgpy.backends.glsl.geometry import emit_lines, layout_lines
from cgpy.backends.glsl.helpers import GlslBackendError, Helpers, defined_functions
from cgpy.backends.glsl.interface import Interface, InterfaceBuilder
from cgpy.backends.glsl.names import Namer
from cgpy.backends.glsl.reflection import GlslOutput, Reflection
from cgpy.backends.glsl.targets import Target, get_target
from cgpy.backends.glsl.types import GlslTypes, is_sampler_value
from cgpy.ir import nodes as N
from cgpy.ir.nodes import Access
from cgpy.ir.types import BOOL, VOID, ArrayType, SamplerType, StructType, Type
from cgpy.ir.walk import tagged

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Any, cast
else:

    def cast(_type: object, value: object) -> object:
        """``typing.cast`` (the value itself), without importing typing."""
        return value


INDENT = "    "
#: statement depth past which lines are not indented further (keeps the output linear in size)
MAX_INDENT = 32

__all__ = ["GlslBackendError", "GlslOutput", "Reflection", "emit", "STMT_HANDLERS"]


def emit(
    program: N.Program, target: str | Target | None = None, standalone: bool = True
) -> GlslOutput:
    """GLSL source for ``program`` in ``target`` (a name or a ``Target``; None: ``glsl``) and
    its reflection.  Raises ``CgError`` (E2901) where the target cannot express the program.

    ``standalone`` False writes a stage for a file of two (``combined``): no ``#version`` line,
    and a target with ``host_blocks`` leaves its host's blocks and samplers to the file."""
    forget_texts()
    return ProgramWriter(program, get_target(target), standalone).write()


# ----------------------------------------------------------------------------- IR walking


def root_var(e: N.Expr) -> N.Variable | None:
    e = normalize_target(e)
    while isinstance(e, (N.Member, N.Index, N.Swizzle, N.MatrixSwizzle)):
        e = e.base
    return e.var if isinstance(e, N.VarRef) else None


def access_path(e: N.Expr) -> tuple[N.Variable, tuple[N.Access, ...]] | None:
    """The variable and constant struct path a sampler expression reads (``m.maps[2]`` →
    ``(m, (.maps,))``: indices into sampler arrays stay inside the leaf)."""
    path: list[N.Access] = []
    while isinstance(e, (N.Member, N.Index)):
        if isinstance(e, N.Member):
            path.append(N.Access(member=e.field))
        elif isinstance(e.type, StructType) or isinstance(e.type, ArrayType):
            if not isinstance(e.index, N.Constant):
                return None
            path.append(N.Access(index=int(e.index.value)))
        e = e.base
    if not isinstance(e, N.VarRef):
        return None
    return e.var, tuple(reversed(path))


#: what ``ProgramWriter.scan`` does with a node: nothing (0), or one of these
_REF, _DECL, _WRITE, _CALL, _INTRINSIC = 1, 2, 3, 4, 5
#: node class -> its kind for the scan (found once per class, with the isinstance tests the
#: scan made per node)
_SCAN_KIND: dict[type, int] = {}


def _scan_kind(cls: type) -> int:
    if issubclass(cls, N.VarDecl):
        kind = _DECL
    elif issubclass(cls, N.VarRef):
        kind = _REF
    elif issubclass(cls, (N.Assign, N.IncDec)):
        kind = _WRITE
    elif issubclass(cls, N.Call):
        kind = _CALL
    elif issubclass(cls, N.IntrinsicCall):
        kind = _INTRINSIC
    else:
        kind = 0
    _SCAN_KIND[cls] = kind
    return kind


def struct_deps(t: Type, seen: dict[StructType, None]) -> None:
    """Add the structs ``t`` needs to ``seen``, each after the ones its fields need.  A struct
    already there is not entered again (its dependencies are there before it), which keeps a
    chain of nested struct types linear."""
    while isinstance(t, ArrayType):
        t = t.element
    if isinstance(t, StructType) and t not in seen:
        for f in t.fields:
            struct_deps(f.type, seen)
        seen.setdefault(t, None)


# ----------------------------------------------------------------------------- statements


class StmtWriter:
    def __init__(self, ctx: Context, exprs: ExprWriter, local_names: Namer) -> None:
        self.ctx = ctx
        self.exprs = exprs
        self.names = local_names
        #: a geometry program's output store (``InterfaceBuilder.sink``); None elsewhere
        self.sink: Callable[[str, str, Type], str] | None = None

    def lines(self, s: N.Stmt, depth: int) -> list[str]:
        # past MAX_INDENT levels the lines are no further indented: 1,000 nested blocks would
        # otherwise be 2 MB of spaces (the output quadratic in the depth)
        depth = min(depth, MAX_INDENT)
        method = STMT_HANDLERS.get(type(s))
        if method is None:
            raise GlslBackendError(f"GLSL backend has no handler for IR node {type(s).__name__}")
        result: list[str] = getattr(self, method)(s, depth)
        return result

    def body(self, s: N.Stmt, depth: int) -> list[str]:
        """Lines of a statement used as a loop or if body, always braced."""
        stmts = s.body if isinstance(s, N.Block) else [s]
        out = [INDENT * depth + "{"]
        for inner in stmts:
            out.extend(self.lines(inner, depth + 1))
        out.append(INDENT * depth + "}")
        return out

    def expr_text(self, e: N.Expr) -> str:
        """An expression as a statement or for-clause: outer parentheses dropped."""
        return bare(self.exprs.expr(e))

    def cond(self, e: N.Expr) -> str:
        text = self.expr_text(e)
        if e.type is not BOOL and e.type != BOOL:  # (one shared bool type: mostly that)
            text = f"bool({text})"
        return text

    def block(self, s: N.Block, depth: int) -> list[str]:
        return self.body(s, depth)

    def var_decl_text(self, s: N.VarDecl) -> str:
        var = s.var
        if is_sampler_value(var.type):  # sema's sampler resolution leaves none
            raise unsupported(f"local variable {var.name} holding a sampler", s.span)
        init = self.expr_text(s.init) if s.init is not None else self.ctx.types.zero(var.type)
        name = self.names.user(var.unique_name)
        self.ctx.locals[var.id] = name
        return f"{self.ctx.types.decl(var.type, name)} = {init}"

    def var_decl(self, s: N.VarDecl, depth: int) -> list[str]:
        return [INDENT * depth + self.var_decl_text(s) + ";"]

    def expr_stmt(self, s: N.ExprStmt, depth: int) -> list[str]:
        return [INDENT * depth + self.expr_text(s.expr) + ";"]

    def if_(self, s: N.If, depth: int) -> list[str]:
        out = [INDENT * depth + f"if ({self.cond(s.cond)})"]
        out.extend(self.body(s.then, depth))
        other = s.otherwise
        while other is not None:
            if isinstance(other, N.Block) and len(other.body) == 1:
                other = other.body[0] if isinstance(other.body[0], N.If) else other
            if isinstance(other, N.If):
                # an else-if chain is written flat, as it was most likely written: nested, a
                # 1,000-link chain would be 1,000 levels deep
                out.append(INDENT * depth + f"else if ({self.cond(other.cond)})")
                out.extend(self.body(other.then, depth))
                other = other.otherwise
            else:
                out.append(INDENT * depth + "else")
                out.extend(self.body(other, depth))
                other = None
        return out

    def for_(self, s: N.For, depth: int) -> list[str]:
        inline = len(s.init) <= 1 and all(isinstance(i, (N.VarDecl, N.ExprStmt)) for i in s.init)
        out: list[str] = []
        inner = depth
        init_text = ""
        if inline and s.init:
            first = s.init[0]
            if isinstance(first, N.VarDecl):
                init_text = self.var_decl_text(first)
            else:
                assert isinstance(first, N.ExprStmt)
                init_text = self.expr_text(first.expr)
        elif s.init:
            out.append(INDENT * depth + "{")
            inner = depth + 1
            for i in s.init:
                out.extend(self.lines(i, inner))
        cond = self.cond(s.cond) if s.cond is not None else ""
        steps = ", ".join(self.expr_text(x) for x in s.step)
        out.append(INDENT * inner + f"for ({init_text}; {cond}; {steps})")
        out.extend(self.body(s.body, inner))
        if inner != depth:
            out.append(INDENT * depth + "}")
        return out

    def while_(self, s: N.While, depth: int) -> list[str]:
        return [INDENT * depth + f"while ({self.cond(s.cond)})", *self.body(s.body, depth)]

    def do_while(self, s: N.DoWhile, depth: int) -> list[str]:
        # Not GLSL's do-while: Mesa llvmpipe (22.3) lets lanes that leave a do-while early
        # see later iterations' writes when the exit varies per lane; a loop whose test is
        # at the top runs correctly, and `continue` still goes to the test
        first = f"cg_first{depth}"
        head = f"for (bool {first} = true; {first} || ({self.cond(s.cond)}); {first} = false)"
        return [INDENT * depth + head, *self.body(s.body, depth)]

    def break_(self, s: N.Break, depth: int) -> list[str]:
        return [INDENT * depth + "break;"]

    def continue_(self, s: N.Continue, depth: int) -> list[str]:
        return [INDENT * depth + "continue;"]

    def return_(self, s: N.Return, depth: int) -> list[str]:
        if s.value is None:
            return [INDENT * depth + "return;"]
        return [INDENT * depth + f"return {self.expr_text(s.value)};"]

    def emit_vertex(self, s: N.EmitVertex | N.RestartStrip, depth: int) -> list[str]:
        if self.sink is None:
            raise unsupported("emitVertex outside a geometry program", s.span)
        return [INDENT * depth + line for line in emit_lines(self.exprs.expr, self.sink, s)]

    def discard(self, s: N.Discard, depth: int) -> list[str]:
        if self.ctx.stage is not N.Stage.FRAGMENT:
            raise unsupported("discard outside a fragment program", s.span)
        return [INDENT * depth + "discard;"]


#: IR statement class → StmtWriter method
STMT_HANDLERS: dict[type, str] = {
    N.Block: "block",
    N.VarDecl: "var_decl",
    N.ExprStmt: "expr_stmt",
    N.If: "if_",
    N.For: "for_",
    N.While: "while_",
    N.DoWhile: "do_while",
    N.Break: "break_",
    N.Continue: "continue_",
    N.Return: "return_",
    N.Discard: "discard",
    N.EmitVertex: "emit_vertex",
    N.RestartStrip: "emit_vertex",
}


# ----------------------------------------------------------------------------- the program


class ProgramWriter:
    def __init__(self, program: N.Program, target: Target, standalone: bool = True) -> None:
        self.program = program
        self.target = target
        self.standalone = standalone
        namer = Namer(reserved=target.reserved)
        types = GlslTypes(namer)
        self.ctx = Context(
            program.stage, namer, types, Helpers(namer), target=target, fields=types.fields
        )
        self.exprs = ExprWriter(self.ctx)
        self.referenced: set[int] = set()
        #: (overload id, argument texts) of the calls whose helper names are reserved
        self.reserved_for: dict[tuple[object, ...], object] = {}

    def scan(self) -> list[StructType]:
        """Find written and referenced variables, intrinsic helper names and every struct."""
        structs: dict[StructType, None] = {}
        for t in self.program.structs:
            struct_deps(t, structs)
        # the nodes this scan looks at, in walk order, with what each is (one walk, one class
        # lookup per node: the walk meets every node of the program)
        trees = self._scanned_trees(structs)
        nodes: list[tuple[int, Any]] = tagged(trees, _SCAN_KIND, _scan_kind)
        calls = [cast(N.Call, node) for kind, node in nodes if kind == _CALL]
        lookups = [cast(N.IntrinsicCall, node) for kind, node in nodes if kind == _INTRINSIC]
        self.find_shadow_samplers(calls, lookups)
        referenced, written = self.referenced, self.ctx.written
        for kind, node in nodes:
            if kind == _REF:
                referenced.add(node.var.id)
            elif kind == _DECL:
                struct_deps(node.var.type, structs)
            elif kind == _WRITE:
                v = root_var(node.target)
                if v is not None:
                    written.add(v.id)
            else:
                self.scan_out_args(node)
        return list(structs)

    def _scanned_trees(self, structs: dict[StructType, None]) -> Iterator[N.Stmt | N.Expr]:
        """The function bodies and global initialisers, in program order, with the structs of
        the signatures and globals put in ``structs`` on the way."""
        for fn in self.program.functions:
            for p in fn.params:
                struct_deps(p.var.type, structs)
            struct_deps(fn.return_type, structs)
            if fn.body is not None:
                yield fn.body
        for g in self.program.globals:
            struct_deps(g.var.type, structs)
            if g.init is not None:
                yield g.init

    def find_shadow_samplers(self, calls: list[N.Call], lookups: list[N.IntrinsicCall]) -> None:
        """Samplers that depth-compare lookups read must be ``*Shadow`` in GLSL; a sampler
        parameter of a user function passes that on to its callers' arguments.  A sampler
        read by both kinds of lookup has no GLSL type (cgc's glslf: C6504; arbfp1 takes it)."""
        params: dict[int, tuple[N.Function, int]] = {}
        for fn in self.program.functions:
            for k, p in enumerate(fn.params):
                params[p.var.id] = (fn, k)

        def reached(lookups: list[N.IntrinsicCall]) -> dict[tuple[int, tuple[Access, ...]], str]:
            """The samplers these lookups read, through the calls that pass them, by name."""
            todo = [a for n in lookups for a in n.args if isinstance(a.type, SamplerType)]
            found_at: dict[tuple[int, tuple[Access, ...]], str] = {}
            while todo:
                found = access_path(todo.pop())
                if found is None or (found[0].id, found[1]) in found_at:
                    continue
                var, path = found
                found_at[(var.id, path)] = var.name
                if var.id in params and params[var.id][0] is not self.program.entry:
                    fn, k = params[var.id]
                    todo.extend(c.args[k] for c in calls if c.function is fn)
            return found_at

        compares = [n for n in lookups if I.find_overload(n).shadow]
        shadow = reached(compares)
        self.ctx.shadow.update(shadow)
        if not shadow:
            return
        plain = [n for n in lookups if not I.find_overload(n).shadow]
        both = shadow.keys() & reached(plain).keys()
        if both:
            key = min(both)

            def reads(n: N.IntrinsicCall) -> bool:
                return any(
                    (f[0].id, f[1]) == key
                    for a in n.args
                    if isinstance(a.type, SamplerType) and (f := access_path(a)) is not None
                )

            at = next((n for n in compares if reads(n)), compares[0])
            raise unsupported(
                f"sampler '{shadow[key]}' is read by a depth-compare lookup (a coordinate "
                "with the reference depth) and by a regular lookup; GLSL needs a *Shadow "
                "sampler for one and a plain sampler for the other (cgc's glslf: C6504)",
                at.span,
                self.target,
            )

    def scan_out_args(self, node: N.Call | N.IntrinsicCall) -> None:
        if isinstance(node, N.Call):
            outs = [
                i for i, p in enumerate(node.function.params) if p.direction is not N.Direction.IN
            ]
        else:
            ov = I.find_overload(node)
            outs = sorted(ov.out_params)
            # reserve the table's helper names before any user name is given out (once per
            # overload and argument texts: the names are the same for each such call)
            stand_ins = I.probe_args(self.exprs, node, "cg_ph{}_")
            key = (id(ov), *stand_ins)
            if key not in self.reserved_for:
                self.reserved_for[key] = ov
                for text in I.helper_texts(ov, stand_ins, self.target).values():
                    for name in defined_functions(text):
                        self.ctx.namer.reserve(name)
        for i in outs:
            v = root_var(node.args[i])
            if v is not None:
                self.ctx.written.add(v.id)

    def write(self) -> GlslOutput:
        program, ctx = self.program, self.ctx
        if program.stage not in self.target.stages:
            raise unsupported(
                f"{program.stage.value} programs ({self.target.title} has no such stage)",
                program.entry.span,
                self.target,
            )
        structs = self.scan()
        builder = InterfaceBuilder(ctx, program, self.referenced)
        self.builder = builder
        uniform_ids = builder.name_uniforms()
        for t in structs:  # declared in the program's order (each after what it uses)
            ctx.types.struct_name(t)
        builder.declare_uniforms()
        if self.target.host_blocks and self.standalone:
            builder.declare_host_blocks()
        plain_globals = [g for g in program.globals if g.var.id not in uniform_ids]
        for g in plain_globals:
            ctx.globals[g.var.id] = ctx.namer.user(g.var.unique_name)
        for fn in program.functions:
            if fn.body is not None:
                ctx.functions[fn] = ctx.namer.user(fn.unique_name)
        builder.plan_varyings(uniform_ids)
        iface = builder.out

        functions = [self.function(fn, uniform_ids) for fn in program.functions if fn.body]
        main = self.main(iface, plain_globals)
        if ctx.pending:  # call wrappers made while writing main
            main = "\n\n".join([*ctx.pending, main])
            ctx.pending.clear()
        globals_ = [f"{ctx.types.decl(g.var.type, ctx.globals[g.var.id])};" for g in plain_globals]

        sections = [
            "\n".join(
                [
                    *([self.target.version_for(program.stage)] if self.standalone else []),
                    *(f"#extension {x} : enable" for x in ctx.extensions),
                    *self.target.preamble,
                    *layout_lines(program),
                ]
            ),
            "\n\n".join(ctx.types.declarations),
            "\n".join(iface.uniforms),
            "\n".join(iface.inputs),
            "\n".join(iface.outputs),
            "\n".join(iface.globals + globals_),
            ctx.helpers.render().rstrip(),
            "\n\n".join(functions),
            main,
        ]
        text = "\n\n".join(s for s in sections if s) + "\n"
        slots = builder.slots
        reflection = Reflection(
            self.target.name,
            {v: slots[v] for v in program.interface if v in slots},
            host=dict(builder.host_uniforms),
        )
        return GlslOutput(text, reflection)

    def function(self, fn: N.Function, uniform_ids: set[int]) -> str:
        ctx = self.ctx
        ctx.locals = {}
        names = Namer(ctx.namer)
        params = []
        is_entry = fn is self.program.entry
        for p in fn.params:
            if is_entry and p.var.id in uniform_ids:
                continue
            name = names.user(p.var.unique_name)
            ctx.locals[p.var.id] = name
            qual = "" if p.direction is N.Direction.IN else p.direction.value + " "
            if is_entry and p.direction is N.Direction.OUT:
                qual = "inout "  # main passes zeros: unwritten components come out as 0
            shadow = (p.var.id, ()) in ctx.shadow
            params.append(qual + ctx.types.decl(p.var.type, name, shadow))
        writer = StmtWriter(ctx, self.exprs, names)
        if self.program.stage is N.Stage.GEOMETRY:
            writer.sink = self.builder.sink
        assert fn.body is not None
        body = writer.body(fn.body, 0)
        head = f"{ctx.types.name(fn.return_type)} {ctx.functions[fn]}({', '.join(params)})"
        text = "\n".join([head, *body])
        if ctx.pending:
            text = "\n\n".join([*ctx.pending, text])
            ctx.pending.clear()
        return text

    def main(self, iface: Interface, plain_globals: list[N.GlobalVar]) -> str:
        ctx, entry = self.ctx, self.program.entry
        ctx.locals = {}
        lines: list[str] = [*iface.uniform_copies, *iface.global_inputs]
        for g in plain_globals:
            value = bare(self.exprs.expr(g.init)) if g.init else ctx.types.zero(g.var.type)
            lines.append(f"{ctx.globals[g.var.id]} = {value};")
        args = []
        for p in entry.params:
            local = iface.param_locals.get(p.var.id)
            if local is None:
                continue
            lines.append(f"{ctx.types.decl(p.var.type, local)} = {ctx.types.zero(p.var.type)};")
            args.append(local)
        lines.extend(iface.param_inputs)
        call = f"{ctx.functions[entry]}({', '.join(args)})"
        if entry.return_type == VOID:
            lines.append(call + ";")
        else:
            ctx.namer.reserve("cg_ret")
            lines.append(f"{ctx.types.decl(entry.return_type, 'cg_ret')} = {call};")
        lines.extend(iface.output_writes)
        if ctx.target.flip_y and self.program.stage is N.Stage.VERTEX:
            # after every store to it: the window's y goes down (Mesa's window viewport)
            lines.append("gl_Position.y = -gl_Position.y;")
        return "void main()\n{\n" + "\n".join(INDENT + line for line in lines) + "\n}"
