"""Errors and warnings with stable codes, a source position, the quoted line and a caret.

Codes are stable so tests and users can refer to them; each is registered, with its severity,
meaning and an example, in ``cgpy.core.codes`` (docs/diagnostics.md is generated from it), and a
``Diagnostic`` with an unregistered code, or an error under a warning's code, is refused.  Where
cgc has a warning for the same thing its code is named in the message (for example C7011 for
implicit truncation).
"""

from __future__ import annotations

from cgpy.core.dataclass import dataclass, field
from cgpy.core.severity import Severity
from cgpy.core.source import SourceRegistry, Span

__all__ = ["CgError", "Diagnostic", "DiagnosticBag", "Severity", "error"]


@dataclass(frozen=True)
class Diagnostic:
    severity: Severity
    code: str
    message: str
    span: Span | None = None
    notes: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        # the registry is read with the first diagnostic: a clean compile never loads it
        from cgpy.core.codes import CODES

        registered = CODES.get(self.code)
        if registered is None:
            raise ValueError(f"diagnostic code {self.code} is not registered in cgpy/core/codes.py")
        # a warning's code may carry an error (--werror), an error's code never a warning
        if registered.severity is Severity.ERROR and self.severity is not Severity.ERROR:
            raise ValueError(f"diagnostic code {self.code} is an error, not a {self.severity}")

    @property
    def is_error(self) -> bool:
        return self.severity is Severity.ERROR

    def render(self, sources: SourceRegistry | None = None) -> str:
        """``file:line:col: error E1001: message`` then the source line and a caret."""
        where = f"{self.span}: " if self.span else ""
        out = [f"{where}{self.severity.value} {self.code}: {self.message}"]
        if self.span and sources is not None:
            text = sources.line(self.span)
            if text is not None:
                out.append(f"    {text}")
                width = 1
                if self.span.end_line == self.span.line and self.span.end_col:
                    width = max(1, self.span.end_col - self.span.col)
                lead = "".join("\t" if ch == "\t" else " " for ch in text[: self.span.col - 1])
                out.append("    " + lead + "^" + "~" * (width - 1))
        out.extend(f"    note: {n}" for n in self.notes)
        return "\n".join(out)


@dataclass
class DiagnosticBag:
    """Collects diagnostics of one compilation; ``werror`` turns warnings into errors."""

    items: list[Diagnostic] = field(default_factory=list)
    werror: bool = False

    def error(self, code: str, message: str, span: Span | None = None, *notes: str) -> None:
        self.items.append(Diagnostic(Severity.ERROR, code, message, span, tuple(notes)))

    def warning(self, code: str, message: str, span: Span | None = None, *notes: str) -> None:
        sev = Severity.ERROR if self.werror else Severity.WARNING
        self.items.append(Diagnostic(sev, code, message, span, tuple(notes)))

    @property
    def has_errors(self) -> bool:
        return any(d.is_error for d in self.items)

    def render(self, sources: SourceRegistry | None = None) -> str:
        return "\n".join(d.render(sources) for d in self.items)


class CgError(Exception):
    """Raised when a compilation or a run cannot go on; carries every diagnostic so far."""

    def __init__(self, diagnostics: list[Diagnostic], sources: SourceRegistry | None = None):
        self.diagnostics = diagnostics
        self.sources = sources
        super().__init__(self.render())

    def render(self) -> str:
        return "\n".join(d.render(self.sources) for d in self.diagnostics)


def error(code: str, message: str, span: Span | None = None, *notes: str) -> CgError:
    """A single-diagnostic CgError, for host-side failures (missing file, bad option)."""
    return CgError([Diagnostic(Severity.ERROR, code, message, span, tuple(notes))])
