"""Render every lab scene to docs/images/lab5/ for the README (one command, from the repo root):

    python examples/render_gallery.py [--size 256] [--backend auto|gpu|numpy]

Each scene in examples/lab5/*.toml is drawn through `cgpy run` (first frame of animations), so the
pictures are exactly what a user's command gives; a contact sheet (gallery.png) puts them side by
side with their names.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

from PIL import Image, ImageDraw

ROOT = Path(__file__).resolve().parent.parent


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--backend", default="auto")
    ap.add_argument("--out", default=str(ROOT / "docs" / "images" / "lab5"))
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    scenes = sorted((ROOT / "examples" / "lab5").glob("*.toml"))
    tiles = []
    for scene in scenes:
        target = out / f"{scene.stem}.png"
        cmd = [sys.executable, "-m", "cgpy.cli.main", "run", str(scene), "--size",
               f"{args.size}x{args.size}", "--frames", "1", "--backend", args.backend,
               "-o", str(target)]  # fmt: skip
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            print(f"{scene.name}: failed\n{done.stderr}", file=sys.stderr)
            return 1
        print(f"{scene.name} -> {target.relative_to(ROOT)}")
        tiles.append((scene.stem, Image.open(target).convert("RGB")))
    cols = 4
    rows = (len(tiles) + cols - 1) // cols
    label = 18
    sheet = Image.new("RGB", (cols * args.size, rows * (args.size + label)), (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    for i, (name, img) in enumerate(tiles):
        x, y = (i % cols) * args.size, (i // cols) * (args.size + label)
        sheet.paste(img, (x, y + label))
        draw.text((x + 4, y + 3), name, fill=(0, 0, 0))
    with tempfile.NamedTemporaryFile(dir=out, suffix=".png", delete=False) as tmp:
        sheet.save(tmp.name)
    Path(tmp.name).replace(out / "gallery.png")
    print(f"contact sheet -> {(out / 'gallery.png').relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
