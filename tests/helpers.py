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


def pass_effect_text(globals_: str, params: str, args: str, body: str) -> str:
    """A one-pass effect: `globals_`, a pass-through vertex shader and `float4 ps_main(params) : COLOR { body }`
    compiled with `args`, as technique t, pass p."""
    return (globals_ + "float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }\n"
            f"float4 ps_main({params}) : COLOR {{ {body} }}\n"
            "technique t { pass p { VertexShader = compile vs_3_0 vs_main(); "
            f"PixelShader = compile ps_3_0 ps_main({args}); }} }}\n")
