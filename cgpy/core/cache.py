"""cgpy's on-disk cache: where it lives, and blobs that are checked before they are trusted.

Things a process would otherwise build at start-up (the parser's tables, the methods of the
syntax tree's and the IR's dataclasses) are kept in ``$CGPY_CACHE_DIR``, else
``$XDG_CACHE_HOME/cgpy``, else ``~/.cache/cgpy``.  A blob holds its key and a SHA-256 of its
payload, so a file for another key (another Python, an older cgpy), cut short or damaged is
noticed and ignored; the caller then builds what it needs and writes the blob again.  Where the
folder cannot be made or written (a read-only home, a sandbox) nothing is written, and every
process builds in memory: a cache never decides whether cgpy works, only how fast it starts.

Paths are strings here (``folder()``; ``read`` and ``write`` take any path): ``pathlib`` imports
``urllib.parse`` and ``ipaddress``, ~3.5 ms of a ``cgpy compile`` process on the 2-core VM that
uses no ``Path``.  ``cache_dir()`` gives the same folder as a ``Path``, for callers that want one.
"""

from __future__ import annotations

import os

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from pathlib import Path
    from typing import Any

MAGIC = b"cgpy-cache\n"


def _sha256_type() -> Any:
    """SHA-256 from CPython's built-in module where it has one: ``hashlib`` would load OpenSSL
    first (3 ms of CPU and 10-20 ms of wall time on the 2-core VM, in every process), for the
    same digest."""
    try:
        from _sha2 import sha256  # type: ignore[import-not-found]  # CPython 3.12+
    except ImportError:
        try:
            from _sha256 import sha256  # type: ignore[import-not-found]  # CPython 3.11
        except ImportError:
            from hashlib import sha256
    return sha256


sha256 = _sha256_type()


def folder() -> str | None:
    """The folder for cached data (as a string), or None if no candidate is set."""
    explicit = os.environ.get("CGPY_CACHE_DIR")
    if explicit:
        return explicit
    xdg = os.environ.get("XDG_CACHE_HOME")
    if xdg:
        return os.path.join(xdg, "cgpy")
    home = os.environ.get("HOME")
    return os.path.join(home, ".cache", "cgpy") if home else None


def cache_dir() -> Path | None:
    """``folder()`` as a ``Path``."""
    found = folder()
    if found is None:
        return None
    from pathlib import Path

    return Path(found)


def encode(key: str, payload: bytes) -> bytes:
    header = f"{key}\n{sha256(payload).hexdigest()}\n".encode()
    return MAGIC + header + payload


def decode(key: str, blob: bytes) -> bytes | None:
    """The payload of ``blob`` if it is a whole, undamaged blob for ``key``; else None."""
    if not blob.startswith(MAGIC):
        return None
    parts = blob[len(MAGIC) :].split(b"\n", 2)
    if len(parts) != 3 or parts[0] != key.encode():
        return None
    payload = parts[2]
    if sha256(payload).hexdigest().encode() != parts[1]:
        return None
    return payload


def read(path: str | os.PathLike[str] | None, key: str) -> bytes | None:
    """The payload cached at ``path`` for ``key``, or None (no file, unreadable, stale, damaged)."""
    if path is None:
        return None
    try:
        with open(path, "rb") as f:
            blob = f.read()
    except OSError:
        return None
    return decode(key, blob)


def read_dict(path: str | os.PathLike[str] | None, key: str) -> dict[Any, Any]:
    """The dict marshalled at ``path`` for ``key``, or an empty one (no file, stale, damaged, or
    not a marshalled dict): what the caller finds inside it is the caller's to check."""
    import marshal

    payload = read(path, key)
    if payload is None:
        return {}
    try:
        data = marshal.loads(payload)
    except (ValueError, EOFError, TypeError):
        return {}
    return data if isinstance(data, dict) else {}


def write(path: str | os.PathLike[str] | None, key: str, payload: bytes) -> bool:
    """Store ``payload`` for ``key`` at ``path``; False where that cannot be done.

    The blob goes to a temporary file beside ``path`` and is moved into place, so a reader in
    another process sees the old blob or the new one, never half of one."""
    if path is None:
        return False
    import tempfile

    tmp = None
    try:
        parent, name = os.path.split(os.fspath(path))
        if parent:
            os.makedirs(parent, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=parent or ".")
        with os.fdopen(fd, "wb") as f:
            f.write(encode(key, payload))
        os.replace(tmp, path)
    except OSError:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass
        return False
    return True
