"""GLSL backend against a real driver: programs link and draw in Mesa llvmpipe; pixels match hand-derived numbers
and independent NumPy references (uniforms and attributes go through the reflection JSON only)."""
from __future__ import annotations

import math
import os

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_effect, emit_pass

from gl_util import assert_glslang_accepts, draw, pixel_centres_ndc, quad
from helpers import SAMPLES as _SAMPLES
from helpers import pass_effect_text as _effect_text

SAMPLES = str(_SAMPLES)

# --------------------------------------------------------------------------- translation table
# (id, globals and helper functions, pixel shader parameters, compile arguments, body, expected float4)
# Every expected value is derived by hand in the comment next to it.
A23 = "float2x3 A = { 1, 2, 3, 4, 5, 6 };\n"  # rows (1 2 3) and (4 5 6)
CASES = [
    # row vector (1 1) times A: (1+4, 2+5, 3+6)
    ("mul_vec_mat", A23, "", "", "return float4(mul(float2(1, 1), A), 0);", (5, 7, 9, 0)),
    # A times column (1 0 1): (1+3, 4+6)
    ("mul_mat_vec", A23, "", "", "return float4(mul(A, float3(1, 0, 1)), 0, 0);", (4, 10, 0, 0)),
    # A (2x3) times B (3x2) with B rows (1 0) (0 1) (2 3): ((1+6, 2+9), (4+12, 5+18))
    ("mul_mat_mat", A23, "", "", "float2x2 m = mul(A, float3x2(1, 0, 0, 1, 2, 3));"
     "return float4(m._11, m._12, m._21, m._22);", (7, 11, 16, 23)),
    # mul with a scalar scales every component; A[1] is HLSL row 1; _m02 is row 0 col 2
    ("mul_scalar_rows", A23, "", "", "float2x3 s = mul(2, A); return float4(s[1].xy, A._m02, A[0].y);",
     (8, 10, 3, 2)),
    # `*` on matrices is component-wise in HLSL: (1 4 9)(16 25 36)
    ("matrix_star_componentwise", A23, "", "", "float2x3 p = A * A; return float4(p._11, p._13, p._21, p._23);",
     (1, 9, 16, 36)),
    # (float2x2)A keeps the upper-left: rows (1 2) (4 5)
    ("matrix_cast_truncate", A23, "", "", "float2x2 c = (float2x2)A; return float4(c[0], c[1]);", (1, 2, 4, 5)),
    # float2x2 constructor is row by row: _12 is the second argument; (float4)M2 flattens rows
    ("matrix_constructor_order", "", "", "", "float2x2 m = float2x2(1, 2, 3, 4); float4 f = (float4)m;"
     "return float4(m._12, m._21, f.z, f.w);", (2, 3, 3, 4)),
    # row_major changes register packing only: same values, same result as A
    ("row_major_uniform", "row_major float2x3 R = { 1, 2, 3, 4, 5, 6 };\n", "", "",
     "return float4(mul(float2(1, 0), R), R._23);", (1, 2, 3, 6)),
    # mul(float4, float4x4) with translation in row 3: (1, 2, 3, 1) + (10, 20, 30, 0)
    ("mul_translation", "float4x4 T = { 1,0,0,0, 0,1,0,0, 0,0,1,0, 10,20,30,1 };\n", "", "",
     "return mul(float4(1, 2, 3, 1), T);", (11, 22, 33, 1)),
    # transpose(A) is 3x2 with rows (1 4)(2 5)(3 6); mul(float3(0,0,1), At) = (3, 6)
    ("transpose", A23, "", "", "float3x2 t = transpose(A); return float4(mul(float3(0, 0, 1), t), t._21, t._12);",
     (3, 6, 2, 4)),
    # det of rows (2 1)(1 3) = 5; of diag(1,2,3) = 6
    ("determinant", "", "", "", "return float4(determinant(float2x2(2, 1, 1, 3)),"
     " determinant(float3x3(1,0,0, 0,2,0, 0,0,3)), 0, 0);", (5, 6, 0, 0)),
    # fmod keeps the sign of x: -7.5 = -3*2 - 1.5; 7.5 = -3*-2 + 1.5. round halves away from zero.
    ("fmod_round", "", "", "", "return float4(fmod(-7.5, 2), fmod(7.5, -2), round(2.5), round(-2.5));",
     (-1.5, 1.5, 3, -3)),
    # float % float is fmod: -5 % 3 = -2
    ("float_modulo", "float x = -5;\n", "", "", "return float4(x % 3, 7 % 4.0, 0, 0);", (-2, 3, 0, 0)),
    # frac(-1.25) = 0.75; lerp(2,4,.25) = 2.5; saturate(1.5) = 1; atan2(1,-1) = 3pi/4
    ("frac_lerp_saturate_atan2", "", "", "", "return float4(frac(-1.25), lerp(2, 4, 0.25), saturate(1.5),"
     " atan2(1, -1));", (0.75, 2.5, 1, 3 * math.pi / 4)),
    # component-wise ?: with a bool4 condition (1 2 3 4) > 2.5 = (F F T T)
    ("vector_ternary", "float4 v = float4(1, 2, 3, 4);\n", "", "",
     "return v > 2.5 ? float4(10, 20, 30, 40) : float4(-1, -2, -3, -4);", (-1, -2, 30, 40)),
    # vector == is component-wise; the bool4 converts to 1/0
    ("vector_compare", "", "", "", "return (float4)(float4(1, 2, 3, 4) == float4(1, 0, 3, 0));", (1, 0, 1, 0)),
    # lit(0.5, 0.8, 2) = (1, 0.5, 0.8^2, 1); lit with n.l < 0 gives no specular
    ("lit", "", "", "", "float4 a = lit(0.5, 0.8, 2); float4 b = lit(-0.1, 0.8, 2); return float4(a.y, a.z, b.y, b.z);",
     (0.5, 0.64, 0, 0)),
    # sincos writes both outputs: sin(0.5), cos(0.5)
    ("sincos", "", "", "", "float s, c; sincos(0.5, s, c); return float4(s, c, 0, 0);",
     (math.sin(0.5), math.cos(0.5), 0, 0)),
    # BGRA bytes: (0.2, 0.4, 0.6, 1) -> int4(0.6, 0.4, 0.2, 1) * 255 truncated = (153, 102, 51, 255)
    ("d3dcolor_ubyte4", "", "", "", "return (float4)D3DCOLORtoUBYTE4(float4(0.2, 0.4, 0.6, 1.0));",
     (153, 102, 51, 255)),
    # out parameters and struct returns
    ("out_params_struct_return",
     "struct pair { float2 a; float2 b; };\n"
     "void split(float4 v, out float2 lo, inout float2 hi) { lo = v.xy; hi += v.zw; }\n"
     "pair make(float4 v) { pair p; p.b = float2(100, 100); split(v, p.a, p.b); return p; }\n",
     "", "", "pair p = make(float4(1, 2, 3, 4)); return float4(p.a, p.b);", (1, 2, 103, 104)),
    # compile-time arguments become constants of the pass: k = 2.5, flip = true
    ("compile_args", "", "uniform float k, uniform bool flip", "2.5, true",
     "return flip ? float4(k, -k, 0, 1) : float4(0, 0, 0, 0);", (2.5, -2.5, 0, 1)),
    # static global with a non-constant initializer: normalize((3, 0, 4)) = (0.6, 0, 0.8)
    ("static_global_init", "static float3 dir = normalize(float3(3, 0, 4));\n", "", "",
     "return float4(dir, 1);", (0.6, 0, 0.8, 1)),
    # preshader global (non-static, initializer reads a uniform): (float2x2)M of rows (1 2 ..)(5 6 ..)
    ("preshader_global", "float4x4 M = { 1,2,3,4, 5,6,7,8, 9,10,11,12, 13,14,15,16 };\n"
     "float2x2 M2 = (float2x2)M;\n", "", "", "return float4(M2[0], M2[1]);", (1, 2, 5, 6)),
    # arrays: static const array indexed in a loop; sum of 1..4 = 10, a[2] = 3
    ("arrays_loop", "static const float a[4] = { 1, 2, 3, 4 };\n", "", "",
     "float s = 0; for (int i = 0; i < 4; i++) { s += a[i]; } return float4(s, a[2], 0, 0);", (10, 3, 0, 0)),
    # HLSL names that GLSL reserves or defines are renamed but keep their meaning
    ("reserved_names", "float input = 2; float active = 3;\n"
     "float mix(float sample, float filter) { return sample * 10 + filter; }\n", "", "",
     "float output = mix(input, active); float smooth = 1; return float4(output, smooth, 0, 0);",
     (23, 1, 0, 0)),
    # implicit conversions: float3 -> float truncation takes .x, int / int truncates (7 / 2 = 3), scalar splat
    ("implicit_conversions", "", "", "", "int i = 7; float3 v = float3(5, 6, 7); float f = v; float4 s = 2;"
     "return float4(f, i / 2, s.w, (int)3.9);", (5, 3, 2, 3)),
    # swizzle writes and matrix element writes
    ("swizzle_writes", "", "", "", "float4 v = 0; v.zx = float2(1, 2); float2x2 m = 0; m._12 = 5; m[1] = 3;"
     "return float4(v.x, v.z, m._12, m._21 + m._22);", (2, 1, 5, 6)),
    # the comma operator gives its right operand: (0.5, 0.25) = 0.25, (a, k * 3) = 6; in a for's init and
    # step the loop runs twice: a = 1 + 2, j = 3 - 2, i = 2
    ("comma_operator", "float k = 2;\n", "", "", "float a = 1, b = 0; int i = 0, j = 0;"
     "for (i = 0, j = 3; i < 2; i++, j--) { a += 1; } b = (a, k * 3);"
     "return float4((0.5, 0.25), b, a + j, (float)i);", (0.25, 6, 4, 2)),
    # isinf/isfinite on a computed infinity (NaN generation is not promised by GLSL, so not tested here)
    ("isinf_isfinite", "float zero = 0;\n", "", "",
     "float inf = 1 / zero; return float4(isinf(inf), isinf(-2.0), isfinite(inf), isfinite(1.5));",
     (1, 0, 0, 1)),
]


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_translation_draws_expected_values(gl_ctx, case):
    name, globals_, params, args, body, expected = case
    effect = fxtool.loads(_effect_text(globals_, params, args, body), filename=f"{name}.fx")
    program = emit_pass(effect, "t", "p", "330")
    out = draw(gl_ctx, program, {"POSITION0": quad()}, {}, size=(2, 2))[0]
    np.testing.assert_allclose(out[0, 0], np.array(expected, dtype=np.float32), rtol=1e-5, atol=1e-5)


