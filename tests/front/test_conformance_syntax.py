"""Valid shaders vkd3d's conformance suite showed fxtool refused (syntax, conversions, l-values), one minimal case each.

Each rule is fxc's as the suite's SM 2/3 expectations show it; values are worked out by hand from the rule."""
from __future__ import annotations

import numpy as np
import pytest

import fxtool
from fxtool.codes import E_CONST, E_LVALUE, E_REDEFINED, E_REGISTER, E_SYNTAX, E_TYPE, E_UNDECLARED
from fxtool.diagnostics import FxError
from fxtool.proc.reflect import d3d9_constant_registers


def run(src: str, uniforms=None):
    """The float4 the pixel shader `main` returns at one pixel."""
    effect = fxtool.loads(src)
    shader = effect.compile_numpy("main", dtype="float64")
    out = shader({}, uniforms or {}, {}, n=1)
    return np.asarray(out["COLOR0"]).reshape(-1).tolist()


def rejected(src: str) -> str:
    with pytest.raises(FxError) as e:
        fxtool.loads(src)
    return e.value.diagnostics[0].code


# ---------------------------------------------------------------- structs
def test_struct_inheritance_puts_base_fields_first_and_a_derived_field_hides_the_base_one():
    src = """struct A { float4 a; float4 b; };
    struct B : A { float4 c; };
    struct C : B { float4 b; };
    float4 main() : COLOR {
        C v = { 1, 0, 0, 0,  0, 2, 0, 0,  0, 0, 3, 0,  0, 0, 0, 4 };
        return v.a + v.b + v.c;
    }"""
    assert run(src) == [1, 0, 3, 4]  # v.b is C's (the fourth float4), A's b is hidden
    effect = fxtool.loads(src)
    c = next(s for s in effect.structs if s.name == "C")
    assert [f.name for f in c.fields][2:] == ["c", "b"] and len({f.name for f in c.fields}) == 4


def test_struct_inheriting_from_a_non_struct_is_rejected():
    assert rejected("struct B : float4 { float c; }; float4 main() : COLOR { return 0; }") == E_TYPE


def test_anonymous_struct_as_a_field_type():
    src = """struct S { struct { int bar; float4 foo; } inner[2]; int2 tail; };
    float4 main() : COLOR {
        struct S v = { 11, 12, 13, 14, 15,  21, 22, 23, 24, 25,  31, 32 };
        return v.inner[1].foo;
    }"""
    assert run(src) == [22, 23, 24, 25]


def test_struct_variable_declared_inside_a_cbuffer():
    src = """cbuffer cb { struct P { float2 a; float2 b; } p = { 1, 2, 3, 4 }; }
    float4 main() : COLOR { return float4(p.b, p.a); }"""
    assert run(src) == [3, 4, 1, 2]


# ---------------------------------------------------------------- words fxc reads that are no keywords
def test_single_before_a_cbuffer_and_as_a_name():
    src = "single cbuffer cb { float4 single; }; float4 main() : COLOR { return single; }"
    assert run(src, {"single": [1, 2, 3, 4]}) == [1, 2, 3, 4]
    assert rejected("double cbuffer cb { float4 x; }; float4 main() : COLOR { return x; }") == E_SYNTAX


def test_a_typedef_may_take_a_modifier_word_as_its_name():
    src = "precise float4 var; typedef float4 precise; precise main() : COLOR { return var; }"
    assert run(src, {"var": [0.5, 1, 2, 3]}) == [0.5, 1, 2, 3]


def test_export_on_a_function():
    assert run("export float4 main() : COLOR { return float4(1, 2, 3, 4); }") == [1, 2, 3, 4]
    assert rejected("export float x; float4 main() : COLOR { return x; }") == E_TYPE


def test_a_parameter_default_may_be_an_initializer_list():
    src = """float4 f(float4 a = 1.0, float4 b = {1.0, 2.0, 3.0, 4.0}) { return a + b; }
    float4 main() : COLOR { return f(); }"""
    assert run(src) == [2, 3, 4, 5]


# ---------------------------------------------------------------- patches outside a tessellation stage
def test_patch_is_a_const_array():
    src = """float data[2];
    float4 main() : COLOR { InputPatch<float, 2> p = data; OutputPatch<float, 2> q = data; return p[1] + q[0]; }"""
    assert run(src, {"data": [3, 4]}) == [7, 7, 7, 7]


