"""bench.runners.keep_freed_memory: after it, freeing and allocating a 4 MiB temporary again costs no page faults."""
import platform
import subprocess
import sys

import pytest

from helpers import REPO

CHILD = r"""
import resource, sys
import numpy as np
from fxtool.bench.runners import keep_freed_memory
def call():  # what an unblocked shader does: several 4 MiB temporaries alive at once, all freed at the end
    a = [np.ones(1 << 20, np.float32) for _ in range(6)]
    del a
def faults_of_reallocating():
    for _ in range(3):
        call()
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    for _ in range(10):
        call()
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before
kept = keep_freed_memory() if sys.argv[1] == "keep" else None
print(kept, faults_of_reallocating())
"""


@pytest.mark.skipif(platform.system() != "Linux" or platform.libc_ver()[0] != "glibc", reason="glibc's mallopt")
def test_freed_temporaries_are_not_faulted_in_again():
    env = {"PYTHONPATH": str(REPO / "src")}
    def run(mode):
        out = subprocess.run([sys.executable, "-c", CHILD, mode], capture_output=True, text=True, env=env,
                             check=True).stdout.split()
        return out[0], int(out[1])
    kept, faults = run("keep")
    assert kept == "True"
    assert faults < 100, faults  # 10 calls of 6 x 1024 pages each would be 61 440 faults
    _, default_faults = run("default")
    assert default_faults > 10_000, default_faults  # by default glibc trims the 24 MiB freed at the end of a call