def test_clip_discards_the_pixel(gl_ctx):
    text = _effect_text("float k = -1;\n", "", "", "clip(k); return float4(1, 2, 3, 4);")
    program = emit_pass(fxtool.loads(text), "t", "p", "330")
    kept = draw(gl_ctx, program, {"POSITION0": quad()}, {"k": 1.0}, size=(2, 2))[0]
    gone = draw(gl_ctx, program, {"POSITION0": quad()}, {"k": -1.0}, size=(2, 2), clear=7.0)[0]
    assert kept[0, 0].tolist() == [1, 2, 3, 4]
    assert gone[0, 0].tolist() == [7, 7, 7, 7]


# --------------------------------------------------------------------------- seed Part 3: diffuse on a lit quad
def _rotation(axis, angle):
    """Row-vector rotation matrix (v' = v R) about a unit axis."""
    x, y, z = np.asarray(axis, float) / np.linalg.norm(axis)
    c, s = math.cos(angle), math.sin(angle)
    col = np.array([[c + x * x * (1 - c), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s],
                    [y * x * (1 - c) + z * s, c + y * y * (1 - c), y * z * (1 - c) - x * s],
                    [z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)]])
    return col.T  # column-vector rotation transposed = row-vector rotation


def _affine(rot3, translation):
    m = np.eye(4)
    m[:3, :3] = rot3
    m[3, :3] = translation
    return m


