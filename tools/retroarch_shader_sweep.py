"""Every single-pass shader of libretro/common-shaders that cgc accepts, run as ``cgpy run
SHADER.cg --input FRAME.png`` runs it: one pass, as RetroArch loads a bare shader (issue 12,
"every cgc-accepted single-pass shader of common-shaders runs without error").

    PYTHONPATH=. python3 tools/retroarch_shader_sweep.py [--corpus DIR] [--match SUBSTRING ...]
                                                         [--workers N] [--json OUT.json]
                                                         [--no-docs]

A shader is in the sweep when cgc accepts both of its entries (``main_vertex`` in ``glslv``,
``main_fragment`` in ``glslf``, with ``-DPARAMETER_UNIFORM`` as RetroArch compiles them; the
verdicts are ``benchmarks/corpus_check.py``'s, cached).  Each is drawn by cgpy's chain runner
on both backends over two frames of ``tools/retroarch_sweep.py``'s 64x48 sprite scene in
RetroArch's 256x256 frame texture, to the shader's own viewport (the frame's size: a bare
shader has no scale), frame counts 0 and 1; the last frame is judged:

* ``error``: a cgpy diagnostic (cgc accepts the shader, so cgpy should too);
* ``internal``: any other exception;
* ``timeout``: over ``TIME_LIMIT`` seconds for both backends;
* ``nan``: the NumPy backend's fragment colour is not finite somewhere (the 8-bit picture hides
  it: this looks at the float colour before it is stored);
* ``black``: a backend's picture is black everywhere while NVIDIA's Cg runtime, driven as
  RetroArch drives it (``cgpy.oracle.cg_chain``), draws something of the same chain;
* ``ok`` otherwise.

Each shader runs in a child process of its own (a crash or a hang stays a row).  The figures go
into docs/retroarch.md between the ``shader-sweep`` markers.  The corpus is the mirror's export
(~/.cache/cgpy/common-shaders); its files stay out of the repository.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import multiprocessing
import re
import sys
import time
import traceback
from collections import Counter
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
START, END = "<!-- shader-sweep:start -->", "<!-- shader-sweep:end -->"
JUDGE_START, JUDGE_END = "<!-- shader-judge:start -->", "<!-- shader-judge:end -->"
PRESET_START, PRESET_END = "<!-- preset-sweep:start -->", "<!-- preset-sweep:end -->"
DEFAULT_CORPUS = Path.home() / ".cache" / "cgpy" / "common-shaders"
N_FRAMES = 2
#: wall seconds one shader may take on both backends together (the VM is shared: generous)
TIME_LIMIT = 300.0
BACKENDS = ("gpu", "numpy")
#: the viewports the pictures are judged at, times the shader's own: 1 (``cgpy run
#: SHADER.cg``'s default) and 2 (``--scale 2``; RetroArch draws a bare shader to the viewport)
SCALES = (1, 2)


def _module(name: str, path: Path) -> Any:
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def corpus_check() -> Any:
    """benchmarks/corpus_check.py (cgc's verdicts and their cache)."""
    return sys.modules.get("corpus_check") or _module(
        "corpus_check", ROOT / "benchmarks" / "corpus_check.py"
    )


def preset_sweep() -> Any:
    """tools/retroarch_sweep.py (the sprite frames, RetroArch's frame texture size)."""
    return sys.modules.get("retroarch_sweep") or _module(
        "retroarch_sweep", ROOT / "tools" / "retroarch_sweep.py"
    )


@dataclass
class Result:
    shader: str  # relative to the corpus
    verdict: str  # ok | error | internal | timeout | nan | black | cgc-rejects
    detail: str = ""
    seconds: float = 0.0
    #: per backend: "ok", "black", "error CODE", "internal NAME"
    backends: dict[str, str] | None = None
    #: against the Cg runtime: match | differ | unjudged ("" where a backend did not draw, or
    #: the sweep ran without the judge)
    pixels: str = ""
    #: the figures behind ``pixels`` (``_pixels``)
    figures: dict[str, str] | None = None


def shaders(corpus: Path, cache_path: Path | None = None) -> tuple[list[str], list[str]]:
    """(the shaders cgc accepts with both entries, the others) of the corpus, relative paths.
    Every ``.cg`` is asked, not only those whose text names the entries: the blur shaders
    define ``main_vertex`` in a header they include."""
    cc = corpus_check()
    cache = cc.CgcCache(cache_path or cc.DEFAULT_CACHE)
    by_file: dict[str, dict[str, bool]] = {}
    for path in sorted(corpus.rglob("*.cg")):
        if ".git" in path.parts:
            continue
        rel = path.relative_to(corpus).as_posix()
        for entry, stage in cc.LIBRETRO_ENTRIES.items():
            prog = cc.Program("libretro", path, rel, entry, stage, cc.LIBRETRO_DEFINES)
            by_file.setdefault(rel, {})[entry] = cache.verdict(prog).accepted
    cache.save()
    accepted = sorted(f for f, e in by_file.items()
                      if e.get("main_vertex") and e.get("main_fragment"))  # fmt: skip
    others = sorted(set(by_file) - set(accepted))
    return accepted, others


def frames(n: int = N_FRAMES) -> list[np.ndarray]:
    return list(preset_sweep().sprite_frames(n))


def _draw(path: Path, backend: str, pictures: list[np.ndarray],
          scale: int = 1) -> tuple[np.ndarray, Any]:  # fmt: skip
    """The chain runner's last picture (top row first) and, on the NumPy backend, its last
    pass's float colour; to the shader's own viewport times ``scale``."""
    from cgpy.runtime.chain.runner import ChainRunner
    from cgpy.runtime.chain.spec import ChainSpec

    chain = ChainSpec.single(str(path))
    h, w = pictures[0].shape[:2]
    texture = preset_sweep().retroarch_texture_size((w, h))
    runner = ChainRunner(chain, (w, h), _viewport(chain, (w, h), scale), backend=backend,
                         texture_size=texture)  # fmt: skip
    try:
        bottom_up = [np.ascontiguousarray(f[::-1]) for f in pictures]
        last = None
        for image in runner.render(bottom_up):
            last = image
        assert last is not None
        color = None
        if backend == "numpy":
            fb = runner.passes[-1].runner.framebuffer
            color = None if fb is None else np.asarray(fb.color).copy()
        return np.ascontiguousarray(np.asarray(last)[::-1]), color
    finally:
        runner.release()


def _viewport(chain: Any, frame: tuple[int, int], scale: int) -> tuple[int, int]:
    """The shader's own viewport (``cgpy run``'s default: the frame's size for a bare shader),
    ``scale`` times over, as ``--scale`` gives it."""
    from cgpy.runtime.chain.plan import natural_viewport

    w, h = natural_viewport(chain, frame)
    return w * scale, h * scale


def _judge(path: Path, pictures: list[np.ndarray], scale: int = 1) -> tuple[Any, str]:
    """NVIDIA's Cg runtime's last picture of the shader drawn as RetroArch's last pass (into
    the window, at the viewport ``_draw`` draws to), and "" ; or None and why it has none (no
    runtime here, or the runtime rejects the shader: E3700 with cgc's complaint)."""
    from cgpy.core.diagnostics import CgError
    from cgpy.oracle.cg_chain import CgChainOracle, unavailable_reason
    from cgpy.runtime.chain.spec import ChainSpec

    why = unavailable_reason()
    if why is not None:
        return None, f"no judge: {why}"
    chain = ChainSpec.single(str(path))
    h, w = pictures[0].shape[:2]
    texture = preset_sweep().retroarch_texture_size((w, h))
    try:
        run = CgChainOracle(chain).render(pictures, texture_size=texture,
                                          output_size=_viewport(chain, (w, h), scale))  # fmt: skip
    except CgError as e:
        return None, preset_sweep().rejection(e)
    return run.frames[-1], ""


def _judge_nonfinite(path: Path, pictures: list[np.ndarray]) -> int | None:
    """How many pixels NVIDIA's Cg runtime leaves non-finite in the same pass drawn into a
    float framebuffer (``source`` x1, ``float_framebuffer``, read back as float): a NaN that
    cgc's code computes too is the shader's, not cgpy's.  None when it cannot tell."""
    from cgpy.core.diagnostics import CgError
    from cgpy.oracle.cg_chain import CgChainOracle, unavailable_reason
    from cgpy.runtime.chain.spec import ChainSpec, PassSpec

    if unavailable_reason() is not None:
        return None
    one = PassSpec(shader=str(path), scale_type_x="source", scale_type_y="source",
                   float_framebuffer=True)  # fmt: skip
    chain = ChainSpec(passes=(one,))
    h, w = pictures[0].shape[:2]
    texture = preset_sweep().retroarch_texture_size((w, h))
    try:
        run = CgChainOracle(chain).render(pictures, texture_size=texture, output_size=(w, h),
                                          dump=True)  # fmt: skip
    except CgError:
        return None
    if not run.passes or not run.passes[-1]:
        return None
    color = run.passes[-1][0]
    return int((~np.isfinite(color)).any(axis=-1).sum())


def _share_compiles() -> None:
    """Let both backends' runners of this process take one compile of each pass (the
    programs do not depend on the backend; the blur shaders take seconds each)."""
    import cgpy.runtime.chain.runner as runner_module

    original = runner_module.compile_pass
    if getattr(original, "shared", False):
        return
    memo: dict[tuple, Any] = {}

    def compile_pass(spec: Any, defines: dict[str, str], *rest: Any, **options: Any) -> Any:
        # ``rest``: the include folders, the pass's number and whatever else compile_pass
        # takes, all hashable but the folders
        key = (spec, tuple(sorted(defines.items())),
               tuple(tuple(r) if isinstance(r, list) else r for r in rest),
               tuple(sorted(options.items())))  # fmt: skip
        if key not in memo:
            memo[key] = original(spec, defines, *rest, **options)
        return memo[key]

    compile_pass.shared = True  # type: ignore[attr-defined]
    runner_module.compile_pass = compile_pass  # type: ignore[assignment]


def check_one(corpus: Path, rel: str, judge: bool = True) -> Result:
    """One shader on both backends (in this process); with ``judge``, their pictures compared
    with the Cg runtime's at every viewport of ``SCALES``."""
    from cgpy.core.diagnostics import CgError

    _share_compiles()

    path = corpus / rel
    pictures = frames()
    t0 = time.perf_counter()
    per: dict[str, str] = {}
    problems: list[tuple[str, str]] = []
    black: list[str] = []
    drawn: dict[str, np.ndarray] = {}  # the backends that drew, their pictures at scale 1
    for backend in BACKENDS:
        try:
            image, color = _draw(path, backend, pictures)
        except CgError as e:
            first = _first_error(e)
            per[backend] = f"error {first.code}"
            where = f"{Path(first.span.file).name}:{first.span.line}: " if first.span else ""
            problems.append(("error", f"{backend}: {first.code} {where}{first.message}"[:300]))
            continue
        except Exception as e:  # noqa: BLE001 - an internal error is a row of the sweep
            per[backend] = f"internal {type(e).__name__}"
            tb = traceback.extract_tb(e.__traceback__)[-1]
            problems.append(("internal", f"{backend}: {type(e).__name__}: {str(e)[:200]} "
                             f"({Path(tb.filename).name}:{tb.lineno})"))  # fmt: skip
            continue
        drawn[backend] = image
        if color is not None and not np.isfinite(color).all():
            bad = int((~np.isfinite(color)).any(axis=-1).sum())
            theirs = _judge_nonfinite(path, pictures)
            what = f"{bad} of {color.shape[0] * color.shape[1]} pixels not finite"
            if theirs:  # cgc's code computes them too: the shader's NaN, not cgpy's
                per[backend] = f"ok ({what}; the Cg runtime: {theirs})"
                continue
            per[backend] = "nan"
            judge_says = "the Cg runtime: none" if theirs == 0 else "unjudged"
            problems.append(("nan", f"{backend}: {what} ({judge_says})"))
            continue
        if image[..., :3].max() == 0:
            black.append(backend)
            per[backend] = "black"
            continue
        per[backend] = "ok"
    theirs_1x, why = _judge(path, pictures) if drawn and judge else (None, "")
    if black and not problems:
        if theirs_1x is not None and theirs_1x[..., :3].max() > 0:
            problems.append(("black", f"{', '.join(black)}: all black where the Cg runtime "
                             "draws"))  # fmt: skip
        elif theirs_1x is None:
            per = {b: (v + " (unjudged)" if v == "black" else v) for b, v in per.items()}
    pixels, figures = "", None
    if drawn and judge:
        pixels, figures = _pixels(path, pictures, drawn, theirs_1x, why)
    seconds = time.perf_counter() - t0
    if not problems:
        return Result(rel, "ok", "", seconds, per, pixels, figures)
    order = ("internal", "error", "nan", "black")
    kind = min((k for k, _ in problems), key=order.index)
    return Result(rel, kind, "; ".join(d for _, d in problems), seconds, per, pixels, figures)


def _pixels(path: Path, pictures: list[np.ndarray], drawn: dict[str, np.ndarray],
            theirs_1x: Any, why: str) -> tuple[str, dict[str, str]]:  # fmt: skip
    """The pixel verdict (``match``, ``differ``, ``unjudged``) and the figures behind it: each
    backend that drew against the Cg runtime at every scale of ``SCALES`` ("x% ≤2, max d", as
    the preset sweep compares; key "gpu", "numpy", "gpu 2x", ...), or why there is no judge
    (key "judge").  Where a backend did not draw (the row's error says why) the verdict is ""
    and the figures are those of the other."""
    ps = preset_sweep()
    if theirs_1x is None:
        return "unjudged", {"judge": why}
    figures: dict[str, str] = {}
    for scale in SCALES:
        theirs, why = (theirs_1x, "") if scale == 1 else _judge(path, pictures, scale)
        suffix = "" if scale == 1 else f" {scale}x"
        if theirs is None:  # drawn at 1x but not at this size: say so, as a difference
            figures["judge" + suffix] = why
            continue
        for backend in BACKENDS:
            if backend not in drawn:
                continue
            try:
                image = drawn[backend] if scale == 1 else _draw(path, backend, pictures, scale)[0]
            except Exception as e:  # noqa: BLE001 - drew at 1x: anything here is a row too
                figures[backend + suffix] = f"{type(e).__name__}: {str(e)[:100]}"
                continue
            figures[backend + suffix] = ps.figure(image, theirs)
    if len(drawn) < len(BACKENDS):
        return "", figures
    ok = all(ps.figure_matches(f) for f in figures.values())
    return ("match" if ok else "differ"), figures


def _child(corpus: Path, rel: str, conn: Any, judge: bool = True) -> None:
    try:
        conn.send(asdict(check_one(corpus, rel, judge)))
    except BaseException as e:  # noqa: BLE001 - whatever happens comes back as a row
        conn.send(asdict(Result(rel, "internal", f"{type(e).__name__}: {e}"[:300])))
    finally:
        conn.close()


def _context() -> Any:
    """Children forked from a fork server: a clean process, never one that already holds an
    OpenGL context (a test run's), which a forked child cannot use; the server finds this
    module through ``sys.path``.  A script that calls ``sweep`` needs the ``if __name__ ==
    "__main__":`` guard, as for any multiprocessing start method but fork."""
    for path in (str(ROOT / "tools"), str(ROOT)):
        if path not in sys.path:
            sys.path.insert(0, path)
    ctx = multiprocessing.get_context("forkserver")
    ctx.set_forkserver_preload(["numpy", "retroarch_shader_sweep"])
    return ctx


def check_isolated(corpus: Path, rel: str, limit: float = TIME_LIMIT,
                   judge: bool = True) -> Result:  # fmt: skip
    """``check_one`` in a child process, killed after ``limit`` seconds."""
    ctx = _context()
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(corpus, rel, child, judge), daemon=True)
    t0 = time.perf_counter()
    proc.start()
    child.close()
    got: dict[str, Any] | None = None
    if parent.poll(limit):
        try:
            got = parent.recv()
        except EOFError:
            got = None
    proc.join(5)
    if proc.is_alive():
        proc.kill()
        proc.join()
    if got is not None:
        return Result(**got)
    seconds = time.perf_counter() - t0
    if seconds >= limit:
        return Result(rel, "timeout", f"over {limit:.0f} s", seconds)
    return Result(rel, "internal", f"the child died (exit {proc.exitcode})", seconds)


