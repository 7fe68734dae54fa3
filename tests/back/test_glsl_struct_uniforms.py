"""Struct uniforms in Mesa: the reflection lists each field's GLSL name and type, and run/mesa.py sets them field
by field (nested structs, arrays of structs, a padded non-square matrix field); drawn against the NumPy backend."""
import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from gl_util import draw, quad

SRC = """
struct inner { float2 a; float b; };
struct outer { inner in1; float4 c; float2x3 m; };
outer one;
inner many[2];
float4 main() : COLOR {
    return float4(one.in1.a, one.in1.b, 0) + one.c + float4(mul(float2(1, 10), one.m), 0)
           + float4(many[1].a, many[0].b, many[1].b) * 100;
}
technique t { pass p { PixelShader = compile ps_3_0 main(); } }
"""
VALUES = {
    "one": {"in1": {"a": np.array([1.0, 2.0]), "b": 3.0}, "c": np.array([0.5, 0.25, 0.125, 4.0]),
            "m": np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])},
    "many": [{"a": np.array([7.0, 8.0]), "b": 9.0}, {"a": np.array([0.1, 0.2]), "b": 0.3}],
}


@pytest.mark.parametrize("target", ["110", "330", "100es"])
def test_struct_uniforms_are_set_field_by_field(gl_ctx, target):
    effect = fxtool.loads(SRC, filename="structs.fx")
    program = emit_pass(effect, "t", "p", target)
    refl = {u["name"]: u for u in program.reflection["uniforms"]}
    assert [f["name"] for f in refl["one"]["fields"]] == ["in1", "c", "m"]
    assert [f["name"] for f in refl["one"]["fields"][0]["fields"]] == ["a", "b"]
    expected = np.asarray(effect.compile_numpy("main", dtype="float64")({}, VALUES, {}, n=1)["COLOR0"]).reshape(4)
    # by hand: in1 (1, 2, 3, 0) + c + (1, 10) m = (41, 52, 63) + (0.1, 0.2, 9, 0.3) * 100
    np.testing.assert_allclose(expected, [1 + 0.5 + 41 + 10, 2 + 0.25 + 52 + 20, 3 + 0.125 + 63 + 900, 4 + 30])
    got = draw(gl_ctx, program, {"POSITION0": quad()}, VALUES, size=(2, 2))[0][0, 0]
    np.testing.assert_allclose(got, expected, rtol=1e-5)
