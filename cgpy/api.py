"""``cgpy.compile``: Cg source in, a checked program with its GLSL and its parameters out."""

from __future__ import annotations

import os
import sys
from functools import cached_property

from cgpy.core import regex as _regex
from cgpy.core.dataclass import dataclass, field
from cgpy.core.diagnostics import CgError, Diagnostic, DiagnosticBag, error
from cgpy.core.source import SourceRegistry
from cgpy.core.stack import run_deep
from cgpy.ir import nodes as ir
from cgpy.ir.nodes import InterfaceVar, Stage  # the field `ir` hides the module in the class

# re's cache filled from cgpy's before a compile's modules (imported by ``compile``) make their
# patterns; the modules above make none
_regex.prime()

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from pathlib import Path
    from typing import Any

    from cgpy.backends.glsl.reflection import GlslOutput, Reflection
    from cgpy.backends.glsl.targets import Target
    from cgpy.frontend import ast
    from cgpy.frontend.effect import EffectSyntax
    from cgpy.frontend.pragmas import PragmaParameter
    from cgpy.ir import effect as fx


@dataclass
class CompiledProgram:
    """One entry point of a Cg file, checked, with its backends' output on demand."""

    ir: ir.Program
    diagnostics: list[Diagnostic]
    sources: SourceRegistry
    path: str
    entry: str
    #: the program's ``#pragma parameter`` lines (RetroArch's tunable values), in order
    pragma_parameters: list[PragmaParameter] = field(default_factory=list)
    _glsl: dict[tuple[object, ...], GlslOutput] = field(default_factory=dict, repr=False)

    @property
    def stage(self) -> Stage:
        return self.ir.stage

    @property
    def parameters(self) -> list[InterfaceVar]:
        """The interface leaves, as the Cg runtime's reflection lists them (no backend runs)."""
        return self.ir.interface

    def glsl_output(
        self, target: str | Target | None = None, standalone: bool = True
    ) -> GlslOutput:
        """GLSL text and reflection for ``target`` (``glsl``, ``glsl-es``, ...; None: ``glsl``),
        made once per target.  Raises ``CgError`` where the target cannot express the program.
        ``standalone`` False: a stage for a file of two (``backends.glsl.writer.emit``)."""
        from cgpy.backends.glsl.targets import get_target
        from cgpy.backends.glsl.writer import emit

        t = get_target(target)
        # a target with host names is made per pass (its names differ): key on those too
        key = (t.name, standalone, t.names)
        if key not in self._glsl:
            try:
                self._glsl[key] = run_deep(emit, self.ir, t, standalone)
            except CgError as e:
                if e.sources is not None:
                    raise
                raise CgError(e.diagnostics, self.sources) from None  # quote the source line
        return self._glsl[key]

    @property
    def glsl(self) -> str:
        """GLSL 330 core text (the default target)."""
        return self.glsl_output().text

    @property
    def reflection(self) -> Reflection:
        """Names and locations of the interface leaves in ``glsl``."""
        return self.glsl_output().reflection

    @cached_property
    def numpy_source(self) -> str:
        from cgpy.backends.numpy.backend import emit

        return run_deep(emit, self.ir, sources=self.sources)

    def uniform(self, cg_name: str) -> InterfaceVar | None:
        for v in self.ir.uniforms():
            if v.cg_name == cg_name:
                return v
        return None

    def render_diagnostics(self) -> str:
        return "\n".join(d.render(self.sources) for d in self.diagnostics)


class ParseCache:
    """Preprocessed and parsed files, reused by later ``compile`` calls given the same cache:
    a batch compiles each RetroArch shader's vertex and fragment entries from one parse.

    A parse is found by its file's name and text, the defines, the include folders and
    ``werror``; it is used again only while every file it included still has the text it had
    (each is read again and compared), so an edited include is parsed anew.  Its diagnostics
    (the preprocessor's and the parser's warnings) are reported again by each compile that
    uses it.  A cache lives as long as its owner keeps it (one batch); it is not thread-safe.
    """

    def __init__(self) -> None:
        self._parses: dict[tuple[object, ...], _Parsed] = {}
        #: how many compiles used a parse already made (for tests and benchmarks)
        self.hits = 0

    def key(
        self,
        path: str,
        text: str,
        defines: dict[str, str] | None,
        include_dirs: list[str] | None,
        werror: bool,
    ) -> tuple[object, ...]:
        return (path, text, tuple((defines or {}).items()), tuple(include_dirs or ()), werror)

    def get(self, key: tuple[object, ...]) -> _Parsed | None:
        found = self._parses.get(key)
        if found is None or not found.still_current():
            return None
        self.hits += 1
        return found

    def put(self, key: tuple[object, ...], parsed: _Parsed) -> None:
        self._parses[key] = parsed


