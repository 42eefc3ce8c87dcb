"""GLSL 330 spellings of the Cg standard library (see ``cgpy.stdlib.table`` for the contract).

A spelling is an ``Expr`` or a ``Func``:

``Expr``
    an expression template over the arguments ``{0}``, ``{1}``, ...; written inline when every
    non-sampler argument occurs at most once, else as a helper function (so an argument with
    side effects is evaluated once) ``RESULT cg_NAME(PARAMS) { return TEMPLATE; }``.
``Func``
    statement lines (a helper function always): out parameters, ``discard``, loops.

Helpers are named ``cg_`` + the Cg name and overloaded by their GLSL parameter types; the key
of a helper definition is its name and GLSL parameter types (``cg_fmod(vec3,vec3)``), so equal
Cg overloads (``float3``/``half3``) share one definition.  A helper's definitions come in
dependency order (a vector helper after the scalar one it calls).

Type spelling follows ``cgpy.backends.glsl.types``: ``half``/``fixed`` are ``float``,
``float1`` is ``float``, a floating matrix with both dimensions ≥ 2 is a GLSL ``matRxC``
whose columns are Cg's rows, and other matrices are arrays of their rows (``float4x1`` →
``float[4]``, ``float1x3`` → ``vec3[1]``).  Samplers: ``samplerRECT`` is a ``sampler2D``
addressed with coordinates divided by ``textureSize`` (moderngl has no rectangle textures;
``texRECT`` keeps Cg's unnormalised coordinates); shadow lookups need the ``*Shadow`` sampler
types (``glsl_sampler_type``).
"""

from __future__ import annotations

import re
from collections.abc import Callable

from cgpy.core.dataclass import dataclass
from cgpy.ir.types import (
    MatrixType,
    SamplerKind,
    SamplerType,
    ScalarKind,
    ScalarType,
    Type,
    VectorType,
    VoidType,
)
from cgpy.stdlib.records import Overload

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Any

SAMPLER_TYPES: dict[tuple[SamplerKind, bool], str] = {
    (SamplerKind.S1D, False): "sampler1D",
    (SamplerKind.S2D, False): "sampler2D",
    (SamplerKind.S3D, False): "sampler3D",
    (SamplerKind.CUBE, False): "samplerCube",
    (SamplerKind.RECT, False): "sampler2D",
    (SamplerKind.ARRAY1D, False): "sampler1DArray",
    (SamplerKind.ARRAY2D, False): "sampler2DArray",
    (SamplerKind.BUF, False): "samplerBuffer",
    (SamplerKind.S1D, True): "sampler1DShadow",
    (SamplerKind.S2D, True): "sampler2DShadow",
    (SamplerKind.CUBE, True): "samplerCubeShadow",
    (SamplerKind.RECT, True): "sampler2DShadow",
}

#: the largest float32; ``abs(x) <= MAX`` is false for NaN and the infinities
FLOAT_MAX = "3.40282347e+38"


def glsl_sampler_type(kind: SamplerKind, shadow: bool = False) -> str:
    """The GLSL uniform type of a Cg sampler (``shadow``: used by depth-compare lookups)."""
    return SAMPLER_TYPES[(kind, shadow)]


def _scalar(kind: ScalarKind) -> str:
    if kind.is_floating:
        return "float"
    return "int" if kind is ScalarKind.INT else "bool"


def _vector(kind: ScalarKind, size: int) -> str:
    if size == 1:
        return _scalar(kind)
    return {"float": "vec", "int": "ivec", "bool": "bvec"}[_scalar(kind)] + str(size)


def is_native_matrix(t: Type) -> bool:
    return isinstance(t, MatrixType) and t.kind.is_floating and t.rows >= 2 and t.cols >= 2


def _base_and_dim(t: Type, shadow: bool = False) -> tuple[str, int | None]:
    if isinstance(t, ScalarType):
        return _scalar(t.kind), None
    if isinstance(t, VectorType):
        return _vector(t.kind, t.size), None
    if isinstance(t, MatrixType):
        if is_native_matrix(t):
            return (f"mat{t.rows}" if t.rows == t.cols else f"mat{t.rows}x{t.cols}"), None
        return _vector(t.kind, t.cols), t.rows
    if isinstance(t, SamplerType):
        return glsl_sampler_type(t.kind, shadow), None
    if isinstance(t, VoidType):
        return "void", None
    raise TypeError(f"no GLSL spelling for {t}")


