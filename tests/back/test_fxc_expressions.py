"""fxc-specific expressions real effects use (the comma operator, constructors as assignment targets, array
casts, literals and uniforms passed to user functions, uniforms as compile arguments): each drawn in Mesa from
its GLSL 330 and run by the NumPy backend, both against values worked out by hand."""
from __future__ import annotations

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from gl_util import draw, quad

CASES = [
    # (a = 3, b = 4, a + b) = 7; f((a, c)) passes c; the comma's left side runs first
    ("comma_operator", "float4 f(float x) { return x; }\n", "",
     "float a = 0, b = 1; float c = (a = 3, b = a + 1, a + b); return f((a, c)) + float4(b, 0, 0, 0);",
     (11, 7, 7, 7)),
    # ParallaxOcclusionMapping.fx:253 `float4(dxSize, dx) = ddx(...)`: the components spread in order
    ("constructor_target", "", "",
     "float2 p, q; float3 r; float s; float4(p, q) = float4(1, 2, 3, 4); float4(s, r) = float4(5, 6, 7, 8);"
     "return float4(p.y + q.x, q.y, s, r.z);", (5, 4, 5, 8)),
    # LocalDeformablePRT.fx:208 `(int[4])In.BlendIndices`: components become elements (int truncates)
    ("array_cast", "", "",
     "int i[4] = (int[4])float4(1.9, 2.2, -3.7, 4); float f[3] = (float[3])float3(0.5, 1.5, 2.5);"
     "return float4(i[0] + i[1], i[2], f[1], f[0] + f[2]);", (3, -3, 1.5, 3)),
    # a literal and a uniform passed to a parameter that the body broadcasts (lerp) and swizzles (.xxx)
    ("literal_argument", "float u = 0.5;\nfloat3 blend(float3 a, float3 b, float t) { return lerp(a, b, t) + t.xxx; }\n"
     "float4 tint(float4 c, float s) { float4 k = s; return c * k.wzyx; }\n", "",
     "float3 c = blend(float3(0, 1, 0), float3(1, 1, 1), 0.8); return tint(float4(c, 1), u);",
     (0.8, 0.9, 0.8, 0.5)),
]


def _effect_text(globals_, args, body):
    return (globals_ + "float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }\n"
            f"float4 ps_main() : COLOR {{ {body} }}\n"
            "technique t { pass p { VertexShader = compile vs_3_0 vs_main(); "
            f"PixelShader = compile ps_3_0 ps_main({args}); }} }}\n")


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_mesa_and_numpy_give_the_hand_values(gl_ctx, case):
    name, globals_, args, body, expected = case
    effect = fxtool.loads(_effect_text(globals_, args, body), filename=f"{name}.fx")
    program = emit_pass(effect, "t", "p", "330")
    out = draw(gl_ctx, program, {"POSITION0": quad()}, {}, size=(2, 2))[0]
    np.testing.assert_allclose(out[0, 0], np.array(expected, dtype=np.float32), rtol=1e-5, atol=1e-5)
    res = effect.compile_numpy("ps_main")({}, {}, n=3)["COLOR0"]
    np.testing.assert_allclose(res, np.tile(np.array(expected, dtype=np.float32), (3, 1)), rtol=1e-5, atol=1e-5)


def test_uniform_compile_argument_is_declared_and_uploaded(gl_ctx):
    """DepthOfField.fx:305 `compile ps_2_0 f(TwelveKernel, 12)`: the uniform array is declared in the GLSL
    and listed for upload in the reflection."""
    src = ("float2 kernel[3];\nfloat scale = 2;\n"
           "float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }\n"
           "float4 ps_main(uniform float2 k[3], uniform float s) : COLOR { return float4(k[0] + k[2], k[1]) * s; }\n"
           "technique t { pass p { VertexShader = compile vs_2_0 vs_main(); "
           "PixelShader = compile ps_2_0 ps_main(kernel, scale * 2); } }\n")
    effect = fxtool.loads(src, filename="args.fx")
    program = emit_pass(effect, "t", "p", "330")
    ups = {u["name"]: u for u in program.reflection["uniforms"]}
    assert ups["kernel"]["upload"] and ups["scale"]["upload"]
    kernel = np.array([[1, 2], [3, 4], [5, 6]], dtype=np.float32)
    out = draw(gl_ctx, program, {"POSITION0": quad()}, {"kernel": kernel, "scale": 0.5}, size=(2, 2))[0]
    # (k0 + k2, k1) * (0.5 * 2) = (6, 8, 3, 4)
    np.testing.assert_allclose(out[0, 0], [6, 8, 3, 4], rtol=1e-6)


WRITES_UNIFORM = ("float gain = 2;\nfloat3 tint;\n"
                  "float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }\n"
                  "float4 ps_main() : COLOR { gain *= 3; tint.y = gain; return float4(gain, tint); }\n"
                  "technique t { pass p { VertexShader = compile vs_2_0 vs_main(); "
                  "PixelShader = compile ps_2_0 ps_main(); } }\n")


def test_writes_to_a_uniform_use_a_per_invocation_copy(gl_ctx):
    """FX Composer-era effects write non-static globals (D3DX9's backwards-compatibility mode): W0004, and
    the shader writes a copy initialized from the uniform the application uploads."""
    effect = fxtool.loads(WRITES_UNIFORM, filename="writes.fx")
    assert [w.code for w in effect.warnings] == ["W0004", "W0004"]
    program = emit_pass(effect, "t", "p", "330")
    assert {u["name"] for u in program.reflection["uniforms"] if u["upload"]} == {"gain", "tint"}
    out = draw(gl_ctx, program, {"POSITION0": quad()}, {"gain": 0.5, "tint": [1, 2, 3]}, size=(2, 2))[0]
    # gain = 0.5 * 3 = 1.5; tint = (1, 1.5, 3)
    np.testing.assert_allclose(out[0, 0], [1.5, 1, 1.5, 3], rtol=1e-6)
    res = effect.compile_numpy("ps_main")({}, {"gain": 0.5, "tint": [1, 2, 3]}, n=2)["COLOR0"]
    np.testing.assert_allclose(res, [[1.5, 1, 1.5, 3]] * 2, rtol=1e-6)


def test_writes_to_a_uniform_are_errors_in_plain_shader_files():
    from fxtool.diagnostics import FxError
    with pytest.raises(FxError) as err:
        fxtool.loads("float gain;\nfloat4 main() : COLOR { gain = 1; return gain; }\n", filename="p.psh")
    assert [(d.code, d.span.line) for d in err.value.diagnostics] == [("E0207", 2)]
