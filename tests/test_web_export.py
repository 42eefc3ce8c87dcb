"""``cgpy export --html``: the page's data, the command, and the page in headless Chromium.

The browser tests open exported pages in Debian's chromium (WebGL2 on SwiftShader, through
Playwright: ``helpers.browser``) and skip with the reason where it is missing; CI installs it.
The page's canvas, read back, must match ``cgpy run`` of the same scene (within 2 levels on
at least 99% of pixels); its state matrices, computed in JavaScript, must be the Python's.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers.browser import canvas_pixels, open_browser, open_page
from project_paths import ROOT

from cgpy.cli.main import main as cgpy_main
from cgpy.formats.html import page_document, render_page, write_page
from cgpy.formats.html.controls import control_for, default_range, hints
from cgpy.formats.html.document import state_values
from cgpy.runtime.host.animation import scene_frames
from cgpy.runtime.host.params import compile_programs, scene_bindings
from cgpy.runtime.host.scene import Scene, load_scene
from cgpy.runtime.host.state import Camera

LAB = ROOT / "examples" / "lab5"
SCENES = sorted(LAB.glob("*.toml"))
#: the default run's slice: a state-matrix scene with a normalised light, and a textured one
DEFAULT = {"task4_cook_torrance", "task6_normal_map"}


def _programs(scene: Scene):
    vertex, fragment, _ = compile_programs(
        scene.vertex, scene.fragment, scene.vertex_entry, scene.fragment_entry
    )
    return vertex, fragment


def _export(scene_path: Path, out: Path) -> tuple[Scene, dict]:
    scene = load_scene(scene_path)
    document, _ = page_document(scene, *_programs(scene))
    write_page(out, document)
    return scene, document


def _cgpy_run(scene: Scene) -> np.ndarray:
    """What ``cgpy run`` draws for the scene's first frame (its default backend choice)."""
    from cgpy.runtime.backend import open_renderer
    from cgpy.runtime.options import RenderOptions

    renderer = open_renderer(RenderOptions(), scene, *_programs(scene))
    try:
        return renderer.render(next(iter(renderer.frames())))
    finally:
        renderer.release()


def _agreement(a: np.ndarray, b: np.ndarray) -> float:
    """The share of pixels whose RGB differ by at most 2 levels (the canvas is opaque)."""
    d = np.abs(a[..., :3].astype(int) - b[..., :3].astype(int)).max(axis=2)
    return float(np.mean(d <= 2))


# ----------------------------------------------------------------------------- no browser


def test_state_plan_gives_what_cgpy_run_binds():
    scene = load_scene(LAB / "task4_cook_torrance.toml")
    vertex, fragment = _programs(scene)
    document, _ = page_document(scene, vertex, fragment)
    bound = {b.var.cg_name: b.value for b in scene_bindings(
        scene, (vertex, fragment), next(iter(scene_frames(scene)))).uniforms}  # fmt: skip
    states = [u for u in document["passes"][0]["uniforms"] if "state" in u]
    assert {u["cg"] for u in states} == {"modelViewProj", "modelView", "modelViewIT"}
    for u in states:
        np.testing.assert_allclose(
            state_values(u["state"], scene.camera, scene.size), bound[u["cg"]], atol=1e-12
        )
    light = next(u for u in document["passes"][0]["uniforms"] if u["cg"] == "lightDir")
    assert light["normalize"] and light["start"] == [1.0, 1.0, 1.0]
    np.testing.assert_allclose(light["value"], np.ones(3) / np.sqrt(3))


def test_page_is_one_file_with_nothing_to_fetch(tmp_path: Path):
    scene, document = _export(LAB / "task6_normal_map.toml", tmp_path / "page.html")
    text = (tmp_path / "page.html").read_text(encoding="utf-8")
    assert text.startswith("<!DOCTYPE html>")
    for fetch in ('src="http', "src='http", 'href="http', "<link", "import(", "fetch("):
        assert fetch not in text
    assert document["textures"] and document["textures"][0]["png"].startswith("iVBORw0KGgo")
    assert "</script>" not in render_page(
        {**document, "title": "x</script><b>"}
    ).split('id="cgpy-data">')[1].split("</script>")[0]
    assert (tmp_path / "page.html").stat().st_size < 3_000_000


