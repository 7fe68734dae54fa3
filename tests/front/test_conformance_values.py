"""Values vkd3d's conformance suite showed fxtool computed wrong, one minimal case each (tests/conformance has the
suite; docs/language.md the rules). Each case runs in the NumPy backend and is drawn through GLSL in Mesa;
expected values are worked out by hand from fxc's rule as the suite's SM 2/3 probes show it."""
from __future__ import annotations

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass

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
