"""Dataclasses that cost almost nothing to define: cgpy's replacement for ``dataclasses``.

``dataclasses.dataclass`` writes each class's ``__init__``, ``__repr__`` and ``__eq__`` (and,
when frozen, ``__setattr__``, ``__delattr__`` and ``__hash__``) as source text and compiles it
in every process, and importing ``dataclasses`` imports ``inspect`` (with ``ast``, ``dis`` and
``tokenize``).  A ``cgpy compile`` defines some 140 dataclasses (the syntax tree, the IR, the
intrinsics table); on the 2-core VM their creation was the largest part of its start-up.

``dataclass`` here writes the same methods from the same kind of text, so instances behave and
run exactly as the standard decorator's would; but each text is compiled once per machine: its
code object is kept in cgpy's cache (``core/cache.py``), keyed by the text itself and the
interpreter's version, and later processes only run it.  Where the cache cannot be read or
written, the texts are compiled in memory as the standard decorator would compile them.

The codes are kept in one file per cgpy package (``frontend``, ``sema``, ``backends-glsl``,
``runtime-host``, ...; ``other`` for classes outside cgpy, such as the tests'), read when the
first class of the package is made: reading and checking a file costs in proportion to its
size, and a ``cgpy compile`` then reads none of the runtime's or the tests' code.  A file that
a process grows keeps only what that process used once it holds more than twice that (what
other cgpy versions left behind).

``fields``, ``replace`` and ``is_dataclass`` work on these classes and on standard ones.  The
standard library sees ordinary dataclasses too: ``__dataclass_fields__`` and
``__dataclass_params__`` are made (importing ``dataclasses``) the first time something asks for
them, so ``dataclasses.fields``, ``replace``, ``asdict`` and standard subclasses work.

Only what cgpy uses is taken over: ``eq``, ``frozen``, fields with ``default``,
``default_factory``, ``init``, ``repr``, ``hash``, ``compare`` and ``metadata``, ``ClassVar``
annotations and ``__post_init__``.  A class that asks for more (another option, ``InitVar``,
``KW_ONLY``, ``kw_only``) goes to the standard decorator unchanged.  The type checker sees the
standard names themselves.
"""

from __future__ import annotations

import abc
import atexit
import builtins
import marshal
import os
import reprlib
import sys
import types
from collections.abc import Collection
from types import CodeType

from cgpy.core import cache

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from pathlib import Path
    from typing import Any

#: the layout of the cache file's payload: {text: code object}
FORMAT = 1
#: past this many texts in a cache file, it keeps only those the writing process used
MAX_ENTRIES = 4096
#: ... and past twice the texts the writing process used plus this many: what other versions of
#: cgpy (an upgrade, another checkout) left would otherwise be read by every later process
STALE_SLACK = 32


class _Missing:
    def __repr__(self) -> str:
        return "MISSING"


#: no default given (this module's own sentinel; ``dataclasses.MISSING`` is not imported)
MISSING: Any = _Missing()


class _Factory:
    """The default of a parameter whose field has a ``default_factory``."""

    def __repr__(self) -> str:
        return "<factory>"


_HAS_FACTORY = _Factory()


#: the metadata of a field given none (one read-only empty mapping, as the standard library's)
_NO_METADATA: Any = types.MappingProxyType({})


class Field:
    """One field: what ``dataclasses.Field`` records, for the options taken over here."""

    __slots__ = (
        "name", "type", "default", "default_factory", "init", "repr", "hash", "compare",
        "metadata", "kw_only",
    )  # fmt: skip

    def __init__(
        self,
        default: Any = MISSING,
        default_factory: Any = MISSING,
        init: bool = True,
        repr: bool = True,
        hash: bool | None = None,
        compare: bool = True,
        metadata: Any = None,
        kw_only: Any = MISSING,
    ) -> None:
        if default is not MISSING and default_factory is not MISSING:
            raise ValueError("cannot specify both default and default_factory")
        self.name: str = ""
        self.type: Any = None
        self.default = default
        self.default_factory = default_factory
        self.init = init
        self.repr = repr
        self.hash = hash
        self.compare = compare
        self.metadata = _NO_METADATA if metadata is None else types.MappingProxyType(metadata)
        self.kw_only = kw_only

    def options(self) -> dict[str, Any]:
        """The arguments of ``field()`` that make this field (for the standard library)."""
        given: dict[str, Any] = {
            "init": self.init,
            "repr": self.repr,
            "hash": self.hash,
            "compare": self.compare,
            "metadata": dict(self.metadata) or None,
        }
        if self.default is not MISSING:
            given["default"] = self.default
        if self.default_factory is not MISSING:
            given["default_factory"] = self.default_factory
        if self.kw_only is not MISSING:
            given["kw_only"] = self.kw_only
        return given

    def __repr__(self) -> str:
        return (
            f"Field(name={self.name!r},type={self.type!r},default={self.default!r},"
            f"default_factory={self.default_factory!r},init={self.init!r},repr={self.repr!r},"
            f"hash={self.hash!r},compare={self.compare!r},metadata={self.metadata!r})"
        )


