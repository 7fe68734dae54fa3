"""HLSL as fxc compiles it for shader models 2 and 3, rule by rule: each case is a pixel shader body with the value
it must return, run by the NumPy backend and, where marked, drawn through the GLSL backend in Mesa.

No fxc is available, so every expected value is worked out by hand from the documented rule quoted beside the
case (the HLSL language reference and the Direct3D 9 shader-model documentation, in our own words)."""
from __future__ import annotations

import math

import numpy as np
import pytest

import fxtool
from fxtool.back.glsl import emit_pass

from gl_util import draw, quad

# a function with a side effect (it counts its calls), returning a struct of four components
MAKE = ("static float calls = 0; struct P { float2 a; float2 b; };\n"
        "P make(float x) { calls += 1; P p; p.a = float2(x, x + 1); p.b = float2(x + 2, x + 3); return p; }\n")
GL = True  # also drawn through GLSL in Mesa
NP = False  # NumPy backend only (the reason is given beside the case)

# (id, globals and helpers, pixel shader body, expected float4, warnings expected, GL subset)
CASES = [
    # ---------------------------------------------------------------- 1. conversions
    # A cast between componentwise-compatible types flattens both sides and copies in order: float4 -> struct
    # {float a; float2 b; float c} gives a = 1, b = (2, 3), c = 4.
    ("cast_vector_to_struct", "struct S { float a; float2 b; float c; };\n",
     "S s = (S)float4(1, 2, 3, 4); return float4(s.a, s.b, s.c);", (1, 2, 3, 4), (), GL),
    # ... and back: a struct flattened into a float4 in field order.
    ("cast_struct_to_vector", "struct S { float a; float2 b; float c; };\n",
     "S s; s.a = 5; s.b = float2(6, 7); s.c = 8; return (float4)s;", (5, 6, 7, 8), (), GL),
    # An array flattens in element order; casting to a smaller type keeps the leading components (truncation).
    ("cast_array_to_vector_truncates", "",
     "float a[6] = { 1, 2, 3, 4, 5, 6 }; float3 v = (float3)a; return float4(v, 0);", (1, 2, 3, 0), (), GL),
    # struct -> smaller struct: the first components of the flattened source.
    ("cast_struct_to_smaller_struct", "struct Big { float2 p; float2 q; }; struct Small { float x; float3 y; };\n"
     "struct Tiny { float2 t; };\n",
     "Big b; b.p = float2(1, 2); b.q = float2(3, 4); Tiny t = (Tiny)b; Small s = (Small)b;"
     "return float4(t.t, s.y.z, s.x);", (1, 2, 4, 1), (), GL),
    # Assigning a float4 to a float3 keeps x, y, z and warns about implicit truncation (fxc's X3206).
    ("assign_truncation_warns", "", "float3 t = float4(1, 2, 3, 4); return float4(t, 9);", (1, 2, 3, 9),
     ("W0001",), GL),
    # The same rule for arguments: a float4 passed to a float2 parameter is truncated, with the warning.
    ("argument_truncation_warns", "float sum2(float2 v) { return v.x + v.y; }\n",
     "return sum2(float4(1, 2, 30, 40));", (3, 3, 3, 3), ("W0001",), GL),
    # ... and for returns: a float3 function returning a float4 value.
    ("return_truncation_warns", "float3 f() { return float4(7, 8, 9, 10); }\n",
     "return float4(f(), 0);", (7, 8, 9, 0), ("W0001",), GL),
    # A scalar converts to any vector by replication (no warning).
    ("scalar_splat", "", "float4 v = 2.5; return v;", (2.5, 2.5, 2.5, 2.5), (), GL),

    # A flattening cast evaluates its operand once (fxc copies the value, then its components): make() runs once
    # per cast, and a[i++] increments i once.
    ("flattening_cast_calls_once", MAKE,
     "float4 v = (float4)make(1); return float4(v.xw, calls, 0);", (1, 4, 1, 0), (), GL),
    ("flattening_cast_increments_once", "struct S { float2 p; float2 q; };\n",
     "float4 a[2] = { 1, 2, 3, 4, 5, 6, 7, 8 }; int i = 0; S s = (S)a[i++]; return float4(s.p.x, s.q.y, i, 0);",
     (1, 4, 1, 0), (), GL),
    ("constructor_struct_argument_calls_once", MAKE,
     "float4 v = float4(make(5)); return float4(v.x, v.w, calls, 0);", (5, 8, 1, 0), (), GL),
    ("initializer_vector_calls_once", "static float n = 0; float2 next() { n += 1; return float2(n, 10 * n); }\n",
     "float4 v = { next(), next() }; return float4(v.xyz, v.w + n);", (1, 10, 2, 22), (), GL),

    # ---------------------------------------------------------------- 2. initializers
    # Brace lists are flattened and regrouped: a flat list fills float4 a[2] element by element.
    ("init_flat_array_of_vectors", "", "float4 a[2] = { 1, 2, 3, 4, 5, 6, 7, 8 }; return a[1] - a[0];",
     (4, 4, 4, 4), (), GL),
    # Nested braces mean the same as the flat list.
    ("init_nested_braces", "", "float2 a[2] = { {1, 2}, {3, 4} }; return float4(a[0], a[1]);", (1, 2, 3, 4), (), GL),
    # Vectors inside a brace list contribute all their components: S s = {v, 1, 2} with v a float4.
    ("init_struct_from_vector_and_scalars", "struct S { float4 p; float a; float b; };\n",
     "float4 v = float4(9, 8, 7, 6); S s = { v, 1, 2 }; return float4(s.p.w, s.p.x, s.a, s.b);", (6, 9, 1, 2), (),
     GL),
    # An array declared without a size takes it from its initializer: three elements.
    ("init_implicit_array_size", "", "float a[] = { 4, 5, 6 }; return float4(a[0], a[1], a[2], 0);",
     (4, 5, 6, 0), (), GL),
    # ... counting whole elements: eight scalars for float4 b[] make two elements.
    ("init_implicit_size_of_vectors", "static const float4 b[] = { 1, 2, 3, 4, 5, 6, 7, 8 };\n",
     "return b[1];", (5, 6, 7, 8), (), GL),
    # Constructors take components from any mix of pieces: a swizzle, a matrix element, a literal.
    ("constructor_mixed_pieces", "",
     "float4 v = float4(1, 2, 3, 4); float3x3 m = { 1, 2, 3, 4, 5, 6, 7, 8, 9 };"
     "return float4(v.xy, m[0].z, 1);", (1, 2, 3, 1), (), GL),
    # A matrix argument contributes its components row by row; a struct argument field by field.
    ("constructor_from_matrix", "", "return float4(float2x2(1, 2, 3, 4));", (1, 2, 3, 4), (), GL),
    ("constructor_from_struct", "struct P { float a; float2 b; };\n",
     "P p = { 1, 2, 3 }; return float4(p, 4);", (1, 2, 3, 4), (), GL),
    # Array sizes are constant expressions, static const values included: N * 2 = 4 elements.
    ("array_size_from_static_const", "static const int N = 2;\n",
     "float a[N * 2] = { 1, 2, 3, 4 }; return float4(a[3], a[0], 0, 0);", (4, 1, 0, 0), (), GL),

    # ---------------------------------------------------------------- 3. l-values
    # A cast used as an assignment target writes through to the cast variable: (float3)v = ... sets v.xyz.
    ("cast_lvalue_writes_through", "", "float4 v = 0; (float3)v = float3(1, 2, 3); return v;", (1, 2, 3, 0), (), GL),
    # ... also with a compound assignment.
    ("cast_lvalue_compound", "", "float4 v = 5; (float2)v += float2(1, 2); return v;", (6, 7, 5, 5), (), GL),
    # ... and as an out argument: the callee writes three components, w keeps its value.
    ("cast_lvalue_out_argument", "void f(out float3 a) { a = float3(7, 8, 9); }\n",
     "float4 v = 1; f((float3)v); return v;", (7, 8, 9, 1), (), GL),
    # Flattening casts as targets write through the flattened components of what they cast, in order (the cast
    # rule of item 1 run backwards): (float4)s fills s's fields, ...
    ("cast_lvalue_struct", "struct S { float a; float2 b; float c; };\n",
     "S s; s.a = 0; s.b = 0; s.c = 0; (float4)s = float4(1, 2, 3, 4); return float4(s.a, s.b, s.c);",
     (1, 2, 3, 4), (), GL),
    # ... (float4)m of a float2x2 its rows (row-major, as the r-value cast reads them), and back,
    ("cast_lvalue_matrix_as_vector", "",
     "float2x2 m = 0; (float4)m = float4(1, 2, 3, 4); return float4(m[0], m[1]);", (1, 2, 3, 4), (), GL),
    ("cast_lvalue_vector_as_matrix", "",
     "float4 v = 0; (float2x2)v = float2x2(5, 6, 7, 8); return v;", (5, 6, 7, 8), (), GL),
    # ... a matrix truncation its upper-left part (as (float2x2)m3 reads it), the rest unchanged,
    ("cast_lvalue_matrix_truncation", "",
     "float3x3 m = 9; (float2x2)m = float2x2(1, 2, 3, 4); return float4(m._m00, m._m01, m._m11, m._m02 + m._m22);",
     (1, 2, 4, 18), (), GL),
    # ... an array its elements, and a vector cast to a struct its components in field order.
    ("cast_lvalue_array", "",
     "float a[4] = { 0, 0, 0, 0 }; (float4)a = float4(1, 2, 3, 4); return float4(a[3], a[2], a[1], a[0]);",
     (4, 3, 2, 1), (), GL),
    ("cast_lvalue_vector_as_struct", "struct S { float2 p; float2 q; };\n",
     "float4 v = 0; S t = { 1, 2, 3, 4 }; (S)v = t; return v;", (1, 2, 3, 4), (), GL),
    # ... and as out/inout arguments: the callee's value is copied into the components when it returns (an
    # inout one copies them in first): void f writes s's fields; g doubles m's rows (2, 4, 6, 8) and returns
    # v.x + v.w = 10; h writes a's three elements.
    ("cast_lvalue_struct_out_argument",
     "struct S { float2 a; float2 b; };\nvoid f(out float4 v) { v = float4(1, 2, 3, 4); }\n",
     "S s; s.a = 0; s.b = 0; f((float4)s); return float4(s.a, s.b);", (1, 2, 3, 4), (), GL),
    ("cast_lvalue_matrix_inout_argument", "float g(inout float4 v) { v = v * 2; return v.x + v.w; }\n",
     "float2x2 m = float2x2(1, 2, 3, 4); float r = g((float4)m); return float4(m[0].y, m[1].x, m[1].y, r);",
     (4, 6, 8, 10), (), GL),
    ("cast_lvalue_array_out_argument", "void h(out float3 v) { v = float3(7, 8, 9); }\n",
     "float a[3] = { 0, 0, 0 }; h((float3)a); return float4(a[0], a[1], a[2], 0);", (7, 8, 9, 0), (), GL),
    # out/inout arguments are copied out when the function returns, in parameter order: with the same
    # variable twice, the last parameter's value wins (a = 1 + 10 = 11, then b = 1 * 2 = 2).
    ("inout_copy_out_order", "void f(inout float a, inout float b) { a = a + 10; b = b * 2; }\n",
     "float x = 1; f(x, x); return float4(x, 0, 0, 0);", (2, 0, 0, 0), (), GL),
    # inout copies in before the call: the callee sees the caller's value.
    ("inout_copies_in", "void twice(inout float2 v) { v *= 2; }\n",
     "float2 v = float2(3, 4); twice(v); return float4(v, 0, 0);", (6, 8, 0, 0), (), GL),
    # An `in` parameter is a local copy: writing it changes nothing in the caller.
    ("write_to_in_param", "float g(float a) { a = a * 2; return a; }\n",
     "float x = 3; float y = g(x); return float4(x, y, 0, 0);", (3, 6, 0, 0), (), GL),

    # ---------------------------------------------------------------- 4. shapes
    # Binary operators between vectors of different sizes use the smaller size (with the truncation warning).
    ("smaller_vector_wins", "", "float3 a = float3(1, 2, 3); float2 b = float2(10, 20);"
     "float2 c = a + b; return float4(c, 0, 0);", (11, 22, 0, 0), ("W0001",), GL),
    # A scalar operand is replicated against vectors and matrices.
    ("scalar_with_vector_and_matrix", "", "float2x2 m = float2x2(1, 2, 3, 4) * 2; float2 v = 10 - float2(1, 2);"
     "return float4(m._11, m._22, v);", (2, 8, 9, 8), (), GL),
    # `*` between matrices is componentwise (mul() is the matrix product).
    ("matrix_star_componentwise", "", "float2x2 a = float2x2(1, 2, 3, 4); float2x2 p = a * a;"
     "return float4(p[0], p[1]);", (1, 4, 9, 16), (), GL),
    # float1 and float1x1 behave as scalars: they replicate against a float3.
    ("float1_as_scalar", "", "float1 a = 2; float1x1 m = 3; return float4(a * float3(1, 2, 3), m);",
     (2, 4, 6, 3), (), GL),
    # Comparisons of vectors give bool vectors, componentwise; (float4) of them is 1 or 0.
    ("comparison_bool_vector", "", "bool4 b = float4(1, 5, 3, 0) < float4(2, 2, 3, 1); return (float4)b;",
     (1, 0, 0, 1), (), GL),
    # ?: with a vector condition selects per component.
    ("ternary_componentwise", "", "float4 c = float4(1, 0, -1, 0); return c ? float4(1, 2, 3, 4) : float4(5, 6, 7, 8);",
     (1, 6, 3, 8), (), GL),

    # ---------------------------------------------------------------- 5. numbers
    # Integer division truncates toward zero (SM2/3 computes it in floats, then truncates): -7 / 2 = -3.
    ("int_division_negative", "int a = -7; int b = 2;\n", "return float4(a / b, -a / b, 7 / -2, 0);",
     (-3, 3, -3, 0), (), GL),
    # ... also as a compound assignment, on vectors, and on values whose quotient is inexact in float32
    # (SM2/3 divides in floats): 1000001 / 3 = 333333.67 -> 333333.
    ("int_division_forms", "int a = -9; int2 v = int2(7, -7); int big = 1000001;\n",
     "int q = a; q /= 2; int2 w = v / int2(-2, 2); return float4(q, w, big / 3 - 333000);", (-4, -3, -3, 333), (), GL),
    # SM2/3 holds ints in float32 registers: 16777217 is 16777216, and INT_MAX + 1 does not wrap (2^31).
    # (the GLSL backend holds ints in floats too, so Mesa draws the same values: docs/language.md)
    ("int_large_values", "int i = 16777217; int m = 2147483647;\n",
     "return float4(i - 16777216, (m + 1) / 1024.0 - 2097152, 0, 0);", (0, 0, 0, 0), (), GL),
    # ... and overflow does not wrap: (2^31 - 1) * 2 is 2^32 (float32), 2^31 + 2^31 too; an int32 would wrap to -2.
    ("int_overflow_does_not_wrap", "int m = 2147483647;\n",
     "int p = m * 2; int s = m + m; return float4(p / 65536.0 / 65536.0, s / 65536.0 / 65536.0, p > 0, 0);",
     (1, 1, 1, 0), (), GL),
    # Division of large values divides the float32 operands and rounds the quotient to float32 before truncating:
    # 33554433 is 33554432 (2^25), / 3 = 11184810.67, which rounds to 11184811 (float32 spacing 1 above 2^23);
    # -33554435 is -33554436 (spacing 4 there), / 1000 = -33554.436 -> -33554; a + 1 rounds back to 2^25.
    ("int_division_large", "int a = 33554433; int b = -33554435;\n",
     "return float4(a / 3 - 11184000, b / 1000, (a + 1) / 2 - 16777000, 0);", (811, -33554, 216, 0), (), GL),
    # % of large negatives keeps the dividend's sign: fmod(-33554436, 1000) = -436, fmod(-16777217 -> -16777216,
    # 7) = -16777216 + 7 * 2396745 = -1.
    ("int_modulo_large_negative", "int a = -33554435; int b = -16777217;\n",
     "return float4(a % 1000, b % 7, (-a) % -1000, 0);", (-436, -1, 436, 0), (), GL),
    # Integer % keeps the sign of the dividend: -7 % 2 = -1, 7 % -2 = 1.
    ("int_modulo_negative", "int a = -7; int b = 2;\n", "return float4(a % b, -a % -b, 7 % -2, 9 % 4);",
     (-1, 1, 1, 1), (), GL),
    # % on floats is fmod (sign of x): 5.5 % 2 = 1.5, -5.5 % 2 = -1.5.
    ("float_modulo", "float x = 5.5;\n", "return float4(x % 2, -x % 2, fmod(-7.5, 2), fmod(7.5, -2));",
     (1.5, -1.5, -1.5, 1.5), (), GL),
    # round halves away from zero, trunc goes toward zero, frac(x) = x - floor(x) is never negative.
    ("round_trunc_frac_negative", "float a = -2.5; float b = -2.7; float c = -1.25;\n",
     "return float4(round(a), trunc(b), frac(c), round(-a));", (-3, -2, 0.75, 3), (), GL),
    # Every ordered comparison with NaN is false, != is true (IEEE 754, which D3D9 hardware follows).
    ("nan_comparisons", "float zero = 0;\n",
     "float n = zero / zero; return float4(n == n, n != n, n < 1, n >= 1);", (0, 1, 0, 0), (), NP),
    # bool conversions: any non-zero is true, true is 1.
    ("bool_conversions", "float h = 0.5; float z = 0; int k = -3;\n",
     "bool a = h; bool b = z; bool c = k; return float4(a, b, c, (float)true + (float)false);", (1, 0, 1, 1), (), GL),
    # Constant folding computes in float32 as run time does: 16777216 + 1 is 16777216 in float32.
    ("fold_in_float32", "static const float big = 16777216.0;\n",
     "return float4((big + 1.0) - big, (16777216.0 + 1.0) - 16777216.0, 0, 0);", (0, 0, 0, 0), (), GL),

    # ---------------------------------------------------------------- 6. functions
    # Overloads: an exact match beats a conversion (1 is int: f(int) is chosen).
    ("overload_exact_beats_conversion", "float f(int x) { return 1; } float f(float x) { return 2; }\n",
     "return float4(f(1), f(1.0), 0, 0);", (1, 2, 0, 0), (), GL),
    # ... an exact shape beats a replication (float beats float2 for a scalar argument).
    ("overload_exact_beats_splat", "float f(float x) { return 1; } float f(float2 x) { return 2; }\n",
     "return float4(f(1.0), f(float2(1, 1)), 0, 0);", (1, 2, 0, 0), (), GL),
    # ... and a same-shape conversion beats a truncation (int3 -> float3 rather than float2).
    ("overload_conversion_beats_truncation", "float f(float3 x) { return 3; } float f(float2 x) { return 2; }\n",
     "return float4(f(int3(1, 2, 3)), 0, 0, 0);", (3, 0, 0, 0), (), GL),
    # A user function with an intrinsic's name and signature takes its place.
    ("user_function_overrides_intrinsic", "float length(float3 v) { return 42; }\n",
     "return float4(length(float3(3, 4, 0)), 0, 0, 0);", (42, 0, 0, 0), (), GL),
    # Array parameters are passed by value.
    ("array_parameter", "float sum(float a[3]) { a[0] = 100; return a[0] + a[1] + a[2]; }\n",
     "float a[3] = { 1, 2, 3 }; return float4(sum(a), a[0], 0, 0);", (105, 1, 0, 0), (), GL),
    # `inline` is accepted (every HLSL call is inlined anyway).
    ("inline_function", "inline float twice(float x) { return 2 * x; }\n",
     "return float4(twice(4), 0, 0, 0);", (8, 0, 0, 0), (), GL),

    # ---------------------------------------------------------------- 7. declarations
    # cbuffer members are plain uniforms in SM2/3 (fxc flattens the block into the global constants).
    ("cbuffer_members", "cbuffer lights : register(b0) { float k = 3; float2 q = { 4, 5 }; };\n",
     "return float4(k, q, 0);", (3, 4, 5, 0), (), GL),
    ("tbuffer_members", "tbuffer extra { float t = 7; }\n", "return float4(t, 0, 0, 0);", (7, 0, 0, 0), (), GL),
    # A struct defined and declared in one statement (locally here: a global would be a uniform).
    ("struct_and_variable_in_one_statement", "",
     "struct T { float a; float b; } t; t.a = 1; t.b = 2; return float4(t.a, t.b, 0, 0);", (1, 2, 0, 0), (), GL),
    ("struct_variable_with_initializer", "",
     "struct U { float a; float2 b; } u = { 5, 6, 7 }; return float4(u.a, u.b, 0);", (5, 6, 7, 0), (), GL),
    # switch: the matching case runs, falls through the next until a break (2 then += 3 = 5). fxc (before SM 6)
    # refuses a case that can only fall through (tests/conformance: switch.shader_test), so these cases break
    # under a condition that does not hold.
    ("switch_fall_through", "int x = 2;\n",
     "float r = 0; switch (x) { case 1: r = 1; break; case 2: r = 2; if (x < 0) break; case 3: r += 3; break;"
     " default: r = 9; }"
     "return float4(r, 0, 0, 0);", (5, 0, 0, 0), (), GL),
    # ... default runs when nothing matches, and falls through too (9 + 3 = 12).
    ("switch_default_in_the_middle", "int x = 7;\n",
     "float r = 0; switch (x) { case 1: r = 1; break; default: r = 9; if (x < 0) break; case 3: r += 3; break; }"
     "return float4(r, 0, 0, 0);", (12, 0, 0, 0), (), GL),
    # ... a switch in a loop, the loop's continue after it (fxc refuses one inside a case, E0240): i=0: 1+100,
    # i=1: skip, i=2,3: 10+100 each.
    ("switch_in_loop_continue", "",
     "float r = 0; [loop] for (int i = 0; i < 4; i++) { [branch] switch (i) { case 0: r += 1; break;"
     "case 1: break; default: r += 10; } if (i == 1) continue; r += 100; } return float4(r, 0, 0, 0);",
     (321, 0, 0, 0), (), GL),
    # A `break` ends the switch wherever it stands in a case: a taken early break skips the rest of its case and
    # the fall-through (r = 1), ...
    ("switch_early_break_taken", "int x = 1;\n",
     "float r = 0; switch (x) { case 1: r = 1; if (r > 0) break; r = 5; case 2: r += 10; break; }"
     "return float4(r, 0, 0, 0);", (1, 0, 0, 0), (), GL),
    # ... one not taken lets the case go on and fall through: 1 + 5, then case 2's + 10 = 16.
    ("switch_early_break_not_taken", "int x = 1; float y = 0;\n",
     "float r = 0; switch (x) { case 1: r = 1; if (y > 0) break; r += 5; case 2: r += 10; break; default: r = 100; }"
     "return float4(r, 0, 0, 0);", (16, 0, 0, 0), (), GL),
    # ... a break nested in a block of `default` (x = 7: 9 + 1, no fall-through; x = 4: 9 + 2, then case 3's + 3).
    ("switch_nested_break_in_default", "int x = 7; int z = 4;\n",
     "float r = 0; float q = 0;"
     "switch (x) { case 1: r = 1; break; default: r = 9; { if (x > 5) { r += 1; break; } r += 2; } case 3: r += 3; }"
     "switch (z) { case 1: q = 1; break; default: q = 9; { if (z > 5) { q += 1; break; } q += 2; } case 3: q += 3; }"
     "return float4(r, q, 0, 0);", (10, 14, 0, 0), (), GL),
    # ... while a break inside a loop in a case ends the loop only: 3 iterations, then + 100.
    ("switch_loop_break_is_the_loops", "int x = 2;\n",
     "float r = 0; switch (x) { case 2: for (int i = 0; i < 10; i++) { if (i == 3) break; r += 1; } r += 100;"
     "break; case 3: r = -1; } return float4(r, 0, 0, 0);", (103, 0, 0, 0), (), GL),
    # The cases of a switch share one scope (C): a variable declared in one case is seen by the next, which
    # falls through from it (t = 2, + 1; a[1] = 5).
    ("switch_case_declaration_seen_by_later_case", "int x = 1;\n",
     "float r = 0; float q = 0; switch (x) { case 1: float t = 2; float a[2] = { 4, 5 }; if (x < 0) break;"
     " case 2: t += 1; r = t;"
     "q = a[1]; break; } return float4(r, q, 0, 0);", (3, 5, 0, 0), (), GL),
    # precise, row_major/column_major (register packing only), snorm/unorm (range hints) change no value here.
    ("modifiers_keep_values", "row_major float2x2 R = { 1, 2, 3, 4 }; column_major float2x2 C = { 1, 2, 3, 4 };\n",
     "precise float p = 0.5; snorm float s = -0.5; unorm float u = 0.25;"
     "return float4(mul(float2(1, 0), R).y, mul(float2(0, 1), C).x, p + s, u);", (2, 3, 0, 0.25), (), GL),
    # Loop and branch attributes are hints: the value is the same.
    ("attributes_are_hints", "",
     "float s = 0; [unroll] for (int i = 0; i < 3; i++) { [flatten] if (i > 0) s += i; } [unroll(2)] while (s < 5)"
     "{ s += 1; } return float4(s, 0, 0, 0);", (5, 0, 0, 0), (), GL),
    # A typedef can name an array type.
    ("typedef_of_array", "typedef float3 triple[2];\n",
     "triple t = { 1, 2, 3, 4, 5, 6 }; return float4(t[1], t[0].x);", (4, 5, 6, 1), (), GL),

    # ---------------------------------------------------------------- 8. intrinsics
    # determinant of a diagonal 3x3 is the product of the diagonal; of rows (1 2)(3 4) is 1*4 - 2*3.
    ("determinant", "", "return float4(determinant(float3x3(2, 0, 0, 0, 3, 0, 0, 0, 4)),"
     "determinant(float2x2(1, 2, 3, 4)), determinant(float4x4(1,0,0,0, 0,2,0,0, 0,0,1,0, 0,0,0,5)), 0);",
     (24, -2, 10, 0), (), GL),
    # transpose of a 2x3 is the 3x2 whose rows are the columns: rows (1 4)(2 5)(3 6).
    ("transpose_non_square", "", "float2x3 m = { 1, 2, 3, 4, 5, 6 }; float3x2 t = transpose(m);"
     "return float4(t[2], t[0]);", (3, 6, 1, 4), (), GL),
    # dot/length/distance/normalize on scalars: product, |x|, |a - b|, sign.
    ("geometric_on_scalars", "", "return float4(dot(2.0, 3.0), length(-3.0), distance(1.0, 4.0), normalize(-2.0));",
     (6, 3, 3, -1), (), GL),
    # ... and on float1.
    ("geometric_on_float1", "", "float1 a = 3; float1 b = -4;"
     "return float4(dot(a, b), length(b), normalize(a), distance(a, b));", (-12, 4, 1, 7), (), GL),
    # A scalar argument of dot/distance against a vector is replicated to the vector's size: dot(v, 1) sums v.
    ("geometric_scalar_with_vector", "", "float a[2] = { 1, 2 }; float4 v = float4(1, 2, 3, 4);"
     "return float4(dot(v, 1), dot(a[1], float2(3, 4)), distance(float2(3, 4), 0), length(float2(a[0], 0)));",
     (10, 14, 5, 1), (), GL),
    # mul of every shape pair (row-vector convention): scalar*scalar, scalar*vector, vector*scalar,
    # vector.vector (dot), vector*matrix, matrix*vector, matrix*matrix, scalar*matrix.
    ("mul_scalar_forms", "", "float2x2 m = mul(2, float2x2(1, 2, 3, 4));"
     "return float4(mul(2, 3), mul(2, float2(1, 5)).y, mul(float3(1, 2, 3), 2).z, m._22);", (6, 10, 6, 8), (), GL),
    ("mul_matrix_scalar", "", "float2x2 m = mul(float2x2(1, 2, 3, 4), 3); return float4(m[0], m[1]);",
     (3, 6, 9, 12), (), GL),
    ("mul_vector_matrix_forms", "float2x3 A = { 1, 2, 3, 4, 5, 6 };\n",
     "float3 vm = mul(float2(1, 1), A); float2 mv = mul(A, float3(1, 0, 1));"
     "return float4(mul(float3(1, 2, 3), float3(4, 5, 6)), vm.z, mv);", (32, 9, 4, 10), (), GL),
    ("mul_matrix_matrix", "float2x3 A = { 1, 2, 3, 4, 5, 6 };\n",
     "float2x2 p = mul(A, float3x2(1, 0, 0, 1, 2, 3)); return float4(p[0], p[1]);", (7, 11, 16, 23), (), GL),
    # lit(n.l, n.h, m) = (1, max(n.l, 0), n.l < 0 || n.h < 0 ? 0 : n.h^m, 1).
    ("lit", "", "return lit(0.5, 0.8, 2);", (1, 0.5, 0.64, 1), (), GL),
    # dst(a, b) = (1, a.y * b.y, a.z, b.w).
    ("dst", "", "return dst(float4(1, 2, 3, 4), float4(5, 6, 7, 8));", (1, 12, 3, 8), (), GL),
    # faceforward(n, i, ng) = dot(i, ng) < 0 ? n : -n.
    ("faceforward", "", "return float4(faceforward(float2(1, 2), float2(0, 1), float2(0, 1)),"
     "faceforward(float2(1, 2), float2(0, -1), float2(0, 1)));", (-1, -2, 1, 2), (), GL),
    # refract(i, n, eta): k = 1 - eta^2 (1 - (n.i)^2); eta i - (eta n.i + sqrt k) n; eta = 1 passes straight.
    # With i = (0.6, -0.8), n = (0, 1), eta = 0.5: n.i = -0.8, k = 1 - 0.25 * 0.36 = 0.91,
    # result = (0.3, -0.4) - (-0.4 + sqrt(0.91)) (0, 1) = (0.3, -sqrt(0.91)).
    ("refract", "", "return float4(refract(float2(0.6, -0.8), float2(0, 1), 0.5),"
     "refract(float2(0.6, -0.8), float2(0, 1), 1.0));", (0.3, -math.sqrt(0.91), 0.6, -0.8), (), GL),
    # modf splits into a fraction and an integer part with the sign of x; frexp(x) = m * 2^e, m in [0.5, 1).
    ("modf_frexp_out_params", "", "float ip; float f = modf(-2.5, ip); float e; float m = frexp(12.0, e);"
     "return float4(f, ip, m, e);", (-0.5, -2, 0.75, 4), (), NP),  # GLSL 330 has no frexp
    ("modf_vector", "", "float2 ip; float2 f = modf(float2(3.25, -1.5), ip); return float4(f, ip);",
     (0.25, -0.5, 3, -1), (), GL),
    # sincos writes sin and cos of its argument to the two out parameters.
    ("sincos", "", "float2 s, c; sincos(float2(0, 0.5), s, c); return float4(s.y, c.y, s.x, c.x);",
     (math.sin(0.5), math.cos(0.5), 0, 1), (), GL),
    # D3DCOLORtoUBYTE4 swizzles to BGRA and scales by 255 (truncating): (0.2, 0.4, 0.6, 1) -> (153, 102, 51, 255).
    ("d3dcolor_to_ubyte4", "", "return (float4)D3DCOLORtoUBYTE4(float4(0.2, 0.4, 0.6, 1.0));",
     (153, 102, 51, 255), (), GL),
]

