"""Compiling a chain's passes as RetroArch's Cg driver compiles them (``gl_cg_compile_program``
in ``gfx/drivers_shader/shader_gl_cg.c``): the entries ``main_vertex`` and ``main_fragment`` of
each pass's file, with ``-DPARAMETER_UNIFORM`` and one ``-DALIAS_ALIAS`` for every pass alias of
the chain; and the driver's own pass-through for the stock pass.

A pass that does not compile is E3610 at the preset line that names it, with the compiler's
diagnostics after it.
"""

from __future__ import annotations

from pathlib import Path

import cgpy
from cgpy.api import ParseCache
from cgpy.core.dataclass import dataclass, field
from cgpy.core.diagnostics import CgError, Diagnostic, Severity
from cgpy.runtime.chain.spec import ChainSpec, PassSpec
from cgpy.runtime.host.params import HostProgram

#: the driver's pass-through (RetroArch keeps its own in gfx/drivers/gl_shaders; this one is
#: written for cgpy: the same attributes and uniforms, nothing else)
STOCK = """
void main_vertex(float4 position : POSITION, float2 tex : TEXCOORD0,
                 uniform float4x4 modelViewProj,
                 out float4 oPosition : POSITION, out float2 oTex : TEXCOORD0)
{
    oPosition = mul(modelViewProj, position);
    oTex = tex;
}

float4 main_fragment(float2 tex : TEXCOORD0, uniform sampler2D decal : TEXUNIT0) : COLOR
{
    return tex2D(decal, tex);
}
"""


@dataclass
class PassPrograms:
    """One pass's vertex and fragment programs."""

    vertex: HostProgram
    fragment: HostProgram
    warnings: list[Diagnostic]
    sources: object = None
    #: what binding the pass needs of each program's uniforms, worked out at its first frame
    #: (``runner.bind_pass``)
    layout: object = field(default=None, compare=False, repr=False)

    @property
    def pragma_parameters(self) -> list:
        seen: dict[str, object] = {}
        for prog in (self.vertex, self.fragment):
            for p in getattr(prog.compiled, "pragma_parameters", None) or ():
                seen.setdefault(p.name, p)
        return list(seen.values())


def chain_defines(chain: ChainSpec) -> dict[str, str]:
    """-DPARAMETER_UNIFORM and the alias defines every pass is compiled with."""
    defines = {"PARAMETER_UNIFORM": "1"}
    for p in chain.passes:
        if p.alias:
            defines[f"{p.alias}_ALIAS"] = "1"
    return defines


def compile_pass(
    spec: PassSpec | None,
    defines: dict[str, str],
    include_dirs: list[str] | None = None,
    number: int = 0,
    arithmetic: str = "arbfp1",
    parse_cache: ParseCache | None = None,
) -> PassPrograms:
    """The programs of one pass (``spec`` None: the stock pass-through), computing
    ``arithmetic``'s division and square root (``cgpy/sema/arithmetic.py``; RetroArch's Cg
    driver runs the profiles ``cgGLGetLatestProfile`` gives: arbvp1/arbfp1 on Mesa).  Both
    entries come from one preprocess and parse of the file (``parse_cache``, else one of the
    pass's own)."""
    cache = ParseCache() if parse_cache is None else parse_cache
    source: str | Path = STOCK if spec is None else spec.shader
    name = "<stock pass>" if spec is None else None
    out = []
    warnings: list[Diagnostic] = []
    for entry, stage in (("main_vertex", "vertex"), ("main_fragment", "fragment")):
        try:
            prog = cgpy.compile(source, entry=entry, stage=stage, defines=defines,
                                include_dirs=include_dirs, name=name,
                                arithmetic=arithmetic, parse_cache=cache)  # fmt: skip
        except CgError as e:
            if spec is None:
                raise
            where = spec.span("shader")
            head = Diagnostic(
                Severity.ERROR, "E3610",
                f"pass {number} ({Path(spec.shader).name}): {entry} does not compile",
                where,
            )  # fmt: skip
            sources = e.sources
            if sources is not None and where is not None:
                sources.get(where.file)  # the preset's line is quoted too
            raise CgError([head, *e.diagnostics], sources) from None
        warnings.extend(prog.diagnostics)
        label = f"{Path(prog.path).name} ({entry})" if spec is not None else f"stock ({entry})"
        out.append(HostProgram.from_compiled(prog, label))
    return PassPrograms(out[0], out[1], warnings)