def _screen_quad_setup(width, height, object_to_clip):
    """Object-space quad (z = 0) whose image covers the viewport, and the object position under every pixel
    centre, for an affine object_to_clip (row-vector convention, w = 1)."""
    m2 = object_to_clip[:2, :2]
    off = object_to_clip[3, :2]
    inv = np.linalg.inv(m2)
    corners_clip = np.array([[-1.5, -1.5], [1.5, -1.5], [1.5, 1.5], [-1.5, 1.5]])
    corners_obj = (corners_clip - off) @ inv
    tri = corners_obj[[0, 1, 2, 0, 2, 3]]
    pos_object = np.c_[tri, np.zeros(6), np.ones(6)].astype(np.float32)
    nx, ny = pixel_centres_ndc(width, height)
    xy = (np.stack([nx, ny], -1) - off) @ inv
    return pos_object, xy


def test_part3_diffuse_lit_quad(gl_ctx):
    effect = fxtool.load(os.path.join(SAMPLES, "seed", "part3_diffuse.fx"))
    program = emit_pass(effect, "main", "p0", "330")
    width = height = 16
    object_to_world = _affine(_rotation((1, 2, 3), 0.7) * np.array([1.0, 2.0, 0.5])[:, None], (0.5, -1.0, 2.0))
    # object_to_clip: an affine shear (non-symmetric, so a transposed upload would move the quad)
    object_to_clip = np.array([[0.8, 0.1, 0, 0], [-0.2, 0.9, 0, 0], [0, 0, 0.1, 0], [0.05, -0.1, 0.5, 1]])
    pos_object, xy = _screen_quad_setup(width, height, object_to_clip)
    normal_object = np.tile(np.array([[0.3, -0.2, 1.0]], np.float32), (6, 1))
    n_world = normal_object[0] @ object_to_world[:3, :3]
    # Above the surface along the normal, off to one side: lit everywhere, with n.l varying over the quad.
    light_pos = object_to_world[3, :3] + 1.5 * n_world / np.linalg.norm(n_world) + np.array([0.8, -0.5, 0.3])
    light_color = np.array([0.9, 0.7, 0.5])
    uniforms = {"object_to_world": object_to_world, "object_to_clip": object_to_clip,
                "light_pos": light_pos, "light_color": light_color}
    out = draw(gl_ctx, program, {"POSITION0": pos_object, "NORMAL0": normal_object}, uniforms,
               size=(width, height))[0]
    # Independent reference in float64, row-vector HLSL math written out by hand.
    pos = np.concatenate([xy, np.zeros(xy.shape[:2] + (1,)), np.ones(xy.shape[:2] + (1,))], -1)
    pos_world = pos @ object_to_world
    normal_world = normal_object[0] @ object_to_world[:3, :3]
    light_world = light_pos - pos_world[..., :3]
    n = normal_world / np.linalg.norm(normal_world)
    l_dir = light_world / np.linalg.norm(light_world, axis=-1, keepdims=True)
    expected_rgb = light_color * np.clip(l_dir @ n, 0, 1)[..., None]
    np.testing.assert_allclose(out[..., :3], expected_rgb, atol=2e-5)
    np.testing.assert_allclose(out[..., 3], 1.0)
    assert expected_rgb.std() > 0.01  # the lighting really varies over the quad


