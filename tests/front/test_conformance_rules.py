"""The rules vkd3d's conformance suite showed fxtool had wrong, one minimal case each (tests/conformance has the suite).

Each rule is fxc's as the suite's SM 2/3 expectations show it; values are worked out by hand from the rule."""
from __future__ import annotations

import numpy as np
import pytest

import fxtool
from fxtool.codes import (E_ARGS, E_ATTRIBUTE, E_BAD_STMT, E_CONST, E_NO_FUNCTION, E_NO_OVERLOAD, E_NO_RETURN, E_STATE,
                          E_LVALUE, E_REDEFINED, E_REGISTER, E_SWIZZLE, E_SYNTAX, E_TYPE, E_UNDECLARED)
from fxtool.diagnostics import FxError
from fxtool.proc.reflect import d3d9_constant_registers, d3d9_sampler_registers


def run(src: str, uniforms=None, textures=None):
    """The float4 the pixel shader `main` returns at one pixel."""
    effect = fxtool.loads(src)
    shader = effect.compile_numpy("main", dtype="float64")
    out = shader({}, uniforms or {}, textures or {}, n=1)
    return np.asarray(out["COLOR0"]).reshape(-1)


def rejected(src: str) -> str:
    with pytest.raises(FxError) as e:
        fxtool.loads(src)
    return e.value.diagnostics[0].code


# ---------------------------------------------------------------- vector intrinsics and matrices
def test_vector_intrinsics_refuse_matrices():
    assert rejected("float1x4 x; float4 y; float4 main() : COLOR { return dot(x, y); }") == E_NO_OVERLOAD
    assert rejected("float4x1 r; float4 n; float4 main() : COLOR { return refract(r, n, 1.0); }") == E_NO_OVERLOAD
    assert rejected("float4 u; float4 main() : COLOR { return lit(u.xy, u.y, u.z); }") == E_NO_OVERLOAD
    assert rejected("float4 main() : COLOR { float2 b = 0; return dst(b, b); }") == E_NO_OVERLOAD
    assert run("float4 main() : COLOR { return dot(float4(1, 2, 3, 4), float4(1, 1, 1, 1)); }")[0] == 10


# ---------------------------------------------------------------- shapes of vectors and matrices
def test_vector_and_matrix_of_the_same_count_combine_as_vectors():
    # float4 + float2x2: component by component, the matrix read row after row
    got = run("float4 main() : COLOR { float2x2 m = float2x2(1, 2, 3, 4); return float4(1, 2, 3, 4) + m; }")
    assert list(got) == [2, 4, 6, 8]


def test_one_column_matrix_truncates_with_a_shorter_vector():
    got = run("float4 main() : COLOR { float4x1 m = float4x1(1, 2, 3, 4); return float4(float2(10, 20) + m, 0, 0); }")
    assert list(got) == [11, 22, 0, 0]
    assert rejected("float4 main() : COLOR { float3x3 m = 0; return float4(1, 2, 3, 4) + m; }") == E_TYPE


def test_vector_and_one_row_matrix_conversions():
    got = run("float3 f() { return float4x1(4, 3, 2, 1); } float4 main() : COLOR { return float4(f(), 0); }")
    assert list(got) == [4, 3, 2, 0]
    got = run("float1x3 f() { return float4(4, 3, 2, 1); } float4 main() : COLOR { return float4(f(), 0); }")
    assert list(got) == [4, 3, 2, 0]
    assert rejected("float3x1 f() { return float4(4, 3, 2, 1); } float4 main() : COLOR { return 0; }") == E_TYPE


def test_vector_condition_selects_one_row_matrices():
    got = run("float4 main() : COLOR { float4 c = {1, 0, 0, 1}; float1x4 a = {1, 2, 3, 4}; float1x4 b = {5, 6, 7, 8};"
              " return (c ? a : b)[0]; }")
    assert list(got) == [1, 6, 7, 4]
    assert rejected("float4 c; float2x2 a, b; float4 main() : COLOR { return float4(c ? a : b); }") == E_TYPE


# ---------------------------------------------------------------- declaration modifiers
@pytest.mark.parametrize("decl", ["row_major row_major float4x4 m;", "column_major float4 f;",
                                  "static uniform float4 f;", "const const float4 c = 0;",
                                  "struct S { row_major float4 f; };", "typedef column_major float4 t;"])
def test_modifiers_fxc_refuses(decl):
    assert rejected(decl + "\nfloat4 main() : COLOR { return 0; }") == E_TYPE


