"""fxtool.testing.strategies: inputs and uniforms drawn inside the stress domains of an entry (annotations,
direction names, the default range), overridable by semantic or name, in the shader's dtype."""
import numpy as np
from hypothesis import given, settings

import fxtool
from fxtool.testing import strategies

EFFECT = """
float gloss < float UIMin = 2; float UIMax = 64; > = 8;
float3 tint < string UIWidget = "Color"; > = float3(1, 1, 1);
float4 ps(float3 normal_world : TEXCOORD0, float3 light_dir : TEXCOORD1, float2 uv : TEXCOORD2,
          uniform float bias) : COLOR
{
    return float4(tint * pow(saturate(dot(normal_world, light_dir)), gloss) + bias, uv.x);
}
"""
PS = fxtool.loads(EFFECT, "strategies.fx").compile_numpy("ps")
PS64 = fxtool.loads(EFFECT, "strategies.fx").compile_numpy("ps", dtype="float64")


def test_the_domains_come_from_annotations_names_and_the_default():
    ins, unis = strategies.domains_of(PS)
    assert {k: d.describe() for k, (d, _) in ins.items()} == {"TEXCOORD0": "unit", "TEXCOORD1": "unit",
                                                            "TEXCOORD2": "[-10000.0, 10000.0]"}
    assert {k: d.describe() for k, (d, _) in unis.items()} == {"gloss": "[2.0, 64.0]", "tint": "[0.0, 1.0]",
                                                             "bias": "[-10000.0, 10000.0]"}
    ins, unis = strategies.domains_of(PS, {"light_dir": "hemisphere:normal_world", "uv": [0, 1], "bias": [0, 0]})
    assert ins["TEXCOORD1"][0].describe() == "hemisphere:TEXCOORD0" and ins["TEXCOORD2"][0].describe() == "[0.0, 1.0]"
    assert unis["bias"][0].describe() == "[0.0, 0.0]"


@settings(max_examples=25, deadline=None)
@given(strategies.arguments(PS, lanes=(1, 6), domains={"light_dir": "hemisphere:TEXCOORD0", "uv": [0, 1]}))
def test_drawn_values_lie_inside_their_domains_in_the_shaders_dtype(args):
    inputs, uniforms = args
    n = len(inputs["TEXCOORD0"])
    assert 1 <= n <= 6 and all(v.dtype == np.float32 and len(v) == n for v in inputs.values())
    for key in ("TEXCOORD0", "TEXCOORD1"):
        assert np.allclose(np.linalg.norm(inputs[key].astype(np.float64), axis=1), 1, atol=1e-6)
    assert ((inputs["TEXCOORD0"] * inputs["TEXCOORD1"]).sum(1) >= -1e-6).all()  # the upper hemisphere
    assert ((inputs["TEXCOORD2"] >= 0) & (inputs["TEXCOORD2"] <= 1)).all()
    assert 2 <= uniforms["gloss"] <= 64 and uniforms["tint"].shape == (3,)
    assert ((uniforms["tint"] >= 0) & (uniforms["tint"] <= 1)).all()
    out = PS(*args)["COLOR0"]
    assert out.shape == (n, 4) and np.isfinite(out).all()


@settings(max_examples=10, deadline=None)
@given(strategies.inputs(PS64, lanes=3))
def test_a_float64_shader_gets_float64_inputs(inputs):
    assert all(v.dtype == np.float64 and v.shape[0] == 3 for v in inputs.values())
