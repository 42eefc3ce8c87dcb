"""What the GLSL backend tells the host about the text it wrote: a ``Reflection``.

``emit(program, target)`` returns the GLSL text and, for every leaf of the program's interface
(``ir.InterfaceVar``), a ``Slot``: the name the leaf has in that text, its attribute / fragment
output / varying location where the target declares one, and the descriptor set and binding of
uniform blocks and samplers where the target has them (Vulkan).  The IR itself holds nothing of
the backend's; hosts (the GPU runner, the cgc oracle, ``cgpy inspect``) read names from here.
"""

from __future__ import annotations

from collections import namedtuple
from collections.abc import Iterator

from cgpy.backends.glsl.hostnames import HostValue
from cgpy.core.dataclass import dataclass, field
from cgpy.ir.nodes import InterfaceVar

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import NamedTuple


@dataclass(frozen=True)
class Slot:
    """Where one interface leaf lives in the emitted GLSL."""

    #: the uniform / attribute / varying / output name (``gl_Position``, ``cg_TEXCOORD0``, ...)
    glsl_name: str
    #: attribute, varying or fragment-output location (None where GLSL has none)
    location: int | None = None
    #: descriptor set and binding of the sampler, or of the uniform block holding the leaf
    set: int | None = None
    binding: int | None = None
    #: the uniform block holding the leaf as a member (Vulkan), else None
    block: str | None = None


@dataclass
class Reflection:
    """The slots of one emitted program, keyed by the IR's interface leaves (by identity)."""

    #: the target's name (``glsl``, ``glsl-es``, ...)
    target: str
    slots: dict[InterfaceVar, Slot] = field(default_factory=dict)
    #: a target with host names (``hostnames``): the host's uniforms and samplers the text
    #: reads, by name, in order
    host: dict[str, HostValue] = field(default_factory=dict)

    def __contains__(self, var: InterfaceVar) -> bool:
        return var in self.slots

    def __iter__(self) -> Iterator[InterfaceVar]:
        return iter(self.slots)

    def slot(self, var: InterfaceVar) -> Slot | None:
        return self.slots.get(var)

    def name(self, var: InterfaceVar) -> str:
        """The leaf's GLSL name, or its Cg name where the backend gave it none."""
        s = self.slots.get(var)
        return s.glsl_name if s is not None and s.glsl_name else var.cg_name

    def location(self, var: InterfaceVar) -> int | None:
        s = self.slots.get(var)
        return s.location if s is not None else None

    def by_cg_name(self) -> dict[str, Slot]:
        """``{cg_name: slot}`` (an output and an input of one name: the later leaf wins)."""
        return {v.cg_name: s for v, s in self.slots.items()}


if TYPE_CHECKING:

    class GlslOutput(NamedTuple):
        """``emit``'s result: the GLSL text and its reflection (unpacks as ``text, reflection``)."""

        text: str
        reflection: Reflection

else:  # the same named tuple without typing (whose NamedTuple compiles each annotation)
    GlslOutput = namedtuple("GlslOutput", ["text", "reflection"])
    GlslOutput.__doc__ = (
        "``emit``'s result: the GLSL text and its reflection (unpacks as ``text, reflection``)."
    )
