"""Resource limits of a compile past the front end: how large arrays and interfaces may grow.

cgc has no such limits (it takes ``uniform float a[1000000]`` in 10 s and 1.6 GB, and a uniform
array of a million structs runs for minutes); cgpy states its own so that a compile stays
bounded in time and memory.  The array limit sits above what real programs and cgc's own
examples use (a 100,000-element lookup table compiles, as with cgc); the struct flattening
limit is what keeps a uniform array of structs from hanging.  Both are far beyond what OpenGL
takes (llvmpipe allows 16,384 uniform components per stage), so no program that could run is
refused.
"""

from __future__ import annotations

#: the most elements one array dimension may have (E1062)
MAX_ARRAY_SIZE = 1 << 20
#: the most leaves the uniforms of one entry may flatten to: struct members and the elements of
#: arrays of structs, each one GLSL uniform (E2017)
MAX_UNIFORM_LEAVES = 1 << 14
