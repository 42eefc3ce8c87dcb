"""Separating a CgFX effect's own declarations from the Cg program declarations it holds.

An effect file is a Cg translation unit with more in it: techniques, ``string``/``texture``/
program-typed parameters, ``sampler_state`` initializers and annotations.  ``split_effect``
returns the unit the checker sees (the programs' functions, structs and parameters, samplers
with their ``sampler_state`` taken off) and ``EffectSyntax``, the rest, for ``sema/effect.py``.
A CgFX value where the effect language has none (a string in a function, ``compile`` as a
float's initializer) is an error here, located.
"""

from __future__ import annotations

from cgpy.core.dataclass import dataclass, field, replace
from cgpy.core.diagnostics import DiagnosticBag
from cgpy.frontend import ast

#: the types only an effect has: their parameters never reach a program
STRING_TYPES = frozenset({"string"})
TEXTURE_TYPES = frozenset(
    {"texture", "texture1D", "texture2D", "texture3D", "textureCUBE", "textureRECT"}
)
#: the types of program arrays (``vertexshader Torus[6] = { compile ..., ... };``): the Cg
#: runtime knows these two, no others (``fragmentprogram``, ``program``: a syntax error there)
PROGRAM_TYPES = frozenset({"vertexshader", "pixelshader"})
EFFECT_TYPES = STRING_TYPES | TEXTURE_TYPES | PROGRAM_TYPES


@dataclass
class EffectSyntax:
    """What an effect file says beyond its programs, as written."""

    techniques: list[ast.TechniqueDecl] = field(default_factory=list)
    #: every global declaration, in order, as written (annotations and sampler_state kept)
    declarations: list[ast.VarDecl] = field(default_factory=list)
    #: the functions, as the programs see them (compile statements name their entries)
    functions: list[ast.FunctionDecl] = field(default_factory=list)
    #: ``uniform B { ... } b : BUFFER[n];`` blocks (the programs keep them too)
    uniform_blocks: list[ast.UniformBlock] = field(default_factory=list)


def _is_effect_value(e: ast.Expr | None) -> bool:
    return isinstance(
        e, (ast.StringValue, ast.ResourceRef, ast.CompileValue, ast.SamplerStateValue)
    )


def split_effect(
    unit: ast.TranslationUnit, diags: DiagnosticBag
) -> tuple[ast.TranslationUnit, EffectSyntax]:
    """The program part of ``unit`` and the effect part; misplaced effect values are errors."""
    syntax = EffectSyntax()
    allowed: set[int] = set()
    decls: list[ast.Node] = []
    for d in unit.decls:
        if isinstance(d, ast.TechniqueDecl):
            syntax.techniques.append(d)
            for a in d.annotations:
                allowed.add(id(a.value))
            for p in d.passes:
                for a in p.annotations:
                    allowed.add(id(a.value))
                for s in p.states:
                    _allow_state_value(s.value, allowed)
            continue
        if isinstance(d, ast.VarDecl):
            syntax.declarations.append(d)
            kept = _program_part(d, allowed, diags)
            if kept is not None:
                decls.append(kept)
            continue
        if isinstance(d, ast.UniformBlock):
            syntax.uniform_blocks.append(d)
        elif isinstance(d, ast.FunctionDecl):
            syntax.functions.append(d)
        decls.append(d)
    for value in unit.effect_values:
        if id(value) not in allowed:
            diags.error(
                "E0202",
                f"{_describe(value)} stands only in an effect's parameters, annotations and "
                "states (CgFX)",
                value.span,
            )
    if not unit.effect_values and not syntax.techniques:
        return unit, syntax
    return ast.TranslationUnit(unit.span, decls, []), syntax


def _allow_state_value(value: ast.Expr, allowed: set[int]) -> None:
    allowed.add(id(value))
    if isinstance(value, ast.InitList):
        for e in value.elements:
            _allow_state_value(e, allowed)


def _describe(value: ast.Expr) -> str:
    if isinstance(value, ast.StringValue):
        return "a string"
    if isinstance(value, ast.ResourceRef):
        return f"'<{value.name}>'"
    if isinstance(value, ast.CompileValue):
        return "'compile'"
    return "'sampler_state'"


def _program_part(decl: ast.VarDecl, allowed: set[int], diags: DiagnosticBag) -> ast.VarDecl | None:
    """The declaration as the checker sees it (None: an effect-only declaration)."""
    type_name = decl.type.name
    for d in decl.declarators:
        for a in d.annotations:
            allowed.add(id(a.value))
    if type_name in EFFECT_TYPES:
        for d in decl.declarators:
            _check_effect_init(type_name, d, allowed, diags)
        return None
    changed = False
    declarators = []
    for d in decl.declarators:
        if isinstance(d.init, ast.SamplerStateValue):
            allowed.add(id(d.init))
            for s in d.init.states:
                _allow_state_value(s.value, allowed)
            if not type_name.startswith("sampler"):
                diags.error(
                    "E0200",
                    f"sampler_state initializes a sampler, not a '{type_name}'",
                    d.init.span,
                )
            d = replace(d, init=None)
            changed = True
        elif d.annotations:
            changed = True
        declarators.append(d)
    return replace(decl, declarators=declarators) if changed else decl


def _check_effect_init(
    type_name: str, d: ast.Declarator, allowed: set[int], diags: DiagnosticBag
) -> None:
    init = d.init
    if init is None:
        return
    leaves = init.elements if isinstance(init, ast.InitList) and d.dims else [init]
    for leaf in leaves:
        ok = (type_name in STRING_TYPES and isinstance(leaf, ast.StringValue)) or (
            type_name in PROGRAM_TYPES and isinstance(leaf, ast.CompileValue)
        )
        if ok:
            allowed.add(id(leaf))
        else:
            what = _describe(leaf) if _is_effect_value(leaf) else "a number or an expression"
            if type_name in TEXTURE_TYPES:
                message = f"'{type_name} {d.name}' takes no initializer (a texture's image comes "
                message += "from the application or its ResourceName annotation)"
            elif type_name in STRING_TYPES:
                message = f"'string {d.name}' takes a string, not {what}"
            else:
                message = f"'{type_name} {d.name}' takes compile statements, not {what}"
            diags.error("E0201", message, leaf.span)
            allowed.add(id(leaf))