# --------------------------------------------------------------------------- Oren-Nayar at known angles
def _oren_nayar_angles(n, light, v, sigma):
    """The qualitative 1994 model in angle form (docs/design.md), float64: cos(theta_i) (A + B max(0, cos(dphi))
    sin(alpha) tan(beta)); an independent formulation of the seed's vector rewrite."""
    theta_i = np.arccos(np.clip(np.sum(n * light, -1), -1, 1))
    theta_r = np.arccos(np.clip(np.sum(n * v, -1), -1, 1))
    lp = light - np.sum(n * light, -1, keepdims=True) * n
    vp = v - np.sum(n * v, -1, keepdims=True) * n
    cos_dphi = np.sum(lp * vp, -1) / (np.linalg.norm(lp, axis=-1) * np.linalg.norm(vp, axis=-1))
    s2 = sigma * sigma
    a = 1 - 0.5 * s2 / (s2 + 0.33)
    b = 0.45 * s2 / (s2 + 0.09)
    alpha, beta = np.maximum(theta_i, theta_r), np.minimum(theta_i, theta_r)
    return np.cos(theta_i) * (a + b * np.maximum(0, cos_dphi) * np.sin(alpha) * np.tan(beta))


def test_oren_nayar_at_known_angles(gl_ctx):
    effect = fxtool.load(os.path.join(SAMPLES, "oren_nayar.fx"))
    program = emit_pass(effect, "oren_nayar_rewrite", "p0", "330")
    size = 33  # odd: the centre pixel lies exactly on the world origin
    object_to_world = _affine(_rotation((0, 0, 1), 0.4), (0, 0, 0))
    object_to_clip = np.diag([1.0, 1.0, 0.1, 1.0])
    pos_object, xy = _screen_quad_setup(size, size, object_to_clip)
    normal_object = np.tile(np.array([[0, 0, 1]], np.float32), (6, 1))
    n_world = np.array([0, 0, 1.0]) @ object_to_world[:3, :3]
    # At the origin: light 60 degrees from the normal, eye 45 degrees, same azimuth (cos(dphi) = 1).
    light_pos = 10 * np.array([math.sin(math.radians(60)), 0, math.cos(math.radians(60))])
    eye_pos = 10 * np.array([math.sin(math.radians(45)), 0, math.cos(math.radians(45))])
    uniforms = {"object_to_world": object_to_world, "object_to_clip": object_to_clip,
                "light_pos_world": light_pos, "eye_pos_world": eye_pos, "light_color": (1, 1, 1),
                "albedo": (0.8, 0.8, 0.8), "roughness": 0.5}
    out = draw(gl_ctx, program, {"POSITION0": pos_object, "NORMAL0": normal_object}, uniforms,
               size=(size, size))[0]
    # Hand-derived, sigma = 0.5: A = 1 - 0.125/0.58 = 0.7844828, B = 0.1125/0.34 = 0.3308824,
    # L = cos60 (A + B sin60 tan45) = 0.5 (0.7844828 + 0.2865527) = 0.5355177; times albedo 0.8 = 0.4284142.
    np.testing.assert_allclose(out[16, 16, :3], 0.4284142, atol=2e-5)
    pos = np.concatenate([xy, np.zeros(xy.shape[:2] + (1,)), np.ones(xy.shape[:2] + (1,))], -1)
    pos_world = (pos @ object_to_world)[..., :3]
    l_dir = light_pos - pos_world
    v_dir = eye_pos - pos_world
    l_dir /= np.linalg.norm(l_dir, axis=-1, keepdims=True)
    v_dir /= np.linalg.norm(v_dir, axis=-1, keepdims=True)
    expected = 0.8 * _oren_nayar_angles(n_world, l_dir, v_dir, 0.5)
    np.testing.assert_allclose(out[..., 0], expected, atol=1e-4)


