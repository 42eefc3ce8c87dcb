"""Where methods break down: the cases behind the bench report's stability section.

Each case is run on every backend asked for (the GPU in float32; the NumPy backend in
float16, float32 and float64) and says what each produces and what ``--check`` (the NumPy
backend's NaN/Inf report) says about it.  ``tests/test_stability_methods.py`` asserts the same
behaviour against values it computes on its own.

* **Beckmann's D in float16** (``beckmann_lanes``): D = exp(−(1−c²)/(m²c²)) / (m²c⁴) with
  c = N·H.  m²c⁴ underflows float16 (below 2⁻²⁵ it rounds to 0) for c < (2⁻²⁵/m²)^¼ — 0.024
  at the lab's m = 0.3 — where the numerator is 0 too: 0/0 = NaN.  The lab's guard
  max(N·H, 1e-4) keeps float32 finite but not float16.  At c = 1, D = 1/m² overflows float16
  (> 65504) for m < 0.0039.
* **pow at high exponents** (``pow_lanes``): float16 resolves N·H near 1 in steps of 2⁻¹¹, so
  (N·H)^s jumps by a factor (1 − 2⁻¹¹)^s ≈ e^(−s/2048) per step: the highlight bands; and
  x^s > 65504 is +Inf.
* **1/(N·E) at grazing angles** (``grazing_lanes``): in the handout's formula G·p =
  min(γ, γ·N·L/N·E) stays bounded as N·E → 0, except at N·E = 0 exactly where the unguarded
  shader computes G = 0 and p = +Inf: 0·Inf = NaN.
* **The teapot's poles** (``pole_normals``, ``pole_view``): the bottom patch's first row is
  one point and the lid's a ring 0.002 wide, where ∂/∂v × ∂/∂u is 0 (normalised: NaN) or
  points anywhere; freeglut (and cgpy) put (0, ±1, 0) there.  Drawn with the raw normals the
  task-4 vertex program's normalize() makes NaN fans at the bottom.
* **Geometry crossing the near plane** (``near_plane``): a tilted square half in front of the
  near plane; both backends clip it where an independent ray cast says.
* **Sub-pixel triangles** (``subpixel``): the 32-subdivision teapot at 32²: most triangles
  cover no pixel centre, and the backends still agree pixel for pixel.
* **Texture minification without mipmaps** (``minification``): a receding checkerboard
  filtered linearly (aliasing) and with mipmaps, against a 64-sample supersampled reference.

The shaders are the lab's (``shaders_cg/lab5``), their unguarded variants
(``shaders_cg/stability``) and small probes beside this module (``probes/``).
"""

from __future__ import annotations

import math
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

import cgpy
from cgpy.backends.numpy.backend import load
from cgpy.core.dataclass import dataclass, field, replace
from cgpy.ir.nodes import Stage
from cgpy.runtime.assets import teapot_data as td
from cgpy.runtime.assets.images import write_png
from cgpy.runtime.assets.meshes import _bernstein, _quadrant_copies, teapot
from cgpy.runtime.backend import Choice, choose, open_config
from cgpy.runtime.host.params import TextureSpec, compile_programs
from cgpy.runtime.host.scene import Scene
from cgpy.runtime.host.state import Camera, GLState
from cgpy.tools.bench.measure import score

ROOT = Path(__file__).resolve().parents[3]
PROBES = Path(__file__).resolve().parent / "probes"
LAB = ROOT / "shaders_cg" / "lab5"
UNGUARDED = ROOT / "shaders_cg" / "stability"
PRECISIONS = ("float16", "float32", "float64")
F16_HALF_MIN_SUBNORMAL = 2.0**-25  # below this a float16 result rounds to 0
TASK4_STATE = {
    "modelViewProj": "MODELVIEW_PROJECTION",
    "modelView": "MODELVIEW",
    "modelViewIT": "MODELVIEW:INVERSE_TRANSPOSE",
}
TASK4_UNIFORMS = {"lightDir": (1.0, 1.0, 1.0), "kd": (0.5,), "ks": (0.5,), "m": (0.3,),
                  "n": (0.4,)}  # fmt: skip


@dataclass
class Outcome:
    """What one backend produced in one case."""

    backend: str  # "gpu", "numpy float16", ...
    produced: str  # one line
    check: str = ""  # the --check summary's first line (NumPy backend only)


@dataclass
class Case:
    name: str
    title: str
    finding: str
    outcomes: list[Outcome] = field(default_factory=list)


# ----------------------------------------------------------------------------- helpers


def compile_fragment(path: str | Path) -> Any:
    return cgpy.compile(str(path), stage=Stage.FRAGMENT)


