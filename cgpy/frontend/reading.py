"""Reading Cg source files as cgc does: bytes are bytes, whatever the encoding.

A file is UTF-8 when it decodes as UTF-8, and otherwise Latin-1 (every byte one character, so a
byte outside comments and strings is then an unexpected character, as in cgc).  A leading UTF-8
byte-order mark is dropped (cgc accepts it), and the preprocessor takes CRLF and CR line ends
as LF (``unix_newlines``).  A file is read with a size cap, so that a device
(``/dev/zero`` through a ``.cg`` link) or a huge file ends in an error, not in a full memory.
"""

from __future__ import annotations

import os

from cgpy.frontend.limits import MAX_SOURCE_BYTES

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time

if TYPE_CHECKING:
    from pathlib import Path


class SourceTooLarge(OSError):
    """The file has more than ``MAX_SOURCE_BYTES`` bytes."""


def decode(data: bytes) -> str:
    """UTF-8 when it is valid UTF-8, else Latin-1; without a leading byte-order mark."""
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("latin-1")


def unix_newlines(text: str) -> str:
    """CRLF and lone CR line ends as LF: the preprocessor and the origin map count lines by LF."""
    if "\r" not in text:
        return text
    return text.replace("\r\n", "\n").replace("\r", "\n")


def strip_bom(text: str) -> str:
    return text[1:] if text.startswith("\ufeff") else text


def read_source(path: str | Path, limit: int = MAX_SOURCE_BYTES) -> str:
    """The decoded text of ``path``; ``SourceTooLarge`` past ``limit`` bytes (read no further).

    Read with ``os.read`` of the size the file says it has, and on to its end or the limit (a
    device or a pipe says 0): ``open(path, "rb").read(limit + 1)`` made a buffer of the limit's
    4 MB for every file, 35 us of the 40 us it took to read a small include."""
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_BINARY", 0))
    try:
        chunks: list[bytes] = []
        total = 0
        want = min(os.fstat(fd).st_size, limit) + 1  # a regular file: all of it, then its end
        while total <= limit:
            chunk = os.read(fd, min(want, limit + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
            want = 1 << 16  # a file that grows, a device, a pipe: read on in blocks
        data = b"".join(chunks)
    finally:
        os.close(fd)
    if len(data) > limit:
        raise SourceTooLarge(f"more than {limit} bytes")
    return decode(data)
