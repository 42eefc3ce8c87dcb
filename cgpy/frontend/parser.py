"""Parsing preprocessed Cg text into the syntax tree, with friendly syntax errors.

The grammar (``grammar/cg.lark``, shipped inside the wheel as ``cgpy/grammar/cg.lark``) is
compiled once by Lark's LALR generator; its tables are cached on disk (``frontend/tables.py``)
and run by ``frontend/lalr.py``, so that a compile neither imports nor builds Lark.  User type
names (structs, typedefs) are found by a scan before parsing and lexed as ``TYPE_NAME`` (the
lexer hack C parsers use).
CgFX effect syntax (techniques, passes, annotations, ``sampler_state``, ``compile``) is part of
the grammar; ``frontend/effect.py`` separates it from the program declarations.
"""

from __future__ import annotations

import os
import re
from functools import cache

from cgpy.core.diagnostics import DiagnosticBag
from cgpy.frontend import ast
from cgpy.frontend.limits import MAX_NESTING
from cgpy.frontend.preprocess import PreprocessedText
from cgpy.frontend.tree_builder import BadLiteral, TooDeep, TreeBuilder

TYPE_CHECKING = False  # typing's name, which mypy reads so: no typing at run time
if TYPE_CHECKING:
    from pathlib import Path
    from typing import Any

#: CgFX's type names, lexed as types where a declaration uses one (``texture t``) and as names
#: elsewhere: cgc reserves none of them (``uniform sampler2D texture`` is a sampler's name)
#: (each of these patterns starts with the keyword's first letter and looks behind it for the
#: word boundary, ``\b`` or ``(?<![\w.])``, rather than starting with the boundary: a pattern
#: that starts with a letter is searched for that letter, one that starts with a boundary is
#: tried at every offset, 4 times the time; tests/test_type_scan.py compares the two forms)
_EFFECT_TYPE = re.compile(
    r"(t(?<![\w.]t)exture(?:1D|2D|3D|CUBE|RECT)?|v(?<![\w.]v)ertexshader|p(?<![\w.]p)ixelshader)"
    r"(?=\s+[A-Za-z_])"
)
_STRUCT_NAME = re.compile(r"(?:s(?<!\ws)truct|i(?<!\wi)nterface)\s+([A-Za-z_]\w*)")
_TYPEDEF = re.compile(r"t(?<!\wt)ypedef\b[^;{}]*?([A-Za-z_]\w*)\s*(\[[^;]*\])?\s*;")
_COMMENTLESS_STRINGS = re.compile(r'"[^"\n]*"')


def grammar_file() -> str:
    """The grammar's path: cgpy/grammar/cg.lark where installed, else the tree's grammar/."""
    here = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))
    installed = os.path.join(here, "grammar", "cg.lark")
    if os.path.isfile(installed):
        return installed
    return os.path.join(os.path.dirname(here), "grammar", "cg.lark")


def grammar_path() -> Path:
    """``grammar_file()`` as a ``Path``."""
    from pathlib import Path

    return Path(grammar_file())


#: user type names of the text being parsed (parsing is not re-entrant; see ``parse``)
_type_names: set[str] = set()


def _user_type(name: str) -> str | None:
    return "TYPE_NAME" if name in _type_names else None


#: after a type name's token, the tokens that show it is used as a type: a declared name
#: (``prev PREV``), a constructor's parenthesis, a struct body
_TYPE_FOLLOWERS = {"NAME", "TYPE_NAME"}
#: before ``(T)``, the tokens that make it a call's argument (``f(T)``), not a cast
_CALLERS = {"NAME", "TYPE_NAME", "BUILTIN_TYPE"}


def _names_in_name_places(types: list[str], values: list[str]) -> None:
    """cgc lets a struct or typedef name also name a variable, a member or a parameter
    (``struct prev {...}; struct tex { float2 prev; };``, ``float3 input`` next to libretro's
    ``struct input``): a type name's token becomes a ``NAME`` unless what is around it says it
    is used as a type (a declared name or ``(`` after it, ``struct`` before it, or ``(T)`` as
    a cast).  ``types`` and ``values`` are the tokens' terminals and texts (``lalr.Lexed``)."""
    n = len(types)
    i = -1
    while True:
        try:  # the next type name (most tokens are not: found without a loop of Python's)
            i = types.index("TYPE_NAME", i + 1)
        except ValueError:
            return
        if i + 1 == n or types[i + 1] in _TYPE_FOLLOWERS or values[i + 1] in ("(", "{", "<"):
            continue
        before = values[i - 1] if i else None
        if before in ("struct", "typedef"):
            continue
        if values[i + 1] == ")" and before == "(":
            if i < 2 or types[i - 2] not in _CALLERS:
                continue  # (T)x: a cast
        types[i] = "NAME"


@cache
def _parser():
    from cgpy.frontend import lalr, tables

    with open(grammar_file()) as f:  # as Path.read_text() reads it: the locale's encoding
        grammar = f.read()
    return lalr.Parser(tables.load(grammar), _user_type, _names_in_name_places)


_TYPEDEF_STRUCT = re.compile(r"t(?<!\wt)ypedef\s+struct\b[^{;]*\{")


