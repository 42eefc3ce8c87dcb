"""The entry point: which function, which stage, what it reaches, and its interface.

The interface flattens the entry's parameters, its return value and the global uniforms it uses
into leaves (``InterfaceVar``): each uniform leaf with its Cg name as reflection shows it
(``lights[0].color``), each varying with its semantic.  The stage rules are checked here: a
vertex program should write POSITION and a fragment program COLOR or DEPTH (warnings: glslv and
glslf accept programs that do not), every varying has a semantic valid for its stage and
direction (or gets a free one, as cgc gives it), and stage-only features stay in their stage.
"""

from __future__ import annotations

import functools

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import Span
from cgpy.ir import binding
from cgpy.ir import nodes as ir
from cgpy.ir.types import (
    ArrayType,
    MatrixType,
    SamplerType,
    StructField,
    StructType,
    Type,
    VoidType,
    component_count,
    holds_sampler,
)
from cgpy.ir.walk import walk
from cgpy.sema import interfaces
from cgpy.sema.checker import Checker
from cgpy.sema.constant import fold
from cgpy.sema.limits import MAX_UNIFORM_LEAVES
from cgpy.sema.primitives import PER_PRIMITIVE, PRIMITIVE_STAGES, primitives_of, tag_stage
from cgpy.sema.samplers import Facts, function_facts, resolve_samplers
from cgpy.sema.stage_interface import output_limit, stage_interface
from cgpy.sema.unsized import size_unsized


def build_program(
    checker: Checker, entry: str, stage: ir.Stage | None, diags: DiagnosticBag, source_name: str
) -> ir.Program | None:
    fn = _find_entry(checker, entry, stage, diags)
    if fn is None:
        return None
    declared_uniforms = [p.var.name for p in fn.params if p.uniform]
    if checker.objects.interfaces:
        interfaces.drop_unbound(fn)
    order = _reachable(checker, fn, diags)
    if order is None:
        return None
    for p in fn.params:
        if isinstance(p.var.type, ArrayType) and p.var.type.size == 0:
            diags.error(
                "E1302", f"the entry's parameter '{p.var.name}' needs a size", p.var.span,
                "only a function that the entry calls may take an unsized array (cgc: C1308)",
            )  # fmt: skip
            return None
    order = size_unsized(order, fn)
    _uniform_outputs(fn, diags)
    _samplers_are_uniform(fn)
    if isinstance(fn.return_type, StructType) and fn.return_semantic:
        # cgc ignores a semantic on a function that returns a struct: the members' own
        # semantics bind (phosphorlut-pass1's `output main_fragment(...) : COLOR`)
        fn.return_semantic = None
    stage = _stage(fn, stage, diags)
    if stage is None:
        return None
    prims = None
    if stage in PRIMITIVE_STAGES:
        prims = primitives_of(fn, stage, order, diags)
        if prims is None:
            return None
    _stage_rules(checker, fn, order, stage, diags)
    # one walk of each body finds both the globals it names and what the sampler analysis
    # asks (each walked every body of the program on its own)
    facts = function_facts(order)
    used_globals = _used_globals(checker, order, facts)
    if checker.objects.interfaces:
        interfaces.unresolved(checker, order, used_globals)
    bindings = (
        interfaces.reflected(checker, declared_uniforms, order, used_globals)
        if checker.objects.interfaces
        else []
    )
    interface = _interface(fn, used_globals, stage, diags, checker.attrib_arrays)
    if prims is not None:
        interface = stage_interface(fn, order, interface, stage, diags)
        if stage is ir.Stage.GEOMETRY:
            prims = output_limit(prims, interface)
    if stage is ir.Stage.FRAGMENT:
        _invisible_reads(fn, interface, diags)
    if diags.has_errors:
        return None
    program = ir.Program(
        stage=stage,
        entry=fn,
        functions=order,
        structs=[s for s in checker.structs],
        globals=used_globals,
        interface=interface,
        source_name=source_name,
        primitives=prims,
        interface_bindings=bindings,
    )
    # (with interfaces, binding them may have changed the bodies since: walk them again)
    return resolve_samplers(program, diags, None if checker.objects.interfaces else facts)


