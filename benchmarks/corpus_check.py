"""The corpus check: every vertex/fragment program of the Cg Toolkit and of libretro's
common-shaders, judged by cgc and by cgpy.

Run: python benchmarks/corpus_check.py [--only toolkit|libretro] [--limit N] [--no-render]
                                       [--json out.json] [--show 20]

For each (file, entry, stage) it records cgc's verdict in the GLSL profile (``glslv`` /
``glslf``; libretro's programs with ``-DPARAMETER_UNIFORM`` as RetroArch builds them), cgpy's
verdict (accepted, rejected with its first error, an internal error or a time-out), whether
cgpy's GLSL passes glslangValidator, and, where both reject, whether cgpy's first error is on
cgc's line.  For each libretro file whose two programs cgpy accepts it draws a render smoke
test: the pair on a full-screen quad over a test picture, with cgpy's GPU runner and with cgc's
own GLSL (the cgc-glsl oracle), and checks that cgpy's frame has no NaN and is not all black
where cgc's frame draws something.

The programs:

* the toolkit: every ``.cg`` under ``/usr/share/doc/nvidia-cg-doc/examples`` (OpenGL and
  Direct3D), with the entries and stages its C/C++ hosts or ``.cgfx`` effects name
  (``tests/corpus/make_toolkit_manifest.py``'s rules); the programs inside ``.cgfx`` files are
  CgFX's, not checked here;
* libretro: every ``.cg`` of common-shaders (``$CGPY_COMMON_SHADERS`` or
  ``~/.cache/cgpy/common-shaders``, fetched by ``benchmarks/get_corpus.sh``) that defines
  ``main_vertex`` or ``main_fragment``.

cgc's answers are cached in ``--cache`` (keyed by the program's text, entry and stage), so a
second run only pays for cgpy.  ``tests/test_corpus_check.py`` runs a slice of this in the
default test run and the whole sweep under ``-m slow``.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import multiprocessing
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections import Counter
from collections.abc import Iterable, Iterator
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "tests"), str(ROOT / "tests" / "corpus")]

TOOLKIT = Path("/usr/share/doc/nvidia-cg-doc/examples")
DEFAULT_COMMON_SHADERS = Path.home() / ".cache" / "cgpy" / "common-shaders"
DEFAULT_CACHE = Path.home() / ".cache" / "cgpy" / "corpus-check-cgc.json"
PROFILE = {"vertex": "glslv", "fragment": "glslf"}
LIBRETRO_ENTRIES = {"main_vertex": "vertex", "main_fragment": "fragment"}
LIBRETRO_DEFINES = ("PARAMETER_UNIFORM",)
#: CPU seconds cgpy may take on one program before it counts as a time-out (CPU time, not
#: wall time: on a loaded machine a program waits for the processor too)
TIME_LIMIT = 10


#: every disagreement with cgc still open, with its reason (tests/test_corpus_check.py holds
#: each one to still disagree; docs/compatibility.md lists them)
KNOWN: dict[str, str] = {
    **{
        f"libretro/{f}:{e}": (
            "render smoke test: non-finite pixels in the NumPy backend's check mode: a pow of "
            "a colour component that the shader's colour matrix makes negative; NVIDIA's Cg "
            "runtime computes the same NaN and writes 0 there (cgpy's pictures equal the "
            "judge's: tests/oracle/test_retroarch_sweep.py), so the smoke test's NaN check "
            "judges the shader, not cgpy"
        )
        for f in (
            "handheld/shaders/color/gba-color.cg", "handheld/shaders/color/nds-color.cg",
            "handheld/shaders/color/palm-color.cg", "handheld/shaders/color/psp-color.cg",
            "misc/natural-vision.cg",
        )
        for e in ("main_vertex", "main_fragment")
    },
}  # fmt: skip


def common_shaders_root() -> Path:
    return Path(os.environ.get("CGPY_COMMON_SHADERS", DEFAULT_COMMON_SHADERS))


@dataclass(frozen=True)
class Program:
    """One (file, entry, stage) of the corpus."""

    origin: str  # "toolkit" | "libretro"
    path: Path
    rel: str
    entry: str
    stage: str
    defines: tuple[str, ...] = ()

    @property
    def id(self) -> str:
        return f"{self.origin}/{self.rel}:{self.entry}"


# ------------------------------------------------------------------------- the programs


def toolkit_programs(root: Path = TOOLKIT) -> list[Program]:
    """Every vertex/fragment program of the toolkit's ``.cg`` files that a host names."""
    from make_toolkit_manifest import cgfx_entries, functions_of, host_entries

    found: list[Program] = []
    if not root.is_dir():
        return found
    for path in sorted(root.rglob("*.cg")):
        functions = functions_of(path.read_text(errors="replace"))
        entries = host_entries(path.parent, functions) or cgfx_entries(
            path.parent, path.name, functions
        )
        rel = path.relative_to(root).as_posix()
        for entry, stage in sorted(entries.items()):
            if stage in PROFILE:
                found.append(Program("toolkit", path, rel, entry, stage))
    return found


