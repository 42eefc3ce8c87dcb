"""Hand-written pathological inputs: deep nesting, huge literals and arrays, long names, macro and
include loops, NUL bytes, encodings, line ends, devices and folders.

``cases()`` lists them; ``Case.make(folder)`` writes the input (and any files it includes) and
returns the path to compile.  ``expect`` is the verdict a correct compiler gives (``ok`` or
``diagnostic``, or ``any`` where cgc's own answer is unclear) and ``code`` the error code
where one is wanted.  ``owner`` says which part of
cgpy must get the case right: the front end's cases are checked strictly in the default test run.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from cgpy.frontend.limits import MAX_INCLUDE_DEPTH, MAX_NESTING, MAX_SOURCE_BYTES

MAIN = "float4 main() : COLOR { return float4(1, 1, 1, 1); }\n"
FRAG = "float4 main(float a : TEXCOORD0) : COLOR {\n"


@dataclass(frozen=True)
class Case:
    name: str
    write: Callable[[Path], Path]
    expect: str  # "ok", "diagnostic" or "any" (either, as long as it is not a failure)
    code: str | None = None
    owner: str = "frontend"
    entry: str = "main"
    #: seconds, not milliseconds (the default test run leaves these to the slow run)
    slow: bool = False

    def make(self, folder: Path) -> Path:
        folder.mkdir(parents=True, exist_ok=True)
        return self.write(folder)


def _text(name: str, text: str | bytes) -> Callable[[Path], Path]:
    def write(folder: Path) -> Path:
        path = folder / name
        path.write_bytes(text if isinstance(text, bytes) else text.encode())
        return path

    return write


def _files(main: str, files: dict[str, bytes | str]) -> Callable[[Path], Path]:
    def write(folder: Path) -> Path:
        for name, text in files.items():
            (folder / name).write_bytes(text if isinstance(text, bytes) else text.encode())
        return folder / main

    return write


# Each nesting builder gives a program whose syntax tree is ``levels`` deep plus a fixed frame
# (function, block, statement: measured by tests/fuzz/test_pathological.py at the limit).
def sums(n: int) -> str:
    return FRAG + "float x = 1" + "+a" * n + ";\nreturn float4(x, x, x, x); }\n"


def blocks(n: int) -> str:
    return FRAG + "{" * n + "}" * n + "\nreturn float4(a, 1, 1, 1); }\n"


def calls(n: int) -> str:
    return (
        "float f(float x) { return x; }\n"
        + FRAG
        + "float x = "
        + "f(" * n
        + "a"
        + ")" * n
        + (";\nreturn float4(x, x, x, x); }\n")
    )


def else_ifs(n: int) -> str:
    body = "float x = 0;\nif (a < 0) x = 1;\n" + "else if (a < 1) x = 2;\n" * n
    return FRAG + body + "return float4(x, x, x, x); }\n"


def ternaries(n: int) -> str:
    return FRAG + "float x = " + "a < 1 ? 1 : " * n + "0;\nreturn float4(x, x, x, x); }\n"


def parens(n: int) -> str:
    return FRAG + "float x = " + "(" * n + "a" + ")" * n + ";\nreturn float4(x, x, x, x); }\n"


def structs(n: int) -> str:
    chain = "struct S0 { float a; };\n" + "".join(
        f"struct S{i} {{ S{i - 1} a; }};\n" for i in range(1, n)
    )
    return chain + MAIN


def _macro_doubling(n: int) -> str:
    # 2^n empty declarations (';'): a flat program, so the size is all that is tested
    lines = ["#define M0 ;"] + [f"#define M{i} M{i - 1} M{i - 1}" for i in range(1, n + 1)]
    return "\n".join(lines) + f"\nM{n}\n" + MAIN


#: the frame around the nesting builders' levels (function, block, declaration, ...)
FRAME = 4


def _nesting_cases() -> list[Case]:
    out = []
    builders = {
        "sum": sums,
        "blocks": blocks,
        "calls": calls,
        "else-ifs": else_ifs,
        "ternaries": ternaries,
    }
    for kind, build in builders.items():
        out.append(
            Case(
                f"nesting {kind} at the limit",
                _text(f"{kind}_ok.cg", build(MAX_NESTING - FRAME - 2)),
                "ok",
            )
        )
        out.append(
            Case(
                f"nesting {kind} 5000 deep",
                _text(f"{kind}_deep.cg", build(5000)),
                "diagnostic",
                "E0020",
            )
        )
    out.append(Case("5000 nested parentheses", _text("parens.cg", parens(5000)), "ok"))
    out.append(
        Case(
            "1000 nested struct types",
            _text("structs.cg", structs(1000)),
            "ok",
            owner="sema/backends",
        )
    )
    return out


def _dev_zero(folder: Path) -> Path:
    path = folder / "zero.cg"
    if not path.exists():
        os.symlink("/dev/zero", path)
    return path


def _directory(folder: Path) -> Path:
    path = folder / "folder.cg"
    path.mkdir(exist_ok=True)
    return path


def _big_file(folder: Path) -> Path:
    body = []
    size = 0
    i = 0
    while size < 1_000_000:
        line = f"float f{i}(float x) {{ float y = x * {i}.5 + sin(x); return y * y - {i}; }}\n"
        body.append(line)
        size += len(line)
        i += 1
    path = folder / "big.cg"
    path.write_text("".join(body) + MAIN)
    return path


def _too_big(folder: Path) -> Path:
    path = folder / "huge.cg"
    with open(path, "wb") as f:
        f.write(b"// " + b"x" * (MAX_SOURCE_BYTES + 10) + b"\n")
    return path


def cases() -> list[Case]:
    long_name = "n" * 5000
    init = ", ".join(str(i % 10) for i in range(100_000))
    self_inc = '#include "self.cg"\n' + MAIN
    cases = _nesting_cases() + [
        # preprocessor directives cut short at the end of the file
        *[
            Case(f"#{d} cut short at the end", _text(f"cut_{d}.cg", MAIN + f"#{d}"), "diagnostic")
            for d in ("define", "undef", "ifdef", "ifndef", "if")
        ],
        Case("#elif cut short at the end", _text("cut_elif.cg", MAIN + "#elif"), "ok"),
        Case("#pragma alone at the end", _text("cut_pragma.cg", MAIN + "#pragma"), "ok"),
        # cgc: C0105 "Syntax error in #include" (pcpp, the preprocessor before, ignored it)
        Case("#include alone at the end", _text("cut_include.cg", MAIN + "#include"),
             "diagnostic", "E0001"),
        Case("#line alone", _text("cut_line.cg", MAIN + "#line"), "ok"),
        Case("#line with a non-ASCII digit", _text("line_digit.cg", "#line ²\n" + MAIN), "ok"),
        Case(
            "#if ! at the front",
            _text("if_bang.cg", "#if !\n#endif\n" + MAIN),
            "diagnostic",
            "E0001",
        ),
        Case(
            "#if !defined at the front",
            _text("if_defined.cg", "#if !defined\n#endif\n" + MAIN),
            "diagnostic",  # cgc C0105
            "E0001",
        ),
        # macros and includes that loop
        Case(
            "a macro defined as itself",
            _text("macro_self.cg", "#define A A\nfloat4 main() : COLOR { return A; }\n"),
            "diagnostic",
        ),
        Case(
            "two macros defined as each other",
            _text(
                "macro_pair.cg", "#define A B\n#define B A\nfloat4 main() : COLOR { return A; }\n"
            ),
            "diagnostic",
        ),
        Case("a 2^12-token macro expansion", _text("macro12.cg", _macro_doubling(12)), "ok"),
        Case(
            "a 2^18-token macro expansion",
            _text("macro18.cg", _macro_doubling(18)),
            "ok",
            slow=True,
        ),
        Case(
            "a 2^24-token macro expansion",
            _text("macro24.cg", _macro_doubling(24)),
            "diagnostic",
            "E0006",
            slow=True,
        ),
        Case(
            "a file that includes itself",
            _files("self.cg", {"self.cg": self_inc}),
            "diagnostic",
            "E0003",
        ),
        Case(
            "a file that includes itself twice",
            _files("self2.cg", {"self2.cg": '#include "self2.cg"\n#include "self2.cg"\n' + MAIN}),
            "diagnostic",
            "E0003",
        ),
        Case(
            "an include cycle",
            _files(
                "cycle_a.cg",
                {
                    "cycle_a.cg": '#include "cycle_b.cgh"\n' + MAIN,
                    "cycle_b.cgh": '#include "cycle_a.cg"\n',
                },
            ),
            "diagnostic",
            "E0003",
        ),
        Case(
            "a guarded include cycle",
            _files(
                "guard_a.cg",
                {
                    "guard_a.cg": '#ifndef GA\n#define GA\n#include "guard_b.cgh"\n'
                    + MAIN
                    + "#endif\n",
                    "guard_b.cgh": '#ifndef GB\n#define GB\n#include "guard_a.cg"\n#endif\n',
                },
            ),
            "ok",
        ),
        Case(
            f"includes {MAX_INCLUDE_DEPTH - 1} deep",
            _files(
                "chain0.cg",
                {
                    **{
                        f"chain{i}.cg": f'#include "chain{i + 1}.cg"\n'
                        for i in range(MAX_INCLUDE_DEPTH - 1)
                    },
                    f"chain{MAX_INCLUDE_DEPTH - 1}.cg": MAIN,
                },
            ),
            "ok",
        ),
        Case(
            "an include of a folder",
            _files("inc_dir.cg", {"inc_dir.cg": '#include "."\n' + MAIN}),
            "ok",  # cgc ignores an #include it cannot open; cgpy warns (W0002)
        ),
        # bytes: NULs, encodings, line ends
        Case(
            "a NUL byte in an #include name",
            _text("nul_include.cg", b'#include "a\x00b.h"\n' + MAIN.encode()),
            "ok",  # cannot be opened: ignored with W0002, as cgc ignores it
        ),
        Case(
            "a NUL byte in the code",
            _text("nul_code.cg", b"float x = 1;\x00\n" + MAIN.encode()),
            "diagnostic",
            "E0010",
        ),
        Case(
            "a NUL byte in a comment", _text("nul_comment.cg", b"// a\x00b\n" + MAIN.encode()), "ok"
        ),
        Case(
            "invalid UTF-8 in a comment",
            _text("bad_utf8.cg", b"// caf\xe9 \xff\xfe\n" + MAIN.encode()),
            "ok",
        ),
        Case(
            "invalid UTF-8 in the code",
            _text("bad_utf8_code.cg", b"float caf\xe9 = 1;\n" + MAIN.encode()),
            "diagnostic",
            "E0010",
        ),
        Case(
            "a Latin-1 include",
            _files(
                "latin_main.cg",
                {
                    "latin_main.cg": '#include "latin.cgh"\n' + MAIN,
                    "latin.cgh": b"// r\xe9glages\nfloat q = 1;\n",
                },
            ),
            "ok",
        ),
        Case("a UTF-8 byte-order mark", _text("bom.cg", b"\xef\xbb\xbf" + MAIN.encode()), "ok"),
        Case(
            "an include with a byte-order mark",
            _files(
                "bom_main.cg",
                {
                    "bom_main.cg": '#include "bom.cgh"\n' + MAIN,
                    "bom.cgh": b"\xef\xbb\xbffloat q = 1;\n",
                },
            ),
            "ok",
        ),
        Case(
            "CRLF line ends",
            _text("crlf.cg", ("#define X 1\nfloat y = X;\n" + MAIN).replace("\n", "\r\n")),
            "ok",
        ),
        Case(
            "CR line ends",
            _text("cr.cg", ("#define X 1\nfloat y = X;\n" + MAIN).replace("\n", "\r")),
            "ok",
        ),
        Case("an empty file", _text("empty.cg", ""), "diagnostic"),
        # devices, folders, sizes
        Case("/dev/zero through a .cg link", _dev_zero, "diagnostic", "E0005"),
        Case("a folder given as the file", _directory, "diagnostic", "E3002"),
        Case("a file over the size limit", _too_big, "diagnostic", "E0005"),
        Case("a 1 MB file", _big_file, "ok", slow=True),
        # literals, arrays, names
        Case(
            "a 5,000-character identifier",
            _text("long_name.cg", f"float {long_name} = 1;\n" + MAIN),
            "ok",
        ),
        Case(
            "a 100,000-character identifier",
            _text("longer_name.cg", f"float {'m' * 100_000} = 1;\n" + MAIN),
            "ok",
        ),
        Case(
            "a 100,000-element initialiser",
            _text("init.cg", "static const float t[100000] = {" + init + "};\n" + MAIN),
            "ok",
        ),
        Case(
            "a 10,000-digit integer",
            _text("long_int.cg", "static const int k = " + "9" * 10_000 + ";\n" + MAIN),
            "diagnostic",
            owner="sema/backends",
        ),
        Case(
            "1e400",
            _text("inf_float.cg", "float4 main() : COLOR { return 1e400; }\n"),
            "diagnostic",  # cgc: C0123 floating point constant overflow
            "E1061",
            owner="sema/backends",
        ),
        Case(
            "a huge uniform array",
            _text(
                "huge_array.cg",
                "uniform float4 u[100000000];\nfloat4 main() : COLOR { return u[0]; }\n",
            ),
            "diagnostic",
            owner="sema/backends",
        ),
        Case(
            "a huge uniform array of structs",
            _text(
                "huge_struct_array.cg",
                "struct L { float4 a; float4 b; };\nuniform L u[100000000];\n"
                "float4 main() : COLOR { return u[0].a; }\n",
            ),
            "diagnostic",
            owner="sema/backends",
        ),
    ]
    return cases