def _find_entry(
    checker: Checker, entry: str, stage: ir.Stage | None, diags: DiagnosticBag
) -> ir.Function | None:
    candidates = [f for f in checker.functions.get(entry, []) if f in checker.bodies]
    if len(candidates) > 1:
        # one file may define `main` for each stage, told apart by their profile words
        # (tess_simple.cg: `gp5tcp PATCH_4 void main(...)` and `gp5tep QUADS PATCH_4 ...`)
        tagged = [f for f in candidates if stage is not None and tag_stage(f.tags) is stage]
        if len(tagged) == 1:
            candidates = tagged
    if not candidates:
        defined = sorted(
            f.name for fs in checker.functions.values() for f in fs if f in checker.bodies
        )
        diags.error(
            "E2001",
            f"no entry function named '{entry}'",
            None,
            f"functions defined: {', '.join(defined) or 'none'}; choose one with --entry",
        )
        return None
    if len(candidates) > 1:
        diags.error(
            "E2002",
            f"the entry '{entry}' is overloaded; cgc needs one definition",
            candidates[1].span,
        )
        return None
    return candidates[0]


def _reachable(
    checker: Checker, entry: ir.Function, diags: DiagnosticBag
) -> list[ir.Function] | None:
    order: list[ir.Function] = []
    state: dict[ir.Function, int] = {}

    def visit(fn: ir.Function, span: Span | None) -> bool:
        s = state.get(fn)
        if s == 2:
            return True
        if s == 1:
            diags.error("E2003", f"'{fn.name}' calls itself: Cg does not allow recursion", span)
            return False
        if fn not in checker.bodies:
            diags.error("E2004", f"'{fn.name}' is declared but never defined", span)
            return False
        state[fn] = 1
        for callee, call_span in checker.calls.get(fn, []):
            if not visit(callee, call_span):
                return False
        state[fn] = 2
        order.append(fn)
        return True

    return order if visit(entry, entry.span) else None


def _uniform_outputs(fn: ir.Function, diags: DiagnosticBag) -> None:
    """An entry's uniform parameter is an input (cgc C5110; a helper's may be ``out``)."""
    for p in fn.params:
        if p.uniform and p.direction is not ir.Direction.IN:
            diags.error(
                "E2020",
                f"the uniform parameter '{p.var.name}' cannot be an output (cgc C5110)",
                p.var.span,
            )


def _samplers_are_uniform(fn: ir.Function) -> None:
    """cgc takes an entry's sampler parameter for a uniform whatever its qualifier says, and so
    a struct parameter whose every member is a sampler or declared ``uniform``; ``out`` and
    ``inout`` stay wrong (they fail as varyings, like C5110).  A struct parameter with other
    members stays varying: those members are varyings, its samplers and ``uniform`` members
    uniforms (``_member_is_uniform``)."""
    for p in fn.params:
        if not p.uniform and p.direction is ir.Direction.IN and _all_uniform(p.var.type):
            p.uniform = True
        elif (
            not p.uniform
            and p.direction is ir.Direction.IN
            and (p.semantic or isinstance(p.var.type, ArrayType))
            and holds_sampler(p.var.type)
        ):
            # cgc spreads a struct parameter's semantic over its varying members (``orig ORIG
            # : TEXCOORD2`` gives TEX2, TEX3, ...: hqx's pass 2), which cgpy does not do yet,
            # nor varying arrays of structs; such a parameter stays wholly uniform, as it was
            p.uniform = True


def _all_uniform(t: Type) -> bool:
    """Whether every leaf of a varying parameter of type ``t`` is a uniform."""
    while isinstance(t, ArrayType):
        t = t.element
    if isinstance(t, StructType):
        return bool(t.fields) and all(f.uniform or _all_uniform(f.type) for f in t.fields)
    return isinstance(t, SamplerType)


def _member_is_uniform(f: StructField) -> bool:
    """A member of a varying struct parameter that cgc makes a uniform all the same: one
    declared ``uniform``, a sampler, or a struct of such (``#var sampler2D PREV.texture``,
    ``#var float2 ORIG.texture_size : : c[5]`` beside ``ORIG.tex_coord : $vin.ATTR1``)."""
    return f.uniform or _all_uniform(f.type)