# --------------------------------------------------------------------------- textures: wrap vs clamp
TEXTURED = """
texture ramp_map;
sampler2D wrap_sampler = sampler_state { Texture = <ramp_map>; MinFilter = Point; MagFilter = Point;
   AddressU = Wrap; AddressV = Wrap; };
sampler2D clamp_sampler = sampler_state { Texture = <ramp_map>; MinFilter = Point; MagFilter = Point;
   AddressU = Clamp; AddressV = Clamp; };
float u_offset = 0;
struct vs_out { float4 pos_clip : POSITION; float2 uv_texture : TEXCOORD0; };
vs_out vs_main(float4 pos : POSITION, float2 uv : TEXCOORD0)
{ vs_out o; o.pos_clip = pos; o.uv_texture = uv; return o; }
float4 ps_wrap(float2 uv : TEXCOORD0) : COLOR { return tex2D(wrap_sampler, uv + float2(u_offset, 0)); }
float4 ps_clamp(float2 uv : TEXCOORD0) : COLOR { return tex2D(clamp_sampler, uv + float2(u_offset, 0)); }
technique wrap { pass p0 { VertexShader = compile vs_2_0 vs_main(); PixelShader = compile ps_2_0 ps_wrap(); } }
technique clamp { pass p0 { VertexShader = compile vs_2_0 vs_main(); PixelShader = compile ps_2_0 ps_clamp(); } }
sampler2D mirror_sampler = sampler_state { Texture = <ramp_map>; MinFilter = Point; MagFilter = Point;
   AddressU = Mirror; AddressV = Mirror; };
sampler2D border_sampler = sampler_state { Texture = <ramp_map>; MinFilter = Point; MagFilter = Point;
   AddressU = Border; AddressV = Border; BorderColor = 0x80FF0000; };
float4 ps_mirror(float2 uv : TEXCOORD0) : COLOR { return tex2D(mirror_sampler, uv + float2(u_offset, 0)); }
float4 ps_border(float2 uv : TEXCOORD0) : COLOR { return tex2D(border_sampler, uv + float2(u_offset, 0)); }
technique mirror { pass p0 { VertexShader = compile vs_2_0 vs_main(); PixelShader = compile ps_2_0 ps_mirror(); } }
technique border { pass p0 { VertexShader = compile vs_2_0 vs_main(); PixelShader = compile ps_2_0 ps_border(); } }
"""


