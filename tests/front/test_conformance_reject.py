"""Shaders fxc refuses that vkd3d's conformance suite showed fxtool accepting, one minimal case each, with the valid
neighbour of each rule (tests/conformance has the suite; these are the rules as its SM 2/3 expectations show them)."""
from __future__ import annotations

import pytest

import fxtool
from fxtool.codes import (E_CONST, E_ENTRY_INTERFACE, E_FOLDED_DIV_ZERO, E_LVALUE, E_NEGATIVE_UINT, E_NO_OVERLOAD,
                          E_PROFILE, E_REGISTER, E_SWITCH_EXIT, E_SWIZZLE, E_TYPE, E_UNDECLARED, E_UNROLL)
from fxtool.diagnostics import FxError
from fxtool.proc.profiles import effect_profile_error


def compiled(src: str, entry: str = "main", profile: str = "ps_3_0") -> str:
    """`src` with a technique compiling `entry` for `profile` (fxtool checks a profile's rules per pass)."""
    stage = "VertexShader" if profile.startswith("vs_") else "PixelShader"
    return f"{src}\ntechnique t {{ pass p {{ {stage} = compile {profile} {entry}(); }} }}\n"


def rejected(src: str) -> str:
    with pytest.raises(FxError) as e:
        fxtool.loads(src)
    return e.value.diagnostics[0].code


def error_codes(src: str) -> list:
    """The codes of the errors (not the warnings) loading `src` reports."""
    with pytest.raises(FxError) as e:
        fxtool.loads(src)
    return [d.code for d in e.value.diagnostics if d.severity == "error"]


def accepted(src: str):
    """`src` loads without an error (fxtool.loads raises FxError on one); the effect."""
    return fxtool.loads(src)


# ---------------------------------------------------------------- switch: continue, and early exits in loops
LOOPED = """uint4 v;
float4 main() : COLOR {{
    float4 c = 1;
    for (uint i = 0; i < v.z; i++) {{
        switch (v.x) {{
            case 0: c += 1; {exit}
            case 1: c += 2; break;
        }}
    }}
    return c;
}}"""


def test_continue_in_a_switch_is_refused_at_every_model():
    assert rejected(LOOPED.format(exit="continue;")) == E_SWITCH_EXIT  # no technique: not a profile rule
    accepted(compiled(LOOPED.format(exit="break;")))


def test_return_from_a_switch_inside_a_loop_is_refused_at_sm3():
    assert rejected(compiled(LOOPED.format(exit="return c;"))) == E_SWITCH_EXIT
    accepted(LOOPED.format(exit="return c;"))  # SM 4 compiles it: no profile, no error
    # a return from a switch outside any loop, and a continue of a loop inside the case, stay valid
    accepted(compiled("uint4 v; float4 main() : COLOR { switch (v.x) { case 0: return 3; default: return 5; } }"))
    inner = "for (uint j = 0; j < v.z; j++) { c += 1; if (v.w) continue; } break;"
    assert rejected(compiled(LOOPED.format(exit=inner))) == E_SWITCH_EXIT


# ---------------------------------------------------------------- the entry interface at SM 2/3
def test_an_output_semantic_twice_is_refused():
    vs = ("struct apple { float2 f : SEMANTIC; };\n"
          "void main(float4 pos : POSITION, out apple a, out SECOND, out float4 out_pos : POSITION) {\n"
          "    a.f = 1; B = 2; out_pos = pos; }")
    assert rejected(compiled(vs.replace("SECOND", "apple b").replace("B =", "b.f ="),
                             profile="vs_3_0")) == E_ENTRY_INTERFACE
    # names are case-insensitive and SEM is SEM0
    assert rejected(compiled(vs.replace("SECOND", "float2 b : semantic0").replace("B =", "b ="),
                             profile="vs_3_0")) == E_ENTRY_INTERFACE
    accepted(compiled(vs.replace("SECOND", "float2 b : SEMANTIC1").replace("B =", "b ="), profile="vs_3_0"))
    # an array of outputs takes consecutive indices: TEXCOORD0, TEXCOORD1
    accepted(compiled("struct s { float2 t : TEXCOORD0; };\n"
                      "void main(float4 p : POSITION, out s a[2], out float4 o : POSITION) { a[0].t = 1; a[1].t = 2;"
                      " o = p; }", profile="vs_3_0"))


