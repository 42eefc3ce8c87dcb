"""The records of the stdlib table: ``Intrinsic`` (one entry) and ``Overload`` (one signature).

``cgpy.stdlib.table`` fills ``INTRINSICS`` with ``Intrinsic`` entries and expands each entry's
signature patterns (``cgpy.stdlib.patterns``) to concrete ``Overload`` records, each bound to
its entry.  Sema puts the ``Overload`` it chose on the IR (``IntrinsicCall.overload``); a
backend reads everything it needs from that record (``overload.entry``: GLSL spelling, NumPy
implementation, tolerance, ``discards``) and never looks a function up by name again.
"""

from __future__ import annotations

from collections.abc import Callable

from cgpy.core.dataclass import dataclass, field
from cgpy.ir.nodes import IntrinsicCall, Stage
from cgpy.ir.types import Type

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Any

GlslSpelling = str | Callable[[list[str], "Overload"], str]
if TYPE_CHECKING:
    ErrorScale = Callable[..., Any]  # (args, ref) -> the magnitude errors are relative to
else:
    ErrorScale = Callable[..., object]  # the same at run time, without typing's Any

#: every stage (the name is from when there were two); geometry and tessellation programs
#: take what vertex programs take
BOTH = frozenset(Stage)
FRAGMENT = frozenset({Stage.FRAGMENT})
#: gp5's tessellation profiles (functions cgc's GLSL profiles lack)
TESSELLATION = frozenset({Stage.TESS_CONTROL, Stage.TESS_EVAL})


@dataclass(frozen=True)
class Intrinsic:
    """One function of the table, with each backend's implementation side by side."""

    name: str
    signatures: tuple[str, ...]
    #: a format string over the argument expressions (``"inversesqrt({0})"``), or a function of
    #: (argument strings, overload) → GLSL expression text
    glsl: GlslSpelling
    numpy: Callable[..., Any]
    #: GLSL helper functions a call needs, keyed by a name used once per program; called with
    #: (overload, argument texts): texel-offset helpers are specialised by the offset's text
    glsl_helpers: Callable[[Overload, list[str]], dict[str, str]] | None = None
    stages: frozenset[Stage] = BOTH
    #: allowed error in conformance tests: (relative ulps of float32, absolute)
    tolerance: tuple[float, float] = (4.0, 0.0)
    doc: str = ""
    #: (args, reference result) → the magnitude rounding errors are relative to (see the table)
    error_scale: ErrorScale | None = None
    #: a call may discard the fragment (``clip``): the NumPy backend then takes the lanes out
    #: of its masks after the call (the implementation calls ``ctx.discard_lanes``)
    discards: bool = False


@dataclass(frozen=True)
class Overload:
    """One concrete signature of an intrinsic, and (``intrinsic``) the entry it belongs to."""

    name: str
    params: tuple[Type, ...]
    result: Type
    out_params: frozenset[int] = frozenset()
    #: markers from the pattern (``shadow``: a depth-compare texture lookup)
    tags: frozenset[str] = field(default=frozenset(), compare=False)
    #: the table entry; the table binds every overload it hands out (a pattern expanded on its
    #: own, as the pattern tests do, has none)
    intrinsic: Intrinsic | None = field(default=None, compare=False, repr=False)

    @property
    def shadow(self) -> bool:
        return "shadow" in self.tags

    @property
    def entry(self) -> Intrinsic:
        """The table entry; a ``LookupError`` for an overload that belongs to none."""
        if self.intrinsic is None:
            raise LookupError(f"{self} belongs to no entry of the stdlib table")
        return self.intrinsic

    def __str__(self) -> str:
        params = ", ".join(
            ("out " if i in self.out_params else "") + p.cg_name for i, p in enumerate(self.params)
        )
        return f"{self.result.cg_name} {self.name}({params})"


def overload_of(call: IntrinsicCall) -> Overload:
    """The record sema put on ``call`` (the IR types it only as ``ir.nodes.IntrinsicOverload``)."""
    ov = call.overload
    if not isinstance(ov, Overload):
        raise TypeError(f"{call.name}: the IR's overload is a {type(ov).__name__}, no table record")
    return ov
