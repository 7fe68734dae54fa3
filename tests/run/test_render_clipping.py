"""The NumPy rasterizer draws the part of a triangle in front of the eye, as GL's clipping does: a vertex behind
the eye (w < 0) or at infinity (w = 0, a shadow volume's extrusion) is no reason to drop the triangle. Each case
drawn by both renderers from one effect whose vertex shader moves the quad's corners in clip space; compared with
gl_util.assert_same_pixels, and its coverage against where the triangle is in front, worked out by hand. A float3
POSITION output is drawn with w = 1 by both."""
import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from fxtool.run.render import render
from gl_util import assert_same_pixels

SOURCE = """float4 corner_w;  // the clip w of the quad's four corners, in its vertex order
float4 vs_main(float4 pos : POSITION, inout float2 uv : TEXCOORD0) : POSITION {
    float w = dot(corner_w, float4(uv.x < 0.5 && uv.y < 0.5, uv.x > 0.5 && uv.y < 0.5,
                                   uv.x < 0.5 && uv.y > 0.5, uv.x > 0.5 && uv.y > 0.5));
    return float4(pos.xy * 0.8, 0.5 * abs(w), w);
}
float4 ps_main(float2 uv : TEXCOORD0) : COLOR { return float4(uv, 1 - uv.x * uv.y, 1); }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""


@pytest.mark.parametrize("corner_w", [(1.0, 1.0, 1.0, -1.0), (1.0, 0.0, 1.0, 1.0), (1.0, -0.5, 2.0, 0.0),
                                      (1.0, 1.0, 1.0, 1.0)], ids=["behind", "at-infinity", "both", "in-front"])
def test_triangles_behind_the_eye_are_drawn_in_front_as_gl_clips_them(gl_ctx, corner_w):
    effect = fxtool.loads(SOURCE, filename="clip.fx")
    sets = {"corner_w": np.array(corner_w)}
    a = render(effect, size=(32, 32), mesh="quad", sets=sets)
    b = render(effect, size=(32, 32), mesh="quad", sets=sets, backend="gl")
    assert_same_pixels(a, b, emit_pass(effect, "t", "p", "330").reflection, rtol=1e-4, atol=1e-5)
    covered = np.abs(a).sum(-1) > 0
    if min(corner_w) > 0:
        assert covered[4:28, 4:28].all() and not covered[:3].any()  # the whole quad, 0.8 of the viewport
    else:  # the part in front: drawn, and not the quad the corners make when all are in front
        whole = np.abs(render(effect, size=(32, 32), mesh="quad", sets={"corner_w": np.ones(4)})).sum(-1) > 0
        assert covered.sum() > 100 and (covered != whole).sum() > 50


def test_a_float3_position_output_has_w_1_in_both_renderers(gl_ctx):
    # found by tools/fuzz.py: a vertex shader's POSITION as float3 stopped the NumPy rasterizer (IndexError); D3D9
    # reads an unwritten component as (0, 0, 0, 1)'s, as the GLSL backend pads gl_Position
    src = SOURCE.replace("float4 vs_main", "float3 vs_main").replace("0.5 * abs(w), w)", "0.5 * abs(w), w).xyz")
    effect = fxtool.loads(src, filename="clip3.fx")
    sets = {"corner_w": np.array([0.4, 0.8, 1.2, 1.6])}  # z = 0.5 |w| stays in [0, 1]
    a = render(effect, size=(32, 32), mesh="quad", sets=sets)
    b = render(effect, size=(32, 32), mesh="quad", sets=sets, backend="gl")
    assert_same_pixels(a, b, emit_pass(effect, "t", "p", "330").reflection, rtol=1e-4, atol=1e-5)
    unit_w = render(fxtool.loads(SOURCE, filename="clip.fx"), size=(32, 32), mesh="quad",
                    sets={"corner_w": np.ones(4)})
    assert np.array_equal(a, unit_w)  # z = 0.5 |w| of the real w, w = 1: the quad at 0.8 of the viewport
