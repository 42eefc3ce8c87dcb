"""Draw the README's before/after picture of a RetroArch CRT preset, made by ``cgpy run``.

Run: python docs/make_retroarch_picture.py [--common-shaders DIR]

A small pixel-art frame (drawn here, 80x60) goes through libretro/common-shaders'
``nearest.cgp`` (before: the frame as the console gives it, scaled 4x) and ``crt/crt-geom.cgp``
(after), each with ``cgpy run PRESET.cgp --input frame.png --scale 4``; the two are put side by
side in docs/images/retroarch_crt.png.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "images" / "retroarch_crt.png"


def frame() -> np.ndarray:
    """A night sky, hills, a house and a moon: flat colours, as a console draws them."""
    h, w = 60, 80
    yy, xx = np.mgrid[0:h, 0:w]
    img = np.zeros((h, w, 3), np.uint8)
    img[...] = (16, 24, 72)
    rng = np.random.default_rng(7)
    for x, y in rng.integers(0, (w, 30), (24, 2)):
        img[y, x] = (255, 255, 210)
    img[(xx - 62) ** 2 + (yy - 12) ** 2 < 50] = (250, 230, 150)
    img[(xx - 65) ** 2 + (yy - 10) ** 2 < 30] = (16, 24, 72)
    hills = 40 + 6 * np.sin(xx / 9.0) + 3 * np.cos(xx / 4.0)
    img[yy > hills] = (30, 110, 50)
    img[yy > 52] = (60, 40, 30)
    img[30:46, 14:34] = (200, 80, 60)  # the house
    for k in range(11):
        img[30 - k, 14 + k : 34 - k] = (120, 40, 40)  # its roof
    img[38:46, 21:26] = (70, 40, 20)
    img[34:38, 28:32] = (255, 220, 90)
    return img


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--common-shaders", default=str(Path.home() / ".cache/cgpy/common-shaders"))
    args = ap.parse_args()
    shaders = Path(args.common_shaders)
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "frame.png"
        Image.fromarray(frame(), "RGB").save(src)
        images = []
        for preset in ("nearest.cgp", "crt/crt-geom.cgp"):
            out = Path(tmp) / (Path(preset).stem + ".png")
            subprocess.run([sys.executable, "-m", "cgpy.cli.main", "run", str(shaders / preset),
                            "--input", str(src), "--scale", "4", "-o", str(out)],
                           check=True, cwd=ROOT)  # fmt: skip
            images.append(Image.open(out).convert("RGB"))
        w, h = images[0].size
        both = Image.new("RGB", (2 * w + 8, h), (255, 255, 255))
        both.paste(images[0], (0, 0))
        both.paste(images[1], (w + 8, 0))
        both.quantize(192).save(OUT, optimize=True)  # a palette keeps the file small
    print(f"wrote {OUT.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
