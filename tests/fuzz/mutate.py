"""Mutations of real Cg programs: byte, token, line, type/semantic/intrinsic swaps, truncation.

Every mutant is identified by ``(seed, index)``: ``mutant(seeds, seed, index)`` always gives the
same bytes, so a campaign's failure can be replayed from its two numbers.
"""

from __future__ import annotations

import random
import re
from dataclasses import dataclass

from .corpus import Seed

_TOKEN = re.compile(
    rb"//[^\n]*|/\*.*?\*/|[A-Za-z_][A-Za-z0-9_]*|\d+\.?\d*(?:[eE][+-]?\d+)?[fhx]?|"
    rb"\s+|<<=|>>=|[-+*/%&|^!=<>]=|&&|\|\||\+\+|--|<<|>>|.",
    re.S,
)

TYPES = [
    b"float",
    b"float2",
    b"float3",
    b"float4",
    b"half",
    b"half3",
    b"half4",
    b"fixed",
    b"fixed4",
    b"int",
    b"int2",
    b"int4",
    b"bool",
    b"bool3",
    b"float2x2",
    b"float3x3",
    b"float4x4",
    b"float3x4",
    b"sampler2D",
    b"sampler3D",
    b"samplerCUBE",
    b"sampler1D",
    b"void",
]
SEMANTICS = [
    b"POSITION",
    b"COLOR",
    b"COLOR0",
    b"COLOR1",
    b"COLOR2",
    b"TEXCOORD0",
    b"TEXCOORD1",
    b"TEXCOORD7",
    b"TEXCOORD8",
    b"NORMAL",
    b"DEPTH",
    b"WPOS",
    b"FOG",
    b"PSIZE",
    b"BLENDWEIGHT",
    b"TEXUNIT0",
    b"VPOS",
    b"FACE",
    b"ATTR3",
    b"CLP0",
    b"BCOL0",
]
INTRINSICS = [
    b"sin",
    b"cos",
    b"tan",
    b"abs",
    b"dot",
    b"cross",
    b"normalize",
    b"length",
    b"lerp",
    b"saturate",
    b"clamp",
    b"min",
    b"max",
    b"pow",
    b"exp",
    b"log",
    b"sqrt",
    b"rsqrt",
    b"frac",
    b"floor",
    b"ceil",
    b"mul",
    b"tex2D",
    b"tex1D",
    b"tex3D",
    b"texCUBE",
    b"tex2Dproj",
    b"reflect",
    b"refract",
    b"step",
    b"smoothstep",
    b"ddx",
    b"ddy",
    b"fmod",
    b"atan2",
    b"determinant",
    b"transpose",
    b"any",
    b"all",
    b"sign",
    b"distance",
    b"ldexp",
    b"frexp",
]
QUALIFIERS = [b"uniform", b"in", b"out", b"inout", b"const", b"static", b""]
SPICE = [
    b"(",
    b")",
    b"{",
    b"}",
    b"[",
    b"]",
    b";",
    b",",
    b".",
    b"?",
    b":",
    b"=",
    b"+",
    b"-",
    b"*",
    b"/",
    b"#",
    b"0",
    b"1",
    b"-1",
    b"1e400",
    b"4294967296",
    b"0x7fffffff",
    b"1.#INF",
    b"NaN",
    b"99999999999999999999999",
    b"return",
    b"if",
    b"else",
    b"for",
    b"while",
    b"do",
    b"break",
    b"discard",
    b"struct",
    b"typedef",
    b"#define",
    b"#include",
    b"#if",
    b"#endif",
    b"\\",
    b"\x00",
    b"\xff",
    b"\xe9",
    b'"',
    b"'",
    b"/*",
    b"*/",
    b"\n",
    b"\r",
]

_POOLS = {"type": TYPES, "semantic": SEMANTICS, "intrinsic": INTRINSICS, "qualifier": QUALIFIERS}
KINDS = ("byte", "token", "line", "type", "semantic", "intrinsic", "qualifier", "truncate", "mix")


