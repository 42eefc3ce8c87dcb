"""Start-up: what a ``cgpy compile`` process imports, and the caches that make it start fast.

Structural, not timed (the speed itself is measured by benchmarks/compile.py):

* a fresh ``cgpy compile`` of a plain program imports none of the modules it does not use
  (NumPy, moderngl, Pillow, Lark and pcpp, ``dataclasses`` and ``inspect``, OpenSSL's
  ``hashlib``, the diagnostics registry, the effect, runtime, NumPy-backend, oracle and format
  packages, ``tempfile`` and ``shutil`` with the compression modules), once its caches exist;
  with no caches it still writes the same GLSL;
* ``cgpy.core.dataclass`` makes classes that behave as the standard decorator's (methods,
  errors, ``dataclasses.fields``/``replace``/``asdict``, standard subclasses);
* its code cache, and ``cgpy.core.cache`` under it, fall back safely: an unwritable folder, a
  damaged, cut, foreign or stale file are ignored, the texts compiled in memory.
"""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any, ClassVar

import pytest
from helpers.cache_damage import DAMAGES, damaged
from helpers.fresh_env import fresh_env
from project_paths import ROOT

from cgpy.core import cache
from cgpy.core import dataclass as dc

PROGRAM = ROOT / "shaders_cg" / "lab5" / "task4_fragment.cg"

#: modules (and packages, with everything under them) a plain compile must not import
NOT_ON_THE_COMPILE_PATH = (
    "numpy", "moderngl", "PIL", "lark", "pcpp", "ply", "dataclasses", "inspect", "hashlib",
    "_hashlib", "cgpy.core.codes", "cgpy.ir.effect", "cgpy.sema.effect",
    "cgpy.stdlib.effect_states", "cgpy.runtime.host", "cgpy.runtime.gpu", "cgpy.runtime.cpu",
    "cgpy.runtime.chain", "cgpy.runtime.assets", "cgpy.backends.numpy", "cgpy.oracle",
    "cgpy.formats", "cgpy.tools", "tempfile", "shutil", "lzma", "bz2", "random",
    "pathlib", "urllib", "ipaddress", "threading", "cgpy.runtime", "cgpy.cli.batch", "typing",
)  # fmt: skip

#: runs ``cgpy compile`` in this process and prints the modules it imported, as JSON
_COMPILE_AND_LIST = """
import json, sys
before = set(sys.modules)
from cgpy.cli.main import main
code = main(["compile", sys.argv[1], *(["-o", sys.argv[2]] if sys.argv[2] != "-" else [])])
print(json.dumps({"code": code, "modules": sorted(set(sys.modules) - before)}))
"""


def _python(
    args: list[str], env: dict[str, str], cwd: Path = ROOT
) -> subprocess.CompletedProcess[str]:
    """``python ARGS`` in a fresh process (its output as text), which must succeed."""
    proc = subprocess.run(
        [sys.executable, *args], capture_output=True, text=True, env=env, cwd=cwd, timeout=300
    )
    assert proc.returncode == 0, proc.stderr
    return proc


def _compile_in_fresh_process(
    cache_dir: Path, out: Path | str, no_site: bool = False
) -> dict[str, Any]:
    """``cgpy compile PROGRAM -o out`` (``-``: to standard output) in a fresh process, and the
    modules it imported.  ``no_site``: without the interpreter's site (``-S``), whose ``.pth``
    files may import modules first (this one's certifi imports pathlib), hiding them."""
    env = fresh_env(cache_dir)
    flags = ["-S"] if no_site else []
    proc = _python([*flags, "-c", _COMPILE_AND_LIST, str(PROGRAM), str(out)], env)
    result: dict[str, Any] = json.loads(proc.stdout.splitlines()[-1])
    return result


def _unwanted(modules: list[str], allowed: tuple[str, ...] = ()) -> list[str]:
    return [
        m
        for m in modules
        for banned in NOT_ON_THE_COMPILE_PATH
        if banned not in allowed and (m == banned or m.startswith(banned + "."))
    ]


