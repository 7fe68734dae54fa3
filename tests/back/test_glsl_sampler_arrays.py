"""Sampler arrays in the GLSL backend: `uniform sampler2D samB[2];`, each element bound to its own texture unit in
the reflection (`samB[1]`, as D3D9's sampler registers name it), checked with glslangValidator on the five targets
and drawn in Mesa against the NumPy backend given the same textures."""

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from fxtool.codes import G_UNSUPPORTED
from gl_util import assert_glslang_accepts, draw, quad

TARGETS = ["110", "120", "330", "100es", "300es"]

# vkd3d's sampler.shader_test (the SM 1-3 probe): three samplers, two of them arrays read at constant indices
SAMPLERS = """sampler samA;
sampler samB[2];
sampler samC[3];
float4 main() : COLOR {
    return 100 * tex2D(samC[2], float2(0, 0)) + 10 * tex2D(samB[0], float2(0, 0)) + tex2D(samA, float2(0, 0));
}
technique t { pass p { PixelShader = compile ps_3_0 main(); } }
"""

# an explicit register on an array, and both elements read: units 2 and 3; samA takes the lowest free unit
REGISTERED = """sampler samA;
sampler pair[2] : register(s2);
float4 main() : COLOR {
    return 100 * tex2D(pair[1], float2(0, 0)) + 10 * tex2D(pair[0], float2(0, 0)) + tex2D(samA, float2(0, 0));
}
technique t { pass p { PixelShader = compile ps_3_0 main(); } }
"""


def one_texel(value: float) -> np.ndarray:
    """A 1x1 RGBA texture: (value, value, value, 1)."""
    return np.array([[[value, value, value, 1.0]]], np.float32)


def validated(program, tmp_path):
    assert_glslang_accepts(program, tmp_path)


def numpy_colour(effect, textures) -> np.ndarray:
    out = effect.compile_numpy("main", dtype="float64")({}, {}, textures, n=1)
    return np.asarray(out["COLOR0"]).reshape(4)


@pytest.mark.parametrize("target", TARGETS)
@pytest.mark.parametrize("src,units", [
    (SAMPLERS, {"samA": 0, "samB[0]": 1, "samC[0]": 2, "samC[1]": 3, "samC[2]": 4}),
    (REGISTERED, {"samA": 0, "pair[0]": 2, "pair[1]": 3}),
], ids=["sampler_test", "registered"])
def test_each_element_of_a_sampler_array_reads_its_own_texture(gl_ctx, tmp_path, target, src, units):
    effect = fxtool.loads(src, filename="arrays.fx")
    program = emit_pass(effect, "t", "p", target)
    samplers = program.reflection["samplers"]
    assert {s["name"]: s["unit"] for s in samplers} == units
    assert all(s["glsl_name"] == s["name"] and s["type"] == "sampler2D" for s in samplers)
    validated(program, tmp_path)
    textures = {name: one_texel(k + 1) for k, name in enumerate(units)}  # each element its own value
    expected = numpy_colour(effect, textures)
    got = draw(gl_ctx, program, {"POSITION0": quad()}, {}, textures, size=(2, 2))[0][0, 0]
    np.testing.assert_allclose(got, expected, rtol=1e-6)
    # the values themselves: element k's texture, weighted as the shader weights it
    if src is SAMPLERS:
        assert got[0] == 100 * 5 + 10 * 2 + 1
    else:
        assert got[0] == 100 * 3 + 10 * 2 + 1


