"""``cgpy convert``: a Cg preset (or one Cg shader) as RetroArch GLSL or slang files.

Each pass's ``main_vertex`` and ``main_fragment`` are compiled as RetroArch's Cg driver compiles
them (``-DPARAMETER_UNIFORM`` and ``-D<alias>_ALIAS`` for the chain's aliases) and written by
the GLSL backend for a target with RetroArch's names (``backends.glsl.libretro``): the target
seam, not text patched afterwards.  The two stages go into one file the way each driver reads
one:

- ``glsl-retroarch``: ``#version 130`` (RetroArch's GLES driver makes it ``#version 300 es``),
  the ``#pragma parameter`` lines, then ``#if defined(VERTEX)`` / ``#elif defined(FRAGMENT)``;
- ``slang``: ``#version 450``, ``#pragma name`` (the pass's alias), ``#pragma parameter``, the
  UBO, push constants and samplers both stages share, then ``#pragma stage vertex`` and
  ``#pragma stage fragment``.

A preset becomes a ``.glslp`` / ``.slangp`` with the same keys (``glslp``) beside a
``shaders/`` folder, its LUT images copied into ``textures/``.  Nothing is written unless every
pass converts (``write_output``).
"""

from __future__ import annotations

from pathlib import Path

from cgpy.api import CompiledProgram
from cgpy.backends.glsl.hostblocks import declare_host
from cgpy.backends.glsl.libretro import UNFED, RetroArchNames
from cgpy.backends.glsl.reflection import GlslOutput
from cgpy.backends.glsl.targets import RETROARCH_TARGETS
from cgpy.core import dataclass as dc
from cgpy.core.dataclass import dataclass, field
from cgpy.core.diagnostics import CgError, Diagnostic, DiagnosticBag, Severity, error
from cgpy.core.source import SourceRegistry
from cgpy.formats.retroarch.glslp import write_preset
from cgpy.frontend.pragmas import PragmaParameter
from cgpy.ir.nodes import Direction, Variability
from cgpy.runtime.chain.spec import ChainSpec, PassSpec

#: ``--to`` → (file suffix of a pass, of the preset)
SUFFIXES = {"glsl-retroarch": (".glsl", ".glslp"), "slang": (".slang", ".slangp")}


@dataclass
class Conversion:
    """What ``convert`` made: files by their path in the output folder."""

    texts: dict[str, str] = field(default_factory=dict)
    #: LUT images: path in the output folder → the file they are copied from
    copies: dict[str, str] = field(default_factory=dict)
    #: the pass files, in pass order
    passes: list[str] = field(default_factory=list)
    #: the preset file (None for a bare shader)
    preset: str | None = None


def _pass_file(stem: str, suffix: str, taken: set[str], preset: bool) -> str:
    name = f"shaders/{stem}{suffix}" if preset else f"{stem}{suffix}"
    n = 1
    while name in taken:
        n += 1
        name = f"shaders/{stem}-{n}{suffix}" if preset else f"{stem}-{n}{suffix}"
    taken.add(name)
    return name


def cgpy_compile(
    spec: PassSpec, entry: str, defines: dict[str, str], arithmetic: str = "arbfp1"
) -> CompiledProgram:
    """One entry of a pass's shader, compiled as RetroArch's Cg driver compiles it (its
    division and square root as ``arithmetic``'s profiles compute them, as ``cgpy run``)."""
    import cgpy

    return cgpy.compile(spec.shader, entry=entry, defines=defines, arithmetic=arithmetic)


#: how ``convert_pass`` compiles (a sweep over many targets may share the programs)
_compile = cgpy_compile