def libretro_programs(root: Path | None = None) -> list[Program]:
    """Every ``main_vertex``/``main_fragment`` of common-shaders' ``.cg`` files."""
    root = root or common_shaders_root()
    found: list[Program] = []
    if not root.is_dir():
        return found
    for path in sorted(root.rglob("*.cg")):
        if ".git" in path.parts:
            continue
        text = path.read_text(errors="replace")
        rel = path.relative_to(root).as_posix()
        for entry, stage in LIBRETRO_ENTRIES.items():
            if re.search(rf"\b{entry}\s*\(", text):
                found.append(Program("libretro", path, rel, entry, stage, LIBRETRO_DEFINES))
    return found


# ------------------------------------------------------------------------- cgc, cached


@dataclass
class CgcVerdict:
    accepted: bool
    error_line: int | None = None
    error: str = ""
    glsl: str = ""


def _cgc_key(prog: Program) -> str:
    text = prog.path.read_bytes()
    parts = [str(prog.path.parent).encode(), text, prog.entry.encode(), prog.stage.encode()]
    parts += [d.encode() for d in prog.defines]
    return hashlib.sha256(b"\0".join(parts)).hexdigest()


_CGC_ERROR = re.compile(r"\((\d+)\) : (?:fatal )?error (C\d+): (.*)$")


def run_cgc(prog: Program) -> CgcVerdict:
    with tempfile.TemporaryDirectory(prefix="cgc-") as tmp:
        out = Path(tmp) / "out.glsl"
        cmd = ["cgc", "-profile", PROFILE[prog.stage], "-po", "version=150", "-entry", prog.entry]
        cmd += [f"-D{d}" for d in prog.defines] + ["-o", str(out), prog.path.name]
        try:
            proc = subprocess.run(
                cmd, capture_output=True, text=True, errors="replace", cwd=prog.path.parent,
                timeout=60,
            )  # fmt: skip
        except subprocess.TimeoutExpired:
            return CgcVerdict(False, None, "cgc timed out")
        first = None
        for line in (proc.stdout + proc.stderr).splitlines():
            m = _CGC_ERROR.search(line.strip())
            if m and Path(line.split("(", 1)[0]).name == prog.path.name:
                first = m
                break
            if m and first is None:
                first = m
                break
        accepted = proc.returncode == 0 and first is None
        if accepted:
            return CgcVerdict(True, glsl=out.read_text(errors="replace") if out.is_file() else "")
        if first is None:
            return CgcVerdict(False, None, f"exit {proc.returncode}")
        return CgcVerdict(False, int(first.group(1)), f"{first.group(2)}: {first.group(3)}")


class CgcCache:
    def __init__(self, path: Path) -> None:
        self.path = path
        self.data: dict[str, dict[str, Any]] = {}
        if path.is_file():
            try:
                self.data = json.loads(path.read_text())
            except ValueError:
                self.data = {}

    def verdict(self, prog: Program) -> CgcVerdict:
        key = _cgc_key(prog)
        if key not in self.data:
            self.data[key] = asdict(run_cgc(prog))
        return CgcVerdict(**self.data[key])

    def save(self) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        tmp = self.path.with_suffix(".tmp")
        tmp.write_text(json.dumps(self.data))
        tmp.replace(self.path)


