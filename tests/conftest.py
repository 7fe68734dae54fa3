"""pytest set-up shared by every test folder; helpers live in helpers.py, GL helpers in gl_util.py."""
import signal
import sys

import pytest

from helpers import REPO

sys.path.insert(0, str(REPO / "benchmarks"))  # benchmarks/synth.py generates large effects for scaling tests

# A shell starts a background job with SIGINT ignored, and an ignored signal stays ignored across exec: the
# Ctrl-C tests (in process, and of the commands they start) would see no Ctrl-C. Ctrl-C as a terminal delivers it.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


@pytest.fixture(scope="session")
def gl_ctx():
    """The shared headless EGL context (gl_util.egl_context); skips only when EGL is missing."""
    from gl_util import egl_context  # lazily: gl_util imports numpy
    return egl_context()
