"""Backends that consume the typed IR: ``glsl`` (GLSL 330 core for moderngl) and ``numpy``."""