# ----------------------------------------------------------------------------- compiled texts


def _group(module: str) -> str:
    """The cache file a class's code goes to, by the class's module: its cgpy package
    (``frontend``, ``sema``, ``backends-glsl``, ``runtime-host``, ...) or ``other`` (tests, a
    user's code), so that a process reads the code of the packages it imports and no more (a
    ``cgpy compile`` none of the runtime's or the tests' classes)."""
    parts = module.split(".")
    if parts[0] != "cgpy" or len(parts) < 3:
        return "other" if parts[0] != "cgpy" else "cgpy"
    if parts[1] in ("backends", "runtime") and len(parts) > 3:
        return f"{parts[1]}-{parts[2]}"
    return parts[1]


class _CodeCache:
    """Code objects of method texts: loaded from the cache file once, saved at exit if grown.
    ``group`` names the file (``_group``); "" is the one file of cgpy versions before groups."""

    def __init__(self, group: str = "") -> None:
        self.group = group
        self.codes: dict[str, CodeType] | None = None
        self.used: set[str] = set()
        self.grown = False

    @staticmethod
    def key() -> str:
        return f"{sys.implementation.cache_tag}-{sys.hexversion:x}-f{FORMAT}"

    def file(self) -> str | None:
        """The cache file's path (a string: no ``pathlib`` on the compile path)."""
        folder = cache.folder()
        if folder is None:
            return None
        tail = f"-{self.group}" if self.group else ""
        return os.path.join(folder, f"dataclass-{sys.implementation.cache_tag}{tail}.bin")

    def path(self) -> Path | None:
        """``file()`` as a ``Path``."""
        found = self.file()
        if found is None:
            return None
        from pathlib import Path

        return Path(found)

    def read(self) -> dict[str, CodeType]:
        """The texts and codes in the cache file; empty where it is missing or unusable."""
        data = cache.read_dict(self.file(), self.key())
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
        if len(merged) > min(MAX_ENTRIES, 2 * len(self.used) + STALE_SLACK):
            merged = {t: self.codes[t] for t in self.used}
        return cache.write(self.file(), self.key(), marshal.dumps(merged))


class _CodeCaches:
    """One ``_CodeCache`` per group, each read when a class of its group is first made."""

    def __init__(self) -> None:
        self.groups: dict[str, _CodeCache] = {}

    def code(self, text: str, module: str = "") -> CodeType:
        group = _group(module)
        found = self.groups.get(group)
        if found is None:
            found = self.groups[group] = _CodeCache(group)
        return found.code(text)


CODES = _CodeCaches()


# ----------------------------------------------------------------------------- fields


def _is_classvar(cls: type, annotation: object) -> bool:
    """Whether a class's annotation is ``ClassVar[...]`` (written as text, or an object)."""
    # typing as the class's module sees it: an annotation can only name its ClassVar where
    # typing is imported (and cgpy's compile path does not import it)
    typing: Any = sys.modules.get("typing")
    if typing is None:
        return False
    if not isinstance(annotation, str):
        return annotation is typing.ClassVar or typing.get_origin(annotation) is typing.ClassVar
    if "ClassVar" not in annotation:
        return False
    head = annotation.split("[", 1)[0].strip()
    module = sys.modules.get(cls.__module__)
    names = vars(module) if module is not None else {}
    if "." in head:
        prefix, _, name = head.rpartition(".")
        return name == "ClassVar" and names.get(prefix.strip()) is typing
    return names.get(head) is typing.ClassVar


def _needs_standard(cls: type) -> bool:
    """Whether the class uses what only the standard decorator does (InitVar, KW_ONLY)."""
    for note in cls.__dict__.get("__annotations__", {}).values():
        text = note if type(note) is str else repr(note)
        if "InitVar" in text or "KW_ONLY" in text:
            return True
    for value in cls.__dict__.values():
        if type(value) is Field and value.kw_only is not MISSING:
            return True
    return False


