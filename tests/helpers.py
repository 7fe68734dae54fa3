"""Paths and small helpers shared by the test modules (import as `from helpers import ...`)."""
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
SAMPLES = REPO / "samples"
SRC = REPO / "src"
CORPUS = REPO / "tests" / "corpus" / "dxsdk9" / "Direct3D"
BROKEN_SAMPLES = {"part3_verbatim_broken.fx"}


def all_samples():
    """Every sample effect that must load (the deliberately broken one excluded)."""
    return sorted(p for p in SAMPLES.rglob("*.fx") if p.name not in BROKEN_SAMPLES)