def glsl_type(t: Type, shadow: bool = False) -> str:
    """The GLSL type of a Cg type as a constructor / return type (``vec3``, ``float[4]``)."""
    base, dim = _base_and_dim(t, shadow)
    return base if dim is None else f"{base}[{dim}]"


def glsl_decl(t: Type, name: str, shadow: bool = False) -> str:
    base, dim = _base_and_dim(t, shadow)
    return f"{base} {name}" if dim is None else f"{base} {name}[{dim}]"


def size_of(t: Type) -> int:
    """Components of a GLSL scalar-or-vector (a Cg scalar or float1 is 1)."""
    return t.size if isinstance(t, VectorType) else 1


def zero(t: Type) -> str:
    n = size_of(t)
    return "0.0" if n == 1 else f"vec{n}(0.0)"


def element(t: Type) -> Type:
    return ScalarType(t.kind) if isinstance(t, VectorType) else t


_SIMPLE = re.compile(r"^[\w.\[\]]+$")
_PLACEHOLDER = re.compile(r"\{(\d+)\}")


def _wrap(arg: str) -> str:
    """An argument made safe as an operand (identifiers, literals and swizzles stay bare)."""
    return arg if _SIMPLE.match(arg) else f"({arg})"


def _params(ov: Overload, names: dict[int, str]) -> list[str]:
    out = []
    for i, n in names.items():
        t = ov.params[i]
        prefix = "out " if i in ov.out_params else ""
        out.append(prefix + glsl_decl(t, n, ov.shadow and isinstance(t, SamplerType)))
    return out


def _key(name: str, ov: Overload, skip: frozenset[int] = frozenset()) -> str:
    types = []
    for i, t in enumerate(ov.params):
        if i not in skip:
            s = glsl_type(t, ov.shadow and isinstance(t, SamplerType))
            types.append("out " + s if i in ov.out_params else s)
    return f"{name}({','.join(types)})"


def _definition(
    name: str, ov: Overload, lines: list[str], skip: frozenset[int] = frozenset()
) -> str:
    names = {i: f"a{i}" for i in range(len(ov.params)) if i not in skip}
    head = f"{glsl_type(ov.result)} {name}({', '.join(_params(ov, names))})"
    body = "\n".join("    " + line for line in lines)
    return f"{head}\n{{\n{body}\n}}"


def _mangle(text: str) -> str:
    """A constant argument's text as part of a helper name (``ivec2(1, -2)`` → ``ivec2_1_m2``)."""
    text = text.replace("-", "m").replace(".", "p")
    return re.sub(r"[^A-Za-z0-9]+", "_", text).strip("_")


class Spelling:
    """How one intrinsic is written in GLSL: the call text and the helpers it needs."""

    def spell(self, args: list[str], ov: Overload) -> str:
        raise NotImplementedError

    def helpers(self, ov: Overload, args: list[str] | None = None) -> dict[str, str]:
        raise NotImplementedError


def _no_constants(ov: Overload) -> frozenset[int]:
    return frozenset()


#: (id of an ``Expr`` spelling, id of an overload) -> (the two, its template's text / whether
#: it is written inline); ``Expr.text`` and ``Expr.inline``
_TEXTS: dict[tuple[int, int], tuple[object, object, str]] = {}
_INLINE: dict[tuple[int, int], tuple[object, object, bool]] = {}
_MEMO_SIZE = 8192


def _remember(memo: dict[tuple[int, int], Any], key: tuple[int, int], value: Any) -> None:
    if len(memo) >= _MEMO_SIZE:
        memo.clear()
    memo[key] = value


