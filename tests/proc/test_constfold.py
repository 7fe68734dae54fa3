"""proc/constfold: compile-time values of small expressions, expectations computed by hand from HLSL's rules as
fxc folds them for SM 2/3 (floats in float32, fmod for float %; integer constants exact in 32 bits, as vkd3d's
suite shows: division truncated toward zero, the remainder with the dividend's sign; docs/language.md)."""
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
    # integer constants fold exactly before they are float32 registers; an int result beyond 32 bits is -2^31
    # (vkd3d sm1-const-folding: 3000000000 + 3000000000 is -2147483648), a uint one wraps
    ("static const int v = 2147483647 + 1;", -2147483648),
    ("static const int v = 2147483647 * 2;", -2147483648),
    ("static const int v = 2000000000 * 2000000000 * 2000000000 * 2000000000 * 2000000000;", -2147483648),
    ("static const uint v = 3000000000u + 3000000000u;", 1705032704),   # 6e9 - 2^32
    ("static const int v = 3000000000;", -1294967296),      # an unsuffixed literal is a signed 32-bit value
    ("static const int v = 3000000000u;", 3000000000),      # int from uint keeps the value
    ("static const uint v = -1u;", 4294967295),             # the literal -1u, 32 bits
    ("static const int v = 16777217;", 16777217),           # exact, though 2^24 + 1 is not a float32
    ("static const int v = 16777216 + 1;", 16777217),
    ("static const int v = 16777215 + 1;", 16777216),
    ("static const int v = 1000001 / 3;", 333333),          # 333333.67 truncated
    ("static const int v = -16777219 / 2;", -8388609),      # exact, truncated toward zero
    ("static const int v = -2147483647 - 1;", -2147483648),
    ("static const int v = (-2147483647 - 1) / -1;", 2147483648),  # / and % are not wrapped (arithmetic-int)
    ("static const int v = -(16777216 + 1);", -16777216),   # negation of a folded int is a float32 negation
    ("static const int v = (16777216 + 1) * 1.0;", 16777216),  # to float: float32
    ("static const uint v = 0 - 1;", -1),                   # an int -1 converted to uint keeps its value
    ("static const uint v = -(uint)1;", 4294967295),        # a uint negation wraps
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


def test_large_ints_run_in_float32_but_fold_exactly():
    """The same expressions on an int uniform (a float32 register, computed there: NumPy's float32 as the
    independent reference) and on a static const (folded exactly as fxc does)."""
    import numpy as np
    exprs = ["a + 1", "a * 3", "a / 3", "a % 7", "-a / 2"]
    src = ("int a;\nfloat4 ps_main() : COLOR { return float4(" + ", ".join(exprs[:4]) + "); }\n"
           "float4 ps_neg() : COLOR { return " + exprs[4] + "; }\n")
    e = fxtool.loads(src, filename="big.fx")
    for a in (16777217, 16777219, 2147483647, -33554435):
        got = list(e.compile_numpy("ps_main")({}, {"a": a}, n=1)["COLOR0"][0])
        got.append(e.compile_numpy("ps_neg")({}, {"a": a}, n=1)["COLOR0"][0][0])
        r = np.float32(a)
        f32 = [r + np.float32(1), r * np.float32(3), np.trunc(r / np.float32(3)), np.fmod(r, np.float32(7)),
               np.trunc(-r / np.float32(2))]
        assert got == f32, (a, got, f32)
        folded_vals = [folded(f"static const int a = {a}; static const int v = {x};")["v"][0] for x in exprs]
        wrap = lambda v: v if -2 ** 31 <= v < 2 ** 31 else -2 ** 31  # noqa: E731
        trunc_div = lambda x, y: int(x / y) if abs(x) < 2 ** 52 else None  # noqa: E731
        exact = [wrap(a + 1), wrap(a * 3), trunc_div(a, 3), int(np.fmod(float(a), 7)),
                 trunc_div(int(-np.float32(a)), 2)]
        assert folded_vals == exact, (a, folded_vals, exact)