@dataclass
class _Parsed:
    """One preprocess and parse: its results, its diagnostics and the files it included."""

    unit: ast.TranslationUnit | None
    syntax: EffectSyntax | None
    pragmas: list[PragmaParameter]
    diagnostics: list[Diagnostic]
    sources: SourceRegistry
    #: (name, text) of every file read besides the main one
    includes: list[tuple[str, str]]

    def still_current(self) -> bool:
        from cgpy.frontend.reading import read_source, unix_newlines

        for name, text in self.includes:
            try:
                if unix_newlines(read_source(name)) != text:
                    return False
            except (OSError, ValueError):
                return False
        return True


def _looks_like_path(text: str | Path) -> bool:
    # a Path: pathlib is not imported here (~3.5 ms), and where it was never imported, no
    # argument can be one
    pathlib = sys.modules.get("pathlib")
    if pathlib is not None and isinstance(text, pathlib.Path):
        return True
    plain: Any = text  # text (anything else fails here, as it did)
    return "\n" not in plain and "{" not in plain and len(plain) < 4096


def compile(  # noqa: A001 - the public name the API promises
    source: str | Path,
    entry: str = "main",
    stage: str | ir.Stage | None = None,
    defines: dict[str, str] | None = None,
    include_dirs: list[str] | None = None,
    werror: bool = False,
    name: str | None = None,
    interfaces: dict[str, str | list[str]] | None = None,
    parse_cache: ParseCache | None = None,
    arithmetic: str = "glsl",
) -> CompiledProgram:
    """Compile ``source`` (a path, or Cg text) for one entry point.

    ``interfaces`` binds interface-typed uniforms to the struct that implements them
    (``{"light": "SpotLight"}``, as cgCreateParameter and cgConnectParameter do at run time);
    a name may also be bound to a global struct instance, or an array to a list of them.
    ``parse_cache`` (a ``ParseCache``) reuses the preprocess and parse of an earlier compile
    of the same text (another entry of the same file).

    ``arithmetic`` says whose arithmetic both backends compute: ``glsl`` (cgc's GLSL profiles:
    ``x / y`` is a division), ``arbfp1`` (the ARB assembly profiles, as NVIDIA's Cg runtime
    runs them on Mesa: ``x * (1 / y)``, the square root of ``|x|``) or ``gp5`` (the gp4/gp5
    profiles: the same, but a scalar by a scalar is a division); ``cgpy/sema/arithmetic.py``.

    Raises ``CgError`` (with every diagnostic) if the program has errors; warnings are on the
    returned program's ``diagnostics``.  The passes run on a thread with a large stack
    (``core/stack.py``), so that the deepest program ``frontend/limits.py`` allows fits.
    """
    return run_deep(
        _compile, source, entry, stage, defines, include_dirs, werror, name, interfaces,
        parse_cache,
        arithmetic,
    )  # fmt: skip


