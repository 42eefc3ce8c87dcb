"""Geometry and tessellation programs: the words before the return type, and what they mean.

cgc reads a geometry program's primitives from profile modifiers written before the entry's
return type (``TRIANGLE LINE_OUT void g(...)``; gp4gp's options ``-po TRIANGLE`` say the same)
and a tessellation program's profile, patch size and domain the same way (``gp5tcp PATCH_4
void main(...)``, ``gp5tep QUADS PATCH_16 void main(...)``).  ``AttribArray<T>`` parameters
hold one value per vertex of the input primitive (or per control point of the patch), so their
size is known only once the entry is: ``attrib_array_size`` finds it before checking starts.

What cgc says, asked one case at a time (cgc 3.1, gp4gp/glslg/gp5tcp/gp5tep):

* an unknown word is a warning (C7022 "unrecognized profile specifier"), W2100 here;
* a geometry program without an input primitive is an error (C6022), E2100;
* without an output primitive, POINT gives POINT_OUT, LINE and LINE_ADJ give LINE_OUT,
  TRIANGLE and TRIANGLE_ADJ give TRIANGLE_OUT;
* gp4gp counts the vertices one invocation may emit (``VERTICES_OUT``): loops with a constant
  trip count multiply, anything else gives 256.
"""

from __future__ import annotations

from collections.abc import Iterable

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.frontend import ast
from cgpy.ir import nodes as ir
from cgpy.ir.walk import walk
from cgpy.sema.constant import fold

#: the stages that take primitives (or patches) rather than single vertices
PRIMITIVE_STAGES = frozenset({ir.Stage.GEOMETRY, ir.Stage.TESS_CONTROL, ir.Stage.TESS_EVAL})
#: semantics of one value per primitive, never an AttribArray
PER_PRIMITIVE = frozenset({"PRIMITIVEID", "INSTANCEID", "CONTROLPOINT_ID", "UV", "TESSCOORD",
                           "EDGETESS", "INNERTESS"})

#: input primitive → (vertices per primitive, the output primitive it implies)
INPUT_PRIMITIVES: dict[str, tuple[int, str]] = {
    "POINT": (1, "POINT_OUT"),
    "LINE": (2, "LINE_OUT"),
    "LINE_ADJ": (4, "LINE_OUT"),
    "TRIANGLE": (3, "TRIANGLE_OUT"),
    "TRIANGLE_ADJ": (6, "TRIANGLE_OUT"),
}
OUTPUT_PRIMITIVES = ("POINT_OUT", "LINE_OUT", "TRIANGLE_OUT")

#: profile names a tag may give, and the stage each compiles
PROFILE_STAGES: dict[str, ir.Stage] = {
    "gp4gp": ir.Stage.GEOMETRY,
    "gp5gp": ir.Stage.GEOMETRY,
    "glslg": ir.Stage.GEOMETRY,
    "gp5tcp": ir.Stage.TESS_CONTROL,
    "gp5tep": ir.Stage.TESS_EVAL,
    "gp4vp": ir.Stage.VERTEX,
    "gp5vp": ir.Stage.VERTEX,
    "glslv": ir.Stage.VERTEX,
    "arbvp1": ir.Stage.VERTEX,
    "gp4fp": ir.Stage.FRAGMENT,
    "gp5fp": ir.Stage.FRAGMENT,
    "glslf": ir.Stage.FRAGMENT,
    "arbfp1": ir.Stage.FRAGMENT,
}

#: tessellation domains (gp5tep) → GLSL's layout word
DOMAINS = {"TRIANGLES": "triangles", "QUADS": "quads", "ISOLINES": "isolines"}
#: partitioning and winding words cgc's gp5tep takes → GLSL's (defaults: SPACE_EQUAL, ORDER_CW)
PARTITIONING = {
    "SPACE_EQUAL": "equal_spacing",
    "SPACE_FRACTIONAL_ODD": "fractional_odd_spacing",
    "SPACE_FRACTIONAL_EVEN": "fractional_even_spacing",
}
WINDING = {"ORDER_CW": "cw", "ORDER_CCW": "ccw"}

#: the most vertices gp4gp lets one invocation emit when it cannot count them
MAX_VERTICES = 256


def patch_size(tag: str) -> int | None:
    """``PATCH_16`` → 16; None for any other word."""
    if tag.startswith("PATCH_") and tag[6:].isdigit() and 1 <= int(tag[6:]) <= 32:
        return int(tag[6:])
    return None


