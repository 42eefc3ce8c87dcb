"""Reading a RetroArch ``.cgp`` preset into a ``ChainSpec``, as ``gfx/video_shader_parse.c``
does.

The rules, each from RetroArch's parser (``video_shader_load_root_config_into_shader``,
``video_shader_parse_pass``, ``video_shader_parse_textures``):

- ``shaders`` is read with strtoul (base 0); a missing, zero or non-numeric count fails the
  preset (E3601).  At most GFX_MAX_SHADERS (64) passes are kept (W3605).
- ``shaderN`` must exist for every N below the count (E3602); the path is resolved against the
  preset's folder; cgpy also checks that the file is there (E3603), which RetroArch finds out
  only when the driver fails to compile it.
- ``scale_typeN`` sets both axes, else ``scale_type_xN`` / ``scale_type_yN``; with none of them
  the pass has no scale.  A given axis defaults to ``source`` and 1.0.  A value other than
  source, viewport or absolute fails the preset (E3604).  ``scaleN`` wins over
  ``scale_xN``/``scale_yN``; an absolute scale is read with strtol (base 0), the others with
  strtod.  A value that is not a number at all is E3605 (RetroArch would read 0).
- Booleans are exactly ``true``, ``false``, ``1`` or ``0``; anything else leaves the key unset
  (W3602).  ``wrap_modeN`` other than the four modes falls back to clamp_to_border (W3601).
- ``textures`` is a ``;``-separated list; each name needs a path entry (E3606) whose file
  exists (E3607); ``NAME_linear``, ``NAME_mipmap``, ``NAME_wrap_mode`` as for passes.
- Parameter values: modern RetroArch looks every ``#pragma parameter`` name up as a key; older
  ones read only the names of the ``parameters`` list.  Both land in ``ChainSpec.parameters``
  (a listed name with no value is W3606).
- ``#reference "other.cgp"``: the chain comes from the referenced preset (followed at most 16
  deep, E3608 for a loop or a missing file); this preset's parameter values and LUT paths apply
  on top (``video_shader_override_values``).
- A numbered key for a pass beyond the count is ignored by RetroArch: W3604, the other side of
  a pass-count mismatch.
"""

from __future__ import annotations

import re
from pathlib import Path

from cgpy.core.diagnostics import CgError, Diagnostic, DiagnosticBag, Severity
from cgpy.core.source import SourceFile, SourceRegistry, Span
from cgpy.formats.retroarch.config import ConfigFile, Entry, parse_config, read_text, resolve_path
from cgpy.runtime.chain.spec import (
    DEFAULT_WRAP,
    SCALE_TYPES,
    WRAP_MODES,
    ChainSpec,
    LutSpec,
    ParameterValue,
    PassSpec,
)

#: GFX_MAX_SHADERS and GFX_MAX_TEXTURES of gfx/video_shader_parse.h
MAX_PASSES = 64
MAX_LUTS = 64
#: SHADER_MAX_REFERENCE_DEPTH of video_shader_parse.c
MAX_REFERENCE_DEPTH = 16

#: the numbered keys of a pass (video_shader_parse_pass), longest first so that
#: ``scale_type_x3`` is not read as ``scale3``
PASS_KEYS: tuple[str, ...] = (
    "float_framebuffer", "srgb_framebuffer", "frame_count_mod", "filter_linear",
    "mipmap_input", "scale_type_x", "scale_type_y", "scale_type", "wrap_mode", "scale_x",
    "scale_y", "shader", "alias", "scale",
)  # fmt: skip
_NUMBERED = re.compile(r"(" + "|".join(PASS_KEYS) + r")(\d+)")
_FLOAT = re.compile(r"\s*[+-]?((\d+\.?\d*|\.\d+)([eE][+-]?\d+)?|inf(inity)?|nan)", re.IGNORECASE)
_INT = re.compile(r"\s*([+-]?)(0[xX][0-9a-fA-F]+|0[0-7]*|[1-9]\d*)")


class PresetError(CgError):
    """A preset that cannot be read; ``render()`` quotes the preset's lines."""


def c_float(text: str) -> tuple[float, bool] | None:
    """strtod's reading of ``text``: (value, whether text followed the number), or None when
    no number starts it."""
    m = _FLOAT.match(text)
    if m is None:
        return None
    return float(m.group(0)), bool(text[m.end():].strip())