def test_a_compile_imports_only_what_it_uses(tmp_path: Path) -> None:
    # the first process builds the caches (the parser's tables need Lark), the second loads them
    cold = _compile_in_fresh_process(tmp_path / "cache", tmp_path / "cold.glsl")
    assert cold["code"] == 0
    # Lark builds the tables (and imports what it needs: inspect, hashlib, ...)
    kept_out = ("numpy", "moderngl", "PIL")
    lark_and_its_imports = tuple(
        n for n in NOT_ON_THE_COMPILE_PATH if not n.startswith("cgpy") and n not in kept_out
    )
    assert _unwanted(cold["modules"], lark_and_its_imports) == []
    written = sorted(p.name for p in (tmp_path / "cache").iterdir())
    assert any(n.startswith("cg-lalr-") for n in written), written
    assert any(n.startswith("dataclass-") for n in written), written
    warm = _compile_in_fresh_process(tmp_path / "cache", tmp_path / "warm.glsl")
    assert warm["code"] == 0
    assert _unwanted(warm["modules"]) == []
    assert "cgpy.frontend.parser" in warm["modules"]  # the check itself sees imports
    assert (tmp_path / "warm.glsl").read_text() == (tmp_path / "cold.glsl").read_text()
    assert "void main()" in (tmp_path / "warm.glsl").read_text()
    # without site's .pth imports (as in a venv), to a file and to standard output: no pathlib
    for out in (tmp_path / "bare.glsl", "-"):
        bare = _compile_in_fresh_process(tmp_path / "cache", out, no_site=True)
        assert bare["code"] == 0
        assert _unwanted(bare["modules"]) == []
        assert "pathlib" not in bare["modules"] and "cgpy.api" in bare["modules"]
    assert (tmp_path / "bare.glsl").read_text() == (tmp_path / "cold.glsl").read_text()