def sweep(corpus: Path, rels: list[str], workers: int = 1, progress: bool = False,
          limit: float = TIME_LIMIT, judge: bool = True) -> list[Result]:  # fmt: skip
    from concurrent.futures import ThreadPoolExecutor

    out: list[Result] = []
    with ThreadPoolExecutor(max(1, workers)) as pool:
        for r in pool.map(lambda rel: check_isolated(corpus, rel, limit, judge), rels):
            out.append(r)
            if progress:
                figures = "; ".join(f"{k}: {v}" for k, v in (r.figures or {}).items())
                print(f"{r.seconds:6.1f} s {r.verdict:8s} {r.pixels or '-':8s} {r.shader} "
                      f"{r.detail} {figures}", flush=True)  # fmt: skip
    return out


# ------------------------------------------------------------------------- the presets


@dataclass
class PresetRow:
    preset: str  # relative to the corpus
    verdict: str  # ok | rejected (the preset reader) | error (a pass does not compile)
    #: for a failing pass: its shader, cgpy's first error, and whether cgc accepts it
    detail: str = ""
    cgc_accepts: bool | None = None


def _first_error(e: Any) -> Any:
    """The first diagnostic of a CgError that is not the chain's own E3610 wrapper."""
    errors = [d for d in e.diagnostics if d.is_error]
    inner = [d for d in errors if d.code != "E3610"]
    return (inner or errors or e.diagnostics)[0]


