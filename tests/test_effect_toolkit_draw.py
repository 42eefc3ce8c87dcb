"""Every toolkit CgFX technique that the Cg runtime validates on Mesa draws alike on the GPU and
the NumPy backend (``cgpy conform``'s tolerance: coverage mismatches at most 0.1%, 99.9% of
the pixels within 1 level).  The scenes, as the demos' hosts set them up, are
``tests/cgfx/toolkit_draws.py``'s; ``tests/oracle/test_cg_effect_oracle.py`` holds the same
techniques against the runtime itself.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from cgpy.api import compile_effect
from cgpy.runtime.host.effect import plan_effect
from cgpy.tools.compare import compare

sys.path.insert(0, str(Path(__file__).resolve().parent / "cgfx"))
from runtime import VERDICTS  # noqa: E402
from toolkit_draws import DRAWS, EXAMPLES, NOT_DRAWN, scene  # noqa: E402


def test_every_technique_the_runtime_validates_is_drawn():
    recorded = json.loads(VERDICTS.read_text())
    valid = {(effect, t) for effect, v in recorded.items() if not effect.startswith("cases/")
             for t, ok in v["techniques"].items() if ok and effect not in NOT_DRAWN}  # fmt: skip
    assert valid == set(DRAWS)


@pytest.mark.gl
@pytest.mark.parametrize("effect, technique", DRAWS, ids=[f"{Path(e).stem}-{t}" for e, t in DRAWS])
def test_toolkit_technique_draws_alike_on_both_backends(gl_context, tmp_path, effect, technique):
    if not (EXAMPLES / effect).is_file():
        pytest.skip(f"{EXAMPLES / effect} is not installed (Debian package nvidia-cg-doc)")
    from cgpy.runtime.cpu.runner import CPUEffectRenderer
    from cgpy.runtime.gpu.gl import GPUEffectRenderer

    sc = scene(effect, tmp_path)
    plan = plan_effect(compile_effect(EXAMPLES / effect), technique)
    gpu = GPUEffectRenderer(sc, plan, ctx=gl_context)
    cpu = CPUEffectRenderer(sc, plan, mesh=gpu.mesh)
    try:
        frame = next(iter(gpu.frames()))
        g, c = gpu.render_result(frame), cpu.render_result(frame)
    finally:
        cpu.release()
        gpu.release()
    m = compare(g.image[::-1], c.image[::-1], g.coverage[::-1], c.coverage[::-1])
    assert m.covered > 100, "nothing drawn: the technique tests nothing"
    assert m.passes(0.001, 0.999, levels=1), f"{technique}: {m.summary()}"
