"""The registry of diagnostic codes: every code cgpy reports, with its severity, meaning and an
example that triggers it.

Call sites keep the literal code (``diags.error("E1001", ...)``) so that they read on their own;
``Diagnostic`` refuses a code that is not registered here, and tests/test_codes.py checks every
code literal in cgpy/ against this table (registered once, raised somewhere, with the severity
given here), runs the Cg and Python examples, parses the command-line ones and asks cgc for the
cgc codes recorded.  docs/diagnostics.md is generated from it::

    python -m cgpy.core.codes --markdown > docs/diagnostics.md

Numbering: ``E0xxx`` preprocessor and syntax, ``E1xxx`` names and types, ``E2xxx`` entry points
and semantics (``E29xx`` backends), ``E3xxx`` host and runtime (files, parameters, OpenGL,
NumPy runs, oracles), ``W...`` warnings numbered alike.  A code keeps its meaning for good: a new
meaning gets a new code.
"""

from __future__ import annotations

import sys
from typing import Literal, get_args

from cgpy.core.dataclass import dataclass
from cgpy.core.severity import Severity as Severity

#: how an example is meant: ``cg`` a Cg program that ``cgpy.compile`` rejects (or warns about),
#: ``glsl`` a Cg program whose GLSL emission fails, ``python`` Python that raises it, ``cmd`` a
#: command line (``v.cg``/``f.cg`` stand for a vertex and a fragment program), ``text`` words.
ExampleKind = Literal["cg", "glsl", "python", "cmd", "text"]
EXAMPLE_KINDS: tuple[str, ...] = get_args(ExampleKind)


@dataclass(frozen=True)
class Code:
    code: str
    severity: Severity
    #: one line: what is wrong
    meaning: str
    example: str
    kind: ExampleKind = "cg"
    #: ``cgpy.compile``'s ``stage`` for a ``cg``/``glsl`` example (None: from the semantics)
    stage: str | None = None
    #: cgc's code for the same complaint, where it has one
    cgc: str | None = None
    #: what raises it where that is not cgpy/ (such a code needs no call site in cgpy/)
    raised_by: str | None = None


E, W = Severity.ERROR, Severity.WARNING
_FRAG = "float4 main(float4 c : COLOR0) : COLOR\n{\n"
#: the start of a preset example: write p.cgp, then read it
_PRESET = "from cgpy.formats.retroarch.preset import load_preset\nopen('p.cgp', 'w').write("
#: a warning's preset example: the warnings are raised to be seen
_PRESET_W = ("from cgpy.core.diagnostics import CgError, DiagnosticBag\n" + _PRESET.replace(
    "open('p.cgp'", "open('a.cg', 'w')\nopen('p.cgp'"))
#: the start of a ``cgpy convert`` example
_CONVERT = ("from cgpy.core.diagnostics import CgError, DiagnosticBag\n"
            "from cgpy.core.source import SourceRegistry\n"
            "from cgpy.formats.retroarch.convert import convert\n")
#: a convert warning's example: write a.cg (the text follows), convert it, raise the warnings
_CONVERT_W = _CONVERT + "open('a.cg', 'w').write('"
_CG_PASS = ("void main_vertex(float4 p : POSITION, out float4 o : POSITION) { o = p; }\\n"
            "float4 main_fragment() : COLOR { return ")
_CONVERT_RUN = ("bag = DiagnosticBag()\nconvert('a.cg', 'slang', bag, SourceRegistry())\n"
                "raise CgError(bag.items)")
_WARN = "bag = DiagnosticBag()\nload_preset('p.cgp', bag)\nraise CgError(bag.items)"



def _fx(state: str) -> str:
    """A Python example: an effect whose one pass sets ``state``, read by compile_effect."""
    effect = f"float4 main() : COLOR {{ return 1; }}\\ntechnique T {{ pass P {{ {state} }} }}"
    return f'import cgpy.api\ncgpy.api.compile_effect("{effect}", name="e.cgfx")'

#: a warning's effect example: compile_effect's diagnostics raised to be seen (``{}``: the
#: pass's states; ``main`` a fragment entry, ``v`` a vertex entry)
_FX_W = (
    "from cgpy.core.diagnostics import CgError\nimport cgpy.api\n"
    'c = cgpy.api.compile_effect("float4 main() : COLOR {{ return 1; }}\\n'
    'float4 v(float4 p : POSITION) : POSITION {{ return p; }}\\n'
    'technique T {{ pass P {{ {} }} }}", name="e.cgfx")\nraise CgError(c.diagnostics)'
)

