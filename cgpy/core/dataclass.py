"""Dataclasses whose generated methods are compiled once per machine, not once per process.

``dataclasses.dataclass`` writes each class's ``__init__``, ``__repr__`` and ``__eq__`` (and,
when frozen, ``__setattr__``, ``__delattr__`` and ``__hash__``) as source text and compiles
every one of them in every process: about 0.4 ms a class on the 2-core VM, and a ``cgpy
compile`` defines some 140 classes (the syntax tree, the IR, the intrinsics table), which made
their creation the largest part of its start-up.  ``dataclass`` here asks the standard decorator
for the fields only (``init``, ``repr`` and ``eq`` off, so ``dataclasses.fields``, ``replace`` and
``is_dataclass`` see an ordinary dataclass) and writes the same methods from the same kind of
text, with the same behaviour and speed; but each text is compiled once, its code object kept in
cgpy's cache (``core/cache.py``, keyed by the text itself and the interpreter's version), and a
later process only runs it.  Where the cache cannot be read or written, texts are compiled as
the standard decorator would compile them.

Only the options cgpy uses are taken over (``eq``, ``frozen``); a class that asks for anything
else, or uses ``InitVar`` or ``KW_ONLY``, goes to the standard decorator unchanged.  The type
checker sees ``dataclasses.dataclass`` itself.  One difference is kept on purpose: the standard
decorator is told ``frozen=False`` (so it writes no methods), which means a *standard* frozen
dataclass cannot subclass a frozen class made here; within cgpy every class uses this module,
which checks that frozen and non-frozen classes are not mixed in one hierarchy.
"""

from __future__ import annotations

import atexit
import builtins
import dataclasses
import marshal
import reprlib
import sys
from dataclasses import MISSING, FrozenInstanceError
from dataclasses import field as field
from pathlib import Path
from types import CodeType
from typing import TYPE_CHECKING, Any

from cgpy.core import cache

#: the layout of the cache file's payload: {text: code object}
FORMAT = 1
#: past this many texts in the cache file, it keeps only those the writing process used
MAX_ENTRIES = 4096
#: what this module's own classes carry, with their frozenness
_MARK = "__cgpy_frozen__"

class _Factory:
    """The default of a parameter whose field has a ``default_factory``."""

    def __repr__(self) -> str:
        return "<factory>"


_HAS_FACTORY = _Factory()


class _CodeCache:
    """Code objects of method texts: loaded from the cache file once, saved at exit if grown."""

    def __init__(self) -> None:
        self.codes: dict[str, CodeType] | None = None
        self.used: set[str] = set()
        self.grown = False

    @staticmethod
    def key() -> str:
        return f"{sys.implementation.cache_tag}-{sys.hexversion:x}-f{FORMAT}"

    @staticmethod
    def path() -> Path | None:
        folder = cache.cache_dir()
        if folder is None:
            return None
        return folder / f"dataclass-{sys.implementation.cache_tag}.bin"

    @classmethod
    def read(cls) -> dict[str, CodeType]:
        """The texts and codes in the cache file; empty where it is missing or unusable."""
        payload = cache.read(cls.path(), cls.key())
        if payload is None:
            return {}
        try:
            data = marshal.loads(payload)
        except (ValueError, EOFError, TypeError):
            return {}
        if not isinstance(data, dict):
            return {}
        if not all(type(k) is str and type(v) is CodeType for k, v in data.items()):
            return {}
        return data

    def code(self, text: str) -> CodeType:
        codes = self.codes
        if codes is None:
            codes = self.codes = self.read()
        self.used.add(text)
        found = codes.get(text)
        if found is None:
            found = codes[text] = compile(text, "<cgpy dataclass>", "exec")
            if not self.grown:
                self.grown = True
                atexit.register(self.save)
        return found

    def save(self) -> bool:
        """Write the codes (merged with what another process may have written since)."""
        if self.codes is None:
            return False
        merged = self.read()
        merged.update(self.codes)
        if len(merged) > MAX_ENTRIES:
            merged = {t: self.codes[t] for t in self.used}
        return cache.write(self.path(), self.key(), marshal.dumps(merged))


