"""The bottom layer: source text and spans, diagnostics, and the registry of codes."""
