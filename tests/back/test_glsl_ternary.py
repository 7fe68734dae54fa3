"""`c ? a : b` whose branches change state (an assignment, an increment, a call of a function that writes a global):
SM 2/3 evaluates both branches and then chooses, GLSL's `?:` only the chosen one, so the GLSL backend passes both
to a helper function (back/glsl/exprs.py select_both). Drawn in Mesa on 110, 100es and 330, and run in NumPy,
against values worked out by hand (vkd3d's ternary.shader_test:55 is the first case)."""

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from gl_util import assert_glslang_accepts, draw, quad

HEAD = """float4 f;  // (1, 0, 0, 0)
static float cnt = 0;
float bump() { cnt += 1; return cnt; }
float tick() { static float n = 0; n += 1; return n; }
float sq(float x) { float y = x * x; return y; }
float4 ps_main() : COLOR { BODY }
float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""
CASES = [
    # true: f3 = 0.5 + 0.2, and the branch not chosen still assigns f2
    ("scalar_true", "float f1 = 0.1, f2 = 0.2, f3; f3 = f.x ? (f1 = 0.5) + 0.2 : (f2 = 0.6);"
     " return float4(f1, f2, f3, 0);", [0.5, 0.6, 0.7, 0]),
    ("scalar_false", "float f1 = 0.1, f2 = 0.2, f3; f3 = f.y ? (f1 = 0.5) + 0.2 : (f2 = 0.6);"
     " return float4(f1, f2, f3, 0);", [0.5, 0.6, 0.6, 0]),
    # g += 1 gives (2, 3), then g *= 3 gives (6, 9); component x chooses the first, y the second
    ("vector_condition", "float2 g = float2(1, 2); float2 h = f.xy ? (g += 1) : (g *= 3); return float4(h, g);",
     [2, 9, 6, 9]),
    # the call that is not chosen still counts
    ("call_not_chosen", "float r = f.y ? bump() : 5; return float4(r, cnt, 0, 0);", [5, 1, 0, 0]),
    ("call_chosen", "float r = f.x ? bump() : 5; return float4(r, cnt, 0, 0);", [1, 1, 0, 0]),
    ("increment", "float i = 3; float r = f.x ? 7 : i++; return float4(r, i, 0, 0);", [7, 4, 0, 0]),
    # a static local keeps its count between calls: the call not chosen is the first
    ("static_local", "float r = f.y ? tick() : 5; return float4(r, tick(), 0, 0);", [5, 2, 0, 0]),
]
U = {"f": np.array([1.0, 0.0, 0.0, 0.0])}


@pytest.mark.parametrize("target", ["110", "100es", "330"])
@pytest.mark.parametrize("name,body,expected", CASES, ids=[c[0] for c in CASES])
def test_both_branches_run_as_in_sm3(gl_ctx, tmp_path, target, name, body, expected):
    effect = fxtool.loads(HEAD.replace("BODY", body), filename=f"{name}.fx")
    got = effect.compile_numpy("ps_main")({}, U, n=1)["COLOR0"][0]
    np.testing.assert_allclose(got, expected, rtol=1e-6)
    program = emit_pass(effect, "t", "p", target)
    assert_glslang_accepts(program, tmp_path)
    out = draw(gl_ctx, program, {"POSITION0": quad()}, U, size=(2, 2))[0]
    np.testing.assert_allclose(out[0, 0], expected, rtol=1e-6)


def test_a_ternary_that_changes_nothing_stays_a_ternary():
    # a call of a function that only computes (its own locals) need not run when not chosen
    body = "float a = 1, b = 2; return f.x ? a : sq(b) + sq(a);"
    effect = fxtool.loads(HEAD.replace("BODY", body), filename="plain.fx")
    fragment = emit_pass(effect, "t", "p", "330").fragment
    assert "fx_select" not in fragment and " ? " in fragment


LOGICAL = [
    # `||` and `&&` evaluate both operands in SM 2/3: the call counts though the left operand decides
    ("or_decided_left", "bool r = f.x || bump() > 0; return float4(r, cnt, 0, 0);", [1, 1, 0, 0]),
    ("and_decided_left", "bool r = f.y && bump() > 0; return float4(r, cnt, 0, 0);", [0, 1, 0, 0]),
    ("vector_or", "float2 g = 0; bool2 r = f.xy || (g += 1); return float4(r, g);", [1, 1, 1, 1]),
]


@pytest.mark.parametrize("target", ["110", "100es", "330"])
@pytest.mark.parametrize("name,body,expected", LOGICAL, ids=[c[0] for c in LOGICAL])
def test_both_operands_of_and_or_run_as_in_sm3(gl_ctx, tmp_path, target, name, body, expected):
    test_both_branches_run_as_in_sm3(gl_ctx, tmp_path, target, name, body, expected)
