"""The type-name scan of cgpy/frontend/parser.py against the patterns it was written as.

``find_type_names`` and the CgFX type scan use patterns that start with the keyword's first
letter and look behind it for the word boundary (a pattern that starts with a boundary is tried
at every offset); they must find what the patterns that start with the boundary find, match for
match.  Compared over the lab, a slice of the Cg Toolkit, a slice of libretro's common-shaders
and generated soups of keywords, boundaries and names.
"""

from __future__ import annotations

import random
import re
from pathlib import Path

import pytest
from project_paths import COMMON_SHADERS

from cgpy.frontend import parser as P

ROOT = Path(__file__).resolve().parent.parent
TOOLKIT = Path("/usr/share/doc/nvidia-cg-doc/examples")

#: the patterns as they were first written (the boundary first)
WRITTEN = {
    "_EFFECT_TYPE": re.compile(
        r"(?<![\w.])(texture(?:1D|2D|3D|CUBE|RECT)?|vertexshader|pixelshader)(?=\s+[A-Za-z_])"
    ),
    "_STRUCT_NAME": re.compile(r"\b(?:struct|interface)\s+([A-Za-z_]\w*)"),
    "_TYPEDEF": re.compile(r"\btypedef\b[^;{}]*?([A-Za-z_]\w*)\s*(\[[^;]*\])?\s*;"),
    "_TYPEDEF_STRUCT": re.compile(r"\btypedef\s+struct\b[^{;]*\{"),
}


def _matches(pattern: re.Pattern[str], text: str) -> list[tuple[tuple[int, int], tuple]]:
    return [(m.span(), m.groups()) for m in pattern.finditer(text)]


def _agree(text: str) -> None:
    for name, written in WRITTEN.items():
        assert _matches(getattr(P, name), text) == _matches(written, text), (name, text[:200])


_SOUP = [
    "struct", "interface", "typedef", "texture", "texture2D", "textureCUBE", "texture4D",
    "vertexshader", "pixelshader", "xstruct", "struct_", "_typedef", "typedefs", "mytexture",
    "S", "T", "a1", "_", "\u00e9", "\u0663", "0", " ", "  ", "\t", "\n", ".", ";", "{", "}",
    "[", "]", "[4]", "(", ")", ",", "=", "*",
]


def test_generated_soups_scan_alike():
    rng = random.Random(15)
    for _ in range(4000):
        parts = [rng.choice(_SOUP) for _ in range(rng.randint(0, 16))]
        _agree("".join(parts))
        _agree(" ".join(parts))


def test_the_boundary_is_looked_for():
    # a keyword inside a word, after a dot or at the text's start: as the written patterns
    assert P.find_type_names("struct A {}; xstruct B {}; typedef float C;") == {"A", "C"}
    assert P._EFFECT_TYPE.findall("texture t; s.texture u; mytexture v") == ["texture"]


LAB = sorted((ROOT / "shaders_cg").rglob("*.cg"))
SLICE = sorted(TOOLKIT.rglob("*.cg"))[::7] if TOOLKIT.is_dir() else []
RETRO = sorted(Path(COMMON_SHADERS).rglob("*.cg"))[::25] if Path(COMMON_SHADERS).is_dir() else []


@pytest.mark.parametrize("path", LAB + SLICE + RETRO, ids=lambda p: p.name)
def test_corpus_files_scan_alike(path: Path):
    _agree(path.read_text(errors="replace"))