def _leaf_bindings(fn: ir.Function) -> tuple[set[str], set[str]]:
    """Canonical semantics of the entry's varying inputs and of its outputs."""
    ins: set[str] = set()
    outs: set[str] = set()
    for p in fn.params:
        if p.uniform:
            continue
        sems = _semantics_of(p.var.type, p.semantic)
        if p.direction in (ir.Direction.IN, ir.Direction.INOUT):
            ins |= sems
        if p.direction in (ir.Direction.OUT, ir.Direction.INOUT):
            outs |= sems
    outs |= _semantics_of(fn.return_type, fn.return_semantic)
    return ins, outs


def _semantics_of(t: Type, semantic: str | None) -> set[str]:
    if isinstance(t, StructType):
        # a struct's own semantic is its members' where they have none (cgc)
        out: set[str] = set()
        for f in t.fields:
            if not f.uniform:
                out |= _semantics_of(f.type, f.semantic or semantic)
        return out
    if semantic:
        return {binding.canonical(semantic)}
    return set()


def _has_unbound_output(fn: ir.Function) -> bool:
    """Whether some output leaf of ``fn`` has no semantic (cgc binds it to a free slot)."""

    def unbound(t: Type, semantic: str | None) -> bool:
        if semantic:
            return False
        if isinstance(t, StructType):
            return any(unbound(f.type, f.semantic) for f in t.fields)
        return not isinstance(t, (VoidType, SamplerType, ArrayType))

    outs = [p for p in fn.params if not p.uniform and p.direction is not ir.Direction.IN]
    return unbound(fn.return_type, fn.return_semantic) or any(
        unbound(p.var.type, p.semantic) for p in outs
    )


def _stage(fn: ir.Function, stage: ir.Stage | None, diags: DiagnosticBag) -> ir.Stage | None:
    if stage is not None:
        return stage
    tagged = tag_stage(fn.tags)
    if tagged is not None:
        return tagged
    ins, outs = _leaf_bindings(fn)
    if "POSITION" in outs:
        return ir.Stage.VERTEX
    if outs & {"COLOR0", "COLOR1", "COLOR2", "COLOR3", "DEPTH"}:
        return ir.Stage.FRAGMENT
    if ins & {"WPOS", "FACE"}:
        return ir.Stage.FRAGMENT
    if ins & {"NORMAL", "TANGENT", "BINORMAL", "BLENDWEIGHT"} or any(
        s.startswith("ATTR") for s in ins
    ):
        return ir.Stage.VERTEX
    diags.error(
        "E2005",
        f"cannot tell whether '{fn.name}' is a vertex or a fragment program",
        fn.span,
        "its outputs name neither POSITION nor COLOR/DEPTH; pass --stage vertex|fragment "
        "(a geometry program names its primitive: 'TRIANGLE void main(...)')",
    )
    return None


def _stage_rules(
    checker: Checker,
    entry: ir.Function,
    order: list[ir.Function],
    stage: ir.Stage,
    diags: DiagnosticBag,
) -> None:
    # glslv and glslf accept these programs (arbvp1 rejects the first, C6014): warnings
    _, outs = _leaf_bindings(entry)
    if stage in PRIMITIVE_STAGES:
        pass  # geometry programs output through emitVertex; sema.primitives checks the rest
    elif stage is ir.Stage.VERTEX and "POSITION" not in outs:
        diags.warning(
            "W2006",
            f"vertex program '{entry.name}' never writes a POSITION output",
            entry.span,
            "declare an output with the POSITION semantic (out float4 p : POSITION)",
        )
    if (
        stage is ir.Stage.FRAGMENT
        and not outs & {"COLOR0", "COLOR1", "COLOR2", "COLOR3", "DEPTH"}
        and not _has_unbound_output(entry)  # it will take COLOR0 (_assign_free_slots)
    ):
        diags.warning(
            "W2007", f"fragment program '{entry.name}' writes neither COLOR nor DEPTH", entry.span
        )
    for fn in order:
        if stage is not ir.Stage.GEOMETRY:
            for span in checker.emissions.get(fn, []):
                diags.error(
                    "E2101",
                    f"emitVertex and restartStrip are only allowed in geometry programs, not in "
                    f"{stage.value} programs (cgc C3004)",
                    span,
                )
        if stage is not ir.Stage.FRAGMENT:
            for span in checker.discards.get(fn, []):
                diags.error("E2008", "'discard' is only allowed in fragment programs", span)
        for ov, span in checker.intrinsic_uses.get(fn, []):
            name, info = ov.name, ov.entry  # the entry of the overload sema chose
            if stage not in info.stages:
                diags.error("E2009", f"'{name}' is not available in {stage.value} programs", span)