def lanes(
    path: str | Path,
    inputs: dict[str, np.ndarray],
    uniforms: dict[str, Any],
    precision: str,
    *,
    check: bool = False,
) -> dict[str, Any]:
    """Run a fragment program on chosen lanes with the NumPy backend (no rasteriser)."""

    compiled = compile_fragment(path)
    program = load(compiled.ir, precision, check=check, sources=compiled.sources)
    n = len(next(iter(inputs.values())))
    out: dict[str, Any] = program.run_fragment(
        inputs, {k: np.atleast_1d(np.asarray(v, np.float64)) for k, v in uniforms.items()}, count=n
    )
    out["_program"] = program  # the caller maps nonfinite sites back to source
    return out


def _tc(x: np.ndarray) -> np.ndarray:
    v = np.zeros((len(x), 4))
    v[:, 0] = x
    v[:, 3] = 1.0
    return v


def programs(vertex: str | Path | None, fragment: str | Path | None) -> tuple[Any, Any]:
    assert vertex is not None and fragment is not None, "the lab scenes name both programs"
    v, f, _ = compile_programs(str(vertex), str(fragment))
    return v, f


def render(
    scene: Scene,
    pair: tuple[Any, Any],
    backend: str,
    *,
    precision: str = "float32",
    check: bool = False,
    mesh: Any = None,
    ctx: Any = None,
    spp: int = 1,
    gpu_model: str | None = None,
) -> Any:
    """One frame as a ``RenderResult`` (image, coverage, depth, nonfinite report);
    ``gpu_model``: the NumPy backend's driver model."""
    choice = (Choice("gpu", "stability", ctx) if ctx is not None else choose("gpu")) \
        if backend == "gpu" else Choice("numpy", "stability")  # fmt: skip
    r = open_config(scene, pair[0], pair[1], choice, spp=spp, mesh=mesh,
                    precision=None if backend == "gpu" else precision,
                    check=check and backend != "gpu", gpu_model=gpu_model)  # fmt: skip
    try:
        frame = next(iter(r.frames()))
        return r.render_result(frame)
    finally:
        r.release()


def check_line(result: Any) -> str:
    """``--check``'s findings in one line: visible NaN/Inf fragments and their first Cg lines,
    fragments whose NaN/Inf a guard swallowed, vertices that computed one."""
    rep = result.nonfinite
    if rep is None:
        return ""

    def where(sites: Sequence[Any]) -> str:
        return ", ".join(f"{s.count} at {Path(s.where).name}" for s in sites[:2])

    covered = int(np.count_nonzero(rep.covered))
    kinds = ", ".join(f"{n} {k}" for k, n in rep.counts().items() if n)
    out = f"{rep.count} of {covered} visible fragments non-finite" + (
        f" ({kinds})" if kinds else ""
    )
    if rep.sites:
        out += f": {where(rep.sites)}"
    if rep.hidden:
        out += f"; {rep.hidden} more swallowed by a guard ({where(rep.hidden_sites)})"
    if rep.vertices:
        out += f"; {rep.vertices} vertices ({where(rep.vertex_sites)})"
    return out


def _backends(backends: Sequence[str]) -> list[tuple[str, str]]:
    """(backend, precision) pairs to run: the GPU once, the NumPy backend at each precision."""
    out = []
    if "gpu" in backends:
        out.append(("gpu", "float32"))
    if "numpy" in backends:
        out += [("numpy", p) for p in PRECISIONS]
    return out


def _name(backend: str, precision: str) -> str:
    return "gpu (float32)" if backend == "gpu" else f"numpy {precision}"


def task4_scene(fragment: Path, size: int, **overrides: Any) -> Scene:
    scene = Scene(vertex=str(LAB / "task4_vertex.cg"), fragment=str(fragment), mesh="teapot",
                  size=(size, size), camera=Camera(eye=(0.0, 0.0, 5.0), rotate_x=15.0),
                  state=dict(TASK4_STATE), uniforms=dict(TASK4_UNIFORMS),
                  normalize=("lightDir",))  # fmt: skip
    return scene.with_overrides(**overrides) if overrides else scene


# ----------------------------------------------------------------------------- D and pow


def beckmann_lanes(c: np.ndarray, m: float, precision: str, *, check: bool = False) -> Any:
    """D at N·H = c (the probe ``beckmann_fragment.cg``); returns the run's outputs."""
    return lanes(PROBES / "beckmann_fragment.cg", {"TEXCOORD0": _tc(c)}, {"m": m}, precision,
                 check=check)  # fmt: skip


def beckmann_threshold(m: float) -> float:
    """The N·H below which m²(N·H)⁴ underflows float16 to 0 (then D = 0/0)."""
    return (F16_HALF_MIN_SUBNORMAL / (m * m)) ** 0.25