def test_modifiers_in_functions():
    assert rejected("uniform float4 main() : COLOR { return 0; }") == E_TYPE
    assert rejected("float4 main() : COLOR { uniform float f; return 0; }") == E_TYPE
    assert rejected("void f(inout uniform float4 o) {} float4 main() : COLOR { return 0; }") == E_TYPE
    assert run("row_major float4x4 m; float4 main() : COLOR { return 1; }")[0] == 1


# ---------------------------------------------------------------- switch (fxc before SM 6)
SWITCH = "uniform float4 v; float4 main() : COLOR {{ float4 c = 0; switch ({sel}) {{ {cases} }} return c; }}"


@pytest.mark.parametrize("sel, cases, code", [
    ("v.x", "case 0: c = 1; break;", E_TYPE),  # a float selector
    ("(int)v.x", "case 0: c = 1; case 1: c = 2; break;", E_BAD_STMT),  # a case that only falls through
    ("(int)v.x", "case 0: c = 1; break; case 1:", E_BAD_STMT),  # the last label without a statement
    ("(int)v.x", "case 0: discard; case 1: return 4.0;", E_BAD_STMT),  # discard is no case end
])
def test_switch_rules(sel, cases, code):
    assert rejected(SWITCH.format(sel=sel, cases=cases)) == code


def test_switch_whose_cases_all_return():
    src = ("uniform float v; float4 main() : COLOR { switch ((int)v) { case 0: return 3.0; case 1: return 4.0;"
           " default: return 5.0; } }")
    assert run(src, {"v": 1.0})[0] == 4 and run(src, {"v": 7.0})[0] == 5
    bad = "uniform float v; float4 main() : COLOR { switch ((int)v) { case 0: return 3.0; case 1: return 4.0; } }"
    assert rejected(bad) == E_NO_RETURN


def test_case_with_a_conditional_break_may_fall_through():
    src = ("uniform float v; float4 main() : COLOR { float4 c = 0; switch ((int)v) {"
           " case 2: c += 1; if (v > 5) break; c += 10; case 1: c += 100; break; } return c; }")
    assert run(src, {"v": 2.0})[0] == 111 and run(src, {"v": 1.0})[0] == 100


# ---------------------------------------------------------------- texture methods, combined samplers
def test_texture_sample_is_a_combined_sampler():
    src = ("Texture2D t; SamplerState s; float4 main() : COLOR { return t.Sample(s, float2(0.75, 0.25)); }")
    tex = np.zeros((2, 2, 4))
    tex[0, 1] = (1, 2, 3, 4)  # row 0 (v < 0.5), column 1 (u > 0.5)
    effect = fxtool.loads(src)
    name = next(g.name for g in effect.globals if g.synthetic)
    assert run(src, textures={name: tex}).tolist() == [1, 2, 3, 4]
    assert d3d9_sampler_registers(effect, effect.function("main")) == {name: 0}
    assert rejected("static Texture2D t; sampler s; float4 main() : COLOR { return t.Sample(s, 0.5); }") == E_TYPE


# ---------------------------------------------------------------- fxc's SM 1-3 constant registers
def test_constant_registers_as_fxc_allocates():
    src = ("float4x2 a; float4x2 b; float4 c : register(c5); float d[4];\n"
           "float4 main() : COLOR { return float4(a[0].x, a[1].x, b[0].y, d[1]) + c; }")
    effect = fxtool.loads(src)
    regs = d3d9_constant_registers(effect, effect.function("main"))
    # c reserved at c5; then by decreasing used size: b (2 columns read), a and d (1 column / 2 elements, in
    # declaration order: a first, then d's two registers), each at the first gap
    assert regs == {"c": (5, 1), "b": (0, 2), "d": (2, 2), "a": (4, 1)}


def test_pack_matrix_pragma_packs_what_follows():
    effect = fxtool.loads("#pragma pack_matrix(row_major)\nfloat2x2 r;\n#pragma pack_matrix(column_major)\n"
                          "float2x2 c;\nfloat4 main() : COLOR { return float4(r[0], c[0]); }")
    storage = {g.name: g.storage for g in effect.globals}
    assert "row_major" in storage["r"] and "row_major" not in storage["c"]


def test_struct_fields_keep_the_packing_of_their_declaration():
    src = ("#pragma pack_matrix(row_major)\nstruct S { float2x2 m; };\n#pragma pack_matrix(column_major)\n"
           "uniform S a;\nfloat4 main() : COLOR { return float4(a.m[0], a.m[1]); }")
    effect = fxtool.loads(src)
    assert next(g for g in effect.globals if g.name == "a").type.fields[0].packing == "row_major"