# ------------------------------------------------------------------------- cgpy


@dataclass
class CgpyVerdict:
    verdict: str  # "accept" | "reject" | "internal" | "timeout"
    code: str = ""
    error_line: int | None = None
    message: str = ""
    glslang: str = ""  # "valid" | "invalid: ..." | "" (not compiled)
    seconds: float = 0.0


class _Timeout(Exception):
    pass


def _alarm(signum: int, frame: Any) -> None:
    raise _Timeout()


def glslang_verdict(text: str, stage: str) -> str:
    tool = shutil.which("glslangValidator")
    if tool is None:
        return "unchecked (no glslangValidator)"
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / ("shader.vert" if stage == "vertex" else "shader.frag")
        path.write_text(text)
        r = subprocess.run([tool, str(path)], capture_output=True, text=True, timeout=60)
    if r.returncode == 0:
        return "valid"
    errors = [ln for ln in r.stdout.splitlines() if "ERROR" in ln]
    return "invalid: " + (errors[0] if errors else r.stdout.strip()[:200])


def cgpy_verdict(prog: Program, validate: bool = True) -> CgpyVerdict:
    import cgpy
    from cgpy.core.diagnostics import CgError

    signal.signal(signal.SIGPROF, _alarm)
    signal.setitimer(signal.ITIMER_PROF, TIME_LIMIT)
    start = time.perf_counter()
    try:
        compiled = cgpy.compile(
            prog.path, entry=prog.entry, stage=prog.stage, defines={d: "1" for d in prog.defines}
        )
        glsl = compiled.glsl
        signal.setitimer(signal.ITIMER_PROF, 0)
        seconds = time.perf_counter() - start
        return CgpyVerdict(
            "accept", glslang=glslang_verdict(glsl, prog.stage) if validate else "",
            seconds=seconds,
        )  # fmt: skip
    except CgError as e:
        first = next((d for d in e.diagnostics if d.is_error), None)
        if first is None:
            return CgpyVerdict("internal", "CgError", None, "a CgError without an error")
        line = first.span.line if first.span is not None else None
        text = first.message.splitlines()[0] if first.message else ""
        return CgpyVerdict("reject", first.code, line, text, seconds=time.perf_counter() - start)
    except _Timeout:
        return CgpyVerdict("timeout", "timeout", None, f"over {TIME_LIMIT} s of CPU time")
    except RecursionError:
        return CgpyVerdict("internal", "RecursionError", None, "")
    except Exception as e:  # noqa: BLE001 - an internal error is a result here
        return CgpyVerdict("internal", type(e).__name__, None, str(e).splitlines()[0][:200])
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)


def _judge(args: tuple[Program, bool]) -> CgpyVerdict:
    return cgpy_verdict(*args)


# ------------------------------------------------------------------------- the render smoke test


@dataclass
class RenderVerdict:
    verdict: str  # "ok" | "nan" | "black" | "error"
    detail: str = ""
    cgc_draws: bool | None = None


#: RetroArch's inputs for a 64x64 source drawn at 128x128
SIZE = 64
_LIBRETRO_UNIFORMS: dict[str, Any] = {
    "video_size": (SIZE, SIZE),
    "texture_size": (SIZE, SIZE),
    "output_size": (2 * SIZE, 2 * SIZE),
    "frame_count": 1.0,
    "frame_direction": 1.0,
}
#: the quad's corners are ±0.5: this matrix spreads it over the viewport
_MVP = ((2.0, 0, 0, 0), (0, 2.0, 0, 0), (0, 0, 1.0, 0), (0, 0, 0, 1.0))


