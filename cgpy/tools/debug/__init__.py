"""``cgpy debug``: follow one pixel through the Cg source (``driver`` traces, ``report`` words)."""
