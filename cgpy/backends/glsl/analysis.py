"""Facts about IR expressions the GLSL writers need: purity, cheapness, and
whether a GLSL text needs parentheses."""

from __future__ import annotations

import re
from itertools import accumulate

from cgpy.backends.glsl.types import is_glsl_scalar
from cgpy.ir import nodes as N
from cgpy.ir import walk
from cgpy.ir.types import MatrixType, Type, VectorType

_IDENT = re.compile(r"^[A-Za-z_]\w*$")
_NUMBER = re.compile(r"^[0-9][0-9.eE+\-]*u?$")


_CALL_HEAD = re.compile(r"^[A-Za-z_][\w\[\]]*\s*\(")
_PAREN = re.compile(r"[()]")
_DEPTH_STEP = {"(": 1, ")": -1}
_BRACKET_OR_COMMA = re.compile(r"[()\[\],]")


#: texts the writer made as ``(`` + operands and an operator + ``)`` (``wrapped``) for the
#: program being written, by identity: atomic, and without a comma at the top level inside.
#: ``is_atomic`` and ``bare``, asked of every operand's text at every level of an expression,
#: would read each of them whole again.  Kept by ``id`` (the text held, so that its id stays
#: its own), not by value: hashing each level's text of a 1,000-term sum would read it all
#: again; an equal text made elsewhere is read, and gets the same answer (``forget_texts``
#: empties it as a program's writing starts)
_WRAPPED: dict[int, str] = {}
_WRAPPED_MAX = 1 << 16


def wrapped(text: str) -> str:
    """``text``, a parenthesised operation the writer made (``(a + b)``, ``(-a)``,
    ``(c ? a : b)``: operands that are expression texts themselves), noted as such."""
    if len(_WRAPPED) >= _WRAPPED_MAX:
        _WRAPPED.clear()
    _WRAPPED[id(text)] = text
    return text


def forget_texts() -> None:
    """A program's writing starts: the texts ``wrapped`` noted are let go."""
    _WRAPPED.clear()


def is_atomic(text: str) -> bool:
    """Whether GLSL text needs no parentheses as an operand: a name, literal, call or (...)."""
    if _WRAPPED.get(id(text)) is text:
        return True
    text = text.strip()
    if _IDENT.match(text) or _NUMBER.match(text) or text in ("true", "false"):
        return True
    m = _CALL_HEAD.match(text)
    start = m.end() - 1 if m else (0 if text.startswith("(") else -1)
    if start < 0:
        return False
    # the parenthesis that closes the first one must be the last character.  Asked of every
    # operand's text at every level of an expression, so done in C: the depth after each
    # parenthesis, the first return to 0 (the closing one), and whether that is the text's
    # last parenthesis and its last character
    if not text.endswith(")"):
        return False
    depths = list(accumulate(map(_DEPTH_STEP.__getitem__, _PAREN.findall(text, start))))
    try:
        closing = depths.index(0)
    except ValueError:
        return False
    return closing == len(depths) - 1


def atomic(text: str) -> str:
    return text if is_atomic(text) else f"({text})"


def bare(text: str) -> str:
    """``(a + b)`` → ``a + b`` where the text stands alone (an argument, a statement)."""
    if _WRAPPED.get(id(text)) is text:
        return text[1:-1]
    if not (text.startswith("(") and is_atomic(text)):
        return text
    inner = text[1:-1]
    if "," not in inner:
        return inner
    depth = 0
    for m in _BRACKET_OR_COMMA.finditer(inner):
        ch = m.group()
        if ch in "([":
            depth += 1
        elif ch in ")]":
            depth -= 1
        elif depth == 0:
            return text  # a comma expression keeps its parentheses
    return inner


def call_text(name: str, args: list[str]) -> str:
    """``name(arg, ...)`` without redundant parentheses around the arguments."""
    return f"{name}({', '.join(bare(a) for a in args)})"


_NOT_CONSTANT = (N.VarRef, N.Call, N.Assign, N.IncDec, N.IntrinsicCall)


def is_constant(e: N.Expr) -> bool:
    """Built from literals only (no variable, call or assignment inside)."""
    # asked of every argument of every standard-library call, mostly of a variable: the node
    # itself first, its children only where it could be constant
    if isinstance(e, _NOT_CONSTANT):
        return False
    stack = walk.child_list(e)
    while stack:
        n = stack.pop()
        if isinstance(n, _NOT_CONSTANT):
            return False
        stack.extend(walk.child_list(n))
    return True


def is_simple(e: N.Expr) -> bool:
    """Cheap and pure enough to write twice."""
    if isinstance(e, (N.VarRef, N.Constant)):
        return True
    if isinstance(e, (N.Member, N.Swizzle, N.MatrixSwizzle)):
        return is_simple(e.base)
    if isinstance(e, N.Index):
        return is_simple(e.base) and isinstance(e.index, (N.Constant, N.VarRef))
    return False


def row_or_self(t: Type) -> Type:
    return VectorType(t.kind, t.cols) if isinstance(t, MatrixType) else t


def normalize_target(e: N.Expr) -> N.Expr:
    """Fold swizzles of swizzles (and of matrix swizzles) so l-values are GLSL-writable."""
    if isinstance(e, N.Swizzle):
        base = normalize_target(e.base)
        if isinstance(base, N.Swizzle):
            comps = tuple(base.components[c] for c in e.components)
            return N.Swizzle(e.type, base.base, comps, e.span)
        if isinstance(base, N.MatrixSwizzle):
            elems = tuple(base.elements[c] for c in e.components)
            return N.MatrixSwizzle(e.type, base.base, elems, e.span)
        if is_glsl_scalar(base.type) and len(e.components) == 1:
            return base
        return N.Swizzle(e.type, base, e.components, e.span)
    return e


def elements_tag(elements: tuple[tuple[int, int], ...]) -> str:
    return "_".join(f"m{r}{c}" for r, c in elements)


def element(base: str, mt: Type, r: int, c: int) -> str:
    """Element (r, c) of a Cg matrix stored with its rows as GLSL columns or array elements."""
    if isinstance(mt, MatrixType) and mt.cols == 1:
        return f"{base}[{r}]"
    return f"{base}[{r}][{c}]"
