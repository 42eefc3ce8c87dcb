"""``cgpy.core.regex``: regular expressions made from cached compiler output are ``re``'s own.

* ``arguments`` gives what ``re``'s compiler hands ``_sre.compile``: the pattern made from it
  equals (same text, flags and compiled code) and matches as ``re.compile``'s, for named
  groups, flags, bytes, look-behind and the lexers' combined patterns;
* a ``cgpy`` command saves the patterns it compiled, and a later process finds them in
  ``re``'s cache as soon as ``cgpy`` is imported, so that a warm ``cgpy compile`` runs
  ``re``'s compiler not once;
* a damaged, cut, foreign or missing file is ignored (``re`` compiles as before); a full file
  keeps what the writing process compiled; a process that imported Lark writes nothing.
"""

from __future__ import annotations

import _sre  # type: ignore[import-not-found]
import json
import marshal
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from helpers.cache_damage import DAMAGES, damaged
from helpers.fresh_env import fresh_env
from project_paths import ROOT

from cgpy.core import cache, regex

PROGRAM = ROOT / "shaders_cg" / "lab5" / "task4_fragment.cg"

pytestmark = pytest.mark.skipif(
    not regex.supported(), reason="re's cache is filled only on CPython 3.11-3.13"
)

PATTERNS: list[tuple[str | bytes, int]] = [
    (r"(?P<word>[A-Za-z_]\w*)\s*(?P<eq>=)?", 0),
    (r"^\s*#\s*(?:define|undef)\b", re.MULTILINE),
    (r"(?<![\w.])texture(?:1D|2D)?(?=\s)", 0),
    (r"[a-z]+", re.IGNORECASE),
    (rb"\x00+|[^\x00]+", 0),
    (r"\w+", re.ASCII | re.VERBOSE),
]


def _cgpy_patterns() -> list[re.Pattern[Any]]:
    """Every compiled pattern a compile leaves in cgpy's modules and in its parser (the LALR
    lexer's combined pattern, the preprocessor's, the writer's, ...)."""
    import cgpy.api
    from cgpy.frontend import parser

    cgpy.api.compile(str(PROGRAM)).glsl  # noqa: B018 - imports what a compile uses
    holders: list[Any] = [m for n, m in sys.modules.items() if n.startswith("cgpy.")]
    holders.append(parser._parser())
    found = {id(v): v for h in holders for v in vars(h).values() if isinstance(v, re.Pattern)}
    assert len(found) > 20, "the check finds the patterns"
    return list(found.values())


@pytest.mark.parametrize("pattern, flags", PATTERNS)
def test_arguments_make_the_pattern_re_makes(pattern: str | bytes, flags: int) -> None:
    args = regex.arguments(pattern, flags)
    assert args is not None
    made = _sre.compile(pattern, *args)
    theirs = re._compiler.compile(pattern, flags)  # type: ignore[attr-defined]
    assert made == theirs  # text, flags and the compiled code
    assert made.groupindex == theirs.groupindex and made.groups == theirs.groups
    sample: Any = "  uv_1 = texture2D x\n#define A" if isinstance(pattern, str) else b"ab\x00\x00c"
    assert [m.span() for m in made.finditer(sample)] == [m.span() for m in theirs.finditer(sample)]
    assert [m.groups() for m in made.finditer(sample)] == [
        m.groups() for m in theirs.finditer(sample)
    ]
    # and they survive the file: marshal takes them as they are
    assert marshal.loads(marshal.dumps(args)) == args


def test_cgpys_patterns_are_copied_exactly() -> None:
    for held in _cgpy_patterns():
        args = regex.arguments(held.pattern, held.flags)
        assert args is not None, held.pattern[:60]
        assert _sre.compile(held.pattern, *args) == held, held.pattern[:60]


#: a fresh process: counts re's compiles, imports cgpy, compiles PATTERN, reports, saves
_PROCESS = """
import json, re, sys
from re import _compiler
compiled = []
real = _compiler.compile
def counting(p, flags=0):
    compiled.append(p if isinstance(p, (str, bytes)) else "<parsed>")
    return real(p, flags)
_compiler.compile = counting
import cgpy.api
from cgpy.core import regex
primed = (str, sys.argv[1], 0) in re._cache
pattern = re.compile(sys.argv[1])
print(json.dumps({"primed": primed, "compiled": sys.argv[1] in compiled,
                  "groups": pattern.groupindex.copy(), "match": pattern.match("name = 1").span(),
                  "saved": regex.save()}))
"""


