"""Running a case on both backends and comparing them with the reference.

``GlVertexRunner`` runs the GLSL backend's program on llvmpipe and captures the outputs with
transform feedback (every varying is a ``vec4`` named ``cg_<BINDING>``; matrices upload as
their row-major float32 bytes, the GLSL backend's storage contract).  ``run_numpy`` runs the
NumPy backend on the same inputs.  ``check_case`` compiles, runs both, evaluates the
reference and returns a ``CaseResult`` whose ``failures`` say which side disagrees.
"""

from __future__ import annotations

import os
from collections import Counter
from dataclasses import dataclass, field

import numpy as np
from cgdiff_ast import Case, features, program_text
from cgdiff_bounds import SLACK64, Val
from cgdiff_data import attribute_arrays, input_values, reference_env, uniform_values
from cgdiff_eval import reference
from cgdiff_types import Ty
from hypothesis import HealthCheck, settings

import cgpy
from cgpy.backends.numpy import backend as numpy_backend
from cgpy.ir import nodes as ir
from cgpy.ir.types import ArrayType, ScalarKind, scalar_kind

#: ``CGPY_CONFORMANCE=long`` runs many more examples, not derandomized (see conftest.py)
LONG = os.environ.get("CGPY_CONFORMANCE", "") == "long"
#: every test's statistics, printed at the end of the session (conftest.py)
SESSION: dict[str, Stats] = {}


def hypothesis_settings(examples: int) -> settings:
    """CI: ``examples`` derandomized examples (reproducible, no example database); the long
    profile: 20 times as many, random, with the database so failures replay."""
    profile = settings.get_profile("cgpy-conformance-long" if LONG else "cgpy-conformance-ci")
    return settings(profile, max_examples=examples * (20 if LONG else 1))


settings.register_profile(
    "cgpy-conformance-ci",
    deadline=None,
    derandomize=True,
    database=None,
    print_blob=True,
    suppress_health_check=list(HealthCheck),
)
settings.register_profile(
    "cgpy-conformance-long",
    deadline=None,
    derandomize=False,
    print_blob=True,
    suppress_health_check=list(HealthCheck),
)


class GlVertexRunner:
    """Vertex programs on a moderngl context, outputs read back with transform feedback."""

    def __init__(self, ctx: object):
        import moderngl

        self.ctx = ctx
        self.moderngl = moderngl
        # Mesa refuses draws, even transform feedback, without a complete framebuffer
        self.fbo = ctx.simple_framebuffer((1, 1))  # type: ignore[attr-defined]

    def run(
        self,
        compiled: cgpy.CompiledProgram,
        attributes: dict[str, np.ndarray],
        uniforms: dict[str, np.ndarray],
        lanes: int,
    ) -> dict[str, np.ndarray]:
        ctx = self.ctx
        glsl, reflection = compiled.glsl_output()
        program = compiled.ir
        outs = [iv for iv in program.outputs() if iv.binding != "POSITION"]
        names = [reflection.name(iv) for iv in outs]
        prog = ctx.program(vertex_shader=glsl, varyings=names)  # type: ignore[attr-defined]
        objects: list[object] = [prog]
        try:
            for iv in program.uniforms():
                name = reflection.name(iv)
                if name in prog and iv.cg_name in uniforms:
                    prog[name].write(_uniform_bytes(iv, uniforms[iv.cg_name]))
            content = []
            for iv in program.inputs():
                rows = iv.type.rows if hasattr(iv.type, "rows") else 1
                location = reflection.location(iv)
                assert location is not None, iv.cg_name
                for r in range(rows):
                    slot = f"ATTR{location + r}"
                    name = f"cg_ATTR{location + r}"
                    if name not in prog:
                        continue
                    buf = ctx.buffer(attributes[slot].astype(np.float32).tobytes())  # type: ignore[attr-defined]
                    objects.append(buf)
                    content.append((buf, "4f", name))
            vao = ctx.vertex_array(prog, content)  # type: ignore[attr-defined]
            objects.append(vao)
            out = ctx.buffer(reserve=lanes * 16 * len(names))  # type: ignore[attr-defined]
            objects.append(out)
            self.fbo.use()
            vao.transform(out, mode=self.moderngl.POINTS, vertices=lanes)
            data = np.frombuffer(out.read(), np.float32).reshape(lanes, len(names), 4)
            return {iv.binding: data[:, k].copy() for k, iv in enumerate(outs)}
        finally:
            for obj in reversed(objects):
                obj.release()  # type: ignore[attr-defined]


def _uniform_bytes(iv: ir.InterfaceVar, value: np.ndarray) -> bytes:
    t = iv.type.element if isinstance(iv.type, ArrayType) else iv.type
    kind = scalar_kind(t)
    dtype = np.int32 if kind in (ScalarKind.INT, ScalarKind.BOOL) else np.float32
    return np.ascontiguousarray(np.asarray(value).astype(dtype)).tobytes()


def run_numpy(
    compiled: cgpy.CompiledProgram,
    attributes: dict[str, np.ndarray],
    uniforms: dict[str, np.ndarray],
    lanes: int,
    precision: str = "float32",
) -> dict[str, np.ndarray]:
    prog = numpy_backend.load(compiled.ir, precision=precision)
    return prog.run_vertex(attributes, uniforms, count=lanes)


