"""Valid shaders vkd3d's conformance suite showed fxtool refused (syntax, conversions, l-values), one minimal case each.

Each rule is fxc's as the suite's SM 2/3 expectations show it; values are worked out by hand from the rule."""
from __future__ import annotations

import numpy as np
import pytest

import fxtool
from fxtool.codes import E_CONST, E_LVALUE, E_SYNTAX, E_TYPE
from fxtool.diagnostics import FxError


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
    ("struct D { float4 v : V; }; float4 main(InputPatch<D, 2> p) : COLOR { return 0; }", E_TYPE),
])
def test_patch_misuse_is_rejected(src, code):
    assert rejected(src) == code
