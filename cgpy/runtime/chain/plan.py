"""The geometry of a RetroArch chain: every size, texture coordinate and sampler state the GL
driver computes, as plain numbers, for both backends (and for anyone who drives NVIDIA's runtime
the same way).

Each rule names the RetroArch code it comes from (``gfx/drivers/gl.c`` of the Cg era and its
``gl_renderchains/render_chain_gl_legacy.c``, ``gfx/video_driver.c``, ``shader_gl_cg.c``):

- **The frame's texture** (``video_driver_init``): ``scale = max(1, next_pow2(max(w, h)) / 256)``
  (integer division), ``tex_w = tex_h = 256 * scale``; the frame is uploaded into its corner,
  row 0 at t = 0; the rest of the texture is zero.
- **Pass sizes** (``gl_renderchain_convert_geometry``): a ``source`` scale multiplies the
  previous pass's image size (the frame for pass 0) and, for the texture, the previous pass's
  largest size (the frame texture for pass 0); ``viewport`` multiplies the viewport; ``absolute``
  is the number.  Float products are truncated (stored into ``unsigned``).
- **FBO textures** (``gl2_renderchain_init``, called as ``gl_init_fbo(gl, tex_w, tex_h)``):
  made once, from the pass sizes computed with the *frame texture's* size as the image
  (``recompute_pass_sizes(fbo_width = tex_w, ...)``), next_pow2 of each side: a ``source``
  scale multiplies the previous texture, not the previous image.  The drawn region is then
  recomputed from the frame's size every frame.  (The square remake of
  ``gl_check_fbo_dimension`` happens only when the window is resized; cgpy has no window.)
- **Which passes draw into FBOs** (``gl_renderchain_init``): all but the last; the last too when
  it has a scale, and then the driver's stock pass-through draws the last FBO to the viewport.
  A single pass without a scale draws straight to the viewport.  An earlier pass without a scale
  is ``source`` 1.0.
- **Texture coordinates**: (0, 0) .. (img_w / tex_w, img_h / tex_h) of the texture a pass reads;
  FBO passes draw the quad (0,0) (1,0) (0,1) (1,1), the last pass draws it flipped (0,1) (1,1)
  (0,0) (1,0) so that the image is upright on screen; ``modelViewProj`` is ortho(0, 1, 0, 1,
  -1, 1); COLOR is white; the LUT coordinates (TEXCOORD1) are (0, 0) .. (1, 1).
- **Sampling** (``gl_create_fbo_texture``, ``gl_cg_filter_type``, ``gl_cg_wrap_type``): the
  texture pass N reads (the frame for pass 0, FBO N-1 otherwise) is filtered and wrapped as pass
  N says; an unset filter is the ``video_smooth`` setting; the stock pass after a scaled last
  pass has no settings of its own (unset filter, clamp_to_border).  LUTs are linear unless
  ``NAME_linear = false`` (``gl_renderchain_add_lut``).
- **IN.output_size** is the pass's own output size (``gl_set_viewport`` before the draw);
  **frame_count** is taken modulo ``frame_count_mod`` when that is set.
"""

from __future__ import annotations

from cgpy.core.dataclass import dataclass
from cgpy.runtime.chain.spec import ChainSpec, PassSpec

#: RARCH_SCALE_BASE (gfx/video_driver.h)
SCALE_BASE = 256
#: the clear colour of the viewport (RGBA)
CLEAR_COLOR = (0.0, 0.0, 0.0, 1.0)
#: the clear colour of every FBO before its pass draws (gl2_renderchain_render): transparent
#: black, so the texels beyond a pass's image (its FBO texture is larger) read (0, 0, 0, 0)
#: as the judge draws them (gdapt and scalefx read them: their right edges differed)
FBO_CLEAR_COLOR = (0.0, 0.0, 0.0, 0.0)

#: ortho(0, 1, 0, 1, -1, 1), row by row (matrix_4x4_ortho of gfx/math/matrix_4x4)
MVP: tuple[float, ...] = (
    2.0, 0.0, 0.0, -1.0,
    0.0, 2.0, 0.0, -1.0,
    0.0, 0.0, -1.0, 0.0,
    0.0, 0.0, 0.0, 1.0,
)  # fmt: skip