@pytest.mark.parametrize(
    ("source", "name", "want"),
    [
        ("uniform float gain <float UIMin = 0.5; float UIMax = 4.0; string UIName = \"Gain\";>"
         " = 1.0;", "gain", {"min": 0.5, "max": 4.0, "label": "Gain"}),
        ('#pragma parameter WARP "Warp amount" 0.1 0.0 0.5 0.01\nuniform float WARP;',
         "WARP", {"min": 0.0, "max": 0.5, "step": 0.01, "label": "Warp amount"}),
        ("uniform float shininess;", "shininess", {"min": 0.0, "max": 50.0}),
    ],
)  # fmt: skip
def test_slider_ranges_come_from_annotations_pragmas_or_the_value(source, name, want):
    value = 20.0 if name == "shininess" else 1.0 if name == "gain" else 0.1
    control = control_for(name, "float", [value], sources=[source])
    assert control is not None and control["type"] == "slider"
    for key, expected in want.items():
        assert control[key] == pytest.approx(expected) if key != "label" else expected


def test_controls_for_colours_directions_and_ints():
    assert control_for("diffuseColor", "float", [0.8, 0.2, 0.1], sources=[])["type"] == "colour"
    assert hints(["uniform float3 c <string UIWidget = \"Color\";>;"], "c").colour
    assert default_range([1.0, 1.0, 1.0], signed=True) == (-2.0, 2.0)
    assert default_range([0.5, -0.25], signed=False) == (-1.0, 1.0)
    assert default_range([3.0], signed=False) == (0.0, 10.0)
    assert control_for("count", "int", [3.0], sources=[])["step"] == 1
    assert control_for("m", "float", [0.0] * 16, sources=[]) is None  # matrices stay fixed


def test_cli_writes_the_page(tmp_path: Path, capsys):
    out = tmp_path / "t4.html"
    rc = cgpy_main(["export", str(LAB / "task4_cook_torrance.toml"), "--html", str(out),
                    "--rotate-y", "30", "--uniform", "kd=0.7"])  # fmt: skip
    assert rc == 0, capsys.readouterr().err
    assert "wrote" in capsys.readouterr().out
    text = out.read_text(encoding="utf-8")
    assert '"rotate_y":30.0' in text and '"start":[0.7]' in text


def test_a_broken_effect_is_a_compile_error(tmp_path: Path, capsys):
    # effects export since issue 17 (tests/test_web_export_effect.py); one that does not
    # compile is located, and nothing is written
    source = tmp_path / "shader.cgfx"
    source.write_text("shaders = 1\n")
    rc = cgpy_main(["export", str(source), "--html", str(tmp_path / "out.html")])
    err = capsys.readouterr().err
    assert rc == 1 and "shader.cgfx:1:" in err
    assert "Traceback" not in err and not (tmp_path / "out.html").exists()


def test_unwritable_page_is_an_error(tmp_path: Path, capsys):
    rc = cgpy_main(["export", str(LAB / "task1_polygon.toml"),
                    "--html", str(tmp_path / "no" / "such" / "out.html")])  # fmt: skip
    err = capsys.readouterr().err
    assert rc == 1 and "E3051" in err and "Traceback" not in err


def test_export_needs_html(capsys):
    with pytest.raises(SystemExit) as e:
        cgpy_main(["export", str(LAB / "task1_polygon.toml")])
    assert e.value.code == 2 and "--html" in capsys.readouterr().err


# ----------------------------------------------------------------------------- in a browser


@pytest.fixture(scope="module")
def browser():
    with open_browser() as b:
        yield b


def _scene_params():
    for path in SCENES:
        marks = () if path.stem in DEFAULT else (pytest.mark.slow,)
        yield pytest.param(path, id=path.stem, marks=marks)