def _compile(
    source: str | Path,
    entry: str,
    stage: str | ir.Stage | None,
    defines: dict[str, str] | None,
    include_dirs: list[str] | None,
    werror: bool,
    name: str | None,
    interfaces: dict[str, str | list[str]] | None = None,
    parse_cache: ParseCache | None = None,
    arithmetic: str = "glsl",
) -> CompiledProgram:
    from cgpy.sema.arithmetic import ARITHMETICS, lower_arithmetic

    diags = DiagnosticBag(werror=werror)
    sources = SourceRegistry()
    if arithmetic not in ARITHMETICS:
        diags.error("E3830", f"unknown arithmetic '{arithmetic}' (one of "
                    f"{', '.join(ARITHMETICS)})")  # fmt: skip
        raise CgError(diags.items, sources)
    path, text = _read(source, name, diags, sources)
    stage = _stage_of(stage, diags, sources)
    if parse_cache is None:
        unit, _, pragmas = _parse(text, path, defines, include_dirs, diags, sources)
    else:
        key = parse_cache.key(path, text, defines, include_dirs, werror)
        parsed = parse_cache.get(key)
        if parsed is None:
            unit, syntax, pragmas = _parse(text, path, defines, include_dirs, diags, sources)
            includes = [(f.name, f.text) for f in sources.files() if f.name != path]
            parsed = _Parsed(unit, syntax, pragmas, list(diags.items), sources, includes)
            parse_cache.put(key, parsed)
        else:
            diags.items.extend(parsed.diagnostics)
            unit, pragmas, sources = parsed.unit, list(parsed.pragmas), parsed.sources
    program = None
    if unit is not None and not diags.has_errors:
        program = _program(unit, entry, stage, diags, path, interfaces)
    if diags.has_errors or program is None:
        raise CgError(_ordered(diags.items), sources)
    lower_arithmetic(program, arithmetic)
    return CompiledProgram(program, _ordered(diags.items), sources, path, entry, pragmas)


def _stage_of(
    stage: str | ir.Stage | None, diags: DiagnosticBag, sources: SourceRegistry
) -> ir.Stage | None:
    if isinstance(stage, str):
        try:
            return ir.Stage(stage)
        except ValueError:
            names = ", ".join(s.value for s in ir.Stage)
            diags.error("E3003", f"unknown stage '{stage}' (one of {names})")
            raise CgError(diags.items, sources) from None
    return stage


def _read(
    source: str | Path, name: str | None, diags: DiagnosticBag, sources: SourceRegistry
) -> tuple[str, str]:
    """The name and the text of ``source``; raises ``CgError`` where it cannot be read."""
    from cgpy.frontend.limits import MAX_SOURCE_BYTES
    from cgpy.frontend.reading import SourceTooLarge, read_source

    if _looks_like_path(source):
        path = str(source)
        try:
            if os.path.isdir(path or "."):  # as Path(path).is_dir(): Path("") is "."
                raise IsADirectoryError(21, "it is a folder, not a file")
            text = read_source(path)
        except FileNotFoundError:
            diags.error("E3001", f"no such file: {path}")
            raise CgError(diags.items, sources) from None
        except SourceTooLarge:
            diags.error(
                "E0005", f"{path} is too large: more than {MAX_SOURCE_BYTES} bytes of source"
            )
            raise CgError(diags.items, sources) from None
        except ValueError as e:  # a NUL byte in the name
            diags.error("E3002", f"cannot read {path!r}: {e}")
            raise CgError(diags.items, sources) from None
        except OSError as e:
            diags.error("E3002", f"cannot read {path}: {e.strerror or e}")
            raise CgError(diags.items, sources) from None
    else:
        text = str(source)
        path = name or "<string>"
    return path, text


def _parse(
    text: str,
    path: str,
    defines: dict[str, str] | None,
    include_dirs: list[str] | None,
    diags: DiagnosticBag,
    sources: SourceRegistry,
) -> tuple[ast.TranslationUnit | None, EffectSyntax | None, list[PragmaParameter]]:
    """Preprocess and parse; the program part of the file, its effect part (None, None on
    errors, which are left in ``diags``) and its ``#pragma parameter`` lines."""
    from cgpy.frontend.effect import split_effect
    from cgpy.frontend.parser import parse
    from cgpy.frontend.preprocess import preprocess

    pre = preprocess(text, path, diags, sources, defines, include_dirs)
    pragmas = list(pre.parameters)
    if diags.has_errors:
        return None, None, pragmas
    unit = parse(pre, diags)
    if unit is None:
        return None, None, pragmas
    unit, syntax = split_effect(unit, diags)
    if diags.has_errors:
        return None, None, pragmas
    return unit, syntax, pragmas


def _program(
    unit: ast.TranslationUnit,
    entry: str,
    stage: ir.Stage | None,
    diags: DiagnosticBag,
    path: str,
    interfaces: dict[str, str | list[str]] | None = None,
) -> ir.Program | None:
    from cgpy.sema.checker import Checker
    from cgpy.sema.entry import build_program
    from cgpy.sema.primitives import attrib_array_size
    from cgpy.sema.reachability import relax_uncalled

    checker = Checker(diags, interfaces)
    checker.attrib_array_size = attrib_array_size(unit, entry, stage)
    checker.check_unit(unit)
    relax_uncalled(checker, entry)
    return build_program(checker, entry, stage, diags, path)