# ---------------------------------------------------------------- out arguments, scalar matrices
def test_out_argument_converts_into_the_argument():
    src = ("uniform float4 f; void func(out float4 o) { o = f; }\n"
           "float4 main() : COLOR { int4 x; func(x); return x; }")
    assert run(src, {"f": np.array([-1.9, -1.0, 2.9, 4.0])}).tolist() == [-1, -1, 2, 4]
    bad = "void fun(out float f) { f = 1; } float4 main() : COLOR { float4 p = 0; fun(p); return p; }"
    assert rejected(bad) == E_NO_OVERLOAD  # no splat back into a vector


def test_determinant_and_transpose_of_scalars_and_non_square():
    assert run("uniform float s; float4 main() : COLOR { return determinant(s); }", {"s": 9.0})[0] == 9
    assert run("float4 main() : COLOR { return transpose(5); }")[0] == 5
    # float3x4: the leading 3x3, det [[1, 2, 3], [5, -6, 7], [0, 1, 2]] = 1*(-12-7) - 2*(10-0) + 3*(5-0) = -24
    src = ("float4 main() : COLOR { float3x4 m = {1, 2, 3, 0, 5, -6, 7, 0, 0, 1, 2, 0}; return determinant(m); }")
    assert run(src)[0] == pytest.approx(-24)


# ---------------------------------------------------------------- initializers and aggregates
def test_nested_braces_flatten():
    assert run("float4 main() : COLOR { float4 a = {1, {{{2, {3}}, 4}}}; return a; }").tolist() == [1, 2, 3, 4]


def test_componentwise_equal_aggregates_convert_implicitly():
    src = ("struct A { float3 a; float b; };\n"
           "float4 main() : COLOR { float f[4] = {1, 2, 3, 4}; A s; s = f; return float4(s.a, s.b); }")
    assert run(src).tolist() == [1, 2, 3, 4]
    bad = "struct A { float3 a; float b; }; float4 main() : COLOR { A s; s = float4(1, 2, 3, 4); return 0; }"
    assert rejected(bad) == E_TYPE  # a vector is no aggregate: only an explicit cast


# ---------------------------------------------------------------- forms that crashed the front end
@pytest.mark.parametrize("src, code", [
    ("sampler s[2] = { sampler_state { mipfilter = LINEAR; }, };", E_TYPE),
    ("sampler s { SetSomeotherState(); };", E_STATE),
])
def test_misplaced_state_syntax_is_diagnosed(src, code):
    assert rejected(src + "\nfloat4 main() : COLOR { return 0; }") == code


def test_vector_intrinsics_splat_a_scalar_argument():
    # reflect(i, n) = i - 2 * dot(i, n) * n with n = (0.5, 0.5): dot = 1.5, i - 1.5 = (-0.5, 0.5)
    got = run("float4 main() : COLOR { return float4(reflect(float2(1, 2), 0.5), 0, 0); }")
    assert got.tolist() == [-0.5, 0.5, 0, 0]


def test_a_scalar_indexed_at_zero_is_its_component():
    assert run("float4 main() : COLOR { float f = 3; return f[0]; }")[0] == 3
    assert rejected("float4 main() : COLOR { float f = 3; return f[0][0]; }") == E_TYPE


# ---------------------------------------------------------------- statement attributes
@pytest.mark.parametrize("attrs", ["[unroll] [unroll]", "[loop] [unroll(2)]", "[fastopt] [unroll]"])
def test_repeated_or_contradicting_loop_attributes(attrs):
    src = f"float4 main() : COLOR {{ float r = 0; {attrs} for (int i = 0; i < 4; ++i) r += 1; return r; }}"
    assert rejected(src) == E_ATTRIBUTE


def test_branch_attributes():
    body = "float4 u; float4 main() : COLOR {{ {} if (u.x > 0) return 1; return 0; }}"
    assert rejected(body.format("[branch] [flatten]")) == E_ATTRIBUTE
    assert rejected(body.format("[branch] [branch]")) == E_ATTRIBUTE
    assert run(body.format("[branch]"), {"u": [1, 0, 0, 0]})[0] == 1
    assert run("float4 main() : COLOR { float r = 0; [unroll(3)] for (int i = 0; i < 3; ++i) r += 1; "
               "return r; }")[0] == 3