def _where(d: Any, corpus: Path) -> str:
    if d.span is None:
        return ""
    try:
        name = Path(d.span.file).resolve().relative_to(corpus.resolve()).as_posix()
    except ValueError:
        name = Path(d.span.file).name
    return f"{name}:{d.span.line}: "


def check_preset(corpus: Path, rel: str, cache: Any, seen: dict[tuple, str | None]) -> PresetRow:
    """Whether cgpy loads the preset and compiles every pass for both backends (the GLSL too),
    as ``cgpy run`` would before drawing.  ``seen`` caches a (shader, defines) pair's
    outcome."""
    import cgpy
    from cgpy.core.diagnostics import CgError
    from cgpy.formats.retroarch.preset import load_preset
    from cgpy.runtime.chain.programs import chain_defines

    cc = corpus_check()
    try:
        chain = load_preset(corpus / rel)
    except CgError as e:
        d = _first_error(e)
        return PresetRow(rel, "rejected", f"{d.code} {_where(d, corpus)}{d.message}"[:300])
    defines = chain_defines(chain)
    problems: list[str] = []
    accepts: list[bool] = []
    for p in chain.passes:
        key = (str(Path(p.shader).resolve()), tuple(sorted(defines)))
        if key not in seen:
            seen[key] = None
            for entry, stage in (("main_vertex", "vertex"), ("main_fragment", "fragment")):
                try:
                    prog = cgpy.compile(p.shader, entry=entry, stage=stage, defines=defines)
                    prog.glsl  # noqa: B018 - the GPU backend's text: E2901 and kin come here
                except CgError as e:
                    d = _first_error(e)
                    seen[key] = f"{entry}: {d.code} {_where(d, corpus)}{d.message}"[:300]
                    break
                except Exception as e:  # noqa: BLE001 - an internal error is a row too
                    seen[key] = f"{entry}: internal {type(e).__name__}: {e}"[:300]
                    break
        problem = seen[key]
        if problem is None:
            continue
        shader = Path(p.shader).resolve()
        try:
            shader_rel = shader.relative_to(corpus.resolve()).as_posix()
        except ValueError:
            shader_rel = shader.name
        line = f"`{shader_rel}` {problem}"
        if line in problems:
            continue
        problems.append(line)
        accepts.append(all(
            cache.verdict(cc.Program("libretro", shader, shader_rel, entry, stage,
                                     tuple(sorted(defines)))).accepted
            for entry, stage in (("main_vertex", "vertex"), ("main_fragment", "fragment"))
        ))  # fmt: skip
    if problems:
        return PresetRow(rel, "error", "; ".join(problems), all(accepts))
    return PresetRow(rel, "ok")


