"""NVIDIA's cgc as a test oracle: find it, run it on a file, parse what it says.

Tests use this to ask the real compiler whether it accepts a program (for a given entry and
profile) and, when it does not, on which line it reports the first error.  cgc's diagnostics
look like ``file.cg(12) : error C1008: undefined variable "foo"``; errors it cannot place
report line 0 (``(0) : error C3001: no program defined``).
"""

from __future__ import annotations

import json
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


def run_cgc_text(
    text: str,
    profile: str,
    entry: str = "main",
    extra_args: tuple[str, ...] = (),
    name: str = "program.cg",
) -> CgcResult:
    """Like ``run_cgc`` for source held in memory (written to a temporary ``name``)."""
    with tempfile.TemporaryDirectory(prefix="cgc-src-") as tmp:
        path = Path(tmp) / name
        path.write_text(text)
        return run_cgc(path, profile, entry, extra_args)


# --- the corpus under tests/corpus -------------------------------------------------------------

CORPUS = Path(__file__).resolve().parent / "corpus"


@dataclass
class CorpusCase:
    """One program of the corpus with what cgc (and cgpy) must say about it.

    ``expect_error_line`` is None for a program cgc accepts; 0 means cgc rejects it without a
    line.  ``cgpy`` is "reject", "accept" or "any" (no expectation); ``cgpy_line`` is where cgpy
    must put its first error.
    """

    id: str
    text: str
    stage: str
    entry: str = "main"
    profiles: tuple[str, ...] = ()
    cgc_args: tuple[str, ...] = ()
    expect_error_line: int | None = None
    warning_lines: tuple[int, ...] = ()
    cgpy: str = "accept"
    cgpy_line: int | None = None
    what: str = ""
    path: Path | None = None  # the file itself, for corpus files kept in the repository
    name: str = "program.cg"

    def run_cgc(self, profile: str) -> CgcResult:
        if self.path is not None:
            return run_cgc(self.path, profile, self.entry, self.cgc_args)
        return run_cgc_text(self.text, profile, self.entry, self.cgc_args, self.name)


def _header(text: str) -> dict[str, str]:
    """The ``// key: value`` lines at the top of a corpus file (continuation lines ignored)."""
    fields: dict[str, str] = {}
    for raw in text.splitlines():
        if not raw.startswith("//"):
            break
        key, sep, value = raw[2:].strip().partition(":")
        if sep and key.strip() and " " not in key.strip():
            fields.setdefault(key.strip(), value.strip())
    return fields


def _defaults(case: CorpusCase, cgpy: str | None) -> CorpusCase:
    if not case.profiles:
        case.profiles = PROFILES[case.stage]
    glsl_rejects = case.expect_error_line is not None and GLSL_PROFILE[case.stage] in case.profiles
    case.cgpy = cgpy or ("reject" if glsl_rejects else "accept")
    if case.cgpy == "reject" and case.cgpy_line is None:
        case.cgpy_line = case.expect_error_line
    return case


def load_corpus_file(path: Path) -> CorpusCase:
    text = path.read_text()
    h = _header(text)
    if "stage" not in h or ("expect-error" not in h and h.get("expect") != "accept"):
        raise ValueError(f"{path}: needs '// stage:' and '// expect-error:' or '// expect: accept'")
    error = h.get("expect-error")
    case = CorpusCase(
        id=path.stem,
        text=text,
        stage=h["stage"],
        entry=h.get("entry", "main"),
        profiles=tuple(h["profiles"].split()) if "profiles" in h else (),
        cgc_args=tuple(h.get("cgc-args", "").split()),
        expect_error_line=int(error) if error is not None else None,
        warning_lines=tuple(int(x) for x in h.get("expect-warning", "").replace(",", " ").split()),
        cgpy_line=int(h["cgpy-line"]) if "cgpy-line" in h else None,
        what=h.get("what", ""),
        path=path,
        name=path.name,
    )
    return _defaults(case, h.get("cgpy"))


def load_corpus_dir(directory: Path) -> list[CorpusCase]:
    return [load_corpus_file(p) for p in sorted(directory.glob("*.cg"))]


def apply_mutation(source: str, spec: dict[str, object]) -> str:
    """Apply a ``toolkit_mutations.json`` edit; raises ValueError if it no longer fits."""
    lines = source.splitlines()
    for edit in spec.get("replace", []):  # type: ignore[union-attr]
        index = int(edit["line"]) - 1
        if edit["old"] not in lines[index]:
            raise ValueError(f"{spec['id']}: {edit['old']!r} not on line {edit['line']}")
        lines[index] = lines[index].replace(edit["old"], edit["new"], 1)
    lines.extend(spec.get("append", []))  # type: ignore[arg-type]
    return "\n".join(lines) + "\n"


def load_mutations(root: Path = TOOLKIT_EXAMPLES / "OpenGL") -> list[CorpusCase]:
    """The toolkit-derived invalid programs (empty when the toolkit examples are absent)."""
    spec = json.loads((CORPUS / "toolkit_mutations.json").read_text())
    cases = []
    for m in spec["mutations"]:
        base = root / m["base"]
        if not base.is_file():
            return []
        case = CorpusCase(
            id=m["id"],
            text=apply_mutation(base.read_text(), m),
            stage=m["stage"],
            entry=m["entry"],
            profiles=tuple(m.get("profiles", ())),
            cgc_args=tuple(m.get("cgc_args", ())),
            expect_error_line=int(m["expect_error_line"]),
            cgpy_line=m.get("cgpy_line"),
            what=m["what"],
            name=Path(m["base"]).name,
        )
        cases.append(_defaults(case, m.get("cgpy")))
    return cases


def load_toolkit_manifest() -> dict[str, object]:
    return json.loads((CORPUS / "toolkit_manifest.json").read_text())