def _used_globals(
    checker: Checker, order: list[ir.Function], facts: dict[ir.Function, Facts]
) -> list[ir.GlobalVar]:
    named: set[int] = set()  # the ids of the variables the bodies name
    for fn in order:
        assert fn.body is not None
        named |= facts[fn].refs
    # (the checker's globals are its GLOBAL and UNIFORM variables)
    used: set[ir.Variable] = {g.var for g in checker.globals if g.var.id in named}
    # initialisers of used globals may use further globals
    changed = True
    while changed:
        changed = False
        for g in checker.globals:
            if g.var in used and g.init is not None:
                for n in walk(g.init):
                    if isinstance(n, ir.VarRef) and n.var not in used:
                        used.add(n.var)
                        changed = True
    return [g for g in checker.globals if g.var in used]


# ----------------------------------------------------------------------------- the interface


def _interface(
    fn: ir.Function,
    globals_: list[ir.GlobalVar],
    stage: ir.Stage,
    diags: DiagnosticBag,
    attrib_arrays: set[ir.Variable] | None = None,
) -> list[ir.InterfaceVar]:
    leaves: list[ir.InterfaceVar] = []
    budget = [MAX_UNIFORM_LEAVES]
    for p in fn.params:
        if (
            p.uniform
            and p.semantic
            and isinstance(p.var.type, StructType)
            and p.semantic.upper().startswith("BUFFER")
        ):
            diags.error(
                "E2015",
                f"BUFFER semantic not allowed on struct variable '{p.var.name}'; "
                "use a uniform block instead (cgc C6512)",
                p.var.span,
            )
            continue
        if p.uniform:
            if _within_budget(p.var, budget, diags):
                _uniform_leaves(
                    p.var.name, p.var.type, p.semantic, p.var, (), p.default, leaves, p.var.span
                )
            continue
        dirs = {
            ir.Direction.IN: [ir.Direction.IN],
            ir.Direction.OUT: [ir.Direction.OUT],
            ir.Direction.INOUT: [ir.Direction.IN, ir.Direction.OUT],
        }[p.direction]
        for d in dirs:
            _varying_leaves(
                p.var.name, p.var.type, p.semantic, p.var, (), d, stage, leaves, diags, p.var.span,
                attrib_array=attrib_arrays is not None and p.var in attrib_arrays,
            )  # fmt: skip
    if not isinstance(fn.return_type, VoidType):
        _varying_leaves(
            "return",
            fn.return_type,
            fn.return_semantic,
            None,
            (),
            ir.Direction.OUT,
            stage,
            leaves,
            diags,
            fn.span,
        )
    for g in globals_:
        if g.var.storage is ir.Storage.UNIFORM and _within_budget(g.var, budget, diags):
            _uniform_leaves(
                g.var.name, g.var.type, g.semantic, g.var, (), g.init, leaves, g.var.span
            )
    _assign_free_slots(fn, leaves, stage, diags)
    _check_slots(leaves, stage, diags)
    # two inputs may read one semantic (cgc's profiles all take it); two outputs may not
    # (arbvp1 and arbfp1 reject it; glslv/glslf let the last write win)
    seen: dict[tuple[str, ir.Direction, int], ir.InterfaceVar] = {}
    for leaf in leaves:
        outgoing = leaf.direction is ir.Direction.OUT
        if leaf.variability is ir.Variability.VARYING and leaf.binding and outgoing:
            key = (leaf.binding, leaf.direction, leaf.component)
            if key in seen:
                diags.error(
                    "E2011",
                    f"'{leaf.cg_name}' and '{seen[key].cg_name}' both use semantic {leaf.binding}",
                    leaf.span,
                )
            seen[key] = leaf
    return leaves


