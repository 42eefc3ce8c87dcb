"""The fuzzing harness of issue 10: mutated real Cg and pathological inputs, each compiled under a
time and memory cap, with a verdict (ok, diagnostic, INTERNAL, HANG, MEMORY), a shrinker that turns
a new crash into a regression case, GLSL validation and cgc's verdict on a sample.

``pytest tests/fuzz`` runs a fixed-seed slice; ``python benchmarks/fuzz.py`` runs long campaigns
(docs/reliability.md).
"""
