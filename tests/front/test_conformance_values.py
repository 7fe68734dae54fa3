"""Values vkd3d's conformance suite showed fxtool computed wrong, one minimal case each (tests/conformance has the
suite; docs/language.md the rules). Each case runs in the NumPy backend and is drawn through GLSL in Mesa;
expected values are worked out by hand from fxc's rule as the suite's SM 2/3 probes show it."""
from __future__ import annotations

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass
from fxtool.back.numpy.sampling import MipChain
from fxtool.proc.reflect import d3d9_constant_registers

from gl_util import draw, quad

VS = "float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }\n"
TECHNIQUE = ("technique t { pass p { VertexShader = compile vs_3_0 vs_main(); "
             "PixelShader = compile ps_3_0 ps_main(); } }\n")

# name, globals, pixel shader body, expected float4
CASES = [
    # ------------------------------------------------ integer constants fold exactly, in 32 bits
    # an unsuffixed literal is a signed 32-bit value: 3000000000 - 2^32; with `u` it is unsigned
    ("int_literal_wraps", "", "int x = 3000000000; return float4(x, 3000000000, 3000000000u, 0) / 1e9;",
     (-1.294967296, -1.294967296, 3, 0)),
    # -1u is the uint 2^32 - 1 (4294967296 as a float32); an int from a uint keeps the value (3e9)
    ("uint_literal_negated", "", "int x = 3000000000u; return float4(-1u, x, 0, 0) / 1e9;",
     (4.294967296, 3, 0, 0)),
    # + - * exact: uint wraps (6e9 - 2^32), an int beyond 32 bits is -2^31 (two wrapped literals summed)
    ("int_sum_beyond_32_bits", "", "uint u = 3000000000u + 3000000000u; int i = 3000000000 + 3000000000;"
     "return float4(u, i, 2147483647 + 1, 0) / 1e9;", (1.705032704, -2.147483648, -2.147483648, 0)),
    # a local never written is folded into its uses: 16782201 + 1 exact (16782202, a float32), though
    # 16782201 itself rounds to 16782200; a negation is a float32 one: -(-16782201) is 16782200, + 1 rounds
    # back to 16782200
    ("int_local_propagates", "", "int a = 16782201; return float4(a + 1, -(-a) + 1, 0, 0) - float2(16782000, 0).xxyy;",
     (202, 200, 0, 0)),
    # % and / of folded ints are exact (16777217 % 10 = 7; 16782201 / 999 = 16799), the negated dividend
    # a float32 (-16777216 % 10 = -6)
    ("int_div_mod_exact", "", "int a = 16777217; int b = 10; int c = 16782201; int d = 999;"
     "return float4(a % b, (-a) % b, c / d, (-c) / d);", (7, -6, 16799, -16798)),
    # / is not wrapped: -2^31 / -1 is 2^31
    ("int_division_unwrapped", "", "int x = -2147483648; int y = -1; return x / y / 1e9;",
     (2.147483648,) * 4),
    # a local that is written is a run-time value: float32 (16777217 reads 16777216)
    # ------------------------------------------------ (S)x of a scalar sets every component, arrays' too
    ("struct_cast_fills_arrays", "struct A { float3 a; float4 b; }; struct B { A a; int2 b; int4 c[3]; };\n",
     "B p = (B)42; return p.a.b + p.c[2];", (84, 84, 84, 84)),
    # ... each converted to its field's type: int fields truncate 4.75
    ("struct_cast_converts", "struct B { float f; int i[2]; };\n", "B p = (B)4.75; return float4(p.f, p.i[1], 0, 0);",
     (4.75, 4, 0, 0)),
    # ------------------------------------------------ atan2 takes a zero y as +0 (inverse-trig: atan2(-0, -1) = pi)
    ("atan2_negative_zero", "float y = -0.0; float2 v = float2(-0.0, 0.0);\n",
     "return float4(atan2(y, -1), atan2(v, float2(-1, -1)), atan2(-1, -1));",
     (np.pi, np.pi, np.pi, -0.75 * np.pi)),
    # ------------------------------------------------ a value written through a cast converts to its outermost type
    ("lvalue_cast_truncates", "", "float4 p = 0; (int4)p = float4(-1.5, -2.3, 4.7, 0.4); return p;",
     (-1, -2, 4, 0)),
    ("lvalue_cast_outermost", "", "float4 f = 0; (int4)(float4)(half4)f = float4(1.3, -2.4, 3.3, 4.7); return f;",
     (1, -2, 3, 4)),
    ("out_argument_through_cast", "void fun(out float4 f) { f = float4(1.4, -2.6, 3.9, 4.3); }\n",
     "float4 p; fun((int4)p); return p;", (1, -2, 3, 4)),
    # ------------------------------------------------ a static local keeps its value from call to call
    ("static_local_counts", "float count() { static float c = 10; c += 1; return c; }\n",
     "float a = count(); float b = count(); return float4(a, b, count(), 0);", (11, 12, 13, 0)),
    # ... and the index is evaluated before the value it indexes (side-effects.shader_test)
    ("index_before_base", "float4 f() { static uint i; i += 1; return float4(0.1, 0.2, 0.3, 0.4) + i; }\n",
     "return f()[f().x];", (2.2, 2.2, 2.2, 2.2)),
    # ------------------------------------------------ [unroll(n)] runs n iterations at most (unroll.shader_test)
    ("unroll_count_caps_the_loop", "", "int i; [unroll(4)] for (i = 0; i < 8; ++i); int j = 0; int k;"
     " [unroll(9)] for (k = 0; k < 3; ++k) { if (k == 1) continue; j += 10; }"
     " [unroll(2)] for (int m = 0; m < 5; ++m) j += 100; return float4(i, j, k, 0);", (4, 220, 3, 0)),
    # ------------------------------------------------ float % is x - y * trunc(x / y) in float32 (arithmetic-float)
    ("float_modulo_steps", "", "float x = 0.05; float y = 0.15; return float4(y % x, x % y, fmod(y, x), -y % x);",
     (0, 0.05, 0, 0)),
    ("int_written_local_is_float32", "",
     "int a = 16777217; a += 0; return float4(a + 1, 0, 0, 0) - float2(16777000, 0).xyyy;", (216, 0, 0, 0)),
]


