"""Running compiled programs: the GPU runner (``gpu``, moderngl), the CPU pipeline (``cpu``,
NumPy), the host side they share (``host``), assets, and choosing between them (``backend``).
The parts are ranked in ``cgpy.core.layers.INNER``."""
