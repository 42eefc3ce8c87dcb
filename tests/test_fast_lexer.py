"""The fast lexer of cgpy/frontend/lalr.py (``Parser._fast_tokens``) against the combined pattern.

``_fast_scanner`` reorders Lark's terminals (a word whole first, typed once by the combined
pattern; blanks folded into the next match); it must give the tokens, types and offsets that one
match of the combined pattern at each offset gives (``_slow_tokens``), and the same lexical
error where there is one.  Compared over the lab and a slice of the toolkit (all of the toolkit
and of libretro's common-shaders in the slow run), fuzz mutants and generated soups of terminal
fragments; the whole parse is compared with Lark's in tests/test_lalr.py.  The pieces the fast
pattern is made of are checked on their own: the literal terminals' trie against Lark's order,
what a terminal can start with (never "no" where a match says yes), the inner groups made
non-capturing, and a grammar whose literals cannot be moved left to the slow lexer.
"""

from __future__ import annotations

import random
import re
from pathlib import Path
from typing import Any

import pytest
from project_paths import COMMON_SHADERS

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import SourceRegistry
from cgpy.frontend import lalr
from cgpy.frontend import parser as P
from cgpy.frontend.preprocess import preprocess

ROOT = Path(__file__).resolve().parent.parent
TOOLKIT = Path("/usr/share/doc/nvidia-cg-doc/examples")


def _lexed(f: Any, text: str) -> Any:
    try:
        return [(t.type, str(t), t.start_pos, t.end_pos) for t in f(text)]
    except lalr.LexError as e:
        return ("LexError", e.pos_in_stream)


def _agree(text: str) -> None:
    parser = P._parser()
    P._type_names.clear()
    P._type_names.update(P.find_type_names(P._COMMENTLESS_STRINGS.sub('""', text)))
    slow = _lexed(parser._slow_tokens, text)
    assert parser._fast is not None
    assert _lexed(parser.tokens, text) == slow, text[:200]


def _preprocessed(text: str, name: str, defines: dict[str, str] | None = None) -> str:
    diags = DiagnosticBag()
    return preprocess(text, name, diags, SourceRegistry(), defines).text


#: fragments of every terminal, and of what lies between them
_SOUP = [
    "float", "float4", "float4x4", "float5", "half3x", "sampler2D", "samplerCUBE", "sampler",
    "int1", "bool", "true", "false", "truex", "in", "inout", "int", "out_", "uniform", "const",
    "technique", "string", "pass", "struct", "return", "if", "else", "for", "x", "_", "S", "a1",
    "0", "1", "12", "017", "089", "0x1F", "0Xg", "1u", "1U", "1.", ".5", "1.5", "1e3", "1E+3",
    "1e", "1.5f", "2h", "3x", "4F", ".", "..", "e", "f", "\u0663", "\u0663.5",
    "+", "-", "*", "/", "%", "=", "<", ">", "!", "&", "|", "^", "~", "?", ":", ",", ";",
    "(", ")", "[", "]", "{", "}", "<<=", ">>=", "^^", "&&", "||", "++", "--", "->",
    " ", "  ", "\t", "\n", "\r", "\x0c", "\r\n", "\u00a0", "\u2028",
    '"', '"s"', '"a b"', "'", "@", "@@type@@", "#", "\\", "$", "`", "\u00e9", "caf\u00e9",
]


def test_the_fast_lexer_is_built_for_the_grammar():
    assert P._parser()._fast is not None


def test_generated_soups_lex_alike():
    rng = random.Random(15)
    for _ in range(3000):
        parts = [rng.choice(_SOUP) for _ in range(rng.randint(0, 24))]
        _agree("".join(parts))
        _agree(" ".join(parts))


def test_edge_cases_lex_alike():
    for text in (
        "",
        " ",
        " \n\t ",
        "x",
        "x ",
        "x \u00a0",
        "x\u00a0 ",
        "x @",
        "@",
        '"unterminated',
        "float4 main() : COLOR { return 1; }\n\n",
        "struct S { float a; }; S f(S s) { return s; }",
    ):
        _agree(text)


