"""cgc's verdict on mutated real code: how often cgpy accepts or rejects what cgc does.

Run: python benchmarks/cgc_verdict.py [--count 3000] [--seed 1] [--show 3]

Seeds are the real programs cgc accepts in their GLSL profile (glslv for vertex programs, glslf
for fragment programs): the Cg Toolkit examples of tests/corpus/toolkit_manifest.json and the
vertex and fragment programs of libretro's common-shaders (from the bare mirror named by
--libretro-git, built with -DPARAMETER_UNIFORM as RetroArch does).  Each mutant is one seed
with one edit (a byte, a token, a line, a type, intrinsic, semantic or qualifier swap, or a
truncation); cgpy.compile and cgc judge it.  The script prints the agreement table and the
disagreements grouped by cgpy's first diagnostic code, with a few examples of each.

The corpus is copied into --work (outside the repository) so that mutants sit beside the files
they include; cgc's verdicts are cached there too (keyed by the mutant's text), so a second run
only pays for cgpy.  --seeds-file keeps the chosen seeds, so that a run after a change to cgpy
mutates the same programs the same way (the before/after figures of docs/compatibility.md);
--dump writes the disagreements and --recheck judges a dump again with the current cgpy.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import random
import re
import resource
import shutil
import signal
import subprocess
import sys
import tarfile
import tempfile
import time
from collections import Counter, defaultdict
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

MANIFEST = ROOT / "tests" / "corpus" / "toolkit_manifest.json"
LIBRETRO_GIT = Path("/work/.mirror/libretro+common-shaders/repo")
PROFILE = {"vertex": "glslv", "fragment": "glslf"}
LIBRETRO_ENTRIES = {"main_vertex": "vertex", "main_fragment": "fragment"}

_TOKEN = re.compile(
    r"[A-Za-z_]\w*|\d+\.\d*(?:[eE][-+]?\d+)?f?|\.\d+(?:[eE][-+]?\d+)?f?|\d+|"
    r"[-+*/%<>=!&|^]=?|&&|\|\||[{}()\[\];,.?:~]"
)
_IDENT = re.compile(r"\b[A-Za-z_]\w*\b")

#: interchangeable words: one is swapped for another of its group
SWAPS: tuple[tuple[str, ...], ...] = (
    (
        "float",
        "float2",
        "float3",
        "float4",
        "half",
        "half3",
        "int",
        "bool",
        "float4x4",
        "float3x3",
        "fixed4",
        "sampler2D",
    ),
    (
        "sin",
        "cos",
        "dot",
        "cross",
        "normalize",
        "length",
        "lerp",
        "saturate",
        "mul",
        "pow",
        "max",
        "min",
        "abs",
        "frac",
        "floor",
        "tex2D",
        "tex1D",
        "texCUBE",
        "reflect",
        "step",
        "smoothstep",
        "clamp",
        "fmod",
        "exp2",
        "rsqrt",
    ),
    (
        "POSITION",
        "COLOR",
        "COLOR0",
        "TEXCOORD0",
        "TEXCOORD1",
        "TEXCOORD7",
        "NORMAL",
        "WPOS",
        "DEPTH",
        "FOG",
        "PSIZE",
        "BLENDWEIGHT",
        "COLOR1",
        "TEXCOORD8",
        "ATTR3",
    ),
    ("in", "out", "inout", "uniform", "const", "static"),
    ("xyzw", "xyz", "xy", "x", "rgba", "rgb", "w", "zw", "xyzx", "q"),
    ("+", "-", "*", "/", "%", "<", "==", "&&", "=", "+="),
    ("return", "discard", "break", "continue"),
)
_SWAP_GROUP = {word: group for group in SWAPS for word in group}


@dataclass
class Seed:
    path: Path  # the copy under --work
    entry: str
    stage: str
    args: tuple[str, ...]  # preprocessor definitions for cgc and cgpy
    label: str


def judge(cgc: Cgc, seed: Seed, text: str) -> tuple[bool, str, tuple[str, str, str]]:
    """cgc's verdict (accepted, first error) and cgpy's, on ``text`` in the seed's folder."""
    seed.path.write_bytes(text.encode("utf-8", "surrogateescape"))
    started = cgc.start(seed.path, text, seed.entry, seed.stage, seed.args)
    mine = cgpy_verdict(seed.path, seed.entry, seed.stage, seed.args)
    ok, first = cgc.finish(started)
    return ok, first, mine


