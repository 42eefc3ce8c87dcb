"""The two shaders RetroArch's drivers make of one converted file, made the same way.

- GLSL (``gl_glsl_compile_shader`` in gfx/drivers_shader/shader_glsl.c): the ``#pragma
  parameter`` lines become spaces; the ``#version`` number is read and the text goes on after
  it; each stage's source is that version line (``#version 100`` / ``300 es`` on GLES for
  versions below / from 130), ``#define VERTEX`` or ``#define FRAGMENT``, ``#define
  PARAMETER_UNIFORM``, one ``#define <alias>_ALIAS`` per alias, then the rest.
- slang (``slang_preprocess.cpp``): the lines before the first ``#pragma stage`` go to both
  stages, each ``#pragma stage`` section to its own; the ``#pragma`` lines the preprocessor
  reads (``name``, ``parameter``, ``format``, ``stage``) are not passed on.

Used to validate converted files with glslangValidator and to draw them (the test host).
"""

from __future__ import annotations

import re

_VERSION = re.compile(r"#version[ \t]+(\d+)")
_PARAMETER = re.compile(r"^[ \t]*#pragma parameter.*$", re.MULTILINE)
_SLANG_PRAGMA = re.compile(r"^\s*#pragma\s+(name|parameter|format|stage)\b")


def glsl_stage(text: str, stage: str, es: bool = False, aliases: tuple[str, ...] = ()) -> str:
    """The source RetroArch's GL (``es``: GLES) driver compiles for ``stage`` of ``text``."""
    text = _PARAMETER.sub(lambda m: " " * len(m.group()), text)
    m = _VERSION.search(text)
    version = ""
    if m is not None:
        number = int(m.group(1))
        if es:
            version = "#version 100\n" if number < 130 else "#version 300 es\n"
        else:
            version = f"#version {number}\n"
        text = text[m.end() :]
    define = "#define VERTEX\n" if stage == "vertex" else "#define FRAGMENT\n"
    aliases_text = "".join(f"#define {a}_ALIAS\n" for a in aliases if a)
    return version + define + "#define PARAMETER_UNIFORM\n" + aliases_text + text


def slang_stages(text: str) -> dict[str, str]:
    """``{"vertex": ..., "fragment": ...}`` as RetroArch's slang preprocessor splits ``text``."""
    shared: list[str] = []
    stages: dict[str, list[str]] = {}
    current: list[str] | None = None
    for line in text.splitlines():
        m = re.match(r"^\s*#pragma\s+stage\s+(\w+)", line)
        if m is not None:
            current = stages.setdefault(m.group(1), [])
            continue
        if _SLANG_PRAGMA.match(line):
            line = ""
        (shared if current is None else current).append(line)
    return {
        stage: "\n".join(shared + stages.get(stage, [])) + "\n" for stage in ("vertex", "fragment")
    }
