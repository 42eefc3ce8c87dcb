"""Reference definitions of the Cg standard library for the differential tests.

Each rule computes a function from the Cg Reference Manual (or cgc's expansion, where the
manual leaves the formula open: ``round``, ``fmod``, ``lit``) over ``Val``s.  ``evaluate``
runs a rule twice: with rounding on, to find the lanes where the implementation's own
roundings may cross a discontinuity (``floor(x + 0.5)`` at a half, ``frac(|x/y|)`` at an
integer, the sign of a dot product in ``faceforward``); then as pure propagation of the
arguments' bounds, to which it adds the intrinsics table's own tolerance
(``cgpy.stdlib.table.allowed_error``) for the function's float32 evaluation.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import cgdiff_bounds as B
import numpy as np
from cgdiff_bounds import INF, Val
from cgdiff_types import Ty

Rule = Callable[..., Val]


def _last(x: Val, i: int) -> Val:
    return x[(Ellipsis, i)]


def _stack(parts: list[Val], axis: int = -1) -> Val:
    """Components into a vector; a component that is a sum keeps its mass and term count."""
    sums = any(p.mass is not None for p in parts)
    return Val(
        np.stack([p.v for p in parts], axis),
        np.stack([p.e for p in parts], axis),
        np.stack([p.sum_mass() for p in parts], axis) if sums else None,
        np.stack([p.sum_terms() for p in parts], axis) if sums else None,
    )


def _dot(a: Val, b: Val, vector: bool) -> Val:
    if not vector:
        return B.mul(a, b)
    return B.total([B.mul(_last(a, i), _last(b, i)) for i in range(a.shape[-1])])


def _norm_e(x: Val, vector: bool) -> np.ndarray:
    """The 2-norm of a vector's error bounds (per lane)."""
    return np.sqrt((x.e * x.e).sum(axis=-1)) if vector else x.e


def _lane(x: np.ndarray, vector: bool) -> np.ndarray:
    return x[..., None] if vector else x


def _lipschitz(f: Callable[[np.ndarray], np.ndarray], x: Val, k: float, limit: float) -> Val:
    v = f(x.v)
    return Val(v, np.where(np.abs(x.v) > limit, INF, np.minimum(k * x.e, 2.0)))


def _tan(x: Val) -> Val:
    with np.errstate(all="ignore"):
        pole_lo = np.floor((x.v - x.e - math.pi / 2) / math.pi)
        pole_hi = np.floor((x.v + x.e - math.pi / 2) / math.pi)
        r = B.smooth(np.tan, x)
        return Val(r.v, np.where(pole_lo != pole_hi, INF, r.e))


def _sign(x: Val) -> Val:
    v = np.sign(x.v)
    amb = (x.e > 0) & (np.abs(x.v) <= x.e)
    return Val(v, np.where(amb, INF, 0.0))


def _frac(x: Val) -> Val:
    return B.sub(x, B.step_fn(np.floor, x))


def _round(x: Val) -> Val:
    return B.step_fn(np.floor, B.add(x, B.const(0.5, x)))


def _step(a: Val, x: Val) -> Val:
    c = B.compare(">=", x, a)
    return Val(c.v.astype(np.float64), c.e)


def _saturate(x: Val) -> Val:
    return B.fmin(B.fmax(x, B.const(0.0, x)), B.const(1.0, x))


def _clamp(x: Val, a: Val, b: Val) -> Val:
    x, a, b = _match(x, a, b)
    return B.fmax(a, B.fmin(b, x))


def _match(*xs: Val) -> list[Val]:
    """Smear scalar-per-lane arguments (lerp's and clamp's ``T``) against vectors."""
    nd = max(x.v.ndim for x in xs)
    out = []
    for x in xs:
        while x.v.ndim < nd:
            x = Val(x.v[..., None], x.e[..., None])
        out.append(x)
    return B.bc(*out)


def _smoothstep(a: Val, b: Val, x: Val) -> Val:
    t = _saturate(B.div(B.sub(x, a), B.sub(b, a)))
    three_minus = B.sub(B.const(3.0, t), B.mul(B.const(2.0, t), t))
    return B.mul(B.mul(t, t), three_minus)


def _lerp(a: Val, b: Val, w: Val) -> Val:
    a, b, w = _match(a, b, w)
    return B.add(a, B.mul(w, B.sub(b, a)))


def _fmod(x: Val, y: Val) -> Val:
    """cgc: ``c = frac(|x / y|) · |y|``, negated where ``x < 0``."""
    c = B.mul(_frac(B.abs_(B.div(x, y))), B.abs_(y))
    return B.where(B.compare("<", x, B.const(0.0, x)), B.neg(c), c)


