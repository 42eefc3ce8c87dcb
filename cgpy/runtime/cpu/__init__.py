"""The CPU runner: NumPy model of GL's pipeline (clip, rasterise, interpolate, depth, quads)."""