# ---------------------------------------------------------------- names fxc's lexer reads as keywords
@pytest.mark.parametrize("decl", ["float4 teChnique;", "float4 technique11;", "typedef float4 technique10;",
                                  "float4 fxgroup;", "typedef float4 String;", "float4 String;"])
def test_keywords_cannot_name_variables_or_types(decl):
    assert rejected(decl + "\nfloat4 main() : COLOR { return 0; }") == E_SYNTAX


def test_names_that_only_look_like_keywords():
    src = ("typedef float4 Technique10; typedef float4 sTring;\n"
           "float4 main() : COLOR { float4 fxGroup = 1; float4 teChnique11 = 2; return fxGroup + teChnique11; }")
    assert run(src)[0] == 3


# ---------------------------------------------------------------- parameters and prototypes
@pytest.mark.parametrize("params, code", [
    ("float a, float b = 1, float c", E_ARGS),
    ("float a = 1, out float b", E_ARGS),
    ("float a, out float b = 1", E_TYPE),
    ("float a, inout float b = 1", E_TYPE),
    ("out const float a", E_TYPE),
])
def test_parameter_defaults_and_directions(params, code):
    assert rejected(f"float f({params}) {{ return 0; }}\nfloat4 main() : COLOR {{ return 0; }}") == code


def test_default_arguments_fill_the_tail():
    src = "float f(float a, float b = 2, float c = 3) { return a + b + c; }\nfloat4 main() : COLOR { return f(1, 5); }"
    assert run(src)[0] == 9


def test_a_prototype_must_be_defined_to_be_called():
    assert rejected("float4 f();\nfloat4 main() : COLOR { return f(); }") == E_NO_FUNCTION
    assert run("float4 f();\nfloat4 main() : COLOR { return f(); }\nfloat4 f() { return 4; }")[0] == 4
    assert run("float4 f();\nfloat4 main() : COLOR { return 1; }")[0] == 1


# ---------------------------------------------------------------- component-wise intrinsics and ?: shapes
@pytest.mark.parametrize("call", ["max(m, v)", "clamp(m, m, v)", "lerp(m, m, v)", "pow(m, v)",
                                  "smoothstep(m, v, m)"])
def test_componentwise_intrinsics_refuse_a_matrix_with_a_vector(call):
    src = f"float4 main() : COLOR {{ float2x2 m = {{1, 2, 3, 4}}; float4 v = 1; {call}; return 0; }}"
    assert rejected(src) == E_NO_OVERLOAD


def test_componentwise_intrinsics_of_matrices_and_of_vectors():
    src = "float4 main() : COLOR { float2x2 m = {1, 2, 3, 4}; float2x2 r = max(m, 2.5); return float4(r); }"
    assert run(src).tolist() == [2.5, 2.5, 3, 4]
    assert run("float4 main() : COLOR { return max(float4(1, 5, 2, 6), float3(4, 3, 2)).xyzz; }").tolist() == \
        [4, 5, 2, 2]


def test_matrices_combine_only_when_one_fits_inside_the_other():
    assert rejected("float2x4 a; float3x2 b; float4 main() : COLOR { 0 ? a : b; return 0; }") == E_TYPE
    assert rejected("float2x4 a; float3x2 b; float4 main() : COLOR { a + b; return 0; }") == E_TYPE
    src = "float3x3 a = {1, 2, 3, 4, 5, 6, 7, 8, 9}; float4 main() : COLOR { float2x2 b = 1; return float4(a + b); }"
    assert run(src).tolist() == [2, 3, 5, 6]


def test_a_vector_condition_has_the_shape_of_the_branches():
    assert rejected("float3 c; float4 a, b; float4 main() : COLOR { return c ? a : b; }") == E_TYPE
    assert rejected("float4 c; float4x1 a, b; float4 main() : COLOR { (c ? a : b); return 0; }") == E_TYPE
    src = "float4 main() : COLOR { float4 c = {1, 0, 0, 1}; return c ? float4(1, 2, 3, 4) : float4(5, 6, 7, 8); }"
    assert run(src).tolist() == [1, 6, 7, 4]


# ---------------------------------------------------------------- uniform default values
@pytest.mark.parametrize("decl", ["float a = 7; float4 b = a;", "float a = 7; float4 b = {1, 2, a, 4};",
                                  "float a = 7; cbuffer c { float4 b = {1, 2, a, 4}; }"])
def test_a_uniform_default_value_is_a_literal_expression(decl):
    assert rejected(decl + "\nfloat4 main() : COLOR { return b; }") == E_CONST