def test_an_unwritable_cache_folder_still_compiles(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    first = _compile_in_fresh_process(blocker / "cache", tmp_path / "a.glsl")
    again = _compile_in_fresh_process(blocker / "cache", tmp_path / "b.glsl")
    assert first["code"] == again["code"] == 0
    assert (tmp_path / "a.glsl").read_text() == (tmp_path / "b.glsl").read_text()
    assert blocker.read_text() == "not a folder"


# ----------------------------------------------------------------------------- the decorator


def _classes(deco: Any, make_field: Any, **options: Any) -> tuple[type, type]:
    class Base:
        pass

    @deco(**options)
    class A(Base):
        span: int
        K: ClassVar[int] = 5
        name: str = "x"
        items: list[int] = make_field(default_factory=list)
        tag: int = make_field(default=3, compare=False, repr=False)
        hidden: int = make_field(init=False, default=7)

    @deco(**options)
    class B(A):
        extra: dict[str, int] = make_field(default_factory=dict)

        def __post_init__(self) -> None:
            object.__setattr__(self, "post", True)

    return A, B


def _outcome(fn: Any, *args: Any) -> str:
    try:
        fn(*args)
    except Exception as e:  # noqa: BLE001 - the kind and text of the error are compared
        return f"{type(e).__name__}: {e}".replace("A.", "").replace("B.", "")
    return "ok"


OPTIONS = [{}, {"eq": False}, {"frozen": True}]


@pytest.mark.parametrize("options", OPTIONS, ids=["plain", "eq=False", "frozen"])
def test_classes_behave_as_the_standard_decorators(options: dict[str, Any]) -> None:
    standard = _classes(dataclasses.dataclass, dataclasses.field, **options)
    ours = _classes(dc.dataclass, dc.field, **options)
    for theirs, mine in zip(standard, ours, strict=True):
        a, b = theirs(1), mine(1)
        assert repr(a).split("<locals>.")[1] == repr(b).split("<locals>.")[1]
        assert theirs.__doc__ == mine.__doc__
        assert vars(a) == vars(b)
        assert theirs.__match_args__ == mine.__match_args__
        assert [f.name for f in dataclasses.fields(theirs)] == [f.name for f in dc.fields(mine)]
        assert [f.name for f in dataclasses.fields(mine)] == [f.name for f in dc.fields(mine)]
        assert (theirs(1) == theirs(1)) is (mine(1) == mine(1))
        assert (theirs(1, tag=9) == theirs(1)) is (mine(1, tag=9) == mine(1))
        assert (theirs.__hash__ is None) is (mine.__hash__ is None)
        x, y = theirs(1, items=()), mine(1, items=())
        assert _outcome(hash, x) == _outcome(hash, y)  # B's dict field: unhashable in both
        if options.get("frozen") and _outcome(hash, x) == "ok":
            assert hash(x) == hash(y)
        for act in (
            lambda c: setattr(c(1), "name", "y"),
            lambda c: delattr(c(1), "name"),
            lambda c: setattr(c(1), "other", 1),
            lambda c: c(),
            lambda c: c(1, "n", [], 3, 4, 5, 6),
            lambda c: dc.replace(c(1), hidden=3),
            lambda c: dataclasses.replace(c(1), hidden=3),
        ):
            assert _outcome(act, theirs) == _outcome(act, mine)
        copy = dc.replace(b, name="q")
        assert (copy.name, copy.span, copy.hidden) == ("q", 1, 7)
        assert dataclasses.replace(b, name="z").name == "z"
        assert dataclasses.asdict(a) == dataclasses.asdict(b)
        assert dataclasses.is_dataclass(b) and dc.is_dataclass(mine) and dc.is_dataclass(b)
        assert mine.__dataclass_params__.frozen is bool(options.get("frozen"))
    if options.get("frozen"):
        with pytest.raises(dataclasses.FrozenInstanceError):
            ours[0](1).name = "z"


@pytest.mark.parametrize("frozen", [False, True])
def test_standard_and_cgpy_dataclasses_subclass_each_other(frozen: bool) -> None:
    _, mine = _classes(dc.dataclass, dc.field, frozen=frozen)

    @dataclasses.dataclass(frozen=frozen)
    class Standard(mine):  # type: ignore[misc, valid-type]
        more: int = 1

    @dc.dataclass(frozen=frozen)
    class Again(Standard):
        last: int = 2

    names = [f.name for f in dc.fields(Again)]
    assert names == ["span", "name", "items", "tag", "hidden", "extra", "more", "last"]
    assert Again(1, last=5) == Again(1, last=5) and Again(1).more == 1
    assert dataclasses.fields(Again)[-1].name == "last"


def test_mixing_frozen_and_not_is_refused() -> None:
    frozen, _ = _classes(dc.dataclass, dc.field, frozen=True)
    with pytest.raises(TypeError, match="non-frozen dataclass from a frozen one"):

        @dc.dataclass
        class Thawed(frozen):  # type: ignore[misc, valid-type]
            x: int = 0


def test_what_the_standard_decorator_rejects_is_rejected() -> None:
    with pytest.raises(ValueError, match="mutable default"):

        @dc.dataclass
        class Shared:
            items: list[int] = []  # noqa: RUF012 - the mistake under test

    with pytest.raises(TypeError, match="non-default argument 'b' follows default argument"):

        @dc.dataclass
        class Order:
            a: int = 0
            b: int  # type: ignore[misc]

    with pytest.raises(TypeError, match="'x' is a field but has no type annotation"):

        @dc.dataclass
        class Unannotated:
            x = dc.field(default=1)


def test_unusual_options_go_to_the_standard_decorator() -> None:
    @dc.dataclass(order=True)  # type: ignore[call-overload, misc]
    class Ordered:
        n: int
        tags: list[str] = dc.field(default_factory=list)

    assert Ordered(1) < Ordered(2)
    assert "__cgpy_fields__" not in Ordered.__dict__
    assert Ordered(1).tags == []


def test_every_compile_path_class_agrees_with_the_standard_view() -> None:
    from cgpy.frontend import ast
    from cgpy.ir import nodes, types

    checked = 0
    for module in (ast, nodes, types):
        for value in vars(module).values():
            if isinstance(value, type) and "__cgpy_fields__" in value.__dict__:
                mine = [(f.name, f.init, f.compare) for f in dc.fields(value)]
                std = [(f.name, f.init, f.compare) for f in dataclasses.fields(value)]
                assert mine == std, value
                checked += 1
    assert checked > 80


def test_methods_are_written_at_their_first_look_up() -> None:
    @dc.dataclass(frozen=True)
    class Point:
        x: int
        y: int = 2

    class Plain(Point):  # no decorator: it inherits Point's methods, unwritten
        pass

    assert type(Point.__dict__["__init__"]).__name__ == "_Unmade"
    assert "__cgpy_pending__" in Point.__dict__
    assert Plain(1) == Plain(1) != Point(1)  # the subclass's look-up writes Point's methods
    assert "__cgpy_pending__" not in Point.__dict__
    made = {n: Point.__dict__[n] for n in ("__init__", "__eq__", "__hash__", "__setattr__")}
    assert all(type(f).__name__ == "function" for f in made.values()), made
    assert made["__init__"].__qualname__.endswith("Point.__init__")
    assert hash(Point(1)) == hash((1, 2)) and repr(Point(3)).endswith("Point(x=3, y=2)")

    @dc.dataclass
    class Fresh:
        x: int
        y: int = 2

    import inspect

    # introspection before any instance sees the written method, not a stand-in
    assert str(inspect.signature(Fresh)) == "(x, y=2)"
    for first in (hash, repr, lambda c: c == c, lambda c: setattr(c, "x", 5)):

        @dc.dataclass(frozen=True)
        class Each:
            x: int

        instance = object.__new__(Each)  # no __init__: another method is the first look-up
        object.__setattr__(instance, "x", 1)
        try:
            first(instance)
        except dataclasses.FrozenInstanceError:
            pass
        assert "__cgpy_pending__" not in Each.__dict__


# ----------------------------------------------------------------------------- the code cache


def _fresh_cache(monkeypatch: pytest.MonkeyPatch, folder: Path) -> Any:
    monkeypatch.setenv("CGPY_CACHE_DIR", str(folder))
    return dc._CodeCache()


TEXT = "def __create_fn__():\n    def f(self):\n        return 41 + 1\n    return (f,)\n"


def test_the_code_cache_round_trips(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    codes = _fresh_cache(monkeypatch, tmp_path)
    code = codes.code(TEXT)
    assert codes.grown and codes.save()
    again = _fresh_cache(monkeypatch, tmp_path)
    assert again.read()[TEXT].co_consts == code.co_consts
    scope: dict[str, Any] = {}
    exec(again.code(TEXT), scope)
    assert scope["__create_fn__"]()[0](None) == 42
    assert not again.grown  # nothing new to write


@pytest.mark.parametrize("damage", DAMAGES)
def test_a_damaged_code_cache_is_ignored(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, damage: str
) -> None:
    codes = _fresh_cache(monkeypatch, tmp_path)
    codes.code(TEXT)
    codes.save()
    path = codes.path()
    blob = damaged(path.read_bytes(), damage, codes.key())
    path.write_bytes(blob)
    again = _fresh_cache(monkeypatch, tmp_path)
    assert again.read() == {}
    again.code(TEXT)  # compiled in memory
    assert again.grown and again.save()
    assert TEXT in _fresh_cache(monkeypatch, tmp_path).read()  # written whole again


def test_an_unwritable_code_cache_compiles_in_memory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    codes = _fresh_cache(monkeypatch, blocker / "cgpy")
    scope: dict[str, Any] = {}
    exec(codes.code(TEXT), scope)
    assert scope["__create_fn__"]()[0](None) == 42
    assert codes.save() is False
    monkeypatch.delenv("CGPY_CACHE_DIR")
    monkeypatch.delenv("XDG_CACHE_HOME", raising=False)
    monkeypatch.delenv("HOME", raising=False)
    homeless = dc._CodeCache()
    assert homeless.path() is None and homeless.read() == {} and homeless.save() is False


def test_a_full_code_cache_keeps_what_the_process_used(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(dc, "MAX_ENTRIES", 3)
    codes = _fresh_cache(monkeypatch, tmp_path)
    for n in range(5):
        codes.code(TEXT.replace("41", str(n)))
    codes.save()
    again = _fresh_cache(monkeypatch, tmp_path)
    again.code(TEXT)
    again.save()
    assert list(_fresh_cache(monkeypatch, tmp_path).read()) == [TEXT]


def test_cache_blobs_are_checked(tmp_path: Path) -> None:
    import hashlib

    payload = b"tables\n" * 100
    blob = cache.encode("k1", payload)
    assert cache.decode("k1", blob) == payload
    assert cache.decode("k2", blob) is None
    assert cache.decode("k1", blob[:-1]) is None
    assert cache.decode("k1", b"other" + blob) is None
    assert cache.sha256(payload).hexdigest() == hashlib.sha256(payload).hexdigest()
    assert cache.write(tmp_path / "deep" / "x.bin", "k1", payload)
    assert cache.read(tmp_path / "deep" / "x.bin", "k1") == payload
    assert cache.read(tmp_path / "missing.bin", "k1") is None
    assert cache.read(None, "k1") is None and cache.write(None, "k1", payload) is False
    assert [p.name for p in (tmp_path / "deep").iterdir()] == ["x.bin"]  # no temporary left


# ----------------------------------------------------------------------------- without tempfile


def test_the_temporary_file_is_new_private_and_unique(tmp_path: Path) -> None:
    from cgpy.core.files import make_temp

    made = [make_temp(tmp_path, ".x.", ".tmp") for _ in range(20)]
    for fd, _ in made:
        os.close(fd)
    names = [Path(name) for _, name in made]
    assert len(set(names)) == 20
    for name in names:
        assert name.parent == tmp_path
        assert name.name.startswith(".x.") and name.name.endswith(".tmp")
        assert (name.stat().st_mode & 0o777) == 0o600


def test_a_taken_temporary_name_is_never_opened(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from cgpy.core import files

    monkeypatch.setattr(files.os, "urandom", lambda n: b"\0" * n)  # every try: the same name
    fd, name = files.make_temp(tmp_path, "a", "")
    os.write(fd, b"first")
    os.close(fd)
    with pytest.raises(FileExistsError):
        files.make_temp(tmp_path, "a", "")
    assert Path(name).read_bytes() == b"first"
    link = tmp_path / "b000000000000"
    link.symlink_to(tmp_path / "elsewhere")
    with pytest.raises(FileExistsError):  # a dangling link is not followed
        files.make_temp(tmp_path, "b", "")
    assert not (tmp_path / "elsewhere").exists()


def test_the_help_is_as_wide_as_argparse_makes_it(monkeypatch: pytest.MonkeyPatch) -> None:
    import argparse

    from cgpy.cli import main, options

    def compile_help() -> str:
        top = main.build_parser("compile")
        sub = next(a for a in top._actions if isinstance(a, argparse._SubParsersAction))
        return str(sub.choices["compile"].format_help())

    for columns in ("60", "132"):
        monkeypatch.setenv("COLUMNS", columns)
        ours = compile_help()
        with monkeypatch.context() as m:  # the standard formatter, which asks shutil
            standard = argparse.ArgumentParser._get_formatter
            m.setattr(options.CommandParser, "_get_formatter", standard)
            assert compile_help() == ours
        assert options.help_width() == int(columns) - 2
    monkeypatch.delenv("COLUMNS")
    assert options.help_width() >= 1  # the terminal's, or 80 without one


# ----------------------------------------------------------------------------- code cache groups


def test_each_package_has_its_own_code_file(tmp_path: Path) -> None:
    done = _compile_in_fresh_process(tmp_path / "cache", tmp_path / "out.glsl")
    assert done["code"] == 0
    tag = sys.implementation.cache_tag
    names = {p.name for p in (tmp_path / "cache").glob("dataclass-*.bin")}
    for group in ("frontend", "ir", "sema", "backends-glsl", "core"):
        assert f"dataclass-{tag}-{group}.bin" in names, names
    # a compile makes none of the runtime's host or GPU classes, nor any outside cgpy
    assert not any(
        n.endswith(("-runtime-host.bin", "-runtime-gpu.bin", "-other.bin")) for n in names
    )
    assert dc._group("cgpy.frontend.ast") == "frontend"
    assert dc._group("cgpy.backends.glsl.writer") == "backends-glsl"
    assert dc._group("cgpy.api") == "cgpy" and dc._group("test_x") == "other"


def test_what_other_versions_left_is_dropped(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(dc, "STALE_SLACK", 2)
    old = _fresh_cache(monkeypatch, tmp_path)
    for n in range(10):  # another cgpy version's texts
        old.code(TEXT.replace("41", str(100 + n)))
    old.save()
    assert len(_fresh_cache(monkeypatch, tmp_path).read()) == 10
    new = _fresh_cache(monkeypatch, tmp_path)
    new.code(TEXT)
    new.code(TEXT.replace("41", "7"))
    new.save()  # 12 texts > 2 * 2 used + 2: only the two used are kept
    assert sorted(_fresh_cache(monkeypatch, tmp_path).read()) == sorted(
        [TEXT, TEXT.replace("41", "7")]
    )
    few = _fresh_cache(monkeypatch, tmp_path)
    few.code(TEXT.replace("41", "8"))
    few.save()  # 3 texts <= 2 * 1 + 2: merged
    assert len(_fresh_cache(monkeypatch, tmp_path).read()) == 3


SCENE = ROOT / "examples" / "lab5" / "task4_cook_torrance.toml"

#: runs ``cgpy run`` in this process, counting ctypes.util.find_library's calls (each runs
#: ``ldconfig -p`` in a subprocess), and prints the modules it imported and those calls as JSON
_RUN_AND_LIST = """
import json, sys
import ctypes.util
found = []
_find = ctypes.util.find_library
ctypes.util.find_library = lambda name: (found.append(name), _find(name))[1]
before = set(sys.modules)
from cgpy.cli.main import main
code = main(["run", *sys.argv[1:]])
print(json.dumps({"code": code, "modules": sorted(set(sys.modules) - before), "found": found}))
"""


def _run_in_fresh_process(tmp_path: Path, *args: str) -> dict[str, Any]:
    env = fresh_env(tmp_path / "cache")
    proc = _python(["-c", _RUN_AND_LIST, *args], env, cwd=tmp_path)
    result: dict[str, Any] = json.loads(proc.stdout.splitlines()[-1])
    return result


def _imported(modules: list[str], package: str) -> list[str]:
    return [m for m in modules if m == package or m.startswith(package + ".")]


def test_cgpy_run_writes_its_png_without_pillow(tmp_path: Path) -> None:
    # the NumPy backend, so that this runs without OpenGL; a small picture, the same path
    out = tmp_path / "cpu.png"
    ran = _run_in_fresh_process(tmp_path, str(SCENE), "--backend", "numpy", "--size", "48x32",
                                "-o", str(out))  # fmt: skip
    assert ran["code"] == 0
    assert _imported(ran["modules"], "PIL") == []
    assert "cgpy.runtime.assets.images" in ran["modules"]  # the check itself sees imports
    assert out.read_bytes().startswith(b"\x89PNG\r\n\x1a\n")


def test_cgpy_run_on_the_gpu_neither_imports_pillow_nor_searches_for_egl(
    tmp_path: Path, gl_context: Any
) -> None:
    # gl_context: skips where no headless OpenGL context can be made
    out = tmp_path / "gpu.png"
    ran = _run_in_fresh_process(tmp_path, str(SCENE), "--backend", "gpu", "--size", "64x64",
                                "-o", str(out))  # fmt: skip
    assert ran["code"] == 0
    assert "moderngl" in ran["modules"]
    assert _imported(ran["modules"], "PIL") == []
    assert ran["found"] == [], "libEGL/libGL were looked up with find_library (ldconfig)"
    from PIL import Image

    with Image.open(out) as im:
        assert (im.format, im.size, im.mode) == ("PNG", (64, 64), "RGB")


def test_cgpy_run_on_the_gpu_imports_no_numpy(tmp_path: Path, gl_context: Any) -> None:
    # gl_context: skips where no headless OpenGL context can be made.  The first run in a
    # fresh cache folder builds the teapot with NumPy and caches its bytes; the runs after it
    # (the scene file, and the two-file form) need no NumPy at all
    first = _run_in_fresh_process(tmp_path, str(SCENE), "--backend", "gpu", "--size", "64x48",
                                  "-o", str(tmp_path / "first.png"))  # fmt: skip
    assert first["code"] == 0
    assert "numpy" in first["modules"]  # the check sees NumPy where it is imported
    assert list((tmp_path / "cache").glob("teapot-*.bin"))
    again = _run_in_fresh_process(tmp_path, str(SCENE), "--backend", "gpu", "--size", "64x48",
                                  "-o", str(tmp_path / "again.png"))  # fmt: skip
    assert again["code"] == 0
    assert _imported(again["modules"], "numpy") == []
    lab5 = ROOT / "shaders_cg" / "lab5"
    pair = _run_in_fresh_process(tmp_path, str(lab5 / "task4_vertex.cg"),
                                 str(lab5 / "task4_fragment.cg"), "--backend", "gpu",
                                 "--size", "32x32", "--uniform", "lightDir=1,1,1",
                                 "--state", "modelViewProj=MODELVIEW_PROJECTION",
                                 "-o", str(tmp_path / "pair.png"))  # fmt: skip
    assert pair["code"] == 0
    assert _imported(pair["modules"], "numpy") == []
    # the same pixels as the run that built the teapot with NumPy
    assert (tmp_path / "again.png").read_bytes() == (tmp_path / "first.png").read_bytes()


# ----------------------------------------------------------------------------- the collector


#: the collector's state when ``cgpy compile`` starts its work, seen from inside the command
_GC_AT_RUN = """
import gc, sys
import cgpy.cli.compile as c
real = c.run
def run(args):
    print("gc enabled:", gc.isenabled(), file=sys.stderr)
    return real(args)
c.run = run
import cgpy.cli.main as m
if sys.argv[1] == "main":
    sys.exit(m.main(sys.argv[2:]))
sys.argv[1:2] = []
m.console()
"""


@pytest.mark.parametrize(
    "how, batch, enabled",
    [("console", False, False), ("console", True, True), ("main", False, True)],
    ids=["one file", "batch", "main() in a process"],
)
def test_the_collector_is_paused_for_one_files_compile(
    tmp_path: Path, how: str, batch: bool, enabled: bool
) -> None:
    env = fresh_env(tmp_path / "cache")
    out = ["--out-dir", str(tmp_path / "out"), "-j", "1"] if batch else ["-o", str(tmp_path / "x")]
    proc = _python(["-c", _GC_AT_RUN, how, "compile", str(PROGRAM), *out], env)
    assert f"gc enabled: {enabled}" in proc.stderr
    written = tmp_path / "out" / "task4_fragment.frag" if batch else tmp_path / "x"
    assert "void main()" in written.read_text()


# ----------------------------------------------------------------------------- no typing

#: ``cgpy compile`` with ``typing`` made unimportable once the ``cgpy`` package is imported
#: (its ``__init__`` still imports it: another helper's file this round), so that any module of
#: the compile path importing it at run time fails the compile (argv[1] "block"; "free": as
#: ever); prints the exit code and whether typing came back
_COMPILE_WITHOUT_TYPING = """
import sys
import cgpy
if sys.argv.pop(1) == "block":
    for name in [n for n in sys.modules if n == "typing" or n.startswith("typing.")]:
        del sys.modules[name]
    sys.modules["typing"] = None  # a later `import typing` raises ImportError
from cgpy.cli.main import main
code = main(["compile", sys.argv[1], "-o", sys.argv[2], *sys.argv[3:]])
print(code, "typing" in sys.modules and sys.modules["typing"] is not None)
"""


@pytest.mark.parametrize("target", ["glsl", "glsl-compat", "glsl-vulkan"])
def test_a_compile_imports_no_typing(tmp_path: Path, target: str) -> None:
    env = fresh_env(tmp_path / "cache")
    outputs = []
    for how in ("free", "block"):  # the first run builds the caches (Lark imports typing)
        out = tmp_path / f"{how}.glsl"
        proc = _python(
            ["-c", _COMPILE_WITHOUT_TYPING, how, str(PROGRAM), str(out), "--target", target], env
        )
        outputs.append(out.read_text())
    assert proc.stdout.split() == ["0", "False"], proc.stderr
    assert "void main()" in outputs[1] and outputs[1] == outputs[0]
