"""The compiler options of a CgFX compile statement, read as NVIDIA's Cg runtime reads them.

``VertexProgram = compile arbvp1 "-posinv -O3" main(args);``: the runtime hands the string to
its compiler as command-line words (adjacent strings are joined with nothing between them, as
C joins them: ``"-O3" "-DX"`` is the one word ``-O3-DX``).  Measured with Cg 3.1's
``cgCreateEffectFromFile`` and ``cgGetProgramOptions`` (``tests/cgfx/cases/options_*.cgfx``
hold the verdicts):

* a word the compiler does not take (``-bogus``, ``-o``, ``-E``, ``-O4``, ``-unroll``
  without its value) rejects the whole file (``C9999: Bad options``): E3400 here, at the
  string;
* a word without a dash, and each comma-separated item of ``-po``/``-profileopts``, is a
  profile option; one the profile does not know is ignored with the runtime's C6504 warning:
  W3400 (``-posinv`` is the profile option ``PosInv``, which only ``arbvp1`` knows);
* ``-DNAME`` and ``-I`` are taken and change nothing: the effect file was preprocessed once,
  before any compile statement (``#ifdef NAME`` in the entry stays false): W3401;
* ``-nocode``/``-noentry`` leave the statement without a program: its techniques do not
  validate (``CompilerOptions.no_program``);
* ``PosInv`` on arbvp1 (``OPTION ARB_position_invariant``: the position comes from GL's
  fixed-function transform, not the program) is not applied by cgpy's runners, which draw the
  position the program writes: W3402 says so;
* the rest (``-O0``..``-O3``, ``-fastmath``, ``-unroll all``, ``-po version=130``, the ARB
  profiles' resource limits ...) choose how code is generated and change nothing cgpy draws.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import Span

#: words taken alone (cgc 3.1's, as the runtime accepts them in a compile statement)
FLAGS = frozenset({
    "-O", "-O0", "-O1", "-O2", "-O3", "-fx", "-nofx", "-longprogs", "-oglsl", "-glslWerror",
    "-nowarn", "-d3d", "-quiet", "-q", "-v", "--version", "-P", "-C", "-debug", "-nostdlib",
    "-fastmath", "-nofastmath", "-fastprecision", "-nofastprecision", "-bestprecision",
    "-strict", "-nostrict", "-no_uniform_blocks", "-posinv", "-nocode", "-noentry",
})  # fmt: skip
#: words that take the next word as their value: the values they allow (None: any)
VALUED: dict[str, re.Pattern[str] | None] = {
    "-unroll": re.compile(r"all|none|count=\d+"),
    "-ifcvt": re.compile(r"all|none|count=\d+"),
    "-inline": re.compile(r"all|none|count=\d+"),
    "-maxunrollcount": re.compile(r"\d+"),
    "-MaxInstInBasicBlock": re.compile(r"\d+"),
    "-bl": re.compile(r"pabo2?|std140"),
    "-bufferlayout": re.compile(r"pabo2?|std140"),
    "-po": None,
    "-profileopts": None,
    "-entry": None,
    "-profile": None,
}
#: the profile options each Mesa profile knows (``cgc -help``), by name before any ``=``
_GLSL = frozenset({"version", "userTexCoord", "ATI_draw_buffers", "EXT_gpu_shader4",
                   "ARB_draw_instanced", "ARB_uniform_buffer_object"})  # fmt: skip
PROFILE_OPTIONS: dict[str, frozenset[str]] = {
    "arbvp1": frozenset({"MaxLocalParams", "PosInv", "NumTemps", "MaxAddressRegs",
                         "MaxInstructions"}),
    "arbfp1": frozenset({"samplerconversion", "ATI_draw_buffers", "ARB_draw_buffers",
                         "pixel_center_integer", "origin_upper_left", "NumTemps",
                         "NumInstructionSlots", "MaxTexIndirections", "NumTexInstructionSlots",
                         "NumMathInstructionSlots", "MaxDrawBuffers", "MaxLocalParams"}),
    "glslv": _GLSL,
    "glslf": _GLSL,
}  # fmt: skip


@dataclass(frozen=True)
class CompilerOptions:
    """A compile statement's options, read."""

    #: the words, as the compiler gets them
    words: tuple[str, ...] = ()
    #: the profile options (``-po`` items and bare words), as written
    profile_options: tuple[str, ...] = ()
    #: ``PosInv``: the position is GL's fixed-function transform (arbvp1)
    position_invariant: bool = False
    #: the option that leaves the statement without a program (``-nocode``), if any
    no_program: str | None = None


def read_options(
    strings: list[str], profile: str | None, span: Span | None, diags: DiagnosticBag
) -> CompilerOptions:
    """The options of one compile statement for ``profile`` (the profile that runs, None
    where none does: then only the words are checked, as the runtime rejects a bad word for
    any profile)."""
    words = tuple("".join(strings).split())
    profile_options: list[str] = []
    no_program = None
    k = 0
    while k < len(words):
        word = words[k]
        k += 1
        if word in VALUED:
            allowed = VALUED[word]
            if k >= len(words):
                diags.error("E3400", f"compiler option '{word}' needs a value", span,
                            "the Cg runtime rejects the effect (C9999: Bad options)")  # fmt: skip
                break
            value = words[k]
            k += 1
            if allowed is not None and not allowed.fullmatch(value):
                diags.error("E3400", f"compiler option '{word} {value}': unknown value", span,
                            "the Cg runtime rejects the effect (C9999: Bad options)")  # fmt: skip
            elif word in ("-po", "-profileopts"):
                profile_options += [v for v in value.split(",") if v]
            continue
        if word.startswith("-D") and len(word) > 2 or word.startswith("-I"):
            if word == "-I" and k < len(words) and not words[k].startswith("-"):
                k += 1  # `-I dir`: the folder is the next word
            diags.warning(
                "W3401",
                f"compiler option '{word}' has no effect in an effect: the file is "
                "preprocessed once, before its compile statements",
                span,
                "use #define in the file, or cgpy's -D for the whole effect",
            )
            continue
        if word in FLAGS or word.startswith("-nowarn="):
            if word == "-posinv":
                profile_options.append("PosInv")
            elif word in ("-nocode", "-noentry"):
                no_program = word
            continue
        if not word.startswith("-"):
            profile_options.append(word)
            continue
        diags.error("E3400", f"unknown compiler option '{word}'", span,
                    "the Cg runtime rejects the effect (C9999: Bad options)")  # fmt: skip
    position_invariant = False
    known = PROFILE_OPTIONS.get(profile or "")
    for option in profile_options:
        name, _, value = option.partition("=")
        if known is not None and name not in known:
            diags.warning(
                "W3400",
                f"profile option '{name}' is not one of {profile}'s: the Cg runtime ignores it",
                span,
                f"{profile}'s options: {', '.join(sorted(known))}",
            )
        elif known is not None and name == "PosInv":
            position_invariant = value.strip() not in ("0", "false")
    if position_invariant:
        diags.warning(
            "W3402",
            "profile option 'PosInv' (-posinv) is not applied: the runtime takes the position "
            "from GL's fixed-function transform, cgpy draws the one the program writes",
            span,
            "the two agree where the program writes mul(ModelViewProjection, position)",
        )
    return CompilerOptions(words, tuple(profile_options), position_invariant, no_program)