def pow_lanes(x: np.ndarray, s: float, precision: str, *, check: bool = False) -> Any:
    return lanes(PROBES / "pow_fragment.cg", {"TEXCOORD0": _tc(x)}, {"shininess": s}, precision,
                 check=check)  # fmt: skip


def grazing_inputs(theta_deg: np.ndarray) -> dict[str, np.ndarray]:
    """E = +z, N turned by θ from it about y (N·E = cos θ; θ = 90 is N = +x exactly)."""
    t = np.radians(theta_deg)
    n = np.stack([np.sin(t), np.zeros_like(t), np.cos(t), np.ones_like(t)], axis=1)
    n[theta_deg == 90.0] = (1.0, 0.0, 0.0, 1.0)
    e = np.tile([0.0, 0.0, 1.0, 1.0], (len(t), 1))
    return {"TEXCOORD0": n, "TEXCOORD1": e}


def grazing_lanes(theta_deg: np.ndarray, shader: str, precision: str, *, check: bool = False,
                  light: tuple[float, float, float] = (1.0, 1.0, 1.0)) -> Any:  # fmt: skip
    """Cook–Torrance of the lab (``shader="lab"``) or unguarded at angles θ between N and E."""
    path = LAB / "task4_fragment.cg" if shader == "lab" else \
        UNGUARDED / "cook_torrance_unguarded_fragment.cg"  # fmt: skip
    lv = np.asarray(light, np.float64)
    uniforms = {**{k: v[0] for k, v in TASK4_UNIFORMS.items() if k != "lightDir"},
                "lightDir": lv / np.linalg.norm(lv)}  # fmt: skip
    return lanes(path, grazing_inputs(theta_deg), uniforms, precision, check=check)


def _site(out: Any) -> str:
    sites = out.get("nonfinite_site")
    if sites is None:
        return ""
    program = out["_program"]
    found = sorted({int(s) for s in np.asarray(sites) if s >= 0})
    where = [program.site_span(s) for s in found]
    return ", ".join(sorted({f"{Path(w.file).name}:{w.line}" for w in where if w is not None}))


def _classify(v: np.ndarray) -> str:
    return (f"{int(np.isnan(v).sum())} NaN, {int(np.isposinf(v).sum())} +Inf, "
            f"{int(np.isneginf(v).sum())} −Inf")  # fmt: skip


def case_beckmann(backends: Sequence[str], ctx: Any = None, size: int = 96) -> Case:
    c = np.geomspace(1e-4, 1.0, 81)
    case = Case("beckmann_float16", "float16 overflow/underflow in Beckmann's D",
                "")  # fmt: skip
    ms = (0.3, 0.1, 0.01, 0.003)
    for prec in PRECISIONS if "numpy" in backends else ():
        parts = []
        for m in ms:
            out = beckmann_lanes(c, m, prec, check=True)
            d = np.asarray(out["COLOR0"][:, 0], np.float64)
            bad = ~np.isfinite(d)
            first = f", finite from N·H = {c[~bad][0]:.3g}" if bad.any() and (~bad).any() else ""
            parts.append(f"m={m:g}: {_classify(d)}{first}, D(1) = {d[-1]:.5g}")
        case.outcomes.append(Outcome(f"numpy {prec} (probe, N·H 1e-4…1)", "; ".join(parts),
                                     _site(out)))  # fmt: skip
    scene = task4_scene(LAB / "task4_fragment.cg", size)
    pair = programs(scene.vertex, scene.fragment)
    for backend, prec in _backends(backends):
        r = render(scene, pair, backend, precision=prec, check=True, ctx=ctx)
        black = ""
        if r.nonfinite is not None and r.nonfinite.count:
            mask = r.nonfinite.kind > 0
            black = f"; those pixels are written {sorted(set(r.image[mask, 0].tolist()))[:3]}"
        case.outcomes.append(Outcome(f"{_name(backend, prec)} (lab task 4 teapot, {size}²)",
                                     f"covered {int(r.coverage.sum())} px{black}",
                                     check_line(r)))  # fmt: skip
    t = beckmann_threshold(0.3)
    case.finding = (
        f"In float16 m²(N·H)⁴ rounds to 0 below N·H ≈ (2⁻²⁵/m²)^¼ = {t:.3f} at m = 0.3 "
        f"({beckmann_threshold(0.1):.3f} at m = 0.1), where exp(…) is 0 too: D = 0/0 = NaN, "
        "written as 0 (black). The lab's max(N·H, 1e-4) guards float32 and float64 (no NaN) "
        "but not float16; a float16-safe guard is max(N·H, 0.05) for m ≥ 0.1. D(1) = 1/m² "
        "overflows float16 to +Inf for m < 0.0039 (written as 255: harmless at the highlight)."
    )
    return case