#: the slots cgc gives varyings declared without a semantic: (family, count) by stage/direction
_FREE_SLOTS = {
    (ir.Stage.VERTEX, ir.Direction.IN): ("ATTR", 16),
    (ir.Stage.VERTEX, ir.Direction.OUT): ("TEXCOORD", 8),
    (ir.Stage.FRAGMENT, ir.Direction.IN): ("TEXCOORD", 8),
    (ir.Stage.FRAGMENT, ir.Direction.OUT): ("COLOR", 4),
    (ir.Stage.GEOMETRY, ir.Direction.IN): ("TEXCOORD", 8),
    (ir.Stage.GEOMETRY, ir.Direction.OUT): ("TEXCOORD", 8),
    (ir.Stage.TESS_CONTROL, ir.Direction.IN): ("TEXCOORD", 8),
    (ir.Stage.TESS_CONTROL, ir.Direction.OUT): ("TEXCOORD", 8),
    (ir.Stage.TESS_EVAL, ir.Direction.IN): ("TEXCOORD", 8),
    (ir.Stage.TESS_EVAL, ir.Direction.OUT): ("TEXCOORD", 8),
}


#: where cgc's arbvp1 and arbfp1 pack a varying without a semantic into a register another
#: varying holds part of, when no register is free (issue 12: xbr-lv2-small-details)
_PACKED = {(ir.Stage.VERTEX, ir.Direction.OUT), (ir.Stage.FRAGMENT, ir.Direction.IN)}


def _assign_free_slots(
    fn: ir.Function, leaves: list[ir.InterfaceVar], stage: ir.Stage, diags: DiagnosticBag
) -> None:
    """Bind varyings declared without a semantic the way cgc's ARB profiles do.

    cgc (arbvp1/arbfp1) places the explicit semantics first, then gives each leaf without one,
    in declaration order, the first free register of its kind: ATTRn for vertex inputs (after
    NVIDIA's aliasing: POSITION is ATTR0, NORMAL ATTR2, ...), TEXCOORDn for vertex outputs and
    fragment inputs, COLORn for fragment outputs.  Where no register is free, a vertex output
    or fragment input (a scalar or vector) goes into the first TEXCOORD register with room
    left after the components already in it: a float after a float2 in TEX0 is TEX0.z, a
    float2 after a float3 does not fit (cgc C5041), the next float after the first TEX0.w
    (``component``).  Only what the program uses takes a register: an input the entry never
    reads gets none, and in a fragment program the explicit semantics it never reads leave
    their registers free too (cgc: ``#var float4 i.t2 : $vin.TEXCOORD2 :  : 0 : 0``), so a
    member without one may land there.  Outputs always take theirs (W2013 where none fits).
    (cgc's GLSL profiles instead leave such inputs uninitialised and drop such outputs, so
    the ARB reading is the one that carries values from stage to stage.)
    """
    for direction in (ir.Direction.IN, ir.Direction.OUT):
        group = [
            v
            for v in leaves
            if v.variability is ir.Variability.VARYING and v.direction is direction
        ]
        if all(v.semantic is not None for v in group):
            continue
        family, count = _FREE_SLOTS[(stage, direction)]
        packs = (stage, direction) in _PACKED
        reads = _read_paths(fn) if direction is ir.Direction.IN else None
        #: register number -> components in use (4: a whole register, or one of several)
        used: dict[int, int] = {}
        for v in group:
            first = _slot_number(v.binding, family) if v.binding else None
            if first is None or (packs and reads is not None and not _is_read(v, reads)):
                continue
            width = _row_width(v.type)
            for n in range(first, first + _slot_count(v.type)):
                used[n] = max(used.get(n, 0), width)
        for v in group:
            if v.semantic is not None:
                continue
            if reads is not None and not _is_read(v, reads):
                continue
            need = _slot_count(v.type)
            first = next(
                (
                    n
                    for n in range(count - need + 1)
                    if not any(used.get(k, 0) for k in range(n, n + need))
                ),
                None,
            )
            component = 0
            if first is None and packs and need == 1:
                width = _row_width(v.type)
                first = next((n for n in range(count) if used.get(n, 0) + width <= 4), None)
                component = used.get(first, 0) if first is not None else 0
            if first is None:
                # cgc's GLSL profiles accept it: an input stays uninitialised, an output is
                # dropped (arbvp1 and arbfp1 reject it, C5041); cgpy reads (0, 0, 0, 1) and
                # drops
                what = (
                    "it reads (0, 0, 0, 1)"
                    if direction is ir.Direction.IN
                    else "it is not passed on"
                )
                diags.warning(
                    "W2013",
                    f"varying '{v.cg_name}' has no semantic and no {family} slot is left for "
                    f"it: {what}",
                    v.span,
                    f"give it a semantic, e.g. ': {family}0', or make it uniform",
                )
                continue
            width = _row_width(v.type)
            for n in range(first, first + need):
                used[n] = component + width if need == 1 else 4
            v.binding = f"{family}{first}"
            v.component = component


