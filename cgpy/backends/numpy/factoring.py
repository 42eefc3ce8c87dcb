"""Where the GPU's shader compiler factors a shared operand out of a sum of products.

Mesa's NIR (llvmpipe's compiler, for GLSL and ARB programs alike) rewrites ``a*b + a*c`` as
``a*(b + c)`` wherever both products read one SSA value: the same variable read with no write
between, one constant, or two components made equal by a swizzle such as ``xy.yy``.  It lowers
``dot`` to products added from the last component down (``stdlib.numpy_impl._sum_last``'s
order) and factors those too.  Rounded in float32, ``x*(a + b)`` is not ``x*a + x*b``:
libretro's pal-singlepass hashes ``dot(xy.yy * frame_count, float2(12.9898, 78.233))`` through
``fract(sin(...) * 43758.5453)``, and on whole rows of its picture the NumPy backend's
unfactored products gave another noise value than llvmpipe and NVIDIA's Cg runtime (issue 12).
Measured on llvmpipe, every value of the probe (tests/test_numpy_factoring.py): a ``dot`` of a
vector of one value with a constant is ``x*((c + b) + a)`` for three components and ``x*(((d +
c) + b) + a)`` for four; ``v*a + v*b`` written out is ``v*(a + b)``, and ``v*a + v*b - v*c``
is ``v*(a + b) - v*c``: a ``-`` is ``a + -b`` to NIR, and ``-(v*c)`` no product, so ``v*a -
v*b`` stays as written.

``plan(program)`` finds those sums: value numbers for every float expression's components
(versions of variables bumped at each write and where control flow joins, a parameter's
components equal where they are at every call), and for each ``+`` of two products, or of a
product and a sum already factored, and each ``dot``, how to compute it factored.  The NumPy
emitter (``expr.ExprEmitter``) emits those nodes so.
"""

from __future__ import annotations

import itertools

from cgpy.core.dataclass import dataclass
from cgpy.ir import nodes as ir
from cgpy.ir.types import ScalarKind, ScalarType, Type, VectorType
from cgpy.ir.walk import children, walk

#: one component's value number
Key = tuple[object, ...]
Keys = tuple[Key, ...]


@dataclass(frozen=True)
class Factored:
    """``shared * sum`` for a ``+``/``-`` node or a ``dot``: ``shared`` the expression both
    products read (or, for a ``dot``, the vector whose components are all one value: its
    first component is read), ``sum`` the other factors added as NIR adds them: each term an
    expression or another ``Factored``'s sum, with its sign."""

    shared: ir.Expr
    terms: tuple[tuple[ir.Expr | Factored, bool], ...]
    #: a ``dot``'s shared vector: its component 0 is the factor (the others equal it)
    component: bool = False


@dataclass(frozen=True)
class _Term:
    """A term of a sum as NIR sees it: ``factor * rest`` (``rest`` an expression or a sum
    factored already)."""

    factor: ir.Expr
    keys: Keys
    rest: ir.Expr | Factored


def plan(program: ir.Program) -> dict[int, Factored]:
    """``id(node)`` -> how to compute it, for every node the GPU computes factored."""
    out: dict[int, Factored] = {}
    #: parameter id -> call node id -> the argument's value numbers there
    params: dict[int, dict[int, Keys]] = {}
    calls: dict[ir.Function, set[int]] = {}
    for fn in program.functions:
        if fn.body is not None:
            for n in walk(fn.body):
                if isinstance(n, ir.Call):
                    calls.setdefault(n.function, set()).add(id(n))
    for fn in reversed(program.functions):  # callers first: the entry is last
        if fn.body is None:
            continue
        _Numbering(fn, params, calls.get(fn, set()), out).run()
    return out


def _float_width(t: Type) -> int:
    """Components of a float scalar or vector (0: another type)."""
    if isinstance(t, ScalarType) and t.kind is not ScalarKind.BOOL and t.kind is not ScalarKind.INT:
        return 1
    if isinstance(t, VectorType) and t.kind not in (ScalarKind.BOOL, ScalarKind.INT):
        return t.size
    return 0


def _width(t: Type) -> int:
    if isinstance(t, ScalarType):
        return 1
    if isinstance(t, VectorType):
        return t.size
    return 0