CODES = _CodeCache()


def _doc(cls: type, fields: tuple[dataclasses.Field[Any], ...]) -> str:
    """A doc string like the standard decorator's: the class and its ``__init__``'s parameters."""
    words = []
    for f in fields:
        if not f.init:
            continue
        word = f"{f.name}: {f.type!r}" if isinstance(f.type, str) else f.name
        if f.default is not MISSING:
            word += f" = {f.default!r}"
        elif f.default_factory is not MISSING:
            word += " = <factory>"
        words.append(word)
    return f"{cls.__name__}({', '.join(words)})"


def _methods(
    cls: type,
    fields: tuple[dataclasses.Field[Any], ...],
    eq: bool,
    frozen: bool,
    implicit_hash: bool,
) -> tuple[str, dict[str, Any], list[str]]:
    """The text of ``__create_fn__``, which returns the methods ``cls`` lacks; the values of its
    parameters; the methods' names.  The text names fields, never values, so classes of one
    shape share it."""
    own = cls.__dict__
    names: list[str] = []
    env: dict[str, Any] = {"__dataclass_cls__": cls, "__dataclass_object__": object}
    body: list[str] = []
    if "__init__" not in own:
        self_name = "__dataclass_self__" if any(f.name == "self" for f in fields) else "self"
        params = [self_name]
        lines = []
        seen_default = False
        for f in fields:
            name = f.name
            factory = f.default_factory is not MISSING
            if f.init:
                if f.default is not MISSING:
                    env[f"__dataclass_dflt_{name}__"] = f.default
                    params.append(f"{name}=__dataclass_dflt_{name}__")
                    seen_default = True
                elif factory:
                    env["__dataclass_factory__"] = _HAS_FACTORY
                    params.append(f"{name}=__dataclass_factory__")
                    seen_default = True
                elif seen_default:
                    raise TypeError(f"non-default argument {name!r} follows default argument")
                else:
                    params.append(name)
            if factory:
                env[f"__dataclass_dflt_{name}__"] = f.default_factory
                value = f"__dataclass_dflt_{name}__()"
                if f.init:
                    value += f" if {name} is __dataclass_factory__ else {name}"
            elif f.init:
                value = name
            else:
                continue  # a class attribute holds its default
            if frozen:
                lines.append(f"__dataclass_object__.__setattr__({self_name}, {name!r}, {value})")
            else:
                lines.append(f"{self_name}.{name} = {value}")
        if hasattr(cls, "__post_init__"):
            lines.append(f"{self_name}.__post_init__()")
        body.append(f"def __init__({', '.join(params)}):")
        body.extend(f"    {line}" for line in lines or ["pass"])
        names.append("__init__")
    if "__repr__" not in own:
        shown = ", ".join(f"{f.name}={{self.{f.name}!r}}" for f in fields if f.repr)
        body.append("def __repr__(self):")
        body.append(f'    return self.__class__.__qualname__ + f"({shown})"')
        names.append("__repr__")
    compared = [f.name for f in fields if f.compare]
    if eq and "__eq__" not in own:
        mine = "".join(f"self.{n}," for n in compared)
        theirs = "".join(f"other.{n}," for n in compared)
        body.append("def __eq__(self, other):")
        body.append("    if other.__class__ is self.__class__:")
        body.append(f"        return ({mine})==({theirs})")
        body.append("    return NotImplemented")
        names.append("__eq__")
    if frozen:
        for method, verb, args in (
            ("__setattr__", "assign to", "name, value"),
            ("__delattr__", "delete", "name"),
        ):
            if method in own:
                raise TypeError(f"Cannot overwrite attribute {method} in class {cls.__name__}")
            listed = "{" + ", ".join(repr(f.name) for f in fields) + "}" if fields else "()"
            body.append(f"def {method}(self, {args}):")
            body.append(f"    if type(self) is __dataclass_cls__ or name in {listed}:")
            env["__dataclass_error__"] = FrozenInstanceError
            body.append(f'        raise __dataclass_error__(f"cannot {verb} field {{name!r}}")')
            body.append(f"    super(__dataclass_cls__, self).{method}({args})")
            names.append(method)
    if eq and frozen and implicit_hash:
        hashed = [f.name for f in fields if (f.compare if f.hash is None else f.hash)]
        body.append("def __hash__(self):")
        body.append(f"    return hash(({''.join(f'self.{n},' for n in hashed)}))")
        names.append("__hash__")
    head = f"def __create_fn__({', '.join(sorted(env))}):"
    text = "\n".join([head, *(f"    {line}" for line in body)])
    text += f"\n    return ({''.join(f'{n},' for n in names)})\n"
    return text, env, names