def find_type_names(text: str) -> set[str]:
    names = set(_STRUCT_NAME.findall(text))
    for m in _TYPEDEF.finditer(text):
        names.add(m.group(1))
    for m in _TYPEDEF_STRUCT.finditer(text):
        depth, i = 1, m.end()
        while i < len(text) and depth:
            depth += {"{": 1, "}": -1}.get(text[i], 0)
            i += 1
        after = re.match(r"\s*([A-Za-z_]\w*)", text[i:])
        if after:
            names.add(after.group(1))
    return names


def parse(
    pre: PreprocessedText, diags: DiagnosticBag, direct: bool = True
) -> ast.TranslationUnit | None:
    """Parse; on a syntax error add a diagnostic and return None.

    The syntax tree is built during the parse (``frontend/direct.py``); what that path leaves
    to the tree path (``direct=False``: a Lark-shaped tree, then ``TreeBuilder``), the tree
    path parses again and reports: the two give the same tree and the same diagnostics."""
    from cgpy.frontend.lalr import LexError as UnexpectedCharacters
    from cgpy.frontend.lalr import ParseError as UnexpectedToken
    from cgpy.frontend.lalr import UnexpectedInput

    text = pre.text
    scan = _COMMENTLESS_STRINGS.sub('""', text)
    _type_names.clear()
    _type_names.update(find_type_names(scan))
    _type_names.update(_EFFECT_TYPE.findall(scan))
    parser = _parser()
    try:
        if direct:
            unit = _direct(pre, parser)
            if unit is not None:
                return unit
        tree = parser.parse(text)
    except UnexpectedCharacters as e:
        pos = e.pos_in_stream or 0
        diags.error("E0010", f"unexpected character {text[pos]!r}", pre.span_at(pos, pos + 1))
        return None
    except UnexpectedToken as e:
        tok = e.token
        if tok.type == "$END":
            where = pre.span_at(max(0, len(text.rstrip()) - 1))
            diags.error("E0011", "unexpected end of file (a '}' or ';' missing?)", where)
            return None
        expected = _describe_expected(e.expected)
        start = tok.start_pos or 0
        span = pre.span_at(start, start + len(tok.value))
        notes = []
        if "';'" in expected:
            prev_end = _previous_token_end(text, start)
            if prev_end is not None:
                prev = pre.span_at(prev_end)
                if prev.line != span.line:
                    notes.append(f"is a ';' missing at the end of line {prev.line}?")
        diags.error(
            "E0013", f"syntax error at {tok.value!r}{expected_suffix(expected)}", span, *notes
        )
        return None
    except UnexpectedInput as e:  # pragma: no cover - other lark errors
        diags.error("E0014", f"syntax error: {e}", pre.span_at(getattr(e, "pos_in_stream", 0)))
        return None
    try:
        return TreeBuilder(pre).transform(tree)
    except BadLiteral as e:
        diags.error("E0015", e.message, e.span)
        return None
    except TooDeep as e:
        diags.error(
            "E0020",
            f"statements or expressions nested more than {MAX_NESTING} levels deep",
            e.span,
            "cgpy's limit on nesting (cgc's parser stops at about 5,000 nested brackets)",
        )
        return None


def _direct(pre: PreprocessedText, parser: Any) -> ast.TranslationUnit | None:
    """The tree built during the parse; None where the tree path must build and report it
    (nesting past ``MAX_NESTING``, a bad literal, or anything else the builder raises: the
    tree path then says what it says of it).  Syntax errors are raised as the tree path's."""
    from cgpy.frontend.lalr import UnexpectedInput

    try:
        return parse_direct(pre, parser)
    except UnexpectedInput:
        raise
    except Exception:
        return None


def parse_direct(pre: PreprocessedText, parser: Any = None) -> ast.TranslationUnit:
    """``frontend/direct.py``'s tree of ``pre.text`` (type names already found); raises
    ``LexError``, ``ParseError``, ``TooDeepError`` and ``BadLiteral``."""
    from cgpy.frontend.direct import DirectBuilder

    parser = parser if parser is not None else _parser()
    return DirectBuilder(pre, parser.ready(pre.text)).run(parser)


def _previous_token_end(text: str, pos: int) -> int | None:
    i = pos - 1
    while i >= 0 and text[i].isspace():
        i -= 1
    return i if i >= 0 else None


_TOKEN_WORDS = {
    "SEMICOLON": "';'",
    "RPAR": "')'",
    "LPAR": "'('",
    "RBRACE": "'}'",
    "LBRACE": "'{'",
    "RSQB": "']'",
    "COMMA": "','",
    "NAME": "a name",
    "BUILTIN_TYPE": "a type",
    "TYPE_NAME": "a type",
    "COLON": "':'",
    "EQUAL": "'='",
}


def _describe_expected(expected: set[str]) -> list[str]:
    words = sorted({_TOKEN_WORDS[t] for t in expected if t in _TOKEN_WORDS})
    if "SEMICOLON" in expected:
        words = ["';'"] + [w for w in words if w != "';'"]
    return words


def expected_suffix(words: list[str]) -> str:
    if not words:
        return ""
    if "';'" in words:
        return ": expected ';'"
    return f": expected {', '.join(words[:4])}"
