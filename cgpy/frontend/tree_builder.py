"""The old way from a parse tree to the syntax AST: Lark-shaped trees in, ``frontend/ast.py`` out.

``frontend/lalr.py``'s ``Parser.parse`` makes the trees Lark would (``Tree.data``, children,
positions); ``TreeBuilder`` turns one into a ``TranslationUnit``, building the nodes children
first with an explicit stack (nesting costs no Python stack) and counting the nesting on the
way.  The compile path builds the AST during the parse instead (``frontend/direct.py``, a
subclass of this builder); this one reports what that path leaves to it (nesting past
``MAX_NESTING``, a bad literal) and is the reference ``tests/test_direct_parse.py`` compares
it with.
"""

from __future__ import annotations

from cgpy.core.source import Span
from cgpy.frontend import ast
from cgpy.frontend.lalr import Token, Tree
from cgpy.frontend.limits import MAX_NESTING
from cgpy.frontend.preprocess import PreprocessedText

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Any

#: the trees an initializer (``initializer`` in the grammar) becomes
_INITIALIZERS = frozenset(
    {"initializer", "init_list", "string_value", "resource_ref", "sampler_state", "compile_value"}
)
#: decimal literals longer than this keep a stand-in value (see ``TreeBuilder._int``)
_INT_DIGITS = 100


def _span(pre: PreprocessedText, meta) -> Span:
    if meta.empty:
        return Span(pre.main_file, 1, 1)
    return pre.span_at(meta.start_pos, meta.end_pos)


#: ``_Builder._methods``' mark for a tree name not looked up yet
_UNSET = object()


def _tspan(pre: PreprocessedText, tok) -> Span:
    return pre.span_at(tok.start_pos, tok.end_pos)


class TooDeep(Exception):
    """The syntax tree nests deeper than ``MAX_NESTING``; ``span`` is the node that did."""

    def __init__(self, span: Span):
        super().__init__(str(span))
        self.span = span


class BadLiteral(Exception):
    """A literal the language does not have (an octal constant with a digit 8 or 9)."""

    def __init__(self, span: Span, message: str):
        super().__init__(message)
        self.span = span
        self.message = message


