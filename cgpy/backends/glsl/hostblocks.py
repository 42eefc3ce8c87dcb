"""Declaring a slang pass's host uniforms: one UBO, one push-constant block, the samplers.

RetroArch's slang drivers read uniforms by member name from at most one uniform block (set 0,
binding 0) and one push-constant block, and every texture is a combined image sampler of set
0 (libretro's slang spec).  Both stages of a pass must declare a block alike, so a ``.slang``
file declares them once, before its first ``#pragma stage``; a stage written on its own
declares what it reads the same way.  ``MVP`` goes into the UBO; the rest into the push
constants while they fit the 128 bytes Vulkan guarantees, then into the UBO.
"""

from __future__ import annotations

from collections.abc import Iterable

from cgpy.backends.glsl.hostnames import HostValue

#: maxPushConstantsSize every Vulkan device has
PUSH_LIMIT = 128
#: std140 sizes of the types a slang host uniform has
_SIZE = {"mat4": 64, "vec4": 16, "vec2": 8, "float": 4, "int": 4, "uint": 4}
#: members in this order pack without padding (largest alignment first)
_ORDER = {"mat4": 0, "vec4": 1, "vec2": 2, "float": 3, "int": 3, "uint": 3}


def _is_sampler(hv: HostValue) -> bool:
    return hv.type.startswith("sampler")


def layout(values: Iterable[HostValue]) -> tuple[list[HostValue], list[HostValue], list[HostValue]]:
    """The values of the UBO, of the push constants and the samplers, each in its order."""
    unique: dict[str, HostValue] = {}
    for hv in values:
        if hv.name is not None:
            unique.setdefault(hv.name, hv)
    samplers = [hv for hv in unique.values() if _is_sampler(hv)]
    members = sorted(
        (hv for hv in unique.values() if not _is_sampler(hv)), key=lambda hv: _ORDER[hv.type]
    )
    ubo = [hv for hv in members if hv.block == "UBO"]
    push: list[HostValue] = []
    size = 0
    for hv in members:
        if hv.block == "UBO":
            continue
        if size + _SIZE[hv.type] <= PUSH_LIMIT:
            push.append(hv)
            size += _SIZE[hv.type]
        else:
            ubo.append(hv)
    return ubo, push, samplers


def declare_host(values: Iterable[HostValue]) -> list[str]:
    """GLSL 450 declarations of ``values`` (see the module docstring)."""
    ubo, push, samplers = layout(values)
    out: list[str] = []
    if ubo:
        body = [f"    {hv.type} {hv.name};" for hv in ubo]
        head = "layout(std140, set = 0, binding = 0) uniform UBO"
        out.append("\n".join([head, "{", *body, "};"]))
    if push:
        body = [f"    {hv.type} {hv.name};" for hv in push]
        out.append("\n".join(["layout(push_constant) uniform Push", "{", *body, "};"]))
    for binding, hv in enumerate(samplers, start=1):
        out.append(f"layout(set = 0, binding = {binding}) uniform {hv.type} {hv.name};")
    return out
