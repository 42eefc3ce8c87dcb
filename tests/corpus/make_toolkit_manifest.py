"""Build ``toolkit_manifest.json``: every vertex/fragment program of the Cg Toolkit's OpenGL
examples, with its entry function, its stage and what NVIDIA's cgc says about it.

Run by hand when the toolkit or this script changes, and commit the output:

    python tests/corpus/make_toolkit_manifest.py

The examples live in ``/usr/share/doc/nvidia-cg-doc/examples/OpenGL/{basic,advanced,buffers,
glew}`` (Debian's nvidia-cg-doc; CI installs the same package).  Geometry and tessellation
programs and CgFX effects are left out.  Entries and stages come from the programs' hosts:

* a C/C++ host names the entry in a string literal next to the word "Vertex" or "Fragment"
  (``*myVertexProgramName = "C5E1v_basicLight"``, ``vertexProgramInfo[] = {{..., "entry"}}``);
* a ``.cgfx`` effect that ``#include``s the file names it in ``compile PROFILE entry(...)``,
  and the profile gives the stage.

Each (file, entry, stage) is compiled with ``cgc -profile glslv|glslf`` and ``arbvp1|arbfp1``
and the verdict recorded: accepted (with any warnings) or the first error's line and text.
"""

from __future__ import annotations

import hashlib
import json
import re
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from cgc_oracle import PROFILES, TOOLKIT_EXAMPLES, find_cgc, run_cgc  # noqa: E402

ROOT = TOOLKIT_EXAMPLES / "OpenGL"
GROUPS = ("basic", "advanced", "buffers", "glew")
OUTPUT = HERE / "toolkit_manifest.json"

_FUNCTION = re.compile(
    r"^[ \t]*(?:(?:inline|static|uniform|const)\s+)*[A-Za-z_]\w*\s+([A-Za-z_]\w*)\s*\(", re.M
)
_STRING = re.compile(r'"([A-Za-z_]\w*)"')
_STAGE_WORD = re.compile(r"vertex|fragment|geometry|tessellation", re.I)
_COMPILE = re.compile(r"compile\s+(\w+)\s+([A-Za-z_]\w*)\s*\(")
_INCLUDE = re.compile(r'#\s*include\s+"([^"]+)"')
_KEYWORDS = {"if", "for", "while", "do", "return", "switch", "sizeof"}


def profile_stage(profile: str) -> str | None:
    p = profile.lower()
    if p in ("arbvp1", "glslv", "hlslv") or re.fullmatch(r"(gp4|gp5)?vp\d*|vs_\d_\d|vp\d+", p):
        return "vertex"
    if p in ("arbfp1", "glslf", "hlslf") or re.fullmatch(r"(gp4|gp5)?fp\d*|ps_\d_\d|fp\d+", p):
        return "fragment"
    return None


def functions_of(text: str) -> list[str]:
    names = [m.group(1) for m in _FUNCTION.finditer(text)]
    return [n for n in dict.fromkeys(names) if n not in _KEYWORDS]


def host_entries(directory: Path, functions: list[str]) -> dict[str, str]:
    """Entry name → stage for functions that a C/C++ host in ``directory`` names."""
    found: dict[str, str] = {}
    for host in sorted([*directory.glob("*.c"), *directory.glob("*.cpp")]):
        text = host.read_text(errors="replace")
        for m in _STRING.finditer(text):
            name = m.group(1)
            if name not in functions or name in found:
                continue
            before = text[max(0, m.start() - 600) : m.start()]
            words = _STAGE_WORD.findall(before)
            if words:
                found[name] = words[-1].lower()
    return found


def cgfx_entries(directory: Path, cg_name: str, functions: list[str]) -> dict[str, str]:
    """Entry name → stage for functions compiled by an effect that includes ``cg_name``."""
    found: dict[str, str] = {}
    for effect in sorted(directory.glob("*.cgfx")):
        text = effect.read_text(errors="replace")
        if cg_name not in _INCLUDE.findall(text):
            continue
        for m in _COMPILE.finditer(text):
            stage = profile_stage(m.group(1))
            if stage and m.group(2) in functions:
                found.setdefault(m.group(2), stage)
    return found


def verdict(path: Path, profile: str, entry: str) -> dict[str, object]:
    result = run_cgc(path, profile, entry)
    record: dict[str, object] = {"accepted": result.accepted}
    if not result.accepted:
        first = result.errors[0] if result.errors else None
        record["error_line"] = first.line if first else None
        record["error"] = f"{first.code}: {first.message}" if first else result.stderr.strip()
    record["warnings"] = [f"{w.line}: {w.code}: {w.message}" for w in result.warnings]
    return record


def cgc_version(cgc: str) -> str:
    proc = subprocess.run([cgc, "-v"], capture_output=True, text=True)
    return (proc.stdout + proc.stderr).strip().splitlines()[0]


def main() -> int:
    cgc = find_cgc()
    if cgc is None or not ROOT.is_dir():
        print("needs cgc and the Cg Toolkit examples (nvidia-cg-toolkit, nvidia-cg-doc)")
        return 1
    programs: list[dict[str, object]] = []
    skipped: list[dict[str, str]] = []
    for group in GROUPS:
        for path in sorted((ROOT / group).rglob("*.cg")):
            rel = path.relative_to(ROOT).as_posix()
            if path.parent.name.startswith("gs_"):
                skipped.append({"file": rel, "reason": "geometry program"})
                continue
            text = path.read_text(errors="replace")
            functions = functions_of(text)
            entries = host_entries(path.parent, functions)
            source = "host"
            if not entries:
                entries = cgfx_entries(path.parent, path.name, functions)
                source = "cgfx"
            if not entries:
                skipped.append({"file": rel, "reason": "no host or effect names an entry"})
                continue
            digest = hashlib.sha256(path.read_bytes()).hexdigest()
            for entry, stage in sorted(entries.items()):
                if stage not in PROFILES:
                    skipped.append({"file": rel, "reason": f"{entry}: {stage} program"})
                    continue
                cgc_results = {p: verdict(path, p, entry) for p in PROFILES[stage]}
                programs.append(
                    {
                        "file": rel,
                        "entry": entry,
                        "stage": stage,
                        "entry_from": source,
                        "sha256": digest,
                        "cgc": cgc_results,
                    }
                )
    glsl = {"vertex": "glslv", "fragment": "glslf"}
    accepted = sum(1 for p in programs if p["cgc"][glsl[p["stage"]]]["accepted"])  # type: ignore[index]
    manifest = {
        "generated_by": "tests/corpus/make_toolkit_manifest.py",
        "cgc_version": cgc_version(cgc),
        "root": ROOT.as_posix(),
        "summary": {
            "programs": len(programs),
            "unique_sources": len({(p["sha256"], p["entry"]) for p in programs}),
            "glsl_accepted": accepted,
        },
        "programs": programs,
        "skipped": skipped,
    }
    tmp = OUTPUT.with_suffix(".tmp")
    tmp.write_text(json.dumps(manifest, indent=1) + "\n")
    tmp.replace(OUTPUT)
    print(f"{len(programs)} programs ({accepted} accepted by cgc glsl), {len(skipped)} skipped")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
