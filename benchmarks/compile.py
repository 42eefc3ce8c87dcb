"""Compile speed: in process, first against second compile, whole process and batch against cgc.

Run: python benchmarks/compile.py [--repeats N] [--process-files N] [--libretro N] [--startup]
Prints, side by side in one run (the machine may be loaded: read the ratios):
  * in-process compile time per program (preprocess, parse, check, GLSL) over the Cg Toolkit
    examples cgc accepts, the lab's programs and libretro's common-shaders (both entries,
    -DPARAMETER_UNIFORM as RetroArch compiles them): median and max (targets <= 3 ms, <= 50 ms);
  * the first and the second compile in a fresh process (import included in the first);
  * whole-process `cgpy compile` against `cgc` on the same files, wall time and CPU time
    (user + system), with `python -c pass` as the interpreter's own floor (target <= 2x cgc's
    median).  Twice: in a fresh venv (`python -m venv --without-pip`; a .pth names this tree
    and the folders of cgpy's dependencies, so no site-packages .pth of this interpreter runs:
    what an installed cgpy gets), and on the current interpreter (whose site may import
    certifi and more through .pth files), with `-I -S` (no site at all) beside it.  cgpy runs
    the console script's code (`cgpy.cli.main.console`) on the real interpreter (not a
    version manager's shim, which would add its own start-up); its bytecode is compiled and
    its caches are warm: a cache folder of the benchmark's own (``--user-cache``: the user's),
    filled by two compiles first (the first builds the parser's tables with Lark, the second
    saves the regular expressions a compile uses), holds what an installed cgpy's holds;
  * the libretro corpus compiled by `cgpy compile - --out-dir`: one process per stage, one
    process for both entries (one parse a file), and that with worker processes (`-j`),
    against a loop of one `cgc` per program (target <= 1/3 of the loop's wall time);
  * peak memory (maximum resident set) of the processes above.
``--run`` times, instead of all that, the whole process of `cgpy run` of the lab's task-4 scene
(examples/lab5/task4_cook_torrance.toml, 512x512, on whatever OpenGL the machine has) in the
venv and on this interpreter, interleaved with `python -c pass` (target <= 300 ms).
``--server`` times, instead, whole-process `cgpy compile` answered by a compile server
(`cgpy server start`, in the venv and on this interpreter) against the same command in process
(`CGPY_NO_SERVER=1`), `cgc` and `python -c pass`, interleaved, with the servers' own CPU per
request (their and their workers' user + system time, from /proc, over the requests they
answered), the client's latency split, the cost of a fork of a warm server, and of the
staleness check.  Every other measure runs with `CGPY_NO_SERVER=1`: in process.
``--startup`` runs only the fresh-process measures (first/second, whole process), interleaving
the commands so that a change in the machine's load hits all of them alike.  ``--jobs N``
passes ``-j N`` to the batch (default: cgpy's own choice, one worker per CPU).
The libretro corpus is read from the bare mirror at $CGPY_LIBRETRO_MIRROR (default
/work/.mirror/libretro+common-shaders/repo); it is skipped where the mirror is missing.
"""

from __future__ import annotations

import argparse
import compileall
import json
import os
import shutil
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MANIFEST = ROOT / "tests" / "corpus" / "toolkit_manifest.json"
MIRROR = Path(os.environ.get("CGPY_LIBRETRO_MIRROR", "/work/.mirror/libretro+common-shaders/repo"))
#: (path, entry, stage, defines)
Item = tuple[Path, str, str, dict[str, str]]
RETROARCH = {"PARAMETER_UNIFORM": "1"}


def corpus() -> list[Item]:
    items: list[Item] = []
    if MANIFEST.is_file():
        data = json.loads(MANIFEST.read_text())
        root = Path(data["root"])
        for prog in data["programs"]:
            profile = "glslv" if prog["stage"] == "vertex" else "glslf"
            if prog["cgc"].get(profile, {}).get("accepted") and (root / prog["file"]).is_file():
                items.append((root / prog["file"], prog["entry"], prog["stage"], {}))
    for f in sorted((ROOT / "shaders_cg" / "lab5").glob("*.cg")):
        items.append((f, "main", "vertex" if "vertex" in f.name else "fragment", {}))
    return items