def is_known(tag: str) -> bool:
    return (
        tag in INPUT_PRIMITIVES
        or tag in OUTPUT_PRIMITIVES
        or tag in PROFILE_STAGES
        or tag in DOMAINS
        or tag in PARTITIONING
        or tag in WINDING
        or tag == "POINT_MODE"
        or patch_size(tag) is not None
    )


def tag_stage(tags: tuple[str, ...]) -> ir.Stage | None:
    """The stage the tags name: a profile, else an input primitive (a geometry program)."""
    for t in tags:
        if t in PROFILE_STAGES:
            return PROFILE_STAGES[t]
    if any(t in INPUT_PRIMITIVES for t in tags):
        return ir.Stage.GEOMETRY
    return None


def attrib_array_size(unit: ast.TranslationUnit, entry: str, stage: ir.Stage | None) -> int:
    """How many elements ``AttribArray<T>`` has for this entry: its primitive's vertex count or
    its patch size (looked up before checking; other programs of the file take the first
    geometry or tessellation function's, which only matters for functions the entry never
    calls)."""
    fallback = None
    for decl in unit.decls:
        if not isinstance(decl, ast.FunctionDecl) or not decl.tags:
            continue
        tags = tuple(t.name for t in decl.tags)
        n = size_of(tags)
        if n is None:
            continue
        if decl.name == entry and (stage is None or tag_stage(tags) in (stage, None)):
            return n
        if fallback is None:
            fallback = n
    return fallback if fallback is not None else 1


def size_of(tags: tuple[str, ...]) -> int | None:
    """The AttribArray size the tags of one function give (its patch or primitive), or None."""
    for t in tags:
        n = patch_size(t)
        if n is not None:
            return n
    for t in tags:
        if t in INPUT_PRIMITIVES:
            return INPUT_PRIMITIVES[t][0]
    return None


def primitives_of(
    fn: ir.Function, stage: ir.Stage, order: list[ir.Function], diags: DiagnosticBag
) -> ir.Primitives | None:
    """The ``Primitives`` of a geometry or tessellation entry (None after an error)."""
    tags = fn.tags
    if stage is ir.Stage.GEOMETRY:
        inputs = [t for t in tags if t in INPUT_PRIMITIVES]
        outputs = [t for t in tags if t in OUTPUT_PRIMITIVES]
        if not inputs:
            diags.error(
                "E2100",
                f"geometry program '{fn.name}' has no input primitive type (cgc C6022)",
                fn.span,
                "write one before its return type: POINT, LINE, LINE_ADJ, TRIANGLE or "
                "TRIANGLE_ADJ (e.g. 'TRIANGLE void main(...)')",
            )
            return None
        if len(set(inputs)) > 1 or len(set(outputs)) > 1:
            diags.error(
                "E2103",
                f"'{fn.name}' names two input or two output primitives "
                f"({', '.join(inputs + outputs)})",
                fn.span,
            )
            return None
        n, implied = INPUT_PRIMITIVES[inputs[0]]
        return ir.Primitives(
            input=inputs[0],
            output=outputs[0] if outputs else implied,
            vertices=n,
            max_vertices=count_emits(fn, order),
        )
    patch = next((p for p in map(patch_size, tags) if p is not None), None)
    if patch is None:
        diags.error(
            "E2104",
            f"tessellation program '{fn.name}' has no patch size",
            fn.span,
            "write one before its return type, e.g. 'gp5tcp PATCH_4 void main(...)'",
        )
        return None
    if stage is ir.Stage.TESS_CONTROL:
        return ir.Primitives(input="PATCH", vertices=patch, output_vertices=patch)
    domains = [DOMAINS[t] for t in tags if t in DOMAINS]
    if not domains:
        diags.error(
            "E2105",
            f"tessellation evaluation program '{fn.name}' has no domain",
            fn.span,
            "write TRIANGLES, QUADS or ISOLINES before its return type "
            "(e.g. 'gp5tep QUADS PATCH_16 void main(...)')",
        )
        return None
    parts = [PARTITIONING[t] for t in tags if t in PARTITIONING]
    winds = [WINDING[t] for t in tags if t in WINDING]
    return ir.Primitives(
        input="PATCH",
        output="POINT_MODE" if "POINT_MODE" in tags else "",
        vertices=patch,
        domain=domains[0],
        partitioning=parts[0] if parts else "equal_spacing",
        winding=winds[0] if winds else "cw",
    )