def case_pow(backends: Sequence[str]) -> Case:
    x = np.linspace(0.99, 1.0, 2001)
    case = Case("pow_float16", "pow at high exponents", "")
    ref = np.power(x, 1000.0)
    for prec in PRECISIONS if "numpy" in backends else ():
        out = pow_lanes(x, 1000.0, prec)
        v = np.asarray(out["COLOR0"][:, 0], np.float64)
        err = np.abs(np.clip(v, 0, 1) - np.clip(ref, 0, 1)) * 255.0
        over = pow_lanes(np.array([1.01]), 1200.0, prec, check=True)
        o = np.asarray(over["COLOR0"][:, 0], np.float64)
        case.outcomes.append(Outcome(
            f"numpy {prec} (probe)",
            f"(N·H)^1000 on N·H ∈ [0.99, 1]: {len(np.unique(v))} distinct values of 2001, "
            f"max error {err.max():.1f} levels; 1.01^1200 = {o[0]:.4g}",
            _site(over)))  # fmt: skip
    case.finding = (
        "float16 holds N·H near 1 in steps of 2⁻¹¹ (21 values in [0.99, 1]), so (N·H)^1000 "
        "takes ~21 values and bands the highlight by tens of levels; float32 and float64 "
        "agree to < 1 level. Powers beyond 65504 are +Inf in float16 (written 255)."
    )
    return case


def case_grazing(backends: Sequence[str], ctx: Any = None, size: int = 96) -> Case:
    theta = np.concatenate([np.linspace(80.0, 100.0, 40), [90.0]])
    case = Case("grazing", "1/(N·E) at grazing angles", "")
    for prec in PRECISIONS if "numpy" in backends else ():
        parts = []
        for shader in ("lab", "unguarded"):
            out = grazing_lanes(theta, shader, prec, check=True)
            v = np.asarray(out["COLOR0"][:, 0], np.float64)
            fin = v[np.isfinite(v)]
            parts.append(f"{shader}: {_classify(v)} (at N·E = 0: {v[-1]:.4g}), finite "
                         f"I ∈ [{fin.min():.3g}, {fin.max():.3g}] {_site(out)}")  # fmt: skip
        case.outcomes.append(Outcome(f"numpy {prec} (probe, θ = 80…100°)", "; ".join(parts)))
    scene = task4_scene(UNGUARDED / "cook_torrance_unguarded_fragment.cg", size)
    pair = programs(scene.vertex, scene.fragment)
    lab_scene = task4_scene(LAB / "task4_fragment.cg", size)
    lab_pair = programs(lab_scene.vertex, lab_scene.fragment)
    for backend, prec in _backends(backends):
        r = render(scene, pair, backend, precision=prec, check=True, ctx=ctx)
        g = render(lab_scene, lab_pair, backend, precision=prec, ctx=ctx)
        diff = np.abs(r.image[..., :3].astype(int) - g.image[..., :3].astype(int)).max(axis=-1)
        case.outcomes.append(Outcome(
            f"{_name(backend, prec)} (unguarded teapot, {size}²)",
            f"{int((diff > 1).sum())} pixels differ from the guarded lab shader by > 1 level "
            f"(max {int(diff.max())})", check_line(r)))  # fmt: skip
    case.finding = (
        "G·p = min(γ, γ·N·L/N·E) stays bounded as N·E → 0, so the unguarded formula is "
        "finite at grazing angles — except at N·E = 0 exactly (G = 0, p = +Inf: NaN, reported "
        "at the line p = 1/N·E). Past 90° it lights back-facing normals (γ·F·D > 0). On the "
        "teapot interpolated normals never hit N·E = 0 exactly in float32/float64; float16's "
        "NaNs there come from D and from pow(1 − N·E, 5) with 1 − N·E < 0."
    )
    return case


# ----------------------------------------------------------------------------- the poles


def pole_rows(n: int) -> dict[str, np.ndarray]:
    """Vertex indices of the collapsed first rows in ``meshes.teapot(n)``: the lid's knob
    (``up``) and the bottom's centre (``down``), all four rotated copies."""

    per = n * n
    out = {}
    for key, patch in (("up", td.NORMAL_FIX_UP), ("down", td.NORMAL_FIX_DOWN)):
        rows = [(4 * patch + k) * per + np.arange(n) for k in range(4)]
        out[key] = np.concatenate(rows)
    return out


