"""The diagnostics registry (cgpy/core/codes.py) against the code that raises diagnostics.

Every code literal in cgpy/ is read with ``ast``: it must be registered, registered once, raised
with the registry's severity, and every registered code must be raised somewhere (or be marked
as raised outside cgpy/).  The Cg and Python examples must trigger their code, the cgc codes
recorded must be what cgc says on the same example, and docs/diagnostics.md must be what the
registry generates.
"""

from __future__ import annotations

import ast
import re
import shlex
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import pytest
from cgc_oracle import find_cgc, run_cgc
from project_paths import ROOT as REPO

import cgpy
from cgpy.core import codes
from cgpy.core.codes import CODES, EXAMPLE_KINDS, TABLE, Severity
from cgpy.core.diagnostics import CgError, Diagnostic
from cgpy.ir.nodes import Stage

CODE = re.compile(r"^[EW]\d{4}$")
#: calls whose first argument is a code, and the severity they give it
ERROR_CALLS = {"error", "fail"}
WARNING_CALLS = {"warning"}


@dataclass(frozen=True)
class Use:
    code: str
    severity: Severity | None  # None: a code literal in no call this scan understands
    where: str


def _name(func: ast.expr) -> str | None:
    if isinstance(func, ast.Name):
        return func.id
    if isinstance(func, ast.Attribute):
        return func.attr
    return None


def _severity_of_call(call: ast.Call, arg: ast.expr) -> Severity | None:
    name = _name(call.func)
    if call.args and call.args[0] is arg:
        if name in ERROR_CALLS:
            return Severity.ERROR
        if name in WARNING_CALLS:
            return Severity.WARNING
    if name == "Diagnostic":
        code_arg = call.args[1] if len(call.args) > 1 else None
        code_arg = next((k.value for k in call.keywords if k.arg == "code"), code_arg)
        sev = call.args[0] if call.args else None
        sev = next((k.value for k in call.keywords if k.arg == "severity"), sev)
        if code_arg is arg and isinstance(sev, ast.Attribute) and sev.attr in Severity.__members__:
            return Severity[sev.attr]
    return None


def _uses_in(path: Path) -> list[Use]:
    tree = ast.parse(path.read_text(), str(path))
    parents: dict[ast.AST, ast.AST] = {}
    for node in ast.walk(tree):
        for child in ast.iter_child_nodes(node):
            parents[child] = node
    # module-level names bound to a code (``UNSUPPORTED = "E2901"``) stand for it in calls
    aliases: dict[str, str] = {}
    for node in tree.body:
        if (
            isinstance(node, ast.Assign | ast.AnnAssign)
            and isinstance(node.value, ast.Constant)
            and isinstance(node.value.value, str)
            and CODE.match(node.value.value)
        ):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for t in targets:
                if isinstance(t, ast.Name):
                    aliases[t.id] = node.value.value
    rel = path.relative_to(REPO)
    uses = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            code = node.value
            if not CODE.match(code):
                continue
            parent = parents.get(node)
            if isinstance(parent, ast.Assign | ast.AnnAssign) and parent in tree.body:
                continue  # an alias: its uses are counted below
        elif isinstance(node, ast.Name) and node.id in aliases:
            code = aliases[node.id]
            parent = parents.get(node)
            if not isinstance(parent, ast.Call):
                continue
        else:
            continue
        sev = _severity_of_call(parent, node) if isinstance(parent, ast.Call) else None
        uses.append(Use(code, sev, f"{rel}:{node.lineno}"))
    return uses


def _all_uses() -> list[Use]:
    registry = Path(codes.__file__).resolve()
    paths = [p for p in sorted((REPO / "cgpy").rglob("*.py")) if p.resolve() != registry]
    return [u for p in paths for u in _uses_in(p)]


USES = _all_uses()


def test_the_scan_finds_the_codes() -> None:
    # guards the scan itself: it must see the diagnostics that tests elsewhere pin
    found = {u.code for u in USES}
    assert {"E0013", "E1001", "W1011", "E2901", "E3040", "E3100", "W3001"} <= found
    assert len(found) > 90


def test_every_code_literal_is_in_a_diagnostic_call() -> None:
    loose = [f"{u.where}: {u.code}" for u in USES if u.severity is None]
    assert not loose, (
        "code literals outside error(...)/warning(...)/fail(...)/Diagnostic(Severity.X, ...); "
        "raise them through one of those (or teach tests/test_codes.py the new call):\n"
        + "\n".join(loose)
    )


def test_every_code_used_is_registered() -> None:
    missing = sorted({f"{u.code} ({u.where})" for u in USES if u.code not in CODES})
    assert not missing, "unregistered codes; add them to cgpy/core/codes.py:\n" + "\n".join(
        missing
    )


def test_no_code_is_registered_twice() -> None:
    twice = [code for code, n in Counter(c.code for c in TABLE).items() if n > 1]
    assert not twice, f"registered more than once: {twice}"
    assert len(CODES) == len(TABLE)


def test_every_registered_code_is_raised() -> None:
    used = {u.code for u in USES}
    dead = [c.code for c in TABLE if c.code not in used and not c.raised_by]
    assert not dead, f"registered but raised nowhere in cgpy/ (and not marked raised_by): {dead}"


def test_call_sites_have_the_registered_severity() -> None:
    wrong = [
        f"{u.where}: {u.code} raised as {u.severity.value}, registered as "
        f"{CODES[u.code].severity.value}"
        for u in USES
        if u.severity is not None and u.code in CODES and u.severity is not CODES[u.code].severity
    ]
    assert not wrong, "\n".join(wrong)