@pytest.mark.parametrize("target", ["110", "330", "300es"])
def test_a_generic_sampler_array_takes_the_dimension_of_its_lookups(gl_ctx, tmp_path, target):
    src = """sampler vol[2];
    float4 main() : COLOR { return 10 * tex3D(vol[1], float3(0.5, 0.5, 0.5)) + tex3D(vol[0], float3(0, 0, 0)); }
    technique t { pass p { PixelShader = compile ps_3_0 main(); } }"""
    effect = fxtool.loads(src, filename="volume.fx")
    program = emit_pass(effect, "t", "p", target)
    assert [(s["name"], s["type"], s["unit"]) for s in program.reflection["samplers"]] == [
        ("vol[0]", "sampler3D", 0), ("vol[1]", "sampler3D", 1)]
    validated(program, tmp_path)
    textures = {"vol[0]": np.full((1, 1, 1, 4), 1.0, np.float32), "vol[1]": np.full((1, 1, 1, 4), 2.0, np.float32)}
    expected = numpy_colour(effect, textures)
    got = draw(gl_ctx, program, {"POSITION0": quad()}, {}, textures, size=(2, 2))[0][0, 0]
    np.testing.assert_allclose(got, expected, rtol=1e-6)
    assert got[0] == 21


MIXED = {
    # vkd3d's combined-samplers.shader_test: tex1D and tex2D of one array's elements (fxc allows it below SM 4)
    "1d_2d": ("10 * tex2D(sam[0], float2(0, 0)) + tex1D(sam[1], 0)", ["sampler2D", "sampler1D"],
              {"sam[0]": one_texel(0.5), "sam[1]": np.array([[1.0, 1.0, 1.0, 1.0]], np.float32)}, 6),
    "2d_3d": ("10 * tex2D(sam[0], float2(0, 0)) + tex3D(sam[1], float3(0, 0, 0))", ["sampler2D", "sampler3D"],
              {"sam[0]": one_texel(0.5), "sam[1]": np.full((1, 1, 1, 4), 2.0, np.float32)}, 7),
}


@pytest.mark.parametrize("target", TARGETS)
@pytest.mark.parametrize("case", sorted(MIXED))
def test_a_sampler_array_of_mixed_dimensions_is_a_uniform_per_element(gl_ctx, tmp_path, target, case):
    body, types, textures, red = MIXED[case]
    src = f"""sampler sam[2];
    float4 main() : COLOR {{ return {body}; }}
    technique t {{ pass p {{ PixelShader = compile ps_3_0 main(); }} }}"""
    effect = fxtool.loads(src, filename="mixed.fx")
    if target == "100es" and case == "2d_3d":  # GLSL ES 1.00 has no 3D textures
        with pytest.raises(fxtool.FxError):
            emit_pass(effect, "t", "p", target)
        return
    program = emit_pass(effect, "t", "p", target)
    if target in ("100es", "300es"):  # no 1D textures: bound as N x 1 2D textures
        types = [t.replace("1D", "2D") for t in types]
    assert [(s["name"], s["glsl_name"], s["type"], s["unit"]) for s in program.reflection["samplers"]] == [
        ("sam[0]", "sam_0", types[0], 0), ("sam[1]", "sam_1", types[1], 1)]
    validated(program, tmp_path)
    expected = numpy_colour(effect, textures)
    got = draw(gl_ctx, program, {"POSITION0": quad()}, {}, textures, size=(2, 2))[0][0, 0]
    np.testing.assert_allclose(got, expected, rtol=1e-6)
    assert got[0] == red


def test_a_lookup_that_does_not_fit_the_glsl_type_of_a_sampler_array_is_reported():
    # a non-constant index: the array stays one GLSL array (sampler2D by sam[0]'s lookup), which tex1D cannot read
    src = """sampler sam[2]; int k;
    float4 main() : COLOR { return tex2D(sam[0], float2(0, 0)) + tex1D(sam[k], 0); }
    technique t { pass p { PixelShader = compile ps_3_0 main(); } }"""
    with pytest.raises(fxtool.FxError) as e:
        emit_pass(fxtool.loads(src, filename="dynamic.fx"), "t", "p", "330")
    d = e.value.diagnostics[0]
    assert d.code == G_UNSUPPORTED and "tex1D" in d.message and d.span.line == 2
