"""Compile-time arguments and matrix vertex inputs in the GLSL backend, drawn in Mesa on 330, 300es and 100es:
a sampler bound by substitution (GLSL has no sampler locals), a function call as an argument (the callee is
emitted before the entry), uniforms and expressions, and `float4x4 m : BLENDWEIGHT` fed as four attributes."""
import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from gl_util import draw, quad
from helpers import pass_effect_text

TARGETS = ("330", "300es", "100es")
TEXEL = (0.25, 0.5, 0.75, 1.0)


def _load(tmp_path, text):
    path = tmp_path / "e.fx"
    path.write_text(text)
    return fxtool.load(path)


def _centre(ctx, prog, attributes, uniforms, textures=None):
    """The colour of the centre pixel of a full-screen quad."""
    return draw(ctx, prog, attributes, uniforms, textures)[0][4, 4]


@pytest.mark.parametrize("target", TARGETS)
def test_sampler_argument_is_substituted(gl_ctx, tmp_path, target):
    """`ps(gSampler)` with `uniform sampler2D s`: every use of s reads gSampler, also through a user function
    that takes a sampler parameter; no `sampler2D s = gSampler;` local (GLSL rejects it)."""
    text = pass_effect_text(
        "texture gTex; sampler2D gSampler = sampler_state { Texture = <gTex>; };\n"
        "float gain = 2.0;\n"
        "float4 look(sampler2D t, float2 uv) { return tex2D(t, uv); }\n",
        "uniform sampler2D s, uniform float k", "gSampler, gain * 0.25",
        "return look(s, float2(0.5, 0.5)) * k + tex2D(s, float2(0.25, 0.25)) * 0.0;")
    prog = emit_pass(_load(tmp_path, text), "t", "p", target)
    assert "sampler2D s" not in prog.fragment
    assert [s["name"] for s in prog.reflection["samplers"]] == ["gSampler"]
    tex = np.tile(np.array(TEXEL), (2, 2, 1))
    got = _centre(gl_ctx, prog, {"POSITION0": quad()}, {"gain": 2.0}, {"gSampler": tex})
    assert got == pytest.approx(np.array(TEXEL) * 0.5, abs=1e-3)


@pytest.mark.parametrize("target", TARGETS)
def test_call_argument_reaches_its_function(gl_ctx, tmp_path, target):
    """`ps(scale())` (post_starFilter.fx): scale() is only called by the argument, and is emitted before the
    entry that calls it."""
    text = pass_effect_text("float base = 0.2;\nfloat4 scale() { return (1.0 / (1.0 - base)).xxxx; }\n",
                            "uniform float4 k", "scale()", "return k * 0.5;")
    prog = emit_pass(_load(tmp_path, text), "t", "p", target)
    assert prog.fragment.index("scale()\n") < prog.fragment.index("ps_main(")
    got = _centre(gl_ctx, prog, {"POSITION0": quad()}, {"base": 0.5})
    assert got == pytest.approx([1.0, 1.0, 1.0, 1.0], abs=1e-5)


MATRIX_VS = """
struct vs_out { float4 pos : POSITION; float4 row : TEXCOORD0; float4 col : TEXCOORD1; };
vs_out vs_main(float4 pos : POSITION, float4x4 m : BLENDWEIGHT) {
    vs_out o;
    o.pos = pos;
    o.row = m[1];
    o.col = float4(m[0][2], m[1][2], m[2][2], m[3][2]);
    return o;
}
float4 ps_main(float4 row : TEXCOORD0, float4 col : TEXCOORD1) : COLOR0 { return row + col * 10.0; }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""


@pytest.mark.parametrize("target", TARGETS + ("110",))
@pytest.mark.parametrize("packing", ["", "row_major"])
def test_matrix_vertex_input_is_four_attributes(gl_ctx, tmp_path, target, packing):
    """A float4x4 vertex input takes BLENDWEIGHT0..3 at consecutive locations; register k holds column k of the
    HLSL matrix (D3D9's default column_major packing: MonoGame's Instancing.fx transposes it), row k under
    `#pragma pack_matrix(row_major)`."""
    pragma = f"#pragma pack_matrix({packing})\n" if packing else ""
    prog = emit_pass(_load(tmp_path, pragma + MATRIX_VS), "t", "p", target)
    attrs = prog.reflection["attributes"]
    assert [(a["semantic"], a["location"]) for a in attrs] == [
        ("POSITION0", 0), ("BLENDWEIGHT0", 1), ("BLENDWEIGHT1", 2), ("BLENDWEIGHT2", 3), ("BLENDWEIGHT3", 4)]
    held = "row" if packing else "column"
    assert attrs[2]["matrix"] == {"input": "m", "hlsl_type": "float4x4", "packing": packing or "column_major",
                                  "register": 1, "holds": f"{held} 1 of the HLSL matrix"}
    if target == "110":
        return  # no 110 context to draw in; the other targets draw
    registers = np.arange(16, dtype=float).reshape(4, 4) / 100.0  # register k = registers[k]
    hlsl = registers if packing else registers.T
    feed = {"POSITION0": quad()}
    feed.update({f"BLENDWEIGHT{k}": np.tile(registers[k], (6, 1)) for k in range(4)})
    got = _centre(gl_ctx, prog, feed, {})
    assert got == pytest.approx(hlsl[1] + hlsl[:, 2] * 10.0, abs=1e-5)


@pytest.mark.parametrize("target", ("330", "100es"))
def test_non_square_matrix_vertex_input(gl_ctx, tmp_path, target):
    """A float4x3 input is three float4 registers (its columns); 100es builds its padded mat4 from them."""
    text = """
