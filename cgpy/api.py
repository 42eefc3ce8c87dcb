"""``cgpy.compile``: Cg source in, a checked program with its GLSL and its parameters out."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING

from cgpy.core.diagnostics import CgError, Diagnostic, DiagnosticBag
from cgpy.core.source import SourceRegistry
from cgpy.core.stack import run_deep
from cgpy.ir import nodes as ir
from cgpy.ir.nodes import InterfaceVar, Stage  # the field `ir` hides the module in the class

if TYPE_CHECKING:
    from cgpy.backends.glsl.reflection import GlslOutput, Reflection
    from cgpy.backends.glsl.targets import Target
    from cgpy.frontend.pragmas import PragmaParameter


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
    _glsl: dict[str, GlslOutput] = field(default_factory=dict, repr=False)

    @property
    def stage(self) -> Stage:
        return self.ir.stage

    @property
    def parameters(self) -> list[InterfaceVar]:
        """The interface leaves, as the Cg runtime's reflection lists them (no backend runs)."""
        return self.ir.interface

    def glsl_output(self, target: str | Target | None = None) -> GlslOutput:
        """GLSL text and reflection for ``target`` (``glsl``, ``glsl-es``, ...; None: ``glsl``),
        made once per target.  Raises ``CgError`` where the target cannot express the program."""
        from cgpy.backends.glsl.targets import get_target
        from cgpy.backends.glsl.writer import emit

        t = get_target(target)
        if t.name not in self._glsl:
            try:
                self._glsl[t.name] = run_deep(emit, self.ir, t)
            except CgError as e:
                if e.sources is not None:
                    raise
                raise CgError(e.diagnostics, self.sources) from None  # quote the source line
        return self._glsl[t.name]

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


def _looks_like_path(text: str | Path) -> bool:
    if isinstance(text, Path):
        return True
    return "\n" not in text and "{" not in text and len(text) < 4096


def compile(  # noqa: A001 - the public name the API promises
    source: str | Path,
    entry: str = "main",
    stage: str | ir.Stage | None = None,
    defines: dict[str, str] | None = None,
    include_dirs: list[str] | None = None,
    werror: bool = False,
    name: str | None = None,
) -> CompiledProgram:
    """Compile ``source`` (a path, or Cg text) for one entry point.

    Raises ``CgError`` (with every diagnostic) if the program has errors; warnings are on the
    returned program's ``diagnostics``.  The passes run on a thread with a large stack
    (``core/stack.py``), so that the deepest program ``frontend/limits.py`` allows fits.
    """
    return run_deep(_compile, source, entry, stage, defines, include_dirs, werror, name)


def _compile(
    source: str | Path,
    entry: str,
    stage: str | ir.Stage | None,
    defines: dict[str, str] | None,
    include_dirs: list[str] | None,
    werror: bool,
    name: str | None,
) -> CompiledProgram:
    from cgpy.frontend.limits import MAX_SOURCE_BYTES
    from cgpy.frontend.parser import parse
    from cgpy.frontend.preprocess import preprocess
    from cgpy.frontend.reading import SourceTooLarge, read_source
    from cgpy.sema.checker import Checker
    from cgpy.sema.entry import build_program
    from cgpy.sema.primitives import attrib_array_size
    from cgpy.sema.reachability import relax_uncalled

    diags = DiagnosticBag(werror=werror)
    sources = SourceRegistry()
    if _looks_like_path(source):
        path = str(source)
        try:
            if Path(path).is_dir():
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
    if isinstance(stage, str):
        try:
            stage = ir.Stage(stage)
        except ValueError:
            names = ", ".join(s.value for s in ir.Stage)
            diags.error("E3003", f"unknown stage '{stage}' (one of {names})")
            raise CgError(diags.items, sources) from None
    pre = preprocess(text, path, diags, sources, defines, include_dirs)
    program = None
    if not diags.has_errors:
        unit = parse(pre, diags)
        if unit is not None:
            checker = Checker(diags)
            checker.attrib_array_size = attrib_array_size(unit, entry, stage)
            checker.check_unit(unit)
            relax_uncalled(checker, entry)
            program = build_program(checker, entry, stage, diags, path)
    if diags.has_errors or program is None:
        raise CgError(_ordered(diags.items), sources)
    return CompiledProgram(
        program, _ordered(diags.items), sources, path, entry, list(pre.parameters)
    )


def _ordered(items: list[Diagnostic]) -> list[Diagnostic]:
    def key(d: Diagnostic) -> tuple[str, int, int]:
        if d.span is None:
            return ("~", 0, 0)
        return (d.span.file, d.span.line, d.span.col)

    return sorted(items, key=key)
