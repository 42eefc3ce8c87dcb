"""Values with error bounds: the reference arithmetic of the differential tests.

A ``Val`` holds, per lane and component, the exact result of a Cg expression (computed in
float64 from the float32 inputs) and ``e``, a bound on how far a float32 evaluation of the same
expression may lie from it.  ``e = 0`` means every conforming evaluation gives exactly ``v``;
``e = inf`` means the lane says nothing (a comparison too close to call, an input interval
straddling a discontinuity of ``floor``, an intermediate overflow): such lanes are not compared.

Every operation propagates its operands' bounds rigorously (interval reasoning over
``[v - e, v + e]``) and, while rounding is on, adds its own float32 rounding: ``ROUND_ULPS``
per operation, from the GLSL 4.50 spec's precision table (section 4.7.1: ``+ - *`` correctly
rounded, ``/`` 2.5 ULP), as relative units ``U = 2^-24`` of the result's magnitude, plus
float32's smallest normal for flushed denormals.  Intrinsics are evaluated with rounding off
(pure propagation, ``propagation_only()``) and get the tolerance of the intrinsics table added
by the caller.  See ``docs/tolerances.md``.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator, Sequence

import numpy as np

U = 2.0**-24
TINY = 2.0**-126
FMAX = float(np.finfo(np.float32).max)
INF = np.inf
#: per operation, the rounding allowed in units of U·|result| (GLSL 4.50 §4.7.1: half an ULP is
#: at most U·|x|; 2.5 ULP for division is at most 5·U·|x|)
ROUND_ULPS = {"add": 1.0, "mul": 1.0, "div": 5.0, "conv": 1.0}
#: float64 itself rounds: a relative slack far below float32's resolution
SLACK64 = 2.0**-44

_rounding = [True]

#: the GL driver under test (``tests/gpu_drivers.py``'s expectations), set by the
#: ``gl_runner`` fixture; None (NumPy-only runs) keeps llvmpipe's rules, the strictest
_driver: list = [None]


def set_driver(expectations: object) -> None:
    """Bound the GL side by what this driver was measured to do (and the spec allows)."""
    _driver[0] = expectations


def driver() -> object | None:
    return _driver[0]


@contextlib.contextmanager
def propagation_only() -> Iterator[None]:
    """Inside, operations propagate their operands' bounds but add no rounding of their own."""
    _rounding.append(False)
    try:
        yield
    finally:
        _rounding.pop()


def rounding() -> bool:
    return _rounding[-1]


class Val:
    """Exact value ``v`` (float64, int64 or bool array) and error bound ``e`` (float64)."""

    __slots__ = ("v", "e", "mass", "terms")

    def __init__(
        self,
        v: np.ndarray,
        e: np.ndarray | float | None = None,
        mass: np.ndarray | None = None,
        terms: np.ndarray | None = None,
    ):
        self.v = np.asarray(v)
        if e is None:
            e = np.zeros(self.v.shape)
        self.e = np.broadcast_to(np.asarray(e, np.float64), self.v.shape).copy()
        self.e[np.isnan(self.e)] = INF
        bad = ~np.isfinite(self.v) if self.v.dtype.kind == "f" else None
        if bad is not None and bad.any():
            self.e[bad] = INF
        #: for a sum: Σ|terms| and the number of terms (a compiler may reassociate it with
        #: the sum it is a term of); None for anything else
        self.mass = mass
        self.terms = terms

    def sum_mass(self) -> np.ndarray:
        return np.abs(self.v) + self.e if self.mass is None else self.mass

    def sum_terms(self) -> np.ndarray:
        return np.ones(self.v.shape) if self.terms is None else self.terms

    @property
    def shape(self) -> tuple[int, ...]:
        return self.v.shape

    def __getitem__(self, idx: object) -> Val:
        mass = None if self.mass is None else self.mass[idx]
        terms = None if self.terms is None else self.terms[idx]
        return Val(self.v[idx], self.e[idx], mass, terms)

    def __repr__(self) -> str:
        return f"Val(v={self.v!r}, e={self.e!r})"


def lanes_of(v: Val) -> int:
    return v.v.shape[0]


def exact(v: np.ndarray) -> Val:
    return Val(v, 0.0)


def _mag(v: np.ndarray, e: np.ndarray) -> np.ndarray:
    return np.abs(v) + e


def _finish(v: np.ndarray, e: np.ndarray, exact_inputs: np.ndarray, op: str) -> Val:
    """Add the operation's own rounding (if on) and rule out float32 overflow."""
    with np.errstate(all="ignore"):
        if rounding():
            mag = _mag(v, e)
            own = ROUND_ULPS[op] * U * mag + TINY
            representable = (v.astype(np.float32).astype(np.float64) == v) & (
                (np.abs(v) >= TINY) | (v == 0)
            )
            if op == "div" and not getattr(driver(), "exact_representable_quotients", True):
                # a·rcp(b): x/x is 1 − 2^-24 on NVIDIA (GLSL allows 2.5 ULP even then)
                representable = np.zeros_like(representable)
            own = np.where(exact_inputs & representable, 0.0, own)
            e = e + own
        e = np.where(_mag(v, e) * (1 + 4 * U) > FMAX, INF, e)
    return Val(v, e)