VS = "float4 vs_main(float4 pos : POSITION) : POSITION { return pos; }\n"
TECHNIQUE = ("technique t { pass p { VertexShader = compile vs_3_0 vs_main(); "
             "PixelShader = compile ps_3_0 ps_main(); } }\n")


def effect_text(globals_, body, params=""):
    return f"{globals_}{VS}float4 ps_main({params}) : COLOR {{ {body} }}\n{TECHNIQUE}"


@pytest.fixture(scope="module")
def effects():
    return {c[0]: fxtool.loads(effect_text(c[1], c[2]), filename=f"{c[0]}.fx") for c in CASES}


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_numpy_computes_the_rule(effects, case):
    name, _, _, expected, warnings, _ = case
    effect = effects[name]
    assert sorted({w.code for w in effect.warnings}) == sorted(set(warnings))
    out = effect.compile_numpy("ps_main")({}, n=1)["COLOR0"]
    np.testing.assert_allclose(out[0], np.array(expected, dtype=np.float32), rtol=1e-6, atol=1e-6)


GL_CASES = [c for c in CASES if c[5]]


@pytest.mark.parametrize("case", GL_CASES, ids=[c[0] for c in GL_CASES])
def test_glsl_draws_the_rule(gl_ctx, effects, case):
    program = emit_pass(effects[case[0]], "t", "p", "330")
    out = draw(gl_ctx, program, {"POSITION0": quad()}, {}, size=(2, 2))[0]
    np.testing.assert_allclose(out[0, 0], np.array(case[3], dtype=np.float32), rtol=1e-5, atol=1e-5)


