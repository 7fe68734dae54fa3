"""Matrix shader interfaces as D3D9 feeds them: an array of matrices as a vertex input takes its elements'
registers in order (`float4x4 m[2] : BLENDWEIGHT0`: BLENDWEIGHT0..7) on both backends, and the NumPy backend
reads a matrix input from its registers as the GLSL attributes do (or whole, under the first semantic); a
matrix pixel shader output stays G0102 (D3D9's pixel outputs are a float4 COLOR[n] per render target and DEPTH).
Drawn in Mesa and run by NumPy, both against the values the registers hold."""
from __future__ import annotations

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from fxtool.diagnostics import FxError
from gl_util import draw, quad

ARRAY_VS = """
struct vs_out {{ float4 pos : POSITION; float4 a : TEXCOORD0; float4 b : TEXCOORD1; }};
{pragma}vs_out vs_main(float4 pos : POSITION, float4x4 m[2] : BLENDWEIGHT0, float4 after : TEXCOORD5) {{
    vs_out o;
    o.pos = pos;
    o.a = m[0][1] + after * 100.0;
    o.b = float4(m[1][0][3], m[1][2][1], m[1][3][3], m[0][3][0]);
    return o;
}}
float4 ps_main(float4 a : TEXCOORD0, float4 b : TEXCOORD1) : COLOR0 {{ return a + b * 10.0; }}
technique t {{ pass p {{ VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); }} }}
"""
REGISTERS = np.arange(32, dtype=float).reshape(8, 4) / 1000.0  # BLENDWEIGHT k holds REGISTERS[k]
AFTER = np.array([0.5, 0.25, 0.125, 1.0]) / 100.0


def _expected(packing: str) -> np.ndarray:
    # register 4e + k is row k (row_major) or column k (column_major) of element e
    m = [REGISTERS[4 * e:4 * e + 4] if packing else REGISTERS[4 * e:4 * e + 4].T for e in range(2)]
    a = m[0][1] + AFTER * 100.0
    b = np.array([m[1][0][3], m[1][2][1], m[1][3][3], m[0][3][0]])
    return a + b * 10.0


def _feed(n: int) -> dict:
    feed = {f"BLENDWEIGHT{k}": np.tile(REGISTERS[k], (n, 1)) for k in range(8)}
    feed["TEXCOORD5"] = np.tile(AFTER, (n, 1))
    return feed


@pytest.mark.parametrize("target", ("330", "300es"))
@pytest.mark.parametrize("packing", ["", "row_major"])
def test_an_array_of_matrices_is_a_vertex_input_on_both_backends(gl_ctx, target, packing):
    pragma = f"#pragma pack_matrix({packing})\n" if packing else ""
    effect = fxtool.loads(ARRAY_VS.format(pragma=pragma), filename="arr.fx")
    prog = emit_pass(effect, "t", "p", target)
    attrs = prog.reflection["attributes"]
    assert [a["semantic"] for a in attrs] == ["POSITION0"] + [f"BLENDWEIGHT{k}" for k in range(8)] + ["TEXCOORD5"]
    assert [a["location"] for a in attrs] == list(range(10))
    assert attrs[6]["matrix"]["element"] == 1 and attrs[6]["matrix"]["register"] == 1
    expected = _expected(packing)
    got = draw(gl_ctx, prog, {"POSITION0": quad(), **_feed(6)}, {}, size=(8, 8))[0][4, 4]
    np.testing.assert_allclose(got, expected, rtol=1e-5, atol=1e-6)
    vs = effect.compile_numpy("vs_main", stage="vertex")
    out = vs({"POSITION0": np.tile([0.0, 0, 0, 1], (3, 1)), **_feed(3)}, {})
    np.testing.assert_allclose(out["TEXCOORD0"] + out["TEXCOORD1"] * 10.0, np.tile(expected, (3, 1)), rtol=1e-6)