def _test_picture(path: Path) -> None:
    import numpy as np

    from cgpy.runtime.assets.images import write_png

    y, x = np.mgrid[0:SIZE, 0:SIZE]
    rgb = np.stack([x * 4, y * 4, ((x // 8 + y // 8) % 2) * 255], axis=-1)
    rgba = np.concatenate([rgb, np.full((SIZE, SIZE, 1), 255)], axis=-1).astype(np.uint8)
    write_png(str(path), rgba)


def _scene_for(vertex: Program, fragment: Program, picture: Path, programs: Any) -> Any:
    from cgpy.runtime.host.scene import Scene

    uniforms: dict[str, Any] = {}
    textures: dict[str, Any] = {}
    from cgpy.ir.types import MatrixType, SamplerType
    from cgpy.runtime.host.params import TextureSpec, flatten_value

    for prog in programs:
        for var in prog.uniforms():
            name = var.cg_name
            leaf = name.rsplit(".", 1)[-1]
            if isinstance(var.type, SamplerType):
                textures[name] = TextureSpec(str(picture), "linear", "clamp")
            elif leaf in _LIBRETRO_UNIFORMS:
                uniforms[name] = flatten_value(
                    list(_LIBRETRO_UNIFORMS[leaf])
                    if isinstance(_LIBRETRO_UNIFORMS[leaf], tuple)
                    else _LIBRETRO_UNIFORMS[leaf]
                )
            elif isinstance(var.type, MatrixType) and (var.type.rows, var.type.cols) == (4, 4):
                uniforms[name] = flatten_value([list(r) for r in _MVP])
    return Scene(
        vertex=str(vertex.path), fragment=str(fragment.path),
        vertex_entry=vertex.entry, fragment_entry=fragment.entry,
        mesh="quad", size=(2 * SIZE, 2 * SIZE), clear=(0.0, 0.0, 0.0),
        uniforms=uniforms, textures=textures,
    )  # fmt: skip


def render_smoke(vertex: Program, fragment: Program, ctx: Any, workdir: Path) -> RenderVerdict:
    """cgpy's GPU frame of the pair: finite and not all black where cgc's frame is not."""
    import numpy as np

    from cgpy.core.diagnostics import CgError
    from cgpy.oracle import open_oracle
    from cgpy.runtime.gpu.gl import GPUSceneRenderer
    from cgpy.runtime.host.params import compile_programs

    picture = workdir / "picture.png"
    if not picture.is_file():
        _test_picture(picture)
    try:
        try:  # the parameters' defaults as macros, as RetroArch without a preset
            v, f, _ = compile_programs(str(vertex.path), str(fragment.path), vertex.entry,
                                       fragment.entry)  # fmt: skip
        except CgError:  # a pass that only compiles with its parameters as uniforms
            macros = {d: "1" for d in vertex.defines}
            v, f, _ = compile_programs(str(vertex.path), str(fragment.path), vertex.entry,
                                       fragment.entry, macros)  # fmt: skip
        scene = _scene_for(vertex, fragment, picture, (v, f))
        gpu = GPUSceneRenderer(scene, v, f, ctx=ctx)
    except CgError as e:
        return RenderVerdict("error", e.render().splitlines()[0][:200])
    except Exception as e:  # noqa: BLE001 - reported, not raised
        return RenderVerdict("error", f"{type(e).__name__}: {str(e)[:200]}")
    cgc_draws: bool | None = None
    try:
        frame = next(iter(gpu.frames()))
        mine = gpu.render_result(frame).image
        try:
            oracle = open_oracle("cgc-glsl", scene, ctx=ctx)
            try:
                theirs = oracle.render_result(frame).image
            finally:
                oracle.release()
            cgc_draws = bool(np.asarray(theirs)[..., :3].max() > 0)
        except Exception as e:  # noqa: BLE001 - cgc's GLSL may not draw: black is not judged
            if os.environ.get("CGPY_CORPUS_DEBUG"):
                print(f"cgc-glsl: {type(e).__name__}: {e}", file=sys.stderr)
    except Exception as e:  # noqa: BLE001 - reported, not raised
        return RenderVerdict("error", f"{type(e).__name__}: {str(e)[:200]}")
    finally:
        gpu.release()
    arr = np.asarray(mine)
    try:
        nonfinite = _nonfinite(scene, v, f)
    except Exception as e:  # noqa: BLE001 - reported, not raised
        return RenderVerdict("error", f"NumPy backend: {type(e).__name__}: {str(e)[:200]}")
    if nonfinite is not None:
        return RenderVerdict("nan", nonfinite, cgc_draws)
    if arr[..., :3].max() == 0 and cgc_draws:
        return RenderVerdict("black", "all black where cgc's GLSL draws", cgc_draws)
    return RenderVerdict("ok", "", cgc_draws)


def _nonfinite(scene: Any, v: Any, f: Any) -> str | None:
    """The NumPy backend in check mode (16x16) finds the NaN and inf that an 8-bit frame
    hides: where a pixel's colour is not finite, what it says, else None."""
    from dataclasses import replace

    from cgpy.runtime.cpu.runner import CPUSceneRenderer
    from cgpy.runtime.nonfinite import FINITE

    small = replace(scene, size=(16, 16))
    cpu = CPUSceneRenderer(small, v, f, check=True)
    try:
        report = cpu.render_result(next(iter(cpu.frames()))).nonfinite
    finally:
        cpu.release()
    if report is None:
        return None
    bad = int(((report.kind != FINITE) & report.covered).sum())
    return f"{bad} of 256 pixels not finite (NumPy backend, check mode)" if bad else None


# ------------------------------------------------------------------------- the sweep


@dataclass
class Row:
    program: Program
    cgc: CgcVerdict
    cgpy: CgpyVerdict
    render: RenderVerdict | None = None

    @property
    def agrees(self) -> bool:
        return (self.cgpy.verdict == "accept") == self.cgc.accepted

    @property
    def same_line(self) -> bool | None:
        if self.cgc.accepted or self.cgpy.verdict != "reject":
            return None
        return self.cgpy.error_line == self.cgc.error_line

    def problem(self) -> str | None:
        """What is wrong with this row, or None."""
        c, m = self.cgc, self.cgpy
        if m.verdict in ("internal", "timeout"):
            return f"{m.verdict}: {m.code} {m.message}"
        if c.accepted and m.verdict != "accept":
            return f"cgc accepts, cgpy rejects: line {m.error_line}: {m.code} {m.message}"
        if not c.accepted and m.verdict == "accept":
            return f"cgc rejects ({c.error_line}: {c.error}), cgpy accepts"
        if m.verdict == "accept" and m.glslang and m.glslang != "valid":
            return f"GLSL fails glslangValidator: {m.glslang}"
        if self.same_line is False:
            return f"first error on line {m.error_line} ({m.code}), cgc's on {c.error_line}"
        if self.render is not None and self.render.verdict != "ok":
            return f"render: {self.render.verdict} {self.render.detail}"
        return None


@dataclass
class Report:
    rows: list[Row] = field(default_factory=list)

    def figures(self, origin: str) -> dict[str, int]:
        rows = [r for r in self.rows if r.program.origin == origin]
        acc = [r for r in rows if r.cgc.accepted]
        rej = [r for r in rows if not r.cgc.accepted]
        rendered = [r for r in rows if r.render is not None]
        return {
            "programs": len(rows),
            "cgc_accepts": len(acc),
            "cgpy_accepts_of_those": sum(r.cgpy.verdict == "accept" for r in acc),
            "glsl_valid": sum(r.cgpy.glslang == "valid" for r in acc),
            "cgc_rejects": len(rej),
            "cgpy_rejects_of_those": sum(r.cgpy.verdict == "reject" for r in rej),
            "same_first_line": sum(bool(r.same_line) for r in rej),
            "internal": sum(r.cgpy.verdict == "internal" for r in rows),
            "timeout": sum(r.cgpy.verdict == "timeout" for r in rows),
            "render_pairs": len(rendered) // 2,
            "render_ok": sum(r.render.verdict == "ok" for r in rendered if r.render) // 2,
        }

    def problems(self) -> list[tuple[Row, str]]:
        return [(r, p) for r in self.rows if (p := r.problem()) is not None]


def select(programs: list[Program], only: str | None, limit: int | None) -> list[Program]:
    if only:
        programs = [p for p in programs if p.origin == only]
    if limit is not None:
        programs = programs[:limit]
    return programs


def pairs(rows: Iterable[Row]) -> Iterator[tuple[Row, Row]]:
    """The libretro files whose two programs cgpy and cgc both accept."""
    by_file: dict[Path, dict[str, Row]] = {}
    for r in rows:
        if r.program.origin == "libretro":
            by_file.setdefault(r.program.path, {})[r.program.stage] = r
    for stages in by_file.values():
        v, f = stages.get("vertex"), stages.get("fragment")
        if v and f and all(x.cgc.accepted and x.cgpy.verdict == "accept" for x in (v, f)):
            yield v, f


def sweep(
    programs: list[Program],
    cache: CgcCache,
    *,
    workers: int = 1,
    validate: bool = True,
    render: bool = True,
    progress: bool = False,
) -> Report:
    report = Report()
    cgc = [cache.verdict(p) for p in programs]
    cache.save()
    jobs = [(p, validate) for p in programs]
    mine: list[CgpyVerdict] = []
    with multiprocessing.get_context("fork").Pool(workers, maxtasksperchild=50) as pool:
        for i, verdict in enumerate(pool.imap(_judge, jobs, chunksize=2)):
            mine.append(verdict)
            if progress and i % 50 == 49:
                print(f"cgpy: {i + 1}/{len(jobs)}", file=sys.stderr, flush=True)
    report.rows = [Row(p, c, m) for p, c, m in zip(programs, cgc, mine, strict=True)]
    if render:
        from cgpy.core.diagnostics import CgError
        from cgpy.runtime.gpu.gl import create_context

        try:
            ctx = create_context()
        except CgError as e:  # no OpenGL here: the rows keep render None
            print(f"no render smoke test: {e.render()}", file=sys.stderr)
            return report
        with tempfile.TemporaryDirectory(prefix="corpus-render-") as tmp:
            for v, f in pairs(report.rows):
                verdict = render_smoke(v.program, f.program, ctx, Path(tmp))
                v.render = f.render = verdict
                if progress:
                    print(f"render {v.program.rel}: {verdict.verdict}", file=sys.stderr)
    return report


def print_report(report: Report, show: int) -> None:
    for origin in ("toolkit", "libretro"):
        print(origin, json.dumps(report.figures(origin)))
    problems = report.problems()
    kinds = Counter(p.split(":")[0] for _, p in problems)
    print(f"{len(problems)} disagreements: {dict(kinds)}")
    codes = Counter(
        f"{r.cgpy.verdict} {r.cgpy.code}" for r, _ in problems if r.cgpy.verdict != "accept"
    )
    for code, n in codes.most_common():
        print(f"  {n:4d}  {code}")
    for row, p in problems[:show]:
        print(f"- {row.program.id} ({row.program.stage}): {p}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", choices=("toolkit", "libretro"))
    ap.add_argument("--limit", type=int)
    ap.add_argument("--match", help="only programs whose id contains this")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--no-render", action="store_true")
    ap.add_argument("--no-validate", action="store_true")
    ap.add_argument("--cache", type=Path, default=DEFAULT_CACHE)
    ap.add_argument("--json", type=Path, help="write every row here")
    ap.add_argument("--show", type=int, default=40)
    args = ap.parse_args(argv)
    programs = select(toolkit_programs() + libretro_programs(), args.only, None)
    if args.match:
        programs = [p for p in programs if args.match in p.id]
    if args.limit is not None:
        programs = programs[: args.limit]
    if not programs:
        print("no programs: install nvidia-cg-doc and run benchmarks/get_corpus.sh")
        return 1
    report = sweep(
        programs, CgcCache(args.cache), workers=args.workers, validate=not args.no_validate,
        render=not args.no_render, progress=True,
    )  # fmt: skip
    print_report(report, args.show)
    if args.json:
        rows = [
            {"id": r.program.id, "stage": r.program.stage, "cgc": {**asdict(r.cgc), "glsl": ""},
             "cgpy": asdict(r.cgpy), "render": asdict(r.render) if r.render else None,
             "problem": r.problem()}
            for r in report.rows
        ]  # fmt: skip
        args.json.write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
