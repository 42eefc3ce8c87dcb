"""Headless Chromium for the web-export tests: Debian's ``chromium`` driven through
Playwright's Python API, WebGL2 on SwiftShader (ANGLE's CPU Vulkan), no browser download.

``open_browser`` skips the test with the reason where chromium or playwright is missing
(.ci/install installs both); ``open_page`` loads an exported page and waits until it has
drawn (``window.cgpyPage.ready``).
"""

from __future__ import annotations

import atexit
import base64
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import pytest

#: WebGL2 on the CPU: ANGLE on SwiftShader, allowed although it is "unsafe" for the web
CHROMIUM_ARGS = [
    "--headless=new",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--ignore-gpu-blocklist",
    "--no-sandbox",  # CI runs as root
    "--disable-dev-shm-usage",
]


def chromium_path() -> str:
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path is not None:
            return path
    pytest.skip("Debian's chromium is not installed (CI installs it: see .ci/install)")


_driver: Any = None


def _playwright() -> Any:
    """The process's one Playwright driver (the sync API allows one at a time), started on
    first use and stopped at exit."""
    global _driver
    if _driver is None:
        try:
            from playwright.sync_api import sync_playwright
        except ImportError:
            pytest.skip("the playwright package is not installed (CI installs it: .ci/install)")
        _driver = sync_playwright().start()
        atexit.register(_driver.stop)
    return _driver


@contextmanager
def open_browser(extra_args: tuple[str, ...] = ()) -> Iterator[Any]:
    """A headless Chromium (``extra_args`` on top of ``CHROMIUM_ARGS``), closed afterwards."""
    executable = chromium_path()
    browser = _playwright().chromium.launch(
        executable_path=executable, args=[*CHROMIUM_ARGS, *extra_args], headless=True
    )
    try:
        yield browser
    finally:
        browser.close()


def open_page(browser: Any, html: Path, query: str = "", init_script: str | None = None) -> Any:
    """A new tab at ``html`` (``?embed`` and the like in ``query``), drawn and ready; the
    page's console errors are in ``page.cgpy_errors``."""
    page = browser.new_page(viewport={"width": 1280, "height": 900}, device_scale_factor=1)
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.cgpy_errors = errors
    if init_script:
        page.add_init_script(init_script)
    page.goto(html.resolve().as_uri() + query)
    page.wait_for_function("window.cgpyPage && window.cgpyPage.ready")
    page.evaluate("window.cgpyPage.ready")
    return page


def canvas_pixels(page: Any) -> np.ndarray:
    """The canvas as (h, w, 4) uint8 RGBA, bottom row first (as cgpy's renderers return)."""
    w, h = page.evaluate("window.cgpyPage.doc.size")
    raw = base64.b64decode(page.evaluate("window.cgpyPage.pixels()"))
    return np.frombuffer(raw, dtype=np.uint8).reshape(h, w, 4)
