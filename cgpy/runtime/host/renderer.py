"""One scene renderer for both runners: a scene made ready once, then frames on demand.

``SceneRenderer`` holds what the GPU's and the CPU's renderers share: the scene, the program
pair, the mesh, the attribute routing (NVIDIA's aliasing, with the scene's ``attributes`` on
top: ``parse_routing``), the frames and their parameter bindings, and the warnings of the first
frame.  A subclass names its runner (``make_runner``): ``cgpy.runtime.gpu.gl.GPUSceneRenderer``
draws with ``GLRunner``, ``cgpy.runtime.cpu.runner.CPUSceneRenderer`` with ``CPURunner``.  Both
runners offer ``set_mesh(mesh, routing)``, ``render(bindings, clear)`` (h, w, 4 uint8 RGBA,
bottom row first), ``render_result(bindings, clear)`` (a ``RenderResult``) and ``release()``;
the GPU's also ``render_pixels(bindings, clear)`` (``Pixels``: the read-back's bytes).

``SceneBackend`` is the protocol every renderer keeps, supersampled ones included
(``cgpy.runtime.refine``).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from typing import TYPE_CHECKING, Any, Protocol

from cgpy.core.dataclass import dataclass
from cgpy.core.diagnostics import Diagnostic, Severity, error
from cgpy.ir.binding import ATTRIBUTE_ALIASES, attribute_location, canonical
from cgpy.runtime.assets.images import Pixels
from cgpy.runtime.assets.meshes import MESH_ATTRIBUTES, load_mesh
from cgpy.runtime.host.animation import scene_frames
from cgpy.runtime.host.params import scene_bindings
from cgpy.runtime.options import Worded

if TYPE_CHECKING:
    import numpy as np

    from cgpy.runtime.assets.meshes import Mesh
    from cgpy.runtime.host.animation import Frame
    from cgpy.runtime.host.params import Bindings, HostProgram
    from cgpy.runtime.host.render_state import RenderState
    from cgpy.runtime.host.scene import Scene
    from cgpy.runtime.nonfinite import NonFiniteReport

#: which mesh attribute feeds which generic attribute unless the scene's ``attributes`` say
#: otherwise
DEFAULT_ROUTING: dict[str, str] = {
    "POSITION": "position",
    "NORMAL": "normal",
    "COLOR0": "color",
    "TEXCOORD0": "texcoord",
    "TANGENT": "tangent",
    "BINORMAL": "bitangent",
}

#: what an attribute the mesh does not supply reads: OpenGL's current values (the lab's
#: fixed-function arrays alias them: colour (1,1,1,1), normal (0,0,1)), else (0,0,0,1)
CURRENT_VALUES: dict[int, tuple[float, float, float, float]] = {
    ATTRIBUTE_ALIASES["COLOR0"]: (1.0, 1.0, 1.0, 1.0),
    ATTRIBUTE_ALIASES["NORMAL"]: (0.0, 0.0, 1.0, 1.0),
}
DEFAULT_ATTRIBUTE = (0.0, 0.0, 0.0, 1.0)


def parse_routing(specs: Mapping[str, str]) -> dict[int, str]:
    """``{"TEXCOORD1": "tangent"}`` on top of ``DEFAULT_ROUTING``, keyed by attribute location."""
    routing: dict[int, str] = {}
    for semantic, attr in {**DEFAULT_ROUTING, **dict(specs)}.items():
        loc = attribute_location(canonical(semantic))
        if loc is None:
            raise error(
                "E3027",
                Worded(
                    "{attribute} {semantic}={attr}: '{semantic}' is no vertex attribute semantic "
                    "(POSITION, NORMAL, COLOR0, TEXCOORD0-7, TANGENT, BINORMAL, ATTR0-15, ...)",
                    semantic=semantic,
                    attr=attr,
                ),
            )
        if attr not in MESH_ATTRIBUTES:
            raise error(
                "E3027",
                Worded(
                    "{attribute} {semantic}={attr}: no mesh attribute '{attr}' (one of {known})",
                    semantic=semantic,
                    attr=attr,
                    known=", ".join(MESH_ATTRIBUTES),
                ),
            )
        routing[loc] = attr
    return routing


def missing_attribute(
    location: int, name: str, program: str, mesh: str, source: str | None
) -> tuple[tuple[float, ...], Diagnostic]:
    """What the vertex input at ``location`` reads when the mesh has nothing routed there,
    and the warning (W3003) that says so; the runners word it alike."""
    value = CURRENT_VALUES.get(location, DEFAULT_ATTRIBUTE)
    why = (
        f"the mesh '{mesh}' has no {source}"
        if source
        else Worded("no mesh attribute is routed there (see {attribute})")
    )
    message = Worded(
        "vertex input at attribute {location} ({name}) of {program}: {why}; it reads {value}",
        location=location,
        name=name,
        program=program,
        why=why,
        value=value,
    )
    return value, Diagnostic(Severity.WARNING, "W3003", message)


@dataclass
class RenderResult:
    """One frame and what a comparison of backends looks at (all arrays GL order: row 0 at
    the bottom)."""

    image: np.ndarray  # (h, w, 4) uint8 RGBA
    coverage: np.ndarray  # (h, w) bool: a fragment was written there
    depth: np.ndarray  # (h, w) float64 window z, 1.0 where nothing was drawn
    backend: str  # "gpu" or "numpy"
    seconds: float  # wall time of the draw (and read-back)
    color: np.ndarray | None = None  # (h, w, 4) float32 colour before the 8-bit write (CPU)
    nonfinite: NonFiniteReport | None = None  # check mode only


class SceneBackend(Protocol):
    """What every scene renderer offers."""

    backend: str
    warnings: list[Diagnostic]
    reports: list[NonFiniteReport]

    def frames(self) -> Iterator[Frame]: ...
    def bindings(self, frame: Frame) -> Bindings: ...
    def render(self, frame: Frame) -> np.ndarray: ...
    def render_pixels(self, frame: Frame) -> Pixels: ...
    def render_result(self, frame: Frame) -> RenderResult: ...
    def release(self) -> None: ...


class SceneRenderer:
    """A scene made ready once (programs loaded, mesh routed and uploaded); frames on demand.
    ``mesh`` (already built) replaces the scene's own."""

    backend = ""

    def __init__(
        self,
        scene: Scene,
        vertex: HostProgram,
        fragment: HostProgram,
        *,
        mesh: Mesh | None = None,
        state: RenderState | None = None,
    ) -> None:
        self.scene = scene
        #: the render state every frame is drawn under (None: ``RenderState()``)
        self.state = state
        # geometry and tessellation programs' uniforms bind as further programs'
        # (Bindings.program 2, 3, ...: HostProgram.between's order)
        self.programs = (vertex, fragment, *vertex.between())
        self.mesh = mesh if mesh is not None else self.load_mesh(scene.mesh)
        routing = parse_routing(scene.attributes)
        self.runner = self.make_runner(vertex, fragment, scene.size)
        self.warnings: list[Diagnostic] = list(self.runner.set_mesh(self.mesh, routing))
        #: check mode: one report per frame rendered, in order
        self.reports: list[NonFiniteReport] = []
        first = next(iter(self.frames()))
        self.warnings.extend(self.bindings(first).warnings)

    def make_runner(self, vertex: HostProgram, fragment: HostProgram, size: Sequence[int]) -> Any:
        raise NotImplementedError

    def load_mesh(self, spec: str) -> Mesh:
        """The scene's mesh as the runner takes it (the GPU's: packed bytes)."""
        return load_mesh(spec)

    def frames(self) -> Iterator[Frame]:
        return scene_frames(self.scene)

    def bindings(self, frame: Frame) -> Bindings:
        return scene_bindings(self.scene, self.programs, frame)

    def render(self, frame: Frame) -> np.ndarray:
        """One frame: (h, w, 4) uint8 RGBA, bottom row first."""
        return self.runner.render(self.bindings(frame), self.scene.clear)

    def render_pixels(self, frame: Frame) -> Pixels:
        """One frame as ``Pixels`` (bytes, bottom row first): the GPU runner's read-back as it
        is, without NumPy; from the array elsewhere."""
        runner_pixels = getattr(self.runner, "render_pixels", None)
        if runner_pixels is not None:
            pixels: Pixels = runner_pixels(self.bindings(frame), self.scene.clear)
            return pixels
        return Pixels.from_array(self.render(frame))

    def render_result(self, frame: Frame) -> RenderResult:
        """One frame with its coverage and depth (and, in check mode, its report)."""
        result: RenderResult = self.runner.render_result(self.bindings(frame), self.scene.clear)
        if result.nonfinite is not None:
            self.reports.append(result.nonfinite)
        return result

    def release(self) -> None:
        self.runner.release()