def _collect(cls: type, frozen: bool) -> dict[str, Field]:
    """The fields of ``cls``, its bases' first, as the standard decorator orders them."""
    found: dict[str, Field] = {}
    frozen_bases: list[bool] = []
    for base in cls.__mro__[-1:0:-1]:
        own: tuple[Field, ...] | None = base.__dict__.get("__cgpy_fields__")
        if own is not None:
            frozen_bases.append(base.__dict__["__cgpy_frozen__"])
        elif "__dataclass_fields__" in base.__dict__:  # a standard dataclass
            import dataclasses

            own = tuple(_from_standard(f) for f in dataclasses.fields(base))
            frozen_bases.append(bool(base.__dict__["__dataclass_params__"].frozen))
        for f in own or ():
            found[f.name] = f
    if frozen_bases:
        if any(frozen_bases) and not frozen:
            raise TypeError("cannot inherit non-frozen dataclass from a frozen one")
        if not any(frozen_bases) and frozen:
            raise TypeError("cannot inherit frozen dataclass from a non-frozen one")
    notes: dict[str, Any] = cls.__dict__.get("__annotations__", {})
    for name, annotation in notes.items():
        if _is_classvar(cls, annotation):
            if isinstance(cls.__dict__.get(name), Field):
                raise TypeError(f"field {name} cannot be a ClassVar with field()")
            continue
        default = getattr(cls, name, MISSING)
        if isinstance(default, Field):
            f = default
        else:
            if isinstance(default, types.MemberDescriptorType):
                default = MISSING  # a slot, not a default
            f = Field(default=default)
        f.name, f.type = name, annotation
        if f.default is not MISSING and f.default.__class__.__hash__ is None:
            raise ValueError(
                f"mutable default {type(f.default)} for field {name} is not allowed: "
                "use default_factory"
            )
        found[name] = f
        if isinstance(cls.__dict__.get(name), Field):
            if f.default is MISSING:
                delattr(cls, name)
            else:
                setattr(cls, name, f.default)
    for name, value in cls.__dict__.items():
        if isinstance(value, Field) and name not in notes:
            raise TypeError(f"{name!r} is a field but has no type annotation")
    return found


def _from_standard(f: Any) -> Field:
    """This module's record of a ``dataclasses.Field`` (from a standard base class)."""
    mine = Field(
        default=f.default if f.default is not _std_missing() else MISSING,
        default_factory=(
            f.default_factory if f.default_factory is not _std_missing() else MISSING
        ),
        init=f.init,
        repr=f.repr,
        hash=f.hash,
        compare=f.compare,
        metadata=f.metadata,
    )
    mine.name, mine.type = f.name, f.type
    return mine


def _std_missing() -> Any:
    import dataclasses

    return dataclasses.MISSING


# ----------------------------------------------------------------------------- methods


def _doc(cls: type, fields: tuple[Field, ...]) -> str:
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


def _method_names(
    cls: type, fields: tuple[Field, ...], eq: bool, frozen: bool, implicit_hash: bool
) -> tuple[str, ...]:
    """The methods the decorator writes for ``cls`` (those its body lacks), after the checks the
    standard decorator makes when it writes them (so a mistake is an error at the class)."""
    own = cls.__dict__
    names: list[str] = []
    if "__init__" not in own:
        seen_default = False
        for f in fields:
            if not f.init:
                continue
            if f.default is not MISSING or f.default_factory is not MISSING:
                seen_default = True
            elif seen_default:
                raise TypeError(f"non-default argument {f.name!r} follows default argument")
        names.append("__init__")
    if "__repr__" not in own:
        names.append("__repr__")
    if eq and "__eq__" not in own:
        names.append("__eq__")
    if frozen:
        for method in ("__setattr__", "__delattr__"):
            if method in own:
                raise TypeError(f"Cannot overwrite attribute {method} in class {cls.__name__}")
            names.append(method)
    if eq and frozen and implicit_hash:
        names.append("__hash__")
    return tuple(names)


