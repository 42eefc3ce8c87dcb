"""Writing a ``ChainSpec`` as a ``.glslp`` or ``.slangp`` preset: the keys of the ``.cgp`` it
came from, with the converted pass files and the copied LUTs.

RetroArch reads all three with one parser (``video_shader_read_conf_preset``), so each key is
written as the ``.cgp`` reader understood it: a pass without a scale gets no ``scale_type``
(that is not ``source`` at 1.0), an unset ``filter_linear`` stays unset, ``wrap_mode`` and the
framebuffer flags only where they differ from RetroArch's default, an absolute scale as
integer pixels.
"""

from __future__ import annotations

from cgpy.runtime.chain.spec import DEFAULT_WRAP, ChainSpec, PassSpec


def _bool(value: bool) -> str:
    return "true" if value else "false"


def _number(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else repr(float(value))


def _quote(value: str) -> str:
    return f'"{value}"'


def _scale(i: int, p: PassSpec) -> list[str]:
    if not p.has_scale:
        return []
    tx, ty = p.scale_type_x, p.scale_type_y or p.scale_type_x
    out = []
    if tx == ty:
        out.append(f"scale_type{i} = {tx}")
    else:
        out += [f"scale_type_x{i} = {tx}", f"scale_type_y{i} = {ty}"]
    if p.scale_x == p.scale_y:
        out.append(f"scale{i} = {_number(p.scale_x)}")
    else:
        out += [f"scale_x{i} = {_number(p.scale_x)}", f"scale_y{i} = {_number(p.scale_y)}"]
    return out


def write_preset(chain: ChainSpec, files: list[str], luts: dict[str, str]) -> str:
    """The preset text: pass ``i`` reads ``files[i]``, LUT ``name`` the file ``luts[name]``."""
    lines = [f"shaders = {len(chain.passes)}", ""]
    for i, (p, path) in enumerate(zip(chain.passes, files, strict=True)):
        lines.append(f"shader{i} = {_quote(path)}")
        if p.filter_linear is not None:
            lines.append(f"filter_linear{i} = {_bool(p.filter_linear)}")
        if p.wrap_mode != DEFAULT_WRAP:
            lines.append(f"wrap_mode{i} = {p.wrap_mode}")
        if p.float_framebuffer:
            lines.append(f"float_framebuffer{i} = true")
        if p.srgb_framebuffer:
            lines.append(f"srgb_framebuffer{i} = true")
        if p.mipmap_input:
            lines.append(f"mipmap_input{i} = true")
        if p.frame_count_mod:
            lines.append(f"frame_count_mod{i} = {p.frame_count_mod}")
        if p.alias:
            lines.append(f"alias{i} = {_quote(p.alias)}")
        lines += _scale(i, p)
        lines.append("")
    if chain.luts:
        lines.append(f"textures = {_quote(';'.join(lut.name for lut in chain.luts))}")
        for lut in chain.luts:
            lines.append(f"{lut.name} = {_quote(luts[lut.name])}")
            if lut.linear is not None:
                lines.append(f"{lut.name}_linear = {_bool(lut.linear)}")
            if lut.wrap_mode != DEFAULT_WRAP:
                lines.append(f"{lut.name}_wrap_mode = {lut.wrap_mode}")
            if lut.mipmap:
                lines.append(f"{lut.name}_mipmap = true")
        lines.append("")
    if chain.parameters:
        names = [v.name for v in chain.parameters]
        lines.append(f"parameters = {_quote(';'.join(names))}")
        for v in chain.parameters:
            lines.append(f"{v.name} = {_number(v.value)}")
        lines.append("")
    return "\n".join(lines).rstrip("\n") + "\n"
