"""`scene build --verify` of passes whose compile arguments read what the entry does not (issue 21): a static
computed from a fixed uniform, a function call; then the corpus effects that raised or failed to verify."""
import shutil
import textwrap

import pytest

from fxtool.cli import main
from helpers import REPO

ARGS_FX = """\
float Timer;
float TimeScale = 2;
static float Now = Timer * TimeScale;
float2 ScreenSize = {100, 50};
float TexOffset = 0.5;
static float2 TexelOffsets = float2(TexOffset / ScreenSize.x, TexOffset / ScreenSize.y);
float Lo = 0.75;
float scale() { return 1.0 / (1.0 - Lo); }
float4 vs_main(float4 pos : POSITION, uniform float2 offs, uniform float t) : POSITION
{ return pos + float4(offs, t, 0); }
float4 ps_main(float2 uv : TEXCOORD0, uniform float t, uniform float s) : COLOR { return float4(uv, t, s); }
technique tech { pass p { VertexShader = compile vs_3_0 vs_main(TexelOffsets, Now);
                          PixelShader = compile ps_3_0 ps_main(Now, scale()); } }
"""


def _build(root, effect_path, uniforms, defines=""):
    (root / "scene.toml").write_text(textwrap.dedent(f"""\
        [scene]
        targets = ["330", "numpy"]
        out = "build"
        [[effect]]
        path = "{effect_path}"
        uniforms = {{ {uniforms} }}
        {defines}
    """))
    return main(["scene", "build", str(root / "scene.toml"), "-j", "1", "--verify"])


def test_compile_arguments_read_fixed_uniforms_and_call_functions(tmp_path, capsys):
    (tmp_path / "args.fx").write_text(ARGS_FX)
    rc = _build(tmp_path, "args.fx", "Timer = 0.25, TexOffset = 0.125, Lo = 0.5")
    err = capsys.readouterr().err
    assert rc == 0, err
    assert "E0909" not in err and "internal error" not in err
    numpy_files = sorted((tmp_path / "build").rglob("*.py"))
    assert len(numpy_files) == 2  # the vertex and the pixel shader


# (corpus folder, effect, uniforms to fix, defines line)
CORPUS = [
    ("nvidia", "MrWiggle.fx", "gTimer = 0.25, gTimeScale = 0.5", ""),  # gTimeNow = gTimer * gTimeScale
    ("nvidia", "post_starFilter.fx", "Starmin = 0.5, TexelStride = 2", ""),  # star_scale(), x_texel_incr()
    ("nvidia", "post_bloom.fx", "QuadTexOffset = 0.25, gBlurWidth = 2", ""),  # Quad.fxh's QuadTexelOffsets
    ("nvidia", "durer.fx", "gRadD = 0.25", ""),
    ("nvidia", "scene_tonemap.fx", "gDefog = 0.25", ""),
]


@pytest.mark.parametrize("lib, name, uniforms, defines", CORPUS, ids=[c[1] for c in CORPUS])
def test_corpus_effects_verify(tmp_path, capsys, lib, name, uniforms, defines):
    shutil.copytree(REPO / "tests" / "corpus" / lib, tmp_path / lib)
    rc = _build(tmp_path / lib, name, uniforms, defines)
    err = capsys.readouterr().err
    assert "E0909" not in err and "internal error" not in err and "Traceback" not in err, err
    assert rc in (0, 1), err
