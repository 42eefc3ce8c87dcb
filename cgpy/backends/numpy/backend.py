"""The NumPy backend: Cg's typed IR as readable Python source over NumPy lane arrays.

``emit(program)`` gives the source (``cgpy compile FILE --target numpy`` prints it);
``load(program)`` compiles it into a ``NumpyProgram`` whose ``run_vertex`` / ``run_fragment``
run the program on every vertex or fragment at once, diverging per lane under execution masks
as a GPU does.  The code generator is ``numpy_emit`` (statements and control flow),
``numpy_expr`` (expressions, l-values) and ``numpy_values`` (types as lane values); the helpers
the source calls are ``numpy_runtime``; the interface binding is ``numpy_program``.

Precision (``load(..., precision=...)``): ``"float32"`` (default, as the GPU), ``"float64"``,
``"float16"`` (every floating value in half precision) or ``"half"`` (``half``/``fixed``-typed
values in float16, ``float`` in float32: Cg's declared precisions honoured).

Check mode (``load(..., check=True)``) records per lane the first floating-point operation that
produced a NaN or an infinity (its IR span, i.e. the Cg source line): outputs gain
``"nonfinite_site"`` indexing ``NumpyProgram.sites``.  With ``check=False`` the source has no
such calls at all.
"""

from __future__ import annotations

from cgpy.backends.numpy.emit import ModuleEmitter
from cgpy.backends.numpy.program import NumpyProgram
from cgpy.backends.numpy.runtime import PRECISIONS, LaneContext
from cgpy.core.diagnostics import error
from cgpy.core.source import SourceRegistry
from cgpy.core.stack import run_deep
from cgpy.ir.nodes import Program, Stage

__all__ = ["emit", "load", "NumpyProgram", "LaneContext", "PRECISIONS"]


def emit(program: Program, *, check: bool = False, sources: SourceRegistry | None = None) -> str:
    """The Python source of ``program`` for the NumPy backend.  With ``sources`` (the
    compilation's ``SourceRegistry``) comments quote each statement's Cg line; without, only
    files on disk are quoted."""
    return ModuleEmitter(program, check=check, sources=sources).emit().source


def load(
    program: Program,
    precision: str = "float32",
    *,
    check: bool = False,
    strict: bool = False,
    max_loop_iterations: int = 1 << 16,
    sources: SourceRegistry | None = None,
    trace: bool = False,
) -> NumpyProgram:
    """Compile ``program`` to a runnable ``NumpyProgram``.

    ``strict`` verifies every intrinsic result's dtype and shape against the IR (for tests of
    the intrinsics table); ``max_loop_iterations`` bounds every loop (error E3301 beyond).
    ``trace`` emits the tracing mode (``cgpy.backends.numpy.trace``): run it with a ``Tracer``.
    """
    if program.stage in (Stage.TESS_CONTROL, Stage.TESS_EVAL):
        raise error(
            "E2106",
            f"the NumPy backend runs no tessellation programs ('{program.entry.name}' is a "
            f"{program.stage.value} program); draw it with --backend gpu",
            program.entry.span,
        )
    emitter = ModuleEmitter(program, check=check, strict=strict, sources=sources, trace=trace)
    emitted = run_deep(emitter.emit)  # the emitter recurses once per nesting level
    return NumpyProgram(
        program,
        emitted,
        precision=precision,
        check=check,
        max_loop_iterations=max_loop_iterations,
    )