# ---------------------------------------------------------------- 9. pixel-shader inputs
# D3D9: VPOS is the pixel's integer position (its centre minus 0.5), VFACE is positive on front (clockwise)
# faces and negative on back faces, and a pixel shader input register that no vertex shader output feeds
# reads (0, 0, 0, 1).
PS_INPUTS_FX = VS + """
float4 ps_vpos(float2 p : VPOS) : COLOR { return float4(p, 0, 1); }
float4 ps_vface(float f : VFACE) : COLOR { return float4(f > 0 ? 1 : -1, 0, 0, 1); }
float4 ps_unfed(float4 t : TEXCOORD3, float2 u : TEXCOORD5) : COLOR { return float4(t.zw, u + 7); }
technique vpos { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_vpos(); } }
technique vface { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_vface(); } }
technique unfed { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_unfed(); } }
"""


@pytest.fixture(scope="module")
def ps_inputs():
    return fxtool.loads(PS_INPUTS_FX, filename="ps_inputs.fx")


def test_vpos_and_vface_in_numpy(ps_inputs):
    vpos = ps_inputs.compile_numpy("ps_vpos")({"VPOS0": np.array([[3.0, 5.0], [0.0, 1.0]])})["COLOR0"]
    np.testing.assert_array_equal(vpos, [[3, 5, 0, 1], [0, 1, 0, 1]])
    vface = ps_inputs.compile_numpy("ps_vface")({"VFACE0": np.array([1.0, -1.0])})["COLOR0"]
    np.testing.assert_array_equal(vface[:, 0], [1, -1])