struct vs_out { float4 pos : POSITION; float4 value : TEXCOORD0; };
vs_out vs_main(float4 pos : POSITION, float4x3 m : TEXCOORD2) {
    vs_out o;
    o.pos = pos;
    o.value = float4(mul(float4(1, 2, 3, 4), m), 1);
    return o;
}
float4 ps_main(float4 value : TEXCOORD0) : COLOR0 { return value; }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""
    prog = emit_pass(_load(tmp_path, text), "t", "p", target)
    assert [a["semantic"] for a in prog.reflection["attributes"]] == ["POSITION0", "TEXCOORD2", "TEXCOORD3",
                                                                       "TEXCOORD4"]
    registers = np.arange(12, dtype=float).reshape(3, 4) / 100.0
    feed = {"POSITION0": quad()}
    feed.update({f"TEXCOORD{2 + k}": np.tile(registers[k], (6, 1)) for k in range(3)})
    got = _centre(gl_ctx, prog, feed, {})
    assert got == pytest.approx(list(np.array([1, 2, 3, 4]) @ registers.T) + [1.0], abs=1e-5)


@pytest.mark.parametrize("target", TARGETS)
def test_matrix_varying(gl_ctx, tmp_path, target):
    """A float4x4 vertex output read by the pixel shader (post_color_matrix_effects.fx) travels as four varyings
    TEXCOORD1..4, one per register, and arrives whole."""
    text = """
struct vs_out { float4 pos : POSITION; float4x4 m : TEXCOORD1; };
vs_out vs_main(float4 pos : POSITION) {
    vs_out o;
    o.pos = pos;
    o.m = float4x4(0.00, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.10, 0.11, 0.12, 0.13, 0.14, 0.15);
    return o;
}
float4 ps_main(float4x4 m : TEXCOORD1) : COLOR0 { return m[1] + float4(m[0][2], m[1][2], m[2][2], m[3][2]) * 10; }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""
    prog = emit_pass(_load(tmp_path, text), "t", "p", target)
    assert [v["semantic"] for v in prog.reflection["varyings"]] == [f"TEXCOORD{k}" for k in range(1, 5)]
    hlsl = np.arange(16, dtype=float).reshape(4, 4) / 100.0
    got = _centre(gl_ctx, prog, {"POSITION0": quad()}, {})
    assert got == pytest.approx(hlsl[1] + hlsl[:, 2] * 10.0, abs=1e-5)


@pytest.mark.parametrize("target", TARGETS)
def test_generic_sampler_takes_the_dimension_of_its_bound_parameter(gl_ctx, tmp_path, target):
    """`sampler gS;` bound to `uniform sampler s` that the entry samples with texCUBE is a samplerCube."""
    text = ("sampler gS;\n"
            "float4 vs_main(float4 pos : POSITION, inout float3 d : TEXCOORD0) : POSITION { return pos; }\n"
            "float4 ps_main(uniform sampler s, float3 d : TEXCOORD0) : COLOR { return texCUBE(s, d); }\n"
            "technique t { pass p { VertexShader = compile vs_3_0 vs_main(); "
            "PixelShader = compile ps_3_0 ps_main(gS); } }\n")
    prog = emit_pass(_load(tmp_path, text), "t", "p", target)
    assert [s["type"] for s in prog.reflection["samplers"]] == ["samplerCube"]
    cube = np.tile(np.array(TEXEL), (6, 2, 2, 1))
    got = _centre(gl_ctx, prog, {"POSITION0": quad(), "TEXCOORD0": np.tile([1.0, 0.2, 0.1], (6, 1))}, {},
                  {"gS": cube})
    assert got == pytest.approx(TEXEL, abs=1e-3)
