"""The GLSL writer's questions about operand texts (``backends/glsl/analysis``): whether a
text needs parentheses as an operand (``is_atomic``), and its outer parentheses dropped where
it stands alone (``bare``).  Both scan only the brackets, in C; here they are checked against
the plain character-by-character definitions, on fixed cases and on generated texts."""

from __future__ import annotations

import random
import re
from pathlib import Path

import pytest

from cgpy.backends.glsl.analysis import bare, is_atomic
from cgpy.backends.glsl.types import float_literal


def _closes_at_end(text: str, start: int) -> bool:
    depth = 0
    for i in range(start, len(text)):
        if text[i] == "(":
            depth += 1
        elif text[i] == ")":
            depth -= 1
            if depth == 0:
                return i == len(text) - 1
    return False


def reference_is_atomic(text: str) -> bool:
    text = text.strip()
    if re.match(r"^[A-Za-z_]\w*$", text) or re.match(r"^[0-9][0-9.eE+\-]*u?$", text):
        return True
    if text in ("true", "false"):
        return True
    m = re.match(r"^[A-Za-z_][\w\[\]]*\s*\(", text)
    start = m.end() - 1 if m else (0 if text.startswith("(") else -1)
    return start >= 0 and _closes_at_end(text, start)


def reference_bare(text: str) -> str:
    if not (text.startswith("(") and reference_is_atomic(text)):
        return text
    depth = 0
    for ch in text[1:-1]:
        if ch in "([":
            depth += 1
        elif ch in ")]":
            depth -= 1
        elif ch == "," and depth == 0:
            return text
    return text[1:-1]


@pytest.mark.parametrize(
    "text, atomic, alone",
    [
        ("a", True, "a"),
        ("1.5", True, "1.5"),
        ("(a + b)", True, "a + b"),
        ("(a) + (b)", False, "(a) + (b)"),
        ("f(a, b)", True, "f(a, b)"),
        ("f(a)(b)", False, "f(a)(b)"),
        ("(f(a, b) + c)", True, "f(a, b) + c"),
        ("(a, b)", True, "(a, b)"),
        ("(v[i, j])", True, "v[i, j]"),
        ("((a)", False, "((a)"),
        ("vec3(1.0)[0]", False, "vec3(1.0)[0]"),
        ("  (x)  ", True, "  (x)  "),
        ("a[1](b)", True, "a[1](b)"),
    ],
)
def test_fixed_cases(text: str, atomic: bool, alone: str):
    assert is_atomic(text) is atomic
    assert bare(text) == alone


def test_generated_texts_agree_with_the_definitions():
    rng = random.Random(15)
    pieces = ["(", ")", "[", "]", ",", "a", "b1", " ", "f(", "1.0", "+", "x.y", "true", "_"]
    for _ in range(20_000):
        t = "".join(rng.choice(pieces) for _ in range(rng.randint(0, 24)))
        for text in (t, f"({t})", f"f({t})"):
            assert is_atomic(text) == reference_is_atomic(text), text
            assert bare(text) == reference_bare(text), text


def test_float_literals_keep_zero_signs_and_repeat():
    # the literal texts are remembered per value: -0.0 equals 0.0 but is written apart
    assert [float_literal(v) for v in (0.0, -0.0, 0.0, -0.0)] == ["0.0", "(-0.0)"] * 2
    assert float_literal(0.1) == float_literal(0.1) == "0.1"
    assert float_literal(-2.5) == "(-2.5)"
    assert float_literal(float("inf")) == "uintBitsToFloat(0x7F800000u)"
    assert float_literal(float("nan")) == "uintBitsToFloat(0x7FC00000u)"


_OPERATORS = """
uniform int n;
uniform float4x4 M;
uniform float2x2 A;
float4 main(float4 p : TEXCOORD0, float4 q : TEXCOORD1) : COLOR
{
    int i = n, j = 3;
    float x = p.x;
    bool b = p.y > 0.5;
    int k = (i & j) | (i ^ 5) | (i << 1) | (j >> 1) | ~i;
    bool c = !b && (x > 1.0) || (b ^ (x < 0.0));
    float y = (x = q.z) + (i++) + (--j) + (++i);
    float4x4 m = (M + M) - M * 2.0;
    float2x2 a = A / 2.0;
    bool2 bv = !(p.xy > q.xy);
    return float4(y, k, c ? 1 : 0, m[0][0] + a[1][1] + bv.x) + mul(M, p);
}
"""


def test_the_texts_the_writer_notes_as_wrapped_are_what_the_definitions_say(monkeypatch):
    # ``wrapped`` lets is_atomic and bare answer without reading the text: that is right only
    # for a parenthesised text whose inside has no comma at its top level
    import cgpy
    from cgpy.backends.glsl import analysis, assign, expr

    noted: list[str] = []

    def noting(text: str) -> str:
        noted.append(text)
        return analysis.wrapped(text)

    monkeypatch.setattr(expr, "wrapped", noting)
    monkeypatch.setattr(assign, "wrapped", noting)
    lab = Path(__file__).resolve().parent.parent / "shaders_cg" / "lab5"
    programs = []
    for path in sorted(lab.glob("*.cg")):
        stage = "vertex" if "vertex" in path.name else "fragment"
        programs.append(cgpy.compile(path, stage=stage))
    # the operators the lab does not write: integer and logical ones, a not, assignments and
    # ++/-- inside expressions, matrix arithmetic
    programs.append(cgpy.compile(_OPERATORS, stage="fragment"))
    for program in programs:
        for target in ("glsl", "glsl-es"):
            program.glsl_output(target)
    assert len(noted) > 100
    for start in ("(x = ", "(i++)", "(--j)", "(~i)", "(!b)", "((!b) && ", "(i & j)", "(M + M)"):
        assert any(text.startswith(start) for text in noted), start
    for text in noted:
        assert reference_is_atomic(text), text
        assert reference_bare(text) == text[1:-1], text
        assert is_atomic(text) and bare(text) == text[1:-1]