def libretro(dest: Path, limit: int) -> list[Item]:
    """libretro's programs (files with main_vertex and main_fragment), both entries each."""
    if not MIRROR.is_dir() or limit == 0:
        return []
    archive = subprocess.run(
        ["git", "--git-dir", str(MIRROR), "archive", "HEAD"], capture_output=True, check=True
    ).stdout
    tar = dest / "libretro.tar"
    tar.write_bytes(archive)
    with tarfile.open(tar) as t:
        t.extractall(dest / "libretro", filter="data")
    items: list[Item] = []
    files = sorted((dest / "libretro").rglob("*.cg"))
    for f in files:
        text = f.read_text(errors="replace")
        if "main_vertex" in text and "main_fragment" in text:
            items.append((f, "main_vertex", "vertex", RETROARCH))
            items.append((f, "main_fragment", "fragment", RETROARCH))
        if limit > 0 and len(items) >= 2 * limit:
            break
    return items


def in_process(
    items: list[Item], repeats: int, slowest: list[tuple[float, Item]] | None = None
) -> tuple[list[float], int]:
    """The best of ``repeats`` compile times of each program that compiles, and the failures;
    each time with its program is added to ``slowest`` where one is given."""
    import cgpy
    from cgpy.core.diagnostics import CgError

    times: list[float] = []
    failures = 0
    for item in items:
        path, entry, stage, defines = item
        best = float("inf")
        for _ in range(repeats):
            t0 = time.perf_counter()
            try:
                _ = cgpy.compile(path, entry=entry, stage=stage, defines=defines).glsl
            except CgError:
                failures += 1
                break
            except Exception:  # noqa: BLE001 - a benchmark reports, it does not stop
                failures += 1
                break
            best = min(best, time.perf_counter() - t0)
        if best < float("inf"):
            times.append(best)
            if slowest is not None:
                slowest.append((best, item))
    return times, failures


#: how many of the slowest programs are named, with cgc's time on each beside them
SLOWEST = 6


def show_slowest(
    timed: list[tuple[float, Item]], root: Path, cgc: str | None, env: dict[str, str]
) -> None:
    """The programs over the 50 ms target, and the slowest ones named, each against one whole
    `cgc` process on it (the best of three: cgc has no in-process mode, so its time includes
    its ~10-15 ms start; a ratio below 1 is cgpy faster than all of cgc)."""
    over = sum(1 for t, _ in timed if t > 0.050)
    print(f"  {over} of {len(timed)} over 50 ms; the slowest, in process, against a whole cgc:")
    for t, (path, entry, stage, defines) in sorted(timed, key=lambda r: r[0])[-SLOWEST:][::-1]:
        against = ""
        if cgc:
            profile = "glslv" if stage == "vertex" else "glslf"
            flags = [f"-D{k}={v}" for k, v in defines.items()]
            cmd = [cgc, "-profile", profile, "-entry", entry, *flags, str(path)]
            best = min(measure(cmd, env, ok=tuple(range(256)))[0] for _ in range(3))
            against = f"  cgc {ms(best)}  ratio {t / best:5.2f}"
        name = path.relative_to(root) if path.is_relative_to(root) else path
        print(f"    {ms(t)}  {name} {entry}{against}")


#: a fresh process: the compiler's import, then two compiles of one program; wall and CPU each
FIRST_SECOND = """
import sys, time
def now():
    return time.perf_counter(), time.process_time()
t0 = now()
import cgpy.api
t1 = now()
cgpy.api.compile(sys.argv[1], entry=sys.argv[2], stage=sys.argv[3]).glsl
t2 = now()
cgpy.api.compile(sys.argv[1], entry=sys.argv[2], stage=sys.argv[3]).glsl
t3 = now()
print(*(b[i] - a[i] for a, b in ((t0, t1), (t1, t2), (t2, t3)) for i in (0, 1)))
"""

