"""pytest set-up shared by every test folder; helpers live in helpers.py, GL helpers in gl_util.py."""
import sys

import pytest

from helpers import REPO

sys.path.insert(0, str(REPO / "benchmarks"))  # benchmarks/synth.py generates large effects for scaling tests


@pytest.fixture(scope="session")
def gl_ctx():
    """The shared headless EGL context (gl_util.egl_context); skips only when EGL is missing."""
    from gl_util import egl_context  # lazily: gl_util imports numpy
    return egl_context()
