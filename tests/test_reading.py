"""Reading a source file (``frontend/reading.read_source``): the whole of it, as bytes decoded
as cgc reads them, and never more than the limit, whatever the file says its size is."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from cgpy.frontend.reading import SourceTooLarge, read_source


@pytest.mark.parametrize("size", [0, 1, 4095, 4096, 65536, 65537, 300_001])
def test_a_file_is_read_whole(tmp_path: Path, size: int) -> None:
    data = bytes((i * 7 + i // 251) % 95 + 32 for i in range(size))
    path = tmp_path / "f.cg"
    path.write_bytes(data)
    assert read_source(path) == data.decode("ascii")


def test_the_limit_is_inclusive(tmp_path: Path) -> None:
    path = tmp_path / "f.cg"
    path.write_bytes(b"x" * 10)
    assert read_source(path, limit=10) == "x" * 10
    with pytest.raises(SourceTooLarge):
        read_source(path, limit=9)


def test_a_file_that_says_no_size_is_read_to_its_end() -> None:
    status = Path("/proc/self/status")
    if not status.is_file() or os.stat(status).st_size != 0:
        pytest.skip("no /proc/self/status of size 0 here (a Linux procfs)")
    text = read_source(status)
    assert text.startswith("Name:") and "\nPid:" in text and len(text) > 200


def test_a_device_is_cut_at_the_limit() -> None:
    if not os.path.exists("/dev/zero"):
        pytest.skip("no /dev/zero here")
    with pytest.raises(SourceTooLarge):
        read_source("/dev/zero", limit=200_000)


def test_a_folder_and_a_missing_file_are_os_errors(tmp_path: Path) -> None:
    with pytest.raises(IsADirectoryError if os.name == "posix" else OSError):
        read_source(tmp_path)
    with pytest.raises(FileNotFoundError):
        read_source(tmp_path / "missing.cg")
    with pytest.raises(ValueError):
        read_source(str(tmp_path / "nul\0.cg"))


def test_utf8_latin1_and_the_byte_order_mark(tmp_path: Path) -> None:
    path = tmp_path / "f.cg"
    path.write_bytes(b"\xef\xbb\xbfcaf\xc3\xa9")
    assert read_source(path) == "caf\u00e9"
    path.write_bytes(b"caf\xe9")
    assert read_source(path) == "caf\u00e9"
