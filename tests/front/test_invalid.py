"""Shaders fxc rejects for shader models 2 and 3, each with the diagnostic code fxtool must give (docs/diagnostics.md).

Accepting one of these is a bug. Every case names the rule it breaks, in our own words; the rules are those of the
HLSL language reference and of the Direct3D 9 shader models (no fxc is available here to ask)."""
from __future__ import annotations

import pytest

import fxtool
from fxtool.diagnostics import FxError


PS = "float4 main() : COLOR {{ {} }}\n"
VS_PASS = ("\ntechnique t {{ pass p {{ VertexShader = compile vs_3_0 {}(); }} }}\n")
PS_PASS = ("technique t {{ pass p {{ PixelShader = compile {} {}(); }} }}\n")

# (id, source, expected code, 1-based line of the diagnostic)
INVALID = [
    # ---- undeclared names: every name must be declared before it is used
    ("undeclared_variable", PS.format("return missing;"), "E0200", 1),
    ("undeclared_after_scope", "float4 main() : COLOR {\n { float inner = 1; }\n return inner; }\n", "E0200", 3),
    ("unknown_type", PS.format("colour4 c = 0; return c;"), "E0200", 1),
    ("undeclared_function", PS.format("return shade(1);"), "E0201", 1),
    ("misspelt_intrinsic", PS.format("return lenght(float3(1, 0, 0));"), "E0201", 1),
    ("undeclared_function_in_expression", "static float k = 2;\n" + PS.format("return k * saturat(1);"), "E0201", 2),
    ("used_before_declaration", "float4 main() : COLOR {\n float a = b;\n float b = 1;\n return a; }\n", "E0200", 2),
    # ---- redefinitions: one name, one declaration per scope
    ("local_redefined", "float4 main() : COLOR {\n float a = 1;\n float a = 2;\n return a; }\n", "E0205", 3),
    ("parameter_redefined", "float f(float x, float x) { return x; }\n" + PS.format("return f(1, 2);"), "E0205", 1),
    ("field_redefined", "struct S {\n float a;\n float a; };\n" + PS.format("return 0;"), "E0205", 3),
    ("function_body_twice", "float f() { return 1; }\nfloat f() { return 2; }\n" + PS.format("return f();"),
     "E0205", 2),
    ("global_redefined", "static float g = 1;\nstatic float g = 2;\n" + PS.format("return g;"), "E0205", 2),
    ("struct_redefined", "struct S { float a; };\nstruct S { float b; };\n" + PS.format("return 0;"), "E0205", 2),
    # ---- argument counts: a call passes exactly the parameters (less those with defaults)
    ("too_many_arguments", "float f(float a) { return a; }\n" + PS.format("return f(1, 2);"), "E0208", 2),
    ("too_few_arguments", "float f(float a, float b) { return a; }\n" + PS.format("return f(1);"), "E0208", 2),
    ("intrinsic_argument_count", PS.format("return lerp(0, 1);"), "E0208", 1),
    ("intrinsic_too_many", PS.format("return saturate(1, 2);"), "E0208", 1),
    # ---- ambiguous calls: overloads that each need a conversion of the same rank tie
    ("ambiguous_int_or_uint", "float f(int x) { return 1; }\nfloat f(uint x) { return 2; }\n"
     + PS.format("return f(1.5);"), "E0202", 3),
    ("ambiguous_crossed_parameters", "float f(float x, int y) { return 1; }\nfloat f(int x, float y) { return 2; }\n"
     + PS.format("return f(1, 1);"), "E0202", 3),
    ("ambiguous_int_or_bool", "float f(int x) { return 1; }\nfloat f(bool x) { return 2; }\n"
     + PS.format("return f(0.5);"), "E0202", 3),
    # ---- assignment to const: a const variable keeps its initial value
    ("assign_const_local", PS.format("const float k = 1; k = 2; return k;"), "E0207", 1),
    ("assign_static_const_global", "static const float k = 1;\n" + PS.format("k += 1; return k;"), "E0207", 2),
    ("assign_const_param", "float f(const float a) { a = 2; return a; }\n" + PS.format("return f(1);"), "E0207", 1),
    ("increment_const", PS.format("const int i = 0; i++; return i;"), "E0207", 1),
    # ---- assignment to a uniform in a plain shader file (no technique): uniforms are read-only constants
    ("assign_uniform_global", "float4 tint;\n" + PS.format("tint = 1; return tint;"), "E0207", 2),
    ("assign_uniform_param", "float4 main(uniform float4 c) : COLOR { c = 0; return c; }\n", "E0207", 1),
    ("assign_uniform_array_element", "float4 colors[2];\n" + PS.format("colors[0].x = 1; return colors[0];"),
     "E0207", 2),
    ("assign_uniform_struct_member", "struct L { float4 c; };\nL light;\n" + PS.format("light.c = 0; return 0;"),
     "E0207", 3),
    # ---- invalid swizzles: components within the vector's size, from one set, at most four
    ("swizzle_out_of_range", PS.format("float2 v = 0; return v.xyzz;"), "E0203", 1),
    ("swizzle_mixed_sets", PS.format("float4 v = 0; return v.xg;"), "E0203", 1),
    ("swizzle_too_long", PS.format("float4 v = 0; return v.xyzxy;"), "E0203", 1),
    ("matrix_swizzle_out_of_range", PS.format("float3x3 m = 0; return m._m33;"), "E0203", 1),
    ("swizzle_unknown_letter", PS.format("float4 v = 0; return v.xq;"), "E0203", 1),
    # a swizzle that repeats a component is no assignment target
    ("repeated_swizzle_target", PS.format("float4 v = 0; v.xx = 1; return v;"), "E0207", 1),
    ("repeated_swizzle_target_3", PS.format("float4 v = 0; v.xyx = 1; return v;"), "E0207", 1),
    ("repeated_swizzle_out_argument", "void f(out float2 a) { a = 0; }\n"
     + PS.format("float4 v = 0; f(v.yy); return v;"), "E0207", 2),
    # a cast is a target only where what it casts is one
    ("cast_of_expression_target", PS.format("float4 v = 0; (float4)(v + 1) = 2; return v;"), "E0207", 1),
    ("struct_cast_of_uniform_target", "struct L { float2 a; float2 b; };\nL light;\n"
     + PS.format("(float4)light = 0; return 0;"), "E0207", 3),
    ("matrix_cast_of_constant_target", "static const float2x2 K = { 1, 2, 3, 4 };\n"
     + PS.format("(float4)K = 0; return 0;"), "E0207", 2),
    # ---- array sizes must be compile-time constants
    ("array_size_from_local", PS.format("int n = 3; float a[n]; return 0;"), "E0212", 1),
    ("array_size_from_uniform", "int count;\n" + PS.format("float a[count]; return 0;"), "E0212", 2),
    ("array_size_zero", PS.format("float a[0]; return 0;"), "E0212", 1),
    ("array_size_truncated_to_zero", PS.format("float a[0.5]; return 0;"), "E0212", 1),  # fxc truncates 1.5 to 1
    ("unsized_array_without_initializer", "float g[];\n" + PS.format("return g[0];"), "E0212", 1),
    # ---- a non-void function returns a value on every path
    ("missing_return", "float f(float x) { x += 1; }\n" + PS.format("return f(1);"), "E0206", 1),
    ("return_on_one_branch", "float f(float x) { if (x > 0) return 1; }\n" + PS.format("return f(1);"), "E0206", 1),
    ("return_only_in_loop", "float f(float x) { for (int i = 0; i < 2; i++) { return x; } }\n"
     + PS.format("return f(1);"), "E0206", 1),
    # ---- recursion: HLSL functions are inlined and cannot call themselves
    ("direct_recursion", "float f(float x) {\n return f(x - 1); }\n" + PS.format("return f(1);"), "E0220", 2),
    # (reported at the call that closes the cycle, searching from the first declared function: g)
    ("mutual_recursion", "float g(float x);\nfloat f(float x) { return g(x); }\nfloat g(float x) {\n return f(x); }\n"
     + PS.format("return f(1);"), "E0220", 2),
    ("recursion_through_three", "float c(float x);\nfloat a(float x) { return c(x); }\n"
     "float b(float x) {\n return a(x); }\nfloat c(float x) { return b(x); }\n" + PS.format("return a(1);"),
     "E0220", 2),
    ("recursion_in_a_branch", "float f(float x) { if (x > 0) {\n return f(x - 1); } return 0; }\n"
     + PS.format("return f(3);"), "E0220", 2),
    # ---- constructors take exactly the components of their type
    ("constructor_too_many", PS.format("return float4(1, 2, 3, 4, 5);"), "E0208", 1),
    ("constructor_vector_too_big", PS.format("float2 v = float2(float3(1, 2, 3)); return 0;"), "E0208", 1),
    ("matrix_constructor_too_many", PS.format("float2x2 m = float2x2(1, 2, 3, 4, 5); return 0;"), "E0208", 1),
    ("constructor_too_few", PS.format("return float4(1, 2, 3);"), "E0208", 1),
    ("initializer_too_many", PS.format("float3 v = { 1, 2, 3, 4 }; return 0;"), "E0208", 1),
    ("initializer_too_few", PS.format("float a[3] = { 1, 2 }; return 0;"), "E0208", 1),
    # ---- only pixel shaders can discard (discard and clip) in D3D9
    ("discard_in_vertex_shader", "float4 vs(float4 p : POSITION) : POSITION {\n if (p.x > 0) discard; return p; }\n"
     + VS_PASS.format("vs"), "E0221", 2),
    ("clip_in_vertex_shader", "float4 vs(float4 p : POSITION) : POSITION {\n clip(p.x); return p; }\n"
     + VS_PASS.format("vs"), "E0221", 2),
    ("discard_in_helper_of_vertex_shader", "void kill() {\n discard; }\n"
     "float4 vs(float4 p : POSITION) : POSITION { kill(); return p; }\n" + VS_PASS.format("vs"), "E0221", 2),
    # ---- integer division and modulo by a constant zero
    ("int_division_by_zero", PS.format("int a = 3; return a / 0;"), "E0222", 1),
    ("int_modulo_by_zero", PS.format("int a = 3; return a % 0;"), "E0222", 1),
    ("int_vector_division_by_zero_component", PS.format("int2 a = 3; return float4(a / int2(1, 0), 0, 0);"),
     "E0222", 1),
    ("int_compound_division_by_zero", PS.format("int a = 3; a /= 0; return a;"), "E0222", 1),
    ("int_division_by_folded_zero", "static const int Z = 2 - 2;\n" + PS.format("return 4 / Z;"), "E0222", 2),
    # ---- bitwise operators need SM 4 integers: fxc rejects them for SM 1-3 targets ("bitwise operations not
    # supported on legacy targets"); the profile is the compile statement's
    ("bitwise_and_in_ps_3_0", "float4 ps(float4 c : COLOR0) : COLOR {\n int a = (int)c.x; return a & 3; }\n"
     + PS_PASS.format("ps_3_0", "ps"), "E0224", 2),
    ("shift_in_helper_of_vs_2_0", "int twice(int x) {\n return x << 1; }\n"
     "float4 vs(float4 p : POSITION) : POSITION { return p * twice(2); }\n" + VS_PASS.format("vs"), "E0224", 2),
    ("bitwise_not_in_ps_2_0", "float4 ps(float4 c : COLOR0) : COLOR {\n return ~(int)c.x; }\n"
     + PS_PASS.format("ps_2_0", "ps"), "E0224", 2),
    ("compound_or_in_ps_2_a", "float4 ps(float4 c : COLOR0) : COLOR { int m = 1;\n m |= 4; return m; }\n"
     + PS_PASS.format("ps_2_a", "ps"), "E0224", 2),
    ("xor_in_compile_argument", "float4 ps(uniform int k) : COLOR { return k; }\n"
     "technique t { pass p {\n PixelShader = compile ps_3_0 ps(5 ^ 1); } }\n", "E0224", 3),
    # ---- type mismatches
    ("no_conversion_struct_to_float", "struct S { float a; };\n" + PS.format("S s = { 1 }; float f = s; return f;"),
     "E0204", 2),
    ("cast_to_bigger_type", PS.format("float2 v = 0; float4 w = (float4)v; return w;"), "E0204", 1),
    ("return_in_void", "void f() { return 1; }\n" + PS.format("return 0;"), "E0204", 1),
    # a compound assignment cannot spread over a struct (there is no `+` of structs)
    ("compound_assign_to_struct_cast", "struct S { float2 p; float2 q; };\n"
     + PS.format("float4 v = 0; S t = { 1, 2, 3, 4 }; (S)v += t; return v;"), "E0204", 2),
]


