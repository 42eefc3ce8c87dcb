"""``core.source.later``: a span whose fields are worked out when first read is a ``Span`` like
any other (equal, hashed, shown, copied alike), and the direct parse's spans are the ones the
preprocessor's ``span_at`` gives."""

from __future__ import annotations

import copy

import pytest

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.core.source import SourceRegistry, Span, later
from cgpy.frontend import ast
from cgpy.frontend.parser import parse
from cgpy.frontend.preprocess import preprocess


def _counting(fields: tuple[str, int, int, int | None, int | None], calls: list[int]):
    def where(start: int, last: int) -> tuple[str, int, int, int | None, int | None]:
        calls.append(start)
        return fields

    return where


def test_a_later_span_is_equal_to_and_hashed_as_the_span_of_its_fields() -> None:
    calls: list[int] = []
    span = later(_counting(("a.cg", 3, 4, 3, 9), calls), 10, 15)
    assert calls == []  # nothing worked out yet
    eager = Span("a.cg", 3, 4, 3, 9)
    assert span == eager and eager == span
    assert hash(span) == hash(eager)
    assert repr(span) == repr(eager) and str(span) == "a.cg:3:4"
    assert (span.line, span.col, span.end_col) == (3, 4, 9)
    assert calls == [10]  # worked out once, at the first read
    assert span != Span("a.cg", 3, 5, 3, 9)


@pytest.mark.parametrize("first", ["file", "line", "col", "end_line", "end_col"])
def test_each_field_of_a_later_span_read_first_is_its_own(first: str) -> None:
    fields = ("d.cg", 2, 3, 4, 5)
    span = later(_counting(fields, []), 0, 0)
    names = ["file", "line", "col", "end_line", "end_col"]
    assert getattr(span, first) == fields[names.index(first)]
    assert [getattr(span, n) for n in names] == list(fields)


def test_a_later_span_copied_before_it_is_read_gives_the_same_fields() -> None:
    calls: list[int] = []
    span = later(_counting(("b.cg", 1, 2, None, None), calls), 0, 0)
    twin = copy.copy(span)
    assert twin == Span("b.cg", 1, 2) and span == Span("b.cg", 1, 2)


def test_a_later_span_has_no_other_attributes() -> None:
    span = later(_counting(("c.cg", 1, 1, None, None), []), 0, 0)
    with pytest.raises(AttributeError):
        span.nothing  # noqa: B018
    assert span.file == "c.cg"
    with pytest.raises(AttributeError):
        span.nothing  # noqa: B018


SOURCE = """#define TWICE(x) ((x) + (x))
float4 f(float a,
         float b) { return TWICE(a) * b; }
float4 main(float2 uv : TEXCOORD0) : COLOR { return f(uv.x, uv.y); }
"""


def test_the_direct_parse_spans_are_the_preprocessors() -> None:
    diags, sources = DiagnosticBag(), SourceRegistry()
    pre = preprocess(SOURCE, "t.cg", diags, sources)
    unit = parse(pre, diags)
    assert unit is not None and not diags.items
    fn = unit.decls[0]
    assert isinstance(fn, ast.FunctionDecl)
    # the function runs from its type on line 2 to its closing brace on line 3
    assert (fn.span.file, fn.span.line, fn.span.col, fn.span.end_line) == ("t.cg", 2, 1, 3)
    tree_path = parse(preprocess(SOURCE, "t.cg", DiagnosticBag(), SourceRegistry()),
                      DiagnosticBag(), direct=False)  # fmt: skip
    assert tree_path is not None
    assert repr(tree_path) == repr(unit)  # every span, eager on that path, equal
