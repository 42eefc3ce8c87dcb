"""Delta debugging: a failing input made small, over lines and then over tokens.

``shrink(data, still_fails)`` removes ever smaller chunks (halves, quarters, ...) while
``still_fails`` says the smaller input fails the same way (the same verdict signature), first
over lines, then over the tokens of what is left.  ``budget`` caps the number of tries.
"""

from __future__ import annotations

import re
from collections.abc import Callable

_TOKEN = re.compile(rb"\s+|[A-Za-z_][A-Za-z0-9_]*|\d+\.?\d*(?:[eE][+-]?\d+)?[fhx]?|.", re.S)


def _ddmin(
    parts: list[bytes],
    join: Callable[[list[bytes]], bytes],
    test: Callable[[bytes], bool],
    budget: list[int],
) -> list[bytes]:
    n = 2
    while len(parts) >= 2 and budget[0] > 0:
        chunk = -(-len(parts) // n)
        for start in range(0, len(parts), chunk):
            candidate = parts[:start] + parts[start + chunk :]
            budget[0] -= 1
            if test(join(candidate)):
                parts = candidate
                n = max(n - 1, 2)
                break
            if budget[0] <= 0:
                return parts
        else:
            if n >= len(parts):
                break
            n = min(len(parts), n * 2)
    return parts


def shrink(data: bytes, still_fails: Callable[[bytes], bool], budget: int = 400) -> bytes:
    left = [budget]
    lines = data.split(b"\n")
    lines = _ddmin(lines, b"\n".join, still_fails, left)
    data = b"\n".join(lines)
    tokens = [t for t in _TOKEN.findall(data)]
    tokens = _ddmin(tokens, b"".join, still_fails, left)
    return b"".join(tokens)