def rotated_mvp(rotation: int) -> tuple[float, ...]:
    """The last pass's ``modelViewProj`` with RetroArch's rotation (``video_rotation`` plus the
    core's, in quarter turns counter-clockwise): rotate_z(90° x rotation) · ortho, in float32
    as ``matrix_4x4_rotate_z`` computes it (``gl2_set_projection(gl, &default_ortho, true)``);
    the FBO passes keep ``MVP`` (``mvp_no_rot``)."""
    import numpy as np

    turn = rotation % 4
    if turn == 0:
        return MVP
    angle = np.float32(np.pi * np.float32(90 * turn) / np.float32(180.0))
    c, s = np.cos(angle, dtype=np.float32), np.sin(angle, dtype=np.float32)
    rot = np.eye(4, dtype=np.float32)
    rot[0, 0], rot[0, 1], rot[1, 0], rot[1, 1] = c, -s, s, c
    out = rot @ np.asarray(MVP, np.float32).reshape(4, 4)
    return tuple(float(v) for v in out.reshape(-1))


#: the quad as a triangle strip: FBO passes, and the last pass drawn upright on screen
FBO_VERTICES = ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0))
SCREEN_VERTICES = ((0.0, 1.0), (1.0, 1.0), (0.0, 0.0), (1.0, 0.0))
#: the last pass's quad as Mesa rasterises it into a window: a window's rows are stored top
#: first, so Mesa flips y between GL's clip coordinates and the rasteriser's after the vertex
#: program (``st_framebuffer`` orientation); SCREEN_VERTICES reach llvmpipe's triangle setup
#: as these, in this order.  The runners draw the last pass so (``flip_y``: the vertex
#: program's position turned over in y, into their bottom-up framebuffer) and turn the picture
#: over: the same picture, what the vertex program computes from POSITION is what it computes
#: on the window, and llvmpipe's interpolation rounds as there
#: (``cgpy.runtime.cpu.raster.llvmpipe_coefficients``), which decides ties in nearest sampling
WINDOW_VERTICES = FBO_VERTICES


def next_pow2(n: int) -> int:
    """The smallest power of two >= n (next_pow2 of retro_miscellaneous.h; 1 for n <= 1)."""
    p = 1
    while p < n:
        p <<= 1
    return p


