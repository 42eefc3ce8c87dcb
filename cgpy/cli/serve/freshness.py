"""Whether a compile server's code is still the code on disk: the files whose change makes a
server stale, their signatures, and the first that changed.  The server records them once it
has warmed; a worker checks them before each compile (~0.3 ms over ~215 files on the 2-core
VM), so a server never answers with old code."""

from __future__ import annotations

import os

from cgpy.cli.serve import key


def package_files() -> list[str]:
    """The files whose change makes a server stale: every file of the cgpy package (its
    modules, loaded or not, and its data) and the grammar.  Not the folders: their times
    change when ``__pycache__`` is made; a module added without a change to any existing one
    is not noticed."""
    from cgpy.frontend.parser import grammar_file

    found: list[str] = []
    for where, folders, files in os.walk(key.package_folder()):
        folders[:] = [f for f in folders if f != "__pycache__"]
        found.extend(os.path.join(where, f) for f in files)
    found.append(grammar_file())
    return found


def signature(paths: list[str]) -> list[tuple[int, int] | None]:
    """(mtime_ns, size) of each path; None for one that is missing."""
    out: list[tuple[int, int] | None] = []
    for path in paths:
        try:
            st = os.stat(path)
        except OSError:
            out.append(None)
            continue
        out.append((st.st_mtime_ns, st.st_size))
    return out


def first_change(paths: list[str], recorded: list[tuple[int, int] | None]) -> str | None:
    """The first of ``paths`` whose signature is not the recorded one, or None."""
    for path, was, now in zip(paths, recorded, signature(paths), strict=True):
        if was != now:
            return path
    return None
