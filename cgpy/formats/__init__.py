"""Outside formats: what cgpy writes for other programs to read (``html``: a scene as one web
page for WebGL2)."""
