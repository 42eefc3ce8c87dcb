"""The RetroArch judge: NVIDIA's Cg runtime draws a shader chain as RetroArch's GL driver does.

``CgChainOracle(chain).render(frames)`` draws a ``ChainSpec`` (``cgpy.runtime.chain.spec``; any
object with its fields will do) over a sequence of input frames with the C host's chain mode
(``cg_chain.c``, built into ``cg_host``), under Xvfb, and gives back what RetroArch would show
for each frame, upright, as (h, w, 4) uint8 RGBA arrays with the top row first.

This module holds the part of RetroArch's rules that is arithmetic, each from the function named
beside it (``gfx/drivers/gl2.c``): the FBO sizes (``gl2_renderchain_init`` computes the texture
sizes from the *frame texture* size, ``next_pow2`` of each side;
``gl2_renderchain_recompute_pass_sizes`` the drawn region from the frame size every frame), which
pass's settings filter and wrap which texture (``gl2_create_fbo_texture``: FBO i is sampled as
pass i + 1 asks; the frame textures as pass 0 asks; ``gl2_init``), the LUT filters
(``gl2_add_lut`` / ``gl_load_texture_data``), and when the chain ends in RetroArch's stock pass
(the last pass has a scale).  The C host does the GL and Cg calls in shader_gl_cg.c's order.
docs/retroarch.md ("The oracle") lists each rule with its source.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from cgpy.core.dataclass import dataclass
from cgpy.core.diagnostics import CgError, error
from cgpy.core.source import Span
from cgpy.oracle.cg_runtime import host_binary, require, unavailable_reason

__all__ = ["CgChainOracle", "ChainRun", "chain_layout", "resolve_parameters", "unavailable_reason"]

#: GFX_MAX_SHADERS - 3: RetroArch's Cg backend caps a preset at this many passes
MAX_PASSES = 26 - 3
#: GL_MAX_TEXTURE_SIZE of llvmpipe; RetroArch clamps FBO sizes to it
MAX_TEXTURE_SIZE = 16384
#: DEFAULT_VIDEO_SMOOTH on desktop builds (config.def.h): bilinear filtering off
DEFAULT_SMOOTH = False
#: gl2_init's gl->textures: the frame texture ring (more when a pass samples deeper PREVn)
FRAME_TEXTURES = 4


def next_pow2(v: int) -> int:
    """RetroArch's next_pow2 (retro_miscellaneous.h): the least power of two >= v."""
    p = 1
    while p < v:
        p *= 2
    return p if v > 0 else 0


def _scaled(scale: float, size: int) -> int:
    """``fbo_scale->scale_x * last_width`` assigned to an unsigned: float multiply, truncate."""
    return int(np.float32(scale) * np.float32(size))


@dataclass(frozen=True)
class PassLayout:
    """Where one pass draws: an FBO's drawn region (``img``) inside its texture, or the back
    buffer (``fbo`` False, the last pass without a scale)."""

    fbo: bool
    img: tuple[int, int]
    texture: tuple[int, int]


def _axis_rule(p: Any, axis: str) -> tuple[str, float]:
    kind = getattr(p, f"scale_type_{axis}")
    other = getattr(p, f"scale_type_{'y' if axis == 'x' else 'x'}")
    if kind is None:
        # a pass without a scale is source x1; one with only the other axis given has this
        # axis at the parser's default (RARCH_SCALE_INPUT) with its scale value
        return ("source", 1.0 if other is None else float(getattr(p, f"scale_{axis}")))
    return (kind, float(getattr(p, f"scale_{axis}")))


def _img(rule: tuple[str, float], last: int, last_max: int, viewport: int) -> tuple[int, int]:
    """(img, max_img) along one axis (gl2_renderchain_recompute_pass_sizes)."""
    kind, scale = rule
    if kind == "source":
        v, m = _scaled(scale, last), _scaled(scale, last_max)
    elif kind == "absolute":
        v = m = int(scale)
    elif kind == "viewport":
        v = m = _scaled(scale, viewport)
    else:
        raise ValueError(f"unknown scale type {kind!r}")
    return min(v, MAX_TEXTURE_SIZE), min(m, MAX_TEXTURE_SIZE)


def _regions(
    rules: Sequence[tuple[tuple[str, float], tuple[str, float]]],
    size: tuple[int, int],
    texture: tuple[int, int],
    viewport: tuple[int, int],
) -> list[tuple[int, int]]:
    (lw, lh), (mw, mh) = size, texture
    out = []
    for rx, ry in rules:
        (lw, mw), (lh, mh) = _img(rx, lw, mw, viewport[0]), _img(ry, lh, mh, viewport[1])
        out.append((lw, lh))
    return out