class _Numbering:
    """Value numbers along one function's statements (in order; branches and loops join)."""

    def __init__(self, fn: ir.Function, params: dict[int, dict[int, Keys]], calls: set[int],
                 out: dict[int, Factored]) -> None:  # fmt: skip
        self.fn = fn
        self.params = params
        #: the calls of ``fn`` in the program: a parameter's numbers come from all of them
        self.calls = calls
        self.out = out
        self.version: dict[int, int] = {}
        #: variable id -> the value numbers of its components now (where known)
        self.env: dict[int, Keys] = {}
        self.fresh = itertools.count()
        #: composite values (an operation and its operands' keys) -> their number
        self.numbers: dict[tuple[object, ...], int] = {}
        #: calls so far (a global read after one is a new value) and the globals bound
        self._calls = 0
        self._globals: set[int] = set()

    def run(self) -> None:
        for p in self.fn.params:
            at = self.params.get(p.var.id, {})
            seen = list(at.values())
            n = _width(p.var.type)
            if seen and set(at) >= self.calls and n and p.direction is ir.Direction.IN:
                # a component equal to another at every call reads that one's number
                classes: list[Key] = []
                for k in range(n):
                    same = next(
                        (j for j in range(k) if all(c[j] == c[k] for c in seen)), k
                    )
                    classes.append(("param", p.var.id, same))
                self.env[p.var.id] = tuple(classes)
        assert self.fn.body is not None
        self.stmt(self.fn.body)

    # ------------------------------------------------------------------ statements

    def stmt(self, s: ir.Stmt) -> None:
        if isinstance(s, ir.Block):
            for b in s.body:
                self.stmt(b)
        elif isinstance(s, ir.VarDecl):
            if s.init is not None:
                keys = self.keys(s.init)
                self.effects(s.init)
                self.bind(s.var, keys)
            else:
                self.bump(s.var)
        elif isinstance(s, ir.ExprStmt):
            self.keys(s.expr)
            self.effects(s.expr)
        elif isinstance(s, ir.If):
            self.keys(s.cond)
            self.effects(s.cond)
            before = dict(self.env)
            self.stmt(s.then)
            after_then = self.env
            self.env = dict(before)
            if s.otherwise is not None:
                self.stmt(s.otherwise)
            self.env = {k: v for k, v in self.env.items() if after_then.get(k) == v}
            for v in _written(s):
                self.bump(v)
        elif isinstance(s, (ir.For, ir.While, ir.DoWhile)):
            if isinstance(s, ir.For):
                for i in s.init:
                    self.stmt(i)
            loop = _written(s)
            for v in loop:
                self.bump(v)
            for node in children(s):
                if isinstance(node, ir.Stmt):
                    if not (isinstance(s, ir.For) and node in s.init):
                        self.stmt(node)
                else:
                    self.keys(node)
                    self.effects(node)
            for v in loop:
                self.bump(v)
        else:
            for node in children(s):
                if isinstance(node, ir.Stmt):
                    self.stmt(node)
                else:
                    self.keys(node)
                    self.effects(node)

    def bind(self, var: ir.Variable, keys: Keys | None) -> None:
        self.bump(var)
        if keys is not None and len(keys) == _width(var.type):
            self.env[var.id] = keys
            if var.storage in (ir.Storage.GLOBAL, ir.Storage.UNIFORM):
                self._globals.add(var.id)

    def bump(self, var: ir.Variable) -> None:
        self.version[var.id] = self.version.get(var.id, 0) + 1
        self.env.pop(var.id, None)

    def effects(self, e: ir.Expr) -> None:
        """What ``e`` writes: whole variables get the written value's numbers, the rest new
        versions (a component, a member, an out argument, a callee's globals)."""
        for node in walk(e):
            if isinstance(node, ir.Assign):
                target = node.target
                if isinstance(target, ir.VarRef):
                    self.bind(target.var, self.keys(node.value, record=False))
                    continue
                root = _root(target)
                if root is not None:
                    self.bump(root)
            elif isinstance(node, ir.IncDec):
                root = _root(node.target)
                if root is not None:
                    self.bump(root)
            elif isinstance(node, ir.Call):
                for p, a in zip(node.function.params, node.args, strict=False):
                    if p.direction is not ir.Direction.IN:
                        root = _root(a)
                        if root is not None:
                            self.bump(root)
                self._calls += 1
                for var_id in [k for k in self.env if k in self._globals]:
                    self.env.pop(var_id, None)
            elif isinstance(node, ir.IntrinsicCall):
                for a in node.args:
                    if isinstance(a, (ir.VarRef, ir.Member, ir.Swizzle, ir.Index)):
                        # an out argument (frexp, modf, sincos): its root gets a new value
                        ov = node.overload
                        if node.args.index(a) in getattr(ov, "out_params", ()):
                            root = _root(a)
                            if root is not None:
                                self.bump(root)

    # ------------------------------------------------------------------ expressions

    def keys(self, e: ir.Expr, record: bool = True) -> Keys | None:
        """The value numbers of ``e``'s components (None: not a scalar or vector), noting
        the factored sums inside it on the way (``record``)."""
        n = _width(e.type)
        if isinstance(e, ir.Constant):
            return ((("c", repr(e.value), str(e.type)),) * n) if n else None
        if isinstance(e, ir.VarRef):
            known = self.env.get(e.var.id)
            if known is not None:
                return known
            return tuple(("v", e.var.id, self._version(e.var), k) for k in range(n)) if n else None
        if isinstance(e, ir.Member):
            path = self._path(e)
            if path is not None and n:
                root, steps = path
                return tuple(("m", root.id, self._version(root), steps, k) for k in range(n))
            self._children(e, record)
            return self._opaque(e, n)
        if isinstance(e, ir.Swizzle):
            base = self.keys(e.base, record)
            if base is None:
                return self._opaque(e, n)
            return tuple(base[c] for c in e.components)
        if isinstance(e, ir.Convert):
            inner = self.keys(e.operand, record)
            if inner is None or not n:
                return self._opaque(e, n)
            if e.kind is ir.ConvertKind.SMEAR and len(inner) == 1:
                return inner * n
            if len(inner) >= n and str(_kind(e.operand.type)) == str(_kind(e.type)):
                return inner[:n]
            return tuple(self._number("cvt", str(e.type), inner[k % len(inner)]) for k in range(n))
        if isinstance(e, ir.Construct):
            parts: list[Key] = []
            for a in e.args:
                ka = self.keys(a, record)
                if ka is None:
                    return self._opaque(e, n)
                parts.extend(ka)
            return tuple(parts) if len(parts) == n else self._opaque(e, n)
        if isinstance(e, ir.Unary):
            inner = self.keys(e.operand, record)
            if inner is None or e.op is not ir.UnaryOp.NEG:
                return self._opaque(e, n)
            return tuple(self._number("neg", k) for k in inner)
        if isinstance(e, ir.Binary):
            left = self.keys(e.left, record)
            right = self.keys(e.right, record)
            if record and _float_width(e.type):
                self._note_sum(e)
            if left is None or right is None or not n:
                return self._opaque(e, n)
            if len(left) == 1 and n > 1:
                left = left * n
            if len(right) == 1 and n > 1:
                right = right * n
            return tuple(self._number(e.op.name, left[k], right[k]) for k in range(n))
        if isinstance(e, ir.IntrinsicCall):
            args = [self.keys(a, record) for a in e.args]
            if record and e.name == "dot":
                self._note_dot(e)
            return self._opaque(e, n)
        if isinstance(e, ir.Call):
            args = [self.keys(a, record) for a in e.args]
            for p, ka in zip(e.function.params, args, strict=False):
                if p.direction is ir.Direction.IN and ka is not None:
                    self.params.setdefault(p.var.id, {})[id(e)] = ka
            return self._opaque(e, n)
        self._children(e, record)
        return self._opaque(e, n)

    def _version(self, var: ir.Variable) -> tuple[int, int]:
        """A variable's version; a global's also counts the calls (a callee may write it)."""
        local = var.storage in (ir.Storage.LOCAL, ir.Storage.PARAM)
        return self.version.get(var.id, 0), 0 if local else self._calls

    def _number(self, *parts: object) -> Key:
        """One small key for a composite value (its parts' keys stay out of it: no key grows
        with the expression)."""
        return ("n", self.numbers.setdefault(parts, len(self.numbers)))

    def _children(self, e: ir.Expr, record: bool) -> None:
        for c in children(e):
            if isinstance(c, ir.Expr):
                self.keys(c, record)

    def _opaque(self, e: ir.Expr, n: int) -> Keys | None:
        if not n:
            return None
        tag = next(self.fresh)
        return tuple(("opaque", tag, k) for k in range(n))

    def _path(self, e: ir.Expr) -> tuple[ir.Variable, tuple[str, ...]] | None:
        steps: list[str] = []
        while isinstance(e, ir.Member):
            steps.append(e.field)
            e = e.base
        if isinstance(e, ir.VarRef):
            return e.var, tuple(reversed(steps))
        return None

    # ------------------------------------------------------------------ the sums

    def _terms(self, e: ir.Expr) -> list[_Term]:
        """The ways NIR may see ``e`` as ``factor * rest``."""
        if isinstance(e, ir.Binary) and e.op is ir.BinaryOp.MUL:
            out = []
            for factor, rest in ((e.left, e.right), (e.right, e.left)):
                keys = self.keys(factor, record=False)
                if keys is not None and _pure(factor):
                    out.append(_Term(factor, keys, rest))
            return out
        done = self.out.get(id(e))
        if done is not None and not done.component:
            keys = self.keys(done.shared, record=False)
            if keys is not None:
                return [_Term(done.shared, keys, done)]
        return []

    def _note_sum(self, e: ir.Binary) -> None:
        # a - b is a + (-b) to NIR, and -(x*c) no product: ``x*a - x*b`` stays as written
        # (measured: its two products rounded, then subtracted)
        if e.op is not ir.BinaryOp.ADD or not (_pure(e.left) and _pure(e.right)):
            return
        for a in self._terms(e.left):
            for b in self._terms(e.right):
                if _same(a.keys, b.keys, _width(e.type)) and a.factor.type == b.factor.type:
                    self.out[id(e)] = Factored(a.factor, ((a.rest, False), (b.rest, False)))
                    return

    def _note_dot(self, e: ir.IntrinsicCall) -> None:
        """``dot(u, v)`` with every component of ``u`` (or ``v``) one value: NIR's lowering
        factors it whole into ``u.x * (v summed as the lowering adds)``."""
        if len(e.args) != 2 or not all(_pure(a) for a in e.args):
            return
        for shared, other in (e.args, reversed(e.args)):
            n = _float_width(shared.type)
            keys = self.keys(shared, record=False)
            if n < 2 or keys is None or any(k != keys[0] for k in keys):
                continue
            self.out[id(e)] = Factored(shared, ((other, False),), component=True)
            return