def count_emits(entry: ir.Function, order: list[ir.Function]) -> int:
    """The most vertices one invocation can emit, as gp4gp counts them (``VERTICES_OUT``):
    every ``emitVertex`` counts once, a loop with a constant trip count multiplies its body,
    any other loop makes the count unknown (``MAX_VERTICES``)."""
    memo: dict[int, int | None] = {}

    def in_function(fn: ir.Function) -> int | None:
        key = id(fn)
        if key not in memo:
            memo[key] = None  # a cycle (recursion is an error elsewhere) counts as unknown
            memo[key] = stmt(fn.body) if fn.body is not None else 0
        return memo[key]

    def expr(e: ir.Expr) -> int | None:
        total = 0
        for n in walk(e):
            if isinstance(n, ir.Call):
                k = in_function(n.function)
                if k is None:
                    return None
                total += k
        return total

    def stmt(s: ir.Stmt) -> int | None:
        if isinstance(s, ir.EmitVertex):
            inner = _sum(expr(v) for v in s.values)
            return None if inner is None else 1 + inner
        if isinstance(s, ir.Block):
            return _sum(stmt(b) for b in s.body)
        if isinstance(s, ir.If):
            then = stmt(s.then)
            other = stmt(s.otherwise) if s.otherwise is not None else 0
            c = expr(s.cond)
            if then is None or other is None or c is None:
                return None
            return c + max(then, other)
        if isinstance(s, (ir.For, ir.While, ir.DoWhile)):
            body = stmt(s.body)
            inits = _sum(stmt(i) for i in s.init) if isinstance(s, ir.For) else 0
            if body is None or inits is None:
                return None
            if body == 0:
                return inits
            trips = trip_count(s) if isinstance(s, ir.For) else None
            return None if trips is None else inits + trips * body
        if isinstance(s, ir.VarDecl):
            return expr(s.init) if s.init is not None else 0
        if isinstance(s, (ir.ExprStmt, ir.Return)):
            value = s.expr if isinstance(s, ir.ExprStmt) else s.value
            return expr(value) if value is not None else 0
        return 0

    n = in_function(entry)
    return MAX_VERTICES if n is None else max(1, min(n, MAX_VERTICES))


def _sum(parts: Iterable[int | None]) -> int | None:
    total = 0
    for p in parts:
        if p is None:
            return None
        total += p
    return total


def trip_count(loop: ir.For) -> int | None:
    """The iterations of ``for (int i = A; i < B; i++)`` (``<=``, ``>``, ``>=``, ``--``, ``+=
    k`` too) with constant A and B and a body that does not assign ``i``; None otherwise."""
    if len(loop.init) != 1 or not isinstance(loop.init[0], ir.VarDecl) or loop.cond is None:
        return None
    var = loop.init[0].var
    start = _const(loop.init[0].init)
    cond = loop.cond
    if start is None or not isinstance(cond, ir.Binary) or len(loop.step) != 1:
        return None
    if not (isinstance(cond.left, ir.VarRef) and cond.left.var is var):
        return None
    bound = _const(cond.right)
    step = _step(loop.step[0], var)
    if bound is None or step is None or step == 0 or _assigns(loop.body, var):
        return None
    op = cond.op
    count = 0
    i = start
    while count <= MAX_VERTICES:
        ok = {
            ir.BinaryOp.LT: i < bound,
            ir.BinaryOp.LE: i <= bound,
            ir.BinaryOp.GT: i > bound,
            ir.BinaryOp.GE: i >= bound,
            ir.BinaryOp.NE: i != bound,
        }.get(op)
        if not ok:
            return count if ok is not None else None
        count += 1
        i += step
    return None


def _const(e: ir.Expr | None) -> float | None:
    if e is None:
        return None
    while isinstance(e, ir.Convert):
        e = e.operand
    values = fold(e)
    if values is None or len(values) != 1:
        return None
    return float(values[0])


def _step(e: ir.Expr, var: ir.Variable) -> float | None:
    """``i = i + k`` / ``i = i - k`` (what sema lowers ``i++`` and ``i += k`` to) → ±k."""
    if not isinstance(e, ir.Assign) or not isinstance(e.target, ir.VarRef):
        return None
    if e.target.var is not var or not isinstance(e.value, ir.Binary):
        return None
    v = e.value
    if not (isinstance(v.left, ir.VarRef) and v.left.var is var):
        return None
    k = _const(v.right)
    if k is None:
        return None
    if v.op is ir.BinaryOp.ADD:
        return k
    if v.op is ir.BinaryOp.SUB:
        return -k
    return None


def _assigns(body: ir.Stmt, var: ir.Variable) -> bool:
    for n in walk(body):
        if isinstance(n, (ir.Assign, ir.IncDec)):
            t = n.target
            while isinstance(t, (ir.Index, ir.Member, ir.Swizzle)):
                t = t.base
            if isinstance(t, ir.VarRef) and t.var is var:
                return True
    return False