def test_vpos_in_mesa(gl_ctx, ps_inputs):
    # The GLSL backend documents a bottom-left VPOS origin (gl_FragCoord.xy - 0.5): pixel (x, y) of GL's
    # bottom-up image reads (x, y).
    out = draw(gl_ctx, emit_pass(ps_inputs, "vpos", "p", "330"), {"POSITION0": quad()}, {}, size=(4, 3))[0]
    ys, xs = np.mgrid[0:3, 0:4]
    np.testing.assert_array_equal(out[..., 0], xs)
    np.testing.assert_array_equal(out[..., 1], ys)


def test_vface_in_mesa(gl_ctx, ps_inputs):
    # D3D9's front faces are clockwise: with glFrontFace(GL_CW), as the reflection asks, quad() (counter-
    # clockwise on screen) is a back face and its reversed copy a front face.
    program = emit_pass(ps_inputs, "vface", "p", "330")
    gl_ctx.front_face = "cw"
    try:
        back = draw(gl_ctx, program, {"POSITION0": quad()}, {}, size=(2, 2))[0]
        front = draw(gl_ctx, program, {"POSITION0": quad()[::-1].copy()}, {}, size=(2, 2))[0]
    finally:
        gl_ctx.front_face = "ccw"
    assert (back[..., 0] == -1).all() and (front[..., 0] == 1).all()


