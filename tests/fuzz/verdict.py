"""The verdict on one input, decided inside a worker process (``pool.py`` adds HANG and MEMORY).

``ok``          the program compiled (and each GLSL target's output was checked, see ``glsl``);
``diagnostic``  a ``CgError`` whose errors are located (a file:line:col) where a place exists;
``INTERNAL``    any other exception, or an error without a place where the source has one.

An INTERNAL verdict carries a signature: the exception type and the innermost cgpy frame (file
and function), so that one bug counts once however many inputs hit it.
"""

from __future__ import annotations

import argparse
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


def glsl_targets() -> list[str]:
    """The GLSL targets ``cgpy compile --target`` offers (found at run time: the list grows)."""
    from cgpy.cli.main import build_parser

    parser = build_parser()
    for action in parser._actions:  # argparse keeps sub-commands here
        if isinstance(action, argparse._SubParsersAction):
            compile_parser = action.choices["compile"]
            for option in compile_parser._actions:
                if "--target" in option.option_strings:
                    return [t for t in option.choices or () if t.startswith("glsl")]
    return ["glsl"]


def validate_glsl(text: str, stage: str, target: str) -> str:
    """glslangValidator's verdict on ``text``: "valid" or "invalid: its first error"."""
    tool = shutil.which("glslangValidator")
    if tool is None:
        return "unchecked (no glslangValidator)"
    ext = {"vertex": "vert", "geometry": "geom", "tess-control": "tesc",
           "tess-eval": "tese"}.get(stage, "frag")  # fmt: skip
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / f"shader.{ext}"
        path.write_text(text)
        cmd = [tool, str(path)]
        if "vulkan" in target:
            cmd = [tool, "-V", "-o", str(Path(d) / "out.spv"), str(path)]
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=30)
    if r.returncode == 0:
        return "valid"
    errors = [ln for ln in r.stdout.splitlines() if "ERROR" in ln]
    return "invalid: " + (errors[0] if errors else r.stdout.strip()[:200])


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
        for target in glsl_targets():
            result.glsl[target] = _target_verdict(program, path, entry, include_dirs, target)
    return result


def _target_verdict(program, path: str, entry: str, include_dirs: list[str], target: str) -> str:  # type: ignore[no-untyped-def]
    from cgpy.core.diagnostics import CgError

    try:
        if target == "glsl":
            text = program.glsl
        else:  # other targets through the CLI, the only interface every target has
            text = _cli_glsl(path, entry, include_dirs, target)
    except CgError as e:
        return f"diagnostic {e.diagnostics[0].code if e.diagnostics else '?'}"
    except MemoryError:
        return f"{INTERNAL} MemoryError"
    except Exception as e:  # noqa: BLE001
        return f"{INTERNAL} {innermost(e)}"
    return validate_glsl(text, program.stage.value, target)


def _cli_glsl(path: str, entry: str, include_dirs: list[str], target: str) -> str:
    import contextlib
    import io

    from cgpy.cli.main import main

    with tempfile.TemporaryDirectory() as d:
        out = Path(d) / "out.glsl"
        argv = ["compile", path, "--entry", entry, "--target", target, "-o", str(out)]
        for inc in include_dirs:
            argv += ["-I", inc]
        old = os.environ.get("CGPY_DEBUG")
        os.environ["CGPY_DEBUG"] = "1"  # internal errors raise, so that they are seen here
        err = io.StringIO()
        try:
            with contextlib.redirect_stderr(err):
                rc = main(argv)
        finally:
            if old is None:
                os.environ.pop("CGPY_DEBUG", None)
            else:
                os.environ["CGPY_DEBUG"] = old
        if rc != 0 or not out.is_file():
            from cgpy.core.diagnostics import error

            raise error("E3002", f"cgpy compile --target {target} failed: {err.getvalue()[:200]}")
        return out.read_text()