def _ordered(items: list[Diagnostic]) -> list[Diagnostic]:
    def key(d: Diagnostic) -> tuple[str, int, int]:
        if d.span is None:
            return ("~", 0, 0)
        return (d.span.file, d.span.line, d.span.col)

    return sorted(items, key=key)


# ----------------------------------------------------------------------------- CgFX effects


@dataclass
class CompiledEffect:
    """A CgFX effect: its model (techniques, passes, states, parameters) and its programs.

    ``programs`` holds each (entry, stage) that a compile statement names and cgpy compiled;
    ``program_errors`` the diagnostics of those that failed.  Every technique's ``valid`` and
    ``problems`` are set as cgValidateTechnique would find them on a Mesa host.
    """

    effect: fx.Effect
    diagnostics: list[Diagnostic]
    sources: SourceRegistry
    path: str
    programs: dict[tuple[str, str], CompiledProgram] = field(default_factory=dict)
    program_errors: dict[tuple[str, str], list[Diagnostic]] = field(default_factory=dict)
    #: interface parameters and the instances connected to them (``sema.interfaces``)
    connections: dict[str, str | list[str]] = field(default_factory=dict)

    #: per compile statement (by id), its key in ``programs``: (entry, stage), the entry
    #: followed by its interface bindings where its arguments bind some (``main[l=Spot]``)
    keys: dict[int, tuple[str, str]] = field(default_factory=dict)

    def program(self, statement: fx.CompileStatement) -> CompiledProgram | None:
        """The program ``statement`` compiles (None where cgpy could not compile it)."""
        return self.programs.get(self.key(statement))

    def key(self, statement: fx.CompileStatement) -> tuple[str, str]:
        return self.keys.get(id(statement), (statement.entry, statement.stage.value))

    def pass_programs(self, p: fx.Pass) -> dict[fx.EffectStage, CompiledProgram]:
        """The programs of pass ``p`` by stage (program-array states resolved with the
        defaults of their index parameters)."""
        out: dict[fx.EffectStage, CompiledProgram] = {}
        for statement in pass_statements(self.effect, p):
            compiled = self.program(statement)
            if compiled is not None:
                out[statement.stage] = compiled
        return out

    def render_diagnostics(self) -> str:
        return "\n".join(d.render(self.sources) for d in self.diagnostics)

    def choose_technique(self, name: str | None = None) -> fx.Technique:
        """The technique called ``name``; with no name, the first that validates (as the
        toolkit's CgFX examples pick one).  Raises ``CgError`` E1206 for a name the effect does
        not have, E1205 where no technique validates."""
        effect = self.effect
        if name is not None:
            found = effect.technique(name)
            if found is None:
                names = ", ".join(t.name or "(unnamed)" for t in effect.techniques) or "none"
                raise error(
                    "E1206",
                    f"the effect has no technique '{name}'",
                    None,
                    f"its techniques: {names}",
                )
            return found
        found = effect.first_valid_technique()
        if found is None:
            notes = [f"{t.name or '(unnamed)'}: {t.problems[0]}" for t in effect.techniques]
            raise error(
                "E1205",
                f"no technique of {self.path} validates"
                + ("" if effect.techniques else " (it has none)"),
                None,
                *notes[:8],
            )
        return found

    def choose_program(
        self, technique: fx.Technique, pass_key: str | int | None, stage: str | None
    ) -> tuple[fx.Pass, fx.CompileStatement, CompiledProgram]:
        """A pass's program by stage (``pass_key`` None: the first pass; ``stage`` None: the
        pass's only program).  Raises ``CgError``: E1206 for a pass or stage the technique does
        not have; the program's own errors where it does not compile."""
        label = technique.name or "(unnamed)"
        if pass_key is None:
            if not technique.passes:
                raise error("E1206", f"technique '{label}' has no pass")
            chosen = technique.passes[0]
        else:
            found = technique.find_pass(pass_key)
            if found is None:
                names = ", ".join(p.name or str(i) for i, p in enumerate(technique.passes))
                raise error(
                    "E1206",
                    f"technique '{label}' has no pass '{pass_key}'",
                    None,
                    f"its passes: {names or 'none'} (a name or a number from 0)",
                )
            chosen = found
        statements = pass_statements(self.effect, chosen)
        if stage is None:
            if len(statements) != 1:
                stages = ", ".join(s.stage.value for s in statements) or "none"
                raise error("E1206", f"choose the pass's program with --stage ({stages})")
            statement = statements[0]
        else:
            picked = next((s for s in statements if s.stage.value == stage), None)
            if picked is None:
                raise error("E1206", f"the pass compiles no {stage} program")
            statement = picked
        compiled = self.program(statement)
        if compiled is None:
            errors = self.program_errors.get((statement.entry, statement.stage.value)) or []
            if not errors:
                raise error(
                    "E1207",
                    f"cgpy does not compile {statement.stage.value} programs yet "
                    f"('{statement.entry}', {statement.profile})",
                )
            raise CgError(errors, self.sources)
        return chosen, statement, compiled


