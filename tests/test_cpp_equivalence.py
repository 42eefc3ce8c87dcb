"""The acceptance test of cgpy's own preprocessor: it gives the lexer what pcpp gave it.

For each text, both run (``tests/helpers/cpp_equivalence.py``), and the lexer's tokens (type
and text), every token's origin, the ``#pragma parameter`` list and the diagnostics (code and
position) must be the same, over the lab, the toolkit examples, the tests' own Cg, libretro's
common-shaders (with and without ``-DPARAMETER_UNIFORM``; the entry does not reach the
preprocessor) and fuzz mutants.  A text that shows one of pcpp's known misreadings
(``PCPP_QUIRKS``, where cgc sides with cgpy: docs/compatibility.md) is only preprocessed, not
compared; tests/test_cpp.py and tests/test_preprocess.py hold a case of each.  The whole corpus
is the slow run; the default run takes a slice of each part.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest
from helpers.cpp_equivalence import PcppFailed, differences, quirks
from project_paths import COMMON_SHADERS, ROOT

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import SourceRegistry
from cgpy.frontend.preprocess import preprocess
from cgpy.frontend.reading import decode

TOOLKIT = Path("/usr/share/doc/nvidia-cg-doc/examples")
RETROARCH = {"PARAMETER_UNIFORM": "1"}


def _files(root: Path, patterns: tuple[str, ...] = ("*.cg",)) -> list[Path]:
    if not root.is_dir():
        return []
    return sorted({p for pattern in patterns for p in root.rglob(pattern) if p.is_file()})


def _slice(items: list, count: int) -> list:
    """``count`` items spread over the list (all of it in the slow run)."""
    if len(items) <= count:
        return items
    step = len(items) / count
    return [items[int(i * step)] for i in range(count)]


def _agree(text: str, name: str, defines: dict[str, str] | None = None,
           include_dirs: list[str] | None = None) -> bool:  # fmt: skip
    """Whether the two agree (True), or the text shows a known pcpp misreading (False, after
    checking that cgpy's preprocessor runs on it)."""
    if quirks(text):
        preprocess(text, name, DiagnosticBag(), SourceRegistry(), defines, include_dirs)
        return False
    try:
        found = differences(text, name, defines, include_dirs)
    except PcppFailed:
        preprocess(text, name, DiagnosticBag(), SourceRegistry(), defines, include_dirs)
        return False
    assert not found, (name, defines, found)
    return True


def _corpus(part: str) -> list[Path]:
    if part == "lab":
        return _files(ROOT / "shaders_cg")
    if part == "toolkit":
        return _files(TOOLKIT, ("*.cg", "*.cgfx"))
    if part == "tests":
        return _files(ROOT / "tests", ("*.cg", "*.cgh", "*.cgfx"))
    return _files(COMMON_SHADERS)


def _run_part(part: str, count: int | None) -> None:
    files = _corpus(part)
    if not files:
        what = {"toolkit": "the Cg Toolkit examples are", "libretro": "libretro's common-shaders "
                "are (benchmarks/get_corpus.sh fetches them)"}.get(part, "the files are")
        pytest.skip(f"no {part} files here: {what} not installed")
    chosen = files if count is None else _slice(files, count)
    compared = 0
    for path in chosen:
        text = decode(path.read_bytes())
        for defines in ([RETROARCH, None] if part == "libretro" else [None]):
            compared += _agree(text, str(path), defines)
    assert compared >= len(chosen) // 2  # the quirks are the exception


@pytest.mark.parametrize(("part", "count"), [("lab", None), ("toolkit", 40), ("tests", 40),
                                             ("libretro", 12)])  # fmt: skip
def test_a_slice_of_the_corpus_preprocesses_as_with_pcpp(part: str, count: int) -> None:
    _run_part(part, count)


@pytest.mark.slow
@pytest.mark.parametrize("part", ["toolkit", "tests", "libretro"])
def test_the_whole_corpus_preprocesses_as_with_pcpp(part: str) -> None:
    _run_part(part, None)


def _mutants(count: int, campaign: int) -> None:
    from fuzz.corpus import seeds
    from fuzz.mutate import mutant

    found = [s for s in seeds("all")]
    if not found:
        pytest.skip("no seed files here (the Cg Toolkit examples are not installed)")
    for index in range(count):
        m = mutant(found, campaign, index)
        seed = found[m.seed_index]
        name = str(seed.folder / f"mutant{index}.cg")
        _agree(decode(m.data), name, RETROARCH, [str(seed.folder)])


def test_fuzz_mutants_preprocess_as_with_pcpp() -> None:
    _mutants(60, 7)


@pytest.mark.slow
def test_many_fuzz_mutants_preprocess_as_with_pcpp() -> None:
    _mutants(1500, 15)


def test_generated_macro_soups_preprocess_as_with_pcpp() -> None:
    """Definitions and uses of object- and function-like macros, nested, with #, each used
    with its number of arguments (the errors, and ``##``, which pcpp got wrong where an
    argument is a macro's use, are tests/test_cpp.py's)."""
    rng = random.Random(21)
    params = {"A": "", "B": "", "F": "(x)", "G": "(x, y)", "H": "(x)"}
    bodies = ["1", "A", "B + 1", "F(A)", "(x) * 2", "x y", "G(x, x)", "#x", "H",
              "F(G(1, 2))", "x", "-x", "A B", "float4(x, 1)", "", "F", "G(x, F(x))"]  # fmt: skip
    uses = ["A", "B", "F(1)", "F(A)", "G(1, 2)", "G(F(1), B)", "H(3)", "F", "(", ")", ",",
            "x", "1.5", "+", "-", "F (2)", "G((1, 2), 3)", "\n", ";", "H(\n1)"]  # fmt: skip
    for _ in range(400):
        lines = []
        for _ in range(rng.randint(1, 5)):
            name = rng.choice(list(params))
            body = rng.choice(bodies)
            if not params[name]:
                body = body.replace("x", "q").replace("#q", "q")
            lines.append(f"#define {name}{params[name]} {body}")
            if rng.random() < 0.3:
                lines.append(" ".join(rng.choice(uses) for _ in range(rng.randint(1, 8))))
        lines.append(" ".join(rng.choice(uses) for _ in range(rng.randint(1, 12))))
        text = "\n".join(lines) + "\n"
        _agree(text, "soup.cg")