def _row_width(t: Type) -> int:
    """The components of one register a varying of type ``t`` fills (a row of a matrix, an
    element of an array)."""
    while isinstance(t, ArrayType):
        t = t.element
    if isinstance(t, MatrixType):
        return t.cols
    return max(1, min(4, component_count(t)))


def _check_slots(leaves: list[ir.InterfaceVar], stage: ir.Stage, diags: DiagnosticBag) -> None:
    """A varying of several slots (a matrix, an array) needs a valid semantic for each one."""
    for v in leaves:
        if v.variability is not ir.Variability.VARYING or v.binding is None:
            continue
        if v.binding in binding.TESS_OUTPUTS:
            continue  # float[3] : EDGETESS is the one array of tessellation levels
        vertex_input = stage is ir.Stage.VERTEX and v.direction is ir.Direction.IN
        n = _slot_count(v.type)
        for k in range(1, n):
            s = binding.slot(v.binding, k, vertex_input)
            if s is None or not binding.is_valid(s, stage, v.direction):
                where = "input" if v.direction is ir.Direction.IN else "output"
                diags.error(
                    "E2016",
                    f"'{v.cg_name}' of type '{v.type}' takes {n} semantics from {v.binding}, "
                    f"and {v.binding} has no {_ordinal(k)} one for a {stage.value} {where} "
                    "(cgc C5102)",
                    v.span,
                )
                break


def _ordinal(k: int) -> str:
    return {1: "2nd", 2: "3rd"}.get(k, f"{k + 1}th")


def _slot_number(bind: str, family: str) -> int | None:
    if family == "ATTR":
        return binding.attribute_location(bind)
    if bind.startswith(family) and bind[len(family) :].isdigit():
        return int(bind[len(family) :])
    return None


def _slot_count(t: Type) -> int:
    """How many consecutive semantics (vec4 slots) a varying of type ``t`` takes."""
    if isinstance(t, MatrixType):
        return t.rows
    if isinstance(t, ArrayType):
        return t.size * _slot_count(t.element)
    return 1


def _read_paths(fn: ir.Function) -> dict[ir.Variable, list[tuple[str, ...]]]:
    """For each variable the entry's body reads: the member paths it reads it through.

    ``IN.a.b`` gives ``("a", "b")``; a use of the whole variable (``f(IN)``) gives ``()``.
    """
    out: dict[ir.Variable, list[tuple[str, ...]]] = {}
    if fn.body is None:
        return out
    nodes = list(walk(fn.body))
    inner = {id(n.base) for n in nodes if isinstance(n, ir.Member)}
    for n in nodes:
        if id(n) in inner:
            continue
        steps: list[str] = []
        e: ir.Expr | ir.Stmt = n
        while isinstance(e, ir.Member):
            steps.append(e.field)
            e = e.base
        if isinstance(e, ir.VarRef):
            out.setdefault(e.var, []).append(tuple(reversed(steps)))
    return out


def _is_read(v: ir.InterfaceVar, reads: dict[ir.Variable, list[tuple[str, ...]]]) -> bool:
    if v.root is None:
        return True
    want = tuple(a.member or "" for a in v.path)
    for got in reads.get(v.root, []):
        n = min(len(got), len(want))
        if got[:n] == want[:n]:
            return True
    return False


