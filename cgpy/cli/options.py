"""Command-line options shared by several subcommands, and how the runtime's messages read here.

Compiler flags (``-D``, ``-I``), ``WIDTHxHEIGHT`` sizes, and the drawing options (``--backend``,
``--precision``, ``--check``, ``--quality``) mapped onto the runtime's ``RenderOptions``.  The
runtime names the settings a user gives in its own words (``cgpy.runtime.options.Worded``);
``flag_words``, ``flag_diagnostics`` and ``render_error`` say them as this command line's
flags (``FLAG_NAMES``), as every subcommand prints them.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence

from cgpy.core.dataclass import replace
from cgpy.core.diagnostics import CgError, Diagnostic, DiagnosticBag

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Any, NoReturn

    from cgpy.runtime.options import RenderOptions

# the runtime's settings (cgpy.runtime.options, .quality) are imported by the functions that use
# them: `cgpy compile` uses none, and would import the runtime package for nothing


def help_width() -> int:
    """The width argparse's help formatter takes (``shutil.get_terminal_size``'s columns: the
    ``COLUMNS`` variable, else the terminal's, else 80), without importing ``shutil``."""
    try:
        columns = int(os.environ.get("COLUMNS", "0"))
    except ValueError:
        columns = 0
    if columns <= 0:
        try:
            columns = os.get_terminal_size(sys.__stdout__.fileno()).columns  # type: ignore[union-attr]
        except (AttributeError, ValueError, OSError):
            columns = 0
    return (columns or 80) - 2  # argparse keeps two columns free


class CommandParser(argparse.ArgumentParser):
    """cgpy's ``ArgumentParser``: the help as wide as argparse's own, and a usage error in one
    line after the usage.  (Here, not in ``cli.main``: a ``cgpy compile`` that a server
    answers imports ``cli.main`` but not argparse.)"""

    def _get_formatter(self) -> argparse.HelpFormatter:
        # argparse makes a formatter for every add_argument (to check its metavar), and a
        # formatter given no width imports shutil (with tempfile's and the compression
        # modules' cost) for the terminal's: ~4 ms of a `cgpy compile` process
        make: Any = self.formatter_class  # typeshed's protocol names prog alone
        formatter: argparse.HelpFormatter = make(prog=self.prog, width=help_width())
        return formatter

    def error(self, message: str) -> NoReturn:
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def add_compiler_options(p: argparse._ActionsContainer) -> None:
    """``-D`` and ``-I`` on a parser or on one of its argument groups."""
    p.add_argument(
        "-D",
        dest="defines",
        action="append",
        default=[],
        metavar="NAME[=VALUE]",
        help="define a preprocessor macro",
    )
    p.add_argument(
        "-I",
        dest="include_dirs",
        action="append",
        default=[],
        metavar="DIR",
        help="add a folder to the #include search path",
    )


def add_interface_option(p: argparse._ActionsContainer) -> None:
    """``--interface NAME=STRUCT``: what cgCreateParameter and cgConnectParameter do at run
    time, binding an interface-typed uniform to the struct that implements it."""
    p.add_argument(
        "--interface",
        dest="interfaces",
        action="append",
        default=[],
        metavar="NAME=STRUCT[,STRUCT...]",
        type=_interface_item,
        help="bind the interface-typed uniform NAME to a struct type (or an interface array "
        "to global struct instances, in order)",
    )


def _interface_item(text: str) -> str:
    """An argparse type: ``NAME=STRUCT[,STRUCT...]`` (a usage error, exit 2, where not)."""
    name, _, value = text.partition("=")
    if not name.strip() or not any(v.strip() for v in value.split(",")):
        raise argparse.ArgumentTypeError(f"expected NAME=STRUCT[,STRUCT...], got '{text}'")
    return text


def interfaces(args: argparse.Namespace) -> dict[str, str | list[str]]:
    """The ``--interface`` bindings (each checked by ``_interface_item`` when parsed)."""
    out: dict[str, str | list[str]] = {}
    for item in getattr(args, "interfaces", None) or []:
        name, _, value = item.partition("=")
        parts = [v.strip() for v in value.split(",") if v.strip()]
        out[name.strip()] = parts if len(parts) > 1 else parts[0]
    return out


#: why ``--interface`` is not applied to an effect, or to a RetroArch chain (W1411)
EFFECT_CONNECTS = "an effect connects its interface parameters itself (in the file)"
CHAIN_BINDS_NONE = "the passes of a RetroArch preset are compiled as RetroArch compiles them"


def interface_warnings(
    args: argparse.Namespace, programs: Sequence[Any], not_applied: str | None = None
) -> list[Diagnostic]:
    """W1411 for each ``--interface`` binding that changes nothing: one the command does not
    apply (``not_applied`` says why: an effect connects its interface parameters itself), and
    one whose name is no interface-typed uniform that a program of ``programs`` (each a
    ``CompiledProgram``) uses, as a misspelt name is, which would otherwise pass unnoticed."""
    given = interfaces(args)
    if not given:
        return []
    bag = DiagnosticBag(werror=bool(getattr(args, "werror", False)))
    used = {b.name for p in programs for b in p.ir.interface_bindings}
    for name, value in given.items():
        item = f"--interface {name}={value if isinstance(value, str) else ','.join(value)}"
        if not_applied is not None:
            bag.warning("W1411", f"{item} is not applied: {not_applied}")
        elif name not in used:
            bag.warning(
                "W1411",
                f"{item} binds nothing: no program uses an interface-typed uniform '{name}'",
                None,
                *([f"the interface-typed uniforms: {', '.join(sorted(used))}"] if used else []),
            )
    return bag.items


