"""``cgpy export EFFECT.cgfx --html``: a CgFX technique as one web page, in headless Chromium.

The fixture effect (examples/effects/toon_outline.cgfx: a textured body, an outline from the
culled front faces of an inflated copy, an additive rim) exports; the page's canvas, read back
at the export's camera, matches ``cgpy run`` of the effect within 2 levels on >= 99% of
pixels; a slider changes the picture; an unknown --technique is an error with nothing written.
Sizes are small to keep CI fast: 64x64, and 256x256 for the match, where a pixel covers
fewer texels (at 64x64 the mipmapped wood texture and the toon bands' floor() land on
different texels and bands in SwiftShader and llvmpipe at ~3% of pixels, the page's state
handling aside).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers.browser import canvas_pixels, open_browser, open_page
from PIL import Image
from project_paths import ROOT

from cgpy.cli.main import main as cgpy_main

EFFECT = ROOT / "examples" / "effects" / "toon_outline.cgfx"


def _export(out: Path, capsys, *extra: str, size: str = "64x64") -> str:
    rc = cgpy_main(["export", str(EFFECT), "--html", str(out), "--size", size, *extra])
    captured = capsys.readouterr()
    assert rc == 0, captured.err
    return captured.out + captured.err


def _run(out: Path, capsys, *extra: str, size: str = "64x64") -> np.ndarray:
    """``cgpy run`` of the effect: RGBA, bottom row first (as the page's read-back)."""
    rc = cgpy_main(["run", str(EFFECT), "-o", str(out), "--size", size, *extra])
    assert rc == 0, capsys.readouterr().err
    capsys.readouterr()
    return np.asarray(Image.open(out).convert("RGBA"))[::-1]


def _agreement(a: np.ndarray, b: np.ndarray) -> float:
    d = np.abs(a[..., :3].astype(int) - b[..., :3].astype(int)).max(axis=2)
    return float(np.mean(d <= 2))


def test_document_holds_every_pass_with_its_states(tmp_path: Path, capsys):
    import json

    text = _export(tmp_path / "page.html", capsys)
    assert "3 passes" in text
    page = (tmp_path / "page.html").read_text(encoding="utf-8")
    data = json.loads(page.split('id="cgpy-data">')[1].split("</script>")[0].replace("<\\/", "</"))
    names = [p["name"] for p in data["passes"]]
    assert names == ["body", "outline", "rim"]
    outline, rim = data["passes"][1]["state"], data["passes"][2]["state"]
    assert outline["cull_face"] and outline["cull_mode"] == "FRONT"
    assert outline["front_face"] == "CW"
    assert rim["blend"] and rim["blend_func"][:2] == ["SRC_ALPHA", "ONE"] and not rim["depth_mask"]
    wvp = [u for p in data["passes"] for u in p["uniforms"] if u["cg"] == "WorldViewProj"]
    assert len(wvp) == 3 and all(u["state"]["matrix"] == "SAS_WORLDVIEWPROJECTION" for u in wvp)
    bands = next(u for u in data["passes"][0]["uniforms"] if u["cg"] == "Bands")
    assert bands["param"] == "Bands"
    assert (bands["control"]["min"], bands["control"]["max"]) == (1, 8)
    assert data["textures"] and data["textures"][0]["png"].startswith("iVBORw0KGgo")
    assert "technique ToonOutline" in data["sources"][0]["text"]


def test_unknown_technique_is_an_error_and_writes_nothing(tmp_path: Path, capsys):
    out = tmp_path / "page.html"
    rc = cgpy_main(["export", str(EFFECT), "--html", str(out), "--technique", "Nope"])
    err = capsys.readouterr().err
    assert rc == 1 and "E3724" in err and "toon_outline.cgfx" in err and "Nope" in err
    assert "Traceback" not in err and not out.exists()


def test_frames_are_refused(tmp_path: Path, capsys):
    out = tmp_path / "page.html"
    rc = cgpy_main(["export", str(EFFECT), "--html", str(out), "--frames", "3"])
    err = capsys.readouterr().err
    assert rc == 1 and "E3790" in err and not out.exists()


@pytest.fixture(scope="module")
def browser():
    with open_browser() as b:
        yield b


def test_canvas_matches_cgpy_run(browser, tmp_path: Path, capsys):
    _export(tmp_path / "page.html", capsys, size="256x256")
    want = _run(tmp_path / "run.png", capsys, size="256x256")
    page = open_page(browser, tmp_path / "page.html", "?embed")
    try:
        assert page.evaluate("window.cgpyPage.error") is None
        assert page.cgpy_errors == []
        got = canvas_pixels(page)
        assert got.shape == want.shape
        assert len(np.unique(got[..., :3].reshape(-1, 3), axis=0)) > 8  # a picture, not a clear
        share = _agreement(got, want)
        assert share >= 0.99, f"only {share:.2%} of pixels within 2 levels"
    finally:
        page.close()


def test_a_slider_changes_the_picture(browser, tmp_path: Path, capsys):
    _export(tmp_path / "page.html", capsys)
    page = open_page(browser, tmp_path / "page.html")
    try:
        before = canvas_pixels(page)
        page.locator('input[type=range][data-uniform="OutlineWidth"]').fill("0.2")
        page.evaluate("window.cgpyPage.draw()")
        after = canvas_pixels(page)
        assert np.mean(np.any(before != after, axis=2)) > 0.01
        assert "--uniform OutlineWidth=0.2" in page.locator("#command").inner_text()
    finally:
        page.close()


def test_polygon_mode_is_a_note_in_the_output_and_the_page(tmp_path: Path, capsys):
    source = EFFECT.read_text(encoding="utf-8").replace(
        "        BlendEnable = true;", "        BlendEnable = true;\n"
        "        PolygonMode = int2(FrontAndBack, Line);")  # fmt: skip
    effect = tmp_path / "lines.cgfx"
    effect.write_text(source, encoding="utf-8")
    wood = str(ROOT / "examples" / "textures" / "wood.png")
    out = tmp_path / "page.html"
    rc = cgpy_main(["export", str(effect), "--html", str(out), "--size", "64x64",
                    "--texture", f"WoodTexture={wood}"])  # fmt: skip
    err = capsys.readouterr().err
    assert rc == 0, err
    assert "note: pass 'rim': PolygonMode LINE has no WebGL2 equivalent" in err
    assert "PolygonMode LINE has no WebGL2 equivalent" in out.read_text(encoding="utf-8")


def test_dragging_turns_the_object(browser, tmp_path: Path, capsys):
    _export(tmp_path / "page.html", capsys)
    page = open_page(browser, tmp_path / "page.html")
    try:
        before = canvas_pixels(page)
        box = page.locator("canvas").bounding_box()
        x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        page.mouse.move(x, y)
        page.mouse.down()
        page.mouse.move(x + 40, y, steps=4)
        page.mouse.up()
        assert page.evaluate("window.cgpyPage.camera.rotate_y") != 0
        page.evaluate("window.cgpyPage.draw()")
        assert np.mean(np.any(before != canvas_pixels(page), axis=2)) > 0.01
    finally:
        page.close()


def test_sas_matrices_in_javascript_are_the_pythons(browser, tmp_path: Path, capsys):
    import json

    from cgpy.runtime.host.sas import SasFrame, sas_entry, sas_value
    from cgpy.runtime.host.state import Camera

    _export(tmp_path / "page.html", capsys, "--rotate-y", "30", "--rotate-x", "-20")
    text = (tmp_path / "page.html").read_text(encoding="utf-8")
    data = json.loads(text.split('id="cgpy-data">')[1].split("</script>")[0].replace("<\\/", "</"))
    semantics = {"WorldViewProj": "WorldViewProjection", "WorldIT": "WorldInverseTranspose",
                 "World": "World", "ViewInv": "ViewInverse"}  # fmt: skip
    frame = SasFrame(Camera(rotate_y=30.0, rotate_x=-20.0), 64, 64)
    page = open_page(browser, tmp_path / "page.html")
    try:
        got = page.evaluate("window.cgpyPage.stateValues()")
        checked = 0
        for p in data["passes"]:
            for u in p["uniforms"]:
                if "state" in u:
                    want = sas_value(sas_entry(semantics[u["cg"]]), frame)
                    np.testing.assert_allclose(got[u["name"]], want, atol=1e-9)
                    checked += 1
        assert checked == 7
    finally:
        page.close()