@dataclass(frozen=True)
class Mutant:
    seed_index: int  # which seed file (in the campaign's list)
    data: bytes
    how: str  # the mutations applied, for the report


def _tokens(data: bytes) -> list[bytes]:
    return _TOKEN.findall(data)


def _byte(rng: random.Random, data: bytes) -> tuple[bytes, str]:
    if not data:
        return bytes([rng.randrange(256)]), "byte insert"
    i = rng.randrange(len(data))
    op = rng.choice(("flip", "insert", "delete", "set"))
    if op == "flip":
        return data[:i] + bytes([data[i] ^ (1 << rng.randrange(8))]) + data[i + 1 :], "byte flip"
    if op == "insert":
        return data[:i] + bytes([rng.randrange(256)]) + data[i:], "byte insert"
    if op == "delete":
        return data[:i] + data[i + 1 :], "byte delete"
    byte = bytes([rng.choice(b'{}();,.=+-*/[]#"\n\x00\xff')])
    return data[:i] + byte + data[i + 1 :], "byte set"


def _token(rng: random.Random, data: bytes) -> tuple[bytes, str]:
    toks = _tokens(data)
    words = [i for i, t in enumerate(toks) if not t.isspace()]
    if not words:
        return data, "token none"
    i = rng.choice(words)
    op = rng.choice(("delete", "duplicate", "swap", "replace", "spice"))
    if op == "delete":
        toks[i] = b""
    elif op == "duplicate":
        toks[i] = toks[i] + b" " + toks[i]
    elif op == "swap":
        j = rng.choice(words)
        toks[i], toks[j] = toks[j], toks[i]
    elif op == "replace":
        toks[i] = toks[rng.choice(words)]
    else:
        toks[i] = rng.choice(SPICE)
    return b"".join(toks), f"token {op}"


def _line(rng: random.Random, data: bytes) -> tuple[bytes, str]:
    lines = data.split(b"\n")
    i = rng.randrange(len(lines))
    op = rng.choice(("delete", "duplicate", "swap", "move"))
    if op == "delete":
        del lines[i]
    elif op == "duplicate":
        lines.insert(i, lines[i])
    elif op == "swap":
        j = rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
    else:
        lines.insert(rng.randrange(len(lines) + 1), lines.pop(i))
    return b"\n".join(lines), f"line {op}"


def _swap(rng: random.Random, data: bytes, kind: str) -> tuple[bytes, str]:
    pool = _POOLS[kind]
    toks = _tokens(data)
    where = [i for i, t in enumerate(toks) if t in pool]
    if not where:
        return _token(rng, data)
    i = rng.choice(where)
    old = toks[i]
    toks[i] = rng.choice(pool)
    return b"".join(toks), f"{kind} {old.decode()}->{toks[i].decode()}"


def _truncate(rng: random.Random, data: bytes) -> tuple[bytes, str]:
    if not data:
        return data, "truncate empty"
    return data[: rng.randrange(len(data))], "truncate"


def mutate_once(rng: random.Random, data: bytes, kind: str) -> tuple[bytes, str]:
    if kind == "byte":
        return _byte(rng, data)
    if kind == "token":
        return _token(rng, data)
    if kind == "line":
        return _line(rng, data)
    if kind == "truncate":
        return _truncate(rng, data)
    return _swap(rng, data, kind)


def mutant(seeds: list[Seed], seed: int, index: int) -> Mutant:
    """The ``index``-th mutant of campaign ``seed``: one seed file, one to four mutations."""
    rng = random.Random(f"cgpy-fuzz/{seed}/{index}")
    k = rng.randrange(len(seeds))
    data = seeds[k].path.read_bytes()
    kind = rng.choice(KINDS)
    steps = rng.randint(2, 4) if kind == "mix" else 1
    hows = []
    for _ in range(steps):
        step = rng.choice(KINDS[:-1]) if kind == "mix" else kind
        data, how = mutate_once(rng, data, step)
        hows.append(how)
    return Mutant(k, data, "; ".join(hows))
