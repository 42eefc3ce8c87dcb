"""The page itself: the packaged template filled with a document (``cgpy.formats.html
.document``), one HTML file with its style, script and data inline, nothing fetched."""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path
from typing import Any

from cgpy.core.diagnostics import error

_PACKAGE = "cgpy.formats.html"
#: the page's script for each kind of document: a lab scene, a RetroArch chain
SCRIPTS = {"scene": "page.js", "chain": "chain.js"}


def _asset(name: str) -> str:
    return resources.files(_PACKAGE).joinpath(name).read_text(encoding="utf-8")


def _script_safe(text: str) -> str:
    """Text that cannot end the <script> or <style> element it is placed in."""
    return text.replace("</", "<\\/")


def render_page(document: dict[str, Any]) -> str:
    """The HTML text of the page for ``document``."""
    data = json.dumps(document, separators=(",", ":"), allow_nan=False)
    page = _asset("template.html")
    title = str(document.get("title", "cgpy scene"))
    escaped = title.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    # the title first: nothing inserted after it is searched for placeholders again
    page = page.replace("CGPY_TITLE", escaped)
    for key, value in (
        ("/*CGPY_STYLE*/", _script_safe(_asset("page.css"))),
        ("/*CGPY_SCRIPT*/", _script_safe(_asset(SCRIPTS[str(document.get("kind", "scene"))]))),
        ("/*CGPY_DATA*/", _script_safe(data)),
    ):
        page = page.replace(key, value)
    return page


def write_page(path: str | Path, document: dict[str, Any]) -> int:
    """Write the page to ``path``; returns its size in bytes.  CgError (E3051) where the
    file cannot be written."""
    text = render_page(document).encode("utf-8")
    try:
        Path(path).write_bytes(text)
    except OSError as e:
        raise error("E3051", f"cannot write the page '{path}': {e.strerror or e}") from None
    return len(text)