def _exact_in(*xs: Val) -> np.ndarray:
    out = np.ones(np.broadcast_shapes(*(x.shape for x in xs)), bool)
    for x in xs:
        out &= x.e == 0
    return out


def bc(*xs: Val) -> list[Val]:
    """Broadcast operands against each other (a scalar's lanes against a vector's)."""
    shape = np.broadcast_shapes(*(x.shape for x in xs))
    return [
        x
        if x.shape == shape
        else Val(
            np.broadcast_to(x.v, shape),
            np.broadcast_to(x.e, shape),
            None if x.mass is None else np.broadcast_to(x.mass, shape),
            None if x.terms is None else np.broadcast_to(x.terms, shape),
        )
        for x in xs
    ]


# ----------------------------------------------------------------------------- float arithmetic


def add(a: Val, b: Val) -> Val:
    return total([a, b])


def sub(a: Val, b: Val) -> Val:
    return add(a, neg(b))


def neg(a: Val) -> Val:
    return Val(-a.v, a.e, a.mass, a.terms)


def mul(a: Val, b: Val) -> Val:
    a, b = bc(a, b)
    with np.errstate(all="ignore"):
        e = np.abs(a.v) * b.e + np.abs(b.v) * a.e + a.e * b.e
        zero_a = (a.e == 0) & (a.v == 0) & np.isfinite(b.e)
        zero_b = (b.e == 0) & (b.v == 0) & np.isfinite(a.e)
        e = np.where(zero_a | zero_b, 0.0, e)
        return _finish(a.v * b.v, e, _exact_in(a, b), "mul")


def div(a: Val, b: Val) -> Val:
    a, b = bc(a, b)
    with np.errstate(all="ignore"):
        bb = np.abs(b.v)
        v = a.v / b.v
        e = (np.abs(a.v) * b.e + bb * a.e) / (bb * (bb - b.e))
        e = np.where(bb <= b.e, INF, e)
        e = np.where((a.e == 0) & (a.v == 0) & (bb > b.e), 0.0, e)
        # GPUs divide as a · rcp(b): beyond 2^126, rcp(b) is a denormal they may flush to 0
        e = np.where(bb + b.e >= 2.0**126, e + np.abs(v), e)
        return _finish(v, e, _exact_in(a, b), "div")


def abs_(a: Val) -> Val:
    return Val(np.abs(a.v), a.e)


def fmin(a: Val, b: Val) -> Val:
    a, b = bc(a, b)
    return Val(np.minimum(a.v, b.v), np.maximum(a.e, b.e))


def fmax(a: Val, b: Val) -> Val:
    a, b = bc(a, b)
    return Val(np.maximum(a.v, b.v), np.maximum(a.e, b.e))


def _low_bit_exponent(t: np.ndarray) -> np.ndarray:
    """The exponent of the lowest set bit of each (float64) value; a large number for 0."""
    m, ex = np.frexp(t)
    mant = np.abs(m * 2.0**53).astype(np.int64)
    low = mant & -mant
    tz = np.log2(np.where(low == 0, 1, low)).astype(np.int64)
    return np.where(t == 0, 1 << 20, ex - 53 + tz)


def total(xs: Sequence[Val]) -> Val:
    """A sum of terms, bounded for *any* order of the additions: compilers reassociate
    (Mesa's NIR does, without ``precise``), also with the sums inside a term (a lowered
    ``determinant``), so n terms of L1 mass M get (n - 1)·U·M of rounding, and one U·M more
    for a factored product (NIR rewrites a·b + a·c as a·(b + c)).  The sum is exact
    when every term is, and all are multiples of one power of two 2^k with Σ|terms| <
    2^(24+k): then every partial sum, in any order, is a float32."""
    if len(xs) == 1:
        return xs[0]
    xs = bc(*xs)
    with np.errstate(all="ignore"):
        v = np.sum([x.v for x in xs], axis=0)
        prop = np.sum([x.e for x in xs], axis=0)
        mass = np.sum([np.broadcast_to(x.sum_mass(), v.shape) for x in xs], axis=0)
        terms = np.sum([np.broadcast_to(x.sum_terms(), v.shape) for x in xs], axis=0)
        if not rounding():
            out = _finish(v, prop, np.zeros(v.shape, bool), "add")
            return Val(out.v, out.e, mass, terms)
        # n - 1 additions, plus one rounding for a product the compiler may factor out of two
        # terms (a·b + a·c → a·(b + c): the inner sum's rounding, scaled by |a|, is ≤ U·M)
        own = terms * ROUND_ULPS["add"] * U * mass + TINY
        k = np.min([_low_bit_exponent(x.v) for x in xs], axis=0)
        exact_in = np.all([x.e == 0 for x in xs], axis=0)
        exact_sum = exact_in & (mass < np.exp2(np.minimum(24 + k, 1000).astype(np.float64)))
        e = prop + np.where(exact_sum, 0.0, own)
        e = np.where(_mag(v, e) * (1 + 4 * U) > FMAX, INF, e)
        return Val(v, e, mass, terms)


