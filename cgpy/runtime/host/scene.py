"""Scene files: one TOML file says everything the lab's ``main.c`` did for one picture.

``load_scene`` reads and validates a file (paths in it are relative to the file); ``Scene``
holds the settings with the lab's defaults; ``Scene.with_overrides`` lays command-line options
over it (options win).  The schema::

    vertex = "task2_vertex.cg"        fragment = "task2_fragment.cg"
    vertex_entry = "main"             fragment_entry = "main"
    mesh = "teapot"                   # teapot | quad | sphere | torus | file.obj
    size = [512, 512]                 clear = [0.0, 0.0, 0.3]
    normalize = ["lightDir"]          filter = "linear"   # default for [textures]
    [camera]      eye, center, up, fov, near, far, rotate_y, rotate_x
    [state]       uniform = "MATRIX[:XFORM]"
    [uniforms]    uniform = number | [numbers] | [[row], [row], ...]
    [textures]    sampler = "image.png" | ["face.png", ...] | { image = ..., filter = "mipmap",
                  wrap = "repeat|clamp" }   # cube maps, 3D, 1D, RECT: cgpy.runtime.assets.textures
    [attributes]  SEMANTIC = "position|normal|texcoord|tangent|bitangent|color"
    [animation]   frames, spin, orbit_light, fps
"""

from __future__ import annotations

import os
import re
import tomllib
from pathlib import Path
from typing import Any

from cgpy.core.dataclass import dataclass, field, replace
from cgpy.core.diagnostics import CgError, Diagnostic, Severity, error
from cgpy.core.source import Span
from cgpy.runtime.assets.meshes import BUILTIN_MESHES, MESH_ATTRIBUTES
from cgpy.runtime.host.params import FILTERS, WRAPS, TextureSpec, flatten_value
from cgpy.runtime.host.state import Camera

#: The lab's window: "ett blått, tomt fönster" (a blue, empty window).  The handout gives no
#: value; cgpy uses a dark blue that keeps a white teapot's highlights readable.
DEFAULT_CLEAR = (0.0, 0.0, 0.3)
DEFAULT_SIZE = (512, 512)
DEFAULT_FPS = 25.0

_TOP_KEYS = {
    "vertex", "fragment", "vertex_entry", "fragment_entry", "geometry", "geometry_entry",
    "tess_control", "tess_control_entry", "tess_eval", "tess_eval_entry", "mesh", "size", "clear",
    "normalize", "filter", "camera", "state", "uniforms", "textures", "attributes", "animation",
}  # fmt: skip
_CAMERA_KEYS = {"eye", "center", "up", "fov", "near", "far", "rotate_y", "rotate_x"}
_ANIMATION_KEYS = {"frames", "spin", "orbit_light", "fps"}


@dataclass(frozen=True)
class Scene:
    """Everything needed to draw one picture or one animation."""

    vertex: str | None = None
    fragment: str | None = None
    vertex_entry: str = "main"
    fragment_entry: str = "main"
    #: a geometry program between the two (``cgpy run V.cg F.cg --geometry G.cg``)
    geometry: str | None = None
    geometry_entry: str = "main"
    #: tessellation programs between them (``--tess-control TC.cg --tess-eval TE.cg``)
    tess_control: str | None = None
    tess_control_entry: str = "main"
    tess_eval: str | None = None
    tess_eval_entry: str = "main"
    mesh: str = "teapot"
    size: tuple[int, int] = DEFAULT_SIZE
    clear: tuple[float, float, float] = DEFAULT_CLEAR
    camera: Camera = field(default_factory=Camera)
    state: dict[str, str] = field(default_factory=dict)
    uniforms: dict[str, tuple[float, ...]] = field(default_factory=dict)
    normalize: tuple[str, ...] = ()
    textures: dict[str, TextureSpec] = field(default_factory=dict)
    attributes: dict[str, str] = field(default_factory=dict)
    frames: int = 1
    spin: float = 0.0
    orbit_light: str | None = None
    fps: float = DEFAULT_FPS
    source: str | None = None  # the TOML file, when there is one

    def with_overrides(self, **changes: Any) -> Scene:
        """A copy with ``changes`` applied: ``None`` values are ignored; the dictionaries
        (``state``, ``uniforms``, ``textures``, ``attributes``) are merged key by key and
        ``normalize`` is extended; ``filter`` re-filters and ``wrap`` re-wraps every texture."""
        kw: dict[str, Any] = {}
        for key, value in changes.items():
            if value is None:
                continue
            if key in ("state", "uniforms", "textures", "attributes"):
                kw[key] = {**getattr(self, key), **value}
            elif key == "normalize":
                kw[key] = tuple(dict.fromkeys((*self.normalize, *value)))
            elif key == "camera":
                kw[key] = replace(self.camera, **{k: v for k, v in value.items() if v is not None})
            elif key in ("filter", "wrap"):
                continue
            else:
                kw[key] = value
        scene = replace(self, **kw)
        for key in ("filter", "wrap"):
            if changes.get(key) is not None:
                setting = {key: changes[key]}
                scene = replace(
                    scene, textures={k: replace(t, **setting) for k, t in scene.textures.items()}
                )
        return scene