def test_a_words_type_follows_each_texts_type_names():
    # the lexer remembers each word's terminal, not what ``retype`` made of it in one text
    parser = P._parser()
    for text, kind in (("struct S { float a; }; S f;", "TYPE_NAME"), ("float S;", "NAME")):
        P._type_names.clear()
        P._type_names.update(P.find_type_names(text))
        assert {t.type for t in parser.tokens(text) if str(t) == "S"} == {kind}, text
        _agree(text)


def test_a_pattern_of_another_shape_is_lexed_the_slow_way():
    assert lalr._groups("(?P<A>a)|b") is None
    assert lalr._groups("(?P<A>(?P<B>a))") is None
    assert lalr._fast_scanner("(?P<A>a)|(?P<B>b)", 0, ()) is None  # no NAME, no blanks
    assert lalr._fast_scanner("nothing of Lark's", 0, ()) is None


LAB = sorted((ROOT / "shaders_cg").rglob("*.cg"))
SLICE = sorted(TOOLKIT.rglob("*.cg"))[::5] if TOOLKIT.is_dir() else []


@pytest.mark.parametrize("path", LAB + SLICE, ids=lambda p: p.name)
def test_corpus_files_lex_alike(path: Path):
    text = path.read_text(errors="replace")
    _agree(text)  # the source as written: comments, directives, strings
    _agree(_preprocessed(text, str(path)))


def test_fuzz_mutants_lex_alike():
    from tests.fuzz.corpus import seeds
    from tests.fuzz.mutate import mutant

    found = seeds("toolkit")
    if not found:
        pytest.skip("no fuzz seeds (the Cg Toolkit examples are not installed)")
    for i in range(300):
        _agree(mutant(found, 15, i).data.decode("utf-8", errors="replace"))


@pytest.mark.slow
def test_the_whole_toolkit_lexes_alike():
    if not TOOLKIT.is_dir():
        pytest.skip("the Cg Toolkit examples are not installed")
    for path in sorted(TOOLKIT.rglob("*.cg")):
        text = path.read_text(errors="replace")
        _agree(text)
        _agree(_preprocessed(text, str(path)))


@pytest.mark.slow
def test_libretro_lexes_alike():
    if not COMMON_SHADERS.is_dir():
        pytest.skip(f"no libretro common-shaders at {COMMON_SHADERS} (benchmarks/get_corpus.sh)")
    files = sorted(COMMON_SHADERS.rglob("*.cg"))
    assert len(files) > 500
    for path in files:
        text = path.read_text(errors="replace")
        _agree(text)
        _agree(_preprocessed(text, str(path), {"PARAMETER_UNIFORM": "1"}))


# -- the pieces of the fast pattern

#: the grammar's terminals, as Lark's combined pattern lists them
_GROUPS = lalr._groups(P._parser()._pattern) or []


def _literal_texts() -> list[str]:
    return [t for _, b in _GROUPS if (t := lalr._literal(b, 0)) is not None]


def _same_match(a: re.Pattern[str], b: re.Pattern[str], text: str) -> None:
    ma, mb = a.match(text), b.match(text)
    assert (ma and ma.group()) == (mb and mb.group()), (a.pattern, text)


def test_the_literal_group_matches_what_lark_order_matches():
    # every string of up to three of the literals' characters (and one other), the grammar's
    # literals: the trie's match is the first literal in Lark's order that matches
    texts = _literal_texts()
    assert {"<<=", "<<", "<", ";", "."} <= set(texts)
    trie = re.compile(lalr._literal_group(texts))
    ordered = re.compile("|".join(re.escape(t) for t in texts))
    chars = sorted({c for t in texts for c in t if not c.isalpha()} | {"x"})
    for a in chars:
        _same_match(trie, ordered, a)
        for b in chars:
            _same_match(trie, ordered, a + b)
            for c in "<>=&|+-x":
                _same_match(trie, ordered, a + b + c)


