"""The layering rule, written once as data: which package may import which.

``LAYERS`` ranks the packages of ``cgpy/``, the top first.  A module may import from a lower
rank, and from inside its own package; it may not climb to a higher rank, and packages that
share a rank are siblings that do not know each other (the GLSL and NumPy backends, sema and
the backends, tools and oracle).  ``INNER`` ranks the parts of a package the same way where
they have an order (inside ``runtime``: the backend choice over the GPU and CPU runners over
the host side over the assets); parts of a package it does not list may import each other.
No module may take part in an import cycle.  ``tests/test_layers.py`` enforces all of it,
function-level imports and ``importlib.import_module("cgpy....")`` strings included, and
``docs/make_architecture_diagram.py`` draws the layers from this table.

``api`` is ``cgpy/api.py`` together with the package's ``__init__`` (``cgpy.compile``).
"""

from __future__ import annotations

#: the packages of cgpy, ranked from the top (cli) to the bottom (core); one tuple per rank
LAYERS: tuple[tuple[str, ...], ...] = (
    ("cli",),  # one module per subcommand; argparse lives only here
    ("tools", "oracle", "formats"),  # bench and compare; NVIDIA as judge; outside formats
    ("runtime",),  # drawing: host settings, assets, the GPU and CPU runners
    ("api",),  # cgpy.compile and CompiledProgram
    ("backends", "sema"),  # IR -> GLSL or NumPy; AST -> IR
    ("stdlib",),  # the intrinsics table
    ("frontend", "ir"),  # text -> AST; the typed IR
    ("core",),  # sources, spans, diagnostics
)

#: inside a package, its parts ranked the same way (top first); a part is a sub-package or a
#: module directly in the package
INNER: dict[str, tuple[tuple[str, ...], ...]] = {
    "backends": (("glsl", "numpy"),),
    "runtime": (
        ("chain",),  # RetroArch shader chains (spec: plain data) over either runner
        ("backend",),  # choosing and opening a renderer
        ("refine",),  # supersampling and mesh refinement over either renderer
        ("gpu", "cpu"),  # the two runners
        ("host",),  # what the lab's C host did: parameters, state, scenes, animation
        ("assets", "quality", "options", "nonfinite"),  # meshes, images; plain settings
    ),
    "tools": (("bench",), ("compare", "debug")),
}


def rank_of(unit: str, ranks: tuple[tuple[str, ...], ...]) -> int | None:
    """The rank of ``unit`` in ``ranks``, 0 at the top; None if it is not ranked."""
    for rank, names in enumerate(ranks):
        if unit in names:
            return rank
    return None