def presets(corpus: Path) -> list[str]:
    return sorted(p.relative_to(corpus).as_posix() for p in corpus.rglob("*.cgp")
                  if ".git" not in p.parts)  # fmt: skip


def preset_sweep_rows(corpus: Path, rels: list[str], progress: bool = False,
                      known: list[Result] | None = None) -> list[PresetRow]:  # fmt: skip
    """Every preset of ``rels``; ``known`` (the shader sweep's rows) spares compiling again
    the shaders it ran on both backends with RetroArch's plain defines."""
    cc = corpus_check()
    cache = cc.CgcCache(cc.DEFAULT_CACHE)
    seen: dict[tuple, str | None] = {}
    for r in known or []:
        if r.verdict == "ok" or (r.backends or {}).get("gpu", "").startswith("ok"):
            seen[(str((corpus / r.shader).resolve()), ("PARAMETER_UNIFORM",))] = None
    rows = []
    try:
        for rel in rels:
            row = check_preset(corpus, rel, cache, seen)
            rows.append(row)
            if progress:
                print(f"{row.verdict:8s} {rel} {row.detail}", flush=True)
    finally:
        cache.save()
    return rows


def preset_summary(rows: list[PresetRow]) -> str:
    counts = Counter(r.verdict for r in rows)
    bad = [r for r in rows if r.verdict != "ok"]
    lines = [
        f"{len(rows)} presets (`.cgp`) in common-shaders: cgpy loads and compiles every pass of "
        f"{counts.get('ok', 0)} (both entries, and the GLSL the GPU backend draws with); the "
        f"preset reader rejects {counts.get('rejected', 0)}, a pass does not compile in "
        f"{counts.get('error', 0)} (cgc rejects that pass too in "
        f"{sum(r.cgc_accepts is False for r in bad)}).",
    ]
    if bad:
        lines += ["", "| preset | cgpy | cgc accepts the pass |", "|---|---|---|"]
        for r in bad:
            cgc = {None: "—", True: "yes", False: "no"}[r.cgc_accepts]
            detail = r.detail.replace("|", "\\|")
            lines.append(f"| `{r.preset}` | {detail} | {cgc} |")
    return "\n".join(lines)