def raw_pole_normals(n: int) -> dict[str, np.ndarray]:
    """∂/∂v × ∂/∂u, normalised, on those rows (what the normals are without freeglut's fix),
    in the upright frame of ``meshes.teapot``; NaN where the cross product is 0."""

    cp = np.asarray(td.CONTROL_POINTS, np.float64)
    up = np.stack([cp[:, 0] * 0.5, (cp[:, 2] - td.Z_OFFSET) * 0.5, -cp[:, 1] * 0.5], axis=1)
    x = np.arange(n, dtype=np.float64) / (n - 1)
    b0, b1 = _bernstein(x)
    out = {}
    for key, patch in (("up", td.NORMAL_FIX_UP), ("down", td.NORMAL_FIX_DOWN)):
        p = up[list(td.PATCHES[patch])].reshape(4, 4, 3)
        dv = np.einsum("i,vj,ijk->vk", b0[0], b1, p)
        du = np.einsum("i,vj,ijk->vk", b1[0], b0, p)
        nrm = np.cross(dv, du)
        with np.errstate(invalid="ignore", divide="ignore"):
            nrm = nrm / np.linalg.norm(nrm, axis=-1, keepdims=True)
        out[key] = np.concatenate([c for c in _quadrant_copies(nrm)])
    return out


def unfixed_teapot(n: int) -> Any:
    """GLUT's teapot without freeglut's pole fix: the raw normals on the collapsed rows."""

    mesh = teapot(n)
    assert mesh.normals is not None
    normals = mesh.normals.copy()
    raw = raw_pole_normals(n)
    for key, idx in pole_rows(n).items():
        normals[idx] = raw[key]
    return replace(mesh, normals=normals.astype(np.float32))


#: 60° from the view axis: the pole (N = E) gets kd·N·L + ks·D·G·F·p = 0.347, unsaturated
POLE_LIGHT = (0.866, 0.0, 0.5)


def pole_scene(which: str, size: int) -> Scene:
    """The task-4 scene turned so that the lid's knob (``top``) or the bottom faces the eye."""
    return task4_scene(LAB / "task4_fragment.cg", size,
                       camera={"rotate_x": 90.0 if which == "top" else -90.0},
                       uniforms={"lightDir": POLE_LIGHT})  # fmt: skip


def pole_pixel(scene: Scene, y: float) -> tuple[int, int]:
    """The pixel (column, row from the bottom) where the axis point (0, y, 0) projects."""
    state = GLState.from_camera(scene.camera, *scene.size)
    clip = state.modelview_projection @ np.array([0.0, y, 0.0, 1.0])
    w, h = scene.size
    return (int((clip[0] / clip[3] + 1) * w / 2), int((clip[1] / clip[3] + 1) * h / 2))


def case_poles(backends: Sequence[str], ctx: Any = None, size: int = 96) -> Case:
    case = Case("poles", "the teapot's degenerate pole normals", "")
    raw = raw_pole_normals(8)
    fixed = teapot(8)
    assert fixed.normals is not None
    rows = pole_rows(8)
    case.outcomes.append(Outcome(
        "mesh (8 subdivisions)",
        f"raw ∂v×∂u on the bottom's first row: {int(np.isnan(raw['down']).any(axis=1).sum())} "
        f"of {len(raw['down'])} NaN; on the lid's: y-components "
        f"{np.round(np.nanmin(raw['up'][:, 1]), 3)}…{np.round(np.nanmax(raw['up'][:, 1]), 3)}; "
        f"cgpy's (freeglut's): {np.unique(fixed.normals[rows['up']], axis=0).tolist()} and "
        f"{np.unique(fixed.normals[rows['down']], axis=0).tolist()}"))  # fmt: skip
    for which in ("top", "bottom"):
        scene = pole_scene(which, size)
        pair = programs(scene.vertex, scene.fragment)
        x, y = pole_pixel(scene, 0.7875 if which == "top" else -0.7875)
        near = (slice(max(0, y - 8), y + 8), slice(max(0, x - 8), x + 8))
        for backend, prec in _backends(backends):
            if prec != "float32":
                continue
            good = render(scene, pair, backend, precision=prec, check=True, mesh=teapot(8),
                          ctx=ctx)  # fmt: skip
            bad = render(scene, pair, backend, precision=prec, check=True,
                         mesh=unfixed_teapot(8), ctx=ctx)  # fmt: skip
            off = np.abs(bad.image[near][..., :3].astype(int) - good.image[near][..., :3])
            case.outcomes.append(Outcome(
                f"{_name(backend, prec)}, {which}, freeglut's normals",
                f"pole pixel ({x}, {y}) = {good.image[y, x, 0]}", check_line(good)))  # fmt: skip
            case.outcomes.append(Outcome(
                f"{_name(backend, prec)}, {which}, raw normals",
                f"pole pixel {bad.image[y, x, 0]}; {int((off.max(axis=-1) > 16).sum())} pixels "
                "within 8 of the pole off by more than 16 levels", check_line(bad)))  # fmt: skip
    case.finding = (
        "The bottom's first row is one point and the lid's a ring 0.002 wide: ∂/∂v vanishes "
        "there, so ∂/∂v × ∂/∂u is 0 (normalised: NaN) or, where rounding leaves a residue, "
        "points anywhere. cgpy, as freeglut, puts (0, ±1, 0) on both rows: no NaN, and the "
        "poles shade as the flat bottom and the knob's top should. With the raw normals the "
        "task-4 vertex program's normalize() gives NaN at the pole vertices; the fragment "
        "program's guards (saturate, clamp, max) swallow it (`--check` counts those "
        "fragments as swallowed) and the triangles around the pole come out black or white: "
        "a star on the bottom, a black knob top, the same on both backends."
    )
    return case