# ------------------------------------------------------------------ the corpus


def prepare_corpus(work: Path, libretro_git: Path) -> list[tuple[Path, str, str, tuple[str, ...]]]:
    """Copy the toolkit examples and libretro's shaders under ``work``; list the programs."""
    programs: list[tuple[Path, str, str, tuple[str, ...]]] = []
    toolkit = work / "toolkit"
    if MANIFEST.is_file():
        data = json.loads(MANIFEST.read_text())
        src = Path(data["root"])
        if src.is_dir() and not toolkit.is_dir():
            shutil.copytree(src, toolkit)
        for prog in data["programs"]:
            p = toolkit / prog["file"]
            if p.is_file():
                programs.append((p, prog["entry"], prog["stage"], ()))
    libretro = work / "libretro"
    if libretro_git.is_dir() and not libretro.is_dir():
        libretro.mkdir(parents=True)
        with tempfile.TemporaryFile() as tar:
            subprocess.run(
                ["git", "--git-dir", str(libretro_git), "archive", "HEAD"], stdout=tar, check=True
            )
            tar.seek(0)
            with tarfile.open(fileobj=tar) as t:
                t.extractall(libretro, filter="data")
    for p in sorted(libretro.rglob("*.cg")):
        text = p.read_text(errors="replace")
        for entry, stage in LIBRETRO_ENTRIES.items():
            if re.search(rf"\b{entry}\s*\(", text):
                programs.append((p, entry, stage, ("PARAMETER_UNIFORM",)))
    return programs


# ------------------------------------------------------------------ cgc, with a cache


class Cgc:
    def __init__(self, cache_file: Path):
        self.cache_file = cache_file
        self.cache: dict[str, list[object]] = (
            json.loads(cache_file.read_text()) if cache_file.is_file() else {}
        )
        self.calls = 0

    def _key(self, path: Path, text: str, entry: str, stage: str, args: tuple[str, ...]) -> str:
        return hashlib.sha256(
            "\0".join([str(path.parent), text, entry, stage, *args]).encode("utf-8", "replace")
        ).hexdigest()

    def start(self, path: Path, text: str, entry: str, stage: str, args: tuple[str, ...]):
        """Start cgc on ``text`` (already written to ``path``) unless its verdict is cached;
        ``finish`` collects it, so that cgpy can run meanwhile."""
        key = self._key(path, text, entry, stage, args)
        if key in self.cache:
            return key, None
        self.calls += 1
        cmd = ["cgc", "-profile", PROFILE[stage], "-entry", entry, "-o", "/dev/null"]
        cmd += [f"-D{a}" for a in args] + [path.name]
        proc = subprocess.Popen(
            cmd,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            errors="replace",
            cwd=path.parent,
        )
        return key, proc

    def finish(self, started) -> tuple[bool, str]:  # type: ignore[no-untyped-def]
        key, proc = started
        if proc is not None:
            try:
                _, err = proc.communicate(timeout=20)
                first = next((ln.strip() for ln in err.splitlines() if " error " in ln), "")
                self.cache[key] = [proc.returncode == 0, first]
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.communicate()
                self.cache[key] = [False, "cgc timed out"]
        hit = self.cache[key]
        return bool(hit[0]), str(hit[1])

    def save(self) -> None:
        tmp = self.cache_file.with_suffix(".tmp")
        tmp.write_text(json.dumps(self.cache))
        tmp.replace(self.cache_file)


# ------------------------------------------------------------------ cgpy, in this process


class _Timeout(Exception):
    pass


def _alarm(signum, frame):  # type: ignore[no-untyped-def]
    raise _Timeout()


