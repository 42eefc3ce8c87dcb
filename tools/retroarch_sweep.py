"""Run presets of libretro/common-shaders through NVIDIA's Cg runtime (the RetroArch judge) and
cgpy's chain runner, and write the table of docs/retroarch.md ("The oracle", between the
``oracle-sweep`` markers) with a few pictures in docs/images/retroarch/.

    PYTHONPATH=. python3 tools/retroarch_sweep.py [--corpus DIR] [--only SUBSTRING ...]
                                                  [--names FILE] [--no-docs] [--pictures]

Each preset draws three frames of a small generated picture (a 64x48 sprite scene whose sprite
moves, so that history passes see motion), frame counts 0..2, in RetroArch's default 256x256
frame texture, to a 192x144 viewport; the last frame is compared.  The corpus is the export of
the mirror (~/.cache/cgpy/common-shaders by default); the files stay out of the repository.
``--names FILE`` sweeps the presets FILE lists (one path under the corpus a line) instead of
the sweep's own list, to look for what the list does not hold; its docs are a summary (the
``oracle-sweep-wide`` markers): the counts and the presets cgpy does not match.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "retroarch.md"
PICTURES = ROOT / "docs" / "images" / "retroarch"
START, END = "<!-- oracle-sweep:start -->", "<!-- oracle-sweep:end -->"
#: where ``--names`` writes its summary: the presets beyond the sweep's own list
WIDE_START, WIDE_END = "<!-- oracle-sweep-wide:start -->", "<!-- oracle-sweep-wide:end -->"
FRAME = (64, 48)
VIEWPORT = (192, 144)
N_FRAMES = 3

#: the sweep: single and multi-pass, LUTs, history, float and sRGB framebuffers, mipmapped
#: inputs, every scale type, aliases, frame_count_mod, a scaled last pass (stock pass)
PRESETS: tuple[str, ...] = (
    "stock.cg", "nearest.cgp", "bilinear.cgp",
    "crt/crt-geom.cgp", "crt/crt-easymode.cgp", "crt/crt-lottes.cgp", "crt/crt-hyllian.cgp",
    "crt/crt-aperture.cgp", "crt/crt-caligari.cgp", "crt/crt-cgwg-fast.cgp", "crt/zfast-crt.cgp",
    "crt/crt-hyllian-3d.cgp", "crt/crt-hyllian-multipass.cgp", "crt/crt-lottes-multipass.cgp",
    "crt/crt-easymode-halation.cgp", "crt/dotmask.cgp", "crt/tv-highcontrast-hd.cgp",
    "crt/phosphor-trails.cgp", "crt/crt-royale.cgp", "crt/crt-royale-fake-bloom.cgp",
    "xbr/xbr-lv2.cgp", "xbr/super-xbr-2p.cgp", "xbrz/xbrz-freescale.cgp",
    "hqx/hq2x.cgp", "hqx/hq4x.cgp", "scalefx/scalefx.cgp", "scalenx/scale2x.cgp",
    "eagle/super-eagle.cgp", "bicubic/bicubic-normal.cgp", "interpolation/quilez.cgp",
    "windowed/lanczos12.cgp", "anti-aliasing/fx-aa.cgp", "sharpen/adaptive-sharpen.cgp",
    "dithering/gdapt.cgp", "handheld/lcd-cgwg.cgp",
    "ntsc/ntsc-256px.cgp", "ntsc/ntsc-256px-svideo.cgp", "ntsc/ntsc-320px.cgp",
    "ntsc/ntsc-320px-svideo.cgp",
    "pal/pal-r57shell.cgp", "pal/pal-r57shell-nes-svideo.cgp", "pal/pal-r57shell-moire-only.cgp",
    "motionblur/motionblur-simple.cgp", "motionblur/motionblur-blue.cgp",
    "motionblur/braid-rewind.cgp", "motionblur/feedback.cgp",
    "borders/imgborder.cgp", "borders/sgb/sgb.cgp", "borders/gameboy-player/gameboy-player.cgp",
    "handheld/gb-palette-pocket.cgp", "handheld/lcd-grid-v2.cgp", "crt/gtuv50.cgp",
    "xbrz/xbrz-freescale-multipass.cgp", "xbr/xbr-lv3-multipass.cgp",
    "scalefx/scalefx-hybrid.cgp", "hqx/hq3x.cgp", "sabr/sabr-v3.0.cgp", "ddt/ddt-sharp.cgp",
    "nedi/nedi.cgp", "reshade/bsnes-gamma-ramp.cgp", "xsai/super-2xsai.cgp",
    "scalehq/2xScaleHQ.cgp", "mudlord/bloom.cgp",
    # single passes drawn as RetroArch's last pass, whose colour matrices send a component
    # below zero before a pow (NaN in every implementation)
    "handheld/shaders/color/gba-color.cg", "handheld/shaders/color/nds-color.cg",
    "handheld/shaders/color/palm-color.cg", "handheld/shaders/color/psp-color.cg",
    "misc/natural-vision.cg",
    "blurs/quality-test-presets/test-blur10x10shared-mipmap-srgb.cgp",
    "blurs/large-input-quality-test-presets/"
    "test-large-input-blur10x10shared-mipmap-gamma-encode-every-fbo.cgp",
)  # fmt: skip

#: the presets whose pictures go into the docs
PICTURED = ("crt/crt-geom.cgp", "xbr/xbr-lv2.cgp", "ntsc/ntsc-320px-svideo.cgp",
            "motionblur/motionblur-simple.cgp", "scalefx/scalefx.cgp",
            "windowed/lanczos12.cgp")  # fmt: skip


def sprite_frames(n: int = N_FRAMES, size: tuple[int, int] = FRAME) -> list[np.ndarray]:
    """``n`` frames of a small retro-looking scene (RGBA, top row first): a dithered sky, hills,
    a checkered floor, a ring and a diagonal, and a sprite that moves two pixels a frame."""
    w, h = size
    y, x = np.mgrid[0:h, 0:w]
    out = []
    for k in range(n):
        img = np.zeros((h, w, 3), np.uint8)
        img[:] = (40, 60, 160)
        img[(y < h // 2) & ((x + y) % 2 == 0) & (y > h // 4)] = (70, 90, 190)
        hill = y > (h * 0.55 + 5 * np.sin(x / 6.0))
        img[hill] = (40, 150, 60)
        floor = y >= h * 3 // 4
        img[floor & (((x // 4) + (y // 4)) % 2 == 0)] = (200, 180, 120)
        img[floor & (((x // 4) + (y // 4)) % 2 == 1)] = (120, 90, 60)
        ring = np.abs(np.hypot(x - w * 0.75, y - h * 0.3) - 6) < 1.2
        img[ring] = (250, 230, 40)
        img[np.abs(x - y - 4) < 1] = (255, 255, 255)
        sx, sy = 8 + 2 * k, h // 2
        body = (x >= sx) & (x < sx + 8) & (y >= sy) & (y < sy + 8)
        img[body] = (220, 40, 40)
        img[body & (y == sy + 2) & ((x == sx + 2) | (x == sx + 5))] = (0, 0, 0)
        rgba = np.concatenate([img, np.full((h, w, 1), 255, np.uint8)], axis=-1)
        out.append(rgba)
    return out


def retroarch_texture_size(frame: tuple[int, int]) -> tuple[int, int]:
    """The frame texture RetroArch's GL driver allocates (video_driver.c: input_scale =
    next_pow2(max(w, h)) / RARCH_SCALE_BASE, at least 1; gl2_init: 256 * input_scale)."""
    from cgpy.oracle.cg_chain import next_pow2

    side = 256 * max(1, next_pow2(max(frame)) // 256)
    return side, side


def features(chain) -> list[str]:  # noqa: ANN001 - a ChainSpec
    import re

    out: set[str] = set()
    for p in chain.passes:
        try:
            text = Path(p.shader).read_text(errors="replace")
        except OSError:
            text = ""
        if re.search(r"\bPREV[1-6]?\b", text):
            out.add("history")
        if "FEEDBACK" in text:
            out.add("feedback")
        for flag, name in ((p.float_framebuffer, "float"), (p.srgb_framebuffer, "srgb"),
                           (p.mipmap_input, "mipmap"), (p.alias, "alias"),
                           (p.frame_count_mod, "fcmod")):  # fmt: skip
            if flag:
                out.add(name)
        for t in (p.scale_type_x, p.scale_type_y):
            if t:
                out.add(t)
    if chain.luts:
        out.add("lut")
    if chain.passes[-1].has_scale:
        out.add("stock")
    order = ("source", "viewport", "absolute", "stock", "lut", "history", "float", "srgb",
             "mipmap", "alias", "fcmod", "feedback")  # fmt: skip
    return [f for f in order if f in out]


@dataclass
class Row:
    preset: str
    passes: int
    features: list[str]
    verdict: str
    seconds: float
    image: np.ndarray | None = None
    cgpy: dict[str, str] | None = None
    cgpy_images: dict[str, np.ndarray] | None = None


def load_chain(path: Path):  # noqa: ANN201 - a ChainSpec
    from cgpy.formats.retroarch.preset import load_preset
    from cgpy.runtime.chain.spec import ChainSpec

    if path.suffix == ".cg":
        return ChainSpec.single(str(path))
    return load_preset(path)


def sweep_one(corpus: Path, name: str, frames: list[np.ndarray]) -> Row:
    """One preset over ``frames``, to a viewport three times the frame."""
    from cgpy.core.diagnostics import CgError
    from cgpy.oracle.cg_chain import CgChainOracle

    h, w = frames[0].shape[:2]
    viewport, texture = (3 * w, 3 * h), retroarch_texture_size((w, h))
    t0 = time.perf_counter()
    try:
        chain = load_chain(corpus / name)
    except CgError as e:
        return Row(name, 0, [], f"preset rejected: {e.diagnostics[0].code}", 0.0)
    row = Row(name, len(chain.passes), features(chain), "", 0.0)
    try:
        run = CgChainOracle(chain).render(frames, texture_size=texture, output_size=viewport)
    except CgError as e:
        row.verdict = rejection(e)
    else:
        row.image = run.frames[-1]
        row.verdict = "drawn"
    row.seconds = time.perf_counter() - t0
    row.cgpy_images = {}
    row.cgpy = compare_with_cgpy(chain, frames, row.image, texture, viewport, row.cgpy_images)
    return row


def rejection(e: Any) -> str:
    """Why the Cg runtime did not draw a chain (a CgError of the oracle): its code and cgc's
    first complaint, as the table shows it."""
    d = e.diagnostics[0]
    why = next((n for n in d.notes if "error C" in n), d.message)
    return f"{d.code}: {why.split(': ', 1)[-1][:90]}"


def compare_with_cgpy(chain, frames, oracle_image, texture, viewport,  # noqa: ANN001
                      images: dict[str, np.ndarray]) -> dict[str, str] | None:  # fmt: skip
    """cgpy's chain runner (both backends) against the oracle's picture: share of pixels within
    2 levels and the largest difference (cgpy's pictures go into ``images``).  None while cgpy
    has no chain runner."""
    import importlib.util

    if importlib.util.find_spec("cgpy.runtime.chain.runner") is None:
        return None
    from cgpy.cli.conform_chain import run_cgpy_chain
    from cgpy.core.diagnostics import CgError

    out: dict[str, str] = {}
    for backend in ("gpu", "numpy"):
        try:
            image = run_cgpy_chain(chain, frames, backend, texture, viewport)[-1]
            images[backend] = image
        except CgError as e:
            out[backend] = f"error {e.diagnostics[0].code}"
            continue
        except Exception as e:  # noqa: BLE001 - a row of the table, whatever went wrong
            out[backend] = f"crash: {type(e).__name__}"
            continue
        if oracle_image is None:
            out[backend] = "ran"
            continue
        out[backend] = figure(image, oracle_image)
    return out


#: the criterion of a match: this share of the pixels within 2 levels of the judge's
MATCH_SHARE = 99.0


def figure(image: np.ndarray, judge: np.ndarray) -> str:
    """How close cgpy's picture is to the judge's: "x% ≤2, max d" (the share of pixels within 2
    levels on every channel, and the largest difference)."""
    from cgpy.tools.compare import compare

    m = compare(image, judge)
    return f"{100 * (1 - m.share_over(2)):.1f}% ≤2, max {m.max_delta}"


def figure_matches(text: str) -> bool:
    """Whether a ``figure`` is a match (``MATCH_SHARE`` % of the pixels within 2 levels)."""
    return "≤2" in text and float(text.split("%")[0]) >= MATCH_SHARE


def _matches(r: Row) -> bool:
    figures = list((r.cgpy or {}).values())
    return len(figures) == 2 and all(figure_matches(f) for f in figures)


def table(rows: list[Row]) -> str:
    lines = [
        "| preset | passes | features | Cg runtime | cgpy GPU vs oracle | cgpy NumPy vs oracle |",
        "|---|---:|---|---|---|---|",
    ]
    for r in rows:
        gpu = (r.cgpy or {}).get("gpu", "—")
        cpu = (r.cgpy or {}).get("numpy", "—")
        lines.append(f"| `{r.preset}` | {r.passes} | {', '.join(r.features) or '—'} | "
                     f"{r.verdict} | {gpu} | {cpu} |")  # fmt: skip
    drawn = [r for r in rows if r.verdict == "drawn"]
    lines.append("")
    lines.append(f"{len(rows)} presets; the Cg runtime draws {len(drawn)} and rejects "
                 f"{len(rows) - len(drawn)} (arbvp1/arbfp1 on Mesa, as RetroArch would on this "
                 f"machine). Of the {len(drawn)}, cgpy matches it (99% of the pixels within 2 "
                 f"levels) on both backends for {sum(_matches(r) for r in drawn)}.")  # fmt: skip
    return "\n".join(lines)


def wide_table(rows: list[Row], listed: str) -> str:
    """A sweep of many presets, told short: the counts, the reasons the Cg runtime gave for the
    presets it does not draw, and a row for each drawn preset cgpy does not match."""
    drawn = [r for r in rows if r.verdict == "drawn"]
    missed = [r for r in drawn if not _matches(r)]
    rejected: dict[str, int] = {}
    for r in rows:
        if r.verdict != "drawn":
            rejected[r.verdict[:100]] = rejected.get(r.verdict[:100], 0) + 1
    lines = [f"{len(rows)} presets ({listed}); the Cg runtime draws {len(drawn)}. Of those, cgpy "
             f"matches it (99% of the pixels within 2 levels) on both backends for "
             f"{len(drawn) - len(missed)}.", ""]  # fmt: skip
    if missed:
        lines += ["| preset | passes | features | cgpy GPU vs oracle | cgpy NumPy vs oracle |",
                  "|---|---:|---|---|---|"]  # fmt: skip
        for r in missed:
            c = r.cgpy or {}
            lines.append(f"| `{r.preset}` | {r.passes} | {', '.join(r.features) or '—'} | "
                         f"{c.get('gpu', '—')} | {c.get('numpy', '—')} |")  # fmt: skip
        lines.append("")
    lines += ["| the Cg runtime does not draw it | presets |", "|---|---:|"]
    lines += [f"| {why.replace('|', chr(92) + '|')} | {n} |"
              for why, n in sorted(rejected.items(), key=lambda kv: -kv[1])]
    return "\n".join(lines)


def write_doc(text: str, start: str = START, end: str = END) -> None:
    """``text`` into docs/retroarch.md between the ``start`` and ``end`` markers (appended with
    them where they are not there yet)."""
    doc = DOC.read_text() if DOC.is_file() else "# RetroArch presets\n"
    block = f"{start}\n{text}\n{end}"
    if start in doc and end in doc:
        head, rest = doc.split(start, 1)
        doc = head + block + rest.split(end, 1)[1]
    else:
        doc = doc.rstrip("\n") + "\n\n" + block + "\n"
    DOC.write_text(doc)


def save_pictures(rows: list[Row], frames: list[np.ndarray]) -> None:
    """The input, the oracle's picture of each PICTURED preset, and for those cgpy does not
    match, cgpy's GPU picture and the diff heat map beside it."""
    from PIL import Image

    from cgpy.tools.compare import diff_image

    PICTURES.mkdir(parents=True, exist_ok=True)
    h, w = frames[-1].shape[:2]
    Image.fromarray(frames[-1][..., :3]).resize((3 * w, 3 * h), Image.NEAREST).save(
        PICTURES / "input.png", optimize=True
    )
    for r in rows:
        if r.preset not in PICTURED or r.image is None:
            continue
        stem = r.preset.replace("/", "_").removesuffix(".cgp")
        Image.fromarray(r.image[..., :3]).save(PICTURES / f"oracle_{stem}.png", optimize=True)
        gpu = (r.cgpy_images or {}).get("gpu")
        if gpu is not None and not _matches(r):
            Image.fromarray(gpu[..., :3]).save(PICTURES / f"cgpy_{stem}.png", optimize=True)
            Image.fromarray(diff_image(gpu, r.image)).save(PICTURES / f"diff_{stem}.png",
                                                           optimize=True)  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--corpus", type=Path, default=Path.home() / ".cache/cgpy/common-shaders")
    ap.add_argument("--only", nargs="*", default=None, help="presets whose name contains these")
    ap.add_argument("--no-docs", action="store_true", help="print the table only")
    ap.add_argument("--pictures", action="store_true", help="write docs/images/retroarch/")
    ap.add_argument("--names", type=Path, default=None,
                    help="sweep the presets this file lists (a path under the corpus a line)")
    args = ap.parse_args(argv)
    frames = sprite_frames()
    listed = PRESETS if args.names is None else tuple(
        line.strip() for line in args.names.read_text().splitlines() if line.strip())
    names = [p for p in listed if not args.only or any(s in p for s in args.only)]
    rows = []
    for name in names:
        row = sweep_one(args.corpus, name, frames)
        print(f"{row.seconds:6.2f} s  {name}: {row.verdict}  {row.cgpy or ''}", flush=True)
        rows.append(row)
    text = table(rows) if args.names is None else wide_table(rows, f"listed in {args.names.name}")
    if args.no_docs:
        print(text)
    elif args.names is None:
        write_doc(text)
    else:
        write_doc(text, WIDE_START, WIDE_END)
    if args.pictures:
        save_pictures(rows, frames)
    return 0


if __name__ == "__main__":
    sys.exit(main())