def _hash_is_implicit(cls: type) -> bool:
    """True where the class body has no ``__hash__`` of its own (Python sets ``__hash__ = None``
    in a body that defines ``__eq__`` alone: that one is not the class's own either)."""
    class_hash = cls.__dict__.get("__hash__", MISSING)
    return class_hash is MISSING or (class_hash is None and "__eq__" in cls.__dict__)


def _uses_standard_only(cls: type) -> bool:
    """Whether the class needs what only the standard decorator does (InitVar, KW_ONLY)."""
    notes = cls.__dict__.get("__annotations__", {})
    return any(
        "InitVar" in text or "KW_ONLY" in text
        for text in (n if isinstance(n, str) else repr(n) for n in notes.values())
    )


def _process(cls: type, eq: bool, frozen: bool) -> type:
    for base in cls.__mro__[1:]:
        base_frozen = base.__dict__.get(_MARK)
        if base_frozen is not None and base_frozen != frozen:
            which = "frozen" if frozen else "non-frozen"
            raise TypeError(f"cannot inherit {which} dataclass {cls.__name__} from a "
                            f"{'frozen' if base_frozen else 'non-frozen'} one")  # fmt: skip
    implicit_hash = _hash_is_implicit(cls)
    if not cls.__doc__:
        cls.__doc__ = cls.__name__  # the real one below; this spares the standard decorator
        # its inspect.signature() of the class
        documented = False
    else:
        documented = True
    dataclasses.dataclass(cls, init=False, repr=False, eq=False)
    fields = dataclasses.fields(cls)  # type: ignore[arg-type]
    if any(f.kw_only is True for f in fields):
        raise TypeError(f"{cls.__name__}: keyword-only fields need dataclasses.dataclass")
    if not documented:
        cls.__doc__ = _doc(cls, fields)
    text, env, names = _methods(cls, fields, eq, frozen, implicit_hash)
    scope: dict[str, Any] = {"__builtins__": builtins}
    exec(CODES.code(text), scope)
    made = scope["__create_fn__"](**env)
    for name, fn in zip(names, made, strict=True):
        fn.__qualname__ = f"{cls.__qualname__}.{name}"
        if name == "__repr__":
            fn = reprlib.recursive_repr("...")(fn)
        setattr(cls, name, fn)
    if eq and not frozen and implicit_hash:
        cls.__hash__ = None  # type: ignore[assignment]
    setattr(cls, _MARK, frozen)
    return cls


if TYPE_CHECKING:
    from dataclasses import dataclass as dataclass
else:

    def dataclass(cls=None, /, *, eq=True, frozen=False, **options):
        """``dataclasses.dataclass`` with its methods' code cached (see the module's doc)."""

        def wrap(c):
            if options or _uses_standard_only(c):
                return dataclasses.dataclass(c, eq=eq, frozen=frozen, **options)
            return _process(c, eq, frozen)

        return wrap if cls is None else wrap(cls)


__all__ = ["dataclass", "field"]
