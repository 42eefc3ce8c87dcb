"""The interface of a geometry program: its inputs per vertex, its outputs per emitted vertex.

A geometry program's outputs are the arguments of its ``emitVertex`` calls, one leaf per
semantic (the widest type emitted there), with no root variable.  Its ``out`` parameters and
its return value reach no one: cgc compiles them and drops them (gp4gp writes result.color,
then emits without it), so they warn (W2101) and leave the interface.
"""

from __future__ import annotations

from cgpy.core.dataclass import replace
from cgpy.core.diagnostics import DiagnosticBag
from cgpy.ir import nodes as ir
from cgpy.ir.types import ScalarType, Type, VectorType, component_count
from cgpy.ir.walk import walk

#: GL's least GL_MAX_GEOMETRY_TOTAL_OUTPUT_COMPONENTS: the vertices one invocation may emit
#: times the components of each (a vec4 per output semantic) stays within it
TOTAL_OUTPUT_COMPONENTS = 1024


def output_limit(prims: ir.Primitives, leaves: list[ir.InterfaceVar]) -> ir.Primitives:
    """``prims`` with ``max_vertices`` within what every GL implementation takes: emitting
    past it drops the vertex on both backends, as gp4gp's VERTICES_OUT does."""
    slots = sum(1 for v in leaves if v.direction is ir.Direction.OUT)
    cap = TOTAL_OUTPUT_COMPONENTS // (4 * max(1, slots))
    return replace(prims, max_vertices=max(1, min(prims.max_vertices, cap)))


def stage_interface(
    fn: ir.Function,
    order: list[ir.Function],
    leaves: list[ir.InterfaceVar],
    stage: ir.Stage,
    diags: DiagnosticBag,
) -> list[ir.InterfaceVar]:
    if stage is not ir.Stage.GEOMETRY:
        return leaves
    kept: list[ir.InterfaceVar] = []
    for leaf in leaves:
        if leaf.direction is ir.Direction.OUT and leaf.variability is ir.Variability.VARYING:
            diags.warning(
                "W2101",
                f"geometry program output '{leaf.cg_name}' is never passed on: a geometry "
                "program outputs only what emitVertex emits",
                leaf.span,
                "pass the value to emitVertex instead (emitVertex(..., v : COLOR))",
            )
            continue
        kept.append(leaf)
    emitted: dict[str, tuple[Type, ir.EmitVertex]] = {}
    for f in order:
        if f.body is None:
            continue
        for n in walk(f.body):
            if not isinstance(n, ir.EmitVertex):
                continue
            for value, b in zip(n.values, n.bindings, strict=True):
                t = value.type
                have = emitted.get(b)
                if have is None or component_count(t) > component_count(have[0]):
                    emitted[b] = (_plain(t), n)
    for b, (t, node) in emitted.items():
        kept.append(
            ir.InterfaceVar(
                cg_name=f"emitVertex.{b}",
                type=t,
                direction=ir.Direction.OUT,
                variability=ir.Variability.VARYING,
                semantic=b,
                binding=b,
                root=None,
                span=node.span,
            )
        )
    return kept


def _plain(t: Type) -> Type:
    """A scalar or vector (what sema lets emitVertex take) as it is."""
    assert isinstance(t, (ScalarType, VectorType))
    return t