def default_texture_size(width: int, height: int) -> tuple[int, int]:
    """The texture RetroArch's GL driver uploads a width x height frame into."""
    scale = max(1, next_pow2(max(width, height)) // SCALE_BASE)
    return SCALE_BASE * scale, SCALE_BASE * scale


def tex_coords(image: tuple[int, int], texture: tuple[int, int]) -> tuple[float, float]:
    """(xamt, yamt): the far corner of an image in its texture."""
    return float(image[0]) / float(texture[0]), float(image[1]) / float(texture[1])


@dataclass(frozen=True)
class Sampling:
    """How a texture is sampled: filter linear or nearest, GL wrap mode, mipmaps."""

    linear: bool
    wrap: str = "clamp_to_border"
    mipmap: bool = False


@dataclass(frozen=True)
class PassPlan:
    """One draw of the chain."""

    #: index into the chain's passes; None for the driver's stock pass after a scaled last pass
    index: int | None
    spec: PassSpec | None
    #: the image size this pass reads, and the texture that holds it
    input_size: tuple[int, int]
    input_texture: tuple[int, int]
    #: how this pass's input texture is sampled
    input_sampling: Sampling
    #: the image this pass writes; ``fbo_size`` its texture, None for the viewport
    output_size: tuple[int, int]
    fbo_size: tuple[int, int] | None
    float_fbo: bool = False
    srgb_fbo: bool = False

    @property
    def to_screen(self) -> bool:
        return self.fbo_size is None

    @property
    def number(self) -> int:
        """The pass's number as shaders see it (PASS1 is the output of pass 0)."""
        return (self.index if self.index is not None else -1) + 1


def _axis(kind: str, scale: float, last: int, last_max: int, viewport: int) -> tuple[int, int]:
    if kind == "source":
        return int(scale * last), int(last_max * scale)
    if kind == "absolute":
        return int(scale), int(scale)
    size = int(scale * viewport)
    return size, size


def _sampling(spec: PassSpec | None, video_smooth: bool) -> Sampling:
    """How a pass reads its input (the frame texture or the FBO before it).  ``mipmap_inputN``
    changes nothing: the driver makes those textures immutable with one level
    (``gl_load_texture_image``: ``glTexStorage2D(target, 1, ...)``), so the mipmap filter it
    sets samples level 0 and ``glGenerateMipmap`` has no level to fill; LUTs have real mipmaps
    (``lut_sampling``)."""
    if spec is None:
        return Sampling(video_smooth, "clamp_to_border", False)
    linear = video_smooth if spec.filter_linear is None else spec.filter_linear
    return Sampling(linear, spec.wrap_mode, False)


def plan_chain(
    chain: ChainSpec,
    frame: tuple[int, int],
    viewport: tuple[int, int],
    texture: tuple[int, int] | None = None,
    video_smooth: bool = False,
) -> list[PassPlan]:
    """Every draw of one frame, in order."""
    tex = texture if texture is not None else default_texture_size(*frame)
    passes = list(chain.passes)
    last_scaled = passes[-1].has_scale
    fbo_count = len(passes) - 1 + (1 if last_scaled else 0)
    if len(passes) == 1 and not passes[0].has_scale:
        fbo_count = 0
    plans: list[PassPlan] = []
    size, max_size, in_tex = frame, tex, tex
    for i, spec in enumerate(passes):
        sampling = _sampling(spec, video_smooth)
        if i >= fbo_count:  # the last pass, to the viewport
            plans.append(PassPlan(i, spec, size, in_tex, sampling, viewport, None))
            break
        kx, sx = (spec.scale_type_x, spec.scale_x) if spec.has_scale else ("source", 1.0)
        ky, sy = (spec.scale_type_y, spec.scale_y) if spec.has_scale else ("source", 1.0)
        w, mw = _axis(kx or "source", sx, size[0], max_size[0], viewport[0])
        h, mh = _axis(ky or "source", sy, size[1], max_size[1], viewport[1])
        w, h = max(1, w), max(1, h)
        fbo = (next_pow2(max(w, mw)), next_pow2(max(h, mh)))
        plans.append(PassPlan(i, spec, size, in_tex, sampling, (w, h), fbo,
                              spec.float_framebuffer, spec.srgb_framebuffer and
                              not spec.float_framebuffer))  # fmt: skip
        size, max_size, in_tex = (w, h), (mw, mh), fbo
    else:
        # the last pass had a scale: the stock pass draws its FBO to the viewport
        plans.append(PassPlan(None, None, size, in_tex, _sampling(None, video_smooth), viewport,
                              None))  # fmt: skip
    return plans


def letterbox(window: tuple[int, int], aspect: float) -> tuple[int, int, int, int]:
    """The viewport RetroArch's GL driver draws the last pass into when it keeps an aspect
    ratio (``gl2_set_viewport`` with ``keep_aspect``): (x, y, width, height) in the window, y
    from the bottom, in float32 arithmetic and ``roundf`` as the driver has them."""
    import numpy as np

    f = np.float32
    w, h = window
    device = f(w) / f(h)
    desired = f(aspect)
    x = y = 0
    if abs(device - desired) < f(0.0001):
        return 0, 0, w, h
    if device > desired:
        delta = (desired / device - f(1.0)) / f(2.0) + f(0.5)
        x = int(_roundf(f(w) * (f(0.5) - delta)))
        w = int(_roundf(f(2.0) * f(w) * delta))
    else:
        delta = (device / desired - f(1.0)) / f(2.0) + f(0.5)
        y = int(_roundf(f(h) * (f(0.5) - delta)))
        h = int(_roundf(f(2.0) * f(h) * delta))
    return x, y, max(1, w), max(1, h)


def _roundf(v: object) -> float:
    """C's roundf: halves away from zero (``v`` a float or a NumPy float32)."""
    import math

    x = float(v)  # type: ignore[arg-type]
    return math.copysign(math.floor(abs(x) + 0.5), x)


def natural_viewport(chain: ChainSpec, frame: tuple[int, int]) -> tuple[int, int]:
    """The viewport cgpy uses when none is given: the size the chain's own scales give the
    frame (a viewport scale counts the frame's size as the viewport), or the frame's size when
    no pass has a scale."""
    size = frame
    for spec in chain.passes:
        if not spec.has_scale:
            continue
        w, _ = _axis(spec.scale_type_x or "source", spec.scale_x, size[0], size[0], frame[0])
        h, _ = _axis(spec.scale_type_y or "source", spec.scale_y, size[1], size[1], frame[1])
        size = (max(1, w), max(1, h))
    return size


def history_depth(uses: set[str]) -> int:
    """How many earlier frames a chain reads (PREV is 1, PREV6 is 7), from the uniform names
    its programs use; RetroArch keeps that many textures besides the current one."""
    depth = 0
    for name in uses:
        root = name.split(".", 1)[0]
        if root == "PREV":
            depth = max(depth, 1)
        elif root.startswith("PREV") and root[4:].isdigit() and 1 <= int(root[4:]) <= 6:
            depth = max(depth, int(root[4:]) + 1)
    return depth