def test_unfed_inputs_read_0001_in_a_linked_pass(gl_ctx, ps_inputs):
    from fxtool.back.numpy import compile_pass
    # t = (0, 0, 0, 1) -> t.zw = (0, 1); u = (0, 0) -> u + 7 = (7, 7)
    expected = [0, 1, 7, 7]
    _, ps = compile_pass(ps_inputs, "unfed", "p")
    np.testing.assert_array_equal(ps({}, n=2)["COLOR0"], [expected, expected])
    out = draw(gl_ctx, emit_pass(ps_inputs, "unfed", "p", "330"), {"POSITION0": quad()}, {}, size=(2, 2))[0]
    np.testing.assert_array_equal(out.reshape(-1, 4), [expected] * 4)


def test_direct_call_with_a_missing_input_names_it(ps_inputs):
    ps = ps_inputs.compile_numpy("ps_unfed")
    with pytest.raises(ValueError, match="TEXCOORD3"):
        ps({"TEXCOORD5": np.zeros((1, 2))})
    d3d9 = ps_inputs.compile_numpy("ps_unfed", missing="d3d9")
    # the given input is used, the missing one reads (0, 0, 0, 1)
    np.testing.assert_array_equal(d3d9({"TEXCOORD5": np.array([[1.0, 2.0]])})["COLOR0"], [[0, 1, 8, 9]])
    with pytest.raises(ValueError, match="missing"):
        ps_inputs.compile_numpy("ps_unfed", missing="zeros")