# ----------------------------------------------------------------------------- near plane


def near_plane_scene(size: int) -> Scene:
    """The lab's square (±0.5 at z = 0, normal +z) tilted 60° about x, the eye 1.2 away, the
    near plane at 1: its lower part (eye-space depth 0.77…1) lies in front of the near plane."""
    return Scene(vertex=str(LAB / "task2_vertex.cg"), fragment=str(LAB / "task2_fragment.cg"),
                 mesh="quad", size=(size, size),
                 camera=Camera(eye=(0.0, 0.0, 1.2), rotate_x=-60.0, near=1.0),
                 state={"modelViewProj": "MODELVIEW_PROJECTION",
                        "modelViewIT": "MODELVIEW:INVERSE_TRANSPOSE"},
                 uniforms={"lightDir": (0.0, 0.0, 1.0)}, normalize=("lightDir",))  # fmt: skip


def ray_cast_square(scene: Scene) -> np.ndarray:
    """(h, w) bool, GL row order: pixel centres whose ray meets the ±0.5 square at z = 0
    between the near and the far plane."""
    w, h = scene.size
    cam = scene.camera
    mv = GLState.from_camera(cam, w, h).modelview
    inv = np.linalg.inv(mv)
    t = math.tan(math.radians(cam.fov) / 2.0)
    xs = ((np.arange(w) + 0.5) / w * 2 - 1) * t * w / h
    ys = ((np.arange(h) + 0.5) / h * 2 - 1) * t
    dx, dy = np.meshgrid(xs, ys)
    d = np.stack([dx, dy, -np.ones_like(dx), np.zeros_like(dx)], axis=-1)
    d_obj = d @ inv.T
    o_obj = inv @ np.array([0.0, 0.0, 0.0, 1.0])
    with np.errstate(divide="ignore", invalid="ignore"):
        s = -o_obj[2] / d_obj[..., 2]  # the ray's parameter at z = 0; eye depth = s
    hit = o_obj[None, None, :3] + s[..., None] * d_obj[..., :3]
    inside = (np.abs(hit[..., 0]) <= 0.5) & (np.abs(hit[..., 1]) <= 0.5)
    return inside & (s >= cam.near) & (s <= cam.far)


def case_near_plane(backends: Sequence[str], ctx: Any = None, size: int = 96) -> Case:
    case = Case("near_plane", "geometry crossing the near plane (clipping)", "")
    scene = near_plane_scene(size)
    pair = programs(scene.vertex, scene.fragment)
    want = ray_cast_square(scene)
    unclipped = replace(scene.camera, near=0.5)
    full = ray_cast_square(scene.with_overrides(camera={"near": unclipped.near}))
    for backend, prec in _backends(backends):
        if prec != "float32":
            continue
        r = render(scene, pair, backend, precision=prec, check=True, ctx=ctx)
        mism = int((r.coverage != want).sum())
        case.outcomes.append(Outcome(
            f"{_name(backend, prec)} (tilted square, {size}²)",
            f"covers {int(r.coverage.sum())} px; ray cast: {int(want.sum())} in front of "
            f"the far and behind the near plane ({int(full.sum())} with near = 0.5); "
            f"{mism} pixels differ", check_line(r)))  # fmt: skip
    case.finding = (
        "Both backends clip against the near plane in clip space (no w ≤ 0 vertex reaches the "
        "perspective division): coverage is the ray cast's up to the rasteriser's edge pixels, "
        "and nothing non-finite is produced."
    )
    return case


# ----------------------------------------------------------------------------- sub-pixel


