"""Regular expressions compiled once per machine: ``re``'s own cache, filled from cgpy's.

``re`` parses and compiles a pattern in Python (``re._parser``, ``re._compiler``): 0.03-0.8 ms a
pattern on the 2-core VM, and a ``cgpy compile`` makes ~50 of them (the lexers' combined
patterns, the preprocessor's, the writer's), ~7 ms of every process's start-up.  What ``re``
makes of a pattern is a list of integers for its C engine, handed to ``_sre.compile`` with the
pattern's flags and groups.  Those arguments do not change between processes, so:

* ``prime()`` (run where a compile begins, before the compile's modules compile a pattern:
  ``cgpy.api``'s import and ``cli.main.main``) reads them from cgpy's cache folder
  (``core/cache.py``: key and checksum checked), makes each pattern with ``_sre.compile``
  (which checks the list as it does for ``re``'s own) and puts it into ``re``'s cache under
  the key ``re._compile`` looks for, so ``re.compile``,
  ``re.match``, ``re.sub`` ... anywhere in the process find it made;
* ``save()``, which the ``cgpy`` command runs before it exits (``cli/main.console``), adds the
  patterns the process compiled that the file lacks: their arguments are made again with
  ``re``'s own parser and compiler, and kept only if the pattern they make is equal (same
  flags, text and compiled code: ``Pattern.__eq__``) to the one ``re`` makes.  A program that
  imports cgpy (a test run, a user's script) reads the file but does not grow it with its own
  patterns.

A pattern is the same object ``re.compile`` would return, from the same code.  The file's key
holds the interpreter's version and ``_sre``'s magic number, so another Python never reads it;
``re``'s cache layout is that of CPython 3.11-3.13, where this was checked: elsewhere (another
version, another implementation) nothing is read or written and ``re`` compiles as usual.
"""

from __future__ import annotations

import marshal
import os
import re
import sys

from cgpy.core import cache

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Any

_sre: Any
try:
    import _sre  # type: ignore[import-not-found, no-redef]  # re's engine, loaded with re
except ImportError:  # another implementation's re: nothing is cached
    _sre = None

#: the layout of the cache file's payload: {(pattern, flags): (flags, code, groups, groupindex,
#: indexgroup)}, the arguments of ``_sre.compile`` after the pattern
FORMAT = 1
#: the interpreters whose ``re._cache`` and ``re._compiler`` this module was checked against
VERSIONS = ((3, 11), (3, 12), (3, 13))
#: past this many patterns, a file keeps only those the writing process compiled itself (a
#: program that makes patterns from its input would otherwise grow it without end)
MAX_ENTRIES = 256

#: (pattern, flags) of the patterns made from the file, which need not be saved again
_from_file: set[tuple[str | bytes, int]] = set()
_primed = False

#: the arguments of ``_sre.compile`` after the pattern
if TYPE_CHECKING:  # a type for the checker alone (no typing at run time)
    Arguments = tuple[int, list[int], int, dict[Any, int], tuple[Any, ...]]


def supported() -> bool:
    """Whether this interpreter's ``re`` is one this module knows how to fill."""
    return (
        sys.implementation.name == "cpython"
        and _sre is not None
        and sys.version_info[:2] in VERSIONS
        and isinstance(getattr(re, "_cache", None), dict)
    )


def _key() -> str:
    tag = sys.implementation.cache_tag
    return f"{tag}-{sys.hexversion:x}-{_sre.MAGIC}-{_sre.CODESIZE}-f{FORMAT}"


def path() -> str | None:
    """The cache file, or None where there is no cache folder."""
    folder = cache.folder()
    if folder is None:
        return None
    return os.path.join(folder, f"regex-{sys.implementation.cache_tag}.bin")


def _read() -> dict[tuple[str | bytes, int], Arguments]:
    """The file's patterns, or nothing where it is missing, stale, damaged or not this layout."""
    data = cache.read_dict(path(), _key())
    for key, args in data.items():
        if not (
            type(key) is tuple
            and len(key) == 2
            and type(key[0]) in (str, bytes)
            and type(key[1]) is int
            and type(args) is tuple
            and len(args) == 5
            and type(args[0]) is int
            and type(args[1]) is list
            and type(args[2]) is int
            and type(args[3]) is dict
            and type(args[4]) is tuple
        ):
            return {}
    return data


def prime() -> int:
    """Put the cached patterns into ``re``'s cache (once a process); how many were made."""
    global _primed
    if _primed or not supported():
        return 0
    _primed = True
    made = 0
    store: dict[Any, Any] = re._cache  # type: ignore[attr-defined]
    for (pattern, flags), args in _read().items():
        key = (type(pattern), pattern, flags)
        if key in store:  # compiled before cgpy was imported (by the interpreter's site)
            _from_file.add((pattern, flags))
            continue
        try:
            store[key] = _sre.compile(pattern, *args)
        except (TypeError, ValueError, OverflowError, RuntimeError):
            continue  # a list this engine refuses: re compiles the pattern when asked
        _from_file.add((pattern, flags))
        made += 1
    return made


def arguments(pattern: str | bytes, flags: int) -> Arguments | None:
    """What ``re._compiler.compile`` hands ``_sre.compile`` for ``pattern`` (after it), or None
    where the pattern they make differs from ``re.compile``'s (or ``re`` cannot make it)."""
    from re import _compiler, _parser  # type: ignore[attr-defined]

    try:
        parsed = _parser.parse(pattern, flags)
        code = _compiler._code(parsed, flags)
        groupindex = dict(parsed.state.groupdict)
        indexgroup: list[Any] = [None] * parsed.state.groups
        for name, index in groupindex.items():
            indexgroup[index] = name
        args: Arguments = (
            int(flags | parsed.state.flags),
            [int(c) for c in code],  # the opcodes are int subclasses, which marshal refuses
            int(parsed.state.groups - 1),
            {name: int(index) for name, index in groupindex.items()},
            tuple(indexgroup),
        )
        if _sre.compile(pattern, *args) != _compiler.compile(pattern, flags):
            return None
    except Exception:  # noqa: BLE001 - a pattern this cannot copy is compiled by re, as ever
        return None
    return args


def save() -> bool:
    """Add the patterns this process compiled (those in ``re``'s cache that the file lacks);
    False where there were none, or the file could not be written."""
    if not supported() or "lark" in sys.modules:
        # a process that built the parser's tables with Lark (once per grammar) compiled Lark's
        # patterns, which no later process (loading the tables) compiles: every one would read
        # them for nothing
        return False
    new: dict[tuple[str | bytes, int], Arguments] = {}
    for kind, pattern, flags in list(re._cache):  # type: ignore[attr-defined]
        if kind not in (str, bytes) or type(flags) is not int or flags & re.DEBUG:
            continue
        if (pattern, flags) in _from_file:
            continue
        args = arguments(pattern, flags)
        if args is not None:
            new[(pattern, flags)] = args
    if not new:
        return False
    merged = _read()  # with what another process may have written since this one read it
    merged.update(new)
    if len(merged) > MAX_ENTRIES:
        merged = dict(list(new.items())[-MAX_ENTRIES:])
    _from_file.update(merged)
    try:
        payload = marshal.dumps(merged)
    except ValueError:  # something arguments() did not reduce to plain values
        return False
    return cache.write(path(), _key(), payload)
