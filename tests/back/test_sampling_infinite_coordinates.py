"""A texture lookup at an infinite coordinate (tex2Dproj with w = 0) reads the edge texel under clamp addressing, in
the NumPy backend and in Mesa alike (vkd3d's sampler.shader_test expects the last texel)."""
import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from gl_util import draw, quad

SRC = """
float4 f;
sampler s = sampler_state { MinFilter = Linear; MagFilter = Linear; AddressU = Clamp; AddressV = Clamp; };
float4 ps_main() : COLOR { return tex2Dproj(s, f); }
float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""
# 3x3 texels holding their own (x, y), row 0 the top
TEX = np.array([[[x, y, 0, 1] for x in range(3)] for y in range(3)], np.float32)


@pytest.mark.parametrize("f,expected", [((1, 1, 0, 0), (2, 2, 0, 1)), ((-1, 1, 0, 0), (0, 2, 0, 1)),
                                        ((0.5, 0.5, 0, 1), (1, 1, 0, 1))])
def test_an_infinite_coordinate_reads_the_edge_texel(f, expected):
    shader = fxtool.loads(SRC).compile_numpy("ps_main", dtype="float64")
    out = np.asarray(shader({}, {"f": np.array(f, float)}, {"s": TEX}, n=1)["COLOR0"]).reshape(-1)
    np.testing.assert_allclose(out, expected)


def test_mesa_reads_the_same_edge_texel():
    from gl_util import egl_context
    program = emit_pass(fxtool.loads(SRC), "t", "p", "330")
    out = draw(egl_context(), program, {"POSITION0": quad()}, {"f": np.array([1.0, 1.0, 0.0, 0.0])},
               textures={"s": TEX}, size=(2, 2))[0]
    np.testing.assert_allclose(out[0, 0], (2, 2, 0, 1))
