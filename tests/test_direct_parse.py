"""The AST built during the parse (cgpy/frontend/direct.py) against the tree path's.

``parse`` builds the syntax tree in the LALR parser's reductions; the tree path
(``parse(..., direct=False)``: a Lark-shaped tree, then ``TreeBuilder``) is the reference.  For
every input the two must give the same AST (``repr``, every span included) and the same
diagnostics (code, message, span, notes); and the direct path must really have built it: only
where the tree path reports nesting past the limit (E0020) or a bad literal (E0015) does it hand
over, and on a syntax error it raises the tree path's error at the same token.

Compared over the lab, a slice of the Cg Toolkit (programs and effects), the repository's own
Cg, fuzz mutants (tests/fuzz/mutate.py, the mutators of benchmarks/fuzz.py), the nesting cases
of tests/fuzz/pathological.py and CgFX values in several declarations; the whole Toolkit, all of
libretro's common-shaders (preprocessed with ``-DPARAMETER_UNIFORM``, as RetroArch compiles
them) and more mutants in the slow run.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from project_paths import COMMON_SHADERS

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import SourceRegistry
from cgpy.frontend import lalr
from cgpy.frontend import parser as P
from cgpy.frontend.preprocess import preprocess
from cgpy.frontend.tree_builder import BadLiteral
from tests.fuzz import pathological

ROOT = Path(__file__).resolve().parent.parent
TOOLKIT = Path("/usr/share/doc/nvidia-cg-doc/examples")
RETROARCH = {"PARAMETER_UNIFORM": "1"}
#: the syntax errors (a character no token starts, the end of the file, a token out of place)
SYNTAX = ("E0010", "E0011", "E0013")


def _diagnostics(bag: DiagnosticBag) -> list[Any]:
    return [(d.code, d.message, d.span, d.notes) for d in bag.items]


def agree(text: str, name: str, defines: dict[str, str] | None = None) -> str:
    """Parse ``text`` both ways and check they agree; what the tree path made of it ("ok" or
    the first diagnostic's code; "pp" where the preprocessor rejected it)."""
    pp = DiagnosticBag()
    pre = preprocess(text, name, pp, SourceRegistry(), defines, [str(Path(name).parent)])
    if pp.has_errors:
        return "pp"
    tree_diags, direct_diags = DiagnosticBag(), DiagnosticBag()
    tree_unit = P.parse(pre, tree_diags, direct=False)
    direct_unit = P.parse(pre, direct_diags)
    assert repr(direct_unit) == repr(tree_unit), name
    assert _diagnostics(direct_diags) == _diagnostics(tree_diags), name
    # the direct path itself (the type names are the text's, as ``parse`` left them)
    verdict = tree_diags.items[0].code if tree_diags.items else "ok"
    try:
        unit = P.parse_direct(pre)
    except lalr.TooDeepError:  # (the parse stops there: a syntax error later is the tree's)
        assert verdict in ("E0020", *SYNTAX), name
    except BadLiteral:
        assert verdict in ("E0015", *SYNTAX), name
    except lalr.UnexpectedInput:
        assert verdict in SYNTAX, name
    else:
        assert verdict == "ok", name
        assert repr(unit) == repr(tree_unit), name
    return verdict


def _files(root: Path, *patterns: str) -> list[Path]:
    if not root.is_dir():
        return []
    return sorted(p for pattern in patterns for p in root.rglob(pattern) if p.is_file())


LAB = _files(ROOT / "shaders_cg", "*.cg")
OWN = _files(ROOT / "tests", "*.cg", "*.cgfx") + _files(ROOT / "examples", "*.cg", "*.cgfx")
TOOLKIT_FILES = _files(TOOLKIT, "*.cg", "*.cgfx")


@pytest.mark.parametrize("path", LAB + TOOLKIT_FILES[::6], ids=lambda p: p.name)
def test_corpus_files_parse_alike(path: Path):
    assert agree(path.read_text(errors="replace"), str(path)) != "pp"


def test_the_repositorys_own_cg_parses_alike():
    if not OWN:
        pytest.skip("no Cg files under tests/ or examples/")
    verdicts = [agree(p.read_text(errors="replace"), str(p)) for p in OWN]
    assert "ok" in verdicts


def test_fuzz_mutants_parse_alike():
    from tests.fuzz.corpus import seeds
    from tests.fuzz.mutate import mutant

    found = seeds("toolkit") + seeds("repo")
    if not found:
        pytest.skip("no fuzz seeds (neither the Toolkit examples nor the lab)")
    verdicts = set()
    for i in range(250):
        m = mutant(found, 21, i)
        text = m.data.decode("utf-8", errors="replace")
        verdicts.add(agree(text, str(found[m.seed_index].path)))
    assert {"ok", "E0013"} <= verdicts  # both sides of the parse were met


@pytest.mark.parametrize(
    "build", [pathological.sums, pathological.blocks, pathological.calls, pathological.parens]
)
def test_nesting_at_and_past_the_limit_is_reported_alike(build: Any):
    from cgpy.core.stack import run_deep
    from cgpy.frontend.limits import MAX_NESTING

    # (on the compiler's deep stack: ``repr`` of a tree this deep recurses)
    assert run_deep(agree, build(MAX_NESTING - pathological.FRAME - 2), "ok.cg") == "ok"
    deep = run_deep(agree, build(3000), "deep.cg")
    assert deep == ("ok" if build is pathological.parens else "E0020")


@pytest.mark.parametrize(
    "text, verdict",
    [
        ("float4 main() : COLOR { int i = 019; return float4(i); }", "E0015"),
        ("int a = 08; int b = 1 +; float4 main() : COLOR { return 1; }", "E0013"),
        ("float4 main() : COLOR { return float4(1) }", "E0013"),
        ("float4 main() : COLOR { return float4(1); ", "E0011"),
        ("float4 main() : COLOR { return $; }", "E0010"),
        ("float a[][2] = {{1, 2}}; float4 main() : COLOR { return a[0][1]; }", "ok"),
        (
            "struct S { float a; }; S s = {1.5}; typedef S T; T t; float4 main() : COLOR "
            "{ [precise] float4 p = t.a + s.a; switch (1) { case 1: break; default: ; } "
            "for (int i = 0; i < 2; i++, p++) {} do { p--; } while (false); return p; }",
            "ok",
        ),
    ],
)
def test_edge_cases_parse_alike(text: str, verdict: str):
    assert agree(text, "edge.cg") == verdict



def _fresh_parser() -> Any:
    """A parser as ``parser._parser`` makes it, with nothing remembered yet (``_chains``,
    ``_gotos``, ``_words`` empty)."""
    from cgpy.frontend import tables

    with open(P.grammar_file()) as f:
        grammar = f.read()
    return lalr.Parser(tables.load(grammar), P._user_type, P._names_in_name_places)


def test_what_the_parser_remembers_does_not_change_a_tree():
    # ``reduce_with`` takes the states it reaches after a reduction and its unit links from
    # ``_gotos`` (by rule name, state below and next terminal) once they are known: the same
    # trees with every such state found afresh (a new parser for each file) as with those a
    # long-lived parser remembers from the files before (in another order: the cases each one
    # meets first differ)
    paths = (LAB + TOOLKIT_FILES[::9])[:24]
    assert len(paths) > 10
    warm = _fresh_parser()
    pres = []
    for path in reversed(paths):
        pre = preprocess(path.read_text(errors="replace"), str(path), DiagnosticBag(),
                         SourceRegistry(), None, [str(path.parent)])
        P.parse(pre, DiagnosticBag())  # (finds the text's type names, as ``parse`` does)
        pres.append((path, pre, set(P._type_names), repr(P.parse_direct(pre, warm))))
    assert warm._gotos and not warm._chains  # every chain was taken after its reduction
    for path, pre, names, seen in reversed(pres):
        P._type_names.clear()
        P._type_names.update(names)
        cold = _fresh_parser()
        assert repr(P.parse_direct(pre, cold)) == seen, path
        assert repr(P.parse_direct(pre, warm)) == seen, path


def test_a_token_reaches_a_tree_only_as_a_token(monkeypatch: pytest.MonkeyPatch):
    # a token stands on the parser's stack by its index; the rules ``_token_keepers`` says keep
    # none make their trees as they are (``bare``), the others turn the indices into ``Token``s
    # (``tree``): a rule wrongly said to keep none would give a ``b_`` method an int
    from cgpy.frontend import direct

    bare, tree = direct.DirectBuilder.bare, direct.DirectBuilder.tree
    met: dict[str, int] = {}

    def checked_bare(b: Any, name: str, kept: list[Any], lo: int, hi: int) -> Any:
        assert not any(type(c) is int for c in kept), name
        return bare(b, name, kept, lo, hi)

    def counted_tree(b: Any, name: str, kept: list[Any], lo: int, hi: int) -> Any:
        made = tree(b, name, kept, lo, hi)
        tokens = [c for c in made.children if type(c) is lalr.Token]
        indices = [c for c in kept if type(c) is int]
        assert [str(t) for t in tokens] == [b.values[i] for i in indices], name
        assert [t.end_pos for t in tokens] == [b.ends[i] for i in indices], name
        met[name] = met.get(name, 0) + len(tokens)
        return made

    monkeypatch.setattr(direct.DirectBuilder, "bare", checked_bare)
    monkeypatch.setattr(direct.DirectBuilder, "tree", counted_tree)
    monkeypatch.setattr(direct, "_plan", direct._plan.__wrapped__)  # (actions of the patched)
    for path in (LAB + TOOLKIT_FILES[::9])[:30] + [None]:
        text = EFFECT if path is None else path.read_text(errors="replace")
        name = "effect.cgfx" if path is None else str(path)
        pre = preprocess(text, name, DiagnosticBag(), SourceRegistry(), None)
        P.parse(pre, DiagnosticBag(), direct=False)  # (the text's type names)
        P.parse_direct(pre)
    assert met.get("qualifier") and met.get("semantic_value") and met.get("annotation")


def test_the_rules_that_keep_tokens():
    from cgpy.frontend.direct import _token_keepers

    parser = P._parser()
    keepers = _token_keepers(parser)
    names = {True: set(), False: set()}
    for rule, keeps in zip(parser.rules, keepers, strict=True):
        names[keeps].add(rule[0])
    # a terminal kept; a spliced list with one (`_assign_op`); CgFX strings (a spliced list)
    assert {"qualifier", "semantic_value", "fn_tag", "binary", "assignment"} <= names[True]
    assert "string_value" in names[True]
    assert not {"args", "var_decl", "block", "declarator_list", "initializer"} & names[True]
    assert all(len(e) == rule[2] for rule, e in zip(parser.rules, parser.expansions, strict=True))


EFFECT = """
texture t1 <string ResourceName = "a.png"; float k = 2;>;
sampler2D s1 = sampler_state { Texture = <t1>; MinFilter = Linear; };
float4 f(uniform sampler2D s = sampler_state { Texture = <t1>; }) : COLOR { return 1; }
sampler2D s2 = sampler_state { Texture = <t2>; }, s3 = sampler_state { MagFilter = Point; };
string names[2] = {"x" "y", "z"};
technique T <string a = "b";> {
  pass P0 <int n = 1;> { VertexProgram = compile arbvp1 vs(1); FragmentProgram = NULL; }
  pass P1 { FragmentProgram = compile arbfp1 "-O2" fs(s1); DepthTestEnable = true; }
}
technique U { pass { VertexProgram = compile glslv vs(); } }
"""


def test_cgfx_values_are_listed_in_the_tree_paths_order():
    assert agree(EFFECT, "effect.cgfx") == "ok"
    pre = preprocess(EFFECT, "effect.cgfx", DiagnosticBag(), SourceRegistry())
    unit = P.parse(pre, DiagnosticBag())
    assert unit is not None and len(unit.effect_values) > 10


@pytest.mark.slow
def test_the_whole_toolkit_parses_alike():
    if not TOOLKIT_FILES:
        pytest.skip("the Cg Toolkit examples are not installed")
    for path in TOOLKIT_FILES:
        agree(path.read_text(errors="replace"), str(path))


@pytest.mark.slow
def test_many_fuzz_mutants_parse_alike():
    from tests.fuzz.corpus import seeds
    from tests.fuzz.mutate import mutant

    found = seeds("all")
    if not found:
        pytest.skip("no fuzz seeds")
    for i in range(3000):
        m = mutant(found, 5, i)
        agree(m.data.decode("utf-8", errors="replace"), str(found[m.seed_index].path))


@pytest.mark.slow
def test_libretro_parses_alike():
    if not COMMON_SHADERS.is_dir():
        pytest.skip(f"no libretro common-shaders at {COMMON_SHADERS} (benchmarks/get_corpus.sh)")
    files = _files(COMMON_SHADERS, "*.cg")
    assert len(files) > 500
    verdicts = [agree(p.read_text(errors="replace"), str(p), RETROARCH) for p in files]
    assert verdicts.count("ok") > 400
