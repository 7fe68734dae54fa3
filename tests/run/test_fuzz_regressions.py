"""Reductions of what tools/fuzz.py found, each run by the NumPy backend and drawn by the GLSL backend in Mesa,
against values derived by hand."""
from __future__ import annotations

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass

from gl_util import draw, quad
from helpers import pass_effect_text

# (id, globals, pixel shader body, expected float4); the shader runs on a constant-uniform full-screen quad
CASES = [
    # vector intrinsics on scalars (a mutation turned normalize(float3(...)) into normalize((...))):
    # u = -2: normalize = -1, length = 2, dot(u, 3) = -6, distance(u, 1.5) = 3.5, reflect(u, 1) = u - 2u = 2,
    # faceforward(1, u, 1) = 1 (u * 1 < 0), refract(u, 1, .5): cos = 2, k = 1 - .25 (1 - 4) = 1.75,
    # .5 u + (.5 * 2 - sqrt(1.75)) = -sqrt(1.75)
    ("vector_intrinsics_on_scalars", "float u = -2;\n",
     "return float4(normalize(u) + 10 * length(u), dot(u, 3.0) + 10 * distance(u, 1.5),"
     " reflect(u, 1.0) + 10 * faceforward(1.0, u, 1.0), refract(u, 1.0, 0.5));",
     (19, 29, 12, -np.sqrt(1.75))),
    # a varying scalar that still holds its literal initial value (the loop runs no iteration: count = 0)
    # broadcast against a vector, in a mask and in a ?: condition: w = 1, c = (1, 2, 3), then c.xy = (7, 8)
    # (a mutation changed skinning.fx's compile argument so that its bone loop ran no iteration)
    ("varying_scalar_still_a_literal", "int count = 0;\n",
     "float w = 1.0; for (int i = 0; i < count; i++) { w -= t.x; }"
     "float3 c = w * float3(1, 2, 3); if (w > 0.5) c.xy = float2(7, 8) * w; return float4(c, w > 0.5 ? 1 : 0);",
     (7, 8, 3, 1)),
    # a scalar (uniform, constant or varying) splatted into a vector argument of dot/cross: dot((1 2 3), true)
    # = 1 + 2 + 3, with 2: 12, with k = t.x + 2 = 2: 12; cross((1 2 3), (1 1 1)).x = 2 - 3
    # (a mutation swapped a vector for TRUE in snow.fx's dot)
    ("scalar_splat_into_dot_and_cross", "float3 v = {1, 2, 3};\n",
     "float k = t.x + 2; return float4(dot(v, true), dot(v, 2.0), dot(v, k), cross(v, 1.0).x);", (6, 12, 12, -1)),
]


def _effect(globals_, body):
    return pass_effect_text(globals_, "float2 t : TEXCOORD0", "", body)


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_numpy_and_mesa_give_the_hand_derived_value(gl_ctx, case):
    name, globals_, body, expected = case
    effect = fxtool.loads(_effect(globals_, body), filename=f"{name}.fx")
    want = np.tile(np.array(expected, np.float32), (4, 1))
    got = effect.compile_numpy("ps_main")({"TEXCOORD0": np.zeros((4, 2))})["COLOR0"]
    np.testing.assert_allclose(got, want, rtol=1e-6, atol=1e-6)
    drawn = draw(gl_ctx, emit_pass(effect, "t", "p", "330"), {"POSITION0": quad()}, {}, size=(2, 2))[0]
    np.testing.assert_allclose(drawn.reshape(-1, 4), want, rtol=1e-6, atol=1e-6)


def test_vector_intrinsics_on_varying_scalars():
    # per lane: normalize(x) is the sign, length(x) = |x|, dot(x, x) = x^2
    text = _effect("", "float x = t.x; return float4(normalize(x), length(x), dot(x, x), distance(x, 0.0));")
    ps = fxtool.loads(text, filename="varying_scalars.fx").compile_numpy("ps_main")
    x = np.array([0.5, -0.25, 2.0, -3.0], np.float32)
    out = ps({"TEXCOORD0": np.c_[x, np.zeros(4)]})["COLOR0"]
    np.testing.assert_allclose(out, np.c_[np.sign(x), np.abs(x), x * x, np.abs(x)], rtol=1e-6)


def test_render_of_a_vertex_shader_without_a_position_output_is_a_diagnostic(tmp_path):
    """A mutation of MonoGame's SpriteEffect.fx gave the vertex output the semantic `SV_PositionSV_Position`:
    render indexed the missing position (IndexError); it is E0510 now."""
    from fxtool.cli import main
    fx = tmp_path / "nopos.fx"
    fx.write_text("struct v2p { float4 position : SV_PositionSV_Position; float4 color : COLOR0; };\n"
                  "v2p vs(float4 p : POSITION0) { v2p o; o.position = p; o.color = p; return o; }\n"
                  "float4 ps(float4 c : COLOR0) : COLOR0 { return c; }\n"
                  "technique t { pass p { VertexShader = compile vs_3_0 vs(); PixelShader = compile ps_3_0 ps(); } }\n")
    assert main(["render", str(fx), "--size", "8x8", "-o", str(tmp_path / "out.npy")]) == 2
    assert not (tmp_path / "out.npy").exists()


# A uniform passed whole as a compile argument that a static global passed beside it also reads
# (`static float2 offset = 0.5 / size;`, post_glow.fx): without a value it is the missing-uniform error, not the
# placeholder of a bound-only uniform reaching arithmetic (TypeError) — and with it the static reads it.
STATIC_BESIDE_BOUND = """
float2 size : VIEWPORTPIXELSIZE;
static float2 offset = float2(0.5, 0.5) / size;
float4 vs_main(float4 pos : POSITION, uniform float2 s, uniform float2 o) : POSITION
{ return pos + float4(o * s, 0, 0); }
float4 ps_main() : COLOR { return 1; }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(size, offset); PixelShader = compile ps_3_0 ps_main(); } }
"""


def test_a_uniform_a_static_argument_reads_is_not_bound_only():
    vs = fxtool.loads(STATIC_BESIDE_BOUND, "x.fx").compile_numpy("vs_main", dtype="float64")
    pos = np.array([[0.0, 0.0, 0.0, 1.0]])
    with pytest.raises(ValueError, match="missing uniform 'size'"):
        vs({"POSITION0": pos})
    out = vs({"POSITION0": pos}, {"size": [4.0, 8.0]})
    np.testing.assert_allclose(out["POSITION0"], [[0.5, 0.5, 0.0, 1.0]])  # o * s = (0.5 / s) * s
