"""NumPy backend: compile-time arguments of every kind (issue 21): a static computed from uniforms, a function call,
an expression, a constant, a sampler, and an entry's `uniform sampler` parameter no pass binds."""
import numpy as np
import pytest

import fxtool
from fxtool.back.numpy import compile_entry, compile_pass

from helpers import pass_effect_text

UV = np.array([[0.1, 0.2], [0.3, 0.4]], np.float32)

# (id, globals, ps_main's uniform parameter, compile arguments, uniforms of the call, value the parameter gets)
ARGS = [
    # include/Quad.fxh of NVIDIA's library: a static computed from two uniforms, only the compile argument reads it
    ("static_from_uniforms", "float2 ScreenSize = {100, 50};\nfloat TexOffset = 0.5;\n"
     "static float2 TexelOffsets = float2(TexOffset / ScreenSize.x, TexOffset / ScreenSize.y);\n",
     "uniform float2 offs", "TexelOffsets", {}, (0.005, 0.01)),
    ("static_from_uniforms_set", "float2 ScreenSize = {100, 50};\nfloat TexOffset = 0.5;\n"
     "static float2 TexelOffsets = float2(TexOffset / ScreenSize.x, TexOffset / ScreenSize.y);\n",
     "uniform float2 offs", "TexelOffsets", {"ScreenSize": (10, 20)}, (0.05, 0.025)),
    # post_starFilter.fx: a call of a function that only the pass calls; 1 / (1 - 0.75) = 4
    ("function_call", "float Lo = 0.75;\nfloat2 scale() { return (1.0 / (1.0 - Lo)).xx; }\n",
     "uniform float2 offs", "scale()", {}, (4, 4)),
    # evaluated where the entry is bound, with the call's uniforms: 1 / (1 - 0.5) = 2
    ("function_call_uniform_set", "float Lo = 0.75;\nfloat2 scale() { return (1.0 / (1.0 - Lo)).xx; }\n",
     "uniform float2 offs", "scale()", {"Lo": 0.5}, (2, 2)),
    # a call with arguments, reading a static declared before it
    ("function_call_with_args", "static float k = 3;\nfloat2 twice(float2 v) { return 2 * v * k; }\n",
     "uniform float2 offs", "twice(float2(1, 0.5))", {}, (6, 3)),
    ("expression_of_uniforms", "float Gain = 1.5;\n", "uniform float2 offs", "float2(Gain * 2, Gain - 1)", {},
     (3, 0.5)),
    ("constant", "", "uniform float2 offs", "float2(7, -1)", {}, (7, -1)),
    ("uniform", "float2 Shift = {0.25, 0.5};\n", "uniform float2 offs", "Shift", {"Shift": (1, 2)}, (1, 2)),
]


@pytest.mark.parametrize("globals_, param, args, uniforms, value", [a[1:] for a in ARGS], ids=[a[0] for a in ARGS])
def test_compile_argument_is_bound_where_the_entry_is(globals_, param, args, uniforms, value):
    effect = fxtool.loads(pass_effect_text(globals_, f"float2 uv : TEXCOORD0, {param}", args,
                                           "return float4(uv + offs, 0, 1);"), filename="args.fx")
    _, ps = compile_pass(effect)
    out = ps({"TEXCOORD0": UV}, uniforms)["COLOR0"]
    want = np.concatenate([UV + np.asarray(value, np.float32), np.tile([0, 1], (2, 1))], axis=1)
    assert np.allclose(out, want, rtol=1e-6)


SAMPLER_FX = """
texture t1;
texture t2;
sampler2D s1 = sampler_state { Texture = <t1>; };
sampler2D s2 = sampler_state { Texture = <t2>; };
float4 ps_main(float2 uv : TEXCOORD0, uniform sampler2D s) : COLOR { return tex2D(s, uv); }
technique one { pass p { PixelShader = compile ps_3_0 ps_main(s1); } }
technique two { pass p { PixelShader = compile ps_3_0 ps_main(s2); } }
"""


def _flat(value):
    return np.full((4, 4, 4), value, np.float32)


def test_sampler_argument_binds_the_pass_sampler():
    effect = fxtool.loads(SAMPLER_FX, filename="samplers.fx")
    textures = {"t1": _flat(0.25), "t2": _flat(0.75)}
    for technique, value in (("one", 0.25), ("two", 0.75)):
        _, ps = compile_pass(effect, technique)
        assert np.allclose(ps({"TEXCOORD0": UV}, textures=textures)["COLOR0"], value)


def test_unbound_sampler_parameter_reads_the_texture_given_for_its_name():
    effect = fxtool.loads(SAMPLER_FX, filename="samplers.fx")
    ps = compile_entry(effect, "ps_main")
    assert np.allclose(ps({"TEXCOORD0": UV}, textures={"s": _flat(0.5)})["COLOR0"], 0.5)
    with pytest.raises(ValueError, match="'s'"):
        ps({"TEXCOORD0": UV})
