"""NVIDIA's cgc as a test oracle: find it, run it on a file, parse what it says.

Tests use this to ask the real compiler whether it accepts a program (for a given entry and
profile) and, when it does not, on which line it reports the first error.  cgc's diagnostics
look like ``file.cg(12) : error C1008: undefined variable "foo"``; errors it cannot place
report line 0 (``(0) : error C3001: no program defined``).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

#: profiles that cover each stage: the ARB assembly profiles the lab ran on, and GLSL
PROFILES: dict[str, tuple[str, ...]] = {
    "vertex": ("arbvp1", "glslv"),
    "fragment": ("arbfp1", "glslf"),
}
GLSL_PROFILE = {"vertex": "glslv", "fragment": "glslf"}

_DIAGNOSTIC = re.compile(
    r"^(?P<file>.*?)\((?P<line>\d+)\) : (?P<severity>fatal error|error|warning) "
    r"(?P<code>C\d+): (?P<message>.*)$"
)

TOOLKIT_EXAMPLES = Path("/usr/share/doc/nvidia-cg-doc/examples")


@dataclass(frozen=True)
class CgcDiagnostic:
    line: int
    severity: str  # "error", "fatal error" or "warning"
    code: str  # "C1008"
    message: str

    @property
    def is_error(self) -> bool:
        return self.severity != "warning"


@dataclass
class CgcResult:
    returncode: int
    diagnostics: list[CgcDiagnostic] = field(default_factory=list)
    code: str = ""  # the program cgc generated (empty when it rejected the source)
    stderr: str = ""

    @property
    def accepted(self) -> bool:
        return self.returncode == 0 and not self.errors

    @property
    def errors(self) -> list[CgcDiagnostic]:
        return [d for d in self.diagnostics if d.is_error]

    @property
    def warnings(self) -> list[CgcDiagnostic]:
        return [d for d in self.diagnostics if not d.is_error]

    @property
    def first_error_line(self) -> int | None:
        errors = self.errors
        return errors[0].line if errors else None

    def summary(self) -> str:
        """``accepted`` or the first error as cgc printed it (``12: C1008 undefined ...``)."""
        if self.accepted:
            return "accepted"
        if not self.errors:
            return f"rejected (exit {self.returncode}, no diagnostic)"
        e = self.errors[0]
        return f"{e.line}: {e.code} {e.message}"


def find_cgc() -> str | None:
    """The cgc executable (``$CGC`` if set), or None when the Cg Toolkit is not installed."""
    explicit = os.environ.get("CGC")
    if explicit:
        return explicit if Path(explicit).is_file() else None
    return shutil.which("cgc")


def parse_diagnostics(text: str) -> list[CgcDiagnostic]:
    found = []
    for raw in text.splitlines():
        m = _DIAGNOSTIC.match(raw.strip())
        if m:
            found.append(
                CgcDiagnostic(
                    line=int(m.group("line")),
                    severity=m.group("severity"),
                    code=m.group("code"),
                    message=m.group("message").strip(),
                )
            )
    return found


def run_cgc(
    path: str | os.PathLike[str],
    profile: str,
    entry: str = "main",
    extra_args: tuple[str, ...] = (),
    cgc: str | None = None,
    timeout: float = 30.0,
) -> CgcResult:
    """Compile ``path`` with ``cgc -profile PROFILE -entry ENTRY`` and collect its verdict."""
    exe = cgc or find_cgc()
    if exe is None:
        raise FileNotFoundError("cgc (NVIDIA Cg Toolkit) is not installed")
    with tempfile.TemporaryDirectory(prefix="cgc-") as tmp:
        out = Path(tmp) / "out.txt"
        proc = subprocess.run(
            [exe, "-profile", profile, "-entry", entry, *extra_args, "-o", str(out), str(path)],
            capture_output=True,
            text=True,
            timeout=timeout,
            cwd=Path(path).parent,
        )
        code = out.read_text(errors="replace") if out.exists() else ""
    return CgcResult(
        returncode=proc.returncode,
        diagnostics=parse_diagnostics(proc.stderr),
        code=code if proc.returncode == 0 else "",
        stderr=proc.stderr,
    )