def cgpy_verdict(path: Path, entry: str, stage: str, args: tuple[str, ...]):
    """("accept"|"reject"|"internal"|"timeout", first diagnostic code, its text)."""
    import cgpy
    from cgpy.core.diagnostics import CgError

    signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(10)
    try:
        prog = cgpy.compile(path, entry=entry, stage=stage, defines={a: "1" for a in args})
        _ = prog.glsl
        warn = next((d for d in prog.diagnostics), None)
        return "accept", warn.code if warn else "", warn.render() if warn else ""
    except CgError as e:
        first = next((d for d in e.diagnostics if d.is_error), None)
        return "reject", first.code if first else "?", first.render() if first else ""
    except _Timeout:
        return "timeout", "timeout", ""
    except RecursionError:
        return "internal", "RecursionError", ""
    except Exception as e:  # noqa: BLE001 - an internal error is a result here
        return "internal", type(e).__name__, str(e)[:200]
    finally:
        signal.alarm(0)


# ------------------------------------------------------------------ mutators


def _lines(text: str) -> list[str]:
    return text.split("\n")


def _line_of(text: str, offset: int) -> int:
    return text.count("\n", 0, offset) + 1


def _code_lines(lines: list[str]) -> list[int]:
    return [i for i, ln in enumerate(lines) if ln.strip() and not ln.strip().startswith("//")]


def mutate(rng: random.Random, text: str) -> tuple[str, str, int] | None:
    kind = rng.choice(
        [
            "byte",
            "token-delete",
            "token-dup",
            "token-swap",
            "ident",
            "line-delete",
            "line-dup",
            "line-swap",
            "swap",
            "swap",
            "swap",
            "truncate",
        ]
    )
    if kind == "byte":
        i = rng.randrange(len(text))
        op = rng.choice(["delete", "insert", "replace"])
        ch = rng.choice("(){}[];,.+-*/=<>!&|#\"'0123456789abcxyz_ \n")
        new = {
            "delete": text[:i] + text[i + 1 :],
            "insert": text[:i] + ch + text[i:],
            "replace": text[:i] + ch + text[i + 1 :],
        }[op]
        return new, f"byte-{op}", _line_of(text, i)
    if kind.startswith("token") or kind == "ident":
        toks = list(_TOKEN.finditer(text))
        if len(toks) < 2:
            return None
        if kind == "ident":
            idents = [t for t in toks if _IDENT.fullmatch(t.group())]
            if not idents:
                return None
            t = rng.choice(idents)
            other = rng.choice(idents).group()
            return text[: t.start()] + other + text[t.end() :], "ident", _line_of(text, t.start())
        t = rng.choice(toks)
        if kind == "token-delete":
            return text[: t.start()] + text[t.end() :], kind, _line_of(text, t.start())
        if kind == "token-dup":
            return (
                text[: t.end()] + " " + t.group() + text[t.end() :],
                kind,
                _line_of(text, t.start()),
            )
        u = rng.choice(toks)
        a, b = sorted([t, u], key=lambda m: m.start())
        if a.start() == b.start():
            return None
        new = (
            text[: a.start()] + b.group() + text[a.end() : b.start()] + a.group() + text[b.end() :]
        )
        return new, kind, _line_of(text, a.start())
    if kind.startswith("line"):
        lines = _lines(text)
        code = _code_lines(lines)
        if len(code) < 2:
            return None
        i = rng.choice(code)
        if kind == "line-delete":
            del lines[i]
        elif kind == "line-dup":
            lines.insert(i, lines[i])
        else:
            j = rng.choice(code)
            lines[i], lines[j] = lines[j], lines[i]
        return "\n".join(lines), kind, i + 1
    if kind == "swap":
        hits = [m for m in _TOKEN.finditer(text) if m.group() in _SWAP_GROUP]
        if not hits:
            return None
        m = rng.choice(hits)
        choices = [w for w in _SWAP_GROUP[m.group()] if w != m.group()]
        new = rng.choice(choices)
        return (
            text[: m.start()] + new + text[m.end() :],
            f"swap {m.group()}->{new}",
            _line_of(text, m.start()),
        )
    cut = rng.randrange(len(text))
    return text[:cut], "truncate", _line_of(text, cut)


# ------------------------------------------------------------------ the run


