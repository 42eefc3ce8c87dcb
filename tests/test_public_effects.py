"""Public CgFX effects (FX Composer-era game and Maya effects), judged by the Cg runtime.

``benchmarks/get_effects.sh`` fetches them, pinned to a commit, into ~/.cache/cgpy/effects
(``$CGPY_EFFECTS``); docs/cgfx.md lists each source (repository, commit, path, licence).  They
stay out of the repository: without the cache these tests skip, saying so, and the features
they showed are pinned by small effects of ``tests/cgfx/cases/`` (an annotation without a
value, ``#include <...>``, the last compile statement, one face's polygon mode) and by
``tests/test_effect_run.py`` (a pass without a vertex program).

The runtime's verdicts are recorded in ``tests/cgfx/public_verdicts.json``
(``record_public_verdicts.py``); cgpy must agree on every file and technique.  The techniques
that need no texture file beyond the one given here draw alike on both backends, and against
the runtime where it is at hand.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import cgpy.api
from cgpy.core.diagnostics import CgError

sys.path.insert(0, str(Path(__file__).resolve().parent / "cgfx"))
from runtime import PUBLIC, PUBLIC_VERDICTS  # noqa: E402

RECORDED: dict[str, dict] = json.loads(PUBLIC_VERDICTS.read_text())
SKIP = f"the public effects are not fetched ({PUBLIC}): run benchmarks/get_effects.sh"
#: the runtime's codes for a rejected file and cgpy's for the same complaint
RUNTIME_CODES = {"C1008": {"E1001", "E1204", "E1209"}}

GAME = "callumhay+biffbamblammogame/resources/shaders/"
#: techniques whose textures the test gives (the game's own are not in the shaders folder)
DRAWN = [
    *((GAME + "Bloom.cgfx", t) for t in ("BloomFilter", "CompositeBloom")),
    *((GAME + "BossWeakpoint.cgfx", t) for t in ("Basic", "Textured")),
    *((GAME + "CelOutlines.cgfx", t)
      for t in ("CelOutlines", "CelOutlinesOnly", "ComposeOutlinesWithScene")),
    *((GAME + "GaussianBlur.cgfx", f"GaussianBlur{n}x{n}") for n in (3, 5, 7)),
    (GAME + "Greyscale.cgfx", "Greyscale"),
    *((GAME + "Phong.cgfx", t) for t in ("BasicBG", "BasicFG", "BasicFGNoOutline", "TexturedBG",
                                         "TexturedFG", "TexturedFGNoOutline")),
    *((GAME + f"{n}.cgfx", n) for n in ("PostBulletTime", "PostDeath", "PostTutorialAttention",
                                         "PostUberIntense")),
    *((GAME + "Prism.cgfx", t) for t in ("Prism", "PrismShine", "Ice")),
    (GAME + "SimpleColour.cgfx", "Basic"),
    (GAME + "Skybox.cgfx", "Skybox"),
    (GAME + "not_in_use/MotionBlurAndAfterImage.cgfx", "AfterImage"),
]  # fmt: skip
#: where cgpy's GPU picture is not the runtime's yet, and what is known
RUNTIME_DIFFERS = {
    (GAME + "Prism.cgfx", "Prism"): "a mipmapped lookup at screen-space coordinates: at "
    "64x64, 18 of 1171 pixels (1.5%) over 2 levels, at the test texture's sharp edges (within "
    "tolerance at 96x96); the NumPy backend agrees with the GPU",
    (GAME + "Prism.cgfx", "PrismShine"): "as Prism",
}


def _path(name: str) -> Path:
    path = PUBLIC / name
    if not path.is_file():
        pytest.skip(SKIP)
    return path


@pytest.mark.parametrize("name", sorted(RECORDED))
def test_public_effect_verdict_matches_the_runtime(name: str):
    expected = RECORDED[name]
    try:
        compiled = cgpy.api.compile_effect(_path(name))
    except CgError as e:
        assert expected["effect"] == "fail", e.render()
        assert e.diagnostics[0].code in RUNTIME_CODES[expected["error"]], e.render()
        return
    assert expected["effect"] == "ok", f"the runtime rejects it ({expected['error']})"
    found = {t.name or "": t.valid for t in compiled.effect.techniques}
    assert found == expected["techniques"]


def test_the_drawn_techniques_are_valid_ones():
    for name, technique in DRAWN:
        assert RECORDED[name]["techniques"][technique] is True, (name, technique)


def _scene(path: Path, tmp_path: Path):
    from cgpy.runtime.host.params import TextureSpec
    from cgpy.runtime.host.scene import Scene
    from cgpy.runtime.host.state import Camera

    image = tmp_path / "checker.png"
    a = np.indices((64, 64)).sum(0) // 8 % 2
    ramp = (np.arange(64)[None, :] * 4).repeat(64, 0)
    Image.fromarray(np.stack([a * 200 + 30, 255 - a * 150, ramp], -1).astype(np.uint8)).save(image)
    compiled = cgpy.api.compile_effect(path)
    textures = {p.name: TextureSpec(str(image)) for p in compiled.effect.parameters
                if p.type == "sampler2D"}  # fmt: skip
    camera = Camera(rotate_y=25.0, rotate_x=20.0)
    return compiled, Scene(size=(64, 64), camera=camera, source=str(path), textures=textures)


def _draw(gl_context, tmp_path, name, technique, other):
    from cgpy.runtime.gpu.gl import GPUEffectRenderer
    from cgpy.runtime.host.effect import plan_effect
    from cgpy.tools.compare import compare

    compiled, scene = _scene(_path(name), tmp_path)
    plan = plan_effect(compiled, technique)
    gpu = GPUEffectRenderer(scene, plan, ctx=gl_context)
    second = other(scene, plan, gpu.mesh)
    try:
        frame = next(iter(gpu.frames()))
        g, o = gpu.render_result(frame), second.render_result(frame)
    finally:
        second.release()
        gpu.release()
    m = compare(g.image[::-1], o.image[::-1], g.coverage[::-1], o.coverage[::-1])
    assert m.covered > 100, "nothing drawn: the technique tests nothing"
    return m


IDS = [f"{Path(n).stem}-{t}" for n, t in DRAWN]


@pytest.mark.gl
@pytest.mark.parametrize("name, technique", DRAWN, ids=IDS)
def test_public_technique_draws_alike_on_both_backends(gl_context, tmp_path, name, technique):
    from cgpy.runtime.cpu.runner import CPUEffectRenderer

    m = _draw(gl_context, tmp_path, name, technique,
              lambda scene, plan, mesh: CPUEffectRenderer(scene, plan, mesh=mesh))  # fmt: skip
    assert m.passes(0.001, 0.999, levels=1), m.summary()


def _oracle_case(name: str, technique: str):
    why = RUNTIME_DIFFERS.get((name, technique))
    marks = [pytest.mark.xfail(reason=why, strict=True)] if why else []
    return pytest.param(name, technique, marks=marks, id=f"{Path(name).stem}-{technique}")


@pytest.mark.gl
@pytest.mark.parametrize("name, technique", [_oracle_case(n, t) for n, t in DRAWN])
def test_public_technique_agrees_with_the_runtime(gl_context, tmp_path, name, technique):
    from cgpy.oracle import open_oracle
    from cgpy.oracle.cg_runtime import unavailable_reason

    if unavailable_reason() is not None:
        pytest.skip(f"the Cg runtime cannot run here: {unavailable_reason()}")
    m = _draw(
        gl_context,
        tmp_path,
        name,
        technique,
        lambda scene, plan, mesh: open_oracle("cg-runtime", scene, mesh=mesh, effect=plan),
    )
    assert m.passes(0.001, 0.99, levels=2), m.summary()


@pytest.mark.slow
def test_recorded_public_verdicts_are_the_runtime_s():
    from cgpy.oracle.cg_runtime import unavailable_reason

    if unavailable_reason() is not None:
        pytest.skip(f"the Cg runtime cannot run here: {unavailable_reason()}")
    if not PUBLIC.is_dir():
        pytest.skip(SKIP)
    from runtime import verdicts

    assert verdicts(sorted(PUBLIC.rglob("*.cgfx")), base=PUBLIC) == RECORDED
