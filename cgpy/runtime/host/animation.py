"""Animations: what changes from frame to frame, and how the frames are written.

The lab's ``idle()`` functions turned the teapot (``--spin DEG``: each frame turns the object
a further DEG about y, on top of ``rotate_y``) or moved the light (``--orbit-light NAME``: the
vector uniform NAME turns about the eye-space z axis, the viewing direction, once round over
the animation, starting where it was set).  Frames go to an animated GIF, or to numbered PNGs
when the output name holds a printf pattern such as ``frame%03d.png``.
"""

from __future__ import annotations

import math
import re
import sys
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any, TypeVar

from cgpy.core.dataclass import dataclass
from cgpy.core.diagnostics import error
from cgpy.runtime.assets.images import write_gif, write_png
from cgpy.runtime.host.state import Camera
from cgpy.runtime.options import Worded

_PATTERN = re.compile(r"%0?\d*d")
T = TypeVar("T")


@dataclass(frozen=True)
class Frame:
    index: int
    camera: Camera
    uniforms: dict[str, tuple[float, ...]]


def orbit(value: Sequence[float], degrees: float) -> tuple[float, ...]:
    """``value`` (a 2-, 3- or 4-vector) turned ``degrees`` counter-clockwise about z."""
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    v = list(value)
    if len(v) < 2:
        raise ValueError("only vectors can orbit")
    x, y = v[0], v[1]
    v[0], v[1] = c * x - s * y, s * x + c * y
    return tuple(v)


def frames(
    camera: Camera,
    uniforms: dict[str, tuple[float, ...]],
    count: int,
    spin: float = 0.0,
    orbit_light: str | None = None,
) -> Iterator[Frame]:
    """The camera and the user's uniform values of every frame."""
    for k in range(count):
        values = dict(uniforms)
        if orbit_light is not None:
            if orbit_light not in values:
                raise error(
                    "E3028",
                    Worded(
                        "{orbit_light} {name}: set the light's starting direction with "
                        "{uniform} {name}=x,y,z",
                        name=orbit_light,
                    ),
                )
            values[orbit_light] = orbit(values[orbit_light], 360.0 * k / count)
        yield Frame(k, camera.spun(spin * k), values)


def output_kind(path: str, count: int) -> str:
    """``png``, ``gif`` or ``sequence``; CgError (E3005) for names that cannot hold ``count``
    frames."""
    suffix = Path(path).suffix.lower()
    if _PATTERN.search(Path(path).name):
        if suffix != ".png":
            raise error(
                "E3005", Worded("{output} {path}: numbered frames are written as .png", path=path)
            )
        return "sequence"
    if suffix == ".gif":
        return "gif"
    if suffix == ".png":
        if count > 1:
            raise error(
                "E3005",
                Worded(
                    "{output} {path}: {count} frames need an animated .gif or a numbered "
                    "pattern such as frame%03d.png",
                    path=path,
                    count=count,
                ),
            )
        return "png"
    raise error(
        "E3005",
        Worded(
            "{output} {path}: the output must be .png, .gif or a pattern like f%03d.png", path=path
        ),
    )


def _numbered(path: str, k: int) -> str:
    """``frame%03d.png`` with frame ``k``'s number in it."""
    return _PATTERN.sub(lambda m: m.group(0) % k, path, count=1)


def write_frames(path: str, images: Sequence[Any], fps: float) -> list[str]:
    """Write the frames (arrays or ``cgpy.runtime.assets.images.Pixels``) where ``path``
    says; returns the files written."""
    kind = output_kind(path, len(images))
    if kind == "png":
        write_png(path, images[0])
        return [path]
    if kind == "gif":
        write_gif(path, images, fps)
        return [path]
    written = []
    for k, image in enumerate(images):
        name = _numbered(path, k)
        write_png(name, image)
        written.append(name)
    return written


def progress(items: Iterable[T], total: int, label: str, enabled: bool) -> Iterator[T]:
    """``items``, with a progress bar on stderr when ``enabled``, stderr is a terminal and
    rich is installed."""
    if not enabled or total < 2 or not sys.stderr.isatty():
        yield from items
        return
    try:
        from rich.console import Console
        from rich.progress import Progress
    except ImportError:
        yield from items
        return
    with Progress(console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task(label, total=total)
        for item in items:
            yield item
            bar.advance(task)


def scene_frames(scene: Any) -> Iterator[Frame]:
    """The frames a scene's animation settings ask for (one frame without animation)."""
    return frames(scene.camera, scene.uniforms, scene.frames, scene.spin, scene.orbit_light)
