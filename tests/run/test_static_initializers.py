"""Globals whose initializers call user functions: the NumPy backend and the GLSL backend drawn in Mesa give the
values derived by hand, in every declaration order fxc accepts (direct call, through another static, a function
defined after a prototype, chained statics, a function that writes a global, preshaders)."""
from __future__ import annotations

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass

from gl_util import draw, quad
from helpers import pass_effect_text

# (id, globals, pixel shader's return value, uniforms set by the caller, expected float4)
FORMS = [
    # the reproduction: -normalize((0, 0, 1))
    ("direct_call", "float3 spot_dir_world = {0, 0, 1};\n"
     "float3 spot_vector() { return normalize(spot_dir_world); }\n"
     "static float3 spot_dir = -spot_vector();\n", "float4(spot_dir, 1)", {}, (0, 0, -1, 1)),
    # the same with the uniform set: -normalize((3, 0, 4)) = (-0.6, 0, -0.8)
    ("direct_call_uniform_set", "float3 spot_dir_world = {0, 0, 1};\n"
     "float3 spot_vector() { return normalize(spot_dir_world); }\n"
     "static float3 spot_dir = -spot_vector();\n", "float4(spot_dir, 1)", {"spot_dir_world": (3, 0, 4)},
     (-0.6, 0, -0.8, 1)),
    # through another static: a = normalize((0, 3, 4)) = (0, .6, .8), s = 2a
    ("through_static", "float3 w = {0, 3, 4};\nfloat3 f() { return normalize(w); }\n"
     "static float3 a = f();\nstatic float3 s = a * 2;\n", "float4(s, 1)", {}, (0, 1.2, 1.6, 1)),
    # prototype first, the static, then the uniform and the body it reads: s = (0, 3, 4) + 1
    ("function_defined_after", "float3 f();\nstatic float3 s = f() + 1;\nfloat3 w = {0, 3, 4};\n"
     "float3 f() { return w; }\n", "float4(s, 1)", {}, (1, 4, 5, 1)),
    # the function reads a constant static declared after the caller's static: s = 2 + 1
    ("reads_static_declared_later", "float g();\nstatic float s = g() + 1;\nstatic float k = 2;\n"
     "float g() { return k; }\n", "float4(s, k, 0, 1)", {}, (3, 2, 0, 1)),
    # chained: a = f(1) = 2, b = h() = a + 1 = 3, c = f(b) + a = 6 + 2 = 8
    ("chained_statics", "float f(float x) { return x * 2; }\nstatic float a = f(1);\n"
     "float h() { return a + 1; }\nstatic float b = h();\nstatic float c = f(b) + a;\n",
     "float4(a, b, c, 1)", {}, (2, 3, 8, 1)),
    # the initializer's function writes another global: cnt 1 -> 2, s = 2
    ("function_writes_global", "static float cnt = 1;\nfloat bump() { cnt += 1; return cnt; }\n"
     "static float s = bump();\n", "float4(s, cnt, 0, 1)", {}, (2, 2, 0, 1)),
    # a branch inside the function and a branch on the static in the shader: f(2) = 1, f(-2) = -1
    ("branches", "float f(float x) { if (x > 0) return 1; return -1; }\n"
     "static float s = f(2);\nstatic float t = f(-2);\n", "s > 0 ? float4(s, t, 0, 1) : float4(0, 0, 0, 0)",
     {}, (1, -1, 0, 1)),
    # a preshader (non-static global) computed by a function from a uniform: dbl(3) = 6, read through a static
    ("preshader_call", "float k = 3;\nfloat dbl(float x) { return 2 * x; }\nfloat pre = dbl(k);\n"
     "static float s = pre + 1;\n", "float4(pre, s, 0, 1)", {}, (6, 7, 0, 1)),
]


def _effect(globals_, ret):
    return pass_effect_text(globals_, "", "", f"return {ret};")


@pytest.mark.parametrize("form", FORMS, ids=[f[0] for f in FORMS])
def test_numpy_and_mesa_agree_with_the_hand_derived_value(gl_ctx, form):
    name, globals_, ret, uniforms, expected = form
    effect = fxtool.loads(_effect(globals_, ret), filename=f"{name}.fx")
    expected = np.array(expected, dtype=np.float32)
    ps = effect.compile_numpy("ps_main")
    got = ps({}, {k: np.array(v, float) for k, v in uniforms.items()}, n=4)["COLOR0"]
    np.testing.assert_allclose(got, np.tile(expected, (4, 1)), rtol=1e-6, atol=1e-6)
    drawn = draw(gl_ctx, emit_pass(effect, "t", "p", "330"), {"POSITION0": quad()}, uniforms, size=(2, 2))[0]
    np.testing.assert_allclose(drawn.reshape(-1, 4), np.tile(expected, (4, 1)), rtol=1e-6, atol=1e-6)


