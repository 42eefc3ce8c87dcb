"""A cgpy cache file (``core/cache``'s layout) damaged one of the ways a real one can be: the
regular expressions' cache and the dataclass code cache are both checked against them."""

from __future__ import annotations

import marshal

from cgpy.core import cache

#: what ``damaged`` does: bytes that are no cache, half a file, one flipped bit, another
#: interpreter's key, and a well-formed file whose payload is not the dict the reader expects
DAMAGES = ("garbage", "cut", "flipped", "foreign", "not a dict")


def damaged(blob: bytes, damage: str, key: str) -> bytes:
    """``blob`` (a cache file whose key is ``key``) with ``damage``, one of ``DAMAGES``."""
    if damage == "garbage":
        return b"\x00\xff" * 50
    if damage == "cut":
        return blob[: len(blob) // 2]
    if damage == "flipped":
        flipped = bytearray(blob)
        flipped[-20] ^= 0x40
        return bytes(flipped)
    if damage == "foreign":
        return cache.encode("cpython-399-0-f1", blob.split(b"\n", 3)[3])
    if damage == "not a dict":
        return cache.encode(key, marshal.dumps([1, 2, 3]))
    raise ValueError(f"no such damage: {damage}")