#: runs a command and prints its wall time, its CPU time (user + system) and its peak resident
#: set (KiB)
MEASURE = """
import resource, subprocess, sys, time
t0 = time.perf_counter()
p = subprocess.run(sys.argv[2:], stdin=open(sys.argv[1]) if sys.argv[1] else None,
                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
wall = time.perf_counter() - t0
r = resource.getrusage(resource.RUSAGE_CHILDREN)
print(wall, r.ru_utime + r.ru_stime, r.ru_maxrss, p.returncode)
sys.stderr.write(p.stderr.decode(errors="replace")[-2000:])
"""

#: what the ``cgpy`` console script runs (its arguments follow): ``console`` where this cgpy
#: has it, else (an older tree, for comparisons) ``sys.exit(main())``
CONSOLE_SCRIPT = (
    "import sys, cgpy.cli.main as m; (m.console if hasattr(m, 'console') else "
    "lambda: sys.exit(m.main()))()"
)
#: the real interpreter: a version manager's shim (pyenv's is a shell script) would add ~100 ms
PYTHON = os.path.realpath(sys.executable)
#: cgpy's dependencies, whose folders the venv's .pth names (after this tree)
DEPENDENCIES = ("lark", "pcpp", "numpy", "moderngl", "PIL")


def make_venv(dest: Path) -> str:
    """A fresh venv (no pip) whose site sees this tree and the folders of cgpy's
    dependencies through one .pth of plain paths (a folder named there has its own .pth files
    left unread, as a wheel install of cgpy would); its interpreter's path."""
    import importlib.util

    subprocess.run([PYTHON, "-m", "venv", "--without-pip", str(dest)], check=True)
    site = next((dest / "lib").glob("python*/site-packages"))
    folders = [str(ROOT)]
    for name in DEPENDENCIES:
        spec = importlib.util.find_spec(name)
        if spec is not None and spec.origin:
            folder = str(Path(spec.origin).resolve().parent.parent)
            if folder not in folders:
                folders.append(folder)
    (site / "cgpy_tree.pth").write_text("\n".join(folders) + "\n")
    return str(dest / "bin" / "python")  # not resolved: the link is what makes it the venv


def measure(
    cmd: list[str], env: dict[str, str], stdin: str = "", ok: tuple[int, ...] = (0,)
) -> tuple[float, float, int]:
    """Wall seconds, CPU seconds and peak KiB of one run of ``cmd``; a run that exits with a
    code outside ``ok`` stops the benchmark (a failing command would time nothing)."""
    proc = subprocess.run(
        [PYTHON, "-c", MEASURE, stdin, *cmd], capture_output=True, text=True, env=env
    )
    out = proc.stdout.split()
    if int(out[3]) not in ok:
        raise SystemExit(f"benchmark: {' '.join(cmd)} exited with {out[3]}:\n{proc.stderr}")
    return float(out[0]), float(out[1]), int(out[2])


