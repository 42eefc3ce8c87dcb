"""The names RetroArch binds, for the ``glsl-retroarch`` and ``slang`` targets (``HostNames``).

The Cg side is what ``gfx/drivers_shader/shader_gl_cg.c`` looks up with cgGetNamedParameter
and by semantic:

- ``IN.video_size``, ``IN.texture_size``, ``IN.output_size``, ``IN.frame_count``,
  ``IN.frame_direction``; ``modelViewProj`` (or ``IN.mvp_matrix``), set column-major;
- ``ORIG``, ``PREV``, ``PREV1``..``PREV6``, ``PASS1``..``PASSn``, ``PASSPREVn``, ``FEEDBACK``
  and the preset's aliases, each with ``.texture``, ``.video_size``, ``.texture_size`` and
  the vertex input ``.tex_coord``;
- vertex inputs by semantic: POSITION (the quad), TEXCOORD/TEXCOORD0 (the frame's texcoords),
  COLOR/COLOR0 (white), TEXCOORD1 (the LUT texcoords); failing those ``IN.vertex_coord``,
  ``IN.tex_coord``, ``IN.color``, ``IN.lut_tex_coord``;
- the sampler on TEXUNIT0 (else the first sampler nothing else claims) reads the frame; LUT
  samplers by their preset names; ``#pragma parameter`` uniforms by their names.

Anything else RetroArch leaves unset: a uniform keeps its Cg default (zero without one), an
attribute reads (0, 0, 0, 1).

``glsl-retroarch`` gives them the names ``gfx/drivers_shader/shader_glsl.c`` looks up:
``MVPMatrix`` (uploaded with transpose GL_FALSE, so Cg's matrix is its transpose in cgpy's
storage), ``InputSize``/``TextureSize``/``OutputSize`` (vec2), ``FrameCount`` and
``FrameDirection`` (int: glUniform1i), ``Texture``, ``Orig*``, ``Prev*``, ``Pass<n>*``,
``PassPrev<n>*``, ``Feedback*``, ``<alias>*`` (``Texture``, ``TextureSize``, ``InputSize``,
``TexCoord``), attributes ``VertexCoord``, ``TexCoord``, ``Color``, ``LUTTexCoord``.

``slang`` gives them the semantics of libretro's slang spec: ``MVP``, ``SourceSize``,
``OriginalSize``, ``OutputSize`` (vec4: w, h, 1/w, 1/h), ``FrameCount`` (uint),
``FrameDirection`` (int), textures ``Source``, ``Original``, ``OriginalHistory<n>`` (PREV is
history 1), ``PassOutput<n>`` (PASS1 is pass output 0), aliases by name with ``<alias>Size``;
every texture is exactly its size there, so ``texture_size`` reads the same as ``video_size``
and every ``tex_coord`` is the one ``TexCoord`` attribute (location 1; ``Position`` is 0).
Parameters are push-constant members; ``MVP`` is in the UBO.  COLOR has no slang attribute: it
reads RetroArch's white.
"""

from __future__ import annotations

import re

from cgpy.backends.glsl.hostnames import HostValue
from cgpy.core.dataclass import dataclass
from cgpy.ir.nodes import Direction, InterfaceVar, Program, Stage, Variability
from cgpy.ir.types import SamplerType

#: a frame struct of the Cg driver: ORIG, PREV, PREV3, PASS2, PASSPREV1, FEEDBACK
_FRAME = re.compile(r"^(ORIG|FEEDBACK|PREV([1-6])?|PASS([1-9][0-9]*)|PASSPREV([1-9][0-9]*))$")
#: what a vertex input reads that no attribute feeds (GL's generic attribute default)
UNFED = "vec4(0.0, 0.0, 0.0, 1.0)"


