"""The frames a chain runs on: one image, a folder of images (in name order) or an animated
GIF (every frame), each as (h, w, 4) uint8 RGBA, bottom row first (``assets.images``' order).
All frames must have the first one's size, as a libretro core's frames do here."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cgpy.core.diagnostics import CgError, error
from cgpy.runtime.assets.images import load_texture, max_image_pixels

#: the image files a folder of frames may hold
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tga", ".gif", ".ppm", ".webp")
#: frames read at most (a GIF or a folder); more are an error, not a silent cut
MAX_FRAMES = 10_000


def _gif_frames(path: Path) -> list[np.ndarray]:
    from PIL import Image, ImageSequence, UnidentifiedImageError

    try:
        with Image.open(path) as im:
            w, h = im.size
            limit = max_image_pixels()
            if limit and w * h > limit:
                raise error("E3611", f"'{path}' is {w}x{h}, more than the {limit:,} pixels cgpy "
                            "reads")
            out = []
            for k, frame in enumerate(ImageSequence.Iterator(im)):
                if k >= MAX_FRAMES:
                    raise error("E3611", f"'{path}' has more than {MAX_FRAMES} frames")
                rgba = np.asarray(frame.convert("RGBA"), dtype=np.uint8)
                out.append(np.ascontiguousarray(rgba[::-1]))
            return out
    except (UnidentifiedImageError, OSError, ValueError) as e:
        raise error("E3611", f"cannot read '{path}' as a GIF: {e}") from None


def read_frames(path: str | Path) -> list[np.ndarray]:
    """The frames at ``path``; E3611 when there are none or their sizes differ."""
    p = Path(path)
    if p.is_dir():
        files = sorted(f for f in p.iterdir() if f.suffix.lower() in IMAGE_SUFFIXES and
                       f.is_file())  # fmt: skip
        if not files:
            raise error("E3611", f"--input {path}: the folder has no image files "
                        f"({', '.join(IMAGE_SUFFIXES)})")
        if len(files) > MAX_FRAMES:
            raise error("E3611", f"--input {path}: more than {MAX_FRAMES} frames")
        frames = [load_texture(f) for f in files]
        names = [f.name for f in files]
    elif not p.exists():
        raise error("E3611", f"--input {path}: no such file or folder")
    elif p.suffix.lower() == ".gif":
        frames = _gif_frames(p)
        names = [f"{p.name} frame {k}" for k in range(len(frames))]
    else:
        try:
            frames = [load_texture(p)]
        except CgError as e:
            raise error("E3611", f"--input {path}: {e.diagnostics[0].message}") from None
        names = [p.name]
    if not frames:
        raise error("E3611", f"--input {path}: no frames")
    h, w = frames[0].shape[:2]
    for name, f in zip(names, frames, strict=True):
        if f.shape[:2] != (h, w):
            raise error("E3611", f"--input {path}: {name} is {f.shape[1]}x{f.shape[0]}, the "
                        f"first frame {w}x{h}; every frame must have one size")
    return frames
