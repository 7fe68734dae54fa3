"""Arrays of arrays in the GLSL backend: one flat GLSL array (GLSL 330 and ES 300 have no `float a[2][3]`), drawn in
Mesa on 110, 100es and 330, checked with glslangValidator, against values NumPy works out here from the initializers."""

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from fxtool.codes import G_UNSUPPORTED
from fxtool.diagnostics import FxError
from gl_util import assert_glslang_accepts, draw, quad

HEAD = """
float k;
static const float4 table[3][2] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12,
                                   13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24};
float sum3(float a[3]) { return a[0] + 10 * a[1] + 100 * a[2]; }
float corner(float a[2][3]) { return a[1][2]; }
float4 value_of() { BODY }
struct vs_out { float4 pos : POSITION; float4 value : TEXCOORD0; };
vs_out vs_main(float4 pos : POSITION) { vs_out o; o.pos = pos; o.value = value_of(); return o; }
float4 ps_main(float4 value : TEXCOORD0) : COLOR { return value; }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""
TABLE = np.arange(1, 25, dtype=float).reshape(3, 2, 4)
F = np.arange(1, 7, dtype=float).reshape(2, 3)  # float f[2][3] = {1, 2, 3, 4, 5, 6}
LOCAL = "float f[2][3] = {1, 2, 3, 4, 5, 6}; "

CASES = [
    ("element", LOCAL + "return float4(f[0][0], f[0][2], f[1][0], f[1][2]);", F[[0, 0, 1, 1], [0, 2, 0, 2]]),
    ("dynamic_index", LOCAL + "return float4(f[k][k], f[1][k], f[k][2], 0);", [F[1, 1], F[1, 1], F[1, 2], 0]),
    ("static_const", "return table[2][1] + table[k][0];", TABLE[2, 1] + TABLE[1, 0]),
    ("sub_array_argument", LOCAL + "return float4(sum3(f[1]), sum3(f[k - 1]), 0, 0);",
     [F[1] @ [1, 10, 100], F[0] @ [1, 10, 100], 0, 0]),
    ("whole_argument", LOCAL + "return float4(corner(f), 0, 0, 0);", [F[1, 2], 0, 0, 0]),
    ("element_writes", LOCAL + "f[1][0] = 9; f[k - 1][1] += 20; return float4(f[1][0], f[0][1], f[1][1], 0);",
     [9, F[0, 1] + 20, F[1, 1], 0]),
    ("copy", LOCAL + "float g[2][3] = f; g[0][0] = 7; return float4(g[0][0], g[1][2], f[0][0], 0);",
     [7, F[1, 2], F[0, 0], 0]),
    ("three_levels", "float c[2][2][3] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};"
     " return float4(c[1][0][2], c[k][1][0], sum3(c[0][1]), 0);", [9, 10, 4 + 50 + 600, 0]),
]


@pytest.mark.parametrize("target", ["110", "100es", "330"])
@pytest.mark.parametrize("name,body,expected", CASES, ids=[c[0] for c in CASES])
def test_arrays_of_arrays_draw_as_their_initializers_say(gl_ctx, tmp_path, target, name, body, expected):
    effect = fxtool.loads(HEAD.replace("BODY", body), filename=f"{name}.fx")
    if target in ("110", "100es") and "sum3(" in body:  # a sub-array value needs an array constructor
        with pytest.raises(FxError) as e:
            emit_pass(effect, "t", "p", target)
        assert e.value.diagnostics[0].code == G_UNSUPPORTED
        return
    program = emit_pass(effect, "t", "p", target)
    assert "][" not in program.vertex  # one flat array: no `float a[2][3]`
    assert_glslang_accepts(program, tmp_path)
    out = draw(gl_ctx, program, {"POSITION0": quad()}, {"k": 1.0}, size=(2, 2))[0]
    np.testing.assert_allclose(out[0, 0], expected, rtol=1e-6)