def const(value: float, like: Val | None = None) -> Val:
    v = np.asarray(float(value)) if like is None else np.full(like.shape, float(value))
    return Val(v, 0.0)


# ----------------------------------------------------------------------------- functions


def step_fn(f: Callable[[np.ndarray], np.ndarray], x: Val) -> Val:
    """A piecewise-constant function (floor, ceil, trunc): exact, or unknown where the input's
    interval reaches another piece."""
    with np.errstate(all="ignore"):
        lo, hi = f(x.v - x.e), f(x.v + x.e)
        v = f(x.v)
        return Val(v, np.where((lo != hi) | ~np.isfinite(v), INF, 0.0))


def smooth(
    f: Callable[[np.ndarray], np.ndarray],
    x: Val,
    lo: float = -INF,
    hi: float = INF,
    *,
    open_lo: bool = False,
    critical: Sequence[float] = (),
) -> Val:
    """A function monotone between its ``critical`` points, on the domain [lo, hi] (open at lo
    with ``open_lo``): the exact bound is the largest deviation at the interval's ends and at
    the critical points inside it.  Lanes whose interval leaves the domain are unknown."""
    with np.errstate(all="ignore"):
        v = f(x.v)
        a, b = x.v - x.e, x.v + x.e
        dev = np.maximum(np.abs(f(a) - v), np.abs(f(b) - v))
        for c in critical:
            inside = (a < c) & (c < b)
            dev = np.where(inside, np.maximum(dev, np.abs(f(np.asarray(c)) - v)), dev)
        dev = np.where(x.e == 0, 0.0, dev)
        out_lo = (a <= lo) if open_lo else (a < lo)
        bad = out_lo | (b > hi) | ~np.isfinite(v) | ~np.isfinite(dev)
        return Val(v, np.where(bad, INF, dev))


def scale_by(x: Val, c: float) -> Val:
    """``x · c`` for a constant ``c`` (degrees, radians): one rounding."""
    return mul(x, const(c, x))


def pow_(x: Val, y: Val) -> Val:
    """x^y for x > 0 (x >= 0 where y > 0: pow(0, y) = 0): monotone in each argument, so the
    box's corners bound it."""
    x, y = bc(x, y)
    with np.errstate(all="ignore"):
        v = np.power(x.v, y.v)
        y_pos = y.v - y.e > 0
        x_lo = np.where(y_pos, np.maximum(x.v - x.e, 0.0), x.v - x.e)
        dev = np.zeros(v.shape)
        for xs in (x_lo, x.v + x.e):
            for ys in (y.v - y.e, y.v + y.e):
                dev = np.maximum(dev, np.abs(np.power(xs, ys) - v))
        dev = np.where((x.e == 0) & (y.e == 0), 0.0, dev)
        bad = ((x.v - x.e <= 0) & ~y_pos) | (x.v - x.e < 0) & (x.e == 0)
        bad |= ~np.isfinite(v) | ~np.isfinite(dev)
        return Val(v, np.where(bad, INF, dev))


def atan2_(y: Val, x: Val) -> Val:
    """atan2: partial derivatives x/r², -y/r² bounded over the box; unknown near the origin
    and where the box touches the branch cut (x < 0, y = 0)."""
    y, x = bc(y, x)
    with np.errstate(all="ignore"):
        v = np.arctan2(y.v, x.v)
        reach = x.e + y.e
        r = np.hypot(x.v, y.v)
        rmin = r - reach
        dev = (np.abs(x.v) * y.e + np.abs(y.v) * x.e + 2 * reach * reach) / (rmin * rmin)
        dev = np.where(reach == 0, 0.0, dev)
        cut = (x.v - x.e < 0) & (np.abs(y.v) <= y.e)
        bad = (rmin <= 0) | cut | ~np.isfinite(dev) | (r < 1e-30)
        return Val(v, np.where(bad, INF, dev))


def where(c: Val, a: Val, b: Val) -> Val:
    """``c ? a : b`` per component; unknown where ``c`` is."""
    c, a, b = bc(c, a, b)
    v = np.where(c.v, a.v, b.v)
    e = np.where(c.v, a.e, b.e)
    return Val(v, np.where(c.e > 0, INF, e))