def test_fog_and_point_size_outputs_are_one_component():
    vs = "void main(float4 pos : POSITION, out {t} x : {sem}, out float4 o : POSITION) {{ x = 0.5; o = pos; }}"
    assert rejected(compiled(vs.format(t="float2", sem="FOG"), profile="vs_2_0")) == E_ENTRY_INTERFACE
    assert rejected(compiled(vs.format(t="float2", sem="PSIZE"), profile="vs_3_0")) == E_ENTRY_INTERFACE
    accepted(compiled(vs.format(t="float", sem="FOG"), profile="vs_2_0"))
    accepted(compiled(vs.format(t="float", sem="PSIZE"), profile="vs_3_0"))


def test_an_object_cannot_be_an_entry_output():
    assert rejected(compiled("float4 main(out texture t : TEXCOORD0) : COLOR { return 1; }")) == E_ENTRY_INTERFACE
    assert rejected(compiled("struct params { texture t : TEXCOORD0; };\n"
                             "float4 main(inout params x) : COLOR { return 1; }")) == E_ENTRY_INTERFACE
    accepted(compiled("sampler s; float4 main(float2 uv : TEXCOORD0) : COLOR { return tex2D(s, uv); }"))


# ---------------------------------------------------------------- division by zero through constant propagation
def test_division_by_a_local_or_static_holding_zero_is_refused_at_sm3():
    for t in ("float", "int"):
        for op in ("/", "%"):
            src = f"float4 main() : COLOR {{ {t} x = 1; {t} y = 0; return x {op} y; }}"
            assert rejected(compiled(src)) == E_FOLDED_DIV_ZERO, (t, op)
            accepted(src)  # SM 4 folds it to infinity
    assert rejected(compiled("static uint i; float4 main() : COLOR { return 1 / i; }")) == E_FOLDED_DIV_ZERO
    # a vector divisor with one zero component
    assert rejected(compiled("float4 main() : COLOR { float2 y = {1, 0}; return float4(float2(1, 1) / y, 0, 0); }"
                             )) == E_FOLDED_DIV_ZERO


def test_division_by_a_variable_written_later_or_a_uniform_stays_valid():
    for src in ("float u; float4 main() : COLOR { return 1 / u; }",
                "float u; float4 main() : COLOR { float y = 0; y += u; return 1 / y; }",
                "static float s; void set(out float v) { v = 2; }\nfloat4 main() : COLOR { set(s); return 1 / s; }",
                "float4 main() : COLOR { float y = 2; return 1 / y; }",
                # a varying dividend: the quotient is not folded (fxc's behaviour there is not shown by the suite)
                "float4 main(float4 c : COLOR0) : COLOR { float y = 0; return c / y; }"):
        effect = accepted(compiled(src))
        assert E_FOLDED_DIV_ZERO not in [d.code for d in effect.warnings], src
        assert [p.pixel_shader.function.name for t in effect.techniques for p in t.passes] == ["main"], src


# ---------------------------------------------------------------- the block of a (skipped) Direct3D 10 state object
def test_state_object_values_are_checked_as_fxc_reads_them():
    dss = "float3 vec; float4 arr[3];\nDepthStencilState dss {{ RandomField = {value}; }};\n" \
          "float4 main() : COLOR {{ return 0; }}"
    assert error_codes(dss.format(value="foobar[2]")) == [E_UNDECLARED]  # an undeclared name is a scalar
    assert error_codes(dss.format(value="foobar.y")) == [E_SWIZZLE]
    assert error_codes(dss.format(value="vec.w")) == [E_SWIZZLE]  # a declared one has its type
    for value in ("foobar", "foobar.x", "arr[90]", "vec.z", "12"):  # array indices are not checked
        accepted(dss.format(value=value))


# ---------------------------------------------------------------- majority through typedefs
PS = "\nfloat4 main() : COLOR { return 0; }"


