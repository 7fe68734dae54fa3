"""Component-wise intrinsics of matrices in the GLSL backend (GLSL's built-ins have no matrix overloads: each row is
one call), and matrices of one row or column (GLSL has no mat4x1: padded, back/glsl/matrices.py), drawn in Mesa on
110, 100es and 330 and compared with the NumPy formulas written here."""

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from gl_util import assert_glslang_accepts, draw, quad

HEAD = """
float2x3 a;
float2x3 b;
float2x2 c;
float4x1 col4;
float1x3 row3;
float4 v;
float4 value_of() { BODY }
struct vs_out { float4 pos : POSITION; float4 value : TEXCOORD0; };
vs_out vs_main(float4 pos : POSITION) { vs_out o; o.pos = pos; o.value = value_of(); return o; }
float4 ps_main(float4 value : TEXCOORD0) : COLOR { return value; }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""
U = {"a": np.array([[0.1, -0.7, 0.45], [1.3, 0.2, -0.25]]), "b": np.array([[0.9, 0.5, 1.5], [2.0, -0.4, 0.75]]),
     "c": np.array([[0.2, 0.6], [-0.3, 0.8]]), "col4": np.array([[0.5], [1.5], [-2.0], [3.0]]),
     "row3": np.array([[0.25, -0.5, 2.0]]), "v": np.array([1.0, 2.0, 3.0, 4.0])}
A, B, C = U["a"], U["b"], U["c"]
COL4, ROW3, V = U["col4"], U["row3"], U["v"]


def smoothstep(lo, hi, x):
    t = np.clip((x - lo) / (hi - lo), 0, 1)
    return t * t * (3 - 2 * t)


def first4(m):
    """float4 from a float2x3 row by row, as `(float4)` would not: the first two of each row."""
    return np.asarray(m)[:, :2].reshape(-1)


# (name, statements returning a float4 built from r = the matrix result, expected)
CASES = [
    ("smoothstep", "float2x3 r = smoothstep(a, b, 0.5 * (a + b));", first4(smoothstep(A, B, 0.5 * (A + B)))),
    ("lerp", "float2x3 r = lerp(a, b, 0.25);", first4(A + 0.25 * (B - A))),
    ("saturate", "float2x3 r = saturate(b);", first4(np.clip(B, 0, 1))),
    ("abs_min_max", "float2x3 r = max(abs(a), min(a, b));", first4(np.maximum(np.abs(A), np.minimum(A, B)))),
    ("clamp", "float2x3 r = clamp(b, a, 1.0);", first4(np.clip(B, A, 1.0))),
    ("frac_step", "float2x3 r = frac(b) + step(a, b);", first4(B - np.floor(B) + (B >= A))),
    ("square", "float2x2 r = smoothstep(0, 1, c);", first4(smoothstep(0, 1, C))),
]
# (name, an expression of type float4, expected): one-row and one-column matrices
ONE_WIDE = [
    ("column_uniform_rows", "float4(col4[0], col4[1], col4[2][0], col4._m30)", COL4[:, 0]),
    ("row_uniform", "float4(row3[0], row3._m00 + row3[0][2])", [*ROW3[0], ROW3[0, 0] + ROW3[0, 2]]),
    ("column_local", "float4(float4x1(1, 2, 3, 4) + col4)", np.arange(1, 5) + COL4[:, 0]),
    ("column_smoothstep", "float4(smoothstep((float4x1)0, (float4x1)4, col4))", smoothstep(0, 4, COL4[:, 0])),
    ("column_truncated", "float4((float3x1)col4, 7)", [*COL4[:3, 0], 7]),
    ("column_init_list", "float4x1 m = {v.w, v.z, v.y, v.x}; return (float4)m;", V[::-1]),
    ("mul_column_vector", "float4(mul((float3x1)col4, 2.0), 1)", [*(2 * COL4[:3, 0]), 1]),
    ("mul_vector_column", "mul(v, col4).xxxx", np.full(4, V @ COL4[:, 0])),
]


@pytest.mark.parametrize("target", ["110", "100es", "330"])
@pytest.mark.parametrize("name,body,expected", CASES, ids=[c[0] for c in CASES])
def test_componentwise_intrinsics_of_matrices_draw_as_numpy_computes_them(gl_ctx, tmp_path, target, name, body,
                                                                          expected):
    src = HEAD.replace("BODY", body + " return float4(r[0].xy, r[1].xy);")
    program = emit_pass(fxtool.loads(src, filename=f"{name}.fx"), "t", "p", target)
    assert_glslang_accepts(program, tmp_path)
    out = draw(gl_ctx, program, {"POSITION0": quad()}, U, size=(2, 2))[0]
    np.testing.assert_allclose(out[0, 0], expected, rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize("target", ["110", "100es", "330"])
@pytest.mark.parametrize("name,value,expected", ONE_WIDE, ids=[c[0] for c in ONE_WIDE])
def test_one_row_or_column_matrices_draw_as_numpy_computes_them(gl_ctx, tmp_path, target, name, value, expected):
    body = value if "return" in value else f"return {value};"
    program = emit_pass(fxtool.loads(HEAD.replace("BODY", body), filename=f"{name}.fx"), "t", "p", target)
    assert_glslang_accepts(program, tmp_path)
    assert "x1 " not in program.vertex and "mat1x" not in program.vertex
    out = draw(gl_ctx, program, {"POSITION0": quad()}, U, size=(2, 2))[0]
    np.testing.assert_allclose(out[0, 0], expected, rtol=1e-5, atol=1e-6)