def summary(results: list[Result], rejected: int) -> str:
    counts = Counter(r.verdict for r in results)
    lines = [
        f"Of the {len(results) + rejected} `.cg` files of common-shaders, cgc accepts both "
        f"entries (`main_vertex` in glslv, `main_fragment` in glslf, `-DPARAMETER_UNIFORM`) of "
        f"{len(results)}, the sweep; the other {rejected} are headers, helpers or passes cgc "
        "rejects alone.",
        "",
        "| verdict | shaders |",
        "|---|---:|",
    ]
    for verdict in ("ok", "error", "internal", "timeout", "nan", "black"):
        lines.append(f"| {verdict} | {counts.get(verdict, 0)} |")
    bad = [r for r in results if r.verdict != "ok"]
    if bad:
        lines += ["", "| shader | verdict | what |", "|---|---|---|"]
        for r in bad:
            detail = r.detail.replace("|", "\\|")
            lines.append(f"| `{r.shader}` | {r.verdict} | {detail} |")
    return "\n".join(lines)


#: why cgpy's picture of a shader differs from the Cg runtime's, by cause: the shaders below
#: name one of these (docs/retroarch.md, "What the judge found")
CAUSES: dict[str, str] = {
    "a clipped quad": "cocktail-table scales its clip-space position (x by -1.145, y by 2), "
    "so llvmpipe clips the quad it draws; on the rows where its nearest lookups land exactly "
    "on a texel edge, the judge's clipped texture coordinates round otherwise than cgpy's, on "
    "both backends alike (1.2 % of the pixels at 1x, 0.4 % at 2x).  The same program scaled "
    "inside the view volume matches every pixel, and drawn into an FBO pass (no window) it "
    "differs the same way, so it is the clipping of the ARB program's quad, not the window.  "
    "Its `POSITION` is RetroArch's quad now (the runners turn y over after the vertex "
    "program, as Mesa does for a window; 56 % before).  Not traced further",
    "sin hash": "a hash `frac(sin(dot(uv, k)) * 43758.5)`: arbfp1's `SIN` on llvmpipe and "
    "GLSL's `sin` differ in the last bits, which the hash turns into a different noise value "
    "at 2 % of the pixels.  Not to be matched",
    "undefined locals": "the shader reads locals that only branches not taken assign (cgc warns "
    "C7050, \"might be used before being initialized\"): undefined in Cg; cgc's arbfp1 "
    "reads whatever its register held, cgpy 0.  Not to be matched",
}

