"""Shared test paths and helpers."""
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
SAMPLES = REPO / "samples"
BROKEN_SAMPLES = {"part3_verbatim_broken.fx"}
sys.path.insert(0, str(REPO / "benchmarks"))  # benchmarks/synth.py generates large effects for scaling tests


def all_samples():
    """Every sample effect that must load (the deliberately broken one excluded)."""
    return sorted(p for p in SAMPLES.rglob("*.fx") if p.name not in BROKEN_SAMPLES)


@pytest.fixture
def repo():
    return REPO