@pytest.mark.parametrize("scene_path", list(_scene_params()))
def test_canvas_matches_cgpy_run(browser, tmp_path: Path, scene_path: Path):
    scene, _ = _export(scene_path, tmp_path / "page.html")
    page = open_page(browser, tmp_path / "page.html", "?embed")
    try:
        assert page.evaluate("window.cgpyPage.error") is None
        assert page.cgpy_errors == []
        got = canvas_pixels(page)
        want = _cgpy_run(scene)
        assert got.shape == want.shape
        share = _agreement(got, want)
        assert share >= 0.99, f"{scene_path.stem}: only {share:.2%} of pixels within 2 levels"
    finally:
        page.close()


CAMERAS = [
    Camera(),
    Camera(eye=(0.0, 0.0, 5.0), rotate_x=15.0),
    Camera(eye=(1.5, 2.0, 3.0), center=(0.1, -0.2, 0.3), up=(0.2, 1.0, 0.1), fov=60.0,
           near=0.5, far=40.0, rotate_y=-37.5, rotate_x=123.0),  # fmt: skip
    Camera(eye=(0.0, 6.0, 0.5), fov=30.0, rotate_y=200.0),
]


def test_state_matrices_in_javascript_are_the_pythons(browser, tmp_path: Path):
    scene, document = _export(LAB / "task4_cook_torrance.toml", tmp_path / "page.html")
    scene = scene.with_overrides(size=(640, 480))
    document, _ = page_document(scene, *_programs(scene))
    write_page(tmp_path / "wide.html", document)
    vertex, fragment = _programs(scene)
    page = open_page(browser, tmp_path / "wide.html")
    try:
        for camera in CAMERAS:
            got = page.evaluate(
                "c => window.cgpyPage.stateValues(c)",
                {"eye": camera.eye, "center": camera.center, "up": camera.up, "fov": camera.fov,
                 "near": camera.near, "far": camera.far, "rotate_y": camera.rotate_y,
                 "rotate_x": camera.rotate_x},
            )  # fmt: skip
            frame = next(iter(scene_frames(scene.with_overrides(
                camera={k: getattr(camera, k) for k in ("eye", "center", "up", "fov", "near",
                                                        "far", "rotate_y", "rotate_x")}))))
            bound = {b.var.cg_name: b.value
                     for b in scene_bindings(scene, (vertex, fragment), frame).uniforms}
            assert set(got) == {"modelViewProj", "modelView", "modelViewIT"}
            for name, values in got.items():
                np.testing.assert_allclose(values, bound[name], rtol=1e-12, atol=1e-12,
                                           err_msg=f"{name} at {camera}")  # fmt: skip
    finally:
        page.close()


def test_dragging_turns_the_object(browser, tmp_path: Path):
    _export(LAB / "task3_phong.toml", tmp_path / "page.html")
    page = open_page(browser, tmp_path / "page.html")
    try:
        before = canvas_pixels(page)
        box = page.locator("canvas").bounding_box()
        x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        page.mouse.move(x, y)
        page.mouse.down()
        page.mouse.move(x + 60, y + 20, steps=5)
        page.mouse.up()
        camera = page.evaluate("window.cgpyPage.camera")
        assert camera["rotate_y"] == pytest.approx(30.0)
        after = canvas_pixels(page)
        assert _agreement(before, after) < 0.95
        page.click("#reset")
        assert _agreement(before, canvas_pixels(page)) == 1.0
    finally:
        page.close()


def test_a_slider_changes_the_picture(browser, tmp_path: Path):
    _export(LAB / "task4_cook_torrance.toml", tmp_path / "page.html")
    page = open_page(browser, tmp_path / "page.html")
    try:
        before = canvas_pixels(page)
        page.locator('input[type=range][data-uniform="kd"]').fill("1")
        assert page.evaluate(
            "window.cgpyPage.doc.passes[0].uniforms.find(u => u.cg === 'kd').current"
        ) == [1.0]
        assert _agreement(before, canvas_pixels(page)) < 0.95
        assert "--uniform kd=1" in page.locator("#command").inner_text()
    finally:
        page.close()