def diagnostics(src, filename="invalid.hlsl"):
    """Rejections as fxc gives them for a plain shader file (an effect file turns a uniform write into W0004)."""
    try:
        fxtool.loads(src, filename=filename)
    except FxError as e:
        return e.diagnostics
    return []


@pytest.mark.parametrize("case", INVALID, ids=[c[0] for c in INVALID])
def test_invalid_shader_is_rejected(case):
    name, src, code, line = case
    diags = diagnostics(src)
    assert diags, f"{name}: accepted"
    found = [(d.code, d.span.line) for d in diags]
    assert (code, line) in found, found


def test_every_rejection_class_has_three_cases():
    counts = {}
    for _, _, code, _ in INVALID:
        counts[code] = counts.get(code, 0) + 1
    assert all(n >= 3 for n in counts.values()), counts


BITWISE_PS = ("float4 ps(float4 c : COLOR0) : COLOR { int a = (int)c.x;"
              " return float4((a & 3) + (a << 1), a ^ 5, ~a, a >> 1); }\n")


def test_bitwise_operators_compile_for_sm4_profiles(gl_ctx):
    """The same code is accepted where the profile has integers (ps_4_0), and a plain shader file, which has
    no profile of its own, loads; `fxtool glsl --ps` then checks it against --ps-profile (default ps_3_0)."""
    import numpy as np
    from fxtool.back.glsl import emit_stages
    from gl_util import draw, quad
    fxtool.loads(BITWISE_PS + PS_PASS.format("ps_4_0", "ps"), filename="sm4.fx")
    plain = fxtool.loads(BITWISE_PS, filename="plain.hlsl")
    with pytest.raises(FxError) as e:
        emit_stages(plain, ps="ps")
    assert [d.code for d in e.value.diagnostics] == ["E0224"] and e.value.diagnostics[0].span.line == 1
    # SM 4 integers are 32-bit two's complement: a = 6: (6 & 3) + (6 << 1) = 14, 6 ^ 5 = 3, ~6 = -7, 6 >> 1 = 3
    expected = [14, 3, -7, 3]
    assert list(plain.compile_numpy("ps")({"COLOR0": [[6.0, 0, 0, 0]]})["COLOR0"][0]) == expected
    q = quad()
    program = emit_stages(plain, ps="ps", ps_profile="ps_4_0")
    out = draw(gl_ctx, program, {"POSITION0": q, "COLOR0": np.tile([6.0, 0, 0, 1], (len(q), 1)).astype(np.float32)},
               {}, size=(2, 2))[0]
    assert list(out[0, 0]) == expected


@pytest.mark.parametrize("written, value", [
    (r"a\xZZ\q", "a\\xZZ\\q"),  # an escape C does not define stays as written (this one raised UnicodeDecodeError)
    (r"\x41\102\n\t\\\"", "AB\n\t\\\""),
    (r"include\\Quad.fxh", "include\\Quad.fxh"),
    (r"\x", "\\x"),
    ("é\\n", "é\n"),
])
def test_string_escapes_resolve_as_in_c_and_never_raise(written, value):
    effect = fxtool.loads(f'float x < string UIName = "{written}"; > = 1;\n'
                          "float4 ps() : COLOR { return x; }\n"
                          "technique t { pass p { PixelShader = compile ps_2_0 ps(); } }\n")
    assert effect.global_("x").annotations[0].value == value
