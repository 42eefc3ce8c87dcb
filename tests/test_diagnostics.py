"""Rendered diagnostics, pinned as text: position, code, message, source line and caret.

The expected texts are written by hand from the sources below (line and column counted in the
source), so a change in rendering or in positions shows up as a diff here.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import cgpy
from cgpy.core.diagnostics import CgError

CASES = {
    "missing_semicolon": (
        "float4 main(float4 c : COLOR0) : COLOR\n{\n    float4 x = c\n    return x;\n}\n",
        "t.cg:4:5: error E0013: syntax error at 'return': expected ';'\n"
        "        return x;\n"
        "        ^~~~~~\n"
        "    note: is a ';' missing at the end of line 3?",
    ),
    "undeclared": (
        "float4 main(float4 c : COLOR0) : COLOR\n{\n    return c * gain;\n}\n",
        "t.cg:3:16: error E1001: undeclared identifier 'gain'\n"
        "        return c * gain;\n"
        "                   ^~~~",
    ),
    "truncation_warning_then_error": (
        "float4 main(float4 c : COLOR0) : COLOR\n{\n\tfloat3 v = c;\n\treturn v.xyzw;\n}\n",
        "t.cg:3:13: warning W1011: implicit cast from 'float4' to 'float3' drops components "
        "(cgc C7011)\n"
        "    \tfloat3 v = c;\n"
        "    \t           ^\n"
        "t.cg:4:11: error E1016: swizzle '.xyzw' reaches past 'float3'\n"
        "    \treturn v.xyzw;\n"
        "    \t         ^~~~",
    ),
    # CgFX is read now (it was E0100, "not supported"); its values stand only in the effect
    "cgfx": (
        'float4 main() : COLOR { float x = "one"; return x; }\n',
        "t.cg:1:35: error E0202: a string stands only in an effect's parameters, annotations "
        "and states (CgFX)\n"
        '    float4 main() : COLOR { float x = "one"; return x; }\n'
        "                                      ^~~~~",
    ),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_rendered_diagnostic(name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    source, expected = CASES[name]
    monkeypatch.chdir(tmp_path)
    Path("t.cg").write_text(source)
    with pytest.raises(CgError) as e:
        cgpy.compile("t.cg")
    assert e.value.render() == expected
