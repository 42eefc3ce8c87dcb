"""A RetroArch shader chain as plain data, independent of the file it came from.

``ChainSpec`` is what RetroArch's ``struct video_shader`` holds once a preset is parsed
(``gfx/video_shader_parse.h``): the passes in order, the look-up textures, and the parameter
values the preset sets.  The preset reader (``cgpy.formats.retroarch.preset``) builds one from a
``.cgp``; ``cgpy.runtime.chain`` runs one; the converters and the Cg-runtime oracle take one.
Nothing here reads a file.

Every field keeps RetroArch's meaning and default:

- a pass without any ``scale_type*`` key has *no* scale (``scale_type_x is None``), which is
  not the same as ``source`` at 1.0: RetroArch draws such a last pass straight to the
  viewport, and an earlier one at the source size (``gfx/drivers/gl.c``,
  ``gl_create_fbo_targets`` / ``gl2_renderchain_init``);
- ``filter_linear`` None is RARCH_FILTER_UNSPEC (the driver's default: the video_smooth
  setting for the pass reading the frame, linear for LUTs);
- ``wrap_mode`` defaults to ``clamp_to_border`` (RARCH_WRAP_DEFAULT);
- for an ``absolute`` scale, ``scale_x``/``scale_y`` hold the size in pixels (an integer);
- ``feedback_pass`` -1 is unset (``video_shader_read_root_config``).

``lines`` map a preset key without its pass number (``"scale_type"``, ``"shader"``) to the line
it was read from, so that a problem found later (a shader that does not compile, a LUT that
does not load) can be reported at the preset line that named it.
"""

from __future__ import annotations

from typing import Literal

from cgpy.core.dataclass import dataclass
from cgpy.core.source import Span

ScaleType = Literal["source", "viewport", "absolute"]
WrapMode = Literal["clamp_to_border", "clamp_to_edge", "repeat", "mirrored_repeat"]

SCALE_TYPES: tuple[str, ...] = ("source", "viewport", "absolute")
WRAP_MODES: tuple[str, ...] = ("clamp_to_border", "clamp_to_edge", "repeat", "mirrored_repeat")
#: RARCH_WRAP_DEFAULT (gfx/video_shader_parse.h)
DEFAULT_WRAP: WrapMode = "clamp_to_border"


def _span(source: str | None, lines: tuple[tuple[str, int], ...], key: str) -> Span | None:
    if source is None:
        return None
    for name, line in lines:
        if name == key:
            return Span(source, line, 1)
    return None


@dataclass(frozen=True)
class PassSpec:
    """One pass: ``shaderN`` and the keys numbered N."""

    #: the Cg file, resolved against the preset's folder as RetroArch resolves it
    shader: str
    scale_type_x: ScaleType | None = None
    scale_type_y: ScaleType | None = None
    scale_x: float = 1.0
    scale_y: float = 1.0
    #: None: unset (RARCH_FILTER_UNSPEC); True linear, False nearest
    filter_linear: bool | None = None
    wrap_mode: WrapMode = DEFAULT_WRAP
    float_framebuffer: bool = False
    srgb_framebuffer: bool = False
    mipmap_input: bool = False
    #: 0: FrameCount is not wrapped
    frame_count_mod: int = 0
    alias: str = ""
    #: (key without the pass number, line), for located messages
    lines: tuple[tuple[str, int], ...] = ()
    #: the preset (or shader) file the lines are in
    source: str | None = None

    @property
    def has_scale(self) -> bool:
        """Whether the preset gave this pass a scale (FBO_SCALE_FLAG_VALID)."""
        return self.scale_type_x is not None

    def span(self, key: str = "shader") -> Span | None:
        """Where ``key`` (e.g. ``"scale_type"``) of this pass was written, if it was."""
        return _span(self.source, self.lines, key)


@dataclass(frozen=True)
class LutSpec:
    """One look-up texture of ``textures``: a sampler uniform named ``name`` bound to an
    image."""

    name: str
    path: str
    #: None: ``NAME_linear`` unset (RetroArch's GL driver then filters linearly)
    linear: bool | None = None
    wrap_mode: WrapMode = DEFAULT_WRAP
    mipmap: bool = False
    line: int | None = None
    source: str | None = None

    def span(self) -> Span | None:
        if self.source is None or self.line is None:
            return None
        return Span(self.source, self.line, 1)


@dataclass(frozen=True)
class ParameterValue:
    """A value the preset sets for a ``#pragma parameter`` (``NAME = 0.5``)."""

    name: str
    value: float
    line: int | None = None
    #: named in the preset's ``parameters`` list (a name listed there that no pass declares
    #: is worth a warning; a stray key that is not is not)
    listed: bool = False


@dataclass(frozen=True)
class ChainSpec:
    """A whole chain: what RetroArch runs for one preset (or one bare shader)."""

    passes: tuple[PassSpec, ...]
    luts: tuple[LutSpec, ...] = ()
    parameters: tuple[ParameterValue, ...] = ()
    #: the preset file, for messages (None for a chain built in code)
    source: str | None = None
    #: the line of ``shaders = N``
    shaders_line: int | None = None
    #: ``feedback_pass``: the pass (0-based) whose previous frame's output ``FEEDBACK`` reads;
    #: -1 unset (``FEEDBACK`` is then the frame, as the GL driver's ``feedback_info`` starts)
    feedback_pass: int = -1
    #: the line of ``feedback_pass``
    feedback_line: int | None = None

    def parameter_values(self) -> dict[str, float]:
        """The preset's parameter values by name."""
        return {p.name: p.value for p in self.parameters}

    def lut(self, name: str) -> LutSpec | None:
        return next((lut for lut in self.luts if lut.name == name), None)

    @classmethod
    def single(cls, shader: str) -> ChainSpec:
        """A bare shader as RetroArch loads one: one pass, no scale, filter unset."""
        return cls(passes=(PassSpec(shader=shader),), source=None)
