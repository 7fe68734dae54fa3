"""Paths and small helpers shared by the test modules (import as `from helpers import ...`)."""
import difflib
import importlib.util
import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
SAMPLES = REPO / "samples"
SRC = REPO / "src"
CORPUS = REPO / "tests" / "corpus" / "dxsdk9" / "Direct3D"
BROKEN_SAMPLES = {"part3_verbatim_broken.fx"}
# Snapshots (lint fixtures' .snap, the golden outputs of the backends) are rewritten instead of compared when set.
UPDATE_SNAPSHOTS = os.environ.get("FXTOOL_UPDATE_SNAPSHOTS") == "1"


def load_tool(name: str):
    """tools/NAME.py as a module (tools/ is not a package)."""
    spec = importlib.util.spec_from_file_location(f"{name}_tool", REPO / "tools" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def all_samples():
    """Every sample effect that must load (the deliberately broken one excluded)."""
    return sorted(p for p in SAMPLES.rglob("*.fx") if p.name not in BROKEN_SAMPLES)


# Macros the SDK's host applications pass to D3DX for three corpus effects (tests/corpus/README.md); skin.vsh
# is the include of MultiAnimation.fx that reads its macro.
CORPUS_DEFINES = {"IrradianceVolume/PRT.fx": {"NUM_CLUSTERS": "1", "NUM_PCA": "24"},
                  "PRTDemo/prt.fx": {"NUM_CLUSTERS": "1", "NUM_PCA": "24"},
                  "MultiAnimation/MultiAnimation.fx": {"MATRIX_PALETTE_SIZE_DEFAULT": "35"},
                  "MultiAnimation/skin.vsh": {"MATRIX_PALETTE_SIZE_DEFAULT": "35"}}


def corpus_defines(path) -> dict:
    """The host macros one corpus file (a path, or relative to CORPUS) needs ({} for most)."""
    p = Path(path)
    rel = p.relative_to(CORPUS).as_posix() if p.is_absolute() else p.as_posix()
    return dict(CORPUS_DEFINES.get(rel, {}))


def corpus_effects():
    """Every DX9 SDK corpus effect as (path, defines), in path order."""
    return [(p, corpus_defines(p)) for p in sorted(CORPUS.rglob("*.fx"))]


def pass_effect_text(globals_: str, params: str, args: str, body: str) -> str:
    """A one-pass effect: `globals_`, a pass-through vertex shader and `float4 ps_main(params) : COLOR { body }`
    compiled with `args`, as technique t, pass p."""
    return (globals_ + "float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }\n"
            f"float4 ps_main({params}) : COLOR {{ {body} }}\n"
            "technique t { pass p { VertexShader = compile vs_3_0 vs_main(); "
            f"PixelShader = compile ps_3_0 ps_main({args}); }} }}\n")


def assert_snapshot(path: Path, text: str, test: str) -> None:
    """Compare `text` with the checked-in snapshot `path`: a unified diff on failure, rewritten when
    FXTOOL_UPDATE_SNAPSHOTS=1. `test` is the test file to name in the regeneration command."""
    name = os.path.relpath(path, REPO)
    if UPDATE_SNAPSHOTS:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        return
    again = (f"If the change is intended, regenerate and review the diff:\n"
             f"    FXTOOL_UPDATE_SNAPSHOTS=1 python3 -m pytest -q {test} && git diff -- {os.path.dirname(name)}")
    if not path.is_file():
        pytest.fail(f"{name} is missing.\n{again}", pytrace=False)
    old = path.read_text()
    if old != text:
        diff = "".join(difflib.unified_diff(old.splitlines(True), text.splitlines(True),
                                            f"{name} (checked in)", f"{name} (emitted now)"))
        if len(diff) > 20000:
            diff = diff[:20000] + "\n... (diff cut at 20000 characters)\n"
        pytest.fail(f"{name} differs from what is emitted now:\n{diff}\n{again}", pytrace=False)


def corpus_plain():
    """Every plain vertex/pixel shader file of the corpus."""
    return sorted(p for p in CORPUS.rglob("*") if p.suffix.lower() in (".vsh", ".psh"))
