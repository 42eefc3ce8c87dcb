"""What the ARB assembly profiles (arbvp1, arbfp1) cannot compile that GLSL can.

Those profiles have no loops: cgc unrolls a loop whose trip count it knows when compiling and
rejects the others (C5013, "profile does not support "for" statements and "for" could not be
unrolled").  cgpy emits GLSL, where such a loop is fine; this module says where an ARB profile,
as a CgFX technique names it, would refuse one: a loop whose condition reads a uniform.  A
compile statement's constant argument does not help (``compile arbfp1 f(4)`` with ``i < n``
fails in the Cg runtime too); a local copied from a uniform is not followed here.  It is a
verdict on the technique, not an error in the program.
"""

from __future__ import annotations

from cgpy.ir import nodes as ir
from cgpy.ir.walk import referenced_variables, walk

ARB_PROFILES = frozenset({"arbvp1", "arbfp1"})


def unrollable_loop_problems(program: ir.Program) -> list[str]:
    """One line for each loop of ``program`` an ARB profile cannot unroll."""
    uniforms = {p.var for p in program.entry.params if p.uniform}
    problems: list[str] = []
    for fn in program.functions:
        if fn.body is None:
            continue
        for node in walk(fn.body):
            if not isinstance(node, ir.For | ir.While | ir.DoWhile) or node.cond is None:
                continue
            read = [
                v
                for v in referenced_variables(node.cond)
                if v in uniforms or v.storage is ir.Storage.UNIFORM
            ]
            if read:
                line = f" at line {node.span.line}" if node.span is not None else ""
                names = ", ".join(sorted(v.name for v in read))
                problems.append(
                    f"the loop{line} cannot be unrolled: its condition reads uniform {names} "
                    "(ARB profiles have no loops)"
                )
    return problems
