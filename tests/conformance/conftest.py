"""Fixtures of the cross-backend conformance tests, and their end-of-session summary.

The helper modules (``cgdiff_*``) live beside the tests; pytest puts this folder on
``sys.path`` (no ``__init__.py``, rootdir-relative imports), so the tests import them by name.
``CGPY_CONFORMANCE=long`` switches to the long hypothesis profile (20× the examples, random).
"""

from __future__ import annotations

import pytest
from cgdiff_run import LONG, SESSION, GlVertexRunner


@pytest.fixture(scope="session")
def gl_runner(gl_context):
    """Transform-feedback runner on the session's EGL context (skips without one); the
    bounds follow the driver behind it (``tests/gpu_drivers.py``)."""
    import gpu_drivers
    from cgdiff_bounds import set_driver

    set_driver(gpu_drivers.for_context(gl_context))
    runner = GlVertexRunner(gl_context)
    yield runner
    runner.fbo.release()


def pytest_terminal_summary(terminalreporter, exitstatus, config):  # noqa: ARG001
    if not SESSION:
        return
    mode = "long profile" if LONG else "CI profile"
    terminalreporter.section(f"cgpy conformance ({mode})")
    for name, stats in SESSION.items():
        terminalreporter.write_line(f"{name}: {stats.summary()}")