def c_int(text: str) -> tuple[int, bool] | None:
    """strtol(text, NULL, 0): decimal, 0x hex or 0 octal; (value, whether text followed)."""
    m = _INT.match(text)
    if m is None:
        return None
    digits = m.group(2)
    if digits.lower().startswith("0x"):
        value = int(digits, 16)
    elif digits.startswith("0"):
        value = int(digits, 8)
    else:
        value = int(digits)
    return (-value if m.group(1) == "-" else value), bool(text[m.end():].strip())


class _Reader:
    """One preset being read: its config, where diagnostics go, and the files it quoted."""

    def __init__(self, conf: ConfigFile, diags: DiagnosticBag, texts: dict[str, str]):
        self.conf = conf
        self.diags = diags
        self.texts = texts
        self.errors: list[Diagnostic] = []
        self.used: set[str] = set()

    def get(self, key: str) -> Entry | None:
        entry = self.conf.get(key)
        if entry is not None:
            self.used.add(key)
        return entry

    def fail(self, code: str, message: str, span: Span | None, *notes: str) -> None:
        if any(d.code == code and d.span == span and span is not None for d in self.errors):
            return  # a key read for both axes (scale_typeN, scaleN) is reported once
        self.errors.append(Diagnostic(Severity.ERROR, code, message, span, tuple(notes)))

    def boolean(self, key: str) -> tuple[bool | None, int | None]:
        """config_get_bool: True/False, or None when unset or not a boolean (W3602)."""
        entry = self.get(key)
        if entry is None:
            return None, None
        if entry.value in ("1", "true"):
            return True, entry.line
        if entry.value in ("0", "false"):
            return False, entry.line
        self.diags.warning("W3602", f"{key} = '{entry.value}' is neither true nor false (nor 1 "
                           "or 0): RetroArch leaves it unset", entry.value_span)
        return None, entry.line

    def number(self, key: str, integer: bool = False) -> tuple[float | None, int | None]:
        entry = self.get(key)
        if entry is None:
            return None, None
        read = c_int(entry.value) if integer else c_float(entry.value)
        kind = "an integer" if integer else "a number"
        if read is None:
            self.fail("E3605", f"{key} = '{entry.value}' is not {kind}", entry.value_span)
            return None, entry.line
        value, rest = read
        whole = c_float(entry.value) if integer and rest else None
        if rest and not (whole is not None and not whole[1] and whole[0] == value):
            self.diags.warning("W3603", f"{key} = '{entry.value}': RetroArch reads the number "
                               f"at the start, {value:g}, and ignores the rest",
                               entry.value_span)
        return float(value), entry.line

    def wrap(self, key: str) -> tuple[str, int | None]:
        entry = self.get(key)
        if entry is None or not entry.value:
            return DEFAULT_WRAP, None if entry is None else entry.line
        if entry.value not in WRAP_MODES:
            self.diags.warning("W3601", f"{key} = '{entry.value}' is not a wrap mode ("
                               f"{', '.join(WRAP_MODES)}); RetroArch uses {DEFAULT_WRAP}",
                               entry.value_span)
            return DEFAULT_WRAP, entry.line
        return entry.value, entry.line


