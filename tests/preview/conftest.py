"""The browser the preview tests share (one Chromium per module); without chromium/selenium they skip, except in
CI (CI=true), where they must run."""
import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from browser import browser_missing, start_browser  # noqa: E402


def _need_browser():
    why = browser_missing()
    if why:
        if os.environ.get("CI") == "true":
            pytest.fail(f"the browser tests must run in CI: {why}")
        pytest.skip(why)


@pytest.fixture(scope="module")
def browser():
    _need_browser()
    driver = start_browser()
    yield driver
    driver.quit()


@pytest.fixture(scope="module")
def browser_webgl1():
    """Chromium with WebGL 2 withheld from every page (getContext("webgl2") answers null)."""
    _need_browser()
    driver = start_browser(withhold_webgl2=True)
    yield driver
    driver.quit()