#: argument texts as the writer makes them: each balanced, some parenthesised or with commas
_BALANCED = ["a", "(a + b)", "f(x, (y))", "v.xy", "m[1][2]", "(-0.5)", "(i, b)", "g()", "t[int(i)]"]


def _reference_marked(template: str) -> str | None:
    """The template as str.format's own parser reads it, a NUL for each plain field."""
    import string

    try:
        parts = list(string.Formatter().parse(template))
    except ValueError:
        return None
    out = []
    for text, field, spec, conversion in parts:
        out.append(text)
        if field is not None:
            if not (field == "" or field.isdigit()) or spec or conversion:
                return None
            out.append("\0")
    return "".join(out)


def test_a_call_shaped_spelling_is_atomic_whatever_balanced_arguments_it_is_given():
    # intrinsic_call takes such a spelling's text as atomic without reading it again: right
    # only if no argument text (each balanced) can close the call's parenthesis early
    from cgpy.backends.glsl.intrinsics import _call_shaped, _marked
    from cgpy.stdlib.table import INTRINSICS

    templates = sorted({e.glsl for e in INTRINSICS.values() if isinstance(e.glsl, str)})
    assert sum(map(_call_shaped, templates)) > 20
    for template in [*templates, "f({{}}, {0})", "f({{{0}}})", "f({0:>4})", "f({", "f(})"]:
        assert _marked(template) == _reference_marked(template), template
    rng = random.Random(7)
    for template in templates:
        for _ in range(30):
            text = template.format(*(rng.choice(_BALANCED) for _ in range(8)))
            if _call_shaped(template):
                assert reference_is_atomic(text), (template, text)
    assert _call_shaped("dot({0}, {1})") and _call_shaped("f(({0}), g({1}))")
    for template in ("{0}", "{0}.x", "f({0})[1]", "f({0}) * g({1})", "({0} * {1})",
                     "texture({0}, {1}).xyz", "f({0:>4})", "f({0!r})", "f(a) + {0}"):
        assert not _call_shaped(template), template


def test_repeated_arguments_are_the_stand_ins_a_probe_uses_twice():
    from cgpy.backends.glsl.intrinsics import repeated

    def by_pattern(probe: str, count: int) -> list[int]:  # one search per argument
        return [i for i in range(count) if len(re.findall(rf"\bcg_ph{i}_\b", probe)) > 1]

    probes = [
        "f(cg_ph0_, cg_ph1_)",
        "(cg_ph0_ * cg_ph0_) + cg_ph1_",
        "g(cg_ph1_, cg_ph12_, cg_ph1_, cg_ph12_, xcg_ph2_, cg_ph2_x, cg_ph2_)",
        "mix(cg_ph0_, cg_ph1_, cg_ph2_) + cg_ph2_ + cg_ph02_ + cg_ph02_",
    ]
    for probe in probes:
        for count in (1, 3, 13):
            assert repeated(probe, count) == by_pattern(probe, count), (probe, count)
    assert repeated(probes[2], 13) == [1, 12]


def test_texts_are_noted_by_identity_and_an_equal_text_made_elsewhere_is_read():
    from cgpy.backends.glsl.analysis import forget_texts, wrapped

    forget_texts()
    # a text the writer would never note (its parentheses close early): noted anyway, it is
    # trusted as it is, and an equal text made elsewhere is read character by character
    noted = wrapped("".join(["(a) + ", "(b)"]))
    equal = "".join(["(a) ", "+ (b)"])
    assert equal == noted and equal is not noted
    assert is_atomic(noted) and bare(noted) == "a) + (b"
    assert not is_atomic(equal) and bare(equal) == equal
    forget_texts()
    assert not is_atomic(noted) and bare(noted) == noted


@pytest.mark.parametrize(
    "call, glsl",
    [
        ("sin({})", "sin("),
        ("max(p.y, {})", "max("),
        ("lerp(p.y, p.z, {})", "mix("),
        ("-({})", "(-"),
    ],
)
def test_a_deeply_nested_expression_is_not_read_again_at_every_level(monkeypatch, call, glsl):
    # the writer once asked is_atomic of every nested standard-library call's whole text,
    # which is quadratic in the depth; what it reads now is a few times the output
    import cgpy
    from cgpy.backends.glsl import analysis

    read: list[int] = []
    real = analysis.is_atomic

    def counting(text: str) -> bool:
        read.append(len(text))
        return real(text)

    monkeypatch.setattr(analysis, "is_atomic", counting)
    depth = 300
    value = "p.x"
    for _ in range(depth):
        value = call.format(value)
    source = f"float4 main(float4 p : TEXCOORD0) : COLOR {{ float s = {value}; return s; }}"
    text = cgpy.compile(source, stage="fragment").glsl
    assert text.count(glsl) >= depth - 1  # (the outermost negation stands bare)
    assert sum(read) < 4 * len(text), (sum(read), len(text))