def test_texture_wrap_vs_clamp(gl_ctx):
    effect = fxtool.loads(TEXTURED, filename="wrap_clamp.fx")
    texels = np.array([[[10, 0, 0, 1], [20, 0, 0, 1], [30, 0, 0, 1], [40, 0, 0, 1]]], np.float32)  # 4 x 1
    pos = quad()
    uv = (pos[:, :2] + 1) / 2  # 0..1 over the screen
    results = {}
    for tech in ("wrap", "clamp"):
        program = emit_pass(effect, tech, "p0", "330")
        assert program.reflection["samplers"][0]["states"]["AddressU"] == tech.capitalize()
        results[tech] = draw(gl_ctx, program, {"POSITION0": pos, "TEXCOORD0": uv}, {"u_offset": 1.25},
                             textures={f"{tech}_sampler": texels}, size=(4, 1))[0][0, :, 0]
    # Pixel centres have u = 0.125 .. 0.875, plus 1.25: 1.375 1.625 1.875 2.125.
    # Wrap keeps the fraction (.375 .625 .875 .125) -> texels 1 2 3 0; clamp pins to the last texel.
    assert results["wrap"].tolist() == [20, 30, 40, 10]
    assert results["clamp"].tolist() == [40, 40, 40, 40]


@pytest.mark.parametrize("tech, offset, expected", [
    # u = 1.375 1.625 1.875 2.125 mirrored into [0, 1): .625 .375 .125 .125 -> texels 2 1 0 0
    ("mirror", 1.25, [[30, 0, 0, 1], [20, 0, 0, 1], [10, 0, 0, 1], [10, 0, 0, 1]]),
    # u = .625 .875 1.125 1.375: texels 2, 3, then BorderColor 0x80FF0000 = (1, 0, 0, 128/255)
    ("border", 0.5, [[30, 0, 0, 1], [40, 0, 0, 1], [1, 0, 0, 128 / 255], [1, 0, 0, 128 / 255]]),
])
def test_texture_mirror_and_border_states(gl_ctx, tech, offset, expected):
    effect = fxtool.loads(TEXTURED, filename="mirror_border.fx")
    texels = np.array([[[10, 0, 0, 1], [20, 0, 0, 1], [30, 0, 0, 1], [40, 0, 0, 1]]], np.float32)
    pos = quad()
    program = emit_pass(effect, tech, "p0", "330")
    got = draw(gl_ctx, program, {"POSITION0": pos, "TEXCOORD0": (pos[:, :2] + 1) / 2}, {"u_offset": offset},
               textures={f"{tech}_sampler": texels}, size=(4, 1))[0][0]
    np.testing.assert_allclose(got, expected, rtol=1e-6)


