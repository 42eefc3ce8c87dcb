"""Reading texture images and writing rendered ones, the way OpenGL orders their rows.

Arrays handed around by the runtime are (height, width, 4) uint8 RGBA with row 0 at the
*bottom* (OpenGL's order: a texture's row 0 is t = 0, a framebuffer's row 0 is window y = 0).
Files are top row first, so both directions flip.  Every file is written atomically
(``cgpy.core.files.atomic_write``: a temporary file beside the target, then ``os.replace``).

A frame may also be ``Pixels``: the same RGBA rows as bytes, what the GPU runner reads back;
``write_png`` writes those without NumPy (``cgpy run``'s start-up), and both kinds go through
one PNG writer.
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

from cgpy.core.diagnostics import error
from cgpy.core.files import atomic_write

if TYPE_CHECKING:
    import numpy as np

#: the environment variable that sets the largest texture image (in pixels) cgpy reads
MAX_PIXELS_ENV = "CGPY_MAX_IMAGE_PIXELS"
#: its default: 8192 x 8192 pixels (256 MiB as RGBA), OpenGL's usual GL_MAX_TEXTURE_SIZE is
#: 16384 but a texture that size takes 1 GiB before mipmaps
DEFAULT_MAX_IMAGE_PIXELS = 8192 * 8192


def max_image_pixels() -> int:
    """The largest image ``load_texture`` reads: ``$CGPY_MAX_IMAGE_PIXELS`` (0 for no limit)
    or 8192 x 8192."""
    text = os.environ.get(MAX_PIXELS_ENV, "").strip().replace("_", "")
    if not text:
        return DEFAULT_MAX_IMAGE_PIXELS
    try:
        value = int(text)
    except ValueError:
        raise error(
            "E3008", f"{MAX_PIXELS_ENV}={text!r}: expected a whole number of pixels (0: no limit)"
        ) from None
    if value < 0:
        raise error("E3008", f"{MAX_PIXELS_ENV}={value}: must be 0 (no limit) or more")
    return value


def load_texture(path: str | Path) -> np.ndarray:
    """An image file as (h, w, 4) uint8 RGBA, bottom row first (so the file's top row is at
    t = 1).  Grey images become (L, L, L, 1) and RGB images get alpha 1, as OpenGL expands
    LUMINANCE and RGB textures."""
    import numpy as np
    from PIL import Image, UnidentifiedImageError

    p = Path(path)
    if not p.is_file():
        raise error("E3001", f"texture image '{path}' not found")
    limit = max_image_pixels()
    saved = Image.MAX_IMAGE_PIXELS
    Image.MAX_IMAGE_PIXELS = None  # cgpy's own limit below, instead of Pillow's bomb warning
    try:
        with Image.open(p) as opened:
            w, h = opened.size
            if limit and w * h > limit:
                raise error(
                    "E3008",
                    f"texture image '{path}' is {w}x{h} ({w * h:,} pixels, "
                    f"{w * h * 4 / 2**20:,.0f} MiB as RGBA), more than the {limit:,} pixels "
                    "cgpy reads",
                    None,
                    f"raise the limit with {MAX_PIXELS_ENV}=<pixels> (0: no limit)",
                )
            opened.load()
            im: Image.Image = opened
            if im.mode in ("I;16", "I;16B", "I;16L", "I"):
                arr = np.asarray(im, dtype=np.float64)
                im = Image.fromarray(np.clip(arr / 257.0 + 0.5, 0, 255).astype(np.uint8))
            rgba = im.convert("RGBA")
    except (UnidentifiedImageError, OSError, ValueError) as e:
        raise error("E3002", f"cannot read texture image '{path}': {e}") from None
    finally:
        Image.MAX_IMAGE_PIXELS = saved
    return np.ascontiguousarray(np.asarray(rgba, dtype=np.uint8)[::-1])


class Pixels:
    """One frame as bytes: ``width`` × ``height`` RGBA8, bottom row first (``glReadPixels``'
    order), without NumPy.  ``to_array`` (or ``numpy.asarray``) gives the (h, w, 4) array."""

    __slots__ = ("width", "height", "data")

    def __init__(self, width: int, height: int, data: bytes) -> None:
        if len(data) != width * height * 4:
            raise ValueError(f"{width}x{height} RGBA needs {width * height * 4} bytes")
        self.width, self.height, self.data = width, height, bytes(data)

    @classmethod
    def from_array(cls, image: Any) -> Pixels:
        """A (h, w, 4) (or (h, w, 3): alpha 255) bottom-row-first array as ``Pixels``."""
        import numpy as np

        h, w = image.shape[:2]
        rgba = np.full((h, w, 4), 255, np.uint8)
        rgba[..., : min(4, image.shape[2])] = image[..., :4]
        return cls(w, h, rgba.tobytes())

    def to_array(self) -> np.ndarray:
        import numpy as np

        return np.frombuffer(self.data, np.uint8).reshape(self.height, self.width, 4).copy()

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        a = self.to_array()
        return a if dtype is None else a.astype(dtype)

    def rows_top_first(self, channels: int) -> bytes:
        """The rows, top row first, of the first ``channels`` (3: RGB, 4: RGBA) bytes of each
        pixel, packed."""
        data = self.data
        if channels == 3:
            rgb = bytearray(self.width * self.height * 3)
            for c in range(3):
                rgb[c::3] = data[c::4]
            data = bytes(rgb)
        stride = self.width * channels
        return b"".join(data[r * stride : (r + 1) * stride] for r in range(self.height - 1, -1, -1))


def as_array(image: Any) -> np.ndarray:
    """A frame (an array or ``Pixels``) as an (h, w, 4) array."""
    return image.to_array() if isinstance(image, Pixels) else image


def to_pil(image: Any):  # -> PIL.Image.Image
    """A bottom-row-first RGBA array (or ``Pixels``) as a Pillow image (top row first)."""
    import numpy as np
    from PIL import Image

    return Image.fromarray(np.ascontiguousarray(as_array(image)[::-1]), "RGBA")


def _up_filtered(rows: bytes, stride: int) -> bytes:
    """PNG's "Up" filter (type 2) on packed top-first rows: each byte minus the one above it,
    mod 256, the first row as it is; each row led by its filter byte.  The subtraction is done
    on all rows at once as one big integer, 8 bits a lane: setting each minuend lane's top bit
    and clearing the subtrahend's keeps a borrow inside its lane, and the XOR puts the top bits
    right (``((x | H) - (y & L)) ^ ((x ^ y ^ H) & H)``)."""
    n = len(rows) - stride
    out = [b"\x02" + rows[:stride]]
    if n > 0:
        x = int.from_bytes(rows[stride:], "little")
        y = int.from_bytes(rows[:n], "little")
        high = int.from_bytes(b"\x80" * n, "little")
        low = int.from_bytes(b"\x7f" * n, "little")
        diff = (((x | high) - (y & low)) ^ ((x ^ y ^ high) & high)).to_bytes(n, "little")
        out += [b"\x02" + diff[k : k + stride] for k in range(0, n, stride)]
    return b"".join(out)


def png_chunks(image: Any, *, alpha: bool = False) -> Iterator[bytes]:
    """One (h, w, 4) uint8 bottom-row-first frame (an array or ``Pixels``) as a PNG file (8-bit
    RGB, or RGBA with ``alpha``), top row first, in pieces: the signature and the IHDR, IDAT
    and IEND chunks.  Each row is filtered with PNG's "Up" filter and deflated at zlib's level
    6 (Pillow's default).  Written here, not by Pillow, so that writing a frame imports no
    imaging library (``cgpy run``'s start-up); the pixels are what Pillow wrote, the bytes need
    not be."""
    import struct
    import zlib

    channels = 4 if alpha else 3
    if isinstance(image, Pixels):
        w, h = image.width, image.height
        rows = image.rows_top_first(channels)
    else:
        import numpy as np

        h, w = image.shape[:2]
        rows = np.ascontiguousarray(image[::-1, :, :channels], dtype=np.uint8).tobytes()
    filtered = _up_filtered(rows, w * channels)

    def chunk(kind: bytes, data: bytes) -> bytes:
        crc = zlib.crc32(data, zlib.crc32(kind))
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)

    colour = 6 if alpha else 2  # truecolour with alpha / truecolour
    yield b"\x89PNG\r\n\x1a\n"
    yield chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, colour, 0, 0, 0))
    yield chunk(b"IDAT", zlib.compress(filtered, 6))
    yield chunk(b"IEND", b"")


def png_bytes(image: Any, *, alpha: bool = False) -> bytes:
    """The whole PNG file of ``png_chunks``."""
    return b"".join(png_chunks(image, alpha=alpha))


def write_png(path: str | Path, image: Any, *, alpha: bool = False) -> None:
    """Write one (h, w, 4) bottom-row-first frame as a PNG, atomically.  Without ``alpha`` the
    file is RGB, as the lab's window showed the framebuffer."""

    def write(f: IO[bytes]) -> None:
        for piece in png_chunks(image, alpha=alpha):
            f.write(piece)

    atomic_write(path, write)


def write_gif(path: str | Path, frames: Sequence[Any], fps: float = 25.0) -> None:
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

    atomic_write(path, save)
