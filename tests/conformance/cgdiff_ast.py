"""The generated programs: a small Cg syntax tree, printable as Cg source and as Python.

The hypothesis strategies (``cgdiff_gen``) build these nodes, ``cgdiff_eval`` evaluates them
with error bounds, and ``to_cg``/``program_text`` write the Cg vertex program both backends
compile.  Nodes are frozen dataclasses whose ``repr`` is a constructor call, so a failing case
can be pasted into ``regressions.py`` as it is printed.
"""

from __future__ import annotations

from dataclasses import dataclass

from cgdiff_types import Ty

# ----------------------------------------------------------------------------- expressions


@dataclass(frozen=True)
class Var:
    name: str
    ty: Ty


@dataclass(frozen=True)
class Lit:
    value: float | int | bool
    ty: Ty


@dataclass(frozen=True)
class Swz:
    """``base.xzy`` / ``base.rgb`` (also on scalars)."""

    base: Expr
    comps: str
    ty: Ty


@dataclass(frozen=True)
class MSwz:
    """``M._m01_m10`` (0-based) or ``M._12_21`` (1-based)."""

    base: Expr
    elems: tuple[tuple[int, int], ...]
    one_based: bool
    ty: Ty


@dataclass(frozen=True)
class Idx:
    """``v[i]`` (a component) or ``M[i]`` (a row)."""

    base: Expr
    index: Expr
    ty: Ty


@dataclass(frozen=True)
class Un:
    op: str  # "-", "!"
    x: Expr
    ty: Ty


@dataclass(frozen=True)
class Bin:
    op: str
    a: Expr
    b: Expr
    ty: Ty


@dataclass(frozen=True)
class Sel:
    c: Expr
    a: Expr
    b: Expr
    ty: Ty


@dataclass(frozen=True)
class Ctor:
    ty: Ty
    args: tuple[Expr, ...]


@dataclass(frozen=True)
class Cast:
    ty: Ty
    x: Expr


@dataclass(frozen=True)
class Call:
    name: str
    args: tuple[Expr, ...]
    ty: Ty


Expr = Var | Lit | Swz | MSwz | Idx | Un | Bin | Sel | Ctor | Cast | Call

# ----------------------------------------------------------------------------- statements


@dataclass(frozen=True)
class Decl:
    name: str
    ty: Ty
    init: Expr


@dataclass(frozen=True)
class Asg:
    """``target op value`` with op ``=``, ``+=``, ``-=``, ``*=``; ``target`` a Var, or a Swz /
    Idx / MSwz of one."""

    target: Expr
    op: str
    value: Expr


@dataclass(frozen=True)
class CallStmt:
    """A call with out arguments: ``result = f(args)`` (``result`` may be None)."""

    result: Expr | None
    call: Call


@dataclass(frozen=True)
class If:
    cond: Expr
    then: tuple[Stmt, ...]
    els: tuple[Stmt, ...] | None = None


@dataclass(frozen=True)
class For:
    """``for (int var = 0; var < bound; var++) body``."""

    var: str
    bound: Expr
    body: tuple[Stmt, ...]


@dataclass(frozen=True)
class While:
    """``int var = 0; while (var < bound) { var++; body }`` (``do { } while`` with ``do_while``)."""

    var: str
    bound: Expr
    body: tuple[Stmt, ...]
    do_while: bool = False


@dataclass(frozen=True)
class Break:
    pass


@dataclass(frozen=True)
class Continue:
    pass


@dataclass(frozen=True)
class Return:
    pass


Stmt = Decl | Asg | CallStmt | If | For | While | Break | Continue | Return

# ----------------------------------------------------------------------------- programs


@dataclass(frozen=True)
class Input:
    """An entry parameter: an attribute (``ATTR<slot>``) or a uniform, with the distribution
    its lanes' values are drawn from (see ``cgdiff_data``)."""

    name: str
    ty: Ty
    uniform: bool
    slot: int
    dist: str


@dataclass(frozen=True)
class Output:
    name: str
    ty: Ty
    binding: str


@dataclass(frozen=True)
class Case:
    """One generated vertex program and the seed of its lanes' input values."""

    inputs: tuple[Input, ...]
    body: tuple[Stmt, ...]
    outputs: tuple[Output, ...]
    seed: int
    lanes: int = 128


# ----------------------------------------------------------------------------- Cg text


def _float_text(x: float) -> str:
    text = repr(float(x))
    return text if ("." in text or "e" in text) else text + ".0"


def lit_text(lit: Lit) -> str:
    if lit.ty.kind == "bool":
        return "true" if lit.value else "false"
    if lit.ty.kind == "int":
        text = str(int(lit.value))
    else:
        text = _float_text(float(lit.value))
        if lit.ty.kind == "half":
            text += "h"
    return f"({text})" if text.startswith("-") else text


def to_cg(x: Expr) -> str:
    match x:
        case Var():
            return x.name
        case Lit():
            return lit_text(x)
        case Swz():
            return f"{to_cg(x.base)}.{x.comps}"
        case MSwz():
            off = 1 if x.one_based else 0
            prefix = "_" if x.one_based else "_m"
            return to_cg(x.base) + "." + "".join(f"{prefix}{r + off}{c + off}" for r, c in x.elems)
        case Idx():
            return f"{to_cg(x.base)}[{to_cg(x.index)}]"
        case Un():
            return f"({x.op}{to_cg(x.x)})"
        case Bin():
            return f"({to_cg(x.a)} {x.op} {to_cg(x.b)})"
        case Sel():
            return f"({to_cg(x.c)} ? {to_cg(x.a)} : {to_cg(x.b)})"
        case Ctor():
            return f"{x.ty.cg}({', '.join(to_cg(a) for a in x.args)})"
        case Cast():
            return f"(({x.ty.cg}){to_cg(x.x)})"
        case Call():
            return f"{x.name}({', '.join(to_cg(a) for a in x.args)})"
    raise TypeError(x)


