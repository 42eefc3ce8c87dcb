"""The NumPy backend: typed IR in, Python source over NumPy lanes out, with its runtime helpers."""
