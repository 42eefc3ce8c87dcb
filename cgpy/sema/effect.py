"""Building the effect model (``ir/effect.py``) from an effect's syntax, and checking its states.

The checks are the ones ``cgCreateEffect`` makes (Cg 3.1, states registered by
``cgGLRegisterStates``; the table is ``stdlib/effect_states.py``): an unknown state name is an
error (cgc's C8001), as are a name in a state's value that is neither one of the state's
enumerants nor an effect parameter (C1008), a value that does not fit the state (a string for a
bool, a float3 for a float4: C1056), an array state without its index (C1056) and an index past
its end (C1068).  Scalars smear and longer vectors are cut, as the runtime does.  Whether a
technique validates (profiles, programs) is ``cgpy.api.compile_effect``'s part.
"""

from __future__ import annotations

import re

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import SourceRegistry, Span
from cgpy.frontend import ast
from cgpy.frontend.effect import PROGRAM_TYPES, EffectSyntax
from cgpy.ir import effect as fx
from cgpy.sema.compile_options import read_options
from cgpy.stdlib.effect_states import PASS_STATES, PROGRAM_STATES, SAMPLER_STATES, StateInfo

Number = bool | int | float


class _Unknown(Exception):
    """A name in a value that nothing defines."""

    def __init__(self, node: ast.Name):
        super().__init__(node.name)
        self.node = node


