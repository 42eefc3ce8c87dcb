"""What a geometry program adds to a GLSL shader: the primitive layouts and ``emitVertex``;
and a tessellation program's layout (``layout(vertices = N) out;``, ``layout(quads,
equal_spacing, cw) in;``).

``layout(triangles) in;`` and ``layout(triangle_strip, max_vertices = N) out;`` come from the
program's ``Primitives`` (N as sema bounded it); ``emitVertex(a : POSITION, c : COLOR0)``
becomes a store to each output (``InterfaceBuilder.sink``: the vertex stage's stores, COLOR
clamped the same way) and ``EmitVertex();``, ``restartStrip()`` becomes ``EndPrimitive();``.
GLSL leaves every output undefined after ``EmitVertex``; cgc's output does the same, so a
vertex that leaves an attribute out gets whatever the driver has there.
"""

from __future__ import annotations

from collections.abc import Callable

from cgpy.backends.glsl.analysis import bare
from cgpy.backends.glsl.interface import units
from cgpy.ir import nodes as N
from cgpy.ir.types import Type

#: ``InterfaceBuilder.sink``: the statement storing a value to an output semantic
Sink = Callable[[str, str, Type], str]

_INPUTS = {
    "POINT": "points",
    "LINE": "lines",
    "LINE_ADJ": "lines_adjacency",
    "TRIANGLE": "triangles",
    "TRIANGLE_ADJ": "triangles_adjacency",
}
_OUTPUTS = {"POINT_OUT": "points", "LINE_OUT": "line_strip", "TRIANGLE_OUT": "triangle_strip"}


def layout_lines(program: N.Program) -> list[str]:
    prims = program.primitives
    if prims is None:
        return []
    if program.stage is N.Stage.TESS_CONTROL:
        return [f"layout(vertices = {prims.output_vertices}) out;"]
    if program.stage is N.Stage.TESS_EVAL:
        words = [prims.domain, prims.partitioning, prims.winding]
        if prims.output == "POINT_MODE":
            words.append("point_mode")
        return [f"layout({', '.join(words)}) in;"]
    if program.stage is not N.Stage.GEOMETRY:
        return []
    return [
        f"layout({_INPUTS[prims.input]}) in;",
        f"layout({_OUTPUTS[prims.output]}, max_vertices = {prims.max_vertices}) out;",
    ]


def emit_lines(
    expr: Callable[[N.Expr], str], sink: Sink, e: N.EmitVertex | N.RestartStrip
) -> list[str]:
    """The statements of one ``emitVertex`` (``expr`` writes a value, ``sink`` stores it)."""
    if isinstance(e, N.RestartStrip):
        return ["EndPrimitive();"]
    out: list[str] = []
    for value, b in zip(e.values, e.bindings, strict=True):
        text = bare(expr(value))
        for suffix, ut in units(value.type):
            src = f"({text}){suffix}" if suffix else text
            out.append(sink(b, src, ut))
    out.append("EmitVertex();")
    return out