def pass_statements(effect: fx.Effect, p: fx.Pass) -> list[fx.CompileStatement]:
    """The compile statements pass ``p`` runs, a program array's element picked by its index
    parameter's default (``VertexProgram = (Torus[select]);``)."""
    out = []
    for s in p.states:
        if s.value.program is not None:
            out.append(s.value.program)
        elif s.value.program_ref is not None:
            choices = effect.program_arrays.get(s.value.program_ref, [])
            index = 0
            if s.value.parameters:
                param = effect.parameter(s.value.parameters[0])
                if param is not None and isinstance(param.default, int):
                    index = param.default
            if 0 <= index < len(choices):
                out.append(choices[index])
    return out


def compile_effect(
    source: str | Path,
    defines: dict[str, str] | None = None,
    include_dirs: list[str] | None = None,
    werror: bool = False,
    name: str | None = None,
) -> CompiledEffect:
    """Read a CgFX effect: its model, each program its compile statements name, compiled
    once, and each technique's verdict.  Raises ``CgError`` where the effect itself is wrong
    (a syntax error, an unknown state, a value that does not fit its state), as
    cgCreateEffect fails there; a program that does not compile only makes its techniques
    invalid."""
    return run_deep(_compile_effect, source, defines, include_dirs, werror, name)


def _compile_effect(
    source: str | Path,
    defines: dict[str, str] | None,
    include_dirs: list[str] | None,
    werror: bool,
    name: str | None,
) -> CompiledEffect:
    from cgpy.sema.checker import Checker
    from cgpy.sema.effect import PROFILE_STAGES, EffectBuilder
    from cgpy.sema.interfaces import argument_bindings, effect_connections
    from cgpy.sema.reachability import errors_without_entry

    diags = DiagnosticBag(werror=werror)
    sources = SourceRegistry()
    path, text = _read(source, name, diags, sources)
    unit, syntax, pragmas = _parse(text, path, defines, include_dirs, diags, sources)
    if unit is None or syntax is None:
        raise CgError(_ordered(diags.items), sources)
    effect = EffectBuilder(path, sources, diags).build(syntax)
    connections = effect_connections(unit)
    statements = [
        s for t in effect.techniques for p in t.passes for s in pass_statements(effect, p)
    ]
    # a struct passed for an interface parameter binds it (a struct that does not implement
    # the interface fails the file: the runtime's C1102)
    arguments = {id(s): argument_bindings(unit, s, diags) for s in statements}
    if not diags.has_errors:
        # cgCreateEffect compiles the file as a whole first: errors cgc reports with no entry
        # (a type error in any body; not an unknown name, which only an entry's use resolves)
        # fail the effect, not only the techniques that use the function
        checker = Checker(DiagnosticBag(werror=False), connections)
        checker.check_unit(unit)
        diags.items.extend(errors_without_entry(checker))
    if diags.has_errors:
        raise CgError(_ordered(diags.items), sources)
    result = CompiledEffect(effect, _ordered(diags.items), sources, path)
    result.connections = connections
    for statement in statements:
        key = _statement_key(statement, arguments[id(statement)])
        result.keys[id(statement)] = key
        if key in result.programs or key in result.program_errors:
            continue
        try:
            stage = ir.Stage(statement.stage.value)
        except ValueError:
            result.program_errors[key] = []  # a stage cgpy does not compile yet
            continue
        program_diags = DiagnosticBag(werror=werror)
        bound = {**connections, **arguments[id(statement)]}
        program = _program(unit, statement.entry, stage, program_diags, path, bound)
        if program is None or program_diags.has_errors:
            result.program_errors[key] = _ordered(program_diags.items)
        else:
            result.programs[key] = CompiledProgram(
                program, _ordered(program_diags.items), sources, path, statement.entry, pragmas
            )
    last = _last_statement(effect, path)
    if last is not None:
        # the runtime compiles the file's last compile statement while it creates the effect
        # (measured: an undefined name there is cgCreateEffect's C1008, in any earlier one
        # only its techniques' failure), whatever its profile
        errors = [d for d in result.program_errors.get(result.key(last), [])
                  if d.is_error and d.code[:2] in ("E0", "E1")]  # fmt: skip
        if errors:
            raise CgError(_ordered(diags.items + errors), sources)
    for t in effect.techniques:
        t.problems = _technique_problems(result, t, PROFILE_STAGES)
        t.valid = not t.problems
    return result


