"""Reading texture images and writing rendered ones, the way OpenGL orders their rows.

Arrays handed around by the runtime are (height, width, 4) uint8 RGBA with row 0 at the
*bottom* (OpenGL's order: a texture's row 0 is t = 0, a framebuffer's row 0 is window y = 0).
Files are top row first, so both directions flip.  Every file is written atomically: into a
temporary file beside the target, then ``os.replace``.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import IO

import numpy as np

from cgpy.core.diagnostics import error


def load_texture(path: str | Path) -> np.ndarray:
    """An image file as (h, w, 4) uint8 RGBA, bottom row first (so the file's top row is at
    t = 1).  Grey images become (L, L, L, 1) and RGB images get alpha 1, as OpenGL expands
    LUMINANCE and RGB textures."""
    from PIL import Image, UnidentifiedImageError

    p = Path(path)
    if not p.is_file():
        raise error("E3001", f"texture image '{path}' not found")
    try:
        with Image.open(p) as opened:
            opened.load()
            im: Image.Image = opened
            if im.mode in ("I;16", "I;16B", "I;16L", "I"):
                arr = np.asarray(im, dtype=np.float64)
                im = Image.fromarray(np.clip(arr / 257.0 + 0.5, 0, 255).astype(np.uint8))
            rgba = im.convert("RGBA")
    except (UnidentifiedImageError, OSError, ValueError) as e:
        raise error("E3002", f"cannot read texture image '{path}': {e}") from None
    return np.ascontiguousarray(np.asarray(rgba, dtype=np.uint8)[::-1])


def atomic_write(path: str | Path, write: Callable[[IO[bytes]], None]) -> None:
    """Call ``write`` on a temporary file in the target's directory, then move it into place."""
    target = Path(path)
    directory = target.parent if str(target.parent) else Path(".")
    if not directory.is_dir():
        raise error("E3004", f"cannot write '{path}': directory '{directory}' does not exist")
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def to_pil(image: np.ndarray):  # -> PIL.Image.Image
    """A bottom-row-first RGBA array as a Pillow image (top row first)."""
    from PIL import Image

    return Image.fromarray(np.ascontiguousarray(image[::-1]), "RGBA")


def write_png(path: str | Path, image: np.ndarray, *, alpha: bool = False) -> None:
    """Write one (h, w, 4) bottom-row-first frame as a PNG, atomically.  Without ``alpha`` the
    file is RGB, as the lab's window showed the framebuffer."""
    pil = to_pil(image)
    if not alpha:
        pil = pil.convert("RGB")
    try:
        atomic_write(path, lambda f: pil.save(f, format="PNG"))
    except OSError as e:
        raise error("E3004", f"cannot write '{path}': {e.strerror or e}") from None


def write_gif(path: str | Path, frames: Sequence[np.ndarray], fps: float = 25.0) -> None:
    """Write an animated GIF (looping forever), atomically.  Colours are reduced to each
    frame's own 256-colour palette."""
    from PIL import Image

    pils = [to_pil(f).convert("RGB").quantize(256, method=Image.Quantize.MEDIANCUT) for f in frames]
    duration = max(1, round(1000.0 / fps))

    def save(f: IO[bytes]) -> None:
        pils[0].save(
            f,
            format="GIF",
            save_all=True,
            append_images=pils[1:],
            duration=duration,
            loop=0,
            disposal=1,
        )

    try:
        atomic_write(path, save)
    except OSError as e:
        raise error("E3004", f"cannot write '{path}': {e.strerror or e}") from None