def _pass(r: _Reader, i: int) -> PassSpec | None:
    lines: list[tuple[str, int]] = []
    shader = r.get(f"shader{i}")
    if shader is None or not shader.value:
        where = r.conf.get("shaders")
        r.fail("E3602", f"the preset has shaders = {where.value if where else '?'} but no "
               f"shader{i} (pass {i})", where.span if where else None,
               f"passes are numbered from 0: shader0 ... shader{i}")
        return None
    lines.append(("shader", shader.line))
    path = resolve_path(r.conf.path, shader.value)
    if not Path(path).is_file():
        what = "is a folder" if Path(path).is_dir() else "does not exist"
        r.fail("E3603", f"shader{i}: '{shader.value}' {what} (looked for {path})",
               shader.value_span)

    def note(key: str, line: int | None) -> None:
        if line is not None:
            lines.append((key, line))

    filt, line = r.boolean(f"filter_linear{i}")
    note("filter_linear", line)
    wrap, line = r.wrap(f"wrap_mode{i}")
    note("wrap_mode", line)
    fcm, line = r.number(f"frame_count_mod{i}", integer=True)
    note("frame_count_mod", line)
    srgb, line = r.boolean(f"srgb_framebuffer{i}")
    note("srgb_framebuffer", line)
    fp, line = r.boolean(f"float_framebuffer{i}")
    note("float_framebuffer", line)
    mip, line = r.boolean(f"mipmap_input{i}")
    note("mipmap_input", line)
    alias = r.get(f"alias{i}")
    if alias is not None:
        note("alias", alias.line)

    types: dict[str, str | None] = {}
    both = r.get(f"scale_type{i}")
    for axis in ("x", "y"):
        entry = both if both is not None and both.value else r.get(f"scale_type_{axis}{i}")
        if entry is None or not entry.value:
            types[axis] = None
            continue
        note("scale_type" if entry is both else f"scale_type_{axis}", entry.line)
        if entry.value not in SCALE_TYPES:
            r.fail("E3604", f"{entry.key} = '{entry.value}' is not a scale type (source, "
                   "viewport or absolute)", entry.value_span)
            types[axis] = "source"
        else:
            types[axis] = entry.value
    has_scale = types["x"] is not None or types["y"] is not None
    scales = {"x": 1.0, "y": 1.0}
    if has_scale:
        for axis in ("x", "y"):
            types[axis] = types[axis] or "source"
            absolute = types[axis] == "absolute"
            value, line = r.number(f"scale{i}", integer=absolute)
            key = "scale"
            if line is None:
                value, line = r.number(f"scale_{axis}{i}", integer=absolute)
                key = f"scale_{axis}"
            note(key, line)
            if value is not None:
                scales[axis] = value
            elif absolute:
                scales[axis] = 0.0
    return PassSpec(
        shader=path,
        scale_type_x=types["x"] if has_scale else None,  # type: ignore[arg-type]
        scale_type_y=types["y"] if has_scale else None,  # type: ignore[arg-type]
        scale_x=scales["x"],
        scale_y=scales["y"],
        filter_linear=filt,
        wrap_mode=wrap,  # type: ignore[arg-type]
        float_framebuffer=bool(fp),
        srgb_framebuffer=bool(srgb),
        mipmap_input=bool(mip),
        frame_count_mod=int(fcm or 0),
        alias=alias.value if alias is not None else "",
        lines=tuple(dict.fromkeys(lines)),
        source=r.conf.path,
    )


def _luts(r: _Reader) -> list[LutSpec]:
    listing = r.get("textures")
    if listing is None:
        return []
    out: list[LutSpec] = []
    names = [n for n in listing.value.split(";") if n]
    if len(names) > MAX_LUTS:
        r.diags.warning("W3605", f"{len(names)} textures: RetroArch keeps the first {MAX_LUTS}",
                        listing.value_span)
        names = names[:MAX_LUTS]
    for name in names:
        entry = r.get(name)
        if entry is None or not entry.value:
            r.fail("E3606", f"textures names '{name}', but the preset has no '{name} = "
                   "\"path\"' line", listing.value_span)
            continue
        path = resolve_path(r.conf.path, entry.value)
        if not Path(path).is_file():
            r.fail("E3607", f"texture {name}: '{entry.value}' does not exist (looked for {path})",
                   entry.value_span)
        linear, _ = r.boolean(f"{name}_linear")
        mipmap, _ = r.boolean(f"{name}_mipmap")
        wrap, _ = r.wrap(f"{name}_wrap_mode")
        out.append(LutSpec(name, path, linear, wrap, bool(mipmap),  # type: ignore[arg-type]
                           entry.line, entry.file))
    return out


def _parameters(r: _Reader, count: int) -> list[ParameterValue]:
    out: dict[str, ParameterValue] = {}
    listing = r.get("parameters")
    if listing is not None:
        for name in [n for n in listing.value.split(";") if n]:
            entry = r.get(name)
            if entry is None:
                r.diags.warning("W3606", f"parameters lists '{name}', but the preset sets no "
                                "value for it; the shader's default stays", listing.value_span)
                continue
            value, _ = r.number(name)
            if value is not None:
                out[name] = ParameterValue(name, value, entry.line, listed=True)
    for key, entry in r.conf.entries.items():
        if key in r.used or key in out:
            continue
        m = _NUMBERED.fullmatch(key)
        if m is not None:
            if int(m.group(2)) >= count:
                r.diags.warning("W3604", f"'{key}' is for pass {m.group(2)}, but the preset has "
                                f"shaders = {count} (passes 0 to {count - 1}); RetroArch ignores "
                                "it", entry.span)
            continue
        if key in ("feedback_pass",) or key.endswith(("_linear", "_mipmap", "_wrap_mode")):
            continue
        read = c_float(entry.value)
        if read is not None and not read[1]:
            out[key] = ParameterValue(key, read[0], entry.line)
    return list(out.values())


def _read_config(path: str, diags: DiagnosticBag, texts: dict[str, str]) -> ConfigFile:
    return parse_config(path, read_text(path), diags, texts)


def _sources(texts: dict[str, str]) -> SourceRegistry:
    reg = SourceRegistry()
    for name, text in texts.items():
        reg.add(SourceFile(name, text))
    return reg


