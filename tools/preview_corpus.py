"""Counts the effects of a corpus folder (default tests/corpus/nvidia; its sub-folders too, each file with the host
macros tests/helpers.corpus_defines gives it) whose every pass transpiles to GLSL ES 3.00
and that `fxtool preview` draws in headless Chromium (SwiftShader WebGL 2) without an error: every technique
selected in turn, its Script chain run, no compile, link or WebGL error on the page or in the console.

Run: python tools/preview_corpus.py [FOLDER] [--json OUT] [--limit N]   (needs chromium, chromium-driver, selenium)
"""
import argparse
import json
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "src"))
sys.path.insert(0, str(REPO / "tests" / "preview"))
sys.path.insert(0, str(REPO / "tests"))

import fxtool  # noqa: E402
from fxtool.back.glsl import emit_pass  # noqa: E402
from fxtool.preview import build_page, page_data  # noqa: E402

from browser import browser_missing, console, open_page, page_state, start_browser  # noqa: E402
from helpers import corpus_defines  # noqa: E402


def transpiles(effect) -> bool:
    """Every pass of every technique emits as 300es."""
    try:
        for t in effect.techniques:
            for p in t.passes:
                emit_pass(effect, t.name, p.name, target="300es")
    except fxtool.FxError:
        return False
    return bool(effect.techniques)


def draw_all(driver, page: Path) -> dict:
    """Open the page, draw each technique, and collect what went wrong."""
    state = open_page(driver, page.as_uri() + "?time=0&size=128x128")
    techniques = driver.execute_script("return JSON.parse(document.getElementById('fx-data').textContent)"
                                       ".techniques.map(t => t.name);")
    drawn = []
    for t in techniques:
        driver.execute_script("window.fxPreview.select(arguments[0], '');", t)
        drawn += page_state(driver)["drawn"]
    state = page_state(driver)
    logged = [m for level, m in console(driver) if level in ("SEVERE", "WARNING")]
    return {"errors": state["errors"], "console": logged, "drawn": drawn, "webgl": state["webgl"]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder", nargs="?", default=str(REPO / "tests" / "corpus" / "nvidia"))
    ap.add_argument("--json", help="write the per-effect results here")
    ap.add_argument("--limit", type=int, default=0, help="only the first N effects (sorted by name)")
    args = ap.parse_args(argv)

    def name(f: Path) -> str:
        return f.relative_to(root).as_posix()
    why = browser_missing()
    if why:
        print(f"preview_corpus: {why}", file=sys.stderr)
        return 2
    root = Path(args.folder).resolve()
    files = sorted(root.rglob("*.fx"))[:args.limit or None]
    results, driver = {}, start_browser()
    try:
        with tempfile.TemporaryDirectory() as tmp:
            for f in files:
                try:
                    effect = fxtool.load(f, corpus_defines(f))
                except fxtool.FxError:
                    results[name(f)] = {"status": "does not load"}
                    continue
                if not transpiles(effect):
                    results[name(f)] = {"status": "does not transpile to 300es"}
                    continue
                page = Path(tmp) / (name(f).replace("/", "_")[:-3] + ".html")
                page.write_text(build_page(page_data(effect)), encoding="utf-8")
                r = draw_all(driver, page)
                has_passes = any(t.passes for t in effect.techniques)  # pre_color.fx: a Script that only clears
                ok = not r["errors"] and not r["console"] and r["webgl"] == 2 and (r["drawn"] or not has_passes)
                results[name(f)] = {"status": "draws" if ok else "fails", **r}
                if not ok:
                    print(f"{name(f)}: {(r['errors'] + r['console'] + ['nothing drawn'])[0][:300]}")
    finally:
        driver.quit()
    transpiled = [k for k, v in results.items() if v["status"] in ("draws", "fails")]
    draws = [k for k, v in results.items() if v["status"] == "draws"]
    print(f"{len(files)} effects, {len(transpiled)} transpile to 300es, {len(draws)} of them draw in the browser "
          f"without an error")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1) + "\n")
    return 0 if len(draws) == len(transpiled) else 1


if __name__ == "__main__":
    sys.exit(main())