def _within_budget(var: ir.Variable, budget: list[int], diags: DiagnosticBag) -> bool:
    """Whether ``var``'s uniform leaves still fit the entry's budget (counted before they are
    built, so a huge array of structs costs nothing)."""
    n = _uniform_leaf_count(var.type)
    if n > budget[0]:
        diags.error(
            "E2017",
            f"uniform '{var.name}' flattens to {n} leaves (struct members and elements of "
            f"arrays of structs); cgpy takes at most {MAX_UNIFORM_LEAVES} per program",
            var.span,
        )
        budget[0] = -1  # one error is enough
        return False
    budget[0] -= n
    return True


@functools.lru_cache(maxsize=1024)
def _uniform_leaf_count(t: Type) -> int:
    if isinstance(t, StructType):
        return sum(_uniform_leaf_count(f.type) for f in t.fields)
    if isinstance(t, ArrayType) and _contains_struct(t):
        return t.size * _uniform_leaf_count(t.element)
    return 1


def _uniform_leaves(
    name: str,
    t: Type,
    semantic: str | None,
    root: ir.Variable,
    path: tuple[ir.Access, ...],
    init: ir.Expr | None,
    out: list[ir.InterfaceVar],
    span: Span | None,
) -> None:
    if isinstance(t, StructType):
        for i, f in enumerate(t.fields):
            sub = init.elements[i] if isinstance(init, ir.InitList) else None
            _uniform_leaves(
                f"{name}.{f.name}",
                f.type,
                f.semantic or None,
                root,
                (*path, ir.Access(member=f.name)),
                sub,
                out,
                span,
            )
        return
    if isinstance(t, ArrayType) and _contains_struct(t):
        for i in range(t.size):
            sub = init.elements[i] if isinstance(init, ir.InitList) else None
            _uniform_leaves(
                f"{name}[{i}]",
                t.element,
                semantic,
                root,
                (*path, ir.Access(index=i)),
                sub,
                out,
                span,
            )
        return
    bind = None
    if semantic and binding.is_state_semantic(semantic):
        bind = semantic.strip().lower()
    default = None
    if init is not None:
        values = fold(init)
        default = tuple(values) if values is not None else None
    out.append(
        ir.InterfaceVar(
            cg_name=name,
            type=t,
            direction=ir.Direction.IN,
            variability=ir.Variability.UNIFORM,
            semantic=semantic,
            binding=bind,
            root=root,
            path=path,
            default=default,
            span=span,
        )
    )


def _contains_struct(t: Type) -> bool:
    while isinstance(t, ArrayType):
        t = t.element
    return isinstance(t, StructType)


