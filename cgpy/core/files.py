"""Writing output files atomically, with the mode a plain ``open()`` would give them.

Every file cgpy writes (GLSL, PNG, GIF, CSV, charts) goes to a temporary file beside the target
and is moved into place with ``os.replace``, so a failure leaves any earlier file untouched.
The temporary file is created as ``tempfile.mkstemp`` creates one (a random name, exclusive,
mode 0600, not following a link) without importing ``tempfile``, which imports ``shutil``,
``random`` and the compression modules: ~7 ms of a ``cgpy compile`` process on the 2-core VM.
The file then gets 0666 minus the umask (or the mode of the file it replaces, as
``open(path, "w")`` keeps it), so a PNG written into a shared folder is readable there.  Every
OS error is an E3004 diagnostic naming the path.  Paths are read as ``pathlib`` reads them
(``_split``) without importing it on a write that succeeds: ``pathlib`` imports ``urllib.parse``
and ``ipaddress`` (~3.5 ms of a ``cgpy compile -o`` process on the 2-core VM).
"""

from __future__ import annotations

import errno
import os
import stat
from collections.abc import Callable

from cgpy.core.diagnostics import CgError, error

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from pathlib import Path
    from typing import IO

#: how the temporary file is opened: created here or not at all, never through a link
_TEMP_FLAGS = (
    os.O_RDWR | os.O_CREAT | os.O_EXCL
    | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_BINARY", 0)
)  # fmt: skip
#: names tried before giving up (each has 48 random bits: a clash means something is wrong)
_TEMP_TRIES = 100


def make_temp(directory: str | Path, prefix: str, suffix: str) -> tuple[int, str]:
    """A new file in ``directory``, mode 0600, under an unused random name: its descriptor and
    path.  Raises ``OSError`` (``FileExistsError`` if every name tried was taken)."""
    for _ in range(_TEMP_TRIES):
        name = os.path.join(directory, f"{prefix}{os.urandom(6).hex()}{suffix}")
        try:
            return os.open(name, _TEMP_FLAGS, 0o600), name
        except FileExistsError:
            continue
    raise FileExistsError(errno.EEXIST, "no unused temporary file name", str(directory))


def current_umask() -> int:
    """The process's umask (read by setting it and putting it back)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _split(path: str | Path) -> tuple[str, str, str]:
    """``path`` as ``pathlib`` reads it: the path itself (no empty or ``.`` parts, no trailing
    separator), its parent (``.`` for a bare name) and its name, as strings."""
    text = os.fspath(path)
    if os.sep != "/" or os.altsep:  # Windows' drives and separators: pathlib's own reading
        from pathlib import Path

        p = Path(text)
        return str(p), str(p.parent), p.name
    root = ""
    if text.startswith("/"):  # POSIX keeps exactly two leading slashes, and folds three or more
        root = "//" if text.startswith("//") and not text.startswith("///") else "/"
    parts = [part for part in text.split("/") if part and part != "."]
    if not parts:
        return root or ".", root or ".", ""
    parent = root + "/".join(parts[:-1])
    return root + "/".join(parts), parent or ".", parts[-1]


def _mode_for(target: str) -> int:
    try:
        st = os.stat(target)
    except OSError:
        return 0o666 & ~current_umask()
    if stat.S_ISREG(st.st_mode):
        return stat.S_IMODE(st.st_mode)
    return 0o666 & ~current_umask()


def write_error(path: str | Path, e: OSError) -> CgError:
    """An E3004 for ``e`` raised while writing ``path``, in words a user can act on."""
    from pathlib import Path  # a failed write only

    target = Path(path)
    if e.errno == errno.EISDIR or target.is_dir():
        reason = "it is a directory"
    elif e.errno == errno.ENOTDIR or isinstance(e, (FileExistsError, NotADirectoryError)):
        parent = next((p for p in target.parents if p.exists() and not p.is_dir()), None)
        reason = f"'{parent}' is not a directory" if parent else "a parent is not a directory"
    elif e.errno == errno.ENOENT and not target.parent.is_dir():
        reason = f"directory '{target.parent}' does not exist"
    elif e.errno in (errno.ENOENT, errno.EACCES, errno.EPERM, errno.EROFS):
        reason = f"no new file can be made in '{target.parent}' ({e.strerror or e})"
    else:
        reason = e.strerror or str(e)
    return error("E3004", f"cannot write '{path}': {reason}")


def atomic_write(
    path: str | Path, write: Callable[[IO[bytes]], object], *, make_parents: bool = False
) -> None:
    """Call ``write`` on a temporary file beside ``path``, then move it into place.

    ``make_parents`` creates missing parent directories (``cgpy compile -o out/x.glsl``).
    Raises CgError E3004 for any OS error; the target is untouched then.
    """
    target, directory, name = _split(path)
    if os.path.isdir(target):
        raise error("E3004", f"cannot write '{path}': it is a directory")
    try:
        if make_parents:
            os.makedirs(directory, exist_ok=True)
        elif not os.path.isdir(directory):
            raise FileNotFoundError(errno.ENOENT, "no such directory", directory)
        mode = _mode_for(target)
        fd, tmp = make_temp(directory, f".{name}.", ".tmp")
    except OSError as e:
        raise write_error(path, e) from None
    try:
        with os.fdopen(fd, "wb") as f:
            os.fchmod(f.fileno(), mode)
            write(f)
        os.replace(tmp, target)
    except BaseException as e:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        if isinstance(e, OSError):
            raise write_error(path, e) from None
        raise


def write_file(path: str | Path, data: str | bytes, *, make_parents: bool = False) -> None:
    """Write ``data`` (text is UTF-8) to ``path`` atomically; see ``atomic_write``."""
    raw = data.encode() if isinstance(data, str) else data
    atomic_write(path, lambda f: f.write(raw), make_parents=make_parents)


def write_atomically(path: str | Path, data: str | bytes) -> None:
    """``write_file`` creating missing parent directories (``cgpy compile -o out/x.glsl``)."""
    write_file(path, data, make_parents=True)
