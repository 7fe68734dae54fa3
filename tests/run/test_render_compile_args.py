"""`fxtool render` of passes whose compile arguments read statics computed from uniforms or call functions
(issue 21: NameError or KeyError from the generated NumPy module), and of every corpus effect that raised."""
import numpy as np
import pytest

import fxtool
from fxtool.cli import main
from fxtool.run.render import render
from helpers import REPO

QUAD_FX = """\
float2 ScreenSize = {4, 2};
float TexOffset = 0.5;
static float2 TexelOffsets = float2(TexOffset / ScreenSize.x, TexOffset / ScreenSize.y);
float Lo = 0.75;
float brightness() { return 1.0 / (1.0 - Lo); }
float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }
float4 ps_main(uniform float2 offs, uniform float gain) : COLOR { return float4(offs, gain / 8, 1); }
technique t { pass p { VertexShader = compile vs_3_0 vs_main();
                       PixelShader = compile ps_3_0 ps_main(TexelOffsets, brightness()); } }
"""


def test_render_binds_a_static_of_uniforms_and_a_function_call_as_compile_arguments():
    effect = fxtool.loads(QUAD_FX, filename="quad.fx")
    image = render(effect, size=(4, 4), mesh="quad")
    # (0.5 / 4, 0.5 / 2, 1 / (1 - 0.75) / 8, 1) on every pixel the quad covers
    assert np.allclose(image.reshape(-1, 4), (0.125, 0.25, 0.5, 1.0))
    image = render(effect, size=(4, 4), mesh="quad", sets={"ScreenSize": (1, 5), "Lo": 0.5})
    assert np.allclose(image.reshape(-1, 4), (0.5, 0.1, 0.25, 1.0))


# every corpus effect `render --size 32x32` raised on: 31 through include/Quad.fxh's QuadTexelOffsets, the
# statics of MrWiggle, durer, scene_tonemap, wood, and a function call as a compile argument
RAISED = ["Graph1DTexture", "MrWiggle", "durer", "paint_brush", "post_bleach_bypass", "post_blendOverlay",
          "post_color_clipping", "post_color_curve", "post_color_mixer", "post_color_mixer_monochrome",
          "post_color_spin", "post_corona", "post_distort", "post_edgeDetect", "post_edgeDetect_3color",
          "post_frost", "post_frost_fast", "post_glowtrail", "post_godrays", "post_halftone_dots",
          "post_halftone_grainy", "post_kuwahara", "post_negOffset", "post_negative", "post_objsAsDisplacements",
          "post_posterize", "post_pulsing", "post_radialBlur", "post_scratched_film", "post_sepia",
          "post_starFilter", "pre_gradient", "pre_texture", "scene_Mandelbrot", "scene_tonemap", "wood"]


@pytest.mark.parametrize("name", RAISED)
def test_corpus_effect_renders(tmp_path, capsys, name):
    out = tmp_path / "x.png"
    rc = main(["render", str(REPO / "tests" / "corpus" / "nvidia" / f"{name}.fx"), "--size", "8x8", "-o", str(out)])
    assert rc == 0, capsys.readouterr().err
    assert out.stat().st_size > 0