@pytest.mark.parametrize("src, code", [
    ("float d[2]; float4 main() : COLOR { InputPatch<float, 2> p = d; p[0] = 3; return p[0]; }", E_LVALUE),
    ("float4 main() : COLOR { InputPatch<float, 2> p; return 0; }", E_CONST),
    ("InputPatch<float, 0> p; float4 main() : COLOR { return 0; }", E_CONST),
    ("InputPatch<float, 65537> p; float4 main() : COLOR { return 0; }", E_CONST),
    ("struct D { float4 v : V; }; float4 main(InputPatch<D, 2> p) : COLOR { return 0; }", E_TYPE),
])
def test_patch_misuse_is_rejected(src, code):
    assert rejected(src) == code


# ---------------------------------------------------------------- casts as l-values
@pytest.mark.parametrize("stmt, expected", [
    ("(int4)f = float4(1.3, -2.4, 3.3, 4.7);", [1, -2, 3, 4]),  # the value goes through the type written
    ("(int4)(float4)(half4)f = float4(1.3, -2.4, 3.3, 4.7);", [1, -2, 3, 4]),  # the outermost cast counts
    ("(float2x2)(int4)(half4)f = float4(1.5, -2.5, 3.5, 4.5);", [1.5, -2.5, 3.5, 4.5]),
    ("((int4)f).xy = float2(1.4, 3.8);", [1, 3, 0, 0]),  # a swizzle of a cast writes the swizzle
    ("((float3)((int4)f).xyz).xy = float2(1.5, 2.5);", [1.5, 2.5, 0, 0]),
    ("(float2)(int4)f = float4(-1.5, -2.5, 3.5, 4.5);", [-1.5, -2.5, 0, 0]),
])
def test_cast_as_an_assignment_target(stmt, expected):
    assert run(f"float4 main() : COLOR {{ float4 f = 0; {stmt} return f; }}") == expected


def test_a_splatting_cast_as_a_target_leaves_the_last_component():
    src = "float4 main() : COLOR { float2 a = 0; (int3)(float)a = float3(1.1, 2.1, 3.1); return a.xyxy; }"
    assert run(src) == [3, 0, 3, 0]


def test_cast_of_a_cast_of_a_matrix_as_a_target_writes_the_upper_left():
    src = """float4 main() : COLOR {
        float4x4 g = 0;
        (float2x2)(float2x3)g = float4x4(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16);
        return g._11_12_21_22 + g._13_31_44_23;
    }"""
    assert run(src) == [1, 2, 5, 6]


def test_out_argument_through_casts_converts_through_the_outermost():
    src = """void fun(out float4 o) { o = float4(1.5, 2.5, 3.5, 4.5); }
    float4 main() : COLOR { float4 p = 0, q = 0; fun((int4)p); fun((float2x2)(int4)(half4)q); return p + q * 10; }"""
    assert run(src) == [16, 27, 38, 49]


# ---------------------------------------------------------------- componentwise-compatible casts
@pytest.mark.parametrize("decl", ["float4 v = float4(10.5, 20.5, 30.5, 40.5);",
                                  "float4x1 v = {10.5, 20.5, 30.5, 40.5};", "float1x4 v = {10.5, 20.5, 30.5, 40.5};"])
def test_cast_to_a_shorter_array_drops_the_last_components(decl):
    assert run(f"float4 main() : COLOR {{ {decl} int i[3]; i = (int[3])v; return float4(i[0], i[1], i[2], 0); }}") \
        == [10, 20, 30, 0]


def test_cast_of_a_matrix_of_several_rows_and_columns_to_a_shorter_array_is_rejected():
    assert rejected("float4 main() : COLOR { float2x2 m = 1; int a[3]; a = (int[3])m; return 0; }") == E_TYPE


def test_struct_casts_and_conversions_match_object_fields_by_place():
    lower = """Texture2D tex;
    struct A { int2 a; Texture2D t; float c; float4 d; };
    struct B { float a[2]; Texture2D t; int c; };
    struct C { int a[2]; Texture2D t; float c; float4 d; };
    float4 main() : COLOR { A x; B y; C z; y = (B)x; z = x; %s return 0; }"""
    fxtool.loads(lower % "")  # the effect lowers (fxc: a cast may drop trailing fields, a conversion may not)
    assert rejected(lower % "x = (A)y;") == E_TYPE  # fewer components than the target has
    assert rejected((lower % "").replace("Texture2D t; int c;", "float t; int c;")) == E_TYPE  # object by object


