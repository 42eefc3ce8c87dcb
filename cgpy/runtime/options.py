"""The options a run takes, as plain data, and messages that name them.

``RenderOptions`` is what a caller decides about drawing: the backend (``auto``, ``gpu`` or
``numpy``), the NumPy backend's precision, check mode and a quality preset.  The command line
maps its flags onto it (``cgpy.cli.options.render_options``); Python callers build one.

The runtime words its messages in its own names for the settings a user gives ("uniform
lightDir: float3 takes 3 values"); a ``Worded`` message keeps its template, so that a front end
can say the same in its own words: ``cgpy run`` names its flags there ("--uniform lightDir:
..."; ``cgpy.cli.options.FLAG_NAMES``).  ``SETTING_NAMES`` are the runtime's words.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from cgpy.core.dataclass import dataclass

BACKENDS = ("auto", "gpu", "numpy")
#: the NumPy backend's driver models (``cgpy.backends.numpy.driver_models.MODEL_NAMES``), and
#: ``auto``: the GL renderer's where one is known, else llvmpipe's
GPU_MODELS = ("auto", "llvmpipe", "nvidia", "exact")
PRECISION_CHOICES = ("float32", "float64", "float16", "half")
GPU_PRECISION = "float32"

#: the runtime's names of the settings its messages mention (the keys are the templates' fields)
SETTING_NAMES: dict[str, str] = {
    "uniform": "uniform",
    "state": "state",
    "normalize": "normalize",
    "texture": "texture",
    "attribute": "attribute",
    "orbit_light": "orbit light",
    "output": "output",
    "backend": "backend",
    "precision": "precision",
    "check": "check mode",
    "quality": "quality",
    "gpu_model": "GPU model",
}


class Worded(str):
    """A message that names settings: the text in the runtime's words (``SETTING_NAMES``),
    and ``reword(names)`` for the same message in a caller's words.

    ``Worded("{uniform} {name}: unknown", name="kd")`` is ``"uniform kd: unknown"``."""

    template: str
    fields: dict[str, Any]

    def __new__(cls, template: str, **fields: Any) -> Worded:
        text = super().__new__(cls, template.format(**SETTING_NAMES, **fields))
        text.template = template
        text.fields = fields
        return text

    def __getnewargs_ex__(self) -> tuple[tuple[str], dict[str, Any]]:  # pickle, copy
        return (self.template,), self.fields

    def reword(self, names: Mapping[str, str]) -> str:
        fields = {k: reword(v, names) if isinstance(v, str) else v for k, v in self.fields.items()}
        return self.template.format(**{**SETTING_NAMES, **names}, **fields)


def reword(text: str, names: Mapping[str, str]) -> str:
    """``text`` in the words ``names`` gives, when it is a ``Worded`` message; else as it is."""
    return text.reword(names) if isinstance(text, Worded) else text


@dataclass(frozen=True)
class RenderOptions:
    """How to draw: ``backend`` ``auto`` (the GPU where an OpenGL context can be made, else the
    NumPy backend), ``gpu`` or ``numpy``; ``precision`` the NumPy backend's arithmetic (None:
    float32, as the GPU); ``check`` records NaN/Inf sources (NumPy backend); ``quality`` a
    preset of ``cgpy.runtime.quality`` (None: the lab's picture); ``gpu_model`` the driver
    whose texture filtering and colour rounding the NumPy backend copies (``GPU_MODELS``)."""

    backend: str = "auto"
    precision: str | None = None
    check: bool = False
    quality: str | None = None
    gpu_model: str = "auto"

    def conflict(self) -> Worded | None:
        """Why these options contradict each other, or None."""
        if self.backend == "gpu" and self.precision not in (None, GPU_PRECISION):
            return Worded(
                "{precision} {value} needs {backend} numpy (the GPU computes in float32)",
                value=self.precision,
            )
        if self.backend == "gpu" and self.gpu_model != "auto":
            return Worded(
                "{gpu_model} {value} needs {backend} numpy (the GPU is its own driver)",
                value=self.gpu_model,
            )
        if self.backend == "gpu" and self.check:
            return Worded(
                "{check} needs {backend} numpy (the GPU cannot say where a NaN came from)"
            )
        return None