# ----------------------------------------------------------------------------- comparison


def as_varying(ref: Val, ty: Ty, lanes: int) -> tuple[np.ndarray, np.ndarray]:
    """A reference output as the (lanes, 4) float varying both backends write: leading
    components, then (0, 0, 0, 1); bools as 0/1, ints rounded to float32 as GL's float()."""
    v = ref.v.reshape(lanes, -1).astype(np.float64)
    if ty.kind == "int":
        v = v.astype(np.float32).astype(np.float64)
    e = ref.e.reshape(lanes, -1)
    out_v = np.tile(np.array([0.0, 0.0, 0.0, 1.0]), (lanes, 1))
    out_e = np.zeros((lanes, 4))
    k = min(4, v.shape[1])
    out_v[:, :k] = v[:, :k]
    out_e[:, :k] = e[:, :k]
    return out_v, out_e


@dataclass
class Stats:
    """What a test run compared (reported at the end of the session)."""

    cases: int = 0
    outputs: int = 0
    components: int = 0
    compared: int = 0
    poisoned_lanes: int = 0
    lanes: int = 0
    features: Counter[str] = field(default_factory=Counter)

    def add(self, other: Stats) -> None:
        self.cases += other.cases
        self.outputs += other.outputs
        self.components += other.components
        self.compared += other.compared
        self.poisoned_lanes += other.poisoned_lanes
        self.lanes += other.lanes
        self.features.update(other.features)

    @property
    def compared_share(self) -> float:
        return self.compared / max(self.components, 1)

    def summary(self) -> str:
        return (
            f"{self.cases} programs, {self.outputs} output expressions, {self.lanes} lanes, "
            f"{self.compared}/{self.components} components compared "
            f"({100 * self.compared_share:.1f}%), {self.poisoned_lanes} lanes with a too-close "
            f"branch"
        )


@dataclass
class CaseResult:
    source: str
    failures: list[str]
    stats: Stats


def _describe(
    name: str, ty: Ty, binding: str, lane: int, comp: int, gl: float, npv: float, ref: float,
    bound: float, values: dict[str, np.ndarray],
) -> str:  # fmt: skip
    inputs = ", ".join(
        f"{k}={np.asarray(v[lane if v.shape[0] > 1 else 0]).tolist()}" for k, v in values.items()
    )
    return (
        f"{name} ({ty.cg} : {binding}) lane {lane} component {comp}: gl={gl!r} numpy={npv!r} "
        f"reference={ref!r} ± {bound:.3g}\n    inputs: {inputs}"
    )


def check_case(case: Case, gl: GlVertexRunner | None, *, lanes_to_show: int = 2) -> CaseResult:
    """Compile ``case``, run it on both backends, and compare each with the reference:
    ``|backend − reference| ≤ bound`` on every lane and component the reference can speak
    for (which also bounds ``|gl − numpy|`` by twice the bound)."""
    source = program_text(case)
    compiled = cgpy.compile(source, stage="vertex", name="<conformance>")
    values = input_values(case)
    attrs = attribute_arrays(case, values)
    unis = uniform_values(case, values)
    refs, poison = reference(case, reference_env(case, values))
    got_np = run_numpy(compiled, attrs, unis, case.lanes)
    got_gl = gl.run(compiled, attrs, unis, case.lanes) if gl is not None else None
    stats = Stats(cases=1, outputs=len(case.outputs), lanes=case.lanes)
    stats.features.update(features(case))
    stats.poisoned_lanes = int(poison.sum())
    failures: list[str] = []
    for o in case.outputs:
        rv, re_ = as_varying(refs[o.name], o.ty, case.lanes)
        bound = re_ + SLACK64 * np.abs(rv)
        usable = np.isfinite(re_) & ~poison[:, None]
        stats.components += rv.size
        stats.compared += int(usable.sum())
        sides = {"numpy": got_np[o.binding].astype(np.float64)}
        if got_gl is not None:
            sides["gl"] = got_gl[o.binding].astype(np.float64)
        bad_any = np.zeros(rv.shape, bool)
        verdicts = {}
        for side, got in sides.items():
            with np.errstate(invalid="ignore"):
                bad = usable & ~(np.abs(got - rv) <= bound)
            verdicts[side] = bad
            bad_any |= bad
        if not bad_any.any():
            continue
        wrong = [s for s, b in verdicts.items() if b.any()]
        where = np.argwhere(bad_any)[:lanes_to_show]
        msg = [f"{o.name}: {' and '.join(wrong)} outside the reference's bound"]
        for lane, comp in where:
            msg.append(
                _describe(
                    o.name,
                    o.ty,
                    o.binding,
                    int(lane),
                    int(comp),
                    float(got_gl[o.binding][lane, comp]) if got_gl is not None else float("nan"),
                    float(got_np[o.binding][lane, comp]),
                    float(rv[lane, comp]),
                    float(bound[lane, comp]),
                    values,
                )  # fmt: skip
            )
        failures.append("\n  ".join(msg))
    return CaseResult(source, failures, stats)


def failure_report(case: Case, result: CaseResult) -> str:
    return (
        "differential test failed\n"
        + "\n".join(result.failures)
        + f"\n--- Cg program ---\n{result.source}\n--- case (paste into regressions.py) ---\n"
        + repr(case)
    )