def _kind(t: Type) -> ScalarKind | None:
    return t.kind if isinstance(t, (ScalarType, VectorType)) else None


def _same(a: Keys, b: Keys, n: int) -> bool:
    if len(a) == 1 and n > 1:
        a = a * n
    if len(b) == 1 and n > 1:
        b = b * n
    return a == b


def _pure(e: ir.Expr) -> bool:
    """No write and no call in ``e``: it may be evaluated once where it is written twice."""
    return not any(
        isinstance(n, (ir.Assign, ir.IncDec, ir.Call))
        or (isinstance(n, ir.IntrinsicCall) and getattr(n.overload, "out_params", ()))
        for n in walk(e)
    )


def _root(e: ir.Expr) -> ir.Variable | None:
    while isinstance(e, (ir.Member, ir.Swizzle, ir.Index, ir.MatrixSwizzle)):
        e = e.base
    return e.var if isinstance(e, ir.VarRef) else None


def _written(s: ir.Stmt) -> list[ir.Variable]:
    """The variables ``s`` may write (assigned, incremented, passed out) and, where it calls
    a function, none more: a callee writes only globals, which every call renumbers."""
    out: dict[int, ir.Variable] = {}

    def add(e: ir.Expr) -> None:
        root = _root(e)
        if root is not None:
            out.setdefault(root.id, root)

    for n in walk(s):
        if isinstance(n, ir.Assign):
            add(n.target)
        elif isinstance(n, ir.IncDec):
            add(n.target)
        elif isinstance(n, ir.VarDecl):
            out.setdefault(n.var.id, n.var)
        elif isinstance(n, ir.Call):
            for p, a in zip(n.function.params, n.args, strict=False):
                if p.direction is not ir.Direction.IN:
                    add(a)
        elif isinstance(n, ir.IntrinsicCall):
            for i in getattr(n.overload, "out_params", ()):
                if i < len(n.args):
                    add(n.args[i])
    return list(out.values())
