"""1x1 matrices in the GLSL backend: mul(float1x3, float3x1) is a float1x1, which GLSL has no type for (no mat1):
it is a float on every target. Checked with glslangValidator on the five targets and drawn in Mesa against the
NumPy backend and NumPy formulas written here."""

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from gl_util import assert_glslang_accepts, draw, quad

HEAD = """
float1x3 row3;
float3x1 col3;
float1x2 row2;
float4 main() : COLOR { VALUE }
technique t { pass p { PixelShader = compile ps_3_0 main(); } }
"""
U = {"row3": np.array([[1.0, 2.0, 3.0]]), "col3": np.array([[4.0], [5.0], [6.0]]), "row2": np.array([[7.0, 8.0]])}
DOT = 1 * 4 + 2 * 5 + 3 * 6  # row3 . col3 = 32

CASES = [
    ("assigned", "float r = mul(row3, col3); return float4(r, 0, 0, 1);", [DOT, 0, 0, 1]),
    ("constructor_argument", "return float4(mul(row3, col3), 1, 2, 3);", [DOT, 1, 2, 3]),
    ("cast", "return float4((float)mul(row3, col3) * 2, 0, 0, 1);", [2 * DOT, 0, 0, 1]),
    ("element_and_swizzle", "return float4(mul(row3, col3)[0][0], mul(row3, col3)._m00, 0, 1);", [DOT, DOT, 0, 1]),
    ("arithmetic", "return float4(mul(row3, col3) + mul(row3, col3) * 0.5, 0, 0, 1);", [1.5 * DOT, 0, 0, 1]),
    ("operand_of_mul", "return float4((float2)mul(mul(row3, col3), row2), 0, 1);", [DOT * 7, DOT * 8, 0, 1]),
    ("transpose", "return float4(transpose(mul(row3, col3)), 0, 0, 1);", [DOT, 0, 0, 1]),
    ("determinant", "return float4(determinant(mul(row3, col3)), 0, 0, 1);", [DOT, 0, 0, 1]),
]


@pytest.mark.parametrize("target", ["110", "120", "330", "100es", "300es"])
@pytest.mark.parametrize("name,value,expected", CASES, ids=[c[0] for c in CASES])
def test_a_one_by_one_matrix_is_a_float_in_glsl(gl_ctx, tmp_path, target, name, value, expected):
    effect = fxtool.loads(HEAD.replace("VALUE", value), filename=f"{name}.fx")
    program = emit_pass(effect, "t", "p", target)
    for text in (program.vertex, program.fragment):
        assert "mat1" not in text.replace("mat1x", "")  # no mat1 type (fx_mat1x3 helpers are fine)
    assert_glslang_accepts(program, tmp_path)
    numpy_out = np.asarray(effect.compile_numpy("main", dtype="float64")({}, U, {}, n=1)["COLOR0"]).reshape(4)
    np.testing.assert_allclose(numpy_out, expected)
    got = draw(gl_ctx, program, {"POSITION0": quad()}, U, size=(2, 2))[0][0, 0]
    np.testing.assert_allclose(got, numpy_out, rtol=1e-6)