#: the shaders whose pictures are known to differ from the judge's (at either scale), and the
#: cause (a key of ``CAUSES``); tests/test_retroarch_shader_sweep.py fails when one listed
#: matches, or one not listed differs
PIXEL_DIFFERENCES: dict[str, str] = {
    "misc/cocktail-table.cg": "a clipped quad",
    "mudlord/shaders/noise-mudlord.cg": "sin hash",
    "test/lab/xbr/2xbr-lv3-pass0.cg": "undefined locals",
    "xbr/shaders/xbr-lv3-multipass/xbr-lv3-pass0.cg": "undefined locals",
}


def _scale_keys(scale: int) -> tuple[str, ...]:
    suffix = "" if scale == 1 else f" {scale}x"
    return tuple(b + suffix for b in BACKENDS)


def matches_at(r: Result, scale: int) -> bool:
    """Both backends drew the shader and match the judge at this scale of ``SCALES``."""
    figures = r.figures or {}
    return r.pixels in ("match", "differ") and all(
        k in figures and preset_sweep().figure_matches(figures[k]) for k in _scale_keys(scale)
    )


def judge_summary(results: list[Result]) -> str:
    """The pixel comparison's counts and its rows that differ (docs/retroarch.md, between the
    ``shader-judge`` markers)."""
    ps = preset_sweep()
    h, w = frames(1)[0].shape[:2]
    judged = [r for r in results if r.pixels in ("match", "differ")]
    unjudged = [r for r in results if r.pixels == "unjudged"]
    undrawn = [r for r in results if not r.pixels]
    sizes = " and ".join(f"{w * k}x{h * k}" for k in SCALES)
    lines = [
        f"Of the {len(results)} shaders of the sweep, cgpy draws {len(results) - len(undrawn)} "
        f"on both backends (the {len(undrawn)} others are the errors above); the Cg "
        f"runtime, driven as RetroArch drives a bare shader (the last pass, into the window), "
        f"rejects {len(unjudged)} of those on this machine (arbvp1/arbfp1 on Mesa) and draws "
        f"{len(judged)}. Each is compared at {sizes} (the shader's own viewport, and twice it "
        f"as `--scale 2` gives it), as the preset sweep compares (a match: "
        f"{ps.MATCH_SHARE:.0f}% of the pixels within 2 levels, on both backends):",
        "",
        "| viewport | both backends match | GPU matches | NumPy matches |",
        "|---|---:|---:|---:|",
    ]
    for k in SCALES:
        gpu, cpu = _scale_keys(k)

        def ok(r: Result, key: str) -> bool:
            f = (r.figures or {}).get(key)
            return f is not None and ps.figure_matches(f)

        lines.append(f"| {w * k}x{h * k} | {sum(matches_at(r, k) for r in judged)} | "
                     f"{sum(ok(r, gpu) for r in judged)} | {sum(ok(r, cpu) for r in judged)} |")
    both = sum(r.pixels == "match" for r in judged)
    lines += ["", f"At both viewports, on both backends: {both} of {len(judged)}."]
    differ = [r for r in judged if r.pixels == "differ"]
    if differ:
        keys = [k for s in SCALES for k in _scale_keys(s)]
        lines += ["", "| shader | cause | " + " | ".join(keys) + " |",
                  "|---|---|" + "---|" * len(keys)]  # fmt: skip
        named = Counter(PIXEL_DIFFERENCES.get(r.shader, "not traced") for r in differ)

        def group(r: Result) -> tuple[int, str, str]:  # biggest groups first
            cause = PIXEL_DIFFERENCES.get(r.shader, "not traced")
            return (-named[cause], cause, r.shader)

        for r in sorted(differ, key=group):
            cells = [(r.figures or {}).get(k, (r.backends or {}).get(k, "—")) for k in keys]
            cells = [c.replace("|", "\\|") for c in cells]
            cause = PIXEL_DIFFERENCES.get(r.shader, "not traced")
            lines.append(f"| `{r.shader}` | {cause} | " + " | ".join(cells) + " |")
        lines += [""] + [f"- **{c}** ({n}): {CAUSES.get(c, 'not looked into yet')}"
                         for c, n in named.most_common()]  # fmt: skip
    if unjudged:
        why = Counter(re.sub(r"\s+", " ", (r.figures or {}).get("judge", "?")) for r in unjudged)
        lines += ["", "| the Cg runtime does not draw it | shaders |", "|---|---:|"]
        lines += [f"| {k.replace('|', chr(92) + '|')} | {n} |" for k, n in why.most_common()]
    return "\n".join(lines)