@dataclass(frozen=True)
class Expr(Spelling):
    """An expression template, inline when no argument repeats (samplers may).

    ``constant`` names the arguments GLSL requires to be constant expressions (texel
    offsets): they are written into the expression as they are, also inside a helper, which
    is then specialised by their text (``cg_tex2Dlod_ivec2_1_m2``).
    """

    name: str
    template: Callable[[Overload], str] | str
    constant: Callable[[Overload], frozenset[int]] = _no_constants

    def text(self, ov: Overload) -> str:
        if isinstance(self.template, str):
            return self.template
        # a template is a function of the overload alone, asked for at every call (a texture
        # lookup's builds its text anew): made once per (spelling, overload), both kept alive
        # with it so that their ids stay theirs
        key = (id(self), id(ov))
        hit = _TEXTS.get(key)
        if hit is not None and hit[0] is self and hit[1] is ov:
            return hit[2]
        text = self.template(ov)
        _remember(_TEXTS, key, (self, ov, text))
        return text

    def inline(self, ov: Overload) -> bool:
        key = (id(self), id(ov))
        hit = _INLINE.get(key)
        if hit is not None and hit[0] is self and hit[1] is ov:
            return hit[2]
        answer = self._inline(ov)
        _remember(_INLINE, key, (self, ov, answer))
        return answer

    def _inline(self, ov: Overload) -> bool:
        fixed = self.constant(ov)
        counts: dict[int, int] = {}
        for m in _PLACEHOLDER.finditer(self.text(ov)):
            i = int(m.group(1))
            counts[i] = counts.get(i, 0) + 1
        repeated = [
            i
            for i, c in counts.items()
            if c > 1 and i not in fixed and not isinstance(ov.params[i], SamplerType)
        ]
        return not repeated and not ov.out_params

    def _helper_name(self, ov: Overload, args: list[str]) -> str:
        parts = [_mangle(args[i]) for i in sorted(self.constant(ov))]
        return "_".join([f"cg_{self.name}", *parts])

    def spell(self, args: list[str], ov: Overload) -> str:
        if self.inline(ov):
            return self.text(ov).format(*[_wrap(a) for a in args])
        fixed = self.constant(ov)
        passed = [a for i, a in enumerate(args) if i not in fixed]
        return f"{self._helper_name(ov, args)}({', '.join(passed)})"

    def helpers(self, ov: Overload, args: list[str] | None = None) -> dict[str, str]:
        if self.inline(ov):
            return {}
        fixed = self.constant(ov)
        if fixed and args is None:
            raise ValueError(f"{ov}: the helper depends on constant arguments; pass their text")
        names = [
            f"({args[i]})" if args is not None and i in fixed else f"a{i}"
            for i in range(len(ov.params))
        ]
        name = self._helper_name(ov, args or [])
        ret = f"return {self.text(ov).format(*names)};"
        return {_key(name, ov, fixed): _definition(name, ov, [ret], fixed)}


@dataclass(frozen=True)
class Func(Spelling):
    """A helper function from statement lines over ``a0, a1, ...``.

    ``componentwise``: ``lines`` is written for scalars; a vector overload becomes a helper
    calling the scalar one per component (out parameters and vector arguments by component,
    scalar arguments as they are).
    """

    name: str
    lines: Callable[[Overload], list[str]]
    componentwise: bool = False

    def spell(self, args: list[str], ov: Overload) -> str:
        return f"cg_{self.name}({', '.join(args)})"

    def helpers(self, ov: Overload, args: list[str] | None = None) -> dict[str, str]:
        name = f"cg_{self.name}"
        vector = [t for t in (ov.result, *ov.params) if size_of(t) > 1]
        if not (self.componentwise and vector):
            return {_key(name, ov): _definition(name, ov, self.lines(ov))}
        n = max(size_of(t) for t in vector)
        scalar = Overload(
            ov.name,
            tuple(element(t) for t in ov.params),
            element(ov.result),
            ov.out_params,
            ov.tags,
            ov.intrinsic,
        )
        lines: list[str] = []
        void = isinstance(ov.result, VoidType)
        if not void:
            lines.append(f"{glsl_type(ov.result)} r;")
        for k in range(n):
            comp = "xyzw"[k]
            args_k = [
                f"a{i}.{comp}" if size_of(t) > 1 else f"a{i}" for i, t in enumerate(ov.params)
            ]
            call = f"{name}({', '.join(args_k)})"
            lines.append(f"{call};" if void else f"r.{comp} = {call};")
        if not void:
            lines.append("return r;")
        out = {_key(name, scalar): _definition(name, scalar, self.lines(scalar))}
        out[_key(name, ov)] = _definition(name, ov, lines)
        return out


# ----------------------------------------------------------------------------- math


