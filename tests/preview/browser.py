"""Headless Chromium (Debian's chromium and chromium-driver) with software WebGL (SwiftShader), driven by
selenium: opens preview pages and reads what they drew and logged."""
from __future__ import annotations

import base64
import shutil

import numpy as np

CHROMIUM_ARGS = ["--headless", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-sandbox",
                 "--disable-gpu-sandbox", "--disable-dev-shm-usage", "--allow-file-access-from-files",
                 "--window-size=1200,900"]
# withholds WebGL 2 before any page script runs: the page must fall back to WebGL 1
NO_WEBGL2 = """(() => { const get = HTMLCanvasElement.prototype.getContext;
  HTMLCanvasElement.prototype.getContext = function (kind, ...rest) {
    return kind === "webgl2" ? null : get.call(this, kind, ...rest); }; })();"""


def browser_missing() -> str | None:
    """Why the browser tests cannot run here (None when they can)."""
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "selenium is not installed (pip install -e '.[test]')"
    for tool in ("chromium", "chromedriver"):
        if shutil.which(tool) is None:
            return f"{tool} is not installed (apt-get install chromium chromium-driver; tools/test.sh does)"
    return None


def start_browser(withhold_webgl2: bool = False):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    opts = webdriver.ChromeOptions()
    opts.binary_location = shutil.which("chromium")
    for a in CHROMIUM_ARGS:
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=opts)
    if withhold_webgl2:
        driver.execute_cdp_cmd("Page.addScriptToEvaluateOnNewDocument", {"source": NO_WEBGL2})
    return driver


def open_page(driver, url: str, timeout: float = 60.0) -> dict:
    """Load a page and wait until its viewer is ready; returns its state (window.fxPreview's fields)."""
    from selenium.webdriver.support.ui import WebDriverWait
    driver.get(url)
    WebDriverWait(driver, timeout).until(lambda d: d.execute_script("return !!(window.fxPreview && "
                                                                    "window.fxPreview.ready)"))
    return page_state(driver)


def page_state(driver) -> dict:
    return driver.execute_script("const p = window.fxPreview; return {webgl: p.webgl, renderer: p.renderer, "
                                 "errors: p.errors, notes: p.notes, frames: p.frames, drawn: p.drawn};")


def console(driver) -> list:
    """The browser console's entries since the last call: [(level, message)]."""
    return [(e["level"], e["message"]) for e in driver.get_log("browser")]


def pixels(driver) -> np.ndarray:
    """The canvas as drawn: (H, W, 4) uint8, row 0 = the top."""
    w, h = driver.execute_script("const c = document.getElementById('canvas'); return [c.width, c.height];")
    data = base64.b64decode(driver.execute_script("return window.fxPreview.readPixels();"))
    return np.frombuffer(data, np.uint8).reshape(h, w, 4)


def mean_rgb_difference(page_rgba: np.ndarray, render_rgba: np.ndarray) -> float:
    """Mean absolute RGB difference (0..1) over the pixels either image covers (not background black in both:
    the page clears to opaque black, render leaves RGBA 0)."""
    a = page_rgba[..., :3].astype(np.float64) / 255
    b = np.clip(np.nan_to_num(render_rgba[..., :3].astype(np.float64)), 0, 1)
    b = np.round(b * 255) / 255
    covered = (a.max(-1) > 0) | (b.max(-1) > 0) | (render_rgba[..., 3] > 0)
    if not covered.any():
        return 0.0
    return float(np.abs(a - b)[covered].mean())
