"""Shared fixtures: one GL context for all tests, and helpers to find the optional tools."""

from __future__ import annotations

import shutil

import pytest


@pytest.fixture(scope="session")
def gl_context():
    """A headless moderngl context (EGL); skips with the reason when none can be made."""
    from cgpy.core.diagnostics import CgError
    from cgpy.runtime.gpu.gl import create_context

    try:
        ctx = create_context()
    except CgError as e:
        pytest.skip(f"no headless OpenGL context (moderngl EGL): {e.render()}")
    yield ctx


def require_tool(name: str) -> str:
    path = shutil.which(name)
    if path is None:
        pytest.skip(f"{name} is not installed (CI installs it; see .ci/run)")
    return path