def _last_statement(effect: fx.Effect, path: str) -> fx.CompileStatement | None:
    """The compile statement written last in the effect file (passes and program arrays)."""
    found = [s for t in effect.techniques for p in t.passes for st in p.states
             if (s := st.value.program) is not None]  # fmt: skip
    found += [s for array in effect.program_arrays.values() for s in array]
    found = [s for s in found if s.span.file == path]
    return max(found, key=lambda s: (s.span.line, s.span.col), default=None)


def _statement_key(statement: fx.CompileStatement, bound: dict[str, str]) -> tuple[str, str]:
    entry = statement.entry
    if bound:
        entry += "[" + ",".join(f"{k}={v}" for k, v in sorted(bound.items())) + "]"
    return entry, statement.stage.value


def _technique_problems(
    result: CompiledEffect, t: fx.Technique, profile_stages: dict[str, str]
) -> list[str]:
    problems: list[str] = []
    if not t.passes:
        problems.append("it has no pass")  # cgValidateTechnique fails such a technique
    for p in t.passes:
        for statement in pass_statements(result.effect, p):
            where = f"{statement.stage.value} program '{statement.entry}'"
            _bind_args(result, statement)
            if statement.profile != "latest" and statement.profile not in profile_stages:
                problems.append(f"{where}: unknown profile '{statement.profile}'")
                continue
            if statement.resolved_profile is None:
                problems.append(
                    f"{where}: the Cg runtime on Mesa has no profile '{statement.profile}'"
                    + (
                        f" for {statement.stage.value} programs"
                        if statement.profile == "latest"
                        else ""
                    )
                )
                continue
            if statement.no_program is not None:
                problems.append(f"{where}: the option {statement.no_program} leaves no program")
                continue
            _program_problems(result, statement, where, problems)
    return problems


def _bind_args(result: CompiledEffect, statement: fx.CompileStatement) -> None:
    """Name the entry's uniform parameter each argument binds (in order, as the runtime does)."""
    compiled = result.program(statement)
    if compiled is None:
        return
    uniforms = [prm for prm in compiled.ir.entry.params if prm.uniform]
    for arg, prm in zip(statement.args, uniforms, strict=False):
        arg.binds = prm.var.name


def _program_problems(
    result: CompiledEffect, statement: fx.CompileStatement, where: str, problems: list[str]
) -> bool:
    """Add what keeps ``statement``'s program from running; True if nothing does."""
    from cgpy.sema.arb_limits import ARB_PROFILES, unrollable_loop_problems

    key = result.key(statement)
    compiled = result.programs.get(key)
    if compiled is None:
        errors = result.program_errors.get(key) or []
        first = errors[0].message if errors else "cgpy does not compile this stage yet"
        problems.append(f"{where} does not compile: {first}")
        return False
    uniforms = [prm for prm in compiled.ir.entry.params if prm.uniform]
    if len(statement.args) > len(uniforms):
        problems.append(
            f"{where}: {len(statement.args)} arguments for {len(uniforms)} uniform parameters"
        )
        return False
    if statement.resolved_profile in ARB_PROFILES:
        found = unrollable_loop_problems(compiled.ir)
        problems.extend(f"{where} ({statement.resolved_profile}): {p}" for p in found)
        return not found
    return True
