"""How serious a diagnostic is.

A module of its own so that ``core/diagnostics.py`` can name severities without loading the
registry of codes (``core/codes.py``, several hundred entries with their examples): a compile
that reports nothing never reads the registry.
"""

from __future__ import annotations

from enum import Enum


class Severity(Enum):
    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"