def _ldexp(x: Val, n: Val) -> Val:
    """x · exp2(trunc(n)): the power of two itself must be a float32 (2^128 is inf; below
    2^-126 it is a denormal that GPUs flush to 0, an error of p itself)."""
    k = B.step_fn(np.trunc, n)
    with np.errstate(all="ignore"):
        p = np.exp2(k.v)
    e = np.where(p > B.FMAX, INF, np.where(p < B.TINY, np.maximum(k.e, p), k.e))
    return B.mul(x, Val(p, e))


def _pow(x: Val, y: Val) -> Val:
    return B.pow_(x, y)


#: exp(x) overflows float32 beyond this; sinh and cosh are (e^x ∓ e^-x)/2 on GPUs
EXP_LIMIT = math.log(B.FMAX)


def _exp_like(
    f: Callable[[np.ndarray], np.ndarray], critical: tuple[float, ...] = (), limit: float = INF
) -> Rule:
    return lambda x: B.smooth(f, x, -limit, limit, critical=critical)


def _isx(kind: str) -> Rule:
    def rule(x: Val) -> Val:
        decided = np.isfinite(x.e) & (np.abs(x.v) + x.e <= B.FMAX)
        v = np.full(x.shape, kind == "isfinite")
        return Val(v, np.where(decided, 0.0, INF))

    return rule


def _squares_fit(x: Val, vector: bool) -> np.ndarray:
    """GPUs evaluate length and normalize through dot(v, v) (a scalar's length too: sqrt(x·x)):
    lanes where that sum of squares overflows float32 or sinks toward its denormals (flushed)
    are left out."""
    with np.errstate(all="ignore"):
        hi = (np.abs(x.v) + x.e) ** 2
        lo = np.maximum(np.abs(x.v) - x.e, 0.0) ** 2
        if vector:
            hi, lo = hi.sum(axis=-1), lo.sum(axis=-1)
    return (hi * (1 + 2.0**-20) < B.FMAX) & ((lo > 2.0**-100) | (hi == 0))


def _length(x: Val, vector: bool) -> Val:
    with np.errstate(all="ignore"):
        v = np.sqrt((x.v * x.v).sum(axis=-1)) if vector else np.abs(x.v)
    return Val(v, np.where(_squares_fit(x, vector), _norm_e(x, vector), INF))


def _normalize(x: Val, vector: bool) -> Val:
    if not vector:  # cgc's x * rsqrt(x * x): the sign, undefined at 0
        s = _sign(x)
        return Val(s.v, np.where(_squares_fit(x, False), s.e, INF))
    n = _length(x, True)
    with np.errstate(all="ignore"):
        v = x.v / n.v[..., None]
        e = 2 * n.e / (n.v - 2 * n.e)
    e = np.where((n.e == 0), 0.0, np.where(n.v <= 2 * n.e, INF, e))
    e = np.where(_squares_fit(x, True), e, INF)
    return Val(v, np.broadcast_to(e[..., None], v.shape))


def _distance(a: Val, b: Val, vector: bool) -> Val:
    with np.errstate(all="ignore"):
        d = a.v - b.v
        v = np.sqrt((d * d).sum(axis=-1)) if vector else np.abs(d)
    e = _norm_e(a, vector) + _norm_e(b, vector)
    diff = Val(d, np.broadcast_to(a.e, d.shape) + b.e)
    return Val(v, np.where(_squares_fit(diff, vector), e, INF))


def _cross(a: Val, b: Val) -> Val:
    def comp(i: int, j: int) -> Val:
        return B.sub(B.mul(_last(a, i), _last(b, j)), B.mul(_last(a, j), _last(b, i)))

    return _stack([comp(1, 2), comp(2, 0), comp(0, 1)])


def _reflect(i: Val, n: Val, vector: bool) -> Val:
    d = _dot(n, i, vector)
    two_d = B.mul(B.const(2.0, d), d)
    if vector:
        two_d = Val(two_d.v[..., None], two_d.e[..., None])
    return B.sub(i, B.mul(two_d, n))