def test_random_literal_sets_match_as_in_their_order():
    rng = random.Random(15)
    for _ in range(400):
        texts = list(dict.fromkeys("".join(rng.choice("ab=") for _ in range(rng.randint(1, 3)))
                                   for _ in range(rng.randint(1, 6))))
        group = re.compile(lalr._literal_group(texts))
        ordered = re.compile("|".join(re.escape(t) for t in texts))
        for n in range(5):
            for _ in range(8):
                _same_match(group, ordered, "".join(rng.choice("ab=") for _ in range(n)))


def test_a_literal_is_one_text_only():
    assert lalr._literal(r"\&\&", 0) == "&&"
    assert lalr._literal("<<=", 0) == "<<="
    assert lalr._literal(r"\d+", 0) is None
    assert lalr._literal(".", 0) is None  # any character, not a dot
    assert lalr._literal("a|b", 0) is None
    assert lalr._literal("ab", re.I) is None  # ab, AB, aB, Ab


def test_what_a_terminal_can_start_with():
    others = [b for n, b in _GROUPS if lalr._literal(b, 0) is None]
    probes = [chr(c) for c in range(32, 127)] + ["\u0663", "\u00e9", "\t", "\n"]
    tails = ["", "0", "5", "e3", "x", '"', ".", "1.5"]
    for body in others + [r"a?b", r"(?:ab)*c", r"(x|)y", r"[^a]", r"\s+", r"\w"]:
        pattern = re.compile(body)
        for c in probes:
            if any(pattern.match(c + t) for t in tails):
                assert lalr._can_start(body, c, 0), (body, c)
    assert not lalr._can_start(r"\d+", ";", 0)
    assert not lalr._can_start(r'"[^"\n]*"', "a", 0)
    assert not lalr._can_start(r"(?:a|b)c", "c", 0)
    assert lalr._can_start(r"a*", "z", 0)  # it can match nothing: then anything follows
    assert lalr._can_start(r"(?=a)", "z", 0)  # a look-ahead: not sure, so it can
    assert lalr._can_start(r"\d", "\u0663", 0)


def test_inner_groups_are_made_non_capturing():
    for _, body in _GROUPS:
        made = lalr._uncaptured(body, 0)
        assert re.compile(made).groups == 0, body
        for text in _SOUP:
            _same_match(re.compile(made), re.compile(body), text)
    assert lalr._uncaptured(r"[(]a(b)", 0) == r"[(]a(?:b)"
    assert lalr._uncaptured(r"[]()]", 0) == r"[]()]"
    assert lalr._uncaptured(r"(a)\1", 0) == r"(a)\1"  # a back-reference needs its group


def test_a_literal_before_a_terminal_that_starts_alike_is_left_to_the_slow_lexer():
    # DOT before FLOAT (which can start with a dot), and FLOAT not at the end: no reordering
    # keeps Lark's choice, so there is no fast pattern
    pattern = r"(?P<NAME>[A-Za-z_]\w*)|(?P<DOT>\.)|(?P<FLOAT>\.\d+)|(?P<WS>[ ]+)"
    assert lalr._fast_scanner(pattern, 0, ["WS"]) is None
    # FLOAT first: the dot is tried after it, as Lark has it
    pattern = r"(?P<NAME>[A-Za-z_]\w*)|(?P<FLOAT>\.\d+)|(?P<DOT>\.)|(?P<WS>[ ]+)"
    scanner = lalr._fast_scanner(pattern, 0, ["WS"])
    assert scanner is not None
    m = scanner.pattern.match(".5")
    assert m is not None and scanner.kinds[m.lastindex or 0] == "FLOAT"
    m = scanner.pattern.match(".x")
    assert m is not None and scanner.literals[m.group(m.lastindex or 0)] == "DOT"
