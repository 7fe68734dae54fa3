"""Non-square matrices on GLSL 110 and 100es (no matCxR there): every shape of mul, transpose, constructors,
indexing, swizzles, struct members, arrays, parameters and returns, drawn in Mesa on 110, 100es and 330 (which
has mat4x3 and friends) and compared with NumPy formulas written here, uniforms uploaded through the reflection."""

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from gl_util import assert_glslang_accepts, draw, quad

HEAD = """
float4x3 bones[3];
float3x4 m34;
float4x4 m44;
float2x3 m23;
float3x2 m32;
float4 v4;
float3 v3;
float2 v2;
int k;
struct S { float4x3 m; float x; };
float4x3 scaled(float4x3 m, float s) { return m * s; }
float2x3 rows23(float3 a, float3 b) { float2x3 r; r[0] = a; r[1] = b; return r; }
struct vs_out { float4 pos : POSITION; float4 value : TEXCOORD0; };
vs_out vs_main(float4 pos : POSITION) {
    vs_out o;
    o.pos = pos;
    o.value = VALUE;
    return o;
}
float4 ps_main(float4 value : TEXCOORD0) : COLOR { return value; }
technique t { pass p { VertexShader = compile vs_2_0 vs_main(); PixelShader = compile ps_2_0 ps_main(); } }
"""

rng = np.random.default_rng(7)
U = {"bones": rng.uniform(-1, 1, (3, 4, 3)), "m34": rng.uniform(-1, 1, (3, 4)), "m44": rng.uniform(-1, 1, (4, 4)),
     "m23": rng.uniform(-1, 1, (2, 3)), "m32": rng.uniform(-1, 1, (3, 2)), "v4": rng.uniform(-1, 1, 4),
     "v3": rng.uniform(-1, 1, 3), "v2": rng.uniform(-1, 1, 2), "k": 2}
b, m34, m44, m23, m32 = U["bones"], U["m34"], U["m44"], U["m23"], U["m32"]
v4, v3, v2 = U["v4"], U["v3"], U["v2"]


def f4(*parts):
    out = np.concatenate([np.atleast_1d(np.asarray(p, float)) for p in parts])
    return np.concatenate([out, np.zeros(4 - len(out))])


# (name, HLSL float4 expression or statements ending in `return`, NumPy value); HLSL mul(v, M) is v @ M
CASES = [
    ("mul_v_uniform", "float4(mul(v4, bones[1]), 0)", f4(v4 @ b[1])),
    ("mul_v_uniform_dynamic_index", "float4(mul(v4, bones[k]), 0)", f4(v4 @ b[2])),
    ("mul_v_truncated_uniform", "float4(mul(v3, (float3x3)bones[k]), 0)", f4(v3 @ b[2][:3, :3])),
    ("mul_uniform_v", "mul(bones[0], v3)", b[0] @ v3),
    ("mul_v_3x4", "mul(v3, m34)", v3 @ m34),
    ("mul_3x4_v", "float4(mul(m34, v4), 0)", f4(m34 @ v4)),
    ("mul_4x3_3x4", "mul(v4, mul(bones[2], m34))", v4 @ (b[2] @ m34)),
    ("mul_3x4_4x3", "float4(mul(v3, mul(m34, bones[0])), 0)", f4(v3 @ (m34 @ b[0]))),
    ("mul_4x4_4x3", "float4(mul(v4, mul(m44, bones[1])), 0)", f4(v4 @ (m44 @ b[1]))),
    ("mul_2x3_3x2", "float4(mul(v2, mul(m23, m32)), 0, 0)", f4(v2 @ (m23 @ m32))),
    ("mul_3x2_2x3", "float4(mul(v3, mul(m32, m23)), 0)", f4(v3 @ (m32 @ m23))),
    ("transpose_uniform", "mul(v3, transpose(bones[1]))", v3 @ b[1].T),
    ("transpose_local", "float2x3 a = m23; return float4(mul(v3, transpose(a)), 0, 0);", f4(v3 @ m23.T)),
    ("row_writes", "float2x3 a = m23; a[1] = v3; a._m00 = 5; return float4(mul(v2, a), 0);",
     f4(v2 @ np.array([[5, m23[0, 1], m23[0, 2]], list(v3)]))),
    ("construct_rows", "return float4(mul(v2, float2x3(v3, 1, 2, 3)), 0);", f4(v2 @ np.array([v3, [1, 2, 3]]))),
    ("construct_spanning_rows", "float4x3 a = float4x3(v4, v4, v4); return float4(mul(v4, a), 0);",
     f4(v4 @ np.concatenate([v4, v4, v4]).reshape(4, 3))),
    ("construct_from_matrix", "float3x2 a = float3x2(m23); return float4(mul(v3, a), 0, 0);",
     f4(v3 @ m23.reshape(3, 2))),
    ("initializer_list", "float3x2 q = {1, 2, 3, 4, 5, 6}; return float4(mul(v3, q), 0, 0);",
     f4(v3 @ np.arange(1, 7).reshape(3, 2))),
    ("splat", "float4x3 z = 2; return float4(mul(v4, z), 0);", f4(v4 @ np.full((4, 3), 2.0))),
    ("rows_and_swizzles", "float4(bones[1][2].zx, bones[k][1].y, m34[2].w)",
     np.array([b[1][2][2], b[1][2][0], b[2][1][1], m34[2][3]])),
    ("matrix_swizzle", "float4(bones[0]._m21_m32, m32._m10, m23[1][2])",
     np.array([b[0][2][1], b[0][3][2], m32[1][0], m23[1][2]])),
    ("struct_member", "S s; s.m = bones[1]; s.x = 2; return float4(mul(v4, s.m) * s.x, 0);", f4(2 * v4 @ b[1])),
    ("local_array", "float4x3 arr[2]; arr[0] = bones[0]; arr[1] = bones[2] * 2; return float4(mul(v4, arr[k - 1]), 0);",
     f4(v4 @ (2 * b[2]))),
    ("parameter_and_return", "float4(mul(v4, scaled(bones[1], 0.5)), 0)", f4(v4 @ (0.5 * b[1]))),
    ("returned_rows", "float4(mul(v2, rows23(v3, v3.zyx)), 0)", f4(v2 @ np.array([v3, v3[::-1]]))),
    ("truncations", "float4(mul(v4, (float4x3)m44) + mul(v2, (float2x3)m34), mul(v3, (float3x2)m34).y)",
     np.concatenate([v4 @ m44[:, :3] + v2 @ m34[:2, :3], [(v3 @ m34[:3, :2])[1]]])),
    ("written_uniform", "m34[1] = v4; return float4(mul(v3, m34));",
     v3 @ np.array([m34[0], v4, m34[2]])),
    ("written_uniform_array", "bones[1][0] = v3; return float4(mul(v4, bones[1]), 0);",
     f4(v4 @ np.array([v3, b[1][1], b[1][2], b[1][3]]))),
    ("componentwise", "float4(mul(v4, bones[0] + bones[1] * bones[2] - 1), 0)",
     f4(v4 @ (b[0] + b[1] * b[2] - 1))),
]