def _refract(i: Val, n: Val, eta: Val, vector: bool) -> Val:
    """GLSL/Cg: k = 1 - eta²(1 - (n·i)²); 0 where k < 0, else eta·i - (eta(n·i) + √k)·n."""
    d = _dot(n, i, vector)
    one = B.const(1.0, d)
    k = B.sub(one, B.mul(B.mul(eta, eta), B.sub(one, B.mul(d, d))))
    with np.errstate(all="ignore"):
        root = B.smooth(np.sqrt, Val(np.maximum(k.v, 0.0), k.e), 0.0)
    coef = B.add(B.mul(eta, d), root)
    if vector:
        coef, eta_v, kk = (Val(x.v[..., None], x.e[..., None]) for x in (coef, eta, k))
    else:
        eta_v, kk = eta, k
    t = B.sub(B.mul(eta_v, i), B.mul(coef, n))
    total = B.compare("<", kk, B.const(0.0, kk))
    zero = Val(np.zeros(t.shape), 0.0)
    return B.where(total, zero, t)


def _faceforward(n: Val, i: Val, ng: Val, vector: bool) -> Val:
    d = _dot(ng, i, vector)
    c = B.compare("<", d, B.const(0.0, d))
    if vector:
        c = Val(c.v[..., None], c.e[..., None])
    return B.where(c, n, B.neg(n))


def _lit(ndl: Val, ndh: Val, m: Val) -> Val:
    """cgc: (1, max(0, N·L), N·L > 0 ? pow(max(0, N·H), m) : 0, 1)."""
    zero = B.const(0.0, ndl)
    spec = B.where(B.compare(">", ndl, zero), B.pow_(B.fmax(ndh, zero), m), zero)
    one = B.const(1.0, ndl)
    return _stack([one, B.fmax(zero, ndl), spec, one])


# ----------------------------------------------------------------------------- matrices


def _mul_mv(m: Val, v: Val) -> Val:
    prods = B.mul(m, Val(v.v[:, None, :], v.e[:, None, :]))
    return B.total([prods[:, :, j] for j in range(m.shape[2])])


def _mul_vm(v: Val, m: Val) -> Val:
    prods = B.mul(Val(v.v[:, :, None], v.e[:, :, None]), m)
    return B.total([prods[:, i, :] for i in range(m.shape[1])])


def _mul_mm(a: Val, b: Val) -> Val:
    prods = B.mul(Val(a.v[:, :, :, None], a.e[:, :, :, None]), Val(b.v[:, None], b.e[:, None]))
    return B.total([prods[:, :, k, :] for k in range(a.shape[2])])


def _transpose(m: Val) -> Val:
    return Val(np.swapaxes(m.v, 1, 2), np.swapaxes(m.e, 1, 2))


def _det(m: Val) -> Val:
    n = m.shape[1]
    if n == 1:
        return m[:, 0, 0]
    if n == 2:
        return B.sub(B.mul(m[:, 0, 0], m[:, 1, 1]), B.mul(m[:, 0, 1], m[:, 1, 0]))
    terms = []
    for j in range(n):
        keep = [c for c in range(n) if c != j]
        minor = Val(m.v[:, 1:][:, :, keep], m.e[:, 1:][:, :, keep])
        t = B.mul(m[:, 0, j], _det(minor))
        terms.append(t if j % 2 == 0 else B.neg(t))
    return B.total(terms)


def _inverse(m: Val) -> Val:
    """|δ(A⁻¹)| ≤ |A⁻¹| E |A⁻¹| / (1 - ρ), ρ = ‖ |A⁻¹| E ‖∞ < 1 (E: A's bounds).  The
    cofactors are products of n - 1 entries and det of n: left out where those overflow."""
    n = m.shape[1]
    with np.errstate(all="ignore"):
        big = (np.abs(m.v) + m.e).max(axis=(1, 2)) ** n * math.factorial(n) > B.FMAX
        det = np.linalg.det(m.v)
        ok = np.abs(det) > 1e-30
        safe = np.where(ok[:, None, None], m.v, np.eye(m.shape[1]))
        inv = np.linalg.inv(safe)
        ai = np.abs(inv)
        ae = ai @ m.e
        rho = ae.sum(axis=2).max(axis=1)
        e = (ae @ ai) / (1 - rho)[:, None, None]
        bad = ~ok | (rho >= 0.5) | ~np.isfinite(e).all(axis=(1, 2)) | big
    return Val(inv, np.where(bad[:, None, None], INF, e))


# ----------------------------------------------------------------------------- bit casts


def _float_bits(canonical_nan: bool) -> Rule:
    def rule(x: Val) -> Val:
        f = x.v.astype(np.float32)
        bits = f.view(np.int32).astype(np.int64)
        if canonical_nan:
            bits = np.where(np.isnan(f), 0x7FC00000, bits)
        return Val(bits, np.where(x.e == 0, 0.0, INF))

    return rule