TABLE = (
    # -- E0xxx: preprocessor and syntax ------------------------------------------------------
    Code("E0001", E, "the preprocessor rejects a directive or a macro's use (the message says why)",
         "#if 1 +\n#endif\nfloat4 main() : COLOR { return 1; }"),
    Code("E0003", E, "#include nested more than 64 files deep (a file that includes itself, an "
         "include cycle) or more than 10,000 #include directives",
         "open('self.cg', 'w').write('#include \"self.cg\"\\n')\ncgpy.compile('self.cg')",
         "python"),
    Code("E0004", E, "an unknown preprocessor directive",
         "#frobnicate\nfloat4 main() : COLOR { return 1; }", cgc="C0104"),
    Code("E0005", E, "a source file (the main file or an include) over 4 MiB; /dev/zero stops here",
         "import os\nif not os.path.lexists('zero.cg'):\n    os.symlink('/dev/zero', 'zero.cg')\n"
         "cgpy.compile('zero.cg')", "python"),
    Code("E0006", E, "more than 1,000,000 tokens after macro expansion (in all, or from one line)",
         "cgpy compile doubling.cg  # 20 macros, each defined as the one before it twice", "cmd"),
    Code("E0007", E, "an #error directive (its text is the message)",
         "#error not for this profile\nfloat4 main() : COLOR { return 1; }", cgc="C0000"),
    Code("E0008", E, "a directive's line ends inside a string (an #include or #pragma)",
         '#pragma parameter X "blur\nfloat4 main() : COLOR { return 1; }', cgc="C0101"),
    Code("E0010", E, "a character that no Cg token starts with",
         "float4 main() : COLOR { return 1 @ 2; }"),
    Code("E0011", E, "the file ends inside a declaration or a block",
         "float4 main() : COLOR { return 1;"),
    Code("E0013", E, "a token where the grammar expects another (a note names a missing ';')",
         _FRAG + "    float4 x = c\n    return x;\n}"),
    Code("E0014", E, "a syntax error the parser reports in no other way",
         "(no known input; kept for parser errors other than the ones above)", "text"),
    Code("E0015", E, "an octal constant (a leading 0) with the digit 8 or 9",
         "float4 main() : COLOR { int a = 019; return float4(a, 0, 0, 1); }", cgc="C0128"),
    Code("E0020", E, "statements or expressions nested more than 1,000 levels deep "
         "(frontend/limits.py)",
         'cgpy.compile("float4 main() : COLOR {" + "{" * 1000 + "}" * 1000 + "return 1; }")',
         "python"),
    Code("E0060", E, "the file ends inside a /* comment",
         "float4 main() : COLOR { return 1; }\n/* never closed", cgc="C0121"),
    Code("E0061", E, "macro uses nested more than 200 deep in one another's arguments "
         "(frontend/limits.py)",
         'cgpy.compile("#define F(x) x\\n" + "F(" * 300 + "1" + ")" * 300)', "python"),
    Code("E0100", E, "a CgFX effect (technique, pass, sampler_state): cgpy compiles only .cg "
         "programs", "(retired: cgpy reads CgFX effects now; the number is not reused)", "text",
         raised_by="nothing since CgFX support (E0200-E1249 say what is wrong in an effect)"),
    Code("E0200", E, "a sampler_state block as the value of something that is not a sampler",
         "float4 s = sampler_state { MinFilter = Linear; };\n"
         "float4 main() : COLOR { return s; }"),
    Code("E0201", E, "an effect-only parameter (string, texture, program) with a value of "
         "another kind", 'string s = compile arbfp1 main();\nfloat4 main() : COLOR { return 1; }'),
    Code("E0202", E, "a CgFX value (a string, sampler_state, compile, <name>) outside an effect "
         "parameter, an annotation or a state",
         'float4 main() : COLOR { float x = "one"; return x; }', cgc="C1056"),
    # -- E1xxx: names and types --------------------------------------------------------------
    Code("E1001", E, "an identifier that is not declared (or not yet, at that point)",
         _FRAG + "    return c * gain;\n}", cgc="C1008"),
    Code("E1002", E, "a value of one type where another is needed and no conversion exists",
         "struct S { float a; };\nfloat4 main() : COLOR { S s; s.a = 1; return s; }"),
    Code("E1003", E, "a ?: condition of a type that cannot be true or false (a sampler, a struct)",
         "float4 main(uniform sampler2D s) : COLOR { return s ? 1 : 0; }", cgc="C1018"),
    Code("E1004", E, "an if, while or for condition that is not a scalar (use any() or all())",
         _FRAG + "    if (c) return 1;\n    return 0;\n}", cgc="C1019"),
    Code("E1005", E, "a function name used as a value",
         "float f() { return 1; }\nfloat4 main() : COLOR { return f; }"),
    Code("E1006", E, "an arithmetic operator applied to something that is not a number",
         "float4 main(uniform sampler2D s) : COLOR { return -s; }", cgc="C1020"),
    Code("E1007", E, "'~' applied to something that is not an integer",
         "float4 main() : COLOR { return ~1.5; }", cgc="C1021"),
    Code("E1008", E, "operands (or ?: arms) whose types do not combine",
         "float4 main(float4 a : TEXCOORD0, uniform float2x2 m) : COLOR { return a + m; }",
         cgc="C1020"),
    Code("E1009", E, "a bitwise or shift operator on operands that are not integral",
         "float4 main() : COLOR { return 1.5 & 2; }", cgc="C1021"),
    Code("E1010", E, "an assignment, ++ or -- whose left side is not a variable or a part of one",
         "float4 main() : COLOR { 1 = 2; return 1; }", cgc="C1034"),
    Code("E1011", E, "an assignment to a const variable (or passing it as an out argument)",
         "float4 main() : COLOR { const float k = 1; k = 2; return k; }", cgc="C1036"),
    Code("E1012", E, "an array index that is not a scalar",
         _FRAG + "    float a[2] = {1, 2};\n    return a[c.xy];\n}"),
    Code("E1013", E, "indexing a value that is not an array, vector or matrix",
         "float4 main() : COLOR { float x = 1; return x[0]; }", cgc="C1011"),
    Code("E1014", E, "a constant index outside the vector or matrix",
         _FRAG + "    return c[4];\n}", cgc="C1068"),
    Code("E1015", E, "a member that the struct does not have (or a member of a non-struct)",
         "struct S { float a; };\nfloat4 main() : COLOR { S s; s.a = 1; return s.b; }",
         cgc="C1009"),
    Code("E1016", E, "a swizzle with letters the vector or matrix does not have",
         "float4 main(float3 v : COLOR0) : COLOR { return v.xyzw; }", cgc="C1031"),
    Code("E1017", E, "a constructor call that cannot build its type from those arguments",
         "float4 main(uniform sampler2D s) : COLOR { return float4(s); }"),
    Code("E1018", E, "a constructor given too many or too few components",
         "float4 main() : COLOR { return float4(1, 2); }", cgc="C1067"),
    Code("E1019", E, "a cast between types that do not convert",
         "float4 main(uniform sampler2D s) : COLOR { return (float4)s; }", cgc="C1033"),
    Code("E1020", E, "a brace initialiser outside a declaration",
         "(no known input: the grammar takes brace lists only as initialisers)", "text"),
    Code("E1021", E, "a brace initialiser that does not fit the declared type",
         "float4 main() : COLOR { float2 v = {1, 2, 3}; return v.xyxy; }", cgc="C1058"),
    Code("E1022", E, "a call of something that is not a function",
         "float4 main() : COLOR { float x = 1; return x(); }", cgc="C1105"),
    Code("E1023", E, "a call of a function that is not declared (or not yet)",
         "float4 main() : COLOR { return shade(1); }", cgc="C1008"),
    Code("E1024", E, "no overload of the function takes the argument types",
         "float4 main() : COLOR { return dot(1); }", cgc="C1115"),
    Code("E1025", E, "several overloads fit the arguments equally well",
         "float f(float2 a) { return 1; }\nfloat f(float3 a) { return 2; }\n"
         "float4 main() : COLOR { return f(1); }", cgc="C1101"),
    Code("E1026", E, "an out or inout argument that is not assignable",
         "void f(out float x) { x = 1; }\n"
         "float4 main(float4 c : COLOR0) : COLOR { f(c.x + c.y); return c; }", cgc="C1111"),
    Code("E1030", E, "a type name that is not declared",
         "(no known input: the parser takes as types only names declared as types)", "text"),
    Code("E1031", E, "an array without a size, or whose size is not a positive constant",
         "float4 main() : COLOR { float a[0]; return 1; }", cgc="C1043"),
    Code("E1032", E, "a struct with two members of one name",
         "struct S { float a; float a; };\nfloat4 main() : COLOR { return 1; }", cgc="C1038"),
    Code("E1034", E, "a name declared twice in one scope",
         "float4 main() : COLOR { float x = 1; float x = 2; return x; }", cgc="C1038"),
    Code("E1035", E, "a parameter of type void", "float f(float a, void b) { return a; }\n"
         "float4 main() : COLOR { return 1; }", cgc="C1003"),
    Code("E1036", E, "a parameter without a name in a function definition",
         "float f(float) { return 1; }\nfloat4 main() : COLOR { return f(1); }", cgc="C1012"),
    Code("E1037", E, "a function redeclared with another return type",
         "float f();\nint f() { return 1; }\nfloat4 main() : COLOR { return f(); }", cgc="C1107"),
    Code("E1038", E, "a function defined twice with the same parameters",
         "float f() { return 1; }\nfloat f() { return 2; }\n"
         "float4 main() : COLOR { return f(); }", cgc="C1013"),
    Code("E1040", E, "'break' outside a loop",
         "float4 main() : COLOR { break; return 1; }", cgc="C1118"),
    Code("E1041", E, "'continue' outside a loop",
         "float4 main() : COLOR { continue; return 1; }", cgc="C1119"),
    Code("E1042", E, "a 'return' without a value in a function that returns one",
         "float4 main() : COLOR { return; }"),
    Code("E1043", E, "a 'return' with a value in a void function",
         "void f() { return 1; }\nfloat4 main() : COLOR { f(); return 1; }", cgc="C1015"),
    Code("E1044", E, "a local variable declared uniform",
         "float4 main() : COLOR { uniform float x = 1; return x; }", cgc="C5056"),
    Code("E1045", E, "'out' or 'inout' on a global variable (only parameters vary)",
         "inout float k;\nfloat4 main() : COLOR { return k; }", cgc="C5060"),
    Code("E1046", E, "'in' or 'out' on a local variable",
         "float4 main() : COLOR { in float k = 1; return k; }", cgc="C1004"),
    Code("E1047", E, "the initial value of a uniform, const or static const global is not "
         "constant (only a static non-const global may start from anything)",
         "uniform float a;\nuniform float b = a;\nfloat4 main() : COLOR { return b; }",
         cgc="C1059"),
    Code("E1048", E, "a variable's storage class given twice or conflicting (static, extern), "
         "an initialised extern, or an inline variable",
         "static static float k = 1;\nfloat4 main() : COLOR { return k; }", cgc="C1062"),
    Code("E1060", E, "an integer literal larger than 0xFFFFFFFF (integer constant overflow)",
         _FRAG + "    return c * 4294967296;\n}", cgc="C0125"),
    Code("E1061", E, "a float literal that rounds to infinity as a float32 (1e400, 3.5e38)",
         _FRAG + "    return c * 1e400;\n}", cgc="C0123"),
    Code("E1062", E, "an array dimension larger than cgpy's limit of 1,048,576 elements",
         "uniform float a[2000000];\nfloat4 main() : COLOR { return a[0]; }"),
    Code("E1063", E, "a non-void function without any return statement",
         "float f(float x) { x = x + 1; }\n"
         "float4 main(float4 c : COLOR0) : COLOR { return c * f(c.x); }", cgc="C1110"),
    Code("E1064", E, "a variable or struct member of type void",
         "struct S { void t; float4 c : COLOR; };\n"
         "float4 main() : COLOR { S s; s.c = 1; return s.c; }", cgc="C1003"),
    Code("E1070", E, "a switch selector that is not a scalar",
         "float4 main(uniform int2 v) : COLOR {\n    switch (v) { case 1: break; }\n"
         "    return 1;\n}", cgc="C1211"),
    Code("E1071", E, "a case label that is not a scalar",
         "float4 main(uniform int i) : COLOR {\n    switch (i) { case int2(1, 2): break; }\n"
         "    return 1;\n}"),
    Code("E1072", E, "a case label that is not a constant expression",
         "float4 main(uniform int i, uniform int k) : COLOR {\n"
         "    switch (i) { case k: break; }\n    return 1;\n}", cgc="C1214"),
    Code("E1073", E, "a case label or default given twice in one switch",
         "float4 main(uniform int i) : COLOR {\n"
         "    switch (i) { case 1: break; case 1: break; }\n    return 1;\n}", cgc="C1215"),
    Code("E1074", E, "an array constructor (GLSL's float[](...)) of more than one dimension, "
         "without values, or with a size other than its number of values",
         "float4 main() : COLOR {\n    float a[2] = float[2](1, 2, 3);\n    return a[0];\n}"),
    Code("E1098", E, "the comma operator, outside a statement or a for-step, with a left "
         "operand that has an effect",
         "float4 main() : COLOR { float y; float x = (y = 1, 2); return x; }"),
    Code("E1099", E, "a statement or an expression the checker does not know (a cgpy bug)",
         "(no known input: the parser builds only nodes the checker handles)", "text"),
    Code("E1100", E, "a semantic on a call argument other than emitVertex's",
         "float f(float x) { return x; }\n"
         "float4 main(float4 c : COLOR0) : COLOR { return f(c.x : TEXCOORD0); }"),
    Code("E1101", E, "an emitVertex argument with no semantic, written or inferred from the "
         "variable it names",
         "TRIANGLE void main(AttribArray<float4> p : POSITION)\n"
         "{ float4 c = p[1]; emitVertex(p[0], c); }", stage="geometry", cgc="C6021"),
    Code("E1102", E, "an emitVertex argument bound to a semantic a geometry program cannot "
         "output",
         "TRIANGLE void main(AttribArray<float4> p : POSITION)\n"
         "{ emitVertex(p[0], p[1] : TEXCOORD9); }", stage="geometry", cgc="C6027"),
    Code("E1103", E, "an emitVertex argument that is no number or vector (a struct, a matrix, "
         "a bool)",
         "TRIANGLE void main(AttribArray<float4> p : POSITION)\n"
         "{ emitVertex(p[0], float2x2(1, 2, 3, 4) : TEXCOORD0); }", stage="geometry"),
    Code("E1104", E, "restartStrip() called with arguments, or emitVertex/restartStrip inside "
         "an expression (they are statements)",
         "TRIANGLE void main(AttribArray<float4> p : POSITION)\n"
         "{ emitVertex(p[0]); restartStrip(1); }", stage="geometry"),
    Code("E1105", E, "a template type that is not AttribArray<T>, InputPatch<T, N> or "
         "OutputPatch<T, N>, or one written without its size",
         "TRIANGLE void main(Array<float4> p : POSITION) { }", stage="geometry"),
    Code("E1200", E, "a pass state the Cg runtime does not register (cgGLRegisterStates; the "
         "runtime's C8001)", _fx("FooState = true;"), "python"),
    Code("E1201", E, "a state's value of the wrong kind or with too few components (a string for "
         "a bool, a float3 for a float4; the runtime's C1056)",
         _fx("BlendColor = float3(1, 1, 1);"), "python"),
    Code("E1202", E, "a state's index past the end of its array (LightEnable[8]; the runtime's "
         "C1068)", _fx("LightEnable[8] = true;"), "python"),
    Code("E1203", E, "an array state (LightEnable, ClipPlane, ...) without its index (the "
         "runtime's C1056)", _fx("LightEnable = true;"), "python"),
    Code("E1204", E, "a name in a state's value that is neither one of its enumerants nor an "
         "effect parameter (the runtime's C1008)", _fx("DepthFunc = Sometimes;"), "python"),
    Code("E1205", E, "an effect with no technique that validates, where cgpy must choose one "
         "(cgpy compile/inspect EFFECT.cgfx with no --technique)",
         "cgpy compile invalid.cgfx --stage fragment  # no technique of it validates", "cmd"),
    Code("E1206", E, "a technique, pass or program the effect does not have (--technique, --pass, "
         "--stage)", "cgpy compile e.cgfx --technique Nope --stage fragment", "cmd"),
    Code("E1207", E, "a program of an effect in a stage cgpy does not compile yet (geometry, "
         "tessellation)",
         "cgpy compile gs.cgfx --technique T  # its pass compiles only a geometry program",
         "cmd"),
    Code("E1208", E, "a uniform block in an effect (the Cg runtime's effect compiler has none: "
         "its C5222)",
         'import cgpy.api\ncgpy.api.compile_effect("uniform B { float4 c; } b : BUFFER[0];\\n'
         'float4 f() : COLOR { return b.c; }", name="e.cgfx")', "python"),
    Code("E1209", E, "a compile statement's entry that is not a function of the effect (the "
         "runtime's C1008)", _fx("FragmentProgram = compile arbfp1 nosuch();"), "python"),
    Code("E1210", E, "a compile statement with more arguments than its entry has uniform "
         "parameters (the runtime's C1104)", _fx("FragmentProgram = compile arbfp1 main(1);"),
         "python"),
    Code("E1211", E, "a compile statement with fewer arguments than its entry has uniform "
         "parameters: each must be given, a state-bound one too (the runtime's C1103, which "
         "fails the whole file)",
         _fx("FragmentProgram = compile arbfp1 main();").replace(
             "float4 main()", "float4 main(uniform float4 c)"), "python"),
    Code("E1300", E, "a sampler read that cannot be traced to one uniform (chosen at run time, "
         "or never assigned): GLSL has no sampler variables (cgc's arbfp1/gp4fp: C5208; its "
         "GLSL profiles write a sampler variable no GLSL compiler takes)",
         "float4 main(float2 uv : TEXCOORD0, uniform sampler2D a, uniform sampler2D b) : COLOR\n"
         "{\n    sampler2D t = a;\n    if (uv.x > 0.5) t = b;\n    return tex2D(t, uv);\n}",
         stage="fragment"),
    Code("E1301", E, "an untyped 'sampler' that cgpy cannot give a kind: a uniform of that type, "
         "or one sampler read as two kinds (cgc: C5021 in its assembly profiles)",
         "float4 f(sampler s, float2 uv) { return tex2D(s, uv); }\n"
         "float4 main(float2 uv : TEXCOORD0, uniform samplerCUBE c) : COLOR { return f(c, uv); }",
         stage="fragment"),
    Code("E1302", E, "an unsized array parameter (float a[]) on the entry function itself: only "
         "a function it calls takes one, sized by each call",
         "float4 main(uniform float4 w[]) : COLOR { return w[1]; }", cgc="C1308"),
    # -- E2xxx: entry points, semantics, backends --------------------------------------------
    Code("E1400", E, "a struct that does not define a member function of the interface it "
         "implements, with the interface's parameter and return types",
         "interface I { float f(float x); float g(); };\n"
         "struct S : I { float a; float f(float x) { return a * x; } };\n"
         "float4 main(uniform S s) : COLOR { return s.f(2); }", cgc="C1303"),
    Code("E1401", E, "a member function called on a value of interface type whose struct is not "
         "known at compile time (bind it: compile(..., interfaces={NAME: STRUCT}), "
         "--interface NAME=STRUCT)",
         "interface I { float f(); };\nstruct S : I { float a; float f() { return a; } };\n"
         "float4 main(uniform I i) : COLOR { return i.f(); }", cgc="C1306"),
    Code("E1402", E, "a call of a member function that the struct or interface does not have",
         "struct S { float a; float f() { return a; } };\n"
         "float4 main(uniform S s) : COLOR { return s.g(); }", cgc="C1009"),
    Code("E1403", E, "a struct that implements something that is not an interface, or an "
         "interface whose name is taken",
         "struct T { float a; };\nstruct S : T { float b; };\n"
         "float4 main(uniform S s) : COLOR { return s.b; }"),
    Code("E1404", E, "a member function called on a value that is not a struct",
         "float4 main(uniform float x) : COLOR { return x.f(); }"),
    Code("E1405", E, "an interface binding that names no struct implementing the interface, or "
         "connects a single interface variable to several instances",
         "from cgpy import compile\n"
         "compile('interface I { float f(); };\\n'\n"
         "        'struct S { float a; float f() { return a; } };\\n'\n"
         "        'float4 main(uniform I i) : COLOR { return i.f(); }',\n"
         "        interfaces={'i': 'S'})", "python"),
    Code("E1406", E, "a compile statement that passes a struct for an interface parameter of "
         "its entry, where the struct does not implement the interface (the Cg runtime's C1102)",
         "from cgpy.api import compile_effect\n"
         "open('e.cgfx', 'w').write('interface I { float f(); };\\n'\n"
         "    'struct P { float a; float f() { return a; } };\\nP p = { 1 };\\n'\n"
         "    'float4 m(uniform I i) : COLOR { return i.f(); }\\n'\n"
         "    'technique T { pass { FragmentProgram = compile glslf m(p); } }')\n"
         "compile_effect('e.cgfx')", "python"),
    Code("E1407", E, "a member function with the name of a data member of its struct",
         "struct S { float f; float f() { return 1; } };\n"
         "float4 main(uniform S s) : COLOR { return s.f; }", cgc="C1002"),
    Code("E2001", E, "no function has the entry name (main, or -entry / --vertex-entry)",
         "float4 shade() : COLOR { return 1; }"),
    Code("E2002", E, "the entry function is overloaded",
         "float4 main() : COLOR { return 1; }\n"
         "float4 main(float4 c : COLOR0) : COLOR { return c; }", cgc="C5019"),
    Code("E2003", E, "a function that calls itself, directly or through others",
         "float f(float x) { return f(x); }\nfloat4 main() : COLOR { return f(1); }", cgc="C5005"),
    Code("E2004", E, "a function the entry point calls is declared but never defined",
         "float f(float x);\nfloat4 main() : COLOR { return f(1); }", cgc="C3002"),
    Code("E2005", E, "the entry's outputs say neither vertex (POSITION) nor fragment (COLOR, "
         "DEPTH) and no stage is given", "float4 main() : TEXCOORD0 { return 1; }"),
    Code("E2008", E, "'discard' in a vertex program",
         "float4 main(float4 p : POSITION) : POSITION { discard; return p; }", stage="vertex"),
    Code("E2009", E, "an intrinsic the program's stage does not have (ddx in a vertex program)",
         "float4 main(float4 p : POSITION) : POSITION { return p + ddx(p); }", stage="vertex"),
    Code("E2010", E, "a semantic that is not valid for that input or output of the stage",
         "float4 main(float4 c : BLENDWEIGHT) : COLOR { return c; }", cgc="C5108"),
    Code("E2011", E, "two outputs bound to the same semantic (two inputs may share one)",
         "void main(float4 a : TEXCOORD0, out float4 c : COLOR, out float4 d : COLOR) "
         "{ c = a; d = a; }"),
    Code("E2012", E, "a varying of a type that cannot cross stages (array, struct, sampler)",
         "float4 main(float2 uv : TEXCOORD0, out sampler2D t : TEXCOORD1) : COLOR { return 1; }",
         stage="fragment"),
    Code("E2014", E, "a fragment program reads POSITION (WPOS is the window position)",
         "struct V { float4 p : POSITION; float4 c : COLOR0; };\n"
         "float4 main(V v) : COLOR { return v.p; }", stage="fragment", cgc="C5119"),
    Code("E2015", E, "a BUFFER semantic on a struct parameter",
         "struct S { float4 a; };\n"
         "float4 main(uniform S s : BUFFER[0]) : COLOR { return s.a; }", cgc="C6512"),
    Code("E2016", E, "a matrix or array varying whose semantic has no next one for a later row "
         "or element (a float2x2 on DEPTH)",
         "void main(float4 t : TEXCOORD0, out float4 c : COLOR, out float2x2 d : DEPTH)\n"
         "{ c = t; d = float2x2(t); }", cgc="C5102"),
    Code("E2017", E, "the uniforms of a program flatten to more than 16,384 leaves (struct "
         "members, elements of arrays of structs)",
         "struct L { float4 c; float4 d; };\nuniform L ls[10000];\n"
         "float4 main() : COLOR { return ls[1].c; }"),
    Code("E2020", E, "a uniform parameter of the entry declared out or inout",
         "float4 main(uniform inout float k) : COLOR { return k; }", cgc="C5110"),
    Code("E2100", E, "a geometry program that names no input primitive (POINT, LINE, LINE_ADJ, "
         "TRIANGLE, TRIANGLE_ADJ)",
         "void main(AttribArray<float4> p : POSITION) { emitVertex(p[0]); }",
         stage="geometry", cgc="C6022"),
    Code("E2101", E, "emitVertex or restartStrip reached from a vertex or fragment program",
         "float4 main(float4 p : POSITION) : POSITION { emitVertex(p : POSITION); return p; }",
         stage="vertex", cgc="C3004"),
    Code("E2103", E, "a geometry program that names two input or two output primitives",
         "TRIANGLE LINE void main(AttribArray<float4> p : POSITION) { emitVertex(p[0]); }",
         stage="geometry"),
    Code("E2104", E, "a tessellation program without a patch size (PATCH_N)",
         "gp5tcp void main(AttribArray<float4> p : POSITION, out float4 o : POSITION)\n"
         "{ o = p[0]; }", stage="tess-control", cgc="C6022"),
    Code("E2105", E, "a tessellation evaluation program without a domain (TRIANGLES, QUADS, "
         "ISOLINES)",
         "gp5tep PATCH_4 void main(AttribArray<float4> p : POSITION, out float4 o : POSITION)\n"
         "{ o = p[0]; }", stage="tess-eval", cgc="C7005"),
    Code("E2106", E, "the NumPy backend cannot run this geometry or tessellation program (it "
         "rasterises triangles only, and runs no tessellation)",
         "cgpy run v.cg f.cg --geometry lines.cg --backend numpy  # lines.cg: LINE_OUT", "cmd"),
    Code("E2107", E, "a tessellation control program without an evaluation program, or the "
         "other way round",
         "from cgpy.runtime.host.params import HostProgram\n"
         "from cgpy.runtime.host.primitives import stages_problem\n"
         "v = HostProgram('v.cg', cgpy.ir.nodes.Stage.VERTEX, [])\n"
         "v.tess_control = HostProgram('tc.cg', cgpy.ir.nodes.Stage.TESS_CONTROL, [])\n"
         "stages_problem(v)", "python"),
    Code("E2108", E, "a geometry program and tessellation programs in one draw (the runners "
         "take one or the other)",
         "cgpy run v.cg f.cg --geometry g.cg --tess-control tc.cg --tess-eval te.cg", "cmd"),
    Code("E2901", E, "a valid Cg program uses something the GLSL backend cannot express",
         "float4 main(uniform float a[2][2]) : COLOR { return a[1][1]; }", "glsl"),
    # -- E3xxx: files, host parameters, OpenGL, NumPy runs, oracles -------------------------
    Code("E3001", E, "an input file (program, mesh, image, scene) does not exist or cannot be "
         "opened", 'cgpy.compile("no_such_file.cg")', "python"),
    Code("E3002", E, "an input file cannot be read or is malformed (an OBJ without faces, a "
         "file that is no image)", "cgpy run v.cg f.cg --mesh empty.obj", "cmd"),
    Code("E3003", E, "an unknown stage name (vertex, fragment, geometry, tess-control, "
         "tess-eval)",
         'cgpy.compile("float4 main() : COLOR { return 1; }", stage="hull")', "python"),
    Code("E3004", E, "an output file cannot be written (no such folder, a parent that is a "
         "file, a directory in its place, no permission)",
         "cgpy run v.cg f.cg -o no/such/folder/out.png", "cmd"),
    Code("E3005", E, "an output name that cannot hold the frames (.png, .gif, frame%03d.png)",
         "cgpy run v.cg f.cg -o out.jpg", "cmd"),
    Code("E3006", E, "an unknown mesh name (teapot, quad, sphere, torus or a .obj file)",
         'from cgpy.runtime.assets.meshes import load_mesh\nload_mesh("cube")', "python"),
    Code("E3007", E, "a NumPy-backend frame that would not fit in the memory available "
         "(estimated at 200 bytes a pixel)",
         "cgpy run v.cg f.cg --backend numpy --size 16384x16384", "cmd"),
    Code("E3008", E, "a texture image with more pixels than cgpy reads (8192x8192 unless "
         "CGPY_MAX_IMAGE_PIXELS says otherwise), or a bad CGPY_MAX_IMAGE_PIXELS",
         "cgpy run v.cg f.cg --texture tex=huge_16384x16384.png", "cmd"),
    Code("E3010", E, "no OpenGL 3.3 context (moderngl missing, no EGL or X display)",
         "cgpy run v.cg f.cg --backend gpu   # on a machine without OpenGL", "cmd"),
    Code("E3020", E, "a --uniform, --state, --normalize or --texture name that no program has",
         "cgpy run v.cg f.cg --uniform gian=2", "cmd"),
    Code("E3021", E, "uniform values that do not fit the uniform's type",
         "cgpy run v.cg f.cg --uniform gain=1,2   # uniform float gain", "cmd"),
    Code("E3022", E, "a --state binding that is malformed or not on a float4x4",
         "cgpy run v.cg f.cg --state gain=MODELVIEW   # uniform float gain", "cmd"),
    Code("E3023", E, "a --normalize of a zero vector or of something that is no float vector",
         "cgpy run v.cg f.cg --normalize light --uniform light=0,0,0", "cmd"),
    Code("E3024", E, "an unknown texture filter",
         "bind_parameters(..., textures={'tex': TextureSpec('a.png', filter='cubic')})",
         "text"),
    Code("E3025", E, "a sampler array given to the cgc-glsl oracle, which cannot bind it (cgpy's "
         "runners bind NAME[i])",
         "cgpy conform v.cg f.cg --oracle cgc-glsl --texture maps[0]=a.png   # f.cg: uniform "
         "sampler2D maps[2]", "cmd"),
    Code("E3026", E, "a uniform whose GL state semantic gives a value its type cannot hold",
         "cgpy run v.cg f.cg   # v.cg: uniform float m : state.matrix.mvp", "cmd"),
    Code("E3027", E, "an --attribute routing with an unknown semantic or mesh attribute",
         "cgpy run v.cg f.cg --attribute TEXCOORD9=tangent", "cmd"),
    Code("E3028", E, "--orbit-light on a uniform whose start the command line does not set",
         "cgpy run v.cg f.cg --frames 8 --orbit-light light", "cmd"),
    Code("E3030", E, "a fragment input that the vertex program does not write",
         "cgpy run v.cg f.cg   # f.cg reads TEXCOORD1, v.cg writes only TEXCOORD0", "cmd"),
    Code("E3031", E, "a uniform of one name with different values in the two programs, which "
         "one linked GLSL program cannot hold",
         "cgpy run v.cg f.cg   # uniform float k = 1 in v.cg, = 2 in f.cg", "cmd"),
    Code("E3032", E, "a texture whose files do not fit its sampler's kind: a cube map's faces "
         "not six squares of one size or no cross, 3D slices of different sizes, several "
         "images for a 2D sampler",
         "cgpy run v.cg f.cg --texture env=wood.png   # f.cg: uniform samplerCUBE env", "cmd"),
    Code("E3040", E, "the OpenGL driver rejects cgpy's GLSL (a cgpy bug or a driver limit); "
         "notes give the driver's log mapped to Cg lines",
         "cgpy run v.cg f.cg --backend gpu   # a program past the driver's limits", "cmd"),
    Code("E3050", E, "cgpy export on an input it cannot export yet (a CgFX effect .cgfx)",
         "cgpy export shader.cgfx --html out.html", "cmd"),
    Code("E3051", E, "the exported web page cannot be written",
         "cgpy export v.cg f.cg --html no/such/folder/out.html", "cmd"),
    Code("E3100", E, "a scene file (.toml) that is malformed or has a wrong key or value",
         "cgpy run scene.toml   # [animation] fps = 0", "cmd"),
    Code("E3301", E, "a loop of the NumPy backend still runs after max_loop_iterations",
         "cgpy run v.cg f.cg --backend numpy   # f.cg: while (true) { }", "cmd"),
    Code("E3302", E, "the program calls an intrinsic the NumPy backend does not implement "
         "(a cgpy bug: the stdlib table has one for each)",
         "(no known input: every intrinsic of the table has a NumPy implementation)", "text"),
    Code("E3303", E, "something the NumPy backend does not support (texture arrays, sampler "
         "arrays indexed per lane)",
         "cgpy run v.cg f.cg --backend numpy   # f.cg calls tex2DARRAY", "cmd"),
    Code("E3304", E, "the NumPy program's Python API was given a value or a stage it cannot use",
         "NumpyProgram(fragment_ir).run_vertex(...)", "text"),
    Code("E3305", E, "an unknown NumPy precision (float32, float64, float16, half)",
         'from cgpy.backends.numpy.runtime import dtypes_for\ndtypes_for("float8")', "python"),
    Code("E3306", E, "an intrinsic's NumPy result has the wrong dtype or shape (strict checks; "
         "a cgpy bug)", "(no known input: found by the test suite's strict mode)", "text"),
    Code("E3307", E, "statements nested deeper than the Python the NumPy backend writes can "
         "nest (100 levels of indentation, 20 nested loops)",
         "cgpy run v.cg f.cg --backend numpy   # f.cg: 200 nested if statements", "cmd"),
    Code("E3400", E, "a compiler option of a CgFX compile statement that the Cg runtime's "
         "compiler does not take (an unknown word, a missing or bad value): the runtime rejects "
         "the effect (its C9999 Bad options)",
         _fx('FragmentProgram = compile arbfp1 \\"-bogus\\" main();'), "python"),
    Code("E3501", E, "an oracle cannot run here (cgc or the Cg runtime is not installed, or its "
         "host does not build)", "cgpy conform scene.toml --oracle cgc-glsl   # without cgc",
         "cmd"),
    Code("E3502", E, "an oracle ran and failed (cgc rejects the program, the host crashed or "
         "timed out, cgc's GLSL does not link)",
         "cgpy conform scene.toml --oracle cg-runtime   # a program arbfp1 cannot hold", "cmd"),
    Code("E3503", E, "an unknown oracle name (cg-runtime, cgc-glsl)",
         'from cgpy.oracle import open_oracle\nopen_oracle("nvidia", None)', "python"),
    Code("E3504", E, "an oracle cannot take these programs (it needs a vertex and a fragment "
         "program; uniform blocks; inputs without semantics)",
         "cgpy conform scene.toml --oracle cgc-glsl   # a scene with one program", "cmd"),
    # -- E36xx: RetroArch presets and chains -------------------------------------------------
    Code("E3600", E, "a RetroArch preset (.cgp) cannot be read (missing, a folder, too big)",
         "from cgpy.formats.retroarch.preset import load_preset\nload_preset('missing.cgp')",
         "python"),
    Code("E3601", E, "a preset has no usable 'shaders = N' (missing, 0 or not a number)",
         _PRESET + "'shaders = none\\n')\nload_preset('p.cgp')", "python"),
    Code("E3602", E, "a preset's pass count names a pass that has no shaderN line",
         _PRESET + "'shaders = 2\\nshader0 = a.cg\\n')\nopen('a.cg', 'w')\n"
         "load_preset('p.cgp')", "python"),
    Code("E3603", E, "a preset's shaderN names a file that does not exist",
         _PRESET + "'shaders = 1\\nshader0 = missing.cg\\n')\nload_preset('p.cgp')",
         "python"),
    Code("E3604", E, "a scale type other than source, viewport or absolute",
         _PRESET + "'shaders = 1\\nshader0 = a.cg\\nscale_type0 = screen\\n')\n"
         "open('a.cg', 'w')\nload_preset('p.cgp')", "python"),
    Code("E3605", E, "a preset value that must be a number is not one (scale, frame_count_mod, "
         "a parameter)", _PRESET + "'shaders = 1\\nshader0 = a.cg\\nscale_type0 = source"
         "\\nscale0 = big\\n')\nopen('a.cg', 'w')\nload_preset('p.cgp')", "python"),
    Code("E3606", E, "a name in a preset's textures list has no path line",
         _PRESET + "'shaders = 1\\nshader0 = a.cg\\ntextures = LUT\\n')\n"
         "open('a.cg', 'w')\nload_preset('p.cgp')", "python"),
    Code("E3607", E, "a preset's texture (LUT) file does not exist",
         _PRESET + "'shaders = 1\\nshader0 = a.cg\\ntextures = LUT\\nLUT = no.png\\n')\n"
         "open('a.cg', 'w')\nload_preset('p.cgp')", "python"),
    Code("E3608", E, "a preset's #reference is missing, loops back or is over 16 deep",
         _PRESET + "'#reference \"p.cgp\"\\n')\nload_preset('p.cgp')", "python"),
    Code("E3610", E, "a pass's shader does not compile (at the preset line that names it; the "
         "compiler's diagnostics follow)", "cgpy run p.cgp --input frame.png  # shader0: a .cg "
         "with no main_fragment", "cmd"),
    Code("E3611", E, "the input frames of a chain cannot be read (no image, an empty folder, "
         "frames of different sizes)", "cgpy run p.cgp --input empty_folder/", "cmd"),
    Code("E3612", E, "a preset's texture (LUT) image does not load",
         "cgpy run p.cgp --input frame.png  # LUT = notes.txt", "cmd"),
    Code("E3613", E, "--param names a parameter no pass declares with #pragma parameter",
         "cgpy run p.cgp --input frame.png --param NOSUCH=1", "cmd"),
    Code("E3614", E, "a chain's sizes cannot be used (a texture smaller than the frame, a "
         "viewport or FBO over 16384 pixels a side)",
         "cgpy run p.cgp --input frame.png --texture-size 8x8", "cmd"),
    Code("E3650", E, "cgpy convert: a pass's Cg does not compile or cannot be written for the "
         "target (at the preset's shaderN line; cgpy's own errors follow)",
         _CONVERT + "open('a.cg', 'w').write('float4 main_fragment() : COLOR { return 1 }')\n"
         "convert('a.cg', 'slang', DiagnosticBag(), SourceRegistry())", "python"),
    Code("E3651", E, "cgpy convert: the input is not a .cgp preset or an existing .cg shader",
         _CONVERT + "convert('a.glsl', 'slang', DiagnosticBag(), SourceRegistry())", "python"),
    Code("E3652", E, "cgpy convert: an unknown target (glsl-retroarch, slang)",
         _CONVERT + "convert('a.cg', 'hlsl', DiagnosticBag(), SourceRegistry())", "python"),
    Code("E3653", E, "cgpy convert: -o names something that is not a folder, or a LUT image "
         "cannot be read for copying",
         _CONVERT + "from cgpy.formats.retroarch.convert import Conversion, write_output\n"
         "open('out', 'w')\nwrite_output(Conversion({'a.slang': ''}), 'out')", "python"),
    Code("E3700", E, "the Cg runtime rejects a pass of a RetroArch chain (compiled as "
         "RetroArch's Cg driver compiles it: cgGLGetLatestProfile, -DPARAMETER_UNIFORM); "
         "located at the preset's shaderN line", "cgpy conform preset.cgp --oracle cg-runtime"
         "   # a pass with a loop arbfp1 cannot unroll", "cmd"),
    Code("E3701", E, "the Cg runtime chain host failed (an OpenGL error, a crash or a time-out "
         "while drawing a RetroArch chain)", "cgpy conform preset.cgp --oracle cg-runtime"
         "   # the host crashes in the GL driver", "cmd"),
    Code("E3702", E, "the cg-runtime oracle cannot take this chain (more passes than "
         "RetroArch's Cg driver runs, a frame larger than the frame texture, a LUT it cannot "
         "load, a name with blanks)",
         "from cgpy.oracle.cg_chain import CgChainOracle\n"
         "from cgpy.runtime.chain.spec import ChainSpec\nCgChainOracle(ChainSpec(()))",
         "python"),
    Code("E3720", E, "a render state the NumPy backend cannot draw (polygon mode LINE or POINT)",
         "from cgpy.runtime.host.render_state import RenderState, PolygonMode\n"
         "from cgpy.runtime.cpu.runner import CPURunner\n"
         "CPURunner(None, None, (8, 8), state=RenderState(polygon_mode=PolygonMode.LINE))",
         "python"),
    Code("E3721", E, "a uniform with an SAS semantic (WorldViewProjection, Time, ...) whose "
         "type is not the semantic's (float4x4, float, float2)",
         "cgpy run v.cg f.cg   # v.cg: uniform float3x3 m : WorldViewProjection", "cmd"),
    Code("E3722", E, "a CgFX compile argument or state value cgpy cannot evaluate on the host, "
         "or whose size does not fit the uniform it binds",
         "cgpy run effect.cgfx   # compile glslv main(float3(1, 2)) for a float3 uniform", "cmd"),
    Code("E3723", E, "a CgFX texture's ResourceName names no file (relative to the effect)",
         "cgpy run effect.cgfx   # texture t < string ResourceName = \"gone.png\"; >", "cmd"),
    Code("E3724", E, "--technique names no technique of the effect",
         "cgpy run effect.cgfx --technique nosuch", "cmd"),
    Code("E3725", E, "no technique of the effect validates (or the one named does not)",
         "cgpy run effect.cgfx   # every technique compiles fp40 programs", "cmd"),
    Code("E3726", E, "a pass cgpy's runners cannot draw: no vertex or fragment program, or a "
         "geometry or tessellation program",
         "cgpy run effect.cgfx   # a pass with only a FragmentProgram", "cmd"),
    Code("E3727", E, "a pass state whose value the runners cannot use (no such function, "
         "factor or operation; one face's polygon mode; a point size of 0)",
         "cgpy run effect.cgfx   # PolygonMode = int2(Front, Line);", "cmd"),
    Code("E3770", E, "a pass of a preset cannot be written in GLSL ES 3.00 for the exported "
         "web page (WebGL2 has no 1D textures, for one); at the preset line that names the "
         "pass, the backend's diagnostics follow",
         "cgpy export p.cgp --html out.html --input frame.png  # shader0: a sampler1D", "cmd"),
    Code("E3790", E, "an effect's web page cannot hold what was asked: it draws one still frame "
         "(no --frames), with no geometry or tessellation programs",
         "cgpy export toon.cgfx --html out.html --frames 30", "cmd"),
    Code("E3830", E, "an unknown arithmetic (glsl, arbfp1, gp5): whose division and square "
         "root the compiled program computes",
         'cgpy.compile("float4 main() : COLOR { return 1; }", arithmetic="fp40")', "python"),
    Code("E3900", E, "a batch compile's --entry names two programs of one stage in one file: "
         "their outputs would share a name (the first is written, the second fails)",
         "cgpy compile f.cg --out-dir out --entry a --entry b  # a and b: fragment programs",
         "cmd"),
    # -- warnings ----------------------------------------------------------------------------
    Code("W0002", W, "an #include file is not found in the file's folder or the -I folders; "
         "the directive is ignored, as cgc ignores it", '#include "missing.cgh"\n'
         "float4 main() : COLOR { return 1; }"),
    Code("W0004", W, "a #pragma, ignored (cgpy has no pragmas)",
         "#pragma optimize(off)\nfloat4 main() : COLOR { return 1; }"),
    Code("W0005", W, "a #warning directive (its text is the message)",
         "#warning slow path\nfloat4 main() : COLOR { return 1; }", cgc="C0000"),
    Code("W0006", W, "an unmatched #if, #elif, #else or #endif",
         "float4 main() : COLOR { return 1; }\n#endif", cgc="C7102"),
    Code("W1011", W, "an implicit conversion drops vector components", _FRAG
         + "    float3 v = c;\n    return v.xyzz;\n}", cgc="C7011"),
    Code("W1033", W, "a const variable without an initial value (cgc takes it; reading it gives "
         "an undefined value)",
         "float4 main() : COLOR { const float k; return k; }", cgc="C7050"),
    Code("W1100", W, "an error of cgpy's strict check in a function the entry does not reach, "
         "where cgc leaves undeclared names and library calls unresolved",
         "float f(float x) { return undefined_name + x; }\nfloat4 main() : COLOR { return 1; }"),
    Code("W1101", W, "statements in a switch before its first case label (they never run)",
         "float4 main(uniform int i) : COLOR {\n    float r = 0;\n"
         "    switch (i) { r = 5; case 1: r = 1; }\n    return r;\n}", cgc="C7024"),
    Code("W1102", W, "a flat brace list for an array of vectors or arrays, read element by "
         "element (C's brace elision)",
         "float4 main() : COLOR {\n    float2 a[2] = {1, 2, 3, 4};\n    return a[1].xyxy;\n}",
         cgc="C1058"),
    Code("W1200", W, "cgpy compile takes a program from a technique that does not validate on "
         "the Cg runtime (Mesa: a profile such as fp40 it lacks); the notes say why",
         "cgpy compile bumpdemo.cgfx --technique bumpdemo_nv40 --stage fragment", "cmd"),
    Code("W1201", W, "a sampler_state state the Cg runtime does not register: it ignores it "
         "(a pass state of that kind is E1200)",
         "cgpy inspect e.cgfx  # sampler2D s = sampler_state { Blurriness = 3; };", "cmd"),
    Code("W1400", W, "a struct whose name after the colon is no type there (declared further "
         "down, nowhere, or a variable's: an old Cg connector); it implements no interface",
         "struct S : I { float a; };\ninterface I { float f(); };\n"
         "float4 main(uniform S s) : COLOR { return s.a; }", cgc="C7017"),
    Code("W1410", W, "cgpy compile -posinv: arbvp1's position-invariant option, which no GLSL "
         "profile has: ignored, as cgc ignores it for glslv (C6504)",
         "cgpy compile v.cg -posinv", "cmd"),
    Code("W1411", W, "an --interface binding that changes nothing: no program uses an "
         "interface-typed uniform of that name (a misspelling?), or the command does not apply "
         "it (an effect connects its interface parameters itself)",
         "cgpy compile f.cg --interface lihgt=SpotLight  # f.cg's uniform is 'light'", "cmd"),
    Code("W2006", W, "a vertex program that never writes POSITION (glslv accepts it, arbvp1 "
         "does not)",
         "void main(float4 p : POSITION, out float4 c : COLOR0) { c = p; }", stage="vertex"),
    Code("W2007", W, "a fragment program that writes neither COLOR nor DEPTH",
         "void main(float4 c : COLOR0) { }", stage="fragment"),
    Code("W2013", W, "a varying without a semantic and no free slot left for it: an input "
         "reads (0, 0, 0, 1), an output is dropped (cgc binds such a varying to the first free "
         "TEXCOORD, ATTR or COLOR, or beside another in a TEXCOORD with room; arbvp1 and arbfp1 "
         "reject what fits nowhere, C5041)",
         "float4 main(float4 t0 : TEXCOORD0, float4 t1 : TEXCOORD1, float4 t2 : TEXCOORD2,\n"
         "            float4 t3 : TEXCOORD3, float4 t4 : TEXCOORD4, float4 t5 : TEXCOORD5,\n"
         "            float4 t6 : TEXCOORD6, float4 t7 : TEXCOORD7, float4 extra) : COLOR\n"
         "{ return t0 + t1 + t2 + t3 + t4 + t5 + t6 + t7 + extra; }"),
    Code("W2100", W, "an unknown word before a function's return type (cgc ignores it)",
         "FOO TRIANGLE void main(AttribArray<float4> p : POSITION) { emitVertex(p[0]); }",
         stage="geometry", cgc="C7022"),
    Code("W2101", W, "a geometry program's out parameter or return value, which reaches no one "
         "(only emitVertex outputs vertices)",
         "TRIANGLE void main(AttribArray<float4> p : POSITION, out float4 c : COLOR)\n"
         "{ c = 1; emitVertex(p[0]); }", stage="geometry"),
    Code("W3001", W, "a uniform that nothing sets keeps its default (or 0)",
         "cgpy run v.cg f.cg   # f.cg: uniform float gain; no --uniform gain=...", "cmd"),
    Code("W3002", W, "a sampler without a texture reads (0, 0, 0, 1)",
         "cgpy run v.cg f.cg   # f.cg: uniform sampler2D tex; no --texture tex=...", "cmd"),
    Code("W3003", W, "a vertex input that no mesh attribute feeds reads a constant",
         "cgpy run v.cg f.cg   # v.cg reads TEXCOORD3, which the teapot does not have", "cmd"),
    Code("W3004", W, "--normalize of a vector that is not finite: it becomes NaN",
         "cgpy run v.cg f.cg --uniform lightDir=inf,0,0 --normalize lightDir", "cmd"),
    Code("W3400", W, "a profile option of a compile statement that its profile does not know "
         "(-po NAME, or a bare word): the Cg runtime ignores it (its C6504)",
         _FX_W.format('FragmentProgram = compile glslf \\"-po NumTemps=4\\" main();'),
         "python"),
    Code("W3401", W, "a compile statement's -D or -I: it changes nothing, since the effect file "
         "is preprocessed once, before its compile statements (as in the Cg runtime)",
         _FX_W.format('FragmentProgram = compile arbfp1 \\"-DFOO=1\\" main();'), "python"),
    Code("W3402", W, "-posinv (arbvp1's PosInv) is not applied: cgpy draws the position the "
         "program writes, not GL's fixed-function transform",
         _FX_W.format('VertexProgram = compile arbvp1 \\"-posinv\\" v();'), "python"),
    Code("W3600", W, "a preset line 'key=value' without spaces: RetroArch reads 'key=value' as "
         "the key and ignores the line",
         _PRESET_W + "'shaders = 1\\nshader0=a.cg\\nshader0 = a.cg\\n')\n" + _WARN, "python"),
    Code("W3601", W, "an unknown wrap mode; RetroArch uses clamp_to_border",
         _PRESET_W + "'shaders = 1\\nshader0 = a.cg\\nwrap_mode0 = clamp\\n')\n" + _WARN,
         "python"),
    Code("W3602", W, "a preset boolean that is not true, false, 1 or 0; RetroArch leaves it unset",
         _PRESET_W + "'shaders = 1\\nshader0 = a.cg\\nfilter_linear0 = yes\\n')\n" + _WARN,
         "python"),
    Code("W3603", W, "a preset number followed by other text; RetroArch reads the number",
         _PRESET_W + "'shaders = 1\\nshader0 = a.cg\\nscale_type0 = source\\n"
         "scale0 = 2x\\n')\n" + _WARN, "python"),
    Code("W3604", W, "a preset key for a pass beyond the 'shaders' count; RetroArch ignores it",
         _PRESET_W + "'shaders = 1\\nshader0 = a.cg\\nshader1 = a.cg\\n')\n" + _WARN,
         "python"),
    Code("W3605", W, "more passes (or textures) than RetroArch holds (64); the rest are ignored",
         _PRESET_W + "'shaders = 65\\n' + ''.join(f'shader{i} = a.cg\\n' for i in range(65)))"
         "\n" + _WARN, "python"),
    Code("W3606", W, "a name in a preset's parameters list with no value line",
         _PRESET_W + "'shaders = 1\\nshader0 = a.cg\\nparameters = GAIN\\n')\n" + _WARN,
         "python"),
    Code("W3607", W, "a preset's #include cannot be read (or is over 16 deep); RetroArch skips it",
         _PRESET_W + "'#include \"no.cfg\"\\nshaders = 1\\nshader0 = a.cg\\n')\n" + _WARN,
         "python"),
    Code("W3608", W, "a preset key set twice; RetroArch keeps the first value",
         _PRESET_W + "'shaders = 1\\nshaders = 2\\nshader0 = a.cg\\n')\n" + _WARN,
         "python"),
    Code("W3609", W, "a '#pragma parameter' line RetroArch cannot read (it needs NAME \"label\" "
         "default minimum maximum); ignored",
         '#pragma parameter GAIN "gain"\nfloat4 main() : COLOR { return 1; }'),
    Code("W3610", W, "a preset sets a parameter that no pass declares; it is not used",
         "cgpy run p.cgp --input frame.png  # parameters = \"GAIN\", no #pragma parameter GAIN",
         "cmd"),
    Code("W3650", W, "cgpy convert: a uniform RetroArch sets nothing for becomes its default "
         "(0 without one), what the Cg driver leaves it at",
         _CONVERT_W + "uniform float gain;\\n" + _CG_PASS + "gain; }')\n" + _CONVERT_RUN,
         "python"),
    Code("W3651", W, "cgpy convert: a vertex input RetroArch feeds no attribute becomes "
         "(0, 0, 0, 1), what the unfed attribute reads",
         _CONVERT_W + "void main_vertex(float4 p : POSITION, float3 n : NORMAL, out float4 o : "
         "POSITION, out float4 c : COLOR) { o = p; c = n.xyzz; }\\n"
         "float4 main_fragment(float4 c : COLOR) : COLOR { return c; }')\n"
         + _CONVERT_RUN, "python"),
    Code("W3720", W, "a fixed-function CgFX state (lighting, fog, texture environment, "
         "fixed-function matrices): core OpenGL has no notion of it; ignored, once per state",
         "cgpy run effect.cgfx   # pass { LightingEnable = true; ... }", "cmd"),
    Code("W3721", W, "a CgFX state cgpy's runners do not apply (line width, scissor, clear "
         "values, ...): ignored, once per state",
         "cgpy run effect.cgfx   # pass { LineWidth = 2; ... }", "cmd"),
    Code("W3820", W, "a preset's feedback_pass names a pass that draws into no FBO: RetroArch "
         "makes no feedback texture, and FEEDBACK reads the frame",
         "cgpy run p.cgp --input frame.png  # shaders = 1, feedback_pass = 0, no scale_type0",
         "cmd"),
)