# ---------------------------------------------------------------- constants where a constant is required
@pytest.mark.parametrize("reserve, register", [
    ("c", 0), ("c0[1 + 1 * 2 * 0]", 1), ("c[0.6 + 0.6]", 1), ("c0[true + false * true]", 1), ("c2[-1]", 1),
    ("c3manyletters", 3), ("C4", 4),
])
def test_register_reservation_forms(reserve, register):
    effect = fxtool.loads(f"float a : register({reserve}); float4 main() : COLOR {{ return a; }}")
    assert d3d9_constant_registers(effect, effect.function("main"))["a"] == (register, 1)


@pytest.mark.parametrize("reserve", ["banana", "c1[-2]", "b1x"])
def test_register_reservation_misforms_are_rejected(reserve):
    assert rejected(f"float a : register({reserve}); float4 main() : COLOR {{ return a; }}") in (E_REGISTER, E_CONST)


def test_a_texture_register_on_a_texture_is_ignored_at_sm2_3():
    effect = fxtool.loads("Texture2D t : register(T1); float4 a : register(c0);"
                          "float4 main() : COLOR { return a; }")
    assert effect.function("main") is not None
    assert rejected("float4 a : register(t1); float4 main() : COLOR { return a; }") == E_REGISTER


def test_array_sizes_from_constant_expressions():
    src = """static const float table[4] = { 0.5, 2.5, 3, 1 };
    static const struct { float f; float2x3 m[2]; } s = { 0, 1, 1, 1, 1, 1, 1,  1, 1, 5, 1, 1, 1 };
    float4 main() : COLOR {
        const int dim = 2;
        float a[dim * 2] = { 1, 2, 3, 4 };   // a const local
        float b[4.7] = a;                    // a float size truncates
        float c[true] = { 7 };               // a bool is 0 or 1
        float d[table[2]] = { 1, 2, 3 };     // an element of a static const array
        float e[s.m[1]._13_22_21.zxy.y] = { 1, 2, 3, 4, 5 };  // a field, an element and swizzles of one
        return float4(b[3], c[0], d[2], e[4]);
    }"""
    assert run(src) == [4, 7, 3, 5]
    assert rejected("float4 main() : COLOR { float a[0.5]; return 0; }") == E_CONST


def test_static_const_without_an_initializer_is_zero():
    assert run("static const float2 c; float4 main() : COLOR { return float4(c, 1, 1); }") == [0, 0, 1, 1]


def test_a_vector_condition_is_rejected():
    for stmt in ("if (f) return 1;", "while (f) return 1;", "for (; f; ) return 1;", "do {} while (f);"):
        assert rejected(f"float2 f; float4 main() : COLOR {{ {stmt} return 0; }}") == E_TYPE


# ---------------------------------------------------------------- overloads and initializers
def test_a_truncation_or_splat_keeping_the_base_ranks_above_one_changing_it():
    src = """float f(int a) { return 1; }
    float f(uint a) { return 2; }
    float g(float x, float y) { return 1; }
    float3 g(float3 x, float3 y) { return 2; }
    float4 main() : COLOR {
        int2 i = 1; uint2 u = 1; float x = 5; half3 y = 1;
        return float4(f(i), f(u), g(x, y).x, 0);
    }"""
    assert run(src) == [1, 2, 2, 0]


def test_a_user_function_hides_an_intrinsic_only_where_it_applies():
    src = """float2 max(float2 a, float3 b) { return a + b.xy; }
    float4 main() : COLOR { return float4(max(0.1, 0.2), max(float2(0.1, 0.2), float2(0.3, 0.4))); }"""
    assert run(src) == pytest.approx([0.3, 0.3, 0.3, 0.4])


def test_an_unsized_array_takes_the_size_of_the_array_it_is_initialized_from():
    src = "float4 main() : COLOR { float4 a[2] = { 1, 2, 3, 4, 5, 6, 7, 8 }; float4 b[] = a; return b[1]; }"
    assert run(src) == [5, 6, 7, 8]


def test_a_one_row_matrix_condition_selects_between_vectors_as_a_vector():
    src = """static float1x4 cond = { 1, 0, 0, 1 };
    float4 main() : COLOR {
        float4 a = { 1, 2, 3, 4 }, b = { 5, 6, 7, 8 };
        return (cond ? a : b) + (cond ? a : b)[1];
    }"""
    assert run(src) == [7, 12, 13, 10]  # (1, 6, 7, 4) + 6
    assert rejected("float1x4 c; float4 a, b; float4 main() : COLOR { return (c ? a : b)[0][0]; }") == E_TYPE