def test_a_majority_contradicting_a_typedefs_is_refused():
    assert rejected("typedef row_major float4x4 mat_t; column_major mat_t m;" + PS) == E_TYPE
    assert rejected("typedef row_major float4x4 m_t; typedef column_major m_t m2_t;" + PS) == E_TYPE
    # a pragma before a typedef gives it its majority ...
    assert rejected("#pragma pack_matrix(row_major)\ntypedef float2x2 mat_t; uniform column_major mat_t m;"
                    + PS) == E_TYPE
    accepted("typedef row_major float2x2 mat_t; row_major mat_t m;" + PS)  # the same majority again
    # ... with none yet, the typedef has no majority and a modifier decides
    accepted("typedef float2x2 mat_t;\n#pragma pack_matrix(row_major)\n"
             "uniform row_major mat_t r; uniform column_major mat_t c;" + PS)
    accepted("typedef float2x2 matrix_t; typedef row_major matrix_t r_t; typedef column_major matrix_t c_t;" + PS)


def test_a_majority_on_a_typedef_of_an_array_is_refused():
    assert rejected("typedef float4x4 myarray_t[2]; row_major myarray_t a;" + PS) == E_TYPE
    accepted("row_major float4x4 a[2];" + PS)
    accepted("typedef float4x4 myarray_t[2]; myarray_t a;" + PS)


# ---------------------------------------------------------------- l-values
def test_a_vector_component_chosen_by_a_uniform_index_cannot_be_assigned():
    body = "float4 v; float i;\nfloat4 main() : COLOR {{ float4 p = v; {write}; return p; }}"
    assert rejected(body.format(write="p[i] = 2.0")) == E_LVALUE
    assert rejected(body.format(write="p[i + 1] += 2.0")) == E_LVALUE
    accepted(body.format(write="p[2] = 2.0"))
    accepted(body.format(write="p.x = p[i]"))  # read: fine
    accepted(body.format(write="for (int k = 0; k < 4; k++) p[k] = k"))  # fxc unrolls a loop counter


# ---------------------------------------------------------------- [unroll]
def test_a_bare_unroll_of_1024_iterations_is_refused():
    loop = "float4 main() : COLOR {{ int i; {attr} for ({init}; {cond}; {step}); return float4(i, 0, 0, 0); }}"
    assert rejected(loop.format(attr="[unroll]", init="i = 0", cond="i < 1024", step="++i")) == E_UNROLL
    assert rejected(loop.format(attr="[unroll]", init="i = 2048", cond="0 < i", step="i -= 2")) == E_UNROLL
    accepted(loop.format(attr="[unroll]", init="i = 0", cond="i < 1023", step="++i"))
    accepted(loop.format(attr="[unroll(1337)]", init="i = 0", cond="i < 1337", step="++i"))
    accepted(loop.format(attr="[loop]", init="i = 0", cond="i < 4096", step="++i"))
    # a body that can leave early: the count is not known, left accepted
    accepted("float4 main() : COLOR { int i; [unroll] for (i = 0; i < 4096; ++i) { if (i > 3) break; }"
             " return i; }")


# ---------------------------------------------------------------- float1 and float1x1: scalars that fxc tells apart
def test_float1_is_a_vector_to_the_intrinsics_and_indexing():
    main = "float4 main() : COLOR {{ {decl}; return {value}; }}"
    m = "float2x2 a = {1, 2, 3, 4}"
    for one in ("float1 b = {3}", "float1x1 b = 3"):
        for call in ("dst(b, b)", "determinant(b)" if one.startswith("float1 ") else "dot(b, float4(1, 2, 3, 4))"):
            assert rejected(main.format(decl=one, value=call)) == E_NO_OVERLOAD, (one, call)
    for fn in ("step", "ldexp"):  # a matrix with a vector, as with float2
        assert rejected(main.format(decl=f"{m}; float1 b = {{3}}", value=f"{fn}(a, b)._m00")) == E_NO_OVERLOAD
        accepted(main.format(decl=f"{m}; float b = 3", value=f"{fn}(a, b)._m00"))  # a scalar splats
    assert rejected(main.format(decl="float4 v = {0, 1, 2, 3}; int1 i = {3}", value="v[i]")) == E_TYPE
    # the scalar spellings stay valid, and float1 values still act as scalars where fxc agrees
    accepted(main.format(decl="float b = 3", value="dst(b, b) + determinant(b) + dot(b, float4(1, 2, 3, 4))"))
    accepted(main.format(decl="float4 v = {0, 1, 2, 3}; int2 i = {1, 3}", value="v[i.y]"))
    accepted(main.format(decl="float1 b = {3}", value="b + float4(1, 2, 3, 4)"))


