"""cgpy's own PNG writer (``runtime.assets.images.png_bytes``): the files decode, with Pillow, to
the frame's pixels, top row first, as the Pillow-written files of before did."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from cgpy.core.diagnostics import CgError
from cgpy.runtime.assets.images import Pixels, load_texture, png_bytes, to_pil, write_png

SIZES = [(1, 1), (2, 3), (7, 5), (64, 33)]


def _frame(h: int, w: int, seed: int) -> np.ndarray:
    """A bottom-row-first RGBA frame of random bytes, with runs of equal rows and columns (the
    "Up" filter's zeros) and the extremes 0 and 255 beside each other (its wrap-around)."""
    rng = np.random.default_rng(seed)
    img = rng.integers(0, 256, size=(h, w, 4), dtype=np.uint8)
    img[h // 2 :] = img[h // 2]
    img[0, ::2] = 255
    if h > 1:
        img[1, ::2] = 0
    return img


@pytest.mark.parametrize("alpha", [False, True])
@pytest.mark.parametrize(("h", "w"), SIZES)
def test_the_png_decodes_to_the_frames_pixels(h: int, w: int, alpha: bool) -> None:
    img = _frame(h, w, seed=h * 100 + w)
    with Image.open(io.BytesIO(png_bytes(img, alpha=alpha))) as decoded:
        assert decoded.format == "PNG"
        assert decoded.mode == ("RGBA" if alpha else "RGB")
        assert decoded.size == (w, h)
        pixels = np.asarray(decoded)
    # the file's first row is the frame's top row (its last: OpenGL's order)
    expected = img[::-1, :, : 4 if alpha else 3]
    assert np.array_equal(pixels, expected)


@pytest.mark.parametrize("alpha", [False, True])
def test_the_pixels_are_pillows(alpha: bool) -> None:
    img = _frame(40, 24, seed=3)
    pil = to_pil(img) if alpha else to_pil(img).convert("RGB")
    buf = io.BytesIO()
    pil.save(buf, format="PNG")
    with Image.open(buf) as theirs, Image.open(io.BytesIO(png_bytes(img, alpha=alpha))) as ours:
        assert ours.mode == theirs.mode
        assert np.array_equal(np.asarray(ours), np.asarray(theirs))


def test_a_strided_view_is_written_as_its_pixels(tmp_path: Path) -> None:
    # conform_chain writes flipped views (picture[::-1]); a slice of a bigger frame, too
    big = _frame(20, 30, seed=9)
    view = big[::-1][2:12, 5:25]
    write_png(tmp_path / "v.png", view, alpha=True)
    assert np.array_equal(load_texture(tmp_path / "v.png"), view)


def test_without_alpha_the_file_reads_back_opaque(tmp_path: Path) -> None:
    img = _frame(9, 11, seed=4)
    write_png(tmp_path / "o.png", img)
    back = load_texture(tmp_path / "o.png")
    assert np.array_equal(back[..., :3], img[..., :3])
    assert (back[..., 3] == 255).all()


def test_an_unwritable_target_is_a_diagnostic(tmp_path: Path) -> None:
    with pytest.raises(CgError) as e:
        write_png(tmp_path / "missing" / "x.png", _frame(2, 2, seed=1))
    assert e.value.diagnostics[0].code == "E3004"


def _numpy_up_png(image: np.ndarray, alpha: bool) -> bytes:
    """The writer as it was with NumPy: rows flipped, "Up"-filtered by np.subtract (mod 256),
    deflated at level 6 (the reference for the big-integer filter that replaced it)."""
    import struct
    import zlib

    h, w = image.shape[:2]
    c = 4 if alpha else 3
    rows = np.ascontiguousarray(image[::-1, :, :c], dtype=np.uint8).reshape(h, w * c)
    filtered = np.empty((h, w * c + 1), dtype=np.uint8)
    filtered[:, 0] = 2
    filtered[0, 1:] = rows[0]
    np.subtract(rows[1:], rows[:-1], out=filtered[1:, 1:])

    def chunk(kind: bytes, data: bytes) -> bytes:
        crc = zlib.crc32(data, zlib.crc32(kind))
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6 if alpha
            else 2, 0, 0, 0)) + chunk(b"IDAT", zlib.compress(filtered.tobytes(), 6))
            + chunk(b"IEND", b""))  # fmt: skip


@pytest.mark.parametrize("alpha", [False, True])
@pytest.mark.parametrize(("h", "w"), [*SIZES, (512, 512)])
def test_pixels_and_arrays_make_the_numpy_writers_bytes(h: int, w: int, alpha: bool) -> None:
    # the GPU's read-back (Pixels: bytes, no NumPy) and an array of the same frame give the
    # same file, byte for byte, as the NumPy writer of before
    img = _frame(h, w, seed=h + 7 * w)
    pixels = Pixels(w, h, img.tobytes())
    want = _numpy_up_png(img, alpha)
    assert png_bytes(pixels, alpha=alpha) == want
    assert png_bytes(img, alpha=alpha) == want
    assert np.array_equal(pixels.to_array(), img) and np.array_equal(np.asarray(pixels), img)
    assert Pixels.from_array(img).data == pixels.data


def test_pixels_from_an_rgb_array_get_opaque_alpha() -> None:
    rgb = _frame(3, 4, seed=1)[..., :3]
    pixels = Pixels.from_array(rgb)
    assert np.array_equal(pixels.to_array()[..., :3], rgb)
    assert (pixels.to_array()[..., 3] == 255).all()
    with pytest.raises(ValueError, match="needs 48 bytes"):
        Pixels(4, 3, b"\x00" * 47)