class EffectBuilder:
    def __init__(self, path: str, sources: SourceRegistry, diags: DiagnosticBag):
        self.path = path
        self.sources = sources
        self.diags = diags
        self.parameters: dict[str, fx.EffectParameter] = {}
        self.functions: list[ast.FunctionDecl] = []
        self.program_arrays: dict[str, list[fx.CompileStatement]] = {}

    # ------------------------------------------------------------------ the whole effect

    def build(self, syntax: EffectSyntax) -> fx.Effect:
        self.functions = syntax.functions
        for block in syntax.uniform_blocks:
            self.diags.error(
                "E1208",
                f"uniform block '{block.name}' in an effect: the Cg runtime's effect compiler "
                "has no uniform blocks",
                block.span,
                'cgCreateEffect rejects them (C5222 "uniform storage blocks not allowed"); '
                "the programs of the file compile alone (cgpy compile --entry)",
            )
        for decl in syntax.declarations:
            if "static" in decl.qualifiers:
                continue
            for d in decl.declarators:
                self.parameters[d.name] = self._parameter(decl, d)
        techniques = [self._technique(t) for t in syntax.techniques]
        return fx.Effect(self.path, list(self.parameters.values()), techniques, self.program_arrays)

    def _parameter(self, decl: ast.VarDecl, d: ast.Declarator) -> fx.EffectParameter:
        dims = tuple(v if isinstance(v, int) else 0 for v in (self._const(e) for e in d.dims))
        sampler = None
        default: fx.Value | None = None
        default_text = None
        init = d.init
        if isinstance(init, ast.SamplerStateValue):
            sampler = fx.SamplerState(
                [self._state(s, SAMPLER_STATES, "sampler state") for s in init.states], init.span
            )
        elif decl.type.name in PROGRAM_TYPES and init is not None:
            leaves = init.elements if isinstance(init, ast.InitList) else [init]
            self.program_arrays[d.name] = [
                self._compile(leaf, _program_type_stage(decl.type.name))
                for leaf in leaves
                if isinstance(leaf, ast.CompileValue)
            ]
        elif init is not None:
            default_text = self.text(init.span)
            default = self._const(init)
            if isinstance(default, tuple):
                default = _convert(default, decl.type.name)
            elif isinstance(default, int | float) and not isinstance(default, str):
                default = _convert((default,), decl.type.name)[0]
                n = _components(decl.type.name)
                if n > 1 and not d.dims:  # `float3 c = float3(0.3);` smears, as in Cg
                    default = (default,) * n
        return fx.EffectParameter(
            name=d.name,
            type=decl.type.name,
            dims=dims,
            semantic=d.semantic.text if d.semantic is not None else None,
            annotations=[self._annotation(a) for a in d.annotations],
            default=default,
            span=d.span,
            qualifiers=tuple(decl.qualifiers),
            default_text=default_text,
            sampler_state=sampler,
        )

    def _annotation(self, a: ast.Annotation) -> fx.Annotation:
        text = self.text(a.value.span) if a.value is not None else ""
        return fx.Annotation(a.name, a.type.name, self._const(a.value), a.span, text)

    def _technique(self, t: ast.TechniqueDecl) -> fx.Technique:
        passes = [
            fx.Pass(
                p.name,
                [self._annotation(a) for a in p.annotations],
                [self._state(s, PASS_STATES, "state") for s in p.states],
                p.span,
            )
            for p in t.passes
        ]
        return fx.Technique(t.name, [self._annotation(a) for a in t.annotations], passes, t.span)

    # ------------------------------------------------------------------ states

    def _state(
        self, s: ast.StateAssignment, table: dict[str, StateInfo], what: str
    ) -> fx.StateAssignment:
        info = table.get(s.name.lower())
        index = self._const(s.index) if s.index is not None else None
        if isinstance(index, bool) or not isinstance(index, int | None):
            index = None
        if info is None and table is SAMPLER_STATES:
            self.diags.warning(
                "W1201",
                f"unknown sampler state '{s.name}': the Cg runtime ignores it",
                s.name_span,
                _close_names(s.name, table),
            )
            return fx.StateAssignment(s.name, index, fx.StateValue(self.text(s.value.span)), s.span)
        if info is None:
            self.diags.error(
                "E1200", f"unknown {what} '{s.name}'", s.name_span, _close_names(s.name, table)
            )
            return fx.StateAssignment(s.name, index, fx.StateValue(self.text(s.value.span)), s.span)
        if info.is_array and s.index is None:
            self.diags.error(
                "E1203",
                f"'{info.name}' is an array of states: give its index ({info.name}[0] = ...)",
                s.name_span,
            )
        if (
            index is not None
            and s.index is not None
            and (index < 0 or (info.index_limit is not None and index >= info.index_limit))
        ):
            self.diags.error(
                "E1202",
                f"index {index} is out of range for '{info.name}' "
                f"(0 to {(info.index_limit or 1) - 1})",
                s.index.span,
            )
        value = self._state_value(s.value, info)
        return fx.StateAssignment(s.name, index, value, s.span, info.name, info.type)

    def _state_value(self, v: ast.Expr, info: StateInfo) -> fx.StateValue:
        text = self.text(v.span)
        if info.type == "program":
            return self._program_value(v, info, text)
        if isinstance(v, ast.ResourceRef) or (
            info.type == "texture" and isinstance(v, ast.Name) and v.name in self.parameters
        ):
            name = v.name
            if info.type != "texture":
                self._bad_value(v, info, f"'<{name}>' names a texture")
            elif name not in self.parameters:
                self.diags.error("E1204", f"'{name}' is not a parameter of the effect", v.span)
            return fx.StateValue(text, resource=name, parameters=(name,))
        if isinstance(v, ast.StringValue):
            self._bad_value(v, info, "a string")
            return fx.StateValue(text, value=v.value)
        if isinstance(v, ast.CompileValue):
            self._bad_value(v, info, "a compiled program")
            return fx.StateValue(text)
        used_enums: list[str] = []
        used_params: list[str] = []
        try:
            value = self._eval(v, info, used_enums, used_params)
        except _Unknown as e:
            self.diags.error(
                "E1204",
                f"'{e.node.name}' is neither a value of '{info.name}' nor "
                "a parameter of the effect",
                e.node.span,
                _enumerant_note(info),
            )
            return fx.StateValue(text)
        if isinstance(v, ast.Name) and v.name in self.parameters:
            prm = self.parameters[v.name]
            m = _NUMERIC_TYPE.fullmatch(prm.type)
            if prm.dims or m is None or m.group(2) is not None:
                # the runtime takes a numeric scalar or vector parameter only (C1056)
                kind = f"{prm.type}{''.join(f'[{n}]' for n in prm.dims)}"
                self._bad_value(v, info, f"'{v.name}', a {kind} parameter")
                return fx.StateValue(text, None, (), tuple(used_params))
        count = self._count(v, value, used_params)
        if count is not None and 1 < count < info.components:
            self._bad_value(v, info, f"{count} values")
        single: fx.Value | None = value[0] if value is not None and len(value) == 1 else value
        return fx.StateValue(text, single, tuple(used_enums), tuple(used_params))

    def _program_value(self, v: ast.Expr, info: StateInfo, text: str) -> fx.StateValue:
        stage = fx.EffectStage(PROGRAM_STATES[info.name.lower()])
        if isinstance(v, ast.CompileValue):
            return fx.StateValue(text, program=self._compile(v, stage))
        inner = v
        while isinstance(inner, ast.IndexExpr):
            inner = inner.base
        if isinstance(inner, ast.Name) and inner.name in self.program_arrays:
            used: list[str] = []
            if isinstance(v, ast.IndexExpr):
                self._names_in(v.index, used)
            return fx.StateValue(text, program_ref=inner.name, parameters=tuple(used))
        if isinstance(inner, ast.Name) and inner.name.lower() in ("null", "none"):
            if inner.name.lower() == "null":
                return fx.StateValue(text, value=0, enumerants=(inner.name,))
        if isinstance(inner, ast.IntLit) and inner.value == 0:
            return fx.StateValue(text, value=0)
        if isinstance(inner, ast.Name):
            self.diags.error("E1204", f"'{inner.name}' is not a program of the effect", inner.span)
        else:
            self._bad_value(v, info, "a value that is not a program")
        return fx.StateValue(text)

    def _bad_value(self, v: ast.Expr, info: StateInfo, what: str) -> None:
        self.diags.error("E1201", f"'{info.name}' takes {_describe_type(info)}, not {what}", v.span)

    # ------------------------------------------------------------------ compile statements

    def _compile(self, c: ast.CompileValue, stage: fx.EffectStage) -> fx.CompileStatement:
        args = []
        for a in c.args:
            used: list[str] = []
            self._names_in(a, used)
            args.append(fx.ProgramArg(self.text(a.span), tuple(used), self._const(a), a.span))
        self._check_entry(c)
        # the runtime binds a program by its profile: `VertexProgram = compile arbfp1 f()`
        # sets the fragment program (and validates)
        by_profile = PROFILE_STAGES.get(c.profile)
        if by_profile is not None:
            stage = fx.EffectStage(by_profile)
        resolved = resolve_profile(c.profile, stage)
        options = read_options(c.options, resolved, c.options_span or c.span, self.diags)
        return fx.CompileStatement(
            stage,
            c.profile,
            c.entry,
            args,
            c.span,
            list(c.options),
            resolved,
            options.words,
            options.profile_options,
            options.no_program,
        )

    def _check_entry(self, c: ast.CompileValue) -> None:
        """The entry must be a function of the effect that takes the arguments as uniforms
        (cgCreateEffect: C1008 for an unknown name, C1104 for too many arguments, C1103 for
        too few: the runtime fails the whole file for either)."""
        found = [f for f in self.functions if f.name == c.entry and f.body is not None]
        if not found:
            self.diags.error("E1209", f"'{c.entry}' is not a function of the effect", c.entry_span)
            return
        counts = [sum("uniform" in p.qualifiers for p in f.params) for f in found]
        most, fewest = max(counts), min(counts)
        if len(c.args) < fewest:
            self.diags.error(
                "E1211",
                f"{len(c.args)} argument" + ("" if len(c.args) == 1 else "s")
                + f" for '{c.entry}', which has {fewest} uniform parameter"
                + ("" if fewest == 1 else "s") + " (the runtime's C1103)",
                c.entry_span,
                "each of the entry's uniform parameters takes a compile statement's argument, "
                "in order",
            )
        if len(c.args) > most:
            self.diags.error(
                "E1210",
                f"{len(c.args)} arguments for '{c.entry}', which has {most} uniform "
                "parameter" + ("" if most == 1 else "s"),
                c.args[most].span,
                "a compile statement's arguments bind the entry's uniform parameters in order",
            )

    # ------------------------------------------------------------------ values

    def _const(self, e: ast.Expr | None) -> fx.Value | None:
        """The value of ``e`` where it is a constant (no state's enumerants in reach)."""
        if e is None:
            return None
        if isinstance(e, ast.StringValue):
            return e.value
        try:
            value = self._eval(e, None, [], [])
        except _Unknown:
            return None
        if isinstance(value, tuple) and len(value) == 1:
            return value[0]
        return value

    def _eval(
        self, e: ast.Expr, info: StateInfo | None, enums: list[str], params: list[str]
    ) -> tuple[Number, ...] | None:
        """The numbers of ``e``, or None where it reads a parameter (named in ``params``)."""
        if isinstance(e, ast.BoolLit):
            return (e.value,)
        if isinstance(e, ast.IntLit):
            return (e.value,)
        if isinstance(e, ast.FloatLit):
            return (e.value,)
        if isinstance(e, ast.Name):
            if info is not None and e.name.lower() in info.enumerants:
                enums.append(e.name)
                return (info.enumerants[e.name.lower()],)
            if e.name in self.parameters:
                params.append(e.name)
                return None
            if info is None:
                raise _Unknown(e)
            raise _Unknown(e)
        if isinstance(e, ast.UnaryOp) and e.op in "-+!":
            inner = self._eval(e.operand, info, enums, params)
            if inner is None:
                return None
            if e.op == "-":
                return tuple(-x for x in inner)
            if e.op == "!":
                return tuple(not x for x in inner)
            return inner
        if isinstance(e, ast.ConstructorExpr | ast.InitList):
            parts = e.args if isinstance(e, ast.ConstructorExpr) else e.elements
            out: list[Number] = []
            known = True
            for p in parts:
                value = self._eval(p, info, enums, params)
                if value is None:
                    known = False
                else:
                    out.extend(value)
            if not known:
                return None
            if isinstance(e, ast.ConstructorExpr):
                return _convert(tuple(out), e.type.name)
            return tuple(out)
        if isinstance(e, ast.CastExpr):
            inner = self._eval(e.operand, info, enums, params)
            return None if inner is None else _convert(inner, e.type.name)
        if isinstance(e, ast.BinaryOp) and e.op in ("+", "-", "*", "/", "|"):
            a = self._eval(e.left, info, enums, params)
            b = self._eval(e.right, info, enums, params)
            if a is None or b is None or (len(a) != len(b) and 1 not in (len(a), len(b))):
                return None
            n = max(len(a), len(b))
            a, b = a * n if len(a) == 1 else a, b * n if len(b) == 1 else b
            try:
                return tuple(_arith(e.op, x, y) for x, y in zip(a, b, strict=True))
            except ZeroDivisionError:
                return None
        used: list[str] = []
        self._names_in(e, used)
        params.extend(used)
        return None

    def _names_in(self, e: ast.Node, out: list[str]) -> None:
        """The effect parameters ``e`` reads, in order, each once."""
        if isinstance(e, ast.Name):
            if e.name in self.parameters and e.name not in out:
                out.append(e.name)
            return
        for child in vars(e).values():
            items = child if isinstance(child, list) else [child]
            for item in items:
                if isinstance(item, ast.Expr):
                    self._names_in(item, out)

    def _count(
        self, v: ast.Expr, value: tuple[Number, ...] | None, params: list[str]
    ) -> int | None:
        """How many numbers the value gives, where that is known."""
        if value is not None:
            return len(value)
        if isinstance(v, ast.Name) and v.name in self.parameters:
            return _type_components(self.parameters[v.name].type)
        return None

    def text(self, span: Span) -> str:
        src = self.sources.get(span.file)
        if src is None:
            return ""
        first = src.line(span.line) or ""
        if span.end_line is None or span.end_col is None:
            return first[span.col - 1 :].strip()
        if span.end_line == span.line:
            return first[span.col - 1 : span.end_col - 1]
        lines = [first[span.col - 1 :]]
        for n in range(span.line + 1, span.end_line):
            lines.append(src.line(n) or "")
        lines.append((src.line(span.end_line) or "")[: span.end_col - 1])
        return " ".join(x.strip() for x in lines)


