"""The verdict on one input, decided inside a worker process (``pool.py`` adds HANG and MEMORY).

``ok``          the program compiled (and each GLSL target's output was checked, see ``glsl``);
``diagnostic``  a ``CgError`` whose errors are located (a file:line:col) where a place exists;
``INTERNAL``    any other exception, or an error without a place where the source has one.

An INTERNAL verdict carries a signature: the exception type and the innermost cgpy frame (file
and function), so that one bug counts once however many inputs hit it.
"""

from __future__ import annotations

import argparse
import functools
import os
import shutil
import subprocess
import tempfile
import traceback
from dataclasses import dataclass, field
from pathlib import Path

OK, DIAGNOSTIC, INTERNAL, HANG, MEMORY = "ok", "diagnostic", "INTERNAL", "HANG", "MEMORY"
BAD = (INTERNAL, HANG, MEMORY)

#: codes about the whole input (a file that cannot be read, an entry that is missing), which
#: have no place in the source to point at
UNLOCATED_OK = {"E0005", "E2001", "E2002", "E3001", "E3002", "E3003"}


@dataclass
class Verdict:
    verdict: str
    #: INTERNAL: "ExceptionType at cgpy/path.py:function"; diagnostic: the first error code
    detail: str = ""
    codes: list[str] = field(default_factory=list)
    #: per GLSL target: "valid", "invalid: first line", "diagnostic CODE", "INTERNAL ..."
    glsl: dict[str, str] = field(default_factory=dict)
    stage: str | None = None
    #: how the input was made (the mutations), and cgc's verdict where it was asked
    how: str = ""
    cgc: str | None = None

    @property
    def bad(self) -> bool:
        broken = ("invalid", INTERNAL)
        return self.verdict in BAD or any(v.startswith(broken) for v in self.glsl.values())

    def signature(self) -> str:
        if self.verdict in BAD:
            return f"{self.verdict} {self.detail}"
        for target, v in sorted(self.glsl.items()):
            if v.startswith(INTERNAL):
                return f"{target} {v}"
            if v.startswith("invalid"):
                return f"{target} invalid GLSL"
        return self.verdict


def innermost(exc: BaseException) -> str:
    """``Type at cgpy/x/y.py:function`` for the deepest frame inside the cgpy package."""
    where = "?"
    for frame in traceback.extract_tb(exc.__traceback__):
        path = frame.filename.replace(os.sep, "/")
        if "/cgpy/" in path:
            where = "cgpy/" + path.rsplit("/cgpy/", 1)[1] + ":" + frame.name
    return f"{type(exc).__name__} at {where}"


@functools.cache
def glsl_targets() -> list[str]:
    """The GLSL targets ``cgpy compile --target`` offers (found at run time: the list grows;
    once per process, since building the CLI's parser imports every subcommand)."""
    from cgpy.cli.main import build_parser

    parser = build_parser()
    for action in parser._actions:  # argparse keeps sub-commands here
        if isinstance(action, argparse._SubParsersAction):
            compile_parser = action.choices["compile"]
            for option in compile_parser._actions:
                if "--target" in option.option_strings:
                    return [t for t in option.choices or () if t.startswith("glsl")]
    return ["glsl"]


def warm() -> None:
    """Import what judging needs and compile once, so that workers forked after this start
    with it all in place (the parser's tables, the lazy imports, the target list)."""
    import cgpy

    cgpy.compile("float4 main() : COLOR { return 1; }").glsl  # noqa: B018 - made for its cost
    glsl_targets()


def validate_glsl(text: str, stage: str, target: str) -> str:
    """glslangValidator's verdict on ``text``: "valid" or "invalid: its first error"."""
    return validate_many({target: text}, stage)[target]