def write_doc(text: str, start: str = START, end: str = END) -> None:
    """``text`` into docs/retroarch.md between ``start`` and ``end`` (the preset sweep's writer)."""
    preset_sweep().write_doc(text, start, end)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--corpus", type=Path, default=DEFAULT_CORPUS)
    ap.add_argument("--match", nargs="*", default=None, help="shaders whose path contains these")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--limit", type=float, default=TIME_LIMIT)
    ap.add_argument("--json", type=Path, help="write every row here")
    ap.add_argument("--no-docs", action="store_true", help="print the summary only")
    ap.add_argument("--presets", action="store_true",
                    help="load every preset and compile its passes instead")
    ap.add_argument("--no-judge", action="store_true",
                    help="only whether each shader runs: no pixels against the Cg runtime")
    ap.add_argument("--from-json", type=Path,
                    help="write the docs from a --json of an earlier run instead of running")
    ap.add_argument("--known", type=Path,
                    help="with --presets: a --json of the shader sweep, whose passing shaders "
                    "need no compiling again")  # fmt: skip
    args = ap.parse_args(argv)
    if not (args.corpus / "stock.cg").is_file():
        print(f"no common-shaders in {args.corpus}: run benchmarks/get_corpus.sh")
        return 1
    if args.presets:
        names = [r for r in presets(args.corpus)
                 if not args.match or any(re.search(m, r) for m in args.match)]  # fmt: skip
        known = ([Result(**r) for r in json.loads(args.known.read_text())]
                 if args.known else None)  # fmt: skip
        prows = preset_sweep_rows(args.corpus, names, progress=True, known=known)
        if args.json:
            args.json.write_text(json.dumps([asdict(r) for r in prows], indent=1))
        text = preset_summary(prows)
        if args.no_docs or args.match:
            print(text)
        else:
            write_doc(text, PRESET_START, PRESET_END)
        return 0
    accepted, others = shaders(args.corpus)
    rels = [r for r in accepted if not args.match or any(re.search(m, r) for m in args.match)]
    if args.from_json:
        results = [Result(**r) for r in json.loads(args.from_json.read_text())]
    else:
        t0 = time.perf_counter()
        results = sweep(args.corpus, rels, args.workers, progress=True, limit=args.limit,
                        judge=not args.no_judge)  # fmt: skip
        print(f"{len(results)} shaders in {time.perf_counter() - t0:.0f} s: "
              f"{dict(Counter(r.verdict for r in results))}, pixels: "
              f"{dict(Counter(r.pixels for r in results))}")  # fmt: skip
    if args.json:
        args.json.write_text(json.dumps([asdict(r) for r in results], indent=1))
    text = summary(results, len(others))
    judged = None if args.no_judge else judge_summary(results)
    if args.no_docs or args.match:
        print(text if judged is None else f"{text}\n\n{judged}")
    else:
        write_doc(text)
        if judged is not None:
            write_doc(judged, JUDGE_START, JUDGE_END)
    return 0


if __name__ == "__main__":
    sys.exit(main())