def projected_triangles(mesh: Any, scene: Scene) -> np.ndarray:
    """(T, 3, 2) window positions of the mesh's triangles (float64, GL y up)."""
    w, h = scene.size
    mvp = GLState.from_camera(scene.camera, w, h).modelview_projection
    p = np.concatenate([mesh.positions.astype(np.float64),
                        np.ones((mesh.vertex_count, 1))], axis=1) @ mvp.T  # fmt: skip
    win = np.stack([(p[:, 0] / p[:, 3] + 1) * w / 2, (p[:, 1] / p[:, 3] + 1) * h / 2], axis=1)
    return win[mesh.indices.astype(np.int64)]


def centre_counts(tri: np.ndarray) -> np.ndarray:
    """How many pixel centres (x + ½, y + ½) each triangle contains (edges included)."""
    lo = np.floor(tri.min(axis=1) - 0.5).astype(np.int64) + 1
    hi = np.floor(tri.max(axis=1) - 0.5).astype(np.int64)
    span = np.maximum(hi - lo + 1, 0)
    counts = np.zeros(len(tri), np.int64)
    for ox in range(int(span[:, 0].max(initial=0))):
        for oy in range(int(span[:, 1].max(initial=0))):
            ok = (ox < span[:, 0]) & (oy < span[:, 1])
            px = np.stack([lo[:, 0] + ox + 0.5, lo[:, 1] + oy + 0.5], axis=1)
            counts += ok & _inside(tri, px)
    return counts


def centre_union(tri: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """(h, w) bool: pixel centres inside at least one triangle (edges included)."""
    w, h = size
    out = np.zeros((h, w), bool)
    lo = np.floor(tri.min(axis=1) - 0.5).astype(np.int64) + 1
    hi = np.floor(tri.max(axis=1) - 0.5).astype(np.int64)
    span = np.maximum(hi - lo + 1, 0)
    for ox in range(int(span[:, 0].max(initial=0))):
        for oy in range(int(span[:, 1].max(initial=0))):
            px = np.stack([lo[:, 0] + ox + 0.5, lo[:, 1] + oy + 0.5], axis=1)
            ok = (ox < span[:, 0]) & (oy < span[:, 1]) & _inside(tri, px)
            x, y = px[ok, 0].astype(np.int64), px[ok, 1].astype(np.int64)
            keep = (x >= 0) & (x < w) & (y >= 0) & (y < h)
            out[y[keep], x[keep]] = True
    return out


def _inside(tri: np.ndarray, p: np.ndarray) -> np.ndarray:
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]

    def edge(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        return (v[:, 0] - u[:, 0]) * (p[:, 1] - u[:, 1]) - (v[:, 1] - u[:, 1]) * (p[:, 0] - u[:, 0])

    e0, e1, e2 = edge(a, b), edge(b, c), edge(c, a)
    return ((e0 >= 0) & (e1 >= 0) & (e2 >= 0)) | ((e0 <= 0) & (e1 <= 0) & (e2 <= 0))


def case_subpixel(backends: Sequence[str], ctx: Any = None, size: int = 32) -> Case:
    case = Case("subpixel", "sub-pixel triangles (32 subdivisions at 32²)", "")
    scene = task4_scene(LAB / "task4_fragment.cg", size)
    pair = programs(scene.vertex, scene.fragment)
    mesh = teapot(32)
    tri = projected_triangles(mesh, scene)
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    area = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e2[:, 0] * e1[:, 1])
    none = float(np.mean(centre_counts(tri) == 0))
    union = centre_union(tri, scene.size)
    case.outcomes.append(Outcome("mesh", f"{len(tri)} triangles, median area "
                                 f"{np.median(area):.3g} px², {100 * none:.1f}% cover no pixel "
                                 "centre"))  # fmt: skip
    ref = render(scene, pair, "numpy", precision="float64", mesh=mesh, spp=16).image
    images = {}
    for backend, prec in _backends(backends):
        r = render(scene, pair, backend, precision=prec, check=True, mesh=mesh, ctx=ctx)
        coarse = render(scene, pair, backend, precision=prec, mesh=teapot(8), ctx=ctx)
        images[(backend, prec)] = r
        s32, s8 = score(r.image, ref), score(coarse.image, ref)
        case.outcomes.append(Outcome(
            _name(backend, prec),
            f"covers {int(r.coverage.sum())} px ({int((r.coverage != union).sum())} differ from "
            "the pixel centres inside some triangle); RMSE vs the 16-sample reference "
            f"{s32.rmse:.2f} (32 subdivisions) / {s8.rmse:.2f} (8)", check_line(r)))  # fmt: skip
    if ("gpu", "float32") in images and ("numpy", "float32") in images:
        a, b = images[("gpu", "float32")], images[("numpy", "float32")]
        worst = int(np.abs(a.image.astype(int) - b.image).max())
        case.outcomes.append(Outcome("gpu vs numpy float32",
                                     f"{int((a.coverage != b.coverage).sum())} coverage "
                                     f"differences, largest difference {worst}"))  # fmt: skip
    case.finding = (
        "With most triangles smaller than a pixel and covering no pixel centre, coverage is "
        "decided by the few that do: the covered pixels are the pixel centres inside some "
        "triangle (up to ties on shared edges), so no cracks open between sub-pixel "
        "triangles; both backends agree pixel for pixel (the CPU rasteriser follows "
        "llvmpipe's rules), and the error against the reference is the aliasing of one "
        "sample per pixel, as with 8 subdivisions."
    )
    return case