def validate_many(texts: dict[str, str], stage: str) -> dict[str, str]:
    """glslangValidator's verdict on each target's text.  It compiles the files named on one
    command line separately (no linking without ``-l``), so the targets that take the same
    options share one run; only where that run fails is each file asked about alone, for its
    own first error (one process per target was most of a fuzz input's time).  A text asked
    about before gets its earlier verdict."""
    tool = shutil.which("glslangValidator")
    if tool is None:
        return {t: "unchecked (no glslangValidator)" for t in texts}
    ext = {"vertex": "vert", "geometry": "geom", "tess-control": "tesc",
           "tess-eval": "tese"}.get(stage, "frag")  # fmt: skip
    verdicts: dict[str, str] = {}
    asked: dict[str, tuple[str, bool, str]] = {}  # target -> its key in _VALIDATED
    with tempfile.TemporaryDirectory() as d:
        groups: dict[bool, list[tuple[str, Path]]] = {}
        for i, (target, text) in enumerate(texts.items()):
            key = (ext, "vulkan" in target, text)
            known = _VALIDATED.get(key)
            if known is not None:
                verdicts[target] = known
                continue
            asked[target] = key
            path = Path(d) / f"shader{i}.{ext}"
            path.write_text(text)
            groups.setdefault("vulkan" in target, []).append((target, path))
        for vulkan, members in groups.items():
            if len(members) > 1 and _glslang(tool, [p for _, p in members], vulkan, d)[0] == 0:
                verdicts.update((target, "valid") for target, _ in members)
                continue
            for target, path in members:
                rc, stdout = _glslang(tool, [path], vulkan, d)
                if rc == 0:
                    verdicts[target] = "valid"
                else:
                    errors = [ln for ln in stdout.splitlines() if "ERROR" in ln]
                    verdicts[target] = "invalid: " + (errors[0] if errors else stdout.strip()[:200])
    if len(_VALIDATED) > _VALIDATED_SIZE:
        _VALIDATED.clear()
    _VALIDATED.update((key, verdicts[target]) for target, key in asked.items())
    return {t: verdicts[t] for t in texts}


#: glslangValidator's verdict by (file suffix, Vulkan or not, text), per process: mutants of
#: one seed often compile to the same GLSL (a mutation in a comment or in a function the entry
#: never calls), and a glslangValidator run costs more than a compile
_VALIDATED: dict[tuple[str, bool, str], str] = {}
_VALIDATED_SIZE = 5_000


def _glslang(tool: str, paths: list[Path], vulkan: bool, folder: str) -> tuple[int, str]:
    cmd = [tool, *map(str, paths)]
    if vulkan:
        cmd = [tool, "-V", "-o", str(Path(folder) / "out.spv"), *map(str, paths)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=30)
    return r.returncode, r.stdout


def judge(path: str, entry: str, include_dirs: list[str], glsl: bool = True) -> Verdict:
    """Compile ``path`` for ``entry`` and, when it compiles, each GLSL target."""
    import cgpy
    from cgpy.core.diagnostics import CgError

    try:
        program = cgpy.compile(path, entry=entry, include_dirs=include_dirs)
    except CgError as e:
        errors = [d for d in e.diagnostics if d.is_error]
        codes = [d.code for d in errors]
        unlocated = [d.code for d in errors if d.span is None and d.code not in UNLOCATED_OK]
        if not errors:
            return Verdict(INTERNAL, "CgError without an error", codes)
        if unlocated:
            return Verdict(INTERNAL, f"unlocated {unlocated[0]}", codes)
        return Verdict(DIAGNOSTIC, codes[0], codes)
    except MemoryError:
        return Verdict(MEMORY, "MemoryError")
    except RecursionError as e:
        return Verdict(INTERNAL, innermost(e))
    except Exception as e:  # noqa: BLE001 - that is what the harness looks for
        return Verdict(INTERNAL, innermost(e))
    stage = program.stage.value
    result = Verdict(OK, stage=stage)
    if glsl:
        texts: dict[str, str] = {}
        for target in glsl_targets():
            text, verdict = _target_text(program, target)
            if text is not None:
                texts[target] = text
            else:
                result.glsl[target] = verdict
        result.glsl.update(validate_many(texts, stage) if texts else {})
        result.glsl = {t: result.glsl[t] for t in glsl_targets()}
    return result


def _target_text(program, target: str) -> tuple[str | None, str]:  # type: ignore[no-untyped-def]
    """The program's GLSL for ``target`` (``CompiledProgram.glsl_output``, what ``cgpy compile
    --target`` writes), or None and the verdict where there is none."""
    from cgpy.core.diagnostics import CgError

    try:
        return program.glsl_output(target).text, ""
    except CgError as e:
        return None, f"diagnostic {e.diagnostics[0].code if e.diagnostics else '?'}"
    except MemoryError:
        return None, f"{INTERNAL} MemoryError"
    except Exception as e:  # noqa: BLE001
        return None, f"{INTERNAL} {innermost(e)}"
