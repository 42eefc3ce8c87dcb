"""The fixed-function vertex stage, for a CgFX pass that sets a fragment program only.

A pass without a ``VertexProgram`` leaves the vertex stage to OpenGL's fixed function (the
Cg runtime's host is a compatibility context): the position goes through the modelview and
projection matrices, each texture coordinate through its texture matrix, and the colour
through unchanged (lighting is off unless a state turns it on, which cgpy ignores with
W3720).  Effects of the FX Composer era write their post-processing passes so
(``FragmentProgram = compile arbfp1 blur(...)`` on a screen-aligned quad).

``fixed_function_vertex(fragment)`` writes that stage as a Cg vertex program for the inputs
the fragment program reads, compiled by cgpy, so both runners draw it as any other:
``TEXCOORD0`` is the mesh's texture coordinate (the teapot's, as ``glutSolidTeapot`` sends
it), any other ``TEXCOORDn`` GL's current value (0, 0, 0, 1), ``COLOR0`` the current colour
(1, 1, 1, 1) and ``COLOR1`` the secondary colour (0, 0, 0, 1): the host sends no colours.
"""

from __future__ import annotations

import re
from typing import Any

from cgpy.ir.nodes import Direction, Variability

ENTRY = "cgpy_fixed_function_vertex"
_TEXCOORD = re.compile(r"TEXCOORD([0-7])")


def fixed_function_source(bindings: set[str]) -> str:
    """The Cg text of the stage, writing ``bindings`` (``TEXCOORD0``, ``COLOR0``, ...)."""
    params = [
        "float4 position : POSITION",
        "uniform float4x4 mvp : state.matrix.mvp",
        "out float4 clip : POSITION",
    ]
    body = ["    clip = mul(mvp, position);"]
    for b in sorted(bindings):
        m = _TEXCOORD.fullmatch(b)
        if m is not None:
            n = m.group(1)
            params.append(f"uniform float4x4 texture{n} : state.matrix.texture[{n}]")
            params.append(f"out float4 o{b} : {b}")
            if n == "0":
                params.append("float4 t0 : TEXCOORD0")
                body.append(f"    o{b} = mul(texture0, t0);")
            else:
                body.append(f"    o{b} = mul(texture{n}, float4(0, 0, 0, 1));")
        elif b in ("COLOR0", "COLOR"):
            params.append(f"out float4 o{b} : COLOR0")
            body.append(f"    o{b} = float4(1, 1, 1, 1);")
        elif b == "COLOR1":
            params.append("out float4 oCOLOR1 : COLOR1")
            body.append("    oCOLOR1 = float4(0, 0, 0, 1);")
    signature = ",\n    ".join(params)
    return f"void {ENTRY}(\n    {signature})\n{{\n" + "\n".join(body) + "\n}\n"


def fixed_function_vertex(fragment: Any) -> Any:
    """OpenGL's fixed-function vertex stage for ``fragment`` (a ``cgpy.api.CompiledProgram``),
    as a compiled vertex program."""
    from cgpy.api import compile as compile_program

    wanted = {
        v.binding
        for v in fragment.parameters
        if v.direction is Direction.IN and v.binding and v.variability is Variability.VARYING
    }
    return compile_program(
        fixed_function_source(wanted), entry=ENTRY, stage="vertex", name="<fixed function>"
    )
