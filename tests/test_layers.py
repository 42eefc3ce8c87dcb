"""The layering rule (``cgpy.core.layers``) holds for every import in ``cgpy/``.

Every module is read with ``ast``; every import of a cgpy module counts, wherever it is written:
at the top, inside a function, under ``if TYPE_CHECKING:``, or as an
``importlib.import_module("cgpy....")`` string (an f-string counts by its constant prefix).
Three rules, each a test that prints every offending import with its file and line:

* no import climbs to a higher rank;
* packages of one rank (and parts of one rank inside a package) do not import each other;
* no two modules import each other, directly or through others (a cycle).
"""

from __future__ import annotations

import ast
import functools
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest
from project_paths import ROOT

from cgpy.core.layers import INNER, LAYERS, rank_of

PACKAGE = ROOT / "cgpy"


@dataclass(frozen=True)
class Import:
    source: str  # the importing module, "cgpy.runtime.backend"
    target: str  # the imported cgpy module, resolved to one that exists
    path: Path
    line: int

    def where(self) -> str:
        return f"{self.path.relative_to(ROOT)}:{self.line}"


def module_name(path: Path, root: Path = ROOT) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


@functools.cache
def modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def resolve(name: str, known: Iterable[str]) -> str | None:
    """The longest existing module ``name`` starts with (``cgpy.a.b.attr`` -> ``cgpy.a.b``)."""
    names = set(known)
    while name and name not in names:
        name = name.rpartition(".")[0]
    return name or None


def _import_string(call: ast.Call) -> str | None:
    """The module named by ``import_module("cgpy.x")`` / ``__import__`` (an f-string by its
    constant prefix, ``f"cgpy.cli.{name}"`` -> ``cgpy.cli``)."""
    func = call.func
    name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", None)
    if name not in ("import_module", "__import__") or not call.args:
        return None
    arg = call.args[0]
    if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
        return arg.value
    if isinstance(arg, ast.JoinedStr) and arg.values and isinstance(arg.values[0], ast.Constant):
        return str(arg.values[0].value).rstrip(".")
    return None


