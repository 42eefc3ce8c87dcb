"""``cgpy debug`` and the NumPy backend's tracing mode: traces agree with both renderers, show a
planted bug on its line and point a NaN at the line that made it."""

from __future__ import annotations

import functools
import json
import math
from pathlib import Path

import numpy as np
import pytest
from project_paths import ROOT

from cgpy.cli.main import main as cli_main
from cgpy.runtime.cpu.pipeline import to_unorm8
from cgpy.runtime.cpu.runner import CPUSceneRenderer
from cgpy.runtime.host.params import compile_programs
from cgpy.runtime.host.scene import Scene, load_scene
from cgpy.tools.debug.driver import StageTrace, trace_pixels
from cgpy.tools.debug.report import to_json, trace_text

LAB_SCENES = sorted((ROOT / "examples" / "lab5").glob("*.toml"))
LAB = ROOT / "shaders_cg" / "lab5"


def _programs(scene: Scene):
    vertex, fragment, _ = compile_programs(
        scene.vertex, scene.fragment, scene.vertex_entry, scene.fragment_entry
    )
    return vertex, fragment


def _pixel(scene: Scene) -> tuple[int, int]:
    """A pixel the object covers: the centre, nudged for the scenes that leave it empty."""
    w, h = scene.size
    return w // 2 + 3, h // 2 - 5


@functools.cache
def _lab(path: Path, model: str = "llvmpipe"):
    scene = load_scene(path)
    vertex, fragment = _programs(scene)
    x, y = _pixel(scene)
    [trace] = trace_pixels(scene, vertex, fragment, [(x, y)], gpu=False, gpu_model=model)
    renderer = CPUSceneRenderer(scene, vertex, fragment, gpu_model=model)
    try:
        full = renderer.render(next(iter(renderer.frames())))[::-1]  # top row first
    finally:
        renderer.release()
    return scene, vertex, fragment, trace, full


def _final_color(data: dict) -> list[float]:
    """The colour the fragment trace's last return of main gives (COLOR0)."""
    ret = [
        s for s in data["fragment"]["steps"] if s["kind"] == "return" and s["function"] == "main"
    ]
    values = list(ret[-1]["writes"].values())
    values += [x for v in values if isinstance(v, dict) for x in v.values()]  # a struct
    colors = [v for v in values if isinstance(v, list) and len(v) == 4]
    return colors[0]


@pytest.mark.parametrize("path", LAB_SCENES, ids=lambda p: p.stem)
def test_lab_trace_matches_the_cpu_frame(path: Path) -> None:
    scene, _, _, trace, full = _lab(path)
    x, y = trace.pixel
    data = json.loads(json.dumps(to_json(trace)))
    assert data["fragment"] is not None, f"{path.stem}: pixel {x},{y} is background"
    rgba = to_unorm8(np.asarray(_final_color(data), np.float32))
    assert list(rgba) == list(full[y, x]) == data["color"]
    assert len(data["vertex"]) == 3 and all(v["steps"] for v in data["vertex"])
    assert data["primitive"]["depth_test"]["covered"] >= 1
    bary = data["primitive"]["perspective"]
    assert math.isclose(sum(bary), 1.0, rel_tol=1e-9) and min(bary) >= -1e-6


@pytest.mark.parametrize("path", LAB_SCENES, ids=lambda p: p.stem)
def test_lab_trace_matches_the_gpu(path: Path, gl_context) -> None:
    from cgpy.backends.numpy.driver_models import model_for_renderer
    from cgpy.tools.debug.driver import gpu_pixels

    # the trace as the NumPy backend draws for this GPU's driver (llvmpipe in CI)
    model = model_for_renderer(str(gl_context.info["GL_RENDERER"]))
    scene, vertex, fragment, trace, _ = _lab(path, model)
    [gpu] = gpu_pixels(scene, vertex, fragment, [trace.pixel])
    assert gpu is not None
    assert trace.color == gpu


# ----------------------------------------------------------------------------- planted bugs


def _trace_pair(tmp_path: Path, vertex: str | Path, fragment_text: str, pixel=(256, 250)):
    frag = tmp_path / "fragment.cg"
    frag.write_text(fragment_text)
    scene = load_scene(ROOT / "examples" / "lab5" / "task4_cook_torrance.toml")
    scene = scene.with_overrides(vertex=str(vertex), fragment=str(frag))
    v, f = _programs(scene)
    [trace] = trace_pixels(scene, v, f, [pixel], gpu=False)
    return to_json(trace)