def chain_layout(
    passes: Sequence[Any],
    frame: tuple[int, int],
    texture: tuple[int, int],
    viewport: tuple[int, int],
) -> list[PassLayout]:
    """Each pass's target, as gl2_renderchain_init and gl2_renderchain_recompute_pass_sizes
    lay them out: every pass but the last draws into an FBO (a pass without a scale at source
    x1), the last one too when it has a scale (the stock pass then draws that FBO to the
    screen).  The FBO textures are sized at init from the frame *texture* size, the drawn
    regions every frame from the frame size."""
    n = len(passes)
    fbo_pass = n - 1 + (1 if passes[-1].has_scale else 0)
    rules = [(_axis_rule(p, "x"), _axis_rule(p, "y")) for p in passes[:fbo_pass]]
    at_init = _regions(rules, texture, texture, viewport)
    per_frame = _regions(rules, frame, texture, viewport)
    out = [
        PassLayout(True, img, (next_pow2(iw), next_pow2(ih)))
        for img, (iw, ih) in zip(per_frame, at_init, strict=True)
    ]
    if fbo_pass < n:
        out.append(PassLayout(False, viewport, viewport))
    return out


def min_mag(smooth: bool, mipmap: bool) -> tuple[str, str]:
    """The min and mag filters of a frame or FBO texture (gl2_create_fbo_texture, gl2_init)."""
    if mipmap:
        minf = "linear_mipmap_linear" if smooth else "nearest_mipmap_nearest"
    else:
        minf = "linear" if smooth else "nearest"
    return minf, ("linear" if smooth else "nearest")


def lut_min_mag(linear: bool | None, mipmap: bool) -> tuple[str, str]:
    """gl2_add_lut and gl_load_texture_data: unset is linear; mipmapped linear is
    GL_LINEAR_MIPMAP_NEAREST (not _LINEAR)."""
    smooth = linear is not False
    if mipmap:
        return ("linear_mipmap_nearest", "linear") if smooth else ("nearest_mipmap_nearest",
                                                                   "nearest")
    return ("linear", "linear") if smooth else ("nearest", "nearest")


def _sampling(p: Any | None, smooth: bool) -> tuple[str, str, str, bool]:
    """(min, mag, wrap, mipmap) for a texture that pass ``p`` reads (None: the stock pass,
    whose pass[] entry is all defaults: filter unset, clamp_to_border, no mipmap)."""
    if p is None:
        return (*min_mag(smooth, False), "clamp_to_border", False)
    linear = smooth if p.filter_linear is None else bool(p.filter_linear)
    return (*min_mag(linear, bool(p.mipmap_input)), p.wrap_mode, bool(p.mipmap_input))


def write_pam(path: Path, rgba_top_down: np.ndarray) -> None:
    h, w = rgba_top_down.shape[:2]
    header = f"P7\nWIDTH {w}\nHEIGHT {h}\nDEPTH 4\nMAXVAL 255\nTUPLTYPE RGB_ALPHA\nENDHDR\n"
    path.write_bytes(header.encode() + np.ascontiguousarray(rgba_top_down, np.uint8).tobytes())


def load_rgba(path: str | Path) -> np.ndarray:
    """An image file as (h, w, 4) uint8 RGBA, top row first (RetroArch's image_texture_load)."""
    from PIL import Image

    with Image.open(path) as im:
        return np.asarray(im.convert("RGBA"))


def _name(text: str, what: str, span: Span | None) -> str:
    if not text or any(c.isspace() for c in text):
        raise error("E3702", f"the cg-runtime oracle cannot pass the {what} {text!r} (blank or "
                    "empty)", span)  # fmt: skip
    return text


@dataclass
class ChainRun:
    """What the oracle drew: one (h, w, 4) uint8 RGBA picture per frame, top row first, and,
    when asked, each FBO pass's drawn region per frame as (h, w, 4) float32, top row first."""

    frames: list[np.ndarray]
    passes: list[list[np.ndarray]]
    layout: list[PassLayout]
    log: str