PASSTHROUGH = """
float4 vs_main(float4 pos_clip : POSITION) : POSITION { return pos_clip; }
float4 ps_main() : COLOR { return float4(1, 0, 0, 1); }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""


@pytest.mark.parametrize("z, drawn", [(-0.5, False), (-0.01, False), (0.01, True), (0.5, True), (0.99, True)])
def test_d3d_clip_space_depth_is_kept(gl_ctx, z, drawn):
    """D3D clips 0 <= z <= w: geometry at z < 0 (in front of the near plane) must not be drawn in GL either."""
    program = emit_pass(fxtool.loads(PASSTHROUGH, filename="depth.fx"), "t", "p", "330")
    pos = quad()
    pos[:, 2] = z
    out = draw(gl_ctx, program, {"POSITION0": pos}, {}, size=(4, 4), clear=0.0)[0]
    assert (out[..., 0] == 1).all() if drawn else (out == 0).all()


# --------------------------------------------------------------------------- every 330 program links and draws
def _sample_files():
    out = []
    for root, _, files in os.walk(SAMPLES):
        for f in sorted(files):
            if f.endswith(".fx") and f != "part3_verbatim_broken.fx":
                out.append(os.path.relpath(os.path.join(root, f), SAMPLES))
    return sorted(out)


def _default_value(u):
    t = u["type"]
    dims = []
    base = t
    while base.endswith("]"):
        base, _, n = base[:-1].rpartition("[")
        dims.insert(0, int(n))
    if base.startswith("mat"):
        spec = base[3:]
        r, c = (int(spec[0]), int(spec[2])) if "x" in spec else (int(spec), int(spec))
        one = np.eye(r, c)
    elif base[-1].isdigit():
        one = np.full(int(base[-1]), 0.5)
    else:
        one = np.array(0.5 if base == "float" else 1)
    return np.broadcast_to(one, tuple(dims) + one.shape).copy()


@pytest.mark.parametrize("sample", _sample_files())
def test_every_330_program_links_and_draws(gl_ctx, sample):
    effect = fxtool.load(os.path.join(SAMPLES, sample))
    for program in emit_effect(effect, "330"):
        refl = program.reflection
        attrs = {}
        pos = quad(-1, 1)
        for a in refl["attributes"]:
            k = int(a["type"][-1]) if a["type"][-1].isdigit() else 1
            attrs[a["semantic"]] = pos[:, :k] if a["semantic"] == "POSITION0" else np.full((6, k), 0.5, np.float32)
        uniforms = {u["name"]: (u["default"] if u["default"] is not None else _default_value(u))
                    for u in refl["uniforms"]}
        outs = draw(gl_ctx, program, attrs, uniforms, size=(4, 4))
        assert len(outs) == max(1, sum(o["semantic"].startswith("COLOR") for o in refl["outputs"]))
        assert all(o.shape == (4, 4, 4) for o in outs)


LEGACY_LOOP = """
float4 vs_main(float4 pos_clip : POSITION) : POSITION { return pos_clip; }
float4 ps_main() : COLOR {
    float s = 0;
    for (int i = 0; i < 3; i++) { s += 1; }
    for (int j = 0; j < 5; j++) { if (j == 2) break; }
    return float4(i, j, s, 1);   // fxc's legacy scope: i and j are still visible
}
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""


@pytest.mark.parametrize("target", ["110", "120", "330", "100es", "300es"])
def test_for_variable_used_after_its_loop_validates(target, tmp_path):
    program = emit_pass(fxtool.loads(LEGACY_LOOP, filename="legacy.fx"), "t", "p", target)
    assert_glslang_accepts(program, tmp_path)


def test_for_variable_used_after_its_loop_draws(gl_ctx):
    program = emit_pass(fxtool.loads(LEGACY_LOOP, filename="legacy.fx"), "t", "p", "330")
    out = draw(gl_ctx, program, {"POSITION0": quad()}, {}, size=(2, 2))[0]
    np.testing.assert_array_equal(out[0, 0], [3, 2, 3, 1])  # i ends at 3, j breaks at 2, the body ran 3 times


DERIVATIVES = """
struct vs_out { float4 pos_clip : POSITION; float2 uv : TEXCOORD0; };
vs_out vs_main(float4 pos : POSITION, float2 uv : TEXCOORD0) { vs_out o; o.pos_clip = pos; o.uv = uv; return o; }
float4 ps_main(float2 uv : TEXCOORD0) : COLOR { return float4(ddx(uv.x) * 4, ddy(uv.y) * 4, fwidth(uv.y) * 4, 1); }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""


def test_ddy_keeps_d3d_orientation(gl_ctx):
    """HLSL ddy is the pixel below minus this one; GL's dFdy is the pixel above: the backend negates it."""
    program = emit_pass(fxtool.loads(DERIVATIVES, filename="deriv.fx"), "t", "p", "330")
    pos = quad()
    uv = (pos[:, :2] + 1) / 2  # v grows upward on screen here, so the pixel below has the smaller v
    out = draw(gl_ctx, program, {"POSITION0": pos, "TEXCOORD0": uv}, {}, size=(4, 4))[0]
    np.testing.assert_allclose(out[..., :3], np.broadcast_to([1.0, -1.0, 1.0], (4, 4, 3)), rtol=1e-6)


