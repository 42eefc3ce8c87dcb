"""The syntax AST built during the LALR parse: each reduction makes its node at once.

``frontend/lalr.py``'s ``Parser.parse`` makes a Lark-shaped tree and ``TreeBuilder``
(``frontend/tree_builder.py``) walks it again to make the AST.  Here ``Parser.reduce_with``
calls, for each rule, an action made once per process from the rule's shape (which children
it keeps, which it splices, whether it inlines): a rule with a ``b_`` method builds its syntax
node from children that are syntax nodes already; a rule without one makes the small tree the
``b_`` methods read (``semantic``, ``array_dims``, ``builtin_type``, ...), with the positions
Lark gives it; a ``_rule`` that its parent splices is a plain list.  So there is no
intermediate tree of the whole text and no second walk.

The positions are the same by construction: a tree's positions are those of the first and the
last token its symbols cover (Lark's ``propagate_positions``), which the parse knows as the
range of tokens each stack value covers.  What this path does not do itself it leaves to the
tree path, which reports it as before: nesting past ``MAX_NESTING`` (the parse counts the
levels and stops) and a literal that is an error (``BadLiteral``).  CgFX values are listed in
the order the tree path finds them (``_effect_order``).  ``tests/test_direct_parse.py``
compares the two paths, AST (``repr``, spans included) and diagnostics, over the corpus.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache
from typing import Any

from cgpy.core.source import Span
from cgpy.frontend import ast
from cgpy.frontend.lalr import Parser, Token, Tree
from cgpy.frontend.limits import MAX_NESTING
from cgpy.frontend.preprocess import PreprocessedText
from cgpy.frontend.tree_builder import TreeBuilder

#: an action: (builder, the values of the rule's symbols, first token, end token) -> value
Action = Callable[["DirectBuilder", list[Any], int, int], Any]


class DirectBuilder(TreeBuilder):
    """Syntax nodes made as the parser reduces (``build`` finds its children made)."""

    def __init__(self, pre: PreprocessedText, tokens: list[Token]) -> None:
        super().__init__(pre)
        self.tokens = tokens
        #: for each CgFX value, the key that puts it where the tree path lists it
        self._effect_keys: list[tuple[int, int]] = []

    def run(self, parser: Parser) -> ast.TranslationUnit:
        """Parse the tokens into the translation unit; raises what ``reduce_with`` raises, and
        ``BadLiteral``."""
        actions, deep = _plan(parser)
        root = parser.reduce_with(self.tokens, actions, deep, MAX_NESTING, self)
        values = self._effect_values
        if values:
            keyed = sorted(zip(self._effect_keys, values, strict=True), key=_first)
            values[:] = [v for _, v in keyed]
        return ast.TranslationUnit(Span(self.pre.main_file, 1, 1), root.children, values)

    def span(self, lo: int, hi: int) -> Span:
        """The span of ``tokens[lo:hi]``, as ``_span`` gives it for a tree there."""
        if lo >= hi:
            return Span(self.pre.main_file, 1, 1)
        tokens = self.tokens
        return self.pre.span_at(tokens[lo].start_pos, tokens[hi - 1].end_pos)

    def tree(self, name: str, kept: list[Any], lo: int, hi: int) -> Tree:
        """A tree the ``b_`` methods read, with the positions Lark gives it."""
        tree = Tree(name, kept)
        if lo < hi:
            meta = tree.meta
            meta.empty = False
            meta.start_pos = meta.cstart = self.tokens[lo].start_pos
            meta.end_pos = meta.cend = self.tokens[hi - 1].end_pos
        return tree

    def call(self, method: Callable[..., Any], name: str, kept: list[Any], lo: int, hi: int):
        """``method``'s syntax node for the tree of ``kept``."""
        values = self._effect_values
        before = len(values)
        node = method(self, self.tree(name, kept, lo, hi), self.span(lo, hi))
        if len(values) > before:
            key = (-lo, len(self._effect_keys))
            self._effect_keys += [key] * (len(values) - before)
        return node

    def build(self, node):
        if type(node) is Token:
            return super().build(node)
        if type(node) is Tree:
            raise AssertionError(f"a tree left unbuilt: {node.data}")
        return node

    def _built_children(self, node, data: str) -> list:
        kind = _BUILT[data]
        return [c for c in node.children if type(c) is kind]


def _first(pair: tuple[tuple[int, int], Any]) -> tuple[int, int]:
    return pair[0]


#: the syntax node each tree that ``_built_children`` is asked for becomes
_BUILT: dict[str, type] = {
    "function_def": ast.FunctionDecl,
    "function_decl": ast.FunctionDecl,
    "block": ast.Block,
}

# The CgFX values' order (``_effect_order``): the tree path builds the nodes children first,
# the last child first (its explicit stack), so it meets the values in the reverse of the
# tree's preorder: a node that starts later first, and of nested nodes that start at the same
# token the inner one first.  The reductions make the inner one first, so the key is (minus
# the first token, the order made), and the values one node makes keep their order.


def _filter(children: list[Any], keep: tuple[tuple[int, bool, int], ...], tail: int) -> list[Any]:
    """The children a tree keeps (``lalr._reduce``'s filter; a spliced child is a list)."""
    kept: list[Any] = []
    for i, splice, nones in keep:
        if nones:
            kept += [None] * nones
        if splice:
            if kept:
                kept += children[i]
            else:  # take the list over: a left-recursive `_list: _list "," x` stays linear
                kept = children[i]
        else:
            kept.append(children[i])
    if tail:
        kept += [None] * tail
    return kept


def _action(rule: tuple[str, str, int, tuple[tuple[int, bool, int], ...], int, bool]) -> Action:
    """The action of one rule (see the module's docstring)."""
    name, _, size, keep, tail, expand1 = rule
    plain = keep == tuple((i, False, 0) for i in range(size)) and not tail
    if expand1:  # `?rule: "(" expr ")"`: the one kept child stands for the rule
        if len(keep) != 1 or keep[0][1] or keep[0][2] or tail:
            raise ValueError(f"an inlining rule of another shape: {rule}")
        at = keep[0][0]

        def inline(b: DirectBuilder, children: list[Any], lo: int, hi: int) -> Any:
            value = children[at]
            if type(value) is Tree:  # (a tree the b_ methods read: none inlines today)
                raise AssertionError(f"an inlined tree: {value.data}")
            return value

        return inline
    if name.startswith("_"):  # spliced into its parent: a list is enough
        if plain:
            return _children
        return lambda b, children, lo, hi: _filter(children, keep, tail)
    method = getattr(DirectBuilder, f"b_{name}", None)
    if method is not None:
        if plain:
            return lambda b, children, lo, hi: b.call(method, name, children, lo, hi)
        return lambda b, children, lo, hi: b.call(
            method, name, _filter(children, keep, tail), lo, hi
        )
    if plain:
        return lambda b, children, lo, hi: b.tree(name, children, lo, hi)
    return lambda b, children, lo, hi: b.tree(name, _filter(children, keep, tail), lo, hi)


def _children(b: DirectBuilder, children: list[Any], lo: int, hi: int) -> list[Any]:
    return children


@cache
def _plan(parser: Parser) -> tuple[list[Action], list[int]]:
    """Each rule's action, and the nesting level it adds (1 where the tree path counts one:
    a tree with a ``b_`` method)."""
    actions = [_action(rule) for rule in parser.rules]
    deep = [
        int(not expand1 and getattr(TreeBuilder, f"b_{name}", None) is not None)
        for name, _, _, _, _, expand1 in parser.rules
    ]
    return actions, deep
