"""Where the seed programs are: read from disk, never committed.

* the Cg Toolkit's examples (``/usr/share/doc/nvidia-cg-doc/examples``, installed by .ci/install);
* libretro's common-shaders, in ``$CGPY_COMMON_SHADERS`` or ``~/.cache/cgpy/common-shaders``
  (``benchmarks/get_corpus.sh`` fetches it); absent in CI;
* the repository's own ``shaders_cg/``.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
TOOLKIT = Path("/usr/share/doc/nvidia-cg-doc/examples")
DEFAULT_COMMON_SHADERS = Path.home() / ".cache" / "cgpy" / "common-shaders"

_ENTRY = re.compile(r"\b(main\w*|C\d+E\d+\w*)\s*\(")


@dataclass(frozen=True)
class Seed:
    path: Path
    entry: str
    #: the seed's own folder, an include folder of its mutants (written elsewhere)
    folder: Path


def common_shaders_root() -> Path:
    return Path(os.environ.get("CGPY_COMMON_SHADERS", DEFAULT_COMMON_SHADERS))


def seed_files(which: str = "all") -> list[Path]:
    """The .cg files of ``toolkit``, ``common-shaders``, ``repo`` or ``all`` that exist here."""
    roots: list[Path] = []
    if which in ("all", "toolkit"):
        roots.append(TOOLKIT)
    if which in ("all", "common-shaders"):
        roots.append(common_shaders_root())
    if which in ("all", "repo"):
        roots.append(REPO / "shaders_cg")
    files: list[Path] = []
    for root in roots:
        if root.is_dir():
            files.extend(sorted(p for p in root.rglob("*.cg") if p.is_file()))
    return files


def entry_of(text: str) -> str:
    """The entry to compile a mutant with: ``main`` if there is one, else a ``main_*`` (the
    fragment one first), else the first function named like a toolkit entry."""
    names = _ENTRY.findall(text)
    for want in ("main", "main_fragment", "main_vertex"):
        if want in names:
            return want
    return names[0] if names else "main"


def seeds(which: str = "all") -> list[Seed]:
    out = []
    for path in seed_files(which):
        try:
            text = path.read_bytes().decode("utf-8", "replace")
        except OSError:
            continue
        out.append(Seed(path, entry_of(text), path.parent))
    return out