def _step(data: dict, line: int) -> dict:
    [s] = [s for s in data["fragment"]["steps"] if s["line"] == line and s["kind"] == "step"]
    return s


def test_a_missing_normalize_shows_on_its_line(tmp_path: Path) -> None:
    good = (LAB / "task4_fragment.cg").read_text()
    line = good.splitlines().index("    float3 H = normalize(L + E);") + 1
    bad = good.replace("float3 H = normalize(L + E);", "float3 H = L + E;")
    fixed = _trace_pair(tmp_path, LAB / "task4_vertex.cg", good)
    planted = _trace_pair(tmp_path, LAB / "task4_vertex.cg", bad)
    h_good = np.asarray(_step(fixed, line)["writes"]["H"])
    h_bad = np.asarray(_step(planted, line)["writes"]["H"])
    assert _step(planted, line)["source"] == "float3 H = L + E;"
    assert _step(planted, line)["types"] == {"H": "float3"}
    assert abs(np.linalg.norm(h_good) - 1) < 1e-5
    assert np.linalg.norm(h_bad) > 1.2  # the half vector left unnormalised, on its line
    # the lines before it agree: the bug starts here
    for s_good, s_bad in zip(
        fixed["fragment"]["steps"], planted["fragment"]["steps"], strict=False
    ):
        if s_good["line"] == line:
            break
        assert s_good["writes"] == s_bad["writes"]
    assert planted["color_float"] != fixed["color_float"]


def test_a_nan_points_at_its_line(tmp_path: Path) -> None:
    text = """float4 main(float3 normal : TEXCOORD0, uniform float kd, uniform float3 lightDir,
            uniform float ks, uniform float m, uniform float n) : COLOR
{
    float3 N = normalize(normal);
    float s = -abs(N.z) - 1.0;
    float r = sqrt(s);
    float c = saturate(r + kd);
    return float4(c, c, c, 1.0);
}
"""
    data = _trace_pair(tmp_path, LAB / "task4_vertex.cg", text)
    nf = data["fragment"]["nonfinite"]
    assert nf["line"] == 6 and nf["variable"] == "r" and nf["value"] == "NaN"
    assert nf["source"] == "float r = sqrt(s);"
    assert nf["operands"]["s"] < -1.0
    assert data["color"][:3] == [0, 0, 0]  # saturate(NaN) is 0 on llvmpipe


def test_stability_scene_nan_trace(tmp_path: Path) -> None:
    scene = load_scene(ROOT / "examples" / "stability" / "pow_zero.toml")
    v, f = _programs(scene)
    [trace] = trace_pixels(scene, v, f, [(117, 83)], gpu=False)
    nf = to_json(trace)["fragment"]["nonfinite"]
    assert nf["line"] == 16 and nf["variable"] == "I"
    assert nf["operands"]["shininess"] == 0.0


# ----------------------------------------------------------------------------- the tracer

_CONTROL = """void split(float v, out float lo, out float hi)
{
    lo = floor(v);
    hi = v - lo;
}

float4 main(float2 uv : TEXCOORD0, uniform sampler2D tex) : COLOR
{
    float acc = 0.0;
    for (int i = 0; i < 3; i++) {
        acc += uv.x;
    }
    float lo, hi;
    split(acc, lo, hi);
    if (uv.y > 0.5) {
        discard;
    } else {
        acc = ddx(uv.x);
    }
    float4 t = tex2D(tex, uv);
    return float4(acc, lo, hi, t.r);
}
"""


def _run_control(lanes_uv: np.ndarray, lane: int):
    from cgpy.api import compile as cg_compile
    from cgpy.backends.numpy.backend import emit, load
    from cgpy.backends.numpy.texture import Texture
    from cgpy.backends.numpy.trace import Tracer

    c = cg_compile(_CONTROL, stage="fragment")
    assert "ctx.trace" not in emit(c.ir)  # the normal mode has no hooks
    prog = load(c.ir, sources=c.sources, trace=True)
    image = np.zeros((2, 2, 4), np.float32)
    image[..., 0] = [[0.25, 0.5], [0.75, 1.0]]
    tex = Texture.from_image(image, filter="nearest", wrap="repeat")
    tracer = Tracer(prog.trace_sites, [lane])
    uv = np.zeros((4, 4), np.float32)
    uv[:, :2] = lanes_uv
    out = prog.run_fragment({"TEXCOORD0": uv}, {}, textures={"tex": tex}, tracer=tracer)
    return tracer, out