# ---------------------------------------------------------------------- profiles

#: the stage of each profile name CgFX knows (``latest`` is every stage's)
PROFILE_STAGES: dict[str, str] = {
    **dict.fromkeys(
        (
            "arbvp1",
            "vp20",
            "vp30",
            "vp40",
            "gp4vp",
            "gp5vp",
            "glslv",
            "hlslv",
            "gpu_vp",
            "vs_1_1",
            "vs_2_0",
            "vs_2_x",
            "vs_3_0",
            "vs_4_0",
            "vs_5_0",
        ),
        "vertex",
    ),
    **dict.fromkeys(
        (
            "arbfp1",
            "fp20",
            "fp30",
            "fp40",
            "gp4fp",
            "gp5fp",
            "glslf",
            "hlslf",
            "gpu_fp",
            "ps_1_1",
            "ps_1_2",
            "ps_1_3",
            "ps_2_0",
            "ps_2_x",
            "ps_3_0",
            "ps_4_0",
            "ps_5_0",
        ),
        "fragment",
    ),
    **dict.fromkeys(("gp4gp", "gp5gp", "glslg", "gpu_gp", "gs_4_0", "gs_5_0"), "geometry"),
    **dict.fromkeys(("gp5tcp", "hs_5_0"), "tess_control"),
    **dict.fromkeys(("gp5tep", "ds_5_0"), "tess_eval"),
}