def _methods(
    cls: type,
    fields: tuple[Field, ...],
    eq: bool,
    frozen: bool,
    implicit_hash: bool,
    own: Collection[str] = (),
    post_init: bool = False,
) -> tuple[str, dict[str, Any], list[str]]:
    """The text of ``__create_fn__``, which returns the methods ``cls`` lacks (``own``: the
    methods its body wrote); the values of its parameters; the methods' names.  The text names
    fields, never values, so classes of one shape share it.  ``post_init``: whether ``cls``
    has a ``__post_init__`` for ``__init__`` to call."""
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
        if post_init:
            lines.append(f"{self_name}.__post_init__()")
        body.append(f"def __init__({', '.join(params)}):")
        body.extend(f"    {line}" for line in lines or ["pass"])
        names.append("__init__")
    if "__repr__" not in own:
        shown = ", ".join(f"{f.name}={{self.{f.name}!r}}" for f in fields if f.repr)
        body.append("def __repr__(self):")
        body.append(f'    return self.__class__.__qualname__ + f"({shown})"')
        names.append("__repr__")
    if eq and "__eq__" not in own:
        compared = [f.name for f in fields if f.compare]
        mine = "".join(f"self.{n}," for n in compared)
        theirs = "".join(f"other.{n}," for n in compared)
        body.append("def __eq__(self, other):")
        body.append("    if other.__class__ is self.__class__:")
        body.append(f"        return ({mine})==({theirs})")
        body.append("    return NotImplemented")
        names.append("__eq__")
    if frozen:
        listed = "{" + ", ".join(repr(f.name) for f in fields) + "}" if fields else "()"
        env["__dataclass_error__"] = _frozen_error
        for method, verb, args in (
            ("__setattr__", "assign to", "name, value"),
            ("__delattr__", "delete", "name"),
        ):
            if method in own:
                raise TypeError(f"Cannot overwrite attribute {method} in class {cls.__name__}")
            body.append(f"def {method}(self, {args}):")
            body.append(f"    if type(self) is __dataclass_cls__ or name in {listed}:")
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


# ----------------------------------------------------------------------------- the standard view


class _StandardView:
    """``__dataclass_fields__`` or ``__dataclass_params__`` (``which``) of a class made here,
    made by the standard library (from a stand-in class with the same fields) when first asked
    for; both then replace their views in the class."""

    def __init__(self, owner: type, which: str) -> None:
        self.owner = owner
        self.which = which

    def __get__(self, obj: object, objtype: type | None = None) -> Any:
        import dataclasses

        owner = self.owner
        notes: dict[str, Any] = {}
        space: dict[str, Any] = {"__annotations__": notes, "__module__": owner.__module__}
        for f in owner.__dict__["__cgpy_fields__"]:
            notes[f.name] = f.type
            space[f.name] = dataclasses.field(**f.options())
        stand_in: Any = dataclasses.dataclass(
            type(owner.__name__, (), space), init=False, repr=False, eq=False
        )
        params = stand_in.__dataclass_params__
        params.init = params.repr = True
        params.eq = owner.__dict__["__cgpy_eq__"]
        params.frozen = owner.__dict__["__cgpy_frozen__"]
        made = {"__dataclass_fields__": dict(stand_in.__dataclass_fields__),
                "__dataclass_params__": params}  # fmt: skip
        for name, value in made.items():
            type.__setattr__(owner, name, value)
        return made[self.which]


def _frozen_error(message: str) -> AttributeError:
    """The standard library's FrozenInstanceError (``except dataclasses.FrozenInstanceError``
    catches it), imported only when an assignment to a frozen field is refused."""
    import dataclasses

    return dataclasses.FrozenInstanceError(message)


# ----------------------------------------------------------------------------- the decorator


class _Unmade:
    """A method of a class made here, not written yet: the first look-up of any of the class's
    methods (``Point(...)`` looks up ``__init__``, ``hash(p)`` ``__hash__``) writes them all
    (``_make_methods``) in place of these and gives the real one.  A ``cgpy compile`` creates
    ~140 classes and calls the methods of ~60 (few ever compare, hash or print an instance), so
    most classes never pay for their methods: ~5 ms of its start-up on the 2-core VM."""

    __slots__ = ("owner", "name")

    def __init__(self, owner: type, name: str) -> None:
        self.owner = owner
        self.name = name

    def __get__(self, obj: object, objtype: type | None = None) -> Any:
        _make_methods(self.owner)
        return self.owner.__dict__[self.name].__get__(obj, objtype)


#: a class whose methods are not written yet: what writing them needs (``_make_methods``)
_Pending = tuple[tuple[Field, ...], bool, bool, bool, frozenset[str], bool]


def _make_methods(cls: type) -> None:
    """Write the methods ``_process`` left unmade on ``cls`` (nothing if they are written)."""
    pending: _Pending | None = cls.__dict__.get("__cgpy_pending__")
    if pending is None:
        return
    fields, eq, frozen, implicit_hash, own, post_init = pending
    text, env, names = _methods(cls, fields, eq, frozen, implicit_hash, own, post_init)
    scope: dict[str, Any] = {"__builtins__": builtins}
    exec(CODES.code(text, cls.__module__), scope)
    for name, fn in zip(names, scope["__create_fn__"](**env), strict=True):
        fn.__qualname__ = f"{cls.__qualname__}.{name}"
        type.__setattr__(cls, name, reprlib.recursive_repr("...")(fn) if name == "__repr__" else fn)
    if "__cgpy_pending__" in cls.__dict__:  # another thread may have written them meanwhile
        type.__delattr__(cls, "__cgpy_pending__")


