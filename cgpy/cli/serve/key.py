"""Which compile server may answer this process, and where its socket lives.

A server answers only a client of the same installation in the same settings: the key is the
interpreter (path, version, flags, import path), cgpy's package folder and version, and the
environment variables read while cgpy's modules are imported or warmed (``CGPY_*`` but the
per-request ones, ``PYTHON*``, the locale's, the cache and runtime folders).  Variables read
while a command runs (``CGPY_DEBUG``, ``COLUMNS``) need no key: the worker runs with the
client's whole environment.  The socket's name carries a checksum of the key (its bytes as one
integer modulo the prime 2^61 - 1: one big-integer operation); the client sends the whole
text and the server compares it, so a collision is refused, not served.

This module is on the client's path: it imports only what the interpreter has already loaded
(``os``, ``sys``; not even ``zlib``, an extension module of ~0.4 ms here), so that a
``cgpy compile`` answered by a server costs little more than the interpreter's start.
"""

from __future__ import annotations

import os
import sys

TYPE_CHECKING = False  # typing's, without importing typing (mypy reads this name as it)
if TYPE_CHECKING:
    from collections.abc import Mapping

#: the version of the request and reply format (a server of another one refuses the request)
PROTOCOL = 2
#: per-request variables: the worker gets them with the client's environment
_NOT_KEYED = frozenset({"CGPY_DEBUG", "CGPY_NO_SERVER", "CGPY_SERVER", "CGPY_SERVER_WAIT"})
_KEYED_PREFIXES = ("CGPY_", "PYTHON", "LC_")
#: the checksum's modulus, a Mersenne prime
_PRIME = (1 << 61) - 1
_KEYED_NAMES = frozenset({"LANG", "LANGUAGE", "HOME", "XDG_CACHE_HOME", "XDG_RUNTIME_DIR"})


def package_folder() -> str:
    """The folder of the ``cgpy`` package this process imported."""
    return os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def key_text(environ: Mapping[str, str] | None = None) -> str:
    """The installation and settings a server must share with its client, as one text."""
    from cgpy import __version__

    env = os.environ if environ is None else environ
    settings = sorted(
        f"{name}={value}"
        for name, value in env.items()
        if (name.startswith(_KEYED_PREFIXES) or name in _KEYED_NAMES) and name not in _NOT_KEYED
    )
    parts = [
        f"cgpy-server {PROTOCOL}",
        sys.executable,
        sys.version,
        repr(tuple(sys.flags)),
        *sys.path[1:],  # [0] is the script's folder (or the current one for -m / -c)
        package_folder(),
        __version__,
        *settings,
    ]
    return "\0".join(parts)


def runtime_folder(environ: Mapping[str, str] | None = None) -> str | None:
    """The folder of this user's servers: ``CGPY_RUNTIME_DIR``, else ``$XDG_RUNTIME_DIR/cgpy``,
    else ``run`` in cgpy's cache folder; None where none is set."""
    env = os.environ if environ is None else environ
    explicit = env.get("CGPY_RUNTIME_DIR")
    if explicit:
        return explicit
    xdg = env.get("XDG_RUNTIME_DIR")
    if xdg:
        return os.path.join(xdg, "cgpy")
    from cgpy.core import cache

    folder = cache.folder()
    return os.path.join(folder, "run") if folder else None


def name(key: str) -> str:
    """The file name (without suffix) of the server for ``key``."""
    number = int.from_bytes(key.encode("utf-8", "surrogatepass"), "little")
    return f"compile-{number % _PRIME:016x}"


def socket_file(folder: str, key: str) -> str:
    """The socket of the server for ``key`` in ``folder`` (the client's, ``cgpy server``'s and
    the server's own: one name)."""
    return os.path.join(folder, name(key) + ".sock")


def folder_refusal(folder: str) -> str | None:
    """Why ``folder`` must not hold a server's socket (not this user's, open to others, not a
    folder), or None where it is safe."""
    try:
        st = os.stat(folder)
    except OSError as e:
        return f"{folder}: {e.strerror}"
    if (st.st_mode & 0o170000) != 0o040000:
        return f"{folder} is not a folder"
    if st.st_uid != os.getuid():
        return f"{folder} belongs to another user (uid {st.st_uid})"
    if st.st_mode & 0o077:
        return f"{folder} is open to other users (mode {st.st_mode & 0o777:o}; 700 is required)"
    return None
