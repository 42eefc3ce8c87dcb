"""How much memory a NumPy-backend frame takes, so that one too large is refused up front.

The CPU pipeline holds per-pixel buffers (float and 8-bit colour, 24-bit depth in int64,
coverage) and, per fragment, the rasteriser's and the shader's lane arrays.  Peak resident
memory grows by about 77 bytes a pixel for a quad filling the frame and 189 for the teapot
filling it (float32 and float64 alike; measured between 1024x1024 and 2048x2048 on the 2-core
VM with ``/usr/bin/time``), so a frame is estimated at 200 bytes a pixel.  A frame whose
estimate exceeds the memory available (``MemAvailable`` in ``/proc/meminfo``) is an E3007
before any work is done, instead of a MemoryError after minutes.
"""

from __future__ import annotations

import os

from cgpy.core.diagnostics import CgError, error

#: the estimate of peak memory per pixel of one NumPy-backend frame (see the docstring)
BYTES_PER_PIXEL = 200


def frame_bytes(width: int, height: int) -> int:
    return width * height * BYTES_PER_PIXEL


def available_bytes() -> int | None:
    """Memory available to a new allocation without swapping, or None where it is unknown."""
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, AttributeError):
        return None


def frame_problem(width: int, height: int, available: int | None = None) -> CgError | None:
    """An E3007 when a ``width`` x ``height`` frame would not fit in memory, else None."""
    need = frame_bytes(width, height)
    have = available_bytes() if available is None else available
    if have is None or need <= have:
        return None
    return error(
        "E3007",
        f"a {width}x{height} frame needs about {_gb(need)} in the NumPy backend "
        f"({BYTES_PER_PIXEL} bytes a pixel), and {_gb(have)} of memory is available",
        None,
        "use a smaller --size, or --backend gpu",
    )


def _gb(n: int) -> str:
    return f"{n / 1e9:.1f} GB"
