"""``cgpy bench``: speed against accuracy for one scene, and the quality presets it justifies.

``grid`` lays out the configurations (backend, precision, mesh refinement, resolution, samples
per pixel: one axis at a time around the default, plus the converged reference); ``measure``
renders each one (supersampled where asked), times it warm and scores it against the
reference; ``report`` writes ``results.csv`` and ``report.md``; ``chart`` draws
``speed_accuracy.png`` (matplotlib, optional); ``quality`` holds the rules that pick the
``draft`` / ``default`` / ``reference`` presets (``cgpy.runtime.quality``) from a table of
results; ``stability``
runs the cases where a method breaks down (float16 overflow, grazing angles, the teapot's
poles, near-plane clipping, sub-pixel triangles, texture minification).
"""