# ---------------------------------------------------------------- 8. every texture form
# Point-sampled textures, sampled at texel centres: texel (row r, column c) of the 2D texture is (c, r, 0.25, 1)
# (row 0 is v = 0). tex2Dlod/tex2Dbias take (u, v, 0, lod or bias): level 0 is the only level here, so the
# texel is the same; tex2Dproj divides the coordinates by w first; tex2Dgrad and the four-argument tex2D take
# explicit derivatives. The 1D texture's texel c is (c, 0.5, 0, 1); the 3D texture's texel (slice s, r, c) is
# (c, r, s, 1); cube face k (D3D order +X, -X, +Y, -Y, +Z, -Z) is one texel (k / 10, 0, 0, 1), read at the
# face's centre direction.
TEX_FX = VS + "".join(
    f"texture t{d}; sampler{d} s{d} = sampler_state {{ Texture = <t{d}>; MinFilter = Point; MagFilter = Point;"
    " MipFilter = None; AddressU = Clamp; AddressV = Clamp; AddressW = Clamp; };\n"
    for d in ("1D", "2D", "3D", "CUBE"))
TEXTURES = {
    "s2D": np.array([[(c, r, 0.25, 1) for c in range(2)] for r in range(2)], np.float32),
    "s1D": np.array([[(c, 0.5, 0, 1) for c in range(2)]], np.float32),
    "s3D": np.array([[[(c, r, s, 1) for c in range(2)] for r in range(2)] for s in range(2)], np.float32),
    "sCUBE": np.array([[[(k / 10, 0, 0, 1)]] for k in range(6)], np.float32),
}
TEX_CASES = [
    ("tex2D", "tex2D(s2D, float2(0.75, 0.25))", (1, 0, 0.25, 1)),
    ("tex2Dlod", "tex2Dlod(s2D, float4(0.25, 0.75, 0, 0))", (0, 1, 0.25, 1)),
    ("tex2Dbias", "tex2Dbias(s2D, float4(0.75, 0.75, 0, 1))", (1, 1, 0.25, 1)),
    ("tex2Dproj", "tex2Dproj(s2D, float4(1.5, 0.5, 0, 2))", (1, 0, 0.25, 1)),
    ("tex2Dgrad", "tex2Dgrad(s2D, float2(0.25, 0.25), float2(0, 0), float2(0, 0))", (0, 0, 0.25, 1)),
    ("tex2D_derivatives", "tex2D(s2D, float2(0.75, 0.75), float2(0, 0), float2(0, 0))", (1, 1, 0.25, 1)),
    ("tex1D", "tex1D(s1D, 0.75)", (1, 0.5, 0, 1)),
    ("tex1Dlod", "tex1Dlod(s1D, float4(0.25, 0, 0, 0))", (0, 0.5, 0, 1)),
    ("tex1Dproj", "tex1Dproj(s1D, float4(1.5, 0, 0, 2))", (1, 0.5, 0, 1)),
    ("tex3D", "tex3D(s3D, float3(0.75, 0.25, 0.75))", (1, 0, 1, 1)),
    ("tex3Dlod", "tex3Dlod(s3D, float4(0.25, 0.75, 0.25, 0))", (0, 1, 0, 1)),
    ("tex3Dbias", "tex3Dbias(s3D, float4(0.75, 0.75, 0.75, 0))", (1, 1, 1, 1)),
    ("texCUBE_pos_x", "texCUBE(sCUBE, float3(1, 0, 0))", (0, 0, 0, 1)),
    ("texCUBE_neg_y", "texCUBE(sCUBE, float3(0, -2, 0))", (0.3, 0, 0, 1)),
    ("texCUBElod_neg_z", "texCUBElod(sCUBE, float4(0, 0, -1, 0))", (0.5, 0, 0, 1)),
    ("texCUBEbias_pos_z", "texCUBEbias(sCUBE, float4(0, 0, 3, 0))", (0.4, 0, 0, 1)),
]


