"""proc/constfold: compile-time values of small expressions, expectations computed by hand from HLSL's rules as
SM 2/3 runs them (ints are float32 values: no wrap, rounding above 2^24; division truncated toward zero, the
remainder with the dividend's sign, fmod for float %)."""
import pytest

import fxtool
from fxtool.proc.constfold import cast_scalar, const_value, static_value


def folded(decls: str) -> dict:
    """name -> (const_value, static_value) of every global initializer in `decls`."""
    e = fxtool.loads(decls, filename="fold.fx")
    return {g.name: (const_value(g.init), static_value(g.init)) for g in e.globals}


CASES = [
    ("static const int v = 1 + 2 * 3;", 7),
    ("static const int v = (1 + 2) * 3;", 9),
    ("static const float v = 1.0 / 4;", 0.25),
    ("static const int v = 7 / 2;", 3),
    ("static const int v = 7 / -2;", -3),        # truncated toward zero, not floored (-4)
    ("static const int v = -7 / 2;", -3),
    ("static const int v = -7 % 3;", -1),        # C's remainder takes the dividend's sign (Python's % gives 2)
    ("static const int v = 7 % -3;", 1),
    ("static const float v = -7.5 % 2;", -1.5),  # fmod(-7.5, 2)
    ("static const float v = 7.5 % 2;", 1.5),
    # SM 2/3 has no integers: an int is a float32 register, so INT_MAX is 2^31 and INT_MAX + 1 does not wrap
    ("static const int v = 2147483647 + 1;", 2147483648),
    ("static const int v = 2147483647 * 2;", 4294967296),
    ("static const int v = 16777217;", 16777216),           # 2^24 + 1 is not a float32
    ("static const int v = 16777216 + 1;", 16777216),       # float32 addition rounds to even
    ("static const int v = 16777215 + 1;", 16777216),       # exact below 2^24
    ("static const int v = 1000001 / 3;", 333333),          # 333333.67 truncated
    ("static const int v = -16777219 / 2;", -8388610),      # -16777220 (float32) / 2
    ("static const uint v = 0 - 1;", -1),                   # a uint is a float register too: no wrap
    ("static const uint v = -(uint)1;", -1),
    ("static const int v = 5 & 3;", 1),                      # bitwise operators work on 32-bit integers
    ("static const int v = 1 << 33;", 2),                    # the shift count is taken mod 32
    ("static const int v = ~5;", -6),
    ("static const bool v = 2 < 3;", True),
    ("static const bool v = 2 == 3;", False),
    ("static const int v = (int)2.9;", 2),
    ("static const int v = (int)-2.9;", -2),
    ("static const bool v = (bool)0.5;", True),
    ("static const float3 v = float3(1, 2, 3) ;", (1.0, 2.0, 3.0)),
    ("static const float4 v = 2;", (2.0, 2.0, 2.0, 2.0)),                        # splat
    ("static const float3 v = float3(float2(1, 2), 3);", (1.0, 2.0, 3.0)),      # flattened
    ("static const int a = 4; static const int v = a * a - 1;", 15),            # through a static const
]


@pytest.mark.parametrize("src, expected", CASES)
def test_folds_by_hand(src, expected):
    value, static = folded(src)["v"]
    assert value == expected and type(value) is type(expected)
    assert static == expected


@pytest.mark.parametrize("src", [
    "float u = 3; static const float v = u * 2;",          # a uniform: the application sets it
    "static float s = 1; static const float v = s + 1;",   # static but not const: code may change it
    "static const float v = 1.0 / 0;",
    "static const int v = (int)(1e300 * 1e300);",           # an infinite float has no int value
    "static const int v = 2000000000 * 2000000000 * 2000000000 * 2000000000 * 2000000000;",  # float32 overflow
])
def test_not_constant(src):
    assert folded(src)["v"] == (None, None)


def test_initializer_lists_fold_only_in_static_value():
    value, static = folded("static const float v[3] = {1, 2.5, 4};")["v"]
    assert value is None and static == (1.0, 2.5, 4.0)
    assert folded("float u; static const float v[2] = {1, u};")["v"] == (None, None)


def test_cast_scalar():
    assert cast_scalar(3.7, "int") == 3 and cast_scalar(-3.7, "int") == -3
    assert cast_scalar(-1, "uint") == -1 and cast_scalar(4294967296 + 5, "int") == 4294967296
    assert cast_scalar(0, "bool") is False and cast_scalar(2, "float") == 2.0
    assert cast_scalar(float("inf"), "int") is None and cast_scalar(float("nan"), "uint") is None


def test_infinite_literal_to_int_is_a_clean_load():
    """`int z = 1e400` once raised OverflowError from the literal cast; the conversion is now left to run time."""
    e = fxtool.loads("static const int z = 1e400; float4 ps_main() : COLOR { return z; }", filename="inf.fx")
    assert const_value(e.global_("z").init) is None


def test_fold_agrees_with_the_numpy_runtime():
    """Folding and the NumPy backend give % and / the same meaning (an independent implementation: np.fmod)."""
    import numpy as np
    src = """float4 ps_main(float2 ab : TEXCOORD0) : COLOR {
        int a = (int)ab.x; int b = (int)ab.y;
        return float4(a % b, a / b, ab.x % ab.y, 0); }"""
    e = fxtool.loads(src, filename="mod.fx")
    ps = e.compile_numpy("ps_main", dtype="float64")
    pairs = [(-7, 3), (7, -3), (-7.5, 2), (7, 2)]
    out = ps({"TEXCOORD0": np.array(pairs, np.float64)})["COLOR0"]
    for (a, b), row in zip(pairs, out):
        folded_row = folded(f"static const int a = {int(a)}; static const int b = {int(b)};"
                            f"static const int m = a % b; static const int d = a / b;"
                            f"static const float f = {float(a)} % {float(b)};")
        assert row[0] == folded_row["m"][0] and row[1] == folded_row["d"][0] and row[2] == folded_row["f"][0]


def test_large_ints_fold_as_the_numpy_runtime_computes():
    """Folding and the NumPy runtime agree where float32 ints round: the same expressions on uniforms."""
    exprs = ["a + 1", "a * 3", "a / 3", "a % 7", "-a / 2"]
    src = ("int a;\nfloat4 ps_main() : COLOR { return float4(" + ", ".join(exprs[:4]) + "); }\n"
           "float4 ps_neg() : COLOR { return " + exprs[4] + "; }\n")
    e = fxtool.loads(src, filename="big.fx")
    for a in (16777217, 16777219, 2147483647, -33554435):
        got = list(e.compile_numpy("ps_main")({}, {"a": a}, n=1)["COLOR0"][0])
        got.append(e.compile_numpy("ps_neg")({}, {"a": a}, n=1)["COLOR0"][0][0])
        folded_vals = [folded(f"static const int a = {a}; static const int v = {x};")["v"][0] for x in exprs]
        assert folded_vals == got, (a, folded_vals, got)