def _unbound(
    program: CompiledProgram,
    out: GlslOutput,
    names: RetroArchNames,
    stage: str,
    diags: DiagnosticBag,
) -> None:
    """W3650/W3651 for the leaves RetroArch sets nothing for."""
    ir = program.ir
    for leaf in ir.interface:
        if leaf.variability is Variability.UNIFORM:
            hv = names.uniform(leaf, ir)
            if hv is not None and hv.name is None:
                diags.warning(
                    "W3650",
                    f"{stage} uniform {leaf.cg_name}: RetroArch sets nothing of this name; "
                    "converted as its default (0 without one), which it reads there too",
                    leaf.span,
                )
            elif (
                hv is not None and "." in leaf.cg_name and hv.name == leaf.cg_name.replace(".", "_")
            ):
                diags.warning(
                    "W3650",
                    f"{stage} sampler {leaf.cg_name}: RetroArch binds no texture of this name "
                    f"({names.dialect} driver); it reads whatever unit it is left on",
                    leaf.span,
                )
        elif leaf.direction is Direction.IN and (leaf.binding or leaf.semantic):
            hv = names.attribute(leaf, ir)
            if hv is not None and hv.name is None and hv.constant == UNFED:
                diags.warning(
                    "W3651",
                    f"vertex input {leaf.cg_name}: RetroArch feeds no attribute here; "
                    "converted as (0, 0, 0, 1), what the unfed attribute reads",
                    leaf.span,
                )


def _header(source: str, index: int, count: int, preset: bool) -> str:
    where = f"pass {index} of {count} of a preset" if preset else "a shader"
    return f"// Converted by cgpy from {Path(source).name} ({where}); edit the Cg, not this."


def _glsl_file(v: GlslOutput, f: GlslOutput, params: list[str], header: str) -> str:
    lines = [RETROARCH_TARGETS["glsl-retroarch"].version, header]
    lines += params
    lines += ["", "#if defined(VERTEX)", "", v.text.rstrip(), "", "#elif defined(FRAGMENT)", ""]
    lines += [f.text.rstrip(), "", "#endif"]
    return "\n".join(lines) + "\n"


def _slang_file(v: GlslOutput, f: GlslOutput, params: list[str], header: str, alias: str) -> str:
    lines = [RETROARCH_TARGETS["slang"].version, header]
    if alias:
        lines.append(f"#pragma name {alias}")
    lines += params
    shared = declare_host([*v.reflection.host.values(), *f.reflection.host.values()])
    lines += ["", *"\n".join(shared).splitlines()]
    lines += ["", "#pragma stage vertex", "", v.text.rstrip(), ""]
    lines += ["#pragma stage fragment", "", f.text.rstrip()]
    return "\n".join(lines) + "\n"


def pragma_line(p: PragmaParameter) -> str:
    """A ``#pragma parameter`` line RetroArch reads back as ``p``."""
    return (
        f'#pragma parameter {p.name} "{p.label}" {p.default!r} {p.minimum!r} {p.maximum!r} '
        f"{p.step!r}"
    )


def _located(index: int, spec: PassSpec, entry: str, to: str, e: CgError,
             sources: SourceRegistry) -> CgError:  # fmt: skip
    head = Diagnostic(
        Severity.ERROR,
        "E3650",
        f"pass {index} ({Path(spec.shader).name}, {entry}) cannot be converted to {to}: "
        "cgpy's errors follow",
        spec.span("shader"),
    )
    # the registry reads the Cg files the spans name on demand
    return CgError([head, *e.diagnostics], sources)


def convert_pass(
    chain: ChainSpec,
    index: int,
    to: str,
    diags: DiagnosticBag,
    sources: SourceRegistry,
    arithmetic: str = "arbfp1",
) -> str:
    """The converted file of pass ``index``.  Raises CgError (E3650 at the preset line, then
    cgpy's own errors) where the pass does not compile or convert."""
    spec = chain.passes[index]
    aliases = tuple(p.alias for p in chain.passes)
    defines = {"PARAMETER_UNIFORM": "1"}
    for alias in aliases:
        if alias:
            defines[f"{alias}_ALIAS"] = "1"
    entries = (("main_vertex", "vertex"), ("main_fragment", "fragment"))
    programs: list[CompiledProgram] = []
    for entry, _ in entries:
        try:
            programs.append(_compile(spec, entry, defines, arithmetic))
        except CgError as e:
            raise _located(index, spec, entry, to, e, sources) from None
    # the #pragma parameter lines, as the compiler read them (vertex first, a name once)
    params: dict[str, PragmaParameter] = {}
    for program in programs:
        for p in program.pragma_parameters:
            params.setdefault(p.name, p)
    names = RetroArchNames(
        "slang" if to == "slang" else "glsl",
        pass_index=index,
        aliases=aliases,
        luts=frozenset(lut.name for lut in chain.luts),
        parameters=frozenset(params),
    )
    target = dc.replace(RETROARCH_TARGETS[to], names=names)
    outputs: list[GlslOutput] = []
    for program, (entry, stage) in zip(programs, entries, strict=True):
        try:
            out = program.glsl_output(target, standalone=False)
        except CgError as e:
            raise _located(index, spec, entry, to, e, sources) from None
        diags.items.extend(program.diagnostics)
        _unbound(program, out, names, stage, diags)
        outputs.append(out)
    v, f = outputs
    header = _header(spec.shader, index, len(chain.passes), chain.source is not None)
    lines = [pragma_line(p) for p in params.values()]
    if to == "slang":
        return _slang_file(v, f, lines, header, spec.alias)
    return _glsl_file(v, f, lines, header)


