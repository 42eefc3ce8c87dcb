"""The GLSL backend: typed IR in, GLSL text (per target) out."""