def _select(cond: str, if_true: str, if_false: str, t: Type) -> str:
    """Per-component choice; ``cond`` is a comparison spelled for ``t``'s shape."""
    if size_of(t) == 1:
        return f"({cond} ? {if_true} : {if_false})"
    return f"mix({if_false}, {if_true}, {cond})"


def _less(a: str, b: str, t: Type) -> str:
    return f"({a} < {b})" if size_of(t) == 1 else f"lessThan({a}, {b})"


def fmod_lines(ov: Overload) -> list[str]:
    t = ov.result
    ty = glsl_type(t)
    return [
        f"{ty} c = fract(abs(a0 / a1)) * abs(a1);",
        f"return {_select(_less('a0', zero(t), t), '-c', 'c', t)};",
    ]


def step_template(ov: Overload) -> str:
    t = ov.result
    if size_of(t) == 1:
        return "float({1} >= {0})"
    return f"{glsl_type(t)}(greaterThanEqual({{1}}, {{0}}))"


def isfinite_template(ov: Overload) -> str:
    t = ov.params[0]
    if size_of(t) == 1:
        return f"(abs({{0}}) <= {FLOAT_MAX})"
    return f"lessThanEqual(abs({{0}}), {glsl_type(t)}({FLOAT_MAX}))"


def smoothstep_lines(ov: Overload) -> list[str]:
    ty = glsl_type(ov.result)
    return [
        f"{ty} t = clamp((a2 - a0) / (a1 - a0), 0.0, 1.0);",
        "return t * t * (3.0 - 2.0 * t);",
    ]


def frexp_lines(ov: Overload) -> list[str]:
    """Scalar: exponent and mantissa from the float32 bits (exact; see intrinsics_numpy)."""
    return [
        "int b = floatBitsToInt(a0);",
        "int f = (b >> 23) & 255;",
        "bool special = f == 0 || f == 255;",
        "a1 = special ? 0 : f - 126;",
        "return special ? a0 : intBitsToFloat((b & -2139095041) | 1056964608);",
    ]


def float_to_int_bits_lines(ov: Overload) -> list[str]:
    return ["return isnan(a0) ? 2143289344 : floatBitsToInt(a0);"]


def lit_lines(ov: Overload) -> list[str]:
    return [
        "float s = a0 > 0.0 ? pow(max(0.0, a1), a2) : 0.0;",
        "return vec4(1.0, max(0.0, a0), s, 1.0);",
    ]


def sincos_lines(ov: Overload) -> list[str]:
    return ["a1 = sin(a0);", "a2 = cos(a0);"]


def clip_lines(ov: Overload) -> list[str]:
    t = ov.params[0]
    if size_of(t) == 1:
        return ["if (a0 < 0.0) discard;"]
    return [f"if (any(lessThan(a0, {zero(t)}))) discard;"]


def normalize_template(ov: Overload) -> str:
    if size_of(ov.params[0]) == 1:
        return "({0} * inversesqrt({0} * {0}))"
    return "normalize({0})"


def noise_lines(ov: Overload) -> list[str]:
    return ["return 0.0;"]


def bool_reduce(fn: str) -> Callable[[Overload], str]:
    def template(ov: Overload) -> str:
        return "{0}" if size_of(ov.params[0]) == 1 else f"{fn}({{0}})"

    return template


# ----------------------------------------------------------------------------- matrices


def _row(m: str, t: MatrixType, i: int) -> str:
    """Cg row ``i`` of matrix ``m`` (a GLSL column, or an array element)."""
    return f"{m}[{i}]"


def _elem(m: str, t: MatrixType, i: int, j: int) -> str:
    return f"{m}[{i}]" if t.cols == 1 else f"{m}[{i}][{j}]"


def _build(t: Type, parts: list[str]) -> str:
    if isinstance(t, MatrixType) or size_of(t) > 1:
        return f"{glsl_type(t)}({', '.join(parts)})"
    return parts[0]


def mul_template(ov: Overload) -> str | None:
    a, b = ov.params
    if isinstance(a, MatrixType) and isinstance(b, MatrixType):
        return "({1} * {0})" if is_native_matrix(a) and is_native_matrix(b) else None
    if isinstance(a, MatrixType):
        return "({1} * {0})" if is_native_matrix(a) else None
    assert isinstance(b, MatrixType)
    return "({1} * {0})" if is_native_matrix(b) else None