def _int_bits_to_float(i: Val) -> Val:
    f = i.v.astype(np.int32).view(np.float32).astype(np.float64)
    normal = np.isfinite(f) & ((np.abs(f) >= B.TINY) | (f == 0))
    return Val(np.where(normal, f, 0.0), np.where(normal & (i.e == 0), 0.0, INF))


def _modf(x: Val) -> tuple[Val, Val]:
    ip = B.step_fn(np.trunc, x)
    return Val(x.v - ip.v, np.where(np.isinf(ip.e), INF, x.e)), ip


def _frexp(x: Val) -> tuple[Val, Val]:
    m, k = np.frexp(x.v)
    _, k_lo = np.frexp(x.v - x.e)
    _, k_hi = np.frexp(x.v + x.e)
    amb = (k_lo != k_hi) | (np.abs(x.v) <= x.e) & (x.e > 0)
    e_m = np.where(amb, INF, x.e * np.exp2(-k.astype(np.float64)))
    return Val(m, e_m), Val(k.astype(np.int64), np.where(amb, INF, 0.0))


def _sincos(x: Val) -> tuple[None, Val, Val]:
    return None, _lipschitz(np.sin, x, 1.0, 100.0), _lipschitz(np.cos, x, 1.0, 100.0)


# ----------------------------------------------------------------------------- the table

UNARY: dict[str, Rule] = {
    "abs": B.abs_,
    "acos": lambda x: B.smooth(np.arccos, x, -1.0, 1.0),
    "asin": lambda x: B.smooth(np.arcsin, x, -1.0, 1.0),
    "atan": lambda x: B.smooth(np.arctan, x),
    "ceil": lambda x: B.step_fn(np.ceil, x),
    "floor": lambda x: B.step_fn(np.floor, x),
    "trunc": lambda x: B.step_fn(np.trunc, x),
    "round": _round,
    "frac": _frac,
    "saturate": _saturate,
    "sign": _sign,
    "degrees": lambda x: B.scale_by(x, 180.0 / math.pi),
    "radians": lambda x: B.scale_by(x, math.pi / 180.0),
    "sin": lambda x: _lipschitz(np.sin, x, 1.0, 100.0),
    "cos": lambda x: _lipschitz(np.cos, x, 1.0, 100.0),
    "tan": _tan,
    "sinh": _exp_like(np.sinh, limit=EXP_LIMIT),
    "cosh": _exp_like(np.cosh, (0.0,), limit=EXP_LIMIT),
    "tanh": _exp_like(np.tanh),
    "exp": _exp_like(np.exp),
    "exp2": _exp_like(np.exp2),
    "log": lambda x: B.smooth(np.log, x, 0.0, open_lo=True),
    "log2": lambda x: B.smooth(np.log2, x, 0.0, open_lo=True),
    "log10": lambda x: B.smooth(np.log10, x, 0.0, open_lo=True),
    "sqrt": lambda x: B.smooth(np.sqrt, x, 0.0),
    "rsqrt": lambda x: B.smooth(lambda t: 1.0 / np.sqrt(t), x, 0.0, open_lo=True),
    "isfinite": _isx("isfinite"),
    "isinf": _isx("isinf"),
    "isnan": _isx("isnan"),
    "noise": lambda x: Val(np.zeros(x.shape[:1]), 0.0),
    "floatToRawIntBits": _float_bits(False),
    "floatToIntBits": _float_bits(True),
    "intBitsToFloat": _int_bits_to_float,
}

ELEMENTWISE: dict[str, Rule] = {
    "atan2": B.atan2_,
    "max": B.fmax,
    "min": B.fmin,
    "step": _step,
    "fmod": _fmod,
    "ldexp": _ldexp,
    "pow": _pow,
    "clamp": _clamp,
    "lerp": _lerp,
    "smoothstep": _smoothstep,
}

#: rules that need to know whether their arguments are vectors (``vector`` keyword)
GEOMETRIC: dict[str, Rule] = {
    "dot": _dot,
    "length": _length,
    "normalize": _normalize,
    "distance": _distance,
    "reflect": _reflect,
    "refract": _refract,
    "faceforward": _faceforward,
}

OTHER: dict[str, Rule] = {
    "cross": _cross,
    "lit": _lit,
    "transpose": _transpose,
    "determinant": _det,
    "inverse": _inverse,
    "all": B.reduce_all,
    "any": B.reduce_any,
}

#: functions with out parameters: rule(inputs) → (result or None, out values...)
OUT_PARAMS: dict[str, Callable[..., tuple]] = {
    "modf": _modf,
    "frexp": _frexp,
    "sincos": _sincos,
}


