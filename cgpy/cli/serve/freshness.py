"""Whether a compile server's code is still the code on disk.

A server records a ``Snapshot`` once it has warmed; a worker asks it for ``first_change``
before each compile, so a server never answers with old code.  It covers:

* every file of the cgpy package (its modules, loaded or not, and its data) and the grammar:
  each file's (mtime, ctime, inode, size), so an edit, a replacement (``git checkout``, ``pip
  install``: new inodes) or a copy that kept the old time (``cp -p``, ``tar``: a new ctime)
  is seen, and a removed file is;
* the package's folders: the names in each (not ``__pycache__``, hidden names or ``~``
  backups, which editors and the import system make), so a module or folder *added* without
  a change to an existing file is seen.  Not the folders' times alone: they change when
  ``__pycache__`` is made.  Listing 26 folders costs ~0.15 ms, so each folder's mtime is a
  shortcut: an unchanged mtime means unchanged names, and only a folder whose mtime moved is
  listed again (one whose mtime was recent at the recording, within the clock's granularity
  of a change that could still follow unseen, is listed each time);
* the other code the server has loaded: every module outside the package and the standard
  library (Lark where the parse tables were built, or anything a ``.pth`` imported), and the
  interpreter's executable, so an upgrade of a dependency it holds in memory makes it stale.
  A warm compile loads neither Lark (the tables come from cgpy's cache), NumPy (lazy, not on
  the GLSL path) nor pcpp (replaced by ``frontend/cpp``); a module a worker imports later
  comes from disk, fresh.

The check stats ~245 paths: ~0.3 ms on the 2-core VM.
"""

from __future__ import annotations

import os
import sys
import time

from cgpy.cli.serve import key

#: a folder modified less than this long before the recording is listed at every check: a
#: change within the same tick of the file system's clock would leave its mtime as it was
_RECENT_NS = 2_000_000_000

Stamp = tuple[int, int, int, int]


def package_code() -> tuple[list[str], list[str]]:
    """Every file of the cgpy package (its modules, loaded or not, and its data) and the
    grammar; and the package's folder and every folder under it, but ``__pycache__``."""
    from cgpy.frontend.parser import grammar_file

    files: list[str] = []
    folders: list[str] = []
    for where, subfolders, names in os.walk(key.package_folder()):
        subfolders[:] = sorted(f for f in subfolders if f != "__pycache__")
        folders.append(where)
        files.extend(os.path.join(where, n) for n in sorted(names))
    files.append(grammar_file())
    return files, folders


def loaded_files() -> list[str]:
    """The files of the modules this process has loaded from outside the cgpy package and the
    standard library (site-packages, other ``sys.path`` entries), and the interpreter."""
    import sysconfig

    paths = sysconfig.get_paths()
    std = tuple(os.path.join(paths[k], "") for k in ("stdlib", "platstdlib"))
    sites = tuple(os.path.join(paths[k], "") for k in ("purelib", "platlib"))
    ours = os.path.join(key.package_folder(), "")
    found = {os.path.realpath(sys.executable)}
    for module in list(sys.modules.values()):
        path = getattr(module, "__file__", None)
        if not isinstance(path, str):
            continue
        path = os.path.abspath(path)
        if path.startswith(ours) or (path.startswith(std) and not path.startswith(sites)):
            continue
        found.add(path)
    return sorted(found)


def stamp(path: str) -> Stamp | None:
    """(mtime_ns, ctime_ns, inode, size) of ``path``; None where it is missing."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_mtime_ns, st.st_ctime_ns, st.st_ino, st.st_size)


def names(folder: str) -> frozenset[str] | None:
    """The names in ``folder`` that could be code or data (not ``__pycache__``, hidden names
    or ``~`` backups); None where it cannot be listed."""
    try:
        listed = os.listdir(folder)
    except OSError:
        return None
    return frozenset(
        n for n in listed if n != "__pycache__" and not n.startswith(".") and not n.endswith("~")
    )


def _folder_time(folder: str) -> int | None:
    try:
        return os.stat(folder).st_mtime_ns
    except OSError:
        return None


class Snapshot:
    """The server's code as it was when it was recorded: files, folders, loaded modules."""

    def __init__(self, files: list[str], folders: list[str]) -> None:
        now = time.time_ns()
        self.folders = folders
        # the time before the names: a change between the two moves the time, and is listed
        self.folder_times: list[int | None] = []
        for folder in folders:
            mtime = _folder_time(folder)
            recent = mtime is None or now - mtime < _RECENT_NS
            self.folder_times.append(None if recent else mtime)
        self.listings = [names(folder) for folder in folders]
        self.files = files
        self.stamps = [stamp(path) for path in files]

    @classmethod
    def record(cls) -> Snapshot:
        """This process's code: the package's files and folders, the other loaded modules."""
        files, folders = package_code()
        return cls(files + loaded_files(), folders)

    def first_change(self) -> str | None:
        """The first file or folder that is not as recorded, or None."""
        stat = os.stat  # the loops inlined: ~250 paths each request
        for path, was in zip(self.files, self.stamps, strict=True):
            try:
                st = stat(path)
            except OSError:
                if was is not None:
                    return path
                continue
            if (st.st_mtime_ns, st.st_ctime_ns, st.st_ino, st.st_size) != was:
                return path
        for folder, mtime, listing in zip(
            self.folders, self.folder_times, self.listings, strict=True
        ):
            if mtime is not None:
                try:
                    if stat(folder).st_mtime_ns == mtime:
                        continue  # the same time: the same names
                except OSError:
                    return folder
            if names(folder) != listing:
                return folder
        return None