def test_the_tracer_follows_loops_branches_calls_and_lookups() -> None:
    uv = np.array([[0.1, 0.2], [0.3, 0.2], [0.1, 0.9], [0.3, 0.9]], np.float32)
    tracer, out = _run_control(uv, 0)
    events = tracer.events[0]
    kinds = [(e.site.kind, e.site.span.line) for e in events]
    assert [e.iteration for e in events if e.site.kind == "loop"] == [0, 1, 2]
    accs = [e.values["acc"] for e in events if e.site.kind == "step" and e.site.span.line == 11]
    assert np.allclose(accs, [0.1, 0.2, 0.3], atol=1e-6)
    [call] = [e for e in events if e.site.kind == "call" and e.site.function == "split"]
    assert np.isclose(call.values["v"], 0.3, atol=1e-6)
    [ret] = [e for e in events if e.site.kind == "return" and e.site.function == "split"]
    assert set(ret.values) == {"lo", "hi"} and np.isclose(ret.values["hi"], 0.3, atol=1e-6)
    [branch] = [e for e in events if e.site.kind == "branch"]
    assert branch.taken is False and np.allclose(branch.values["uv"], [0.1, 0.2])
    assert ("discard", 17) not in kinds
    [ddx] = [d for e in events for d in e.lookups if d["intrinsic"] == "ddx"]
    assert np.allclose(ddx["quad"], [0.1, 0.3, 0.1, 0.3]) and np.isclose(ddx["result"], 0.2)
    [tex] = [d for e in events for d in e.lookups if d["intrinsic"].startswith("tex2D")]
    assert np.allclose(tex["coord"], [0.1, 0.2]) and tex["filter"] == "nearest"
    assert tex["result"][0] == out["COLOR0"][0, 3]  # what the program went on with
    assert np.isclose(out["COLOR0"][0, 0], 0.2, atol=1e-6)


def test_the_tracer_shows_discard() -> None:
    uv = np.array([[0.1, 0.2], [0.3, 0.2], [0.1, 0.9], [0.3, 0.9]], np.float32)
    tracer, out = _run_control(uv, 2)
    events = tracer.events[0]
    assert [e.site.kind for e in events if e.site.kind in ("branch", "discard")] == [
        "branch",
        "discard",
    ]
    assert events[-1].site.kind == "discard"  # nothing runs after it
    assert bool(out["discard"][2])
    text = "\n".join(trace_text(StageTrace("f.cg", events, None), "fragment"))
    assert "DISCARD" in text and "taken" in text


# ----------------------------------------------------------------------------- the command


TASK2 = str(ROOT / "examples" / "lab5" / "task2_lambert.toml")


def test_cli_json_has_the_stable_fields(capsys) -> None:
    code = cli_main(["debug", TASK2, "--pixel", "259,251", "--backend", "numpy", "--json"])
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("pixel", "color", "gpu_color", "primitive", "vertex", "varyings", "fragment"):
        assert key in data
    assert data["pixel"] == [259, 251] and data["gpu_color"] is None  # --backend numpy
    for step in data["fragment"]["steps"]:
        assert {"file", "line", "source", "writes"} <= set(step)
    assert len(data["vertex"]) == 3
    assert data["primitive"]["triangle"] >= 0 and len(data["primitive"]["vertices"]) == 3