def _stmt_lines(s: Stmt, indent: str) -> list[str]:
    inner = indent + "    "
    match s:
        case Decl():
            return [f"{indent}{s.ty.cg} {s.name} = {to_cg(s.init)};"]
        case Asg():
            return [f"{indent}{to_cg(s.target)} {s.op} {to_cg(s.value)};"]
        case CallStmt():
            call = to_cg(s.call)
            return [f"{indent}{to_cg(s.result)} = {call};" if s.result else f"{indent}{call};"]
        case If():
            lines = [f"{indent}if ({to_cg(s.cond)}) {{"]
            lines += [ln for t in s.then for ln in _stmt_lines(t, inner)]
            if s.els is not None:
                lines.append(f"{indent}}} else {{")
                lines += [ln for t in s.els for ln in _stmt_lines(t, inner)]
            return lines + [f"{indent}}}"]
        case For():
            head = f"for (int {s.var} = 0; {s.var} < {to_cg(s.bound)}; {s.var}++) {{"
            body = [ln for t in s.body for ln in _stmt_lines(t, inner)]
            return [indent + head, *body, f"{indent}}}"]
        case While():
            # the counter steps first, so that ``continue`` cannot skip it
            body = [f"{inner}{s.var}++;"] + [ln for t in s.body for ln in _stmt_lines(t, inner)]
            cond = f"{s.var} < {to_cg(s.bound)}"
            if s.do_while:  # the body runs once even when the bound is 0
                return [f"{indent}int {s.var} = 0;", f"{indent}do {{", *body,
                        f"{indent}}} while ({cond});"]  # fmt: skip
            return [f"{indent}int {s.var} = 0;", f"{indent}while ({cond}) {{", *body,
                    f"{indent}}}"]  # fmt: skip
        case Break():
            return [f"{indent}break;"]
        case Continue():
            return [f"{indent}continue;"]
        case Return():
            return [f"{indent}return;"]
    raise TypeError(s)


def program_text(case: Case) -> str:
    """The Cg vertex program of a case: inputs as ATTR attributes and uniforms, every output
    an ``out`` parameter bound to a TEXCOORD/COLOR semantic, POSITION fixed."""
    params = []
    for i in case.inputs:
        if i.uniform:
            params.append(f"uniform {i.ty.cg} {i.name}")
        else:
            params.append(f"{i.ty.cg} {i.name} : ATTR{i.slot}")
    params.append("out float4 cg_pos : POSITION")
    params += [f"out {o.ty.cg} {o.name} : {o.binding}" for o in case.outputs]
    lines = [
        "void main(" + ",\n          ".join(params) + ")",
        "{",
        "    cg_pos = float4(0, 0, 0, 1);",
    ]
    lines += [ln for s in case.body for ln in _stmt_lines(s, "    ")]
    return "\n".join([*lines, "}", ""])


# ----------------------------------------------------------------------------- coverage


def _children(node: object) -> list[object]:
    match node:
        case Swz() | MSwz():
            return [node.base]
        case Idx():
            return [node.base, node.index]
        case Un() | Cast():
            return [node.x]
        case Bin():
            return [node.a, node.b]
        case Sel():
            return [node.c, node.a, node.b]
        case Ctor() | Call():
            return list(node.args)
        case Decl():
            return [node.init]
        case Asg():
            return [node.target, node.value]
        case CallStmt():
            return [node.call] + ([node.result] if node.result is not None else [])
        case If():
            return [node.cond, *node.then, *(node.els or ())]
        case For() | While():
            return [node.bound, *node.body]
    return []


def features(case: Case) -> list[str]:
    """What a case exercises: node kinds, operators, intrinsics, types (for coverage)."""
    out: list[str] = []
    stack: list[object] = list(case.body)
    while stack:
        node = stack.pop()
        stack.extend(_children(node))
        name = type(node).__name__
        match node:
            case Call():
                out.append(f"call:{node.name}")
            case Bin():
                out.append(f"op:{node.op}:{'vector' if node.ty.shape else 'scalar'}:{node.ty.kind}")
            case Swz():
                out.append("swizzle:scalar" if node.base.ty.is_scalar else "swizzle:vector")
                out.append("swizzle:rgba" if node.comps[0] in "rgba" else "swizzle:xyzw")
            case MSwz():
                out.append("matrix-swizzle:" + ("1-based" if node.one_based else "0-based"))
            case Sel():
                out.append("select:" + ("vector" if node.c.ty.shape else "scalar"))
            case Cast():
                out.append(f"cast:{node.x.ty.cg}->{node.ty.cg}")
                if node.x.ty.is_matrix and node.ty.is_matrix and node.x.ty.shape != node.ty.shape:
                    out.append("cast:matrix-block")
            case Idx():
                out.append("index:" + ("lane" if not isinstance(node.index, Lit) else "const"))
            case While():
                out.append("do" if node.do_while else "while")
            case _:
                out.append(name.lower())
        ty = getattr(node, "ty", None)
        if isinstance(ty, Ty):
            out.append(f"type:{ty.cg}")
    return out