def test_a_vector_component_cannot_be_indexed():
    assert rejected("float4 a; float4 main() : COLOR { return a[0][0]; }") == E_TYPE
    assert run("static float1 f = 3; float4 main() : COLOR { return f[0]; }") == [3, 3, 3, 3]  # a float1's component


def test_a_static_texture_initialized_from_a_uniform_one_samples_that_one():
    src = """Texture2D real_tex; static Texture2D tex = real_tex; sampler sam;
    float4 main() : COLOR { return tex.Sample(sam, float2(0.5, 0.5)); }"""
    effect = fxtool.loads(src)
    sampler = next(g for g in effect.globals if g.synthetic)
    assert sampler.texture.name == "real_tex"


def test_state_blocks_on_locals_are_dropped_and_an_empty_one_on_a_global_is_ignored():
    src = """float u : register(c1) {};
    float4 main() : COLOR {
        float zero = 0;
        float a {};
        float b { foo = bar; foo = (int)2; foo = float4(bar, baz, qux, xyzzy); foo = zero++; };
        float c {}, d = 1, e;
        struct { int a; } s { foo = bar; };
        return float4(0, 1, zero, d);
    }"""
    assert run(src) == [0, 1, 0, 1]
    assert rejected("float f { foo = (sampler)2; }; float4 main() : COLOR { return 0; }") == E_TYPE


# ---------------------------------------------------------------- type names
def test_typedefs_in_a_function_hold_to_its_end_and_may_shadow_float_and_dword():
    src = """typedef float2 Dword;
    typedef float2 fLoat;
    float4 f() {
        typedef Dword dword;
        typedef fLoat float;
        dword v1 = { 1, 2 };
        float v2 = { 2, 3 };
        DWORD v4 = 4;
        return float4(v1.x, v2.x, v2.y, v4);
    }
    float4 g() { typedef dword dword; typedef float float; dword v1 = 1; float v2 = 1; return float4(v1, v2, v1, v1); }
    float4 main() : COLOR { return f() + g(); }"""
    assert run(src) == [2, 3, 4, 5]


def test_vector_and_matrix_in_any_case_are_the_default_types():
    src = """typedef float2 mAtrix;
    float4 main() : COLOR { maTrix m = 2; Vector v = 1; vectoR w = 3; mAtrix x = 5; return m[1] * v + w + x.y; }"""
    assert run(src) == [10, 10, 10, 10]


@pytest.mark.parametrize("src, code", [
    ("float4 f() { typedef float2 matrix; return 0; } float4 main() : COLOR { return f(); }", E_REDEFINED),
    ("float4 f() { typedef float2 vector; return 0; } float4 main() : COLOR { return f(); }", E_REDEFINED),
    ("typedef float2 float; float4 main() : COLOR { return 0; }", E_REDEFINED),
    ("Matrix<float, 2, 2> m; float4 main() : COLOR { return 0; }", E_SYNTAX),
    ("float4 f() { typedef float2 T; return 0; } float4 main() : COLOR { T t = 0; return 0; }", E_UNDECLARED),
])
def test_type_name_misuses_are_rejected(src, code):
    assert rejected(src) == code


# ---------------------------------------------------------------- a typedef's matrix majority
def _packing(src: str, name: str) -> str:
    effect = fxtool.loads(src + "\nfloat4 main() : COLOR { return 0; }")
    var = next(g for g in effect.globals if g.name == name)
    return next((m for m in ("row_major", "column_major") if m in var.storage), effect.pack_matrix)


@pytest.mark.parametrize("src, packing", [
    ("typedef row_major float2x2 R; uniform R m;", "row_major"),  # the modifier comes with the typedef
    ("#pragma pack_matrix(row_major)\ntypedef float2x2 M;\n#pragma pack_matrix(column_major)\nuniform M m;",
     "row_major"),  # the pragma where the typedef is declared
    ("typedef float2x2 M;\n#pragma pack_matrix(row_major)\nuniform M m;", "row_major"),  # before any: the use's
    ("typedef float2x2 A[2];\n#pragma pack_matrix(row_major)\ntypedef A B;\nuniform B m;", "column_major"),
])
def test_typedef_majority(src, packing):
    assert _packing(src, "m") == packing


def test_a_majority_contradicting_the_typedefs_is_rejected():
    assert rejected("typedef row_major float4x4 T; column_major T m; float4 main() : COLOR { return 0; }") == E_TYPE
    assert rejected("#pragma pack_matrix(row_major)\ntypedef float2x2 T;\nuniform column_major T m;\n"
                    "float4 main() : COLOR { return 0; }") == E_TYPE