def test_a_uniform_default_may_read_a_static_const():
    src = "static const float a = 7; float4 b = {1, 2, a, 4}; static float4 c = b;\nfloat4 main() : COLOR { return c; }"
    assert run(src).tolist() == [1, 2, 7, 4]


# ---------------------------------------------------------------- annotations, labels, registers, bounds
@pytest.mark.parametrize("annotations, code", [
    ("int a = 0; float a = 1.0;", E_REDEFINED),
    ("static int a = 5;", E_TYPE),
    ("int a = 1; int b = a;", E_UNDECLARED),
])
def test_annotation_rules(annotations, code):
    assert rejected(f"float4 main() : COLOR {{ return 0; }}\ntechnique t < {annotations} > {{ pass {{ }} }}") == code


def test_a_string_annotation_keeps_a_bare_name():
    effect = fxtool.loads("float4 main() : COLOR { return 0; }\ntechnique t < string Object = PointLight0; > "
                          "{ pass { PixelShader = compile ps_2_0 main(); } }")
    assert [(a.name, a.value) for a in effect.techniques[0].annotations] == [("Object", "PointLight0")]


def test_one_default_label_per_switch():
    src = "int4 v; float4 main() : COLOR { float4 c = 1; switch (v.x) { default: case 2: c += 1; break; " \
          "default: break; } return c; }"
    assert rejected(src) == E_REDEFINED


def test_overlapping_constant_reservations():
    src = "float a : register(c0); float b : register(c0);\nfloat4 main() : COLOR { return a + b; }"
    assert rejected(src) == E_REGISTER
    src = "float a : register(c1); float b : register(c0);\nfloat4 main() : COLOR { return a - b; }"
    assert run(src, {"a": 5, "b": 2})[0] == 3


@pytest.mark.parametrize("expr", ["f[2]", "m[3]", "v[4]", "v[-1]"])
def test_constant_indices_out_of_bounds(expr):
    src = f"float f[2]; float3x4 m; float4 v;\nfloat4 main() : COLOR {{ return {expr}; }}"
    assert rejected(src) == E_TYPE


def test_arrays_of_at_most_65536_elements():
    assert rejected("float4 main() : COLOR { float a[65537]; return 0; }") == E_CONST
    assert run("float4 main() : COLOR { float f[2] = {1, 2}; float4 v = {3, 4, 5, 6}; return f[1] + v[3]; }")[0] == 8


# ---------------------------------------------------------------- struct names, typedef names, fields, static
@pytest.mark.parametrize("decl", ["struct { float4 a; };", "typedef float myfloat; struct myfloat a;",
                                  "struct float4 a;",
                                  "struct apple { float4 f; }; typedef struct apple t; struct t a;"])
def test_struct_names_a_struct(decl):
    assert rejected(decl + "\nfloat4 main() : COLOR { return 0; }") == E_TYPE


def test_struct_by_its_own_name():
    src = "struct apple { float4 f; }; typedef struct apple t;\n" \
          "float4 main() : COLOR { struct apple a; a.f = 2; t b = a; return b.f; }"
    assert run(src)[0] == 2


@pytest.mark.parametrize("name", ["dword", "float", "matrix", "vector"])
def test_a_global_typedef_cannot_redefine_a_builtin_type(name):
    assert rejected(f"typedef float2 {name};\nfloat4 main() : COLOR {{ return 0; }}") == E_REDEFINED


def test_builtin_type_names_are_case_sensitive():
    src = "typedef float2 Dword; typedef float2 fLoat;\nfloat4 main() : COLOR { Dword d = {1, 2}; return d.y; }"
    assert run(src)[0] == 2


def test_struct_fields_are_not_strings():
    assert rejected("struct { float a; string b; } s = {1, \"x\"};\nfloat4 main() : COLOR { return s.a; }") == E_TYPE


@pytest.mark.parametrize("decl", ["static sampler s;", "struct S { sampler s; float4 a; }; static S v;",
                                  "static sampler2D ss[2];"])
def test_samplers_cannot_be_static(decl):
    assert rejected(decl + "\nfloat4 main() : COLOR { return 1; }") == E_TYPE


def test_matrix_swizzle_forms():
    assert rejected("float4 main() : COLOR { float3x2 m = 1; float2 p = m._11_m00; return 0; }") == E_SWIZZLE
    assert rejected("float4 main() : COLOR { float2x2 m = 1; m._m01_m01 = float2(2, 2); return 0; }") == E_LVALUE
    src = "float4 main() : COLOR { float2x2 m = {1, 2, 3, 4}; m._m01_m10 = float2(7, 8); " \
          "return float4(m._11_12_21_22); }"
    assert run(src).tolist() == [1, 7, 8, 4]