def _limit_memory() -> None:
    try:
        resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))
    except (ValueError, OSError):
        pass


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--count", type=int, default=3000, help="mutants to judge")
    ap.add_argument("--seed", type=int, default=1, help="random seed of the mutations")
    ap.add_argument(
        "--work",
        type=Path,
        default=Path("/tmp/cgc_verdict"),
        help="corpus copy and cgc cache (outside the repository)",
    )
    ap.add_argument("--libretro-git", type=Path, default=LIBRETRO_GIT)
    ap.add_argument(
        "--seeds",
        choices=("agreed", "cgc"),
        default="agreed",
        help="seeds: programs both cgc and cgpy accept (default), or all cgc accepts",
    )
    ap.add_argument(
        "--max-programs", type=int, default=400, help="corpus programs drawn as seed candidates"
    )
    ap.add_argument(
        "--seed-cpu",
        type=float,
        default=0.5,
        help="leave out seeds cgpy takes longer than this to compile (CPU seconds)",
    )
    ap.add_argument("--seeds-file", type=Path, help="read (or write) the chosen seeds here")
    ap.add_argument("--show", type=int, default=2, help="examples printed per disagreement group")
    ap.add_argument("--dump", type=Path, help="write every disagreement here as JSON lines")
    ap.add_argument(
        "--recheck",
        type=Path,
        help="judge again, with cgpy only, the disagreements an earlier --dump wrote",
    )
    args = ap.parse_args()
    if shutil.which("cgc") is None:
        print("cgc (NVIDIA Cg Toolkit) is not installed", file=sys.stderr)
        return 2
    _limit_memory()
    args.work.mkdir(parents=True, exist_ok=True)
    cgc = Cgc(args.work / "cgc_cache.json")
    t0 = time.perf_counter()
    if args.recheck:
        return recheck(args, cgc)
    seeds, note = choose_seeds(args, cgc)
    cgc.save()
    rng = random.Random(args.seed)
    results: Counter[str] = Counter()
    groups: dict[tuple[str, str], list[dict[str, object]]] = defaultdict(list)
    texts = {s.label: Path(s.label.rsplit(":", 1)[0]).read_text(errors="replace") for s in seeds}
    done = 0
    while done < args.count:
        seed = rng.choice(seeds)
        m = mutate(rng, texts[seed.label])
        if m is None or m[0] == texts[seed.label]:
            continue
        text, kind, line = m
        done += 1
        ok, cgc_first, mine = judge(cgc, seed, text)
        tally(results, groups, seed, kind, line, text, ok, cgc_first, mine)
        if done % 250 == 0:
            cgc.save()
    cgc.save()
    for s in seeds:
        s.path.unlink(missing_ok=True)
    print(
        f"seeds: {len(seeds)} programs ({note}); "
        f"mutants: {done} (--seed {args.seed}); {cgc.calls} cgc calls, "
        f"{time.perf_counter() - t0:.0f} s"
    )
    report(results, groups, done, args.show, args.dump)
    return 0


def choose_seeds(args: argparse.Namespace, cgc: Cgc) -> tuple[list[Seed], str]:
    """The seed programs: --max-programs of the corpus drawn with --seed, kept where cgc
    accepts them (and, with --seeds agreed, cgpy too, within --seed-cpu seconds).  With
    --seeds-file the choice is read from that file, or written there when it does not exist,
    so that a later run (after a change to cgpy) mutates the same seeds."""
    programs = prepare_corpus(args.work, args.libretro_git)
    by_label = {f"{p}:{e}": (p, e, st, d) for p, e, st, d in programs}
    if args.seeds_file and args.seeds_file.is_file():
        saved = json.loads(args.seeds_file.read_text())
        chosen = [by_label[label] for label in saved["seeds"]]
        note = f"from {args.seeds_file}: {saved['note']}"
        return [_seed(*c) for c in chosen], note
    pool = list(programs)
    random.Random(args.seed).shuffle(pool)
    pool = pool[: args.max_programs]
    seeds: list[Seed] = []
    counts: Counter[str] = Counter()
    for path, entry, stage, dargs in pool:
        seed = _seed(path, entry, stage, dargs)
        text = path.read_text(errors="replace")
        t0 = time.process_time()
        ok, _, mine = judge(cgc, seed, text)
        slow = time.process_time() - t0 > args.seed_cpu
        seed.path.unlink(missing_ok=True)
        if not ok:
            counts["cgc rejects"] += 1
        elif args.seeds == "agreed" and mine[0] != "accept":
            counts["cgpy rejects"] += 1
        elif args.seeds == "agreed" and slow:
            counts["cgpy slow"] += 1
        else:
            seeds.append(seed)
    left = ", ".join(f"{n} {why}" for why, n in sorted(counts.items()))
    note = f"of {len(pool)} drawn from {len(programs)}, left out: {left or 'none'}"
    if args.seeds_file:
        args.seeds_file.write_text(
            json.dumps({"note": note, "seeds": [s.label for s in seeds]}, indent=1)
        )
    return seeds, note


