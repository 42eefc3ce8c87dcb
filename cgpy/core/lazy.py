"""Modules imported on first use, so that commands which never need them start quickly."""

from __future__ import annotations

import importlib
from types import ModuleType

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Any


class LazyModule(ModuleType):
    """Stands in for a module until an attribute is read, then imports it."""

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self._module: ModuleType | None = None

    def __getattr__(self, attr: str) -> Any:
        if attr.startswith("__") and attr.endswith("__"):
            raise AttributeError(attr)
        module = self._module
        if module is None:
            module = self._module = importlib.import_module(self.__name__)
        return getattr(module, attr)


numpy: Any = LazyModule("numpy")
