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


# Macros the SDK's host applications pass to D3DX for three corpus effects (tests/corpus/README.md).
CORPUS_DEFINES = {"IrradianceVolume/PRT.fx": {"NUM_CLUSTERS": "1", "NUM_PCA": "24"},
                  "PRTDemo/prt.fx": {"NUM_CLUSTERS": "1", "NUM_PCA": "24"},
                  "MultiAnimation/MultiAnimation.fx": {"MATRIX_PALETTE_SIZE_DEFAULT": "35"}}


def corpus_effects():
    """Every DX9 SDK corpus effect as (path, defines), in path order."""
    return [(p, CORPUS_DEFINES.get(p.relative_to(CORPUS).as_posix(), {})) for p in sorted(CORPUS.rglob("*.fx"))]