class CgChainOracle:
    """A RetroArch chain drawn by NVIDIA's Cg runtime (libCg/libCgGL, the profiles
    cgGLGetLatestProfile picks: arbvp1/arbfp1 on Mesa), one host run for all frames."""

    name = "cg-runtime"

    def __init__(
        self,
        chain: Any,
        *,
        parameters: Mapping[str, float] | None = None,
        smooth: bool = DEFAULT_SMOOTH,
    ) -> None:
        if not chain.passes:
            raise error("E3702", "the chain has no passes", None)
        if len(chain.passes) > MAX_PASSES:
            raise error("E3702", f"the chain has {len(chain.passes)} passes; RetroArch's Cg "
                        f"backend takes at most {MAX_PASSES}", None)  # fmt: skip
        require()
        host_binary()
        self.chain = chain
        self.parameters = dict(resolve_parameters(chain) if parameters is None else parameters)
        self.smooth = smooth
        self.notes = ["NVIDIA Cg runtime 3.1 (libCg, libCgGL) as RetroArch's shader_gl_cg.c "
                      "drives it, GL as gfx/drivers/gl2.c sets it up"]  # fmt: skip

    def description(
        self,
        frames: Sequence[np.ndarray],
        workdir: Path,
        *,
        texture_size: tuple[int, int],
        output_size: tuple[int, int],
        frame_count: int = 0,
        dump: bool = False,
    ) -> tuple[str, list[PassLayout]]:
        """The host's chain description (and the layout it encodes); images go to workdir."""
        chain, passes = self.chain, list(self.chain.passes)
        h, w = frames[0].shape[:2]
        tw, th = texture_size
        if w > tw or h > th:
            raise error("E3702", f"a {w}x{h} frame does not fit a {tw}x{th} frame texture")
        layout = chain_layout(passes, (w, h), texture_size, output_size)
        lines = [f"window {output_size[0]} {output_size[1]}"]
        fmin, fmag, fwrap, fmip = _sampling(passes[0], self.smooth)
        lines.append(f"texture {tw} {th} {FRAME_TEXTURES} {fmin} {fmag} {fwrap} {int(fmip)}")
        for k, image in enumerate(frames):
            if image.shape[:2] != (h, w):
                raise error("E3702", "the frames differ in size; the oracle takes one size")
            path = workdir / f"frame{k:04d}.pam"
            write_pam(path, image)
            lines.append(f"frame {path} {frame_count + k}")
        for i, lut in enumerate(chain.luts):
            span = lut.span() if hasattr(lut, "span") else None
            try:
                image = load_rgba(lut.path)
            except (OSError, ValueError) as e:
                raise error("E3702", f"the oracle cannot load LUT {lut.name} ({lut.path}): {e}",
                            span) from None  # fmt: skip
            path = workdir / f"lut{i}.pam"
            write_pam(path, image)
            lmin, lmag = lut_min_mag(lut.linear, bool(lut.mipmap))
            name = _name(lut.name, "LUT name", span)
            lines.append(f"lut {name} {path} {lmin} {lmag} {lut.wrap_mode} {int(bool(lut.mipmap))}")
        for pname, value in self.parameters.items():
            lines.append(f"param {_name(pname, 'parameter name', None)} {float(value)!r}")
        for p in passes:
            if p.alias:
                lines.append(f"alias {_name(p.alias, 'alias', p.span('alias'))}")
        for i, (p, lay) in enumerate(zip(passes, layout, strict=True)):
            reader = passes[i + 1] if i + 1 < len(passes) else None
            smin, smag, swrap, _ = _sampling(reader, self.smooth)
            fmt = "rgba32f" if p.float_framebuffer else "srgb8" if p.srgb_framebuffer else "rgba8"
            shader = Path(p.shader).resolve()
            if any(c.isspace() for c in str(shader)):
                # the description is blank-separated: go through a link without blanks
                link = workdir / f"pass{i}{shader.suffix}"
                link.symlink_to(shader)
                shader = link
            lines.append(
                f"pass {shader} {int(lay.fbo)} {lay.img[0]} {lay.img[1]} {lay.texture[0]} "
                f"{lay.texture[1]} {fmt} {smin} {smag} {swrap} {int(bool(p.mipmap_input))} "
                f"{int(p.frame_count_mod)} {p.alias or '-'}"
            )
        if layout[-1].fbo:
            lines.append("stock")
        lines.append(f"out {workdir / 'out%04d.ppm'}")
        if dump:
            lines.append(f"dump {workdir / 'pass%04d_%02d.f32'}")
        return "\n".join(lines) + "\n", layout

    def render(
        self,
        frames: Sequence[np.ndarray],
        *,
        texture_size: tuple[int, int],
        output_size: tuple[int, int],
        frame_count: int = 0,
        dump: bool = False,
        timeout: float = 300.0,
    ) -> ChainRun:
        """Draw every frame in order (history and frame_count advance); ``frames`` are (h, w,
        4) uint8 RGBA, top row first."""
        from PIL import Image

        if not frames:
            raise error("E3702", "the oracle needs at least one frame")
        with tempfile.TemporaryDirectory(prefix="cgpy-cg-chain-") as tmp:
            work = Path(tmp)
            text, layout = self.description(
                frames, work, texture_size=texture_size, output_size=output_size,
                frame_count=frame_count, dump=dump,
            )  # fmt: skip
            desc = work / "chain.txt"
            desc.write_text(text)
            proc = _run(host_binary(), desc, output_size, timeout)
            if proc.returncode != 0:
                raise self._failure(proc.returncode, proc.stderr)
            out: list[np.ndarray] = []
            dumps: list[list[np.ndarray]] = []
            for k in range(len(frames)):
                with Image.open(work / f"out{k:04d}.ppm") as im:
                    rgb = np.asarray(im.convert("RGB"))
                alpha = np.full((*rgb.shape[:2], 1), 255, np.uint8)
                out.append(np.concatenate([rgb, alpha], axis=-1))
                per_pass = []
                for i, lay in enumerate(layout):
                    f = work / f"pass{k:04d}_{i:02d}.f32"
                    if dump and lay.fbo and f.is_file():
                        data = np.fromfile(f, np.float32).reshape(lay.img[1], lay.img[0], 4)
                        per_pass.append(data[::-1].copy())
                dumps.append(per_pass)
        return ChainRun(out, dumps, layout, proc.stderr)

    def _failure(self, returncode: int, stderr: str) -> CgError:
        lines = [ln for ln in stderr.strip().splitlines() if ln.strip()]
        lines = [ln for ln in lines if not ln.startswith("cg_host: profiles ")]
        head = lines[0] if lines else f"the Cg runtime host exited with status {returncode}"
        for p in self.chain.passes:
            shader = str(Path(p.shader).resolve())
            if shader in head or Path(p.shader).name in head:
                return error("E3700", f"the Cg runtime rejects {p.shader} "
                             "(cgCreateProgramFromFile, RetroArch's profiles and options)",
                             p.span("shader"), *lines[:40])  # fmt: skip
        return error("E3701", f"the Cg runtime chain host failed: {head}", None, *lines[1:30])


