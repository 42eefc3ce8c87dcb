"""cgpy's own C preprocessor for Cg (it replaced pcpp on the compile path).

``lex`` has the token pattern, ``macros`` the definitions and their expansion (C99: rescanning,
hide sets for recursion, ``#`` and ``##``, empty arguments), ``expr`` the ``#if`` arithmetic,
``files`` a file as it is read, ``output`` the text written with its origin map, and ``scan``
the driver: one pass over each file that copies the text between directives as it is (an
origin entry per line, not per token) and expands only at the macro names it finds.
"""