# ---------------------------------------------------------------- states, sampler dimensions, bool overloads
@pytest.mark.parametrize("decl", ["sampler s { foo = float; };", "sampler s = sampler_state { foo = float; };"])
def test_a_type_is_no_state_value(decl):
    assert rejected(decl + "\nfloat4 main() : COLOR { return 0; }") == E_STATE


def test_a_plain_sampler_has_one_dimension():
    src = "sampler s;\nfloat4 main() : COLOR { return tex2D(s, float2(0, 0)) + tex3D(s, float3(0, 0, 0)); }"
    assert rejected(src) == E_TYPE


def test_bool_is_equally_far_from_int_and_float():
    overloads = "float f(int x) { return 1.0; }\nfloat f(float x) { return 2.0; }\n"
    assert rejected(overloads + "float4 main() : COLOR { return f(true); }") == E_NO_OVERLOAD
    assert run(overloads + "float4 main() : COLOR { return f(2.5); }")[0] == 2
    assert run("float f(int x) { return x + 1; }\nfloat4 main() : COLOR { return f(true); }")[0] == 2



# ---------------------------------------------------------------- explicit casts between aggregates and matrices
@pytest.mark.parametrize("globals_, body", [
    ("struct A { float2 a; float3 b; };", "A s = (A)0; float2x2 r = (float2x2)s;"),
    ("struct A { float2 a; float2 b; };", "float3x2 m = 1; A r = (A)m;"),
    ("", "float s[5] = {1, 2, 3, 4, 5}; float4x1 r = (float4x1)s;"),
])
def test_matrix_casts_of_aggregates_need_equal_counts(globals_, body):
    assert rejected(f"{globals_}\nfloat4 main() : COLOR {{ {body} return 0; }}") == E_TYPE


def test_aggregate_casts_that_fit():
    src = "struct A { float2 a; float2 b; };\n" \
          "float4 main() : COLOR { float2x2 m = {1, 2, 3, 4}; A s = (A)m; float1x4 r = (float1x4)s; return float4(r); }"
    assert run(src).tolist() == [1, 2, 3, 4]


@pytest.mark.parametrize("decl", ["float4 f = sampler_state { mipfilter = LINEAR; };",
                                  "texture t = sampler_state { foo = BAR; };"])
def test_sampler_state_initializes_samplers_only(decl):
    assert rejected(decl + "\nfloat4 main() : COLOR { return 0; }") == E_TYPE



@pytest.mark.parametrize("decl", ["float t; sampler s = sampler_state { Texture = <t>; };",
                                  "float4 t[2]; sampler s = sampler_state { Texture = <t[1]>; };",
                                  "sampler u; sampler s = sampler_state { Texture = (u); };"])
def test_a_samplers_texture_state_names_a_texture(decl):
    # found by tools/fuzz.py: `float source_map` bound as a sampler's texture reached the NumPy run
    assert rejected(decl + "\nfloat4 main() : COLOR { return tex2D(s, 0); }") == E_TYPE
    kept = "texture t[2]; sampler s = sampler_state { Texture = <t[1]>; };"
    assert run(kept + "\nfloat4 main() : COLOR { return 1; }").tolist() == [1, 1, 1, 1]


def test_a_vector_and_a_matrix_of_its_count_rank_alike():
    overloads = "float4 f(float2x2 x) { return 2.0; }\nfloat4 f(float4 x) { return 1.0; }\n"
    assert rejected(overloads + "float4 main() : COLOR { return f(float4(0, 0, 0, 0)); }") == E_NO_OVERLOAD
    src = "float4 f(float2x2 x) { return x[1].xyxy; }\nfloat4 main() : COLOR { return f(float4(1, 2, 3, 4)); }"
    assert run(src).tolist() == [3, 4, 3, 4]


def test_an_integer_literal_is_as_near_to_uint_as_to_int():
    overloads = "float f(int x) { return 1.0; }\nfloat f(uint x) { return 2.0; }\n"
    assert rejected(overloads + "float4 main() : COLOR { return f(3); }") == E_NO_OVERLOAD
    assert run(overloads + "float4 main() : COLOR { return f(3u); }")[0] == 2
    assert run(overloads + "float4 main() : COLOR { int i = 3; return f(i); }")[0] == 1