def ms(t: float) -> str:
    return f"{t * 1e3:8.1f} ms"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--process-files", type=int, default=8, help="files for the whole-process runs")
    ap.add_argument(
        "--libretro", type=int, default=-1, help="libretro files to use (-1: all, 0: none)"
    )
    ap.add_argument(
        "--startup", action="store_true", help="only the fresh-process measures (no corpus runs)"
    )
    ap.add_argument(
        "--user-cache", action="store_true", help="the user's cgpy cache folder, not a fresh one"
    )
    ap.add_argument("--jobs", type=int, default=None, help="-j N for the batch (default: auto)")
    ap.add_argument("--run", action="store_true", help="only the whole-process `cgpy run`")
    ap.add_argument(
        "--server", action="store_true", help="only `cgpy compile` through a compile server"
    )
    args = ap.parse_args()
    sys.path.insert(0, str(ROOT))
    # an installed package has its bytecode compiled; PYTHONDONTWRITEBYTECODE (set in some
    # sandboxes) would make every run recompile cgpy's sources, so compile them once here
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["CGPY_NO_SERVER"] = "1"  # in process, whatever server the user runs (--server: not)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), env.get("PYTHONPATH")]))
    compileall.compile_dir(str(ROOT / "cgpy"), quiet=1)
    tmp = Path(tempfile.mkdtemp(prefix="cgpy-bench-"))
    if not args.user_cache:  # what an installed cgpy's cache holds: its own classes and tables
        env["CGPY_CACHE_DIR"] = str(tmp / "cache")
    try:
        return run(args, env, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def startup(
    args: argparse.Namespace, env: dict[str, str], sample: list[Item], cgc: str | None, tmp: Path
) -> None:
    """First against second compile in fresh processes; whole processes against cgc."""
    venv = make_venv(tmp / "venv")
    venv_env = {k: v for k, v in env.items() if k != "PYTHONPATH"}  # the .pth names the tree
    if sample:  # warm the caches (the parser's tables, the classes' code) for what follows
        path, entry, stage, _ = sample[0]
        warm = [venv, "-c", CONSOLE_SCRIPT, "compile", str(path), "--entry", entry]
        for _ in range(2):  # the tables (with Lark), then the regular expressions (without)
            measure([*warm, "--stage", stage], venv_env)
    first: list[list[float]] = []
    for path, entry, stage, _ in sample:
        for _ in range(max(1, args.repeats // 2)):
            out = subprocess.run(
                [venv, "-c", FIRST_SECOND, str(path), entry, stage],
                capture_output=True,
                text=True,
                env=venv_env,
            ).stdout.split()
            if len(out) == 6:
                first.append([float(x) for x in out])
    if first:
        m = [statistics.median(x) for x in zip(*first, strict=True)]
        print(
            f"in a fresh venv process (median, wall / CPU): import cgpy.api {ms(m[0])} / "
            f"{ms(m[1])}; "
            f"first compile {ms(m[2])} / {ms(m[3])}; second {ms(m[4])} / {ms(m[5])}  "
            f"(first/second {m[2] / m[4]:.1f}x wall, {m[3] / m[5]:.1f}x CPU)"
        )

    def profile(stage: str) -> str:
        return "glslv" if stage == "vertex" else "glslf"

    def compile_with(python: str) -> Callable[[Path, str, str], list[str]]:
        return lambda p, e, s: [
            python, "-c", CONSOLE_SCRIPT, "compile", str(p), "--entry", e, "--stage", s
        ]  # fmt: skip

    #: label: (the command for a program, its environment)
    commands: dict[str, tuple[Callable[[Path, str, str], list[str]], dict[str, str]]] = {
        "venv: python -c pass": (lambda p, e, s: [venv, "-c", "pass"], venv_env),
        "venv: cgpy compile": (compile_with(venv), venv_env),
        "python -c pass": (lambda p, e, s: [PYTHON, "-c", "pass"], env),
        "python -I -S -c pass": (lambda p, e, s: [PYTHON, "-I", "-S", "-c", "pass"], env),
        "cgpy compile": (compile_with(PYTHON), env),
    }
    if cgc:
        commands["cgc"] = (lambda p, e, s: [cgc, "-profile", profile(s), "-entry", e, str(p)], env)
    runs: dict[str, list[tuple[float, float, int]]] = {label: [] for label in commands}
    for path, entry, stage, _ in sample:
        for _ in range(args.repeats):
            for label, (cmd_for, cmd_env) in commands.items():  # interleaved: load hits all
                runs[label].append(measure(cmd_for(path, entry, stage), cmd_env))
    print(
        f"whole process, median of {args.repeats} runs x {len(sample)} files, interleaved"
        " (wall / CPU user+sys / peak RSS):"
    )
    med: dict[str, tuple[float, float]] = {}
    for label, got in runs.items():
        wall = statistics.median(r[0] for r in got)
        cpu = statistics.median(r[1] for r in got)
        med[label] = (wall, cpu)
        peak = max(r[2] for r in got) / 1024
        print(f"  {label:22s} {ms(wall)} / {ms(cpu)} / {peak:5.1f} MiB")
    if cgc:
        theirs = med["cgc"]
        for where, prefix in (("venv", "venv: "), ("this interpreter", "")):
            ours, bare = med[prefix + "cgpy compile"], med[prefix + "python -c pass"]
            print(
                f"  {where}: cgpy/cgc wall {ours[0] / theirs[0]:.2f}x, CPU "
                f"{ours[1] / theirs[1]:.2f}x   target <= 2x;  python -c pass alone: wall "
                f"{bare[0] / theirs[0]:.2f}x, CPU {bare[1] / theirs[1]:.2f}x cgc;  cgpy's own "
                f"share (above python -c pass): {ms(ours[0] - bare[0])} / {ms(ours[1] - bare[1])}"
            )


#: a client's request with timestamps: finding the socket (the key), connecting, the reply
#: with the worker's pid (the worker's checks and set-up), the exit status (the command)
SPLIT = """
import os, sys, time
t = [time.perf_counter()]
from cgpy.cli.serve import client
t.append(time.perf_counter())
for name in ("socket_path", "connect", "read_line"):
    def timed(*a, _real=getattr(client, name)):
        r = _real(*a)
        t.append(time.perf_counter())
        return r
    setattr(client, name, timed)
code = client.handoff(["cgpy", "compile", sys.argv[1], "--entry", sys.argv[2], "--stage",
                       sys.argv[3], "-o", os.devnull])
assert code == 0 and len(t) == 6, (code, len(t))
print(*(b - a for a, b in zip(t, t[1:])))
"""

#: in a process warmed as a server is: a fork (to the child's exit, reaped) and the
#: staleness check (``freshness.Snapshot``: files + folders), median of N each
FORK_AND_STAT = """
import gc, os, statistics, sys, time
from cgpy.cli.main import main
from cgpy.cli.serve import freshness
for _ in range(2):
    main(["compile", sys.argv[1], "--entry", sys.argv[2], "--stage", sys.argv[3],
          "-o", os.devnull])
gc.collect(); gc.freeze()
forks, stats = [], []
for _ in range(20):
    t0 = time.perf_counter()
    pid = os.fork()
    if pid == 0:
        os._exit(0)
    t1 = time.perf_counter()
    os.waitpid(pid, 0)
    forks.append((t1 - t0, time.perf_counter() - t0))
code = freshness.Snapshot.record()
for _ in range(20):
    t0 = time.perf_counter()
    assert code.first_change() is None
    stats.append(time.perf_counter() - t0)
print(statistics.median(f[0] for f in forks), statistics.median(f[1] for f in forks),
      statistics.median(stats), f"{len(code.files)}+{len(code.folders)}")
"""


def _cpu_of(pid: int) -> float:
    """User + system seconds of ``pid`` and its reaped children (/proc/PID/stat)."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return sum(int(x) for x in fields[11:15]) / os.sysconf("SC_CLK_TCK")


def served(
    args: argparse.Namespace, env: dict[str, str], sample: list[Item], cgc: str | None, tmp: Path
) -> None:
    """Whole-process `cgpy compile` through a compile server against in process and cgc."""
    venv = make_venv(tmp / "venv")
    run_dir = str(tmp / "run")
    own = {**env, "CGPY_RUNTIME_DIR": run_dir}
    own_venv = {k: v for k, v in own.items() if k != "PYTHONPATH"}  # the .pth names the tree
    env_of = {"venv": own_venv, "this interpreter": own}
    python_of = {"venv": venv, "this interpreter": PYTHON}
    servers: dict[str, int] = {}
    try:
        for where, python in python_of.items():
            in_process = env_of[where]
            if sample:  # warm the caches as `startup` does, in process
                path, entry, stage, _ = sample[0]
                for _ in range(2):
                    measure(
                        [python, "-c", CONSOLE_SCRIPT, "compile", str(path), "--entry", entry,
                         "--stage", stage], in_process)  # fmt: skip
            with_server = {k: v for k, v in in_process.items() if k != "CGPY_NO_SERVER"}
            env_of[f"{where} served"] = with_server
            started = subprocess.run(
                [python, "-c", CONSOLE_SCRIPT, "server", "start", "--idle-timeout", "3600"],
                capture_output=True, text=True, env=with_server, check=True,
            )  # fmt: skip
            servers[where] = int(started.stdout.split("pid ")[1].split(",")[0])

        def compile_with(where: str, served: bool) -> tuple[Callable[..., list[str]], dict]:
            python = python_of[where]
            run_env = env_of[f"{where} served" if served else where]
            return (
                lambda p, e, s: [python, "-c", CONSOLE_SCRIPT, "compile", str(p), "--entry",
                                 e, "--stage", s],
                run_env,
            )  # fmt: skip

        commands: dict[str, tuple[Callable[..., list[str]], dict[str, str]]] = {
            "venv: python -c pass": (lambda p, e, s: [venv, "-c", "pass"], own_venv),
            "venv: compile, server": compile_with("venv", True),
            "venv: compile, in process": compile_with("venv", False),
            "python -c pass": (lambda p, e, s: [PYTHON, "-c", "pass"], own),
            "compile, server": compile_with("this interpreter", True),
            "compile, in process": compile_with("this interpreter", False),
        }
        if cgc:
            commands["cgc"] = (
                lambda p, e, s: [cgc, "-profile", "glslv" if s == "vertex" else "glslf",
                                 "-entry", e, str(p)],
                own,
            )  # fmt: skip
        runs: dict[str, list[tuple[float, float, int]]] = {label: [] for label in commands}
        server_cpu = {where: 0.0 for where in servers}
        requests = dict.fromkeys(servers, 0)
        for path, entry, stage, _ in sample:
            for _ in range(args.repeats):
                for label, (cmd_for, cmd_env) in commands.items():  # interleaved
                    where = next((w for w in servers if label == _served_label(w)), None)
                    before = _cpu_of(servers[where]) if where else 0.0
                    runs[label].append(measure(cmd_for(path, entry, stage), cmd_env))
                    if where:
                        time.sleep(0.02)  # the worker reaped (its CPU counted)
                        server_cpu[where] += _cpu_of(servers[where]) - before
                        requests[where] += 1
        print(
            f"whole process through a compile server, median of {args.repeats} runs x "
            f"{len(sample)} files, interleaved (wall / CPU user+sys of the client / peak RSS):"
        )
        med: dict[str, tuple[float, float]] = {}
        for label, got in runs.items():
            med[label] = (
                statistics.median(r[0] for r in got), statistics.median(r[1] for r in got)
            )  # fmt: skip
            peak = max(r[2] for r in got) / 1024
            print(f"  {label:26s} {ms(med[label][0])} / {ms(med[label][1])} / {peak:5.1f} MiB")
        for where in servers:
            print(
                f"  {where}: the server's CPU per request (its and its workers' user+sys, "
                f"mean of {requests[where]}): {ms(server_cpu[where] / max(1, requests[where]))}"
            )
        if cgc:
            theirs = med["cgc"]
            for where, prefix in (("venv", "venv: "), ("this interpreter", "")):
                client, alone = med[prefix + "compile, server"], med[prefix + "compile, in process"]
                bare = med[prefix + "python -c pass"]
                print(
                    f"  {where}: served/cgc wall {client[0] / theirs[0]:.2f}x, client CPU "
                    f"{client[1] / theirs[1]:.2f}x (target <= 2x); in process/cgc wall "
                    f"{alone[0] / theirs[0]:.2f}x, CPU {alone[1] / theirs[1]:.2f}x; "
                    f"python -c pass/cgc wall {bare[0] / theirs[0]:.2f}x, CPU "
                    f"{bare[1] / theirs[1]:.2f}x"
                )
        if sample:
            path, entry, stage, _ = sample[0]
            splits = []
            for _ in range(max(5, args.repeats)):
                out = subprocess.run(
                    [venv, "-c", SPLIT, str(path), entry, stage], capture_output=True,
                    text=True, env=env_of["venv served"], check=True,
                ).stdout.split()  # fmt: skip
                splits.append([float(x) for x in out])
            m = [statistics.median(x) for x in zip(*splits, strict=True)]
            print(
                f"  a served request in the venv (median of {len(splits)}, wall): import the "
                f"client {ms(m[0])}; the key and socket {ms(m[1])}; connect {ms(m[2])}; "
                f"until the worker's pid {ms(m[3])}; the command {ms(m[4])}"
            )
            out = subprocess.run(
                [venv, "-c", FORK_AND_STAT, str(path), entry, stage], capture_output=True,
                text=True, env=own_venv, check=True,
            ).stdout.split()  # fmt: skip
            print(
                f"  a warm server's fork (median of 20, wall): {ms(float(out[0]))} until it "
                f"returns, {ms(float(out[1]))} to the child's exit reaped; the staleness check "
                f"over {out[3]} files+folders: {ms(float(out[2]))}"
            )
    finally:
        for where, python in python_of.items():
            if where in servers:
                subprocess.run(
                    [python, "-c", CONSOLE_SCRIPT, "server", "stop"],
                    capture_output=True, env=env_of[f"{where} served"],
                )  # fmt: skip


def _served_label(where: str) -> str:
    return "venv: compile, server" if where == "venv" else "compile, server"


SCENE = ROOT / "examples" / "lab5" / "task4_cook_torrance.toml"


def whole_run(args: argparse.Namespace, env: dict[str, str], tmp: Path) -> None:
    """Whole-process `cgpy run` of the task-4 scene at 512x512, in the venv and on this
    interpreter, interleaved with their `python -c pass`."""
    venv = make_venv(tmp / "venv")
    venv_env = {k: v for k, v in env.items() if k != "PYTHONPATH"}
    png = str(tmp / "teapot.png")
    draw = ["-c", CONSOLE_SCRIPT, "run", str(SCENE), "-o", png]
    commands = {
        "venv: python -c pass": ([venv, "-c", "pass"], venv_env),
        "venv: cgpy run": ([venv, *draw], venv_env),
        "python -c pass": ([PYTHON, "-c", "pass"], env),
        "cgpy run": ([PYTHON, *draw], env),
    }
    for _ in range(2):  # the caches (tables, classes, patterns) warm, as for a user
        measure([venv, *draw], venv_env)
    runs: dict[str, list[tuple[float, float, int]]] = {label: [] for label in commands}
    for _ in range(args.repeats):
        for label, (cmd, cmd_env) in commands.items():
            runs[label].append(measure(cmd, cmd_env))
    print(f"cgpy run {SCENE.name} (512x512), whole process, median of {args.repeats} runs,"
          " interleaved (wall / CPU user+sys / peak RSS):")  # fmt: skip
    for label, got in runs.items():
        wall = statistics.median(r[0] for r in got)
        cpu = statistics.median(r[1] for r in got)
        peak = max(r[2] for r in got) / 1024
        note = "   target <= 300 ms" if label.endswith("cgpy run") else ""
        print(f"  {label:22s} {ms(wall)} / {ms(cpu)} / {peak:5.1f} MiB{note}")


def run(args: argparse.Namespace, env: dict[str, str], tmp: Path) -> int:
    load = os.getloadavg()[0]
    print(f"load average at the start: {load:.2f} on {os.cpu_count()} CPUs; python {PYTHON}")
    if args.run:
        whole_run(args, env, tmp)
        return 0
    items = corpus()
    if args.server:
        served(args, env, items[: args.process_files], shutil.which("cgc"), tmp)
        return 0
    retro = [] if args.startup else libretro(tmp, args.libretro)
    cgc = shutil.which("cgc")
    cgpy_cmd = [PYTHON, "-c", CONSOLE_SCRIPT, "compile"]

    # ---------------------------------------------------------------- in process
    every: list[float] = []  # the target's median is over both corpora together
    for label, group in (("toolkit + lab", items), ("libretro", retro)):
        if not group or args.startup:
            continue
        timed: list[tuple[float, Item]] = []
        times, failures = in_process(group, args.repeats, timed)
        every += times
        print(
            f"in-process, {label}: {len(group)} programs, {failures} rejected; "
            + (
                f"median {statistics.median(times) * 1e3:.2f} ms, max {max(times) * 1e3:.1f} ms"
                "   targets <= 3 ms, <= 50 ms"
                if times
                else "none compiled"
            )
        )
        if times:
            show_slowest(
                timed, tmp / "libretro" if group is retro else ROOT, shutil.which("cgc"), env
            )
    if every and retro:
        print(
            f"in-process, both together: {len(every)} programs; median "
            f"{statistics.median(every) * 1e3:.2f} ms, max {max(every) * 1e3:.1f} ms"
        )

    startup(args, env, items[: args.process_files], cgc, tmp)

    # ---------------------------------------------------------------- batch vs a cgc loop
    if retro:
        files = sorted({str(p) for p, _, _, _ in retro})
        listing = tmp / "list.txt"
        listing.write_text("\n".join(files) + "\n")
        batches: dict[str, tuple[float, float, int]] = {}

        def batch(label: str, runs: list[list[str]]) -> None:
            wall = cpu = 0.0
            rss = 0
            for extra in runs:
                cmd = [*cgpy_cmd, "-", "--out-dir", str(tmp / "out"), "-DPARAMETER_UNIFORM"]
                t, c, r = measure([*cmd, *extra], env, str(listing), ok=(0, 1))  # 1: rejects
                wall, cpu, rss = wall + t, cpu + c, max(rss, r)
            batches[label] = (wall, cpu, rss)

        per_stage = [["--entry", "main_vertex", "--stage", "vertex"],
                     ["--entry", "main_fragment", "--stage", "fragment"]]  # fmt: skip
        both = ["--entry", "main_vertex", "--entry", "main_fragment"]
        jobs = [] if args.jobs is None else ["-j", str(args.jobs)]
        batch("one process per stage, -j 1", [[*e, "-j", "1"] for e in per_stage])
        batch("one process, both entries, -j 1", [[*both, "-j", "1"]])
        batch(f"one process, both entries, -j {args.jobs or 'auto'}", [[*both, *jobs]])
        loop_t = loop_cpu = 0.0
        if cgc:
            for path, entry, stage, _ in retro:
                profile = "glslv" if stage == "vertex" else "glslf"
                cmd = [cgc, "-profile", profile, "-entry", entry, "-DPARAMETER_UNIFORM", str(path)]
                t, c, _ = measure(cmd, env, ok=tuple(range(256)))  # timed, not judged
                loop_t, loop_cpu = loop_t + t, loop_cpu + c
        print(
            f"batch, libretro ({len(files)} files, {len(retro)} programs), wall / CPU / peak RSS"
            + (f"; against a cgc loop ({loop_t:.2f} s / {loop_cpu:.2f} s):" if cgc else ":")
        )
        for label, (wall, cpu, rss) in batches.items():
            ratio = f"  batch/loop {wall / loop_t:.2f} wall   target <= 0.33" if cgc else ""
            print(f"  {label:36s} {wall:6.2f} s / {cpu:6.2f} s / {rss / 1024:5.1f} MiB{ratio}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