class TreeBuilder:
    """Lark tree → syntax AST."""

    def __init__(self, pre: PreprocessedText):
        self.pre = pre
        self._built: dict[int, object] = {}  # id(lark node) -> its syntax node
        self._effect_values: list[ast.Expr] = []
        #: each tree name's ``b_`` method, or None where it has none
        self._methods: dict[str, Any] = {}

    def transform(self, tree) -> ast.TranslationUnit:
        self._build_bottom_up(tree)
        decls = []
        for child in tree.children:
            node = self.build(child)
            if node is not None:
                decls.append(node)
        return ast.TranslationUnit(Span(self.pre.main_file, 1, 1), decls, self._effect_values)

    def _build_bottom_up(self, tree) -> None:
        """Build every node that has a ``b_`` method, children first, with an explicit stack.

        Each ``b_`` method builds its children with ``build``, which then finds them in
        ``_built``: nesting costs no Python stack here, however deep the tree is.  The depth of
        built nodes is counted on the way down; the first node past ``MAX_NESTING`` levels is
        ``TooDeep`` (so the error points where the nesting goes past the limit).
        """
        built = self._built
        pre = self.pre
        methods = self._methods
        stack = [(tree, False, 0)]
        pop = stack.pop
        push = stack.append
        while stack:
            node, children_done, level = pop()
            data = node.data
            method = methods.get(data, _UNSET)
            if method is _UNSET:
                method = methods[data] = getattr(self, f"b_{data}", None)
            if node is tree:
                method = None
            if children_done:
                if method is not None:
                    built[id(node)] = method(node, _span(pre, node.meta))
                continue
            if method is not None:
                level += 1
                if level > MAX_NESTING:
                    raise TooDeep(_span(pre, node.meta))
            push((node, True, level))
            for child in node.children:
                if type(child) is Tree:
                    push((child, False, level))

    def build(self, node):
        done = self._built.get(id(node))
        if done is not None:
            return done
        if isinstance(node, Token):
            if node.type == "NAME":
                return ast.Name(_tspan(self.pre, node), str(node))
            if node.type == "INT":
                return self._int(node)
            if node.type == "FLOAT":
                return self._float(node)
            raise AssertionError(f"unexpected token {node.type}")
        return getattr(self, f"b_{node.data}")(node, self._span_of(node))

    # --------------------------------------------------------------------- helpers

    def _tokens(self, node, type_: str):
        return [c for c in node.children if type(c) is Token and c.type == type_]

    def _trees(self, node, data: str):
        return [c for c in node.children if type(c) is Tree and c.data == data]

    def _one(self, node, data: str):
        found = self._trees(node, data)
        return found[0] if found else None

    def _span_of(self, tree) -> Span:
        """Where ``tree``'s text is."""
        return _span(self.pre, tree.meta)

    def _built_children(self, node, data: str) -> list:
        """The syntax nodes of ``node``'s children named ``data`` (each with a ``b_`` method)."""
        return [self.build(c) for c in self._trees(node, data)]

    def _type(self, node) -> ast.TypeRef:
        for c in node.children:
            if isinstance(c, Tree) and c.data in ("builtin_type", "named_type"):
                return ast.TypeRef(self._span_of(c), str(c.children[0]))
            if isinstance(c, Tree) and c.data == "template_type":
                ints = self._tokens(c, "INT")
                return ast.TypeRef(
                    self._span_of(c),
                    str(c.children[0]),
                    element=self._type(c),
                    size=self._int(ints[0]).value if ints else None,
                )
        raise AssertionError("no type")

    def _qualifiers(self, node) -> list[str]:
        return [str(q.children[0]) for q in self._trees(node, "qualifier")]

    def _dims(self, node) -> list[ast.Expr | None]:
        d = self._one(node, "array_dims")
        if d is None:
            return []
        return self._dims_of(d)

    def _dims_of(self, dims) -> list[ast.Expr | None]:
        """The sizes of an ``array_dims`` tree."""
        # each ``[]`` left empty is a None (``float a[][2]``: an unsized first dimension)
        return [None if c is None else self.build(c) for c in dims.children] or [None]

    def _semantic(self, node) -> ast.Semantic | None:
        s = self._one(node, "semantic")
        if s is not None:
            value = s.children[0]
            parts = [str(value.children[0])]
            rest = value.children[1:]
            if rest and getattr(rest[0], "type", None) == "INT":
                parts[0] += f"[{rest[0]}]"
                rest = rest[1:]
            for part in rest:
                p = str(part.children[0])
                if len(part.children) > 1:
                    p += f"[{part.children[1]}]"
                parts.append(p)
            return ast.Semantic(self._span_of(s), ".".join(parts))
        r = self._one(node, "register_binding")
        if r is not None:
            return ast.Semantic(self._span_of(r), f"register({r.children[0]})", True)
        return None

    def _int(self, tok, span: Span | None = None) -> ast.IntLit:
        """The literal of ``tok`` (``span``: where it is, where the caller knows it)."""
        span = span if span is not None else _tspan(self.pre, tok)
        text = str(tok).rstrip("uU")
        if text.lower().startswith("0x"):
            value = int(text, 16)
        elif len(text) > 1 and text[0] == "0":
            # C's rule, and cgc's: a leading zero makes the constant octal (017 is 15)
            bad = next((c for c in text if c in "89"), None)
            if bad is not None:
                raise BadLiteral(span, f"invalid digit '{bad}' in octal constant")
            value = int(text, 8) if len(text) <= _INT_DIGITS else 10**_INT_DIGITS
        elif len(text) > _INT_DIGITS:
            # Python refuses to convert more than 4,300 digits; any such number overflows
            # every Cg integer type alike, so a stand-in of the same size class will do
            value = 10**_INT_DIGITS
        else:
            value = int(text)
        return ast.IntLit(span, value, str(tok))

    def _float(self, tok, span: Span | None = None) -> ast.FloatLit:
        text = str(tok)
        suffix = ""
        if text[-1] in "fFhHxX":
            suffix = text[-1].lower()
            text = text[:-1]
        span = span if span is not None else _tspan(self.pre, tok)
        return ast.FloatLit(span, float(text), str(tok), suffix)

    def _init(self, node):
        span = self._span_of(node)
        if node.data == "init_list":
            return ast.InitList(span, [self._init(c) for c in node.children])
        if node.data == "initializer":
            return self.build(node.children[0])
        value = self._effect_value(node, span)
        self._effect_values.append(value)
        return value

    def _effect_value(self, node, span: Span) -> ast.Expr:
        if node.data == "string_value":
            return ast.StringValue(span, "".join(str(t)[1:-1] for t in node.children))
        if node.data == "resource_ref":
            return ast.ResourceRef(span, str(self._tokens(node, "NAME")[0]))
        if node.data == "sampler_state":
            return ast.SamplerStateValue(span, [self._state(c) for c in node.children])
        if node.data == "compile_value":
            names = self._tokens(node, "NAME")
            strings = self._tokens(node, "STRING")
            return ast.CompileValue(
                span,
                str(names[0]),
                _tspan(self.pre, names[0]),
                [str(t)[1:-1] for t in strings],
                str(names[1]),
                _tspan(self.pre, names[1]),
                self._args(node),
                _tspan(self.pre, strings[0]) if strings else None,
            )
        raise AssertionError(f"unexpected initializer {node.data}")

    # --------------------------------------------------------------------- CgFX

    def _annotations(self, node) -> list[ast.Annotation]:
        block = self._one(node, "annotations")
        if block is None:
            return []
        found = []
        for a in self._trees(block, "annotation"):
            name = self._tokens(a, "NAME")[0]
            found.append(
                ast.Annotation(
                    self._span_of(a),
                    self._type(a),
                    str(name),
                    self._init(init) if (init := self._initializer_of(a)) is not None else None,
                )
            )
        return found

    def _state(self, node) -> ast.StateAssignment:
        # children: the name, the index where one is given, '=', the value
        name = node.children[0]
        index = self.build(node.children[1]) if len(node.children) == 4 else None
        return ast.StateAssignment(
            self._span_of(node),
            str(name),
            _tspan(self.pre, name),
            index,
            self._init(self._initializer_of(node)),
        )

    def b_technique_decl(self, node, span):
        names = self._tokens(node, "NAME")
        return ast.TechniqueDecl(
            span,
            str(names[0]) if names else None,
            self._annotations(node),
            [self._pass(p) for p in self._trees(node, "pass_decl")],
        )

    def _pass(self, node) -> ast.PassDecl:
        names = self._tokens(node, "NAME")
        return ast.PassDecl(
            self._span_of(node),
            str(names[0]) if names else None,
            self._annotations(node),
            [self._state(s) for s in self._trees(node, "state_assignment")],
        )

    # --------------------------------------------------------------------- declarations

    def b_struct_decl(self, node, span, name=None):
        name = name or str(node.children[0])
        members = []
        for m in self._trees(node, "member_decl"):
            t = self._type(m)
            qualifiers = self._qualifiers(m)
            for d in self._trees(m, "member_declarator"):
                members.append(
                    ast.StructMember(
                        self._span_of(d),
                        t,
                        str(d.children[0]),
                        self._dims(d),
                        self._semantic(d),
                        qualifiers,
                    )
                )
        decls = []
        dl = self._one(node, "declarator_list")
        if dl is not None:
            decls = [self._declarator(d) for d in dl.children]
        methods = self._built_children(node, "function_def")
        interface = None
        implements = self._one(node, "implements")
        if implements is not None:
            tok = implements.children[0]
            interface = ast.Name(_tspan(self.pre, tok), str(tok))
        return ast.StructDecl(span, name, members, decls, methods, interface)

    def b_interface_decl(self, node, span):
        methods = self._built_children(node, "function_decl")
        return ast.InterfaceDecl(span, str(node.children[0]), methods)

    def b_uniform_block(self, node, span):
        names = self._tokens(node, "NAME")
        struct = self.b_struct_decl(node, span, str(names[0]))
        instance = str(names[1]) if len(names) > 1 else None
        return ast.UniformBlock(span, struct.name, struct.members, instance, self._semantic(node))

    def b_typedef_struct(self, node, span):
        alias = str(self._one(node, "typedef_name").children[0])
        tag = [c for c in node.children if hasattr(c, "type") and c.type in ("NAME", "TYPE_NAME")]
        struct_name = str(tag[0]) if tag else alias
        struct = self.b_struct_decl(node, span, struct_name)
        return ast.TypedefDecl(span, ast.TypeRef(span, struct_name), alias, [], struct)

    def b_typedef_decl(self, node, span):
        name_node = self._one(node, "typedef_name")
        return ast.TypedefDecl(span, self._type(node), str(name_node.children[0]), self._dims(node))

    def _declarator(self, d) -> ast.Declarator:
        init = self._initializer_of(d)
        return ast.Declarator(
            self._span_of(d),
            str(d.children[0]),
            self._dims(d),
            self._semantic(d),
            self._init(init) if init is not None else None,
            self._annotations(d),
        )

    def _initializer_of(self, node):
        for c in node.children:
            if isinstance(c, Tree) and c.data in _INITIALIZERS:
                return c
        return None

    def b_var_decl(self, node, span):
        dl = self._one(node, "declarator_list")
        return ast.VarDecl(
            span,
            self._qualifiers(node),
            self._type(node),
            [self._declarator(d) for d in dl.children],
        )

    def _function(self, node, span, body):
        name = self._tokens(node, "NAME")[0]
        params = []
        p = self._one(node, "params")
        if p is not None:
            params = [self._param(param) for param in p.children]
        tags = [
            ast.Name(_tspan(self.pre, t.children[0]), str(t.children[0]))
            for t in self._trees(node, "fn_tag")
        ]
        return ast.FunctionDecl(
            span,
            self._qualifiers(node),
            self._type(node),
            str(name),
            _tspan(self.pre, name),
            params,
            self._semantic(node),
            body,
            tags,
        )

    def _param(self, param) -> ast.ParamDecl:
        names = self._tokens(param, "NAME")
        init = self._initializer_of(param)
        return ast.ParamDecl(
            self._span_of(param),
            self._qualifiers(param),
            self._type(param),
            str(names[0]) if names else None,
            self._dims(param),
            self._semantic(param),
            self._init(init) if init is not None else None,
        )

    def b_function_decl(self, node, span):
        return self._function(node, span, None)

    def b_function_def(self, node, span):
        return self._function(node, span, self._built_children(node, "block")[0])

    # --------------------------------------------------------------------- statements

    def b_block(self, node, span):
        return ast.Block(self._span_of(node), [self._stmt(c) for c in node.children])

    def _stmt(self, node):
        built = self.build(node)
        if isinstance(built, (ast.VarDecl, ast.StructDecl, ast.TypedefDecl)):
            return ast.DeclStmt(built.span, built)
        return built

    def b_attributed_decl(self, node, span):
        # `[precise] float4 p = ...;` (gp5 profiles): the attribute asks the compiler to keep
        # the arithmetic as written, which cgpy always does
        return self.build(node.children[-1])

    def b_expr_stmt(self, node, span):
        return ast.ExprStmt(span, self.build(node.children[0]) if node.children else None)

    def b_if_stmt(self, node, span):
        cond = self.build(node.children[0])
        then = self._stmt(node.children[1])
        other = self._stmt(node.children[2]) if len(node.children) > 2 else None
        return ast.IfStmt(span, cond, then, other)

    def b_for_stmt(self, node, span):
        init_node, cond_node, step_node, body = node.children
        init = self._stmt(init_node.children[0]) if init_node.children else None
        if isinstance(init, ast.ExprStmt) and init.expr is None:
            init = None
        cond = self.build(cond_node.children[0]) if cond_node.children else None
        step = [self.build(c) for c in step_node.children]
        return ast.ForStmt(span, init, cond, step, self._stmt(body))

    def b_while_stmt(self, node, span):
        return ast.WhileStmt(span, self.build(node.children[0]), self._stmt(node.children[1]))

    def b_do_stmt(self, node, span):
        return ast.DoStmt(span, self._stmt(node.children[0]), self.build(node.children[1]))

    def b_break_stmt(self, node, span):
        return ast.BreakStmt(span)

    def b_continue_stmt(self, node, span):
        return ast.ContinueStmt(span)

    def b_return_stmt(self, node, span):
        return ast.ReturnStmt(span, self.build(node.children[0]) if node.children else None)

    def b_discard_stmt(self, node, span):
        return ast.DiscardStmt(span)

    def b_switch_stmt(self, node, span):
        selector = self.build(node.children[0])
        unlabelled: list[ast.Node] = []
        groups: list[ast.SwitchGroup] = []
        for child in node.children[1:]:
            if getattr(child, "data", None) == "switch_group":
                groups.append(self._switch_group(child))
            else:
                unlabelled.append(self._stmt(child))
        return ast.SwitchStmt(span, selector, unlabelled, groups)

    def _switch_group(self, node):
        labels: list[ast.Expr | None] = []
        spans = []
        body: list[ast.Node] = []
        for child in node.children:
            kind = getattr(child, "data", None)
            if kind == "case_label":
                labels.append(self.build(child.children[0]))
                spans.append(self._span_of(child))
            elif kind == "default_label":
                labels.append(None)
                spans.append(self._span_of(child))
            else:
                body.append(self._stmt(child))
        return ast.SwitchGroup(self._span_of(node), labels, spans, body)

    # --------------------------------------------------------------------- expressions

    def b_comma(self, node, span):
        left = self.build(node.children[0])
        right = self.build(node.children[1])
        exprs = left.exprs if isinstance(left, ast.CommaExpr) else [left]
        return ast.CommaExpr(span, [*exprs, right])

    def b_assignment(self, node, span):
        target, op, value = node.children
        return ast.Assignment(span, str(op), self.build(target), self.build(value))

    def b_ternary(self, node, span):
        c, a, b = node.children
        return ast.Ternary(span, self.build(c), self.build(a), self.build(b))

    def b_binary(self, node, span):
        left, op, right = node.children
        return ast.BinaryOp(span, str(op), self.build(left), self.build(right))

    def b_pre_incdec(self, node, span):
        op, target = node.children
        return ast.IncDec(span, str(op), True, self.build(target))

    def b_post_incdec(self, node, span):
        target, op = node.children
        return ast.IncDec(span, str(op), False, self.build(target))

    def b_unary_op(self, node, span):
        op, operand = node.children
        return ast.UnaryOp(span, str(op), self.build(operand))

    def b_cast(self, node, span):
        return ast.CastExpr(span, self._type(node), self._dims(node), self.build(node.children[-1]))

    def b_index(self, node, span):
        return ast.IndexExpr(span, self.build(node.children[0]), self.build(node.children[1]))

    def b_member(self, node, span):
        base, name = node.children
        return ast.MemberExpr(span, self.build(base), str(name), _tspan(self.pre, name))

    def b_method_call(self, node, span):
        base, name = node.children[0], node.children[1]
        return ast.MethodCall(
            span, self.build(base), str(name), _tspan(self.pre, name), self._args(node)
        )

    def b_name(self, node, span):
        return ast.Name(span, str(node.children[0]))

    def b_int_lit(self, node, span):
        return self._int(node.children[0])

    def b_float_lit(self, node, span):
        return self._float(node.children[0])

    def b_bool_lit(self, node, span):
        return ast.BoolLit(span, str(node.children[0]) == "true")

    def _args(self, node) -> list:
        a = self._one(node, "args")
        return [self.build(c) for c in a.children] if a is not None else []

    def b_call(self, node, span):
        name = node.children[0]
        return ast.CallExpr(span, str(name), _tspan(self.pre, name), self._args(node))

    def b_semantic_arg(self, node, span):
        value, sem = node.children
        parts = [str(sem.children[0])]
        rest = sem.children[1:]
        if rest and getattr(rest[0], "type", None) == "INT":
            parts[0] += f"[{rest[0]}]"
        semantic = ast.Semantic(self._span_of(sem), "".join(parts))
        return ast.SemanticArg(span, self.build(value), semantic)

    def b_array_constructor(self, node, span):
        return ast.ArrayConstructorExpr(span, self._type(node), self._dims(node), self._args(node))

    def b_constructor(self, node, span):
        return ast.ConstructorExpr(span, self._type(node), self._args(node))