def test_cli_several_pixels_give_a_list_and_text(capsys) -> None:
    args = ["debug", TASK2, "--pixel", "259,251", "--pixel", "0,0", "--backend", "numpy"]
    assert cli_main(args + ["--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [d["pixel"] for d in data] == [[259, 251], [0, 0]]
    assert data[1]["fragment"] is None and data[1]["color"] == [0, 0, 76, 255]  # the clear
    assert cli_main(args) == 0
    text = capsys.readouterr().out
    assert "task2_fragment.cg:" in text and "normalize(" in text and "no fragment" in text


def test_cli_a_malformed_pixel_is_a_usage_error(capsys) -> None:
    with pytest.raises(SystemExit) as e:
        cli_main(["debug", TASK2, "--pixel", "3", "--backend", "numpy"])
    assert e.value.code == 2
    assert "expected X,Y" in capsys.readouterr().err


def test_cli_a_pixel_outside_the_image_is_a_usage_error(capsys) -> None:
    assert cli_main(["debug", TASK2, "--pixel", "600,3", "--backend", "numpy"]) == 2
    err = capsys.readouterr().err
    assert "outside the 512x512 image" in err and "Traceback" not in err


def test_run_check_prints_the_debug_command(capsys, tmp_path: Path) -> None:
    scene = str(ROOT / "examples" / "stability" / "pow_zero.toml")
    out = str(tmp_path / "pow.png")
    assert cli_main(["run", scene, "--check", "-o", out]) == 0
    text = capsys.readouterr().out
    [line] = [s for s in text.splitlines() if "cgpy debug" in s]
    command = line.split(": ", 1)[1].split()
    assert command[:3] == ["cgpy", "debug", scene]
    x, y = (int(v) for v in command[command.index("--pixel") + 1].split(","))
    assert cli_main(command[1:] + ["--backend", "numpy", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["fragment"]["nonfinite"]["line"] == 16  # the pow(…, 0) line
    assert (x, y) == tuple(data["pixel"])


# ----------------------------------------------------------------------------- the page


def _page(tmp_path: Path) -> Path:
    out = tmp_path / "trace.html"
    args = ["debug", TASK2, "--pixel", "259,251", "--backend", "numpy", "--html", str(out)]
    assert cli_main(args) == 0
    return out


def test_html_page_annotates_the_sources(tmp_path: Path, capsys) -> None:
    text = _page(tmp_path).read_text()
    capsys.readouterr()
    assert "float3 N = normalize(normal);" in text
    assert "N = (0.02558, 0.1671, 0.9856)" in text  # the margin, on that line's row
    row = [r for r in text.split("<tr") if "float3 N = normalize(normal);" in r][0]
    assert "N = (" in row and 'class="ran"' in row
    assert text.count('class="marker"') == 2 and 'id="crop"' in text
    import base64
    import io

    from PIL import Image

    src = text.split('id="frame" src="data:image/png;base64,', 1)[1].split('"', 1)[0]
    shown = np.asarray(Image.open(io.BytesIO(base64.b64decode(src))))
    full = _lab(Path(TASK2))[4]
    assert np.array_equal(shown, full)  # the whole frame, not only the traced quad


def test_html_page_in_headless_chromium(tmp_path: Path, capsys) -> None:
    import shutil
    import subprocess

    browser = shutil.which("chromium")
    if browser is None:
        pytest.skip("chromium is not installed (apt-get install -y chromium)")
    page = _page(tmp_path)
    capsys.readouterr()
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars"]
    dom = subprocess.run(
        [browser, *flags, "--dump-dom", page.as_uri()], capture_output=True, text=True, timeout=120
    ).stdout
    assert 'id="frame"' in dom and "intensity = 0.6803" in dom
    shot = tmp_path / "shot.png"
    subprocess.run(
        [browser, *flags, f"--screenshot={shot}", "--window-size=1200,900", page.as_uri()],
        capture_output=True,
        timeout=120,
    )
    from PIL import Image

    pixels = np.asarray(Image.open(shot).convert("RGB"))
    marker = np.all(pixels == (0xFF, 0x2A, 0x6D), axis=-1)
    assert marker.sum() > 20  # the browser drew the pixel's marker
    navy = np.all(pixels == (0, 0, 76), axis=-1)
    assert navy.sum() > 10000  # and the frame's background


# ----------------------------------------------------------------------------- texels and weights
#
# The sampler's report path lists the texels a traced lookup blended and the weights it used.
# Σ weight·value is the filter without its roundings: exact to float32 rounding for float
# arithmetic; llvmpipe's 8-bit lerp rounds each lerp to the nearest 1/255 (≤ 0.5 LSB a stage:
# 1D 1, 2D 2, 3D 3 stages, a level blend one more), NVIDIA's result is stored in 16 bits.
# For the 8-bit path the replay of its lerps from the reported weights is exact.


def _stages(texels: list[dict], level_weight) -> int:
    axes = max(sum(k in t for k in ("i", "j", "k")) for t in texels)
    return (0 if len(texels) == 1 else axes) + (level_weight is not None)


def _blend_error_bound(arithmetic: str, texels: list[dict], level_weight) -> float:
    if arithmetic == "lerp8":
        return 0.5 * _stages(texels, level_weight) / 255 + 1e-6
    if arithmetic == "unorm16":
        return 0.5 / 65535 + 1e-6
    return 2e-7  # float32 rounding of values in [0, 1]


def _check_blend(record: dict) -> None:
    texels = record["texels"]
    weights = np.array([t["weight"] for t in texels], np.float64)
    values = np.array([t["value"] for t in texels], np.float64)
    assert abs(weights.sum() - 1.0) < 1e-12 and (weights >= 0).all()
    blended = weights @ values
    bound = _blend_error_bound(record["arithmetic"], texels, record["level_weight"])
    err = np.abs(blended - np.asarray(record["result"], np.float64)).max()
    assert err <= bound, (err, bound, record)


def _replay_lerp8(texels: list[dict], level_weight) -> np.ndarray:
    """llvmpipe's 8-bit filter replayed from the report alone: the per-axis weights recovered
    from the products (exact: they are on the 1/256 grid), then ``lerp8`` along i, j, k and
    between the levels — the reported weights are the ones used iff this gives the result."""
    from cgpy.backends.numpy.texture import lerp8

    sets = (
        [texels]
        if level_weight is None
        else [texels[: len(texels) // 2], texels[len(texels) // 2 :]]
    )
    shares = [1.0] if level_weight is None else [1.0 - level_weight, level_weight]
    blended = []
    for taps, share in zip(sets, shares, strict=True):
        axes = [k for k in ("i", "j", "k") if k in taps[0]]
        shape = (2,) * len(axes) if len(taps) > 1 else (1,)
        values = np.rint(np.array([t["value"] for t in taps], np.float64) * 255).astype(np.int64)
        values = values.reshape(*shape[::-1], 4)  # k outer, then j, then i
        if share == 0 or len(taps) == 1:
            weights = np.full(shape[::-1], 1.0 / values[..., 0].size)
        else:
            weights = np.array([t["weight"] for t in taps]).reshape(shape[::-1]) / share
        for _ in axes if len(taps) > 1 else []:  # the innermost axis first: i, then j, then k
            w = np.rint(weights[..., 1].sum(axis=tuple(range(weights.ndim - 1))) * 256)
            w = np.int64(w)
            values = lerp8(values[..., 0, :], values[..., 1, :], w)
            weights = weights.sum(axis=-1)
        blended.append(values.reshape(4))
    if level_weight is None:
        return blended[0]
    return lerp8(blended[0], blended[1], np.int64(round(level_weight * 256)))


def _lookups(data: dict) -> list[dict]:
    return [d for s in data["fragment"]["steps"] for d in s.get("lookups", []) if "texels" in d]


@pytest.mark.parametrize("name", ["task5_wood", "task6_normal_map", "extra_b_normal_map_detail"])
def test_a_traced_lookup_lists_its_texels_and_weights(name: str) -> None:
    scene, _, _, trace, _ = _lab(ROOT / "examples" / "lab5" / f"{name}.toml")
    data = json.loads(json.dumps(to_json(trace)))
    lookups = _lookups(data)
    assert lookups, f"{name}: no traced lookup reported its texels"
    for d in lookups:
        _check_blend(d)
        assert d["arithmetic"] == "lerp8"  # RGBA8 on the llvmpipe model
        replay = _replay_lerp8(d["texels"], d["level_weight"])
        assert list(replay) == list(np.rint(np.array(d["result"]) * 255)), d
        if d["filter"] == "linear":
            assert len(d["texels"]) == 4 and {t["level"] for t in d["texels"]} == {0}
            w, h, _ = d["size"]
            for axis, n in (("i", w), ("j", h)):  # two neighbouring texels on each axis
                a, b = sorted({x[axis] for x in d["texels"]})
                assert b - a == 1 or (a, b) == (0, n - 1), d
            # llvmpipe's weights are on the 1/256 grid per axis
            assert all(float(x["weight"] * 65536).is_integer() for x in d["texels"])
    if name == "extra_b_normal_map_detail":
        [mip] = [d for d in lookups if d["filter"] == "mipmap"]
        levels = sorted({t["level"] for t in mip["texels"]})
        assert levels == [math.floor(mip["level"]), math.floor(mip["level"]) + 1]
        assert len(mip["texels"]) == 8 and float(mip["level_weight"] * 256).is_integer()
        assert mip["level_weight"] == math.floor((mip["level"] % 1) * 256) / 256
    text = "\n".join(trace_text(trace.fragment.trace, "fragment"))
    assert "texels (lerp8 blend" in text and "level 0 (" in text


def _sampled(tex, coords, lod=None) -> list[dict]:
    from cgpy.backends.numpy.trace import _texels

    traced = tex.reporting()
    out = traced.sample(coords, lod)
    assert tex.report is None  # the texture itself stays on the normal path
    assert np.array_equal(out, tex.sample(coords, lod))  # the report path samples the same
    records = []
    for lane in range(len(coords)):
        record = _texels(tex, traced.report[-1], lane)
        record["result"] = out[lane]
        records.append(record)
    return records


@pytest.mark.parametrize("model", ["llvmpipe", "nvidia", "exact"])
def test_texel_weights_reproduce_the_lookup(model: str) -> None:
    from cgpy.backends.numpy.texture import Texture

    rng = np.random.default_rng(16)
    img = rng.integers(0, 256, (16, 16, 4), dtype=np.uint8)
    uv = rng.random((6, 2), dtype=np.float32) * 3 - 1
    lods = np.array([-0.5, 0.3, 1.7, 2.5, 3.99, 9.0])
    cases = {
        "2D linear": (Texture.from_image(img, model=model), uv, None, 4),
        "2D mipmap": (Texture.from_image(img, filter="mipmap", model=model), uv, lods, None),
        "2D nearest": (Texture.from_image(img, filter="nearest", model=model), uv, None, 1),
        "cube": (
            Texture.cube(
                [rng.integers(0, 256, (8, 8, 4), dtype=np.uint8) for _ in range(6)], model=model
            ),
            rng.standard_normal((6, 3)).astype(np.float32),
            None,
            4,
        ),
        "3D": (
            Texture.from_image(
                rng.integers(0, 256, (4, 8, 8, 4), dtype=np.uint8), kind="3D", model=model
            ),
            rng.random((6, 3), dtype=np.float32),
            None,
            8,
        ),
        "1D": (
            Texture.from_image(
                rng.integers(0, 256, (8, 4), dtype=np.uint8), kind="1D", model=model
            ),
            rng.random((6, 1), dtype=np.float32),
            None,
            2,
        ),
        "float 2D": (
            Texture.from_image(rng.random((8, 8, 4)), format="float", model=model),
            uv,
            None,
            4,
        ),
    }
    for name, (tex, coords, lod, count) in cases.items():
        for record in _sampled(tex, coords, lod):
            _check_blend(record)
            if record["arithmetic"] == "lerp8":
                replay = _replay_lerp8(record["texels"], record["level_weight"])
                assert list(replay) == list(np.rint(record["result"] * 255)), (name, record)
            if count is not None:
                assert len(record["texels"]) == count, name
            if name == "cube":
                assert all("face" in t for t in record["texels"])
            if name == "2D mipmap":
                assert len(record["texels"]) in (4, 8)  # magnified: level 0 alone


def test_texel_weights_of_the_8bit_path_are_its_weights() -> None:
    """A lookup half-way between two texels of values 0 and 1: llvmpipe blends with the weight
    128/256 and rounds the 8-bit lerp up; the report says so."""
    from cgpy.backends.numpy.texture import Texture

    img = np.zeros((1, 2, 4), np.uint8)
    img[0, 1] = 1
    img[..., 3] = 255
    tex = Texture.from_image(img, wrap="clamp")
    [record] = _sampled(tex, np.array([[0.5, 0.5]], np.float32))
    taps = [t for t in record["texels"] if t["weight"] > 0]
    assert sorted((t["i"], t["weight"]) for t in taps) == [(0, 0.5), (1, 0.5)]
    assert record["result"][0] == np.float32(1 / 255)  # (1·128 + 128) >> 8 = 1


def test_html_page_lists_the_blended_texels(tmp_path: Path, capsys) -> None:
    out = tmp_path / "wood.html"
    scene = str(ROOT / "examples" / "lab5" / "task6_normal_map.toml")
    args = ["debug", scene, "--pixel", "259,251", "--backend", "numpy", "--html", str(out)]
    assert cli_main(args) == 0
    capsys.readouterr()
    text = out.read_text()
    assert "<h2>texture lookups</h2>" in text and "lerp8 blend" in text
    table = text.split('<table class="kv texels">', 1)[1].split("</table>", 1)[0]
    assert table.count("<tr>") == 5  # the header and the four texels of a bilinear lookup
    assert table.count('class="swatch"') == 4 and "level 0 (" in table