def _process(cls: type, eq: bool, frozen: bool) -> type:
    implicit_hash = _hash_is_implicit(cls)
    fields = tuple(_collect(cls, frozen).values())
    names = _method_names(cls, fields, eq, frozen, implicit_hash)
    own = frozenset(n for n in ("__init__", "__repr__", "__eq__") if n in cls.__dict__)
    pending: _Pending = (fields, eq, frozen, implicit_hash, own, hasattr(cls, "__post_init__"))
    made: dict[str, Any] = {"__cgpy_fields__": fields, "__cgpy_frozen__": frozen, "__cgpy_eq__": eq}
    for which in ("__dataclass_fields__", "__dataclass_params__"):
        made[which] = _StandardView(cls, which)
    if "__match_args__" not in cls.__dict__:
        made["__match_args__"] = tuple(f.name for f in fields if f.init)
    if not cls.__doc__:
        cls.__doc__ = _doc(cls, fields)
    made["__cgpy_pending__"] = pending
    for name in names:
        made[name] = _Unmade(cls, name)
    if eq and not frozen and implicit_hash:
        made["__hash__"] = None
    for name, value in made.items():
        setattr(cls, name, value)
    abc.update_abstractmethods(cls)
    return cls


def _standard(cls: type, options: dict[str, Any]) -> type:
    """The standard decorator on ``cls`` (fields made with this module's ``field`` first
    turned into standard ones)."""
    import dataclasses

    for name, value in list(cls.__dict__.items()):
        if isinstance(value, Field):
            setattr(cls, name, dataclasses.field(**value.options()))
    made: type = dataclasses.dataclass(cls, **options)
    return made


if TYPE_CHECKING:
    from dataclasses import dataclass as dataclass
    from dataclasses import field as field
    from dataclasses import fields as fields
    from dataclasses import is_dataclass as is_dataclass
    from dataclasses import replace as replace
else:

    def dataclass(cls=None, /, *, eq=True, frozen=False, **options):
        """``dataclasses.dataclass``, its methods' code cached (see the module's doc)."""

        def wrap(c):
            if options or _needs_standard(c):
                return _standard(c, {"eq": eq, "frozen": frozen, **options})
            return _process(c, eq, frozen)

        return wrap if cls is None else wrap(cls)

    def field(**options):
        """``dataclasses.field``: a field's default, factory and options."""
        return Field(**options)

    def _own(cls):
        """The class in ``cls``'s MRO that holds its fields: (it, made here?), or None."""
        for c in cls.__mro__:
            if "__cgpy_fields__" in c.__dict__:
                return c, True
            if "__dataclass_fields__" in c.__dict__:
                return c, False
        return None

    def is_dataclass(obj):
        """``dataclasses.is_dataclass``."""
        cls = obj if isinstance(obj, type) else type(obj)
        return _own(cls) is not None

    def fields(class_or_instance):
        """``dataclasses.fields``: the fields of a dataclass or of an instance of one."""
        cls = class_or_instance if isinstance(class_or_instance, type) else type(class_or_instance)
        found = _own(cls)
        if found is None:
            raise TypeError("must be called with a dataclass type or instance")
        if found[1]:
            return found[0].__dict__["__cgpy_fields__"]
        import dataclasses

        return dataclasses.fields(class_or_instance)

    def replace(obj, /, **changes):
        """``dataclasses.replace``: a copy of ``obj`` with ``changes``."""
        found = None if isinstance(obj, type) else _own(type(obj))
        if found is None:
            raise TypeError("replace() should be called on dataclass instances")
        if not found[1]:
            import dataclasses

            return dataclasses.replace(obj, **changes)
        for f in found[0].__dict__["__cgpy_fields__"]:
            if not f.init:
                if f.name in changes:
                    raise ValueError(
                        f"field {f.name} is declared with init=False, it cannot be specified "
                        "with replace()"
                    )
                continue
            if f.name not in changes:
                changes[f.name] = getattr(obj, f.name)
        return obj.__class__(**changes)


__all__ = ["dataclass", "field", "fields", "is_dataclass", "replace"]