def imported_names(tree: ast.AST, module: str, is_package: bool) -> Iterator[tuple[str, int]]:
    """Every absolute name ``tree`` imports, with its line: ``from a import b`` gives ``a.b``
    (a submodule, or an attribute that ``resolve`` trims back to ``a``)."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, node.lineno
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = module.split(".") if is_package else module.split(".")[:-1]
                base = base[: len(base) - (node.level - 1)]
                parent = ".".join([*base, *([node.module] if node.module else [])])
            else:
                parent = node.module or ""
            for alias in node.names:
                yield f"{parent}.{alias.name}", node.lineno
        elif isinstance(node, ast.Call):
            name = _import_string(node)
            if name is not None:
                yield name, node.lineno


def imports_of(module: str, path: Path, known: Iterable[str]) -> list[Import]:
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    out: dict[tuple[str, int], Import] = {}  # one per target and line
    known = list(known)
    for name, line in imported_names(tree, module, path.name == "__init__.py"):
        if name != "cgpy" and not name.startswith("cgpy."):
            continue
        target = resolve(name, known)
        if target is not None and target != module:
            out.setdefault((target, line), Import(module, target, path, line))
    return list(out.values())


@functools.cache
def all_imports() -> tuple[Import, ...]:
    mods = modules()
    return tuple(i for m, p in mods.items() for i in imports_of(m, p, mods))


# ----------------------------------------------------------------------------- the rule


def parts(module: str) -> list[str]:
    """``cgpy.runtime.cpu.runner`` -> ``["runtime", "cpu", "runner"]``; ``cgpy`` and
    ``cgpy.api`` are both ``["api"]``."""
    rest = module.split(".")[1:]
    return rest or ["api"]


def unranked(module: str) -> str | None:
    """Why ``module`` has no place in the rule, or None."""
    p = parts(module)
    ranks = LAYERS
    for depth, unit in enumerate(p):
        if rank_of(unit, ranks) is None:
            where = "cgpy" if depth == 0 else "cgpy." + ".".join(p[:depth])
            return f"'{unit}' has no rank in {where} (add it to cgpy/core/layers.py)"
        inner = INNER.get(".".join(p[: depth + 1]))
        if inner is None:
            return None
        ranks = inner
    return None


def violation(source: str, target: str) -> tuple[str, str] | None:
    """``("climbs" | "siblings", why)`` when ``source`` may not import ``target``."""
    a, b = parts(source), parts(target)
    ranks = LAYERS
    depth = 0
    while depth < len(a) and depth < len(b):
        ua, ub = a[depth], b[depth]
        where = "cgpy" if depth == 0 else "cgpy." + ".".join(a[:depth])
        if ua != ub:
            ra, rb = rank_of(ua, ranks), rank_of(ub, ranks)
            if ra is None or rb is None:
                return None  # reported by test_every_module_is_ranked
            if rb < ra:
                return "climbs", f"{ua} sits below {ub} in {where}"
            if rb == ra:
                return "siblings", f"{ua} and {ub} share a rank in {where}: siblings do not meet"
            return None
        inner = INNER.get(".".join(a[: depth + 1]))
        if inner is None:
            return None  # inside one unranked package: free
        ranks = inner
        depth += 1
    return None  # a package and its own __init__


def violations(kind: str, imports: Iterable[Import]) -> list[str]:
    out = []
    for i in imports:
        v = violation(i.source, i.target)
        if v is not None and v[0] == kind:
            out.append(f"{i.where()}: {i.source} imports {i.target}: {v[1]}")
    return out


def cycles(imports: Iterable[Import]) -> list[list[str]]:
    """The strongly connected groups of two or more modules (Tarjan), each sorted."""
    graph: dict[str, set[str]] = {}
    for i in imports:
        graph.setdefault(i.source, set()).add(i.target)
        graph.setdefault(i.target, set())
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    groups: list[list[str]] = []

    def visit(v: str) -> None:  # recursion depth is bounded by the module count
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                groups.append(sorted(group))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(groups)


def cycle_report(imports: Iterable[Import]) -> list[str]:
    imports = list(imports)
    out = []
    for group in cycles(imports):
        members = set(group)
        out.append("cycle: " + " <-> ".join(group))
        out.extend(
            f"    {i.where()}: {i.source} imports {i.target}"
            for i in imports
            if i.source in members and i.target in members
        )
    return out


def _fail_with(lines: list[str], what: str) -> None:
    if lines:
        pytest.fail(f"{len(lines)} {what}:\n" + "\n".join(lines), pytrace=False)


# ----------------------------------------------------------------------------- the tests


def test_every_module_is_ranked():
    lines = [f"{p.relative_to(ROOT)}: {why}" for m, p in modules().items()
             if (why := unranked(m)) is not None]  # fmt: skip
    _fail_with(lines, "modules outside the rule")


def test_no_import_climbs_a_layer():
    _fail_with(violations("climbs", all_imports()), "imports climb to a higher layer")


def test_siblings_do_not_import_each_other():
    _fail_with(violations("siblings", all_imports()), "imports between siblings")


def test_no_import_cycles():
    _fail_with(cycle_report(all_imports()), "lines of import cycles")


# ----------------------------------------------------------------------------- the checker


def test_the_walker_sees_every_kind_of_import():
    source = (
        "import cgpy.ir.types\n"
        "from cgpy.core.source import Span\n"
        "from . import walk\n"
        "from typing import TYPE_CHECKING\n"
        "if TYPE_CHECKING:\n"
        "    from cgpy.sema import checker\n"
        "def f():\n"
        "    from cgpy.backends.glsl import writer\n"
        "    importlib.import_module('cgpy.cli.run')\n"
        "    importlib.import_module(f'cgpy.tools.{name}')\n"
    )
    got = list(imported_names(ast.parse(source), "cgpy.ir.nodes", False))
    assert got == [
        ("cgpy.ir.types", 1), ("cgpy.core.source.Span", 2), ("cgpy.ir.walk", 3),
        ("typing.TYPE_CHECKING", 4), ("cgpy.sema.checker", 6),
        ("cgpy.backends.glsl.writer", 8), ("cgpy.cli.run", 9), ("cgpy.tools", 10),
    ]  # fmt: skip
    assert resolve("cgpy.core.source.Span", ["cgpy", "cgpy.core", "cgpy.core.source"]) == (
        "cgpy.core.source"
    )


@pytest.mark.parametrize(
    "source, target, kind",
    [
        ("cgpy.core.source", "cgpy.cli.main", "climbs"),
        ("cgpy.runtime.host.params", "cgpy.tools.bench.quality", "climbs"),
        ("cgpy.backends.glsl.writer", "cgpy.api", "climbs"),
        ("cgpy.runtime.host.scene", "cgpy.runtime.backend", "climbs"),
        ("cgpy.backends.glsl.expr", "cgpy.backends.numpy.expr", "siblings"),
        ("cgpy.sema.checker", "cgpy.backends.glsl.writer", "siblings"),
        ("cgpy.runtime.cpu.runner", "cgpy.runtime.gpu.gl", "siblings"),
        ("cgpy.tools.bench.report", "cgpy.oracle", "siblings"),
        ("cgpy.cli.run", "cgpy.runtime.backend", None),
        ("cgpy", "cgpy.api", None),
        ("cgpy.runtime.host.params", "cgpy", None),
        ("cgpy.backends.glsl.expr", "cgpy.backends.glsl.writer", None),
        ("cgpy.oracle", "cgpy.oracle.cg_runtime", None),
    ],
)
def test_the_rule(source, target, kind):
    got = violation(source, target)
    assert (got[0] if got else None) == kind


def test_cycles_are_found_through_other_modules():
    p = Path(ROOT / "x.py")
    edges = [("a", "b"), ("b", "c"), ("c", "a"), ("c", "d"), ("d", "e"), ("e", "d"), ("f", "a")]
    imports = [Import(s, t, p, 1) for s, t in edges]
    assert cycles(imports) == [["a", "b", "c"], ["d", "e"]]
    assert cycle_report(imports)[0] == "cycle: a <-> b <-> c"
    assert unranked("cgpy.nowhere.x") is not None and unranked("cgpy.runtime.nowhere") is not None
    assert unranked("cgpy.backends.glsl.writer") is None


def test_the_diagram_draws_from_the_rule(tmp_path):
    pytest.importorskip("matplotlib", reason="the diagram needs matplotlib (the test extra)")
    import subprocess
    import sys

    out = tmp_path / "architecture.png"
    script = ROOT / "docs" / "make_architecture_diagram.py"
    done = subprocess.run([sys.executable, str(script), str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    from PIL import Image

    with Image.open(out) as image:
        assert image.size == (1600, 900)