def effect_text(globals_, body):
    return f"{globals_}{VS}float4 ps_main() : COLOR {{ {body} }}\n{TECHNIQUE}"


@pytest.fixture(scope="module")
def effects():
    return {c[0]: fxtool.loads(effect_text(c[1], c[2]), filename=f"{c[0]}.fx") for c in CASES}


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_numpy_value(effects, case):
    out = effects[case[0]].compile_numpy("ps_main")({}, n=1)["COLOR0"]
    np.testing.assert_allclose(out[0], np.array(case[3], dtype=np.float32), rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_glsl_value(gl_ctx, effects, case):
    program = emit_pass(effects[case[0]], "t", "p", "330")
    out = draw(gl_ctx, program, {"POSITION0": quad()}, {}, size=(2, 2))[0]
    np.testing.assert_allclose(out[0, 0], np.array(case[3], dtype=np.float32), rtol=1e-6, atol=1e-6)


def test_unchanged_code_where_float32_is_exact():
    """Small integer constants and locals stay as written in the generated code (float32 runs them exactly)."""
    effect = fxtool.loads(effect_text("", "int n = 4; int big = 20000000; return float4(n * 2, big + 1, 0, 0);"),
                          filename="small.fx")
    glsl = emit_pass(effect, "t", "p", "330").fragment
    assert "n * 2.0" in glsl and "20000001.0" in glsl


# ------------------------------------------------ mip levels: tex2Dlod, tex2Dgrad, tex2Dbias choose them
# A 4x4 texture whose levels are flat colours: level 0 red 1, level 1 red 0.5, level 2 red 0 (2x2, 1x1).
LEVELS = MipChain(np.full((side, side, 4), red, np.float32) for side, red in ((4, 1.0), (2, 0.5), (1, 0.0)))
MIP_FX = ("uniform float4 arg; sampler2D s = sampler_state { MinFilter = Linear; MagFilter = Linear; "
          "MipFilter = MIP; AddressU = Clamp; AddressV = Clamp; };\n" + VS +
          "float4 ps_main() : COLOR { return LOOKUP; }\n" + TECHNIQUE)


def mip_effect(mip, lookup):
    return fxtool.loads(MIP_FX.replace("MIP", mip).replace("LOOKUP", lookup), filename="mips.fx")

# mip filter, lookup, arg, expected red: the level of detail by hand (lod = w; grad: log2 of the longer
# derivative in level-0 texels, 4 per unit), clamped to the chain (0..2); linear blends the two levels
# around it, point takes the nearest (floor(lod + 0.5)), none level 0
MIP_CASES = [
    ("Linear", "tex2Dlod(s, float4(0.5, 0.5, 0, arg.x))", (0.0, 0, 0, 0), 1.0),
    ("Linear", "tex2Dlod(s, float4(0.5, 0.5, 0, arg.x))", (0.5, 0, 0, 0), 0.75),
    ("Linear", "tex2Dlod(s, float4(0.5, 0.5, 0, arg.x))", (1.5, 0, 0, 0), 0.25),
    ("Linear", "tex2Dlod(s, float4(0.5, 0.5, 0, arg.x))", (7.0, 0, 0, 0), 0.0),    # beyond the chain: the last
    ("Linear", "tex2Dlod(s, float4(0.5, 0.5, 0, arg.x))", (-3.0, 0, 0, 0), 1.0),   # magnified: level 0
    ("Point", "tex2Dlod(s, float4(0.5, 0.5, 0, arg.x))", (0.4, 0, 0, 0), 1.0),
    ("Point", "tex2Dlod(s, float4(0.5, 0.5, 0, arg.x))", (0.6, 0, 0, 0), 0.5),
    ("None", "tex2Dlod(s, float4(0.5, 0.5, 0, arg.x))", (2.0, 0, 0, 0), 1.0),
    ("Linear", "tex2Dgrad(s, float2(0.5, 0.5), arg.xy, arg.zw)", (0.5, 0, 0, 0.25), 0.5),  # rho 2: lod 1
    ("Linear", "tex2Dgrad(s, float2(0.5, 0.5), arg.xy, arg.zw)", (0.25, 0.25, 0, 0), 0.75),  # rho 1.41
    ("Linear", "tex2D(s, float2(0.5, 0.5), arg.xy, arg.zw)", (0, 0, 0, 1), 0.0),   # rho 4: lod 2
    ("Linear", "tex2Dgrad(s, float2(0.5, 0.5), arg.xy, arg.zw)", (0, 0, 0, 0), 1.0),
]


@pytest.mark.parametrize("mip, lookup, arg, red", MIP_CASES)
def test_numpy_selects_mip_levels(mip, lookup, arg, red):
    effect = mip_effect(mip, lookup)
    out = effect.compile_numpy("ps_main")({}, {"arg": arg}, {"s": LEVELS}, n=1)["COLOR0"]
    assert out[0, 0] == pytest.approx(red, abs=1e-6)


@pytest.mark.parametrize("mip, lookup, arg, red", [c for c in MIP_CASES if "grad" not in c[1] and
                                                   "arg.xy" not in c[1]])
def test_mesa_mipmaps_agree(gl_ctx, mip, lookup, arg, red):
    """The same lookups drawn through GLSL with the chain uploaded as real mipmaps (textureLod; the gradient
    forms are left out: GL may approximate the derivative lengths, D3D and NumPy take the longer one)."""
    effect = mip_effect(mip, lookup)
    program = emit_pass(effect, "t", "p", "330")
    out = draw(gl_ctx, program, {"POSITION0": quad()}, {"arg": np.float32(arg)}, {"s": LEVELS}, size=(2, 2))[0]
    assert out[0, 0, 0] == pytest.approx(red, abs=1e-3)


def test_bias_adds_to_the_implicit_level():
    """tex2Dbias: the level from the coordinates' change across the 2x2 pixel quad (a quarter of the texture
    per pixel: 1 texel, lod 0) plus w; without a quad layout the derivatives are 0 (lod -inf, level 0)."""
    effect = fxtool.loads(VS + "sampler2D s = sampler_state { MinFilter = Linear; MagFilter = Linear; "
                          "MipFilter = Linear; };\nfloat4 ps_main(float2 uv : TEXCOORD0, uniform float bias) : COLOR"
                          " { return tex2Dbias(s, float4(uv, 0, bias)); }\n"
                          "technique t { pass p { PixelShader = compile ps_3_0 ps_main(1.5); } }\n", filename="bias.fx")
    uv = np.array([[0.25, 0.25], [0.5, 0.25], [0.25, 0.5], [0.5, 0.5]])
    ps = effect.compile_numpy("ps_main", dtype="float64")
    assert ps({"TEXCOORD0": uv}, {}, {"s": LEVELS}, quads=True)["COLOR0"][:, 0] == pytest.approx([0.25] * 4)
    assert ps({"TEXCOORD0": uv}, {}, {"s": LEVELS})["COLOR0"][:, 0] == pytest.approx([1.0] * 4)


# ------------------------------------------------ D3D9 registers: only what the code reads (as fxc allocates)
def registers(src: str) -> dict:
    effect = fxtool.loads(src, filename="regs.fx")
    return d3d9_constant_registers(effect, effect.function("main"))


def test_registers_follow_reads_through_local_copies():
    # column-major float4x2: a register per column; every read is column 0 (d[i].x), through c and d
    assert registers("float4x2 a; float4x2 b; float4 main() : COLOR { float4x2 c = a; float4x2 d = c + b;"
                     " return float4(d[0].x, d[1].x, d[2].x, d[3].x); }") == {"a": (0, 1), "b": (1, 1)}
    # a swizzle of a copy reads the copied components only; a copy read whole keeps the whole variable
    assert registers("float4x4 m; float4 main() : COLOR { float4x4 c = m; return c[2].yyyy; }") == {"m": (0, 2)}
    assert registers("float4x4 m; float4 main() : COLOR { float4x4 c = m; return mul(float4(1, 1, 1, 1), c); }"
                     ) == {"m": (0, 4)}


def test_registers_of_struct_fields_and_dynamic_indices():
    # struct apple { float2 a; float3x2 b; float4 c[2]; }: a c0, b c1-c2 (two columns), c c3-c4
    src = ("struct apple { float2 a; float3x2 b; float4 c[2]; }; apple zzz, hhh, aaa; float idx;\n"
           "float4 main() : COLOR { return float4(zzz.c[0].x, hhh.b[1].x, aaa.a); }")
    assert registers(src) == {"zzz": (0, 4), "hhh": (4, 2), "aaa": (6, 1)}
    # a dynamic index reaches the whole array, not the rest of the struct
    assert registers("struct { float dyn[5]; float unused; } a; float idx;\n"
                     "float4 main() : COLOR { return a.dyn[idx]; }") == {"a": (0, 5), "idx": (5, 1)}


def test_a_reservation_holds_even_where_the_entry_does_not_read_it():
    assert registers("float4x4 unused : register(c1); float b[4];\n"
                     "float4 main() : COLOR { return float4(0, b[1], 0, 0); }") == {"b": (5, 2)}


# ------------------------------------------------ a typedef carries its majority
@pytest.mark.parametrize("decls, rows_first", [
    ("typedef row_major float2x2 t; t m;", True),                       # given in the typedef
    ("typedef float2x2 m_t; typedef row_major m_t t; t m;", True),      # through another typedef
    # the pragma's latent majority when the typedef was declared, not when it is used
    ("#pragma pack_matrix(row_major)\ntypedef float2x2 t;\n#pragma pack_matrix(column_major)\nt m;", True),
    ("typedef float2x2 t;\n#pragma pack_matrix(row_major)\nt m;", True),   # before any pragma: none of its own
    ("typedef float2x2 a_t[1];\n#pragma pack_matrix(row_major)\ntypedef a_t t; t am;", False),  # array: column
])
def test_typedef_majority(decls, rows_first):
    # a row (m[0], am[0][0]) is one register row_major, two column_major
    row = "am[0][0]" if " am;" in decls else "m[0]"
    regs = registers(decls + f"\nfloat4 main() : COLOR {{ return float4({row}, 0, 0); }}")
    assert regs["am" if " am;" in decls else "m"] == ((0, 1) if rows_first else (0, 2))


def test_projection_by_zero_reaches_the_last_texel(gl_ctx):
    """tex2Dproj with w = 0: the coordinates are infinite, far outside; clamped addressing gives the last
    texel (the suite's sampler.shader_test), not NaN. Mesa draws the same."""
    src = ("uniform float4 f; sampler2D s = sampler_state { MinFilter = Linear; MagFilter = Linear; "
           "AddressU = Clamp; AddressV = Clamp; };\n" + VS + "float4 ps_main() : COLOR { return tex2Dproj(s, f); }\n"
           + TECHNIQUE)
    texture = np.zeros((3, 3, 4), np.float32)
    texture[..., 0], texture[..., 1], texture[..., 3] = np.arange(3)[None, :], np.arange(3)[:, None], 1
    effect = fxtool.loads(src, filename="proj.fx")
    f = np.float32([1, 1, 0, 0])
    out = effect.compile_numpy("ps_main")({}, {"f": f}, {"s": texture}, n=1)["COLOR0"][0]
    assert list(out) == [2, 2, 0, 1]
    drawn = draw(gl_ctx, emit_pass(effect, "t", "p", "330"), {"POSITION0": quad()}, {"f": f}, {"s": texture},
                 size=(2, 2))[0]
    assert list(drawn[0, 0]) == [2, 2, 0, 1]


# ------------------------------------------------ sampler arrays: an element per register, a texture each
SAMPLER_ARRAYS = ("sampler samA; sampler samB[2]; sampler samC[3];\n"
                  "float4 main() : COLOR { return 100 * tex2D(samC[2], float2(0, 0)) + 10 * tex2D(samB[0], "
                  "float2(0, 0)) + tex2D(samA, float2(0, 0)); }")


def test_sampler_arrays_are_allocated_by_used_size():
    """By decreasing size up to the last element read (samC[2]: 3, samB[0]: 1), ties in declaration order."""
    from fxtool.proc.reflect import d3d9_sampler_allocation
    effect = fxtool.loads(SAMPLER_ARRAYS, filename="samplers.fx")
    assert d3d9_sampler_allocation(effect, effect.function("main")) == {"samC": (0, 3), "samA": (3, 1),
                                                                       "samB": (4, 1)}


def test_sampler_array_elements_sample_their_own_textures():
    effect = fxtool.loads(SAMPLER_ARRAYS, filename="samplers.fx")
    flat = {name: np.full((1, 1, 4), value, np.float32) for name, value in
            (("samA", 3), ("samB[0]", 4), ("samC[2]", 2))}
    out = effect.compile_numpy("main")({}, {}, flat, n=1)["COLOR0"][0]
    assert list(out) == [243] * 4
    with pytest.raises(ValueError, match=r"samC\[2\]"):  # an element read without a texture names itself
        effect.compile_numpy("main")({}, {}, {k: v for k, v in flat.items() if k != "samC[2]"}, n=1)
