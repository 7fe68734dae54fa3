"""Intrinsic translation table (HLSL SM 2/3 name → GLSL spelling or generator method) and GLSL helper templates."""
from __future__ import annotations

# Same meaning, GLSL spelling (possibly the same name). Arguments pass through unchanged.
RENAMED = {
    "sin": "sin", "cos": "cos", "tan": "tan", "asin": "asin", "acos": "acos", "atan": "atan",
    "exp": "exp", "exp2": "exp2", "log": "log", "log2": "log2", "sqrt": "sqrt", "floor": "floor", "ceil": "ceil",
    "degrees": "degrees", "radians": "radians", "pow": "pow", "step": "step", "smoothstep": "smoothstep",
    "lerp": "mix", "frac": "fract", "rsqrt": "inversesqrt", "atan2": "atan",
    "length": "length", "distance": "distance", "normalize": "normalize", "cross": "cross",
    "reflect": "reflect", "refract": "refract", "faceforward": "faceforward",
}
# Derivatives: fragment shaders only; GLSL ES 1.00 needs GL_OES_standard_derivatives.
DERIVATIVES = {"ddx": "dFdx", "ddy": "dFdy", "ddx_coarse": "dFdx", "ddx_fine": "dFdx", "ddy_coarse": "dFdy",
               "ddy_fine": "dFdy", "fwidth": "fwidth"}
# Integer-capable built-ins that GLSL before 1.30 / ES 3.00 has only for floats.
INT_CAPABLE = {"abs": "abs", "min": "min", "max": "max", "clamp": "clamp"}
# Everything else has a method `intrinsic_<name>` on the stage writer (GlslStageWriter).

FLT_MAX = "3.4028235e38"

# Helper templates: {T} is the GLSL type, {B} its bool vector type, {Z} zero of T. Emitted once per type used.
HELPERS = {
    "fx_trunc": "{T} fx_trunc({T} x) {{ return sign(x) * floor(abs(x)); }}",
    # HLSL round: halves away from zero (GLSL round leaves halves to the implementation).
    "fx_round": "{T} fx_round({T} x) {{ return sign(x) * floor(abs(x) + 0.5); }}",
    # HLSL fmod: the result has the sign of x (GLSL mod follows y).
    "fx_fmod": "{T} fx_fmod({T} x, {T} y) {{ return x - y * {TRUNC}(x / y); }}",
    "fx_sinh": "{T} fx_sinh({T} x) {{ return (exp(x) - exp(-x)) * 0.5; }}",
    "fx_cosh": "{T} fx_cosh({T} x) {{ return (exp(x) + exp(-x)) * 0.5; }}",
    "fx_tanh": "{T} fx_tanh({T} x) {{ {T} e = exp(2.0 * x); return (e - 1.0) / (e + 1.0); }}",
    "fx_modf": "{T} fx_modf({T} x, out {T} ip) {{ ip = {TRUNC}(x); return x - ip; }}",
    # HLSL frexp: mantissa in [0.5, 1) with the sign of x, exponent as a float; 0 gives (0, 0).
    "fx_frexp": ("{T} fx_frexp({T} x, out {T} e) {{ {T} nz = step({T}(1e-38), abs(x));"
                 " e = (floor(log2(abs(x) + (1.0 - nz))) + 1.0) * nz; return x * exp2(-e); }}"),
    "fx_lit": ("vec4 fx_lit(float n_dot_l, float n_dot_h, float m) {{ return vec4(1.0, max(n_dot_l, 0.0),"
               " (n_dot_l < 0.0 || n_dot_h < 0.0) ? 0.0 : pow(n_dot_h, m), 1.0); }}"),
}

# Matrix helpers for targets without transpose() / determinant().
DET2 = "float fx_determinant(mat2 m) { return m[0][0] * m[1][1] - m[1][0] * m[0][1]; }"
DET3 = ("float fx_determinant(mat3 m) { return dot(m[0], cross(m[1], m[2])); }")
DET4 = ("float fx_determinant(mat4 m) {\n"
        "    return m[0][0] * dot(m[1].yzw, cross(m[2].yzw, m[3].yzw))"
        " - m[1][0] * dot(m[0].yzw, cross(m[2].yzw, m[3].yzw))\n"
        "         + m[2][0] * dot(m[0].yzw, cross(m[1].yzw, m[3].yzw))"
        " - m[3][0] * dot(m[0].yzw, cross(m[1].yzw, m[2].yzw));\n"
        "}")


def transpose_helper(n: int) -> str:
    comps = ", ".join(f"m[{c}][{r}]" for r in range(n) for c in range(n))
    return f"mat{n} fx_transpose(mat{n} m) {{ return mat{n}({comps}); }}"