# ---------------------------------------------------------------- implicitly sized arrays
def test_an_array_its_initializer_cannot_size_is_refused():
    main = "struct emp {{ }};\nfloat4 main() : COLOR {{ {decl}; return 0; }}"
    assert rejected(main.format(decl="struct emp arr[] = (struct emp) 42")) == E_CONST
    accepted(main.format(decl="float arr[] = {1, 2, 3}"))


# ---------------------------------------------------------------- register reservations at SM 1-3
def test_a_value_read_needs_a_c_register_beside_an_i_or_b_one():
    loop = "float4 main() : COLOR { float f = 0; for (int i = 0; i < k; ++i) f += i; return f; }"
    assert rejected(compiled("int k : register(i0); float4 main() : COLOR { return k; }")) == E_REGISTER
    assert rejected(compiled("bool b : register(b0); float4 main() : COLOR { return b * 2; }")) == E_REGISTER
    accepted(compiled("int k : register(i0) : register(c1); float4 main() : COLOR { return k; }"))
    accepted(compiled("int k : register(i0);\n" + loop))  # a loop count lives in the i register
    accepted(compiled("bool b : register(b0); float4 main() : COLOR { if (b) return 1; return 0; }"))
    accepted("int k : register(i0); float4 main() : COLOR { return k; }")  # SM 4 has no such rule


# ---------------------------------------------------------------- the fx_2_0 effect profile
def test_what_fx_2_0_refuses_in_a_whole_effect():
    def fx2(src):
        err = effect_profile_error(fxtool.loads(src), "fx_2_0")
        return err.diagnostics[0].code if err is not None else None

    assert fx2("float4 f;") == E_PROFILE  # no technique
    assert fx2("technique {}\ntechnique11 {}") == E_PROFILE
    assert fx2("struct s { texture t; float4 f; };\ns var;\ntechnique {}") == E_PROFILE
    assert fx2("technique {}\ntechnique10 {}") is None  # technique10 is skipped
    assert fx2("struct s { texture t; float4 f; };\ntechnique {}") is None  # the type alone is fine
    accepted("float4 f;")  # a plain file: no fx_2_0 compile, no such rule


def test_float_and_float1_parameters_are_two_overloads():
    fns = "void func(float arg){body_a}\nvoid func(float1 arg) {{}}\n"
    call = "float4 main() : COLOR {{ {decl}; func(x); return 1; }}"
    accepted(fns.format(body_a=" {}") + "float4 main() : COLOR { return 1; }")  # not a redefinition
    for body_a in (" {}", ";"):  # a call is ambiguous, even with one of them only declared
        for decl in ("float1 x = {1.0}", "float x = 1.0"):
            assert rejected(fns.format(body_a=body_a) + call.format(decl=decl)) == E_NO_OVERLOAD, (body_a, decl)
    accepted("void func(float arg);\nvoid func(float arg) {}\n" + call.format(decl="float x = 1"))


# ---------------------------------------------------------------- integer literals at SM 1-3
def test_an_unsuffixed_literal_above_int_max_cannot_become_a_uint_at_sm3():
    main = "float4 main() : COLOR {{ {decl}; return float4(x, 0, 0, 0); }}"
    for decl in ("uint x = 3000000000", "uint x = 3000000000 + 3000000000"):
        assert rejected(compiled(main.format(decl=decl))) == E_NEGATIVE_UINT, decl
        accepted(main.format(decl=decl))  # SM 4 takes it
    for decl in ("uint x = 3000000000u", "int x = 3000000000", "uint x = 3000000000u + 3000000000u",
                 "float x = 3000000000", "uint x = 7"):
        accepted(compiled(main.format(decl=decl)))