def _run(binary: Path, desc: Path, size: tuple[int, int], timeout: float) -> Any:
    command = [str(binary), "-chain", str(desc)]
    if shutil.which("xvfb-run"):  # else the X display the environment names
        # a screen as large as the window: GLX's pixel ownership would drop the rest
        w, h = max(size[0], 64), max(size[1], 64)
        command = ["xvfb-run", "-a", "-s", f"-screen 0 {w}x{h}x24", *command]
    try:
        return subprocess.run(command, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise error("E3701", f"the Cg runtime chain host took longer than {timeout:g} s") from None


_PRAGMA = "#pragma parameter"


def _sscanf_pragma(line: str) -> tuple[str, float] | None:
    """``sscanf(line, "#pragma parameter %63s \\"%63[^\\"]\\" %f %f %f %f", ...)`` needing at
    least five fields (video_shader_resolve_parameters): the name and the initial value."""
    import re

    # %63s then a quote: the name is at most 63 characters; %63[^"] then a quote: the
    # description 1 to 63; then at least three numbers
    m = re.match(r'#pragma parameter\s*(\S{1,63})(?!\S)\s*"([^"]{1,63})"'
                 r"((?:\s*[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?){3,4})", line)  # fmt: skip
    if m is None:
        return None
    numbers = m.group(3).split()
    return m.group(1), float(np.float32(float(numbers[0])))


def resolve_parameters(chain: Any) -> dict[str, float]:
    """The value RetroArch's Cg backend sets for each ``#pragma parameter``
    (video_shader_resolve_parameters): every pass file's lines that *begin* with ``#pragma
    parameter``, the first declaration of a name wins, at its initial value; then the preset's
    value for that name, where it sets one.  Names the shaders do not declare are not set."""
    values: dict[str, float] = {}
    for p in chain.passes:
        try:
            text = Path(p.shader).read_text(errors="replace")
        except OSError:
            continue  # the compile reports the missing file
        for line in text.split("\n"):
            if line.startswith(_PRAGMA):
                found = _sscanf_pragma(line)
                if found is not None:
                    values.setdefault(*found)
    preset = chain.parameter_values() if hasattr(chain, "parameter_values") else {}
    for name in values:
        if name in preset:
            values[name] = float(np.float32(preset[name]))
    return values