# ----------------------------------------------------------------------------- comparisons, bools


def compare(op: str, a: Val, b: Val) -> Val:
    a, b = bc(a, b)
    fn = {
        "<": np.less,
        "<=": np.less_equal,
        ">": np.greater,
        ">=": np.greater_equal,
        "==": np.equal,
        "!=": np.not_equal,
    }[op]
    with np.errstate(all="ignore"):
        v = fn(a.v, b.v)
        tol = a.e + b.e
        d = np.abs(a.v.astype(np.float64) - b.v.astype(np.float64))
        amb = ((tol > 0) & ~(d > tol)) | np.isnan(d)
    return Val(v, np.where(amb, INF, 0.0))


def known(x: Val) -> np.ndarray:
    return x.e == 0


def and_(a: Val, b: Val) -> Val:
    a, b = bc(a, b)
    v = a.v & b.v
    sure = (known(a) & ~a.v) | (known(b) & ~b.v) | (known(a) & known(b))
    return Val(v, np.where(sure, 0.0, INF))


def or_(a: Val, b: Val) -> Val:
    a, b = bc(a, b)
    v = a.v | b.v
    sure = (known(a) & a.v) | (known(b) & b.v) | (known(a) & known(b))
    return Val(v, np.where(sure, 0.0, INF))


def not_(a: Val) -> Val:
    return Val(~a.v, a.e)


def reduce_all(a: Val) -> Val:
    """``all(b)`` over the last axis: false as soon as a known component is false."""
    v = a.v.all(axis=-1)
    sure = (known(a) & ~a.v).any(axis=-1) | known(a).all(axis=-1)
    return Val(v, np.where(sure, 0.0, INF))


def reduce_any(a: Val) -> Val:
    v = a.v.any(axis=-1)
    sure = (known(a) & a.v).any(axis=-1) | known(a).all(axis=-1)
    return Val(v, np.where(sure, 0.0, INF))


# ----------------------------------------------------------------------------- integers


INT_LIMIT = 2.0**31


def _int_result(v: np.ndarray, e: np.ndarray) -> Val:
    v = np.asarray(v, np.int64)
    return Val(v, np.where(np.abs(v) >= INT_LIMIT, INF, e))


def iadd(a: Val, b: Val) -> Val:
    a, b = bc(a, b)
    return _int_result(a.v + b.v, np.maximum(a.e, b.e))


def isub(a: Val, b: Val) -> Val:
    a, b = bc(a, b)
    return _int_result(a.v - b.v, np.maximum(a.e, b.e))


def imul(a: Val, b: Val) -> Val:
    a, b = bc(a, b)
    return _int_result(a.v * b.v, np.maximum(a.e, b.e))


def idiv(a: Val, b: Val) -> Val:
    """C division: truncates toward zero; unknown for a zero divisor."""
    a, b = bc(a, b)
    safe = np.where(b.v == 0, 1, b.v)
    q = np.trunc(a.v / safe).astype(np.int64)
    return _int_result(q, np.where(b.v == 0, INF, np.maximum(a.e, b.e)))


def imod(a: Val, b: Val) -> Val:
    """C remainder (the sign of the dividend); unknown for a zero divisor."""
    a, b = bc(a, b)
    safe = np.where(b.v == 0, 1, b.v)
    r = np.fmod(a.v, safe).astype(np.int64)
    return _int_result(r, np.where(b.v == 0, INF, np.maximum(a.e, b.e)))


def ineg(a: Val) -> Val:
    return _int_result(-a.v, a.e)


# ----------------------------------------------------------------------------- conversions


def to_float(a: Val) -> Val:
    """int or bool → float: exact below 2^24, one rounding above."""
    v = a.v.astype(np.float64)
    e = np.where(np.abs(v) > 2.0**24, np.maximum(a.e, U * np.abs(v)), a.e)
    return Val(v, e)


def to_int(a: Val) -> Val:
    """float → int truncates toward zero; bool → 0/1."""
    if a.v.dtype.kind == "b":
        return Val(a.v.astype(np.int64), a.e)
    if a.v.dtype.kind == "i":
        return a
    t = step_fn(np.trunc, a)
    with np.errstate(invalid="ignore"):
        ok = np.isfinite(t.v) & (np.abs(t.v) < INT_LIMIT)
    return Val(np.where(ok, t.v, 0).astype(np.int64), np.where(ok, t.e, INF))


def to_bool(a: Val) -> Val:
    if a.v.dtype.kind == "b":
        return a
    zero = Val(np.zeros(a.shape, a.v.dtype), 0.0)
    return compare("!=", a, zero)


def convert(a: Val, kind: str) -> Val:
    if kind in ("float", "half"):
        return a if a.v.dtype.kind == "f" else to_float(a)
    if kind == "int":
        return to_int(a)
    return to_bool(a)
