"""Writing output files atomically, with the mode a plain ``open()`` would give them.

Every file cgpy writes (GLSL, PNG, GIF, CSV, charts) goes to a temporary file beside the target
and is moved into place with ``os.replace``, so a failure leaves any earlier file untouched.
``mkstemp`` creates its file mode 0600; the file gets 0666 minus the umask instead (or the mode
of the file it replaces, as ``open(path, "w")`` keeps it), so a PNG written into a shared folder
is readable there.  Every OS error is an E3004 diagnostic naming the path.
"""

from __future__ import annotations

import errno
import os
import stat
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import IO

from cgpy.core.diagnostics import CgError, error


def current_umask() -> int:
    """The process's umask (read by setting it and putting it back)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _mode_for(target: Path) -> int:
    try:
        st = target.stat()
    except OSError:
        return 0o666 & ~current_umask()
    if stat.S_ISREG(st.st_mode):
        return stat.S_IMODE(st.st_mode)
    return 0o666 & ~current_umask()


def write_error(path: str | Path, e: OSError) -> CgError:
    """An E3004 for ``e`` raised while writing ``path``, in words a user can act on."""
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
    target = Path(path)
    directory = target.parent if str(target.parent) else Path(".")
    if target.is_dir():
        raise error("E3004", f"cannot write '{path}': it is a directory")
    try:
        if make_parents:
            directory.mkdir(parents=True, exist_ok=True)
        elif not directory.is_dir():
            raise FileNotFoundError(errno.ENOENT, "no such directory", str(directory))
        mode = _mode_for(target)
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=directory)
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
