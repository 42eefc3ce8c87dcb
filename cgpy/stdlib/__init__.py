"""Cg's standard library: one table of intrinsics: signatures, stages,
tolerances, and each backend's spelling."""