def mul_lines(ov: Overload) -> list[str]:
    a, b = ov.params
    r = ov.result
    if isinstance(a, MatrixType) and isinstance(b, MatrixType):
        rows = []
        for i in range(a.rows):
            terms = [f"{_elem('a0', a, i, k)} * {_row('a1', b, k)}" for k in range(a.cols)]
            rows.append(" + ".join(terms))
        return [f"return {_build(r, rows)};"]
    if isinstance(a, MatrixType):
        parts = [f"dot({_row('a0', a, i)}, a1)" for i in range(a.rows)]
        return [f"return {_build(r, parts)};"]
    assert isinstance(b, MatrixType)
    comps = ["a0"] if b.rows == 1 else [f"a0.{'xyzw'[i]}" for i in range(b.rows)]
    terms = [f"{comps[i]} * {_row('a1', b, i)}" for i in range(b.rows)]
    return [f"return {' + '.join(terms)};"]


@dataclass(frozen=True)
class Mul(Spelling):
    """``mul``: GLSL's ``*`` with swapped operands on native matrices, a helper otherwise."""

    def spell(self, args: list[str], ov: Overload) -> str:
        template = mul_template(ov)
        if template is not None:
            return template.format(*[_wrap(a) for a in args])
        return f"cg_mul({', '.join(args)})"

    def helpers(self, ov: Overload, args: list[str] | None = None) -> dict[str, str]:
        if mul_template(ov) is not None:
            return {}
        return {_key("cg_mul", ov): _definition("cg_mul", ov, mul_lines(ov))}


def transpose_template(ov: Overload) -> str:
    m = ov.params[0]
    assert isinstance(m, MatrixType)
    if is_native_matrix(m):
        return "transpose({0})"
    r = ov.result
    assert isinstance(r, MatrixType)
    rows = []
    for j in range(m.cols):
        comps = [_elem("{0}", m, i, j) for i in range(m.rows)]
        rows.append(_build(r.row_type, comps))
    return _build(r, rows)


def determinant_template(ov: Overload) -> str:
    return "determinant({0})" if is_native_matrix(ov.params[0]) else "{0}[0]"


# ----------------------------------------------------------------------------- textures

_DIMS = {
    SamplerKind.S1D: 1,
    SamplerKind.S2D: 2,
    SamplerKind.S3D: 3,
    SamplerKind.CUBE: 3,
    SamplerKind.RECT: 2,
}
_SWZ = {1: "x", 2: "xy", 3: "xyz"}


class TextureCalls:
    """How a texture lookup is written: GLSL 1.30+'s overloaded functions (``texture``,
    ``textureLod``, ``textureSize``, ...).  A GLSL target with other spellings (GLSL 1.20's
    ``texture2D``/``shadow2D``) passes a subclass to ``texture_template``."""

    def call(self, fn: str, kind: SamplerKind, shadow: bool, args: str) -> str:
        """The call of GLSL 1.30 function ``fn`` on a ``kind`` sampler with argument text."""
        return f"{fn}({args})"

    def shadow_value(self, call: str) -> str:
        """A depth-compare lookup's result as a float."""
        return call


MODERN_TEXTURES = TextureCalls()


def _ivec(n: int) -> str:
    return "int" if n == 1 else f"ivec{n}"


def _sampler(ov: Overload) -> SamplerKind:
    s = ov.params[0]
    assert isinstance(s, SamplerType)
    return s.kind


def _shadow_wrap(expr: str) -> str:
    """GLSL's float comparison result as Cg's (r, r, r, 1)."""
    return f"vec2({expr}, 1.0).xxxy"


def texel_offset(ov: Overload) -> frozenset[int]:
    """The texel-offset argument of a texture call (GLSL wants a constant expression there)."""
    last = len(ov.params) - 1
    t = ov.params[last]
    if not ov.name.startswith("tex") or ov.name.endswith("size") or last < 2:
        return frozenset()
    is_int = isinstance(t, (ScalarType, VectorType)) and t.kind is ScalarKind.INT
    return frozenset({last}) if is_int else frozenset()


