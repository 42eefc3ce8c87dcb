"""The resource limits of one compilation, each reported as an error with its own code.

cgc has limits of its own (its parser stack holds 10,000 entries: about 5,000 nested
parentheses or blocks, 2,500 nested calls); cgpy's are stated here so that no input can run the
compiler out of Python stack, memory or time.  Every limit is far above what real shaders use
(the deepest syntax tree in the toolkit examples and libretro's common-shaders is under 40 levels;
the largest preprocessed program, a crt-royale pass, is about 60,000 tokens).
"""

from __future__ import annotations

#: bytes of one source file (the main file or an include); more is E0005 (``/dev/zero`` stops here)
MAX_SOURCE_BYTES = 4 * 1024 * 1024

#: files open at once through ``#include`` (the main file is the first); more is E0003
MAX_INCLUDE_DEPTH = 64

#: ``#include`` directives followed in one compilation; more is E0003
MAX_INCLUDES = 10_000

#: tokens the preprocessor may produce (after macro expansion), and the tokens the
#: replacements of one macro use may make (blanks included); more is E0006
MAX_TOKENS = 1_000_000

#: macro uses nested in one another's arguments (``F(F(F(...)))``: each level expands its
#: arguments first); deeper is E0061
MAX_MACRO_NESTING = 200

#: levels of nested statements and expressions in the syntax tree; deeper is E0020
MAX_NESTING = 1_000
