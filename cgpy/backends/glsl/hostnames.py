"""Host names: a target whose host binds uniforms and attributes by its own names.

cgpy's own hosts read each interface leaf's GLSL name from the ``Reflection``; a host such as
RetroArch's GLSL driver or its slang (Vulkan) drivers instead looks up fixed names
(``MVPMatrix``, ``InputSize``, ``SourceSize``...).  A ``Target`` with ``names`` (a
``HostNames``) asks it, for every uniform and vertex-input leaf, where that host puts the
value: a ``HostValue`` naming the host's uniform or attribute, its GLSL type and how the leaf's
value is read from it (``float(FrameCount)``, ``SourceSize.xy``, ``transpose(MVPMatrix)``), or a
constant where the host sets nothing (the leaf's Cg default, else zero).  None keeps the
contract name (``interface``).  The writer declares the host's names, once each, and reads the
leaf through the expression; the IR is not changed.
"""

from __future__ import annotations

from cgpy.core.dataclass import dataclass
from cgpy.ir.nodes import InterfaceVar, Program

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from typing import Protocol
else:
    Protocol = object  # a protocol is a plain base class at run time


@dataclass(frozen=True)
class HostValue:
    """Where the host puts what one interface leaf reads."""

    #: the host's uniform or attribute name; None: the host sets nothing (a constant)
    name: str | None
    #: its GLSL type (``vec2``, ``int``, ``mat4``, ``sampler2D``; attributes are ``vec4``)
    type: str = ""
    #: the leaf's value as a GLSL expression of ``{}``, the host's name
    read: str = "{}"
    #: for a constant: its GLSL text; None: the leaf's Cg default, else zero
    constant: str | None = None
    #: the uniform block holding it (slang: ``Push`` or ``UBO``); None: a plain uniform
    block: str | None = None
    #: an attribute's location, where the target gives attributes locations
    location: int | None = None

    def text(self) -> str | None:
        """The GLSL expression a read of the leaf becomes (None: a constant without text)."""
        if self.name is None:
            return self.constant
        return self.read.format(self.name)


class HostNames(Protocol):
    """The names one host binds (see the module docstring)."""

    def uniform(self, leaf: InterfaceVar, program: Program) -> HostValue | None: ...

    def attribute(self, leaf: InterfaceVar, program: Program) -> HostValue | None: ...