def _seed(path: Path, entry: str, stage: str, dargs: tuple[str, ...]) -> Seed:
    return Seed(path.with_name(f".cgcv_mutant_{path.name}"), entry, stage, dargs, f"{path}:{entry}")


def tally(results, groups, seed, kind, line, text, ok, cgc_first, mine) -> None:  # type: ignore[no-untyped-def]
    """Count one verdict pair; keep a disagreement with what is needed to judge it again."""
    verdict, code, message = mine
    if verdict == "accept":
        cell = "both accept" if ok else "cgpy accepts, cgc rejects"
    elif verdict == "reject":
        cell = "cgpy rejects, cgc accepts" if ok else "both reject"
    else:
        cell = f"cgpy {verdict}"
    results[cell] += 1
    if cell in ("both accept", "both reject"):
        return
    group = code
    if cell == "cgpy accepts, cgc rejects":
        group = re.sub(r".*error (C\d+).*", r"\1", cgc_first)
    groups[(cell, group)].append(
        {
            "seed": seed.label,
            "kind": kind,
            "line": line,
            "cgc_ok": ok,
            "cgc": cgc_first,
            "cgpy": message,
            "cgpy_code": code,
            "text": text,
        }
    )


def report(results, groups, done, show, dump) -> None:  # type: ignore[no-untyped-def]
    agree = results["both accept"] + results["both reject"]
    for cell in (
        "both accept",
        "both reject",
        "cgpy rejects, cgc accepts",
        "cgpy accepts, cgc rejects",
        "cgpy internal",
        "cgpy timeout",
    ):
        print(f"  {cell:28} {results[cell]:6}")
    print(f"  {'agreement':28} {100.0 * agree / max(done, 1):6.2f} %  ({agree} of {done})")
    print("\ndisagreements by cgpy's first diagnostic (cgc's first error where cgpy accepts):")
    for (cell, code), items in sorted(groups.items(), key=lambda kv: -len(kv[1])):
        print(f"\n[{len(items)}] {cell}: {code}")
        for it in items[:show]:
            print(f"    {it['seed']} ({it['kind']}, line {it['line']})")
            print(f"      cgc : {it['cgc'] or 'accepted'}")
            first = str(it["cgpy"]).split("\n")
            print(f"      cgpy: {first[0][:160]}")
    if dump:
        with dump.open("w") as f:
            for (cell, code), items in groups.items():
                for it in items:
                    f.write(json.dumps({"cell": cell, "code": code, **it}) + "\n")


def recheck(args: argparse.Namespace, cgc: Cgc) -> int:
    """cgpy's verdict again on the disagreements of an earlier run (cgc's is in the dump)."""
    programs = {
        f"{path}:{entry}": (path, entry, stage, dargs)
        for path, entry, stage, dargs in prepare_corpus(args.work, args.libretro_git)
    }
    results: Counter[str] = Counter()
    groups: dict[tuple[str, str], list[dict[str, object]]] = defaultdict(list)
    items = [json.loads(ln) for ln in args.recheck.read_text().splitlines() if ln.strip()]
    for it in items:
        seed = _seed(*programs[it["seed"]])
        ok, first, mine = judge(cgc, seed, it["text"])
        tally(results, groups, seed, it["kind"], it["line"], it["text"], ok, first, mine)
        seed.path.unlink(missing_ok=True)
    print(f"rechecked {len(items)} earlier disagreements ({args.recheck}):")
    report(results, groups, len(items), args.show, args.dump)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