CODES: dict[str, Code] = {c.code: c for c in TABLE}


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def markdown() -> str:
    """docs/diagnostics.md: a table of every code, then each code with its example."""
    out = [
        "# Diagnostic codes",
        "",
        "<!-- generated by `python -m cgpy.core.codes --markdown > docs/diagnostics.md`;",
        "     edit cgpy/core/codes.py, not this file -->",
        "",
        "Every error and warning cgpy reports has a stable code.  `E0xxx` are preprocessor and",
        "syntax errors, `E1xxx` names and types, `E2xxx` entry points and semantics (`E29xx` the",
        "backends), `E3xxx` files, host parameters, OpenGL, NumPy runs and oracles; `W` codes are",
        "warnings, numbered alike (`--werror` makes them errors).  Where cgc has a code for the",
        "same complaint it is named.",
        "",
        "A new diagnostic gets a new code: a row in `cgpy/core/codes.py` (severity, meaning, an",
        "example; tests/test_codes.py runs the Cg and Python ones), then this file regenerated.",
        "",
        "| code | severity | meaning | cgc |",
        "|---|---|---|---|",
    ]
    for c in TABLE:
        anchor = c.code.lower()
        out.append(
            f"| [{c.code}](#{anchor}) | {c.severity.value} | {_cell(c.meaning)} | {c.cgc or ''} |"
        )
    for c in TABLE:
        out += ["", f"## {c.code}", "", f"{c.severity.value}: {c.meaning}."]
        if c.cgc:
            out += ["", f"cgc's code for the same program: {c.cgc}."]
        if c.raised_by:
            out += ["", f"Raised by {c.raised_by}."]
        out.append("")
        if c.kind == "text":
            out.append(f"Example: {c.example}")
        else:
            lang = {"cg": "c", "glsl": "c", "python": "python", "cmd": "sh"}[c.kind]
            if c.kind == "glsl":
                out.append("Compiles, but the GLSL backend rejects it:")
                out.append("")
            elif c.stage:
                out.append(f"As a {c.stage} program:")
                out.append("")
            out += [f"```{lang}", c.example, "```"]
    return "\n".join(out) + "\n"


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if args != ["--markdown"]:
        print("usage: python -m cgpy.core.codes --markdown > docs/diagnostics.md", file=sys.stderr)
        return 2
    sys.stdout.write(markdown())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
