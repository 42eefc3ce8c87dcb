"""RetroArch's config-file syntax, as ``libretro-common/file/config_file.c`` reads it.

A line is ``key = value``.  The key is the run of printable, non-space characters at the start
of the line (so ``shaders=2`` is a key ``shaders=2`` with no ``=`` after it, and RetroArch drops
the line); the value is either a ``"quoted string"`` (up to the next quote) or the next run of
printable characters.  A ``#`` starts a comment unless it sits inside a quoted value; a line that
*starts* with ``#`` may be ``#include "file"`` (read in place, at most 16 deep, a file that
cannot be read is skipped) or ``#reference "preset"``.  The first value a key gets wins
(``config_file_load_internal`` adds a key to its map only once).  Keys are case-sensitive.

What RetroArch ignores silently is a warning here (W3600, W3607, W3608), located at the line.
"""

from __future__ import annotations

import os
from pathlib import Path

from cgpy.core.dataclass import dataclass, field
from cgpy.core.diagnostics import DiagnosticBag, error
from cgpy.core.source import Span

#: MAX_INCLUDE_DEPTH of config_file.c
MAX_INCLUDE_DEPTH = 16
#: a preset over this many bytes is not a preset (the same bound as a Cg source, E0005)
MAX_PRESET_BYTES = 4 * 1024 * 1024


@dataclass(frozen=True)
class Entry:
    key: str
    value: str
    file: str
    line: int
    #: 1-based column of the value, for carets under it
    value_col: int = 1

    @property
    def span(self) -> Span:
        return Span(self.file, self.line, 1)

    @property
    def value_span(self) -> Span:
        return Span(self.file, self.line, self.value_col, self.line,
                    self.value_col + max(1, len(self.value)))


@dataclass
class ConfigFile:
    """The entries of one preset (its includes read in place) and its ``#reference`` lines."""

    path: str
    entries: dict[str, Entry] = field(default_factory=dict)
    references: list[Entry] = field(default_factory=list)

    def get(self, key: str) -> Entry | None:
        return self.entries.get(key)


def _isgraph(ch: str) -> bool:
    return "!" <= ch <= "~"


def _strip_comment(line: str) -> tuple[str, str | None]:
    """``config_file_strip_comment``: (the line without its comment, the directive text when the
    whole line is a comment)."""
    hash_at = line.find("#")
    if hash_at < 0:
        return line, None
    if hash_at == 0:
        return "", line[1:]
    quote = line.find('"')
    if 0 <= quote < hash_at:
        end = line.find('"', quote + 1)
        if end > hash_at:
            return line, None
    return line[:hash_at], None


def _extract_value(text: str, start: int, is_value: bool) -> tuple[str, int] | None:
    """``config_file_extract_value``: the value and its 0-based column, or None when a value
    must follow '=' and none does."""
    i = start
    n = len(text)
    if is_value:
        while i < n and text[i].isspace():
            i += 1
        if i >= n or text[i] != "=":
            return None
        i += 1
    while i < n and text[i].isspace():
        i += 1
    if i < n and text[i] == '"':
        i += 1
        end = text.find('"', i)
        return (text[i:] if end < 0 else text[i:end]), i
    j = i
    while j < n and _isgraph(text[j]):
        j += 1
    return text[i:j], i


def read_text(path: str | Path) -> str:
    """The preset's text; E3600 if it cannot be read."""
    p = Path(path)
    try:
        if p.is_dir():
            raise IsADirectoryError(21, "it is a directory")
        size = p.stat().st_size
        if size > MAX_PRESET_BYTES:
            raise error("E3600", f"cannot read preset '{path}': it is {size} bytes, more than a "
                        f"preset can be ({MAX_PRESET_BYTES})")
        data = p.read_bytes()
    except OSError as e:
        raise error("E3600", f"cannot read preset '{path}': {e.strerror or e}") from None
    return data.decode("utf-8", errors="replace")


def parse_config(path: str | Path, text: str, diags: DiagnosticBag,
                 registry: dict[str, str] | None = None) -> ConfigFile:
    """Read ``text`` (the file ``path``) as config_file.c does; warnings go to ``diags``.

    ``registry`` collects the text of every file read (for quoting lines under diagnostics)."""
    conf = ConfigFile(str(path))
    _parse_into(conf, str(path), text, diags, 0, registry)
    return conf


def _parse_into(conf: ConfigFile, name: str, text: str, diags: DiagnosticBag, depth: int,
                registry: dict[str, str] | None) -> None:
    if registry is not None:
        registry[name] = text
    for number, raw in enumerate(text.split("\n"), start=1):
        line = raw[:-1] if raw.endswith("\r") else raw
        if not line:
            continue
        body, directive = _strip_comment(line)
        if directive is not None:
            _directive(conf, name, number, directive, diags, depth, registry)
            continue
        i = 0
        while i < len(body) and body[i].isspace():
            i += 1
        j = i
        while j < len(body) and _isgraph(body[j]):
            j += 1
        key = body[i:j]
        if not key:
            continue
        found = _extract_value(body, j, True)
        if found is None:
            # a line with no '=' is text RetroArch skips (comments in // or /* */ style, notes);
            # only 'key=value' without spaces is a mistake worth a word
            if "=" in key:
                name_part, _, value_part = key.partition("=")
                diags.warning("W3600", f"'{key}': RetroArch reads the key up to a space, so it "
                              f"sees no '=' and ignores this line (write '{name_part} = "
                              f"{value_part}')", Span(name, number, i + 1, number, j + 1))
            continue
        value, col = found
        entry = Entry(key, value, name, number, col + 1)
        first = conf.entries.get(key)
        if first is not None:
            diags.warning("W3608", f"'{key}' is set again; RetroArch keeps the first value, "
                          f"'{first.value}' ({Path(first.file).name}:{first.line})",
                          Span(name, number, i + 1, number, j + 1))
            continue
        conf.entries[key] = entry


def _directive(conf: ConfigFile, name: str, number: int, text: str, diags: DiagnosticBag,
               depth: int, registry: dict[str, str] | None) -> None:
    for word in ("include ", "reference "):
        if not text.startswith(word):
            continue
        found = _extract_value(text, len(word), False)
        if found is None or not found[0]:
            return
        value, col = found
        entry = Entry(word.strip(), value, name, number, col + 2)
        if word == "reference ":
            conf.references.append(entry)
            return
        target = resolve_path(name, value)
        span = entry.value_span
        if depth >= MAX_INCLUDE_DEPTH:
            diags.warning("W3607", f"#include '{value}' is more than {MAX_INCLUDE_DEPTH} deep; "
                          "RetroArch skips it", span)
            return
        try:
            included = Path(target).read_bytes().decode("utf-8", errors="replace")
        except OSError as e:
            diags.warning("W3607", f"cannot read #include '{value}' ({e.strerror or e}); "
                          "RetroArch skips it", span)
            return
        _parse_into(conf, target, included, diags, depth + 1, registry)
        return


def resolve_path(base_file: str, value: str) -> str:
    """``fill_pathname_expanded_and_absolute``: ``value`` (``~`` expanded, backslashes made
    slashes) against the folder of ``base_file`` unless it is absolute."""
    text = value.replace("\\", "/")
    if text.startswith("~"):
        text = str(Path(text).expanduser())
    p = Path(text)
    if not p.is_absolute():
        p = Path(base_file).parent / p
    return os.path.normpath(p)