def texture_template(variant: str, calls: TextureCalls | None = None) -> Callable[[Overload], str]:
    """The GLSL expression of one texture function variant, over ``{0}`` (sampler), ``{1}``...
    (``calls`` spells the lookup functions; GLSL 1.30+'s overloaded names by default)."""
    spelled = calls or MODERN_TEXTURES

    def template(ov: Overload) -> str:
        kind = _sampler(ov)
        d = _DIMS[kind]
        rect = kind is SamplerKind.RECT
        scale = f"vec2({spelled.call('textureSize', kind, False, '{0}, 0')})"
        n_args = len(ov.params)
        c = ov.params[1]
        nc = size_of(c)
        shadow = ov.shadow

        def fn(name: str, args: str) -> str:
            return spelled.call(name, kind, shadow, args)

        def wrap(call: str) -> str:
            return _shadow_wrap(spelled.shadow_value(call)) if shadow else call

        def norm(e: str) -> str:
            return f"({e}) / {scale}" if rect else e

        def coord(comps: str) -> str:
            return "{1}" if comps == "" else "{1}." + comps

        def off(index: int) -> str:
            return f"{_ivec(d)}({{{index}}})"

        if variant == "plain":
            grad = n_args >= 4
            has_off = n_args in (3, 5)
            if shadow:
                if kind is SamplerKind.S1D:
                    p = "{1}.xyy"
                elif kind is SamplerKind.CUBE:
                    p = "{1}"
                elif rect:
                    p = f"vec3({norm('{1}.xy')}, {{1}}.z)"
                else:
                    p = "{1}"
            else:
                p = norm("{1}")
            if not grad:
                call = (
                    fn("textureOffset", f"{{0}}, {p}, {off(2)}")
                    if has_off
                    else fn("texture", f"{{0}}, {p}")
                )
            else:
                dx, dy = norm("{2}"), norm("{3}")
                call = (
                    fn("textureGradOffset", f"{{0}}, {p}, {dx}, {dy}, {off(4)}")
                    if has_off
                    else fn("textureGrad", f"{{0}}, {p}, {dx}, {dy}")
                )
            return wrap(call)
        if variant == "proj":
            has_off = n_args == 3
            q = "{1}." + "xyzw"[nc - 1]
            if kind is SamplerKind.CUBE:
                call = fn("texture", "{0}, {1}.xyz / {1}.w")
            elif rect:
                xy = f"{{1}}.xy / {q} / {scale}"
                if shadow:
                    p = f"vec3({xy}, {{1}}.z / {q})"
                else:
                    p = xy
                call = (
                    fn("textureOffset", f"{{0}}, {p}, {off(2)}")
                    if has_off
                    else fn("texture", f"{{0}}, {p}")
                )
            else:
                p = "{1}.xxyz" if shadow and kind is SamplerKind.S1D else "{1}"
                call = (
                    fn("textureProjOffset", f"{{0}}, {p}, {off(2)}")
                    if has_off
                    else fn("textureProj", f"{{0}}, {p}")
                )
            return wrap(call)
        if variant in ("lod", "bias", "cmplod", "cmpbias"):
            has_off = n_args == 3
            if variant.startswith("cmp"):
                p = "{1}.xyy" if kind is SamplerKind.S1D else "{1}.xyz"
            else:
                p = norm(coord(_SWZ[d]))
            lod = variant.endswith("lod")
            if has_off:
                if lod:
                    call = fn("textureLodOffset", f"{{0}}, {p}, {{1}}.w, {off(2)}")
                else:
                    call = fn("textureOffset", f"{{0}}, {p}, {off(2)}, {{1}}.w")
            else:
                call = fn("textureLod" if lod else "texture", f"{{0}}, {p}, {{1}}.w")
            return wrap(call)
        if variant == "fetch":
            p = coord(_SWZ[d])
            if n_args == 3:
                return fn("texelFetchOffset", f"{{0}}, {p}, {{1}}.w, {off(2)}")
            return fn("texelFetch", f"{{0}}, {p}, {{1}}.w")
        if variant == "size":
            size = fn("textureSize", "{0}, {1}")
            pad = {1: f"ivec3({size}, 0, 0)", 2: f"ivec3({size}, 0)"}
            n = 2 if kind is SamplerKind.CUBE else d
            return pad.get(n, size)
        raise ValueError(f"unknown texture variant {variant!r}")

    return template