# ----------------------------------------------------------------------------- minification


def checkerboard(path: Path, size: int = 64, square: int = 2) -> Path:
    """A black-and-white checkerboard PNG of ``size``² with ``square``-texel squares."""

    i = np.arange(size) // square
    on = ((i[:, None] + i[None, :]) % 2).astype(np.uint8) * 255
    img = np.stack([on, on, on, np.full_like(on, 255)], axis=-1)
    write_png(path, img)
    return path


def floor_scene(texture: Path, size: int, filt: str) -> Scene:
    """A floor (the lab's square ×40, the texture repeated 40 times) seen at a grazing angle
    from 0.5 above it: texels shrink far below a pixel towards the horizon."""

    return Scene(vertex=str(PROBES / "texture_vertex.cg"),
                 fragment=str(PROBES / "texture_fragment.cg"), mesh="quad", size=(size, size),
                 camera=Camera(eye=(0.0, 0.0, 0.5), rotate_x=-80.0, near=0.1),
                 state={"modelViewProj": "MODELVIEW_PROJECTION"},
                 uniforms={"scale": (40.0,), "repeat": (40.0,)},
                 textures={"decal": TextureSpec(str(texture), filt)})  # fmt: skip


def case_minification(backends: Sequence[str], ctx: Any = None, size: int = 96,
                      folder: Path | None = None) -> Case:  # fmt: skip

    case = Case("minification", "texture minification without mipmaps (aliasing)", "")
    with tempfile.TemporaryDirectory() as tmp:
        tex = checkerboard(Path(folder or tmp) / "checker.png")
        base = floor_scene(tex, size, "linear")
        pair = programs(base.vertex, base.fragment)
        ref = render(base, pair, "numpy", precision="float32", spp=64).image
        for backend, prec in _backends(backends):
            if prec != "float32":
                continue
            parts = []
            for filt, spp in (("linear", 1), ("mipmap", 1), ("linear", 16)):
                scene = floor_scene(tex, size, filt)
                r = render(scene, pair, backend, precision=prec, spp=spp, ctx=ctx)
                s = score(r.image, ref)
                parts.append(f"{filt} {spp}spp RMSE {s.rmse:.1f} (max {s.max_abs})")
            case.outcomes.append(Outcome(f"{_name(backend, prec)} (floor, {size}²)",
                                         "; ".join(parts)))  # fmt: skip
    case.finding = (
        "Towards the horizon many texels fall in one pixel: linear filtering without mipmaps "
        "reads 4 of them and aliases (moiré, errors over 100 levels against the 64-sample "
        "reference); mipmapping averages them (the far floor turns grey, as it should) and "
        "cuts the error several times; 16 samples of linear filtering still alias where "
        "more than 16 texels share a pixel."
    )
    return case


# ----------------------------------------------------------------------------- report


def run_cases(backends: Sequence[str], ctx: Any = None) -> list[Case]:
    return [
        case_beckmann(backends, ctx),
        case_pow(backends),
        case_grazing(backends, ctx),
        case_poles(backends, ctx),
        case_near_plane(backends, ctx),
        case_subpixel(backends, ctx),
        case_minification(backends, ctx),
    ]


def markdown_lines(cases: Sequence[Case]) -> list[str]:
    out: list[str] = []
    for c in cases:
        out += [f"### {c.title}", "", c.finding, "", "| backend | produces | `--check` |",
                "|---|---|---|"]  # fmt: skip
        for o in c.outcomes:
            out.append(f"| {o.backend} | {o.produced} | {o.check or '–'} |")
        out.append("")
    return out


def report_lines(backends: Sequence[str], ctx: Any = None) -> list[str]:
    """The bench report's stability section (markdown), or a line saying why there is none."""
    if not LAB.is_dir() or not UNGUARDED.is_dir():
        return [f"(not run: the lab's shaders are not at {LAB}; run from a source checkout)"]
    return markdown_lines(run_cases(backends, ctx))