def convert(
    path: str | Path,
    to: str,
    diags: DiagnosticBag,
    sources: SourceRegistry,
    arithmetic: str = "arbfp1",
) -> Conversion:
    """Convert the preset (``.cgp``) or shader (``.cg``) at ``path`` to ``to``
    (``glsl-retroarch`` or ``slang``), its arithmetic ``arithmetic``'s (``cgpy.sema.
    arithmetic``: by default what RetroArch's Cg driver computed on Mesa, as ``cgpy run``).
    Raises CgError listing what fails; writes nothing."""
    from cgpy.formats.retroarch.preset import load_preset

    if to not in SUFFIXES:
        raise error("E3652", f"unknown conversion target '{to}' (one of {', '.join(SUFFIXES)})")
    path = Path(path)
    suffix, preset_suffix = SUFFIXES[to]
    if path.suffix.lower() == ".cgp":
        chain = load_preset(path, diags, sources)
        is_preset = True
    elif path.suffix.lower() == ".cg":
        if not path.is_file():
            raise error("E3651", f"'{path}' does not exist or is not a file")
        chain = ChainSpec.single(str(path))
        is_preset = False
    else:
        raise error("E3651", f"'{path}': cgpy convert takes a .cgp preset or a .cg shader")
    result = Conversion()
    taken: set[str] = set()
    failures: list[CgError] = []
    for i, spec in enumerate(chain.passes):
        try:
            text = convert_pass(chain, i, to, diags, sources, arithmetic)
        except CgError as e:
            failures.append(e)
            continue
        name = _pass_file(Path(spec.shader).stem, suffix, taken, is_preset)
        result.texts[name] = text
        result.passes.append(name)
    if failures:
        raise CgError([d for e in failures for d in e.diagnostics], sources)
    if is_preset:
        luts: dict[str, str] = {}
        for lut in chain.luts:
            name = _pass_file(Path(lut.path).stem, Path(lut.path).suffix, taken, True)
            name = "textures/" + name.removeprefix("shaders/")
            luts[lut.name] = name
            result.copies[name] = lut.path
        result.preset = path.stem + preset_suffix
        result.texts[result.preset] = write_preset(chain, result.passes, luts)
    return result


def write_output(result: Conversion, directory: str | Path) -> list[str]:
    """Write ``result`` into ``directory``: a folder that does not exist is made whole (beside
    it, then renamed into place); into one that exists each file is written atomically.  Every
    LUT is read before anything is written.  Returns the paths written."""
    import os
    import shutil
    import tempfile

    from cgpy.core.files import write_error, write_file

    out = Path(directory)
    if out.exists() and not out.is_dir():
        raise error("E3653", f"-o {directory}: it exists and is not a folder")
    data: dict[str, bytes] = {name: text.encode() for name, text in result.texts.items()}
    for name, src in result.copies.items():
        try:
            data[name] = Path(src).read_bytes()
        except OSError as e:
            raise error("E3653", f"cannot read LUT image '{src}': {e.strerror or e}") from None
    written = [str(out / name) for name in data]
    if out.is_dir():
        for name, raw in data.items():
            write_file(out / name, raw, make_parents=True)
        return written
    parent = out.parent if str(out.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=parent))
    except OSError as e:
        raise write_error(out, e) from None
    try:
        for name, raw in data.items():
            write_file(tmp / name, raw, make_parents=True)
        os.chmod(tmp, 0o777 & ~_umask())
        os.replace(tmp, out)
    except BaseException as e:
        shutil.rmtree(tmp, ignore_errors=True)
        if isinstance(e, OSError):
            raise write_error(out, e) from None
        raise
    return written


def _umask() -> int:
    from cgpy.core.files import current_umask

    return current_umask()