def _varying_leaves(
    name: str,
    t: Type,
    semantic: str | None,
    root: ir.Variable | None,
    path: tuple[ir.Access, ...],
    direction: ir.Direction,
    stage: ir.Stage,
    out: list[ir.InterfaceVar],
    diags: DiagnosticBag,
    span: Span | None,
    attrib_array: bool = False,
    declared: Span | None = None,
) -> None:
    """``declared``: where a struct member's semantic is written (cgc reports a wrong one
    there, not at the entry)."""
    # an output struct with a semantic of its own (``S main(...) : COLOR``, ``out S s : COLOR``):
    # cgc gives that semantic to each member written without one; a member's own wins
    outer = semantic if isinstance(t, StructType) and direction is ir.Direction.OUT else None
    if isinstance(t, StructType) and (not semantic or outer):
        for f in t.fields:
            if _member_is_uniform(f) and (f.uniform or direction is ir.Direction.IN):
                # a uniform member is a uniform input and no output (cgc: ``inout S s`` reads
                # ``s.k`` from c[1] and passes nothing on for it); an unqualified sampler
                # output stays an error below
                if direction is ir.Direction.IN:
                    _uniform_member(f"{name}.{f.name}", f, root, path, out, diags, span)
                continue
            _varying_leaves(
                f"{name}.{f.name}",
                f.type,
                f.semantic or outer,
                root,
                (*path, ir.Access(member=f.name)),
                direction,
                stage,
                out,
                diags,
                span,
                declared=f.span,
            )
        return
    where = f"{stage.value} program {'input' if direction is ir.Direction.IN else 'output'}"
    per_vertex = 0
    if (
        stage in PRIMITIVE_STAGES
        and attrib_array
        and isinstance(t, ArrayType)
        and direction is ir.Direction.IN
        and semantic
        and binding.canonical(semantic) not in PER_PRIMITIVE
    ):
        # AttribArray<T> x : SEM: one T per vertex (per control point) of the primitive
        per_vertex, t = t.size, t.element
    tess_levels = (
        semantic
        and isinstance(t, ArrayType)
        and binding.canonical(semantic) in binding.TESS_OUTPUTS | {"UV"}
        and stage in PRIMITIVE_STAGES
    )
    if isinstance(t, (ArrayType, StructType, SamplerType)) and not tess_levels:
        diags.error("E2012", f"'{name}' of type '{t}' cannot be a {where}", span)
        return
    if not semantic:
        # cgc binds it itself (see _assign_free_slots); semantic None marks such a leaf
        out.append(
            ir.InterfaceVar(
                cg_name=name,
                type=t,
                direction=direction,
                variability=ir.Variability.VARYING,
                semantic=None,
                binding=None,
                root=root,
                path=path,
                span=span,
            )
        )
        return
    canonical = binding.canonical(semantic)
    bind: str | None = canonical
    if stage is ir.Stage.FRAGMENT and direction is ir.Direction.IN and bind == "POSITION":
        bind = None  # cgc accepts it and fails only where it is read (C5119)
    elif not binding.is_valid(canonical, stage, direction) or not binding.spelling_is_valid(
        semantic, stage, direction
    ):
        diags.error(
            "E2010",
            f"semantic '{semantic}' is not valid for a {where} ('{name}')",
            declared or span,
        )
        return
    out.append(
        ir.InterfaceVar(
            cg_name=name,
            type=t,
            direction=direction,
            variability=ir.Variability.VARYING,
            semantic=semantic.upper(),
            binding=bind,
            root=root,
            path=path,
            span=span,
            per_vertex=per_vertex,
        )
    )


def _uniform_member(
    name: str,
    f: StructField,
    root: ir.Variable | None,
    path: tuple[ir.Access, ...],
    out: list[ir.InterfaceVar],
    diags: DiagnosticBag,
    span: Span | None,
) -> None:
    """The uniform leaves of member ``f`` of a varying struct parameter."""
    assert root is not None  # a return value's members are outputs, never uniforms
    if _uniform_leaf_count(f.type) > MAX_UNIFORM_LEAVES:
        diags.error(
            "E2017",
            f"uniform '{name}' flattens to {_uniform_leaf_count(f.type)} leaves (struct members "
            f"and elements of arrays of structs); cgpy takes at most {MAX_UNIFORM_LEAVES} per "
            "program",
            span,
        )
        return
    member = (*path, ir.Access(member=f.name))
    _uniform_leaves(name, f.type, f.semantic or None, root, member, None, out, span)


def _invisible_reads(
    fn: ir.Function, interface: list[ir.InterfaceVar], diags: DiagnosticBag
) -> None:
    """A fragment input with semantic POSITION may be declared (shared structs) but not read."""
    hidden = [
        v
        for v in interface
        if v.direction is ir.Direction.IN
        and v.variability is ir.Variability.VARYING
        and v.binding is None
        and v.semantic is not None  # not a leaf without a semantic that found no free slot
    ]
    if not hidden or fn.body is None:
        return
    for n in walk(fn.body):
        for v in hidden:
            if _reads_path(n, v):
                diags.error(
                    "E2014",
                    f"'{v.cg_name}' has semantic POSITION, which fragment "
                    "programs cannot read (use WPOS)",
                    n.span,
                )


def _reads_path(n: ir.Expr | ir.Stmt, v: ir.InterfaceVar) -> bool:
    steps: list[str] = []
    e = n
    while isinstance(e, ir.Member):
        steps.append(e.field)
        e = e.base
    if not isinstance(e, ir.VarRef) or e.var is not v.root or not steps:
        return False
    return tuple(reversed(steps)) == tuple(a.member for a in v.path)