@pytest.mark.parametrize("entry", TABLE, ids=lambda c: c.code)
def test_entry_is_well_formed(entry: codes.Code) -> None:
    assert CODE.match(entry.code)
    # the letter says the severity: W codes are warnings, E codes errors
    assert entry.severity is (Severity.WARNING if entry.code[0] == "W" else Severity.ERROR)
    assert entry.kind in EXAMPLE_KINDS
    assert entry.meaning and "\n" not in entry.meaning and not entry.meaning.endswith(".")
    assert entry.example.strip()
    assert entry.stage in (None, *(s.value for s in Stage))
    assert entry.cgc is None or re.fullmatch(r"C\d{4}", entry.cgc)


def test_codes_are_in_order() -> None:
    # the table (and so the document) reads in numbering order, warnings last
    keys = [(c.code[0] == "W", c.code) for c in TABLE]
    assert keys == sorted(keys)


def _diagnostics_of(entry: codes.Code) -> list[Diagnostic]:
    try:
        if entry.kind == "python":
            exec(compile(entry.example, f"<{entry.code} example>", "exec"), {"cgpy": cgpy})
            return []
        program = cgpy.compile(entry.example, stage=entry.stage, name="example.cg")
        if entry.kind == "glsl":
            _ = program.glsl
        return program.diagnostics
    except CgError as e:
        return e.diagnostics


RUNNABLE = [c for c in TABLE if c.kind in ("cg", "glsl", "python")]


@pytest.mark.parametrize("entry", RUNNABLE, ids=lambda c: c.code)
def test_example_triggers_its_code(
    entry: codes.Code, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    found = [d.code for d in _diagnostics_of(entry)]
    assert entry.code in found, f"{entry.code}'s example gives {found}:\n{entry.example}"
    severity = next(d.severity for d in _diagnostics_of(entry) if d.code == entry.code)
    assert severity is entry.severity


def test_most_examples_are_checked() -> None:
    # examples in words are for codes no input is known to reach; the rest are commands
    assert len(RUNNABLE) >= 65
    assert {c.code for c in TABLE if c.kind == "text"} <= {
        "E0014", "E0100", "E1020", "E1030", "E1099", "E3024", "E3302", "E3304", "E3306",
    }  # fmt: skip


COMMANDS = [c for c in TABLE if c.kind == "cmd"]


@pytest.mark.parametrize("entry", COMMANDS, ids=lambda c: c.code)
def test_command_example_is_a_cgpy_command_line(entry: codes.Code) -> None:
    # what follows '#' is a remark on the files; the rest must be a command line cgpy takes
    from cgpy.cli.main import build_parser

    words = shlex.split(entry.example.split("#")[0])
    assert words[0] == "cgpy"
    args = build_parser().parse_args(words[1:])
    assert args.command in ("run", "export", "conform", "compile", "inspect", "bench")


WITH_CGC = [c for c in TABLE if c.cgc and c.kind == "cg"]


@pytest.mark.cgc
@pytest.mark.skipif(find_cgc() is None, reason="cgc (NVIDIA Cg Toolkit) is not installed")
@pytest.mark.parametrize("entry", WITH_CGC, ids=lambda c: c.code)
def test_cgc_reports_the_recorded_code(entry: codes.Code, tmp_path: Path) -> None:
    path = tmp_path / "example.cg"
    path.write_text(entry.example + "\n")
    profile = {
        "vertex": "glslv", "geometry": "glslg", "tess-control": "gp5tcp", "tess-eval": "gp5tep"
    }.get(entry.stage or "", "glslf")  # fmt: skip
    result = run_cgc(path, profile)
    assert entry.cgc in [d.code for d in result.diagnostics], result.stderr


def test_diagnostic_refuses_an_unregistered_code() -> None:
    with pytest.raises(ValueError, match="E9999 is not registered"):
        Diagnostic(Severity.ERROR, "E9999", "no such code")
    with pytest.raises(ValueError, match="E1001 is an error"):
        Diagnostic(Severity.WARNING, "E1001", "an error's code as a warning")
    # a warning's code carries an error under --werror
    assert Diagnostic(Severity.ERROR, "W1011", "promoted").is_error


def test_werror_keeps_the_warning_code() -> None:
    entry = CODES["W1011"]
    with pytest.raises(CgError) as e:
        cgpy.compile(entry.example, name="example.cg", werror=True)
    assert [d.code for d in e.value.diagnostics if d.is_error] == ["W1011"]


def test_unknown_stage_and_unknown_mesh_have_their_own_codes() -> None:
    assert "stage" in CODES["E3003"].meaning and "mesh" in CODES["E3006"].meaning


def test_diagnostics_doc_is_generated_from_the_registry() -> None:
    doc = (REPO / "docs" / "diagnostics.md").read_text()
    assert doc == codes.markdown(), (
        "docs/diagnostics.md is stale: python -m cgpy.core.codes --markdown > docs/diagnostics.md"
    )
    for c in TABLE:
        assert f"## {c.code}\n" in doc


def test_readme_links_the_diagnostics_doc() -> None:
    assert "docs/diagnostics.md" in (REPO / "README.md").read_text()


def test_main_writes_the_markdown(capsys: pytest.CaptureFixture[str]) -> None:
    assert codes.main(["--markdown"]) == 0
    assert capsys.readouterr().out == codes.markdown()
    assert codes.main([]) == 2