#: the text of the scene files being read, for finding where a key is written
_LINES: dict[str, list[str]] = {}
_HEADER = re.compile(r"^\s*\[\s*([A-Za-z0-9_.\"-]+)\s*\]")


def _locate(path: str, key: str | None) -> Span:
    """Where ``key`` ("camera.eye", "size") is written in the file; line 1 if not found."""
    lines = _LINES.get(path, [])
    if not key:
        return Span(path, 1, 1)
    parts = key.split(".")
    section, leaf = (parts[0], parts[1]) if len(parts) > 1 else (None, parts[0])
    current: str | None = None
    assign = re.compile(r"^(\s*)[\"']?" + re.escape(leaf) + r"[\"']?\s*=")
    for number, text in enumerate(lines, 1):
        m = _HEADER.match(text)
        if m:
            current = m.group(1).strip('"')
            if section is None and current == leaf:
                return Span(path, number, len(text) - len(text.lstrip()) + 1)
            continue
        a = assign.match(text)
        if a and current == section:
            return Span(path, number, len(a.group(1)) + 1)
    return Span(path, 1, 1)


def _fail(path: str, message: str, span: Span | None = None, key: str | None = None) -> CgError:
    where = span or _locate(path, key)
    return CgError([Diagnostic(Severity.ERROR, "E3100", message, where)])


def _numbers(path: str, key: str, value: Any, count: int | None = None) -> tuple[float, ...]:
    try:
        flat = flatten_value(value)
    except ValueError:
        raise _fail(
            path, f"'{key}' must be a number or a list of numbers, not {value!r}", key=key
        ) from None
    if count is not None and len(flat) != count:
        raise _fail(path, f"'{key}' needs {count} numbers, got {len(flat)}", key=key)
    return flat


def _string(path: str, key: str, value: Any) -> str:
    if not isinstance(value, str):
        raise _fail(path, f"'{key}' must be a string, not {value!r}", key=key)
    return value


def _check_keys(
    path: str, table: dict[str, Any], known: set[str], where: str, section: str | None = None
) -> None:
    for key in table:
        if key not in known:
            raise _fail(
                path,
                f"unknown key '{key}' {where} (known: {', '.join(sorted(known))})",
                key=f"{section}.{key}" if section else key,
            )


def _table(path: str, data: dict[str, Any], key: str) -> dict[str, Any]:
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise _fail(path, f"'{key}' must be a table ([{key}])", key=key)
    return value


def resolve_path(base: Path, value: str) -> str:
    """``value`` as written in a scene file in ``base``: absolute, or relative to the file."""
    p = Path(value).expanduser()
    return os.path.normpath(p if p.is_absolute() else base / p)


def _images(name: str, base: Path, where: str, value: Any) -> str | tuple[str, ...]:
    """A texture's file (a string) or files (a list: a cube map's faces, a 3D texture's
    slices), resolved against the scene file's folder."""
    if isinstance(value, str):
        return resolve_path(base, value)
    if isinstance(value, list) and value and all(isinstance(v, str) for v in value):
        return tuple(resolve_path(base, v) for v in value)
    raise _fail(name, f"{where}: an image path or a list of image paths", key=where)