def test_preshader_value_passed_by_the_caller_wins():
    effect = fxtool.loads(_effect(FORMS[-1][1], FORMS[-1][2]), filename="preshader.fx")
    got = effect.compile_numpy("ps_main")({}, {"pre": 10.0}, n=1)["COLOR0"][0]
    assert got.tolist() == [10, 11, 0, 1]  # s = pre + 1 reads the passed value


def test_vertex_shader_static_from_a_function():
    # the vertex stage too: offset = (1, 2, 0, 0) * 0.5 added to every position
    text = ("float4 half_(float4 v) { return v * 0.5; }\nstatic float4 offset = half_(float4(1, 2, 0, 0));\n"
            "float4 vs_main(float4 pos : POSITION) : POSITION { return pos + offset; }\n"
            "technique t { pass p { VertexShader = compile vs_3_0 vs_main(); } }\n")
    vs = fxtool.loads(text, filename="vs_static.fx").compile_numpy("vs_main")
    pos = np.array([[0, 0, 0, 1], [1, 1, 1, 1]], np.float32)
    np.testing.assert_allclose(vs({"POSITION0": pos})["POSITION0"], pos + [0.5, 1, 0, 0])


@pytest.mark.parametrize("target", ["110", "100es", "330"])
def test_a_static_without_initializer_is_zero_on_every_target(gl_ctx, tmp_path, target):
    # D3D9 zero-fills a static global; GLSL leaves an uninitialized global undefined (a struct of them read as
    # garbage in Mesa: vkd3d's static-initializer.shader_test:56). Fields with arrays are filled in main() where
    # the target has no array constructors (110, 100es)
    from gl_util import assert_glslang_accepts
    globals_ = ("struct S { float4 a[2]; bool b; int3 c; float2x2 m; };\nstatic S s;\nstatic float k[3];\n"
                "static bool flag;\nstatic float3x2 m32;\nstatic float4 v;\n")
    ret = ("float4(k[0] + k[2] + v.w + 1, s.a[1].x + s.c.y + s.m[1][0] + m32[2][1] + 2, flag || s.b, "
           "s.a[0].w + v.x + 4)")
    effect = fxtool.loads(_effect(globals_, ret), filename="zero_statics.fx")
    expected = np.tile(np.array([1, 2, 0, 4], np.float32), (4, 1))
    got = effect.compile_numpy("ps_main")({}, {}, n=4)["COLOR0"]
    np.testing.assert_array_equal(got, expected)
    program = emit_pass(effect, "t", "p", target)
    assert_glslang_accepts(program, tmp_path)
    drawn = draw(gl_ctx, program, {"POSITION0": quad()}, {}, size=(2, 2))[0]
    np.testing.assert_array_equal(drawn.reshape(-1, 4), expected)


@pytest.mark.parametrize("target", ["330", "100es"])
def test_a_struct_array_uniforms_default_is_uploaded_field_by_field(gl_ctx, target):
    # as NVIDIA's Ocean.fx `Wave wave[2] = {...}`: the initializer's vectors fold (a uniform, not a preshader), and
    # the reflection's default is shaped as the application sets it ({field: value} per element)
    globals_ = "struct W { float a; float2 d; };\nW w[2] = { 1, float2(2, 3), 4, float2(5, 6) };\n"
    effect = fxtool.loads(_effect(globals_, "float4(w[1].a, w[1].d, w[0].d.y)"), filename="struct_default.fx")
    program = emit_pass(effect, "t", "p", target)
    (entry,) = [u for u in program.reflection["uniforms"] if u["name"] == "w"]
    assert entry["upload"] and entry["default"] == [{"a": 1, "d": [2, 3]}, {"a": 4, "d": [5, 6]}]
    expected = np.tile(np.array([4, 5, 6, 3], np.float32), (4, 1))
    np.testing.assert_array_equal(effect.compile_numpy("ps_main")({}, {}, n=4)["COLOR0"], expected)
    drawn = draw(gl_ctx, program, {"POSITION0": quad()}, {}, size=(2, 2))[0]
    np.testing.assert_array_equal(drawn.reshape(-1, 4), expected)