def _run(cache_dir: Path, pattern: str) -> dict[str, Any]:
    proc = subprocess.run(
        [sys.executable, "-c", _PROCESS, pattern],
        capture_output=True,
        text=True,
        env=fresh_env(cache_dir),
        cwd=ROOT,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    result: dict[str, Any] = json.loads(proc.stdout.splitlines()[-1])
    return result


PATTERN = r"(?P<name>[a-z]+)\s*=\s*(?P<value>\d+)|cgpy-test-pattern"


def test_a_saved_pattern_is_made_from_the_file_in_the_next_process(tmp_path: Path) -> None:
    first = _run(tmp_path, PATTERN)
    assert first == {
        "primed": False,
        "compiled": True,
        "groups": {"name": 1, "value": 2},
        "match": [0, 8],
        "saved": True,
    }
    second = _run(tmp_path, PATTERN)
    assert second == {**first, "primed": True, "compiled": False, "saved": False}


@pytest.mark.parametrize("damage", [*DAMAGES, "bad"])
def test_a_damaged_file_is_ignored(tmp_path: Path, damage: str) -> None:
    _run(tmp_path, PATTERN)
    path = tmp_path / f"regex-{sys.implementation.cache_tag}.bin"
    if damage == "bad":  # the right layout, but code _sre refuses
        entry = {(PATTERN, 0): (32, [1, 2, 3], 2, {"name": 1, "value": 2}, (None, "name", "value"))}
        blob = cache.encode(regex._key(), marshal.dumps(entry))
    else:
        blob = damaged(path.read_bytes(), damage, regex._key())
    path.write_bytes(blob)
    again = _run(tmp_path, PATTERN)
    assert again["primed"] is False and again["compiled"] is True
    assert again["groups"] == {"name": 1, "value": 2} and again["match"] == [0, 8]
    assert again["saved"] is True  # written whole again
    assert _run(tmp_path, PATTERN)["primed"] is True


def test_no_cache_folder_means_re_as_ever(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    for _ in range(2):
        got = _run(blocker / "cache", PATTERN)
        assert got["primed"] is False and got["compiled"] is True and got["saved"] is False


def test_a_full_file_keeps_what_the_process_compiled(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("CGPY_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(regex, "MAX_ENTRIES", 3)
    monkeypatch.setattr(regex, "_from_file", set())
    monkeypatch.delitem(sys.modules, "lark", raising=False)
    old = {(f"old{n}", 0): regex.arguments(f"old{n}", 0) for n in range(5)}
    assert cache.write(regex.path(), regex._key(), marshal.dumps(old))
    monkeypatch.setattr(re, "_cache", {})
    for n in range(2):
        re.compile(f"mine{n}")
    assert regex.save()
    assert sorted(regex._read()) == [("mine0", 0), ("mine1", 0)]


def test_a_process_that_imported_lark_writes_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("CGPY_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(regex, "_from_file", set())
    monkeypatch.setitem(sys.modules, "lark", sys.modules["os"])  # stands for Lark
    monkeypatch.setattr(re, "_cache", {})
    re.compile("lark's own")
    assert regex.save() is False and regex._read() == {}


def test_a_warm_cgpy_compile_runs_no_regex_compiler(tmp_path: Path) -> None:
    """The ``cgpy`` command saves its patterns; the next one compiles none (and writes the same
    GLSL)."""
    script = (  # counting from cgpy's import (the interpreter's site may compile its own first)
        "import sys\n"
        "import cgpy\n"
        "from re import _compiler\n"
        "calls = []\n"
        "real = _compiler.compile\n"
        "_compiler.compile = lambda p, flags=0: (calls.append(p), real(p, flags))[1]\n"
        "import cgpy.cli.main as m\n"
        "import atexit\n"
        "atexit.register(lambda: print('compiled', len(calls), file=sys.stderr))\n"
        "m.console()\n"
    )
    outputs = []
    for run in range(3):  # tables built with Lark; the patterns saved; then none compiled
        out = tmp_path / f"{run}.glsl"
        proc = subprocess.run(
            [sys.executable, "-c", script, "compile", str(PROGRAM), "-o", str(out)],
            capture_output=True,
            text=True,
            env=fresh_env(tmp_path / "cache"),
            cwd=ROOT,
            timeout=300,
        )
        assert proc.returncode == 0, proc.stderr
        outputs.append(out.read_text())
        counted = int(proc.stderr.split("compiled")[-1])
    assert counted == 0
    assert outputs[0] == outputs[1] == outputs[2] and "void main()" in outputs[0]