def test_embed_shows_only_the_canvas(browser, tmp_path: Path):
    _export(LAB / "task1_polygon.toml", tmp_path / "page.html")
    page = open_page(browser, tmp_path / "page.html", "?embed")
    try:
        box = page.locator("canvas").bounding_box()
        assert (box["x"], box["y"], box["width"], box["height"]) == (0, 0, 512, 512)
        for hidden in (".panel", ".bar", "#reset"):
            assert not page.locator(hidden).is_visible()
    finally:
        page.close()


def test_without_webgl2_the_page_says_so(browser, tmp_path: Path):
    _export(LAB / "task1_polygon.toml", tmp_path / "page.html")
    stub = """
        const original = HTMLCanvasElement.prototype.getContext;
        HTMLCanvasElement.prototype.getContext = function (kind, ...rest) {
            return kind === "webgl2" ? null : original.call(this, kind, ...rest);
        };
    """
    page = open_page(browser, tmp_path / "page.html", init_script=stub)
    try:
        assert page.evaluate("window.cgpyPage.ready") is False
        error = page.locator("#error")
        assert error.is_visible() and "needs WebGL2" in error.inner_text()
        assert not page.locator("canvas").is_visible()
        assert page.locator("#source").inner_text().strip()  # the sources are still there
    finally:
        page.close()


def test_chromium_without_webgl_shows_the_message(tmp_path: Path):
    _export(LAB / "task1_polygon.toml", tmp_path / "page.html")
    with open_browser(("--disable-webgl",)) as b:
        page = open_page(b, tmp_path / "page.html")
        assert "needs WebGL2" in page.locator("#error").inner_text()


@pytest.mark.parametrize("scene_name", ["task2_lambert_spin", "task6_orbit"])
def test_animation_frames_match_cgpy_run(browser, tmp_path: Path, scene_name: str):
    """Frame k of the page (Play steps through them) is ``cgpy run``'s frame k: the object
    spun (task 2) or the light turned about the view axis (task 6)."""
    from cgpy.runtime.backend import open_renderer
    from cgpy.runtime.options import RenderOptions

    scene, document = _export(LAB / f"{scene_name}.toml", tmp_path / "page.html")
    assert document["animation"]["frames"] > 3
    page = open_page(browser, tmp_path / "page.html", "?embed")
    renderer = open_renderer(RenderOptions(), scene, *_programs(scene))
    try:
        frames = list(renderer.frames())
        for k in (1, 3):
            page.evaluate(f"window.cgpyPage.frame = {k}")
            share = _agreement(canvas_pixels(page), renderer.render(frames[k]))
            assert share >= 0.99, f"{scene_name} frame {k}: only {share:.2%} within 2 levels"
        page.evaluate("window.cgpyPage.frame = 0")
        assert _agreement(canvas_pixels(page), renderer.render(frames[1])) < 0.99
    finally:
        renderer.release()
        page.close()


def test_values_that_are_not_finite_survive_json(browser, tmp_path: Path):
    out = tmp_path / "page.html"
    rc = cgpy_main(["export", str(LAB / "task4_cook_torrance.toml"), "--html", str(out),
                    "--uniform", "ks=inf"])  # fmt: skip
    assert rc == 0
    page = open_page(browser, out)
    try:
        ks = page.evaluate(
            "String(window.cgpyPage.doc.passes[0].uniforms.find(u => u.cg === 'ks').current)"
        )
        assert ks == "Infinity" and page.evaluate("window.cgpyPage.error") is None
        assert page.locator('input[data-uniform="ks"]').count() == 0  # no slider to infinity
    finally:
        page.close()


def test_the_example_page_in_docs_draws():
    """docs/examples/ keeps an exported page (linked from the README); it still opens and
    draws the teapot (re-export it when the page changes: docs/web_export.md)."""
    html = ROOT / "docs" / "examples" / "task4_cook_torrance.html"
    assert html.stat().st_size < 3_000_000
    with open_browser() as b:
        page = open_page(b, html, "?embed")
        assert page.evaluate("window.cgpyPage.error") is None and page.cgpy_errors == []
        pixels = canvas_pixels(page)
        # the clear colour (0, 0, 0.3) has no red; the grey teapot covers a good part
        assert np.mean(pixels[..., 0] > 0) > 0.1