def positive_int(text: str) -> int:
    """An argparse type: a whole number of at least 1."""
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got '{text}'") from None
    if n < 1:
        raise argparse.ArgumentTypeError("must be at least 1")
    return n


def defines(args: argparse.Namespace) -> dict[str, str]:
    """``-D`` as cgc reads it: ``-DNAME`` is ``NAME`` defined as 1, ``-DNAME=`` as nothing."""
    out: dict[str, str] = {}
    for d in args.defines:
        name, eq, value = d.partition("=")
        out[name] = value if eq else "1"
    return out


def size_type(lo: int, hi: int) -> Callable[[str], tuple[int, int]]:
    """An argparse type for ``WIDTHxHEIGHT`` with each side in ``lo..hi``."""

    def parse(text: str) -> tuple[int, int]:
        parts = text.lower().split("x")
        try:
            w, h = (int(p) for p in parts)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT, got '{text}'") from None
        if w < lo or h < lo or w > hi or h > hi:
            raise argparse.ArgumentTypeError(f"size {w}x{h} out of range ({lo}..{hi})")
        return w, h

    return parse


# ----------------------------------------------------------------------------- drawing options


def add_backend_options(p: argparse.ArgumentParser) -> None:
    """``--backend``, ``--precision`` and ``--check`` (``cgpy run``)."""
    from cgpy.runtime.options import BACKENDS, GPU_MODELS, PRECISION_CHOICES

    g = p.add_argument_group("backend")
    g.add_argument(
        "--backend",
        choices=BACKENDS,
        default="auto",
        help="gpu: GLSL on OpenGL; numpy: the NumPy backend on the CPU, the same pixels on any "
        "machine; auto (default): the GPU where an OpenGL context can be made, else NumPy",
    )
    g.add_argument(
        "--precision",
        choices=PRECISION_CHOICES,
        default=None,
        help="NumPy backend arithmetic: float32 (default, as the GPU), float64, float16 "
        "(everything in half), half (Cg's half/fixed in float16, float in float32)",
    )
    g.add_argument(
        "--gpu-model",
        choices=GPU_MODELS,
        default="auto",
        help="NumPy backend: whose free choices in texture filtering, mipmap level selection "
        "and colour rounding it copies: llvmpipe (Mesa's software GL), nvidia (measured on an "
        "H100), exact (float64-correct, rounded to float32); auto (default): llvmpipe's",
    )
    g.add_argument(
        "--check",
        action="store_true",
        help="NumPy backend: count the NaN/Inf fragments, print the Cg lines that produced "
        "them first, and write a mask image beside the output (NAME.nonfinite.png)",
    )


def add_quality_option(p: argparse.ArgumentParser) -> None:
    """``--quality draft|default|reference`` (``cgpy.runtime.quality``)."""
    from cgpy.runtime.quality import QUALITIES

    p.add_argument(
        "--quality",
        choices=QUALITIES,
        default=None,
        help="refine the picture: draft (teapot 16 subdivisions), default (32 subdivisions, "
        "16 samples per pixel), reference (that in float64 on the NumPy backend); without it, "
        "GLUT's teapot and one sample, as the lab drew",
    )


def render_options(args: argparse.Namespace) -> RenderOptions:
    """The drawing options the flags ask for (absent flags: the defaults)."""
    from cgpy.runtime.options import RenderOptions

    return RenderOptions(
        backend=getattr(args, "backend", None) or "auto",
        precision=getattr(args, "precision", None),
        check=bool(getattr(args, "check", False)),
        quality=getattr(args, "quality", None),
        gpu_model=getattr(args, "gpu_model", None) or "auto",
    )


# ----------------------------------------------------------------------------- messages

#: how the runtime's settings are spelled on the command line (``cgpy.runtime.options``)
FLAG_NAMES: dict[str, str] = {
    "uniform": "--uniform",
    "state": "--state",
    "normalize": "--normalize",
    "texture": "--texture",
    "attribute": "--attribute",
    "orbit_light": "--orbit-light",
    "output": "-o",
    "backend": "--backend",
    "precision": "--precision",
    "check": "--check",
    "quality": "--quality",
    "gpu_model": "--gpu-model",
}


def flag_words(text: str) -> str:
    """A runtime message with its settings named as the command line's flags."""
    from cgpy.runtime.options import reword

    return reword(text, FLAG_NAMES)


def flag_diagnostics(diagnostics: Sequence[Diagnostic]) -> list[Diagnostic]:
    return [
        replace(d, message=flag_words(d.message), notes=tuple(flag_words(n) for n in d.notes))
        for d in diagnostics
    ]


def render_error(e: CgError) -> str:
    """``e`` rendered as the command line prints it: settings named as flags."""
    return CgError(flag_diagnostics(e.diagnostics), e.sources).render()