def load_preset(
    path: str | Path, diags: DiagnosticBag | None = None, sources: SourceRegistry | None = None
) -> ChainSpec:
    """The chain ``path`` describes.  Warnings go to ``diags``, and the text of every file read
    to ``sources`` (to quote their lines); errors raise a ``PresetError`` listing each one."""
    bag = diags if diags is not None else DiagnosticBag()
    texts: dict[str, str] = {}
    try:
        return _load(str(path), bag, texts, ())
    finally:
        if sources is not None:
            for name, text in texts.items():
                sources.add(SourceFile(name, text))


def _load(path: str, diags: DiagnosticBag, texts: dict[str, str],
          chain: tuple[str, ...]) -> ChainSpec:
    conf = _read_config(path, diags, texts)
    if conf.references:
        return _referenced(conf, diags, texts, chain + (str(Path(path).resolve()),))
    r = _Reader(conf, diags, texts)
    shaders = r.get("shaders")
    count = 0
    if shaders is None:
        r.fail("E3601", f"'{path}' has no 'shaders = N' line: it is not a shader preset", None,
               "a preset starts with shaders = N, then shader0 = \"file.cg\" ...")
    else:
        read = c_int(shaders.value)
        count = read[0] if read is not None else 0
        if count <= 0:
            r.fail("E3601", f"shaders = '{shaders.value}': the number of passes must be a "
                   "positive integer", shaders.value_span)
            count = 0
        elif count > MAX_PASSES:
            diags.warning("W3605", f"shaders = {count}: RetroArch runs at most {MAX_PASSES} "
                          "passes; the rest are ignored", shaders.value_span)
            count = MAX_PASSES
    # config_get_int(conf, "feedback_pass", ...), else -1 (video_shader_read_root_config)
    feedback, feedback_line = r.number("feedback_pass", integer=True)
    passes = [p for p in (_pass(r, i) for i in range(count)) if p is not None]
    luts = _luts(r)
    params = _parameters(r, count)
    if r.errors:
        raise PresetError(r.errors, _sources(texts))
    return ChainSpec(tuple(passes), tuple(luts), tuple(params), source=conf.path,
                     shaders_line=shaders.line if shaders is not None else None,
                     feedback_pass=-1 if feedback is None else int(feedback),
                     feedback_line=feedback_line)  # fmt: skip


def _referenced(conf: ConfigFile, diags: DiagnosticBag, texts: dict[str, str],
                chain: tuple[str, ...]) -> ChainSpec:
    ref = conf.references[0]
    target = resolve_path(conf.path, ref.value)
    key = str(Path(target).resolve())
    if key in chain:
        raise PresetError([Diagnostic(Severity.ERROR, "E3608", f"#reference '{ref.value}' "
                                      "leads back to a preset already in the chain (a loop)",
                                      ref.value_span)], _sources(texts))
    if len(chain) > MAX_REFERENCE_DEPTH:
        raise PresetError([Diagnostic(Severity.ERROR, "E3608", "#reference chain deeper than "
                                      f"{MAX_REFERENCE_DEPTH} presets", ref.value_span)],
                          _sources(texts))
    if not Path(target).is_file():
        raise PresetError([Diagnostic(Severity.ERROR, "E3608", f"#reference '{ref.value}' does "
                                      f"not exist (looked for {target})", ref.value_span)],
                          _sources(texts))
    base = _load(target, diags, texts, chain)
    # video_shader_override_values: this preset's parameter values and LUT paths win
    r = _Reader(conf, diags, texts)
    params = {p.name: p for p in base.parameters}
    for key, setting in conf.entries.items():
        read = c_float(setting.value)
        if base.lut(key) is None and read is not None and not read[1]:
            params[key] = ParameterValue(key, read[0], setting.line)
    luts = []
    for lut in base.luts:
        entry = r.get(lut.name)
        if entry is None:
            luts.append(lut)
            continue
        path = resolve_path(conf.path, entry.value)
        if not Path(path).is_file():
            r.fail("E3607", f"texture {lut.name}: '{entry.value}' does not exist (looked for "
                   f"{path})", entry.value_span)
        luts.append(LutSpec(lut.name, path, lut.linear, lut.wrap_mode, lut.mipmap, entry.line,
                            entry.file))
    if r.errors:
        raise PresetError(r.errors, _sources(texts))
    return ChainSpec(base.passes, tuple(luts), tuple(params.values()), source=base.source,
                     shaders_line=base.shaders_line, feedback_pass=base.feedback_pass,
                     feedback_line=base.feedback_line)  # fmt: skip
