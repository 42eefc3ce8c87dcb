"""The cgc corpus: invalid programs rejected at a known line, valid edge cases, the toolkit list.

Two halves.  The corpus is itself tested against NVIDIA's cgc (each invalid program is rejected
by every profile named, at the stated line; each valid one is accepted, with warnings exactly on
the stated lines; ``toolkit_manifest.json`` still says what cgc says).  Then cgpy is held to
the same verdicts: it rejects what the GLSL profile rejects, at the same line, and accepts every
toolkit program cgc's GLSL profiles accept.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest
from cgc_oracle import (
    CORPUS,
    GLSL_PROFILE,
    TOOLKIT_EXAMPLES,
    CorpusCase,
    find_cgc,
    load_corpus_dir,
    load_mutations,
    load_toolkit_manifest,
    run_cgc,
)

HAVE_CGC = find_cgc() is not None
HAVE_TOOLKIT = (TOOLKIT_EXAMPLES / "OpenGL" / "basic").is_dir()
needs_cgc = pytest.mark.skipif(not HAVE_CGC, reason="cgc (NVIDIA Cg Toolkit) is not installed")
needs_toolkit = pytest.mark.skipif(
    not HAVE_TOOLKIT, reason=f"Cg Toolkit examples (nvidia-cg-doc) not under {TOOLKIT_EXAMPLES}"
)

INVALID = load_corpus_dir(CORPUS / "invalid")
VALID = load_corpus_dir(CORPUS / "valid")
MUTATIONS = load_mutations()
MANIFEST: dict[str, Any] = load_toolkit_manifest()
PROGRAMS: list[dict[str, Any]] = MANIFEST["programs"]
REJECTING = [pytest.param(c, id=f"invalid/{c.id}") for c in INVALID] + [
    pytest.param(c, id=f"toolkit/{c.id}") for c in MUTATIONS
]


def _with_profiles(cases: list[Any]) -> list[Any]:
    return [
        pytest.param(p.values[0], profile, id=f"{p.id}-{profile}")
        for p in cases
        for profile in p.values[0].profiles
    ]


def _program_id(p: dict[str, Any]) -> str:
    return f"{p['file']}:{p['entry']}"


# --- the corpus against cgc -------------------------------------------------------------------


def test_corpus_is_complete() -> None:
    assert len(INVALID) >= 30
    assert len(VALID) >= 10
    if HAVE_TOOLKIT:
        assert len(MUTATIONS) == 16, "a mutation's base file is missing from the toolkit"
    for case in INVALID + VALID:
        assert case.stage in GLSL_PROFILE, case.id
        assert case.what, f"{case.id}: say what is wrong in '// what:'"


@needs_cgc
@pytest.mark.cgc
@pytest.mark.parametrize(("case", "profile"), _with_profiles(REJECTING))
def test_cgc_rejects_at_stated_line(case: CorpusCase, profile: str) -> None:
    result = case.run_cgc(profile)
    assert not result.accepted, f"cgc -profile {profile} accepts {case.id}"
    assert result.first_error_line == case.expect_error_line, result.stderr


@needs_cgc
@pytest.mark.cgc
@pytest.mark.parametrize(
    ("case", "profile"), _with_profiles([pytest.param(c, id=c.id) for c in VALID])
)
def test_cgc_accepts_valid_edge_cases(case: CorpusCase, profile: str) -> None:
    result = case.run_cgc(profile)
    assert result.accepted, result.stderr
    assert sorted({w.line for w in result.warnings}) == sorted(set(case.warning_lines))


@needs_toolkit
def test_manifest_covers_every_toolkit_program() -> None:
    root = Path(MANIFEST["root"])
    on_disk = {
        p.relative_to(root).as_posix()
        for group in ("basic", "advanced", "buffers", "glew")
        for p in (root / group).rglob("*.cg")
    }
    listed = {p["file"] for p in PROGRAMS} | {s["file"] for s in MANIFEST["skipped"]}
    assert on_disk == listed
    for skipped in MANIFEST["skipped"]:
        assert "/gs_" in f"/{skipped['file']}", f"only geometry programs are left out: {skipped}"


@needs_toolkit
@pytest.mark.parametrize("program", PROGRAMS, ids=_program_id)
def test_manifest_entries_are_functions_of_their_file(program: dict[str, Any]) -> None:
    text = (Path(MANIFEST["root"]) / program["file"]).read_text(errors="replace")
    assert re.search(rf"\b{re.escape(program['entry'])}\s*\(", text)
    assert program["stage"] in GLSL_PROFILE


@needs_cgc
@needs_toolkit
@pytest.mark.cgc
@pytest.mark.parametrize("program", PROGRAMS, ids=_program_id)
def test_manifest_still_says_what_cgc_says(program: dict[str, Any]) -> None:
    path = Path(MANIFEST["root"]) / program["file"]
    for profile, recorded in program["cgc"].items():
        result = run_cgc(path, profile, program["entry"])
        assert result.accepted == recorded["accepted"], (profile, result.stderr)
        if not result.accepted:
            assert result.first_error_line == recorded["error_line"], (profile, result.stderr)


# --- cgpy against the same verdicts -----------------------------------------------------------


def _cgpy() -> Any:
    cgpy = pytest.importorskip("cgpy", reason="cgpy is not importable")
    try:
        return cgpy.compile
    except (AttributeError, ImportError) as e:
        pytest.skip(f"cgpy.compile is not available yet: {e}")


def _compile(case: CorpusCase) -> Any:
    compile_ = _cgpy()
    source = case.path if case.path is not None else case.text
    return compile_(source, entry=case.entry, stage=case.stage, name=case.name)


def _first_error_line(error: Exception) -> int | None:
    errors = [d for d in error.diagnostics if d.is_error]  # type: ignore[attr-defined]
    assert errors, "CgError without an error diagnostic"
    return errors[0].span.line if errors[0].span is not None else None


@pytest.mark.parametrize("case", [p for p in REJECTING if p.values[0].cgpy == "reject"])
def test_cgpy_rejects_at_cgc_line(case: CorpusCase) -> None:
    _cgpy()
    from cgpy.core.diagnostics import CgError

    with pytest.raises(CgError) as caught:
        _compile(case)
    assert _first_error_line(caught.value) == case.cgpy_line, caught.value.render()


@pytest.mark.parametrize("case", [pytest.param(c, id=c.id) for c in VALID if c.cgpy == "accept"])
def test_cgpy_accepts_valid_edge_cases(case: CorpusCase) -> None:
    program = _compile(case)
    warned = sorted({d.span.line for d in program.diagnostics if not d.is_error and d.span})
    assert warned == sorted(set(case.warning_lines)), program.render_diagnostics()


def _toolkit_cases(accepted: bool) -> list[Any]:
    return [
        pytest.param(p, id=_program_id(p))
        for p in PROGRAMS
        if p["cgc"][GLSL_PROFILE[p["stage"]]]["accepted"] == accepted
    ]


@needs_toolkit
@pytest.mark.parametrize("program", _toolkit_cases(accepted=True))
def test_cgpy_accepts_what_cgc_accepts(program: dict[str, Any]) -> None:
    compile_ = _cgpy()
    compile_(
        Path(MANIFEST["root"]) / program["file"], entry=program["entry"], stage=program["stage"]
    )


@needs_toolkit
@pytest.mark.parametrize("program", _toolkit_cases(accepted=False))
def test_cgpy_rejects_what_cgc_rejects(program: dict[str, Any]) -> None:
    compile_ = _cgpy()
    from cgpy.core.diagnostics import CgError

    path = Path(MANIFEST["root"]) / program["file"]
    with pytest.raises(CgError) as caught:
        compile_(path, entry=program["entry"], stage=program["stage"])
    expected = program["cgc"][GLSL_PROFILE[program["stage"]]]["error_line"]
    assert _first_error_line(caught.value) == expected, caught.value.render()
