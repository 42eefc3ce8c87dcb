"""Binding semantics: what ``: POSITION``, ``: TEXCOORD1`` or ``: COLOR`` means on each stage.

One place decides the canonical name of a semantic, the vertex-attribute index NVIDIA's aliasing
gives it, and the GLSL name a varying gets, so that any vertex program links with any fragment
program reading the same semantics.  Every varying travels as a ``vec4`` named after its
semantic (``cg_TEXCOORD1``); components a program does not write arrive as (0, 0, 0, 1).
"""

from __future__ import annotations

import re

from cgpy.ir.nodes import Direction, Stage

#: NVIDIA's attribute aliasing (Cg Users Manual, "arbvp1" / "vp40" attribute table).
ATTRIBUTE_ALIASES: dict[str, int] = {
    "POSITION": 0,
    "BLENDWEIGHT": 1,
    "NORMAL": 2,
    "COLOR0": 3,
    "COLOR1": 4,
    "TESSFACTOR": 5,
    "FOGCOORD": 5,
    "PSIZE": 6,
    "BLENDINDICES": 7,
    **{f"TEXCOORD{i}": 8 + i for i in range(8)},
    "TANGENT": 14,
    "BINORMAL": 15,
}

_ALIASES = {
    "COLOR": "COLOR0",
    "COL0": "COLOR0",
    "COL1": "COLOR1",
    "DIFFUSE": "COLOR0",
    "SPECULAR": "COLOR1",
    "TEXCOORD": "TEXCOORD0",
    "HPOS": "POSITION",
    "FOG": "FOGCOORD",
    "FOGC": "FOGCOORD",
    "DEPR": "DEPTH",
    "PSIZ": "PSIZE",
    "VFACE": "FACE",
    "WEIGHT": "BLENDWEIGHT",
}
_TEX = re.compile(r"^TEX(\d)$")
_ATTR = re.compile(r"^ATTR(\d{1,2})$")
_NUMBERED = re.compile(r"^(TEXCOORD|COLOR|ATTR)(\d{1,2})$")


def canonical(semantic: str) -> str:
    """``color`` → ``COLOR0``, ``TEX3`` → ``TEXCOORD3``, ``hpos`` → ``POSITION``."""
    s = semantic.strip().upper()
    if s in _ALIASES:
        return _ALIASES[s]
    m = _TEX.match(s)
    if m:
        return f"TEXCOORD{m.group(1)}"
    return s


def is_state_semantic(semantic: str) -> bool:
    """``state.matrix.mvp`` and friends: uniforms bound to OpenGL state."""
    return semantic.strip().lower().startswith("state.")


def attribute_location(binding: str) -> int | None:
    """The generic attribute a vertex input with this canonical semantic reads."""
    m = _ATTR.match(binding)
    if m:
        return int(m.group(1))
    return ATTRIBUTE_ALIASES.get(binding)


def varying_name(binding: str) -> str:
    """The GLSL name of the varying that carries ``binding`` from vertex to fragment stage."""
    return f"cg_{binding}"


VERTEX_OUTPUTS = {"POSITION", "PSIZE", "FOGCOORD", "CLP0", "CLP1", "CLP2", "CLP3", "CLP4", "CLP5"}
FRAGMENT_INPUT_BUILTINS = {"WPOS", "FACE"}
FRAGMENT_OUTPUTS = {"COLOR0", "COLOR1", "COLOR2", "COLOR3", "DEPTH"}


#: what a geometry or tessellation stage passes per vertex (a vertex program's outputs)
_PER_VERTEX = {"POSITION", "PSIZE", "FOGCOORD", "COLOR0", "COLOR1", "BCOL0", "BCOL1"} | {
    f"CLP{i}" for i in range(6)
}
#: per-primitive inputs of geometry programs (gp4gp) and tessellation programs (gp5tcp/gp5tep)
GEOMETRY_INPUT_BUILTINS = {"PRIMITIVEID", "INSTANCEID"}
TESS_INPUT_BUILTINS = {"PRIMITIVEID", "CONTROLPOINT_ID", "UV", "TESSCOORD"}
TESS_OUTPUTS = {"EDGETESS", "INNERTESS"}