def _source(value: str) -> str:
    if "return" in value:  # statements: a helper function returns the value
        return HEAD.replace("struct vs_out", "float4 value_of() { " + value + " }\nstruct vs_out") \
            .replace("VALUE", "value_of()")
    return HEAD.replace("VALUE", value)


@pytest.mark.parametrize("target", ["110", "100es", "330"])
@pytest.mark.parametrize("name,value,expected", CASES, ids=[c[0] for c in CASES])
def test_non_square_values_draw_as_numpy_computes_them(gl_ctx, tmp_path, target, name, value, expected):
    program = emit_pass(fxtool.loads(_source(value), filename=f"{name}.fx"), "t", "p", target)
    assert_glslang_accepts(program, tmp_path)
    out = draw(gl_ctx, program, {"POSITION0": quad()}, U, size=(2, 2))[0]
    np.testing.assert_allclose(out[0, 0], expected, rtol=1e-5, atol=1e-5)


def test_uniform_reflection_says_how_to_upload():
    e = fxtool.loads(_source("float4(mul(v4, bones[k]), 0) + mul(v3, m34)"), filename="refl.fx")
    es = {u["name"]: u for u in emit_pass(e, "t", "p", "100es").reflection["uniforms"]}
    assert es["bones"]["type"] == "vec4[9]" and es["bones"]["layout"] == "columns"
    assert es["bones"]["vectors"] == 9 and es["bones"]["d3d9_registers"] == 9  # 3 per float4x3, as D3D9 packs it
    assert es["m34"]["type"] == "vec3[4]" and es["m34"]["d3d9_registers"] == 4
    assert es["m44"]["layout"] == "rows" and es["m44"]["d3d9_registers"] == 4
    core = {u["name"]: u for u in emit_pass(e, "t", "p", "330").reflection["uniforms"]}
    assert core["bones"]["type"] == "mat4x3[3]" and core["bones"]["layout"] == "rows"
    assert core["bones"]["vectors"] == 12 and core["bones"]["d3d9_registers"] == 9
    assert "column_major" == es["bones"]["d3d9_packing"]


def test_row_major_changes_the_d3d9_register_count_only():
    e = fxtool.loads(_source("float4(mul(v4, bones[k]), 0)").replace("float4x3 bones[3];",
                                                                      "row_major float4x3 bones[3];"), "rm.fx")
    u = next(u for u in emit_pass(e, "t", "p", "100es").reflection["uniforms"] if u["name"] == "bones")
    assert u["d3d9_registers"] == 12 and u["d3d9_packing"] == "row_major" and u["type"] == "vec4[9]"
