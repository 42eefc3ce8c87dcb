"""Runtimes that run compiled programs: the GL host (moderngl) and a NumPy model of the pipeline."""