def _is_valid_between(binding: str, stage: Stage, direction: Direction) -> bool:
    """Semantics of the stages between vertex and fragment (gp4gp, gp5tcp, gp5tep)."""
    numbered = _NUMBERED.match(binding)
    if binding in _PER_VERTEX or (
        numbered and numbered.group(1) == "TEXCOORD" and int(numbered.group(2)) < 8
    ):
        return True
    if numbered and numbered.group(1) == "ATTR" and stage is not Stage.GEOMETRY:
        return int(numbered.group(2)) < 16  # gp5's generic attributes between the stages
    if direction is Direction.IN:
        if stage is Stage.GEOMETRY:
            return binding in GEOMETRY_INPUT_BUILTINS
        return binding in TESS_INPUT_BUILTINS
    return stage is Stage.TESS_CONTROL and binding in TESS_OUTPUTS


def is_valid(binding: str, stage: Stage, direction: Direction) -> bool:
    """Whether cgc's GLSL/ARB profiles accept this semantic here."""
    numbered = _NUMBERED.match(binding)
    if stage not in (Stage.VERTEX, Stage.FRAGMENT):
        return _is_valid_between(binding, stage, direction)
    if stage is Stage.VERTEX and direction is Direction.IN:
        return attribute_location(binding) is not None
    if stage is Stage.VERTEX:
        if binding in VERTEX_OUTPUTS or binding in ("COLOR0", "COLOR1", "BCOL0", "BCOL1"):
            return True
        return bool(numbered and numbered.group(1) == "TEXCOORD" and int(numbered.group(2)) < 8)
    if direction is Direction.IN:
        if binding in FRAGMENT_INPUT_BUILTINS or binding in ("COLOR0", "COLOR1", "FOGCOORD"):
            return True
        # glslf takes TEXCOORD8 and TEXCOORD9 as inputs too, though no vertex program writes them
        return bool(numbered and numbered.group(1) == "TEXCOORD" and int(numbered.group(2)) < 10)
    return binding in FRAGMENT_OUTPUTS


#: spellings cgc (glslv/glslf) rejects on one side although their canonical semantic is valid
#: there: the short ARB register names are vertex outputs and fragment inputs only, and the D3D
#: names DIFFUSE/SPECULAR are vertex inputs only (C5108/C5109; asked of cgc 3.1 one by one)
_SPELLING_REJECTED: dict[tuple[Stage, Direction], re.Pattern[str]] = {
    (Stage.VERTEX, Direction.IN): re.compile(
        r"HPOS|COL[01]|TEX\d+|FOGC?|PSIZ|WEIGHT|ATTR(1[6-9]|[2-9]\d)"
    ),
    (Stage.VERTEX, Direction.OUT): re.compile(r"DIFFUSE|SPECULAR|FOGCOORD"),
    (Stage.FRAGMENT, Direction.IN): re.compile(r"DIFFUSE|SPECULAR|FOGCOORD"),
    (Stage.FRAGMENT, Direction.OUT): re.compile(r"DIFFUSE|SPECULAR"),
}


def spelling_is_valid(semantic: str, stage: Stage, direction: Direction) -> bool:
    """Whether cgc takes this spelling of a semantic here (``is_valid`` judges its meaning)."""
    rejected = _SPELLING_REJECTED.get((stage, direction))
    return rejected is None or rejected.fullmatch(semantic.strip().upper()) is None


_SLOTTED = re.compile(r"^(TEXCOORD|COLOR|ATTR|BCOL|CLP)(\d+)$")


def slot(binding: str, k: int, vertex_input: bool) -> str | None:
    """The semantic of slot ``k`` of a varying of several slots (matrix rows, array elements)
    bound at ``binding``: TEXCOORD4 → TEXCOORD5, ...; None where the semantic has no next one
    (DEPTH, POSITION).  Vertex inputs count in generic attributes (NORMAL → ATTR3, ...)."""
    if k == 0:
        return binding
    m = _SLOTTED.match(binding)
    if m:
        return f"{m.group(1)}{int(m.group(2)) + k}"
    if vertex_input:
        loc = attribute_location(binding)
        if loc is not None:
            return f"ATTR{loc + k}"
    return None


def fragment_output_location(binding: str) -> int | None:
    """COLORn → draw buffer n; DEPTH has none (it is ``gl_FragDepth``)."""
    if binding.startswith("COLOR"):
        return int(binding[5:])
    return None