@pytest.fixture(scope="module")
def tex_effect():
    body = "".join(f"float4 ps_{n}() : COLOR {{ return {expr}; }}\n" for n, expr, _ in TEX_CASES)
    techs = "".join(f"technique {n} {{ pass p {{ VertexShader = compile vs_3_0 vs_main(); "
                    f"PixelShader = compile ps_3_0 ps_{n}(); }} }}\n" for n, _, _ in TEX_CASES)
    return fxtool.loads(TEX_FX + body + techs, filename="textures.fx")


@pytest.mark.parametrize("case", TEX_CASES, ids=[c[0] for c in TEX_CASES])
def test_texture_forms(gl_ctx, tex_effect, case):
    name, _, expected = case
    out = tex_effect.compile_numpy(f"ps_{name}")({}, {}, TEXTURES, n=1)["COLOR0"]
    np.testing.assert_allclose(out[0], expected, atol=1e-6)
    drawn = draw(gl_ctx, emit_pass(tex_effect, name, "p", "330"), {"POSITION0": quad()}, {}, TEXTURES,
                 size=(2, 2))[0]
    np.testing.assert_allclose(drawn[0, 0], expected, atol=1e-6)


# ---------------------------------------------------------------- 7. registers and interpolation modifiers
REGISTERS_FX = VS + """
float4 tint : register(c4);
texture ta; texture tb;
sampler2D first = sampler_state { Texture = <ta>; MinFilter = Point; MagFilter = Point; };
sampler2D second : register(s0) = sampler_state { Texture = <tb>; MinFilter = Point; MagFilter = Point; };
float4 ps_main() : COLOR { return tex2D(first, float2(0.25, 0.25)) + 10 * tex2D(second, float2(0.25, 0.25)) + tint; }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""


def test_explicit_registers_are_honoured(gl_ctx):
    from fxtool.proc.reflect import effect_to_dict
    effect = fxtool.loads(REGISTERS_FX, filename="registers.fx")
    refl = effect_to_dict(effect)
    assert {u["name"]: u["register"] for u in refl["uniforms"]}["tint"] == "c4"
    assert {s["name"]: s["register"] for s in refl["samplers"]} == {"first": None, "second": "s0"}
    program = emit_pass(effect, "t", "p", "330")
    # register(s0) takes unit 0; the sampler without a register takes the next free unit
    assert {s["name"]: s["unit"] for s in program.reflection["samplers"]} == {"first": 1, "second": 0}
    assert {u["name"]: u["register"] for u in program.reflection["uniforms"]}["tint"] == "c4"
    textures = {"ta": np.full((2, 2, 4), 0.125, np.float32), "tb": np.full((2, 2, 4), 0.25, np.float32)}
    tint = (1, 2, 3, 4)
    # 0.125 + 10 * 0.25 + tint: drawn through the units of the reflection, and in NumPy
    expected = np.array(tint) + 2.625
    out = draw(gl_ctx, program, {"POSITION0": quad()}, {"tint": tint}, textures, size=(2, 2))[0]
    np.testing.assert_allclose(out[0, 0], expected, atol=1e-6)
    got = effect.compile_numpy("ps_main")({}, {"tint": tint}, textures, n=1)["COLOR0"][0]
    np.testing.assert_allclose(got, expected, atol=1e-6)


INTERP_FX = """
struct vs_out { float4 pos : POSITION; nointerpolation float4 flat_id : TEXCOORD1; float2 uv : TEXCOORD0; };
vs_out vs_main(float4 pos : POSITION) { vs_out o; o.pos = pos; o.flat_id = 5; o.uv = pos.xy; return o; }
float4 ps_main(centroid float2 uv : TEXCOORD0, nointerpolation float4 flat_id : TEXCOORD1) : COLOR
{ return float4(uv, flat_id.x, 1); }
technique t { pass p { VertexShader = compile vs_3_0 vs_main(); PixelShader = compile ps_3_0 ps_main(); } }
"""


def test_interpolation_modifiers_keep_values(gl_ctx):
    # Interpolation modifiers change how a varying is interpolated, not its value at a pixel centre inside a
    # triangle: uv is the pixel centre's position, the constant stays 5.
    effect = fxtool.loads(INTERP_FX, filename="interp.fx")
    out = draw(gl_ctx, emit_pass(effect, "t", "p", "330"), {"POSITION0": quad()}, {}, size=(2, 2))[0]
    np.testing.assert_allclose(out[..., 0], [[-0.5, 0.5], [-0.5, 0.5]], atol=1e-6)
    np.testing.assert_allclose(out[..., 1], [[-0.5, -0.5], [0.5, 0.5]], atol=1e-6)
    np.testing.assert_allclose(out[..., 2], 5)
    got = effect.compile_numpy("ps_main")({"TEXCOORD0": [[0.25, 0.5]], "TEXCOORD1": [[5, 5, 5, 5]]})["COLOR0"]
    np.testing.assert_allclose(got, [[0.25, 0.5, 5, 1]])


def test_d3d9_defaults_hold_in_every_block(ps_inputs):
    # a batch larger than one block (the runtime runs lanes in blocks): each block still reads (0, 0, 0, 1)
    d3d9 = ps_inputs.compile_numpy("ps_unfed", missing="d3d9")
    out = d3d9({"TEXCOORD5": np.ones((10, 2))}, block=4)["COLOR0"]
    np.testing.assert_array_equal(out, np.tile([0, 1, 8, 8], (10, 1)))