#: the profiles the Cg runtime runs on Mesa (cgGLIsProfileSupported there), and what ``latest``
#: means there for each stage; every other profile makes a technique invalid, as
#: cgValidateTechnique says ("Unknown OpenGL profile")
MESA_PROFILES: frozenset[str] = frozenset({"arbvp1", "arbfp1", "glslv", "glslf"})
LATEST_ON_MESA: dict[str, str] = {"vertex": "arbvp1", "fragment": "arbfp1"}


def resolve_profile(profile: str, stage: fx.EffectStage) -> str | None:
    """The profile the runtime on Mesa compiles ``profile`` as, or None if it has none."""
    if profile == "latest":
        return LATEST_ON_MESA.get(stage.value)
    return profile if profile in MESA_PROFILES else None


# ---------------------------------------------------------------------- helpers


def _program_type_stage(type_name: str) -> fx.EffectStage:
    return fx.EffectStage.FRAGMENT if type_name == "pixelshader" else fx.EffectStage.VERTEX


_NUMERIC_TYPE = re.compile(r"(?:bool|int|half|float|fixed)([1-4])?(?:x([1-4]))?")


def _components(type_name: str) -> int:
    """How many numbers a numeric type name holds (``float3`` 3, ``float4x4`` 16; 0 for
    other types)."""
    m = _NUMERIC_TYPE.fullmatch(type_name)
    if m is None:
        return 0
    return int(m.group(1) or 1) * int(m.group(2) or 1)