def test_derivatives_match_the_numpy_renderer(gl_ctx):
    from fxtool.run.render import render
    e = fxtool.loads(DERIVATIVES, filename="deriv.fx")
    a = render(e, size=(8, 8), mesh="quad")
    b = render(e, size=(8, 8), mesh="quad", backend="gl")
    np.testing.assert_allclose(a, b, rtol=1e-6)
    np.testing.assert_allclose(a[..., 1], 0.5)  # 4 * 1/8: v grows downward on the quad mesh, as in D3D


FACING = """
float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }
float4 ps_main(float face : VFACE) : COLOR { return float4(face, 0, 0, 1); }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""


def test_vface_keeps_d3d_winding_in_the_renderer(gl_ctx):
    """D3D9's front faces are clockwise on screen: the quad mesh's are, in the NumPy renderer and in Mesa."""
    from fxtool.run.render import render
    e = fxtool.loads(FACING, filename="facing.fx")
    a = render(e, size=(4, 4), mesh="quad")
    b = render(e, size=(4, 4), mesh="quad", backend="gl")
    np.testing.assert_array_equal(a[..., 0], 1.0)
    np.testing.assert_array_equal(b[..., 0], 1.0)
    assert "glFrontFace(GL_CW)" in emit_pass(e, "t", "p").reflection["vpos_convention"]


INVERTED_DEPTH = """
float4x4 object_to_clip : WORLDVIEWPROJECTION;
struct vs_out { float4 pos_clip : POSITION; float depth_clip : TEXCOORD0; };
vs_out vs_main(float4 pos_object : POSITION) {
    vs_out o; o.pos_clip = mul(pos_object, object_to_clip); o.depth_clip = o.pos_clip.z / o.pos_clip.w; return o;
}
struct ps_out { float4 color : COLOR0; float depth : DEPTH; };
ps_out ps_main(float depth_clip : TEXCOORD0, float face : VFACE) {
    ps_out o; o.color = float4(face, 0, 0, 1); o.depth = 1 - depth_clip; return o;
}
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""


def test_pixel_shader_depth_decides_visibility(gl_ctx):
    """With DEPTH = 1 - z the far side of the sphere wins the depth test: only back faces (VFACE -1) show,
    in the NumPy renderer (which then shades hidden fragments too) and in Mesa."""
    from fxtool.run.render import render
    e = fxtool.loads(INVERTED_DEPTH, filename="inverted.fx")
    for backend in ("numpy", "gl"):
        img = render(e, size=(32, 32), backend=backend)
        drawn = img[..., 3] == 1
        assert drawn.sum() > 300, backend
        assert (img[..., 0][drawn] == -1).all(), backend


MIXED_COMPOUND = """
float k;
float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }
float4 ps_main() : COLOR {
    int i = 1; i += 0.75 + k; i *= 2.5;          // computed in float, converted back to int (HLSL)
    float3 v = 1; v *= k; v += float4(1, 2, 3, 4);
    float s = 2; s /= 2;
    return float4(i, v.x, v.y, s);
}
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""


@pytest.mark.parametrize("target", ["110", "330", "300es"])
def test_compound_assignment_with_a_converted_value(gl_ctx, target, tmp_path):
    """`i += 0.75 + k` on an int: i = int(1 + 1.25) = 2, then i = int(2 * 2.5) = 5 (GLSL rejects `int += float`)."""
    import subprocess
    program = emit_pass(fxtool.loads(MIXED_COMPOUND, filename="mixed.fx"), "t", "p", target)
    f = tmp_path / "s.frag"
    f.write_text(program.fragment)
    r = subprocess.run(["glslangValidator", str(f)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + program.fragment
    if target == "330":
        out = draw(gl_ctx, program, {"POSITION0": quad()}, {"k": 0.5}, size=(2, 2))[0]
        np.testing.assert_allclose(out[0, 0], [5, 1.5, 2.5, 1])
