"""The subcommands of the ``cgpy`` command line: one module each, exposing
``add_parser(subparsers)`` and ``run(args) -> int``."""