def test_numpy_takes_a_matrix_input_from_its_registers_or_whole():
    text = ARRAY_VS.format(pragma="").replace("float4x4 m[2] : BLENDWEIGHT0", "float4x4 one : BLENDWEIGHT0") \
        .replace("m[0]", "one").replace("m[1]", "one")
    vs = fxtool.loads(text, filename="one.fx").compile_numpy("vs_main", stage="vertex")
    pos = np.tile([0.0, 0, 0, 1], (2, 1))
    by_registers = vs({"POSITION0": pos, **_feed(2)}, {})
    hlsl = REGISTERS[:4].T  # column_major: register k is column k
    whole = vs({"POSITION0": pos, "BLENDWEIGHT0": np.tile(hlsl.reshape(16), (2, 1)),
                "TEXCOORD5": np.tile(AFTER, (2, 1))}, {})
    np.testing.assert_allclose(by_registers["TEXCOORD0"], np.tile(hlsl[1] + AFTER * 100.0, (2, 1)), rtol=1e-6)
    for key in ("TEXCOORD0", "TEXCOORD1"):
        np.testing.assert_allclose(whole[key], by_registers[key], rtol=1e-6)


def test_a_matrix_pixel_shader_output_is_g0102_with_the_reason():
    text = ("float4 vs_main(float4 p : POSITION) : POSITION { return p; }\n"
            "float4x4 ps_main() : COLOR0 { return 1; }\n"
            "technique t { pass p { VertexShader = compile vs_3_0 vs_main();\n"
            "PixelShader = compile ps_3_0 ps_main(); } }")
    with pytest.raises(FxError) as e:
        emit_pass(fxtool.loads(text, filename="out.fx"), "t", "p", "330")
    d = e.value.diagnostics[0]
    assert d.code == "G0102" and "a float4 COLOR[n] per render target" in d.message


def test_an_array_output_is_one_semantic_per_element_on_both_backends(gl_ctx):
    """`float2 uv[3] : TEXCOORD1` written by a vertex shader: TEXCOORD1..3 (NVIDIA's post_bloom.fx blur taps),
    from NumPy as from the GLSL varyings a pixel shader reads."""
    text = """struct vs_out { float4 pos : POSITION; float2 uv[3] : TEXCOORD1; };
vs_out vs_main(float4 pos : POSITION) {
    vs_out o; o.pos = pos;
    for (int i = 0; i < 3; i++) o.uv[i] = float2(i + 1, 10 * (i + 1)) * 0.01;
    return o;
}
float4 ps_main(float2 a : TEXCOORD1, float2 b : TEXCOORD2, float2 c : TEXCOORD3) : COLOR0 {
    return float4(a.x, b.x, c.x, a.y + b.y + c.y);
}
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""
    effect = fxtool.loads(text, filename="taps.fx")
    out = effect.compile_numpy("vs_main", stage="vertex")({"POSITION0": np.tile([0.0, 0, 0, 1], (2, 1))}, {})
    for k in range(3):
        np.testing.assert_allclose(out[f"TEXCOORD{k + 1}"], np.tile([(k + 1) * 0.01, (k + 1) * 0.1], (2, 1)),
                                   rtol=1e-6)
    got = draw(gl_ctx, emit_pass(effect, "t", "p", "330"), {"POSITION0": quad()}, {}, size=(4, 4))[0][2, 2]
    np.testing.assert_allclose(got, [0.01, 0.02, 0.03, 0.6], rtol=1e-5)


def test_stress_drives_an_entry_with_an_array_input(capsys):
    """`fxtool stress` names an array input's elements as the NumPy backend binds them (fuzz: post_bloom.fx's
    PS_Blur7 reads `float2 UV[8] : TEXCOORD0`, a ValueError escaped)."""
    from fxtool.cli import main
    from helpers import CORPORA
    assert main(["stress", str(CORPORA / "nvidia" / "post_bloom.fx"), "--entry", "PS_Blur7", "--budget", "8"]) in (0, 1)
    out = capsys.readouterr().out
    assert "'TEXCOORD7'" in out