def load_scene(path: str | Path) -> Scene:
    """Read and check a scene file; raises CgError (E3100, with the position where TOML has
    one) for anything malformed.  Files it names are resolved, not opened."""
    p = Path(path)
    name = str(path)
    try:
        raw = p.read_bytes()
    except OSError as e:
        raise error("E3001", f"cannot read scene file '{path}': {e.strerror or e}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise _fail(name, "the scene file is not UTF-8 text") from None
    _LINES[name] = text.splitlines()
    try:
        return _load(name, p.parent, text)
    finally:
        del _LINES[name]


def _load(name: str, base: Path, text: str) -> Scene:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        m = re.search(r"\(at line (\d+), column (\d+)\)", str(e))
        lines = _LINES.get(name, [""])
        if m:
            span = Span(name, int(m.group(1)), int(m.group(2)))
        else:  # "at end of document"
            span = Span(name, max(1, len(lines)), len(lines[-1]) + 1 if lines else 1)
        msg = re.sub(r"\s*\((at line \d+, column \d+|at end of document)\)", "", str(e))
        raise _fail(name, f"TOML syntax: {msg}", span) from None
    _check_keys(name, data, _TOP_KEYS, "at the top level")
    kw: dict[str, Any] = {"source": name}
    for key in ("vertex", "fragment", "geometry", "tess_control", "tess_eval"):
        if key in data:
            kw[key] = resolve_path(base, _string(name, key, data[key]))
    for key in (
        "vertex_entry", "fragment_entry", "geometry_entry", "tess_control_entry",
        "tess_eval_entry",
    ):  # fmt: skip
        if key in data:
            kw[key] = _string(name, key, data[key])
    if "mesh" in data:
        mesh = _string(name, "mesh", data["mesh"])
        kw["mesh"] = mesh if mesh in BUILTIN_MESHES else resolve_path(base, mesh)
    if "size" in data:
        w, h = _numbers(name, "size", data["size"], 2)
        if w != int(w) or h != int(h) or w < 1 or h < 1:
            raise _fail(
                name, f"'size' must be two positive whole numbers, got {data['size']}", key="size"
            )
        kw["size"] = (int(w), int(h))
    if "clear" in data:
        clear = _numbers(name, "clear", data["clear"])
        if len(clear) not in (3, 4):
            raise _fail(name, "'clear' needs 3 numbers (r, g, b)", key="clear")
        kw["clear"] = tuple(clear[:3])
    if "normalize" in data:
        norm = data["normalize"]
        norm = [norm] if isinstance(norm, str) else norm
        if not isinstance(norm, list) or not all(isinstance(n, str) for n in norm):
            raise _fail(name, "'normalize' must be a list of uniform names", key="normalize")
        kw["normalize"] = tuple(norm)
    default_filter = "linear"
    if "filter" in data:
        default_filter = _string(name, "filter", data["filter"])
        if default_filter not in FILTERS:
            raise _fail(name, f"'filter' must be one of {', '.join(FILTERS)}", key="filter")

    cam = _table(name, data, "camera")
    _check_keys(name, cam, _CAMERA_KEYS, "in [camera]", "camera")
    cam_kw: dict[str, Any] = {}
    for key in ("eye", "center", "up"):
        if key in cam:
            cam_kw[key] = _numbers(name, f"camera.{key}", cam[key], 3)
    for key in ("fov", "near", "far", "rotate_y", "rotate_x"):
        if key in cam:
            cam_kw[key] = _numbers(name, f"camera.{key}", cam[key], 1)[0]
    kw["camera"] = Camera(**cam_kw)
    for key, value, reason in kw["camera"].problems():
        raise _fail(name, f"camera.{key} = {value}: {reason}", key=f"camera.{key}")

    state = _table(name, data, "state")
    kw["state"] = {k: _string(name, f"state.{k}", v) for k, v in state.items()}
    uniforms = _table(name, data, "uniforms")
    kw["uniforms"] = {k: _numbers(name, f"uniforms.{k}", v) for k, v in uniforms.items()}

    textures: dict[str, TextureSpec] = {}
    for key, value in _table(name, data, "textures").items():
        where = f"textures.{key}"
        if isinstance(value, (str, list)):
            textures[key] = TextureSpec(_images(name, base, where, value), default_filter)
        elif isinstance(value, dict):
            _check_keys(name, value, {"image", "filter", "wrap"}, f"in {where}", "textures")
            if "image" not in value:
                raise _fail(name, f"{where} needs an 'image'", key=where)
            filt = _string(name, f"{where}.filter", value.get("filter", default_filter))
            if filt not in FILTERS:
                raise _fail(name, f"{where}.filter must be one of {', '.join(FILTERS)}", key=where)
            wrap = _string(name, f"{where}.wrap", value.get("wrap", "repeat"))
            if wrap not in WRAPS:
                raise _fail(name, f"{where}.wrap must be one of {', '.join(WRAPS)}", key=where)
            textures[key] = TextureSpec(_images(name, base, where, value["image"]), filt, wrap)
        else:
            raise _fail(
                name,
                f"{where} must be an image path, a list of them or a table",
                key=where,
            )
    kw["textures"] = textures

    attributes: dict[str, str] = {}
    for key, value in _table(name, data, "attributes").items():
        attr = _string(name, f"attributes.{key}", value)
        if attr not in MESH_ATTRIBUTES:
            raise _fail(
                name,
                f"attributes.{key} = '{attr}': one of {', '.join(MESH_ATTRIBUTES)}",
                key=f"attributes.{key}",
            )
        attributes[key] = attr
    kw["attributes"] = attributes

    anim = _table(name, data, "animation")
    _check_keys(name, anim, _ANIMATION_KEYS, "in [animation]", "animation")
    if "frames" in anim:
        frames = anim["frames"]
        if not isinstance(frames, int) or isinstance(frames, bool) or frames < 1:
            raise _fail(
                name, "animation.frames must be a positive whole number", key="animation.frames"
            )
        kw["frames"] = frames
    if "spin" in anim:
        kw["spin"] = _numbers(name, "animation.spin", anim["spin"], 1)[0]
    if "fps" in anim:
        fps = _numbers(name, "animation.fps", anim["fps"], 1)[0]
        if fps <= 0:
            raise _fail(name, "animation.fps must be positive", key="animation.fps")
        kw["fps"] = fps
    if "orbit_light" in anim:
        kw["orbit_light"] = _string(name, "animation.orbit_light", anim["orbit_light"])
    return Scene(**kw)
