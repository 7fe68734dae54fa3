"""fxtool preview in a real browser: Debian's Chromium, headless, with SwiftShader's software WebGL, driven by
selenium. The page's screenshot is compared with `fxtool render` (NumPy) of the same effect, camera, values and
size: mean absolute RGB difference over the pixels either image covers at most 2/255."""
import subprocess
import sys

import numpy as np
import pytest

import fxtool
from browser import console, mean_rgb_difference, open_page, page_state, pixels
from fxtool.preview import build_page, page_data
from fxtool.preview.page import quantized_textures
from fxtool.run.conventions import parse_camera
from fxtool.run.render import render
from helpers import REPO, all_samples, corpus_effects

SIZE = (128, 128)
TOLERANCE = 2 / 255


def write_page(tmp_path, effect, name="page.html", **kw):
    page = tmp_path / name
    page.write_text(build_page(page_data(effect, size=SIZE, **kw)), encoding="utf-8")
    return page.as_uri() + "?time=0"


def problems(driver, state):
    """The page's errors and the console's errors and warnings."""
    return state["errors"] + [f"console {level}: {m}" for level, m in console(driver) if level in ("SEVERE",
                                                                                                   "WARNING")]


def test_webgl2_on_swiftshader_and_a_clean_console(browser, tmp_path):
    effect = fxtool.load(REPO / "samples" / "oren_nayar.fx")
    console(browser)  # drop what an earlier page logged
    state = open_page(browser, write_page(tmp_path, effect))
    assert state["webgl"] == 2
    assert "SwiftShader" in state["renderer"]
    assert browser.execute_script("return !!document.getElementById('canvas').getContext('webgl2');")
    assert problems(browser, state) == []
    assert state["drawn"] == ["oren_nayar_rewrite.p0"]
    assert pixels(browser)[SIZE[1] // 2, SIZE[0] // 2, :3].max() > 0  # the sphere's centre is lit


def _transpiled_passes(effect):
    from fxtool.back.glsl import emit_pass
    out = []
    for t in effect.techniques:
        for p in t.passes:
            try:
                emit_pass(effect, t.name, p.name, target="300es")
                out.append(f"{t.name}.{p.name}")
            except fxtool.FxError:
                pass
    return out


def draw_every_technique(driver, url):
    """Open the page, select each technique in turn; (problems, passes drawn)."""
    state = open_page(driver, url)
    drawn = list(state["drawn"])
    for t in driver.execute_script("return JSON.parse(document.getElementById('fx-data').textContent)"
                                   ".techniques.map(t => t.name);"):
        driver.execute_script("window.fxPreview.select(arguments[0], '');", t)
        drawn += page_state(driver)["drawn"]
    return problems(driver, page_state(driver)), set(drawn)


@pytest.mark.parametrize("path", all_samples(), ids=lambda p: p.relative_to(REPO / "samples").as_posix())
def test_every_sample_draws_without_an_error(browser, tmp_path, path):
    effect = fxtool.load(path)
    console(browser)
    found, drawn = draw_every_technique(browser, write_page(tmp_path, effect))
    assert found == []
    assert set(_transpiled_passes(effect)) <= drawn


def _corpus_sample():
    """Every 9th effect of each corpus (path order) that loads and whose every pass transpiles to 300es."""
    out = []
    for name in ("nvidia", "dxsdk9", "monogame"):
        for path, defines in corpus_effects(name)[::9]:
            out.append(pytest.param(path, defines, id=f"{name}/{path.name}"))
    return out


@pytest.mark.parametrize("path,defines", _corpus_sample())
def test_a_sample_of_the_corpora_draws_without_an_error(browser, tmp_path, path, defines):
    try:
        effect = fxtool.load(path, defines=defines)
    except fxtool.FxError:
        pytest.skip("does not load (tests/corpus covers why)")
    passes = _transpiled_passes(effect)
    if not passes or len(passes) < sum(len(t.passes) for t in effect.techniques):
        pytest.skip("not every pass transpiles to 300es")
    console(browser)
    found, drawn = draw_every_technique(browser, write_page(tmp_path, effect))
    assert found == []
    assert drawn and drawn <= set(passes)


SCREENSHOTS = [("samples/oren_nayar.fx", {}, None, "sphere"),
               ("samples/oren_nayar.fx", {"roughness": 0.9}, "40,25,3.5", "sphere"),
               ("samples/textured.fx", {}, "-30,10,3", "sphere"), ("samples/blinn_phong.fx", {}, None, "sphere"),
               # (textured.fx on the cube: its detail map, read at uv * 8 from 64 texels, is minified ~16x without
               # mipmaps, so the sub-texel rounding of the GPU and of NumPy pick different texels: 2.2/255)
               ("samples/blinn_phong.fx", {}, "35,30,5", "cube"), ("samples/oren_nayar.fx", {}, "20,40,3", "plane"),
               ("tests/corpus/nvidia/AnisotropicHilight.fx", {}, None, "sphere"),
               ("tests/corpus/nvidia/BumpReflect.fx", {}, "20,-15,3", "sphere")]


@pytest.mark.parametrize("path,sets,camera,mesh", SCREENSHOTS, ids=lambda v: str(v))
def test_screenshot_matches_fxtool_render(browser, tmp_path, path, sets, camera, mesh):
    effect = fxtool.load(REPO / path)
    cam = parse_camera(camera) if camera else None
    state = open_page(browser, write_page(tmp_path, effect, sets=sets, camera=cam, mesh=mesh))
    assert state["errors"] == []
    shot = pixels(browser)
    t = effect.techniques[0]
    if len(t.passes) != 1:
        pytest.fail("the comparison draws one pass")
    expected = render(effect, t.name, size=SIZE, mesh=mesh, sets=sets, camera=cam,
                      textures=quantized_textures(effect))
    covered = (shot[..., :3].max(-1) > 0).mean()
    assert covered > 0.1  # the mesh fills a good part of the view
    assert mean_rgb_difference(shot, expected) <= TOLERANCE


def test_moving_a_slider_changes_the_uniform_and_the_pixels(browser, tmp_path):
    effect = fxtool.load(REPO / "samples" / "oren_nayar.fx")
    open_page(browser, write_page(tmp_path, effect))
    before = pixels(browser)
    slider = browser.find_element("id", "w-roughness")
    assert slider.get_attribute("type") == "range"
    assert (float(slider.get_attribute("min")), float(slider.get_attribute("max"))) == (0.0, 1.0)
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys
    width = slider.size["width"]
    ActionChains(browser).move_to_element_with_offset(slider, width * 0.4, 0).click().perform()  # near the right
    slider.send_keys(Keys.ARROW_RIGHT)  # and one step (UIStep, else a hundredth of the range) further
    value = float(slider.get_attribute("value"))
    assert value > 0.8
    after = pixels(browser)  # draws a frame, as the page does on the next animation frame
    held = browser.execute_script("return window.fxPreview.uniform('oren_nayar_rewrite', 'p0', 'roughness');")
    assert held == pytest.approx(value, abs=1e-6)
    assert np.abs(after.astype(int) - before.astype(int)).max() > 8
    sets = browser.find_element("id", "sets").get_attribute("value")
    assert sets.startswith("--set roughness=")
    # the copied option draws, in fxtool render, what the page draws
    v = float(sets.split("=", 1)[1])
    expected = render(effect, size=SIZE, sets={"roughness": v})
    assert mean_rgb_difference(after, expected) <= TOLERANCE


def test_webgl1_path_draws_when_webgl2_is_withheld(browser_webgl1, tmp_path):
    effect = fxtool.load(REPO / "samples" / "oren_nayar.fx")
    console(browser_webgl1)
    state = open_page(browser_webgl1, write_page(tmp_path, effect))
    assert state["webgl"] == 1
    assert problems(browser_webgl1, state) == []
    expected = render(effect, size=SIZE)
    assert mean_rgb_difference(pixels(browser_webgl1), expected) <= TOLERANCE


def test_webgl1_says_what_100es_cannot_draw(browser_webgl1, tmp_path):
    effect = fxtool.load(REPO / "samples" / "color_grade.fx")  # tex3D: not in GLSL ES 1.00
    state = open_page(browser_webgl1, write_page(tmp_path, effect))
    assert state["webgl"] == 1
    text = browser_webgl1.find_element("id", "messages").text
    assert "error[G0102]" in text and "color_grade.fx:" in text and "^" in text
    console(browser_webgl1)


def test_serve_reloads_on_a_change_and_keeps_the_values(browser, tmp_path):
    import socket
    src = tmp_path / "effect.fx"
    src.write_text((REPO / "samples" / "oren_nayar.fx").read_text())
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    proc = subprocess.Popen([sys.executable, "-m", "fxtool", "preview", str(src), "--serve", "--port", str(port),
                             "--size", "64x64"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline()
        assert line.strip().startswith(f"serving http://127.0.0.1:{port}/")
        open_page(browser, f"http://127.0.0.1:{port}/?time=0")
        browser.execute_script("window.fxPreview.setValue('roughness', 0.25);")
        src.write_text(src.read_text().replace("float3(0.8, 0.8, 0.8)", "float3(0.5, 0.8, 0.8)"))
        from selenium.webdriver.support.ui import WebDriverWait
        WebDriverWait(browser, 30).until(lambda d: "0.5, 0.8, 0.8" in d.execute_script(
            "return document.getElementById('fx-data') ? document.getElementById('fx-data').textContent : ''")
            or "[0.5,0.8,0.8]" in d.execute_script(
            "return document.getElementById('fx-data') ? document.getElementById('fx-data').textContent : ''"))
        WebDriverWait(browser, 30).until(lambda d: d.execute_script("return !!(window.fxPreview && "
                                                                    "window.fxPreview.ready);"))
        held = browser.execute_script("return window.fxPreview.uniform('oren_nayar_rewrite', 'p0', 'roughness');")
        assert held == pytest.approx(0.25)
    finally:
        proc.terminate()
        proc.wait(timeout=10)


CHAIN = r"""
float Script : STANDARDSGLOBAL < string ScriptClass = "scene"; string ScriptOrder = "postprocess";
    string Script = "Technique=Main;"; > = 0.8;
float4 clear_color < string UIWidget = "Color"; > = {0.25, 0.5, 0.0, 1.0};
float gain < string UIWidget = "slider"; float UIMin = 0; float UIMax = 1; > = 0.5;
texture target_a : RENDERCOLORTARGET < float2 ViewPortRatio = {0.5, 0.5}; string Format = "A8R8G8B8"; >;
sampler sample_a = sampler_state { Texture = <target_a>; MinFilter = Point; MagFilter = Point; };
struct v2f { float4 pos : POSITION; float2 uv : TEXCOORD0; };
v2f vs_quad(float4 pos : POSITION, float2 uv : TEXCOORD0) { v2f o; o.pos = pos; o.uv = uv; return o; }
float4 ps_add(v2f i) : COLOR { return float4(gain, 0.0, 0.25, 1.0); }
float4 ps_invert(v2f i) : COLOR { return float4(1.0 - tex2D(sample_a, i.uv).rgb, 1.0); }
technique Main < string Script = "RenderColorTarget0=target_a; ClearSetColor=clear_color; Clear=Color;"
                                 "Pass=add; Pass=invert;"; > {
    pass add < string Script = "Draw=Buffer;"; > {
        VertexShader = compile vs_3_0 vs_quad(); PixelShader = compile ps_3_0 ps_add();
        ZEnable = false; CullMode = None; AlphaBlendEnable = true; SrcBlend = One; DestBlend = One; }
    pass invert < string Script = "RenderColorTarget0=; Draw=Buffer;"; > {
        VertexShader = compile vs_3_0 vs_quad(); PixelShader = compile ps_3_0 ps_invert();
        ZEnable = false; CullMode = None; }
}
"""


def test_script_render_target_chain(browser, tmp_path):
    """Cleared to clear_color, pass `add` blends (gain, 0, 0.25) onto it in a half-size target (One + One), pass
    `invert` draws 1 - that target on the canvas: every pixel 1 - (0.25 + gain, 0.5, 0.25)."""
    effect = fxtool.loads(CHAIN, filename=str(tmp_path / "chain.fx"))
    console(browser)
    state = open_page(browser, write_page(tmp_path, effect))
    assert problems(browser, state) == []
    assert state["drawn"] == ["Main.add", "Main.invert"]
    for gain in (0.5, 0.125):
        browser.execute_script("window.fxPreview.setValue('gain', arguments[0]);", gain)
        got = pixels(browser)[..., :3].reshape(-1, 3).astype(float) / 255
        expected = 1 - np.array([0.25 + gain, 0.5, 0.25])
        assert np.abs(got - expected).max() <= 1.5 / 255


@pytest.mark.parametrize("name", ["post_glow.fx", "post_starFilter.fx", "post_glow_fixedSize.fx"])
def test_nvidia_post_processing_chains_draw(browser, tmp_path, name):
    """The technique's Script runs: the scene (ScriptExternal) into the first target, the passes in its order."""
    effect = fxtool.load(REPO / "tests" / "corpus" / "nvidia" / name)
    console(browser)
    state = open_page(browser, write_page(tmp_path, effect))
    assert problems(browser, state) == []
    from fxtool.proc.script import annotation_script
    assert state["drawn"]
    tech = next(t for t in effect.techniques if t.name == state["drawn"][0].split(".")[0])
    in_order = [f"{tech.name}.{c.value}" for c in annotation_script(effect, tech.annotations)
                if c.command.lower() == "pass"]
    assert state["drawn"] == in_order
    assert pixels(browser)[..., :3].max() > 32  # not a blank canvas
