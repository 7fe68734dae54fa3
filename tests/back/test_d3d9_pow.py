"""pow as D3D9's pow instruction computes it, abs(x) ** y (vs and ps alike): a negative base is not NaN (GLSL's
pow leaves it undefined, Mesa gives NaN) nor signed (NumPy's power of an integral exponent). Drawn in Mesa from
GLSL 330 and run by the NumPy backend, both against abs(base) ** exponent."""
from __future__ import annotations

import numpy as np

import fxtool
from fxtool.back.glsl import emit_pass
from gl_util import draw, quad

BASE = (-2.0, -0.5, 3.0, -1.5)
EXPONENT = (3.0, 0.5, 2.0, 2.5)
SOURCE = """float4 base; float4 exponent;
float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }
float4 ps_main() : COLOR { return float4(pow(base.x, exponent.x), pow(base.yzw, exponent.yzw)); }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""


def test_a_negative_base_gives_abs_base_to_the_power_on_both_backends(gl_ctx):
    expected = np.abs(np.array(BASE)) ** np.array(EXPONENT)
    effect = fxtool.loads(SOURCE, filename="pow.fx")
    uniforms = {"base": np.array(BASE), "exponent": np.array(EXPONENT)}
    program = emit_pass(effect, "t", "p", "330")
    out = draw(gl_ctx, program, {"POSITION0": quad()}, uniforms, size=(2, 2))[0]
    np.testing.assert_allclose(out[0, 0], expected, rtol=1e-5)
    res = effect.compile_numpy("ps_main")({}, uniforms, n=2)["COLOR0"]
    np.testing.assert_allclose(res, np.tile(expected, (2, 1)), rtol=1e-6)


def test_a_base_that_cannot_be_negative_is_written_without_abs():
    text = SOURCE.replace("pow(base.x,", "pow(saturate(base.x),")
    frag = emit_pass(fxtool.loads(text, filename="pow.fx"), "t", "p", "330").fragment
    assert "pow(clamp(" in frag and "pow(abs(" in frag  # the saturated base bare, the other one with abs
