"""Texture files read for a sampler of each kind, as both runners bind them.

What a sampler's type asks for, and what each kind takes (``--texture NAME=...`` or a scene's
``[textures]``; several files are a comma-separated list on the command line, a list in a
scene file):

* ``sampler2D``: one image, its top row at t = 1 (``images.load_texture``).
* ``samplerRECT``: one image as for 2D, addressed in texels (unnormalised coordinates), clamped
  to its edge and never mipmapped (GL's rectangle textures have no mipmaps; ``mipmap`` filters
  it ``linear``).
* ``sampler1D``: one image; its **top row** is the texture (a 1-pixel-high image is the usual
  form: a ramp), texel 0 at its left.
* ``sampler3D``: a ``.npy`` array (depth, height, width[, channels]) of uint8, or floats in
  [0, 1]; or a folder of images (sorted by name) or a list of images: one slice each, slice 0
  at r = 0, each slice read as a 2D image (its top row at t = 1).  Every slice has one size.
* ``samplerCUBE``: six square images of one size in GL's face order +X, −X, +Y, −Y, +Z, −Z; or
  a folder holding them named ``posx negx posy negy posz negz`` (any image extension); or one
  image laid out as a cross, recognised by its aspect ratio: 4:3 a horizontal cross (row 1:
  −X +Z +X −Z, +Y above +Z, −Y below it), 3:4 a vertical cross (+Y, then −X +Z +X, then −Y,
  then −Z upside down).  Faces are taken top row first as GL stores them (t = 0 at the top
  row, as cube maps are conventionally drawn and as a C host uploads an image unflipped).

Everything comes back as ``TextureData``: level 0 as (faces, depth, height, width, 4) uint8 in
GL memory order (row 0 is t = 0), so that each runner only uploads or wraps it.  A file that
does not fit the kind is ``E3032`` naming the sampler and what it takes.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from cgpy.core.dataclass import dataclass
from cgpy.core.diagnostics import CgError, error
from cgpy.ir.types import SamplerKind
from cgpy.runtime.assets.images import load_texture

#: cube-map face names in GL order (+X −X +Y −Y +Z −Z), as files in a cube-map folder
CUBE_FACES = ("posx", "negx", "posy", "negy", "posz", "negz")
#: sampler kinds the runners bind, as ``cgpy.backends.numpy.texture.Kind`` spells them
BOUND_KINDS = {
    SamplerKind.S1D: "1D",
    SamplerKind.S2D: "2D",
    SamplerKind.S3D: "3D",
    SamplerKind.CUBE: "CUBE",
    SamplerKind.RECT: "RECT",
}
_IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tga", ".tif", ".tiff", ".gif", ".ppm")


@dataclass(frozen=True)
class TextureData:
    """Level 0 of a texture: ``kind`` ("1D", "2D", "3D", "CUBE", "RECT") and ``texels``
    (faces, depth, height, width, 4) uint8, GL memory order."""

    kind: str
    texels: np.ndarray

    @property
    def size(self) -> tuple[int, int, int]:
        """(width, height, depth)."""
        _, d, h, w, _ = self.texels.shape
        return w, h, d


def _fail(name: str, kind: str, what: str) -> CgError:
    return error("E3032", f"texture for '{name}': a sampler{kind} {what}")


def load_for_sampler(paths: Sequence[str], kind: SamplerKind, name: str) -> TextureData:
    """The texture ``paths`` give a sampler of ``kind`` named ``name``; ``E3032`` where they
    do not fit the kind, ``E3001``/``E3002`` where a file is missing or unreadable."""
    spelled = BOUND_KINDS.get(kind)
    if spelled is None:
        raise _fail(name, kind.value, "textures are not bound by cgpy's runners")
    paths = list(paths)
    if not paths:
        raise _fail(name, spelled, "needs an image")
    if kind is SamplerKind.CUBE:
        return TextureData("CUBE", _cube(paths, name))
    if kind is SamplerKind.S3D:
        return TextureData("3D", _volume(paths, name))
    if len(paths) != 1:
        raise _fail(name, spelled, f"takes one image, not {len(paths)}")
    image = load_texture(paths[0])  # bottom row first: row 0 is t = 0
    if kind is SamplerKind.S1D:
        return TextureData("1D", np.ascontiguousarray(image[-1:][None, None]))
    return TextureData(spelled, np.ascontiguousarray(image[None, None]))


# ----------------------------------------------------------------------------- 3D


def _volume(paths: list[str], name: str) -> np.ndarray:
    if len(paths) == 1 and paths[0].lower().endswith(".npy"):
        return _npy_volume(paths[0], name)
    if len(paths) == 1 and Path(paths[0]).is_dir():
        folder = Path(paths[0])
        paths = sorted(str(p) for p in folder.iterdir() if p.suffix.lower() in _IMAGE_SUFFIXES)
        if not paths:
            raise _fail(name, "3D", f"takes a folder of slices: '{folder}' holds no images")
    slices = [load_texture(p) for p in paths]
    first = slices[0].shape
    for p, s in zip(paths, slices, strict=False):
        if s.shape != first:
            raise _fail(
                name,
                "3D",
                f"takes slices of one size: '{paths[0]}' is {first[1]}x{first[0]}, "
                f"'{p}' is {s.shape[1]}x{s.shape[0]}",
            )
    return np.ascontiguousarray(np.stack(slices)[None])


def _npy_volume(path: str, name: str) -> np.ndarray:
    p = Path(path)
    if not p.is_file():
        raise error("E3001", f"texture volume '{path}' not found")
    try:
        arr = np.load(p, allow_pickle=False)
    except (OSError, ValueError) as e:
        raise error("E3002", f"cannot read texture volume '{path}': {e}") from None
    if arr.ndim == 3:
        arr = arr[..., None]
    if arr.ndim != 4 or not 1 <= arr.shape[-1] <= 4 or min(arr.shape[:3]) < 1:
        raise _fail(
            name,
            "3D",
            f"takes a .npy of shape (depth, height, width[, 1..4 channels]), "
            f"'{path}' is {arr.shape}",
        )
    if arr.dtype == np.uint8:
        data = arr
    elif arr.dtype.kind in "fiu":
        f = np.nan_to_num(arr.astype(np.float64), nan=0.0)
        data = np.rint(np.clip(f, 0.0, 1.0) * 255.0).astype(np.uint8)
    else:
        raise _fail(name, "3D", f"takes uint8 or float texels, '{path}' holds {arr.dtype}")
    rgba = np.zeros((*data.shape[:3], 4), np.uint8)
    c = data.shape[-1]
    if c in (1, 2):  # grey (and grey + alpha), as images are read
        rgba[..., :3] = data[..., :1]
        rgba[..., 3] = data[..., 1] if c == 2 else 255
    else:
        rgba[..., :c] = data
        if c == 3:
            rgba[..., 3] = 255
    # each slice as an image: its row 0 is the top, at t = 1
    return np.ascontiguousarray(rgba[:, ::-1][None])


# ----------------------------------------------------------------------------- CUBE


def _cube(paths: list[str], name: str) -> np.ndarray:
    if len(paths) == 1 and Path(paths[0]).is_dir():
        paths = _cube_folder(Path(paths[0]), name)
    if len(paths) == 1:
        return _cross(paths[0], name)
    if len(paths) != 6:
        raise _fail(
            name,
            "CUBE",
            f"takes six images (+x,-x,+y,-y,+z,-z), a folder of them or one cross image, "
            f"not {len(paths)} images",
        )
    # the runtime's arrays are bottom row first; cube faces are stored top row first
    faces = [load_texture(p)[::-1] for p in paths]
    size = faces[0].shape[0]
    for p, f in zip(paths, faces, strict=False):
        h, w = f.shape[:2]
        if h != w or h != size:
            raise _fail(
                name,
                "CUBE",
                f"takes square faces of one size: '{paths[0]}' is {size}x{size}, '{p}' is {w}x{h}",
            )
    return np.ascontiguousarray(np.stack(faces)[:, None])


def _cube_folder(folder: Path, name: str) -> list[str]:
    found: list[str] = []
    for face in CUBE_FACES:
        hits = sorted(
            p
            for p in folder.iterdir()
            if p.stem.lower() == face and p.suffix.lower() in _IMAGE_SUFFIXES
        )
        if not hits:
            raise _fail(
                name,
                "CUBE",
                f"takes a folder of {', '.join(CUBE_FACES)}: '{folder}' has no {face}",
            )
        found.append(str(hits[0]))
    return found


def _cross(path: str, name: str) -> np.ndarray:
    image = load_texture(path)[::-1]  # top row first
    h, w = image.shape[:2]
    if w * 3 == h * 4 and w % 4 == 0:
        n = w // 4
        # (column, row) of each face in the 4x3 grid, GL order
        cells = [(2, 1), (0, 1), (1, 0), (1, 2), (1, 1), (3, 1)]
        faces = [image[r * n : (r + 1) * n, c * n : (c + 1) * n] for c, r in cells]
    elif w * 4 == h * 3 and w % 3 == 0:
        n = w // 3
        cells = [(2, 1), (0, 1), (1, 0), (1, 2), (1, 1), (1, 3)]
        faces = [image[r * n : (r + 1) * n, c * n : (c + 1) * n] for c, r in cells]
        faces[5] = faces[5][::-1, ::-1]  # −Z hangs below −Y, upside down
    else:
        raise _fail(
            name,
            "CUBE",
            f"takes one image only as a cross: 4:3 (horizontal) or 3:4 (vertical); "
            f"'{path}' is {w}x{h}",
        )
    return np.ascontiguousarray(np.stack(faces)[:, None])
