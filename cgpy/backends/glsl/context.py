"""What the GLSL expression and statement writers share while one program is emitted.

``ExprWriting`` is the part of the expression writer (``expr.ExprWriter``) that the modules
below it call back into (``intrinsics``), so that none of them imports the writer itself.
"""

from __future__ import annotations

from collections.abc import Callable

from cgpy.backends.glsl.helpers import GlslBackendError, Helpers
from cgpy.backends.glsl.names import Namer
from cgpy.backends.glsl.targets import DEFAULT, Target
from cgpy.backends.glsl.types import GlslTypes
from cgpy.core.dataclass import dataclass, field
from cgpy.core.diagnostics import CgError, error
from cgpy.core.source import Span
from cgpy.ir import nodes as N
from cgpy.ir.nodes import Access, Function, Stage, Variable
from cgpy.ir.types import StructType, Type

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Protocol
else:
    Protocol = object  # a protocol is a plain base class at run time

#: code of the error raised where a valid Cg program uses something the target cannot express
UNSUPPORTED = "E2901"


def unsupported(message: str, span: Span | None, target: Target | None = None) -> CgError:
    """E2901 at ``span``; with a target other than the default, the message names it."""
    if target is None or target is DEFAULT:
        return error(UNSUPPORTED, f"not supported by the GLSL backend: {message}", span)
    return error(
        UNSUPPORTED, f"not supported by target {target.name} ({target.title}): {message}", span
    )


@dataclass
class Context:
    stage: Stage
    namer: Namer
    types: GlslTypes
    helpers: Helpers
    #: the GLSL dialect being written
    target: Target = DEFAULT
    #: GLSL names of program-level variables (globals, uniform roots) by Variable id
    globals: dict[int, str] = field(default_factory=dict)
    #: GLSL names of the current function's locals and parameters
    locals: dict[int, str] = field(default_factory=dict)
    #: (uniform root id, path) → GLSL uniform, for roots read straight from their leaves
    uniform_leaves: dict[tuple[int, tuple[Access, ...]], str] = field(default_factory=dict)
    #: the root ids of ``uniform_leaves`` (``read_from_leaf`` fills both)
    uniform_roots: set[int] = field(default_factory=set)
    #: struct → {Cg field name: GLSL field name}
    fields: dict[StructType, dict[str, str]] = field(default_factory=dict)
    #: variables some expression writes (assignment, ++/--, out argument)
    written: set[int] = field(default_factory=set)
    #: GLSL names of user functions
    functions: dict[Function, str] = field(default_factory=dict)
    #: (variable id, access path) of samplers that depth-compare lookups read
    shadow: set[tuple[int, tuple[Access, ...]]] = field(default_factory=set)
    #: functions to emit just before the function being written (call wrappers)
    pending: list[str] = field(default_factory=list)
    #: ``#extension``s the output needs (in the order first needed)
    extensions: dict[str, None] = field(default_factory=dict)
    #: ``intrinsics.is_pure``'s answers by node id (the node is kept so that its id stays its):
    #: a nested ``?:`` or sum asks again of every subtree, which is quadratic unremembered
    pure: dict[int, tuple[object, bool]] = field(default_factory=dict)
    #: ``intrinsics.probe_args``'s texts by (call node id, stand-in): the scan, the call and
    #: its helper each spell a call with stand-ins (the node kept, as in ``pure``)
    probes: dict[tuple[int, str], tuple[object, list[str]]] = field(default_factory=dict)

    def var_name(self, var: Variable) -> str:
        name = self.locals.get(var.id) or self.globals.get(var.id)
        if name is None:
            raise GlslBackendError(f"variable {var.name!r} ({var.storage.value}) has no GLSL name")
        return name

    def function_name(self, fn: Function) -> str:
        name = self.functions.get(fn)
        if name is None:
            raise GlslBackendError(f"call of function {fn.name!r} that the program does not list")
        return name

    def field_name(self, struct: StructType, name: str) -> str:
        try:
            return self.fields[struct][name]
        except KeyError:
            raise GlslBackendError(f"struct {struct.name} has no field {name!r}") from None

    def uniform_leaf(self, var: Variable, path: tuple[Access, ...]) -> str | None:
        return self.uniform_leaves.get((var.id, path))

    def read_from_leaf(self, var: Variable, path: tuple[Access, ...], name: str) -> None:
        """``var``'s leaf at ``path`` is read straight from the GLSL uniform ``name``."""
        self.uniform_leaves[(var.id, path)] = name
        self.uniform_roots.add(var.id)


class ExprWriting(Protocol):
    """What ``intrinsics`` needs of the expression writer (``expr.ExprWriter`` provides it)."""

    ctx: Context
    types: GlslTypes
    helpers: Helpers

    def expr(self, e: N.Expr) -> str: ...

    def out_arg(self, e: N.Expr) -> str: ...

    def tag(self, t: Type) -> str: ...

    def needs_write_back(self, directions: list[N.Direction], args: list[N.Expr]) -> bool: ...

    def write_back_call(
        self,
        directions: list[N.Direction],
        types: list[Type],
        result: Type,
        args: list[N.Expr],
        spell: Callable[[list[str]], str],
    ) -> str: ...