def _convert(values: tuple[Number, ...], type_name: str) -> tuple[Number, ...]:
    if type_name.startswith("bool"):
        return tuple(bool(v) for v in values)
    if type_name.startswith("int"):
        return tuple(int(v) for v in values)
    if type_name.startswith(("float", "half", "fixed")):
        return tuple(float(v) for v in values)
    return values


def _arith(op: str, x: Number, y: Number) -> Number:
    if op == "+":
        return x + y
    if op == "-":
        return x - y
    if op == "*":
        return x * y
    if op == "|":
        return int(x) | int(y)
    if isinstance(x, int) and isinstance(y, int) and not isinstance(x, bool):
        return int(x / y)
    return x / y


def _type_components(type_name: str) -> int | None:
    digits = [int(c) for c in type_name if c.isdigit()]
    if not type_name.startswith(("float", "half", "fixed", "int", "bool")):
        return None
    if "x" in type_name and len(digits) == 2:
        return digits[0] * digits[1]
    return digits[0] if digits else 1


def _describe_type(info: StateInfo) -> str:
    if info.type == "program":
        return "a program (compile PROFILE entry(...))"
    if info.type == "texture":
        return "a texture (<name>)"
    return f"a {info.type}"


def _enumerant_note(info: StateInfo) -> str:
    names = sorted({n for n in info.enumerants})
    if not names:
        return f"'{info.name}' takes {_describe_type(info)}"
    shown = ", ".join(names[:12]) + (", ..." if len(names) > 12 else "")
    return f"the values of '{info.name}' (any case): {shown}"


def _close_names(name: str, table: dict[str, StateInfo]) -> str:
    import difflib

    close = difflib.get_close_matches(name.lower(), list(table), n=3, cutoff=0.7)
    if not close:
        return "the Cg runtime registers no state of that name (cgGLRegisterStates)"
    return "did you mean " + " or ".join(f"'{table[c].name}'" for c in close) + "?"
