"""The syntax AST built during the LALR parse: each reduction makes its node at once.

``frontend/lalr.py``'s ``Parser.parse`` makes a Lark-shaped tree and ``TreeBuilder``
(``frontend/tree_builder.py``) walks it again to make the AST.  Here ``Parser.reduce_with``
calls, for each rule, an action made once per process from the rule's shape (which children
it keeps, which it splices, whether it inlines): a rule with a ``b_`` method builds its syntax
node from children that are syntax nodes already (the most frequent ones, ``_FAST``, without
a tree at all); a rule without one makes the small tree the ``b_`` methods read (``semantic``,
``array_dims``, ``args``, ...), whose ``meta`` is the range of tokens it covers; a ``_rule``
that its parent splices is a plain list.  So there is no tree of the whole text and no second
walk over one.  Nor is there a ``Token`` for each token: the lexer gives lists (``lalr.Lexed``),
a token stands on the parser's stack by its index in them, the frequent nodes read its text
there, and a tree the ``b_`` methods read gets ``Token``s made for the tokens it keeps (only the
rules that can keep one look, ``_token_keepers``).

The positions are the same by construction: a tree's positions are those of the first and the
last token its symbols cover (Lark's ``propagate_positions``), which the parse knows as the
range of tokens each stack value covers.  What this path does not do itself it leaves to the
tree path, which reports it as before: nesting past ``MAX_NESTING`` (the parse counts the
levels and stops) and a literal that is an error (``BadLiteral``).  CgFX values are listed in
the order the tree path finds them (see the note above ``_filter``).  ``tests/test_direct_parse.py``
compares the two paths, AST (``repr``, spans included) and diagnostics, over the corpus.
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Callable
from functools import cache
from operator import itemgetter

from cgpy.core.source import Span, later
from cgpy.frontend import ast
from cgpy.frontend.lalr import Lexed, Parser, Token, Tree
from cgpy.frontend.limits import MAX_NESTING
from cgpy.frontend.preprocess import PreprocessedText
from cgpy.frontend.tree_builder import TreeBuilder, _tspan

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Any

#: an action: (builder, the values of the rule's symbols, first token, end token) -> value
if TYPE_CHECKING:  # a type for the checker alone (no typing at run time)
    Action = Callable[["DirectBuilder", list[Any], int, int], Any]


class _SpanFields:
    """The fields of the span of a text's characters ``start`` to ``last`` (both included),
    from the preprocessor's pieces (``PreprocessedText._origin``): ``span_at``'s, in fewer
    steps where both ends are in one piece."""

    def __init__(self, pre: PreprocessedText) -> None:
        self.pre = pre
        self.offsets = pre._offsets
        self.origins = pre._origins
        self.count = len(pre._offsets)

    def fields(self, start: int, last: int) -> tuple[str, int, int, int | None, int | None]:
        offsets = self.offsets
        i = bisect_right(offsets, start) - 1
        if i >= 0:
            file, line, col = self.origins[i]
            at = offsets[i]
            k = i + 1
            if k < self.count and offsets[k] <= last:  # the end is in a later piece
                j = bisect_right(offsets, last, k) - 1
                efile, eline, ecol = self.origins[j]
                col += start - at
                if efile == file and eline >= line:
                    return file, line, col, eline, ecol + last - offsets[j] + 1
                return file, line, col, None, None
            return file, line, col + start - at, line, col + last - at + 1
        s = self.pre.span_at(start, last + 1)
        return s.file, s.line, s.col, s.end_line, s.end_col


class DirectBuilder(TreeBuilder):
    """Syntax nodes made as the parser reduces (``build`` finds its children made)."""

    def __init__(self, pre: PreprocessedText, tokens: Lexed) -> None:
        super().__init__(pre)
        self.tokens = tokens
        #: the tokens' terminals and texts and where each ends (a token stands for itself on
        #: the parser's stack by its index in these; ``tree`` makes ``Token``s of the ones a
        #: tree the ``b_`` methods read keeps)
        self.types = tokens.types
        self.values = tokens.values
        self.ends = tokens.ends
        self.token = tokens.token
        #: for each CgFX value, the key that puts it where the tree path lists it
        self._effect_keys: list[tuple[int, int]] = []
        # where a node's first and last characters are in the preprocessor's pieces (a span
        # holds this, not the builder, whose tokens it would keep)
        self._where = _SpanFields(pre).fields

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
        """The span of ``tokens[lo:hi]``: ``span_at`` of the text they cover (worked out when
        it is first read: ``core.source.later``)."""
        if lo < hi:
            ends = self.ends
            return later(self._where, ends[lo] - len(self.values[lo]), ends[hi - 1] - 1)
        return Span(self.pre.main_file, 1, 1)

    def _span_of(self, tree) -> Span:
        return self.span(*tree.meta)

    def tree(self, name: str, kept: list[Any], lo: int, hi: int) -> Tree:
        """A tree the ``b_`` methods read, its tokens ``Token``s (a token is its index on the
        parser's stack); its ``meta`` is the range of tokens it covers (``_span_of`` reads
        it)."""
        token = self.token
        tree = _new(Tree)
        tree.data = name
        tree.children = [token(c) if type(c) is int else c for c in kept]
        tree.meta = (lo, hi)  # type: ignore[assignment]  # (as ``bare``'s)
        return tree

    def bare(self, name: str, kept: list[Any], lo: int, hi: int) -> Tree:
        """``tree`` of children none of which is a token (``_plan`` knows which rules' are)."""
        tree = _new(Tree)
        tree.data = name
        tree.children = kept
        tree.meta = (lo, hi)  # type: ignore[assignment]  # (read by ``_span_of`` only)
        return tree

    def call(self, method: Callable[..., Any], tree: Tree) -> Any:
        """``method``'s syntax node for ``tree``."""
        values = self._effect_values
        before = len(values)
        where: tuple[int, int] = tree.meta  # type: ignore[assignment]  # (``tree``'s range)
        lo, hi = where
        node = method(self, tree, self.span(lo, hi))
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

    def _type(self, node) -> ast.TypeRef:
        # a type name is a ``TypeRef`` already (``_type_ref``); a template is still a tree
        for c in node.children:
            if type(c) is ast.TypeRef:
                return c
            if type(c) is Tree and c.data == "template_type":
                return super()._type(node)
        raise AssertionError("no type")

    def _function(self, node, span, body):
        # ``TreeBuilder._function`` in one pass over the children: `fn_tag* qualifier*
        # type_spec NAME "(" params? ")" semantic? (block | ";")`
        name = None
        params: list[Any] = []
        tags = []
        qualifiers = []
        type_ref = None
        semantic = False
        for c in node.children:
            kind = type(c)
            if kind is Tree:
                data = c.data
                if data == "params":
                    params = [self._param(p) for p in c.children]
                elif data == "qualifier":
                    qualifiers.append(str(c.children[0]))
                elif data == "fn_tag":
                    tag = c.children[0]
                    tags.append(ast.Name(_tspan(self.pre, tag), str(tag)))
                else:  # a semantic, a register binding
                    semantic = True
            elif kind is ast.TypeRef:
                type_ref = c
            elif kind is Token and c.type == "NAME" and name is None:
                name = c
        assert name is not None and type_ref is not None
        return ast.FunctionDecl(
            span,
            qualifiers,
            type_ref,
            str(name),
            _tspan(self.pre, name),
            params,
            self._semantic(node) if semantic else None,
            body,
            tags,
        )

    def _declarator(self, d) -> ast.Declarator:
        return d if type(d) is ast.Declarator else super()._declarator(d)

    def _param(self, param) -> ast.ParamDecl:
        return param if type(param) is ast.ParamDecl else super()._param(param)

    def _built_children(self, node, data: str) -> list:
        kind = _BUILT[data]
        return [c for c in node.children if type(c) is kind]


_new = object.__new__


def _first(pair: tuple[tuple[int, int], Any]) -> tuple[int, int]:
    return pair[0]


#: the syntax node each tree that ``_built_children`` is asked for becomes
_BUILT: dict[str, type] = {
    "function_def": ast.FunctionDecl,
    "function_decl": ast.FunctionDecl,
    "block": ast.Block,
}

# The CgFX values' order: the tree path builds the nodes children first,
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


def _filter_of(
    keep: tuple[tuple[int, bool, int], ...], tail: int
) -> Callable[[list[Any]], list[Any]]:
    """``_filter`` for one rule's ``keep`` and ``tail``, made for its shape: the frequent
    shapes (no placeholder; a spliced list first, or at most one, with kept children around
    it) without ``_filter``'s loop, the same lists made the same way (a spliced list first
    is taken over, as there)."""
    if tail or any(nones for _, _, nones in keep):
        return lambda children: _filter(children, keep, tail)
    at = [i for i, _, _ in keep]
    spliced = [splice for _, splice, _ in keep]
    if not any(spliced):
        if len(at) == 1:
            (i,) = at
            return lambda children: [children[i]]
        if not at:
            return lambda children: []
        get = itemgetter(*at)
        return lambda children: list(get(children))
    if spliced[0] and not any(spliced[1:]):
        first = at[0]
        if len(at) == 1:
            return lambda children: children[first]
        if len(at) == 2:
            second = at[1]

            def splice_one(children: list[Any]) -> list[Any]:
                kept = children[first]
                kept.append(children[second])
                return kept

            return splice_one
        rest = itemgetter(*at[1:])

        def splice_rest(children: list[Any]) -> list[Any]:
            kept = children[first]
            kept += rest(children)
            return kept

        return splice_rest
    if spliced == [True, True]:
        first, second = at

        def splice_two(children: list[Any]) -> list[Any]:
            kept = children[first]
            if kept:
                kept += children[second]
                return kept
            return children[second]

        return splice_two
    if spliced == [False, True]:
        first, second = at
        return lambda children: [children[first], *children[second]]
    if spliced == [False, True, False]:
        first, second, third = at
        return lambda children: [children[first], *children[second], children[third]]
    return lambda children: _filter(children, keep, tail)


def _action(
    rule: tuple[str, str, int, tuple[tuple[int, bool, int], ...], int, bool], tokens: bool = True
) -> Action:
    """The action of one rule (see the module's docstring); ``tokens``: whether the children
    it keeps may be tokens (``_token_keepers``; where not, its tree needs no ``Token``)."""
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
    kept = _filter_of(keep, tail)
    if name.startswith("_"):  # spliced into its parent: a list is enough
        if plain:
            return _children
        return lambda b, children, lo, hi: kept(children)
    fast = _FAST.get(name)
    if fast is not None:
        _check_fast(rule)
        if plain:
            return fast
        return lambda b, children, lo, hi: fast(b, kept(children), lo, hi)
    method = getattr(DirectBuilder, f"b_{name}", None)
    make = DirectBuilder.tree if tokens else DirectBuilder.bare
    if method is not None:
        if plain:
            return lambda b, children, lo, hi: b.call(method, make(b, name, children, lo, hi))
        return lambda b, children, lo, hi: b.call(method, make(b, name, kept(children), lo, hi))
    if plain:
        return lambda b, children, lo, hi: make(b, name, children, lo, hi)
    return lambda b, children, lo, hi: make(b, name, kept(children), lo, hi)


# The most frequent syntax nodes, made from the kept children without a tree (each as its
# ``b_`` method in ``TreeBuilder`` makes it; the spans of the tokens they name from the range).


def _name(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    return ast.Name(b.span(lo, hi), b.values[kept[0]])


def _int_lit(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    return b._int(b.values[kept[0]], b.span(lo, hi))


def _float_lit(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    return b._float(b.values[kept[0]], b.span(lo, hi))


def _binary(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    left, op, right = kept
    return ast.BinaryOp(b.span(lo, hi), b.values[op], left, right)


def _assignment(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    target, op, value = kept
    return ast.Assignment(b.span(lo, hi), b.values[op], target, value)


def _unary_op(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    op, operand = kept
    return ast.UnaryOp(b.span(lo, hi), b.values[op], operand)


def _index(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    base, index = kept
    return ast.IndexExpr(b.span(lo, hi), base, index)


def _member(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    base, name = kept  # (`postfix "." NAME`: the name is the last token)
    return ast.MemberExpr(b.span(lo, hi), base, b.values[name], b.span(hi - 1, hi))


def _call(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    # `NAME "(" args? ")"`: the name is the first token; args, where given, is a tree
    args = kept[1].children if len(kept) > 1 else []
    return ast.CallExpr(b.span(lo, hi), b.values[kept[0]], b.span(lo, lo + 1), list(args))


def _expr_stmt(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    return ast.ExprStmt(b.span(lo, hi), kept[0] if kept else None)


def _return_stmt(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    return ast.ReturnStmt(b.span(lo, hi), kept[0] if kept else None)


def _type_ref(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    return ast.TypeRef(b.span(lo, hi), b.values[kept[0]])


def _declarator(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    # `NAME array_dims? semantic? annotations? (EQUAL initializer)?`; with annotations or a
    # CgFX value (whose place in the list of values is the declaration's) the declaration's
    # ``b_`` method builds it from the tree, as ``TreeBuilder`` does
    dims: Any = None
    semantic: Any = None
    init: Any = None
    for c in kept[1:]:
        if type(c) is Tree:
            data = c.data
            if data == "array_dims":
                dims = c
            elif data == "initializer":
                init = c.children[0]
            elif data == "semantic" or data == "register_binding":
                semantic = c
            else:  # annotations, an effect value
                return b.tree("declarator", kept, lo, hi)
    return ast.Declarator(
        b.span(lo, hi),
        b.values[kept[0]],
        [] if dims is None else b._dims_of(dims),
        None if semantic is None else b._semantic(b.tree("declarator", kept, lo, hi)),
        init,
        [],
    )


def _param(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    # `qualifier* (type_spec | template_type) NAME? array_dims? semantic? (EQUAL initializer)?`;
    # a template type or a CgFX value: the function's ``b_`` method builds it from the tree
    qualifiers = []
    type_ref = None
    name = None
    dims: Any = None
    semantic: Any = None
    init: Any = None
    for c in kept:
        kind = type(c)
        if kind is Tree:
            data = c.data
            if data == "qualifier":
                qualifiers.append(str(c.children[0]))
            elif data == "array_dims":
                dims = c
            elif data == "initializer":
                init = c.children[0]
            elif data == "semantic" or data == "register_binding":
                semantic = c
            else:  # a template type, an effect value
                return b.tree("param", kept, lo, hi)
        elif kind is ast.TypeRef:
            type_ref = c
        elif kind is int and b.types[c] == "NAME" and name is None:
            name = b.values[c]
    if type_ref is None:
        return b.tree("param", kept, lo, hi)
    return ast.ParamDecl(
        b.span(lo, hi),
        qualifiers,
        type_ref,
        name,
        [] if dims is None else b._dims_of(dims),
        None if semantic is None else b._semantic(b.tree("param", kept, lo, hi)),
        init,
    )


def _constructor(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    # `type_spec "(" args? ")"`: the type is a ``TypeRef`` already; args, where given, a tree
    args = kept[1].children if len(kept) > 1 else []
    return ast.ConstructorExpr(b.span(lo, hi), kept[0], list(args))


def _var_decl(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    # `qualifier* type_spec declarator_list ";"`; a declarator left a tree (annotations, a CgFX
    # value, whose place in the list of values is the declaration's): the ``b_`` method's way
    *qualifiers, type_ref, declarators = kept
    for d in declarators.children:
        if type(d) is not ast.Declarator:
            return b.call(_B_VAR_DECL, b.bare("var_decl", kept, lo, hi))
    return ast.VarDecl(
        b.span(lo, hi),
        [str(q.children[0]) for q in qualifiers],
        type_ref,
        list(declarators.children),
    )


_B_VAR_DECL = DirectBuilder.b_var_decl

_DECLS = (ast.VarDecl, ast.StructDecl, ast.TypedefDecl)


def _block(b: DirectBuilder, kept: list[Any], lo: int, hi: int) -> Any:
    body = [ast.DeclStmt(c.span, c) if isinstance(c, _DECLS) else c for c in kept]
    return ast.Block(b.span(lo, hi), body)


#: the syntax nodes made without a tree, by tree name; the rules of each name must keep
#: the children these read (``_FAST_SHAPES``, checked in ``_action``)
_FAST: dict[str, Callable[[DirectBuilder, list[Any], int, int], Any]] = {
    "name": _name,
    "int_lit": _int_lit,
    "float_lit": _float_lit,
    "binary": _binary,
    "assignment": _assignment,
    "unary_op": _unary_op,
    "index": _index,
    "member": _member,
    "call": _call,
    "constructor": _constructor,
    "var_decl": _var_decl,
    "expr_stmt": _expr_stmt,
    "return_stmt": _return_stmt,
    "block": _block,
    "builtin_type": _type_ref,
    "named_type": _type_ref,
    "declarator": _declarator,
    "param": _param,
}

#: for each of ``_FAST``'s names, how many children its rules keep (None: any number, the
#: function looks at what each is)
_FAST_SHAPES: dict[str, tuple[int | None, ...]] = {
    "name": (1,),
    "int_lit": (1,),
    "float_lit": (1,),
    "binary": (3,),
    "assignment": (3,),
    "unary_op": (2,),
    "index": (2,),
    "member": (2,),
    "call": (1, 2),
    "constructor": (1, 2),
    "var_decl": (None,),
    "expr_stmt": (0, 1),
    "return_stmt": (0, 1),
    "block": (None,),
    "builtin_type": (1,),
    "named_type": (1,),
    "declarator": (None,),
    "param": (None,),
}


def _check_fast(rule: tuple[str, str, int, tuple[tuple[int, bool, int], ...], int, bool]) -> None:
    """``ValueError`` where a rule of one of ``_FAST``'s names keeps other children than its
    function reads (the grammar changed: the function must change with it)."""
    name, _, _, keep, tail, _ = rule
    shapes = _FAST_SHAPES[name]
    spliced = any(splice for _, splice, _ in keep)
    if None in shapes:
        return
    if tail or any(nones for _, _, nones in keep):
        raise ValueError(f"{name}: placeholders where none were expected: {rule}")
    if name == "assignment":  # `unary _assign_op assign`: the operator's list is spliced
        if [s for _, s, _ in keep] != [False, True, False]:
            raise ValueError(f"assignment of another shape: {rule}")
        return
    if spliced or len(keep) not in shapes:
        raise ValueError(f"{name} of another shape: {rule}")
    if name == "call" and keep[0][0] != 0:
        raise ValueError(f"a call whose name is not its first symbol: {rule}")
    if name == "member" and keep[-1][0] != rule[2] - 1:
        raise ValueError(f"a member whose name is not its last symbol: {rule}")


def _children(b: DirectBuilder, children: list[Any], lo: int, hi: int) -> list[Any]:
    return children


def _token_keepers(parser: Parser) -> list[bool]:
    """For each rule, whether the children it keeps may hold a token (a token's value is its
    index on the parser's stack, which ``DirectBuilder.tree`` turns into a ``Token``): where it
    keeps a terminal, a symbol whose value may be a token (an inlining rule's, a unit link's,
    of such a symbol) or splices a list that may hold one (a ``_rule``'s that keeps one)."""
    rules, expansions = parser.rules, parser.expansions
    tokens = set(parser.terminals)  # the symbols whose value may be a token
    lists: set[str] = set()  # those whose value is a list that may hold one

    def keeps(rule: Any, symbols: list[str]) -> bool:
        return any(symbols[i] in (lists if splice else tokens) for i, splice, _ in rule[3])

    changed = True
    while changed:  # (until no symbol is added: a few rounds)
        changed = False
        for rule, symbols in zip(rules, expansions, strict=True):
            name, origin, _, _, _, expand1 = rule
            into = tokens if expand1 else lists if name.startswith("_") else None
            if into is not None and origin not in into and keeps(rule, symbols):
                into.add(origin)
                changed = True
    return [keeps(rule, symbols) for rule, symbols in zip(rules, expansions, strict=True)]


@cache
def _plan(parser: Parser) -> tuple[list[Action], list[int]]:
    """Each rule's action, and the nesting level it adds (1 where the tree path counts one:
    a tree with a ``b_`` method)."""
    keepers = _token_keepers(parser)
    actions = [_action(rule, k) for rule, k in zip(parser.rules, keepers, strict=True)]
    deep = [
        int(not expand1 and getattr(TreeBuilder, f"b_{name}", None) is not None)
        for name, _, _, _, _, expand1 in parser.rules
    ]
    return actions, deep