def _rule(name: str, arg_tys: tuple[Ty, ...]) -> Rule:
    if name in UNARY:
        return UNARY[name]
    if name in ELEMENTWISE:
        return ELEMENTWISE[name]
    if name in GEOMETRIC:
        vector = arg_tys[0].is_vector
        return lambda *a: GEOMETRIC[name](*a, vector=vector)
    if name == "mul":
        a, b = arg_tys
        if a.is_matrix and b.is_matrix:
            return _mul_mm
        return _mul_mv if a.is_matrix else _mul_vm
    if name in OTHER:
        if name in ("all", "any") and arg_tys[0].is_scalar:
            return lambda x: x
        return OTHER[name]
    raise KeyError(f"no reference rule for {name}")


def _table_tolerance(name: str, args: list[Val], ref: np.ndarray) -> np.ndarray:
    from cgpy.stdlib.table import allowed_error

    if ref.dtype.kind != "f":
        return np.zeros(ref.shape)
    with np.errstate(all="ignore"):
        return allowed_error(name, tuple(a.v for a in args), ref) + _driver_error(name, args, ref)


def _driver_error(name: str, args: list[Val], ref: np.ndarray) -> np.ndarray | float:
    """What the GL driver under test loses beyond the table (``gpu_drivers.trig_error``:
    NVIDIA's sin/cos range reduction, and tan through it); 0 on llvmpipe."""
    import gpu_drivers

    return gpu_drivers.trig_error(B.driver(), name, args[0].v, ref)  # type: ignore[arg-type]


#: intrinsics that are sums: their terms may be reassociated with an enclosing sum, and the
#: table's error scale is the L1 mass of the terms GPUs add (lerp as mix: a(1-w) + bw)
SUMS = frozenset({"lerp", "dot", "mul", "cross", "determinant", "reflect"})


def _table_scale(name: str, args: list[Val], ref: np.ndarray) -> np.ndarray | None:
    from cgpy.stdlib.table import INTRINSICS

    scale = INTRINSICS[name].error_scale
    if scale is None or name not in SUMS:
        return None
    with np.errstate(all="ignore"):
        return np.broadcast_to(np.asarray(scale(tuple(a.v for a in args), ref), float), ref.shape)


def evaluate(name: str, args: list[Val], arg_tys: tuple[Ty, ...]) -> Val:
    """The reference result of an intrinsic call and its bound (see the module docstring)."""
    rule = _rule(name, arg_tys)
    with np.errstate(all="ignore"):
        rounded = rule(*args)
        with B.propagation_only():
            exact = rule(*args)
        # an unknown argument makes the result unknown (pow(1, y) is 1 for every real y,
        # but exp2(y · log2 1) is NaN for y = inf): per component where the shapes match
        for a in args:
            unknown = np.isinf(a.e)
            if unknown.shape != exact.v.shape:
                unknown = unknown.reshape(unknown.shape[0], -1).any(axis=1)
                unknown = unknown.reshape((-1,) + (1,) * (exact.v.ndim - 1))
            rounded = Val(rounded.v, np.where(unknown, INF, rounded.e), rounded.mass, rounded.terms)
        tol = _table_tolerance(name, args, exact.v)
        # the table's tolerance, or the defining formula's own float32 rounding bound
        e = np.where(np.isinf(rounded.e), INF, np.maximum(exact.e + tol, rounded.e))
        if exact.v.dtype.kind == "f":
            e = e + B.TINY  # a float32 evaluation cannot resolve below the smallest normal
            e = np.where(np.abs(exact.v) + e > B.FMAX, INF, e)
        mass = rounded.mass
        if mass is not None:
            scale = _table_scale(name, args, exact.v)
            mass = mass if scale is None else np.maximum(mass, scale)
    return Val(exact.v, e, mass, rounded.terms)


def evaluate_out(name: str, args: list[Val]) -> tuple[Val | None, ...]:
    """Functions with out parameters: (result or None, out values...), with the table's
    tolerance on each floating result."""
    with np.errstate(all="ignore"):
        parts = OUT_PARAMS[name](*args)
        unknown = np.isinf(args[0].e)  # e.g. frexp(NaN): unknown in, unknown out
        out: list[Val | None] = []
        for p in parts:
            if p is None:
                out.append(None)
                continue
            tol = _table_tolerance(name, args, p.v)
            out.append(Val(p.v, np.where(unknown, INF, p.e + tol)))
    return tuple(out)
