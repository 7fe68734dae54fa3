"""Renders docs/img/preview.png: `fxtool preview` pages of three effects as headless Chromium (SwiftShader WebGL)
shows them, side by side (the canvas with its widget panel).

Run: python tools/make_preview_image.py [-o docs/img/preview.png] [EFFECT ...]   (needs chromium, chromium-driver)
"""
import argparse
import io
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "src"))
sys.path.insert(0, str(REPO / "tests" / "preview"))

import fxtool  # noqa: E402
from fxtool.preview import build_page, page_data  # noqa: E402

from browser import browser_missing, open_page, start_browser  # noqa: E402

EFFECTS = ["samples/oren_nayar.fx", "tests/corpus/nvidia/AnisotropicHilight.fx", "tests/corpus/nvidia/post_glow.fx"]
CANVAS = (320, 320)
SHOT = (720, 420)  # the page's top left: the canvas and the first widgets


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("effects", nargs="*", default=EFFECTS)
    ap.add_argument("-o", default=str(REPO / "docs" / "img" / "preview.png"))
    args = ap.parse_args(argv)
    why = browser_missing()
    if why:
        print(f"make_preview_image: {why}", file=sys.stderr)
        return 2
    from PIL import Image
    driver = start_browser()
    shots = []
    try:
        driver.set_window_size(1000, 800)
        with tempfile.TemporaryDirectory() as tmp:
            for path in args.effects:
                effect = fxtool.load(REPO / path)
                page = Path(tmp) / (Path(path).stem + ".html")
                page.write_text(build_page(page_data(effect, size=CANVAS)), encoding="utf-8")
                state = open_page(driver, page.as_uri() + "?time=0")
                if state["errors"]:
                    print(f"{path}: {state['errors'][0]}", file=sys.stderr)
                    return 1
                img = Image.open(io.BytesIO(driver.get_screenshot_as_png())).convert("RGB")
                shots.append(img.crop((0, 0, *SHOT)))
    finally:
        driver.quit()
    sheet = Image.new("RGB", (SHOT[0] * len(shots) + 8 * (len(shots) - 1), SHOT[1]), (16, 16, 18))
    for i, s in enumerate(shots):
        sheet.paste(s, (i * (SHOT[0] + 8), 0))
    sheet = sheet.resize((sheet.width * 2 // 3, sheet.height * 2 // 3), Image.LANCZOS)
    Path(args.o).parent.mkdir(parents=True, exist_ok=True)
    sheet.save(args.o)
    print(f"wrote {args.o}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
