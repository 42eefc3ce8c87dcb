"""Source files and positions: where every token, node and diagnostic came from.

A ``Span`` always names an *original* file position (after the preprocessor's line map has been
applied), so a diagnostic inside an included file or a macro expansion points at the text the
user wrote.  Lines and columns are 1-based, as editors and cgc print them.
"""

from __future__ import annotations

from cgpy.core.dataclass import dataclass, field

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time

if TYPE_CHECKING:
    from collections.abc import Callable
    from pathlib import Path


@dataclass(frozen=True)
class Span:
    file: str
    line: int
    col: int
    end_line: int | None = None
    end_col: int | None = None

    def __init__(
        self,
        file: str,
        line: int,
        col: int,
        end_line: int | None = None,
        end_col: int | None = None,
    ) -> None:
        # written here, so the decorator keeps it: a frozen dataclass's generated __init__ sets
        # each field through object.__setattr__, 2-3x the time of this, and a compile makes a
        # span for every syntax node and diagnostic
        fields = self.__dict__
        fields["file"] = file
        fields["line"] = line
        fields["col"] = col
        fields["end_line"] = end_line
        fields["end_col"] = end_col

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"

    if not TYPE_CHECKING:  # (for mypy, a class with __getattr__ has every attribute)

        def __getattr__(self, name: str) -> object:
            # called only for an attribute the span lacks: the fields of a span made by
            # ``later``, worked out now from what it was given
            fields = self.__dict__
            pending = fields.pop("_later", None)
            if pending is None:
                raise AttributeError(name)
            where, start, last = pending
            file, line, col, end_line, end_col = where(start, last)
            fields["file"] = file
            fields["line"] = line
            fields["col"] = col
            fields["end_line"] = end_line
            fields["end_col"] = end_col
            return getattr(self, name)


# A field with a default is also a class attribute, which a read of a ``later`` span's field
# would find before ``__getattr__`` is asked; ``__init__`` (written above) sets every field.
del Span.end_line, Span.end_col

_new = object.__new__


def later(
    where: Callable[[int, int], tuple[str, int, int, int | None, int | None]], start: int, last: int
) -> Span:
    """A span whose fields are ``where(start, last)``, worked out when one is first read.

    A compile makes a span for every syntax node, but reads few of them: those of the nodes a
    diagnostic names, the GLSL writer's few.  Finding a span's file, line and column in the
    preprocessor's pieces was ~0.5 us of each span's ~0.8 us; it is done for the ones read.
    The span is a ``Span`` (equal to, and hashed as, the one ``where``'s fields make)."""
    span = _new(Span)
    span.__dict__["_later"] = (where, start, last)
    return span


@dataclass
class SourceFile:
    """The text of one file as the user wrote it, for quoting lines under diagnostics."""

    name: str
    text: str
    lines: list[str] = field(init=False)

    def __post_init__(self) -> None:
        self.lines = self.text.splitlines()

    def line(self, number: int) -> str | None:
        if 1 <= number <= len(self.lines):
            return self.lines[number - 1]
        return None

    @classmethod
    def read(cls, path: str | Path) -> SourceFile:
        with open(path, encoding="utf-8", errors="replace") as f:  # Path.read_text's reading
            return cls(str(path), f.read())


class SourceRegistry:
    """Every file a compilation read (the main file and its includes), by the name spans use."""

    def __init__(self) -> None:
        self._files: dict[str, SourceFile] = {}

    def add(self, source: SourceFile) -> None:
        self._files[source.name] = source

    def files(self) -> list[SourceFile]:
        """The files read so far, in the order they were added."""
        return list(self._files.values())

    def get(self, name: str) -> SourceFile | None:
        src = self._files.get(name)
        if src is None:  # a file no compile added (rare): pathlib's reading of the name
            from pathlib import Path

            p = Path(name)
            if p.is_file():
                try:
                    src = SourceFile.read(p)
                except OSError:
                    return None
                self._files[name] = src
        return src

    def line(self, span: Span) -> str | None:
        src = self.get(span.file)
        return src.line(span.line) if src else None