@dataclass(frozen=True)
class RetroArchNames:
    """RetroArch's names for one pass of a chain (``dialect``: ``glsl`` or ``slang``)."""

    dialect: str
    #: the pass, from 0 (PASSPREVn and, for slang, PASSn depend on it)
    pass_index: int = 0
    #: the aliases of the chain's passes, by pass (``""``: none)
    aliases: tuple[str, ...] = ()
    #: the preset's LUT names
    luts: frozenset[str] = frozenset()
    #: the ``#pragma parameter`` names of the pass's shader
    parameters: frozenset[str] = frozenset()

    # ------------------------------------------------------------------ what a name means

    def frame(self, root: str) -> tuple[str, str] | None:
        """The frame a Cg struct name means, as (GLSL prefix, slang texture); a part is ``""``
        where that driver has no such frame."""
        m = _FRAME.match(root)
        if m is None:
            if root and root in self.aliases[: self.pass_index]:
                return root, root
            return None
        if root == "ORIG":
            return "Orig", "Original"
        if root == "FEEDBACK":
            return "Feedback", ""
        if m.group(1).startswith("PREV") and not m.group(1).startswith("PASSPREV"):
            n = int(m.group(2) or 0)
            return (f"Prev{n}" if n else "Prev"), f"OriginalHistory{n + 1}"
        if m.group(3) is not None:
            n = int(m.group(3))
            # shader_glsl.c / shader_gl_cg.c bind PASS<j+1> for j + 1 < pass (1-based)
            if n > self.pass_index:
                return "", ""
            return f"Pass{n}", f"PassOutput{n - 1}"
        n = int(m.group(4))
        # PASSPREV<pass> is ORIG (from the second pass on: ``if (i > 1)``); PASSPREV<k> the
        # output of the pass k before this one
        if n == self.pass_index + 1 and self.pass_index >= 1:
            return f"PassPrev{n}", "Original"
        if n > self.pass_index:
            return "", ""
        return f"PassPrev{n}", f"PassOutput{self.pass_index - n}"

    def main_sampler(self, program: Program) -> str | None:
        """The Cg name of the sampler that reads the pass's input (unit 0)."""
        samplers = [v for v in program.uniforms() if isinstance(v.type, SamplerType)]
        chosen = next((v for v in samplers if v.semantic == "TEXUNIT0"), None)
        if chosen is None:
            chosen = next((v for v in samplers if not self._claimed(v.cg_name)), None)
        return chosen.cg_name if chosen is not None else None

    def _claimed(self, cg_name: str) -> bool:
        root, _, member = cg_name.rpartition(".")
        if root and self.frame(root) is not None and member == "texture":
            return True
        return cg_name in self.luts

    # ------------------------------------------------------------------ uniforms

    def uniform(self, leaf: InterfaceVar, program: Program) -> HostValue | None:
        slang = self.dialect == "slang"
        name = leaf.cg_name
        if isinstance(leaf.type, SamplerType):
            return self._sampler(leaf, program)
        if name in ("modelViewProj", "IN.mvp_matrix") and str(leaf.type) == "float4x4":
            if slang:
                return HostValue("MVP", "mat4", "transpose({})", block="UBO")
            return HostValue("MVPMatrix", "mat4", "transpose({})")
        kind = str(leaf.type)
        if name.startswith("IN.") and name.count(".") == 1:
            member = name[3:]
            found = self._in(member, kind)
            if found is not None:
                return found
        root, _, member = name.rpartition(".")
        if root and "." not in root and kind == "float2":
            frame = self.frame(root)
            if frame is not None and member in ("video_size", "texture_size"):
                glsl, tex = frame
                if slang and tex:
                    return HostValue(f"{tex}Size", "vec4", "{}.xy", block="Push")
                if not slang and glsl:
                    suffix = "InputSize" if member == "video_size" else "TextureSize"
                    return HostValue(glsl + suffix, "vec2")
        if name in self.parameters and kind == "float":
            return HostValue(name, "float", block="Push")
        return HostValue(None)

    def _in(self, member: str, kind: str) -> HostValue | None:
        slang = self.dialect == "slang"
        if kind == "float2" and member in ("video_size", "texture_size", "output_size"):
            if slang:
                semantic = "OutputSize" if member == "output_size" else "SourceSize"
                return HostValue(semantic, "vec4", "{}.xy", block="Push")
            glsl = {"video_size": "InputSize", "texture_size": "TextureSize"}
            return HostValue(glsl.get(member, "OutputSize"), "vec2")
        if kind == "float" and member in ("frame_count", "frame_direction"):
            if member == "frame_count":
                kind = "uint" if slang else "int"
                return HostValue("FrameCount", kind, "float({})", block="Push")
            return HostValue("FrameDirection", "int", "float({})", block="Push")
        return None

    def _sampler(self, leaf: InterfaceVar, program: Program) -> HostValue:
        slang = self.dialect == "slang"
        name = leaf.cg_name
        kind = "sampler2D"
        if name == self.main_sampler(program):
            return HostValue("Source" if slang else "Texture", kind)
        root, _, member = name.rpartition(".")
        frame = self.frame(root) if root and member == "texture" else None
        if frame is not None:
            glsl, tex = frame
            target = tex if slang else (glsl + "Texture" if glsl else "")
            if target:
                return HostValue(target, kind)
        if "." not in name:
            # a LUT (or a sampler a preset may bind by this name)
            return HostValue(name, kind)
        # RetroArch binds nothing here: a sampler of its own name that nothing feeds
        return HostValue(name.replace(".", "_"), kind)

    # ------------------------------------------------------------------ attributes

    def attribute(self, leaf: InterfaceVar, program: Program) -> HostValue | None:
        if program.stage is not Stage.VERTEX or leaf.direction is not Direction.IN:
            return None
        if leaf.variability is not Variability.VARYING:
            return None
        slang = self.dialect == "slang"
        position = (
            HostValue("Position", "vec4", location=0) if slang else HostValue("VertexCoord", "vec4")
        )
        texcoord = (
            HostValue("TexCoord", "vec4", location=1) if slang else HostValue("TexCoord", "vec4")
        )
        white = HostValue(None, constant="vec4(1.0)") if slang else HostValue("Color", "vec4")
        lut = texcoord if slang else HostValue("LUTTexCoord", "vec4")
        by_semantic = {
            "POSITION": position,
            "TEXCOORD": texcoord,
            "TEXCOORD0": texcoord,
            "COLOR": white,
            "COLOR0": white,
            "TEXCOORD1": lut,
        }
        if leaf.semantic in by_semantic:
            return by_semantic[leaf.semantic]
        named = {
            "IN.vertex_coord": position,
            "IN.tex_coord": texcoord,
            "IN.color": white,
            "IN.lut_tex_coord": lut,
        }
        if leaf.cg_name in named:
            return named[leaf.cg_name]
        root, _, member = leaf.cg_name.rpartition(".")
        if root and member == "tex_coord" and "." not in root:
            frame = self.frame(root)
            if frame is not None:
                glsl, tex = frame
                if slang and tex:
                    return texcoord
                if not slang and glsl:
                    return HostValue(glsl + "TexCoord", "vec4")
        # an attribute RetroArch does not feed reads the generic attribute default
        return HostValue(None, constant=UNFED)
